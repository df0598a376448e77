"""Benchmark: customlit build wall time (a fresh process, as a user runs it) and per-graph
code generation in-process, warm (library parse/check cached, as in `watch` or tests).

    python bench/codegen.py [--repeat N]

Prints a Markdown table; numbers are medians of N runs on this machine.
"""

from __future__ import annotations

import argparse
import glob
import os
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    graphs = sorted(glob.glob(os.path.join(ROOT, "graphs", "*.yaml")))

    walls = []
    for _ in range(args.repeat):
        with tempfile.TemporaryDirectory() as out:
            t = time.perf_counter()
            subprocess.run([sys.executable, "-m", "customlit", "build", *graphs, "--out", out], check=True,
                           capture_output=True)
            walls.append(time.perf_counter() - t)

    from customlit.graph.loader import load_graph
    from customlit.targets.compile import compile_graph
    from customlit.targets.glsl import glsl_programs
    from customlit.targets.urp import urp_output

    for g in graphs:  # warm the caches
        urp_output(compile_graph(load_graph(g)))
    print(f"| step | median of {args.repeat} |")
    print("|---|---|")
    print(f"| `customlit build` all {len(graphs)} graphs (fresh process) | {statistics.median(walls) * 1000:.0f} ms |")
    for g in graphs:
        urp_t, glsl_t = [], []
        for _ in range(args.repeat):
            t = time.perf_counter()
            cg = compile_graph(load_graph(g))
            urp_output(cg)
            urp_t.append(time.perf_counter() - t)
            t = time.perf_counter()
            glsl_programs(compile_graph(load_graph(g)))
            glsl_t.append(time.perf_counter() - t)
        name = os.path.basename(g)
        print(f"| {name}: graph -> .shader + include (warm) | {statistics.median(urp_t) * 1000:.0f} ms |")
        print(f"| {name}: graph -> GLSL, all passes (warm) | {statistics.median(glsl_t) * 1000:.0f} ms |")


if __name__ == "__main__":
    main()
