"""A VertexNormal without a direction (zero, constant or computed) keeps the mesh normal in the
shipped passes and the preview alike: both print the one guarded tree of ``ir/stages.py``
(Unity's normalisation of a zero normal shades NaN; GL drivers differ). A constant zero is also a
positioned warning, so ``--werror`` fails it."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import ROOT

HEAD = "customlit: 1\nshader: CustomLit/{name}\nlighting: {{model: lit}}\n"
COMPUTED = HEAD.format(name="Computed") + """properties:
  _Bend: {type: float, default: 0.0}
inputs:
  VertexNormal: "normalOS * _Bend"
"""
CONSTANT = HEAD.format(name="Constant") + "inputs:\n  VertexNormal: [0, 0, 0]\n"
TILTED = HEAD.format(name="Tilted") + "inputs:\n  VertexNormal: \"normalOS * 3.0 + float3(0.0, 1.0, 0.0)\"\n"


def _normals(write, text: str, pass_name: str = "ForwardLit") -> tuple[np.ndarray, object]:
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.render.preview import Renderer
    from customlit.render.scene_yaml import load_scene
    from customlit.render.vertices import vertex_outputs

    cg = compile_graph(load_graph(str(write("g.yaml", text))))
    renderer = Renderer(load_scene(ROOT / "scenes" / "foliage.yaml"), (16, 16))
    mesh = renderer.meshes[1]
    out = vertex_outputs(renderer, cg, mesh, pass_name)
    return out.normals / np.linalg.norm(out.normals, axis=1, keepdims=True), mesh


@pytest.mark.parametrize("text", [COMPUTED, CONSTANT], ids=["computed", "constant"])
@pytest.mark.parametrize("pass_name", ["ForwardLit", "DepthNormals"])
def test_a_zero_vertex_normal_keeps_the_mesh_normal_in_the_preview(write, text, pass_name):
    got, mesh = _normals(write, text, pass_name)
    assert np.isfinite(got).all()
    want = mesh.normals / np.linalg.norm(mesh.normals, axis=1, keepdims=True)
    assert np.abs(got - want).max() < 2e-6


def test_a_vertex_normal_with_a_direction_is_still_used(write):
    got, mesh = _normals(write, TILTED)
    want = mesh.normals * 3.0 + np.array([0.0, 1.0, 0.0])
    want /= np.linalg.norm(want, axis=1, keepdims=True)
    assert np.abs(got - want).max() < 2e-6


def test_the_shipped_passes_print_the_same_guard_as_the_preview(write):
    """Every pass of the .shader and every GLSL program carry the one tree: the length test and
    the fallback to the mesh normal (clNormalOS unchanged)."""
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.targets.glsl import glsl_programs
    from customlit.targets.urp import urp_output

    cg = compile_graph(load_graph(str(write("g.yaml", COMPUTED))))
    shader = urp_output(cg).shader
    guard = "if (clVertexNormalLength2 > 1.0e-12)"
    # ForwardLit, ShadowCaster, DepthOnly, DepthNormals, Meta and (URP 17) MotionVectors
    assert shader.count(guard) == shader.count("\n        Pass\n") == 6
    assert "clNormalOS = clVertexNormal * rsqrt(clVertexNormalLength2);" in shader
    programs = glsl_programs(cg)
    assert programs and all(guard in p.vertex for p in programs.values())


def test_a_constant_zero_vertex_normal_is_a_positioned_warning(run_cli, write, tmp_path):
    g = write("zero.yaml", CONSTANT)
    code, _o, err = run_cli("build", g, "--out", tmp_path / "out")
    assert code == 0
    assert f"{g}:5:17: warning: input 'VertexNormal' is the zero vector" in err
    code, _o, err = run_cli("build", g, "--out", tmp_path / "out2", "--werror")
    assert code == 2 and not (tmp_path / "out2").exists()
    code, _o, err = run_cli("build", write("computed.yaml", COMPUTED), "--out", tmp_path / "out3")
    assert code == 0 and "VertexNormal" not in err  # a material may animate _Bend: no warning
