"""Value nodes: a material property, a constant, an expression of the shading subset."""

from __future__ import annotations

from customlit.defs.nodes import NodeSpec
from customlit.errors import CustomLitError, did_you_mean
from customlit.graph.schema import Node
from customlit.lang import ast as A
from customlit.nodes.registry import BuildContext, node_builder


@node_builder("Property")
def build_property(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
    param = node.params["property"]
    name = param.value
    if name not in ctx.graph.properties:
        raise CustomLitError(f"undefined property '{name}'", param.pos, did_you_mean(str(name), ctx.graph.properties))
    prop = ctx.graph.properties[name]
    if prop.is_texture:
        raise CustomLitError(f"'{name}' is a texture; sample it with a {prop.texture_kind.sample_node} node", param.pos)
    if prop.type == "gradient":
        raise CustomLitError(f"'{name}' is a gradient; read it with a SampleGradient node", param.pos)
    _single_value(ctx, node, ctx.resolve(A.Var(param.pos, name)))


@node_builder("Constant")
def build_constant(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
    _single_value(ctx, node, ctx.edge(node.params["value"], None, "value"))


@node_builder("Expression")
def build_expression(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
    _single_value(ctx, node, ctx.edge(node.params["expr"], None, "expr"))


def _single_value(ctx: BuildContext, node: Node, expr: A.Expr) -> None:
    ctx.set_output(node, "Out", ctx.new_value(node.id, expr, expr.ty, node.pos))
