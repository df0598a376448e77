"""Property-based fuzzing of the whole front end (YAML loader, expression and subset parser, type
checker, IR building, both emitters): every input ends in a build or in a positioned
``CustomLitError``, never in any other exception.

Two sources of inputs: mutations of the bundled graphs (deleted and duplicated lines, swapped
references, truncation, random unicode, deep nesting, huge numbers, NaN/Inf, YAML tags and
aliases) and expressions generated from the subset's grammar. A bounded, derandomised number of
examples runs in CI; ``pytest --fuzz-long`` (or ``CUSTOMLIT_FUZZ=long``) runs many more with fresh
random seeds. Builds that succeed are compiled by glslang and the GL driver (default variant)
in the slower ``test_successful_mutations_compile`` property.
"""

from __future__ import annotations

import os

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import GRAPHS, ROOT
from customlit.errors import CustomLitError

SOURCES = {g.name: g.read_text(encoding="utf-8") for g in GRAPHS}
#: Where the fuzzed text claims to live: beside the bundled graphs, so their texture paths resolve.
FUZZ_PATH = str(ROOT / "graphs" / "fuzz.yaml")
LONG = os.environ.get("CUSTOMLIT_FUZZ") == "long"
#: Examples per property: CI runs a fixed, derandomised set; the long mode explores
#: (CUSTOMLIT_FUZZ_EXAMPLES overrides the count in either mode).
EXAMPLES = int(os.environ.get("CUSTOMLIT_FUZZ_EXAMPLES", 2000 if LONG else 60))

settings.register_profile("ci", max_examples=EXAMPLES, deadline=None, derandomize=True,
                          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
settings.register_profile("long", max_examples=EXAMPLES, deadline=None, derandomize=False,
                          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
FUZZ = settings.get_profile("long" if LONG else "ci")

NASTY_SCALARS = [
    "1e308", "-1e308", "1e-320", "1e39", ".nan", ".inf", "-.inf", "0x7fffffff", "99999999999999999999999",
    "!!python/object:os.system [x]", "!!binary aGVsbG8=", "!!timestamp 2001-12-14", "!!set {a, b}", "&x 1", "*x",
    "[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[1]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]]", "{a: {b: {c: {d: 1}}}",
    "'unterminated", '"\\u0000"', "~", "null", "yes", "no", "on", "''", "\"\"", "-", "? x", "|", ">",
    "\"uv0.x +\"", "\"(((uv0.x)\"", "\"float3(1,2)\"", "\"_BaseColor.rgbaz\"", "\"rim.Nope\"", "\"1/0\"",
    "\"sqrt(-1.0)\"", "\"-(-(-(-uv0.x)))\"", "\"normalize(float3(0,0,0))\"",
]


@st.composite
def mutated_graph(draw) -> str:
    """One bundled graph with one to three mutations."""
    text = SOURCES[draw(st.sampled_from(sorted(SOURCES)))]
    for _ in range(draw(st.integers(1, 3))):
        lines = text.splitlines()
        kind = draw(st.sampled_from(["delete", "duplicate", "swap", "truncate", "unicode", "scalar", "rename",
                                     "indent", "nest"]))
        i = draw(st.integers(0, max(len(lines) - 1, 0)))
        if kind == "delete" and lines:
            del lines[i]
        elif kind == "duplicate" and lines:
            lines.insert(i, lines[i])
        elif kind == "swap" and len(lines) > 1:
            j = draw(st.integers(0, len(lines) - 1))
            lines[i], lines[j] = lines[j], lines[i]
        elif kind == "truncate":
            text = text[: draw(st.integers(0, len(text)))]
            continue
        elif kind == "unicode" and lines:
            s = draw(st.text(min_size=1, max_size=6))
            k = draw(st.integers(0, len(lines[i])))
            lines[i] = lines[i][:k] + s + lines[i][k:]
        elif kind == "scalar" and lines and ":" in lines[i]:
            head = lines[i][: lines[i].rindex(":") + 1]
            lines[i] = head + " " + draw(st.sampled_from(NASTY_SCALARS))
        elif kind == "rename" and lines:
            words = [w for w in text.replace(".", " ").replace(":", " ").split() if w.isidentifier()]
            if words:
                a, b = draw(st.sampled_from(words)), draw(st.sampled_from(words))
                lines[i] = lines[i].replace(a, b)
        elif kind == "indent" and lines:
            lines[i] = " " * draw(st.integers(0, 5)) + lines[i].lstrip()
        elif kind == "nest" and lines and ":" in lines[i]:
            depth = draw(st.integers(1, 60))
            head = lines[i][: lines[i].index(":") + 1]
            lines[i] = head + " " + "[" * depth + "1" + "]" * depth
        text = "\n".join(lines) + "\n"
    return text


# ---- Expressions from the subset's grammar ------------------------------------------------

NAMES = ["uv0", "uv1", "normalWS", "viewDirWS", "positionWS", "vertexColor", "time", "_BaseColor", "_Smoothness",
         "_Tex", "sampler_Tex", "tex", "tex.rgb", "tex.a", "nope", "IN", "surface", "true", "false"]
CALLS = ["saturate", "normalize", "dot", "cross", "lerp", "pow", "abs", "frac", "floor", "sqrt", "rsqrt", "max",
         "min", "clamp", "length", "step", "smoothstep", "sin", "exp2", "mul", "SAMPLE_TEXTURE2D", "fmod",
         "float2", "float3", "float4", "half3", "int", "float3x3", "nosuch"]
SWIZZLES = ["x", "xy", "rgb", "zyx", "w", "xxxx", "q", "rgba", "xyzw"]


def _expressions():
    leaf = st.one_of(st.sampled_from(NAMES), st.floats(allow_nan=False, allow_infinity=False, width=32).map(repr),
                     st.integers(-10**12, 10**12).map(str), st.sampled_from(["0.5", "1e38", "1e-45", "-0.0", "3u"]))

    def extend(inner):
        return st.one_of(
            st.tuples(inner, st.sampled_from(["+", "-", "*", "/", "%", "<", ">", "==", "&&", "||", "&", "^"]), inner)
            .map(lambda t: f"({t[0]} {t[1]} {t[2]})"),
            st.tuples(st.sampled_from(["-", "!", "~"]), inner).map(lambda t: f"{t[0]}{t[1]}"),
            st.tuples(st.sampled_from(CALLS), st.lists(inner, max_size=4)).map(lambda t: f"{t[0]}({', '.join(t[1])})"),
            st.tuples(inner, st.sampled_from(SWIZZLES)).map(lambda t: f"({t[0]}).{t[1]}"),
            st.tuples(inner, inner, inner).map(lambda t: f"({t[0]} ? {t[1]} : {t[2]})"),
            st.tuples(inner, inner).map(lambda t: f"{t[0]}[{t[1]}]"),
        )

    return st.recursive(leaf, extend, max_leaves=12)


EXPR_GRAPH = """\
customlit: 1
shader: CustomLit/Fuzz
lighting: {{model: lit}}
properties:
  _BaseColor: {{type: color, default: [1, 1, 1, 1]}}
  _Smoothness: {{type: float, default: 0.5}}
  _Tex: {{type: texture2d}}
nodes:
  tex: {{type: SampleTexture2D, texture: _Tex}}
  cf:
    type: CustomFunction
    inputs: {{X: {{type: float3, value: tex.rgb}}}}
    outputs: {{Out: float3}}
    body: |
      float3 a = X;
      {stmt}
      Out = a;
inputs:
  BaseColor: "{expr}"
  Emission: cf
"""


@st.composite
def expression_graph(draw) -> str:
    expr = draw(_expressions())
    target = draw(st.sampled_from(["a", "a.x", "a.yz", "X"]))
    stmt = draw(st.sampled_from([
        f"a = {expr};", f"a += {expr};", f"if ({expr}) {{ a = 0.0; }}", f"float3 b = {expr}; a = b;",
        f"for (int i = 0; i < 3; i++) {{ {target} = {expr}; }}", f"{target} = {expr};",
    ]))
    return EXPR_GRAPH.format(expr=expr.replace('"', "'"), stmt=stmt)


def _build(text: str):
    """Everything a build does, in memory; returns the compiled graph or None after a clean error."""
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph_text
    from customlit.targets.glsl import glsl_programs
    from customlit.targets.urp import urp_output

    try:
        cg = compile_graph(load_graph_text(text, FUZZ_PATH))
        urp_output(cg)
        glsl_programs(cg)
    except CustomLitError as exc:
        assert exc.pos is not None, exc.format()
        assert exc.pos.file == FUZZ_PATH, exc.format()
        return None
    return cg


@FUZZ
@given(mutated_graph())
def test_mutated_graphs_build_or_fail_with_a_position(text):
    _build(text)


@FUZZ
@given(expression_graph())
def test_grammar_expressions_build_or_fail_with_a_position(text):
    _build(text)


@settings(FUZZ, max_examples=max(EXAMPLES // 6, 8))
@given(st.one_of(mutated_graph(), expression_graph()))
def test_successful_mutations_compile(text):
    """What builds must compile: glslang on both languages and the GL driver, default variant."""
    from customlit.check import check_graph

    cg = _build(text)
    if cg is None:
        return
    n, failures = check_graph(cg, "default")
    assert n > 0
    assert not failures, "\n".join(f.format("fuzz.yaml") for f in failures)


@pytest.mark.parametrize("name", sorted(SOURCES))
def test_unmutated_sources_build(name):
    assert _build(SOURCES[name]) is not None
