"""Custom interpolators: the graph's ``interpolators:`` section, values the vertex stage computes
and the fragment stage reads through ``CustomInterpolator`` nodes (Shader Graph's custom
interpolator blocks and its Custom Interpolator node).

A mapping keyed by name, like ``properties:`` and ``inputs:``, because an interpolator is a named
port of the vertex stage, written ``name: {type: float3, value: edge}``; the edge is evaluated per
vertex as ``VertexOffset``'s is (ir/stages.py), so the same nodes may feed both.
"""

from __future__ import annotations

from dataclasses import dataclass

from customlit.errors import CustomLitError, SourcePos
from customlit.graph.params import edge_from
from customlit.graph.schema import Edge
from customlit.graph.yamlpos import YNode, check_keys, expect_map, read_choice
from customlit.lang.names import IDENT

#: The types an interpolator may carry: what one float4 varying slot packs (as Shader Graph's).
INTERPOLATOR_TYPES = ("float", "float2", "float3", "float4")


@dataclass
class Interpolator:
    name: str
    type: str  # one of INTERPOLATOR_TYPES
    value: Edge
    pos: SourcePos  # the declaration's key, where errors about the interpolator point

    @property
    def rows(self) -> int:
        """Components it takes of a float4 slot."""
        return 1 if self.type == "float" else int(self.type[-1])


def read_interpolators(node: YNode) -> dict[str, Interpolator]:
    """The ``interpolators:`` mapping, by name: a graph's output must not depend on the order its
    YAML lists keys in (tests/test_determinism.py), so neither the vertex function's parameters
    nor the packing follow the declaration order."""
    m = expect_map(node, "interpolators")
    out: dict[str, Interpolator] = {}
    for name, entry in m.items():
        pos = node.key_pos[name]
        if not IDENT.fullmatch(name):
            raise CustomLitError(f"interpolator name '{name}' is not an identifier", pos,
                                 "use letters, digits and _, starting with a letter")
        em = expect_map(entry, f"interpolator '{name}'")
        check_keys(entry, ("type", "value"), f"interpolator '{name}'")
        for key in ("type", "value"):
            if key not in em:
                raise CustomLitError(f"interpolator '{name}' needs a {key}", pos,
                                     f"e.g. {name}: {{type: float3, value: positionOS}}")
        ty = read_choice(em["type"], f"type of interpolator '{name}'", INTERPOLATOR_TYPES)
        out[name] = Interpolator(name, ty, edge_from(em["value"], f"interpolator '{name}'"), pos)
    return dict(sorted(out.items()))
