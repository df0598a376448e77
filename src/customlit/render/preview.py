"""The preview renderer: a graph under a scene, rendered as URP would, to a linear HDR image.

Passes, in order:

1. shadow maps, drawn with the graph's own ShadowCaster program (caster-side bias exactly as
   URP's ``ApplyShadowBias``): the main light (orthographic) and shadowed spot/point lights
   (perspective slices of one atlas, six per point light);
2. the forward pass into a float32 target, the environment drawn behind. Each program is compiled
   for the variant Unity would draw (``variants.pass_variant``): the keywords the scene turns on
   (``Scene.features``) and the material's keyword defaults, kept only where the pass declares
   them, so a keyword the ``.shader`` lacks never changes the preview;
3. tone mapping (URP's ACES or Khronos Neutral) and sRGB encoding (``render.tonemap``).

Everything the runtime reads (matrices, light arrays, SH, shadow parameters, fog) is set here
with URP's packing, so the numbers in a preview mean what they would in Unity.
"""

from __future__ import annotations

import functools
import math
import os
import time
from dataclasses import dataclass, field, replace

import numpy as np

from customlit.compile.pipeline import CompiledGraph, compile_graph
from customlit.compile.scene_textures import pass_scene_reads
from customlit.defs.features import feature_properties
from customlit.defs.urp import PREVIEW_PROFILE
from customlit.errors import CustomLitError
from customlit.graph.loader import load_graph, load_graph_text
from customlit.graph.render_state import queue_number
from customlit.reference.sh import pack_unity_sh, project_sh9
from customlit.render import env_cache, gl_state
from customlit.render.context import (
    bind_model_textures,
    forget_triangle,
    fullscreen_triangle,
    gl_context,
    release_garbage,
)
from customlit.render.half_upload import stored_value
from customlit.render.hlsl_exec import check_language, forget_pass_programs, pass_program
from customlit.render.libgl import libgl
from customlit.render.lifted_constants import LiftedPrograms
from customlit.render.linked import MAX_PROGRAMS, LinkedPrograms
from customlit.render.material import MaterialSettings, material_settings
from customlit.render.meshes import Mesh
from customlit.render.samplers import bind_inline_samplers
from customlit.render.scene import SSAO, Scene
from customlit.render.scene_yaml import load_scene
from customlit.render.shadow_reuse import ShadowReuse
from customlit.render.ssao import ssao_from_depth
from customlit.render.texture_kinds import kind_texture
from customlit.render.tonemap import srgb_to_linear
from customlit.render.transforms import look_at, ortho, perspective
from customlit.render.urp_lights import attenuation, shadow_bias
from customlit.render.urp_uniforms import (
    COOKIE_FORMATS,
    COOKIE_SLOT,
    UNITY_LIGHT_TYPES,
    additional_light_order,
    additional_shadow_fade,
    cascade_atlas,
    cascade_spheres,
    cookie_world_to_light,
    fog_params,
    forward_plus_uniforms,
    load_cookie,
    low_quality_offsets,
    reflection_probe_uniforms,
    shadow_fade,
    soft_shadow_param,
    subtractive_shadow_color,
)
from customlit.render.variant_args import SUPPORTED
from customlit.targets.glsl import glsl_programs, print_stage, receive_shadows_off, vertex_context
from customlit.targets.surface import surface_defines
from customlit.targets.templates import environment
from customlit.targets.variants import pass_variant

ATTRIBUTES = (("positionOS", "3f"), ("normalOS", "3f"), ("tangentOS", "4f"), ("texcoord0", "2f"),
              ("texcoord1", "2f"), ("color", "4f"))
CUBE_SIZE = 128
CUBE_LEVELS = 7
#: URP's Forward+ keywords (URP 14 / 17.0, and 17.1's rename).
CLUSTER_KEYWORDS = frozenset({"_FORWARD_PLUS", "_CLUSTER_LIGHT_LOOP"})

GROUND_GRAPH = """\
customlit: 1
shader: Hidden/CustomLit/PreviewGround
lighting: {model: lit}
properties:
  _BaseColor: {type: color, default: [0.5, 0.5, 0.5, 1]}
inputs:
  BaseColor: _BaseColor.rgb
  Smoothness: 0.2
"""

UNITY_TEXTURE_DEFAULTS = {
    "white": (1.0, 1.0, 1.0, 1.0), "black": (0.0, 0.0, 0.0, 0.0), "grey": (0.5, 0.5, 0.5, 0.5),
    "gray": (0.5, 0.5, 0.5, 0.5), "linearGrey": (0.5, 0.5, 0.5, 0.5), "red": (1.0, 0.0, 0.0, 0.0),
    # A flat normal for UnpackNormalmapRGorAG (a * r = 0.5, g = 0.5).
    "bump": (0.5, 0.5, 1.0, 1.0),
}


def _mat_bytes(m: np.ndarray) -> bytes:
    """A row-major math matrix as GLSL's column-major uniform bytes (the same matrix in GLSL)."""
    return np.asarray(m, dtype=np.float64).T.astype("f4").tobytes()


# Clip space (GL: xyz in [-w, w]) to shadow-texture space ([0, 1]^3), as URP's world-to-shadow.
TEXTURE_FROM_CLIP = np.array([[0.5, 0, 0, 0.5], [0, 0.5, 0, 0.5], [0, 0, 0.5, 0.5], [0, 0, 0, 1.0]])


@dataclass
class ShadowMap:
    texture: object  # moderngl depth texture
    raw: object  # a second sampler binding without compare mode
    world_to_shadow: np.ndarray
    size: tuple[int, int]
    bias: tuple[float, float]
    #: Cascaded maps: each cascade's world-to-atlas matrix (URP's ``_MainLightWorldToShadow[i]``)
    #: and culling sphere (centre, radius); empty for the single-cascade map.
    cascades: list[np.ndarray] = field(default_factory=list)
    spheres: list[tuple[np.ndarray, float]] = field(default_factory=list)


@dataclass
class Frame:
    """What one render produced: linear HDR colour (row 0 at the top) and the settings used."""

    hdr: np.ndarray
    keywords: frozenset[str]  # the graph's ForwardLit variant
    main_shadow: ShadowMap | None = None
    timings: dict[str, float] = field(default_factory=dict)
    # Every program drawn: (compiled graph, pass, keywords), the preview's ground included.
    variants: list[tuple[CompiledGraph, str, frozenset[str]]] = field(default_factory=list)
    #: The resolved screen-space shadow texture (row 0 on top) under ``_MAIN_LIGHT_SHADOWS_SCREEN``.
    screen_shadow: np.ndarray | None = None


SCREEN_SHADOWS = "_MAIN_LIGHT_SHADOWS_SCREEN"


def screen_shadow_post_keywords(scene: Scene, keywords: frozenset[str]) -> frozenset[str]:
    """``keywords`` with ``_MAIN_LIGHT_SHADOWS_SCREEN`` swapped for the shadow-map keyword of the
    scene's cascade count, as URP's ``ScreenSpaceShadowsPostPass`` sets them before transparent
    surfaces (and as its ScreenSpaceShadows resolve shader samples the map)."""
    if SCREEN_SHADOWS not in keywords:
        return keywords
    main = scene.main_light
    cascaded = main is not None and main.shadow.cascades > 1
    return (keywords - {SCREEN_SHADOWS}) | {"_MAIN_LIGHT_SHADOWS_CASCADE" if cascaded else "_MAIN_LIGHT_SHADOWS"}


def scene_keywords(scene: Scene, overrides: dict[str, bool] | None = None) -> frozenset[str]:
    """The pipeline keywords on while the scene renders (URP sets them globally), with the
    ``--variant`` overrides of pipeline keywords applied; material keywords are per graph
    (:func:`customlit.targets.variants.material_keywords_on`)."""
    kws = {k for k in scene.features() if k in SUPPORTED}
    for k, on in (overrides or {}).items():
        if k in SUPPORTED:
            (kws.add if on else kws.discard)(k)
    return frozenset(kws)


class Renderer:
    """Owns the GL resources for one scene; renders any number of graphs under it."""

    #: "half": the passes run with half emulated (``preview --precision half``, targets/glsl.py).
    precision: str = "float"
    #: Keep the main light's shadow map while its casters are unchanged (``watch``;
    #: render/shadow_reuse.py). Off by default: a subclass recording draws sees every pass.
    reuse_shadow_map: bool = False
    #: Draw the graph's float literals as uniforms, so that a save changing only numbers reuses
    #: the linked program (``watch``; render/lifted_constants.py). Float precision only.
    lift_constants: bool = False

    def __init__(self, scene: Scene, size: tuple[int, int] = (512, 512), language: str = "glsl"):
        check_language(language)
        release_garbage()  # earlier renderers' shadow maps and programs, before this one's
        self.ctx = gl_context()
        self.language = language  # "hlsl": draw the passes' shipped HLSL (render/hlsl_exec.py)
        self.scene = scene
        self.size = (int(size[0]), int(size[1]))
        self.meshes = scene.meshes()
        ground = scene.ground_mesh()
        self.ground = ground
        self._vbos: dict[int, tuple[object, object, int]] = {}
        self._programs: dict[tuple, object] = {}
        self._program_graphs: dict[tuple, CompiledGraph] = {}
        self._linked = LinkedPrograms()  # by text: a save relinks only the passes it changed
        self._lifted = LiftedPrograms()  # the literal values each program key draws with
        self._drawn: dict[tuple, tuple[CompiledGraph, str, frozenset[str]]] = {}
        self._culled: dict[tuple[int, str], tuple[Mesh, Mesh]] = {}
        self.shadow_reuse = ShadowReuse()  # used under reuse_shadow_map
        env = scene.environment_model()
        self.env_faces = env_cache.prefiltered_mips(env, CUBE_SIZE, CUBE_LEVELS)  # kept across processes
        self.cube = self._cubemap(self.env_faces)
        probes = scene.reflection_probes.probes if scene.reflection_probes is not None else ()
        # Each probe captured the environment, tinted: its own cubemap (unity_SpecCube0 / 1).
        self.probe_cubes = [self.cube if p.tint == (1.0, 1.0, 1.0) else
                            self._cubemap([faces * np.asarray(p.tint) for faces in self.env_faces]) for p in probes]
        self.sh = self._sh()
        self.ground_graph = compile_graph(load_graph_text(GROUND_GRAPH, "<preview ground>"), PREVIEW_PROFILE)
        self.lightmap, self.shadowmask, self.lightmap_direction = self._lightmaps()
        self.white = self._texture1(UNITY_TEXTURE_DEFAULTS["white"])
        self.cookies = self._cookie_textures()
        self.ssao = None  # (texture, direct lighting strength) while a frame uses SSAO
        self._textures: dict[tuple, object] = {}
        self._materials: dict[int, MaterialSettings] = {}  # by id(cg): --set values (render/material.py)
        self.time = float(scene.time)  # seconds: _Time = (t/20, t, 2t, 3t), as URP sets it
        self._screen_shadow = None  # the resolved screen-space shadow texture while a frame renders
        # The previous frame's time, for the MotionVectors pass (_LastTimeParameters); None: one
        # 60 Hz frame before ``time``. The preview's camera and objects stand still, so last
        # frame's matrices are this frame's.
        self.previous_time: float | None = None

    # ---- resources -------------------------------------------------------------------------
    def _texture1(self, rgba) -> object:
        t = self.ctx.texture((1, 1), 4, np.asarray(rgba, dtype="f4").tobytes(), dtype="f4")
        return t

    def _cubemap(self, mips) -> object:
        """A cubemap whose mip m holds the environment prefiltered for URP's roughness of mip m."""
        ctx = self.ctx
        size = mips[0].shape[1]
        cube = ctx.texture_cube((size, size), 3, None, dtype="f4")
        for face in range(6):
            cube.write(face, np.ascontiguousarray(mips[0][face], dtype="f4").tobytes())
        # moderngl writes only mip 0 of a cube; the prefiltered levels go through GL directly,
        # each allocated with its data (generating mipmaps first only to overwrite them made
        # llvmpipe compile a blit shader: a few tenths of a second of a first frame).
        cube.use(0)
        gl = libgl()
        gl.glTexParameteri(_GL_TEXTURE_CUBE_MAP, _GL_TEXTURE_BASE_LEVEL, 0)
        gl.glTexParameteri(_GL_TEXTURE_CUBE_MAP, _GL_TEXTURE_MAX_LEVEL, len(mips) - 1)
        for level, faces in enumerate(mips[1:], start=1):
            for face in range(6):
                data = np.ascontiguousarray(faces[face], dtype="f4")
                gl.glTexImage2D(_GL_CUBE_POSITIVE_X + face, level, _GL_RGB32F, data.shape[1], data.shape[0], 0,
                                _GL_RGB, _GL_FLOAT, data.ctypes.data)
        cube.filter = (ctx.LINEAR_MIPMAP_LINEAR, ctx.LINEAR)
        return cube

    def _sh(self) -> dict[str, tuple]:
        radiance = self.scene.ambient_radiance()
        coeffs = np.asarray(self.scene.ambient.coefficients) if radiance is None else project_sh9(radiance)
        return {k: tuple(float(x) for x in v) for k, v in pack_unity_sh(coeffs).items()}

    def _lightmaps(self):
        """The lightmap, shadowmask and (directional lightmaps) direction textures, or Nones."""
        lm = self.scene.lightmap
        if lm is None:
            return None, None, None
        res = lm.resolution
        direction = None
        if lm.type == "image" and lm.path is not None:
            from PIL import Image


            with Image.open(lm.path) as im:
                light = srgb_to_linear(np.asarray(im.convert("RGB"), dtype=np.float64) / 255.0)
            mask = np.ones(light.shape[:2] + (4,))
            if lm.shadowmask_path is not None:
                with Image.open(lm.shadowmask_path) as im:
                    mask = np.asarray(im.convert("RGBA"), dtype=np.float64) / 255.0
            if lm.direction_path is not None:  # Unity imports the _dir texture as linear data
                with Image.open(lm.direction_path) as im:
                    direction = (np.asarray(im.convert("RGBA"), dtype=np.float64) / 255.0)[::-1]
            light, mask = light[::-1], mask[::-1]
        else:
            light, mask = procedural_lightmap(res, self.sh)
            if lm.directional:
                direction = procedural_lightmap_direction(res)
        light = light * lm.intensity
        h, w = light.shape[:2]
        lt = self.ctx.texture((w, h), 3, np.ascontiguousarray(light, dtype="f4").tobytes(), dtype="f4")
        mt = self.ctx.texture((mask.shape[1], mask.shape[0]), 4, np.ascontiguousarray(mask, dtype="f4").tobytes(),
                              dtype="f4")
        dt = None
        if direction is not None:
            dt = self.ctx.texture((direction.shape[1], direction.shape[0]), 4,
                                  np.ascontiguousarray(direction, dtype="f4").tobytes(), dtype="f4")
        return lt, mt, dt

    def _cookie_textures(self) -> dict:
        """The main light's cookie texture and the additional lights' cookie atlas (one
        COOKIE_SLOT-square rect per cookie, left to right, RGB: an alpha or red cookie is
        spread to RGB), with each additional light's rect by its index in ``additional_lights``."""
        ctx = self.ctx
        out: dict = {"main": None, "atlas": None, "rects": {}}
        main = self.scene.main_light
        if main is not None and main.cookie is not None:
            img = load_cookie(main.cookie.path)
            tex = ctx.texture((img.shape[1], img.shape[0]), 4, np.ascontiguousarray(img, dtype="f4").tobytes(),
                              dtype="f4")
            tex.repeat_x = tex.repeat_y = True
            out["main"] = (tex, COOKIE_FORMATS[main.cookie.channels])
        cookies = [(i, lt.cookie) for i, lt in enumerate(self.scene.additional_lights[:8]) if lt.cookie is not None]
        if cookies:
            atlas = np.zeros((COOKIE_SLOT, COOKIE_SLOT * len(cookies), 4), dtype=np.float32)
            for k, (i, cookie) in enumerate(cookies):
                img = load_cookie(cookie.path, COOKIE_SLOT)
                rgb = {"rgb": img[..., :3], "alpha": img[..., 3:4].repeat(3, 2), "red": img[..., 0:1].repeat(3, 2)}
                atlas[:, k * COOKIE_SLOT:(k + 1) * COOKIE_SLOT, :3] = rgb[cookie.channels]
                atlas[:, k * COOKIE_SLOT:(k + 1) * COOKIE_SLOT, 3] = 1.0
                out["rects"][i] = (1.0 / len(cookies), 1.0, k / len(cookies), 0.0)
            tex = ctx.texture((atlas.shape[1], atlas.shape[0]), 4, atlas.tobytes(), dtype="f4")
            tex.repeat_x = tex.repeat_y = False
            out["atlas"] = tex
        return out

    def set_material(self, cg: CompiledGraph, settings: MaterialSettings) -> None:
        """Draw ``cg`` with these property values and textures instead of the defaults (its
        keyword overrides travel as ``render``'s ``overrides``)."""
        self._materials[id(cg)] = settings

    def texture_for(self, cg: CompiledGraph, name: str) -> object:
        prop = cg.graph.properties[name]
        state = cg.builder.samplers.get(name, {"filter": "linear", "wrap": "repeat"})
        material = self._materials.get(id(cg))
        path = material.textures.get(name) if material is not None else None
        path = path or getattr(prop, "file", None)
        key = (path, prop.default, state["filter"], state["wrap"], os.path.dirname(cg.graph.path), prop.type,
               prop.flipbook)
        if key not in self._textures and prop.type != "texture2d":
            full = os.path.join(os.path.dirname(cg.graph.path), path) if path else None
            self._textures[key] = kind_texture(self.ctx, prop, full, UNITY_TEXTURE_DEFAULTS[prop.default], state)
        if key not in self._textures:
            if path:
                tex = load_texture(self.ctx, os.path.join(os.path.dirname(cg.graph.path), path), prop)
            else:
                tex = self._texture1(UNITY_TEXTURE_DEFAULTS[prop.default])
            ctx = self.ctx
            # Unity imports textures with mipmaps: Point, Bilinear (nearest mip) or Trilinear.
            if path:
                tex.build_mipmaps()
            minify = {"point": ctx.NEAREST_MIPMAP_NEAREST, "linear": ctx.LINEAR_MIPMAP_NEAREST,
                      "trilinear": ctx.LINEAR_MIPMAP_LINEAR}[state["filter"]] if path else ctx.LINEAR
            tex.filter = (ctx.NEAREST if state["filter"] == "point" and not path else minify,
                          ctx.NEAREST if state["filter"] == "point" else ctx.LINEAR)
            tex.repeat_x = tex.repeat_y = state["wrap"] != "clamp"
            self._textures[key] = tex
        return self._textures[key]

    def _vao(self, prog, mesh: Mesh):
        if "unity_RendererBounds_Min" in prog or "unity_RendererBounds_Max" in prog:
            set_renderer_bounds(prog, mesh)
        key = id(mesh)
        if key not in self._vbos:
            vbo = self.ctx.buffer(np.ascontiguousarray(mesh.interleaved(), dtype="f4").tobytes())
            ibo = self.ctx.buffer(np.ascontiguousarray(mesh.indices, dtype="u4").tobytes())
            self._vbos[key] = (vbo, ibo, mesh.indices.size)
        vbo, ibo, _count = self._vbos[key]
        fmt, names = [], []
        for name, f in ATTRIBUTES:
            n = int(f[0])
            if name in prog:
                fmt.append(f)
                names.append(name)
            else:
                fmt.append(f"{n * 4}x")
        return self.ctx.vertex_array(getattr(prog, "program", prog), [(vbo, " ".join(fmt), *names)],
                                     index_buffer=ibo, index_element_size=4)

    def program(self, cg: CompiledGraph, pass_name: str, keywords: frozenset[str]):
        """The pass's program for exactly ``keywords`` (a variant from ``variants.pass_variant``)."""
        key = (id(cg), pass_name, keywords, self.precision)
        self._drawn.setdefault(key, (cg, pass_name, keywords))
        if key in self._programs and self._program_graphs.get(key) is cg:
            return self._lifted.apply(key, self._programs[key])
        if len(self._program_graphs) > MAX_PROGRAMS:  # a long watch: let old graphs go
            self._program_graphs.clear()
            self._lifted.forget()
        if self.language == "hlsl":
            self._programs[key] = pass_program(self.ctx, cg, pass_name, keywords)
        else:
            progs = glsl_programs(cg, {pass_name: set(keywords)}, only=pass_name, precision=self.precision)
            if self.lift_constants and self.precision == "float":  # watch: numbers as uniforms
                self._programs[key] = self._lifted.program(self._linked, self.ctx, key, progs[pass_name])
            else:
                self._programs[key] = self._linked.program(self.ctx, progs[pass_name])
        self._program_graphs[key] = cg  # an id() is reused once its graph is freed: check it is this one
        return self._lifted.apply(key, self._programs[key])

    def release_programs(self) -> None:
        """Release every program this renderer has linked. A run that draws many variants
        (``check --execute``, the tests that draw every kept variant) links a program per
        variant and pass, and llvmpipe keeps each one's machine code: about 15 MB for a forward
        pass, so 800 variants in two languages would take tens of gigabytes. Releasing between
        variants keeps such a run's memory flat; the next draw links what it needs again."""
        released: set[int] = set()
        for prog in [*self._programs.values(), *self._linked.programs()]:
            gl = getattr(prog, "program", prog)
            if id(gl) not in released:
                released.add(id(gl))
                forget_triangle(gl)
                gl.release()
        self._programs.clear()
        self._program_graphs.clear()
        self._linked = LinkedPrograms()
        self._lifted = LiftedPrograms()
        forget_pass_programs(self.ctx)

    # ---- uniforms --------------------------------------------------------------------------
    def material_uniforms(self, prog, cg: CompiledGraph, first_unit: int, base_color=None) -> int:
        self.ctx.clear_samplers()  # the last draw's inline sampler states (render/samplers.py)
        unit = first_unit
        material = self._materials.get(id(cg))
        values = material.values if material is not None else {}
        for p in cg.graph.properties.values():
            if p.is_texture:
                if p.name in prog:
                    self.texture_for(cg, p.name).use(unit)
                    prog[p.name].value = unit
                    unit += 1
                if p.name + "_ST" in prog:
                    prog[p.name + "_ST"].value = (1.0, 1.0, 0.0, 0.0)
                if p.name + "_TexelSize" in prog:  # as Unity sets it: (1/w, 1/h, w, h)
                    prog[p.name + "_TexelSize"].value = texel_size(self.texture_for(cg, p.name))
                continue
            if p.name not in prog:
                continue
            v = stored_value(p, values.get(p.name, p.default), self.precision)
            prog[p.name].value = tuple(float(x) for x in v) if isinstance(v, (list, tuple)) else \
                int(v) if p.type == "int" else float(v)
        unit = bind_inline_samplers(self.ctx, prog, cg, lambda name: self.texture_for(cg, name), unit)
        unit = bind_model_textures(self.ctx, prog, cg, unit)
        if base_color is not None and "_BaseColor" in prog:
            prog["_BaseColor"].value = (*base_color, 1.0)
        for fp in feature_properties():  # feature properties the graph leaves out
            if fp.name in prog and fp.name not in cg.graph.properties:
                prog[fp.name].value = float(fp.default)
        for name, v in values.items():  # --set on what the graph does not declare: features, toggles, enums
            if name in prog and name not in cg.graph.properties:
                prog[name].value = float(v)
        return unit

    def frame_uniforms(self, prog, view: np.ndarray, proj: np.ndarray, cam_pos: np.ndarray) -> None:
        w, h = self.size
        set_ = _setter(prog)
        set_("unity_ObjectToWorld", _mat_bytes(np.eye(4)))
        set_("unity_WorldToObject", _mat_bytes(np.eye(4)))
        set_("unity_MatrixV", _mat_bytes(view))
        set_("unity_MatrixVP", _mat_bytes(proj @ view))
        set_("unity_WorldTransformParams", (0.0, 0.0, 0.0, 1.0))
        set_("_WorldSpaceCameraPos", tuple(float(x) for x in cam_pos))
        set_("_ScreenParams", (float(w), float(h), 1.0 + 1.0 / w, 1.0 + 1.0 / h))
        cam = self.scene.camera
        set_("_ProjectionParams", (1.0, float(cam.near), float(cam.far), 1.0 / float(cam.far)))
        # URP's ScriptableRenderer: (orthographicSize * aspect, orthographicSize, 0, isOrthographic);
        # the preview's camera is a perspective one with Unity's default orthographic size.
        set_("unity_OrthoParams", (ORTHOGRAPHIC_SIZE * w / h, ORTHOGRAPHIC_SIZE, 0.0, 0.0))
        # Unity's for a [0, 1] depth buffer that is not reversed (GL): Linear01Depth, LinearEyeDepth.
        ratio = float(cam.far) / float(cam.near)
        set_("_ZBufferParams", (1.0 - ratio, ratio, (1.0 - ratio) / float(cam.far), ratio / float(cam.far)))
        t = self.time
        set_("_Time", (t / 20.0, t, 2.0 * t, 3.0 * t))
        tp = t - 1.0 / 60.0 if self.previous_time is None else float(self.previous_time)
        set_("_LastTimeParameters", (tp, math.sin(tp), math.cos(tp), 0.0))
        set_("unity_MatrixPreviousM", _mat_bytes(np.eye(4)))
        set_("_PrevViewProjMatrix", _mat_bytes(proj @ view))
        set_("_NonJitteredViewProjMatrix", _mat_bytes(proj @ view))
        set_("unity_MotionVectorsParams", (0.0, 1.0, 0.0, 0.0))  # no last-position stream; motion on
        set_("unity_LightmapST", (1.0, 1.0, 0.0, 0.0))
        set_("unity_DynamicLightmapST", (1.0, 1.0, 0.0, 0.0))
        set_("_MeshRenderingLayer", 1)
        set_("unity_ProbesOcclusion", (1.0, 1.0, 1.0, 1.0))
        for k, v in self.sh.items():
            set_(k, v)
        for name, value in reflection_probe_uniforms(self.scene).items():
            set_(name, value)
        fog = self.scene.fog
        if fog is not None:
            set_("unity_FogParams", fog_params(fog))
            set_("unity_FogColor", (*fog.color, 1.0))

    def light_uniforms(self, prog, main_shadow: ShadowMap | None,
                       atlas: dict | None, clustered: bool = False) -> None:
        """``clustered``: the program walks Forward+ clusters; the additional lights are then
        uploaded directional first, as URP orders them, with the cluster data."""
        set_ = _setter(prog)
        main = self.scene.main_light
        if main is not None:
            set_("_MainLightPosition", (*[float(x) for x in main.to_light], 0.0))
            set_("_MainLightColor", (*[float(x) for x in main.radiance], 1.0))
        else:
            set_("_MainLightPosition", (0.0, 1.0, 0.0, 0.0))
            set_("_MainLightColor", (0.0, 0.0, 0.0, 1.0))
        set_("_MainLightLayerMask", 0xFFFFFFFF)
        set_("_SubtractiveShadowColor", subtractive_shadow_color(self.scene))
        set_("_MainLightOcclusionProbes", (1.0, 0.0, 0.0, 0.0) if self.scene.lightmap is not None else
             (0.0, 0.0, 0.0, 0.0))
        if main_shadow is not None:
            s = main.shadow
            # URP's last entry (and any cascade not rendered) maps everything out of range (no shadow).
            if main_shadow.cascades:
                mats = main_shadow.cascades + [np.zeros((4, 4))] * (5 - len(main_shadow.cascades))
            else:
                mats = [main_shadow.world_to_shadow] * 4 + [np.zeros((4, 4))]
            _set_array(prog, "_MainLightWorldToShadow", [np.asarray(m).T for m in mats])
            self._cascade_uniforms(set_, main_shadow)
            scale, bias = shadow_fade(s.distance, s.fade_border)
            set_("_MainLightShadowParams", (float(s.strength), soft_shadow_param(main), scale, bias))
            w, h = main_shadow.size
            set_("_MainLightShadowmapSize", (1.0 / w, 1.0 / h, float(w), float(h)))
            offset0, offset1 = low_quality_offsets(w, h)
            set_("_MainLightShadowOffset0", offset0)
            set_("_MainLightShadowOffset1", offset1)
        else:
            set_("_MainLightShadowParams", (0.0, 0.0, 0.0, 1.0))
        lights = self.scene.additional_lights[:8]
        order = additional_light_order(lights, clustered)
        if clustered:
            for name, value in forward_plus_uniforms(lights, self.size, self.scene.camera).items():
                if isinstance(value, np.ndarray):
                    _set_array(prog, name, value, dtype="u4")
                else:
                    set_(name, value)
        set_("_AdditionalLightsCount", len(lights))
        self._cookie_uniforms(prog, lights, order)
        pos, col, att, spot, occ, masks = [], [], [], [], [], []
        for lt in (lights[i] for i in order):
            if lt.type == "directional":
                pos.append((*[float(x) for x in lt.to_light], 0.0))
            else:
                pos.append((*[float(x) for x in lt.position], 1.0))
            # a: 1 marks a Mixed light baked in Subtractive mode, which Forward+ skips
            # (FORWARD_PLUS_SUBTRACTIVE_LIGHT_CHECK); the preview's lights are realtime.
            col.append((*[float(x) for x in lt.radiance], 0.0))
            att.append(attenuation(lt))
            d = lt.direction if lt.direction is not None else (0.0, -1.0, 0.0)
            spot.append((-float(d[0]), -float(d[1]), -float(d[2]), 0.0))
            occ.append((0.0, 0.0, 0.0, 0.0))
            masks.append(0xFFFFFFFF)
        pad = 8 - len(lights)
        _set_array(prog, "_AdditionalLightsPosition", pos + [(0.0, 0.0, 0.0, 1.0)] * pad)
        _set_array(prog, "_AdditionalLightsColor", col + [(0.0, 0.0, 0.0, 0.0)] * pad)
        _set_array(prog, "_AdditionalLightsAttenuation", att + [(0.0, 1.0, 0.0, 1.0)] * pad)
        _set_array(prog, "_AdditionalLightsSpotDir", spot + [(0.0, 0.0, 1.0, 0.0)] * pad)
        _set_array(prog, "_AdditionalLightsOcclusionProbes", occ + [(0.0, 0.0, 0.0, 0.0)] * pad)
        _set_array(prog, "_AdditionalLightsLayerMasks", masks + [0] * pad, dtype="u4")
        params = [(0.0, 0.0, 0.0, -1.0)] * 8
        mats = [np.eye(4)] * 8
        if atlas is not None:
            for j, i in enumerate(order):
                lt = lights[i]
                if i in atlas["first"]:
                    params[j] = (float(lt.shadow.strength), soft_shadow_param(lt),
                                 1.0 if lt.type == "point" else 0.0, float(atlas["first"][i]))
            for j, m in enumerate(atlas["matrices"][:8]):
                mats[j] = m
            set_("_AdditionalShadowFadeParams", (*additional_shadow_fade(self.scene), 0.0, 0.0))
            w, h = atlas["size"]
            set_("_AdditionalShadowmapSize", (1.0 / w, 1.0 / h, float(w), float(h)))
            offset0, offset1 = low_quality_offsets(w, h)
            set_("_AdditionalShadowOffset0", offset0)
            set_("_AdditionalShadowOffset1", offset1)
        _set_array(prog, "_AdditionalShadowParams", params)
        _set_array(prog, "_AdditionalLightsWorldToShadow", [np.asarray(m).T for m in mats])

    def _cascade_uniforms(self, set_, main_shadow: ShadowMap) -> None:
        """URP's ``_CascadeShadowSplitSpheres0..3`` and ``_CascadeShadowSplitSphereRadii`` (radii
        squared; 0 where there is no cascade). The single-cascade map's sphere bounds the scene, so
        a ``_MAIN_LIGHT_SHADOWS_CASCADE`` variant forced on still finds cascade 0."""
        spheres = main_shadow.spheres or [self.scene_bounds()]
        radii = [0.0] * 4
        for i in range(4):
            center, radius = spheres[i] if i < len(spheres) else (np.zeros(3), 0.0)
            set_(f"_CascadeShadowSplitSpheres{i}", (*[float(c) for c in center], float(radius)))
            radii[i] = float(radius) ** 2 if i < len(spheres) else 0.0
        set_("_CascadeShadowSplitSphereRadii", tuple(radii))
    def _cookie_uniforms(self, prog, lights: list, order: list[int]) -> None:
        """URP's cookie uniforms (LightCookieInput.hlsl) for the main light and, in upload
        ``order``, the additional lights."""
        set_ = _setter(prog)
        main = self.scene.main_light
        if self.cookies["main"] is not None and main is not None:
            set_("_MainLightCookieTextureFormat", float(self.cookies["main"][1]))
            set_("_MainLightWorldToLight", _mat_bytes(cookie_world_to_light(main)))
        else:
            set_("_MainLightCookieTextureFormat", -1.0)
        set_("_AdditionalLightsCookieAtlasTextureFormat", float(COOKIE_FORMATS["rgb"]))
        bits, rects, types, mats = 0, [], [], []
        for j, i in enumerate(order):
            lt = lights[i]
            if i in self.cookies["rects"]:
                bits |= 1 << j
            rects.append(self.cookies["rects"].get(i, (0.0, 0.0, 0.0, 0.0)))
            types.append(float(UNITY_LIGHT_TYPES[lt.type]))
            mats.append(np.asarray(cookie_world_to_light(lt)).T)
        pad = 8 - len(order)
        _set_array(prog, "_AdditionalLightsCookieEnableBits", [bits], dtype="u4")
        _set_array(prog, "_AdditionalLightsCookieAtlasUVRects", rects + [(0.0, 0.0, 0.0, 0.0)] * pad)
        _set_array(prog, "_AdditionalLightsLightTypes", types + [0.0] * pad)
        _set_array(prog, "_AdditionalLightsWorldToLights", mats + [np.eye(4)] * pad)

    # ---- passes ----------------------------------------------------------------------------
    def draw_list(self, cg: CompiledGraph):
        """(graph, mesh, albedo) of every draw; each mesh in the form the graph's cull draws
        (``Mesh.for_cull``: no doubled faces under ``cull: off``), for shadow casters and forward."""
        cull = cg.graph.surface.cull
        items = [(cg, self._for_cull(m, cull), None) for m in self.meshes]
        if self.ground is not None:
            items.append((self.ground_graph, self._for_cull(self.ground, self.ground_graph.graph.surface.cull),
                          self.scene.ground.albedo))
        return items

    def _for_cull(self, mesh: Mesh, cull: str) -> Mesh:
        # Kept for the renderer's life: vertex buffers are cached by mesh identity.
        key = (id(mesh), cull)
        if key not in self._culled:
            self._culled[key] = (mesh, mesh.for_cull(cull))
        return self._culled[key][1]

    def scene_bounds(self) -> tuple[np.ndarray, float]:
        pts = np.concatenate([m.positions for m in self.meshes + ([self.ground] if self.ground is not None else [])])
        lo, hi = pts.min(0), pts.max(0)
        center = (lo + hi) / 2
        return center, float(np.linalg.norm(hi - lo) / 2) + 1e-3

    def main_shadow(self, cg: CompiledGraph, keywords: frozenset[str],
                    overrides: dict[str, bool] | None = None) -> ShadowMap | None:
        main = self.scene.main_light
        if main is None or not main.casts_shadows or not ({"_MAIN_LIGHT_SHADOWS", "_MAIN_LIGHT_SHADOWS_CASCADE",
                                                           SCREEN_SHADOWS} & keywords):
            return None
        s = main.shadow
        if s.cascades > 1:
            return self._cascaded_shadow(cg, keywords, overrides)
        center, radius = self.scene_bounds()
        to_light = np.asarray(main.to_light)
        eye = center + to_light * radius * 2.0
        view = look_at(eye, center, np.array([0.0, 1.0, 0.0]))
        proj = ortho(radius, radius, radius * 0.5, radius * 3.5)
        bias = shadow_bias(s, 2.0 * radius, main.shadows == "soft")
        sm = self._render_depth(cg, view, proj, (s.resolution, s.resolution), s.depth_bits, bias, to_light, None,
                                keywords, overrides)
        sm.world_to_shadow = TEXTURE_FROM_CLIP @ proj @ view
        return sm

    def _cascaded_shadow(self, cg: CompiledGraph, keywords: frozenset[str],
                         overrides: dict[str, bool] | None) -> ShadowMap:
        """URP's cascaded main-light shadow: one tile per cascade in one atlas
        (:func:`cascade_atlas`), each an orthographic view of its culling sphere
        (:func:`cascade_spheres`) deep enough to hold every caster of the scene."""
        main = self.scene.main_light
        s = main.shadow
        w, h = self.size
        # URP clamps the shadow distance to the camera's far plane.
        spheres = cascade_spheres(self.scene.camera, w / h, min(s.distance, self.scene.camera.far), s.splits)
        tile, atlas_size, offsets = cascade_atlas(s.resolution, s.cascades)
        to_light = np.asarray(main.to_light, dtype=np.float64)
        lo, hi = self._bounds_box()
        corners = np.array([[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])])
        tile_settings = replace(s, resolution=tile)
        depth = self.ctx.depth_texture(atlas_size)
        fbo = self.ctx.framebuffer(depth_attachment=depth)
        fbo.use()
        fbo.clear(depth=1.0)
        mats = []
        bias = (0.0, 0.0)
        for (center, radius), (ox, oy) in zip(spheres, offsets, strict=True):
            along = (corners - center) @ to_light
            toward, away = max(float(along.max()), radius), max(float(-along.min()), radius)
            eye = center + to_light * (toward + 0.1)
            view = look_at(eye, center, np.array([0.0, 1.0, 0.0]))
            proj = ortho(radius, radius, 0.05, toward + 0.1 + away)
            bias = shadow_bias(tile_settings, 2.0 * radius, main.shadows == "soft")
            self.ctx.viewport = (ox, oy, tile, tile)
            self._draw_casters(cg, view, proj, bias, to_light, None, keywords, overrides)
            place = np.array([[tile / atlas_size[0], 0, 0, ox / atlas_size[0]],
                              [0, tile / atlas_size[1], 0, oy / atlas_size[1]], [0, 0, 1, 0], [0, 0, 0, 1]])
            mats.append(place @ TEXTURE_FROM_CLIP @ proj @ view)
        sm = self._finish_depth(depth, fbo, atlas_size, s.depth_bits, bias)
        sm.world_to_shadow, sm.cascades, sm.spheres = mats[0], mats, spheres
        return sm

    def _bounds_box(self) -> tuple[np.ndarray, np.ndarray]:
        pts = np.concatenate([m.positions for m in self.meshes + ([self.ground] if self.ground is not None else [])])
        return pts.min(0).astype(np.float64), pts.max(0).astype(np.float64)

    def additional_shadows(self, cg: CompiledGraph, keywords: frozenset[str],
                           overrides: dict[str, bool] | None = None) -> dict | None:
        if "_ADDITIONAL_LIGHT_SHADOWS" not in keywords:
            return None
        lights = self.scene.additional_lights[:8]
        slices = []  # (light index, view, proj)
        first: dict[int, int] = {}
        for i, lt in enumerate(lights):
            if not lt.casts_shadows or lt.type == "directional":
                continue
            first[i] = len(slices)
            p = np.asarray(lt.position, dtype=np.float64)
            near = lt.shadow.near_plane
            if lt.type == "spot":
                d = np.asarray(lt.direction, dtype=np.float64)
                slices.append((i, look_at(p, p + d, np.array([0.0, 1.0, 0.0])),
                               perspective(lt.spot_angle, 1.0, near, lt.range)))
            else:
                # Faces in CL_CubeMapFaceID order: +X, -X, +Y, -Y, +Z, -Z (direction light -> pixel).
                for axis in np.eye(3)[[0, 0, 1, 1, 2, 2]] * np.array([[1], [-1], [1], [-1], [1], [-1]]):
                    up = np.array([0.0, 1.0, 0.0]) if abs(axis[1]) < 0.5 else np.array([0.0, 0.0, 1.0])
                    slices.append((i, look_at(p, p + axis, up), perspective(90.0, 1.0, near, lt.range)))
        if not slices:
            return None
        res = max(lights[i].shadow.resolution for i in first) // 2
        cols = math.ceil(math.sqrt(len(slices)))
        rows = math.ceil(len(slices) / cols)
        atlas_size = (res * cols, res * rows)
        depth = self.ctx.depth_texture(atlas_size)
        fbo = self.ctx.framebuffer(depth_attachment=depth)
        fbo.use()
        fbo.clear(depth=1.0)
        mats = []
        prev_viewport = self.ctx.viewport
        for k, (i, view, proj) in enumerate(slices):
            cx, cy = k % cols, k // cols
            self.ctx.viewport = (cx * res, cy * res, res, res)
            lt = lights[i]
            frustum = math.tan(math.radians(lt.spot_angle if lt.type == "spot" else 90.0) / 2) * lt.range
            # URP's GetShadowBias takes the slice's own resolution (the tile), not the light's setting.
            bias = shadow_bias(replace(lt.shadow, resolution=res), frustum, lt.shadows == "soft", lt.type)
            self._draw_casters(cg, view, proj, bias, None, np.asarray(lt.position, dtype=np.float64), keywords,
                               overrides)
            tile = np.array([[cols and 1.0 / cols, 0, 0, cx / cols], [0, 1.0 / rows, 0, cy / rows], [0, 0, 1, 0],
                             [0, 0, 0, 1]])
            mats.append(tile @ TEXTURE_FROM_CLIP @ proj @ view)
        self.ctx.viewport = prev_viewport
        # A raw copy without compare mode, as the main light's (skin's spot-light deep scattering).
        raw = self.ctx.texture(atlas_size, 1, depth.read(), dtype="f4")
        raw.filter = (self.ctx.NEAREST, self.ctx.NEAREST)
        depth.compare_func = "<="
        depth.filter = (self.ctx.LINEAR, self.ctx.LINEAR)
        depth.repeat_x = depth.repeat_y = False  # URP samples its atlases with sampler_LinearClampCompare
        return {"texture": depth, "raw": raw, "first": first, "matrices": mats, "fbo": fbo, "size": atlas_size}

    def _draw_casters(self, cg, view, proj, bias, to_light, light_pos, keywords, overrides=None):
        ctx = self.ctx
        ctx.enable(ctx.DEPTH_TEST)
        # URP turns _CASTING_PUNCTUAL_LIGHT_SHADOW on while it renders spot/point shadow slices.
        on = set(keywords) | ({"_CASTING_PUNCTUAL_LIGHT_SHADOW"} if light_pos is not None else set())
        for g, mesh, albedo in self.draw_list(cg):
            if not g.graph.surface.cast_shadows:
                continue  # cast_shadows: false: the shader has no ShadowCaster pass
            # The ShadowCaster pass culls like the material (URP: Cull [_Cull]); drawing the back
            # faces of two-sided cards would let the normal bias push them in front of the front.
            _cull(ctx, g.graph.surface.cull)
            prog = self.program(g, "ShadowCaster", pass_variant(g, "ShadowCaster", on, overrides))
            set_ = _setter(prog)
            self.frame_uniforms(prog, view, proj, np.zeros(3))
            self.material_uniforms(prog, g, 0, albedo)
            set_("_ShadowBias", (float(bias[0]), float(bias[1]), 0.0, 0.0))
            if to_light is not None:
                set_("_LightDirection", tuple(float(x) for x in to_light))
            if light_pos is not None:
                set_("_LightPosition", tuple(float(x) for x in light_pos))
            self._vao(prog, mesh).render()

    def _render_depth(self, cg, view, proj, size, bits, bias, to_light, light_pos, keywords,
                      overrides=None) -> ShadowMap:
        ctx = self.ctx
        depth = ctx.depth_texture(size)  # moderngl picks a 24/32-bit float depth format
        fbo = ctx.framebuffer(depth_attachment=depth)
        fbo.use()
        fbo.clear(depth=1.0)
        ctx.viewport = (0, 0, *size)
        self._draw_casters(cg, view, proj, bias, to_light, light_pos, keywords, overrides)
        return self._finish_depth(depth, fbo, size, bits, bias)

    def _finish_depth(self, depth, fbo, size, bits, bias) -> ShadowMap:
        """A rendered depth map as the forward pass samples it: quantised to 16 bits if asked, a
        raw copy without compare mode, clamped bilinear comparison."""
        ctx = self.ctx
        if bits == 16:
            # Emulate a 16-bit depth buffer by quantising what was rendered (unorm16).
            data = np.frombuffer(depth.read(), dtype="f4")
            data = np.round(data * 65535.0) / 65535.0
            depth.write(data.astype("f4").tobytes())
        raw = ctx.texture(size, 1, depth.read(), dtype="f4")
        raw.filter = (ctx.NEAREST, ctx.NEAREST)
        depth.compare_func = "<="
        depth.filter = (ctx.LINEAR, ctx.LINEAR)
        depth.repeat_x = depth.repeat_y = False
        fbo.release()
        return ShadowMap(depth, raw, np.eye(4), size, bias)

    def render(self, cg: CompiledGraph, keywords: frozenset[str], overrides: dict[str, bool] | None = None) -> Frame:
        """``keywords``: the pipeline keywords on (:func:`scene_keywords`); ``overrides``: the
        ``--variant`` values, of which each graph takes its own keywords'."""
        ctx = self.ctx
        self._drawn = {}
        t0 = time.perf_counter()
        main_sm = self.shadow_reuse.main_shadow(self, cg, keywords, overrides) if self.reuse_shadow_map else \
            self.main_shadow(cg, keywords, overrides)
        atlas = self.additional_shadows(cg, keywords, overrides)
        t1 = time.perf_counter()
        w, h = self.size
        self._screen_shadow = self._resolve_screen_shadow(cg, keywords, main_sm, atlas)
        screen_shadow = None if self._screen_shadow is None else \
            np.frombuffer(self._screen_shadow.read(), dtype=np.float32).reshape(h, w, 4)[::-1, :, 0].copy()
        cam = self.scene.camera
        self.ssao = self._ssao_pass(cg, keywords, overrides, cam.view_matrix(), cam.projection_matrix(w / h))
        fbo, (color,), depth, view, proj = self._camera_target(1)
        self._background(view, proj)
        items = self.draw_list(cg)
        stencil = gl_state.attach_depth_stencil(fbo, self.size) if gl_state.uses_stencil(
            [g for g, _m, _a in items]) else None
        ctx.enable(ctx.DEPTH_TEST)
        forward = pass_variant(cg, "ForwardLit", keywords, overrides)
        cam_pos = np.asarray(self.scene.camera.position, dtype=np.float64)
        # URP's ScreenSpaceShadowsPostPass switches back to the shadow-map keywords before the
        # transparent queue.
        transparent_keywords = screen_shadow_post_keywords(self.scene, keywords)
        self._scene_copy = None
        copy_scene = any(pass_scene_reads(g.passes["ForwardLit"]) for g, _m, _a in items)
        for g, mesh, albedo in draw_order(items, cam_pos):
            if copy_scene and self._scene_copy is None and g.graph.surface.transparent:
                self._scene_copy = self._copy_scene(fbo)
            _cull(ctx, g.graph.surface.cull)
            _blend(ctx, fbo, g.graph.surface)
            gl_state.apply_forward_state(ctx, fbo, g.graph.surface)
            kws = transparent_keywords if g.graph.surface.transparent else keywords
            variant = pass_variant(g, "ForwardLit", kws, overrides)
            prog = self.program(g, "ForwardLit", variant)
            self._draw_lit(prog, g, mesh, albedo, view, proj, main_sm, atlas, variant)
            gl_state.reset(ctx, fbo)
        if stencil is not None:
            gl_state.release_renderbuffer(stencil)
        if self._scene_copy is not None:
            for obj in self._scene_copy:
                obj.release()
            self._scene_copy = None
        ctx.disable(ctx.CULL_FACE | ctx.BLEND)
        fbo.depth_mask = True
        ctx.finish()
        t2 = time.perf_counter()
        img = np.frombuffer(color.read(), dtype=np.float32).reshape(h, w, 4)[::-1, :, :3].copy()
        fbo.release()
        color.release()
        depth.release()
        if atlas is not None:
            atlas["fbo"].release()
            atlas["texture"].release()
            atlas["raw"].release()
        self._release_screen_shadow()
        if self.ssao is not None:
            self.ssao[0].release()
            self.ssao = None
        return Frame(img, forward, main_sm, {"shadows": t1 - t0, "forward": t2 - t1,
                                             "readback": time.perf_counter() - t2}, list(self._drawn.values()),
                     screen_shadow)

    def render_debug(self, cg: CompiledGraph, keywords: frozenset[str], channel: str,
                     index: int = 0) -> tuple[np.ndarray, np.ndarray]:
        """Per pixel: a runtime quantity (``main_shadow``, ``additional_attenuation`` (distance
        attenuation, shadow, N.L of additional light ``index``), ``sh``, ``baked_gi``,
        ``shadowmask``, ``normal``, ``tangent``, ``cascade_index``, ``screen_space_shadow``, skin's
        ``deep_scattering`` and ``additional_deep_scattering`` (of light ``index``), the
        surface's ``base_color`` and alpha) and the
        world position, both (h, w, 4) float32, row 0 on top."""
        ctx = self.ctx
        main_sm = self.main_shadow(cg, keywords)
        atlas = self.additional_shadows(cg, keywords)
        prog = self._debug_program(cg, keywords, channel, index)
        w, h = self.size
        cam = self.scene.camera
        self.ssao = self._ssao_pass(cg, keywords, None, cam.view_matrix(), cam.projection_matrix(w / h))
        fbo, (value, position), depth, view, proj = self._camera_target(2)
        self._screen_shadow = self._resolve_screen_shadow(cg, keywords, main_sm, atlas)
        fbo.use()
        ctx.viewport = (0, 0, w, h)
        ctx.enable(ctx.DEPTH_TEST)
        ctx.disable(ctx.CULL_FACE)
        for _g, mesh, _albedo in self.draw_list(cg):
            self._draw_lit(prog, cg, mesh, None, view, proj, main_sm, atlas, keywords)
        out = [np.frombuffer(t.read(), dtype=np.float32).reshape(h, w, 4)[::-1].copy() for t in (value, position)]
        for t in (value, position, depth, fbo):
            t.release()
        self._release_screen_shadow()
        if self.ssao is not None:
            self.ssao[0].release()
            self.ssao = None
        return out[0], out[1]

    def _debug_program(self, cg: CompiledGraph, keywords: frozenset[str], channel: str, index: int = 0):
        """The forward vertex stage with ``debug.frag.j2``'s ``channel`` for ``keywords`` (and the
        graph's surface-type define, as its ForwardLit pass)."""
        key = (id(cg), "debug", channel, index, keywords)
        if key not in self._programs:
            env = environment()
            ctxvars = {"alpha_clip": cg.graph.surface.alpha_clip, "normal_ts": False, "has_emission": True,
                       **vertex_context(cg)}
            vbody = env.get_template("glsl/forward.vert.j2").render(**ctxvars)
            fbody = env.get_template("glsl/debug.frag.j2").render(channel=channel, index=index, **ctxvars)
            defines = sorted(set(keywords) | set(surface_defines(cg, "ForwardLit")))
            if not cg.graph.surface.receive_shadows:
                defines = receive_shadows_off(defines)
            self._programs[key] = self.ctx.program(
                vertex_shader=print_stage(cg, "ForwardLit", "vertex", defines, vbody, "debug"),
                fragment_shader=print_stage(cg, "ForwardLit", "fragment", defines, fbody, "debug"))
        return self._programs[key]

    def _resolve_screen_shadow(self, cg: CompiledGraph, keywords: frozenset[str], main_sm: ShadowMap | None,
                               atlas: dict | None):
        """URP's ScreenSpaceShadows pass under ``_MAIN_LIGHT_SHADOWS_SCREEN``: the main light's
        realtime shadow of the nearest opaque surface per pixel (URP reconstructs it from the
        depth prepass; here the opaque draws themselves evaluate it at their depth), sampled from
        the shadow map with the resolve shader's keywords (``_MAIN_LIGHT_SHADOWS`` or
        ``_MAIN_LIGHT_SHADOWS_CASCADE``). None when the scene has no screen-space shadows."""
        if SCREEN_SHADOWS not in keywords or main_sm is None:
            return None
        ctx = self.ctx
        resolve = screen_shadow_post_keywords(self.scene, keywords)
        fbo, (value, position), depth, view, proj = self._camera_target(2)
        fbo.clear(1.0, 1.0, 1.0, 1.0, depth=1.0)  # no surface: nothing shadowed
        ctx.enable(ctx.DEPTH_TEST)
        ctx.disable(ctx.BLEND)
        for g, mesh, albedo in self.draw_list(cg):
            if g.graph.surface.transparent:
                continue  # the depth prepass draws opaque (and alpha-tested) surfaces only
            _cull(ctx, g.graph.surface.cull)
            self._draw_lit(self._debug_program(g, resolve, "screen_space_shadow"), g, mesh, albedo, view, proj,
                           main_sm, atlas)
        ctx.disable(ctx.CULL_FACE)
        for t in (position, depth, fbo):
            t.release()
        value.filter = (ctx.NEAREST, ctx.NEAREST)  # URP samples it with sampler_PointClamp
        value.repeat_x = value.repeat_y = False
        return value

    def _release_screen_shadow(self) -> None:
        if getattr(self, "_screen_shadow", None) is not None:
            self._screen_shadow.release()
        self._screen_shadow = None

    def _ssao_pass(self, cg: CompiledGraph, keywords: frozenset[str], overrides, view, proj):
        """URP's SSAO feature: a depth prepass of the opaque draws (their DepthOnly pass), then
        :func:`ssao_from_depth`; (texture, direct lighting strength), or None without
        ``_SCREEN_SPACE_OCCLUSION``. A ``--variant`` that turns it on uses the SSAO defaults."""
        if "_SCREEN_SPACE_OCCLUSION" not in keywords:
            return None
        settings = self.scene.ssao or SSAO()
        ctx = self.ctx
        w, h = self.size
        depth = ctx.depth_texture((w, h))
        fbo = ctx.framebuffer(depth_attachment=depth)
        fbo.use()
        ctx.viewport = (0, 0, w, h)
        fbo.clear(depth=1.0)
        ctx.enable(ctx.DEPTH_TEST)
        ctx.disable(ctx.BLEND)
        cam_pos = np.asarray(self.scene.camera.position, dtype=np.float64)
        for g, mesh, albedo in self.draw_list(cg):
            if g.graph.surface.transparent:
                continue  # URP's depth prepass holds opaque surfaces only
            _cull(ctx, g.graph.surface.cull)
            prog = self.program(g, "DepthOnly", pass_variant(g, "DepthOnly", keywords, overrides))
            self.frame_uniforms(prog, view, proj, cam_pos)
            self.material_uniforms(prog, g, 0, albedo)
            self._vao(prog, mesh).render()
        ctx.disable(ctx.CULL_FACE)
        raw = np.frombuffer(depth.read(), dtype=np.float32).reshape(h, w)
        fbo.release()
        depth.release()
        ao = ssao_from_depth(raw, proj, settings)
        tex = ctx.texture((w, h), 1, np.ascontiguousarray(ao, dtype="f4").tobytes(), dtype="f4")
        tex.filter = (ctx.LINEAR, ctx.LINEAR)
        tex.repeat_x = tex.repeat_y = False
        return tex, settings.direct_lighting_strength

    def _camera_target(self, attachments: int):
        """A cleared float32 target of the preview's size seen through the scene camera:
        (framebuffer, colour textures, depth, view, projection)."""
        ctx = self.ctx
        w, h = self.size
        colors = [ctx.texture((w, h), 4, dtype="f4") for _ in range(attachments)]
        depth = ctx.depth_renderbuffer((w, h))
        fbo = ctx.framebuffer(color_attachments=colors, depth_attachment=depth)
        fbo.use()
        ctx.viewport = (0, 0, w, h)
        fbo.clear(0.0, 0.0, 0.0, 1.0 if attachments == 1 else 0.0, depth=1.0)
        cam = self.scene.camera
        return fbo, colors, depth, cam.view_matrix(), cam.projection_matrix(w / h)

    def _copy_scene(self, fbo) -> tuple:
        """URP's CopyColor and CopyDepth after the opaque queue: the camera target's colour and
        depth so far, as the transparent surfaces' ``_CameraOpaqueTexture`` and
        ``_CameraDepthTexture`` (bilinear colour, point depth, as URP samples them). Returns the
        textures and their framebuffer (released after the frame)."""
        ctx = self.ctx
        color = ctx.texture(self.size, 4, dtype="f4")
        depth = ctx.depth_texture(self.size)
        target = ctx.framebuffer(color_attachments=[color], depth_attachment=depth)
        ctx.copy_framebuffer(target, fbo)
        color.filter = (ctx.LINEAR, ctx.LINEAR)
        color.repeat_x = color.repeat_y = False
        depth.compare_func = ""  # read the depth value, not a comparison
        depth.filter = (ctx.NEAREST, ctx.NEAREST)
        depth.repeat_x = depth.repeat_y = False
        fbo.use()
        return color, depth, target

    def _draw_lit(self, prog, cg: CompiledGraph, mesh: Mesh, albedo, view, proj, main_sm, atlas,
                  keywords: frozenset[str] = frozenset()) -> None:
        """One mesh with everything a forward-style program (compiled for ``keywords``) reads bound."""
        self.frame_uniforms(prog, view, proj, np.asarray(self.scene.camera.position, dtype=np.float64))
        self.light_uniforms(prog, main_sm, atlas, bool(CLUSTER_KEYWORDS & keywords))
        unit = self.material_uniforms(prog, cg, 0, albedo)
        cubes = self.probe_cubes + [self.cube] * (2 - len(self.probe_cubes))
        unit = self._bind(prog, "unity_SpecCube0", cubes[0], unit)
        unit = self._bind(prog, "unity_SpecCube1", cubes[1], unit)
        unit = self._bind(prog, "_GlossyEnvironmentCubeMap", self.cube, unit)
        if getattr(self, "_scene_copy", None) is not None:  # drawn after the opaques: the copies
            unit = self._bind(prog, "_CameraOpaqueTexture", self._scene_copy[0], unit)
            unit = self._bind(prog, "_CameraDepthTexture", self._scene_copy[1], unit)
        set_ = _setter(prog)
        if self.ssao is not None:
            unit = self._bind(prog, "_ScreenSpaceOcclusionTexture", self.ssao[0], unit)
            set_("_AmbientOcclusionParam", (1.0, 0.0, 0.0, float(self.ssao[1])))
        else:  # URP's values while the SSAO feature is off
            unit = self._bind(prog, "_ScreenSpaceOcclusionTexture", self.white, unit)
            set_("_AmbientOcclusionParam", (0.0, 0.0, 0.0, 0.0))
        main_cookie = self.cookies["main"][0] if self.cookies["main"] is not None else self.white
        unit = self._bind(prog, "_MainLightCookieTexture", main_cookie, unit)
        unit = self._bind(prog, "_AdditionalLightsCookieAtlasTexture", self.cookies["atlas"] or self.white, unit)
        if main_sm is not None:
            unit = self._bind(prog, "_MainLightShadowmapTexture", main_sm.texture, unit)
            unit = self._bind(prog, "_MainLightShadowmapTexture_Raw", main_sm.raw, unit)
        if atlas is not None:
            unit = self._bind(prog, "_AdditionalLightsShadowmapTexture", atlas["texture"], unit)
            unit = self._bind(prog, "_AdditionalLightsShadowmapTexture_Raw", atlas["raw"], unit)
        if getattr(self, "_screen_shadow", None) is not None:
            unit = self._bind(prog, "_ScreenSpaceShadowmapTexture", self._screen_shadow, unit)
        if self.lightmap is not None:
            unit = self._bind(prog, "unity_Lightmap", self.lightmap, unit)
            unit = self._bind(prog, "unity_ShadowMask", self.shadowmask, unit)
        if self.lightmap_direction is not None:
            unit = self._bind(prog, "unity_LightmapInd", self.lightmap_direction, unit)
        self._vao(prog, mesh).render()

    def _bind(self, prog, name: str, tex, unit: int) -> int:
        if name in prog:
            tex.use(unit)
            prog[name].value = unit
            return unit + 1
        return unit

    def _background(self, view, proj) -> None:
        ctx = self.ctx
        bg = self.scene.background
        if not isinstance(bg, str):
            ctx.clear(*[float(c) for c in bg], 1.0, depth=1.0)
            return
        prog = _sky_program(ctx)
        prog["invViewProj"].write(_mat_bytes(sky_inverse_view_projection(view, proj)))
        ctx.clear_samplers()
        self.cube.use(0)
        prog["sky"].value = 0
        ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE | ctx.BLEND)
        fullscreen_triangle(prog).render()


_GL_CUBE_POSITIVE_X = 0x8515
_GL_TEXTURE_CUBE_MAP = 0x8513
_GL_TEXTURE_BASE_LEVEL = 0x813C
_GL_TEXTURE_MAX_LEVEL = 0x813D
_GL_RGB32F = 0x8815
_GL_RGB = 0x1907
_GL_FLOAT = 0x1406


def _cull(ctx, mode: str) -> None:
    """ShaderLab's Cull Back/Front/Off (counter-clockwise front faces, as the meshes are)."""
    if mode == "off":
        ctx.disable(ctx.CULL_FACE)
        return
    ctx.enable(ctx.CULL_FACE)
    ctx.cull_face = "back" if mode == "back" else "front"


def draw_order(items: list, camera_position: np.ndarray) -> list:
    """URP's render queues: opaque (and alpha-tested) surfaces first in list order, then
    transparent ones sorted back to front by the camera distance of their bounds' centre (Unity's
    sort for the Transparent queue), so each blends over what is behind it."""
    def distance(item) -> float:
        p = item[1].positions
        return float(np.linalg.norm((p.min(0) + p.max(0)) / 2.0 - camera_position))

    if any(it[0].graph.surface.queue is not None for it in items):
        return _queue_order(items, distance)
    opaque = [it for it in items if not it[0].graph.surface.transparent]
    transparent = [it for it in items if it[0].graph.surface.transparent]
    # sorted() is stable: equally distant surfaces keep their list order (deterministic output).
    return opaque + sorted(transparent, key=distance, reverse=True)


def _queue_order(items: list, distance) -> list:
    """Unity's order under an explicit ``queue:``: by queue number, and within the queues after
    2500 (Unity's transparent range) back to front."""
    def number(item) -> int:
        s = item[0].graph.surface
        if s.queue is not None:
            return queue_number(s.queue)
        return 3000 if s.transparent else (2450 if s.alpha_clip else 2000)

    return sorted(items, key=lambda it: (number(it), -distance(it) if number(it) > 2500 else 0.0))


# ShaderLab blend factor names -> moderngl (GL) constants.
_GL_BLEND = {"One": "ONE", "Zero": "ZERO", "SrcColor": "SRC_COLOR", "SrcAlpha": "SRC_ALPHA", "DstColor": "DST_COLOR",
             "DstAlpha": "DST_ALPHA", "OneMinusSrcColor": "ONE_MINUS_SRC_COLOR",
             "OneMinusSrcAlpha": "ONE_MINUS_SRC_ALPHA", "OneMinusDstColor": "ONE_MINUS_DST_COLOR",
             "OneMinusDstAlpha": "ONE_MINUS_DST_ALPHA"}


def _blend(ctx, fbo, surface) -> None:
    """The forward pass's Blend and ZWrite, from the same factors the .shader's Blend line prints."""
    if surface.transparent:
        src, dst = surface.blend_factors
        ctx.enable(ctx.BLEND)
        ctx.blend_func = getattr(ctx, _GL_BLEND[src]), getattr(ctx, _GL_BLEND[dst])
    else:
        ctx.disable(ctx.BLEND)
    fbo.depth_mask = bool(surface.zwrite)


def _rotation_only(view: np.ndarray) -> np.ndarray:
    r = np.eye(4)
    r[:3, :3] = view[:3, :3]
    return r


def sky_inverse_view_projection(view: np.ndarray, proj: np.ndarray) -> np.ndarray:
    """Clip space to world directions for the ``environment`` background: the camera's rotation
    only, so the sky stays at infinity."""
    return np.linalg.inv(proj @ np.diag([1.0, 1.0, 1.0, 1.0]) @ _rotation_only(view))


#: The first lines of the sky program per language (GLSL ES 3.00 needs a float precision).
_SKY_HEADERS = {"glsl": "#version 330 core\n", "glsles": "#version 300 es\nprecision highp float;\n"}


def sky_shader(language: str = "glsl") -> tuple[str, str]:
    """The ``environment`` background's vertex and fragment text (a full-screen triangle with
    ``in vec2 p`` reading the prefiltered cube's mip 0 along each pixel's view ray), so that
    ``serve``'s page draws the sky with the preview's own program."""
    head = _SKY_HEADERS[language]
    vs = head + "in vec2 p; out vec2 ndc;\nvoid main() { ndc = p; gl_Position = vec4(p, 1.0, 1.0); }"
    fs = (head + "in vec2 ndc; uniform mat4 invViewProj; uniform samplerCube sky; out vec4 o;\n"
          "void main() { vec4 w = invViewProj * vec4(ndc, 1.0, 1.0); vec3 d = normalize(w.xyz / w.w);\n"
          "  o = vec4(textureLod(sky, d, 0.0).rgb, 1.0); }")
    return vs, fs


@functools.lru_cache(maxsize=4)
def _sky_program(ctx):
    vs, fs = sky_shader("glsl")
    return ctx.program(vertex_shader=vs, fragment_shader=fs)


#: Unity's default Camera.orthographicSize, what unity_OrthoParams.xy derive from (the Camera node).
ORTHOGRAPHIC_SIZE = 5.0


def set_renderer_bounds(prog, mesh: Mesh) -> None:
    """unity_RendererBounds_Min/Max for the mesh drawn next: its world-space box (the preview
    draws meshes in world space, under an identity object-to-world)."""
    set_ = _setter(prog)
    lo, hi = mesh.positions.min(axis=0), mesh.positions.max(axis=0)
    set_("unity_RendererBounds_Min", (*(float(x) for x in lo), 0.0))
    set_("unity_RendererBounds_Max", (*(float(x) for x in hi), 0.0))


def _setter(prog):
    def set_(name, value):
        if name in prog:
            if isinstance(value, bytes):
                prog[name].write(value)
            else:
                prog[name].value = value
    return set_


def _set_array(prog, name: str, values, dtype: str = "f4") -> None:
    """Write a uniform array; drivers may trim unused trailing elements, so write what is left."""
    if name in prog:
        u = prog[name]
        prog[name].write(np.asarray(values, dtype=dtype)[: u.array_length].tobytes())


def procedural_lightmap_direction(res: int) -> np.ndarray:
    """The procedural bake's direction texture (``unity_LightmapInd``, RGBA, linear): as Unity
    stores it, rgb = 0.5 + 0.5 * directionality * d for the dominant incoming direction d, and
    a = the rebalancing factor ``SampleLightmap`` divides by. Here d leans from +Y towards the
    lightmap's u and v axes across the map, with directionality 0.8, so that the normal's
    effect is easy to see and a test can tell this texture from any other."""
    u = (np.arange(res) + 0.5) / res
    uu, vv = np.meshgrid(u, u)
    d = np.stack([(uu - 0.5) * 1.2, np.ones_like(uu), (vv - 0.5) * 1.2], axis=-1)
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    out = np.empty((res, res, 4))
    out[..., :3] = 0.5 + 0.5 * 0.8 * d
    out[..., 3] = 0.8
    return out


def procedural_lightmap(res: int, sh: dict[str, tuple]) -> tuple[np.ndarray, np.ndarray]:
    """A stand-in bake on UV1: the sky irradiance seen from +Y (SH L0 + L1 y), modulated by a
    soft checker so that lightmapped shading is easy to tell apart from SH shading; and a
    shadowmask whose R channel (the main light's) is 0 inside a disc, 1 outside."""
    u = (np.arange(res) + 0.5) / res
    uu, vv = np.meshgrid(u, u)
    ambient = np.array([sh["unity_SHAr"][3] + sh["unity_SHAr"][1], sh["unity_SHAg"][3] + sh["unity_SHAg"][1],
                        sh["unity_SHAb"][3] + sh["unity_SHAb"][1]])
    checker = 0.65 + 0.35 * ((np.floor(uu * 8) + np.floor(vv * 8)) % 2)
    light = np.clip(ambient, 0, None)[None, None, :] * checker[..., None]
    mask = np.ones((res, res, 4))
    mask[..., 0] = np.where((uu - 0.5) ** 2 + (vv - 0.5) ** 2 < 0.2 ** 2, 0.0, 1.0)
    return light, mask


def texel_size(tex) -> tuple[float, float, float, float]:
    """Unity's ``NAME_TexelSize`` of a texture: (1/width, 1/height, width, height)."""
    w, h = tex.size[:2]  # a cube's, an array's or a volume's size starts with its width and height too
    return (1.0 / w, 1.0 / h, float(w), float(h))


def load_texture(ctx, path: str, prop) -> object:
    from PIL import Image

    if not os.path.isfile(path):
        raise CustomLitError(f"texture file '{path}' does not exist", prop.pos)
    with Image.open(path) as im:
        img = np.asarray(im.convert("RGBA"), dtype=np.float32) / 255.0
    img = img[::-1]  # GL's row 0 is the bottom: v = 0 at the bottom as in Unity
    if prop.default not in ("bump", "linearGrey") and "Linear" not in prop.attributes:
        img[..., :3] = srgb_to_linear(img[..., :3])
    h, w = img.shape[:2]
    return ctx.texture((w, h), 4, np.ascontiguousarray(img).tobytes(), dtype="f4")


def render_graph(graph_path: str, scene_path: str, size=(512, 512), overrides=None,
                 renderer: Renderer | None = None, material=None, language: str = "glsl") -> Frame:
    """``overrides``: ``--variant`` as a dict (keyword -> on); ``material``: ``--set`` as a dict
    (property -> value, see :mod:`customlit.render.material`); ``language``: which emitter's code
    draws (``hlsl``: the shipped passes, see :mod:`customlit.render.hlsl_exec`)."""
    scene = renderer.scene if renderer is not None else load_scene(scene_path)
    cg = compile_graph(load_graph(graph_path), PREVIEW_PROFILE)
    r = renderer or Renderer(scene, size, language)
    return _render_material(r, cg, material_settings(cg, overrides or {}, material or {}))


def _render_material(renderer: Renderer, cg: CompiledGraph, settings: MaterialSettings) -> Frame:
    """Render ``cg`` as the material ``settings`` describes (its keywords are the overrides)."""
    renderer.set_material(cg, settings)
    return renderer.render(cg, scene_keywords(renderer.scene, settings.keywords), settings.keywords)


