"""Per-sample sampler states: the ``sampler:`` of a texture sample and the ``SamplerState`` node.

A sample without ``sampler:`` uses the texture's own sampler (``sampler_Tex``), whose filter and
wrap come from the texture's importer settings. A sample with one names a state the shader fixes
itself: Unity's *inline sampler states*, a ``SamplerState`` whose name spells the state
(``sampler_linear_clamp``, ``sampler_point_clampU_repeatV``, ``sampler_trilinear_repeat_aniso8``),
applied whatever the texture's import settings say (Unity documents them for Direct3D 11/12 and
Metal). So one texture may be read with several states, and the importer ``.meta`` never depends
on them.

Unity's grammar (case-insensitive words in the name): a filter ``Point``/``Linear``/``Trilinear``,
a wrap ``Clamp``/``Repeat``/``Mirror``/``MirrorOnce`` for all axes or per axis (``ClampU_RepeatV``),
optional ``AnisoN`` (N = 2, 4, 8, 16) and ``Compare`` (a depth-comparison sampler). customlit reads
the same words in ``sampler: linear_clampU_repeatV_aniso4`` and as a mapping
(``{filter, wrap | wrap_u/wrap_v, aniso}``); ``compare`` is refused, since a colour texture's sample
cannot use a comparison sampler (``SampleCmp`` takes a depth reference).
"""

from __future__ import annotations

from dataclasses import dataclass

from customlit.errors import CustomLitError, SourcePos, did_you_mean
from customlit.graph.yamlpos import YNode

#: The graph format's sampler filters and wraps (graph/schema.py re-exports them with the format).
SAMPLER_FILTERS = ("point", "linear", "trilinear")
SAMPLER_WRAPS = ("repeat", "clamp", "mirror", "mirror_once")
SAMPLER_ANISO = (2, 4, 8, 16)
#: The keys of a ``sampler:`` mapping and of a ``SamplerState`` node.
SAMPLER_KEYS = ("filter", "wrap", "wrap_u", "wrap_v", "aniso")
# Unity spells MirrorOnce as one word; the graph format also takes mirror_once.
_UNITY_WRAP = {"repeat": "repeat", "clamp": "clamp", "mirror": "mirror", "mirror_once": "mirroronce"}


@dataclass(frozen=True)
class SamplerState:
    """A sample's filter, per-axis wrap and anisotropy. ``explicit``: the graph named them, so the
    sample uses an inline sampler state (``inline_name``) instead of the texture's own sampler.
    ``ref``: the id of a ``SamplerState`` node whose state this is (resolved when the IR is
    built, ``ref_pos`` the position of the name)."""

    filter: str = "linear"
    wrap_u: str = "repeat"
    wrap_v: str = "repeat"
    aniso: int = 0  # 0: no anisotropic filtering
    explicit: bool = False
    pos: SourcePos | None = None
    ref: str | None = None

    @property
    def wrap(self) -> str:
        """The wrap of both axes ('repeat' where they differ: the importer default)."""
        return self.wrap_u if self.wrap_u == self.wrap_v else "repeat"

    def as_dict(self) -> dict[str, str]:
        return {"filter": self.filter, "wrap": self.wrap}

    def key(self) -> tuple:
        """What tells two states apart (positions aside)."""
        return (self.filter, self.wrap_u, self.wrap_v, self.aniso)

    @property
    def inline_name(self) -> str:
        """Unity's inline sampler name for this state: ``sampler_linear_clamp`` for one wrap (the
        name customlit always wrote), ``sampler_point_clampU_repeatV`` per axis, ``_anisoN`` last."""
        u, v = _UNITY_WRAP[self.wrap_u], _UNITY_WRAP[self.wrap_v]
        wrap = u if u == v else f"{u}U_{v}V"
        return f"sampler_{self.filter}_{wrap}" + (f"_aniso{self.aniso}" if self.aniso else "")


def _word_kind(word: str) -> str | None:
    """What one lower-cased word of a sampler name sets, or None when it is no sampler word."""
    if word in SAMPLER_FILTERS:
        return "filter"
    if word in _WRAP_WORDS:
        return "wrap"
    if word[-1:] in ("u", "v") and word[:-1] in _WRAP_WORDS:
        return "wrap_" + word[-1]
    if word.startswith("aniso"):
        return "aniso"
    if word == "compare":
        return "compare"
    return None


_WRAP_WORDS = {"repeat": "repeat", "clamp": "clamp", "mirror": "mirror", "mirroronce": "mirror_once"}
_ALL_WORDS = [*SAMPLER_FILTERS, *_WRAP_WORDS, *(w + a for w in _WRAP_WORDS for a in ("U", "V")),
              *(f"aniso{n}" for n in SAMPLER_ANISO)]


def _words(y: YNode) -> list[tuple[str, SourcePos]]:
    """The ``_``-separated words of a sampler name with their positions (``mirror_once`` is one)."""
    text = str(y.value)
    start = 1 if y.quoted else 0
    out: list[tuple[str, SourcePos]] = []
    i = 0
    for raw in text.split("_"):
        out.append((raw, y.pos.offset(0, 1 + start + i)))
        i += len(raw) + 1
    merged: list[tuple[str, SourcePos]] = []
    for w, p in out:
        low = w.lower()
        if merged and merged[-1][0].lower() == "mirror" and low in ("once", "onceu", "oncev"):
            merged[-1] = (merged[-1][0] + w, merged[-1][1])
        else:
            merged.append((w, p))
    return merged


def is_state_name(text: str) -> bool:
    """Whether a ``sampler:`` string spells a state (else it names a ``SamplerState`` node): its
    first word is a sampler word."""
    first = text.split("_", 1)[0].lower()
    return bool(first) and _word_kind(first) is not None


def _fields_from_name(y: YNode) -> dict[str, tuple[object, SourcePos]]:
    fields: dict[str, tuple[object, SourcePos]] = {}
    for word, pos in _words(y):
        low = word.lower()
        kind = _word_kind(low)
        if kind is None:
            raise CustomLitError(f"'{word}' is not a sampler word", pos,
                                 did_you_mean(word, _ALL_WORDS) or "a filter (point, linear, trilinear), a wrap "
                                 "(repeat, clamp, mirror, mirror_once, or per axis clampU_repeatV), anisoN")
        if kind == "compare":
            fields["compare"] = (True, pos)
            continue
        value: object = low[5:] if kind == "aniso" else _WRAP_WORDS.get(low[:-1] if kind.startswith("wrap_") else low,
                                                                         low)
        if kind == "aniso":
            value = int(value) if str(value).isdigit() else value
        if kind in fields and fields[kind][0] != value:
            raise CustomLitError(f"sampler '{y.value}' sets the {kind.replace('_', ' ')} twice "
                                 f"({fields[kind][0]} and {value})", pos, "keep one")
        fields[kind] = (value, pos)
    return fields


def _fields_from_map(y: YNode, allowed: tuple[str, ...]) -> dict[str, tuple[object, SourcePos]]:
    fields: dict[str, tuple[object, SourcePos]] = {}
    for k, v in y.value.items():
        if k not in allowed and k != "compare":
            raise CustomLitError(f"unknown sampler setting '{k}'", y.key_pos[k],
                                 did_you_mean(k, list(allowed)) or f"use {', '.join(allowed)}")
        if v.is_map() or v.is_list():
            raise CustomLitError(f"sampler {k} must be a word or a number", v.pos)
        fields[k] = (v.value, v.pos)
    return fields


def state_from_fields(fields: dict[str, tuple[object, SourcePos]], pos: SourcePos) -> SamplerState:
    """A checked state from (value, position) per key: unknown words and contradictions are
    positioned errors. What is not given stays linear and repeat, without anisotropy."""
    if "compare" in fields and fields["compare"][0] not in (False, "false", "off"):
        raise CustomLitError("a comparison sampler ('compare') cannot sample a colour texture", fields["compare"][1],
                             "SampleTexture2D takes point, linear or trilinear filtering; shadow maps are URP's")
    flt = "linear"
    if "filter" in fields:
        flt = _one_of(fields["filter"], "filter", SAMPLER_FILTERS)
    wraps = {}
    for key in ("wrap", "wrap_u", "wrap_v"):
        if key in fields:
            given, p = fields[key]
            wraps[key] = _one_of((_WRAP_WORDS.get(str(given).lower(), given), p), key.replace("_", " "),
                                 SAMPLER_WRAPS)
    if "wrap" in wraps and ("wrap_u" in wraps or "wrap_v" in wraps):
        axis = "wrap_u" if "wrap_u" in wraps else "wrap_v"
        raise CustomLitError("sampler gives both wrap (every axis) and a per-axis wrap", fields[axis][1],
                             "give wrap alone, or wrap_u and wrap_v (clampU_repeatV)")
    u = wraps.get("wrap_u", wraps.get("wrap", "repeat"))
    v = wraps.get("wrap_v", wraps.get("wrap", "repeat"))
    aniso = 0
    if "aniso" in fields:
        given, p = fields["aniso"]
        if isinstance(given, bool) or given not in SAMPLER_ANISO:
            raise CustomLitError(f"sampler aniso must be 2, 4, 8 or 16, not {given!r}", p,
                                 "Unity's inline states take Aniso2, Aniso4, Aniso8 or Aniso16")
        if flt == "point":
            raise CustomLitError("anisotropic filtering with a point filter", p,
                                 "anisotropic filtering interpolates: use filter linear or trilinear, or drop aniso")
        aniso = int(given)
    return SamplerState(flt, u, v, aniso, explicit=True, pos=pos)


def _one_of(given: tuple[object, SourcePos], what: str, allowed: tuple[str, ...]) -> str:
    value, pos = given
    if value not in allowed:
        raise CustomLitError(f"sampler {what} must be one of {', '.join(allowed)}, not {value!r}", pos,
                             did_you_mean(str(value), list(allowed)))
    return str(value)


def sampler_state(y: YNode) -> SamplerState:
    """``linear_clamp``, ``point_clampU_mirrorV``, ``{filter: point, wrap: mirror}``, or the id of
    a ``SamplerState`` node (a name whose first word is no sampler word)."""
    if isinstance(y.value, str) and not is_state_name(y.value):
        if not y.value.isidentifier():
            raise CustomLitError(f"sampler '{y.value}' is neither a sampler state nor a node id", y.pos,
                                 "write e.g. linear_clamp, or the id of a SamplerState node")
        return SamplerState(explicit=True, pos=y.pos, ref=y.value)
    if isinstance(y.value, str):
        return state_from_fields(_fields_from_name(y), y.pos)
    if y.is_map():
        return state_from_fields(_fields_from_map(y, SAMPLER_KEYS), y.pos)
    raise CustomLitError("sampler must be like 'linear_clamp', {filter: ..., wrap: ...} or a SamplerState node id",
                         y.pos)
