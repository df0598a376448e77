"""Tests of the independent numpy references (customlit.reference)."""

from __future__ import annotations

import numpy as np
import pytest

from customlit.reference import attenuation as att
from customlit.reference import hair_chiang as hc
from customlit.reference import hair_karis as hk
from customlit.reference import lit, sh
from customlit.reference.vec import HALF_MIN, HALF_MIN_SQRT, normalize, safe_normalize, saturate

BETAS = (0.1, 0.3, 0.5, 0.7, 0.9)


def random_dirs(rng: np.random.Generator, n: int) -> np.ndarray:
    return normalize(rng.normal(size=(n, 3)))


def uniform_sphere(u1: np.ndarray, u2: np.ndarray) -> np.ndarray:
    """pbrt ``UniformSampleSphere``: z = 1 - 2 u1, phi = 2 pi u2 (pdf 1 / (4 pi))."""
    z = 1.0 - 2.0 * u1
    r = np.sqrt(np.maximum(0.0, 1.0 - z * z))
    phi = 2.0 * np.pi * u2
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=-1)


# ---------------------------------------------------------------------------------------------
# vec
# ---------------------------------------------------------------------------------------------


def test_vec_helpers_guard_degenerate_inputs() -> None:
    assert np.all(safe_normalize(np.zeros((2, 3))) == 0.0)
    assert saturate(np.array([np.nan, -1.0, 0.5, 2.0])).tolist() == [0.0, 0.0, 0.5, 1.0]


# ---------------------------------------------------------------------------------------------
# SH
# ---------------------------------------------------------------------------------------------


def test_sh_constant_environment_returns_radiance() -> None:
    c = np.array([0.2, 0.5, 1.3])
    packed = sh.pack_unity_sh(sh.project_sh9(lambda d: np.broadcast_to(c, d.shape)))
    normals = random_dirs(np.random.default_rng(1), 500)
    np.testing.assert_allclose(sh.sample_sh(normals, packed), np.broadcast_to(c, (500, 3)), atol=1e-12)
    # SHA.w is the only non-zero constant: c itself (k0 * 2 sqrt(pi) = 1).
    np.testing.assert_allclose([packed[f"unity_SHA{ch}"][3] for ch in "rgb"], c, atol=1e-12)


def test_sh_packing_layout() -> None:
    coeffs = np.zeros((9, 3))
    coeffs[6, 0] = 1.0  # Y20 only, red only
    coeffs[8, 2] = 1.0  # Y22 only, blue only
    p = sh.pack_unity_sh(coeffs)
    c6 = sh.K3 * 0.25
    np.testing.assert_allclose(p["unity_SHAr"], [0, 0, 0, -c6])
    np.testing.assert_allclose(p["unity_SHBr"], [0, 0, 3 * c6, 0])
    np.testing.assert_allclose(p["unity_SHC"], [0, 0, sh.K4 * 0.25, 1.0])
    coeffs = np.zeros((9, 3))
    coeffs[3, 1] = 1.0  # Y11 ~ -x, green
    p = sh.pack_unity_sh(coeffs)
    np.testing.assert_allclose(p["unity_SHAg"], [-sh.K1 * 2 / 3, 0, 0, 0])


def _band_limited_env(d: np.ndarray) -> np.ndarray:
    """A positive radiance with only l <= 2 content."""
    x, y, z = d[:, 0], d[:, 1], d[:, 2]
    r = 1.0 + 0.5 * z + 0.3 * x * y + 0.2 * (x * x - y * y)
    g = 0.7 - 0.2 * y + 0.25 * z * z
    b = 0.4 + 0.3 * x - 0.1 * x * z
    return np.stack([r, g, b], axis=-1)


def test_sh_band_limited_environment_matches_bruteforce() -> None:
    normals = random_dirs(np.random.default_rng(2), 64)
    got = sh.sample_sh(normals, sh.pack_unity_sh(sh.project_sh9(_band_limited_env)))
    want = sh.irradiance_over_pi_bruteforce(_band_limited_env, normals)
    np.testing.assert_allclose(got, want, atol=2e-5)


def _lobe_env(d: np.ndarray) -> np.ndarray:
    """A 'directional-ish' sky: a sharp lobe toward +z-ish plus a dim floor."""
    axis = normalize(np.array([0.3, 0.2, 0.9]))
    lobe = np.exp(20.0 * (d @ axis - 1.0))
    return np.stack([3.0 * lobe + 0.05, 2.0 * lobe + 0.05, 1.0 * lobe + 0.1], axis=-1)


def test_sh_directional_environment_within_l2_truncation_bound() -> None:
    normals = random_dirs(np.random.default_rng(3), 128)
    got = sh.sample_sh(normals, sh.pack_unity_sh(sh.project_sh9(_lobe_env)))
    want = sh.irradiance_over_pi_bruteforce(_lobe_env, normals)
    bound = sh.l2_truncation_bound(3.05)
    err = np.abs(got - want).max()
    assert err <= bound
    assert err < 0.05 * want.max()  # measured 0.0117 = 3.5 % of the 0.33 peak (bound 0.374)


def test_sh_projection_from_samples_agrees_with_quadrature() -> None:
    rng = np.random.default_rng(4)
    dirs = uniform_sphere(rng.random(400_000), rng.random(400_000))
    mc = sh.project_sh9(samples=(dirs, _band_limited_env(dirs)))
    quad = sh.project_sh9(_band_limited_env)
    np.testing.assert_allclose(mc, quad, atol=0.02)


# ---------------------------------------------------------------------------------------------
# Lit
# ---------------------------------------------------------------------------------------------


def test_lit_rough_dielectric_normal_incidence_closed_form() -> None:
    up = np.array([[0.0, 0.0, 1.0]])
    base = np.array([0.8, 0.5, 0.2])
    light = np.array([2.0, 1.0, 0.5])
    got = lit.lit_direct(up, up, up, light, 0.75, base, 0.0, 0.0)
    # p = 1, roughness = roughness2 = 1, normalization 6; NoH = LoH = 1 -> d = 1.00001.
    spec = 1.0 / (1.00001**2 * 1.0 * 6.0)
    want = (0.96 * base + 0.04 * spec) * light * 0.75
    np.testing.assert_allclose(got[0], want, rtol=1e-12)


def test_lit_smooth_metal_normal_incidence_closed_form() -> None:
    up = np.array([[0.0, 0.0, 1.0]])
    base = np.array([0.9, 0.6, 0.3])
    got = lit.lit_direct(up, up, up, 1.0, 1.0, base, 1.0, 1.0)
    r = HALF_MIN_SQRT
    r2 = max(r * r, HALF_MIN)
    d = r2 - 1.0 + 1.00001
    spec = r2 / (d * d * (4.0 * r + 2.0))
    np.testing.assert_allclose(got[0], base * spec, rtol=1e-12)
    assert np.all(np.isfinite(got))


def test_lit_specular_is_reciprocal() -> None:
    rng = np.random.default_rng(5)
    n = 2000
    N = random_dirs(rng, n)
    V = random_dirs(rng, n)
    L = random_dirs(rng, n)
    brdf = lit.initialize_brdf_data(np.array([0.5, 0.5, 0.5]), rng.random(n), rng.random(n))
    np.testing.assert_allclose(
        lit.direct_brdf_specular(brdf, N, L, V), lit.direct_brdf_specular(brdf, N, V, L), rtol=1e-12
    )


def test_lit_degenerate_half_vector_and_backfacing() -> None:
    V = np.array([[0.0, 0.6, 0.8]])
    N = np.array([[0.0, 0.0, 1.0]])
    out = lit.lit_direct(N, V, -V, 1.0, 1.0, [0.5, 0.5, 0.5], 0.3, 0.7)
    assert np.all(np.isfinite(out)) and np.all(out == 0.0)  # -V is below the horizon here
    brdf = lit.initialize_brdf_data([0.5, 0.5, 0.5], 0.3, 0.7)
    spec = lit.direct_brdf_specular(brdf, N, -V, V)  # H = SafeNormalize(0) = 0
    np.testing.assert_allclose(spec, brdf.roughness2 / (1.00001**2 * 0.1 * brdf.normalization_term))


def test_lit_indirect_constant_sky() -> None:
    c = np.array([0.3, 0.6, 0.9])
    coeffs = sh.project_sh9(lambda d: np.broadcast_to(c, d.shape))
    rng = np.random.default_rng(6)
    N = random_dirs(rng, 100)
    V = N.copy()
    base = np.array([0.7, 0.4, 0.2])
    # Diffuse only: SH * albedo * 0.96 (1 - metallic) * occlusion.
    got = lit.lit_indirect(N, V, base, 0.25, 0.5, 0.8, coeffs)
    np.testing.assert_allclose(got, np.broadcast_to(c * base * 0.96 * 0.75 * 0.8, got.shape), rtol=1e-12)
    # Smooth metal at normal view: fresnel 0 -> env * F0 / (roughness2 + 1).
    env = np.array([1.5, 1.0, 0.5])
    got = lit.lit_indirect(N, V, base, 1.0, 1.0, 1.0, coeffs, lambda r, p: np.broadcast_to(env, r.shape))
    np.testing.assert_allclose(got, np.broadcast_to(env * base / (HALF_MIN + 1.0), got.shape), rtol=1e-12)


# ---------------------------------------------------------------------------------------------
# Attenuation
# ---------------------------------------------------------------------------------------------


def test_distance_attenuation_guard_range_and_monotone() -> None:
    p = att.light_params(light_range=10.0)
    np.testing.assert_allclose(p, [0.01, 1.0 / 0.36, 0.0, 1.0])
    assert att.distance_attenuation(0.0, p) == pytest.approx(1.0 / HALF_MIN)
    d2 = np.linspace(0.5, 120.0, 500)
    a = att.distance_attenuation(d2, p)
    assert np.all(np.diff(a) <= 0.0)
    assert att.distance_attenuation(100.0, p) == 0.0
    assert np.all(att.distance_attenuation(np.array([100.0001, 150.0, 1e6]), p) == 0.0)
    assert att.distance_attenuation(25.0, p) == pytest.approx((1.0 - 0.0625) ** 2 / 25.0)


def test_directional_light_attenuation_is_one() -> None:
    p = att.light_params()
    np.testing.assert_array_equal(p, [0.0, 1.0, 0.0, 1.0])
    L, a = att.additional_light(np.zeros((3, 3)), [0.0, 0.6, 0.8, 0.0], p)
    np.testing.assert_allclose(a, 1.0)
    np.testing.assert_allclose(L, [[0.0, 0.6, 0.8]] * 3)


def test_spot_cone() -> None:
    p = att.light_params(light_range=20.0, spot_angle=60.0, inner_spot_angle=30.0)
    cos_outer, cos_inner = np.cos(np.radians(30.0)), np.cos(np.radians(15.0))
    np.testing.assert_allclose(p[2:], [1.0 / (cos_inner - cos_outer), -cos_outer / (cos_inner - cos_outer)])
    spot_dir = att.spot_direction_from_forward([0.0, 0.0, -1.0])  # light looks down -z
    angles = np.radians([0.0, 10.0, 15.0, 22.0, 30.0, 45.0, 120.0])
    L = np.stack([np.sin(angles), np.zeros_like(angles), np.cos(angles)], axis=-1)
    a = att.angle_attenuation(spot_dir, L, p)
    assert np.all(a[:3] == 1.0)
    assert 0.0 < a[3] < 1.0
    np.testing.assert_allclose(a[3], ((np.cos(angles[3]) - cos_outer) / (cos_inner - cos_outer)) ** 2)
    assert np.all(a[4:] == 0.0)


def test_spot_default_inner_angle() -> None:
    p = att.light_params(light_range=5.0, spot_angle=90.0)
    cos_outer = np.cos(np.radians(45.0))
    cos_inner = np.cos(np.arctan(np.tan(np.radians(45.0)) * 46.0 / 64.0))
    np.testing.assert_allclose(p[2], 1.0 / (cos_inner - cos_outer))


def test_additional_light_point() -> None:
    p = att.light_params(light_range=4.0)
    pos = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [3.0, 0.0, 2.0]])
    L, a = att.additional_light(pos, [0.0, 0.0, 2.0, 1.0], p)
    np.testing.assert_allclose(L, [[0, 0, 1], [0, 0, 1], [-1, 0, 0]], atol=1e-15)
    np.testing.assert_allclose(
        a, [(1 - (4 / 16) ** 2) ** 2 / 4, (1 - (1 / 16) ** 2) ** 2, (1 - (9 / 16) ** 2) ** 2 / 9]
    )


# ---------------------------------------------------------------------------------------------
# Hair (Karis)
# ---------------------------------------------------------------------------------------------


def _hair_inputs(n: int = 3000, seed: int = 7) -> tuple[np.ndarray, ...]:
    rng = np.random.default_rng(seed)
    return random_dirs(rng, n), random_dirs(rng, n), random_dirs(rng, n), random_dirs(rng, n)


def test_karis_tt_trt_symmetric_and_r_symmetric_without_shift(monkeypatch: pytest.MonkeyPatch) -> None:
    N, T, V, L = _hair_inputs()
    base = np.array([0.6, 0.35, 0.2])
    for s in (0.0, 0.5, 0.9):
        a = hk.lobes_separately(T, V, L, base, s)
        b = hk.lobes_separately(T, L, V, base, s)
        np.testing.assert_allclose(a["TT"], b["TT"], rtol=1e-12, atol=1e-300)
        np.testing.assert_allclose(a["TRT"], b["TRT"], rtol=1e-12, atol=1e-300)
    # The R shift s_R uses theta_V only, so R is reciprocal exactly when the cuticle shift is 0.
    monkeypatch.setattr(hk, "ALPHA_R", 0.0)
    for s in (0.0, 0.5, 0.9):
        a = hk.lobes_separately(T, V, L, base, s)
        b = hk.lobes_separately(T, L, V, base, s)
        np.testing.assert_allclose(a["R"], b["R"], rtol=1e-10, atol=1e-300)


def test_karis_fast_angles_match_reference() -> None:
    N, T, V, L = _hair_inputs(20000, 8)
    base = np.array([0.5, 0.3, 0.1])
    for s in (0.0, 0.3, 0.6, 0.9, 1.0):
        ref = hk.hair_karis_direct(N, T, V, L, 1.0, 1.0, base, s, angles="reference")
        fast = hk.hair_karis_direct(N, T, V, L, 1.0, 1.0, base, s, angles="fast")
        np.testing.assert_allclose(fast, ref, rtol=1e-4, atol=1e-6)


def _degenerate_cases() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    t = np.array([0.0, 1.0, 0.0])
    other = normalize(np.array([0.3, 0.2, 0.9]))
    dirs = [t, -t, other, -other, normalize(np.array([1.0, 0.0, 0.0])), np.array([0.0, 0.0, 1.0])]
    Vs, Ls = [], []
    for v in dirs:
        for l_ in dirs:
            Vs.append(v)
            Ls.append(l_)
    V = np.array(Vs)
    L = np.array(Ls)
    n = V.shape[0]
    T = np.broadcast_to(t, (n, 3))
    N = np.broadcast_to(np.array([0.0, 0.0, 1.0]), (n, 3))
    return N, T, V, L


@pytest.mark.parametrize("angles", ["reference", "fast"])
@pytest.mark.parametrize("diffuse", ["lambert", "kajiya"])
def test_karis_finite_nonnegative_on_degenerate_inputs(angles: str, diffuse: str) -> None:
    N, T, V, L = _degenerate_cases()
    for base in ([0.0, 0.0, 0.0], [1.0, 1.0, 1.0], [1e-30, 0.5, 1.0]):
        for s in (0.0, 1.0, 0.999, 0.5):
            out = hk.hair_karis_direct(N, T, V, L, 1.0, 1.0, base, s, diffuse=diffuse, angles=angles)
            assert np.all(np.isfinite(out)), (base, s)
            assert np.all(out >= 0.0), (base, s)
            for shadow in (0.0, 0.5):
                kk = hk.kajiya_kay_diffuse(T, V, L, base, 1.0, shadow)
                assert np.all(np.isfinite(kk)) and np.all(kk >= 0.0)


def test_karis_nan_safe_clamp() -> None:
    N, T, V, L = _hair_inputs(10)
    out = hk.hair_karis_s(T, V, L, [np.nan, 0.5, 0.5], 0.5)
    assert np.all(out[:, 0] == 0.0)


def test_karis_lobe_selection_sums() -> None:
    N, T, V, L = _hair_inputs(500)
    base = np.array([0.5, 0.3, 0.2])
    parts = hk.lobes_separately(T, V, L, base, 0.6)
    total = hk.hair_karis_s(T, V, L, base, 0.6)
    np.testing.assert_allclose(total, parts["R"] + parts["TT"] + parts["TRT"], rtol=1e-12)
    only_r = hk.hair_karis_direct(N, T, V, L, 1.0, 1.0, base, 0.6, lobes=("R",))
    nol = saturate(np.sum(N * L, axis=-1))[:, None]
    np.testing.assert_allclose(only_r, np.pi * parts["R"] + base * nol, rtol=1e-12)


def test_micro_shadow() -> None:
    assert hk.micro_shadow(0.3, 1.0, 1.0) == 1.0
    assert hk.micro_shadow(0.3, 0.0, 0.0) == 1.0
    assert hk.micro_shadow(0.3, 0.0, 1.0) == 0.0
    assert hk.micro_shadow(0.8, 0.5, 0.5) == pytest.approx(0.5 + 0.5 * 0.3)


def _r_peak_along_T(model: str, sin_v: float) -> float:
    """sin(theta_L) + sin(theta_V) measured along +T at the R-lobe maximum, phi = 0 (L's azimuth = V's)."""
    T = np.array([1.0, 0.0, 0.0])
    N = np.array([0.0, 0.0, 1.0])
    cos_v = np.sqrt(1 - sin_v**2)
    V = np.array([sin_v, 0.0, cos_v])
    sin_l = np.linspace(-0.999, 0.999, 20001)
    L = np.stack([sin_l, np.zeros_like(sin_l), np.sqrt(1 - sin_l**2)], axis=-1)
    n = sin_l.size
    if model == "karis":
        r = hk.lobes_separately(np.broadcast_to(T, (n, 3)), np.broadcast_to(V, (n, 3)), L, 0.5, 0.7)["R"][
            :, 0
        ]
    else:
        wo = hc.world_to_local(
            np.broadcast_to(T, (n, 3)), np.broadcast_to(N, (n, 3)), np.broadcast_to(V, (n, 3))
        )
        wi = hc.world_to_local(np.broadcast_to(T, (n, 3)), np.broadcast_to(N, (n, 3)), L)
        r = hc.scattering_lobes(wo, wi, 0.0, 0.0, 0.3, 0.3)[0][:, 0]
    return float(sin_l[np.argmax(r)] + sin_v)


def test_r_lobe_shift_sign_matches_ground_truth() -> None:
    """Karis with t = -T (toward the root) and pbrt with x = +T shift R the same way (toward +T)."""
    for sin_v in (-0.4, 0.0, 0.5):
        karis = _r_peak_along_T("karis", sin_v)
        chiang = _r_peak_along_T("chiang", sin_v)
        assert karis > 0.02 and chiang > 0.02, (sin_v, karis, chiang)


# ---------------------------------------------------------------------------------------------
# Hair (Chiang / pbrt-v3)
# ---------------------------------------------------------------------------------------------


def test_chiang_parameter_mappings() -> None:
    v = hc.longitudinal_variances(0.3)
    v0 = (0.726 * 0.3 + 0.812 * 0.09 + 3.7 * 0.3**20) ** 2
    np.testing.assert_allclose(v, [v0, v0 / 4, 4 * v0, 4 * v0])
    assert hc.azimuthal_scale(0.3) == pytest.approx(
        0.626657069 * (0.265 * 0.3 + 1.194 * 0.09 + 5.372 * 0.3**22)
    )
    assert hc.chiang_d(0.0) == pytest.approx(5.969)
    np.testing.assert_allclose(hc.sigma_a_from_color([1.0, 0.5, 0.25], 0.3)[0], 0.0)
    d = 5.969 - 0.215 * 0.3 + 2.532 * 0.09 - 10.73 * 0.027 + 5.574 * 0.0081 + 0.245 * 0.00243
    np.testing.assert_allclose(hc.sigma_a_from_color([0.5], 0.3), (np.log(0.5) / d) ** 2)
    s2k, c2k = hc.scale_tilt_terms(2.0)
    np.testing.assert_allclose(s2k, np.sin(np.radians([2.0, 4.0, 8.0])))
    np.testing.assert_allclose(c2k, np.cos(np.radians([2.0, 4.0, 8.0])))


def test_chiang_f_includes_inverse_normal_cosine_and_frame() -> None:
    rng = np.random.default_rng(9)
    n = 1000
    T, N = random_dirs(rng, n), random_dirs(rng, n)
    x, y, z = hc.local_frame(T, N)
    np.testing.assert_allclose(np.cross(x, y), z, atol=1e-12)
    np.testing.assert_allclose(x, T, atol=1e-12)
    wo = hc.world_to_local(T, N, random_dirs(rng, n))
    wi = hc.world_to_local(T, N, random_dirs(rng, n))
    s = hc.scattering(wo, wi, 0.2, [0.3, 0.6, 1.2], 0.3, 0.3)
    np.testing.assert_allclose(
        hc.f(wo, wi, 0.2, [0.3, 0.6, 1.2], 0.3, 0.3) * np.abs(wi[:, 2:3]), s, rtol=1e-12
    )
    assert np.all(np.isfinite(s)) and np.all(s >= 0.0)
    avg = hc.scattering_h_averaged(wo, wi, [0.3, 0.6, 1.2], 0.3, 0.3, n_h=16)
    assert np.all(np.isfinite(avg)) and np.all(avg >= 0.0)


def test_chiang_absorption_loses_energy() -> None:
    rng = np.random.default_rng(10)
    wo = np.broadcast_to(normalize(np.array([0.2, 0.4, 0.9])), (200_000, 3))
    wi = uniform_sphere(rng.random(200_000), rng.random(200_000))
    h = -1.0 + 2.0 * rng.random(200_000)
    sigma = hc.sigma_a_from_color([0.6, 0.3, 0.1], 0.3)
    e = hc.scattering(wo, wi, h, sigma, 0.5, 0.5).mean(axis=0) * 4.0 * np.pi
    assert np.all(e < 0.99) and e[0] > e[1] > e[2]


def chiang_white_furnace(beta_m: float, beta_n: float, seed: int = 20161016) -> float:
    """pbrt ``TEST(Hair, WhiteFurnace)``: sigma_a = 0, alpha = 0, one random wo, wi uniform on the
    sphere, estimate of ``integral f |cos theta_i| dw = integral S dw``.

    Variance reduction (documented departure from pbrt's plain 300k-sample loop): h is integrated
    with an 8-point Gauss-Legendre rule and wi is a jittered-stratified 192 x 384 grid of the same
    uniform-sphere map; the standard deviation of the estimate is <= 0.003 (plain MC at 300k gives
    0.047 at beta = 0.1, 0.1).
    """
    rng = np.random.default_rng(seed)
    wo = uniform_sphere(*rng.random(2))[None, :]
    nx, nphi = 192, 384
    i, j = np.meshgrid(np.arange(nx), np.arange(nphi), indexing="ij")
    total = 0.0
    for hk_, wk in zip(*hc.h_quadrature(8), strict=True):
        u1 = (i.ravel() + rng.random(i.size)) / nx
        u2 = (j.ravel() + rng.random(i.size)) / nphi
        wi = uniform_sphere(u1, u2)
        s = hc.scattering(np.broadcast_to(wo, wi.shape), wi, hk_, 0.0, beta_m, beta_n, alpha=0.0)
        total += wk * float(s[:, 1].mean()) * 4.0 * np.pi  # all channels equal (sigma_a = 0)
    return total


def test_chiang_white_furnace() -> None:
    results = {(bm, bn): chiang_white_furnace(bm, bn) for bm in BETAS for bn in BETAS}
    bad = {k: v for k, v in results.items() if not 0.95 <= v <= 1.05}
    assert not bad, bad
