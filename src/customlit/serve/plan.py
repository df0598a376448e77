"""What the page draws, computed by the preview's own code: a *frame plan*.

:class:`PlanRenderer` is the moderngl :class:`~customlit.render.preview.Renderer` with its draw
calls recorded instead of rasterised: every uniform the renderer sets for a draw (matrices, URP's
light arrays, SH, shadow parameters, fog, material values) is captured with the bytes it would
upload, together with the draw's program, mesh, viewport and render state. The page replays the
draws in WebGL2 with the GLSL ES 3.00 programs of the same passes and keywords, so a uniform's
packing exists once, in render/preview.py, and the browser cannot disagree with ``preview``.

The shadow maps are drawn by the page (the recorded ShadowCaster draws, into a depth texture of
the size the renderer chose), and so are the scene colour and depth copies a transparent surface
reads (the plan marks the draw they are copied before); everything else it samples (material and
model textures, the prefiltered environment cube and the probes' tinted ones, lightmaps and
shadowmask, cookies) is a *resource*: bytes plus the GL sampling state, served by content hash.
The textures the renderer computes per frame from what it rasterises and reads back (the
screen-space shadow resolve, SSAO) cannot be recorded: for those passes the renderer rasterises
as well as records, and the plan carries the resulting texels.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections import deque
from contextlib import contextmanager
from dataclasses import dataclass, field, replace

import numpy as np

from customlit.compile.pipeline import CompiledGraph
from customlit.defs.features import feature_properties
from customlit.emit.glsl import sampled_uniform
from customlit.render.context import model_data_texture
from customlit.render.material import material_settings, settable_properties
from customlit.render.meshes import Mesh
from customlit.render.preview import (
    ATTRIBUTES,
    SCREEN_SHADOWS,
    Renderer,
    scene_keywords,
    sky_inverse_view_projection,
    sky_shader,
)
from customlit.render.scene import Camera, Scene
from customlit.targets.glsl import glsl_programs

#: Pipeline features the page draws; a scene keyword outside these is switched off for the page
#: (and listed in the plan's ``not_drawn``) rather than drawn with a texture it lacks.
PAGE_FEATURES = frozenset({"_MAIN_LIGHT_SHADOWS", "_MAIN_LIGHT_SHADOWS_CASCADE", "_ADDITIONAL_LIGHTS",
                           "_ADDITIONAL_LIGHT_SHADOWS", "_SHADOWS_SOFT", "_SHADOWS_SOFT_LOW",
                           "_SHADOWS_SOFT_MEDIUM", "_SHADOWS_SOFT_HIGH", "FOG_LINEAR", "FOG_EXP", "FOG_EXP2",
                           "_ADDITIONAL_LIGHTS_VERTEX", "_LIGHT_LAYERS", "_FORWARD_PLUS", "_CLUSTER_LIGHT_LOOP",
                           "LIGHTMAP_ON", "SHADOWS_SHADOWMASK", "LIGHTMAP_SHADOW_MIXING", "DIRLIGHTMAP_COMBINED",
                           "_LIGHT_COOKIES", "_REFLECTION_PROBE_BLENDING", "_REFLECTION_PROBE_BOX_PROJECTION",
                           "_MAIN_LIGHT_SHADOWS_SCREEN", "_SCREEN_SPACE_OCCLUSION"})

#: Textures the renderer computes per frame from passes it rasterises (the screen-space shadow
#: resolve; the SSAO depth prepass and the CPU's occlusion): the plan carries their texels.
COMPUTED_TEXTURES = ("_ScreenSpaceShadowmapTexture", "_ScreenSpaceOcclusionTexture")

#: GL enum values (identical in WebGL2) of the sampling states the renderer uses.
_GL = {"NEAREST": 0x2600, "LINEAR": 0x2601, "REPEAT": 0x2901, "CLAMP_TO_EDGE": 0x812F,
       "MIRRORED_REPEAT": 0x8370}
_WRAP = {"repeat": _GL["REPEAT"], "clamp": _GL["CLAMP_TO_EDGE"], "mirror": _GL["MIRRORED_REPEAT"],
         # D3D's MIRROR_ONCE has no WebGL2 mode: clamping is what it does past [-1, 1].
         "mirror_once": _GL["CLAMP_TO_EDGE"]}
_GL_UNSIGNED = frozenset({0x1405, 0x8DC6, 0x8DC7, 0x8DC8})  # uint, uvec2-4
_GL_SIGNED = frozenset({0x1404, 0x8B53, 0x8B54, 0x8B55, 0x8B56, 0x8B57, 0x8B58, 0x8B59})  # int, ivec, bool


@dataclass
class ViewState:
    """What the page's controls change: camera, lights, material, keyword overrides, size."""

    camera: dict | None = None  # {position, target, fov}
    light_direction: tuple[float, float, float] | None = None  # the main light's travel direction
    light_scale: list[float] = field(default_factory=list)  # per scene light: intensity factor
    values: dict[str, str] = field(default_factory=dict)  # property -> --set value text
    size: tuple[int, int] = (256, 256)


@dataclass
class Resource:
    """Bytes the page uploads as one texture, and how it samples them."""

    data: bytes
    meta: dict

    @property
    def id(self) -> str:
        h = hashlib.sha256(json.dumps(self.meta, sort_keys=True).encode() + self.data)
        return h.hexdigest()[:24]


class _RecordedUniforms:
    """A moderngl program seen through the renderer's uniform writes: ``name in prog`` and
    ``prog[name].array_length`` answer from the real (driver-linked) program, writes are kept."""

    def __init__(self, program, key: tuple[CompiledGraph, str, frozenset[str]], rasterise: bool = False):
        self.program = program
        self.key = key
        self.values: dict[str, list] = {}
        self.rasterise = rasterise  # writes also reach the real program, which draws too

    def __contains__(self, name: str) -> bool:
        return name in self.program

    def __getitem__(self, name: str) -> _RecordedUniform:
        return _RecordedUniform(self, name, self.program[name])


class _RecordedUniform:
    def __init__(self, owner: _RecordedUniforms, name: str, uniform):
        self._owner, self._name, self._uniform = owner, name, uniform

    @property
    def array_length(self) -> int:
        return self._uniform.array_length

    @property
    def value(self):
        return self._owner.values.get(self._name)

    @value.setter
    def value(self, v) -> None:
        flat = np.asarray(v, dtype=np.float64).ravel()
        self._owner.values[self._name] = [int(x) if self._integer else float(x) for x in flat]
        if self._owner.rasterise:
            self._uniform.value = v

    def write(self, data: bytes) -> None:
        if self._owner.rasterise:
            self._uniform.write(data)
        dtype = "u4" if self._uniform.gl_type in _GL_UNSIGNED else "i4" if self._uniform.gl_type in _GL_SIGNED \
            else "f4"
        self._owner.values[self._name] = np.frombuffer(data, dtype=dtype).tolist()

    @property
    def _integer(self) -> bool:
        return self._uniform.gl_type in _GL_UNSIGNED or self._uniform.gl_type in _GL_SIGNED


@dataclass
class _Draw:
    program: _RecordedUniforms
    mesh: Mesh
    viewport: tuple[int, int, int, int]


class _DrawRecorder:
    """What the renderer gets for a vertex array: ``render()`` records the draw."""

    def __init__(self, renderer: PlanRenderer, prog, mesh: Mesh):
        self._renderer, self._prog, self._mesh = renderer, prog, mesh

    def render(self) -> None:
        if self._renderer.rasterise:  # a pass whose output the renderer reads back: draw it
            Renderer._vao(self._renderer, self._prog, self._mesh).render()
        if isinstance(self._prog, _RecordedUniforms):  # the screen-shadow resolve is not a pass draw
            snapshot = _RecordedUniforms(self._prog.program, self._prog.key)
            snapshot.values = dict(self._prog.values)
            self._renderer.draws.append(_Draw(snapshot, self._mesh, tuple(self._renderer.ctx.viewport)))


class PlanRenderer(Renderer):
    """The preview renderer, recording draws (see the module docstring)."""

    def __init__(self, scene: Scene, size: tuple[int, int]):
        super().__init__(scene, size)
        self.draws: list[_Draw] = []
        self.atlas_size: tuple[int, int] | None = None
        #: The ``environment`` background's clip-to-world matrix for this frame, or None.
        self.sky: np.ndarray | None = None
        #: Whether draws also rasterise: while the passes run whose output the renderer reads
        #: (the shadow maps the screen-space resolve samples, the resolve, the SSAO prepass).
        self.rasterise = False
        self.computed: dict[str, Resource] = {}  # COMPUTED_TEXTURES name -> this frame's texels
        self.copy_before: int | None = None  # the draw the scene colour and depth are copied before

    def program(self, cg: CompiledGraph, pass_name: str, keywords: frozenset[str]):
        return _RecordedUniforms(super().program(cg, pass_name, keywords), (cg, pass_name, keywords), self.rasterise)

    def render(self, cg, keywords, overrides=None):
        self.computed, self.copy_before = {}, None
        return super().render(cg, keywords, overrides)

    @contextmanager
    def _rasterising(self, on: bool = True):
        before, self.rasterise = self.rasterise, on
        try:
            yield
        finally:
            self.rasterise = before

    def main_shadow(self, cg, keywords, overrides=None):
        with self._rasterising(SCREEN_SHADOWS in keywords):  # the resolve reads the real map
            return super().main_shadow(cg, keywords, overrides)

    def _resolve_screen_shadow(self, cg, keywords, main_sm, atlas):
        with self._rasterising():
            return super()._resolve_screen_shadow(cg, keywords, main_sm, atlas)

    def _ssao_pass(self, cg, keywords, overrides, view, proj):
        with self._rasterising():
            return super()._ssao_pass(cg, keywords, overrides, view, proj)

    def _copy_scene(self, fbo) -> tuple:
        self.copy_before = len(self.draws)  # URP's CopyColor and CopyDepth: before this draw
        return super()._copy_scene(fbo)

    def _bind(self, prog, name: str, tex, unit: int) -> int:
        if name in COMPUTED_TEXTURES and name in prog and not self.rasterise and tex is not self.white:
            self.computed.setdefault(name, texture_resource(tex))  # read while the frame holds it
        return super()._bind(prog, name, tex, unit)

    def _vao(self, prog, mesh: Mesh):
        return _DrawRecorder(self, prog, mesh)

    def _background(self, view, proj) -> None:
        super()._background(view, proj)
        self.sky = sky_inverse_view_projection(view, proj) if self.scene.background == "environment" else None

    def additional_shadows(self, cg, keywords, overrides=None):
        atlas = super().additional_shadows(cg, keywords, overrides)
        self.atlas_size = None if atlas is None else tuple(atlas["size"])
        return atlas


class PlanBuilder:
    """Frame plans of one graph under one scene; keeps the renderer (environment prefiltering,
    programs) between plans of the same size."""

    def __init__(self, scene: Scene):
        self.scene = scene
        self._renderers: dict[tuple[int, int], PlanRenderer] = {}
        self.programs: dict[str, dict] = {}  # program id -> {vertex, fragment}
        self.resources: dict[str, Resource] = {}
        self.meshes: dict[str, bytes] = {}
        #: (id(cg), pass, keywords) -> (cg, program id): the graph is kept so that its id is not
        #: reused by a later compile (a reload, an option set) while the entry stands.
        self._program_ids: dict[tuple, tuple[CompiledGraph, str]] = {}
        #: The computed textures (COMPUTED_TEXTURES) of the last plans, newest last: each view has
        #: its own, so older ones are let go (two kept: a page may still be fetching the previous).
        self._computed: deque[set[str]] = deque(maxlen=2)

    def renderer(self, size: tuple[int, int]) -> PlanRenderer:
        if size not in self._renderers:
            self._renderers.clear()  # one size at a time: a renderer holds GL textures
            self._renderers[size] = PlanRenderer(self.scene, size)
        return self._renderers[size]

    def plan(self, cg: CompiledGraph, view: ViewState) -> dict:
        r = self.renderer(tuple(view.size))
        r.scene = viewed_scene(self.scene, view)
        settings = material_settings(cg, {}, dict(view.values))
        r.set_material(cg, settings)
        wanted = scene_keywords(r.scene, settings.keywords)
        keywords = frozenset(k for k in wanted if k in PAGE_FEATURES)
        r.draws = []
        frame = r.render(cg, keywords, settings.keywords)
        self._let_go_of_old_computed()
        draws = [self._draw(r, d) for d in r.draws]
        if r.copy_before is not None:  # the page copies its target's colour and depth there
            draws[r.copy_before]["copy_scene_before"] = True
        if r.sky is not None:  # drawn first into the camera target, as the renderer does
            draws.insert(0, self._sky_draw(r))
        main = r.scene.main_light
        shadow = None
        if frame.main_shadow is not None:
            shadow = {"size": list(frame.main_shadow.size), "depth_bits": int(main.shadow.depth_bits)}
        return {
            "size": list(view.size), "tonemap": r.scene.tonemap, "exposure": float(r.scene.exposure),
            "background": _background(r.scene),
            "attributes": [[name, int(fmt[0])] for name, fmt in ATTRIBUTES],
            "main_shadow": shadow, "additional_shadow": None if r.atlas_size is None else
            {"size": list(r.atlas_size)},
            "draws": [d for d in draws if d is not None],
            "keywords": sorted(frame.keywords),
            "not_drawn": sorted(wanted - keywords),
        }

    def _let_go_of_old_computed(self) -> None:
        """Drop the computed textures of the plan before last (unless a newer plan has the same)."""
        if len(self._computed) == self._computed.maxlen:
            keep = set().union(*list(self._computed)[1:])
            for rid in self._computed[0] - keep:
                self.resources.pop(rid, None)
        self._computed.append(set())

    def _sky_draw(self, r: PlanRenderer) -> dict:
        """The ``environment`` background: the renderer's sky program over the whole target,
        with no depth test or write, reading the prefiltered cube."""
        vertex, fragment = sky_shader("glsles")
        pid = hashlib.sha256((vertex + "\0" + fragment).encode()).hexdigest()[:24]
        self.programs.setdefault(pid, {"vertex": vertex, "fragment": fragment, "pass": "Sky", "keywords": []})
        inverse = np.asarray(r.sky, dtype=np.float64).T.astype("f4")  # column-major, as GL uploads it
        return {"program": pid, "pass": "Sky", "target": "forward", "mesh": None, "fullscreen": True,
                "viewport": [0, 0, *r.size], "cull": "off", "blend": None, "zwrite": False, "depth_test": False,
                "uniforms": {"invViewProj": [float(x) for x in inverse.ravel()]},
                "textures": {"sky": self._cube(r)}}

    # ---- per draw --------------------------------------------------------------------------
    def _draw(self, r: PlanRenderer, d: _Draw) -> dict | None:
        cg, pass_name, keywords = d.program.key
        if pass_name not in ("ShadowCaster", "ForwardLit"):
            return None  # SSAO's depth prepass: not a feature the page draws
        surface = cg.graph.surface
        target = "forward"
        if pass_name == "ShadowCaster":
            target = "additional_shadow" if "_CASTING_PUNCTUAL_LIGHT_SHADOW" in keywords else "main_shadow"
        return {
            "program": self._program(cg, pass_name, keywords), "pass": pass_name, "target": target,
            "mesh": self._mesh(d.mesh), "viewport": list(d.viewport), "cull": surface.cull,
            "blend": list(surface.blend_factors) if surface.transparent and pass_name == "ForwardLit" else None,
            "zwrite": bool(surface.zwrite) if pass_name == "ForwardLit" else True,
            "uniforms": d.program.values, "textures": self._textures(r, cg, d.program.program),
        }

    def _program(self, cg: CompiledGraph, pass_name: str, keywords: frozenset[str]) -> str:
        key = (id(cg), pass_name, keywords)
        known = self._program_ids.get(key)
        if known is None or known[0] is not cg:
            p = glsl_programs(cg, {pass_name: set(keywords)}, only=pass_name, language="glsles")[pass_name]
            pid = hashlib.sha256((p.vertex + "\0" + p.fragment).encode()).hexdigest()[:24]
            self.programs[pid] = {"vertex": p.vertex, "fragment": p.fragment, "pass": pass_name,
                                  "keywords": sorted(keywords)}
            self._program_ids[key] = (cg, pid)
        return self._program_ids[key][1]

    def _mesh(self, mesh: Mesh) -> str:
        vertices = np.ascontiguousarray(mesh.interleaved(), dtype="<f4").tobytes()
        indices = np.ascontiguousarray(mesh.indices, dtype="<u4").tobytes()
        head = np.array([len(vertices), len(indices)], dtype="<u4").tobytes()
        data = head + vertices + indices
        mid = hashlib.sha256(data).hexdigest()[:24]
        self.meshes.setdefault(mid, data)
        return mid

    def _textures(self, r: PlanRenderer, cg: CompiledGraph, prog) -> dict[str, str]:
        """Uniform name -> resource id (or a shadow map) for every sampler the program reads."""
        out: dict[str, str] = {}
        for name in cg.textures():
            if name in prog:
                out[name] = self._gl_resource(r.texture_for(cg, name))
            for samp, state in sorted(cg.builder.sampler_states.items()):
                uniform = sampled_uniform(name, samp)
                if uniform in prog:
                    mip = bool(cg.graph.properties[name].file)
                    out[uniform] = self._gl_resource(r.texture_for(cg, name), state, mip)
        for tex, data in cg.model_textures():
            if tex.name in prog:
                out[tex.name] = self._gl_resource(model_data_texture(r.ctx, data))
        for name, tint in zip(("unity_SpecCube0", "unity_SpecCube1", "_GlossyEnvironmentCubeMap"),
                              _probe_tints(r.scene), strict=True):
            if name in prog:
                out[name] = self._cube(r, tint)
        for name, tex in _scene_textures(r).items():
            if name in prog:
                out[name] = self._gl_resource(tex)
        for name, res in r.computed.items():
            if name in prog:
                self.resources.setdefault(res.id, res)
                self._computed[-1].add(res.id)
                out[name] = res.id
        for name, copy in (("_CameraOpaqueTexture", "scene:color"), ("_CameraDepthTexture", "scene:depth")):
            if name in prog:
                out[name] = copy  # the page's own copy of its target (viewer.js, copyScene)
        for name, shadow in (("_MainLightShadowmapTexture", "shadow:main"),
                             ("_AdditionalLightsShadowmapTexture", "shadow:additional")):
            if name in prog:
                out[name] = shadow
            if name + "_Raw" in prog:
                out[name + "_Raw"] = shadow + ":raw"
        return out

    def _gl_resource(self, tex, state=None, mipmapped: bool | None = None) -> str:
        res = texture_resource(tex, state, mipmapped)
        self.resources.setdefault(res.id, res)
        return res.id

    def _cube(self, r: PlanRenderer, tint: tuple[float, float, float] = (1.0, 1.0, 1.0)) -> str:
        """The prefiltered environment cube, times a reflection probe's ``tint`` (each probe's
        capture is the environment tinted, as the renderer builds its probe cubes)."""
        faces = r.env_faces if tuple(tint) == (1.0, 1.0, 1.0) else [f * np.asarray(tint) for f in r.env_faces]
        data = b"".join(np.ascontiguousarray(level, dtype="<f4").tobytes() for level in faces)
        res = Resource(data, {"kind": "cube", "size": int(faces[0].shape[1]), "levels": len(faces),
                              "components": 3})
        self.resources.setdefault(res.id, res)
        return res.id


def texture_resource(tex, state=None, mipmapped: bool | None = None) -> Resource:
    """A moderngl texture's texels (mip 0, float32) and sampling state as a resource; an
    inline sampler ``state`` overrides the texture's own, as a GL sampler object does."""
    minify, magnify = tex.filter
    wrap = _GL["REPEAT"] if tex.repeat_x else _GL["CLAMP_TO_EDGE"]
    meta = {"kind": "2d", "width": tex.width, "height": tex.height, "components": tex.components,
            "min": minify, "mag": magnify, "wrap_s": wrap, "wrap_t": wrap,
            "mipmaps": minify not in (_GL["NEAREST"], _GL["LINEAR"])}
    if state is not None:
        meta["min"], meta["mag"] = _state_filters(state.filter, bool(mipmapped))
        meta["wrap_s"], meta["wrap_t"] = _WRAP[state.wrap_u], _WRAP[state.wrap_v]
        meta["mipmaps"] = bool(mipmapped)
    data = tex.read()
    if meta["mipmaps"]:
        # The preview's own mip chain (glGenerateMipmap on its float texels), level by level:
        # the page uploads these rather than filtering its own.
        levels = 1 + int(math.log2(max(tex.width, tex.height)))
        data = b"".join(tex.read(level=i) for i in range(levels))
        meta["levels"] = levels
    return Resource(data, meta)


def _probe_tints(scene: Scene) -> list[tuple[float, float, float]]:
    """The tints of the cubes the renderer binds as unity_SpecCube0 and 1 (the scene's probes,
    the plain environment for a slot without one) and of _GlossyEnvironmentCubeMap."""
    probes = scene.reflection_probes.probes if scene.reflection_probes is not None else ()
    tints = [tuple(p.tint) for p in probes][:2]
    return tints + [(1.0, 1.0, 1.0)] * (3 - len(tints))


def _scene_textures(r: PlanRenderer) -> dict[str, object]:
    """The scene's own textures the renderer binds by name: lightmap, shadowmask and lightmap
    direction, the main light's cookie and the additional lights' cookie atlas (absent: None)."""
    main_cookie = r.cookies["main"][0] if r.cookies["main"] is not None else None
    named = {"unity_Lightmap": r.lightmap, "unity_ShadowMask": r.shadowmask, "unity_LightmapInd": r.lightmap_direction,
             "_MainLightCookieTexture": main_cookie, "_AdditionalLightsCookieAtlasTexture": r.cookies["atlas"]}
    return {name: tex for name, tex in named.items() if tex is not None}


def _state_filters(name: str, mipmapped: bool) -> tuple[int, int]:
    """An inline sampler state's (min, mag) filters as the preview's sampler objects set them
    (render/samplers.py): textures from files have mipmaps (point and linear: nearest mip,
    trilinear: between mips), 1x1 defaults none."""
    mag = _GL["NEAREST"] if name == "point" else _GL["LINEAR"]
    if not mipmapped:
        return mag, mag
    return {"point": 0x2700, "linear": 0x2701, "trilinear": 0x2703}[name], mag


def viewed_scene(scene: Scene, view: ViewState) -> Scene:
    """The scene as the page's controls have it: camera, main-light direction, light intensities."""
    camera = scene.camera
    if view.camera:
        camera = replace(camera, position=tuple(float(x) for x in view.camera["position"]),
                         target=tuple(float(x) for x in view.camera["target"]),
                         fov=float(view.camera.get("fov", camera.fov)))
    main = scene.main_light
    lights = []
    for i, lt in enumerate(scene.lights):
        scale = float(view.light_scale[i]) if i < len(view.light_scale) else 1.0
        new = replace(lt, intensity=lt.intensity * scale)
        if lt is main and view.light_direction is not None:
            d = np.asarray(view.light_direction, dtype=np.float64)
            new = replace(new, direction=tuple(float(x) for x in d / np.linalg.norm(d)))
        lights.append(new)
    return replace(scene, camera=camera, lights=lights)


def _background(scene: Scene) -> list[float]:
    bg = scene.background
    return [0.0, 0.0, 0.0] if isinstance(bg, str) else [float(c) for c in bg]


def panel(cg: CompiledGraph, keywords: frozenset[str]) -> list[dict]:
    """The parameter panel: every property a material sets, with its range, default and (toggles,
    enums) the state the drawn variant has; ``keywords`` is that variant's."""

    defaults = {fp.name: fp.default for fp in feature_properties()}
    out = []
    for name, s in settable_properties(cg).items():
        prop = cg.graph.properties.get(name)
        item: dict = {"name": name, "type": s.type, "range": list(s.range) if s.range else None}
        if prop is not None and not prop.is_texture:
            d = prop.default
            item["default"] = [float(x) for x in d] if isinstance(d, (list, tuple)) else d
        elif prop is not None:
            item["default"] = prop.file or prop.default
        else:
            item["default"] = defaults.get(name)
        if s.type == "toggle":
            item["default"] = bool(s.keyword in keywords) if s.keyword else bool(item["default"])
        if s.type == "enum":
            item["entries"] = list(s.entries)
            on = [e for e, k in zip(s.entries, s.enum_keyword.unity_keywords, strict=False) if k in keywords]
            item["default"] = on[0] if on else s.entries[0]
        out.append(item)
    return out


def camera_json(camera: Camera) -> dict:
    return {"position": list(camera.position), "target": list(camera.target), "fov": camera.fov,
            "near": camera.near, "far": camera.far}

