"""Geometry nodes whose output is the builtin their parameter names: a UV channel, a space."""

from __future__ import annotations

from customlit.defs.nodes import NodeSpec
from customlit.graph.schema import Node
from customlit.lang import ast as A
from customlit.nodes.registry import BuildContext, node_builder

#: Node type -> the builtin names' stem (``normal`` + ``WS``).
SPACE_BUILTINS = {"Position": "position", "Normal": "normal", "Tangent": "tangent", "ViewDirection": "viewDir"}
SPACE_SUFFIX = {"object": "OS", "world": "WS", "view": "VS", "tangent": "TS"}


@node_builder("UV")
def build_uv(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
    _builtin(ctx, node, spec, f"uv{node.params['channel'].value}")


@node_builder(*SPACE_BUILTINS)
def build_space(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
    _builtin(ctx, node, spec, SPACE_BUILTINS[spec.name] + SPACE_SUFFIX[node.params["space"].value])


def _builtin(ctx: BuildContext, node: Node, spec: NodeSpec, name: str) -> None:
    expr = ctx.resolve(A.Var(node.pos, name))
    ctx.set_output(node, spec.default_output, ctx.new_value(node.id, expr, expr.ty, node.pos))
