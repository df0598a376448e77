"""The node implementations: importing this module registers every build function.

A new node module is added to the import list below. The IR builder looks node types up in
the registry (``nodes/declarative.py``'s ``builder_for``) and imports no implementation, so the
pipeline driver (``compile/pipeline.py``) imports this module.
"""

from __future__ import annotations

# Imported for their @node_builder registrations.
from customlit.nodes import (  # noqa: F401
    custom_function,
    forms,
    geometry,
    interpolator,
    keyword,
    scene,
    subgraph,
    swizzle,
    texture,
    texture_kinds,
    texture_nodes,
    transform,
    values,
)
