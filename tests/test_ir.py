"""IR passes: constant folding, CSE, dead-node elimination, stable naming."""

from __future__ import annotations

from golden import assert_golden

from customlit.compile.pipeline import compile_graph
from customlit.emit.hlsl import HLSL
from customlit.emit.printer import Printer
from customlit.graph.loader import load_graph_text

BASE = """\
customlit: 1
shader: CustomLit/IR
lighting: {model: lit}
properties:
  _Color: {type: color, default: [1, 1, 1, 1]}
  _Tex: {type: texture2d, default: white}
nodes:
%s
inputs:
%s
"""


def surface(nodes: str, inputs: str, pass_name: str = "ForwardLit") -> str:
    cg = compile_graph(load_graph_text(BASE % (nodes, inputs), "ir.yaml"))
    return "\n".join(Printer(HLSL()).item(cg.passes[pass_name].function))


def test_constant_folding():
    text = surface("  k: {type: Multiply, A: 2.0, B: [0.25, 0.5, 1.0]}\n  s: {type: Saturate, In: \"k * 3.0 - 1.0\"}",
                   "  BaseColor: s\n  Smoothness: \"saturate(0.25 + 0.5)\"")
    assert "float3 k" not in text and "float3 s" not in text  # folded away entirely
    assert_golden("ir/constant_folding.hlsl", text)  # BaseColor float3(0.5, 1.0, 1.0), Smoothness 0.75


def test_identities_fold():
    text = surface("  a: {type: Multiply, A: _Color.rgb, B: 1.0}\n  b: {type: Add, A: a, B: 0.0}", "  BaseColor: b")
    assert "surface.BaseColor = _Color.rgb;" in text


def test_common_subexpressions_merge():
    text = surface("  t1: {type: SampleTexture2D, texture: _Tex}\n"
                   "  x: {type: Normalize, In: \"t1.rgb * _Color.rgb\"}\n"
                   "  y: {type: Normalize, In: \"t1.rgb * _Color.rgb\"}",
                   "  BaseColor: x\n  Emission: y")
    assert text.count("normalize(") == 1
    assert_golden("ir/common_subexpressions.hlsl", text)  # Emission reads x, y's twin


def test_dead_nodes_are_not_emitted():
    text = surface("  used: {type: SampleTexture2D, texture: _Tex}\n  unused: {type: Fresnel, Power: 5.0}",
                   "  BaseColor: used.rgb")
    assert "unused" not in text and "pow(" not in text
    # Builtins only the dead node needed are gone too.
    assert "viewDirWS" not in text


def test_passes_keep_only_the_ports_they_read():
    nodes = "  t: {type: SampleTexture2D, texture: _Tex}\n  n: {type: UnpackNormal, In: t.RGBA}"
    inputs = "  BaseColor: t.rgb\n  NormalTS: n"
    shadow = surface(nodes, inputs, "ShadowCaster")
    assert "SAMPLE_TEXTURE2D" not in shadow  # no alpha clip: the caster needs no surface at all
    normals = surface(nodes, inputs, "DepthNormals")
    assert "UnpackNormal" in normals and "surface.BaseColor = float3(0.5, 0.5, 0.5);" in normals


def test_names_come_from_node_ids():
    text = surface("  albedo: {type: SampleTexture2D, texture: _Tex}\n"
                   "  tint: {type: Multiply, A: albedo.rgb, B: _Color.rgb}",
                   "  BaseColor: tint")
    assert_golden("ir/names_from_node_ids.hlsl", text)


def test_dynamic_vectors_take_the_smallest_size():
    text = surface("  m: {type: Multiply, A: _Color, B: \"float3(1, 2, 3)\"}", "  BaseColor: m")
    assert_golden("ir/dynamic_vector_size.hlsl", text)  # float3 m = _Color.xyz * float3(...)
