"""URP's uniform values as the preview sets them, computed as URP computes them on the CPU: the
shadow fade and cascade layout, the soft-shadow and low-quality filter parameters, light cookies,
reflection probes, the Forward+ light order and tiles, fog and the subtractive shadow colour.

The renderer (``render/preview.py``) uploads them; nothing here draws.
"""

from __future__ import annotations

import math

import numpy as np

from customlit.render.scene import UNITY_REALTIME_SHADOW_COLOR, Fog, Scene, ShadowSettings
from customlit.render.tonemap import srgb_to_linear
from customlit.render.transforms import look_at, perspective
from customlit.render.urp_lights import soft_quality

FORWARD_PLUS_ZBINS = 8


def shadow_fade(distance: float, border: float) -> tuple[float, float]:
    """URP's ``ShadowUtils.GetScaleAndBiasForLinearDistanceFade`` of the squared shadow distance:
    fade = saturate(d^2 * scale + bias) rises from 0 at ``(1 - border) * distance`` to 1 at the
    distance. A border under 1e-4 is URP's "no fade": a step at the distance (scale 1000)."""
    max_sq = distance * distance
    if border < 1e-4:
        return 1000.0, -max_sq * 1000.0
    start_sq = (1.0 - border) ** 2 * max_sq
    scale = 1.0 / (max_sq - start_sq)
    return scale, -start_sq * scale


def cascade_spheres(camera, aspect: float, distance: float,
                    splits: tuple[float, ...]) -> list[tuple[np.ndarray, float]]:
    """Each cascade's culling sphere: the smallest sphere through the corners of its slice of the
    camera frustum, the slices ending at ``split * distance`` (the last at ``distance``) and
    starting where the one before ends (the first at the near plane), as Unity computes them for
    URP's ``ComputeDirectionalShadowMatricesAndCullingPrimitives``."""
    position = np.asarray(camera.position, dtype=np.float64)
    forward = np.asarray(camera.target, dtype=np.float64) - position
    forward /= np.linalg.norm(forward)
    tan_half = math.tan(math.radians(camera.fov) * 0.5)
    k2 = tan_half * tan_half * (1.0 + aspect * aspect)  # squared corner radius per unit depth
    edges = [float(camera.near)] + [r * distance for r in splits] + [float(distance)]
    out = []
    for near, far in zip(edges[:-1], edges[1:], strict=False):
        # On the axis, equally far from the near and the far corners; at the far plane's centre
        # when that point lies beyond it (a slice wider than deep).
        z = min(0.5 * (far + near) * (1.0 + k2), far)
        radius = max(math.sqrt((z - near) ** 2 + near * near * k2), math.sqrt((far - z) ** 2 + far * far * k2))
        out.append((position + forward * z, radius))
    return out


def cascade_atlas(resolution: int, count: int) -> tuple[int, tuple[int, int], list[tuple[int, int]]]:
    """URP's main-light atlas for ``count`` cascades: the tile size (``GetMaxTileResolutionInAtlas``:
    halved until the tiles fit), the atlas size (half height for 2 cascades) and each tile's
    texel offset (cascade i at column i % 2, row i // 2)."""
    width, height = resolution, resolution // 2 if count == 2 else resolution
    tile = min(width, height)
    while (width // tile) * (height // tile) < count:
        tile //= 2
    return tile, (width, height), [((i % 2) * tile, (i // 2) * tile) for i in range(count)]


def soft_shadow_param(light) -> float:
    """``shadowParams.y`` of a shadowed light: its quality + 1 when soft, 0 when hard
    (URP's ``ShadowUtils.SoftShadowQualityToShaderProperty``)."""
    return soft_quality(light.shadow) if light.shadows == "soft" else 0.0


def low_quality_offsets(width: int, height: int) -> tuple[tuple[float, ...], tuple[float, ...]]:
    """``_MainLightShadowOffset0/1`` (and the additional lights' pair): the low-quality filter's
    four taps, half a texel of the map diagonally off the centre, as URP sets them."""
    hw, hh = 0.5 / width, 0.5 / height
    return (-hw, -hh, hw, -hh), (-hw, hh, hw, hh)


def additional_shadow_fade(scene: Scene) -> tuple[float, float]:
    """``_AdditionalShadowFadeParams.xy``: URP fades additional-light shadows with the main
    light's parameters (one shadow distance and border per URP asset), so the main light's
    ``distance`` and ``fade_border`` apply; a scene without a main light fades them over the
    largest ``distance`` among its lights."""
    main = scene.main_light
    if main is not None:
        distance = main.shadow.distance
    else:
        distance = max((lt.shadow.distance for lt in scene.additional_lights), default=ShadowSettings().distance)
    return shadow_fade(distance, fade_border(scene))


def fade_border(scene: Scene) -> float:
    """The shadow fade band, the main light's setting (URP has one per asset); URP's default
    without a main light."""
    main = scene.main_light
    return main.shadow.fade_border if main is not None else ShadowSettings().fade_border


#: URP's cookie texture formats (URP_LIGHT_COOKIE_FORMAT_*) and Unity's LightType values.
COOKIE_FORMATS = {"rgb": 0, "alpha": 1, "red": 2}


UNITY_LIGHT_TYPES = {"spot": 0, "directional": 1, "point": 2}


COOKIE_SLOT = 128  # texels per side of a cookie in the additional lights' atlas


def load_cookie(path, size: int | None = None) -> np.ndarray:
    """A cookie image as linear RGBA float32, row 0 at the bottom (v = 0), optionally resized."""
    from PIL import Image

    with Image.open(path) as im:
        im = im.convert("RGBA")
        if size is not None and im.size != (size, size):
            im = im.resize((size, size), Image.BILINEAR)
        img = np.asarray(im, dtype=np.float32) / 255.0
    return np.ascontiguousarray(img[::-1])


def _light_view(eye: np.ndarray, direction: np.ndarray) -> np.ndarray:
    """World -> the light's space (looking along ``direction``, +Y up unless parallel)."""
    d = np.asarray(direction, dtype=np.float64)
    up = np.array([0.0, 1.0, 0.0]) if abs(d[1]) < 0.99 else np.array([0.0, 0.0, 1.0])
    return look_at(eye, eye + d, up)


def cookie_world_to_light(light) -> np.ndarray:
    """URP's cookie matrix for ``light``: for a directional light an orthographic box mapping
    the cookie's ``size`` (metres, centred on the world origin) to [-1, 1]; for a spot light its
    cone's perspective; for a point light the translation to the light."""
    if light.type == "point":
        m = np.eye(4)
        m[:3, 3] = -np.asarray(light.position, dtype=np.float64)
        return m
    if light.type == "spot":
        p = np.asarray(light.position, dtype=np.float64)
        return perspective(light.spot_angle, 1.0, 0.05, light.range) @ _light_view(p, light.direction)
    size = light.cookie.size if light.cookie is not None else (10.0, 10.0)
    return np.diag([2.0 / size[0], 2.0 / size[1], 1.0, 1.0]) @ _light_view(np.zeros(3), light.direction)


#: The sky as probe 0 when the scene has none: a box no position leaves (weight 1 everywhere).
SKY_PROBE_EXTENT = 1.0e5


def reflection_probe_uniforms(scene: Scene) -> dict[str, tuple[float, ...]]:
    """``unity_SpecCube0/1_*`` and ``_GlossyEnvironmentCubeMap_HDR`` as Unity sets them for the
    (at most two) probes of a renderer: BoxMin/BoxMax the world-space box with the blend
    distance in BoxMax.w, ProbePosition.w 1 for box projection, HDR.x the probe's intensity,
    and unity_SpecCube1_BoxMin.w the sign of importance 0 minus importance 1. Without probes
    the sky is probe 0 (a box covering everything, no box projection) and probe 1 is empty."""
    probes = scene.reflection_probes.probes if scene.reflection_probes is not None else ()
    sky = ((-SKY_PROBE_EXTENT,) * 3, (SKY_PROBE_EXTENT,) * 3, 1.0, (0.0, 0.0, 0.0, 0.0), 1.0)
    empty = ((0.0,) * 3, (0.0,) * 3, 1.0, (0.0, 0.0, 0.0, 0.0), 1.0)
    slots = [(tuple(map(float, p.box_min)), tuple(map(float, p.box_max)), float(p.blend_distance),
              (*map(float, p.position), 1.0 if p.box_projection else 0.0), float(p.intensity)) for p in probes]
    slots += [sky, empty][len(slots):]
    importance = float(np.sign(probes[0].importance - probes[1].importance)) if len(probes) == 2 else 0.0
    out: dict[str, tuple[float, ...]] = {}
    for i, (lo, hi, blend, position, intensity) in enumerate(slots):
        out[f"unity_SpecCube{i}_BoxMin"] = (*lo, importance if i == 1 else 0.0)
        out[f"unity_SpecCube{i}_BoxMax"] = (*hi, blend)
        out[f"unity_SpecCube{i}_ProbePosition"] = position
        out[f"unity_SpecCube{i}_HDR"] = (intensity, 1.0, 1.0, 1.0)
    out["_GlossyEnvironmentCubeMap_HDR"] = (1.0, 1.0, 1.0, 1.0)
    return out


def additional_light_order(lights: list, clustered: bool) -> list[int]:
    """The order the additional lights are uploaded in (indices into ``lights``): the scene's
    for per-object Forward; directional lights first under Forward+, where URP keeps them out of
    the clusters and loops over the first URP_FP_DIRECTIONAL_LIGHTS_COUNT of them directly."""
    indices = list(range(len(lights)))
    if not clustered:
        return indices
    return [i for i in indices if lights[i].type == "directional"] + \
        [i for i in indices if lights[i].type != "directional"]


def forward_plus_uniforms(lights: list, size: tuple[int, int], camera) -> dict[str, object]:
    """URP's Forward+ cluster data (``_FPParams0..2``, ``urp_ZBins``, ``urp_Tiles``) for the
    preview: square tiles of 32 px or more (at most 16 per axis, one mask word per tile) and
    FORWARD_PLUS_ZBINS logarithmic depth bins between the camera's near and far planes, as
    URP's ForwardLights lays them out. Every local light is put in every tile and zbin: the
    preview draws few lights, so culling them per cluster would change nothing but speed."""
    local = [lt for lt in lights if lt.type != "directional"]
    n_dir, n_local = len(lights) - len(local), len(local)
    w, h = size
    tile = 32
    while math.ceil(w / tile) > 16 or math.ceil(h / tile) > 16:
        tile *= 2
    tiles_x, tiles_y = math.ceil(w / tile), math.ceil(h / tile)
    log_near, log_far = math.log2(camera.near), math.log2(camera.far)
    zbin_scale = FORWARD_PLUS_ZBINS / (log_far - log_near)
    mask = (1 << n_local) - 1
    empty = 0xFFFF  # first entity 0xFFFF > last entity 0: nothing
    light_header = ((n_local - 1) << 16) if n_local else empty
    zbins = np.zeros(256, dtype=np.uint32)
    for b in range(FORWARD_PLUS_ZBINS + 1):  # one more: a fragment exactly at the far plane
        zbins[b * 3: b * 3 + 3] = (light_header, empty, mask)
    tiles = np.zeros(256, dtype=np.uint32)
    tiles[: tiles_x * tiles_y] = mask
    return {
        "_FPParams0": (zbin_scale, -log_near * zbin_scale, float(n_local), float(n_dir)),
        "_FPParams1": (w / tile, h / tile, float(tiles_x), 1.0),
        "_FPParams2": (float(FORWARD_PLUS_ZBINS), float(tiles_x * tiles_y), 0.0, 0.0),
        "URP_FP_DIRECTIONAL_LIGHTS_COUNT": n_dir,
        "urp_ZBins": zbins.reshape(64, 4), "urp_Tiles": tiles.reshape(64, 4),
    }


def fog_params(fog: Fog) -> tuple[float, float, float, float]:
    """``unity_FogParams`` as Unity sets it whatever the mode: (density / sqrt(ln 2),
    density / ln 2, -1 / (end - start), end / (end - start)). URP reads x for exp *and* exp2
    (``ComputeFogFactorZ0ToFar``), so its exp fog is exp2(-x z), not the built-in pipeline's
    exp2(-y z); the scene's other mode's values are the Fog defaults."""
    inv = 1.0 / max(fog.end - fog.start, 1e-4)
    d = fog.density
    return (d / math.sqrt(math.log(2.0)), d / math.log(2.0), -inv, fog.end * inv)


def subtractive_shadow_color(scene: Scene) -> tuple[float, float, float, float]:
    """URP's ``_SubtractiveShadowColor``: the scene's realtime shadow colour (sRGB, Unity's
    default without a lightmap section) converted to linear, as
    ``CoreUtils.ConvertSRGBToActiveColorSpace`` does in a linear-space project."""
    srgb = scene.lightmap.realtime_shadow_color if scene.lightmap is not None else UNITY_REALTIME_SHADOW_COLOR
    linear = srgb_to_linear(np.asarray(srgb, dtype=np.float64))
    return (float(linear[0]), float(linear[1]), float(linear[2]), 1.0)
