"""Cloth: the Charlie sheen with Ashikhmin's (or the Estevez-Kulla) visibility, a wrapped diffuse
and a subsurface colour, as specified in ``docs/cloth.md``, written by hand in float64.

Sources, restated (no code copied): Estevez and Kulla, "Production Friendly Microfacet Sheen BRDF"
(SIGGRAPH 2017) for the Charlie distribution and its Lambda fit; Ashikhmin and Premoze,
"Distribution-based BRDFs" (2007) and Neubelt and Pettineo, "Crafting a Next-Gen Material Pipeline
for The Order: 1886" (2013) for the visibility; Filament's material guide section 4.12 for the
wrapped diffuse, the subsurface tint and the clamps (``sin^2 >= 0.0078125``, ``NoV >= 1e-4``,
``perceptual roughness >= 0.045``).

Units: **URP units** for :func:`cloth_direct` and :func:`cloth_indirect` (a physically normalised
BRDF ``f`` contributes ``pi f NoL``; URP's Lambert is ``BaseColor NoL`` with no ``1/pi``).  The
building blocks (:func:`d_charlie`, :func:`v_ashikhmin`, :func:`v_charlie`, :func:`sheen_lobe`,
:func:`albedo_quadrature`) are **physically normalised**: ``int D (n.h) dw = 1`` and the directional
albedo ``E = int D V NoL dw_L`` of a white sheen.

Conventions: ``N``, ``V``, ``L`` are ``(n, 3)`` world-space unit vectors pointing away from the
surface.  ``visibility`` is ``"ashikhmin"`` or ``"charlie"``, ``diffuse`` is ``"wrapped"`` or
``"lambert"``.  ``diffuse: lambert`` is Filament's cloth *without* a subsurface colour: a plain
Lambert with neither the wrap nor the subsurface tint (the two come together in Filament, and in
the shader).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from customlit.reference.vec import FloatArray, as_f64, dot, nan_safe_nonneg, reflect, safe_normalize, saturate

#: Filament's floor on the perceptual roughness of cloth (docs/models.md): alpha >= 0.045^2 = 0.002025.
MIN_PERCEPTUAL_ROUGHNESS = 0.045
#: Filament's floor on N.V (``MIN_N_DOT_V``): keeps 1/NoV finite at the silhouette.
MIN_NOV = 1e-4
#: Filament's floor on sin^2(theta_h) inside D_Charlie, 2^-7 (so that sin2h^2 is a normal fp16).
MIN_SIN2_H = 0.0078125
#: Floor of the Ashikhmin denominator 4 (NoL + NoV - NoL NoV): 1/1.532e-5 ~ 65274 keeps V inside fp16.
MIN_ASHIKHMIN_DENOM = 1.532e-5
#: Wrap of the diffuse (docs/cloth.md, Filament's Fd_Wrap(NoL, 0.5)).
WRAP = 0.5
#: Estevez-Kulla Lambda fit coefficients (a, b, c, d, e), as (value at alpha = 1, value at alpha = 0);
#: each is interpolated linearly in t = (1 - alpha)^2.
EK_COEFFS = (
    (21.5473, 25.3245),
    (3.82987, 3.32435),
    (0.19823, 0.16801),
    (-1.97760, -1.27393),
    (-4.32054, -4.85967),
)
VISIBILITIES = ("ashikhmin", "charlie")
DIFFUSES = ("wrapped", "lambert")


def cloth_alpha(smoothness: ArrayLike) -> FloatArray:
    """``alpha = max(1 - smoothness, 0.045)^2`` (Filament's clamp, docs/models.md)."""
    p = np.maximum(1.0 - as_f64(smoothness), MIN_PERCEPTUAL_ROUGHNESS)
    return p * p


def clamped_nov(N: ArrayLike, V: ArrayLike) -> FloatArray:
    """``max(dot(N, V), 1e-4)``: Filament's clamp; back-facing views read as grazing."""
    return np.maximum(dot(N, V), MIN_NOV)


def d_charlie(alpha: ArrayLike, NoH: ArrayLike) -> FloatArray:
    """``(2 + 1/alpha) max(1 - NoH^2, 2^-7)^(1/(2 alpha)) / (2 pi)``: an inverted Gaussian-like lobe
    in sin(theta_h) that peaks for half vectors at the horizon (light grazing along the fibres)."""
    a = as_f64(alpha)
    nh = as_f64(NoH)
    sin2 = np.maximum(1.0 - nh * nh, MIN_SIN2_H)
    return (2.0 + 1.0 / a) * sin2 ** (0.5 / a) / (2.0 * np.pi)


def d_charlie_unclamped(alpha: ArrayLike, NoH: ArrayLike) -> FloatArray:
    """The same distribution without the sin^2 floor (the one that integrates to exactly 1)."""
    a = as_f64(alpha)
    nh = as_f64(NoH)
    sin2 = np.maximum(1.0 - nh * nh, 0.0)
    return (2.0 + 1.0 / a) * sin2 ** (0.5 / a) / (2.0 * np.pi)


def v_ashikhmin(NoV: ArrayLike, NoL: ArrayLike) -> FloatArray:
    """Ashikhmin's visibility in Neubelt's form, ``1 / (4 (NoL + NoV - NoL NoV))``: not bounded by 1,
    so smooth cloth seen at grazing angles reflects more than it receives (see :func:`albedo_quadrature`)."""
    nv = as_f64(NoV)
    nl = as_f64(NoL)
    return 1.0 / np.maximum(4.0 * (nl + nv - nl * nv), MIN_ASHIKHMIN_DENOM)


def ek_coefficients(alpha: ArrayLike) -> tuple[FloatArray, ...]:
    """The five Lambda-fit coefficients at ``alpha``, lerped over ``t = (1 - alpha)^2``."""
    t = (1.0 - as_f64(alpha)) ** 2
    return tuple(at1 + (at0 - at1) * t for at1, at0 in EK_COEFFS)


def _ek_l(x: FloatArray, coeffs: tuple[FloatArray, ...]) -> FloatArray:
    a, b, c, d, e = coeffs
    return a / (1.0 + b * np.power(x, c)) + d * x + e


def ek_lambda(cos_theta: ArrayLike, alpha: ArrayLike) -> FloatArray:
    """Estevez-Kulla ``Lambda(c) = exp(L(c))`` for ``c < 0.5``, else ``exp(2 L(0.5) - L(1 - c))``,
    ``L(x) = a / (1 + b x^c) + d x + e``; ``c`` is clamped to [0, 1]."""
    c = np.clip(as_f64(cos_theta), 0.0, 1.0)
    k = ek_coefficients(alpha)
    low = _ek_l(c, k)
    high = 2.0 * _ek_l(np.full_like(c, 0.5), k) - _ek_l(1.0 - c, k)
    return np.exp(np.where(c < 0.5, low, high))


def g_charlie(NoV: ArrayLike, NoL: ArrayLike, alpha: ArrayLike) -> FloatArray:
    """Height-correlated masking-shadowing ``G = 1 / (1 + Lambda(NoV) + Lambda(NoL))``, with no
    terminator softening."""
    return 1.0 / (1.0 + ek_lambda(NoV, alpha) + ek_lambda(NoL, alpha))


def v_charlie(NoV: ArrayLike, NoL: ArrayLike, alpha: ArrayLike) -> FloatArray:
    """``G / (4 NoL NoV)`` (infinite at NoL = 0; use :func:`sheen_lobe`, which carries the NoL)."""
    nv = as_f64(NoV)
    nl = as_f64(NoL)
    with np.errstate(divide="ignore"):
        return g_charlie(nv, nl, alpha) / (4.0 * nl * nv)


def sheen_lobe(NoV: ArrayLike, NoL: ArrayLike, NoH: ArrayLike, alpha: ArrayLike, visibility: str = "ashikhmin",
               clamp_sin2: bool = True) -> FloatArray:
    """``D V NoL`` of a white sheen (physically normalised), 0 where NoL <= 0.  For ``charlie`` the
    NoL cancels: ``D G / (4 NoV)``."""
    nv = as_f64(NoV)
    nl = as_f64(NoL)
    d = d_charlie(alpha, NoH) if clamp_sin2 else d_charlie_unclamped(alpha, NoH)
    if visibility == "ashikhmin":
        lobe = d * v_ashikhmin(nv, nl) * nl
    elif visibility == "charlie":
        lobe = d * g_charlie(nv, nl, alpha) / (4.0 * nv)
    else:
        raise ValueError(f"visibility must be one of {VISIBILITIES}, not {visibility!r}")
    return np.where(nl > 0.0, lobe, 0.0)


def wrap_diffuse(NoL_unclamped: ArrayLike, w: float = WRAP) -> FloatArray:
    """``saturate((N.L + w) / (1 + w)^2)`` on the *unclamped* N.L: light reaches past the terminator,
    energy-conserving for w = 0.5 (``int wrap / pi dw = 1`` over the sphere)."""
    return saturate((as_f64(NoL_unclamped) + w) / ((1.0 + w) ** 2))


def subsurface_tint(subsurface_color: ArrayLike, NoL: ArrayLike) -> FloatArray:
    """``saturate(subsurfaceColor + NoL)``: the colour the shadowed side takes on."""
    return saturate(as_f64(subsurface_color) + as_f64(NoL)[..., None])


def _col(x: ArrayLike) -> FloatArray:
    a = as_f64(x)
    return a[..., None] if a.ndim == 1 else a


def cloth_direct(
    N: ArrayLike, V: ArrayLike, L: ArrayLike, light_color: ArrayLike, attenuation: ArrayLike,
    base_color: ArrayLike, smoothness: ArrayLike, sheen_color: ArrayLike | None = None,
    subsurface_color: ArrayLike | None = None, *, visibility: str = "ashikhmin", diffuse: str = "wrapped",
) -> FloatArray:
    """Direct radiance of one light in URP units:
    ``(BaseColor wrap saturate(subsurface + NoL) + pi D V F NoL) lightColor attenuation`` (wrapped),
    ``(BaseColor NoL + pi D V F NoL) lightColor attenuation`` (lambert).  ``sheen_color`` defaults to
    ``sqrt(BaseColor)``, ``subsurface_color`` to black."""
    N, V, L = as_f64(N), as_f64(V), as_f64(L)
    bc = as_f64(base_color)
    sheen = np.sqrt(np.maximum(bc, 0.0)) if sheen_color is None else as_f64(sheen_color)
    sss = np.zeros_like(bc) if subsurface_color is None else as_f64(subsurface_color)
    alpha = cloth_alpha(smoothness)
    nol_raw = dot(N, L)
    nol = saturate(nol_raw)
    nov = clamped_nov(N, V)
    H = safe_normalize(L + V)
    noh = saturate(dot(N, H))
    spec = np.pi * _col(sheen_lobe(nov, nol, noh, alpha, visibility)) * sheen
    if diffuse == "wrapped":
        diff = bc * _col(wrap_diffuse(nol_raw)) * subsurface_tint(sss, nol)
    elif diffuse == "lambert":
        diff = bc * _col(nol)
    else:
        raise ValueError(f"diffuse must be one of {DIFFUSES}, not {diffuse!r}")
    radiance = as_f64(light_color) * _col(attenuation)
    return nan_safe_nonneg((diff + spec) * radiance)


# ---- Directional albedo E(NoV, alpha) ------------------------------------------------------------
#
# E(NoV, alpha) = int D(h) V(NoV, NoL) NoL dw_L over the upper hemisphere, white sheen.  In half-vector
# space dw_L = 4 (V.h) dw_h, and the Charlie distribution has the closed-form sampling
# s = sin(theta_h) = u^(1 / (2 + 1/alpha)), for which D (n.h) dw_h = du dphi / (2 pi).  So
#   E = int_0^1 int_0^2pi  V NoL 4 (V.h) / (n.h) [NoL > 0] (D_clamped / D) du dphi / (2 pi).
# The same change of variables gives both the quadrature (Gauss-Legendre in u and phi, deterministic)
# and the Monte Carlo estimator (u, phi uniform).  The integrand is continuous across the NoL = 0
# boundary for both visibilities (Ashikhmin: V NoL -> 0; Charlie: G(NoL -> 0) ~ exp(-17) ~ 4e-8).


def _albedo_integrand(nov: FloatArray, alpha: FloatArray, u: FloatArray, phi: FloatArray,
                      visibility: str) -> FloatArray:
    k = 2.0 + 1.0 / alpha
    s = np.power(u, 1.0 / k)
    c = np.sqrt(np.maximum(1.0 - s * s, 0.0))  # n.h
    sv = np.sqrt(np.maximum(1.0 - nov * nov, 0.0))
    # V = (sv, 0, nov); h = (s cos phi, s sin phi, c)
    voh = sv * s * np.cos(phi) + nov * c
    nol = 2.0 * voh * c - nov
    ok = (nol > 0.0) & (voh > 0.0) & (c > 0.0)
    nol_s = np.where(ok, nol, 0.5)
    c_s = np.where(ok, c, 1.0)
    if visibility == "ashikhmin":
        vis_nol = v_ashikhmin(nov, nol_s) * nol_s
    elif visibility == "charlie":
        vis_nol = g_charlie(nov, nol_s, alpha) / (4.0 * nov)
    else:
        raise ValueError(f"visibility must be one of {VISIBILITIES}, not {visibility!r}")
    with np.errstate(divide="ignore", invalid="ignore", under="ignore"):
        ratio = np.where(ok, d_charlie(alpha, c_s) / np.maximum(d_charlie_unclamped(alpha, c_s), 1e-300), 0.0)
    ratio = np.where(s * s < MIN_SIN2_H, ratio, 1.0)  # above the floor the two agree exactly
    return np.where(ok, vis_nol * 4.0 * voh / c_s * ratio, 0.0)


def albedo_quadrature(nov: ArrayLike, alpha: ArrayLike, visibility: str = "ashikhmin", n_u: int = 192,
                      n_phi: int = 96) -> FloatArray:
    """E(NoV, alpha) by Gauss-Legendre quadrature in (u, phi) (phi over [0, pi], doubled by symmetry).
    ``nov`` and ``alpha`` broadcast; the result has their broadcast shape."""
    nv, a = np.broadcast_arrays(as_f64(nov), as_f64(alpha))
    xu, wu = np.polynomial.legendre.leggauss(n_u)
    xp, wp = np.polynomial.legendre.leggauss(n_phi)
    # u = 1 - r^2: near u = 1 (h at the horizon) the integrand grows like 1/sqrt(1 - u) (V.h / n.h)
    # until NoL > 0 cuts it off at n.h ~ NoV / 2; du = 2 r dr removes the singularity.
    r = 0.5 * (xu + 1.0)
    u = 1.0 - r * r
    phi = 0.5 * np.pi * (xp + 1.0)
    w = np.outer(0.5 * wu * 2.0 * r, 0.5 * np.pi * wp)  # over u in [0, 1] x phi in [0, pi]
    flat_v, flat_a = nv.reshape(-1), a.reshape(-1)
    out = np.empty(flat_v.shape)
    for i in range(flat_v.size):
        f = _albedo_integrand(flat_v[i], flat_a[i], u[:, None], phi[None, :], visibility)
        out[i] = 2.0 * np.sum(f * w) / (2.0 * np.pi)
    return out.reshape(nv.shape)


def albedo_monte_carlo(nov: float, alpha: float, visibility: str = "ashikhmin", n: int = 512,
                       repeats: int = 8, seed: int = 0) -> tuple[float, float]:
    """E(NoV, alpha) by stratified Monte Carlo with the Charlie distribution's own sampling (one jittered
    sample per cell of an ``n x n`` grid in (u, phi), ``repeats`` independent estimates): (mean, standard
    error of the mean).  Random nodes, not the quadrature's, so it checks the quadrature's convergence."""
    rng = np.random.default_rng(seed)
    cells = (np.arange(n) + 0.0)[:, None]
    estimates = []
    for _ in range(repeats):
        u = (cells + rng.random((n, n))) / n
        phi = (cells.T + rng.random((n, n))) / n * 2.0 * np.pi
        estimates.append(float(_albedo_integrand(np.float64(nov), np.float64(alpha), u, phi, visibility).mean()))
    e = np.array(estimates)
    return float(e.mean()), float(e.std(ddof=1) / np.sqrt(repeats))


def albedo_brute_force(nov: float, alpha: float, visibility: str = "ashikhmin", n: int = 2_000_000,
                       seed: int = 0) -> tuple[float, float]:
    """E(NoV, alpha) by uniform sampling of L over the hemisphere, straight from :func:`sheen_lobe`
    (no change of variables at all): a slow, independent check of the other two."""
    rng = np.random.default_rng(seed)
    z = rng.random(n)
    phi = rng.random(n) * 2.0 * np.pi
    r = np.sqrt(np.maximum(1.0 - z * z, 0.0))
    L = np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=-1)
    V = np.array([np.sqrt(max(1.0 - nov * nov, 0.0)), 0.0, nov])
    H = safe_normalize(L + V)
    f = sheen_lobe(nov, z, H[:, 2], alpha, visibility) * 2.0 * np.pi
    return float(f.mean()), float(f.std() / np.sqrt(n))


def charlie_normalisation(alpha: float, n: int = 200_001, clamp_sin2: bool = True) -> float:
    """``int D_Charlie(h) (n.h) dw_h`` over the hemisphere, by the trapezoid rule in theta_h on a grid
    dense enough for the narrowest lobe (width ~ sqrt(alpha) around theta_h = pi/2)."""
    theta = np.linspace(0.0, 0.5 * np.pi, n)
    c = np.cos(theta)
    d = d_charlie(alpha, c) if clamp_sin2 else d_charlie_unclamped(alpha, c)
    return float(np.trapezoid(d * c * np.sin(theta) * 2.0 * np.pi, theta))


def wrap_energy(w: float = WRAP, n: int = 200_001) -> float:
    """``int wrap(N.L) / pi dw`` over the whole sphere of L (1 for w = 0.5)."""
    mu = np.linspace(-1.0, 1.0, n)
    return float(np.trapezoid(wrap_diffuse(mu, w) * 2.0 * np.pi / np.pi, mu))


# ---- Indirect -------------------------------------------------------------------------------------


def cloth_indirect(
    N: ArrayLike, V: ArrayLike, base_color: ArrayLike, smoothness: ArrayLike, irradiance: ArrayLike,
    env_radiance: ArrayLike, albedo: ArrayLike, sheen_color: ArrayLike | None = None,
    subsurface_color: ArrayLike | None = None, occlusion: ArrayLike = 1.0, *, diffuse: str = "wrapped",
) -> FloatArray:
    """Indirect radiance in URP units: ``AO (SH BaseColor wrapV tintV + env sheenColor saturate(E))``,
    with ``wrapV = saturate((NoV + 0.5) / 2.25)`` and ``tintV = saturate(subsurface + NoV)`` under
    ``diffuse: wrapped`` (1 under ``lambert``).  ``irradiance`` is the SH value ``SampleSH(N)`` (URP
    units), ``env_radiance`` the reflection probe along ``reflect(-V, N)``, ``albedo`` E(NoV, alpha) from
    whichever source the option set uses (the clamp to [0, 1] is applied here)."""
    N, V = as_f64(N), as_f64(V)
    bc = as_f64(base_color)
    sheen = np.sqrt(np.maximum(bc, 0.0)) if sheen_color is None else as_f64(sheen_color)
    sss = np.zeros_like(bc) if subsurface_color is None else as_f64(subsurface_color)
    nov = clamped_nov(N, V)
    diff = as_f64(irradiance) * bc
    if diffuse == "wrapped":
        diff = diff * _col(wrap_diffuse(nov)) * subsurface_tint(sss, nov)
    spec = as_f64(env_radiance) * sheen * _col(saturate(albedo))
    return (diff + spec) * _col(np.broadcast_to(as_f64(occlusion), nov.shape))


def reflection_direction(N: ArrayLike, V: ArrayLike) -> FloatArray:
    """``reflect(-V, N)``: where the reflection probe is read."""
    return reflect(-as_f64(V), as_f64(N))


# ---- Zeltner, Burley and Chiang 2022: the LTC sheen -----------------------------------------------
#
# "Practical Multiple-Scattering Sheen Using Linearly Transformed Cosines" (SIGGRAPH 2022 talk): the
# reflectance of a volumetric layer of fibres, path-traced with all orders of scattering, fitted per
# (NoV, roughness) by a linearly transformed cosine and its directional albedo.  MaterialX evaluates it
# with closed-form fits of the fitted tables (a Gaussian in NoV for the albedo, rationals for the LTC's
# inverse matrix); these are the same formulas, restated in numpy float64 from the paper's definitions:
#
#   D(w) = Do(M^-1 w / |M^-1 w|) |det M^-1| / |M^-1 w|^3,   Do(w) = max(w.z, 0) / pi,
#   M^-1 = [[a, 0, b], [0, a, 0], [0, 0, 1]]   in the frame (X, Y, N), X = V's direction in the tangent plane,
#
# so D(w) = max(w.z, 0) a^2 / (pi |M^-1 w|^4).  D integrates to 1 and already holds the cosine: the sheen
# BRDF times NoL is E(NoV, r) D(L).  ``r`` is the fit's roughness, in [0.01, 1].

#: The smallest roughness the fits were made for (MaterialX clamps to it).
ZELTNER_MIN_ROUGHNESS = 0.01


def zeltner_roughness(smoothness: ArrayLike) -> FloatArray:
    """The fits' roughness from Smoothness: the perceptual roughness ``max(1 - s, 0.045)``, not alpha
    (docs/cloth.md says why); it never falls below the fits' 0.01."""
    return np.maximum(1.0 - as_f64(smoothness), MIN_PERCEPTUAL_ROUGHNESS)


def zeltner_albedo(nov: ArrayLike, r: ArrayLike) -> FloatArray:
    """Directional albedo E(NoV, r) of the fibre layer: a Gaussian in NoV whose width, centre and
    offset are rational functions of r (fitted to the path-traced albedo)."""
    x, y = as_f64(nov), np.clip(as_f64(r), ZELTNER_MIN_ROUGHNESS, 1.0)
    width = y * (0.0206607 + 1.58491 * y) / (0.0379424 + y * (1.32227 + y))
    centre = y * (-0.193854 + y * (-1.14885 + y * (1.7932 - 0.95943 * y * y))) / (0.046391 + y)
    offset = y * (0.000654023 + (-0.0207818 + 0.119681 * y) * y) / (1.26264 + y * (-1.92021 + y))
    z = (x - centre) / width
    return np.exp(-0.5 * z * z) / (width * np.sqrt(2.0 * np.pi)) + offset


def zeltner_layer_albedo(nov: ArrayLike, r: ArrayLike) -> FloatArray:
    """The albedo the model uses: the fit clamped to [0, 1].  The fit's offset dips to -2.1e-5 for r in
    (0.0414, 0.1324), far from the Gaussian's peak; used as is (MaterialX does) it makes the sheen a
    negative lobe there, up to ~1e-3 of the light."""
    return np.clip(zeltner_albedo(nov, r), 0.0, 1.0)


def zeltner_ltc(nov: ArrayLike, r: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """The two free entries (a, b) of the inverse LTC matrix at (NoV, r)."""
    x, y = as_f64(nov), np.clip(as_f64(r), ZELTNER_MIN_ROUGHNESS, 1.0)
    a = (2.58126 * x + 0.813703 * y) * y / (1.0 + 0.310327 * x * x + 2.60994 * x * y)
    b = np.sqrt(np.maximum(1.0 - x, 0.0)) * (y - 1.0) * y**3 / (0.0000254053 + 1.71228 * x - 1.71506 * x * y
                                                               + 1.34174 * y * y)
    return a, b


def zeltner_lobe_local(nov: ArrayLike, r: ArrayLike, wx: ArrayLike, wy2: ArrayLike, wz: ArrayLike) -> FloatArray:
    """D(L) from L's coordinates in the (X, Y, N) frame: ``wx`` along X (V's side of the tangent plane),
    ``wy2`` the square of the Y coordinate (the lobe is symmetric in Y), ``wz = N.L``."""
    a, b = zeltner_ltc(nov, r)
    ox = a * as_f64(wx) + b * as_f64(wz)
    len2 = ox * ox + a * a * as_f64(wy2) + as_f64(wz) ** 2
    with np.errstate(divide="ignore", invalid="ignore"):
        d = np.maximum(as_f64(wz), 0.0) / np.pi * (a / len2) ** 2
    return np.where(as_f64(wz) > 0.0, d, 0.0)


def zeltner_frame(N: ArrayLike, V: ArrayLike, L: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
    """L's coordinates (wx, wy^2, wz) in the LTC frame: X is V with its N component removed, normalised.
    When V is along the normal there is no such X; then X is taken perpendicular to L (wx = 0), which is
    exact where the lobe is symmetric (NoV = 1, b = 0) and a fixed choice below the surface (V = -N)."""
    N, V, L = as_f64(N), as_f64(V), as_f64(L)
    t = V - N * dot(N, V)[..., None]
    t_len = np.sqrt(dot(t, t))
    with np.errstate(divide="ignore", invalid="ignore"):
        wx = np.where(t_len > 0.0, dot(L, t) / np.where(t_len > 0.0, t_len, 1.0), 0.0)
    nol = dot(N, L)
    wy2 = np.maximum(1.0 - wx * wx - nol * nol, 0.0)
    return wx, wy2, nol


def zeltner_direct(
    N: ArrayLike, V: ArrayLike, L: ArrayLike, light_color: ArrayLike, attenuation: ArrayLike,
    base_color: ArrayLike, smoothness: ArrayLike, sheen_color: ArrayLike | None = None,
    subsurface_color: ArrayLike | None = None, *, diffuse: str = "wrapped",
) -> FloatArray:
    """Direct radiance of one light in URP units with ``sheen: zeltner``: the fibre layer over the
    diffuse, layered as OpenPBR layers fuzz (albedo scaling):
    ``(diffuse (1 - E(NoV)) + pi E(NoV) D(L) SheenColor) lightColor attenuation``."""
    N, V, L = as_f64(N), as_f64(V), as_f64(L)
    bc = as_f64(base_color)
    sheen = np.sqrt(np.maximum(bc, 0.0)) if sheen_color is None else as_f64(sheen_color)
    sss = np.zeros_like(bc) if subsurface_color is None else as_f64(subsurface_color)
    r = zeltner_roughness(smoothness)
    nov = clamped_nov(N, V)
    e = zeltner_layer_albedo(nov, r)
    nol_raw = dot(N, L)
    nol = saturate(nol_raw)
    spec = np.pi * _col(e * zeltner_lobe_local(nov, r, *zeltner_frame(N, V, L))) * sheen
    if diffuse == "wrapped":
        diff = bc * _col(wrap_diffuse(nol_raw)) * subsurface_tint(sss, nol)
    elif diffuse == "lambert":
        diff = bc * _col(nol)
    else:
        raise ValueError(f"diffuse must be one of {DIFFUSES}, not {diffuse!r}")
    radiance = as_f64(light_color) * _col(attenuation)
    return nan_safe_nonneg((diff * _col(1.0 - e) + spec) * radiance)


def zeltner_indirect(
    N: ArrayLike, V: ArrayLike, base_color: ArrayLike, smoothness: ArrayLike, irradiance: ArrayLike,
    env_radiance: ArrayLike, sheen_color: ArrayLike | None = None, subsurface_color: ArrayLike | None = None,
    occlusion: ArrayLike = 1.0, *, diffuse: str = "wrapped",
) -> FloatArray:
    """Indirect radiance with ``sheen: zeltner``: :func:`cloth_indirect` with the fit's E for the sheen and
    the diffuse scaled by ``1 - E``, the same layering as the direct term."""
    N, V = as_f64(N), as_f64(V)
    e = zeltner_layer_albedo(clamped_nov(N, V), zeltner_roughness(smoothness))
    bc = as_f64(base_color) * _col(1.0 - e)
    sheen = np.sqrt(np.maximum(as_f64(base_color), 0.0)) if sheen_color is None else as_f64(sheen_color)
    return cloth_indirect(N, V, bc, smoothness, irradiance, env_radiance, e, sheen, subsurface_color, occlusion,
                          diffuse=diffuse)
