"""Scale: codegen and check time against graph size (generated graphs of N nodes, each reading
the one before, so every node reaches the output) and check time against the variant count
(graphs declaring k boolean keywords). The fitted slope is the exponent of a least-squares fit
of log time on log size: 1.0 is linear."""

from __future__ import annotations

import math
import os
import tempfile
import time

import numpy as np

from customlit.api import check
from customlit.bench.progress import steps
from customlit.bench.throughput import without_disk_cache
from customlit.compile.pipeline import compile_graph
from customlit.graph.loader import load_graph_text
from customlit.measure.variants import PROFILE
from customlit.targets.urp import urp_output

SIZES, QUICK_SIZES = (10, 100, 1000, 10000), (10, 30)
KEYWORDS, QUICK_KEYWORDS = (0, 1, 2, 3, 4, 5, 6), (0, 1)
#: Runs of each variant-count point, the best kept.
VARIANT_REPEATS = 3


def chain_graph(n: int, keywords: int = 0) -> str:
    """A lit graph of ``n`` Expression nodes, each reading the previous one, into Smoothness; with
    ``keywords`` fragment shader_feature keywords, each read by a Keyword node on the chain (each
    doubles the variants ``check --variants keywords`` compiles)."""
    lines = ["customlit: 1", "shader: CustomLit/ScaleBench", "lighting: {model: lit}"]
    if keywords:
        lines.append("keywords:")
        lines += [f"  _BENCH_K{i}: {{kind: shader_feature, scope: local, stage: fragment, default: off}}"
                  for i in range(keywords)]
    lines += ["nodes:", '  n0: {type: Expression, expr: "uv0.x"}']
    lines += [f'  n{i}: {{type: Expression, expr: "n{i - 1} * 0.5 + uv0.y"}}' for i in range(1, n)]
    last = f"n{n - 1}"
    for i in range(keywords):
        lines.append(f'  k{i}: {{type: Keyword, keyword: _BENCH_K{i}, On: "{last} * 0.5", Off: {last}}}')
        last = f"k{i}"
    lines += ["inputs:", f"  Smoothness: {last}"]
    return "\n".join(lines) + "\n"


def slope(xs: list[float], ys: list[float]) -> float | None:
    """The log-log least-squares slope, None with fewer than two distinct positive points."""
    pts = [(math.log(x), math.log(y)) for x, y in zip(xs, ys, strict=True) if x > 0 and y > 0]
    if len({p[0] for p in pts}) < 2:
        return None
    a = np.array(pts)
    return float(np.polyfit(a[:, 0], a[:, 1], 1)[0])


def codegen_seconds(text: str, repeat: int = 2) -> float:
    """CPU seconds of load + compile + URP emit, best of ``repeat`` (the library caches warm)."""
    best = math.inf
    for _ in range(repeat):
        t = time.process_time()
        urp_output(compile_graph(load_graph_text(text, "<scale-bench>"), PROFILE))
        best = min(best, time.process_time() - t)
    return best


def check_seconds(text: str, variants: str, folder: str) -> tuple[float, int]:
    """Wall seconds of an uncached ``check`` (GLSL) of the graph and how many variants it compiled."""
    path = os.path.join(folder, "scale.yaml")
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    with without_disk_cache():
        t = time.perf_counter()
        result = check(path, variants=variants, language="glsl")
        return time.perf_counter() - t, len(result.results)


def graph_size(quick: bool, quiet: bool = False) -> dict:
    """Codegen and ``check`` (its default variant per pass) of chain graphs of each size."""
    sizes = QUICK_SIZES if quick else SIZES
    codegen_s, check_s = [], []
    with tempfile.TemporaryDirectory(prefix="customlit-bench-") as tmp:
        codegen_seconds(chain_graph(2))  # warm the library caches
        for n in steps(sizes, "scale: graph size", quiet=quiet):
            text = chain_graph(n)
            codegen_s.append(codegen_seconds(text))
            # One variant per pass: this measures size, not variants.
            check_s.append(check_seconds(text, "default", tmp)[0])
    return {"nodes": list(sizes), "codegen_s": codegen_s, "check_s": check_s,
            "codegen_slope": slope(list(sizes), codegen_s), "check_slope": slope(list(sizes), check_s)}


def variant_count(quick: bool, quiet: bool = False) -> dict:
    """``check --variants keywords`` of a 10-node chain reading 0, 1, ... keywords: the best of
    :data:`VARIANT_REPEATS` runs each (a run of a few variants lasts a fraction of a second, so
    one busy moment of a shared machine would otherwise set its point), after one check that
    starts the glslang workers and the GL context."""
    counts, check_s = [], []
    with tempfile.TemporaryDirectory(prefix="customlit-bench-") as tmp:
        check_seconds(chain_graph(10), "default", tmp)
        for k in steps(QUICK_KEYWORDS if quick else KEYWORDS, "scale: variants", quiet=quiet):
            runs = [check_seconds(chain_graph(10, k), "keywords", tmp) for _ in range(1 if quick else VARIANT_REPEATS)]
            counts.append(runs[0][1])
            check_s.append(min(seconds for seconds, _n in runs))
    return {"variants": counts, "check_s": check_s, "check_slope": slope(counts, check_s)}
