"""The scene format: what a preview renders, and the scene profile the compiler specialises for.

A scene (``scenes/*.yaml``) names procedural meshes, a camera, lights with URP shadow settings,
ambient light, an environment, an optional lightmap and fog, and how the image is tone mapped.
:meth:`Scene.features` turns it into the URP keywords it implies, so the compiler keeps only the
shader variants that scene needs.

Every value is validated where it is read (:mod:`customlit.render.scene_yaml`, the reader); a bad
scene raises :class:`CustomLitError` at the ``file:line:col`` of the offending key or value, saying
what is wrong and what would be right.

Format (``customlit_scene: 1``; every key except ``customlit_scene`` and ``mesh`` is optional)::

    customlit_scene: 1
    mesh: {type: sphere, radius: 1.0}      # or a list of such objects
    ground: {type: plane, size: 12, translate: [0, -1, 0], albedo: [0.5, 0.5, 0.5]}
    camera: {position: [0, 0, 3.2], target: [0, 0, 0], up: [0, 1, 0], fov: 35, near: 0.05, far: 50}
    lights:
      - {type: directional, color: [1, 0.96, 0.9], intensity: 3, direction: [-0.4, -0.8, -0.45],
         shadows: soft, shadow: {resolution: 2048, depth_bits: 24, bias: [1, 1], distance: 10,
                                 soft_quality: medium, cascades: 1, fade_border: 0.2}}
                                 # cascade_splits, screen_space: docs/scenes.md, Shadows
      - {type: point, position: [1, 1, 1], range: 6, intensity: 2}
      - {type: spot, position: [0, 2, 2], direction: [0, -1, -1], spot_angle: 40, inner_spot_angle: 25}
    ambient: {sh: environment}             # or {sky, equator, ground} | {color} | {sh: [9 x [r,g,b]]}
    environment: {type: procedural, sky_top: [..], sky_horizon: [..], ground: [..], sun_size: 2,
                  sun_intensity: 20}       # or {type: equirect, path: sky.png, rotation: 0}
    lightmap: {type: procedural, shadowmask: true}
    fog: {mode: linear, color: [..], start: 5, end: 30}
    tonemap: aces                          # aces | neutral | none
    exposure: 1.0
    background: environment                # or [r, g, b]
    player: {platforms: [Android], instancing: true, dots: false, forward_plus: false, fog: [linear]}
                                           # build --scene only: targets/player.py

Each dataclass below documents its keys: meaning, default and range; docs/scenes.md is the
reference (every key with its default and unit, and the keys this sketch leaves out:
``rendering_path``, ``reflection_probes``, ``ssao``, light ``cookie``, lightmap direction and
realtime shadow colour).

Coordinates are right-handed, +Y up, metres (a Unity scene is the mirror image in Z). Light
``direction`` is the direction the light *travels* (Unity's ``transform.forward``); URP's
``Light.direction`` (toward the light) is :attr:`Light.to_light`.

**Main light.** URP uses ``RenderSettings.sun`` or else the brightest directional light; here the
main light is simply the *first* directional light in ``lights`` (set the sun to it in Unity to
match). Every other light, including further directional lights, is an additional light.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from customlit.errors import SourcePos
from customlit.render import environment as env
from customlit.render import meshes
from customlit.render.mesh_files import load_mesh_file
from customlit.render.transforms import look_at, perspective
from customlit.targets.player import Player

SCENE_VERSION = 1
LIGHT_TYPES = ("directional", "point", "spot")
SHADOW_MODES = ("off", "hard", "soft")
SOFT_QUALITIES = ("low", "medium", "high")
#: The URP asset's default cascade splits (fractions of the shadow distance where each cascade
#: but the last ends), by cascade count.
CASCADE_SPLITS: dict[int, tuple[float, ...]] = {1: (), 2: (0.25,), 3: (0.1, 0.3), 4: (0.067, 0.2, 0.467)}
DEPTH_BITS = (16, 24, 32)
TONEMAPS = ("aces", "neutral", "none")
FOG_MODES = ("linear", "exp", "exp2")
ENVIRONMENT_TYPES = ("procedural", "equirect")
LIGHTMAP_TYPES = ("procedural", "image")
RENDERING_PATHS = ("forward", "forward_plus")
#: Unity's default Realtime Shadow Color (Lighting window, Subtractive mode), sRGB.
UNITY_REALTIME_SHADOW_COLOR = (0.42, 0.478, 0.627)
#: URP Forward's per-object additional light limit; the preview runtime has as many slots.
MAX_ADDITIONAL_LIGHTS = 8

_VEC3 = tuple[float, float, float]

# --------------------------------------------------------------------------------------------------
# Data model
# --------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class SceneObject:
    """One procedural mesh placed in the world. ``matrix`` = ``T @ R @ S`` from ``translate``,
    ``rotate`` (Unity Euler degrees, Z then X then Y) and ``scale``."""

    type: str
    params: dict[str, Any]
    matrix: np.ndarray
    name: str = ""
    albedo: _VEC3 = (0.5, 0.5, 0.5)  # used for the ground, which the preview shades as plain lit
    pos: SourcePos | None = None

    def build(self) -> meshes.Mesh:
        """Generate the mesh (deterministic) and move it into world space."""
        mesh = load_mesh_file(self.params["path"]) if self.type == "file" else meshes.MESHES[self.type](**self.params)
        if not np.allclose(self.matrix, np.eye(4)):
            mesh = meshes.transform(mesh, self.matrix)
        if self.name:
            mesh.name = self.name
        return mesh


@dataclass(frozen=True)
class Camera:
    """A perspective camera. ``fov`` is the vertical field of view in degrees."""

    position: _VEC3 = (0.0, 0.0, 3.2)
    target: _VEC3 = (0.0, 0.0, 0.0)
    up: _VEC3 = (0.0, 1.0, 0.0)
    fov: float = 35.0
    near: float = 0.05
    far: float = 50.0

    def view_matrix(self) -> np.ndarray:
        """World -> view (OpenGL: camera looks down -Z, +Y up), 4x4 float64, column vectors."""
        return look_at(self.position, self.target, self.up)

    def projection_matrix(self, aspect: float) -> np.ndarray:
        """OpenGL perspective (clip z in [-1, 1]) for ``aspect = width / height``."""
        return perspective(self.fov, aspect, self.near, self.far)


@dataclass(frozen=True)
class ShadowSettings:
    """Per-light shadow settings, as on a Unity Light / URP asset.

    ``bias`` is the light's (Depth Bias, Normal Bias) pair in URP's units -- multiples of the
    shadow-map texel size in world space; :func:`customlit.render.urp_lights.shadow_bias` turns it into
    ``_ShadowBias``.
    ``distance`` is the shadow distance (metres from the camera), ``cascades`` applies to the
    main light only, ``near_plane`` to point and spot lights only.
    """

    resolution: int = 2048
    depth_bits: int = 24
    bias: tuple[float, float] = (1.0, 1.0)
    distance: float = 10.0
    strength: float = 1.0
    near_plane: float = 0.1
    cascades: int = 1
    soft_quality: str = "medium"
    #: Where each cascade but the last ends, as fractions of ``distance`` (URP's Split 1..3);
    #: None: URP's defaults for the count (:data:`CASCADE_SPLITS`).
    cascade_splits: tuple[float, ...] | None = None
    #: URP's Screen Space Shadows renderer feature (main light): opaque surfaces read the main
    #: light's shadow from a texture resolved at the opaque depth (``_MAIN_LIGHT_SHADOWS_SCREEN``).
    screen_space: bool = False
    #: The URP asset's "Last Border": the fraction of the shadow distance over which shadows
    #: fade out (URP's default 0.2; the additional lights fade with the main light's).
    fade_border: float = 0.2

    @property
    def splits(self) -> tuple[float, ...]:
        """The cascade split ratios in use (the scene's or URP's defaults)."""
        return CASCADE_SPLITS[self.cascades] if self.cascade_splits is None else self.cascade_splits


@dataclass(frozen=True)
class Cookie:
    """A light cookie (``_LIGHT_COOKIES``): an image read as linear data, of which ``channels``
    (``rgb``, ``alpha`` or ``red``, URP's cookie formats) modulate the light's colour. A
    directional light's cookie tiles the plane across the light every ``size`` metres (Unity's
    cookie size), centred on the world origin; a spot light's covers its cone; a point light's
    is the octahedral map of directions from the light (what URP bakes a cube cookie into)."""

    path: Path
    size: tuple[float, float] = (10.0, 10.0)
    channels: str = "rgb"
    pos: SourcePos | None = None


@dataclass(frozen=True)
class Light:
    """A light. ``direction`` (directional, spot) is unit length and points where the light travels.

    ``spot_angle`` / ``inner_spot_angle`` are full cone angles in degrees, as Unity's. ``range`` is
    where URP's smooth distance fade reaches zero (point, spot).
    """

    type: str
    color: _VEC3 = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    direction: _VEC3 | None = None
    position: _VEC3 | None = None
    range: float = 10.0
    spot_angle: float = 30.0
    inner_spot_angle: float = 0.0
    shadows: str = "off"
    shadow: ShadowSettings = field(default_factory=ShadowSettings)
    pos: SourcePos | None = None
    cookie: Cookie | None = None

    @property
    def radiance(self) -> np.ndarray:
        """``color * intensity`` (URP's ``_MainLightColor`` / ``_AdditionalLightsColor`` rgb)."""
        return np.asarray(self.color, dtype=np.float64) * self.intensity

    @property
    def to_light(self) -> np.ndarray | None:
        """Unit vector toward the light for directional lights (URP ``Light.direction``)."""
        return None if self.direction is None else -np.asarray(self.direction, dtype=np.float64)

    @property
    def casts_shadows(self) -> bool:
        return self.shadows != "off"


@dataclass(frozen=True)
class Ambient:
    """Ambient (SH) light. ``mode``: ``environment`` (project the environment), ``gradient``
    (Unity's trilight: sky / equator / ground), ``color`` (flat) or ``coefficients`` (9 RGB
    radiance coefficients in :mod:`customlit.reference.sh` order)."""

    mode: str = "environment"
    sky: _VEC3 = (0.40, 0.48, 0.60)
    equator: _VEC3 = (0.30, 0.30, 0.30)
    ground: _VEC3 = (0.12, 0.11, 0.10)
    color: _VEC3 = (0.3, 0.3, 0.3)
    coefficients: tuple[_VEC3, ...] | None = None
    intensity: float = 1.0


@dataclass(frozen=True)
class Environment:
    """The sky: ``procedural`` (:class:`customlit.render.environment.ProceduralSky`) or ``equirect``
    (an image, ``path`` resolved against the scene's folder). ``sun_direction`` is the direction
    sunlight travels, as for lights; by default the main light's (so the disc sits where the
    shadows say it is), ``sun_color`` likewise."""

    type: str = "procedural"
    sky_top: _VEC3 = (0.16, 0.30, 0.62)
    sky_horizon: _VEC3 = (0.60, 0.64, 0.70)
    ground: _VEC3 = (0.20, 0.18, 0.16)
    sun_size: float = 2.0
    sun_intensity: float = 20.0
    sun_direction: _VEC3 = (-0.38, -0.76, -0.43)
    sun_color: _VEC3 = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    path: Path | None = None
    rotation: float = 0.0

    def model(self) -> env.ProceduralSky | env.EquirectMap:
        """The radiance model (an object with ``radiance(dirs)``); loads the image for ``equirect``."""
        if self.type == "equirect":
            assert self.path is not None
            return env.load_equirect(self.path, self.intensity, self.rotation)
        to_sun = tuple(-c for c in self.sun_direction)
        return env.ProceduralSky(self.sky_top, self.sky_horizon, self.ground, to_sun,  # type: ignore[arg-type]
                                 self.sun_color, self.sun_size, self.sun_intensity, self.intensity)


@dataclass(frozen=True)
class Lightmap:
    """Baked lighting on UV1. ``procedural`` is generated by the preview at ``resolution``;
    ``image`` reads ``path`` (and ``shadowmask_path``). ``shadowmask`` -> ``SHADOWS_SHADOWMASK``,
    ``shadow_mixing`` -> ``LIGHTMAP_SHADOW_MIXING`` (URP sets it for Subtractive mixed lighting and
    for the Shadowmask -- not Distance Shadowmask -- quality mode), ``directional`` ->
    ``DIRLIGHTMAP_COMBINED`` (its direction texture, ``unity_LightmapInd``: ``direction_path``, or
    generated with the procedural lightmap). ``realtime_shadow_color`` is Unity's Lighting
    setting for Subtractive mode (sRGB, as the colour picker shows it; URP converts it to linear
    for ``_SubtractiveShadowColor``)."""

    type: str = "procedural"
    path: Path | None = None
    shadowmask_path: Path | None = None
    resolution: int = 256
    intensity: float = 1.0
    shadowmask: bool = False
    shadow_mixing: bool = False
    directional: bool = False
    direction_path: Path | None = None
    realtime_shadow_color: _VEC3 = UNITY_REALTIME_SHADOW_COLOR


@dataclass(frozen=True)
class ReflectionProbe:
    """A Unity Reflection Probe that captured the scene's environment: ``position`` is where it
    captured (its transform), the box is ``box_size`` around ``position + box_offset`` (metres),
    ``blend_distance`` (metres inside the box) fades it in, ``importance`` ranks it against the
    other probe, ``box_projection`` is the probe's Box Projection toggle, and ``intensity`` and
    ``tint`` scale what it captured (the tint stands in for a different room's capture)."""

    position: _VEC3 = (0.0, 0.0, 0.0)
    box_size: _VEC3 = (10.0, 10.0, 10.0)
    box_offset: _VEC3 = (0.0, 0.0, 0.0)
    blend_distance: float = 1.0
    importance: int = 1
    box_projection: bool = False
    intensity: float = 1.0
    tint: _VEC3 = (1.0, 1.0, 1.0)
    pos: SourcePos | None = None

    @property
    def box_min(self) -> np.ndarray:
        return np.add(self.position, self.box_offset) - np.asarray(self.box_size) / 2.0

    @property
    def box_max(self) -> np.ndarray:
        return np.add(self.position, self.box_offset) + np.asarray(self.box_size) / 2.0


@dataclass(frozen=True)
class ReflectionProbes:
    """The URP asset's Probe Blending (``_REFLECTION_PROBE_BLENDING``) and Box Projection
    (``_REFLECTION_PROBE_BOX_PROJECTION``) settings and the (at most two) probes URP hands a
    renderer: probe 0 is the first listed, probe 1 the second."""

    blending: bool = False
    box_projection: bool = False
    probes: tuple[ReflectionProbe, ...] = ()


@dataclass(frozen=True)
class SSAO:
    """URP's Screen Space Ambient Occlusion renderer feature (``_SCREEN_SPACE_OCCLUSION``).
    ``intensity`` and ``direct_lighting_strength`` have URP's defaults; ``radius`` (metres) is
    the preview's own SSAO's, which is not URP's algorithm (see docs/scenes.md)."""

    intensity: float = 3.0
    radius: float = 0.3
    direct_lighting_strength: float = 0.25
    samples: int = 12


@dataclass(frozen=True)
class Fog:
    """URP fog: ``linear`` (``start``, ``end`` in metres from the camera) or ``exp`` / ``exp2``
    (``density``)."""

    mode: str = "linear"
    color: _VEC3 = (0.5, 0.55, 0.6)
    start: float = 5.0
    end: float = 30.0
    density: float = 0.05


@dataclass
class Scene:
    """A loaded, validated scene. Build meshes with :meth:`meshes` / :meth:`ground_mesh`."""

    path: str
    objects: list[SceneObject]
    ground: SceneObject | None = None
    camera: Camera = field(default_factory=Camera)
    lights: list[Light] = field(default_factory=list)
    ambient: Ambient = field(default_factory=Ambient)
    environment: Environment = field(default_factory=Environment)
    lightmap: Lightmap | None = None
    fog: Fog | None = None
    tonemap: str = "aces"
    exposure: float = 1.0
    background: _VEC3 | str = "environment"
    #: Seconds since start, as URP's ``_Time.y``: what a graph's ``time`` reads in the preview
    #: (wind, scrolling); ``customlit preview --time`` overrides it.
    time: float = 0.0
    #: What a player build uses beyond what the scene shows (``player:``, targets/player.py).
    player: Player = field(default_factory=Player)
    #: The URP renderer's Rendering Path: ``forward`` (per-object light lists) or ``forward_plus``
    #: (clustered: ``_FORWARD_PLUS``, ``_CLUSTER_LIGHT_LOOP`` from URP 17.1).
    rendering_path: str = "forward"
    reflection_probes: ReflectionProbes | None = None
    ssao: SSAO | None = None

    @property
    def name(self) -> str:
        return Path(self.path).stem

    @property
    def main_light(self) -> Light | None:
        """The first directional light (see the module docstring), or None."""
        return next((lt for lt in self.lights if lt.type == "directional"), None)

    @property
    def additional_lights(self) -> list[Light]:
        main = self.main_light
        return [lt for lt in self.lights if lt is not main]

    def features(self) -> set[str]:
        """The URP keywords this scene turns on (its scene profile).

        ``_MAIN_LIGHT_SHADOWS`` (or ``_MAIN_LIGHT_SHADOWS_CASCADE`` with cascades > 1, or
        ``_MAIN_LIGHT_SHADOWS_SCREEN`` with ``screen_space``) when the main light casts shadows;
        ``_ADDITIONAL_LIGHTS`` when there is any other light and
        ``_ADDITIONAL_LIGHT_SHADOWS`` when one of them casts shadows; ``_SHADOWS_SOFT`` when any
        shadowed light is soft; ``LIGHTMAP_ON``, ``SHADOWS_SHADOWMASK``, ``LIGHTMAP_SHADOW_MIXING``,
        ``DIRLIGHTMAP_COMBINED`` from ``lightmap``; ``FOG_LINEAR`` / ``FOG_EXP`` / ``FOG_EXP2``.
        """
        out: set[str] = set()
        main = self.main_light
        if main is not None and main.casts_shadows and main.shadow.screen_space:
            out.add("_MAIN_LIGHT_SHADOWS_SCREEN")
        elif main is not None and main.casts_shadows:
            out.add("_MAIN_LIGHT_SHADOWS_CASCADE" if main.shadow.cascades > 1 else "_MAIN_LIGHT_SHADOWS")
        extra = self.additional_lights
        if extra:
            out.add("_ADDITIONAL_LIGHTS")
        if any(lt.casts_shadows for lt in extra):
            out.add("_ADDITIONAL_LIGHT_SHADOWS")
        if any(lt.shadows == "soft" for lt in self.lights):
            out.add("_SHADOWS_SOFT")
        if self.lightmap is not None:
            out.add("LIGHTMAP_ON")
            if self.lightmap.shadowmask:
                out.add("SHADOWS_SHADOWMASK")
            if self.lightmap.shadow_mixing:
                out.add("LIGHTMAP_SHADOW_MIXING")
            if self.lightmap.directional:
                out.add("DIRLIGHTMAP_COMBINED")
        if self.fog is not None:
            out.add({"linear": "FOG_LINEAR", "exp": "FOG_EXP", "exp2": "FOG_EXP2"}[self.fog.mode])
        if self.ssao is not None:
            out.add("_SCREEN_SPACE_OCCLUSION")
        if any(lt.cookie is not None for lt in self.lights):
            out.add("_LIGHT_COOKIES")
        if self.reflection_probes is not None:
            if self.reflection_probes.blending:
                out.add("_REFLECTION_PROBE_BLENDING")
            if self.reflection_probes.box_projection:
                out.add("_REFLECTION_PROBE_BOX_PROJECTION")
        if self.rendering_path == "forward_plus":
            # URP turns the per-object light keywords off under Forward+ (Core.hlsl defines
            # _ADDITIONAL_LIGHTS itself). Each profile's pass declares one of the two cluster
            # keywords; the other is dropped with it.
            out.discard("_ADDITIONAL_LIGHTS")
            out |= {"_FORWARD_PLUS", "_CLUSTER_LIGHT_LOOP"}
        return out

    def meshes(self) -> list[meshes.Mesh]:
        """The scene's objects (not the ground), generated and in world space."""
        return [o.build() for o in self.objects]

    def ground_mesh(self) -> meshes.Mesh | None:
        return None if self.ground is None else self.ground.build()

    def environment_model(self) -> env.ProceduralSky | env.EquirectMap:
        return self.environment.model()

    def ambient_radiance(self) -> Callable[[np.ndarray], np.ndarray] | None:
        """The ambient light as a radiance function, to project to SH
        (``customlit.reference.sh.project_sh9``); None for ``coefficients`` (already projected)."""
        a = self.ambient
        if a.mode == "coefficients":
            return None
        if a.mode == "gradient":
            return env.GradientAmbient(a.sky, a.equator, a.ground, a.intensity).radiance
        if a.mode == "color":
            return env.ConstantRadiance(a.color, a.intensity).radiance
        model = self.environment_model()
        return lambda d: model.radiance(d) * a.intensity

