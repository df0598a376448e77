"""The CustomInterpolator node: the fragment stage's read of a graph's custom interpolator.

The read is a global of the pass (``clInterp_<name>``) that the pass's fragment input fills from
its packed varyings before ``CL_Surface`` runs (``templates/urp/_io.j2``, ``glsl/_fragment_input.j2``);
the vertex stage computes the value (ir/stages.py). A global rather than a ``CustomLitFragment``
field keeps the fragment struct, and so every graph without interpolators, as it was.
"""

from __future__ import annotations

from customlit.defs.nodes import NodeSpec
from customlit.errors import CustomLitError, did_you_mean
from customlit.graph.schema import Node
from customlit.lang.checker import Symbol
from customlit.lang.types import parse_type_name
from customlit.nodes.registry import BuildContext, node_builder

#: The prefix of the global a read becomes; ir/stages.py refuses it in the vertex stage.
INTERPOLATOR_PREFIX = "clInterp_"


def interpolator_global(name: str) -> str:
    """The pass global that holds interpolator ``name`` in the fragment stage."""
    return INTERPOLATOR_PREFIX + name


@node_builder("CustomInterpolator")
def build_custom_interpolator(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
    setting = node.params["name"]
    declared = ctx.graph.interpolators
    if setting.value not in declared:
        hint = did_you_mean(setting.value, list(declared)) or (
            f"the graph's interpolators: {', '.join(declared)}" if declared else
            f"declare it: interpolators: {{{setting.value}: {{type: float3, value: ...}}}}")
        raise CustomLitError(f"unknown interpolator '{setting.value}'", setting.pos, hint)
    ty = parse_type_name(declared[setting.value].type)
    name = interpolator_global(setting.value)
    ctx.program.globals.setdefault(name, Symbol(ty, "global", writable=False))
    out = ctx.template(name, {}, node)
    ctx.set_output(node, "Out", ctx.new_value(node.id, out, out.ty, node.pos))
