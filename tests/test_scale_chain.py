"""Long chains of nodes (issue 22, item 4): a 10,000-node chain builds and checks, the GLSL the
driver gets keeps its chains of single-use temporaries short (emit/graft_depth.py: Mesa's
compiler re-nests them into one expression and overflowed its stack on this graph), and a cut
chain still computes what the uncut one does."""

from __future__ import annotations

import re

import numpy as np

from customlit.api import check
from customlit.bench.scale import chain_graph
from customlit.compile.pipeline import compile_graph
from customlit.emit.glsl import GLSL
from customlit.emit.graft_depth import MAX_GRAFT_DEPTH, bounded
from customlit.emit.printer import Printer
from customlit.graph.loader import load_graph, load_graph_text
from customlit.render.surface_probe import surface_probe
from customlit.targets.glsl import glsl_programs

_DECL = re.compile(r"^\s*(?:float|vec[234]|int|uint|bool) (\w+) = (.*);$")
_ASSIGN = re.compile(r"^\s*(\w+)\.\w+ = (.*);$")
_WORD = re.compile(r"\b[A-Za-z_]\w*\b")


def longest_single_use_chain(source: str) -> int:
    """The most statements, read from the program text alone, that a driver pasting every
    temporary read exactly once into its reader would nest into one expression."""
    reads: dict[str, int] = {}
    for word in _WORD.findall(source):
        reads[word] = reads.get(word, 0) + 1
    links: dict[str, int] = {}
    best = 0
    for line in source.splitlines():
        m = _DECL.match(line)
        if m is None:
            continue
        name, rhs = m.groups()
        inner = [links[w] for w in _WORD.findall(rhs) if w in links and reads[w] == 2]  # declared + read once
        links[name] = 1 + max(inner, default=0)
        best = max(best, links[name])
    return best


def test_a_10000_node_chain_builds_and_checks_with_bounded_nesting(tmp_path, monkeypatch):
    monkeypatch.setenv("CUSTOMLIT_CACHE_DIR", str(tmp_path / "cache"))  # a saved verdict would skip the link
    path = tmp_path / "chain.yaml"
    path.write_text(chain_graph(10_000))
    cg = compile_graph(load_graph(str(path)), "urp17")
    fragment = glsl_programs(cg, only="ForwardLit")["ForwardLit"].fragment
    assert "n9999" in fragment
    assert longest_single_use_chain(fragment) <= MAX_GRAFT_DEPTH
    result = check(str(path), variants="default", language="glsl")
    assert result.ok, [r for r in result.results if not r.ok]
    assert len(result.results) >= 1


def test_the_uncut_chain_is_what_the_measure_sees():
    """The text measure above is not vacuous: before the cut the same chain nests end to end."""
    cg = compile_graph(load_graph_text(chain_graph(600), "<chain>"), "urp17")
    fn = cg.passes["ForwardLit"].function
    uncut = "\n".join(Printer(GLSL()).item(fn))
    cut = "\n".join(Printer(GLSL()).item(bounded(fn)))
    assert longest_single_use_chain(uncut) >= 599
    assert longest_single_use_chain(cut) <= MAX_GRAFT_DEPTH // 2
    assert "_unnest" in cut and "_unnest" not in uncut


def test_a_short_chain_is_printed_as_before():
    cg = compile_graph(load_graph_text(chain_graph(40), "<chain>"), "urp17")
    fn = cg.passes["ForwardLit"].function
    assert bounded(fn) is fn


def test_a_cut_chain_computes_what_the_recurrence_does(tmp_path):
    n = 700  # cut ten times
    path = tmp_path / "chain700.yaml"
    path.write_text(chain_graph(n).replace("lighting: {model: lit}", "lighting: {model: unlit}")
                    .replace("  Smoothness: n699", '  BaseColor: "float3(n699, 0.0, 0.0)"'))
    rng = np.random.default_rng(3)
    uv = rng.uniform(-1.0, 1.0, (512, 2)).astype(np.float32)
    got = surface_probe(str(path), {"uv0": uv})[:, 0]
    want = uv[:, 0].astype(np.float64)
    for _ in range(1, n):
        want = want * 0.5 + uv[:, 1]
    np.testing.assert_allclose(got, want, rtol=1e-5, atol=1e-6)
    assert "_unnest" in open_fragment(path)


def open_fragment(path) -> str:
    cg = compile_graph(load_graph(str(path)), "urp17")
    return glsl_programs(cg, only="ForwardLit")["ForwardLit"].fragment



def test_a_cut_chain_of_4_vectors_computes_what_the_recurrence_does(tmp_path):
    n = 500
    nodes = ['  n0: {type: Expression, expr: "float4(uv0, uv0.y, uv0.x)"}']
    nodes += [f'  n{i}: {{type: Expression, expr: "n{i - 1} * 0.5 + float4(uv0.y, uv0.x, uv0.x, uv0.y)"}}'
              for i in range(1, n)]
    path = tmp_path / "chain4.yaml"
    path.write_text("customlit: 1\nshader: CustomLit/Chain4\nlighting: {model: unlit}\nnodes:\n"
                    + "\n".join(nodes) + f'\ninputs:\n  BaseColor: "n{n - 1}.yzw"\n')
    fragment = open_fragment(path)
    assert "_unnest" in fragment and longest_single_use_chain(fragment) <= MAX_GRAFT_DEPTH
    rng = np.random.default_rng(5)
    uv = rng.uniform(-1.0, 1.0, (512, 2)).astype(np.float32)
    got = surface_probe(str(path), {"uv0": uv})
    u, v = uv[:, 0].astype(np.float64), uv[:, 1].astype(np.float64)
    want = np.stack([u, v, v, u], 1)
    for _ in range(1, n):
        want = want * 0.5 + np.stack([v, u, u, v], 1)
    np.testing.assert_allclose(got, want[:, 1:], rtol=1e-5, atol=1e-6)
