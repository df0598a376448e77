"""The hair model (models/hair/hair.hlsl) on the GPU against the numpy references.

* graphs/hair.yaml's probe against ``reference.hair_karis`` on random and adversarial samples;
* fast against reference angles (probe) and their SPIR-V instruction counts;
* lobe behaviour (R shift sign against Chiang, TT only from behind, TRT tinted), options, indirect;
* the Karis-vs-Chiang error held at its measured value (numpy only).

Tolerances: relative 1e-3 where the reference is >= 1e-3, absolute 1e-5 elsewhere, **plus the
reference's own float32 sensitivity** (``float32_spread``): the spread of the float64 reference when
the input vectors move by one or two float32 ulps. The GPU receives float32 vectors and computes
dot products in float32, so at the steep flank of a 1e-4-wide Gaussian (smoothness -> 1) or at
phi -> pi (where cos(phi/2) = sqrt(0.5 + 0.5 cos(phi)) amplifies the last bit of cos(phi)), no
float32 evaluation can be closer than that spread. The spread is ~1e-7 relative elsewhere, so it
loosens nothing else; the tests also bound how many samples need it.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest
from probe_tolerance import LIT_TOLERANCE, Tolerance, assert_probe_matches

import customlit
from conftest import ROOT
from customlit.compile.pipeline import CompiledGraph, compile_graph
from customlit.graph.loader import load_graph, load_graph_text
from customlit.measure import hair as ha
from customlit.measure.model_cost import spirv_counts
from customlit.reference import hair_chiang as hc
from customlit.reference import hair_karis as hk
from customlit.reference.sh import project_sh9

HAIR = str(ROOT / "graphs" / "hair.yaml")
#: Relative perturbation of the float32 input vectors used to estimate the reference's sensitivity:
#: 2^-23 moves a component by one to two ulps.
ULP_REL = 2.0**-23

_VARIANT = """\
customlit: 1
shader: CustomLit/HairTest
lighting: {{model: hair, options: {{{options}}}}}
keywords:
  _MICRO_SHADOW: {{kind: shader_feature, scope: local, stage: fragment, default: on}}
"""


@functools.cache
def variant(**options) -> CompiledGraph:
    """A minimal hair graph with these options (lists as tuples)."""
    text = ", ".join(f"{k}: [{', '.join(v)}]" if isinstance(v, tuple) else f"{k}: {v}" for k, v in options.items())
    return compile_graph(load_graph_text(_VARIANT.format(options=text), "<hair-test>"), "urp17")


def _unit(a: np.ndarray) -> np.ndarray:
    return a / np.linalg.norm(a, axis=-1, keepdims=True)


def _f32(s: dict) -> dict[str, np.ndarray]:
    """Samples as the float32 the GPU receives; the references then see exactly the same numbers."""
    return {k: np.ascontiguousarray(np.asarray(v, dtype=np.float32)) for k, v in s.items()}


def random_samples(n: int, seed: int = 1) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    s = {k: _unit(rng.normal(size=(n, 3))) for k in ("N", "V", "L", "T")}
    s.update({"light_color": rng.uniform(0.2, 3.0, (n, 3)), "attenuation": rng.uniform(0.0, 1.0, n),
              "BaseColor": rng.uniform(0.0, 1.0, (n, 3)), "Smoothness": rng.uniform(0.0, 1.0, n)})
    return _f32(s)


def adversarial_samples() -> dict[str, np.ndarray]:
    """docs/models.md 'Where models break', for hair: L = +-t and V = +-t (and 1e-3, 1e-6 off them),
    phi = pi (L and V on opposite sides of the strand), cos(theta_d) -> 0 (V -> t, L -> -t),
    NoL = NoV = 0, smoothness 0 and 1 (and 0.999), BaseColor 0, 1 and denormal, denormal-sized
    vector components, a denormal light colour and zero attenuation."""
    t = np.array([0.0, 1.0, 0.0])
    z = np.array([0.0, 0.0, 1.0])
    x = np.array([1.0, 0.0, 0.0])
    dirs = [t, -t, z, -z, x, -x, _unit(np.array([0.3, 0.2, 0.9])), _unit(np.array([-0.3, 0.2, -0.9])),
            _unit(np.array([0.0, 1.0, 1e-3])), _unit(np.array([0.0, -1.0, 1e-3])),
            _unit(np.array([1e-6, 1.0, 0.0])), _unit(np.array([0.0, -1.0, 1e-6])),
            np.array([1e-40, 1.0, 0.0]), np.array([0.0, 1e-39, -1.0]), _unit(np.array([0.0, 0.6, 0.8])),
            _unit(np.array([0.0, 0.6, -0.8]))]
    rows = []
    for V in dirs:
        for L in dirs:
            perp = np.cross(V, L)
            normals = [z] + ([_unit(perp)] if np.linalg.norm(perp) > 1e-3 else [])  # NoL = NoV = 0
            for N in normals:
                for smooth in (0.0, 0.5, 0.999, 1.0):
                    for color in ((0.0, 0.0, 0.0), (1.0, 1.0, 1.0), (1e-40, 0.5, 1.0)):
                        rows.append((N, V, L, color, smooth))
    n = len(rows)
    light = np.ones((n, 3))
    light[::7] = 1e-40
    atten = np.ones(n)
    atten[3::11] = 0.0
    T = np.broadcast_to(t, (n, 3)).copy()
    T[5::13] = np.array([1e-40, 1.0, 1e-41])
    return _f32({"N": np.array([r[0] for r in rows]), "V": np.array([r[1] for r in rows]),
                 "L": np.array([r[2] for r in rows]), "T": T, "light_color": light, "attenuation": atten,
                 "BaseColor": np.array([r[3] for r in rows]), "Smoothness": np.array([r[4] for r in rows])})


def reference(s: dict, *, lobes=hk.LOBES, diffuse: str = "lambert", t_sign: float = -1.0, T=None) -> np.ndarray:
    return hk.hair_karis_direct(s["N"], s["T"] if T is None else T, s["V"], s["L"], s["light_color"],
                                s["attenuation"], s["BaseColor"], s["Smoothness"], lobes=lobes, diffuse=diffuse,
                                angles="reference", t_sign=t_sign)


def float32_spread(s: dict, fn=reference, draws: int = 4, seed: int = 0, **kw) -> np.ndarray:
    """How far the float64 reference moves when V, L and T move by ~1-2 float32 ulps (random signs per
    component, ``draws`` times): the accuracy limit of any float32 evaluation at each sample."""
    rng = np.random.default_rng(seed)
    base = fn(s, **kw)
    spread = np.zeros_like(base)
    for _ in range(draws):
        p = dict(s)
        for key in ("V", "L", "T"):
            v = np.asarray(s[key], dtype=np.float64)
            p[key] = v * (1.0 + ULP_REL * rng.choice([-1.0, 1.0], size=v.shape))
        spread = np.maximum(spread, np.abs(fn(p, **kw) - base))
    return spread


# ---------------------------------------------------------------------------------------------
# The shipped graph against the reference
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("kind", ["random", "adversarial"])
def test_probe_matches_reference(kind: str) -> None:
    s = random_samples(100_000) if kind == "random" else adversarial_samples()
    got = customlit.probe(HAIR, s)
    assert got.shape == (len(s["N"]), 3) and got.dtype == np.float32
    assert (got >= 0.0).all()
    # Adversarial rows are built around the degenerate points, so more of them are ill-conditioned.
    assert_probe_matches(got, reference(s), LIT_TOLERANCE,
                         spread=float32_spread(s), ill_fraction=1e-3 if kind == "random" else 0.05)


def test_narrowest_lobe_flank_is_within_float32_sensitivity() -> None:
    """Smoothness 1 (R width at its 1e-4 floor) and 0.98: L swept across the R peak in steps of 2e-6
    in sin(theta_L), in a rotated frame so that every dot product rounds. On the flanks
    d ln M / d x = x / B^2 reaches 1e5, so one float32 ulp of a dot product (6e-8) moves the result
    by ~1e-2 relative: the plain 1e-3 bound is out of reach of any float32 evaluation there, and the
    test holds the GPU to the reference's own float32 spread instead."""
    n = 4001
    T = np.array([1.0, 0.0, 0.0])
    sin_v = 0.3
    V = np.array([sin_v, 0.0, np.sqrt(1.0 - sin_v**2)])
    a = hk.hair_angles(hk.root_tangent(T[None]), V[None], np.array([[-sin_v, 0.0, V[2]]]))
    peak = -float(2.0 * np.sin(hk.ALPHA_R) * (np.cos(hk.ALPHA_R) * a.cos_half_phi[0, 0] * V[2]
                                               + np.sin(hk.ALPHA_R) * (-sin_v))) - sin_v
    sl = peak + np.linspace(-4e-3, 4e-3, n)
    L = np.stack([sl, np.zeros(n), np.sqrt(1.0 - sl * sl)], axis=-1)
    q, _ = np.linalg.qr(np.random.default_rng(12).normal(size=(3, 3)))  # a fixed rotation
    for smooth, height in ((1.0, 100.0), (0.98, 10.0)):
        s = _f32({"N": np.broadcast_to(q @ [0.0, 0.0, 1.0], (n, 3)), "V": np.broadcast_to(q @ V, (n, 3)),
                  "L": L @ q.T, "T": np.broadcast_to(q @ T, (n, 3)), "light_color": np.ones((n, 3)),
                  "attenuation": np.ones(n), "BaseColor": np.full((n, 3), 0.4), "Smoothness": np.full(n, smooth)})
        want = reference(s)
        assert want.max() > height  # the sweep does cross the peak
        spread = float32_spread(s, draws=8)
        assert_probe_matches(customlit.probe(HAIR, s), want, LIT_TOLERANCE, spread=spread, ill_fraction=1.0)
        assert_probe_matches(customlit.probe(variant(angles="reference"), s), want, LIT_TOLERANCE,
                             spread=spread, ill_fraction=1.0)


def test_probe_is_finite_and_non_negative_on_a_million_samples() -> None:
    """10^6 samples, one in ten a degenerate row (tiled adversarial set with random AO), in the four
    angles x diffuse variants, with the micro shadow on."""
    n = 1_000_000
    s = random_samples(n, seed=7)
    adv = adversarial_samples()
    m = adv["N"].shape[0]
    idx = np.arange(0, n, 10)
    for k, v in adv.items():
        s[k][idx] = v[np.arange(idx.size) % m]
    s["Occlusion"] = np.random.default_rng(8).choice([0.0, 1.0, 0.37, 1e-40], n).astype(np.float32)
    for angles in ("fast", "reference"):
        for diffuse in ("lambert", "kajiya"):
            got = customlit.probe(variant(angles=angles, diffuse=diffuse), s, keywords={"_MICRO_SHADOW"})
            assert np.isfinite(got).all() and (got >= 0.0).all(), (angles, diffuse)


# ---------------------------------------------------------------------------------------------
# Fast against reference angles
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("kind", ["random", "adversarial"])
def test_fast_angles_agree_with_reference_angles(kind: str) -> None:
    """docs/hair.md: the fast form gives the same results, within 1e-4 (plus the float32 spread)."""
    s = random_samples(100_000, seed=2) if kind == "random" else adversarial_samples()
    fast = customlit.probe(variant(angles="fast"), s).astype(np.float64)
    ref = customlit.probe(variant(angles="reference"), s).astype(np.float64)
    assert_probe_matches(fast, ref, Tolerance(rel=1e-4, abs=1e-6, floor=1e-3), spread=float32_spread(s),
                   ill_fraction=5e-3 if kind == "random" else 0.1)


def test_spirv_fast_has_no_trigonometry_and_fewer_transcendentals() -> None:
    """Counts after spirv-opt -O of setup + one light. The fast path has no Sin/Cos/Asin/Acos/Atan.
    It does have *more* square roots than the reference (each trig-derived cosine becomes a sqrt, and
    docs/hair.md's fast identities need three per light: |Lp||Vp|, cos(theta_d), cos(phi/2)); what it
    has fewer of is transcendental instructions and instructions overall."""
    fast = spirv_counts(variant(angles="fast"))
    ref = spirv_counts(variant(angles="reference"))
    assert fast.trig == 0, fast.ext
    assert ref.ext.get("Asin", 0) >= 2 and ref.ext.get("Acos", 0) >= 1, ref.ext
    assert fast.trig + fast.sqrt < ref.trig + ref.sqrt, (fast.ext, ref.ext)
    assert fast.total < ref.total
    assert fast.sqrt > ref.sqrt  # documented above: if this flips, update docs/hair.md


@pytest.mark.parametrize("options", [
    {"lobes": ("R",), "diffuse": "kajiya", "tangent": "map"},
    {"lobes": ("TT",), "angles": "reference", "strand": "tip_to_root"},
    {"lobes": ("TRT",), "tangent": "map", "angles": "reference", "diffuse": "kajiya"},
    {"lobes": ("R", "TT"), "strand": "tip_to_root"},
    {"lobes": ("TT", "TRT"), "diffuse": "kajiya"},
])
def test_option_variants_compile_as_hlsl(options: dict) -> None:
    """Every lobe subset (the full set is compiled above) through glslang's HLSL front end against
    the URP stub, the indirect term included."""
    counts = spirv_counts(variant(**options), indirect=True)
    assert counts.total > 0
    if options.get("angles", "fast") == "fast":
        assert counts.trig == 0


# ---------------------------------------------------------------------------------------------
# Lobes
# ---------------------------------------------------------------------------------------------


def _lambert(s: dict) -> np.ndarray:
    return hk.lambert_diffuse(s["N"], s["L"], s["BaseColor"]) * s["light_color"] * s["attenuation"][:, None]


def _sweep(sin_v: float, *, n: int = 20001, along: tuple = (1.0, 0.0, 0.0)) -> dict[str, np.ndarray]:
    """V fixed at sin(theta_V) along +T = ``along``, L swept in the plane of T and V (phi = 0)."""
    T = np.array(along)
    side = np.array([0.0, 0.0, 1.0])
    sl = np.linspace(-0.999, 0.999, n)
    V = sin_v * T + np.sqrt(1.0 - sin_v**2) * side
    L = sl[:, None] * T + np.sqrt(1.0 - sl**2)[:, None] * side
    return _f32({"N": np.broadcast_to([0.0, 1.0, 0.0], (n, 3)), "V": np.broadcast_to(V, (n, 3)), "L": L,
                 "T": np.broadcast_to(T, (n, 3)), "light_color": np.ones((n, 3)), "attenuation": np.ones(n),
                 "BaseColor": np.full((n, 3), 0.5), "Smoothness": np.full(n, 0.7)})


@pytest.mark.parametrize("sin_v", [-0.4, 0.0, 0.5])
def test_r_shift_sign_agrees_with_chiang(sin_v: float) -> None:
    """The R peak in sin(theta_L) + sin(theta_V) along +T (U, root -> tip) is on the same side for the
    shader (t = -T) as for pbrt's Chiang model (x = +T); with strand: tip_to_root it flips."""
    s = _sweep(sin_v)
    sl = s["L"][:, 0].astype(np.float64)
    peaks = {}
    for strand in ("root_to_tip", "tip_to_root"):
        r = customlit.probe(variant(lobes=("R",), strand=strand), s).astype(np.float64) - _lambert(s)
        peaks[strand] = float(sl[np.argmax(r[:, 1])] + sin_v)
    wo = hc.world_to_local(s["T"], s["N"], s["V"])
    wi = hc.world_to_local(s["T"], s["N"], s["L"])
    chiang = np.zeros(sl.size)
    for h, w in zip(*hc.h_quadrature(16), strict=True):
        chiang += w * hc.scattering_lobes(wo, wi, h, 0.0, 0.2, 0.3)[0][:, 0]
    chiang_peak = float(sl[np.argmax(chiang)] + sin_v)
    assert chiang_peak > 0.02 and peaks["root_to_tip"] > 0.02, (chiang_peak, peaks)
    assert peaks["tip_to_root"] < -0.02, peaks


def test_tt_only_when_the_light_is_behind_the_strand() -> None:
    """TT alone (Lambert subtracted): a light behind the strand (phi = pi) transmits, the same light
    in front (phi = 0) gives < 1e-3 of that, at the TT peak elevation (sinL = -alpha_TT along +T)."""
    a = -hk.ALPHA_TT
    V = np.array([0.0, 0.0, 1.0])
    front = np.array([a, 0.0, np.sqrt(1.0 - a * a)])
    back = np.array([a, 0.0, -np.sqrt(1.0 - a * a)])
    s = _f32({"N": np.array([[0.0, 0.0, 1.0]] * 2), "V": np.array([V, V]), "L": np.array([front, back]),
              "T": np.array([[1.0, 0.0, 0.0]] * 2), "light_color": np.ones((2, 3)), "attenuation": np.ones(2),
              "BaseColor": np.full((2, 3), 0.8), "Smoothness": np.full(2, 0.5)})
    tt = customlit.probe(variant(lobes=("TT",)), s).astype(np.float64) - _lambert(s)
    assert tt[1].min() > 0.1, tt
    assert np.all(tt[0] < 1e-3 * tt[1]), tt
    want = np.pi * hk.lobes_separately(s["T"], s["V"], s["L"], s["BaseColor"], s["Smoothness"])["TT"]
    np.testing.assert_allclose(tt, want, rtol=1e-3, atol=1e-6)


def test_trt_is_tinted_by_base_color_and_r_is_not() -> None:
    """TRT's channels follow BaseColor^(0.8 / cos(theta_d)); R is the same in every channel."""
    s = _sweep(0.3, n=201)
    s["BaseColor"] = np.broadcast_to(np.array([0.9, 0.5, 0.2], np.float32), s["BaseColor"].shape).copy()
    trt = customlit.probe(variant(lobes=("TRT",)), s).astype(np.float64) - _lambert(s)
    r = customlit.probe(variant(lobes=("R",)), s).astype(np.float64) - _lambert(s)
    i = int(np.argmax(trt[:, 0]))
    a = hk.hair_angles(hk.root_tangent(s["T"][i:i + 1]), s["V"][i:i + 1], s["L"][i:i + 1])
    tint = np.array([0.9, 0.5, 0.2]) ** (0.8 / a.cos_theta_d[0, 0])
    np.testing.assert_allclose(trt[i] / trt[i, 0], tint / tint[0], rtol=2e-3)
    assert trt[i, 0] > trt[i, 1] > trt[i, 2] > 0.0
    big = r[:, 0] > 1e-3
    np.testing.assert_allclose(r[big, 1] / r[big, 0], 1.0, rtol=1e-3)
    np.testing.assert_allclose(r[big, 2] / r[big, 0], 1.0, rtol=1e-3)


# ---------------------------------------------------------------------------------------------
# Options, micro shadow, indirect
# ---------------------------------------------------------------------------------------------


@pytest.mark.parametrize("lobes", [("R",), ("TT",), ("TRT",), ("R", "TRT")])
@pytest.mark.parametrize("diffuse", ["lambert", "kajiya"])
def test_lobe_and_diffuse_options_match_reference(lobes: tuple, diffuse: str) -> None:
    s = random_samples(20_000, seed=3)
    got = customlit.probe(variant(lobes=lobes, diffuse=diffuse), s)
    kw = {"lobes": lobes, "diffuse": diffuse}
    assert_probe_matches(got, reference(s, **kw), LIT_TOLERANCE, spread=float32_spread(s, **kw))


def test_tangent_map_and_strand_direction() -> None:
    """tangent: map reads TangentTS in the (tangent, bitangent, normal) frame, whose rows the probe
    builds as T, cross(N, T), N; strand: tip_to_root uses t = +T."""
    s = random_samples(20_000, seed=4)
    B = np.cross(s["N"].astype(np.float64), s["T"].astype(np.float64))
    rng = np.random.default_rng(5)
    ts = _unit(rng.normal(size=(20_000, 3))).astype(np.float32)
    world = (ts[:, :1] * s["T"] + ts[:, 1:2] * B + ts[:, 2:] * s["N"]).astype(np.float64)
    world = world / np.linalg.norm(world, axis=1, keepdims=True)
    got = customlit.probe(variant(tangent="map"), dict(s, TangentTS=ts))
    assert_probe_matches(got, reference(s, T=world), LIT_TOLERANCE,
                         spread=float32_spread(dict(s, T=world.astype(np.float32))))
    x = np.broadcast_to(np.array([1.0, 0.0, 0.0], np.float32), (20_000, 3))
    np.testing.assert_array_equal(customlit.probe(variant(tangent="map"), dict(s, TangentTS=x)),
                                  customlit.probe(variant(tangent="uv"), s))
    got = customlit.probe(variant(strand="tip_to_root"), s)
    assert_probe_matches(got, reference(s, t_sign=1.0), LIT_TOLERANCE, spread=float32_spread(s, t_sign=1.0))


def test_micro_shadow_multiplies_direct_light() -> None:
    s = random_samples(20_000, seed=6)
    s["Occlusion"] = np.random.default_rng(7).uniform(0.0, 1.0, 20_000).astype(np.float32)
    nol = np.clip(np.sum(s["N"].astype(np.float64) * s["L"], axis=1), 0.0, 1.0)
    for strength in (1.0, 0.5):
        got = customlit.probe(HAIR, s, keywords={"_MICRO_SHADOW"}, uniforms={"_MicroShadowStrength": strength})
        want = reference(s) * hk.micro_shadow(nol, s["Occlusion"], strength)[:, None]
        spread = float32_spread(s) * hk.micro_shadow(nol, s["Occlusion"], strength)[:, None]
        assert_probe_matches(got, want, LIT_TOLERANCE, spread=spread)


def _env_integral(fn) -> float:
    phi = np.linspace(-np.pi, np.pi, 200_001)
    return float(np.trapezoid(fn(phi), phi))


def test_indirect_is_sh_diffuse_plus_preintegrated_lobes() -> None:
    """Constant SH ambient a and a uniform reflection probe e: indirect = AO (a BaseColor
    + e (E_R + E_TRT) + a E_TT), with E_p = A_p at the lobe's fake light times int N_p dphi
    (docs/hair.md, 'Indirect')."""
    s = random_samples(20_000, seed=8)
    s["Occlusion"] = np.random.default_rng(9).uniform(0.0, 1.0, 20_000).astype(np.float32)
    ambient = np.array([0.3, 0.5, 0.8])
    sh = project_sh9(lambda d: np.broadcast_to(ambient, d.shape))
    env = np.array([0.9, 0.6, 0.2])
    got = customlit.probe(HAIR, {k: s[k] for k in ("N", "V", "T", "BaseColor", "Smoothness", "Occlusion")},
                          indirect=True, sh=sh, env_color=tuple(env))
    t = -s["T"].astype(np.float64)
    sv = np.clip(np.sum(t * s["V"], axis=1, keepdims=True), -1.0, 1.0)
    cv = np.maximum(np.sqrt(np.maximum(1.0 - sv * sv, 0.0)), hk.MIN_COS_THETA_D)
    bc = s["BaseColor"].astype(np.float64)
    e_r = _env_integral(lambda p: 0.25 * np.cos(p / 2)) * hk.hair_fresnel(cv)
    f = hk.hair_fresnel(0.5 * cv)
    e_trt = _env_integral(lambda p: np.exp(17.0 * np.cos(p) - 16.78)) * (1 - f) ** 2 * f * hk.color_power(bc, 0.8 / cv)
    e_tt = (_env_integral(lambda p: np.exp(-3.65 * np.cos(p) - 3.98)) * (1 - hk.hair_fresnel(cv)) ** 2
            * hk.color_power(bc, 0.5 / cv))
    want = s["Occlusion"][:, None] * (ambient * bc + env * (e_r + e_trt) + ambient * e_tt)
    np.testing.assert_allclose(got, want, rtol=2e-4, atol=1e-6)


# ---------------------------------------------------------------------------------------------
# Ground truth: the Karis-vs-Chiang error, held
# ---------------------------------------------------------------------------------------------

#: Relative L2 error of the default option set (numpy reference) against the h-averaged Chiang model
#: on a 128 x 8 x 24 grid, measured with ha.FITTED_BETA_M (see docs/hair.md). A change to the model,
#: the references or the mapping that makes it worse by more than 0.005 fails here.
HELD_ERROR = {0.5: 0.5165, 0.7: 0.5066}


def test_karis_vs_chiang_error_is_held() -> None:
    grid = ha.Grid.make(128, 8, 24)
    for smooth, bound in HELD_ERROR.items():
        err = ha.karis_chiang_error(smooth, ha.FITTED_BETA_M[smooth], {}, grid=grid)
        assert err <= bound + 0.005, (smooth, err, bound)


def test_fitted_roughness_mapping_is_current() -> None:
    """FITTED_BETA_M is what fit_beta_m finds (the benchmark refits every run)."""
    assert ha.fit_beta_m(0.7) == pytest.approx(ha.FITTED_BETA_M[0.7], rel=2e-3)


# ---------------------------------------------------------------------------------------------
# The graph and its texture
# ---------------------------------------------------------------------------------------------


def test_packed_texture_is_reproducible(tmp_path) -> None:
    from PIL import Image

    from tools.hair_texture import write_png

    shipped = ROOT / "textures" / "hair_normal_ao.png"
    assert write_png(str(tmp_path / "t.png")) and (tmp_path / "t.png").read_bytes() == shipped.read_bytes()
    img = np.asarray(Image.open(shipped), dtype=np.float64) / 255.0
    xy = img[..., :2] * 2.0 - 1.0
    assert np.all(np.sum(xy * xy, axis=-1) < 1.0)  # UnpackNormalRG rebuilds z > 0
    assert 0.2 < img[..., 2].min() < img[..., 2].max() <= 1.0
    # Strands along U: the normal changes far more across V (rows) than along U (columns).
    assert np.abs(np.diff(xy[..., 1], axis=0)).mean() > 5 * np.abs(np.diff(xy[..., 1], axis=1)).mean()


def test_hair_graph_declares_what_the_preview_needs() -> None:
    from customlit.targets.urp import urp_output

    cg = compile_graph(load_graph(HAIR))
    assert cg.model.options == {"angles": "fast", "fit": "karis", "diffuse": "lambert", "lobes": ("R", "TT", "TRT"),
                                "tangent": "uv", "strand": "root_to_tip",
                                "precision": "float"}
    assert cg.features == ["_MICRO_SHADOW"]
    assert cg.graph.properties["_NormalAO"].default == "bump"  # linear data, flat normal, AO 1 by default
    out = urp_output(cg)
    assert '_MicroShadowStrength("Micro Shadow Strength", Range(0, 1)) = 0.8' in out.shader
    assert out.shader.count("float _MicroShadowStrength;") == 6  # once per pass cbuffer (MotionVectors too)
    assert cg.graph.properties["_NormalAO"].file == "../textures/hair_normal_ao.png"
    assert "shader_feature_local_fragment _MICRO_SHADOW" in out.shader
    assert "CL_UnpackNormalRG(normalAO.rg" in out.shader
    assert "asin" not in out.include and "acos" not in out.include


# ---- Preview under scenes/hair.yaml ---------------------------------------------------------


def test_hair_preview_highlight_band_runs_across_the_strands():
    """The R highlight (full model minus the model without R) is a band across the strands: its
    extent perpendicular to T, in the card plane, exceeds its extent along T."""
    from customlit.compile.pipeline import compile_graph
    from customlit.render.preview import Renderer, scene_keywords
    from customlit.render.scene_yaml import load_scene

    root = ROOT
    scene = load_scene(str(root / "scenes" / "hair.yaml"))
    text = (root / "graphs" / "hair.yaml").read_text()
    full = compile_graph(load_graph_text(text, str(root / "graphs" / "hair.yaml")))
    no_r = compile_graph(load_graph_text(text.replace("lighting: {model: hair}",
                                                      "lighting: {model: hair, options: {lobes: [TT, TRT]}}"),
                                         str(root / "graphs" / "hair.yaml")))
    r = Renderer(scene, (256, 256))
    kws = scene_keywords(scene)
    img = r.render(full, kws).hdr
    assert np.isfinite(img).all() and (img >= 0).all()
    spec = (img - r.render(no_r, kws).hdr) @ np.array([0.2126, 0.7152, 0.0722])
    tangent, pos = r.render_debug(full, kws, "tangent")
    normal, _ = r.render_debug(full, kws, "normal")
    hair = pos[..., 3] > 0.5
    assert hair.mean() > 0.1
    band = hair & (spec > 0.5 * spec[hair].max())
    assert band.sum() > 50
    t = tangent[band][:, :3].mean(0)
    t /= np.linalg.norm(t)
    across = np.cross(normal[band][:, :3].mean(0), t)
    across /= np.linalg.norm(across)
    p = pos[band][:, :3]
    along_extent = np.percentile(p @ t, 95) - np.percentile(p @ t, 5)
    across_extent = np.percentile(p @ across, 95) - np.percentile(p @ across, 5)
    assert across_extent > 1.5 * along_extent, (across_extent, along_extent)
