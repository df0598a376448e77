"""The hair model's ``fit: tabulated`` in float64: what ``models/hair/hair.hlsl`` computes, written again.

Chiang's h-averaged lobes (``reference.hair_chiang``) split per lobe p into d'Eon's longitudinal term
``M_p(theta_i, theta_o)`` and the azimuthal average ``E_p(phi, theta_o) exp(-sigma_a L_p)`` that
``models.hair.table`` tabulates. This module evaluates ``M_p`` from its definition (the exponentially
scaled Bessel function from scipy-free series and asymptotics, see ``bessel_i0_scaled``) and samples
a table's decoded texels bilinearly (``texels``: the caller passes the shipped table's,
``models.hair.table.shipped_texels()``, or another size's); it shares no code with the shader, so a probe against
it tests the shader's algebra, its angle identities and its texture addressing.

Units: URP's, as ``reference.hair_karis``: the direct light is ``pi * S * lightColor * attenuation``
with no diffuse term. Vectors as there; ``t = t_sign * T`` points to the root and Chiang's fibre axis
is ``-t`` (root -> tip).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from customlit.reference.vec import FloatArray, as_f64, dot, nan_safe_nonneg, scalar_column

#: The cuticle tilt (Karis' 0.035 rad) and pbrt's per-lobe rotations of theta_o: -2, +1, +4 alpha.
ALPHA = 0.035
TILTS = (-2.0 * ALPHA, ALPHA, 4.0 * ALPHA)
#: ``D(beta_n)`` of Chiang 2016 eq. 9 at beta_n = 0.3: sigma_a = (ln c / D)^2.
CHIANG_D_03 = 5.969 - 0.215 * 0.3 + 2.532 * 0.09 - 10.73 * 0.027 + 5.574 * 0.0081 + 0.245 * 0.00243
#: sqrt(v0) = r^2 (c0 + c1 r + c2 r^2 + c3 r^3): the width-matched roughness mapping, fitted
#: (``customlit.measure.hair``); floored at MIN_STD.
STD_COEFFS = (1.3495834, 1.0102444, -1.6094460, 0.2579700)
MIN_STD = 1e-4
#: ``I0(a) e^-a ~ (1 + c1 a + c0 a^2)^(-1/4) (1 + c2 a) / (1 + c3 a)`` with ``c0 = 4 pi^2 (c2 / c3)^4`` (the
#: asymptote 1 / sqrt(2 pi a)): (c1, c2, c3) minimise the maximum relative error (1.4 %) over [0, 1e5].
I0_FIT = (-1.5194547764646456, 2.7538292315803305, 4.619837229662599)
MIN_ROUGHNESS = 1.0 / 255.0
MIN_BASE_COLOR = 1e-4
COS_PHI_EPS = 1e-4
#: Paths in the table are stored divided by this (``models.hair.table``); its size comes from the texels.
PATH_SCALE = 8.0


def longitudinal_std(smoothness: ArrayLike) -> FloatArray:
    r = np.clip(1.0 - scalar_column(smoothness), MIN_ROUGHNESS, 1.0)
    c0, c1, c2, c3 = STD_COEFFS
    return np.maximum(r * r * (c0 + r * (c1 + r * (c2 + r * c3))), MIN_STD)


def bessel_i0_scaled(a: ArrayLike) -> FloatArray:
    """``I0(a) e^-a`` (exact to 1e-12: the power series below 30, the asymptotic series above)."""
    x = as_f64(a)
    small = np.minimum(x, 30.0)
    term = np.ones_like(small)
    total = np.ones_like(small)
    for k in range(1, 120):
        term = term * (small * small) / (4.0 * k * k)
        total = total + term
    series = total * np.exp(-small)
    big = np.maximum(x, 30.0)
    asym = (1.0 + 1.0 / (8.0 * big) + 9.0 / (128.0 * big**2) + 225.0 / (3072.0 * big**3))
    asym = asym / np.sqrt(2.0 * np.pi * big)
    return np.where(x < 30.0, series, asym)


def bessel_i0_scaled_fit(a: ArrayLike) -> FloatArray:
    """The shader's approximation of ``I0(a) e^-a`` (docs/hair.md measures what it costs)."""
    x = as_f64(a)
    c1, c2, c3 = I0_FIT
    c0 = 4.0 * np.pi**2 * (c2 / c3) ** 4
    return (1.0 + x * (c1 + c0 * x)) ** -0.25 * (1.0 + c2 * x) / (1.0 + c3 * x)


def longitudinal(sin_i: FloatArray, cos_i: FloatArray, sin_o: FloatArray, cos_o: FloatArray, v: FloatArray,
                 i0=bessel_i0_scaled_fit) -> FloatArray:
    """d'Eon's ``M = exp((cos(theta_i + theta_o) - 1) / v) I0e(cos_i cos_o / v) / (v (1 - e^(-2/v)))``.

    ``1 - cos(theta_i + theta_o)`` is ``sin^2 / (1 + cos)`` of the sum where its cosine exceeds 0.5, as the
    shader takes it (the same number for unit (sin, cos) pairs; with ``angles: normal`` the pairs are not
    unit and this defines the shortcut's value)."""
    cos_sum = cos_i * cos_o - sin_i * sin_o
    sin_sum = sin_i * cos_o + cos_i * sin_o
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        one_minus_cos = np.where(cos_sum > 0.5, sin_sum * sin_sum / (1.0 + np.maximum(cos_sum, 0.0)), 1.0 - cos_sum)
        return np.exp(-one_minus_cos / v) * i0(cos_i * cos_o / v) / (v * -np.expm1(-2.0 / v))


def _bilinear(texels: np.ndarray, col: FloatArray, y: FloatArray) -> FloatArray:
    """Texels (height, width, 4), row 0 = y = 0; ``col`` a fractional column, y in [0, 1]."""
    h, w = texels.shape[:2]
    fx = np.clip(col, 0.0, w - 1.0)
    fy = np.clip(y, 0.0, 1.0) * (h - 1)
    i = np.minimum(np.floor(fx).astype(int), w - 2)
    j = np.minimum(np.floor(fy).astype(int), h - 2)
    ax, ay = (fx - i)[..., None], (fy - j)[..., None]
    t = texels.astype(np.float64)
    return (t[j, i] * (1 - ax) + t[j, i + 1] * ax) * (1 - ay) + (t[j + 1, i] * (1 - ax) + t[j + 1, i + 1] * ax) * ay


def sigma_a(base_color: ArrayLike) -> FloatArray:
    c = np.maximum(np.atleast_2d(as_f64(base_color)), MIN_BASE_COLOR)
    return (np.log(c) / CHIANG_D_03) ** 2


def tabulated_s(N: ArrayLike, T: ArrayLike, V: ArrayLike, L: ArrayLike, base_color: ArrayLike, smoothness: ArrayLike,
                lobes: tuple[str, ...] = ("R", "TT", "TRT"), *, angles: str = "fast", t_sign: float = -1.0,
                texels: np.ndarray, i0=bessel_i0_scaled_fit) -> FloatArray:
    """``S`` of ``fit: tabulated`` (``max(0, .)``, NaN -> 0) -> (n, 3)."""
    tex = texels
    t = t_sign * np.atleast_2d(as_f64(T))
    n_, v_, l_ = (np.atleast_2d(as_f64(x)) for x in (N, V, L))
    axis = -t
    s_o = np.clip(dot(axis, v_, keepdims=True), -1.0, 1.0)
    s_i = np.clip(dot(axis, l_, keepdims=True), -1.0, 1.0)
    vp = v_ + s_o * t
    lp = l_ + s_i * t
    if angles == "normal":
        c_o = np.abs(dot(n_, v_, keepdims=True))
        c_i = np.abs(dot(n_, l_, keepdims=True))
    else:
        c_o = np.sqrt(dot(vp, vp, keepdims=True))
        c_i = np.sqrt(dot(lp, lp, keepdims=True))
    lp2, vp2 = dot(lp, lp, keepdims=True), dot(vp, vp, keepdims=True)
    cos_phi = dot(lp, vp, keepdims=True) / np.sqrt(lp2 * vp2 + COS_PHI_EPS)
    phi = np.arccos(np.clip(cos_phi, -1.0, 1.0))
    y = np.abs(s_o)
    n_phi = (tex.shape[1] - 2) // 2  # two tiles and the two integral columns
    col = np.sin(0.5 * phi[:, 0]) * (n_phi - 1)  # the table's x: sin(phi / 2)
    energy = _bilinear(tex, col, y[:, 0])
    path = _bilinear(tex, col + n_phi, y[:, 0]) * PATH_SCALE
    std = longitudinal_std(smoothness)
    v0 = std * std
    sig = sigma_a(base_color)
    out = np.zeros((s_o.shape[0], 3))
    for p, (name, var, tilt) in enumerate(zip(("R", "TT", "TRT"), (v0, 0.25 * v0, 4.0 * v0), TILTS, strict=True)):
        if name not in lobes:
            continue
        sin_op = s_o * np.cos(tilt) + c_o * np.sin(tilt)
        cos_op = np.abs(c_o * np.cos(tilt) - s_o * np.sin(tilt))
        m = longitudinal(s_i, c_i, sin_op, cos_op, var, i0)
        absorb = 1.0 if p == 0 else np.exp(-sig * path[:, p - 1:p])
        out = out + m * energy[:, p:p + 1] * absorb
    return nan_safe_nonneg(out)


def tabulated_direct(N: ArrayLike, T: ArrayLike, V: ArrayLike, L: ArrayLike, light_color: ArrayLike,
                     attenuation: ArrayLike, base_color: ArrayLike, smoothness: ArrayLike,
                     lobes: tuple[str, ...] = ("R", "TT", "TRT"), **kw) -> FloatArray:
    """Direct light ``pi * S * lightColor * attenuation`` (URP units) -> (n, 3)."""
    s = tabulated_s(N, T, V, L, base_color, smoothness, lobes, **kw)
    return np.pi * s * np.atleast_2d(as_f64(light_color)) * scalar_column(attenuation)


def tabulated_environment(T: ArrayLike, V: ArrayLike, base_color: ArrayLike,
                          lobes: tuple[str, ...] = ("R", "TT", "TRT"), *, t_sign: float = -1.0,
                          texels: np.ndarray) -> tuple[FloatArray, FloatArray]:
    """(reflected, transmitted) lobe integrals ``int S_p dw`` of the indirect term -> two (n, 3):
    R + TRT (lit by the probe) and TT (lit by the SH from behind)."""
    tex = texels
    t = t_sign * np.atleast_2d(as_f64(T))
    y = np.abs(np.clip(dot(t, np.atleast_2d(as_f64(V)), keepdims=True), -1.0, 1.0))[:, 0]
    col = np.full(y.shape, float(tex.shape[1] - 2))
    energy = _bilinear(tex, col, y)
    path = _bilinear(tex, col + 1.0, y) * PATH_SCALE
    sig = sigma_a(base_color)
    n = y.shape[0]
    reflected = np.zeros((n, 3))
    if "R" in lobes:
        reflected = reflected + energy[:, 0:1]
    if "TRT" in lobes:
        reflected = reflected + energy[:, 2:3] * np.exp(-sig * path[:, 1:2])
    transmitted = energy[:, 1:2] * np.exp(-sig * path[:, 0:1]) if "TT" in lobes else np.zeros((n, 3))
    return reflected, np.broadcast_to(transmitted, (n, 3)).copy()
