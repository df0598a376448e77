"""Enum keywords: how a ``keywords:`` entry with ``entries:`` reads, and the ``[KeywordEnum]``
material property Unity needs to switch it.

Unity's KeywordEnum drawer turns on ``PROPERTY_ENTRY`` (both upper-cased) for the entry the
material chose, so the property's name must upper-case to the keyword's name: ``_TINT`` gets
the property ``_Tint`` and the keywords ``_TINT_RED``, ``_TINT_GREEN``... as Shader Graph's enum
keywords do. A material without such a property would have none of them on, whatever the graph's
default says.
"""

from __future__ import annotations

from dataclasses import dataclass

from customlit.defs.urp import pipeline_keywords
from customlit.errors import CustomLitError, SourcePos, did_you_mean
from customlit.graph.yamlpos import YNode

# Unity's KeywordEnum drawer takes at most nine names.
MAX_ENTRIES = 9


def _is_identifier(text: str) -> bool:
    return text.isidentifier() and text.isascii()


def enum_entries(name: str, node: YNode, default: YNode | None
                 ) -> tuple[tuple[str, ...], tuple[SourcePos, ...], str]:
    """(entries, their positions, the default entry) of an enum keyword's YAML."""
    if not node.is_list():
        raise CustomLitError(f"entries of keyword '{name}' must be a list of names", node.pos,
                             "e.g. entries: [LOW, MED, HIGH]")
    items = node.value
    if not 2 <= len(items) <= MAX_ENTRIES:
        raise CustomLitError(f"enum keyword '{name}' has {len(items)} entr{'y' if len(items) == 1 else 'ies'}; "
                             f"it needs 2 to {MAX_ENTRIES}", node.pos,
                             "a keyword with one entry is a boolean keyword: drop entries:"
                             if len(items) == 1 else f"Unity's KeywordEnum takes at most {MAX_ENTRIES} names")
    entries: list[str] = []
    seen: dict[str, SourcePos] = {}
    for item in items:
        v = item.value
        if isinstance(v, bool):
            raise CustomLitError(f"entry of keyword '{name}' reads as the boolean {str(v).lower()} in YAML",
                                 item.pos, "quote it (\"ON\") or choose another name")
        if not isinstance(v, str) or not _is_identifier(v):
            raise CustomLitError(f"entry {v!r} of keyword '{name}' is not an identifier", item.pos,
                                 "use letters, digits and underscores, not starting with a digit (e.g. LOW)")
        if v.upper() in seen:
            raise CustomLitError(f"entry '{v}' of keyword '{name}' repeats the entry at {seen[v.upper()]}",
                                 item.pos, "Unity's keyword is the upper-cased name: entries must differ "
                                 "in more than case")
        seen[v.upper()] = item.pos
        entries.append(v)
    if default is None:
        chosen = entries[0]
    else:
        chosen = default.value if isinstance(default.value, str) else str(default.value)
        if chosen not in entries:
            raise CustomLitError(f"default '{chosen}' of keyword '{name}' is not one of its entries", default.pos,
                                 did_you_mean(chosen, entries) or f"entries: {', '.join(entries)}")
    return tuple(entries), tuple(i.pos for i in items), chosen


def enum_property_name(keyword: str) -> str:
    """``_TINT`` -> ``_Tint``, ``_DETAIL_LEVEL`` -> ``_Detail_Level``: Unity's property style,
    upper-casing back to the keyword (the underscores stay, or KeywordEnum's keywords would be
    ``_DETAILLEVEL_...``)."""
    return "_".join(p[:1].upper() + p[1:].lower() for p in keyword.split("_"))


def entry_label(entry: str) -> str:
    """The inspector's name of an entry, which KeywordEnum upper-cases back into the keyword."""
    return "_".join(p[:1].upper() + p[1:].lower() for p in entry.split("_"))


@dataclass(frozen=True)
class EnumProperty:
    keyword: str
    property: str
    label: str
    entries: tuple[str, ...]
    default_index: int

    def shaderlab(self) -> str:
        names = ", ".join(entry_label(e) for e in self.entries)
        return f'[KeywordEnum({names})] {self.property}("{self.label}", Float) = {self.default_index}'


def material_enums(graph) -> list[EnumProperty]:
    """The ``[KeywordEnum]`` property of each enum keyword a material switches (a global
    ``multi_compile`` is a script's to set, as with toggles), by keyword name."""
    out = []
    for kw in sorted(graph.keywords.values(), key=lambda k: k.name):
        if not kw.is_enum or (kw.kind == "multi_compile" and kw.scope == "global"):
            continue
        name = enum_property_name(kw.name)
        if name in graph.properties:
            raise CustomLitError(f"enum keyword '{kw.name}' needs the material property '{name}' (KeywordEnum "
                                 f"makes its keywords from that name), but the property at "
                                 f"{graph.properties[name].pos} takes it", kw.pos, "rename that property")
        label = " ".join(p[:1].upper() + p[1:].lower() for p in kw.name.split("_") if p)
        out.append(EnumProperty(kw.name, name, label, kw.entries, kw.entries.index(kw.default_entry or kw.entries[0])))
    return out


def check_keyword_names(graph) -> None:
    """An enum's ``NAME_ENTRY`` keywords must not be another keyword of the graph: both lines
    would declare it, and one switch would flip the other."""
    owner: dict[str, str] = {}
    for kw in sorted(graph.keywords.values(), key=lambda k: k.name):
        for unity in kw.unity_keywords:
            if unity in owner and owner[unity] != kw.name:
                other = graph.keywords[owner[unity]]
                raise CustomLitError(f"keywords '{other.name}' (at {other.pos}) and '{kw.name}' both declare the "
                                     f"Unity keyword '{unity}'", kw.pos,
                                     "rename one of them (an enum's keywords are NAME_ENTRY)")
            owner[unity] = kw.name


def check_graph_keywords(graph) -> None:
    """Refuse graph keywords that are URP's own (see :func:`pipeline_keywords`)."""
    urp = pipeline_keywords()
    for kw in sorted(graph.keywords.values(), key=lambda k: k.name):
        for name in kw.unity_keywords:
            if name in urp:
                raise CustomLitError(f"keyword '{name}' is one of URP's own (declared by {', '.join(urp[name])})",
                                     kw.pos, "URP declares and sets it already; give the graph's keyword another name")
    check_keyword_names(graph)
