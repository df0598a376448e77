"""Skin reference: the pre-integrated scattering integral, the transmittance T(d), Simon Yeung's
analytic fit and the whole direct shading, in float64 numpy.

Written from docs/skin.md and the sources it cites, independently of the generator
(``customlit.models.skin.lut``) and of the shading subset: the integral here is evaluated
point by point over the whole ring with the summed profile, split at the arc ends and at chord
lengths growing geometrically from the narrowest Gaussian's width, where the generator splits
per Gaussian into θ-independent cumulative integrals.

Sources: Penner & Borshukov, "Pre-Integrated Skin Shading" (GPU Pro 2, 2011); d'Eon & Luebke,
GPU Gems 3 ch. 14 (the six-Gaussian profile); Jimenez et al. 2010, "Real-Time Realistic Skin
Translucency" (T(d)); Simon Yeung, "Pre-Integrated Skin Shading" (blog, 2012: the fit).

Units: URP units (docs/models.md): the diffuse is ``BaseColor · D(u, v) · lightColor · attenuation``
(no 1/π; D already holds the N·L falloff) and the specular is URP's ``DirectBRDFSpecular``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from customlit.reference.lit import initialize_brdf_data
from customlit.reference.vec import FloatArray, as_f64, dot, safe_normalize, saturate, scalar_column

#: (variance mm², w_R, w_G, w_B): GPU Gems 3 ch. 14, table 14-1 (docs/skin.md).
PROFILE = np.array([
    [0.0064, 0.233, 0.455, 0.649],
    [0.0484, 0.100, 0.336, 0.344],
    [0.187, 0.118, 0.198, 0.000],
    [0.567, 0.113, 0.007, 0.007],
    [1.99, 0.358, 0.004, 0.000],
    [7.41, 0.078, 0.000, 0.000],
])
#: Skin's specular reflectance at normal incidence (η ≈ 1.4).
SKIN_F0 = 0.028
#: Quadrature: nodes per interval, and chord lengths (mm) where the ring is split: a geometric
#: ladder, ratio 2, from a quarter of the narrowest σ (0.02 mm) to 12 of the widest (33 mm,
#: where exp(-d²/2v) < 1e-31), clipped to the ring's diameter.
_NODES, _WEIGHTS = np.polynomial.legendre.leggauss(14)
_LADDER = 0.02 * 2.0 ** np.arange(0, 12)


def profile(d: ArrayLike) -> FloatArray:
    """R(d) per channel, 1D-normalised Gaussians: (..., 3)."""
    d = as_f64(d)[..., None]
    var = PROFILE[:, 0]
    g = np.exp(-d * d / (2.0 * var)) / np.sqrt(2.0 * np.pi * var)  # (..., 6)
    return g @ PROFILE[:, 1:]


def inverse_radius(v: ArrayLike) -> FloatArray:
    """1/r (mm⁻¹) of curvature v: v = 1 is r = 1 mm, v = 0 flat (the documented mapping)."""
    return as_f64(v)


def direct_integral(u: ArrayLike, v: ArrayLike) -> FloatArray:
    """D(u, v) for each pair (broadcast to (n,)): (n, 3); u = N·L·0.5 + 0.5, v = curvature."""
    u, v = np.broadcast_arrays(as_f64(u).ravel(), as_f64(v).ravel())
    theta = np.arccos(np.clip(2.0 * u - 1.0, -1.0, 1.0))
    out = np.empty((u.size, 3))
    flat = inverse_radius(v) <= 0.0
    out[flat] = np.clip(np.cos(theta[flat]), 0.0, None)[:, None]
    idx = np.nonzero(~flat)[0]
    for s in range(0, idx.size, 512):
        k = idx[s:s + 512]
        out[k] = _ring(theta[k], 1.0 / inverse_radius(v[k]))
    return out


def _ring(theta: np.ndarray, r: np.ndarray) -> np.ndarray:
    chord = np.minimum(_LADDER[None, :], 2.0 * r[:, None])
    xs = 2.0 * np.arcsin(chord / (2.0 * r[:, None]))
    kinks = np.stack([-0.5 * np.pi - theta, 0.5 * np.pi - theta, 1.5 * np.pi - theta], axis=1)
    pts = np.concatenate([np.full((theta.size, 1), -np.pi), np.zeros((theta.size, 1)), np.full((theta.size, 1), np.pi),
                          np.clip(kinks, -np.pi, np.pi), xs, -xs], axis=1)
    pts = np.sort(pts, axis=1)
    lo, hi = pts[:, :-1], pts[:, 1:]
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    x = mid[..., None] + half[..., None] * _NODES  # (n, intervals, nodes)
    w = half[..., None] * _WEIGHTS
    kernel = profile(2.0 * r[:, None, None] * np.sin(0.5 * np.abs(x))) * w[..., None]  # (n, i, q, 3)
    lit = np.clip(np.cos(theta[:, None, None] + x), 0.0, None)[..., None]
    return (lit * kernel).sum(axis=(1, 2)) / kernel.sum(axis=(1, 2))


def bilinear(table: np.ndarray, u: ArrayLike, v: ArrayLike) -> FloatArray:
    """Sample a LUT (H, W, 3), row 0 = v of 0, with the model's layout: texel centres at
    u = i/(W-1) and v = j/(H-1) (bilinear, clamped) -> (n, 3)."""
    h, w = table.shape[:2]
    x = np.clip(as_f64(u).ravel() * (w - 1), 0.0, w - 1)
    y = np.clip(as_f64(v).ravel() * (h - 1), 0.0, h - 1)
    x0 = np.minimum(np.floor(x).astype(int), w - 2)
    y0 = np.minimum(np.floor(y).astype(int), h - 2)
    fx, fy = (x - x0)[:, None], (y - y0)[:, None]
    t = table
    return ((t[y0, x0] * (1 - fx) + t[y0, x0 + 1] * fx) * (1 - fy)
            + (t[y0 + 1, x0] * (1 - fx) + t[y0 + 1, x0 + 1] * fx) * fy)


def yeung_fit(nol: ArrayLike, v: ArrayLike) -> FloatArray:
    """Simon Yeung's hand fit of the red/green/blue curves -> (n, 3) (``lut: fit``).

    His fit takes ``x = N·L·0.5 + 0.5`` and a curvature c ∈ [0, 1] spanning r = 16 mm (c = 0) to
    r = 2 mm (c = 1) linearly in 1/r: ``1/r = 1/16 + c (1/2 - 1/16)``. Our v is 1/r in mm⁻¹, so
    ``c = saturate((v - 1/16) / (1/2 - 1/16))``: below r = 16 mm and above r = 2 mm it clamps.
    It blends a low-curvature line (curve1) and a high-curvature shape (curve0, a quadratic toe
    lerped into a line) by ``1 - (1 - q)^4``, q = (r - 2)/14."""
    x = (as_f64(nol).ravel() * 0.5 + 0.5)[:, None]
    c = np.clip((as_f64(v).ravel() - 1.0 / 16.0) / (0.5 - 1.0 / 16.0), 0.0, 1.0)
    radius = 1.0 / (1.0 / 16.0 + c * (0.5 - 1.0 / 16.0))
    q = (radius - 2.0) / 14.0  # 0 at r = 2 mm, 1 at r = 16 mm
    lo, hi, off = np.array([0.0, 0.3, 0.3]), np.array([1.0, 0.7, 0.7]), np.array([0.0, 0.06, 0.06])
    s = np.clip((x - (off + lo)) / (hi - lo), 0.0, 1.0)
    toe = s * s * np.array([0.65, 0.5, 0.9])
    toe[:, 0] += 0.045
    toe[:, 2] *= s[:, 2]
    slope0 = np.array([1.75, 2.0, 1.97])
    line0 = np.clip(slope0 * (x - 1.0) + 0.99, 0.0, 1.0)
    blo, bhi = np.array([0.0, 0.35, 0.35]), np.array([1.0, 0.7, 0.6])
    b = np.clip((x - blo) / (bhi - blo), 0.0, 1.0)
    curve0 = toe + (line0 - toe) * (b * b)
    curve1 = np.clip(np.array([1.95, 2.0, 2.0]) * (x - 1.0) + np.array([0.99, 0.99, 1.0]), 0.0, 1.0)
    m = 1.0 - (1.0 - q[:, None]) ** 4  # weight of the low-curvature line
    return curve0 * (1.0 - m) + curve1 * m


def transmittance(d_mm: ArrayLike) -> FloatArray:
    """Jimenez et al. 2010's T(d) = Σ w_i exp(-d²/v_i), d in mm -> (..., 3); T(0) = 1."""
    d = as_f64(d_mm)[..., None]
    return np.exp(-d * d / PROFILE[:, 0]) @ PROFILE[:, 1:]


def ggx_specular(N: ArrayLike, V: ArrayLike, L: ArrayLike, smoothness: ArrayLike) -> FloatArray:
    """URP's ``DirectBRDFSpecular`` (URP units) for a dielectric with this smoothness -> (n, 1)."""
    brdf = initialize_brdf_data(np.zeros(3), 0.0, smoothness)
    n, l_ = as_f64(N), as_f64(L)
    h = safe_normalize(l_ + as_f64(V))
    noh = saturate(dot(n, h, keepdims=True))
    loh = saturate(dot(l_, h, keepdims=True))
    # |N×H|² + NoH²α² + 1e-5 is URP's NoH²(α²-1) + 1.00001 without float32's cancellation.
    d = (1.0 - noh * noh) + noh * noh * brdf.roughness2 + 1e-5
    return brdf.roughness2 / ((d * d) * np.maximum(0.1, loh * loh) * brdf.normalization_term)


def skin_direct(N, V, L, light_color, attenuation, base_color, smoothness, curvature, f0=SKIN_F0,
                lut: np.ndarray | None = None) -> FloatArray:
    """One light's direct radiance (deep scattering off) -> (n, 3).

    ``BaseColor · D(u, v) · lightColor · attenuation + F0 · spec · NoL · lightColor · attenuation``
    with ``u = dot(N, L)·0.5 + 0.5`` (unclamped N·L). ``lut``: sample this table (bilinear) for D
    instead of integrating (to separate the shader's error from the table's)."""
    n, l_ = np.atleast_2d(as_f64(N)), np.atleast_2d(as_f64(L))
    cos_nl = np.clip(dot(n, l_), -1.0, 1.0)
    u = cos_nl * 0.5 + 0.5
    v = np.broadcast_to(as_f64(curvature), u.shape)
    diffuse = direct_integral(u, v) if lut is None else bilinear(lut, u, v)
    nol = saturate(cos_nl)[:, None]
    spec = ggx_specular(n, V, l_, smoothness) * scalar_column(f0)
    radiance = np.atleast_2d(as_f64(light_color)) * scalar_column(attenuation)
    return (np.atleast_2d(as_f64(base_color)) * diffuse + spec * nol) * radiance


def deep_scattering(base_color, thickness_mm, L, Ng, light_color, distance_attenuation, strength) -> FloatArray:
    """The transmitted term: ``BaseColor · T(d) · saturate(0.3 + dot(L, -Ng)) · lightColor ·
    distanceAttenuation · strength`` (unshadowed) -> (n, 3)."""
    wrap = saturate(0.3 + dot(as_f64(L), -as_f64(Ng)))[:, None]
    return (np.atleast_2d(as_f64(base_color)) * transmittance(thickness_mm) * wrap
            * np.atleast_2d(as_f64(light_color)) * scalar_column(distance_attenuation) * scalar_column(strength))


def deep_scattering_from(mode: str, base_color, baked_mm, shadow_mm, in_shadow_range, L, Ng, light_color,
                         distance_attenuation, strength) -> FloatArray:
    """The transmitted term for ``thickness: shadow | baked | combined``: ``shadow_mm`` is the
    shadow map's thickness in mm, negative where its read is not valid (outside the map or its
    depth range, no caster, the GL-family read); ``in_shadow_range`` is 1 - URP's shadow fade.
    shadow: T(shadow) faded, 0 where invalid; baked: T(baked); combined: T(shadow) blended into
    T(baked) across the fade where valid, T(baked) where not -> (n, 3)."""
    args = (L, Ng, light_color, distance_attenuation, strength)
    baked = deep_scattering(base_color, np.maximum(as_f64(baked_mm), 0.0), *args)
    if mode == "baked":
        return baked
    shadow_mm = as_f64(shadow_mm)
    valid = (shadow_mm >= 0.0)[:, None]
    from_map = deep_scattering(base_color, np.maximum(shadow_mm, 0.0), *args)
    w = scalar_column(in_shadow_range)
    if mode == "shadow":
        return np.where(valid, from_map * w, 0.0)
    return np.where(valid, baked + (from_map - baked) * w, baked)
