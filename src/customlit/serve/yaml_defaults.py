""""Copy values to YAML": the page's panel values written back as property defaults, and its
choices of the lighting model's options as ``lighting: {options: ...}``.

The edit is positioned, not a re-dump: PyYAML's composer gives each ``default:`` value its exact
start and end offsets in the file, and only those characters are replaced, so comments, key
order, alignment and quoting everywhere else stay byte for byte what the author wrote. A
property without a ``default:`` gets one appended to its mapping (before a flow mapping's ``}``,
or as a new line of a block mapping). An option is edited the same way: its value replaced, or the
option added to ``options:`` (and ``options:`` to ``lighting:`` when the graph has none), in a
block mapping as a new first line below the mapping's key, so the comments above the entries
already there stay with them. The file is replaced atomically (files.py), so an editor or
the watcher never reads half of it.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence

import yaml

from customlit.errors import CustomLitError, SourcePos
from customlit.files import write_file_atomically

Value = float | int | bool | Sequence[float]
Option = str | Sequence[str]


def format_value(value: Value) -> str:
    """A default as the graphs write them: flow lists, numbers with at most 6 significant digits
    (a slider's 0.6000000001 is 0.6), integers without a point."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(format_value(v) for v in value) + "]"
    if isinstance(value, int):
        return str(value)
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"a default must be finite, not {v}")
    text = f"{v:.6g}"
    return text if ("." in text or "e" in text) else text + ".0"


def _find(mapping: yaml.MappingNode, key: str) -> tuple[yaml.Node, yaml.Node] | None:
    for k, v in mapping.value:
        if isinstance(k, yaml.ScalarNode) and k.value == key:
            return k, v
    return None


def format_option(value: Option) -> str:
    """An option value as plain YAML (``zeltner``, ``[R, TT]``); quoted where YAML would read the
    plain text as something other than that string."""
    if not isinstance(value, str):
        return "[" + ", ".join(format_option(v) for v in value) + "]"
    return value if yaml.safe_load(value) == value and value.strip() == value else json.dumps(value)


def _add_entry(text: str, key: yaml.Node, mapping: yaml.MappingNode, entry: str) -> tuple[int, int, str]:
    """An edit adding ``entry`` (``key: value``) to ``mapping`` (the value of ``key``): before a
    flow mapping's ``}``, or in a block mapping as its first line, right below the key's line (so
    comments above the other entries stay with them)."""
    if mapping.flow_style:
        close = mapping.end_mark.index - 1
        return close, close, (", " if mapping.value else "") + entry
    below = text.index("\n", key.end_mark.index) + 1
    return below, below, f"{' ' * mapping.value[0][0].start_mark.column}{entry}\n"


def _option_edits(text: str, root: yaml.Node, path: str, options: Mapping[str, Option]) -> list[tuple[int, int, str]]:
    lighting = _find(root, "lighting") if isinstance(root, yaml.MappingNode) else None
    if lighting is None or not isinstance(lighting[1], yaml.MappingNode):
        raise CustomLitError("the graph has no lighting: mapping to write options into", SourcePos(path, 1, 1))
    found = _find(lighting[1], "options")
    if found is None:
        entries = ", ".join(f"{k}: {format_option(v)}" for k, v in options.items())
        return [_add_entry(text, *lighting, f"options: {{{entries}}}")]
    if not isinstance(found[1], yaml.MappingNode):
        raise CustomLitError("lighting options: is not a mapping to write options into",
                             SourcePos(path, found[1].start_mark.line + 1, found[1].start_mark.column + 1))
    edits = []
    for name, value in options.items():
        entry = _find(found[1], name)
        if entry is None:
            edits.append(_add_entry(text, *found, f"{name}: {format_option(value)}"))
        else:
            edits.append((entry[1].start_mark.index, entry[1].end_mark.index, format_option(value)))
    return edits


def _edits(text: str, path: str, values: Mapping[str, Value],
           options: Mapping[str, Option] | None = None) -> list[tuple[int, int, str]]:
    root = yaml.compose(text)
    edits = _option_edits(text, root, path, options) if options else []
    if not values:
        return sorted(edits, reverse=True)
    props = _find(root, "properties") if isinstance(root, yaml.MappingNode) else None
    if props is None or not isinstance(props[1], yaml.MappingNode):
        raise CustomLitError("the graph has no properties: mapping to write defaults into", SourcePos(path, 1, 1))
    for name, value in values.items():
        found = _find(props[1], name)
        if found is None or not isinstance(found[1], yaml.MappingNode):
            raise CustomLitError(f"no property '{name}' to write a default for", SourcePos(path, 1, 1))
        prop = found[1]
        new = format_value(value)
        default = _find(prop, "default")
        if default is not None:
            node = default[1]
            edits.append((node.start_mark.index, node.end_mark.index, new))
        elif prop.flow_style:
            close = prop.end_mark.index - 1  # the '}'
            edits.append((close, close, f", default: {new}"))
        else:
            last_key, last_value = prop.value[-1]
            indent = " " * last_key.start_mark.column
            edits.append((last_value.end_mark.index, last_value.end_mark.index, f"\n{indent}default: {new}"))
    return sorted(edits, reverse=True)


def write_defaults(path: str, values: Mapping[str, Value], options: Mapping[str, Option] | None = None) -> str:
    """Set each property's ``default:`` (and each of ``options`` under ``lighting: {options:}``) in
    the graph file at ``path``, in one atomic replacement; returns the new text."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    for start, end, new in _edits(text, path, values, options):
        text = text[:start] + new + text[end:]
    write_file_atomically(path, text)
    return text
