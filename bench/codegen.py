"""Benchmark: code generation speed, cold and warm, beside MaterialX's GLSL generator.

    python bench/codegen.py [--repeat N]      (or python -m bench.codegen)

* cold: ``customlit build graphs/lit.yaml`` in a fresh process, as a user runs it: once with an
  empty compiler cache (``CUSTOMLIT_CACHE_DIR``, the first build on a machine) and then warm-cache
  (every later build). Wall time and the child's CPU time.
* warm: in one process, each sample graph compiled and emitted (URP ``.shader`` + include, and
  GLSL for all passes), and MaterialX generating one ``standard_surface`` GLSL variant, measured
  interleaved so both see the same machine. The ratio is customlit's time over MaterialX's.

Times are per run, as the minimum and median of N. The CPU time of this process is reported
beside wall time because the project's machines are shared (a preempted run inflates wall time,
not CPU time); ratios are taken on CPU time. MaterialX is in the bench (and test) extras
(``pip install -e '.[bench]'``); without it the MaterialX column is left out, with a note.
"""

from __future__ import annotations

import argparse
import glob
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable

from customlit.bench.throughput import materialx_generator

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def _child_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


def cold_build(graphs: list[str], repeat: int) -> list[tuple[str, float, float]]:
    """(label, median wall s, median CPU s) of fresh-process builds, empty cache then warm cache."""
    env = dict(os.environ)
    env.pop("PYTHONDONTWRITEBYTECODE", None)  # a user's install has its bytecode compiled
    rows = []
    with tempfile.TemporaryDirectory() as cache:
        env["CUSTOMLIT_CACHE_DIR"] = cache
        cmd = [sys.executable, "-m", "customlit", "build", *graphs]
        for label, runs in (("empty compiler cache (first build on a machine)", 1), ("warm compiler cache", repeat)):
            walls, cpus = [], []
            for _ in range(runs):
                with tempfile.TemporaryDirectory() as out:
                    c, t = _child_cpu(), time.perf_counter()
                    subprocess.run([*cmd, "--out", out], check=True, capture_output=True, env=env)
                    walls.append(time.perf_counter() - t)
                    cpus.append(_child_cpu() - c)
            rows.append((label, statistics.median(walls), statistics.median(cpus)))
    return rows


def timed(fn: Callable[[], object], clock: Callable[[], float]) -> float:
    t = clock()
    fn()
    return clock() - t


def warm(graphs: list[str], repeat: int) -> None:
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.targets.glsl import glsl_programs
    from customlit.targets.urp import urp_output

    mx_generate = materialx_generator()
    loaded = {g: load_graph(g) for g in graphs}
    for g in graphs:  # fill the per-process caches (library parse and check), as watch or tests do
        urp_output(compile_graph(loaded[g]))
        glsl_programs(compile_graph(loaded[g]))
    if mx_generate is not None:
        mx_generate()

    def stats(samples: list[float]) -> str:
        return f"{min(samples) * 1000:.2f} / {statistics.median(samples) * 1000:.2f}"

    steps: dict[str, Callable[[], object]] = {}
    for g in graphs:
        name = os.path.basename(g)
        steps[f"{name}: graph → .shader + include"] = lambda g=g: urp_output(compile_graph(loaded[g]))
        steps[f"{name}: load + graph → .shader + include"] = lambda g=g: urp_output(compile_graph(load_graph(g)))
        steps[f"{name}: graph → GLSL, all passes"] = lambda g=g: glsl_programs(compile_graph(loaded[g]))
    if mx_generate is not None:
        steps["MaterialX 1.39: standard_surface → GLSL (one variant)"] = mx_generate
    cpu: dict[str, list[float]] = {k: [] for k in steps}
    wall: dict[str, list[float]] = {k: [] for k in steps}
    for _ in range(repeat):  # interleaved: every step sees the same moments of a shared machine
        for k, fn in steps.items():
            cpu[k].append(timed(fn, time.process_time))
            wall[k].append(timed(fn, time.perf_counter))
    mx_key = next((k for k in steps if k.startswith("MaterialX")), None)
    mx_cpu = min(cpu[mx_key]) if mx_key else None
    print(f"| warm, in one process (min / median of {repeat}) | CPU ms | wall ms | × MaterialX (CPU, min) |")
    print("|---|---|---|---|")
    for k in steps:
        ratio = f"{min(cpu[k]) / mx_cpu:.1f}" if mx_cpu else "—"
        print(f"| {k} | {stats(cpu[k])} | {stats(wall[k])} | {ratio} |")
    if mx_generate is None:
        print("\n(MaterialX is not installed: `pip install -e '.[bench]'` adds the MaterialX row and the ratios.)")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=30, help="warm runs per step (cold: a fifth, at least 3)")
    ap.add_argument("--warm-only", action="store_true", help="skip the fresh-process builds")
    args = ap.parse_args()
    graphs = sorted(glob.glob(os.path.join(ROOT, "graphs", "*.yaml")))
    lit = os.path.join(ROOT, "graphs", "lit.yaml")
    cold_repeat = max(3, args.repeat // 5)
    if args.warm_only:
        warm(graphs, args.repeat)
        return
    print(f"| cold `customlit build` (fresh process, median of {cold_repeat}) | wall | CPU |")
    print("|---|---|---|")
    for what, paths in (("lit.yaml", [lit]), (f"all {len(graphs)} graphs", graphs)):
        for label, w, c in cold_build(paths, cold_repeat):
            print(f"| {what}, {label} | {w:.2f} s | {c:.2f} s |")
    print()
    warm(graphs, args.repeat)


if __name__ == "__main__":
    main()
