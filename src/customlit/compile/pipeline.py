"""What both targets share: one graph compiled to per-pass surface functions and the library.

The URP target prints this as HLSL into a ``.shader`` and a lighting include; the preview
target prints it as GLSL programs. Neither re-derives anything from the graph.
"""

from __future__ import annotations

import dataclasses
import os
from dataclasses import dataclass, field

from customlit.compile.interpolators import (
    Packed,
    check_limit,
    first_slot,
    pack,
    read_interpolators,
    template_context,
    unread_warnings,
)
from customlit.compile.scene_textures import check_scene_reads
from customlit.defs.features import FEATURES, material_toggles
from customlit.defs.models import ModelTexture, TextureData
from customlit.defs.nodes import BUILTINS
from customlit.defs.urp import DEFAULT_PROFILE, URPProfile, get_profile
from customlit.errors import CustomLitError, CustomLitWarning
from customlit.graph.keywords import check_graph_keywords, material_enums
from customlit.graph.schema import Graph
from customlit.ir.build import Builder, build_ir, property_type
from customlit.ir.custom_model import custom_names, graph_functions
from customlit.ir.lint import pp_symbols
from customlit.ir.optimizer import optimize
from customlit.ir.passes import const_value, surface_function
from customlit.ir.stages import VertexStage, compile_vertex_stage
from customlit.ir.values import SurfaceIR
from customlit.lang import ast as A
from customlit.lang.checker import Checker
from customlit.lang.tree import freeze, var_refs
from customlit.limits import deep_recursion
from customlit.models.resolve import ResolvedModel
from customlit.models.textures import texture_data
from customlit.nodes import builders  # noqa: F401  (registers every node implementation for the IR builder)


@dataclass(frozen=True)
class PassSpec:
    name: str  # ShaderLab pass name
    light_mode: str
    template: str  # template stem in templates/urp and templates/glsl
    ports: tuple[str, ...]  # master ports the pass reads (alpha clipping adds Alpha/AlphaClip)
    lit: bool = False  # takes the URP light/shadow/GI keywords


PASSES = (
    PassSpec("ForwardLit", "UniversalForwardOnly", "forward", ("*",), lit=True),
    PassSpec("ShadowCaster", "ShadowCaster", "shadowcaster", ()),
    PassSpec("DepthOnly", "DepthOnly", "depthonly", ()),
    PassSpec("DepthNormals", "DepthNormalsOnly", "depthnormals", ("NormalTS",)),
    PassSpec("Meta", "Meta", "meta", ("BaseColor", "Emission")),
)
# URP 17's per-object motion vectors (TAA, STP, motion blur): only where the profile's URP Lit
# has the pass (URPProfile.motion_vectors); it reads no master port but the alpha clip.
MOTION_VECTORS = PassSpec("MotionVectors", "MotionVectors", "motionvectors", ())


def profile_passes(profile: URPProfile) -> tuple[PassSpec, ...]:
    """The passes a graph gets for a URP profile: :data:`PASSES`, then the motion-vector pass
    where that URP version's Lit declares one (URP 17+; URP 14 draws moving objects with its
    own fallback shader, which knows nothing of a vertex offset)."""
    if profile.motion_vectors is None:
        return PASSES
    return (*PASSES, MOTION_VECTORS)

def emitted_passes(cg: CompiledGraph) -> tuple[PassSpec, ...]:
    """The passes the graph's shader has: its profile's, less the ShadowCaster under
    ``cast_shadows: false`` (as Shader Graph's Cast Shadows off: the pass is not generated, so
    the renderer draws the object into no shadow map)."""
    passes = profile_passes(cg.profile)
    if cg.graph.surface.cast_shadows:
        return passes
    return tuple(spec for spec in passes if spec.name != "ShadowCaster")


# Library functions graphs and pass glue may call directly (kept even when no model code does).
PUBLIC_HELPERS = ("CL_UnpackNormalRG", "CL_TangentToWorld", "CL_MicroShadow")
ENTRY_POINTS = ("CalculateLighting", "CL_ForwardFragment")


@dataclass
class PassSurface:
    spec: PassSpec
    function: A.FuncDef  # CL_Surface for this pass, checked
    custom_functions: list[A.FuncDef]
    builtins: list[str]
    uses_normal_ts: bool
    ir: SurfaceIR
    # Graph keywords the pass's own code tests (Keyword nodes, CustomFunction #ifs): the ones
    # it declares (variants.material_lines).
    keywords: frozenset[str] = frozenset()


@dataclass
class CompiledGraph:
    graph: Graph
    model: ResolvedModel
    profile: URPProfile
    builder: Builder
    library: dict[str, A.Module]  # specialised and checked, in dependency order
    passes: dict[str, PassSurface] = field(default_factory=dict)
    features: list[str] = field(default_factory=list)  # feature keywords the graph declares
    vertex: VertexStage | None = None  # VertexOffset/VertexNormal, when the graph connects one
    # Pass name -> (first custom TEXCOORD, the interpolators it carries packed): compile/interpolators.py
    interpolator_packing: dict[str, tuple[int, list[Packed]]] = field(default_factory=dict)

    def interpolator_context(self, pass_name: str) -> dict:
        """The custom-interpolator template variables of one pass (empty lists without any)."""
        start, packed = self.interpolator_packing.get(pass_name, (0, []))
        return template_context(self.vertex.interpolators if self.vertex else [], packed, start)

    @property
    def warnings(self):
        """What builds but is probably not meant (unused nodes, truncated vectors): ir/lint.py."""
        return self.builder.warnings

    @property
    def spec(self):
        return self.model.spec

    def pass_ports(self, spec: PassSpec) -> list[str]:
        ports = [p.name for p in self.spec.ports] if spec.ports == ("*",) else \
            [p for p in spec.ports if self.spec.port(p) is not None]
        if self.graph.surface.alpha_clip:
            ports += [p for p in ("Alpha", "AlphaClip") if p not in ports]
        return ports

    def uniforms(self) -> list[tuple[str, str]]:
        """(type, name) of every scalar/vector material property, in the cbuffer's order."""
        out: list[tuple[str, str]] = []
        used = self.referenced_names()
        for p in sorted(self.graph.properties.values(), key=lambda p: p.name):
            if p.type == "gradient":  # compiled in as constants (graph/gradient.py)
                continue
            if p.is_texture:
                # Unity fills NAME_ST and NAME_TexelSize only when declared; declare what is read
                # (and _ST whenever the inspector shows tiling, so materials keep their values).
                if p.name + "_TexelSize" in used:
                    out.append(("float4", p.name + "_TexelSize"))
                if p.scale_offset:
                    out.append(("float4", p.name + "_ST"))
            else:
                out.append((str(property_type(p.type, p.precision)), p.name))
        for kw in self.features:
            for prop in FEATURES[kw].properties:
                if prop.name not in self.graph.properties:
                    out.append(("float", prop.name))
        return out

    def referenced_names(self) -> set[str]:
        """Every name the passes' surface functions (and the vertex stage) read, and a custom
        model's functions (they read the graph's properties too). Computed once: the passes are
        frozen when compile_graph returns, and each pass body asks (through :meth:`uniforms`)."""
        cached = self.__dict__.get("_referenced_names")
        key = (len(self.passes), self.vertex is not None)
        if cached is None or cached[0] != key:
            functions = [f for ps in self.passes.values() for f in (ps.function, *ps.custom_functions)]
            if self.vertex is not None:
                functions += [self.vertex.function, *self.vertex.custom_functions]
            names = {name for f in functions for name, _kind in var_refs(f)} | custom_names(self.library)
            cached = (key, frozenset(names))
            self.__dict__["_referenced_names"] = cached
        return set(cached[1])

    def textures(self) -> list[str]:
        return sorted(p.name for p in self.graph.properties.values() if p.is_texture)

    def model_textures(self) -> list[tuple[ModelTexture, TextureData]]:
        """The lighting model's own data textures for this graph's options, with their data."""
        return [(t, texture_data(t, self.model.options)) for t in self.model.textures()]

    def shipped_textures(self) -> list[tuple[str, str]]:
        """(shader property, file under the build folder) for every texture ``build`` writes
        beside the .shader: files graph properties name, then the model's data textures. What
        a shader's default-texture references (Unity's ``defaultTextures:``) are built from."""
        out = [(p.name, "Textures/" + os.path.basename(p.file))
               for p in sorted(self.graph.properties.values(), key=lambda p: p.name) if p.file]
        out += [(t.name, "Textures/" + data.file) for t, data in self.model_textures()]
        return out

    def shipped_texture_files(self) -> dict[str, bytes]:
        """File under the build folder -> contents, for the entries of :meth:`shipped_textures`."""
        files: dict[str, bytes] = {}
        for p in sorted(self.graph.properties.values(), key=lambda p: p.name):
            if p.file:
                with open(os.path.join(os.path.dirname(self.graph.path), p.file), "rb") as f:
                    files["Textures/" + os.path.basename(p.file)] = f.read()
        for _t, data in self.model_textures():
            files["Textures/" + data.file] = data.png
        return files


@deep_recursion
def compile_graph(graph: Graph, profile: URPProfile | str = DEFAULT_PROFILE) -> CompiledGraph:
    """``profile``: the record; a name (a script's or a test's ``"urp14"``) is parsed here, the
    one place past the CLI and the API that takes one, and the graph carries the record."""
    profile = get_profile(profile) if isinstance(profile, str) else profile
    check_graph_keywords(graph)
    material_toggles(graph)  # refuses a keyword whose switch's name is taken, before any work
    material_enums(graph)
    builder, ir = build_ir(graph, profile)
    model = builder.model
    cg = CompiledGraph(graph, model, profile, builder, builder.library)
    _check_pass_overrides(graph, profile, builder)
    cg.features = [k for k in model.spec.feature_keywords if k in graph.keywords]
    defaults: dict[str, A.Expr] = {}
    for p in model.spec.ports:  # a default naming earlier ports takes their defaults here
        defaults[p.name] = builder.port_default(p, defaults, {q.name: q.type for q in model.spec.ports})
    all_ports = [p.name for p in model.spec.ports]
    for spec in profile_passes(profile):
        needed = cg.pass_ports(spec)
        pir = optimize(ir, needed)
        func = surface_function(pir, all_ports, defaults)
        Checker(builder.program).check_function(func)
        normal_ts = "NormalTS" in needed and not _is_default_normal(pir.ports.get("NormalTS"))
        # Checked, so frozen: the targets, the probe and the benchmarks share these trees.
        cg.passes[spec.name] = PassSurface(spec, freeze(func), list(pir.functions), pir.builtins, normal_ts,
                                           pir.freeze(), tested_keywords([func, *pir.functions]))
    # A custom model's functions run in the lit pass (CalculateLighting): it declares their keywords.
    lighting_keywords = tested_keywords(graph_functions(builder.library))
    if lighting_keywords:
        for spec in profile_passes(profile):
            if spec.lit:
                ps = cg.passes[spec.name]
                cg.passes[spec.name] = dataclasses.replace(ps, keywords=ps.keywords | lighting_keywords)
    _check_fragment_keywords(graph, cg)
    check_scene_reads(cg)
    cg.vertex = compile_vertex_stage(builder, ir, builder.vertex_ports, builder.interpolators)
    if cg.vertex is not None and cg.vertex.interpolators:
        _pack_interpolators(cg)
    if cg.vertex is not None:  # every pass runs the vertex stage: it declares what that tests too
        moved = tested_keywords([cg.vertex.function, *cg.vertex.custom_functions])
        _check_vertex_keywords(graph, moved)
        for name, ps in cg.passes.items():
            cg.passes[name] = dataclasses.replace(ps, keywords=ps.keywords | moved)
    return cg


def _pack_interpolators(cg: CompiledGraph) -> None:
    """Each pass carries the interpolators its surface reads, packed after its own varyings,
    within the interpolator limit."""
    read: set[str] = set()
    for name, ps in cg.passes.items():
        uv_count = sum(f"uv{i}" in builtin_fields(ps.builtins) for i in range(4))
        start = first_slot(uv_count, name == MOTION_VECTORS.name)
        packed = pack(cg.vertex.interpolators, read_interpolators([ps.function, *ps.custom_functions]))
        check_limit(cg.graph, name, packed, start)
        cg.interpolator_packing[name] = (start, packed)
        read |= {p.name for p in packed}
    cg.builder.warnings.extend(unread_warnings(cg.graph, read))


def _check_pass_overrides(graph: Graph, profile: URPProfile, builder: Builder) -> None:
    """A ``surface.passes`` entry for a pass the profile does not emit (MotionVectors under
    urp14) builds, but sets nothing: say so."""
    have = {spec.name for spec in profile_passes(profile)}
    for name in graph.surface.passes:
        if name not in have:
            builder.warnings.append(CustomLitWarning(
                f"surface.passes.{name} sets the state of a pass profile {profile.name} does not have (URP "
                f"{profile.urp_version}'s Lit has no {name} pass), so it changes nothing",
                graph.surface.pass_pos.get(name), "it applies under urp17 and urp17.1"))


def _check_vertex_keywords(graph: Graph, tested: frozenset[str]) -> None:
    """A keyword the vertex stage tests must exist in Unity's vertex program: a ``_fragment``
    directive (stage: fragment, the default) defines it in the fragment program only, so the
    vertex code would always take its ``#else`` in Unity while the preview took the branch."""
    for kw in sorted(graph.keywords.values(), key=lambda k: k.name):
        if kw.stage == "fragment" and tested & set(kw.unity_keywords):
            raise CustomLitError(
                f"keyword '{kw.name}' is declared for the fragment stage only (stage: fragment, the default), "
                "but the vertex stage (VertexOffset/VertexNormal) tests it", kw.pos,
                f"add stage: all (or vertex) to the keywords: entry of {kw.name}")


def _check_fragment_keywords(graph: Graph, cg: CompiledGraph) -> None:
    """The converse of :func:`_check_vertex_keywords`: a ``stage: vertex`` keyword that a pass's
    fragment surface tests is never defined there in Unity, while the preview would take the branch."""
    tested = frozenset().union(*(ps.keywords for ps in cg.passes.values()))
    for kw in sorted(graph.keywords.values(), key=lambda k: k.name):
        if kw.stage == "vertex" and tested & set(kw.unity_keywords):
            raise CustomLitError(
                f"keyword '{kw.name}' is declared for the vertex stage only (stage: vertex), but the fragment "
                "surface tests it, where Unity never defines it", kw.pos,
                f"use stage: all (or fragment) in the keywords: entry of {kw.name}")


def tested_keywords(functions: list[A.FuncDef]) -> frozenset[str]:
    """Every name an ``#if`` in these functions tests."""
    return frozenset().union(*(pp_symbols(f.body) for f in functions if f.body is not None))


def vertex_functions(cg: CompiledGraph, pass_name: str) -> list[A.FuncDef]:
    """The vertex stage's CustomFunctions the pass's surface does not define already, then
    ``CL_VertexSurface``; nothing for a graph without vertex ports."""
    if cg.vertex is None:
        return []
    have = {f.name for f in cg.passes[pass_name].custom_functions}
    out = [f for f in cg.vertex.custom_functions if f.name not in have] + [cg.vertex.function]
    if pass_name == MOTION_VECTORS.name and cg.vertex.previous is not None:
        out.append(cg.vertex.previous)  # the previous frame's position, at the previous time
    return out


def flips_back_faces(cg: CompiledGraph, spec: PassSpec) -> bool:
    """Whether a pass turns the normal around on back faces: when back faces are drawn (cull off
    or front) and the pass shades or writes normals. Both targets ask here, so the preview and
    Unity light the back of a two-sided card alike."""
    return cg.graph.surface.cull != "back" and spec.name in ("ForwardLit", "DepthNormals")


def _is_default_normal(e: A.Expr | None) -> bool:
    if e is None:
        return True
    v = const_value(e)
    return v is not None and list(v) == [0.0, 0.0, 1.0]


def builtin_fields(builtins: list[str]) -> set[str]:
    """The CustomLitFragment fields the builtins in use read (so glue fills only those)."""
    fields = set()
    for b in builtins:
        text = BUILTINS[b][1]
        for name in ("uv0", "uv1", "uv2", "uv3", "color", "tangentWS"):
            if f"IN.{name}" in text or (name == "tangentWS" and "CL_TangentToWorld" in text):
                fields.add(name)
    return fields
