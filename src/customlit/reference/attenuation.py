"""URP punctual-light attenuation: ``DistanceAttenuation``, ``AngleAttenuation`` and the C# packing of
``_AdditionalLightsAttenuation``.

Sources (Unity-Technologies/Graphics master, URP 17; read and restated, no code copied):

* ``ShaderLibrary/RealtimeLights.hlsl``: ``DistanceAttenuation(distanceSqr, distanceAttenuation)``
  = ``rcp(distanceSqr) * smoothFactor`` with ``factor = distanceSqr * distanceAttenuation.x``,
  ``smoothFactor = saturate(1 - factor^2)^2`` (the Unity lightmapper's falloff, "HINT_NICE_QUALITY").
  Since URP 12 this is the only form on every platform; URP <= 11 used a linear fade from 80 % of
  the range (``saturate(distanceSqr * x + y)``) when ``SHADER_HINT_NICE_QUALITY`` was off (mobile).
  ``DistanceAttenuation`` itself has **no** ``max(d2, 0.0001)``: the guard is in
  ``GetAdditionalPerObjectLight``, ``distanceSqr = max(dot(lightVector, lightVector), HALF_MIN)``.
  ``AngleAttenuation = saturate(dot(spotDir, L) * z + w)^2``.
* ``Runtime/UniversalRenderPipelineCore.cs``: ``GetLightAttenuationAndSpotDirection``,
  ``GetPunctualLightDistanceAttenuation``, ``GetSpotAngleAttenuation``, ``GetSpotDirection`` and
  ``k_DefaultLightAttenuation = (0, 1, 0, 1)`` (directional: both factors 1).

The result is URP's ``Light.distanceAttenuation`` (no shadow), a unitless factor on ``lightColor``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from customlit.reference.vec import HALF_MIN, FloatArray, as_f64, dot, saturate

#: ``k_DefaultLightAttenuation``: x = 0 (no range falloff), y = 1, z = 0, w = 1 (angle term 1).
DEFAULT_LIGHT_ATTENUATION = np.array([0.0, 1.0, 0.0, 1.0])
#: ``k_DefaultLightSpotDirection``.
DEFAULT_SPOT_DIRECTION = np.array([0.0, 0.0, 1.0, 0.0])
#: Fade start of URP's legacy linear falloff (80 % of the range, squared); only used to fill the
#: (now unused) ``y`` component exactly as URP does.
LEGACY_FADE_START_FRACTION = 0.8
#: ``Mathf.Max(0.0001f, lightRangeSqr)`` in ``GetPunctualLightDistanceAttenuation``.
MIN_RANGE_SQR = 0.0001
#: ``Mathf.Max(0.001f, cosInner - cosOuter)`` in ``GetSpotAngleAttenuation``.
MIN_ANGLE_RANGE = 0.001
#: Inner cone of a spot light with no ``innerSpotAngle`` (particle lights):
#: ``2 atan(tan(outer/2) * (64 - 18) / 64)``.
DEFAULT_INNER_TAN_RATIO = (64.0 - 18.0) / 64.0


def distance_attenuation(
    distance_sqr: ArrayLike, distance_and_spot_attenuation: ArrayLike, clamp_half_min: bool = True
) -> FloatArray:
    """URP ``DistanceAttenuation`` -> ``(n,)``.

    ``distance_sqr``: ``()`` or ``(n,)`` squared distance to the light.
    ``distance_and_spot_attenuation``: the packed ``(4,)``/``(n, 4)`` (or ``(2,)``/``(n, 2)``) vector;
    only ``.x = 1 / range^2`` is used.  With ``clamp_half_min`` (default) ``distance_sqr`` is first
    floored at ``HALF_MIN`` as ``GetAdditionalPerObjectLight`` does before calling it, so ``d = 0``
    gives the finite ``1 / HALF_MIN = 16384``.
    """
    d2 = as_f64(distance_sqr)
    if clamp_half_min:
        d2 = np.maximum(d2, HALF_MIN)
    x = as_f64(distance_and_spot_attenuation)[..., 0]
    with np.errstate(divide="ignore"):
        light_atten = 1.0 / d2
    factor = d2 * x
    smooth = saturate(1.0 - factor * factor)
    return light_atten * smooth * smooth


def angle_attenuation(
    spot_direction: ArrayLike, light_direction: ArrayLike, spot_attenuation: ArrayLike
) -> FloatArray:
    """URP ``AngleAttenuation`` -> ``(n,)``.

    ``spot_direction``: ``(3,)``/``(n, 3)`` -- URP's ``_AdditionalLightsSpotDir.xyz``, i.e. *minus* the
    light's forward axis (``GetSpotDirection``), so it points from the light's target back toward the
    light.  ``light_direction``: ``(n, 3)`` unit vector from the surface to the light (``L``).
    ``spot_attenuation``: ``(2,)``/``(n, 2)`` = ``(invAngleRange, -cosOuter * invAngleRange)`` (the
    packed ``.zw``; a 4-vector is accepted and its ``zw`` used).
    """
    sa = as_f64(spot_attenuation)
    if sa.shape[-1] == 4:
        sa = sa[..., 2:4]
    sdotl = dot(as_f64(spot_direction)[..., :3], light_direction)
    atten = saturate(sdotl * sa[..., 0] + sa[..., 1])
    return atten * atten


def light_params(
    light_range: float | None = None,
    spot_angle: float | None = None,
    inner_spot_angle: float | None = None,
    light_type: str | None = None,
) -> FloatArray:
    """Packed ``_AdditionalLightsAttenuation`` float4, as ``GetLightAttenuationAndSpotDirection``.

    ``light_type`` is ``"directional"``, ``"point"`` or ``"spot"`` (default: ``"spot"`` when
    ``spot_angle`` is given, else ``"point"``, else ``"directional"`` when no range either).
    ``spot_angle`` / ``inner_spot_angle`` are Unity's *full* cone angles in degrees.

    * x = ``1 / max(0.0001, range^2)``;
      y = ``-range^2 / (0.64 range^2 - range^2)`` (= 1/0.36; the legacy mobile fade term, no longer
      read by the shader, filled as URP does);
    * z = ``invAngleRange = 1 / max(0.001, cosInner - cosOuter)``; w = ``-cosOuter * invAngleRange``
      with ``cosOuter = cos(spot_angle/2)`` and ``cosInner = cos(inner/2)`` (or, with no inner angle,
      ``cos(atan(tan(spot_angle/2) * 46/64))``).

    Directional lights (and the unused parts of point lights) keep ``(0, 1, 0, 1)``.
    """
    if light_type is None:
        light_type = (
            "spot" if spot_angle is not None else ("point" if light_range is not None else "directional")
        )
    out = DEFAULT_LIGHT_ATTENUATION.copy()
    if light_type == "directional":
        return out
    if light_type not in ("point", "spot"):
        raise ValueError(f"unknown light_type {light_type!r}")
    if light_range is None:
        raise ValueError("point and spot lights need light_range")
    range_sqr = float(light_range) ** 2
    fade_start_sqr = LEGACY_FADE_START_FRACTION**2 * range_sqr
    fade_range_sqr = fade_start_sqr - range_sqr
    out[0] = 1.0 / max(MIN_RANGE_SQR, range_sqr)
    out[1] = -range_sqr / fade_range_sqr if fade_range_sqr != 0.0 else out[1]
    if light_type == "spot":
        if spot_angle is None:
            raise ValueError("spot lights need spot_angle")
        half_outer = np.radians(float(spot_angle)) * 0.5
        cos_outer = float(np.cos(half_outer))
        if inner_spot_angle is not None:
            cos_inner = float(np.cos(np.radians(float(inner_spot_angle)) * 0.5))
        else:
            cos_inner = float(np.cos(2.0 * np.arctan(np.tan(half_outer) * DEFAULT_INNER_TAN_RATIO) * 0.5))
        inv_angle_range = 1.0 / max(MIN_ANGLE_RANGE, cos_inner - cos_outer)
        out[2] = inv_angle_range
        out[3] = -cos_outer * inv_angle_range
    return out


def spot_direction_from_forward(forward: ArrayLike) -> FloatArray:
    """``GetSpotDirection``: ``-localToWorld.GetColumn(2)``, i.e. minus the light's forward axis."""
    return -as_f64(forward)


def additional_light(
    position_ws: ArrayLike,
    light_position: ArrayLike,
    attenuation_params: ArrayLike,
    spot_direction: ArrayLike = DEFAULT_SPOT_DIRECTION[:3],
) -> tuple[FloatArray, FloatArray]:
    """``GetAdditionalPerObjectLight`` (direction and ``distanceAttenuation``; no shadow, cookie).

    ``position_ws``: ``(n, 3)``.  ``light_position``: float4 ``_AdditionalLightsPosition`` -- xyz the
    position and ``w = 1`` for punctual lights, or xyz the direction *to* the light and ``w = 0`` for
    directional ones.  Returns ``(L (n, 3), distanceAttenuation (n,))``.
    """
    lp = as_f64(light_position)
    p = np.atleast_2d(as_f64(position_ws))
    light_vector = lp[:3] - p * lp[3]
    distance_sqr = np.maximum(dot(light_vector, light_vector), HALF_MIN)
    light_dir = light_vector / np.sqrt(distance_sqr)[:, None]
    atten = distance_attenuation(distance_sqr, attenuation_params, clamp_half_min=False)
    atten = atten * angle_attenuation(spot_direction, light_dir, attenuation_params)
    return light_dir, atten
