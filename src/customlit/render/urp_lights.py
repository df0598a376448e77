"""URP's light math: the values URP's C# computes from a light and its shadow settings for the shader.

Plain functions of the scene's records (:mod:`customlit.render.scene`), which hold data and the
geometry derived from it; each function's docstring names the URP function it follows.
"""

from __future__ import annotations

import math

from customlit.render.scene import SOFT_QUALITIES, Light, ShadowSettings


def soft_quality(settings: ShadowSettings) -> float:
    """``shadowParams.y`` of a soft shadow: URP's ``SoftShadowQuality`` (low 1, medium 2,
    high 3) -- the quality's index + 1, so that 0 stays "hard"."""
    return float(SOFT_QUALITIES.index(settings.soft_quality) + 1)


def shadow_bias(settings: ShadowSettings, frustum_size: float, soft: bool,
                light_type: str = "directional") -> tuple[float, float]:
    """URP's ``ShadowUtils.GetShadowBias``: ``(depth, normal)`` world-space caster offsets.

    ``frustum_size`` is the shadow frustum width: ``2 / proj.m00`` for a directional light,
    ``tan(spot_angle / 2) * range`` for a spot light. Both biases are ``-bias * texel`` with
    ``texel = frustum_size / resolution``, scaled by the soft-shadow kernel radius (1.5 / 2.5 /
    3.5 for low / medium / high) for soft shadows; point lights get no normal bias.
    """
    texel = frustum_size / settings.resolution
    depth = -settings.bias[0] * texel
    normal = 0.0 if light_type == "point" else -settings.bias[1] * texel
    if soft:
        kernel = {"low": 1.5, "medium": 2.5, "high": 3.5}[settings.soft_quality]
        depth *= kernel
        normal *= kernel
    return depth, normal


def attenuation(light: Light) -> tuple[float, float, float, float]:
    """URP's ``_AdditionalLightsAttenuation`` vector for ``light``.

    ``x = 1 / range^2`` and ``y = -range^2 / (0.64 range^2 - range^2)`` drive the smooth distance
    fade (``LightUtils.GetPunctualLightDistanceAttenuation``); ``z = 1 / max(cos(inner/2) -
    cos(outer/2), 0.001)`` and ``w = -cos(outer/2) * z`` the spot cone
    (``GetSpotAngleAttenuation``). A directional light gets ``(0, 1, 0, 1)`` (no falloff).
    """
    if light.type == "directional":
        return (0.0, 1.0, 0.0, 1.0)
    r2 = light.range * light.range
    fade = 0.8 * 0.8 * r2 - r2
    x, y = 1.0 / max(1e-4, r2), -r2 / fade
    if light.type == "point":
        return (x, y, 0.0, 1.0)
    cos_outer = math.cos(math.radians(light.spot_angle) * 0.5)
    cos_inner = math.cos(math.radians(light.inner_spot_angle) * 0.5)
    inv = 1.0 / max(0.001, cos_inner - cos_outer)
    return (x, y, inv, -cos_outer * inv)


def default_inner_spot_angle(spot_angle: float) -> float:
    """Unity's inner angle when none is set: ``2 atan(tan(outer / 2) * 46 / 64)`` (degrees)."""
    return math.degrees(2.0 * math.atan(math.tan(math.radians(spot_angle) * 0.5) * (64.0 - 18.0) / 64.0))
