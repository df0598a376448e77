"""The vertex stage (issue 11 item 3): VertexOffset / VertexNormal are computed per vertex in
every pass of both targets, exactly as the graph's formula says; shadows follow the moved
surface; fragment-only values cannot feed a vertex port; a graph that connects neither port
compiles as before (the byte-identity guard covers the bundled graphs)."""

from __future__ import annotations

import math
import re

import numpy as np
import pytest

from conftest import ROOT

FOLIAGE = ROOT / "graphs" / "foliage.yaml"
PASS_NAMES = ("ForwardLit", "ShadowCaster", "DepthOnly", "DepthNormals", "Meta")

# One grass card: a 0.22 x 1 m vertical plane, uv0 = (u, height), facing +Z, under a camera
# looking straight down (so every ground pixel covers the same ground area) and a hard sun that
# throws the card's shadow towards -Z.
CARD_SCENE = """\
customlit_scene: 1
mesh: {type: plane, size: 1, subdivisions: 16, scale: [0.22, 1, 1], rotate: [90, 0, 0], translate: [0, 0.5, 0]}
ground: {type: plane, size: 6, subdivisions: 4}
camera: {position: [0, 6, 0], target: [0, 0, 0], up: [0, 0, -1], fov: 40}
lights:
  - {type: directional, intensity: 2, direction: [0.2, -0.7, -0.7], shadows: hard,
     shadow: {resolution: 2048, depth_bits: 24, bias: [1, 1], distance: 10}}
background: [0, 0, 0]
"""
LIGHT = np.array([0.2, -0.7, -0.7]) / np.linalg.norm([0.2, -0.7, -0.7])

# The foliage graph's defaults (graphs/foliage.yaml), for the numpy side.
WIND = np.array([1.0, 0.0, 0.3]) / np.linalg.norm([1.0, 0.0, 0.3])
AMPLITUDE, FREQUENCY, PHASE, NORMAL_UP = 0.25, 1.7, 1.3, 0.2


def _sway(positions: np.ndarray, uv0: np.ndarray, t: float) -> np.ndarray:
    """The foliage formula, written again here: wind * sin(t f + phase(p)) * A * saturate(v)^2."""
    h = np.clip(uv0[:, 1], 0.0, 1.0)
    phase = positions[:, [0, 2]] @ (np.array([0.8, 0.6]) * PHASE)
    return WIND[None, :] * (np.sin(t * FREQUENCY + phase) * AMPLITUDE * h * h)[:, None]


def _static_foliage(write):
    text = FOLIAGE.read_text()
    text = "\n".join(line for line in text.splitlines() if not line.lstrip().startswith(("VertexOffset:",
                                                                                          "VertexNormal:")))
    return write("static_foliage.yaml", text + "\n")


# ---- The offset each pass's vertex program applies -----------------------------------------


@pytest.mark.parametrize("pass_name", PASS_NAMES)
def test_glsl_vertex_offset_and_normal_equal_numpy_at_every_vertex(pass_name):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.render.preview import Renderer
    from customlit.render.scene_yaml import load_scene
    from customlit.render.vertices import vertex_outputs

    renderer = Renderer(load_scene(ROOT / "scenes" / "foliage.yaml"), (16, 16))
    renderer.time = 1.3
    cg = compile_graph(load_graph(str(FOLIAGE)))
    mesh = renderer.meshes[1]  # a card turned 35 degrees: world x and z both vary along it
    out = vertex_outputs(renderer, cg, mesh, pass_name)
    want = mesh.positions + _sway(mesh.positions, mesh.uv0, 1.3)
    assert np.abs(out.positions - want).max() < 2e-6
    assert np.abs(out.positions - mesh.positions).max() > 0.1  # the tips really move
    n = (1 - NORMAL_UP) * mesh.normals + NORMAL_UP * np.array([0.0, 1.0, 0.0])
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    got = out.normals / np.linalg.norm(out.normals, axis=1, keepdims=True)
    assert np.abs(got - n).max() < 2e-6


def test_object_space_builtins_are_the_attributes_in_the_vertex_stage(write):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.render.preview import Renderer
    from customlit.render.scene_yaml import load_scene
    from customlit.render.vertices import vertex_outputs

    graph = write("os.yaml", "customlit: 1\nshader: CustomLit/OS\nlighting: {model: unlit}\ninputs:\n"
                             "  VertexOffset: \"positionOS * 0.5 + normalOS * 0.25 + tangentOS * 0.125 + "
                             "float3(uv0, vertexColor.g)\"\n")
    cg = compile_graph(load_graph(str(graph)))
    assert "float3 positionOS = clPositionOS;" in urp_vertex_function(cg)
    renderer = Renderer(load_scene(ROOT / "scenes" / "foliage.yaml"), (16, 16))
    mesh = renderer.meshes[2]
    out = vertex_outputs(renderer, cg, mesh, "DepthOnly")
    want = (mesh.positions * 1.5 + mesh.normals * 0.25 + mesh.tangents[:, :3] * 0.125
            + np.concatenate([mesh.uv0, mesh.colors[:, 1:2]], axis=1))
    assert np.abs(out.positions - want).max() < 2e-6


def urp_vertex_function(cg) -> str:
    from customlit.targets.urp import urp_output

    shader = urp_output(cg).shader
    start = shader.index("void CL_VertexSurface(")
    return shader[start: shader.index("\n            }\n", start)]


def test_a_graph_without_vertex_ports_leaves_vertices_where_the_mesh_has_them(write):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.render.preview import Renderer
    from customlit.render.scene_yaml import load_scene
    from customlit.render.vertices import vertex_outputs

    renderer = Renderer(load_scene(ROOT / "scenes" / "foliage.yaml"), (16, 16))
    renderer.time = 1.3
    cg = compile_graph(load_graph(str(_static_foliage(write))))
    assert cg.vertex is None
    mesh = renderer.meshes[1]
    out = vertex_outputs(renderer, cg, mesh, "ShadowCaster")
    assert np.abs(out.positions - mesh.positions).max() < 1e-6


# ---- Shadows follow the moved surface ---------------------------------------------------------


def _shadow_centroid(renderer, cg, t: float) -> tuple[np.ndarray, np.ndarray]:
    """Centre of the card's shadow on the ground behind it (z < -0.15, clear of the card itself)
    and the per-pixel shadow attenuation, rendered at time ``t``."""
    renderer.time = t
    value, pos = renderer.render_debug(cg, frozenset({"_MAIN_LIGHT_SHADOWS"}), "main_shadow")
    ground = (pos[..., 3] > 0.5) & (np.abs(pos[..., 1]) < 1e-3) & (pos[..., 2] < -0.15)
    shadow = ground & (value[..., 0] < 0.5)
    assert shadow.sum() > 300
    return pos[shadow][:, [0, 2]].mean(axis=0), value[..., 0]


def _expected_centroid(t: float, n: int = 800) -> np.ndarray:
    """The same centre from the formula: the alpha-clipped blade, swayed, projected along the
    light onto y = 0, each point weighted by the ground area it covers."""
    u, v = np.meshgrid((np.arange(n) + 0.5) / n, (np.arange(n) + 0.5) / n, indexing="ij")
    p = np.stack([(u - 0.5) * 0.22, v, np.zeros_like(u)], axis=-1).reshape(-1, 3)
    q = p + _sway(p, np.stack([u, v], axis=-1).reshape(-1, 2), t)
    q = q + (q[:, 1:2] / -LIGHT[1]) * LIGHT[None, :]
    qx, qz = q[:, 0].reshape(n, n), q[:, 2].reshape(n, n)
    area = np.abs(np.gradient(qx, axis=0) * np.gradient(qz, axis=1) - np.gradient(qx, axis=1) * np.gradient(qz, axis=0))
    blade = np.abs(u - 0.5) * 2.0 <= 1.15 * (1.0 - v)  # Alpha >= AlphaClip (0.5)
    keep = blade & (qz < -0.15)
    w = area[keep]
    return np.array([(qx[keep] * w).sum(), (qz[keep] * w).sum()]) / w.sum()


def test_the_shadow_of_a_swaying_card_moves_with_it_and_a_still_one_does_not(write):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.render.preview import Renderer
    from customlit.render.scene_yaml import load_scene

    renderer = Renderer(load_scene(write("card.yaml", CARD_SCENE)), (384, 384))
    t0, t1 = 1.5 * math.pi / FREQUENCY, 0.5 * math.pi / FREQUENCY  # sway -1, then +1
    cg = compile_graph(load_graph(str(FOLIAGE)))
    c0, s0 = _shadow_centroid(renderer, cg, t0)
    c1, s1 = _shadow_centroid(renderer, cg, t1)
    moved = c1 - c0
    want = _expected_centroid(t1) - _expected_centroid(t0)
    assert np.linalg.norm(want) > 0.1  # ~6 pixels of 1.1 cm
    assert np.abs(moved - want).max() < 0.01, (moved, want)
    assert (s0 != s1).sum() > 100

    still = compile_graph(load_graph(str(_static_foliage(write))))
    c0, s0 = _shadow_centroid(renderer, still, t0)
    c1, s1 = _shadow_centroid(renderer, still, t1)
    assert np.array_equal(s0, s1)


def test_the_preview_image_changes_with_time_only_for_a_graph_with_a_vertex_offset(write):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.render.preview import Renderer, scene_keywords
    from customlit.render.scene_yaml import load_scene

    scene = load_scene(write("card.yaml", CARD_SCENE))
    renderer = Renderer(scene, (96, 96))
    for path, moves in ((FOLIAGE, True), (_static_foliage(write), False)):
        cg = compile_graph(load_graph(str(path)))
        frames = []
        for t in (0.3, 1.6):
            renderer.time = t
            frames.append(renderer.render(cg, scene_keywords(scene)).hdr)
        assert (not np.array_equal(frames[0], frames[1])) == moves


# ---- What the targets print -------------------------------------------------------------------

VERTEX_GRAPH = """\
customlit: 1
shader: CustomLit/VertexTest
lighting: {{model: {model}}}
properties:
  _Tex: {{type: texture2d, default: white}}
nodes:
  lifted: {{type: SampleTexture2D, texture: _Tex, lod: 0, uv: uv3}}
  shared: {{type: CustomFunction, inputs: {{X: vertexColor}}, outputs: {{Out: float3}}, body: "Out = X.rgb * 0.1;"}}
inputs:
  BaseColor: shared
  VertexOffset: "lifted.rgb * 0.05 + shared"
  VertexNormal: "normalize(normalOS + float3(0.0, 0.2, 0.0))"
"""


@pytest.mark.parametrize("model", ["lit", "hair", "cloth", "skin", "unlit"])
def test_every_model_takes_the_vertex_ports_in_every_pass_of_both_targets(write, model):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.render.context import gl_context
    from customlit.targets.glsl import glsl_programs
    from customlit.targets.urp import urp_output

    cg = compile_graph(load_graph(str(write(f"v_{model}.yaml", VERTEX_GRAPH.format(model=model)))))
    assert cg.vertex is not None and cg.vertex.ports == ["VertexOffset", "VertexNormal"]
    assert cg.vertex.fields == ["uv3", "color"]
    shader = urp_output(cg).shader
    passes = shader.split("HLSLPROGRAM")[1:]
    assert len(passes) == 6  # the five passes and MotionVectors (urp17)
    for body in passes:
        assert body.count("void CL_VertexSurface(") == 1
        assert "CL_VertexSurface(input.positionOS.xyz, input.normalOS, input.tangentOS, input.texcoord3, " \
               "input.color);" in body
        assert "float4 texcoord3 : TEXCOORD3;" in body and "float4 color : COLOR;" in body
        vertex_fn = body[body.index("void CL_VertexSurface("):]
        vertex_fn = vertex_fn[: vertex_fn.index("\n            }\n")]
        assert "SAMPLE_TEXTURE2D_LOD(_Tex" in vertex_fn
        assert "CF_shared(" in vertex_fn
    ctx = gl_context()
    for name, prog in glsl_programs(cg).items():
        assert "CL_VertexSurface(clPositionOS, clNormalOS, tangentOS, texcoord3, color);" in prog.vertex, name
        assert prog.vertex.count("void CF_shared(") == 1
        ctx.program(vertex_shader=prog.vertex, fragment_shader=prog.fragment).release()  # links


def test_a_vertex_port_at_its_default_emits_nothing(write, run_cli, tmp_path):
    base = FOLIAGE.read_text()
    plain = "\n".join(line for line in base.splitlines()
                      if not line.lstrip().startswith(("VertexOffset:", "VertexNormal:"))) + "\n"
    defaults = plain + "  VertexOffset: [0, 0, 0]\n  VertexNormal: normalOS\n"
    outs = []
    for name, text in (("a", plain), ("b", defaults)):
        path = write(f"{name}/Foliage.yaml", text.replace("sway:", "# sway:").replace("upNormal:", "# upNormal:"))
        code, _out, err = run_cli("build", path, "--out", tmp_path / f"out_{name}")
        assert code == 0, err
        outs.append((tmp_path / f"out_{name}" / "Foliage.shader").read_text())
    assert outs[0] == outs[1]
    assert "CL_VertexSurface" not in outs[0]


def test_a_node_only_the_vertex_stage_reads_is_not_unused(write):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph

    cg = compile_graph(load_graph(str(FOLIAGE)))
    assert not [w for w in cg.warnings if "not used" in w.message or "not read" in w.message]


# ---- Fragment-only values -----------------------------------------------------------------

ERROR_GRAPH = """\
customlit: 1
shader: CustomLit/VertexError
lighting: {model: lit}
properties:
  _Tex: {type: texture2d, default: white}
nodes:
  n: {type: Expression, expr: "EXPR"}
  m: {type: Multiply, A: n, B: 0.1}
inputs:
  BaseColor: "ddx(positionWS) + ddy(uv0.x)"
  PORT: m
"""

# (name, expression in node n, what the message names)
FRAGMENT_ONLY = [
    ("screen_position", "float3(screenPosition, 0.0)", "the screen position ('screenPosition')"),
    ("ddx", "ddx(positionWS)", "screen-space derivative (ddx)"),
    ("ddy", "float3(0.0, ddy(uv0.y), 0.0)", "screen-space derivative (ddy)"),
    ("fwidth", "fwidth(positionWS)", "screen-space derivative (fwidth)"),
]


def _error(run_cli, path, tmp_path) -> str:
    code, _out, err = run_cli("build", path, "--out", tmp_path / "out")
    assert code == 2
    assert "Traceback" not in err
    assert not (tmp_path / "out").exists()
    return err


@pytest.mark.parametrize("port", ["VertexOffset", "VertexNormal"])
@pytest.mark.parametrize(("name", "expr", "what"), FRAGMENT_ONLY, ids=[c[0] for c in FRAGMENT_ONLY])
def test_a_fragment_only_value_feeding_a_vertex_port_is_a_positioned_error(run_cli, write, tmp_path, port, name,
                                                                           expr, what):
    text = ERROR_GRAPH.replace("EXPR", expr).replace("PORT", port)
    path = write(f"{name}.yaml", text)
    err = _error(run_cli, path, tmp_path)
    line = text.splitlines()[6]
    token = re.match(r"[A-Za-z]+", expr.replace("float3(", "").replace("0.0, ", "")).group(0)
    col = line.index(token) + 1
    assert f"{path}:7:{col}: error: value 'n' reads " in err, err
    assert what in err
    assert f"vertex port '{port}' through 'm' -> 'n'" in err


def test_a_texture_sampled_without_lod_cannot_feed_a_vertex_port(run_cli, write, tmp_path):
    text = ERROR_GRAPH.replace('n: {type: Expression, expr: "EXPR"}', "n: {type: SampleTexture2D, texture: _Tex}")
    text = text.replace("A: n,", "A: n.rgb,").replace("PORT", "VertexOffset")
    err = _error(run_cli, write("tex.yaml", text), tmp_path)
    assert ":7:" in err and "value 'n' reads a texture sample without an explicit mip level" in err
    assert "lod: 0" in err  # the hint says how to fix it
    ok = text.replace("texture: _Tex}", "texture: _Tex, lod: 0}")
    code, _out, err = run_cli("build", write("tex_lod.yaml", ok), "--out", tmp_path / "ok")
    assert code == 0, err


# (name, body line, column of the fragment-only call on line 13, what the message names)
BODIES = [
    ("fwidth", "Out = fwidth(d);", 13, "screen-space derivative (fwidth) in 'CF_n'"),
    ("clip", "clip(d.x);\n      Out = d;", 7, "clip() in 'CF_n'"),
    ("sample", "Out = SAMPLE_TEXTURE2D(_Tex, sampler_Tex, d.xy).rgb;", 13,
     "a texture sample without an explicit mip level in 'CF_n'"),
]


@pytest.mark.parametrize(("name", "line", "col", "what"), BODIES, ids=[b[0] for b in BODIES])
def test_a_custom_function_body_with_fragment_only_code_cannot_feed_a_vertex_port(run_cli, write, tmp_path, name,
                                                                                  line, col, what):
    text = ERROR_GRAPH.replace('n: {type: Expression, expr: "EXPR"}', """n:
    type: CustomFunction
    inputs: {P: positionWS}
    outputs: {Out: float3}
    body: |
      float3 d = P;
      LINE""".replace("LINE", line)).replace("PORT", "VertexOffset")
    err = _error(run_cli, write(f"cf_{name}.yaml", text), tmp_path)
    assert f":13:{col}: error: value 'n' reads " in err, err  # at the call, inside the body
    assert "through 'm' -> 'n' (" in err
    assert what in err and "'VertexOffset'" in err
    # The same function is fine in the fragment stage.
    ok = text.replace("VertexOffset: m", "Emission: m")
    code, _out, err = run_cli("build", write(f"cf_{name}_ok.yaml", ok), "--out", tmp_path / "ok")
    assert code == 0, err


def test_each_branch_of_a_keyword_node_is_checked(run_cli, write, tmp_path):
    text = ERROR_GRAPH.replace('n: {type: Expression, expr: "EXPR"}',
                               'n: {type: Keyword, keyword: _WIND, On: "ddx(positionWS)", Off: [0, 0, 0]}')
    text = text.replace("nodes:\n", "keywords:\n  _WIND: {kind: shader_feature, default: on, stage: all}\nnodes:\n")
    path = write("keyword.yaml", text.replace("PORT", "VertexOffset"))
    err = _error(run_cli, path, tmp_path)
    col = text.splitlines()[8].index("ddx") + 1
    assert f"{path}:9:{col}: error: value 'n' reads a screen-space derivative (ddx)" in err, err
    assert "'VertexOffset' through 'm' -> 'n'" in err


def test_an_inline_port_expression_is_checked_too(run_cli, write, tmp_path):
    text = ERROR_GRAPH.replace("EXPR", "positionWS").replace("PORT: m", 'VertexOffset: "ddx(positionWS)"')
    path = write("inline.yaml", text)
    err = _error(run_cli, path, tmp_path)
    assert f"{path}:11:18: error: input 'VertexOffset' reads a screen-space derivative (ddx)" in err, err


def test_a_value_both_stages_use_is_computed_in_each(write):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph

    cg = compile_graph(load_graph(str(FOLIAGE)))
    fragment = {v for v in cg.passes["ForwardLit"].ir.values}
    vertex = {v for v in cg.vertex.ir.values}
    assert "height" in fragment and "height" in vertex
    assert "blade" in fragment and "blade" not in vertex  # pruned to what the vertex ports need
    assert "sway" in vertex and "sway" not in fragment


# ---- Time ------------------------------------------------------------------------------------


def test_scene_time_and_the_time_option(run_cli, write, tmp_path):
    from customlit.render.scene_yaml import load_scene

    assert load_scene(ROOT / "scenes" / "foliage.yaml").time == 0.0
    bad = write("bad_time.yaml", CARD_SCENE + "time: -1\n")
    code, _out, err = run_cli("preview", FOLIAGE, "--scene", bad, "--out", tmp_path / "x.png", "--size", "8", "8")
    assert code == 2 and f"{bad}:9:7: error: the scene.time is out of range" in err, err
    code, _out, _err = run_cli("preview", FOLIAGE, "--scene", ROOT / "scenes" / "foliage.yaml", "--out",
                               tmp_path / "x.png", "--time", "nan")
    assert code == 64  # a usage error (README's exit codes)
    images = []
    for t in ("0", "1.5"):
        out = tmp_path / f"t{t}.png"
        code, _out, err = run_cli("preview", FOLIAGE, "--scene", write("card.yaml", CARD_SCENE), "--out", out,
                                  "--size", "48", "48", "--time", t)
        assert code == 0, err
        images.append(out.read_bytes())
    assert images[0] != images[1]


def test_screen_position_is_the_pixel_position_in_the_fragment_stage(write):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.render.preview import Renderer, scene_keywords
    from customlit.render.scene_yaml import load_scene

    graph = write("screen.yaml", "customlit: 1\nshader: CustomLit/Screen\nlighting: {model: unlit}\n"
                                 "inputs:\n  BaseColor: \"float3(screenPosition, 0.0)\"\n")
    scene = load_scene(write("screen_scene.yaml", "customlit_scene: 1\nmesh: {type: plane, size: 20}\n"
                                                  "camera: {position: [0, 3, 0], target: [0, 0, 0], up: [0, 0, -1]}\n"
                                                  "background: [0, 0, 0]\n"))
    frame = Renderer(scene, (40, 30)).render(compile_graph(load_graph(str(graph))), scene_keywords(scene))
    rgb = frame.hdr[::-1]  # row 0 at the bottom, as screen positions count
    x, y = np.meshgrid((np.arange(40) + 0.5) / 40, (np.arange(30) + 0.5) / 30)
    assert np.abs(rgb[..., 0] - x).max() < 1e-5
    assert np.abs(rgb[..., 1] - y).max() < 1e-5


HLSL_MODELS = ("lit", "hair", "cloth", "skin", "unlit")


def test_the_vertex_stage_compiles_as_hlsl_against_urp_for_every_model(run_cli, write):
    paths = [write(f"h_{m}.yaml", VERTEX_GRAPH.format(model=m)) for m in HLSL_MODELS]
    code, out, err = run_cli("check", *paths, "--variants", "default", "--language", "hlsl")
    assert code == 0, out + err
    m = re.search(r"(\d+) variants compiled, 0 failed", out)
    assert m and int(m.group(1)) >= len(HLSL_MODELS) * 5, out


def test_watch_takes_the_time_too(run_cli, write, tmp_path):
    scene = write("card.yaml", CARD_SCENE)
    images = []
    for t in ("0", "1.5"):
        out = tmp_path / f"w{t}.png"
        code, _out, err = run_cli("watch", FOLIAGE, "--scene", scene, "--out", out, "--size", "48", "48",
                                  "--time", t, "--renders", "1")
        assert code == 0, err
        images.append(out.read_bytes())
    assert images[0] != images[1]


def test_a_fragment_only_value_inside_a_sub_graph_points_into_it_and_at_the_using_node(run_cli, write, tmp_path):
    write("sub/d.yaml", "customlit: 1\nsubgraph: D\ninputs:\n  P: {type: float3}\nnodes:\n"
                        "  dd: {type: Expression, expr: \"ddx(P) * 0.1\"}\n"
                        "outputs:\n  Out: {type: float3, value: dd}\n")
    user = write("user.yaml", "customlit: 1\nshader: CustomLit/User\nlighting: {model: lit}\nnodes:\n"
                              "  d: {type: SubGraph, graph: sub/d.yaml, P: positionWS}\n"
                              "inputs:\n  VertexOffset: d.Out\n")
    err = _error(run_cli, user, tmp_path)
    assert f"{tmp_path / 'sub' / 'd.yaml'}:6:33: error: value 'd_dd' reads a screen-space derivative (ddx)" in err, err
    assert f"{user}:5:3: note: reached through value 'd'" in err
    ok = user.read_text().replace("VertexOffset", "Emission")
    code, _out, err = run_cli("build", write("user_ok.yaml", ok), "--out", tmp_path / "ok")
    assert code == 0, err


def test_the_custom_model_takes_the_vertex_ports_too(write):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.render.context import gl_context
    from customlit.targets.glsl import glsl_programs
    from customlit.targets.urp import urp_output

    text = (ROOT / "graphs" / "toon.yaml").read_text().replace("file: ../textures/", f"file: {ROOT}/textures/")
    graph = write("toon_sway.yaml", text + "  VertexOffset:  \"float3(0.0, 0.1 * sin(time + positionWS.x), 0.0)\"\n")
    cg = compile_graph(load_graph(str(graph)))
    assert cg.spec.name == "custom" and cg.vertex is not None
    assert urp_output(cg).shader.count("CL_VertexSurface(input.positionOS.xyz") == 6  # with MotionVectors
    ctx = gl_context()
    for prog in glsl_programs(cg).values():
        ctx.program(vertex_shader=prog.vertex, fragment_shader=prog.fragment).release()
