"""Which texture properties a graph uses as normal maps: those whose samples reach Unity's normal
unpack. The lint warns about a normal map read raw, and the Unity target imports such a texture
with the normal-map importer type; both ask this one analysis of the IR."""

from __future__ import annotations

from customlit.ir.values import walk
from customlit.lang import ast as A
from customlit.lang.tree import stmt_exprs

# Unity's normal unpack functions (core's Packing.hlsl); customlit's CL_UnpackNormalRG is not one.
UNITY_NORMAL_UNPACK = frozenset({"UnpackNormal", "UnpackNormalScale"})
_SAMPLE_CALLS = frozenset({"SAMPLE_TEXTURE2D", "SAMPLE_TEXTURE2D_LOD"})


def unpacked_textures(values: dict, ports: dict[str, A.Expr], functions: list[A.FuncDef]) -> set[str]:
    """Texture properties whose samples reach Unity's normal unpack in these values and ports, or
    are passed to a function (a CustomFunction) that calls it."""
    memo: dict[str, set[str]] = {}

    def sampled(e: A.Expr) -> set[str]:
        """Textures whose samples flow into ``e``, through the values it names."""
        out: set[str] = set()
        for n in walk(e):
            if isinstance(n, A.Call) and n.name in _SAMPLE_CALLS and n.args and isinstance(n.args[0], A.Var):
                out.add(n.args[0].name)
            elif isinstance(n, A.Var) and n.name in values:  # a value (kind 'value' or, lowered, 'local')
                if n.name not in memo:
                    memo[n.name] = set()  # the IR is a DAG; this also stops any cycle
                    v = values[n.name]
                    memo[n.name] = sampled(v.expr) if v.expr is not None else set()
                out |= memo[n.name]
        return out

    found: set[str] = set()
    bodies_unpack = {f.name for f in functions if _calls_unpack(f)}
    for v in values.values():
        if v.call is not None and v.call.name in bodies_unpack:
            for arg in v.call.args:
                found |= sampled(arg)
    for e in [v.expr for v in values.values() if v.expr is not None] + list(ports.values()):
        for n in walk(e):
            if isinstance(n, A.Call) and n.name in UNITY_NORMAL_UNPACK and n.args:
                found |= sampled(n.args[0])
    return found


def _calls_unpack(f: A.FuncDef) -> bool:
    return any(isinstance(n, A.Call) and n.name in UNITY_NORMAL_UNPACK
               for e in stmt_exprs(f.body) for n in walk(e))
