"""The cloth model (models/cloth/cloth.hlsl) on the GPU against the numpy reference, and the reference's
own invariants.

* ``reference.cloth``: the Charlie distribution is normalised, the wrap diffuse conserves energy,
  the directional-albedo quadrature agrees with Monte Carlo (both visibilities);
* graphs/cloth.yaml and every option set (visibility x diffuse x env) against ``reference.cloth``
  on 10^5 random samples and the adversarial set, 10^6 samples finite and non-negative;
* the indirect term for every option set; the environment albedo table and fit;
* the preview under scenes/cloth.yaml: sheen brighter at grazing view, the subsurface colour on the
  side turned away from the key light.

Tolerances: relative 1e-3 where the reference is >= 1e-3, absolute 1e-5 elsewhere, plus the
reference's own float32 sensitivity (the spread of the float64 reference when V, L and N move by one
or two float32 ulps, as in test_hair.py): the GPU receives float32 vectors, and where the Charlie
lobe raises sin^2(theta_h) to 1/(2 alpha) = 247 one ulp of N.H is visible.
"""

from __future__ import annotations

import functools
import itertools

import numpy as np
import pytest
from probe_tolerance import LIT_TOLERANCE, assert_probe_matches

import customlit
from conftest import ROOT
from customlit.compile.pipeline import CompiledGraph, compile_graph
from customlit.graph.loader import load_graph_text
from customlit.reference import cloth as rc
from customlit.reference.sh import project_sh9

CLOTH = str(ROOT / "graphs" / "cloth.yaml")
ULP_REL = 2.0**-23
OPTION_SETS = [dict(visibility=v, diffuse=d, env=e)
               for v, d, e in itertools.product(rc.VISIBILITIES, rc.DIFFUSES, ("table", "fit"))]
DIRECT_SETS = [dict(visibility=v, diffuse=d) for v, d in itertools.product(rc.VISIBILITIES, rc.DIFFUSES)]

_VARIANT = """\
customlit: 1
shader: CustomLit/ClothTest
lighting: {{model: cloth, options: {{{options}}}}}
"""


@functools.cache
def _variant(options: tuple) -> CompiledGraph:
    text = ", ".join(f"{k}: {v}" for k, v in options)
    return compile_graph(load_graph_text(_VARIANT.format(options=text), "<cloth-test>"), "urp17")


def variant(**options) -> CompiledGraph:
    """A minimal cloth graph with these options."""
    return _variant(tuple(sorted(options.items())))


def _unit(a: np.ndarray) -> np.ndarray:
    return a / np.linalg.norm(a, axis=-1, keepdims=True)


def _f32(s: dict) -> dict[str, np.ndarray]:
    return {k: np.ascontiguousarray(np.asarray(v, dtype=np.float32)) for k, v in s.items()}


def random_samples(n: int, seed: int = 1) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    s = {k: _unit(rng.normal(size=(n, 3))) for k in ("N", "V", "L")}
    s.update({"light_color": rng.uniform(0.2, 3.0, (n, 3)), "attenuation": rng.uniform(0.0, 1.0, n),
              "BaseColor": rng.uniform(0.0, 1.0, (n, 3)), "Smoothness": rng.uniform(0.0, 1.0, n),
              "SheenColor": rng.uniform(0.0, 1.0, (n, 3)), "SubsurfaceColor": rng.uniform(0.0, 1.0, (n, 3))})
    return _f32(s)


def adversarial_samples() -> dict[str, np.ndarray]:
    """docs/models.md 'Where models break', for cloth: NoH -> 1 with tiny alpha (L = V = N, and 1e-3 /
    1e-6 off it), alpha -> 0 (smoothness 1 and 0.999), NoL = NoV = 0, L = -V (H undefined), V and L
    below the surface, BaseColor / SheenColor / SubsurfaceColor 0, 1 and denormal, denormal-sized
    vector components, a denormal light colour and zero attenuation."""
    z = np.array([0.0, 0.0, 1.0])
    x = np.array([1.0, 0.0, 0.0])
    dirs = [z, -z, x, -x, _unit(np.array([0.3, 0.2, 0.9])), _unit(np.array([-0.3, 0.2, 0.9])),
            _unit(np.array([1e-3, 0.0, 1.0])), _unit(np.array([0.0, 1e-6, 1.0])), _unit(np.array([1.0, 0.0, 1e-3])),
            _unit(np.array([-1.0, 0.0, 1e-4])), np.array([1e-40, 0.0, 1.0]), np.array([1.0, 1e-39, 0.0]),
            _unit(np.array([0.0, 0.99, 0.14])), _unit(np.array([0.6, 0.0, -0.8]))]
    colors = ((0.0, 0.0, 0.0), (1.0, 1.0, 1.0), (1e-40, 0.5, 1.0))
    rows = []
    for V in dirs:
        for L in dirs:
            for smooth in (0.0, 0.5, 0.955, 0.999, 1.0):
                for ci, color in enumerate(colors):
                    rows.append((z, V, L, color, colors[(ci + 1) % 3], colors[(ci + 2) % 3], smooth))
    n = len(rows)
    light = np.ones((n, 3))
    light[::7] = 1e-40
    atten = np.ones(n)
    atten[3::11] = 0.0
    return _f32({"N": np.array([r[0] for r in rows]), "V": np.array([r[1] for r in rows]),
                 "L": np.array([r[2] for r in rows]), "light_color": light, "attenuation": atten,
                 "BaseColor": np.array([r[3] for r in rows]), "SheenColor": np.array([r[4] for r in rows]),
                 "SubsurfaceColor": np.array([r[5] for r in rows]), "Smoothness": np.array([r[6] for r in rows])})


def reference(s: dict, *, visibility: str = "ashikhmin", diffuse: str = "wrapped", N=None) -> np.ndarray:
    return rc.cloth_direct(s["N"] if N is None else N, s["V"], s["L"], s["light_color"], s["attenuation"],
                           s["BaseColor"], s["Smoothness"], s.get("SheenColor"), s.get("SubsurfaceColor"),
                           visibility=visibility, diffuse=diffuse)


def float32_spread(s: dict, draws: int = 4, seed: int = 0, **kw) -> np.ndarray:
    """How far the float64 reference moves when N, V and L move by ~1-2 float32 ulps."""
    rng = np.random.default_rng(seed)
    base = reference(s, **kw)
    spread = np.zeros_like(base)
    for _ in range(draws):
        p = dict(s)
        for key in ("N", "V", "L"):
            v = np.asarray(s[key], dtype=np.float64)
            p[key] = v * (1.0 + ULP_REL * rng.choice([-1.0, 1.0], size=v.shape))
        spread = np.maximum(spread, np.abs(reference(p, **kw) - base))
    return spread


# ---------------------------------------------------------------------------------------------
# The reference's invariants (numpy only)
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("alpha", [1.0, 0.5, 0.2, 0.1, 0.05])
def test_charlie_distribution_is_normalised(alpha: float) -> None:
    """int D (n.h) dw = 1 within 1e-3 for alpha >= 0.05, with the sin^2 clamp (and to 1e-9 without)."""
    assert abs(rc.charlie_normalisation(alpha) - 1.0) <= 1e-3
    assert abs(rc.charlie_normalisation(alpha, clamp_sin2=False) - 1.0) <= 1e-9


def test_sin2_clamp_deviation_is_as_documented() -> None:
    """docs/cloth.md: the clamp adds 3.45e-4 at alpha = 1 and 6.1e-5 at 0.5, shrinks like 2^(-7/(2 alpha))
    below, and at the smallest alpha (0.045^2) the total deviation is the quadrature's, below 1e-8."""
    assert rc.charlie_normalisation(1.0) - 1.0 == pytest.approx(3.45e-4, rel=0.01)
    assert rc.charlie_normalisation(0.5) - 1.0 == pytest.approx(6.10e-5, rel=0.01)
    for alpha in (0.02, 0.01, 0.005, 0.002025):
        assert abs(rc.charlie_normalisation(alpha) - 1.0) < 1e-8


def test_wrap_diffuse_conserves_energy() -> None:
    """int wrap(N.L) / pi dw over the sphere = 1 (w = 0.5): the wrap moves light past the terminator
    without adding any. (The (1 + w)^2 denominator is what normalises it, for any w; a plain
    (N.L + w) / (1 + w) would add (1 + w) / 2 times the energy.)"""
    assert abs(rc.wrap_energy() - 1.0) <= 1e-3
    assert rc.wrap_diffuse(-0.25) > 0.1 and rc.wrap_diffuse(-0.5) == 0.0
    mu = np.linspace(-1.0, 1.0, 200_001)
    plain = float(np.trapezoid(np.clip((mu + 0.5) / 1.5, 0.0, 1.0) * 2.0, mu))
    assert abs(plain - 1.5) < 1e-3


@pytest.mark.parametrize("visibility", rc.VISIBILITIES)
@pytest.mark.parametrize("nov, alpha", [(1.0, 1.0), (0.5, 0.3), (0.2, 0.6), (0.1, 0.05), (0.05, 0.02),
                                        (0.3, 0.002025), (0.02, 0.5)])
def test_albedo_quadrature_agrees_with_monte_carlo(visibility: str, nov: float, alpha: float) -> None:
    """The deterministic quadrature the table is made from against stratified Monte Carlo (random nodes)
    and, where cheap, uniform hemisphere sampling straight from sheen_lobe (no change of variables)."""
    q = float(rc.albedo_quadrature(nov, alpha, visibility))
    mc, se = rc.albedo_monte_carlo(nov, alpha, visibility, n=384, repeats=6)
    assert abs(q - mc) <= 1e-3 and se < 2.5e-4, (q, mc, se)
    if alpha >= 0.3:
        bf, bse = rc.albedo_brute_force(nov, alpha, visibility, n=1_000_000)
        assert abs(q - bf) <= max(1e-3, 4 * bse), (q, bf, bse)


def test_smooth_cloth_albedo_exceeds_one_at_grazing_angles() -> None:
    """docs/cloth.md: both visibilities reflect more than they receive for smooth cloth seen at grazing
    angles (Ashikhmin's V is unbounded; the Lambda fit's G does not stop it either), not for rough cloth
    or at normal view. The shader clamps the albedo factor to [0, 1]."""
    alpha = 0.045**2
    for vis in rc.VISIBILITIES:
        assert rc.albedo_quadrature(0.02, alpha, vis) > 2.0
        assert rc.albedo_quadrature(1.0, alpha, vis) < 1e-3
        assert rc.albedo_quadrature(np.linspace(0.05, 1.0, 20), 1.0, vis).max() < 1.0


# ---------------------------------------------------------------------------------------------
# Direct light on the GPU against the reference
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("kind", ["random", "adversarial"])
def test_shipped_graph_matches_reference(kind: str) -> None:
    """graphs/cloth.yaml with its sampled ports replaced by the samples (the probe feeds the ports)."""
    s = random_samples(100_000) if kind == "random" else adversarial_samples()
    got = customlit.probe(CLOTH, s)
    assert got.shape == (len(s["N"]), 3) and got.dtype == np.float32
    assert (got >= 0.0).all()
    assert_probe_matches(got, reference(s), LIT_TOLERANCE,
                         spread=float32_spread(s), ill_fraction=1e-3 if kind == "random" else 0.05)


@pytest.mark.parametrize("options", DIRECT_SETS, ids=lambda o: "-".join(o.values()))
@pytest.mark.parametrize("kind", ["random", "adversarial"])
def test_option_sets_match_reference(options: dict, kind: str) -> None:
    s = random_samples(100_000, seed=2) if kind == "random" else adversarial_samples()
    got = customlit.probe(variant(env="fit", **options), s)
    assert (got >= 0.0).all()
    assert_probe_matches(got, reference(s, **options), LIT_TOLERANCE, spread=float32_spread(s, **options),
                   ill_fraction=1e-3 if kind == "random" else 0.05)


def test_default_sheen_is_sqrt_base_color_and_subsurface_black() -> None:
    """Ports left unconnected: SheenColor = sqrt(BaseColor) (computed from the sampled BaseColor) and
    SubsurfaceColor = 0."""
    s = random_samples(20_000, seed=3)
    del s["SheenColor"], s["SubsurfaceColor"]
    got = customlit.probe(variant(visibility="ashikhmin"), s)
    assert_probe_matches(got, reference(s), LIT_TOLERANCE, spread=float32_spread(s))
    explicit = dict(s, SheenColor=np.sqrt(s["BaseColor"]), SubsurfaceColor=np.zeros_like(s["BaseColor"]))
    np.testing.assert_allclose(got, customlit.probe(variant(visibility="ashikhmin"), explicit), rtol=1e-6, atol=1e-7)


def test_probe_is_finite_and_non_negative_on_a_million_samples() -> None:
    """10^6 samples, one in ten a degenerate row, in the four visibility x diffuse variants."""
    n = 1_000_000
    s = random_samples(n, seed=7)
    adv = adversarial_samples()
    m = adv["N"].shape[0]
    idx = np.arange(0, n, 10)
    for k, v in adv.items():
        s[k][idx] = v[np.arange(idx.size) % m]
    for options in DIRECT_SETS:
        got = customlit.probe(variant(env="fit", **options), s)
        assert np.isfinite(got).all() and (got >= 0.0).all(), options


def test_sheen_peaks_at_grazing_and_subsurface_tints_the_dark_side() -> None:
    """The Charlie lobe is brightest for half vectors at the horizon: with L = V, the sheen grows as
    V tilts away from N; and with the light behind (N.L = -0.3) only the wrap and the subsurface
    colour reach the surface, in the subsurface colour's hue."""
    thetas = np.radians([0.0, 30.0, 60.0, 80.0])
    V = np.stack([np.sin(thetas), np.zeros(4), np.cos(thetas)], axis=-1)
    s = _f32({"N": np.tile([0.0, 0.0, 1.0], (4, 1)), "V": V, "L": V, "light_color": np.ones((4, 3)),
              "BaseColor": np.zeros((4, 3)), "SheenColor": np.ones((4, 3)), "Smoothness": np.full(4, 0.3)})
    sheen = customlit.probe(variant(), s)[:, 0]
    assert np.all(np.diff(sheen) > 0), sheen
    back = np.array([[np.sqrt(1 - 0.09), 0.0, -0.3]])
    d = _f32({"N": [[0.0, 0.0, 1.0]], "V": [[0.0, 0.0, 1.0]], "L": back, "light_color": np.ones((1, 3)),
              "BaseColor": [[0.8, 0.8, 0.8]], "SheenColor": np.zeros((1, 3)), "Smoothness": [0.3],
              "SubsurfaceColor": [[0.6, 0.1, 0.0]]})
    lit = customlit.probe(variant(), d)[0]
    np.testing.assert_allclose(lit, 0.8 * (0.2 / 2.25) * np.array([0.6, 0.1, 0.0]), rtol=1e-5)
    assert (customlit.probe(variant(), dict(d, SubsurfaceColor=np.zeros((1, 3), np.float32))) == 0.0).all()
    assert (customlit.probe(variant(diffuse="lambert"), d) == 0.0).all()


# ---------------------------------------------------------------------------------------------
# Indirect
# ---------------------------------------------------------------------------------------------


def _albedo_exact(nov: np.ndarray, p: np.ndarray, visibility: str) -> np.ndarray:
    return rc.albedo_quadrature(nov, p * p, visibility, 96, 48)


@pytest.mark.parametrize("options", OPTION_SETS, ids=lambda o: "-".join(o.values()))
def test_indirect_matches_reference(options: dict) -> None:
    """Constant SH ambient and a uniform reflection probe: AO (SH BaseColor wrapV tintV + env SheenColor
    saturate(E)), with E exact (quadrature). The tolerance on the specular part is the albedo source's
    own error: 0.5/255 for the table (measured below), the fit's measured maximum for the fit."""
    from customlit.models.cloth import dfg

    n = 4000
    s = random_samples(n, seed=8)
    s["Occlusion"] = np.random.default_rng(9).uniform(0.0, 1.0, n).astype(np.float32)
    ambient = np.array([0.3, 0.5, 0.8])
    env = np.array([0.9, 0.6, 0.2])
    sh = project_sh9(lambda d: np.broadcast_to(ambient, d.shape))
    keys = ("N", "V", "BaseColor", "Smoothness", "SheenColor", "SubsurfaceColor", "Occlusion")
    got = customlit.probe(variant(**options), {k: s[k] for k in keys}, indirect=True, sh=sh, env_color=tuple(env))
    nov = rc.clamped_nov(s["N"], s["V"])
    p = np.maximum(1.0 - s["Smoothness"].astype(np.float64), rc.MIN_PERCEPTUAL_ROUGHNESS)
    exact = _albedo_exact(nov, p, options["visibility"])
    want = rc.cloth_indirect(s["N"], s["V"], s["BaseColor"], s["Smoothness"], ambient, env, exact, s["SheenColor"],
                             s["SubsurfaceColor"], s["Occlusion"], diffuse=options["diffuse"])
    e_tol = 0.5 / 255 if options["env"] == "table" else FIT_ERROR[options["visibility"]]
    spec_scale = env * s["SheenColor"] * s["Occlusion"][:, None]
    err = np.abs(got - want)
    assert np.all(err <= e_tol * spec_scale + 1e-3 * np.abs(want) + 1e-5), float((err - e_tol * spec_scale).max())
    if options["env"] == "fit":  # the shader's fit is the fit (transcription), to 5e-4 of E (llvmpipe's log/exp)
        fitted = dfg.fit_albedo_at(nov, p, options["visibility"])
        want_fit = rc.cloth_indirect(s["N"], s["V"], s["BaseColor"], s["Smoothness"], ambient, env, fitted,
                                     s["SheenColor"], s["SubsurfaceColor"], s["Occlusion"], diffuse=options["diffuse"])
        assert np.all(np.abs(got - want_fit) <= 5e-4 * spec_scale + 1e-4 * np.abs(want_fit) + 1e-6)


#: Max |saturate(fit) - saturate(E)| measured on the dense check grid (docs/cloth.md); held here.
FIT_ERROR = {"ashikhmin": 0.03, "charlie": 0.125}


def test_fit_error_is_as_documented() -> None:
    from customlit.models.cloth import dfg

    rng = np.random.default_rng(31)
    nov = np.concatenate([rng.uniform(0.0, 1.0, 300) ** 3, rng.uniform(0.0, 1.0, 300)])
    p = rc.MIN_PERCEPTUAL_ROUGHNESS * (1.0 / rc.MIN_PERCEPTUAL_ROUGHNESS) ** rng.uniform(0.0, 1.0, 600)
    nov = np.maximum(nov, rc.MIN_NOV)
    for vis in rc.VISIBILITIES:
        exact = np.clip(_albedo_exact(nov, p, vis), 0.0, 1.0)
        err = np.abs(dfg.fit_albedo_at(nov, p, vis) - exact).max()
        assert err <= FIT_ERROR[vis], (vis, err)


# ---------------------------------------------------------------------------------------------
# The E table
# ---------------------------------------------------------------------------------------------


def test_shipped_table_matches_the_generator_and_the_shader() -> None:
    """The shipped file is what the generator writes (byte for byte: python -m customlit.models.cloth.dfg),
    and the shader's size constants are the generator's."""
    from customlit.models.cloth import dfg
    from customlit.models.png16 import decode_png16

    with open(dfg.shipped_path(), "rb") as f:
        shipped = f.read()
    pixels, text = decode_png16(shipped)
    assert pixels.shape == (dfg.DFG_HEIGHT, dfg.DFG_WIDTH, 3)
    assert "Ashikhmin" in text["Description"]
    # Regenerating all of it takes minutes: regenerate two rows and the corners and compare the texels.
    rows = [0, dfg.DFG_HEIGHT // 2]
    g = np.linspace(0.0, 1.0, dfg.DFG_WIDTH)
    for j in rows:
        yv = np.full_like(g, np.linspace(0.0, 1.0, dfg.DFG_HEIGHT)[j])
        for c, vis in enumerate(rc.VISIBILITIES):
            want = np.rint(dfg.encode(dfg.exact_albedo(g, yv, vis)) * 65535.0)
            np.testing.assert_array_equal(pixels[::-1][j, :, c], want.astype(np.uint16))
    src = (ROOT / "src" / "customlit" / "models" / "cloth" / "cloth.hlsl").read_text()
    assert f"CL_CLOTH_DFG_WIDTH = {dfg.DFG_WIDTH}.0;" in src and f"CL_CLOTH_DFG_HEIGHT = {dfg.DFG_HEIGHT}.0;" in src


def test_table_bilinear_error_is_within_half_an_8bit_step() -> None:
    """The shipped table, bilinearly filtered, decoded and clamped as the shader does, against the exact
    albedo at random points and at the cell centres of the worst regions (smooth cloth, grazing view):
    <= 0.5/255 for both visibilities."""
    from customlit.models.cloth import dfg
    from customlit.models.png16 import decode_png16
    from customlit.models.textures import texels

    table = texels(dfg.make_dfg({}))[..., :2].astype(np.float64)
    assert decode_png16(dfg.make_dfg({}).png)[0].dtype == np.uint16
    rng = np.random.default_rng(5)
    x = np.concatenate([rng.uniform(0.0, 1.0, 400), (np.arange(0, dfg.DFG_WIDTH - 1, 8) + 0.5) / (dfg.DFG_WIDTH - 1)])
    y = np.concatenate([rng.uniform(0.0, 1.0, 400), np.full((dfg.DFG_WIDTH - 1 + 7) // 8, 0.5 / (dfg.DFG_HEIGHT - 1))])
    got = dfg.decode(dfg.sample_bilinear(table, x, y))
    nov, p = dfg.grid_values(x, y)
    for c, vis in enumerate(rc.VISIBILITIES):
        exact = np.clip(rc.albedo_quadrature(nov, p * p, vis, 192, 96), 0.0, 1.0)  # finer than the table's
        assert np.abs(got[:, c] - exact).max() <= 0.5 / 255, vis


def test_table_quadrature_is_converged() -> None:
    """The table's 96 x 48 nodes against 384 x 192 at points across the table: within 5e-4 (0.13/255;
    the worst points are rough cloth at NoV = 1e-4, where the integrand is cut off at n.h ~ NoV / 2)."""
    from customlit.models.cloth import dfg

    rng = np.random.default_rng(6)
    nov, p = dfg.grid_values(rng.uniform(0, 1, 40), rng.uniform(0, 1, 40))
    for vis in rc.VISIBILITIES:
        lo = np.clip(rc.albedo_quadrature(nov, p * p, vis, 96, 48), 0, 1)
        hi = np.clip(rc.albedo_quadrature(nov, p * p, vis, 384, 192), 0, 1)
        assert np.abs(lo - hi).max() < 5e-4


# ---- Preview under scenes/cloth.yaml ---------------------------------------------------------


def test_cloth_preview_sheen_and_subsurface_regions():
    """The visual signature of cloth, measured on graphs/cloth.yaml under scenes/cloth.yaml:

    * on the central fold (world |x| < 0.1), the sheen (the render minus the render with SheenColor 0)
      is brighter where the view grazes the surface (N.V < 0.35) than where it faces it (N.V > 0.8);
    * where the surface faces away from the key light (-0.4 < N.L < -0.1, inside the wrap), the
      subsurface colour adds light in its own hue (red), and with SubsurfaceColor black the key light
      adds almost nothing there (against the same render with the key light off; only where the
      weave's normal map turns a pixel's shading normal toward the light)."""
    import dataclasses

    from customlit.render.preview import Renderer, scene_keywords
    from customlit.render.scene_yaml import load_scene

    scene = load_scene(str(ROOT / "scenes" / "cloth.yaml"))
    text = (ROOT / "graphs" / "cloth.yaml").read_text()

    def graph(t: str) -> CompiledGraph:
        return compile_graph(load_graph_text(t, CLOTH))

    full = graph(text)
    no_sheen = graph(text.replace("SheenColor:      _SheenColor.rgb", 'SheenColor:      "float3(0.0, 0.0, 0.0)"'))
    black = graph(text.replace("SubsurfaceColor: _SubsurfaceColor.rgb", 'SubsurfaceColor: "float3(0.0, 0.0, 0.0)"'))
    assert no_sheen is not full and black is not full
    size = (192, 192)
    r = Renderer(scene, size)
    kws = scene_keywords(scene)
    img = r.render(full, kws).hdr
    assert np.isfinite(img).all() and (img >= 0).all()
    lum = np.array([0.2126, 0.7152, 0.0722])
    sheen = (img - r.render(no_sheen, kws).hdr)[..., :3] @ lum
    normal, pos = r.render_debug(full, kws, "normal")
    cloth = pos[..., 3] > 0.5
    N, P = normal[..., :3].astype(np.float64), pos[..., :3].astype(np.float64)
    V = np.asarray(scene.camera.position, dtype=np.float64) - P
    V /= np.linalg.norm(V, axis=-1, keepdims=True) + 1e-12
    nov = np.sum(N * V, axis=-1)
    fold = cloth & (np.abs(P[..., 0]) < 0.1) & (nov > 0.0)
    grazing, facing = fold & (nov < 0.35), fold & (nov > 0.8)
    assert grazing.sum() > 20 and facing.sum() > 500
    assert sheen[grazing].mean() > 3.0 * sheen[facing].mean(), (sheen[grazing].mean(), sheen[facing].mean())

    key = scene.lights[0]
    L = -np.asarray(key.direction, dtype=np.float64)
    L /= np.linalg.norm(L)
    nol = N @ L
    away = cloth & (nol < -0.1) & (nol > -0.4)
    assert away.sum() > 500
    sss = (img - r.render(black, kws).hdr)[..., :3][away].mean(axis=0)
    assert sss[0] > 0.01 and sss[0] > 5.0 * sss[1] and sss[0] > 3.0 * sss[2], sss
    dark = Renderer(dataclasses.replace(scene, lights=(dataclasses.replace(key, intensity=0.0), *scene.lights[1:])),
                    size)
    key_light = (r.render(black, kws).hdr - dark.render(black, kws).hdr)[..., :3]
    # Not exactly 0: the weave's normal map tilts some of these pixels' shading normals toward the light.
    black_away = key_light[away].mean(axis=0)
    assert black_away[0] < 0.25 * sss[0], (black_away, sss)
    assert key_light[cloth & (nol > 0.3)].mean() > 0.05  # the key light does light the lit side


# ---- The graph, its textures, the HLSL of every option set -----------------------------------


def test_weave_textures_are_reproducible(tmp_path) -> None:
    from PIL import Image

    from tools.cloth_texture import write_pngs

    for path in write_pngs(str(tmp_path)):
        name = path.rsplit("/", 1)[-1]
        assert (tmp_path / name).read_bytes() == (ROOT / "textures" / name).read_bytes(), name
    packed = np.asarray(Image.open(ROOT / "textures" / "cloth_normal_rough.png"), dtype=np.float64) / 255.0
    xy = packed[..., :2] * 2.0 - 1.0
    assert np.all(np.sum(xy * xy, axis=-1) < 1.0)  # UnpackNormalRG rebuilds z > 0
    assert 0.5 <= packed[..., 2].min() < packed[..., 2].max() <= 0.9  # roughness: crowns smoother than gaps


def test_build_ships_the_weave_and_the_albedo_table(tmp_path) -> None:
    from customlit.cli import main
    from customlit.models.cloth import dfg

    assert main(["build", CLOTH, "--out", str(tmp_path)]) == 0
    shader = (tmp_path / "Cloth.shader").read_text()
    assert '[NoScaleOffset] _ClothDFG("Cloth DFG", 2D)' in shader
    assert (tmp_path / "Textures" / dfg.file_name()).read_bytes() == dfg.make_dfg({}).png
    for name in ("cloth_albedo.png", "cloth_normal_rough.png"):
        assert (tmp_path / "Textures" / name).is_file()
    cg = compile_graph(load_graph_text((ROOT / "graphs" / "cloth.yaml").read_text(), CLOTH))
    assert ("_ClothDFG", "Textures/" + dfg.file_name()) in cg.shipped_textures()
    assert variant(env="fit").shipped_textures() == []  # env: fit ships no table


@pytest.mark.parametrize("options", OPTION_SETS, ids=lambda o: "-".join(o.values()))
def test_option_sets_compile_as_hlsl(options: dict) -> None:
    """Every option set's include, direct and indirect, through glslang's HLSL front end against the URP
    stub (and spirv-opt): the Estevez-Kulla path costs transcendentals, Ashikhmin's none beyond D's pow."""
    from customlit.measure.model_cost import spirv_counts

    counts = spirv_counts(variant(**options), indirect=True)
    assert counts.trig == 0
    pows = counts.ext.get("Pow", 0)
    assert (pows >= 5) if options["visibility"] == "charlie" else (pows <= 2), counts.ext
