"""Swizzle: a vector's components reordered by a mask ('zyx', 'rrr')."""

from __future__ import annotations

import copy

from customlit.defs.nodes import NodeSpec
from customlit.graph.schema import Node
from customlit.lang import ast as A
from customlit.nodes.registry import BuildContext, node_builder


@node_builder("Swizzle")
def build_swizzle(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
    inputs = ctx.node_inputs(node, spec)
    mask = node.params["mask"]
    # The type checker validates the mask (length, one component set) at the mask's position.
    expr = ctx.typecheck(A.Member(mask.pos, copy.deepcopy(inputs["In"]), mask.value))
    ctx.set_output(node, spec.default_output, ctx.new_value(node.id, expr, expr.ty, node.pos))
