"""The SubGraph node: a sub-graph file's nodes built into the using graph (see ``ir/subgraph.py``)."""

from __future__ import annotations

from customlit.defs.nodes import NodeSpec
from customlit.graph.schema import Node
from customlit.nodes.registry import BuildContext, node_builder


@node_builder("SubGraph")
def build_subgraph(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
    # The expansion builds with a second builder sharing this one's IR, so it needs the IR
    # builder itself, not only the BuildContext protocol; imported here, as ir/build.py imports
    # the node registry.
    from customlit.ir.subgraph import expand_subgraph  # lazy: loads the expander only for a graph with a subgraph node

    expand_subgraph(ctx, node)  # type: ignore[arg-type]
