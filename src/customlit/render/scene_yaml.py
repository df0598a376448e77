"""The scene file's reader: YAML (``scenes/*.yaml``) to the validated :class:`~customlit.render.scene.Scene`.

The format and each key's meaning, default and range are the scene model's
(:mod:`customlit.render.scene`); this module reads a file into it, validating every value where it
is read: a bad scene raises :class:`CustomLitError` at the ``file:line:col`` of the offending key or
value, saying what is wrong and what would be right.
"""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from customlit.errors import CustomLitError, SourcePos, did_you_mean
from customlit.files import verify_image
from customlit.graph.yamlpos import (
    MapReader,
    YNode,
    describe,
    load_yaml,
    read_boolean,
    read_choice,
    read_integer,
    read_number,
    read_string,
    read_vector,
)
from customlit.render import meshes
from customlit.render.hdr_images import HDR_IMAGE_TYPES, read_hdr_image
from customlit.render.mesh_files import MESH_FILE_TYPES, load_mesh_file
from customlit.render.scene import (
    _VEC3,
    CASCADE_SPLITS,
    DEPTH_BITS,
    ENVIRONMENT_TYPES,
    FOG_MODES,
    LIGHT_TYPES,
    LIGHTMAP_TYPES,
    MAX_ADDITIONAL_LIGHTS,
    RENDERING_PATHS,
    SCENE_VERSION,
    SHADOW_MODES,
    SOFT_QUALITIES,
    SSAO,
    TONEMAPS,
    UNITY_REALTIME_SHADOW_COLOR,
    Ambient,
    Camera,
    Cookie,
    Environment,
    Fog,
    Light,
    Lightmap,
    ReflectionProbe,
    ReflectionProbes,
    Scene,
    SceneObject,
    ShadowSettings,
)
from customlit.render.urp_lights import default_inner_spot_angle
from customlit.targets.player import Player, read_player

# --------------------------------------------------------------------------------------------------
# Validation helpers (the typed readers are graph/yamlpos.py's, shared with graphs)
# --------------------------------------------------------------------------------------------------


def _color(node: YNode, what: str) -> _VEC3:
    if node.is_list() and len(node.value) == 4:
        raise CustomLitError(f"{what} must have 3 numbers [r, g, b], got 4", node.pos,
                             "colours here are linear RGB without alpha; use intensity for brightness")
    if node.is_list() and len(node.value) != 3:
        raise CustomLitError(f"{what} must have 3 numbers [r, g, b], got {len(node.value)}", node.pos)
    if not node.is_list():
        raise CustomLitError(f"{what} must be a colour [r, g, b], got {describe(node)}", node.pos)
    return tuple(read_number(item, f"{what}[{i}]", lo=0.0) for i, item in enumerate(node.value))  # type: ignore[return-value]


class _Reader(MapReader):
    """A scene section: the shared typed getters plus scene colours (linear RGB, no alpha)."""

    def color(self, key: str, default: _VEC3) -> _VEC3:
        node = self.get(key)
        return default if node is None else _color(node, f"{self.what}.{key}")


def _unit(v: tuple[float, ...]) -> _VEC3:
    n = math.sqrt(sum(c * c for c in v))
    return (v[0] / n, v[1] / n, v[2] / n)


# --------------------------------------------------------------------------------------------------
# Sections
# --------------------------------------------------------------------------------------------------

_TOP_KEYS = ("customlit_scene", "mesh", "ground", "camera", "lights", "ambient", "environment", "lightmap",
             "fog", "tonemap", "exposure", "background", "time", "player", "rendering_path",
             "reflection_probes", "ssao")
_OBJECT_KEYS = ("type", "name", "translate", "rotate", "scale")


def _object(node: YNode, what: str, *, ground: bool, at: SourcePos | None, base: Path = Path(".")) -> SceneObject:
    r = _Reader(node, what, at)
    types = (*meshes.MESHES, "file")
    if ground:
        type_name = r.choice("type", "plane", types) if r.has("type") else "plane"
    else:
        type_name = read_choice(r.require("type", "sphere"), f"{what}.type", types)
    if type_name == "file":
        return _file_object(node, r, what, ground, base)
    params_spec = meshes.mesh_params(type_name)
    reserved = _OBJECT_KEYS + (("albedo",) if ground else ())
    r.check_keys(reserved + tuple(params_spec), {"albedo": "is only for the ground"} if not ground else None)
    params: dict[str, Any] = {}
    for key, (default, rng) in params_spec.items():
        pnode = r.get(key)
        if pnode is None:
            continue
        pwhat = f"{what}.{key}"
        if isinstance(default, bool):
            params[key] = read_boolean(pnode, pwhat)
        elif isinstance(default, int):
            params[key] = read_integer(pnode, pwhat)
        else:
            params[key] = read_number(pnode, pwhat)
        if not isinstance(default, bool) and not rng.contains(params[key]):
            raise CustomLitError(f"{pwhat} is out of range: {params[key]:g}", pnode.pos,
                                 f"a {type_name} {key} must be {rng.describe()}")
    translate = r.vector("translate", (0.0, 0.0, 0.0), 3)
    rotate = r.vector("rotate", (0.0, 0.0, 0.0), 3, unit=" degrees")
    snode = r.get("scale")
    scale: tuple[float, ...] = (1.0, 1.0, 1.0)
    if snode is not None:
        if snode.is_list():
            scale = read_vector(snode, f"{what}.scale", 3)
            for i, c in enumerate(scale):
                if abs(c) < 1e-9:
                    raise CustomLitError(f"{what}.scale[{i}] must not be 0", snode.value[i].pos,
                                         "a zero scale flattens the mesh; use a small positive value")
        else:
            s = read_number(snode, f"{what}.scale", lo=0.0, lo_open=True)
            scale = (s, s, s)
    name = read_string(r.get("name"), f"{what}.name") if r.has("name") else ""  # type: ignore[arg-type]
    albedo = r.color("albedo", (0.5, 0.5, 0.5)) if ground else (0.5, 0.5, 0.5)
    anode = r.get("albedo")
    if ground and anode is not None:
        for i, c in enumerate(albedo):
            if c > 1.0:
                raise CustomLitError(f"{what}.albedo[{i}] is out of range: {c:g}", anode.value[i].pos,
                                     "an albedo is a reflectance: at most 1")
    matrix = meshes.trs_matrix(translate, rotate, scale)  # type: ignore[arg-type]
    return SceneObject(type_name, params, matrix, name, albedo, node.pos)


def _file_object(node: YNode, r: _Reader, what: str, ground: bool, base: Path) -> SceneObject:
    """``{type: file, path: model.glb}``: a glTF or OBJ mesh (render/mesh_files.py), placed by
    the same ``translate``/``rotate``/``scale``."""
    r.check_keys(_OBJECT_KEYS + ("path",) + (("albedo",) if ground else ()))
    path = _resolve_file(r.require("path", "model.glb"), f"{what}.path", base, MESH_FILE_TYPES,
                         _verify_readable(load_mesh_file))
    # The placement keys read as for any object (a plane stands in for the type: it has no
    # parameter the check could confuse with the file's).
    kept = {k: v for k, v in node.value.items() if k not in ("type", "path")}
    stripped = YNode({**kept, "type": YNode("plane", node.pos)}, node.pos, node.key_pos)
    placed = _object(stripped, what, ground=ground, at=node.pos)
    return replace(placed, type="file", params={"path": str(path)})


def _objects(node: YNode, at: SourcePos, base: Path = Path(".")) -> list[SceneObject]:
    if node.is_list():
        if not node.value:
            raise CustomLitError("mesh is an empty list", node.pos, "give at least one {type: ...} object")
        return [_object(item, f"mesh[{i}]", ground=False, at=item.pos, base=base) for i, item in enumerate(node.value)]
    if node.is_map():
        return [_object(node, "mesh", ground=False, at=at, base=base)]
    raise CustomLitError(f"mesh must be a mapping {{type: ...}} or a list of them, got {describe(node)}",
                         node.pos, f"mesh types: {', '.join(meshes.MESHES)}")


def _camera(node: YNode, at: SourcePos) -> Camera:
    r = _Reader(node, "camera", at)
    r.check_keys(("position", "target", "up", "fov", "near", "far"))
    d = Camera()
    position = r.vector("position", d.position, 3)
    target = r.vector("target", d.target, 3)
    up = r.vector("up", d.up, 3, nonzero=True)
    fov = r.number("fov", d.fov, lo=0.0, hi=180.0, lo_open=True, hi_open=True, unit=" degrees")
    near = r.number("near", d.near, lo=0.0, lo_open=True)
    far = r.number("far", d.far, lo=0.0, lo_open=True)
    if far <= near:
        raise CustomLitError(f"camera.far ({far:g}) must be greater than camera.near ({near:g})",
                             (r.get("far") or r.get("near") or node).pos)
    view = np.subtract(target, position)
    if np.linalg.norm(view) < 1e-9:
        where = (r.get("target") or r.get("position") or node).pos
        raise CustomLitError("camera.target is the camera position", where, "the camera must look somewhere")
    if np.linalg.norm(np.cross(view / np.linalg.norm(view), _unit(up))) < 1e-6:
        raise CustomLitError("camera.up is parallel to the view direction", (r.get("up") or node).pos,
                             "pick an up vector that is not along target - position, e.g. [0, 0, -1]")
    return Camera(position, target, _unit(up), fov, near, far)  # type: ignore[arg-type]


_LIGHT_COMMON = ("type", "color", "intensity", "shadows", "shadow", "cookie")
COOKIE_CHANNELS = ("rgb", "alpha", "red")
_LIGHT_KEYS = {
    "directional": _LIGHT_COMMON + ("direction",),
    "point": _LIGHT_COMMON + ("position", "range"),
    "spot": _LIGHT_COMMON + ("position", "direction", "range", "spot_angle", "inner_spot_angle"),
}


def _shadow(node: YNode, what: str, light_type: str, is_main: bool) -> ShadowSettings:
    r = _Reader(node, what)
    keys = ["resolution", "depth_bits", "bias", "distance", "strength", "soft_quality"]
    elsewhere = {}
    if is_main:
        keys += ["cascades", "cascade_splits", "fade_border", "screen_space"]
    else:
        elsewhere["cascades"] = "applies only to the main light (URP cascades the main light's shadow map)"
        elsewhere["cascade_splits"] = elsewhere["cascades"]
        elsewhere["screen_space"] = "applies only to the main light (URP resolves only its shadow to the screen)"
        elsewhere["fade_border"] = ("applies only to the main light (URP fades every light's shadows over the "
                                    "main light's border)")
    if light_type == "directional":
        elsewhere["near_plane"] = "applies only to point and spot lights"
    else:
        keys.append("near_plane")
    r.check_keys(keys, elsewhere)
    d = ShadowSettings()
    bias = r.vector("bias", d.bias, 2, lo=0.0, hi=10.0)
    cascades = r.integer("cascades", d.cascades, lo=1, hi=4)
    return ShadowSettings(
        resolution=r.integer("resolution", d.resolution, lo=128, hi=8192, power_of_two=True),
        depth_bits=r.integer("depth_bits", d.depth_bits, choices=DEPTH_BITS),
        bias=(bias[0], bias[1]),
        distance=r.number("distance", d.distance, lo=0.0, lo_open=True),
        strength=r.number("strength", d.strength, lo=0.0, hi=1.0),
        near_plane=r.number("near_plane", d.near_plane, lo=0.0, lo_open=True),
        cascades=cascades,
        cascade_splits=_cascade_splits(r, what, cascades),
        soft_quality=r.choice("soft_quality", d.soft_quality, SOFT_QUALITIES),
        fade_border=r.number("fade_border", d.fade_border, lo=0.0, hi=1.0),
        screen_space=r.boolean("screen_space", d.screen_space),
    )


def _cascade_splits(r: _Reader, what: str, cascades: int) -> tuple[float, ...] | None:
    """``cascade_splits``: one ratio per cascade but the last, rising, inside (0, 1)."""
    node = r.get("cascade_splits")
    if node is None:
        return None
    if cascades == 1:
        raise CustomLitError(f"{what}.cascade_splits is given but there is one cascade", node.pos,
                             "set cascades: 2, 3 or 4, or drop cascade_splits")
    want = cascades - 1
    if not node.is_list() or len(node.value) != want:
        got = f"{len(node.value)}" if node.is_list() else describe(node)
        defaults = ", ".join(f"{x:g}" for x in CASCADE_SPLITS[cascades])
        raise CustomLitError(f"{what}.cascade_splits must have {want} ratio{'s' if want > 1 else ''} for "
                             f"{cascades} cascades, got {got}", node.pos, f"URP's default: [{defaults}]")
    splits = tuple(read_number(item, f"{what}.cascade_splits[{i}]", lo=0.0, hi=1.0, lo_open=True, hi_open=True)
                   for i, item in enumerate(node.value))
    for i in range(1, len(splits)):
        if splits[i] <= splits[i - 1]:
            raise CustomLitError(f"{what}.cascade_splits[{i}] ({splits[i]:g}) must be greater than "
                                 f"cascade_splits[{i - 1}] ({splits[i - 1]:g})", node.value[i].pos,
                                 "each cascade ends further from the camera than the one before")
    return splits


def _cookie(node: YNode, what: str, light_type: str, base: Path) -> Cookie:
    r = _Reader(node, what)
    keys = ["path", "channels"]
    elsewhere = {}
    if light_type == "directional":
        keys.append("size")
    else:
        elsewhere["size"] = "applies only to directional lights (a spot cookie covers the cone)"
    r.check_keys(keys, elsewhere)
    path = _resolve_file(r.require("path", "cookie.png"), f"{what}.path", base, (".png", ".jpg", ".jpeg"))
    size = r.vector("size", (10.0, 10.0), 2, unit=" metres")
    snode = r.get("size")
    for i, c in enumerate(size):
        if c <= 0.0:
            raise CustomLitError(f"{what}.size[{i}] must be greater than 0, got {c:g}",
                                 snode.value[i].pos if snode is not None else node.pos,  # type: ignore[union-attr]
                                 "the cookie's tile size in metres")
    return Cookie(path, (size[0], size[1]), r.choice("channels", "rgb", COOKIE_CHANNELS), node.pos)


def _light(node: YNode, what: str, is_first_directional: bool, base: Path) -> Light:
    r = _Reader(node, what)
    type_name = read_choice(r.require("type", "directional"), f"{what}.type", LIGHT_TYPES)
    allowed = _LIGHT_KEYS[type_name]
    elsewhere = {}
    for keys in _LIGHT_KEYS.values():
        for k in keys:
            if k not in allowed and k not in elsewhere:
                owners = " and ".join(t for t, ks in _LIGHT_KEYS.items() if k in ks)
                elsewhere[k] = f"does not apply to a {type_name} light (only to {owners} lights)"
    r.check_keys(allowed, elsewhere)
    is_main = type_name == "directional" and is_first_directional
    color = r.color("color", (1.0, 1.0, 1.0))
    intensity = r.number("intensity", 1.0, lo=0.0)
    direction = None
    if type_name in ("directional", "spot"):
        direction = _unit(read_vector(r.require("direction", "[0, -1, 0]"), f"{what}.direction", 3, nonzero=True))
    position = None
    if type_name in ("point", "spot"):
        position = read_vector(r.require("position", "[0, 2, 0]"), f"{what}.position", 3)
    light_range = r.number("range", 10.0, lo=0.0, lo_open=True)
    spot_angle = r.number("spot_angle", 30.0, lo=1.0, hi=179.0, unit=" degrees")
    inner = default_inner_spot_angle(spot_angle)
    inode = r.get("inner_spot_angle")
    if inode is not None:
        inner = read_number(inode, f"{what}.inner_spot_angle", lo=0.0, unit=" degrees")
        if inner > spot_angle:
            raise CustomLitError(
                f"{what}.inner_spot_angle ({inner:g}) is wider than spot_angle ({spot_angle:g})", inode.pos,
                "the inner cone must fit inside the outer one")
    shadows = r.choice("shadows", "off", SHADOW_MODES)
    if shadows != "off" and type_name == "directional" and not is_main:
        raise CustomLitError(f"{what} cannot cast shadows: it is not the main light", r.get("shadows").pos,  # type: ignore[union-attr]
                             "URP shadows only the main (here: first) directional light; use shadows: off")
    snode = r.get("shadow")
    shadow = _shadow(snode, f"{what}.shadow", type_name, is_main) if snode is not None else ShadowSettings()
    cnode = r.get("cookie")
    cookie = _cookie(cnode, f"{what}.cookie", type_name, base) if cnode is not None else None
    return Light(type_name, color, intensity, direction, position, light_range, spot_angle, inner,  # type: ignore[arg-type]
                 shadows, shadow, node.pos, cookie)


def _lights(node: YNode, base: Path) -> list[Light]:
    if node.value is None:
        return []
    if not node.is_list():
        raise CustomLitError(f"lights must be a list, got {describe(node)}", node.pos,
                             "write each light as '- {type: directional, ...}'")
    out: list[Light] = []
    seen_directional = False
    for i, item in enumerate(node.value):
        light = _light(item, f"lights[{i}]", not seen_directional, base)
        seen_directional = seen_directional or light.type == "directional"
        out.append(light)
    main = next((lt for lt in out if lt.type == "directional"), None)
    extra = [lt for lt in out if lt is not main]
    if len(extra) > MAX_ADDITIONAL_LIGHTS:
        bad = extra[MAX_ADDITIONAL_LIGHTS]
        raise CustomLitError(f"too many additional lights: {len(extra)}", bad.pos,
                             f"URP Forward shades at most {MAX_ADDITIONAL_LIGHTS} additional lights")
    return out


def _ambient(node: YNode, at: SourcePos) -> Ambient:
    r = _Reader(node, "ambient", at)
    r.check_keys(("sh", "sky", "equator", "ground", "color", "intensity"))
    intensity = r.number("intensity", 1.0, lo=0.0)
    groups = {"sh": ("sh",), "gradient": ("sky", "equator", "ground"), "color": ("color",)}
    used = [g for g, ks in groups.items() if any(r.has(k) for k in ks)]
    if len(used) > 1:
        second = next(k for k in r.keys() if k in groups[used[1]])
        raise CustomLitError(f"ambient mixes '{used[0]}' and '{used[1]}' sources", r.key_pos(second),
                             "use one of: sh, a gradient (sky/equator/ground) or color")
    d = Ambient()
    if not used:
        return Ambient(intensity=intensity)
    if used[0] == "gradient":
        return Ambient("gradient", r.color("sky", d.sky), r.color("equator", d.equator),
                       r.color("ground", d.ground), intensity=intensity)
    if used[0] == "color":
        return Ambient("color", color=r.color("color", d.color), intensity=intensity)
    sh = r.get("sh")
    assert sh is not None
    if isinstance(sh.value, str):
        if sh.value != "environment":
            hint = did_you_mean(sh.value, ["environment"]) or "use sh: environment or a list of 9 [r, g, b]"
            raise CustomLitError(f"unknown ambient.sh source '{sh.value}'", sh.pos, hint)
        return Ambient("environment", intensity=intensity)
    if not sh.is_list() or len(sh.value) != 9:
        got = f"{len(sh.value)} entries" if sh.is_list() else describe(sh)
        raise CustomLitError(f"ambient.sh must be 'environment' or 9 [r, g, b] coefficients, got {got}",
                             sh.pos)
    coeffs = tuple(read_vector(c, f"ambient.sh[{i}]", 3) for i, c in enumerate(sh.value))
    return Ambient("coefficients", coefficients=coeffs, intensity=intensity)  # type: ignore[arg-type]


def _resolve_file(node: YNode, what: str, base: Path, exts: tuple[str, ...], verify=verify_image) -> Path:
    text = read_string(node, what)
    p = (base / text).resolve() if not Path(text).is_absolute() else Path(text)
    if p.suffix.lower() not in exts:
        raise CustomLitError(f"{what} '{text}' has an unsupported extension", node.pos,
                             f"use one of: {', '.join(exts)}")
    if not p.is_file():
        raise CustomLitError(f"{what} '{text}' does not exist", node.pos, f"paths are relative to {base}")
    verify(p, node.pos, what)
    return p


def _verify_readable(read):
    """A ``_resolve_file`` check that reads the file with ``read`` and positions its error."""
    def verify(p: Path, pos: SourcePos, what: str) -> None:
        try:
            read(p)
        except CustomLitError as exc:
            if exc.pos is not None:  # positioned inside the file itself (an OBJ line): the better place
                raise
            raise CustomLitError(f"{what}: {exc.message}", pos, exc.hint) from None
    return verify


def _environment(node: YNode, at: SourcePos, base: Path, main: Light | None) -> Environment:
    r = _Reader(node, "environment", at)
    type_name = r.choice("type", "procedural", ENVIRONMENT_TYPES)
    proc = ("sky_top", "sky_horizon", "ground", "sun_size", "sun_intensity", "sun_direction", "sun_color")
    both = ("type", "intensity")
    if type_name == "equirect":
        r.check_keys(both + ("path", "rotation"), {k: "applies only to type: procedural" for k in proc})
        exts = (".hdr", ".exr", ".png", ".jpg", ".jpeg", ".npy")
        pnode = r.require("path", "sky.png")
        hdr = str(pnode.value).lower().endswith(HDR_IMAGE_TYPES)
        path = _resolve_file(pnode, "environment.path", base, exts,
                             _verify_readable(read_hdr_image) if hdr else verify_image)
        return Environment("equirect", intensity=r.number("intensity", 1.0, lo=0.0), path=path,
                           rotation=r.number("rotation", 0.0, unit=" degrees"))
    r.check_keys(both + proc, {k: "applies only to type: equirect" for k in ("path", "rotation")})
    d = Environment()
    sun_dir = d.sun_direction if main is None or main.direction is None else main.direction
    sun_col = d.sun_color if main is None else main.color
    if r.has("sun_direction"):
        sun_dir = _unit(read_vector(r.get("sun_direction"), "environment.sun_direction", 3, nonzero=True))  # type: ignore[arg-type]
    return Environment(
        "procedural",
        sky_top=r.color("sky_top", d.sky_top),
        sky_horizon=r.color("sky_horizon", d.sky_horizon),
        ground=r.color("ground", d.ground),
        sun_size=r.number("sun_size", d.sun_size, lo=0.0, hi=45.0, unit=" degrees"),
        sun_intensity=r.number("sun_intensity", d.sun_intensity, lo=0.0),
        sun_direction=_unit(sun_dir),
        sun_color=r.color("sun_color", sun_col),
        intensity=r.number("intensity", d.intensity, lo=0.0),
    )


def _lightmap(node: YNode, at: SourcePos, base: Path) -> Lightmap:
    r = _Reader(node, "lightmap", at)
    tnode = r.get("type")
    if tnode is not None and tnode.value == "path":
        raise CustomLitError("unknown type 'path' for lightmap.type", tnode.pos,
                             "for a baked lightmap file write type: image and path: <file>")
    type_name = r.choice("type", "procedural", LIGHTMAP_TYPES)
    common = ("type", "intensity", "shadowmask", "shadow_mixing", "directional", "realtime_shadow_color")
    images = (".png", ".jpg", ".jpeg", ".npy")
    image_only = ("path", "shadowmask_path", "direction_path")
    if type_name == "image":
        r.check_keys(common + image_only, {"resolution": "applies only to type: procedural"})
        path = _resolve_file(r.require("path", "lightmap.png"), "lightmap.path", base, images)
        smask = r.get("shadowmask_path")
        smask_path = None if smask is None else _resolve_file(smask, "lightmap.shadowmask_path", base, images)
        dnode = r.get("direction_path")
        direction_path = None if dnode is None else _resolve_file(dnode, "lightmap.direction_path", base, images)
        resolution = 0
    else:
        r.check_keys(common + ("resolution",), {k: "applies only to type: image" for k in image_only})
        path = smask_path = direction_path = None
        resolution = r.integer("resolution", 256, lo=16, hi=4096, power_of_two=True)
    shadowmask = r.boolean("shadowmask", False)
    if smask_path is not None and not shadowmask:
        raise CustomLitError("lightmap.shadowmask_path is given but shadowmask is false",
                             r.key_pos("shadowmask_path"), "add shadowmask: true")
    directional = r.boolean("directional", False)
    if type_name == "image" and directional and direction_path is None:
        raise CustomLitError("lightmap.directional is true but there is no direction texture", r.key_pos("directional"),
                             "add direction_path: <file> (the lightmap's _dir texture, unity_LightmapInd)")
    if direction_path is not None and not directional:
        raise CustomLitError("lightmap.direction_path is given but directional is false",
                             r.key_pos("direction_path"), "add directional: true")
    shadow_color = r.color("realtime_shadow_color", UNITY_REALTIME_SHADOW_COLOR)
    cnode = r.get("realtime_shadow_color")
    if cnode is not None:
        for i, c in enumerate(shadow_color):
            if c > 1.0:
                raise CustomLitError(f"lightmap.realtime_shadow_color[{i}] is out of range: {c:g}",
                                     cnode.value[i].pos, "an sRGB colour as Unity's picker shows it: 0 to 1")
    return Lightmap(type_name, path, smask_path, resolution, r.number("intensity", 1.0, lo=0.0), shadowmask,
                    r.boolean("shadow_mixing", False), directional, direction_path, shadow_color)


def _reflection_probe(node: YNode, what: str, box_projection: bool) -> ReflectionProbe:
    r = _Reader(node, what)
    r.check_keys(("position", "box_size", "box_offset", "blend_distance", "importance", "box_projection",
                  "intensity", "tint"))
    d = ReflectionProbe()
    size = r.vector("box_size", d.box_size, 3)
    snode = r.get("box_size")
    for i, c in enumerate(size):
        if c <= 0.0:
            raise CustomLitError(f"{what}.box_size[{i}] must be greater than 0, got {c:g}",
                                 snode.value[i].pos if snode is not None else node.pos,  # type: ignore[union-attr]
                                 "a probe box has a positive size on every axis (metres)")
    return ReflectionProbe(
        position=r.vector("position", d.position, 3),  # type: ignore[arg-type]
        box_size=size,  # type: ignore[arg-type]
        box_offset=r.vector("box_offset", d.box_offset, 3),  # type: ignore[arg-type]
        blend_distance=r.number("blend_distance", d.blend_distance, lo=0.0, lo_open=True, unit=" metres"),
        importance=r.integer("importance", d.importance, lo=0, hi=32767),
        box_projection=r.boolean("box_projection", box_projection),
        intensity=r.number("intensity", d.intensity, lo=0.0),
        tint=r.color("tint", d.tint),
        pos=node.pos,
    )


def _reflection_probes(node: YNode, at: SourcePos) -> ReflectionProbes:
    r = _Reader(node, "reflection_probes", at)
    r.check_keys(("blending", "box_projection", "probes"))
    blending = r.boolean("blending", False)
    box_projection = r.boolean("box_projection", False)
    pnode = r.get("probes")
    probes: list[ReflectionProbe] = []
    if pnode is not None and pnode.value is not None:
        if not pnode.is_list():
            raise CustomLitError(f"reflection_probes.probes must be a list, got {describe(pnode)}", pnode.pos,
                                 "write each probe as '- {position: [x, y, z], box_size: [..]}'")
        if len(pnode.value) > 2:
            raise CustomLitError(f"too many reflection probes: {len(pnode.value)}", pnode.value[2].pos,
                                 "URP gives a renderer at most two probes (unity_SpecCube0 and unity_SpecCube1)")
        probes = [_reflection_probe(item, f"reflection_probes.probes[{i}]", box_projection)
                  for i, item in enumerate(pnode.value)]
    return ReflectionProbes(blending, box_projection, tuple(probes))


def _ssao(node: YNode, at: SourcePos) -> SSAO:
    r = _Reader(node, "ssao", at)
    r.check_keys(("intensity", "radius", "direct_lighting_strength", "samples"))
    d = SSAO()
    return SSAO(r.number("intensity", d.intensity, lo=0.0, hi=4.0),
                r.number("radius", d.radius, lo=0.0, lo_open=True, unit=" metres"),
                r.number("direct_lighting_strength", d.direct_lighting_strength, lo=0.0, hi=1.0),
                r.integer("samples", d.samples, lo=4, hi=32))


def _fog(node: YNode, at: SourcePos) -> Fog:
    r = _Reader(node, "fog", at)
    mode = r.choice("mode", "linear", FOG_MODES)
    d = Fog()
    if mode == "linear":
        r.check_keys(("mode", "color", "start", "end"), {"density": "applies only to exp and exp2 fog"})
        start = r.number("start", d.start, lo=0.0)
        end = r.number("end", d.end, lo=0.0)
        if end <= start:
            raise CustomLitError(f"fog.end ({end:g}) must be greater than fog.start ({start:g})",
                                 (r.get("end") or r.get("start") or node).pos)
        return Fog(mode, r.color("color", d.color), start, end)
    r.check_keys(("mode", "color", "density"), {k: "applies only to linear fog" for k in ("start", "end")})
    return Fog(mode, r.color("color", d.color), density=r.number("density", d.density, lo=0.0, lo_open=True))


def _background(node: YNode) -> _VEC3 | str:
    if isinstance(node.value, str):
        if node.value != "environment":
            hint = did_you_mean(node.value, ["environment"]) or "use environment or a colour [r, g, b]"
            raise CustomLitError(f"unknown background '{node.value}'", node.pos, hint)
        return "environment"
    return _color(node, "background")


# --------------------------------------------------------------------------------------------------
# Entry point
# --------------------------------------------------------------------------------------------------


def load_scene(path: str | Path) -> Scene:
    """Load and validate a scene file. Raises :class:`CustomLitError` with a position on any problem."""
    path = str(path)
    root = load_yaml(path)
    return scene_from_yaml(root, path)


def scene_from_yaml(root: YNode, path: str) -> Scene:
    """Validate an already-parsed scene (``load_yaml`` / ``load_yaml_text``)."""
    if not root.is_map():
        raise CustomLitError(f"a scene must be a mapping of keys, got {describe(root)}", root.pos,
                             "start the file with 'customlit_scene: 1'")
    r = _Reader(root, "the scene")
    version = root.get("customlit_scene")
    if version is None:
        raise CustomLitError("not a customlit scene: 'customlit_scene' is missing", root.pos,
                             f"start the file with 'customlit_scene: {SCENE_VERSION}'")
    r.check_keys(_TOP_KEYS)
    v = read_integer(version, "customlit_scene")
    if v != SCENE_VERSION:
        raise CustomLitError(f"unsupported scene format version {v}", version.pos,
                             f"this customlit reads version {SCENE_VERSION}")
    base = Path(path).resolve().parent
    objects = _objects(r.require("mesh", "{type: sphere}"), r.key_pos("mesh"), base)
    ground = None
    gnode = r.get("ground")
    if gnode is not None and gnode.value is not None and gnode.value is not False:
        ground = _object(gnode, "ground", ground=True, at=r.key_pos("ground"), base=base)
    camera = _camera(r.get("camera"), r.key_pos("camera")) if r.has("camera") else Camera()  # type: ignore[arg-type]
    lights = _lights(r.get("lights"), base) if r.has("lights") else []  # type: ignore[arg-type]
    main = next((lt for lt in lights if lt.type == "directional"), None)
    ambient = _ambient(r.get("ambient"), r.key_pos("ambient")) if r.has("ambient") else Ambient()  # type: ignore[arg-type]
    environment = Environment()
    if main is not None and main.direction is not None:
        environment = Environment(sun_direction=main.direction, sun_color=main.color)
    if r.has("environment"):
        environment = _environment(r.get("environment"), r.key_pos("environment"), base, main)  # type: ignore[arg-type]
    lightmap = _lightmap(r.get("lightmap"), r.key_pos("lightmap"), base) if r.has("lightmap") else None  # type: ignore[arg-type]
    fog = _fog(r.get("fog"), r.key_pos("fog")) if r.has("fog") else None  # type: ignore[arg-type]
    tonemap = r.choice("tonemap", "aces", TONEMAPS)
    exposure = r.number("exposure", 1.0, lo=0.0, lo_open=True)
    bnode = r.get("background")
    background = _background(bnode) if bnode is not None else "environment"
    time = r.number("time", 0.0, lo=0.0, unit=" seconds")
    player = read_player(r.get("player"), r.key_pos("player")) if r.has("player") else Player()  # type: ignore[arg-type]
    rendering_path = r.choice("rendering_path", "forward", RENDERING_PATHS)
    probes = _reflection_probes(r.get("reflection_probes"), r.key_pos("reflection_probes")) \
        if r.has("reflection_probes") else None  # type: ignore[arg-type]
    ssao = _ssao(r.get("ssao"), r.key_pos("ssao")) if r.has("ssao") else None  # type: ignore[arg-type]
    return Scene(path, objects, ground, camera, lights, ambient, environment, lightmap, fog, tonemap,
                 exposure, background, time, player, rendering_path, probes, ssao)


def bundled_scenes(folder: str | Path) -> list[Path]:
    """The scene files of ``folder`` (sorted): the scenes beside one, as ``serve`` offers them.
    The caller names the folder; the package never looks for a checkout beside itself."""
    return sorted(Path(folder).glob("*.yaml"))
