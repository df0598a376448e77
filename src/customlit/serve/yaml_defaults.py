""""Copy values to YAML": the page's panel values written back as property defaults.

The edit is positioned, not a re-dump: PyYAML's composer gives each ``default:`` value its exact
start and end offsets in the file, and only those characters are replaced, so comments, key
order, alignment and quoting everywhere else stay byte for byte what the author wrote. A
property without a ``default:`` gets one appended to its mapping (before a flow mapping's ``}``,
or as a new line of a block mapping). The file is replaced atomically (files.py), so an editor or
the watcher never reads half of it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import yaml

from customlit.errors import CustomLitError, SourcePos
from customlit.files import write_file_atomically

Value = float | int | bool | Sequence[float]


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


def _edits(text: str, path: str, values: Mapping[str, Value]) -> list[tuple[int, int, str]]:
    root = yaml.compose(text)
    props = _find(root, "properties") if isinstance(root, yaml.MappingNode) else None
    if props is None or not isinstance(props[1], yaml.MappingNode):
        raise CustomLitError("the graph has no properties: mapping to write defaults into", SourcePos(path, 1, 1))
    edits = []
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


def write_defaults(path: str, values: Mapping[str, Value]) -> str:
    """Set each property's ``default:`` in the graph file at ``path``; returns the new text."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    for start, end, new in _edits(text, path, values):
        text = text[:start] + new + text[end:]
    write_file_atomically(path, text)
    return text
