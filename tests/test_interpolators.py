"""Custom interpolators (issue 23 item 6): a value the vertex stage computes reaches the fragment
stage as computed, in the GLSL preview and in the shipped HLSL; each pass carries only what its
surface reads, packed into float4 slots after its own; errors are positioned."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import ROOT

#: Both interpolators are linear in the world position, so perspective-correct interpolation over
#: a planar triangle gives exactly their value at the pixel's own position: what the numpy
#: reference computes from the position the preview writes beside each pixel.
LINEAR = """
customlit: 1
shader: CustomLit/Interp
lighting: {model: unlit}
interpolators:
  wave: {type: float3, value: "positionWS * 0.25 + 0.5"}
  height: {type: float, value: "positionWS.y * 2.0 - 1.0"}
nodes:
  w: {type: CustomInterpolator, name: wave}
  h: {type: CustomInterpolator, name: height}
inputs:
  BaseColor: "w * h"
"""
SIZE = (64, 64)


def _reference(position: np.ndarray) -> np.ndarray:
    p = position.astype(np.float64)
    return (p * 0.25 + 0.5) * (p[:, 1:2] * 2.0 - 1.0)


def test_the_fragment_reads_what_the_vertex_stage_computed_in_glsl(write):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.render.preview import Renderer
    from customlit.render.scene_yaml import load_scene

    cg = compile_graph(load_graph(str(write("interp.yaml", LINEAR))))
    renderer = Renderer(load_scene(ROOT / "scenes" / "sphere.yaml"), SIZE)
    value, position = renderer.render_debug(cg, frozenset(), "base_color")
    covered = position[..., 3] > 0
    assert covered.sum() > 1000
    got = value[covered][:, :3]
    want = _reference(position[covered][:, :3])
    assert np.abs(got - want).max() < 2e-5  # float32 interpolation and position round-off
    assert got.std() > 0.1  # not a constant


def test_the_shipped_hlsl_passes_the_same_values(write):
    from customlit.compile.pipeline import compile_graph
    from customlit.render.hlsl_exec import compare_frames, spirv_cross
    from customlit.render.preview import Renderer
    from customlit.render.scene_yaml import load_scene

    if spirv_cross() is None:
        pytest.skip("spirv-cross is not installed")
    from customlit.graph.loader import load_graph

    cg = compile_graph(load_graph(str(write("interp.yaml", LINEAR))))
    scene = load_scene(ROOT / "scenes" / "sphere.yaml")
    glsl, hlsl = (Renderer(scene, SIZE, lang).render(cg, frozenset()).hdr for lang in ("glsl", "hlsl"))
    max_rel, _same, differing = compare_frames(glsl, hlsl)
    assert differing == 0 and max_rel < 1e-5
    assert glsl.std() > 0.1


def test_first_fit_decreasing_packing_whatever_the_declaration_order():
    from customlit.compile.interpolators import pack
    from customlit.lang.types import Ty

    f = lambda n: Ty("float", n) if n else Ty("float")  # noqa: E731
    declared = [("a", f(3)), ("b", f(2)), ("c", f(0)), ("d", f(2)), ("e", f(4)), ("unread", f(4))]
    packed = {p.name: (p.slot, p.mask) for p in pack(declared, {"a", "b", "c", "d", "e"})}
    # widest first (e, a, then b and d by name, then c), each into the first slot with room
    assert packed == {"e": (0, "xyzw"), "a": (1, "xyz"), "b": (2, "xy"), "d": (2, "zw"), "c": (1, "w")}
    assert {p.name: (p.slot, p.mask) for p in pack(declared[::-1], {"a", "b", "c", "d", "e"})} == packed


def test_a_pass_carries_only_the_interpolators_its_surface_reads(write):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.targets.urp import pass_body

    text = LINEAR.replace('BaseColor: "w * h"', 'BaseColor: "w * h * uv0.x"')
    cg = compile_graph(load_graph(str(write("interp.yaml", text))))
    bodies = {name: pass_body(cg, ps.spec) for name, ps in cg.passes.items()}
    # ForwardLit reads uv0 (TEXCOORD8), so the packed slot follows at TEXCOORD9.
    assert "float4 clInterp0 : TEXCOORD9;" in bodies["ForwardLit"]
    assert "clInterp1" not in bodies["ForwardLit"]
    assert "output.clInterp0.xyz = clOut_wave;" in bodies["ForwardLit"]
    assert "output.clInterp0.w = clOut_height;" in bodies["ForwardLit"]
    for name in ("ShadowCaster", "DepthOnly", "DepthNormals"):
        assert "clInterp" not in bodies[name].replace("clInterp_", ""), name  # no varying slot
        assert "TEXCOORD8" not in bodies[name].split("struct Varyings")[1].split("};")[0]


def test_a_graph_without_interpolators_has_no_trace_of_them():
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.targets.glsl import glsl_programs
    from customlit.targets.urp import urp_output

    cg = compile_graph(load_graph(str(ROOT / "graphs" / "foliage.yaml")))
    assert "clInterp" not in urp_output(cg).shader and "clOut_" not in urp_output(cg).shader
    assert all("vCLInterp" not in p.fragment for p in glsl_programs(cg).values())


HEAD = "customlit: 1\nlighting: {model: unlit}\n"


@pytest.mark.parametrize("body, where, message", [
    ("interpolators:\n  wave: {type: float3, value: positionWS}\nnodes:\n  w: {type: CustomInterpolator, name: wav}\n"
     "inputs: {BaseColor: w}\n", "6:39", "unknown interpolator 'wav' (did you mean 'wave'?)"),
    ("interpolators:\n  wave: {type: float5, value: positionWS}\ninputs: {BaseColor: [1, 1, 1]}\n", "4:16",
     "type of interpolator 'wave' must be one of float, float2, float3, float4"),
    ("interpolators:\n  wave: {type: float4, value: uv0}\nnodes:\n  w: {type: CustomInterpolator, name: wave}\n"
     "inputs: {BaseColor: w.rgb}\n", "4:31", "type mismatch: interpolator 'wave' is float2, expected float4"),
    ("interpolators:\n  wave: {type: float3}\ninputs: {BaseColor: [1, 1, 1]}\n", "4:3",
     "interpolator 'wave' needs a value"),
    ("interpolators:\n  wave: {type: float3, value: positionWS}\nnodes:\n  w: {type: CustomInterpolator, name: wave}\n"
     "  push: {type: Multiply, A: w, B: 0.1}\ninputs: {BaseColor: w, VertexOffset: push}\n", "6:13",
     "value 'w' reads the custom interpolator 'wave' (a CustomInterpolator node), which only the fragment stage "
     "has, and it feeds the vertex port 'VertexOffset' through 'push' -> 'w'"),
    ("interpolators:\n  wave: {type: float3, value: positionWS}\n  again: {type: float3, value: w}\nnodes:\n"
     "  w: {type: CustomInterpolator, name: wave}\ninputs: {BaseColor: w}\n", "7:13",
     "feeds the custom interpolator 'again'"),
])
def test_errors_are_positioned(run_cli, write, tmp_path, body, where, message):
    path = write("bad.yaml", HEAD + body)
    code, _out, err = run_cli("build", path, "--out", tmp_path / "out")
    assert code == 2, err
    assert message in err
    assert f"bad.yaml:{where}: error:" in err
    assert "Traceback" not in err and not (tmp_path / "out").exists()


def test_too_many_interpolators_is_an_error_at_the_first_that_does_not_fit(run_cli, write, tmp_path):
    lines = [HEAD + "interpolators:"]
    lines += [f"  i{i}: {{type: float4, value: \"float4(uv0, 0.0, 0.0)\"}}" for i in range(9)]
    lines += ["nodes:"] + [f"  n{i}: {{type: CustomInterpolator, name: i{i}}}" for i in range(9)]
    lines += ['inputs: {BaseColor: "(' + " + ".join(f"n{i}" for i in range(9)) + ').rgb"}']
    path = write("many.yaml", "\n".join(lines) + "\n")
    code, _out, err = run_cli("build", path, "--out", tmp_path / "out")
    assert code == 2
    assert "many.yaml:12:3: error: interpolator 'i8' does not fit: pass ForwardLit would use 17 float4 " \
           "interpolators (8 of its own and 9 packed custom ones), beyond the limit of 16" in err
    # Eight fit: the pass's own 8 and 8 custom ones.
    eight = "\n".join(ln for ln in lines if "i8" not in ln and "n8" not in ln).replace(" + n8", "")
    code, _out, err = run_cli("build", write("eight.yaml", eight + "\n"), "--out", tmp_path / "out8")
    assert code == 0, err


def test_an_unread_interpolator_is_a_warning(run_cli, write, tmp_path):
    path = write("unread.yaml", HEAD + "interpolators:\n  wave: {type: float2, value: uv0}\n"
                 "inputs: {BaseColor: [1, 1, 1]}\n")
    code, _out, err = run_cli("build", path, "--out", tmp_path / "out", "--werror")
    assert code == 2
    assert "unread.yaml:4:3: warning: interpolator 'wave' is declared but no CustomInterpolator node reads it" in err


@pytest.mark.parametrize("language", ["glsl", "hlsl"])
def test_the_surface_probe_takes_interpolators_as_samples(write, language):
    from customlit.graph.loader import load_graph
    from customlit.render.hlsl_exec import spirv_cross
    from customlit.render.surface_probe import surface_probe

    if language == "hlsl" and spirv_cross() is None:
        pytest.skip("spirv-cross is not installed")
    graph = load_graph(str(write("interp.yaml", LINEAR)))
    rng = np.random.default_rng(23)
    wave, height = rng.uniform(-2.0, 2.0, (300, 3)), rng.uniform(-2.0, 2.0, (300, 1))
    got = surface_probe(graph, {"wave": wave, "height": height}, port="BaseColor", language=language)
    want = wave * height
    assert np.abs(got - want).max() <= 1e-5 * np.abs(want).max()


def test_alpha_clipping_carries_them_in_every_pass_after_each_pass_s_own_slots(write):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.targets.urp import pass_body

    text = """
customlit: 1
lighting: {model: lit}
surface: {alpha_clip: true}
interpolators:
  a: {type: float, value: uv0.x}
  b: {type: float2, value: uv0.xy}
nodes:
  ra: {type: CustomInterpolator, name: a}
  rb: {type: CustomInterpolator, name: b}
inputs: {BaseColor: [1, 1, 1], Alpha: "ra + rb.y", AlphaClip: 0.5}
"""
    cg = compile_graph(load_graph(str(write("clip.yaml", text))), "urp17")
    assert "MotionVectors" in cg.passes
    for name, ps in cg.passes.items():
        body = pass_body(cg, ps.spec)
        slot = 14 if name == "MotionVectors" else 8  # after the motion vectors' two positions
        assert f"float4 clInterp0 : TEXCOORD{slot};" in body, name
        assert "input.clInterp0.xy;" in body and "input.clInterp0.z;" in body  # b (wider) then a, one slot
