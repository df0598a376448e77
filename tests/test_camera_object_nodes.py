"""Shader Graph's Camera Orthographic/Width/Height and Object bounds outputs: URP's
unity_OrthoParams and unity_RendererBounds_Min/Max, read in the preview (GLSL and the shipped
HLSL) as the preview sets them, against numpy."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import ROOT

GRAPH = """
customlit: 1
lighting: {model: unlit}
nodes:
  cam: {type: Camera}
  obj: {type: Object}
  ortho: {type: Expression, expr: "float3(cam.Width, cam.Height, cam.Orthographic) * 0.1"}
inputs:
  BaseColor: "ortho + (positionWS - obj.WorldBoundsMin) / obj.BoundsSize"
  Alpha: "obj.WorldBoundsMax.y"
"""
SIZE = (64, 48)


def _compiled(write):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph

    return compile_graph(load_graph(str(write("camobj.yaml", GRAPH))))


def test_camera_and_object_outputs_equal_numpy_in_the_preview(write):
    from customlit.render.preview import ORTHOGRAPHIC_SIZE, Renderer
    from customlit.render.scene_yaml import load_scene

    cg = _compiled(write)
    renderer = Renderer(load_scene(ROOT / "scenes" / "sphere.yaml"), SIZE)
    value, position = renderer.render_debug(cg, frozenset(), "base_color")
    covered = position[..., 3] > 0
    assert covered.sum() > 500
    # URP's perspective camera: (size * aspect, size, 0, 0).
    ortho = np.array([ORTHOGRAPHIC_SIZE * SIZE[0] / SIZE[1], ORTHOGRAPHIC_SIZE, 0.0])
    p = position[covered][:, :3].astype(np.float64)
    got = value[covered].astype(np.float64)
    checked = 0
    for mesh in [*renderer.meshes, *([renderer.ground] if renderer.ground is not None else [])]:
        lo, hi = mesh.positions.min(axis=0).astype(np.float64), mesh.positions.max(axis=0).astype(np.float64)
        mine = np.abs(got[:, 3] - hi[1]) < 1e-6  # Alpha is WorldBoundsMax.y: which mesh drew the pixel
        assert np.all((p[mine] >= lo - 1e-4) & (p[mine] <= hi + 1e-4))
        flat = hi - lo < 1e-6  # a plane's box has no height: 0 / 0 there, in any language
        want = ortho * 0.1 + (p[mine] - lo) / np.where(flat, 1.0, hi - lo)
        assert np.abs(got[mine][:, :3] - want)[:, ~flat].max() < 1e-5
        checked += int(mine.sum())
    assert checked == covered.sum()  # every pixel is one mesh's


def test_the_shipped_hlsl_reads_the_same_values(write):
    from customlit.render.hlsl_exec import compare_frames, spirv_cross
    from customlit.render.preview import Renderer
    from customlit.render.scene_yaml import load_scene

    if spirv_cross() is None:
        pytest.skip("spirv-cross is not installed")
    cg = _compiled(write)
    scene = load_scene(ROOT / "scenes" / "sphere.yaml")
    glsl, hlsl = (Renderer(scene, SIZE, lang).render(cg, frozenset()).hdr for lang in ("glsl", "hlsl"))
    max_rel, _same, differing = compare_frames(glsl, hlsl)
    assert differing == 0 and max_rel < 1e-5


def test_only_a_graph_that_reads_them_declares_them(write):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.targets.glsl import glsl_programs
    from customlit.targets.urp import urp_output

    reads = glsl_programs(_compiled(write))["ForwardLit"].fragment
    assert "uniform vec4 unity_OrthoParams;" in reads and "uniform vec4 unity_RendererBounds_Min;" in reads
    lit = compile_graph(load_graph(str(ROOT / "graphs" / "lit.yaml")))
    assert all("unity_OrthoParams" not in p.fragment and "unity_RendererBounds" not in p.vertex
               for p in glsl_programs(lit).values())
    # URP declares them (UnityInput.hlsl): the .shader reads them without declaring them.
    shader = urp_output(_compiled(write)).shader
    assert "unity_OrthoParams.x" in shader and "float4 unity_OrthoParams" not in shader
