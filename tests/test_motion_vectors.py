"""The MotionVectors pass (issue 16 item 17): emitted for the URP versions whose Lit has it
(URP 17.0, 17.1; not URP 14), compiling in both languages, and moving each vertex at the previous
frame's time exactly as the graph's formula says."""

from __future__ import annotations

import re

import numpy as np
import pytest
from test_vertex_stage import FOLIAGE, _static_foliage, _sway

from conftest import ROOT


def _shader(path, profile: str) -> str:
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.targets.urp import urp_output

    return urp_output(compile_graph(load_graph(str(path)), profile)).shader


def _pass_text(shader: str, name: str) -> str:
    m = re.search(r'Pass\s*\{\s*Name "' + name + r'"(.*?)ENDHLSL', shader, re.S)
    assert m is not None, f"no {name} pass"
    return m.group(1)


@pytest.mark.parametrize("profile", ["urp17", "urp17.1"])
def test_the_pass_is_emitted_with_urp_lits_tag_state_and_keyword_lines(profile):
    text = _pass_text(_shader(FOLIAGE, profile), "MotionVectors")
    assert 'Tags { "LightMode" = "MotionVectors" }' in text
    assert "ColorMask RG" in text and "Cull Off" in text  # the card's back faces move too
    for line in ("#pragma target 3.5", "#pragma multi_compile _ LOD_FADE_CROSSFADE", "#pragma multi_compile_instancing",
                 '#include_with_pragmas "Packages/com.unity.render-pipelines.universal/ShaderLibrary/DOTS.hlsl"'):
        assert line in text, line
    assert "CL_VertexSurfacePrevious(previousPositionOS" in text
    assert "float time = _LastTimeParameters.x;" in text
    assert "clip(s.Alpha - s.AlphaClip);" in text  # the foliage's alpha clip cuts the pass too


def test_urp14_has_no_motion_vector_pass():
    assert 'Name "MotionVectors"' not in _shader(FOLIAGE, "urp14")


def test_a_graph_without_a_vertex_stage_gets_the_rigid_pass(write):
    text = _pass_text(_shader(_static_foliage(write), "urp17"), "MotionVectors")
    assert "CL_VertexSurface" not in text
    assert "mul(_PrevViewProjMatrix, mul(UNITY_PREV_MATRIX_M, float4(previousPositionOS, 1.0)))" in text


def test_a_vertex_stage_that_reads_no_time_moves_the_previous_frame_alike(write):
    text = FOLIAGE.read_text().replace("sin(time * _WindFrequency + phase)", "sin(_WindFrequency + phase)")
    body = _pass_text(_shader(write("still.yaml", text), "urp17"), "MotionVectors")
    assert "CL_VertexSurfacePrevious" not in body and "= _LastTimeParameters.x" not in body
    assert "CL_VertexSurface(previousPositionOS" in body


@pytest.mark.parametrize("profile", ["urp17", "urp17.1"])
def test_the_pass_compiles_in_both_languages(profile, write):
    from customlit.check import check_graph, plan
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph

    for path in (FOLIAGE, _static_foliage(write)):
        cg = compile_graph(load_graph(str(path)), profile)
        units = [u for u in plan(cg, "default") if u.pass_name == "MotionVectors"]
        assert {u.language for u in units} == {"glsl", "hlsl"}
        _n, failures = check_graph(cg, "default")
        assert failures == [], [f.format(str(path)) for f in failures]


def _motion(renderer, cg, mesh, t: float, tp: float):
    from customlit.render.vertices import motion_vector_outputs

    renderer.time, renderer.previous_time = t, tp
    return motion_vector_outputs(renderer, cg, mesh)


@pytest.mark.parametrize("t, tp", [(1.3, 1.3 - 1 / 60), (4.0, 3.5)])
def test_the_previous_frame_position_and_motion_vector_equal_numpy(t, tp):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.render.preview import Renderer
    from customlit.render.scene_yaml import load_scene

    renderer = Renderer(load_scene(ROOT / "scenes" / "foliage.yaml"), (16, 16))
    cg = compile_graph(load_graph(str(FOLIAGE)))
    mesh = renderer.meshes[1]
    out = _motion(renderer, cg, mesh, t, tp)
    now = mesh.positions + _sway(mesh.positions, mesh.uv0, t)
    before = mesh.positions + _sway(mesh.positions, mesh.uv0, tp)
    assert np.abs(out.positions - now).max() < 2e-6
    assert np.abs(out.previous_positions - before).max() < 2e-6
    assert np.abs(before - now).max() > 1e-3  # the tips really moved between the frames
    cam = renderer.scene.camera
    vp = cam.projection_matrix(1.0) @ cam.view_matrix()
    clip = np.c_[now, np.ones(len(now))] @ vp.T
    prev = np.c_[before, np.ones(len(before))] @ vp.T
    assert np.abs(out.clip - clip).max() < 1e-5 * np.abs(clip).max()
    assert np.abs(out.previous_clip - prev).max() < 1e-5 * np.abs(prev).max()
    # The motion vector the fragment writes: half the NDC step from last frame to this one.
    want = (clip[:, :2] / clip[:, 3:] - prev[:, :2] / prev[:, 3:]) * 0.5
    got = (out.clip[:, :2] / out.clip[:, 3:] - out.previous_clip[:, :2] / out.previous_clip[:, 3:]) * 0.5
    assert np.abs(got - want).max() < 1e-5
    assert np.abs(want).max() > 1e-4


def test_a_still_graph_has_no_motion(write):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.render.preview import Renderer
    from customlit.render.scene_yaml import load_scene

    renderer = Renderer(load_scene(ROOT / "scenes" / "foliage.yaml"), (16, 16))
    cg = compile_graph(load_graph(str(_static_foliage(write))))
    mesh = renderer.meshes[1]
    out = _motion(renderer, cg, mesh, 4.0, 3.5)
    assert np.abs(out.previous_positions - mesh.positions).max() < 2e-6
    assert np.abs(out.previous_clip - out.clip).max() < 1e-6
