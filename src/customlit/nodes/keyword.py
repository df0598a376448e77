"""The Keyword node: a value that differs per material keyword, as Shader Graph's Keyword node.

``{type: Keyword, keyword: _DETAIL, On: ..., Off: ...}`` for a boolean keyword, and one input
per entry (``LOW: ..., MED: ..., HIGH: ...``) for an enum keyword. The node becomes one IR value
with a branch per keyword value (``Value.select``); lowering prints it as ``#if defined(KW)`` /
``#elif`` / ``#else`` (ir/branches.py), so each variant computes only its own branch and a pass
that never reads the node neither tests nor declares the keyword.
"""

from __future__ import annotations

from customlit.defs.nodes import NodeSpec
from customlit.defs.urp import pipeline_keywords
from customlit.errors import CustomLitError, did_you_mean
from customlit.graph.params import FunctionPort
from customlit.graph.schema import Keyword, Node
from customlit.ir.values import dynamic_type
from customlit.lang import ast as A
from customlit.lang.types import FLOAT, Ty
from customlit.nodes.registry import BuildContext, node_builder

BOOLEAN_INPUTS = ("On", "Off")
# YAML 1.1 spellings of a boolean key: a tool that round-trips the file writes On: back as true:.
_ON_KEYS = ("on", "true", "yes", "y")
_OFF_KEYS = ("off", "false", "no", "n")


def _boolean_port(key: str) -> str:
    low = key.lower()
    return "On" if low in _ON_KEYS else "Off" if low in _OFF_KEYS else key


def _keyword(ctx: BuildContext, node: Node) -> Keyword:
    param = node.params["keyword"]  # an identifier: graph/params.py checked it
    name = param.value
    keywords = ctx.graph.keywords
    if name in keywords:
        return keywords[name]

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


@node_builder("Keyword")
def build_keyword(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
    kw = _keyword(ctx, node)
    ports = kw.entries if kw.is_enum else BOOLEAN_INPUTS
    what = f"entries of {kw.name}" if kw.is_enum else "a boolean keyword's inputs"
    # The node's spec declares no ports (extra declared_ports): graph/params.py read every key that
    # is not a parameter as an edge, and which names are valid depends on the keyword.
    given: dict[str, FunctionPort] = {}
    for key, edge in node.inputs.items():
        fp = FunctionPort(key, node.key_pos.get(key, node.pos), None, edge)
        port = fp.name if kw.is_enum else _boolean_port(fp.name)
        if port not in ports:
            near = did_you_mean(fp.name, ports)
            raise CustomLitError(f"Keyword node '{node.id}' has no input '{fp.name}'", fp.pos,
                                 f"{near}; {what}: {', '.join(ports)}" if near else f"{what}: {', '.join(ports)}")
        if port in given:
            raise CustomLitError(f"Keyword node '{node.id}' gives input '{port}' twice ('{given[port].name}' and "
                                 f"'{fp.name}')", fp.pos, "keep one of them")
        given[port] = fp
    raw: list[A.Expr] = []
    for port in ports:
        if port not in given:
            each = f"one per entry of {kw.name}" if kw.is_enum else "On and Off"
            raise CustomLitError(f"Keyword node '{node.id}' is missing input '{port}' ({each})", node.pos,
                                 f"add '{port}: <value or node.port>'")
        edge = given[port].value
        e = ctx.edge(edge, None, f"input '{port}'")
        if not (e.ty.is_scalar or e.ty.is_vector):
            raise CustomLitError(f"input '{port}' of Keyword node '{node.id}' is a {e.ty}; a Keyword node "
                                 "selects between scalars or vectors", edge.pos)
        raw.append(e)
    # Shader Graph's dynamic vector: the narrowest input sets the type; a wider one is truncated,
    # with the builder's warning, and a scalar splats.
    ty: Ty = dynamic_type(raw, node) if raw else FLOAT
    exprs = [ctx.coerce(e, ty, given[port].value.pos, f"input '{port}' of Keyword node '{node.id}'")
             for port, e in zip(ports, raw, strict=True)]
    if kw.is_enum:
        conds: list[A.PPCond | None] = [A.PPDefined(kw.entry_keyword(e)) for e in kw.entries[:-1]] + [None]
    else:
        conds = [A.PPDefined(kw.name), None]
    v = ctx.new_value(node.id, None, ty, node.pos)
    v.select = list(zip(conds, exprs, strict=True))
    ctx.set_output(node, "Out", v)
