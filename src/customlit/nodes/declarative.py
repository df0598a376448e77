"""Nodes declared as data: each output is an expression over the node's ports (``Output.expr``).

Most of the library is built this way; a type gets its own build function (``nodes/registry.py``)
only when its outputs depend on parameters or it defines code.
"""

from __future__ import annotations

from customlit.defs.nodes import NodeSpec
from customlit.graph.schema import Node
from customlit.nodes.functions import define_node_functions
from customlit.nodes.registry import BuildContext, NodeBuild, build_function


def build_declarative(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
    """One value per output; a single output takes the node's id as its name. The package
    functions the outputs call (``extra["functions"]``) are defined first."""
    define_node_functions(ctx, spec.extra.get("functions", ()), node.pos)
    inputs = ctx.node_inputs(node, spec)
    single = len(spec.outputs) == 1
    for out in spec.outputs:
        expr = ctx.template(out.expr, inputs, node)
        v = ctx.new_value(node.id if single else f"{node.id}_{out.name}", expr, expr.ty, node.pos)
        ctx.set_output(node, out.name, v)


def builder_for(spec: NodeSpec) -> NodeBuild:
    """The node type's build function, or the declarative one (outputs are port expressions).
    The registrations are made by importing ``nodes/builders.py`` (the pipeline driver does), so
    the IR builder needs no node implementation at import time."""
    return build_function(spec.name) or build_declarative
