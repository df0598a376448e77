"""A Keyword node feeding a vertex port: the vertex stage branches like the fragment surface,
every pass declares the keyword, and a fragment-only keyword there is refused (Unity's vertex
program would never see it, while the preview would)."""

from __future__ import annotations

import numpy as np

from conftest import ROOT

GRAPH = """\
customlit: 1
shader: CustomLit/KeywordSway
lighting: {model: lit}
keywords:
  _WIND: {kind: shader_feature, default: on, stage: all}
nodes:
  sway: {type: Keyword, keyword: _WIND, On: "float3(0.0, positionOS.y * 0.5, 0.0)", Off: [0, 0, 0]}
inputs:
  VertexOffset: sway
"""


def test_every_pass_declares_and_branches_on_a_keyword_the_vertex_stage_reads(run_cli, write, tmp_path):
    g = write("sway.yaml", GRAPH)
    code, _, err = run_cli("build", g, "--out", tmp_path / "o")
    assert code == 0, err
    shader = (tmp_path / "o" / "KeywordSway.shader").read_text()
    assert shader.count("#pragma shader_feature_local _WIND") == shader.count("Pass\n") == 6  # with MotionVectors
    body = shader.split("void CL_VertexSurface(")[1].split("\n            }\n")[0]
    assert "#if defined(_WIND)" in body and "#else" in body


def test_the_preview_vertex_program_follows_the_keyword(write):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.render.preview import Renderer
    from customlit.render.scene_yaml import load_scene
    from customlit.render.vertices import vertex_outputs

    cg = compile_graph(load_graph(str(write("sway.yaml", GRAPH))))
    renderer = Renderer(load_scene(ROOT / "scenes" / "sphere.yaml"), (16, 16))
    mesh = renderer.meshes[0]
    for pass_name in ("ForwardLit", "ShadowCaster"):
        on = vertex_outputs(renderer, cg, mesh, pass_name, frozenset({"_WIND"}))
        off = vertex_outputs(renderer, cg, mesh, pass_name)
        still = vertex_outputs(renderer, cg, mesh, pass_name)
        assert np.array_equal(off.positions, still.positions)
        lift = on.positions - off.positions  # the sphere is not rotated: an object-space lift is a world one
        assert np.abs(lift[:, [0, 2]]).max() < 1e-5
        assert np.abs(lift[:, 1]).max() > 0.1


def test_a_fragment_only_keyword_read_by_the_vertex_stage_is_a_positioned_error(run_cli, write, tmp_path):
    g = write("sway.yaml", GRAPH.replace(", stage: all}", "}"))
    code, _, err = run_cli("build", g, "--out", tmp_path / "o")
    assert code == 2 and not (tmp_path / "o").exists()
    assert f"{g}:5:3: error: keyword '_WIND' is declared for the fragment stage only" in err
    assert "stage: all" in err
