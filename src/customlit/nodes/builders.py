"""The node implementations: importing this module registers every build function.

A new node module is added to the import list below; ``builder_for`` is the lookup the IR
builder makes for each node.
"""

from __future__ import annotations

# Imported for their @node_builder registrations.
from customlit.nodes import (  # noqa: F401
    custom_function,
    geometry,
    keyword,
    scene,
    subgraph,
    swizzle,
    texture,
    texture_kinds,
    values,
)
from customlit.nodes.declarative import build_declarative
from customlit.nodes.library import NodeSpec
from customlit.nodes.registry import NodeBuild, build_function


def builder_for(spec: NodeSpec) -> NodeBuild:
    """The node type's build function, or the declarative one (outputs are port expressions)."""
    return build_function(spec.name) or build_declarative
