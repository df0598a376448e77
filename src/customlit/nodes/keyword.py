"""The Keyword node: a value that differs per material keyword, as Shader Graph's Keyword node.

``{type: Keyword, keyword: _DETAIL, On: ..., Off: ...}`` for a boolean keyword, and one input
per entry (``LOW: ..., MED: ..., HIGH: ...``) for an enum keyword. The node becomes one IR value
with a branch per keyword value (``Value.select``); lowering prints it as ``#if defined(KW)`` /
``#elif`` / ``#else`` (ir/branches.py), so each variant computes only its own branch and a pass
that never reads the node neither tests nor declares the keyword.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from customlit.errors import CustomLitError, did_you_mean
from customlit.graph.schema import Keyword, Node
from customlit.graph.yamlpos import YNode
from customlit.lang import ast as A
from customlit.lang.types import FLOAT, Ty

if TYPE_CHECKING:
    from customlit.ir.build import Builder

BOOLEAN_INPUTS = ("On", "Off")
# YAML 1.1 spellings of a boolean key: a tool that round-trips the file writes On: back as true:.
_ON_KEYS = ("on", "true", "yes", "y")
_OFF_KEYS = ("off", "false", "no", "n")


def _boolean_port(key: str) -> str:
    low = key.lower()
    return "On" if low in _ON_KEYS else "Off" if low in _OFF_KEYS else key


def _keyword(b: Builder, node: Node) -> Keyword:
    param = node.params.get("keyword")
    if param is None:
        raise CustomLitError(f"Keyword node '{node.id}' is missing 'keyword'", node.pos,
                             "e.g. keyword: _DETAIL, declared under keywords:")
    name = param.value
    if not isinstance(name, str) or not name.isidentifier():
        raise CustomLitError(f"keyword of node '{node.id}' must be a keyword name, not {name!r}", param.pos,
                             "e.g. keyword: _DETAIL")
    keywords = b.graph.keywords
    if name in keywords:
        return keywords[name]
    from customlit.variants import pipeline_keywords

    owner = next((kw for kw in keywords.values() if name in kw.unity_keywords), None)
    if owner is not None:
        raise CustomLitError(f"'{name}' is one entry of the enum keyword '{owner.name}'", param.pos,
                             f"use keyword: {owner.name} with one input per entry ({', '.join(owner.entries)})")
    if name in pipeline_keywords():
        raise CustomLitError(f"'{name}' is one of URP's own keywords; a Keyword node branches on the graph's "
                             "keywords", param.pos, "declare a keyword of your own under keywords:")
    hint = did_you_mean(name, keywords)
    if hint:
        raise CustomLitError(f"unknown keyword '{name}'", param.pos, hint)
    raise CustomLitError(f"keyword '{name}' has no entry under keywords:", param.pos,
                         f"declare it, e.g. keywords: {{{name}: {{kind: shader_feature, default: off}}}} "
                         f"(or an enum: {{{name}: {{entries: [LOW, HIGH]}}}})")


def build_keyword(b: Builder, node: Node, outs: dict[str, str]) -> None:
    from customlit.graph.loader import edge_from
    from customlit.ir.build import _dynamic_type

    kw = _keyword(b, node)
    ports = kw.entries if kw.is_enum else BOOLEAN_INPUTS
    what = f"entries of {kw.name}" if kw.is_enum else "a boolean keyword's inputs"
    given: dict[str, tuple[str, YNode]] = {}  # port -> (the key as written, its value)
    for key, value in node.params.items():
        if key == "keyword":
            continue
        port = key if kw.is_enum else _boolean_port(key)
        pos = node.key_pos.get(key, node.pos)
        if port not in ports:
            near = did_you_mean(key, ports)
            raise CustomLitError(f"Keyword node '{node.id}' has no input '{key}'", pos,
                                 f"{near}; {what}: {', '.join(ports)}" if near else f"{what}: {', '.join(ports)}")
        if port in given:
            raise CustomLitError(f"Keyword node '{node.id}' gives input '{port}' twice ('{given[port][0]}' and "
                                 f"'{key}')", pos, "keep one of them")
        given[port] = (key, value)
    raw: list[A.Expr] = []
    for port in ports:
        if port not in given:
            each = f"one per entry of {kw.name}" if kw.is_enum else "On and Off"
            raise CustomLitError(f"Keyword node '{node.id}' is missing input '{port}' ({each})", node.pos,
                                 f"add '{port}: <value or node.port>'")
        value = given[port][1]
        edge = edge_from(value, f"input '{port}'")
        e = b.resolve(b.parse_edge(edge))
        e.pos = e.pos or edge.pos
        if not (e.ty.is_scalar or e.ty.is_vector):
            raise CustomLitError(f"input '{port}' of Keyword node '{node.id}' is a {e.ty}; a Keyword node "
                                 "selects between scalars or vectors", value.pos)
        raw.append(e)
    # Shader Graph's dynamic vector: the narrowest input sets the type; a wider one is truncated,
    # with the builder's warning, and a scalar splats.
    ty: Ty = _dynamic_type(raw, node) if raw else FLOAT
    exprs = [b.coerce(e, ty, given[port][1].pos, f"input '{port}' of Keyword node '{node.id}'")
             for port, e in zip(ports, raw, strict=True)]
    if kw.is_enum:
        conds: list[A.PPCond | None] = [A.PPDefined(kw.entry_keyword(e)) for e in kw.entries[:-1]] + [None]
    else:
        conds = [A.PPDefined(kw.name), None]
    if kw.stage == "vertex":
        from customlit.errors import CustomLitWarning

        b.warnings.append(CustomLitWarning(
            f"keyword '{kw.name}' is declared for the vertex stage only, but Keyword node '{node.id}' is "
            "evaluated in the fragment stage, where it is never defined", node.params["keyword"].pos,
            f"use stage: fragment or all in the keywords: entry of {kw.name}"))
    v = b.new_value(node.id, None, ty, node.pos)
    v.select = list(zip(conds, exprs, strict=True))
    outs["Out"] = v.name
