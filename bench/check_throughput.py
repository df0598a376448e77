"""Benchmark: `customlit check` wall time per variant against one bare glslangValidator run.

    python bench/check_throughput.py [GRAPH...] [--repeat N] [--before-src DIR] [--dask]

Times, in one run on this machine:
* a bare ``glslangValidator`` on a trivial fragment shader (median of ``--repeat``), the unit;
* ``customlit check`` (pairwise, both languages) of the graphs (default: every sample graph) in
  a fresh process: cold (an empty result cache) and warm (the cache the cold run left);
* with ``--before-src``, the same check from another checkout's ``src`` (e.g. a worktree of the
  commit before the change: ``git worktree add /tmp/base <commit>``), which has no result cache;
* with ``--dask``, a ``distributed.LocalCluster``'s overhead per task (no-op tasks).
Prints each as seconds per variant and as a ratio to the bare glslang run, and the distinct
programs per variant of each graph.
"""

from __future__ import annotations

import argparse
import glob
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
_PROGRAMS = re.compile(r"(\d+) distinct programs for (\d+) variants: (\d+) compiled, (\d+) from the cache")
_SUMMARY = re.compile(r"(\d+) variants compiled, (\d+) failed")


def bare_glslang(repeat: int) -> float:
    from customlit.tools import locate, tool_env

    exe = locate("glslangValidator")[0]
    env = tool_env("glslangValidator")
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "t.frag")
        with open(path, "w") as f:
            f.write("#version 330 core\nout vec4 c;\nvoid main() { c = vec4(1.0); }\n")
        times = []
        for _ in range(repeat):
            t = time.perf_counter()
            subprocess.run([exe, path], check=True, capture_output=True, env=env)
            times.append(time.perf_counter() - t)
    return statistics.median(times)


def run_check(graphs: list[str], cache: str | None, src: str | None = None) -> tuple[float, str]:
    env = dict(os.environ)
    if cache is not None:
        env["CUSTOMLIT_CACHE_DIR"] = cache
    if src is not None:
        env["PYTHONPATH"] = os.pathsep.join([src, env.get("PYTHONPATH", "")])
    t = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "customlit", "check", *graphs], capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t
    if r.returncode not in (0, 1):
        raise SystemExit(f"check failed to run:\n{r.stderr}")
    return wall, r.stdout


def variants_of(out: str) -> int:
    return int(_SUMMARY.search(out).group(1))


def dask_overhead(tasks: int = 400) -> float:
    """Seconds of scheduler overhead per task: no-op tasks on a two-process LocalCluster."""
    from distributed import Client, LocalCluster

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=40) as cluster, Client(cluster) as client:
        client.gather(client.map(int, range(20), pure=False))  # warm the workers
        t = time.perf_counter()
        client.gather(client.map(int, range(tasks), pure=False))
        return (time.perf_counter() - t) / tasks


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("graphs", nargs="*")
    ap.add_argument("--repeat", type=int, default=9)
    ap.add_argument("--before-src", metavar="DIR", help="another checkout's src/ to time as the baseline")
    ap.add_argument("--dask", action="store_true", help="also time a LocalCluster's overhead per task")
    args = ap.parse_args()
    graphs = args.graphs or sorted(glob.glob(os.path.join(ROOT, "graphs", "*.yaml")))
    unit = bare_glslang(args.repeat)
    rows = []
    with tempfile.TemporaryDirectory() as cache:
        if args.before_src:
            wall, out = run_check(graphs, os.path.join(cache, "before"), args.before_src)
            rows.append(("before (the --before-src checkout)", wall, variants_of(out)))
        wall, cold = run_check(graphs, os.path.join(cache, "now"))
        rows.append(("cold (empty result cache)", wall, variants_of(cold)))
        wall, warm = run_check(graphs, os.path.join(cache, "now"))
        rows.append(("warm (the cold run's cache)", wall, variants_of(warm)))
        per_graph = []
        for g in graphs:
            _wall, out = run_check([g], os.path.join(cache, "now"))
            m = _PROGRAMS.search(out)
            if m:
                per_graph.append((os.path.basename(g), int(m.group(1)), int(m.group(2))))
    print(f"bare glslangValidator, trivial shader: {unit * 1000:.1f} ms (median of {args.repeat})")
    print("| customlit check, pairwise, both languages | variants | wall | per variant | ratio to bare glslang |")
    print("|---|---|---|---|---|")
    for name, wall, n in rows:
        print(f"| {name} | {n} | {wall:.1f} s | {wall / n * 1000:.1f} ms | {wall / n / unit:.2f}x |")
    print()
    print("| graph | variants | distinct programs | per variant |")
    print("|---|---|---|---|")
    for name, distinct, n in per_graph:
        print(f"| {name} | {n} | {distinct} | {distinct / n:.2f} |")
    if args.dask:
        print(f"\nDask LocalCluster overhead: {dask_overhead() * 1000:.2f} ms per task")


if __name__ == "__main__":
    main()
