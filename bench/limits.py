"""Benchmark: load and build time against graph size, and the time to refuse what is too big.

    python bench/limits.py [--sizes 1000 3000 10000]

Graphs of N nodes in two shapes: N unused Expression nodes (every node is checked, then dropped)
and a chain of N nodes each reading the previous one (every node reaches the output). Times are
process CPU seconds (less noisy than wall time on a shared machine), best of two. The slope is
the exponent of a log-log fit over the sizes: 1.0 is linear. The refusals are timed end to end
(the CLI in-process): a 10^5-node file, an alias bomb, an expression 10^4 deep.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import math
import os
import sys
import tempfile
import time


def graph_text(n: int, shape: str) -> str:
    lines = ["customlit: 1", "shader: CustomLit/Bench", "lighting: {model: lit}", "nodes:"]
    if shape == "unused":
        lines += [f'  u{i}: {{type: Expression, expr: "uv0.x * {i}.0"}}' for i in range(n)]
    else:
        lines.append('  n0: {type: Expression, expr: "uv0.x"}')
        lines += [f'  n{i}: {{type: Expression, expr: "n{i - 1} * 0.5 + uv0.y"}}' for i in range(1, n)]
        lines += ["inputs:", f"  Smoothness: n{n - 1}"]
    return "\n".join(lines) + "\n"


def time_build(text: str) -> tuple[float, float]:
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph_text
    from customlit.targets.urp import urp_output

    best = (math.inf, math.inf)
    for _ in range(2):
        t0 = time.process_time()
        g = load_graph_text(text, "bench.yaml")
        t1 = time.process_time()
        urp_output(compile_graph(g))
        t2 = time.process_time()
        best = min(best, (t1 - t0, t2 - t1), key=sum)
    return best


def time_refusal(text: str) -> tuple[float, str]:
    from customlit.cli import main

    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "big.yaml")
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
        err = io.StringIO()
        t0 = time.perf_counter()
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            code = main(["build", path, "--out", os.path.join(d, "out")])
        dt = time.perf_counter() - t0
    assert code == 2, err.getvalue()
    return dt, err.getvalue().strip().splitlines()[-1].split("error: ", 1)[1]


def slope(xs: list[int], ys: list[float]) -> float:
    lx, ly = [math.log(x) for x in xs], [math.log(y) for y in ys]
    mx, my = sum(lx) / len(lx), sum(ly) / len(ly)
    return sum((a - mx) * (b - my) for a, b in zip(lx, ly, strict=True)) / sum((a - mx) ** 2 for a in lx)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--sizes", type=int, nargs="+", default=[1000, 3000, 10000])
    args = ap.parse_args()
    time_build(graph_text(10, "chain"))  # warm: the library is parsed and checked once per process
    print("| nodes | shape | load (s) | build (s) | per node (ms) |")
    print("|---|---|---|---|---|")
    totals: dict[str, list[float]] = {"unused": [], "chain": []}
    for shape in ("unused", "chain"):
        for n in args.sizes:
            load, build = time_build(graph_text(n, shape))
            totals[shape].append(load + build)
            print(f"| {n:,} | {shape} | {load:.2f} | {build:.2f} | {(load + build) / n * 1000:.2f} |")
            sys.stdout.flush()
    for shape, ys in totals.items():
        print(f"\nslope ({shape}): {slope(args.sizes, ys):.2f}")
    print("\n| refused input | time (s) | error |")
    print("|---|---|---|")
    bomb = "customlit: 1\nlighting: {model: lit}\na: &a [x, x, x, x, x, x, x, x, x]\n"
    for prev, name in zip("abcdef", "bcdefg", strict=True):
        bomb += f"{name}: &{name} [" + ", ".join([f"*{prev}"] * 9) + "]\n"
    nested = "(" * 10000 + "1.0" + ")" * 10000
    deep = f'customlit: 1\nlighting: {{model: lit}}\ninputs:\n  Smoothness: "{nested}"\n'
    cases = [("10^5 nodes (5.7 MB)", graph_text(100_000, "unused")),
             ("10^4 + 1 nodes, compact", graph_text(10_001, "unused").replace("uv0.x * ", "")),
             ("alias bomb (7 levels of 9)", bomb), ("expression nested 10^4 deep", deep)]
    for label, text in cases:
        dt, msg = time_refusal(text)
        print(f"| {label} | {dt:.2f} | {msg[:90]} |")


if __name__ == "__main__":
    main()
