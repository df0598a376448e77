"""Benchmark: `customlit check` wall time per variant against one bare glslangValidator run.

    python bench/check_throughput.py [GRAPH...] [--repeat N] [--rounds N] [--before-src DIR] [--dask]

Times, in one run on this machine:
* a bare ``glslangValidator`` on a trivial fragment shader (median of ``--repeat``, before and
  after the checks: the machine's speed drifts), the unit;
* ``customlit check`` (pairwise, both languages) of the graphs (default: every sample graph) in
  a fresh process: a first run with nothing cached, cold (an empty result cache, the compiler's
  parsed library cached as any earlier run leaves it) and warm (the cache the cold run left),
  each as wall time and as CPU time (the check and its glslang workers);
* with ``--before-src``, the same check from another checkout's ``src`` (e.g. a worktree of the
  commit before the change: ``git worktree add /tmp/base <commit>``), cold as well;
* with ``--dask``, a ``distributed.LocalCluster``'s overhead per task (no-op tasks).
Prints each as seconds per variant and as a ratio to the bare glslang run of its round (medians
over ``--rounds``, with the spread), and the distinct programs per variant of each graph.
"""

from __future__ import annotations

import argparse
import glob
import os
import re
import resource
import shutil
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


def run_check(graphs: list[str], cache: str | None, src: str | None = None,
              args: tuple[str, ...] = ()) -> tuple[float, str, float]:
    """(wall seconds, stdout, CPU seconds of the check and its workers)."""
    env = dict(os.environ)
    if cache is not None:
        env["CUSTOMLIT_CACHE_DIR"] = cache
    if src is not None:
        env["PYTHONPATH"] = os.pathsep.join([src, env.get("PYTHONPATH", "")])
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    r = subprocess.run([sys.executable, "-m", "customlit", "check", *args, *graphs], capture_output=True, text=True,
                       env=env)
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if r.returncode not in (0, 1):
        raise SystemExit(f"check failed to run:\n{r.stderr}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, r.stdout, cpu


def primed(graphs: list[str], cache: str, src: str | None = None) -> str:
    """``cache`` as any earlier run leaves the compiler's own caches (the parsed library, the
    templates), without a check result: one default-variant GLSL check, its results deleted."""
    run_check(graphs, cache, src, ("--variants", "default", "--language", "glsl"))
    shutil.rmtree(os.path.join(cache, "check"), ignore_errors=True)
    return cache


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


def one_round(graphs: list[str], cache: str, repeat: int, before_src: str | None) -> tuple[dict, float]:
    """Every kind of check once, in fresh cache folders under ``cache``: kind -> (wall, variants,
    CPU); and the unit, a bare glslangValidator's time, measured before and after (their mean)."""
    unit = bare_glslang(repeat)
    out: dict[str, tuple[float, int, float]] = {}
    if before_src:
        wall, text, cpu = run_check(graphs, primed(graphs, os.path.join(cache, "before"), before_src), before_src)
        out["before"] = (wall, variants_of(text), cpu)
    wall, text, cpu = run_check(graphs, os.path.join(cache, "first"))
    out["first"] = (wall, variants_of(text), cpu)
    now = primed(graphs, os.path.join(cache, "now"))
    wall, text, cpu = run_check(graphs, now)
    out["cold"] = (wall, variants_of(text), cpu)
    wall, text, cpu = run_check(graphs, now)
    out["warm"] = (wall, variants_of(text), cpu)
    return out, (unit + bare_glslang(repeat)) / 2


KINDS = {"before": "before (the --before-src checkout), empty result cache",
         "first": "first run on a machine (nothing cached)",
         "cold": "cold: empty result cache (the parsed library cached)",
         "warm": "warm: the cold run's result cache"}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("graphs", nargs="*")
    ap.add_argument("--repeat", type=int, default=9, help="bare glslangValidator runs per measurement of the unit")
    ap.add_argument("--rounds", type=int, default=1,
                    help="rounds of every check, each with its own unit (the machine's speed drifts); medians")
    ap.add_argument("--before-src", metavar="DIR", help="another checkout's src/ to time as the baseline")
    ap.add_argument("--dask", action="store_true", help="also time a LocalCluster's overhead per task")
    args = ap.parse_args()
    graphs = args.graphs or sorted(glob.glob(os.path.join(ROOT, "graphs", "*.yaml")))
    rounds = []
    with tempfile.TemporaryDirectory() as cache:
        for r in range(args.rounds):
            rounds.append(one_round(graphs, os.path.join(cache, str(r)), args.repeat, args.before_src))
            print(f"round {r + 1} of {args.rounds}: unit {rounds[-1][1] * 1000:.1f} ms", file=sys.stderr)
        now = os.path.join(cache, "0", "now")
        per_graph = []
        for g in graphs:
            _wall, out, _cpu = run_check([g], now)
            m = _PROGRAMS.search(out)
            if m:
                per_graph.append((os.path.basename(g), int(m.group(1)), int(m.group(2))))
    units = [u for _kinds, u in rounds]
    print(f"bare glslangValidator, trivial shader: {statistics.median(units) * 1000:.1f} ms "
          f"({min(units) * 1000:.1f}-{max(units) * 1000:.1f}; median of {args.repeat} before and after each round)")
    print(f"| customlit check, pairwise, both languages ({args.rounds} rounds: medians, min-max) | variants | wall "
          "| per variant | ratio to bare glslang (the round's) | CPU per variant |")
    print("|---|---|---|---|---|---|")
    for kind, name in KINDS.items():
        if kind not in rounds[0][0]:
            continue
        walls = [k[kind][0] for k, _u in rounds]
        n = rounds[0][0][kind][1]
        ratios = [k[kind][0] / n / u for k, u in rounds]
        cpus = [k[kind][2] / n * 1000 for k, _u in rounds]
        spread = f" ({min(ratios):.2f}-{max(ratios):.2f})" if len(rounds) > 1 else ""
        print(f"| {name} | {n} | {statistics.median(walls):.1f} s | {statistics.median(walls) / n * 1000:.1f} ms "
              f"| {statistics.median(ratios):.2f}x{spread} | {statistics.median(cpus):.1f} ms |")
    print()
    print("| graph | variants | distinct programs | per variant |")
    print("|---|---|---|---|")
    for name, distinct, n in per_graph:
        print(f"| {name} | {n} | {distinct} | {distinct / n:.2f} |")
    if args.dask:
        print(f"\nDask LocalCluster overhead: {dask_overhead() * 1000:.2f} ms per task")


if __name__ == "__main__":
    main()
