"""Karis 2016 hair (Unreal's ``HairShading`` approximation) as specified in ``docs/hair.md``.

This reference follows docs/hair.md's formulas, guards and constants ("The model").  They were checked
against Unreal's ``Engine/Shaders/Private/HairBsdf.ush`` (``HairShading``, ``Hair_g``, ``Hair_F``,
``KajiyaKayDiffuseAttenuation``); where Unreal differs the docstrings say so (see also the module
report).  Karis, "Physically Based Hair Shading in Unreal", SIGGRAPH 2016 course notes.

Units: **URP units**.  ``S`` is Unreal's scattering value (it multiplies the light's colour with no
N.L and no 1/pi, like a BCSDF times cos); the direct light is
``(pi * S + BaseColor * NoL) * lightColor * attenuation`` (docs/hair.md, "Sum"): ``pi * S``
is the URP-unit form of a physically normalised term and ``BaseColor * NoL`` is URP's Lambert
(no 1/pi) replacing Unreal's multiple-scattering term.  Micro shadow is *not* applied here; see
``micro_shadow``.

Conventions: ``N``, ``T``, ``V``, ``L`` are ``(n, 3)`` world-space unit vectors, ``V``/``L`` pointing
away from the surface.  ``T`` is the direction of increasing U (root -> tip by the documented UV
convention).  The Karis formulas use a tangent ``t`` that points toward the **root**:
``t = t_sign * T`` with ``t_sign = -1`` by default (pass ``+1`` when the graph's U runs tip -> root).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from customlit.reference.vec import (
    FloatArray,
    as_f64,
    dot,
    lerp,
    nan_safe_nonneg,
    safe_normalize,
    safe_sqrt,
    saturate,
    scalar_column,
)

#: Fibre index of refraction (human hair keratin).
HAIR_ETA = 1.55
#: ``F0 = ((1 - eta) / (1 + eta))^2`` at eta = 1.55 (= 0.0465206; Unreal computes it from n = 1.55).
HAIR_F0 = ((1.0 - HAIR_ETA) / (1.0 + HAIR_ETA)) ** 2
#: Cuticle-scale shift in radians (Unreal's ``Shift = 0.035``); lobe shifts -2, 1, 4 times it.
SHIFT = 0.035
ALPHA_R = -2.0 * SHIFT
ALPHA_TT = SHIFT
ALPHA_TRT = 4.0 * SHIFT
#: Roughness clamp ``[1/255, 1]`` (Unreal's ClampedRoughness, "to prevent NaN with decals").
MIN_ROUGHNESS = 1.0 / 255.0
#: Guards from docs/hair.md: lobe width floor, cos(theta_d) floor, colour floor inside ``pow``, and the
#: ``+1e-4`` inside the rsqrt of cos(phi) (the last one is Unreal's).
MIN_WIDTH = 1e-4
MIN_COS_THETA_D = 1e-3
MIN_BASE_COLOR = 1e-4
COS_PHI_EPS = 1e-4
#: Karis' fit of the modified index for eta = 1.55: ``n' = 1.19 / cos(theta_d) + 0.36 cos(theta_d)``.
N_PRIME_A = 1.19
N_PRIME_B = 0.36
#: Azimuthal fits: ``N_TT = exp(-3.65 cos(phi) - 3.98)``, ``N_TRT = exp(17 cos(phi) - 16.78)``.
TT_N_SLOPE, TT_N_OFFSET = -3.65, -3.98
TRT_N_SLOPE, TRT_N_OFFSET = 17.0, -16.78
#: TT fibre offset fit ``h = cos(phi/2) (1 + (0.6 - 0.8 cos(phi)) / n')``.
TT_H_A, TT_H_B = 0.6, 0.8
#: Absorption exponents: TT ``0.5 sqrt(1 - (h/n')^2) / cos(theta_d)``, TRT ``0.8 / cos(theta_d)``.
TT_ABSORPTION_SCALE = 0.5
TRT_ABSORPTION_SCALE = 0.8
#: TRT Fresnel argument ``F(0.5 cos(theta_d))`` (fixed h = sqrt(3)/2).
TRT_FRESNEL_SCALE = 0.5
#: Kajiya-Kay diffuse hack (Unreal): wrap 1, lerp weight 0.33, Rec.601 luma weights, luma floor.
KK_WRAP = 1.0
KK_LERP = 0.33
KK_LUMA = np.array([0.3, 0.59, 0.11])
KK_MIN_LUMA = 1e-4

LOBES = ("R", "TT", "TRT")


@dataclass(frozen=True)
class HairAngles:
    """Per-sample angle terms, each ``(n, 1)``."""

    sin_theta_l: FloatArray
    sin_theta_v: FloatArray
    cos_theta_d: FloatArray
    cos_phi: FloatArray
    cos_half_phi: FloatArray
    v_dot_l: FloatArray


def hair_angles(t: ArrayLike, V: ArrayLike, L: ArrayLike, mode: str = "reference",
                N: ArrayLike | None = None) -> HairAngles:
    """Angle terms from the root-pointing tangent ``t``.

    * ``sin(theta_L) = clamp(t.L, -1, 1)``, ``sin(theta_V) = clamp(t.V, -1, 1)``
    * ``cos(phi) = Lp.Vp * rsqrt(|Lp|^2 |Vp|^2 + 1e-4)`` with ``Lp = L - sin(theta_L) t`` (Unreal).
    * ``mode="reference"``: ``cos(theta_d) = cos(|asin(sV) - asin(sL)| / 2)``,
      ``cos(phi/2) = cos(acos(cos(phi)) / 2)``;
      ``mode="fast"``: ``cos(theta_d) = sqrt(saturate(0.5 + 0.5 (cL cV + sL sV)))`` with
      ``c = sqrt(1 - s^2)``, ``cos(phi/2) = sqrt(saturate(0.5 + 0.5 cos(phi)))``;
      ``mode="normal"``: as ``fast`` with ``cL cV = (N.L)(N.V)`` (the design note's shortcut; needs ``N``).
    * ``cos(theta_d)`` is kept ``>= 1e-3``.
    """
    t64 = as_f64(t)
    v = as_f64(V)
    l_ = as_f64(L)
    sl = np.clip(dot(t64, l_, keepdims=True), -1.0, 1.0)
    sv = np.clip(dot(t64, v, keepdims=True), -1.0, 1.0)
    lp = l_ - sl * t64
    vp = v - sv * t64
    cos_phi = dot(lp, vp, keepdims=True) / np.sqrt(
        dot(lp, lp, keepdims=True) * dot(vp, vp, keepdims=True) + COS_PHI_EPS
    )
    if mode == "reference":
        cos_theta_d = np.cos(0.5 * np.abs(np.arcsin(sv) - np.arcsin(sl)))
        cos_half_phi = np.cos(0.5 * np.arccos(np.clip(cos_phi, -1.0, 1.0)))
    elif mode == "fast":
        cl = safe_sqrt(1.0 - sl * sl)
        cv = safe_sqrt(1.0 - sv * sv)
        cos_theta_d = np.sqrt(saturate(0.5 + 0.5 * (cl * cv + sl * sv)))
        cos_half_phi = np.sqrt(saturate(0.5 + 0.5 * cos_phi))
    elif mode == "normal":
        if N is None:
            raise ValueError("angles='normal' needs the shading normal N")
        n64 = as_f64(N)
        cos_lv = dot(n64, l_, keepdims=True) * dot(n64, v, keepdims=True)
        cos_theta_d = np.sqrt(saturate(0.5 + 0.5 * (cos_lv + sl * sv)))
        cos_half_phi = np.sqrt(saturate(0.5 + 0.5 * cos_phi))
    else:
        raise ValueError(f"unknown angles mode {mode!r}")
    return HairAngles(
        sin_theta_l=sl,
        sin_theta_v=sv,
        cos_theta_d=np.maximum(cos_theta_d, MIN_COS_THETA_D),
        cos_phi=cos_phi,
        cos_half_phi=cos_half_phi,
        v_dot_l=dot(v, l_, keepdims=True),
    )


def hair_g(width: ArrayLike, x: ArrayLike) -> FloatArray:
    """Unit-area Gaussian ``g(B, x) = exp(-x^2 / (2 B^2)) / (sqrt(2 pi) B)``, ``B >= 1e-4``."""
    b = np.maximum(as_f64(width), MIN_WIDTH)
    x64 = as_f64(x)
    return np.exp(-0.5 * x64 * x64 / (b * b)) / (np.sqrt(2.0 * np.pi) * b)


def hair_fresnel(cos_theta: ArrayLike) -> FloatArray:
    """Schlick Fresnel for eta = 1.55: ``F0 + (1 - F0) (1 - c)^5``."""
    return HAIR_F0 + (1.0 - HAIR_F0) * (1.0 - as_f64(cos_theta)) ** 5


def clamped_roughness(smoothness: ArrayLike) -> FloatArray:
    """``r = clamp(1 - s, 1/255, 1)`` as ``(n, 1)``."""
    return np.clip(1.0 - scalar_column(smoothness), MIN_ROUGHNESS, 1.0)


def modified_index(cos_theta_d: ArrayLike) -> FloatArray:
    """Karis' ``n' = 1.19 / cos(theta_d) + 0.36 cos(theta_d)``."""
    c = as_f64(cos_theta_d)
    return N_PRIME_A / c + N_PRIME_B * c


def color_power(base_color: ArrayLike, exponent: ArrayLike) -> FloatArray:
    """``pow(max(BaseColor, 1e-4), exponent)`` -> ``(n, 3)``."""
    return np.power(np.maximum(np.atleast_2d(as_f64(base_color)), MIN_BASE_COLOR), as_f64(exponent))


def lobe_r(a: HairAngles, r: FloatArray) -> FloatArray:
    """R lobe ``M * N * A`` -> ``(n, 1)``.

    ``M = g(r^2 sqrt(2) cos(phi/2), sL + sV - s_R)``, with the shift
    ``s_R = 2 sin(a_R) (cos(a_R) cos(phi/2) sqrt(1 - sV^2) + sin(a_R) sV)``;
    ``N = 0.25 cos(phi/2)``; ``A = F(sqrt(saturate(0.5 + 0.5 V.L)))``.
    (Unreal applies the ``sqrt(2) cos(phi/2)`` width only with ``bUseSeparableR`` and also multiplies
    by ``Specular * 2`` and ``lerp(1, Backlit, saturate(-V.L))``: both 1 for Specular 0.5, Backlit 1.)
    """
    sa, ca = np.sin(ALPHA_R), np.cos(ALPHA_R)
    shift = 2.0 * sa * (ca * a.cos_half_phi * safe_sqrt(1.0 - a.sin_theta_v**2) + sa * a.sin_theta_v)
    m = hair_g(r * r * np.sqrt(2.0) * a.cos_half_phi, a.sin_theta_l + a.sin_theta_v - shift)
    n = 0.25 * a.cos_half_phi
    f = hair_fresnel(np.sqrt(saturate(0.5 + 0.5 * a.v_dot_l)))
    return m * n * f


def lobe_tt(a: HairAngles, r: FloatArray, base_color: ArrayLike) -> FloatArray:
    """TT lobe ``M * N * A`` -> ``(n, 3)``.

    ``M = g(r^2 / 2, sL + sV - a_TT)``; ``N = exp(-3.65 cos(phi) - 3.98)``;
    ``h = cos(phi/2) (1 + (0.6 - 0.8 cos(phi)) / n')``;
    ``A = (1 - F(cos(theta_d) sqrt(1 - h^2)))^2 * BaseColor^(0.5 sqrt(1 - (h/n')^2) / cos(theta_d))``
    (Unreal's ``bUseLegacyAbsorption`` path; its default path uses ``HairColorToAbsorption``).
    """
    m = hair_g(0.5 * r * r, a.sin_theta_l + a.sin_theta_v - ALPHA_TT)
    n = np.exp(TT_N_SLOPE * a.cos_phi + TT_N_OFFSET)
    n_prime = modified_index(a.cos_theta_d)
    h = a.cos_half_phi * (1.0 + (TT_H_A - TT_H_B * a.cos_phi) / n_prime)
    f = hair_fresnel(a.cos_theta_d * safe_sqrt(1.0 - h * h))
    exponent = TT_ABSORPTION_SCALE * safe_sqrt(1.0 - (h / n_prime) ** 2) / a.cos_theta_d
    return m * n * (1.0 - f) ** 2 * color_power(base_color, exponent)


def lobe_trt(a: HairAngles, r: FloatArray, base_color: ArrayLike) -> FloatArray:
    """TRT lobe ``M * N * A`` -> ``(n, 3)``.

    ``M = g(2 r^2, sL + sV - a_TRT)``; ``N = exp(17 cos(phi) - 16.78)``;
    ``A = (1 - f)^2 f BaseColor^(0.8 / cos(theta_d))`` with ``f = F(0.5 cos(theta_d))``.
    """
    m = hair_g(2.0 * r * r, a.sin_theta_l + a.sin_theta_v - ALPHA_TRT)
    n = np.exp(TRT_N_SLOPE * a.cos_phi + TRT_N_OFFSET)
    f = hair_fresnel(TRT_FRESNEL_SCALE * a.cos_theta_d)
    return m * n * (1.0 - f) ** 2 * f * color_power(base_color, TRT_ABSORPTION_SCALE / a.cos_theta_d)


def root_tangent(T: ArrayLike, t_sign: float = -1.0) -> FloatArray:
    """``t = t_sign * T``: the root-pointing tangent the Karis formulas expect."""
    return t_sign * np.atleast_2d(as_f64(T))


def lobes_separately(
    T: ArrayLike,
    V: ArrayLike,
    L: ArrayLike,
    base_color: ArrayLike,
    smoothness: ArrayLike,
    *,
    angles: str = "reference",
    t_sign: float = -1.0,
    N: ArrayLike | None = None,
) -> dict[str, FloatArray]:
    """Each lobe's ``M * N * A`` (unclamped, no pi, no light) as ``{"R", "TT", "TRT"} -> (n, 3)``."""
    t = root_tangent(T, t_sign)
    a = hair_angles(t, V, L, angles, N)
    r = clamped_roughness(smoothness)
    n = a.sin_theta_l.shape[0]
    return {
        "R": np.broadcast_to(lobe_r(a, r), (n, 3)).copy(),
        "TT": np.broadcast_to(lobe_tt(a, r, base_color), (n, 3)).copy(),
        "TRT": np.broadcast_to(lobe_trt(a, r, base_color), (n, 3)).copy(),
    }


def hair_karis_s(
    T: ArrayLike,
    V: ArrayLike,
    L: ArrayLike,
    base_color: ArrayLike,
    smoothness: ArrayLike,
    lobes: tuple[str, ...] = LOBES,
    *,
    angles: str = "reference",
    t_sign: float = -1.0,
    N: ArrayLike | None = None,
) -> FloatArray:
    """``S = sum of the chosen lobes``, clamped ``S >= 0`` with NaN mapped to 0 -> ``(n, 3)``.

    (Unreal writes ``S = -min(-S, 0)``, which relies on HLSL ``min`` returning the non-NaN operand;
    GLSL and numpy ``min`` do not, hence the explicit guard.)
    """
    unknown = set(lobes) - set(LOBES)
    if unknown:
        raise ValueError(f"unknown lobes {sorted(unknown)}")
    parts = lobes_separately(T, V, L, base_color, smoothness, angles=angles, t_sign=t_sign, N=N)
    s = np.zeros_like(parts["R"])
    for name in lobes:
        s = s + parts[name]
    return nan_safe_nonneg(s)


def kajiya_kay_diffuse(
    T: ArrayLike,
    V: ArrayLike,
    L: ArrayLike,
    base_color: ArrayLike,
    scatter: ArrayLike = 1.0,
    shadow: ArrayLike = 1.0,
) -> FloatArray:
    """Unreal's ``KajiyaKayDiffuseAttenuation`` multiple-scattering hack, **times pi** (URP units).

    From ``HairBsdf.ush`` (UE5 form, with its ``MinValue`` guard)::

        KajiyaDiffuse = 1 - |t.L|
        FakeNormal    = normalize(V - t (V.t))
        NoL           = saturate((FakeNormal.L + 1) / (1 + 1)^2)          # wrap = 1
        DiffuseScatter= (1/pi) lerp(NoL, KajiyaDiffuse, 0.33) * Scatter    # Scatter = GBuffer.Metallic
        ScatterTint   = Shadow < 1 ? pow(|BaseColor / max(Luma, 1e-4)|, 1 - Shadow) : 1
        result        = sqrt(|BaseColor|) * DiffuseScatter * ScatterTint

    ``Luma = dot(BaseColor, (0.3, 0.59, 0.11))``.  ``scatter`` is the Unreal hair material's
    "Scatter" input (stored in Metallic; default here 1.0), ``shadow`` its ``TransmissionShadow``
    (1 = unshadowed, so the tint is 1).  The sign of ``t`` does not matter.  ``V = +-t`` makes the
    fake normal degenerate: ``SafeNormalize`` turns it into 0 (Unreal's ``normalize`` gives NaN).
    Returns ``pi * result`` -> ``(n, 3)``; no N.L factor (the wrap term replaces it).
    """
    t = np.atleast_2d(as_f64(T))
    v = as_f64(V)
    l_ = as_f64(L)
    kajiya = 1.0 - np.abs(dot(t, l_, keepdims=True))
    fake_normal = safe_normalize(v - t * dot(v, t, keepdims=True))
    wrap_nol = saturate((dot(fake_normal, l_, keepdims=True) + KK_WRAP) / (1.0 + KK_WRAP) ** 2)
    diffuse_scatter = lerp(wrap_nol, kajiya, KK_LERP) * scalar_column(scatter)
    bc = np.atleast_2d(as_f64(base_color))
    luma = bc @ KK_LUMA
    base_over_luma = np.abs(bc / np.maximum(luma, KK_MIN_LUMA)[..., None])
    sh = scalar_column(shadow)
    tint = np.where(sh < 1.0, np.power(base_over_luma, 1.0 - sh), 1.0)
    return np.sqrt(np.abs(bc)) * diffuse_scatter * tint


def lambert_diffuse(N: ArrayLike, L: ArrayLike, base_color: ArrayLike) -> FloatArray:
    """URP-unit Lambert ``BaseColor * saturate(N.L)`` -> ``(n, 3)``."""
    nol = saturate(dot(N, L, keepdims=True))
    return np.atleast_2d(as_f64(base_color)) * nol


def hair_karis_direct(
    N: ArrayLike,
    T: ArrayLike,
    V: ArrayLike,
    L: ArrayLike,
    light_color: ArrayLike,
    attenuation: ArrayLike,
    base_color: ArrayLike,
    smoothness: ArrayLike,
    lobes: tuple[str, ...] = LOBES,
    diffuse: str = "lambert",
    *,
    angles: str = "reference",
    t_sign: float = -1.0,
    scatter: ArrayLike = 1.0,
    kajiya_shadow: ArrayLike = 1.0,
) -> FloatArray:
    """Direct light of the hair model in URP units -> ``(n, 3)``.

    ``diffuse="lambert"``: ``(pi S + BaseColor saturate(N.L)) * lightColor * attenuation``
    (docs/hair.md).  ``diffuse="kajiya"``: ``(pi S + pi KK) * lightColor * attenuation`` with ``KK``
    Unreal's ``KajiyaKayDiffuseAttenuation`` (see ``kajiya_kay_diffuse``).  No micro shadow.
    """
    s = hair_karis_s(T, V, L, base_color, smoothness, lobes, angles=angles, t_sign=t_sign, N=N)
    if diffuse == "lambert":
        d = lambert_diffuse(N, L, base_color)
    elif diffuse == "kajiya":
        d = kajiya_kay_diffuse(T, V, L, base_color, scatter, kajiya_shadow)
    else:
        raise ValueError(f"unknown diffuse {diffuse!r}")
    light = np.atleast_2d(as_f64(light_color)) * scalar_column(attenuation)
    return (np.pi * s + d) * light


def micro_shadow(NoL: ArrayLike, ao: ArrayLike, strength: ArrayLike) -> FloatArray:
    """Uncharted 4 micro shadow (Unity core ``ComputeMicroShadowing``):
    ``lerp(1, saturate(NoL + 2 ao^2 - 1), strength)``, shape of the broadcast inputs."""
    ao64 = as_f64(ao)
    return lerp(1.0, saturate(as_f64(NoL) + 2.0 * ao64 * ao64 - 1.0), strength)
