"""The graph format (version 1) as dataclasses: what a loaded, validated graph holds.

Every value keeps the :class:`~customlit.errors.SourcePos` of the YAML it came from, so the
later stages (node typing, expression checking, cycles) can still point at the user's text.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Generic, TypeVar

from customlit.errors import SourcePos
from customlit.graph.render_state import RENDER_STATE_KEYS, PassState
from customlit.graph.samplers import SAMPLER_FILTERS, SAMPLER_WRAPS, SamplerState  # noqa: F401 (the format's words)
from customlit.graph.texture_kinds import TEXTURE_KINDS, TextureKind
from customlit.lang.types import Ty

if TYPE_CHECKING:
    from customlit.defs.custom_model import CustomLighting

FORMAT_VERSION = 1

# Unity's texture defaults, as ShaderLab spells them.
TEXTURE_DEFAULTS = ("white", "black", "grey", "gray", "bump", "linearGrey", "red")
# Cube, array and 3D textures: Unity's plain colours (no normal-map or data defaults).
KIND_TEXTURE_DEFAULTS = ("white", "black", "grey", "gray")
PROPERTY_TYPES = ("float", "range", "color", "vector", "texture2d", "toggle", "int", "texturecube", "texture2darray",
                  "texture3d", "gradient")
KEYWORD_KINDS = ("shader_feature", "multi_compile")
KEYWORD_SCOPES = ("local", "global")
KEYWORD_STAGES = ("all", "vertex", "fragment")
# The keys each part of a graph may have: the loader's checks and the JSON Schema
# (graph/json_schema.py) both read them, so an editor's completion is what customlit accepts.
PROPERTY_KEYS = ("type", "default", "label", "range", "keyword", "scale_offset", "hdr", "attributes", "order", "file",
                 "flipbook", "mode", "colors", "alphas", "instanced",
                 "precision")
# Property types whose cbuffer member may be declared half (URP Lit: half4 _BaseColor, half _Cutoff).
HALF_PROPERTY_TYPES = ("float", "range", "color", "vector")
KEYWORD_KEYS = ("kind", "scope", "stage", "default", "entries")
# model: custom's own sections (graph/custom_lighting.py reads them).
CUSTOM_LIGHTING_KEYS = ("ports", "setup", "light", "indirect")
# Per-material lighting toggles (graph/toggles.py).
LIGHTING_TOGGLE_KEYS = ("additional_lights", "light_cookies", "fog", "lightmaps", "reflection_probes")
LIGHTING_KEYS = ("model", "options", *CUSTOM_LIGHTING_KEYS, *LIGHTING_TOGGLE_KEYS)
SURFACE_KEYS = ("alpha_clip", "cull", "blend", "zwrite", *RENDER_STATE_KEYS)
CULL_MODES = ("back", "front", "off")


@dataclass
class Property:
    name: str
    type: str
    default: Any
    pos: SourcePos
    label: str = ""
    range: tuple[float, float] | None = None
    keyword: str | None = None  # toggles: the keyword [Toggle(KW)] switches
    scale_offset: bool = False  # textures: declare NAME_ST tiling/offset
    hdr: bool = False  # colors: [HDR]
    attributes: tuple[str, ...] = ()  # extra inspector attributes, e.g. "NoScaleOffset"
    order: int = 0  # inspector position; ties sort by name, so YAML key order never matters
    file: str | None = None  # textures: an image beside the graph the preview binds and builds copy
    precision: str = "float"  # float | half: the cbuffer member's type (half for mobile, as URP Lit)
    flipbook: tuple[int, int] | None = None  # array and 3D textures: the file's grid (graph/texture_kinds.py)
    gradient: Any = None  # gradients: the keys (graph/gradient.py); compile-time constants, no uniform
    instanced: bool = False  # per-instance: GPU-instancing buffer and DOTS block (targets/instancing.py)

    @property
    def is_texture(self) -> bool:
        return self.type in TEXTURE_KINDS

    @property
    def texture_kind(self) -> TextureKind:
        return TEXTURE_KINDS[self.type]


@dataclass
class Keyword:
    """A material keyword: boolean (``name`` on or off) or, with ``entries``, an enum of which
    exactly one Unity keyword ``NAME_ENTRY`` is on (Unity's KeywordEnum, Shader Graph's enum
    keyword). ``default`` is the boolean's; ``default_entry`` the enum's."""

    name: str
    kind: str  # shader_feature | multi_compile
    scope: str  # local | global
    stage: str  # all | vertex | fragment
    default: bool
    pos: SourcePos
    entries: tuple[str, ...] = ()  # enum entries as the graph spells them (node input names)
    default_entry: str | None = None
    entry_pos: tuple[SourcePos, ...] = ()

    @property
    def is_enum(self) -> bool:
        return bool(self.entries)

    def entry_keyword(self, entry: str) -> str:
        """Unity's keyword for an enum entry: the name and the entry upper-cased, as KeywordEnum
        makes them from the property name and the entry's display name."""
        return f"{self.name}_{entry.upper()}"

    @property
    def unity_keywords(self) -> tuple[str, ...]:
        """The keywords this declares, in pragma order."""
        return tuple(self.entry_keyword(e) for e in self.entries) if self.entries else (self.name,)

    @property
    def default_keywords(self) -> frozenset[str]:
        """The keywords a new material has on."""
        if self.entries:
            return frozenset({self.entry_keyword(self.default_entry or self.entries[0])})
        return frozenset({self.name}) if self.default else frozenset()

    @property
    def directive(self) -> str:
        d = self.kind + ("_local" if self.scope == "local" else "")
        return d + ("" if self.stage == "all" else "_" + self.stage)


@dataclass
class Edge:
    """A value flowing into a port: an expression text (which may be a plain node reference),
    or a constant number/list. ``pos`` is where the text starts in the YAML file."""

    text: str
    pos: SourcePos
    block: bool = False
    constant: Any = None  # a number or list of numbers, when the YAML gave one


# The typed parameter values a node holds (graph/params.py reads them; defined here, beside
# Edge, which FunctionPort carries, so the graph model needs no import of its readers).
T = TypeVar("T")


@dataclass(frozen=True)
class Setting(Generic[T]):
    """A parameter that is a plain value (a property name, a space, a mask, a channel), with the
    position of the YAML that gave it (the node's position for a default)."""

    value: T
    pos: SourcePos


@dataclass(frozen=True)
class FunctionPort:
    """One input or output of a CustomFunction: ``pos`` is its name's key. Inputs carry their
    ``value`` edge and the ``type`` declared with ``{type, value}`` (None: the value's own type);
    outputs carry their type."""

    name: str
    pos: SourcePos
    type: Ty | None = None
    value: Edge | None = None


@dataclass(frozen=True)
class Code:
    """Source text of the shading subset (a CustomFunction body); ``block``: a ``|`` block, whose
    text starts on the line after ``pos``'s indicator (see ``string_origin``)."""

    text: str
    pos: SourcePos
    block: bool = False


#: What ``Node.params`` holds, by the parameter's kind.
ParamValue = Edge | Setting | SamplerState | tuple[FunctionPort, ...] | Code


@dataclass
class Node:
    """A node as ``graph/params.py`` read it against its ``NodeSpec``: ``inputs`` are the ports
    the graph connected (unconnected ones take their spec default when built), ``params`` the
    typed parameters by name (``Edge``, ``Setting``, ``SamplerState``, ``FunctionPort`` tuples,
    ``Code``), defaults filled in."""

    id: str
    type: str
    pos: SourcePos
    type_pos: SourcePos
    inputs: dict[str, Edge] = field(default_factory=dict)
    params: dict[str, ParamValue] = field(default_factory=dict)
    key_pos: dict[str, SourcePos] = field(default_factory=dict)  # where each port/param key is


@dataclass
class Lighting:
    model: str
    options: dict[str, Any]
    pos: SourcePos
    option_pos: dict[str, SourcePos] = field(default_factory=dict)
    #: model: custom: its ports and functions, read by graph/custom_lighting.py (None otherwise).
    custom: CustomLighting | None = None
    #: Per-material lighting toggles (graph/toggles.py): only the keys the graph sets.
    toggles: dict[str, Any] = field(default_factory=dict)
    toggle_pos: dict[str, SourcePos] = field(default_factory=dict)  # each toggle's key


# ShaderLab's (source, destination) Blend factors of each ``surface.blend``: the one table the
# .shader's Blend line and the preview's GL blend state are both made from.
BLEND_FACTORS = {
    "opaque": ("One", "Zero"),
    "alpha": ("SrcAlpha", "OneMinusSrcAlpha"),
    "additive": ("One", "One"),
    "premultiply": ("One", "OneMinusSrcAlpha"),
}
BLEND_MODES = tuple(BLEND_FACTORS)


@dataclass
class Surface:
    """Render state of the material."""

    alpha_clip: bool = False
    cull: str = "back"  # back | front | off
    blend: str = "opaque"  # opaque | alpha | additive | premultiply
    zwrite: bool = True
    # graph/render_state.py: the colour pass's ztest/color_mask/offset/stencil, per-pass overrides,
    # the queue tag, alpha-to-coverage and the shadow switches (defaults: today's output).
    state: PassState = PassState()
    passes: dict[str, PassState] = field(default_factory=dict)
    queue: str | None = None
    alpha_to_mask: bool = False
    cast_shadows: bool = True
    receive_shadows: bool = True
    warnings: list = field(default_factory=list)  # CustomLitWarning: render state Unity draws wrongly
    pass_pos: dict[str, SourcePos] = field(default_factory=dict)  # where each passes: entry is

    def pass_state(self, pass_name: str) -> PassState:
        """What the graph sets for a pass: the surface-level keys are the colour pass's
        (ForwardLit, whose ZWrite is ``zwrite``), ``passes:`` overrides any pass."""
        own = self.passes.get(pass_name, PassState())
        return self.state.merged(own) if pass_name == "ForwardLit" else own

    @property
    def transparent(self) -> bool:
        """Blended surfaces go to URP's Transparent queue: drawn after opaques, back to front."""
        return self.blend != "opaque"

    @property
    def blend_factors(self) -> tuple[str, str]:
        return BLEND_FACTORS[self.blend]


@dataclass
class Graph:
    path: str
    shader: str
    name: str
    lighting: Lighting
    properties: dict[str, Property]
    keywords: dict[str, Keyword]
    nodes: dict[str, Node]
    inputs: dict[str, Edge]
    input_pos: dict[str, SourcePos]
    surface: Surface
    features: dict[str, Any] = field(default_factory=dict)
    #: Where the shader path comes from (the ``shader:`` value, or the top of the file for the
    #: default path): ``build`` names both graphs when two claim one Unity shader name.
    shader_pos: SourcePos | None = None
    #: Custom interpolators (graph/interpolators.py), name -> Interpolator, in declaration order.
    interpolators: dict[str, Any] = field(default_factory=dict)
