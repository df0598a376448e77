"""Shader Graph's node library (issue 23, item 4): each node through the surface probe, in the
GLSL emitter's code and the executed HLSL, against a numpy reference of Unity's generated code
on random inputs."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import ROOT
from customlit.compile.pipeline import compile_graph
from customlit.defs.nodes import NODES
from customlit.errors import CustomLitError
from customlit.graph.loader import load_graph
from customlit.render.hlsl_exec import spirv_cross
from customlit.render.surface_probe import WIDTH, surface_probe

LANGUAGES = ["glsl", pytest.param("hlsl", marks=pytest.mark.skipif(spirv_cross() is None, reason="no spirv-cross"))]
N = 2048
F = np.float32


def graph(tmp_path, nodes: str, base: str, extra: str = "") -> str:
    """A graph file per text (the probe caches compiled graphs by path)."""
    import hashlib

    text = nodes + base + extra
    path = tmp_path / f"nodes_{hashlib.sha256(text.encode()).hexdigest()[:12]}.yaml"
    path.write_text("customlit: 1\nshader: CustomLit/NodeProbe\nlighting: {model: unlit}\n" + extra
                    + "nodes:\n" + nodes + f"inputs:\n  BaseColor: \"{base}\"\n")
    return str(path)


def rng_samples(seed: int = 7, lo: float = -2.0, hi: float = 2.0) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    return {k: rng.uniform(lo, hi, (N, d)).astype(F) for k, d in
            (("uv0", 2), ("uv1", 2), ("uv2", 2), ("uv3", 2), ("color", 4), ("positionWS", 3))}


def close(got: np.ndarray, want: np.ndarray, rtol: float = 1e-5, atol: float = 1e-6) -> None:
    np.testing.assert_allclose(got, want, rtol=rtol, atol=atol)


@pytest.mark.parametrize("language", LANGUAGES)
def test_tiling_and_offset_rotate_and_polar_coordinates(tmp_path, language):
    g = graph(tmp_path, "  t: {type: TilingAndOffset, UV: uv0, Tiling: uv1, Offset: uv2}\n"
                        "  r: {type: Rotate, UV: uv0, Center: uv1, Rotation: uv2.x}\n"
                        "  d: {type: Rotate, UV: uv0, Center: uv1, Rotation: uv2.y, unit: degrees}\n"
                        "  p: {type: PolarCoordinates, UV: uv0, Center: uv1, RadialScale: uv2.x, LengthScale: uv2.y}\n",
              "float3(0.0, 0.0, 0.0)")
    s = rng_samples()
    uv, c, k = (s[n].astype(np.float64) for n in ("uv0", "uv1", "uv2"))
    s["uv2"][:, 1] *= 90.0
    k[:, 1] *= 90.0

    def rotate(rad):
        co, si = np.cos(rad), np.sin(rad)
        d = uv - c
        return np.stack([d[:, 0] * co + d[:, 1] * si, -d[:, 0] * si + d[:, 1] * co], 1) + c

    delta = uv - c
    polar = np.stack([np.linalg.norm(delta, axis=1) * 2 * k[:, 0],
                      np.arctan2(delta[:, 0], delta[:, 1]) * (1.0 / 6.28) * k[:, 1]], 1)
    for expr, want in (("t", uv * c + k), ("r", rotate(k[:, 0])), ("d", rotate(k[:, 1] * np.pi / 180.0)),
                       ("p", polar)):
        g2 = graph(tmp_path, open(g).read().split("nodes:\n")[1].split("inputs:")[0], f"float3({expr}, 0.0)")
        close(surface_probe(g2, s, language=language)[:, :2], want, atol=2e-5)


@pytest.mark.parametrize("language", LANGUAGES)
@pytest.mark.parametrize("invert", ["y", "x", "none", "xy"])
def test_flipbook(tmp_path, language, invert):
    g = graph(tmp_path, f"  f: {{type: Flipbook, UV: uv0, Width: 4, Height: 3, Tile: uv1.x, invert: {invert}}}\n",
              "float3(f, 0.0)")
    s = rng_samples()
    s["uv0"] = np.abs(s["uv0"]) / 2
    s["uv1"][:, 0] = np.abs(s["uv1"][:, 0]) * 10  # tiles 0..20, wrapping past 12
    uv, tile = s["uv0"].astype(np.float64), s["uv1"][:, 0].astype(np.float64)
    ix, iy = float("x" in invert), float("y" in invert)
    w, h = 4.0, 3.0
    tile = np.floor(np.fmod(tile + 0.00001, w * h))
    base = np.floor((tile + 0.5) / w)
    tx = ix * w - ((tile - w * base) + ix) if ix else tile - w * base
    ty = iy * h - (base + iy) if iy else base
    want = (uv + np.stack([tx, ty], 1)) / np.array([w, h])
    close(surface_probe(g, s, language=language)[:, :2], want)


@pytest.mark.parametrize("language", LANGUAGES)
def test_normal_blend_default_and_reoriented_and_normal_strength(tmp_path, language):
    nodes = ("  b: {type: NormalBlend, A: vertexColor.xyz, B: positionWS}\n"
             "  r: {type: NormalBlend, A: vertexColor.xyz, B: positionWS, mode: reoriented}\n"
             "  k: {type: NormalStrength, In: positionWS, Strength: uv0.x}\n")
    s = rng_samples()
    s["color"][:, 2] = np.abs(s["color"][:, 2]) + 0.2  # z > 0: tangent-space normals
    a, b = s["color"][:, :3].astype(np.float64), s["positionWS"].astype(np.float64)
    st = s["uv0"][:, 0].astype(np.float64)
    whiteout = np.concatenate([a[:, :2] + b[:, :2], a[:, 2:] * b[:, 2:]], 1)
    whiteout /= np.linalg.norm(whiteout, axis=1, keepdims=True)
    t = a + [0.0, 0.0, 1.0]
    u = b * [-1.0, -1.0, 1.0]
    rnm = t / t[:, 2:] * np.sum(t * u, 1, keepdims=True) - u
    strength = np.concatenate([b[:, :2] * st[:, None], (1.0 + (b[:, 2] - 1.0) * np.clip(st, 0, 1))[:, None]], 1)
    for expr, want in (("b", whiteout), ("r", rnm), ("k", strength)):
        close(surface_probe(graph(tmp_path, nodes, expr), s, language=language), want, rtol=1e-5, atol=2e-6)


def _f32_value_noise(uv: np.ndarray) -> np.ndarray:
    def rnd(c):
        return np.modf(np.sin(c[:, 0] * F(12.9898) + c[:, 1] * F(78.233)).astype(F) * F(43758.5453))[0] % F(1.0)

    i = np.floor(uv)
    f = uv - i
    f = f * f * (F(3.0) - F(2.0) * f)
    r = [rnd(i + np.array(o, F)) for o in ((0, 0), (1, 0), (0, 1), (1, 1))]

    def mix(a, b, t):
        return (F(1.0) - t) * a + t * b

    return mix(mix(r[0], r[1], f[:, 0]), mix(r[2], r[3], f[:, 0]), f[:, 1])


def _gradient_dir(p: np.ndarray) -> np.ndarray:
    p = np.fmod(p, 289.0)
    x = np.fmod((34 * p[:, 0] + 1) * p[:, 0], 289.0) + p[:, 1]
    x = np.fmod((34 * x + 1) * x, 289.0)
    x = (x / 41.0) % 1.0 * 2 - 1
    d = np.stack([x - np.floor(x + 0.5), np.abs(x) - 0.5], 1)
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def _voronoi(uv: np.ndarray, angle: float, density: float) -> np.ndarray:
    """In float32, as the shader computes it (the hash's sin() argument reaches hundreds)."""
    g = np.floor(uv * F(density))
    f = uv * F(density) - g
    best = np.tile(np.array([8.0, 0.0], F), (len(uv), 1))
    m = np.array([[15.27, 47.63], [99.41, 89.98]], F)
    for y in (-1, 0, 1):
        for x in (-1, 0, 1):
            lat = np.array([x, y], F)
            q = ((lat + g) @ m).astype(F)
            q = np.modf(np.sin(q) * F(46839.32))[0] % F(1.0)
            off = np.stack([np.sin(q[:, 1] * F(angle)) * F(0.5) + F(0.5),
                            np.cos(q[:, 0] * F(angle)) * F(0.5) + F(0.5)], 1)
            d = np.linalg.norm(lat + off - f, axis=1)
            better = d < best[:, 0]
            best[better] = np.stack([d, off[:, 0]], 1)[better]
    return best


@pytest.mark.parametrize("language", LANGUAGES)
def test_gradient_noise_matches_shader_graphs_definition(tmp_path, language):
    """The hash is exact integer arithmetic below 2^24, so float32 and float64 agree."""
    g = graph(tmp_path, "  n: {type: GradientNoise, UV: uv0, Scale: 10}\n", "n")
    s = rng_samples(lo=-3.0, hi=3.0)
    p = s["uv0"].astype(np.float64) * 10
    ip, fp = np.floor(p), p - np.floor(p)
    d = {o: np.sum(_gradient_dir(ip + o) * (fp - o), 1) for o in ((0, 0), (0, 1), (1, 0), (1, 1))}
    w = fp ** 3 * (fp * (fp * 6 - 15) + 10)

    def mix(a, b, t):
        return a + (b - a) * t

    want = mix(mix(d[0, 0], d[0, 1], w[:, 1]), mix(d[1, 0], d[1, 1], w[:, 1]), w[:, 0]) + 0.5
    close(surface_probe(g, s, language=language)[:, 0], want, atol=2e-5)


@pytest.mark.parametrize("language", LANGUAGES)
def test_simple_noise_and_voronoi_match_shader_graphs_legacy_sine_hash(tmp_path, language):
    """frac(sin(x) * 43758.5453) magnifies the last bits of sin() and of its argument tens of
    thousands of times, and no two sin() implementations agree to the last bit (Unity added its
    Deterministic hash for that), so a numpy reference in float32 cannot match every sample to
    1e-5. Measured on llvmpipe: Simple Noise 58 % of samples within 1e-5, 97 % within 1e-3, all
    within 2e-3; Voronoi 80 % within 1e-5 (the rest pick another cell's random point)."""
    g = graph(tmp_path, "  n: {type: SimpleNoise, UV: uv0, Scale: 7.3}\n"
                        "  v: {type: Voronoi, UV: uv1, AngleOffset: 2.0, CellDensity: 5.0}\n",
              "float3(n, v.Out, v.Cells)")
    s = rng_samples(lo=-1.0, hi=1.0)
    uv = s["uv0"]
    want_n = sum(_f32_value_noise((uv * F(7.3) / F(2.0 ** o)).astype(F)) * F(0.5 ** (3 - o)) for o in range(3))
    want_v = _voronoi(s["uv1"], 2.0, 5.0)
    got = surface_probe(g, s, language=language)
    err = np.abs(got[:, 0] - want_n)
    assert np.mean(err < 1e-5) > 0.5 and np.mean(err < 1e-3) > 0.95 and err.max() < 1e-2
    for col in (1, 2):
        assert np.mean(np.isclose(got[:, col], want_v[:, col - 1], rtol=1e-5, atol=1e-6)) > 0.75
    assert np.all((got >= 0.0) & (got <= 1.5))


@pytest.mark.parametrize("language", LANGUAGES)
def test_camera_object_main_light_and_screen_position(tmp_path, language):
    rng = np.random.default_rng(3)
    m = np.eye(4)
    m[:3, :3] = np.diag([2.0, 0.5, 3.0]) @ np.linalg.qr(rng.normal(size=(3, 3)))[0]
    m[:3, 3] = [1.0, -2.0, 0.5]
    vp = rng.normal(size=(4, 4)) * 0.2 + np.eye(4)
    vp[3] = [0.05, -0.02, -0.3, 4.0]
    view = np.eye(4)
    view[:3, :3] = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    light = np.array([0.3, 0.8, -0.52])
    screen = (640.0, 360.0)

    def flat(a):  # HLSL's row-major float4x4 as moderngl takes it: column-major
        return tuple(float(x) for x in a.T.reshape(-1))

    uniforms = {"unity_ObjectToWorld": flat(m), "unity_MatrixVP": flat(vp), "unity_MatrixV": flat(view),
                "_MainLightPosition": (*light, 0.0), "_WorldSpaceCameraPos": (0.5, 1.5, -2.5),
                "_ProjectionParams": (-1.0, 0.1, 250.0, 1 / 250.0),
                "_ScreenParams": (*screen, 1 + 1 / screen[0], 1 + 1 / screen[1])}
    nodes = ("  o: {type: Object}\n  c: {type: Camera}\n  l: {type: MainLightDirection}\n"
             + "".join(f"  s_{mode}: {{type: ScreenPosition, mode: {mode}}}\n"
                       for mode in ("default", "raw", "center", "tiled", "pixel")))
    s = {"positionWS": rng.uniform(-2, 2, (N, 3)).astype(F)}
    cs = np.concatenate([s["positionWS"], np.ones((N, 1), F)], 1) @ vp.T
    raw = np.stack([cs[:, 0] * 0.5 + cs[:, 3] * 0.5, cs[:, 1] * 0.5 * -1.0 + cs[:, 3] * 0.5, cs[:, 2], cs[:, 3]], 1)
    ndc = raw[:, :2] / raw[:, 3:]
    center = ndc * 2 - 1
    tiled = np.stack([center[:, 0] * screen[0] / screen[1], center[:, 1]], 1) % 1.0
    scale = np.linalg.norm(m[:3, :3], axis=0)
    cases = [("o.Position", np.broadcast_to(m[:3, 3], (N, 3))), ("o.Scale", np.broadcast_to(scale, (N, 3))),
             ("c.Position", np.broadcast_to([0.5, 1.5, -2.5], (N, 3))),
             ("c.Direction", np.broadcast_to(-view[2, :3], (N, 3))),
             ("float3(c.NearPlane, c.FarPlane, c.ZBufferSign)", np.broadcast_to([0.1, 250.0, -1.0], (N, 3))),
             ("l", np.broadcast_to(-light, (N, 3))), ("s_raw.xyz", raw[:, :3]), ("float3(s_raw.w, s_default.xy)",
              np.concatenate([raw[:, 3:], ndc], 1)), ("float3(s_center.xy, s_default.z)",
              np.concatenate([center, np.zeros((N, 1))], 1)), ("float3(s_pixel.xy, 0.0)",
              np.concatenate([ndc * screen, np.zeros((N, 1))], 1))]
    for expr, want in cases:
        got = surface_probe(graph(tmp_path, nodes, expr), s, uniforms=uniforms, language=language)
        close(got, want, rtol=1e-5, atol=1e-5)
    got = surface_probe(graph(tmp_path, nodes, "float3(s_tiled.xy, 0.0)"), s, uniforms=uniforms, language=language)
    # frac() near an integer: 0.9999 and 0.0001 are one value apart by a rounding.
    err = np.abs(got[:, :2] - tiled)
    assert np.all(np.minimum(err, 1 - err) < 1e-4)


# ---- nodes that sample a texture ----------------------------------------------------------------

SIZE = 16
TEXTURE_HEAD = "properties:\n  _Tex: {type: texture2d, default: grey, attributes: [Linear]}\n"


def texture_file(tmp_path, seed: int = 11) -> tuple[str, np.ndarray]:
    """A random RGBA8 texture, saved as PNG, and its texels in GL order (row 0 at v = 0) as the
    shader reads them (a Linear texture: no sRGB decode)."""
    from PIL import Image

    rng = np.random.default_rng(seed)
    texels = rng.integers(0, 256, (SIZE, SIZE, 4), dtype=np.uint8)
    texels[..., 3] = 255  # plain RGB data: UnpackNormal reads a * r = r
    path = tmp_path / f"tex{seed}.png"
    Image.fromarray(texels[::-1]).save(path)
    return str(path), texels.astype(np.float64) / 255.0


def bilinear(texels: np.ndarray, uv: np.ndarray) -> np.ndarray:
    """GL's linear filter with repeat wrap, no mipmaps (the probe binds none)."""
    h, w = texels.shape[:2]
    x, y = uv[:, 0] * w - 0.5, uv[:, 1] * h - 0.5
    x0, y0 = np.floor(x), np.floor(y)
    fx, fy = (x - x0)[:, None], (y - y0)[:, None]
    x0, y0 = x0.astype(int) % w, y0.astype(int) % h
    x1, y1 = (x0 + 1) % w, (y0 + 1) % h
    t = texels
    return (t[y0, x0] * (1 - fx) + t[y0, x1] * fx) * (1 - fy) + (t[y1, x0] * (1 - fx) + t[y1, x1] * fx) * fy


def unit(a: np.ndarray) -> np.ndarray:
    return a / np.linalg.norm(a, axis=1, keepdims=True)


@pytest.mark.parametrize("language", LANGUAGES)
def test_triplanar_default_and_normal(tmp_path, language):
    """Measured on llvmpipe: 3e-6 at most for the colour (filtered texels of about 0.5), 1.3e-5 for
    the normal, where UnpackNormal's sqrt(1 - x^2 - y^2) magnifies a filtering rounding near z = 0."""
    path, texels = texture_file(tmp_path)
    rng = np.random.default_rng(2)
    s = {"positionWS": rng.uniform(-2, 2, (N, 3)).astype(F), "normalWS": unit(rng.normal(size=(N, 3))).astype(F),
         "uv0": rng.uniform(0.5, 3.0, (N, 2)).astype(F)}
    tangent = unit(np.cross(s["normalWS"], [0.0, 0.0, 1.0]))
    s["tangentWS"] = np.concatenate([tangent, np.ones((N, 1))], 1).astype(F)
    nodes = ("  t: {type: Triplanar, texture: _Tex, Tile: uv0.x, Blend: uv0.y}\n"
             "  n: {type: Triplanar, texture: _Tex, texture_type: normal, Tile: uv0.x, Blend: uv0.y}\n")
    p, nrm = s["positionWS"].astype(np.float64), s["normalWS"].astype(np.float64)
    tile, blend = s["uv0"][:, :1].astype(np.float64), s["uv0"][:, 1:].astype(np.float64)
    uv = p * tile
    b = np.abs(nrm) ** blend
    b /= b.sum(1, keepdims=True)
    x, y, z = (bilinear(texels, uv[:, axes]) for axes in ([2, 1], [0, 2], [0, 1]))
    want = x * b[:, :1] + y * b[:, 1:2] + z * b[:, 2:]
    for expr, cols in (("t.rgb", slice(0, 3)), ("float3(t.a, 0.0, 0.0)", slice(3, 4))):
        got = surface_probe(graph(tmp_path, nodes, expr, TEXTURE_HEAD), s, material={"_Tex": path}, language=language)
        close(got[:, : cols.stop - cols.start], want[:, cols], rtol=1e-5, atol=5e-6)

    def unpack(t):  # UnpackNormal of RGB data (a = 1): xy from (a * r, g), z rebuilt
        xy = np.stack([t[:, 3] * t[:, 0], t[:, 1]], 1) * 2 - 1
        return np.concatenate([xy, np.sqrt(np.maximum(1 - np.clip((xy ** 2).sum(1), 0, 1), 0))[:, None]], 1)

    nx, ny, nz = unpack(x), unpack(y), unpack(z)
    nx = np.concatenate([nx[:, :2] + nrm[:, [2, 1]], np.abs(nx[:, 2:]) * nrm[:, :1]], 1)
    ny = np.concatenate([ny[:, :2] + nrm[:, [0, 2]], np.abs(ny[:, 2:]) * nrm[:, 1:2]], 1)
    nz = np.concatenate([nz[:, :2] + nrm[:, [0, 1]], np.abs(nz[:, 2:]) * nrm[:, 2:]], 1)
    world = unit(nx[:, [2, 1, 0]] * b[:, :1] + ny[:, [0, 2, 1]] * b[:, 1:2] + nz * b[:, 2:])
    bitangent = np.cross(nrm, tangent)
    want_n = np.stack([(world * tangent).sum(1), (world * bitangent).sum(1), (world * nrm).sum(1)], 1)
    got = surface_probe(graph(tmp_path, nodes, "n.xyz", TEXTURE_HEAD), s, material={"_Tex": path}, language=language)
    close(got, want_n, rtol=1e-5, atol=3e-5)


def _view_ts(rng) -> np.ndarray:
    """Tangent-space view directions above the surface (z > 0.2)."""
    v = rng.normal(size=(N, 3))
    v[:, 2] = np.abs(v[:, 2]) + 0.2 * np.linalg.norm(v, axis=1)
    return unit(v)


def _frame_samples(view: np.ndarray, uv: np.ndarray) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """Fragment samples at the origin whose tangent frame is the world axes, so viewDirTS is the
    view direction, and the camera position that gives it."""
    return {"positionWS": np.zeros((N, 3), F), "normalWS": np.tile([0.0, 0.0, 1.0], (N, 1)).astype(F),
            "tangentWS": np.tile([1.0, 0.0, 0.0, 1.0], (N, 1)).astype(F), "uv0": uv.astype(F)}, view[0] * 3.0


@pytest.mark.parametrize("language", LANGUAGES)
def test_parallax_mapping(tmp_path, language):
    path, texels = texture_file(tmp_path, seed=12)
    rng = np.random.default_rng(4)
    uv = rng.uniform(-1, 2, (N, 2))
    nodes = "  p: {type: ParallaxMapping, heightmap: _Tex, Amplitude: 7.0, UVs: uv0}\n"
    g = graph(tmp_path, nodes, "float3(p, 0.0)", TEXTURE_HEAD)
    h = bilinear(texels, uv)[:, 1] * 0.07 - 0.07 / 2  # channel g, Amplitude 7 cm
    for _ in range(3):  # the view direction comes from the camera, a uniform: three draws
        view = np.repeat(_view_ts(rng)[:1], N, 0)
        s, cam = _frame_samples(view, uv)
        got = surface_probe(g, s, material={"_Tex": path}, uniforms={"_WorldSpaceCameraPos": tuple(map(float, cam))},
                            language=language)
        v = view.copy()
        v[:, 2] += 0.42
        close(got[:, :2], uv + h[:, None] * v[:, :2] / v[:, 2:], rtol=1e-5, atol=1e-6)


def _pom_reference(texels, uv, view, amplitude, steps, channel):
    """Core's ParallaxOcclusionMapping with Shader Graph's node code around it (tiling 1, primitive
    size 1, object scale 1, LOD 0), vectorised: a sample's loop ends where its own would."""
    amp = amplitude * 0.01
    vuv = unit(np.concatenate([view[:, :2] * amp, view[:, 2:]], 1))
    step = 1.0 / steps
    per_step = step * (vuv[:, :2] / -vuv[:, 2:])

    def height(o):
        return bilinear(texels, uv + o)[:, channel]

    n = len(uv)
    cur = per_step.copy()
    prev_h, cur_h = height(np.zeros((n, 2))), height(cur)
    ray = np.full(n, 1.0 - step)
    active = np.ones(n, bool)
    for _ in range(steps):
        active &= ~(cur_h > ray)
        prev_h = np.where(active, cur_h, prev_h)
        ray = np.where(active, ray - step, ray)
        cur = np.where(active[:, None], cur + per_step, cur)
        cur_h = np.where(active, height(cur), cur_h)
    pt0, pt1 = ray + step, ray.copy()
    d0, d1 = pt0 - prev_h, pt1 - cur_h
    offset = np.zeros((n, 2))
    going = np.ones(n, bool)
    for _ in range(3):
        ih = (pt0 * d1 - pt1 * d0) / (d1 - d0)
        offset = np.where(going[:, None], (1 - ih)[:, None] * per_step * steps, offset)
        cur_h = np.where(going, height(offset), cur_h)
        delta = ih - cur_h
        going &= ~((delta >= -0.01) & (delta <= 0.01))
        low, high = going & (delta < 0), going & ~(delta < 0)
        d1, pt1 = np.where(low, delta, d1), np.where(low, ih, pt1)
        d0, pt0 = np.where(high, delta, d0), np.where(high, ih, pt0)
    return uv + offset, (amp - cur_h * amp) / np.maximum(view[:, 2], 0.0001)


@pytest.mark.parametrize("language", LANGUAGES)
def test_parallax_occlusion_mapping(tmp_path, language):
    path, texels = texture_file(tmp_path, seed=13)
    rng = np.random.default_rng(6)
    uv = rng.uniform(-1, 2, (N, 2))
    view = np.repeat(_view_ts(rng)[:1], N, 0)
    s, cam = _frame_samples(view, uv)
    nodes = "  pom: {type: ParallaxOcclusionMapping, heightmap: _Tex, Amplitude: 30.0, Steps: 8, UVs: uv0}\n"
    got = surface_probe(graph(tmp_path, nodes, "float3(pom.ParallaxUVs, pom.PixelDepthOffset)", TEXTURE_HEAD), s,
                        material={"_Tex": path}, uniforms={"_WorldSpaceCameraPos": tuple(map(float, cam))},
                        language=language)
    want_uv, want_depth = _pom_reference(texels, uv, view, 30.0, 8, 0)
    ok = np.isclose(got[:, :2], want_uv, rtol=1e-5, atol=1e-6).all(1)
    ok &= np.isclose(got[:, 2], want_depth, rtol=1e-5, atol=1e-6)
    # A height within a filtering rounding of the ray's may end the search one step apart.
    assert ok.mean() > 0.99, ok.mean()
    assert np.abs(got[:, :2] - uv).max() > 0.01  # the march moved the UVs


# ---- Transform ----------------------------------------------------------------------------------

TRANSFORM_CASES = [(f, t, "position") for f in ("object", "world", "view", "tangent", "absolute_world")
                   for t in ("object", "world", "view", "tangent") if f != t] + \
    [(f, t, c) for c in ("direction", "normal") for f, t in (("object", "world"), ("world", "object"),
                                                             ("view", "world"), ("world", "view"),
                                                             ("tangent", "world"), ("world", "tangent"),
                                                             ("object", "tangent"), ("view", "absolute_world"))]


def _transform_reference(x, source, target, conversion, m, view, frame, pos):
    """numpy's Transform: via world; normals by the inverse transpose; unit directions and normals."""
    minv = np.linalg.inv(m)

    def apply(mat, v, w):
        return (np.concatenate([v, np.full((len(v), 1), w)], 1) @ mat.T)[:, :3]

    def to_world(v):
        if source in ("world", "absolute_world"):
            return v
        if source == "object":
            return apply(m, v, 1.0) if conversion == "position" else (
                v @ minv[:3, :3] if conversion == "normal" else v @ m[:3, :3].T)
        if source == "view":
            return apply(np.linalg.inv(view), v, 1.0 if conversion == "position" else 0.0)
        w = np.einsum("ni,nij->nj", v, frame)
        return w + pos if conversion == "position" else w

    def from_world(w):
        if target in ("world", "absolute_world"):
            return w
        if target == "object":
            return apply(minv, w, 1.0) if conversion == "position" else (
                w @ m[:3, :3] if conversion == "normal" else w @ minv[:3, :3].T)
        if target == "view":
            return apply(view, w, 1.0 if conversion == "position" else 0.0)
        return np.einsum("nij,nj->ni", frame, w - pos if conversion == "position" else w)

    out = from_world(to_world(x))
    return out if conversion == "position" else unit(out)


@pytest.mark.parametrize("language", LANGUAGES)
def test_transform_between_every_space(tmp_path, language):
    rng = np.random.default_rng(8)
    m = np.eye(4)
    m[:3, :3] = np.linalg.qr(rng.normal(size=(3, 3)))[0] @ np.diag([1.5, 0.7, 2.0])
    m[:3, 3] = [0.5, -1.0, 2.0]
    view = np.eye(4)
    view[:3, :3] = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    view[:3, 3] = [0.3, 0.2, -4.0]
    normal = unit(rng.normal(size=(N, 3)))
    tangent = unit(np.cross(normal, unit(rng.normal(size=(N, 3)))))
    frame = np.stack([tangent, np.cross(normal, tangent), normal], 1)  # rows tangent, bitangent, normal
    s = {"color": np.concatenate([rng.uniform(-2, 2, (N, 3)), np.ones((N, 1))], 1).astype(F),
         "positionWS": rng.uniform(-2, 2, (N, 3)).astype(F), "normalWS": normal.astype(F),
         "tangentWS": np.concatenate([tangent, np.ones((N, 1))], 1).astype(F)}

    def flat(a):
        return tuple(float(v) for v in a.T.reshape(-1))

    uniforms = {"unity_ObjectToWorld": flat(m), "unity_WorldToObject": flat(np.linalg.inv(m)),
                "unity_MatrixV": flat(view)}
    x = s["color"][:, :3].astype(np.float64)
    for f, t, c in TRANSFORM_CASES:
        node = f"  x: {{type: Transform, In: vertexColor.xyz, from: {f}, to: {t}, conversion: {c}}}\n"
        got = surface_probe(graph(tmp_path, node, "x"), s, uniforms=uniforms, language=language)
        want = _transform_reference(x, f, t, c, m, view, frame, s["positionWS"].astype(np.float64))
        try:
            close(got, want, rtol=1e-5, atol=1e-5)
        except AssertionError as exc:
            raise AssertionError(f"Transform {f} -> {t} ({c})") from exc


@pytest.mark.parametrize("language", LANGUAGES)
@pytest.mark.parametrize("space", ["tangent", "world"])
def test_normal_from_height(tmp_path, language, space):
    """Position and height linear in the probe texel's coordinates, so ddx and ddy (differences to
    the neighbouring texel) are the slopes, the same for every sample. A derivative is a float32
    difference of values up to 1024 texels' slope large, so it holds to about 1024 * 2^-24 = 6e-5
    of itself: the tolerance is 1e-4."""
    rng = np.random.default_rng(9)
    n = 2 * WIDTH
    tx, ty = (np.arange(n) % WIDTH)[:, None], (np.arange(n) // WIDTH)[:, None]
    a, b = rng.normal(size=3) * 0.01, rng.normal(size=3) * 0.01  # world units per texel
    c, d = rng.normal() * 0.05, rng.normal() * 0.05  # height per texel
    normal = unit(np.cross(a, b)[None] + rng.normal(size=(1, 3)) * 0.1)
    tangent = unit(np.cross(normal, [[0.3, 0.9, 0.1]]))
    s = {"positionWS": (tx * a + ty * b).astype(F),
         "uv0": np.concatenate([tx * c + ty * d, np.zeros((n, 1))], 1).astype(F),
         "normalWS": np.repeat(normal, n, 0).astype(F),
         "tangentWS": np.repeat(np.concatenate([tangent, [[1.0]]], 1), n, 0).astype(F)}
    g = graph(tmp_path, f"  h: {{type: NormalFromHeight, In: uv0.x, Strength: 2.0, output_space: {space}}}\n", "h")
    got = surface_probe(g, s, language=language)
    nrm = normal[0]
    cross_x, cross_y = np.cross(nrm, a), np.cross(b, nrm)
    det = np.dot(a, cross_y)
    surf = np.sign(det) / max(abs(det), 1.192093e-15) * (c * cross_y + d * cross_x)
    out = unit((nrm - 2.0 * surf)[None])[0]
    if space == "tangent":
        frame = np.stack([tangent[0], np.cross(nrm, tangent[0]), nrm])
        out = frame @ out
    close(got, np.broadcast_to(out, (n, 3)), rtol=1e-4, atol=1e-4)


# ---- the sample graph ---------------------------------------------------------------------------

SHADER_GRAPH_NODES = {"TilingAndOffset", "Rotate", "PolarCoordinates", "Flipbook", "Triplanar", "ParallaxMapping",
                      "ParallaxOcclusionMapping", "NormalFromHeight", "NormalBlend", "NormalStrength", "SimpleNoise",
                      "GradientNoise", "Voronoi", "Transform", "Remap", "Fresnel", "MainLightDirection", "Camera",
                      "Object", "ScreenPosition"}


def test_the_sample_graph_uses_every_shader_graph_node_and_a_shared_hlsl_file():
    assert SHADER_GRAPH_NODES <= set(NODES)
    g = load_graph(str(ROOT / "graphs" / "shadergraph_nodes.yaml"))
    used = {n.type for n in g.nodes.values()}
    assert SHADER_GRAPH_NODES <= used, sorted(SHADER_GRAPH_NODES - used)
    assert any(n.type == "CustomFunction" and "file" in n.params for n in g.nodes.values())


@pytest.mark.parametrize("profile", ["urp14", "urp17", "urp17.1"])
def test_the_sample_graph_compiles_pairwise_for_every_profile(run_cli, profile):
    """Both languages: GLSL through glslang and the GL driver, HLSL against the URP stub."""
    code, out, err = run_cli("check", ROOT / "graphs" / "shadergraph_nodes.yaml", "--variants", "pairwise",
                             "--profile", profile)
    assert code == 0, out + err
    assert out.strip().endswith(" 0 failed") and "variants compiled" in out


def test_a_fragment_only_node_in_the_vertex_stage_is_an_error_at_the_node(tmp_path):
    """NormalFromHeight differentiates across pixels; the error names the node's place in the
    graph, not a line of the package's node functions."""
    path = tmp_path / "v.yaml"
    path.write_text("customlit: 1\nshader: CustomLit/V\nlighting: {model: lit}\nnodes:\n"
                    "  h: {type: NormalFromHeight, In: uv0.x}\ninputs:\n  VertexOffset: \"h * 0.01\"\n")
    with pytest.raises(CustomLitError, match=r"screen-space derivative \(ddx\) in 'SG_NormalFromHeight'") as info:
        compile_graph(load_graph(str(path)), "urp17")
    assert info.value.pos.file == str(path) and info.value.pos.line == 5
