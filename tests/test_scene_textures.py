"""SceneColor and SceneDepth (issue 23 item 5): the preview copies the opaque colour and depth
after the opaque queue as URP's CopyColor/CopyDepth do, and a transparent surface reads them: a
refracted pixel is the opaque image's pixel it points at, the scene depth is the ground's
depth behind the water (raw, linear 01 and eye, against the camera's own projection of the
ground plane), and the depth fade is computed from both; the URP passes include URP's
declarations only where they are read, and what URP cannot provide is a positioned error."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import ROOT
from customlit.compile.pipeline import compile_graph
from customlit.graph.loader import load_graph
from customlit.render.preview import Renderer
from customlit.render.scene_yaml import load_scene
from customlit.targets.urp import urp_output

SIZE = (80, 60)
SHIFT = 12  # pixels the refraction test looks up: the back of the water sees the sky above the ground
HEAD = """\
customlit: 1
shader: CustomLit/SceneRead
lighting: {model: unlit}
surface: {blend: alpha, zwrite: false}
"""
_ALIVE: list = []  # the Renderer caches programs by id(cg): keep every graph alive


@pytest.fixture(scope="module", params=["glsl", "hlsl"])
def renderer(request):
    return Renderer(load_scene(str(ROOT / "scenes" / "water.yaml")), SIZE, request.param)


def _draw(renderer, write, body: str, name: str) -> np.ndarray:
    _ALIVE.append(compile_graph(load_graph(str(write(f"{name}.yaml", HEAD + body)))))
    return renderer.render(_ALIVE[-1], frozenset()).hdr[..., :3].astype(np.float64)


def _ground_hits(renderer) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per pixel centre (row 0 on top): the window depth GL writes for the scene's ground plane,
    its eye depth, and the water plane's (y = 0) eye depth, from the camera's own matrices."""
    scene, (w, h) = renderer.scene, SIZE
    view, proj = scene.camera.view_matrix(), scene.camera.projection_matrix(w / h)
    inv = np.linalg.inv(proj @ view)
    x = (np.arange(w) + 0.5) / w * 2 - 1
    y = 1 - (np.arange(h) + 0.5) / h * 2
    X, Y = np.meshgrid(x, y)
    def unproject(z):
        p = np.stack([X, Y, np.full_like(X, z), np.ones_like(X)], -1) @ inv.T
        return p[..., :3] / p[..., 3:]
    a, b = unproject(-1.0), unproject(1.0)
    d = b - a
    t6 = np.radians(6.0)
    n = np.array([0.0, np.cos(t6), np.sin(t6)])  # +Y rotated 6 degrees about X (scene: rotate [6, 0, 0])
    o = np.array([0.0, -0.35, 0.0])

    def hit(normal, origin):
        t = ((origin - a) @ normal) / (d @ normal)
        return a + d * t[..., None]

    def eye(p):
        return -(np.concatenate([p, np.ones(p.shape[:-1] + (1,))], -1) @ view.T)[..., 2]

    g = hit(n, o)
    clip = np.concatenate([g, np.ones(g.shape[:-1] + (1,))], -1) @ (proj @ view).T
    return clip[..., 2] / clip[..., 3] * 0.5 + 0.5, eye(g), eye(hit(np.array([0.0, 1.0, 0.0]), np.zeros(3)))


def _water(renderer, write) -> np.ndarray:
    return np.all(_draw(renderer, write, "nodes: {}\ninputs: {BaseColor: \"float3(7.0, 7.0, 7.0)\", Alpha: 1.0}\n",
                        "mark") == 7.0, axis=-1)


def test_a_refracted_pixel_is_the_opaque_pixel_it_points_at(renderer, write):
    water = _water(renderer, write)
    assert water.sum() > 1000
    opaque = _draw(renderer, write, "nodes: {}\ninputs: {BaseColor: \"float3(1.0, 0.0, 0.0)\", Alpha: 0.0}\n", "clear")
    body = f"""nodes:
  behind: {{type: SceneColor, uv: "screenPosition + float2(0.0, {SHIFT}.0 / {SIZE[1]}.0)"}}
inputs: {{BaseColor: behind, Alpha: 1.0}}
"""
    got = _draw(renderer, write, body, "refract")
    want = np.concatenate([opaque[:1].repeat(SHIFT, axis=0), opaque[:-SHIFT]], axis=0)  # row 0 is the top
    inner = water.copy()
    inner[:SHIFT + 1] = False
    err = np.abs(got - want)[inner]
    assert err.max() <= 1e-5 * np.abs(want[inner]).max(), err.max()
    # The shift shows: the back of the water reads the sky, not the ground under it.
    assert (np.abs(got - opaque)[inner].max(axis=-1) > 0.05).sum() > 20


def test_scene_depth_raw_linear01_and_eye_are_the_grounds_behind_the_water(renderer, write):
    water = _water(renderer, write)
    body = """nodes:
  raw: {type: SceneDepth, mode: raw}
  lin: {type: SceneDepth}
  eye: {type: SceneDepth, mode: eye}
inputs: {BaseColor: "float3(raw, lin, eye)", Alpha: 1.0}
"""
    got = _draw(renderer, write, body, "depth")
    d, eye, _water_eye = _ground_hits(renderer)
    cam = renderer.scene.camera
    n, f = float(cam.near), float(cam.far)
    on = water & (eye > 0)
    assert on.sum() > 1000
    # 24-bit depth: the copy holds the ground's depth to 2^-24, rasterised at float precision.
    assert np.abs(got[..., 0] - d)[on].max() < 2e-6
    raw = got[..., 0]
    lin = 1.0 / ((1.0 - f / n) * raw + f / n)  # Unity's Linear01Depth for a GL depth buffer
    np.testing.assert_allclose(got[..., 1][on], lin[on], rtol=1e-5)
    np.testing.assert_allclose(got[..., 2][on], (lin * f)[on], rtol=1e-5)
    np.testing.assert_allclose(got[..., 2][on], eye[on], rtol=2e-3)  # the quantised depth's eye depth


def test_depth_fade_is_the_water_depth_over_the_fade_distance(renderer, write):
    water = _water(renderer, write)
    body = """nodes:
  ground: {type: SceneDepth, mode: eye}
  fade: {type: Expression, expr: "saturate((ground - (-positionVS.z)) / 1.5)"}
inputs: {BaseColor: "float3(fade, 0.0, 0.0)", Alpha: 1.0}
"""
    got = _draw(renderer, write, body, "fade")[..., 0]
    _d, eye, water_eye = _ground_hits(renderer)
    want = np.clip((eye - water_eye) / 1.5, 0.0, 1.0)
    on = water & (eye > 0)
    assert np.abs(got - want)[on].max() < 3e-3
    assert np.ptp(want[on]) > 0.2  # the ground slopes under the water: the fade varies


def test_the_colour_pass_includes_urps_declarations_and_the_meta_pass_reads_the_fallback(write):
    g = write("w.yaml", HEAD + """nodes:
  behind: {type: SceneColor}
  depth: {type: SceneDepth, mode: eye}
inputs: {BaseColor: "behind * saturate(depth)", Alpha: 1.0}
""")
    shader = urp_output(compile_graph(load_graph(str(g)))).shader
    forward = shader.split('Name "ForwardLit"', 1)[1].split("ENDHLSL", 1)[0]
    meta = shader.split('Name "Meta"', 1)[1].split("ENDHLSL", 1)[0]
    assert '#include "Packages/com.unity.render-pipelines.universal/ShaderLibrary/DeclareOpaqueTexture.hlsl"' in forward
    assert '#include "Packages/com.unity.render-pipelines.universal/ShaderLibrary/DeclareDepthTexture.hlsl"' in forward
    assert "LinearEyeDepth(SampleSceneDepth(" in forward and "_ZBufferParams" in forward
    assert "DeclareOpaqueTexture" not in meta and "#define SampleSceneColor(uv) float3(0.0, 0.0, 0.0)" in meta
    assert "DeclareOpaqueTexture" not in shader.split('Name "ShadowCaster"', 1)[1].split("ENDHLSL", 1)[0]


@pytest.mark.parametrize("profile", ["urp14", "urp17", "urp17.1"])
def test_scene_reads_compile_pairwise_against_the_urp_stub(run_cli, profile):
    code, out, err = run_cli("check", ROOT / "graphs" / "water.yaml", "--variants", "pairwise", "--profile", profile)
    assert code == 0 and " 0 failed" in out + err, out + err


@pytest.mark.parametrize("surface, inputs, message", [
    ("{blend: opaque}", "{BaseColor: s}", "SampleSceneColor reads URP's _CameraOpaqueTexture, which exists only for "
     "surfaces drawn after the opaques; this surface is opaque"),
    ("{blend: alpha, alpha_clip: true}", "{BaseColor: s, Alpha: s.x, AlphaClip: 0.5}",
     "SampleSceneColor is read in the ShadowCaster pass, which URP draws before it copies _CameraOpaqueTexture"),
    ("{blend: alpha}", "{BaseColor: s, VertexOffset: \"s * 0.1\"}", "the scene colour"),
])
def test_a_read_urp_cannot_provide_is_a_positioned_error(run_cli, write, tmp_path, surface, inputs, message):
    g = write("bad.yaml", f"customlit: 1\nshader: X/Bad\nlighting: {{model: unlit}}\nsurface: {surface}\n"
              f"nodes:\n  s: {{type: SceneColor}}\ninputs: {inputs}\n")
    code, _, err = run_cli("build", g, "--out", tmp_path / "o")
    assert code == 2 and "Traceback" not in err, err
    assert message in err and err.startswith(f"{g}:6:"), err
    assert not (tmp_path / "o").exists()
