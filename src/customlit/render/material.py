"""What one run sets on a graph's material: ``--variant KW=on|off`` and ``--set NAME=VALUE``.

``probe``, ``preview`` and ``watch`` (and ``customlit.probe``/``render_graph`` in Python) start
from the material Unity creates from the ``.shader``: every property at its default, every
material keyword at its default (a keyword a ``[Toggle]`` or ``[KeywordEnum]`` switches). This
module turns the command line's (or the caller's) changes into one :class:`MaterialSettings`,
checked against the graph the way Unity's inspector would take them, so the three commands draw
and probe the same material:

* ``--variant`` names a material keyword (or, for the preview, a pipeline keyword it emulates);
* ``--set`` names any property the ``.shader`` declares: the graph's own, the toggles and
  ``[KeywordEnum]`` properties added for its keywords, and the library features' properties
  (``_MicroShadowStrength``). Numbers for float/range/int, ``R,G,B[,A]`` for colours, 1 to 4
  numbers for vectors, ``on|off`` for toggles (which also switches their keyword), an entry for
  enums, an image file for textures.

Bad values are errors at ``<command line>`` naming the property and the form it takes.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field

from customlit.defs.features import FEATURES, material_toggles
from customlit.errors import CustomLitError, SourcePos, did_you_mean
from customlit.files import verify_image
from customlit.graph.keywords import material_enums
from customlit.render.variant_args import check_variant_names, parse_variant_args

_CLI = SourcePos("<command line>", 1, 1)
_ON = ("on", "1", "true")
_OFF = ("off", "0", "false")


@dataclass(frozen=True)
class MaterialSettings:
    """A material as one run sets it. ``keywords``: keyword overrides (``--variant`` and the
    keywords of the toggles and enums ``--set`` switches), in ``material_keywords_on``'s form;
    ``values``: uniform values by property (floats, or 4-tuples for colours and vectors);
    ``textures``: image files by texture property."""

    keywords: dict[str, bool] = field(default_factory=dict)
    values: dict[str, float | tuple[float, ...]] = field(default_factory=dict)
    textures: dict[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class _Settable:
    """One property ``--set`` may name: its type and what it switches."""

    name: str
    type: str  # float | range | int | color | vector | toggle | enum | texture2d
    range: tuple[float, float] | None = None
    keyword: str | None = None  # toggles: the keyword they switch
    entries: tuple[str, ...] = ()  # enums: the entries, in KeywordEnum order
    enum_keyword: object = None  # enums: the graph Keyword (its NAME_ENTRY keywords)


def settable_properties(cg) -> dict[str, _Settable]:
    """Every property of the ``.shader``'s Properties block a material can set, by name."""
    out: dict[str, _Settable] = {}
    for p in cg.graph.properties.values():
        out[p.name] = _Settable(p.name, p.type, p.range, p.keyword if p.type == "toggle" else None)
    for t in material_toggles(cg.graph):
        out[t.property] = _Settable(t.property, "toggle", keyword=t.keyword)
    for e in material_enums(cg.graph):
        out[e.property] = _Settable(e.property, "enum", entries=e.entries, enum_keyword=cg.graph.keywords[e.keyword])
    for kw in cg.features:
        for fp in FEATURES[kw].properties:
            out.setdefault(fp.name, _Settable(fp.name, "range", fp.range))
    return out


def parse_assignments(items: Iterable[str], flag: str) -> dict[str, str]:
    """``NAME=VALUE`` strings as a dict (a name given twice: the last wins, as in most CLIs)."""
    out: dict[str, str] = {}
    for item in items:
        name, eq, value = item.partition("=")
        if not eq or not name.strip():
            form = "KEYWORD=on|off" if flag == "--variant" else "NAME=VALUE"
            raise CustomLitError(f"{flag} takes {form}, not '{item}'", _CLI)
        out[name.strip()] = value.strip()
    return out


def material_settings(cg, variant: Mapping[str, object] | Sequence[str] | None = None,
                      values: Mapping[str, object] | Sequence[str] | None = None, *,
                      tool: str = "preview", emulated: frozenset[str] | None = None,
                      others: Sequence = ()) -> MaterialSettings:
    """The material of ``cg`` for one run. ``variant`` and ``values`` are ``--variant``/``--set``
    items (``NAME=VALUE`` strings) or dicts (Python values or the same strings). ``emulated``: the
    pipeline keywords ``--variant`` may name besides the graph's (the preview's SUPPORTED; none
    for the probe). ``others``: further graphs of the same run (a contact sheet): a ``--set``
    name only they declare is skipped here, one none declares is an error."""
    keywords = _variant_dict(variant)
    check_variant_names(keywords, [cg, *others], emulated=emulated, tool=tool)
    assignments = parse_assignments(values, "--set") if _is_items(values) else dict(values or {})
    settable = settable_properties(cg)
    known_elsewhere = set().union(*(settable_properties(o) for o in others)) if others else set()
    out = MaterialSettings(dict(keywords))
    for name, raw in assignments.items():
        prop = settable.get(name)
        if prop is None:
            if name in known_elsewhere:
                continue
            _unknown(name, set(settable) | known_elsewhere)
        _apply(out, prop, raw)
    _check_agreement(keywords, out)
    return out


def _is_items(v) -> bool:
    return v is not None and not isinstance(v, Mapping)


def _variant_dict(variant) -> dict[str, bool]:
    if variant is None:
        return {}
    if _is_items(variant):
        return parse_variant_args(list(variant))
    out = {}
    for name, value in variant.items():
        on = _boolean(value)
        if on is None:
            raise CustomLitError(f"--variant {name}: takes on or off, not {value!r}", _CLI)
        out[name] = on
    return out


def _unknown(name: str, settable: set[str]) -> None:
    hint = did_you_mean(name, sorted(settable))
    raise CustomLitError(f"--set {name}: the material has no property '{name}'" + (f" ({hint})" if hint else ""),
                         _CLI, "possible: " + (" ".join(sorted(settable)) or "none (the graph declares no property)"))


def _bad(prop: _Settable, raw, form: str) -> CustomLitError:
    article = "an" if prop.type[0] in "aeiou" else "a"
    return CustomLitError(f"--set {prop.name}={raw}: {prop.name} is {article} {prop.type} property", _CLI,
                          f"give {form}")


def _apply(out: MaterialSettings, prop: _Settable, raw) -> None:
    """Put one ``--set`` into ``out`` by the property's type."""
    if prop.type in ("float", "range", "int"):
        out.values[prop.name] = _scalar(prop, raw)
    elif prop.type in ("color", "vector"):
        out.values[prop.name] = _vector(prop, raw)
    elif prop.type == "toggle":
        on = _boolean(raw)
        if on is None:
            raise _bad(prop, raw, "on or off, or 1/0, true/false")
        out.values[prop.name] = 1.0 if on else 0.0
        if prop.keyword:
            out.keywords[prop.keyword] = on
    elif prop.type == "enum":
        entry = _entry(prop, raw)
        out.values[prop.name] = float(prop.entries.index(entry))
        for e in prop.entries:
            out.keywords[prop.enum_keyword.entry_keyword(e)] = e == entry
    elif prop.type == "gradient":
        raise CustomLitError(f"--set {prop.name}: a gradient's keys are compiled into the shader, as Shader "
                             "Graph's are; no material sets them", _CLI, "edit the keys in the graph")
    else:  # a texture of any kind (graph/texture_kinds.py)
        out.textures[prop.name] = _image(prop, raw)


def _scalar(prop: _Settable, raw) -> float:
    form = "a whole number" if prop.type == "int" else "a number"
    if prop.range is not None:
        form = f"a number in [{prop.range[0]:g}, {prop.range[1]:g}]"
    try:
        v = float(raw)
    except (TypeError, ValueError):
        raise _bad(prop, raw, form) from None
    if not math.isfinite(v) or (prop.type == "int" and v != int(v)):
        raise _bad(prop, raw, form)
    if prop.range is not None and not prop.range[0] <= v <= prop.range[1]:
        raise CustomLitError(f"--set {prop.name}={raw}: outside the property's range "
                             f"[{prop.range[0]:g}, {prop.range[1]:g}]", _CLI, f"give {form}")
    return v


def _vector(prop: _Settable, raw) -> tuple[float, ...]:
    form = "R,G,B or R,G,B,A, linear, e.g. 0.2,0.3,0.4,1" if prop.type == "color" else \
        "1 to 4 comma-separated numbers X,Y,Z,W, the missing ones 0"
    parts = raw.split(",") if isinstance(raw, str) else list(raw) if isinstance(raw, Sequence) else [raw]
    try:
        nums = [float(x) for x in parts]
    except (TypeError, ValueError):
        raise _bad(prop, raw, form) from None
    counts = (3, 4) if prop.type == "color" else (1, 2, 3, 4)
    if len(nums) not in counts or not all(math.isfinite(x) for x in nums):
        raise _bad(prop, raw, form)
    pad = [1.0] if prop.type == "color" and len(nums) == 3 else [0.0] * (4 - len(nums))
    return tuple(nums + pad)


def _boolean(raw) -> bool | None:
    if isinstance(raw, bool):
        return raw
    text = str(raw).strip().lower()
    return True if text in _ON else False if text in _OFF else None


def _entry(prop: _Settable, raw) -> str:
    text = str(raw).strip()
    for e in prop.entries:
        if e.upper() == text.upper():
            return e
    if text.isdigit() and int(text) < len(prop.entries):
        return prop.entries[int(text)]
    raise _bad(prop, raw, "one of its entries: " + ", ".join(prop.entries))


def _image(prop: _Settable, raw) -> str:
    path = os.path.abspath(os.fspath(raw))
    if not os.path.isfile(path):
        raise CustomLitError(f"--set {prop.name}={raw}: no such image file", _CLI,
                             f"{prop.name} is a texture: give the path of an image (png, jpg, ...)")
    if path.lower().endswith(".npy"):
        raise _bad(prop, raw, "the path of an image file Pillow reads (png, jpg, ...), not an .npy")
    verify_image(path, _CLI, f"--set {prop.name}: the file")
    return path


def _check_agreement(variant: Mapping[str, bool], out: MaterialSettings) -> None:
    """``--variant _FOO=off --set _Foo=on`` names one switch twice: refuse rather than pick."""
    for kw, on in variant.items():
        if out.keywords.get(kw, on) != on:
            raise CustomLitError(f"--variant {kw}={'on' if on else 'off'} and --set switch {kw} the other way",
                                 _CLI, "give it once")
