"""Nodes whose outputs depend on a choice (Rotate's unit, Normal Blend's mode, Screen Position's
mode, Flipbook's inversions): each choice parameter's word is replaced, in the output
expressions, by the text ``extra["forms"][param][word]`` (``{param}`` marks the place), and the
node is then built like a declarative one. ``extra["modes"]`` instead gives whole output
expressions per word of one parameter, where the forms differ more than a term."""

from __future__ import annotations

import dataclasses

from customlit.defs.nodes import NODES, NodeSpec
from customlit.graph.schema import Node
from customlit.nodes.declarative import build_declarative
from customlit.nodes.registry import BuildContext, node_builder


def chosen_spec(node: Node, spec: NodeSpec) -> NodeSpec:
    """The spec with the node's choices written into its output expressions."""
    if "modes" in spec.extra:
        param, table = spec.extra["modes"]
        exprs = table[node.params[param].value]
        outputs = tuple(dataclasses.replace(o, expr=exprs.get(o.name, o.expr)) for o in spec.outputs)
        return dataclasses.replace(spec, outputs=outputs)
    words = {name: table[node.params[name].value] for name, table in spec.extra["forms"].items()}
    outputs = tuple(dataclasses.replace(o, expr=o.expr.format(**words)) for o in spec.outputs)
    return dataclasses.replace(spec, outputs=outputs)


def build_chosen(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
    build_declarative(ctx, node, chosen_spec(node, spec))


node_builder(*(name for name, spec in NODES.items() if "forms" in spec.extra or "modes" in spec.extra))(build_chosen)
