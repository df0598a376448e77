"""Ground truth hair: Chiang et al. 2016 / d'Eon et al. 2011 as implemented in pbrt-v3's ``HairBSDF``.

Own vectorised float64 port of ``mmp/pbrt-v3`` ``src/materials/hair.cpp`` / ``hair.h`` (``HairBSDF``
constructor, ``HairBSDF::f``, ``Mp``, ``I0``, ``LogI0``, ``Ap``, ``Phi``, ``Logistic``,
``TrimmedLogistic``, ``Np``, ``SigmaAFromReflectance``, ``SigmaAFromConcentration``) and
``src/core/reflection.cpp`` ``FrDielectric``.  The white-furnace test mirrors ``src/tests/hair.cpp``.

Local frame (pbrt's BSDF shading frame on a curve): ``x`` along the fibre (``dpdu``), ``z`` the
shading normal, ``y = z cross x``.  ``sin(theta) = w.x``, ``phi = atan2(w.z, w.y)``; ``wo`` (to the
viewer) and ``wi`` (to the light) both point away from the fibre.  ``h`` in ``[-1, 1]`` is the
offset across the fibre (``gamma_o = asin(h)``).  ``world_to_local`` maps world ``(T, N)`` into it
with ``x = +T`` (U grows root -> tip, as a pbrt curve runs from its first control point).

pbrt's ``f`` includes a ``1 / |cos theta_i|`` with ``cos theta_i = wi.z`` (the *shading normal*
cosine, not the fibre's), so that the renderer's ``f * |wi.z|`` is the fibre scattering function
``S = sum_p Mp Ap Np``; ``scattering`` returns that ``S`` directly.  The furnace integrand is
``f * |wi.z| = S``.  In URP units a light contributes ``pi * S * lightColor * attenuation`` (the same
convention as docs/hair.md's ``pi * S`` for Karis).

Units of the parameters: ``beta_m``, ``beta_n`` in ``[0, 1]`` (pbrt's), ``alpha`` the cuticle tilt in
**degrees** (pbrt default 2), ``eta = 1.55``, ``sigma_a`` per unit fibre *radius* (pbrt's chord of a
unit-radius cylinder is ``2 cos(gamma_t) / cos(theta_t)``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from customlit.reference.vec import FloatArray, as_f64, normalize, safe_sqrt, scalar_column

#: Number of explicit lobes (R, TT, TRT); ``p = P_MAX`` is the residual of all higher orders.
P_MAX = 3
#: ``sqrt(pi / 8)``, the logistic-scale normalisation of ``s`` (pbrt ``SqrtPiOver8``).
SQRT_PI_OVER_8 = 0.626657069
#: Default fibre index of refraction and cuticle tilt (degrees), pbrt's ``HairMaterial`` defaults.
DEFAULT_ETA = 1.55
DEFAULT_ALPHA_DEG = 2.0
#: ``Mp`` switches to the log-space form at ``v <= 0.1`` (pbrt).
LOW_VARIANCE = 0.1
#: ``ln 2`` as pbrt writes it in the low-variance ``Mp`` (``0.6931f``): ``csch(1/v) ~ 2 e^(-1/v)``.
LN2_PBRT = 0.6931
#: ``LogI0`` uses the asymptotic expansion above this argument.
LOG_I0_ASYMPTOTIC = 12.0
#: ``I0`` series terms (pbrt sums 10).
I0_TERMS = 10
#: Chiang 2016 eq. (9): ``D(beta_n)`` polynomial coefficients, constant term first.
CHIANG_D = (5.969, -0.215, 2.532, -10.73, 5.574, 0.245)
#: Eumelanin / pheomelanin absorption per unit concentration (d'Eon 2011, pbrt).
EUMELANIN_SIGMA_A = np.array([0.419, 0.697, 1.37])
PHEOMELANIN_SIGMA_A = np.array([0.187, 0.4, 1.05])


# ---------------------------------------------------------------------------------------------
# Parameter mappings
# ---------------------------------------------------------------------------------------------


def longitudinal_variances(beta_m: float) -> FloatArray:
    """``v[0..P_MAX]``: ``v0 = (0.726 b + 0.812 b^2 + 3.7 b^20)^2``, ``v1 = v0/4``, ``v2 = 4 v0``,
    ``v3 = v2``."""
    b = float(beta_m)
    v0 = (0.726 * b + 0.812 * b * b + 3.7 * b**20) ** 2
    v = np.empty(P_MAX + 1)
    v[0] = v0
    v[1] = 0.25 * v0
    v[2] = 4.0 * v0
    v[3:] = v[2]
    return v


def azimuthal_scale(beta_n: float) -> float:
    """Logistic scale ``s = sqrt(pi/8) (0.265 b + 1.194 b^2 + 5.372 b^22)``."""
    b = float(beta_n)
    return SQRT_PI_OVER_8 * (0.265 * b + 1.194 * b * b + 5.372 * b**22)


def scale_tilt_terms(alpha_deg: float) -> tuple[FloatArray, FloatArray]:
    """``sin(2^k alpha)``, ``cos(2^k alpha)`` for k = 0, 1, 2 by the double-angle recurrence."""
    sin2k = np.empty(3)
    cos2k = np.empty(3)
    sin2k[0] = np.sin(np.radians(float(alpha_deg)))
    cos2k[0] = np.sqrt(max(0.0, 1.0 - sin2k[0] ** 2))
    for i in range(1, 3):
        sin2k[i] = 2.0 * cos2k[i - 1] * sin2k[i - 1]
        cos2k[i] = cos2k[i - 1] ** 2 - sin2k[i - 1] ** 2
    return sin2k, cos2k


def chiang_d(beta_n: float) -> float:
    """``D(beta_n) = 5.969 - 0.215 b + 2.532 b^2 - 10.73 b^3 + 5.574 b^4 + 0.245 b^5``."""
    b = float(beta_n)
    return float(sum(c * b**k for k, c in enumerate(CHIANG_D)))


def sigma_a_from_color(c: ArrayLike, beta_n: float) -> FloatArray:
    """Chiang 2016 colour -> absorption: ``sigma_a = (ln c / D(beta_n))^2`` (pbrt
    ``SigmaAFromReflectance``).  ``c`` in ``(0, 1]``, shape ``(3,)`` or ``(n, 3)``."""
    return (np.log(as_f64(c)) / chiang_d(beta_n)) ** 2


def sigma_a_from_concentration(ce: float, cp: float) -> FloatArray:
    """pbrt ``SigmaAFromConcentration``: ``ce * eumelanin + cp * pheomelanin`` (RGB)."""
    return ce * EUMELANIN_SIGMA_A + cp * PHEOMELANIN_SIGMA_A


@dataclass(frozen=True)
class HairParams:
    """Per-BSDF constants derived in pbrt's ``HairBSDF`` constructor."""

    eta: float
    v: FloatArray
    s: float
    sin2k_alpha: FloatArray
    cos2k_alpha: FloatArray

    @staticmethod
    def make(
        beta_m: float, beta_n: float, alpha: float = DEFAULT_ALPHA_DEG, eta: float = DEFAULT_ETA
    ) -> HairParams:
        if not (0.0 <= beta_m <= 1.0 and 0.0 <= beta_n <= 1.0):
            raise ValueError("beta_m and beta_n must be in [0, 1]")
        sin2k, cos2k = scale_tilt_terms(alpha)
        return HairParams(float(eta), longitudinal_variances(beta_m), azimuthal_scale(beta_n), sin2k, cos2k)


# ---------------------------------------------------------------------------------------------
# Terms
# ---------------------------------------------------------------------------------------------


def bessel_i0(x: ArrayLike) -> FloatArray:
    """pbrt's ``I0``: the first 10 terms of ``sum x^(2i) / (4^i (i!)^2)`` (truncated series; about
    0.3 % low at x = 10 and 2 % low at x = 12, where ``LogI0`` switches to the asymptotic form)."""
    x2 = as_f64(x) ** 2
    val = np.zeros_like(x2)
    term = np.ones_like(x2)
    for i in range(I0_TERMS):
        if i > 0:
            term = term * x2 / (4.0 * i * i)
        val = val + term
    return val


def log_bessel_i0(x: ArrayLike) -> FloatArray:
    """pbrt's ``LogI0``: ``x + 0.5 (-ln(2 pi) + ln(1/x) + 1/(8x))`` for ``x > 12``, else ``ln I0(x)``.

    Kept as pbrt writes it.  Note the 0.5 also halves the ``1/(8x)`` correction (the asymptotic series
    is ``x - ln(2 pi x)/2 + 1/(8x) + ...``), so ``I0`` comes out ~0.5 % low at x = 12; together with the
    truncated series this leaves ``int Mp cos = 1`` off by up to ~1.3 % for some (beta_m, theta_o).
    """
    x64 = as_f64(x)
    big = x64 > LOG_I0_ASYMPTOTIC
    xs = np.where(big, x64, 1.0)
    asym = xs + 0.5 * (-np.log(2.0 * np.pi) + np.log(1.0 / xs) + 1.0 / (8.0 * xs))
    small = np.log(bessel_i0(np.where(big, 0.0, x64)))
    return np.where(big, asym, small)


def mp(
    cos_theta_i: ArrayLike, cos_theta_o: ArrayLike, sin_theta_i: ArrayLike, sin_theta_o: ArrayLike, v: float
) -> FloatArray:
    """Longitudinal scattering ``Mp`` (d'Eon 2011), normalised so ``int Mp cos(theta_i) dtheta_i = 1``.

    ``a = cos_i cos_o / v``, ``b = sin_i sin_o / v``;
    ``v <= 0.1``: ``exp(LogI0(a) - b - 1/v + ln 2 + ln(1/(2v)))``;
    else ``exp(-b) I0(a) / (2 v sinh(1/v))``.
    """
    a = as_f64(cos_theta_i) * as_f64(cos_theta_o) / v
    b = as_f64(sin_theta_i) * as_f64(sin_theta_o) / v
    if v <= LOW_VARIANCE:
        return np.exp(log_bessel_i0(a) - b - 1.0 / v + LN2_PBRT + np.log(1.0 / (2.0 * v)))
    return np.exp(-b) * bessel_i0(a) / (np.sinh(1.0 / v) * 2.0 * v)


def fresnel_dielectric(cos_theta_i: ArrayLike, eta_i: float, eta_t: float) -> FloatArray:
    """pbrt ``FrDielectric``: unpolarised Fresnel reflectance, with the swap for ``cos < 0`` and
    total internal reflection -> 1."""
    c = np.clip(as_f64(cos_theta_i), -1.0, 1.0)
    entering = c > 0.0
    ei = np.where(entering, eta_i, eta_t)
    et = np.where(entering, eta_t, eta_i)
    c = np.abs(c)
    sin_i = np.sqrt(np.maximum(0.0, 1.0 - c * c))
    sin_t = ei / et * sin_i
    cos_t = np.sqrt(np.maximum(0.0, 1.0 - sin_t * sin_t))
    r_parl = (et * c - ei * cos_t) / (et * c + ei * cos_t)
    r_perp = (ei * c - et * cos_t) / (ei * c + et * cos_t)
    return np.where(sin_t >= 1.0, 1.0, 0.5 * (r_parl * r_parl + r_perp * r_perp))


def ap(cos_theta_o: ArrayLike, eta: float, h: ArrayLike, T: FloatArray) -> list[FloatArray]:
    """Attenuations ``A_0..A_P_MAX`` -> list of ``(n, 3)``.

    ``f = FrDielectric(cos(theta_o) cos(gamma_o), 1, eta)`` with ``cos(gamma_o) = sqrt(1 - h^2)``;
    ``A0 = f``, ``A1 = (1 - f)^2 T``, ``Ap = A(p-1) T f`` for ``1 < p < P_MAX`` and the residual
    ``A_P_MAX = A(P_MAX-1) f T / (1 - T f)``.
    """
    cos_gamma_o = safe_sqrt(1.0 - as_f64(h) ** 2)
    f = fresnel_dielectric(as_f64(cos_theta_o) * cos_gamma_o, 1.0, eta)[:, None]
    out = [np.broadcast_to(f, T.shape).copy(), (1.0 - f) ** 2 * T]
    for _p in range(2, P_MAX):
        out.append(out[-1] * T * f)
    out.append(out[-1] * f * T / (1.0 - T * f))
    return out


def phi_p(p: int, gamma_o: ArrayLike, gamma_t: ArrayLike) -> FloatArray:
    """Net azimuthal deflection ``Phi(p) = 2 p gamma_t - 2 gamma_o + p pi``."""
    return 2.0 * p * as_f64(gamma_t) - 2.0 * as_f64(gamma_o) + p * np.pi


def logistic(x: ArrayLike, s: float) -> FloatArray:
    """Unit-area logistic ``e^(-|x|/s) / (s (1 + e^(-|x|/s))^2)``."""
    e = np.exp(-np.abs(as_f64(x)) / s)
    return e / (s * (1.0 + e) ** 2)


def logistic_cdf(x: ArrayLike, s: float) -> FloatArray:
    """``1 / (1 + e^(-x/s))``."""
    return 1.0 / (1.0 + np.exp(-as_f64(x) / s))


def trimmed_logistic(x: ArrayLike, s: float, a: float = -np.pi, b: float = np.pi) -> FloatArray:
    """Logistic renormalised to ``[a, b]``."""
    return logistic(x, s) / (logistic_cdf(b, s) - logistic_cdf(a, s))


def np_azimuthal(phi: ArrayLike, p: int, s: float, gamma_o: ArrayLike, gamma_t: ArrayLike) -> FloatArray:
    """Azimuthal scattering ``Np = TrimmedLogistic(phi - Phi(p), s, -pi, pi)`` with the difference
    wrapped into ``[-pi, pi]``."""
    dphi = as_f64(phi) - phi_p(p, gamma_o, gamma_t)
    dphi = np.mod(dphi + np.pi, 2.0 * np.pi) - np.pi
    return trimmed_logistic(dphi, s, -np.pi, np.pi)


def tilted_theta_o(
    p: int, sin_theta_o: FloatArray, cos_theta_o: FloatArray, params: HairParams
) -> tuple[FloatArray, FloatArray]:
    """pbrt's per-lobe rotation of ``theta_o`` for the cuticle tilt: R by ``-2 alpha``
    (``sin2kAlpha[1]``), TT by ``+alpha`` (``[0]``), TRT by ``+4 alpha`` (``[2]``), none for the
    residual; ``|cos|`` afterwards ("handle out-of-range cos from scale adjustment")."""
    s2, c2 = params.sin2k_alpha, params.cos2k_alpha
    if p == 0:
        s = sin_theta_o * c2[1] - cos_theta_o * s2[1]
        c = cos_theta_o * c2[1] + sin_theta_o * s2[1]
    elif p == 1:
        s = sin_theta_o * c2[0] + cos_theta_o * s2[0]
        c = cos_theta_o * c2[0] - sin_theta_o * s2[0]
    elif p == 2:
        s = sin_theta_o * c2[2] + cos_theta_o * s2[2]
        c = cos_theta_o * c2[2] - sin_theta_o * s2[2]
    else:
        s, c = sin_theta_o, cos_theta_o
    return s, np.abs(c)


# ---------------------------------------------------------------------------------------------
# BSDF
# ---------------------------------------------------------------------------------------------


def _broadcast_sigma(sigma_a: ArrayLike, n: int) -> FloatArray:
    return np.broadcast_to(np.atleast_2d(as_f64(sigma_a)), (n, 3))


def scattering_lobes(
    wo: ArrayLike,
    wi: ArrayLike,
    h: ArrayLike,
    sigma_a: ArrayLike,
    beta_m: float,
    beta_n: float,
    alpha: float = DEFAULT_ALPHA_DEG,
    eta: float = DEFAULT_ETA,
) -> list[FloatArray]:
    """Per-lobe ``Mp Ap Np`` for p = 0..P_MAX (the last is the residual ``Mp Ap / (2 pi)``) -> list
    of ``(n, 3)``.  ``wo``, ``wi``: ``(n, 3)`` unit vectors in the local frame; ``h``: ``()`` or
    ``(n,)``; ``sigma_a``: ``(3,)`` or ``(n, 3)``."""
    params = HairParams.make(beta_m, beta_n, alpha, eta)
    wo64 = np.atleast_2d(as_f64(wo))
    wi64 = np.atleast_2d(as_f64(wi))
    n = wo64.shape[0]
    h64 = np.broadcast_to(as_f64(h), (n,))
    with np.errstate(divide="ignore", invalid="ignore"):
        sin_o = wo64[:, 0]
        cos_o = safe_sqrt(1.0 - sin_o * sin_o)
        phi_o = np.arctan2(wo64[:, 2], wo64[:, 1])
        sin_i = wi64[:, 0]
        cos_i = safe_sqrt(1.0 - sin_i * sin_i)
        phi_i = np.arctan2(wi64[:, 2], wi64[:, 1])
        # Refracted ray: theta_t from Snell in the longitudinal plane, gamma_t via Bravais' eta'.
        sin_t = sin_o / eta
        cos_t = safe_sqrt(1.0 - sin_t * sin_t)
        etap = np.sqrt(eta * eta - sin_o * sin_o) / cos_o
        sin_gamma_t = h64 / etap
        cos_gamma_t = safe_sqrt(1.0 - sin_gamma_t * sin_gamma_t)
        gamma_t = np.arcsin(np.clip(sin_gamma_t, -1.0, 1.0))
        gamma_o = np.arcsin(np.clip(h64, -1.0, 1.0))
        # Transmittance of one chord through the unit-radius cylinder.
        T = np.exp(-_broadcast_sigma(sigma_a, n) * (2.0 * cos_gamma_t / cos_t)[:, None])
        phi = phi_i - phi_o
        a_p = ap(cos_o, eta, h64, T)
        out = []
        for p in range(P_MAX):
            s_op, c_op = tilted_theta_o(p, sin_o, cos_o, params)
            m = mp(cos_i, c_op, sin_i, s_op, params.v[p])
            out.append((m * np_azimuthal(phi, p, params.s, gamma_o, gamma_t))[:, None] * a_p[p])
        m_res = mp(cos_i, cos_o, sin_i, sin_o, params.v[P_MAX])
        out.append(m_res[:, None] * a_p[P_MAX] / (2.0 * np.pi))
    return out


def scattering(
    wo: ArrayLike,
    wi: ArrayLike,
    h: ArrayLike,
    sigma_a: ArrayLike,
    beta_m: float,
    beta_n: float,
    alpha: float = DEFAULT_ALPHA_DEG,
    eta: float = DEFAULT_ETA,
) -> FloatArray:
    """Fibre scattering ``S = sum_p Mp Ap Np`` (pbrt's ``fsum`` before the ``/ |wi.z|``) -> ``(n, 3)``."""
    return np.sum(scattering_lobes(wo, wi, h, sigma_a, beta_m, beta_n, alpha, eta), axis=0)


def f(
    wo: ArrayLike,
    wi: ArrayLike,
    h: ArrayLike,
    sigma_a: ArrayLike,
    beta_m: float,
    beta_n: float,
    alpha: float = DEFAULT_ALPHA_DEG,
    eta: float = DEFAULT_ETA,
) -> FloatArray:
    """pbrt ``HairBSDF::f(wo, wi)``: ``S / |wi.z|`` (``S`` unchanged where ``wi.z = 0``) -> ``(n, 3)``."""
    s = scattering(wo, wi, h, sigma_a, beta_m, beta_n, alpha, eta)
    abs_cos = np.abs(np.atleast_2d(as_f64(wi))[:, 2])
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where((abs_cos > 0.0)[:, None], s / np.where(abs_cos > 0.0, abs_cos, 1.0)[:, None], s)


def h_quadrature(n_h: int = 64, rule: str = "gauss-legendre") -> tuple[FloatArray, FloatArray]:
    """Nodes and weights on ``[-1, 1]`` for the average ``(1/2) int f dh``; weights sum to 1.

    ``"gauss-legendre"`` (default, 64 points) or ``"midpoint"`` (``h_k = -1 + (2k + 1)/n``).
    """
    if rule == "gauss-legendre":
        x, w = np.polynomial.legendre.leggauss(n_h)
        return x, 0.5 * w
    if rule == "midpoint":
        x = -1.0 + (2.0 * np.arange(n_h) + 1.0) / n_h
        return x, np.full(n_h, 1.0 / n_h)
    raise ValueError(f"unknown rule {rule!r}")


def scattering_h_averaged(
    wo: ArrayLike,
    wi: ArrayLike,
    sigma_a: ArrayLike,
    beta_m: float,
    beta_n: float,
    alpha: float = DEFAULT_ALPHA_DEG,
    eta: float = DEFAULT_ETA,
    n_h: int = 64,
    rule: str = "gauss-legendre",
) -> FloatArray:
    """``(1/2) int_{-1}^{1} S(wo, wi, h) dh`` by a fixed quadrature (see ``h_quadrature``) -> ``(n, 3)``.

    This is the fibre's far-field response averaged over where the ray hits its width -- what a
    rasterised strand sees, and what Karis' ``S`` approximates.
    """
    nodes, weights = h_quadrature(n_h, rule)
    total = None
    for hk, wk in zip(nodes, weights, strict=True):
        term = wk * scattering(wo, wi, hk, sigma_a, beta_m, beta_n, alpha, eta)
        total = term if total is None else total + term
    assert total is not None
    return total


def f_h_averaged(
    wo: ArrayLike,
    wi: ArrayLike,
    sigma_a: ArrayLike,
    beta_m: float,
    beta_n: float,
    alpha: float = DEFAULT_ALPHA_DEG,
    eta: float = DEFAULT_ETA,
    n_h: int = 64,
    rule: str = "gauss-legendre",
) -> FloatArray:
    """pbrt's ``f`` averaged over ``h`` (``scattering_h_averaged / |wi.z|``) -> ``(n, 3)``."""
    s = scattering_h_averaged(wo, wi, sigma_a, beta_m, beta_n, alpha, eta, n_h, rule)
    abs_cos = np.abs(np.atleast_2d(as_f64(wi))[:, 2])
    safe = np.where(abs_cos > 0.0, abs_cos, 1.0)
    return np.where((abs_cos > 0.0)[:, None], s / safe[:, None], s)


# ---------------------------------------------------------------------------------------------
# World frame
# ---------------------------------------------------------------------------------------------


def local_frame(T: ArrayLike, N: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Orthonormal ``(x, y, z)`` with ``x = T/|T|``, ``z = N`` made orthogonal to ``x``
    (Gram-Schmidt), ``y = z cross x`` (pbrt: ``ts = cross(ns, ss)``).  Each ``(n, 3)``."""
    x = normalize(np.atleast_2d(as_f64(T)))
    n = np.atleast_2d(as_f64(N))
    z = normalize(n - np.sum(n * x, axis=-1, keepdims=True) * x)
    y = np.cross(z, x)
    return x, y, z


def world_to_local(T: ArrayLike, N: ArrayLike, w: ArrayLike) -> FloatArray:
    """World direction(s) ``w`` ``(n, 3)`` -> pbrt's hair frame (``x = +T``, ``z ~ N``)."""
    x, y, z = local_frame(T, N)
    w64 = np.atleast_2d(as_f64(w))
    return np.stack([np.sum(w64 * x, -1), np.sum(w64 * y, -1), np.sum(w64 * z, -1)], axis=-1)


def hair_chiang_direct(
    T: ArrayLike,
    N: ArrayLike,
    V: ArrayLike,
    L: ArrayLike,
    light_color: ArrayLike,
    attenuation: ArrayLike,
    sigma_a: ArrayLike,
    beta_m: float,
    beta_n: float,
    alpha: float = DEFAULT_ALPHA_DEG,
    eta: float = DEFAULT_ETA,
    n_h: int = 64,
) -> FloatArray:
    """Ground-truth direct light in URP units: ``pi * S_h-averaged * lightColor * attenuation`` ->
    ``(n, 3)``.  World vectors as in ``hair_karis``; ``x = +T`` (root -> tip).  ``N`` only fixes the
    frame's zero azimuth -- the h-averaged ``S`` depends on ``phi_i - phi_o`` only."""
    wo = world_to_local(T, N, V)
    wi = world_to_local(T, N, L)
    s = scattering_h_averaged(wo, wi, sigma_a, beta_m, beta_n, alpha, eta, n_h)
    return np.pi * s * np.atleast_2d(as_f64(light_color)) * scalar_column(attenuation)
