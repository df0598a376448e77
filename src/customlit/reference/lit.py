"""URP Lit (metallic workflow) reference: one direct light and the GI (SH + reflection) term.

Sources (Unity-Technologies/Graphics, ``com.unity.render-pipelines.universal/ShaderLibrary``; read
and restated, no code copied):

* ``BRDF.hlsl``: ``kDielectricSpec = (0.04, 0.04, 0.04, 1 - 0.04)``, ``OneMinusReflectivityMetallic``,
  ``InitializeBRDFData`` / ``InitializeBRDFDataDirect``, ``DirectBRDFSpecular``,
  ``EnvironmentBRDFSpecular``, ``EnvironmentBRDF``.
* ``Lighting.hlsl``: ``LightingPhysicallyBased`` (no clear coat, specular highlights on).
* ``GlobalIllumination.hlsl``: ``GlobalIllumination`` (no clear coat) and ``SampleSH``.
* core ``Common.hlsl``: ``SafeNormalize(v) = v * rsqrt(max(FLT_MIN, dot(v, v)))``.

Units: **URP units**.  The diffuse is ``albedo * oneMinusReflectivity * NoL * lightColor *
attenuation`` with no 1/pi, and the specular term ``DirectBRDFSpecular`` is pi times the normalised
GGX * (V*F approximation) BRDF (its D has no 1/pi).  Everything is float64; URP evaluates in
``half`` where ``half`` is real (mobile), float elsewhere.

Array conventions: ``N``, ``V``, ``L`` are ``(n, 3)`` unit world-space vectors pointing *away* from
the surface (``V`` to the eye, ``L`` to the light).  Colours are ``(3,)`` or ``(n, 3)``; scalars
(``attenuation``, ``metallic``, ``smoothness``, ``occlusion``) are ``()`` or ``(n,)``.  Results are
``(n, 3)``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from customlit.reference.sh import pack_unity_sh, sample_sh
from customlit.reference.vec import (
    HALF_MIN,
    HALF_MIN_SQRT,
    FloatArray,
    as_f64,
    dot,
    lerp,
    reflect,
    safe_normalize,
    saturate,
    scalar_column,
)

#: ``kDielectricSpec.rgb``: F0 of a dielectric (4 %).
DIELECTRIC_SPEC = 0.04
#: ``kDielectricSpec.a = 1 - 0.04``: ``oneMinusReflectivity`` of a pure dielectric.
ONE_MINUS_DIELECTRIC_SPEC = 1.0 - DIELECTRIC_SPEC
#: The ``+ 1.00001`` in ``DirectBRDFSpecular``'s GGX denominator (keeps ``d > 0`` at NoH = 1, a2 = 0).
GGX_DENOM_BIAS = 1.00001
#: ``max(0.1, LoH^2)`` floor of the combined visibility * Fresnel approximation.
LOH2_FLOOR = 0.1


@dataclass(frozen=True)
class BRDFData:
    """URP ``BRDFData`` (metallic workflow).  Colour fields ``(n, 3)``, scalar fields ``(n, 1)``."""

    albedo: FloatArray
    diffuse: FloatArray
    specular: FloatArray
    reflectivity: FloatArray
    perceptual_roughness: FloatArray
    roughness: FloatArray
    roughness2: FloatArray
    grazing_term: FloatArray
    normalization_term: FloatArray
    roughness2_minus_one: FloatArray


def one_minus_reflectivity_metallic(metallic: ArrayLike) -> FloatArray:
    """``OneMinusReflectivityMetallic``: ``kDielectricSpec.a - metallic * kDielectricSpec.a``."""
    m = as_f64(metallic)
    return ONE_MINUS_DIELECTRIC_SPEC - m * ONE_MINUS_DIELECTRIC_SPEC


def initialize_brdf_data(base_color: ArrayLike, metallic: ArrayLike, smoothness: ArrayLike) -> BRDFData:
    """``InitializeBRDFData`` (metallic workflow, no alpha premultiply).

    * ``diffuse = albedo * oneMinusReflectivity``; ``specular = lerp(0.04, albedo, metallic)``
    * ``perceptualRoughness = 1 - smoothness``; ``roughness = max(p^2, HALF_MIN_SQRT)``;
      ``roughness2 = max(roughness^2, HALF_MIN)``
    * ``grazingTerm = saturate(smoothness + reflectivity)``; ``normalizationTerm = 4 roughness + 2``
    """
    albedo = np.atleast_2d(as_f64(base_color))
    m = scalar_column(metallic)
    s = scalar_column(smoothness)
    omr = one_minus_reflectivity_metallic(m)
    reflectivity = 1.0 - omr
    diffuse = albedo * omr
    specular = lerp(DIELECTRIC_SPEC, albedo, m)
    perceptual_roughness = 1.0 - s
    roughness = np.maximum(perceptual_roughness * perceptual_roughness, HALF_MIN_SQRT)
    roughness2 = np.maximum(roughness * roughness, HALF_MIN)
    return BRDFData(
        albedo=albedo,
        diffuse=diffuse,
        specular=specular,
        reflectivity=reflectivity,
        perceptual_roughness=perceptual_roughness,
        roughness=roughness,
        roughness2=roughness2,
        grazing_term=saturate(s + reflectivity),
        normalization_term=roughness * 4.0 + 2.0,
        roughness2_minus_one=roughness2 - 1.0,
    )


def direct_brdf_specular(brdf: BRDFData, N: ArrayLike, L: ArrayLike, V: ArrayLike) -> FloatArray:
    """``DirectBRDFSpecular`` (desktop: no ``REAL_IS_HALF`` clamp) -> ``(n, 1)`` scalar term.

    ``H = SafeNormalize(L + V)`` -- for ``L = -V`` this is the zero vector, so ``NoH = LoH = 0`` and
    the term is finite: ``roughness2 / (1.00001^2 * 0.1 * normalizationTerm)``.
    ``d = NoH^2 (a2 - 1) + 1.00001``; ``spec = a2 / (d^2 max(0.1, LoH^2) (4 a + 2))``.
    """
    n = as_f64(N)
    l_ = as_f64(L)
    h = safe_normalize(l_ + as_f64(V))
    noh = saturate(dot(n, h, keepdims=True))
    loh = saturate(dot(l_, h, keepdims=True))
    d = noh * noh * brdf.roughness2_minus_one + GGX_DENOM_BIAS
    return brdf.roughness2 / ((d * d) * np.maximum(LOH2_FLOOR, loh * loh) * brdf.normalization_term)


def lit_direct(
    N: ArrayLike,
    V: ArrayLike,
    L: ArrayLike,
    light_color: ArrayLike,
    attenuation: ArrayLike,
    base_color: ArrayLike,
    metallic: ArrayLike,
    smoothness: ArrayLike,
) -> FloatArray:
    """URP ``LightingPhysicallyBased`` for one light, in URP units -> ``(n, 3)``.

    ``NoL = saturate(dot(N, L))``; ``radiance = lightColor * (attenuation * NoL)``;
    ``result = (diffuse + specular * DirectBRDFSpecular) * radiance``.
    ``attenuation`` is URP's ``distanceAttenuation * shadowAttenuation``.
    """
    brdf = initialize_brdf_data(base_color, metallic, smoothness)
    nol = saturate(dot(N, L, keepdims=True))
    radiance = np.atleast_2d(as_f64(light_color)) * (scalar_column(attenuation) * nol)
    spec = direct_brdf_specular(brdf, N, L, V)
    return (brdf.diffuse + brdf.specular * spec) * radiance


def environment_brdf_specular(brdf: BRDFData, fresnel_term: ArrayLike) -> FloatArray:
    """``EnvironmentBRDFSpecular``: ``1/(roughness2 + 1) * lerp(specular, grazingTerm, fresnelTerm)``."""
    surface_reduction = 1.0 / (brdf.roughness2 + 1.0)
    return surface_reduction * lerp(brdf.specular, brdf.grazing_term, fresnel_term)


EnvRadianceFn = Callable[[FloatArray, FloatArray], ArrayLike]


def lit_indirect(
    N: ArrayLike,
    V: ArrayLike,
    base_color: ArrayLike,
    metallic: ArrayLike,
    smoothness: ArrayLike,
    occlusion: ArrayLike,
    sh_coeffs: dict[str, ArrayLike] | ArrayLike,
    env_radiance_fn: EnvRadianceFn | None = None,
) -> FloatArray:
    """URP ``GlobalIllumination`` (probe path, no lightmap, no clear coat) in URP units -> ``(n, 3)``.

    * ``bakedGI = SampleSH(N)`` from ``sh_coeffs`` (the ``pack_unity_sh`` dict, or ``(9, 3)`` radiance
      coefficients that are packed here);
    * ``reflectVector = reflect(-V, N)``; ``NoV = saturate(dot(N, V))``; ``fresnelTerm = (1 - NoV)^4``;
    * ``indirectSpecular = env_radiance_fn(reflectVector (n,3), perceptualRoughness (n,))`` -- stands
      for ``GlossyEnvironmentReflection`` (the decoded, mip-filtered probe sample); zero when ``None``;
    * ``color = bakedGI * diffuse + indirectSpecular * EnvironmentBRDFSpecular``; returned
      ``color * occlusion``.
    """
    n = np.atleast_2d(as_f64(N))
    v = np.atleast_2d(as_f64(V))
    brdf = initialize_brdf_data(base_color, metallic, smoothness)
    packed = sh_coeffs if isinstance(sh_coeffs, dict) else pack_unity_sh(sh_coeffs)
    baked_gi = sample_sh(n, packed)
    reflect_dir = reflect(-v, n)
    nov = saturate(dot(n, v, keepdims=True))
    fresnel_term = (1.0 - nov) ** 4
    if env_radiance_fn is None:
        indirect_specular = np.zeros_like(baked_gi)
    else:
        pr = np.broadcast_to(brdf.perceptual_roughness[:, 0], (n.shape[0],))
        indirect_specular = np.broadcast_to(as_f64(env_radiance_fn(reflect_dir, pr)), baked_gi.shape)
    color = baked_gi * brdf.diffuse + indirect_specular * environment_brdf_specular(brdf, fresnel_term)
    return color * scalar_column(occlusion)
