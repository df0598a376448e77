"""``sheen: zeltner`` (models/cloth/cloth.hlsl): Zeltner, Burley and Chiang's multiple-scattering LTC sheen.

* The probe against MaterialX's own GLSL (``mx_sheen_bsdf.glsl`` and ``lib/mx_microfacet_sheen.glsl``
  from the installed ``materialx`` wheel, loaded at test time and run through the project's GL
  context) on 10^5 random samples and the adversarial set of test_cloth.py, within the probe
  tolerances (``tests/probe_tolerance.py``'s ``LIT_TOLERANCE``);
* the probe against the numpy reference ``reference.cloth.zeltner_direct`` (same samples, test_cloth's
  tolerance with the float32 spread), the indirect term against ``zeltner_indirect``;
* the directional albedo within [0, 1] on a dense NoV x roughness grid (numpy and the GPU);
* 10^6 samples finite and non-negative; no table shipped; the default include header unchanged.
"""

from __future__ import annotations

import functools
import os
import re

import numpy as np
import pytest
from probe_tolerance import LIT_TOLERANCE, assert_probe_matches
from test_cloth import _f32, adversarial_samples, random_samples, variant

import customlit
from customlit.reference import cloth as rc
from customlit.reference.sh import project_sh9

ULP_REL = 2.0**-23
DIFFUSES = rc.DIFFUSES


def zeltner(**options):
    return variant(sheen="zeltner", **options)


def reference(s: dict, diffuse: str = "wrapped", **over) -> np.ndarray:
    p = dict(s, **over)
    return rc.zeltner_direct(p["N"], p["V"], p["L"], p["light_color"], p["attenuation"], p["BaseColor"],
                             p["Smoothness"], p.get("SheenColor"), p.get("SubsurfaceColor"), diffuse=diffuse)


def float32_spread(s: dict, diffuse: str, draws: int = 4, seed: int = 0) -> np.ndarray:
    """How far the float64 reference moves when N, V and L move by one float32 ulp (as test_cloth)."""
    rng = np.random.default_rng(seed)
    base = reference(s, diffuse)
    spread = np.zeros_like(base)
    for _ in range(draws):
        moved = {k: np.asarray(s[k], np.float64) * (1.0 + ULP_REL * rng.choice([-1.0, 1.0], size=s[k].shape))
                 for k in ("N", "V", "L")}
        spread = np.maximum(spread, np.abs(reference(s, diffuse, **moved) - base))
    return spread


# ---- Against the numpy reference -------------------------------------------------------------


@pytest.mark.parametrize("diffuse", DIFFUSES)
@pytest.mark.parametrize("kind", ["random", "adversarial"])
def test_zeltner_matches_reference(kind: str, diffuse: str) -> None:
    s = random_samples(100_000, seed=12) if kind == "random" else adversarial_samples()
    got = customlit.probe(zeltner(diffuse=diffuse), s)
    assert (got >= 0.0).all()
    assert_probe_matches(got, reference(s, diffuse), LIT_TOLERANCE, spread=float32_spread(s, diffuse),
                   ill_fraction=1e-3 if kind == "random" else 0.05)


def test_zeltner_is_finite_and_non_negative_on_a_million_samples() -> None:
    n = 1_000_000
    s = random_samples(n, seed=13)
    adv = adversarial_samples()
    idx = np.arange(0, n, 10)
    for k, v in adv.items():
        s[k][idx] = v[np.arange(idx.size) % v.shape[0]]
    for diffuse in DIFFUSES:
        got = customlit.probe(zeltner(diffuse=diffuse), s)
        assert np.isfinite(got).all() and (got >= 0.0).all(), diffuse


@pytest.mark.parametrize("diffuse", DIFFUSES)
def test_zeltner_indirect_matches_reference(diffuse: str) -> None:
    """Constant SH, uniform probe: AO (SH BaseColor (1 - E) [wrapV tintV] + env SheenColor E)."""
    n = 4000
    s = random_samples(n, seed=14)
    s["Occlusion"] = np.random.default_rng(15).uniform(0.0, 1.0, n).astype(np.float32)
    ambient, env = np.array([0.3, 0.5, 0.8]), np.array([0.9, 0.6, 0.2])
    sh = project_sh9(lambda d: np.broadcast_to(ambient, d.shape))
    keys = ("N", "V", "BaseColor", "Smoothness", "SheenColor", "SubsurfaceColor", "Occlusion")
    got = customlit.probe(zeltner(diffuse=diffuse), {k: s[k] for k in keys}, indirect=True, sh=sh,
                          env_color=tuple(env))
    want = rc.zeltner_indirect(s["N"], s["V"], s["BaseColor"], s["Smoothness"], ambient, env, s["SheenColor"],
                               s["SubsurfaceColor"], s["Occlusion"], diffuse=diffuse)
    assert_probe_matches(got.astype(np.float64), want, LIT_TOLERANCE)


# ---- The albedo ------------------------------------------------------------------------------


def test_zeltner_albedo_is_within_zero_and_one() -> None:
    """On a 2001 x 2001 grid of NoV in [1e-4, 1] x r in [0.01, 1] the fit stays below 0.745 (energy
    bounded, unlike the single-scattering sheens, whose albedo reaches 8.8 and 4.1); its offset dips
    to -2.1e-5, which the model clamps (docs/cloth.md). On the GPU, the indirect term with a white
    probe and no diffuse reads E itself: within [0, 1] and equal to the clamped fit."""
    nov = np.linspace(rc.MIN_NOV, 1.0, 2001)[:, None]
    r = np.linspace(rc.ZELTNER_MIN_ROUGHNESS, 1.0, 2001)[None, :]
    e = rc.zeltner_albedo(nov, r)
    assert 0.74 < e.max() <= 0.745 and -2.2e-5 < e.min() < 0.0, (e.max(), e.min())
    assert ((rc.zeltner_layer_albedo(nov, r) >= 0.0) & (rc.zeltner_layer_albedo(nov, r) <= 1.0)).all()

    NV, S = np.meshgrid(np.linspace(0.0, 1.0, 201) ** 2, np.linspace(0.0, 1.0, 101), indexing="ij")
    NV, S = NV.ravel(), S.ravel()
    n = NV.size
    V = np.stack([np.sqrt(1.0 - NV * NV), np.zeros(n), NV], axis=-1)
    s = _f32({"N": np.tile([0.0, 0.0, 1.0], (n, 1)), "V": V, "BaseColor": np.zeros((n, 3)),
              "SheenColor": np.ones((n, 3)), "Smoothness": S, "Occlusion": np.ones(n)})
    got = customlit.probe(zeltner(), s, indirect=True, sh=np.zeros((9, 3)), env_color=(1.0, 1.0, 1.0))[:, 0]
    assert (got >= 0.0).all() and (got <= 1.0).all()
    want = rc.zeltner_layer_albedo(rc.clamped_nov(s["N"], s["V"]), rc.zeltner_roughness(s["Smoothness"]))
    np.testing.assert_allclose(got, want, rtol=1e-3, atol=1e-5)


def test_zeltner_lobe_integrates_to_one() -> None:
    """D(L) is a linearly transformed cosine, so int D dw = 1 over the sphere for every (NoV, r): a
    midpoint rule on a 1024 x 512 grid of (cos theta, phi) over the upper hemisphere (D is 0 below)."""
    mu = (np.arange(1024) + 0.5) / 1024
    phi = (np.arange(512) + 0.5) / 512 * np.pi  # the lobe is symmetric in Y: phi over [0, pi], doubled
    MU, PHI = np.meshgrid(mu, phi, indexing="ij")
    sin = np.sqrt(1.0 - MU * MU)
    wx, wy2 = sin * np.cos(PHI), (sin * np.sin(PHI)) ** 2
    for nov, r in [(1.0, 1.0), (0.5, 0.5), (0.1, 0.3), (0.9, 0.2), (0.3, 0.8)]:
        total = 2.0 * rc.zeltner_lobe_local(nov, r, wx, wy2, MU).sum() * (1.0 / 1024) * (np.pi / 512)
        assert abs(total - 1.0) < 2e-3, (nov, r, total)


# ---- Against MaterialX's GLSL ----------------------------------------------------------------


def _materialx_libraries() -> str:
    mx = pytest.importorskip("MaterialX", reason="the materialx package (the 'test' extra) is not installed: "
                             "the Zeltner sheen is checked against MaterialX's own GLSL")
    root = os.path.join(os.path.dirname(mx.__file__), "libraries")
    # Installed but without the file is a broken reference, not a reason to skip.
    assert os.path.isfile(os.path.join(root, "pbrlib", "genglsl", "mx_sheen_bsdf.glsl")), \
        f"MaterialX {mx.getVersionString()} at {root} ships no pbrlib/genglsl/mx_sheen_bsdf.glsl"
    return root


def _inline(path: str, seen: set[str]) -> str:
    """The file with its ``#include "x"`` lines replaced by the files (relative to the including file),
    each once, as MaterialX's generator assembles them."""
    out = []
    for line in open(path, encoding="utf-8").read().splitlines():
        m = re.match(r'\s*#include\s+"([^"]+)"', line)
        if not m:
            out.append(line)
            continue
        inc = os.path.normpath(os.path.join(os.path.dirname(path), m.group(1)))
        if inc not in seen:
            seen.add(inc)
            out.append(_inline(inc, seen))
    return "\n".join(out)


_MX_FRAGMENT = """\
#version 330 core
#define DIRECTIONAL_ALBEDO_METHOD 0
uniform sampler2D uN;
uniform sampler2D uV;
uniform sampler2D uL;
uniform sampler2D uColorRoughness;
out vec4 outColor;
struct BSDF { vec3 response; vec3 throughput; };
{math}
vec3 mx_environment_irradiance(vec3 N) { return vec3(1.0); }
{sheen}
void main()
{
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec4 cr = texelFetch(uColorRoughness, p, 0);
    ClosureData cd = makeClosureData(CLOSURE_TYPE_REFLECTION, texelFetch(uL, p, 0).xyz, texelFetch(uV, p, 0).xyz,
                                     texelFetch(uN, p, 0).xyz, vec3(0.0), 1.0);
    BSDF bsdf = BSDF(vec3(0.0), vec3(1.0));
    mx_sheen_bsdf(cd, 1.0, cr.rgb, cr.a, cd.N, 1, bsdf);
    outColor = vec4(bsdf.response, bsdf.throughput.x);
}
"""


@functools.cache
def _materialx_program():
    from customlit.render.context import gl_context

    root = _materialx_libraries()
    math = _inline(os.path.join(root, "stdlib", "genglsl", "lib", "mx_math.glsl"), set())
    sheen = _inline(os.path.join(root, "pbrlib", "genglsl", "mx_sheen_bsdf.glsl"), set())
    sheen = sheen.replace("$closureDataConstructor", "ClosureData(closureType, L, V, N, P, occlusion)")
    sheen = sheen.replace("$albedoTable", "mx_albedo_table_unused")  # in an #if branch that is off
    src = _MX_FRAGMENT.replace("{math}", math).replace("{sheen}", sheen)
    vs = "#version 330 core\nin vec2 p;\nvoid main() { gl_Position = vec4(p, 0.0, 1.0); }\n"
    return gl_context().program(vertex_shader=vs, fragment_shader=src)


def materialx_sheen(N: np.ndarray, V: np.ndarray, L: np.ndarray, color: np.ndarray,
                    roughness: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """MaterialX's ``mx_sheen_bsdf`` in zeltner mode (weight 1, occlusion 1), per sample: its
    ``response`` (E D SheenColor, the BSDF times NoL) and its ``throughput`` (1 - E)."""
    from customlit.render.context import fullscreen_triangle, gl_context

    ctx = gl_context()
    prog = _materialx_program()
    n, width = len(N), 1024
    height = (n + width - 1) // width

    def texture(a: np.ndarray):
        full = np.zeros((width * height, 4), np.float32)
        full[:n, : a.shape[1]] = a
        tex = ctx.texture((width, height), 4, full.tobytes(), dtype="f4")
        tex.filter = (ctx.NEAREST, ctx.NEAREST)
        return tex

    texs = [texture(N), texture(V), texture(L), texture(np.concatenate([color, roughness[:, None]], axis=1))]
    target = ctx.texture((width, height), 4, dtype="f4")
    fbo = ctx.framebuffer(color_attachments=[target])
    try:
        for unit, (name, tex) in enumerate(zip(("uN", "uV", "uL", "uColorRoughness"), texs, strict=True)):
            tex.use(unit)
            prog[name].value = unit
        fbo.use()
        ctx.viewport = (0, 0, width, height)
        ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE | ctx.BLEND)
        fullscreen_triangle(prog).render()
        out = np.frombuffer(target.read(), dtype=np.float32).reshape(-1, 4)[:n].astype(np.float64)
    finally:
        for t in (*texs, target, fbo):
            t.release()
    return out[:, :3], out[:, 3]


def view_for_materialx(N: np.ndarray, V: np.ndarray, L: np.ndarray) -> np.ndarray:
    """The view MaterialX must be given to evaluate the model's conventions: N.V clamped to 1e-4 (a
    back-facing view reads as grazing, where MaterialX would flip N), and, where V has no tangent
    part, a tangent perpendicular to L (the model's choice; MaterialX would take any)."""
    N, V, L = (np.asarray(a, np.float64) for a in (N, V, L))
    nov_raw = np.sum(N * V, axis=-1)
    t = V - N * nov_raw[:, None]
    t_len = np.linalg.norm(t, axis=-1)
    side = np.cross(N, L)
    side_len = np.linalg.norm(side, axis=-1)
    any_t = np.cross(N, np.where(np.abs(N[:, :1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]]))
    fallback = np.where(side_len[:, None] > 0.0, side / np.maximum(side_len, 1e-300)[:, None],
                        any_t / np.linalg.norm(any_t, axis=-1, keepdims=True))
    tangent = np.where((t_len > 0.0)[:, None],
                       t / np.maximum(t_len, 1e-300)[:, None], fallback)
    nov = rc.clamped_nov(N, V)
    return tangent * np.sqrt(1.0 - nov * nov)[:, None] + N * nov[:, None]


def materialx_direct(s: dict, diffuse: str = "wrapped") -> tuple[np.ndarray, np.ndarray]:
    """What the probe outputs, with the fibre layer evaluated by MaterialX: ``(base throughput +
    pi response) lightColor attenuation``, the base the model's diffuse (not a MaterialX closure).
    Where MaterialX's albedo fit is negative the model clamps it to 0 (no sheen, throughput 1);
    returns the radiance and that mask."""
    N, L = np.asarray(s["N"], np.float64), np.asarray(s["L"], np.float64)
    Vm = view_for_materialx(N, s["V"], L)
    r = rc.zeltner_roughness(s["Smoothness"])
    response, throughput = materialx_sheen(N.astype(np.float32), Vm.astype(np.float32), s["L"], s["SheenColor"], r)
    negative = throughput > 1.0
    response[negative], throughput[negative] = 0.0, 1.0
    nol_raw = np.sum(N * L, axis=-1)
    bc = np.asarray(s["BaseColor"], np.float64)
    if diffuse == "wrapped":
        diff = bc * rc.wrap_diffuse(nol_raw)[:, None] * rc.subsurface_tint(s["SubsurfaceColor"], rc.saturate(nol_raw))
    else:
        diff = bc * rc.saturate(nol_raw)[:, None]
    radiance = np.asarray(s["light_color"], np.float64) * np.asarray(s["attenuation"], np.float64)[:, None]
    out = (diff * throughput[:, None] + np.pi * response) * radiance
    return np.where(np.isfinite(out), np.maximum(out, 0.0), 0.0), negative


@pytest.mark.parametrize("diffuse", DIFFUSES)
@pytest.mark.parametrize("kind", ["random", "adversarial"])
def test_zeltner_matches_materialx(kind: str, diffuse: str) -> None:
    """10^5 random samples and the adversarial set: the probe against MaterialX's mx_sheen_bsdf (zeltner
    mode) layered over the model's diffuse by MaterialX's own throughput, within the probe tolerances."""
    s = random_samples(100_000, seed=16) if kind == "random" else adversarial_samples()
    want, negative = materialx_direct(s, diffuse)
    got = customlit.probe(zeltner(diffuse=diffuse), s).astype(np.float64)
    assert_probe_matches(got, want, LIT_TOLERANCE)
    # The clamp is the only place the model departs from MaterialX: where its albedo fit is below 0,
    # only at roughness 0.0414 to 0.1324 (5% of the random samples).
    r = rc.zeltner_roughness(s["Smoothness"])[negative]
    assert (r > 0.0414).all() and (r < 0.1325).all(), (r.min(), r.max())


def test_materialx_fit_dips_below_zero_where_documented() -> None:
    """MaterialX's albedo fit (its throughput 1 - E) is negative only for r in (0.0414, 0.1324) and by at
    most 2.1e-5: the clamp the model applies changes nothing else."""
    n = 20_000
    rng = np.random.default_rng(17)
    nov = rng.uniform(1e-3, 1.0, n)
    N = np.tile([0.0, 0.0, 1.0], (n, 1))
    V = np.stack([np.sqrt(1.0 - nov * nov), np.zeros(n), nov], axis=-1)
    r = rng.uniform(0.01, 1.0, n)
    _response, throughput = materialx_sheen(N.astype(np.float32), V.astype(np.float32), N.astype(np.float32),
                                            np.ones((n, 3), np.float32), r.astype(np.float32))
    e = 1.0 - throughput
    np.testing.assert_allclose(e, rc.zeltner_albedo(nov.astype(np.float32), r.astype(np.float32)), atol=2e-6)
    below = e < -1e-6
    assert below.any() and (r[below] > 0.0414).all() and (r[below] < 0.1325).all() and e.min() > -2.2e-5


# ---- Build -----------------------------------------------------------------------------------


def test_zeltner_ships_no_table_and_the_default_header_is_unchanged() -> None:
    from customlit.targets.urp import lighting_include

    assert zeltner().shipped_textures() == [] and zeltner(env="table").shipped_textures() == []
    assert "// Options: visibility: ashikhmin, diffuse: wrapped, env: table\n" in lighting_include(variant())
    assert "env: table, sheen: zeltner\n" in lighting_include(zeltner())
    assert "_ClothDFG" not in lighting_include(zeltner())


@pytest.mark.parametrize("diffuse", DIFFUSES)
def test_zeltner_compiles_as_hlsl_without_trig(diffuse: str) -> None:
    from customlit.measure.model_cost import spirv_counts

    counts = spirv_counts(zeltner(diffuse=diffuse), indirect=True)
    assert counts.trig == 0 and counts.ext.get("Pow", 0) == 0, counts.ext


def test_visibility_and_env_beside_zeltner_are_warned_about() -> None:
    """``sheen: zeltner`` reads neither ``visibility`` nor ``env``: naming them is a positioned warning
    (``--werror`` fails it); the defaults, or sheen: charlie, warn about nothing."""
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph_text

    text = ("customlit: 1\nshader: CustomLit/ClothWarn\nlighting:\n  model: cloth\n  options:\n"
            "    sheen: zeltner\n    visibility: charlie\n    env: fit\n")
    got = [w.format() for w in compile_graph(load_graph_text(text, "w.yaml"), "urp17").warnings]
    assert any(w.startswith("w.yaml:7:5: warning: option 'visibility' has no effect with sheen: zeltner") for w in got)
    assert any(w.startswith("w.yaml:8:5: warning: option 'env' has no effect with sheen: zeltner") for w in got)
    for other in ("    sheen: charlie\n    visibility: charlie\n", "    sheen: zeltner\n    diffuse: lambert\n"):
        text = "customlit: 1\nshader: CustomLit/ClothWarn\nlighting:\n  model: cloth\n  options:\n" + other
        assert compile_graph(load_graph_text(text, "w.yaml"), "urp17").warnings == []


# ---- The benchmark's claims ------------------------------------------------------------------


def test_documented_albedo_maxima() -> None:
    """docs/cloth.md: the largest albedo of each sheen (white, unclamped): Ashikhmin 8.79 at NoV = 1e-4,
    Charlie-Lambda 4.42 at NoV = 1.2e-3 (both for the smoothest cloth), Zeltner 0.745."""
    alpha = rc.MIN_PERCEPTUAL_ROUGHNESS**2
    assert float(rc.albedo_quadrature(rc.MIN_NOV, alpha, "ashikhmin", 96, 48)) == pytest.approx(8.79, abs=0.01)
    assert float(rc.albedo_quadrature(1.2247e-3, alpha, "charlie", 96, 48)) == pytest.approx(4.42, abs=0.01)
    assert float(rc.zeltner_albedo(rc.MIN_NOV, 1.0)) == pytest.approx(0.745, abs=5e-4)


def test_pareto_front() -> None:
    from customlit.measure.pareto import pareto_front

    pts = [(1.0, 0.6), (1.4, 3e-7), (1.6, 7e-6), (1.05, 0.6), (2.0, 1e-8), (1.0, 0.7)]
    assert pareto_front(pts) == [0, 1, 4]


def test_zeltner_preview_sheen_grows_toward_grazing() -> None:
    """graphs/cloth.yaml with sheen: zeltner under scenes/cloth.yaml (96 x 96): finite, and on the cloth
    the sheen (the render minus the render with SheenColor 0) is brighter where N.V < 0.35 than where
    N.V > 0.8, as with the Charlie sheen (measured 6.8x: 0.30 against 0.045)."""
    from conftest import ROOT
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph_text
    from customlit.render.preview import Renderer, scene_keywords
    from customlit.render.scene_yaml import load_scene

    scene = load_scene(str(ROOT / "scenes" / "cloth.yaml"))
    path = str(ROOT / "graphs" / "cloth.yaml")
    text = (ROOT / "graphs" / "cloth.yaml").read_text().replace(
        "lighting: {model: cloth}", "lighting: {model: cloth, options: {sheen: zeltner}}")
    assert "sheen: zeltner" in text
    full = compile_graph(load_graph_text(text, path))
    no_sheen = compile_graph(load_graph_text(
        text.replace("SheenColor:      _SheenColor.rgb", 'SheenColor:      "float3(0.0, 0.0, 0.0)"'), path))
    r = Renderer(scene, (96, 96))
    kws = scene_keywords(scene)
    img = r.render(full, kws).hdr
    assert np.isfinite(img).all() and (img >= 0).all()
    sheen = (img - r.render(no_sheen, kws).hdr)[..., :3] @ np.array([0.2126, 0.7152, 0.0722])
    normal, pos = r.render_debug(full, kws, "normal")
    cloth = pos[..., 3] > 0.5
    V = np.asarray(scene.camera.position, dtype=np.float64) - pos[..., :3]
    V /= np.linalg.norm(V, axis=-1, keepdims=True) + 1e-12
    nov = np.sum(normal[..., :3] * V, axis=-1)
    grazing, facing = cloth & (nov > 0.0) & (nov < 0.35), cloth & (nov > 0.8)
    assert grazing.sum() > 20 and facing.sum() > 100
    assert sheen[grazing].mean() > 3.0 * sheen[facing].mean(), (sheen[grazing].mean(), sheen[facing].mean())
