"""The IR: a graph as a list of named, typed values (a DAG), plus the master-port expressions.

A value is one local of the generated surface function. Its expression is a typed AST tree
whose references to other values are ``Var`` nodes with ``kind == 'value'``, so passes can
walk, fold, merge and drop values without knowing about YAML or node types.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from customlit.errors import CustomLitError, SourcePos
from customlit.graph.schema import Node
from customlit.lang import ast as A
from customlit.lang.tree import children, freeze, map_children, var_refs, walk
from customlit.lang.types import FLOAT, Ty


@dataclass
class Value:
    name: str
    ty: Ty
    expr: A.Expr | None  # None for the outputs of a call value
    pos: SourcePos | None = None
    # A CustomFunction call: one statement that assigns several out-values at once.
    call: A.Call | None = None
    outputs: list[str] = field(default_factory=list)  # for call values: the out locals, in order
    owner: str | None = None  # for out locals: the call value that assigns them
    # A Keyword node: (preprocessor condition, expression) per branch, the last one's condition
    # None (#else). Lowered to #if blocks (ir/branches.py); ``expr`` is then None.
    select: list[tuple[A.PPCond | None, A.Expr]] | None = None

    def trees(self) -> list[A.Expr]:
        """Every expression the value evaluates (its references to other values are in these)."""
        out: list[A.Expr] = [] if self.expr is None else [self.expr]
        if self.call is not None:
            out.append(self.call)
        if self.select is not None:
            out.extend(e for _c, e in self.select)
        return out


@dataclass
class SurfaceIR:
    """Everything the targets need about one graph's surface function."""

    values: dict[str, Value]  # in a valid evaluation order
    ports: dict[str, A.Expr]  # master port -> typed expression
    port_types: dict[str, Ty]
    builtins: list[str]  # builtin locals in use, in BUILTINS order
    functions: list[A.FuncDef]  # CustomFunction definitions
    samplers: dict[str, dict]  # texture property -> sampler state used by its samples

    def freeze(self) -> SurfaceIR:
        """Freeze every tree, so the passes (which share them across a graph's passes) cannot
        edit one in place; returns ``self``."""
        for v in self.values.values():
            v.expr = freeze(v.expr) if v.expr is not None else None
            v.call = freeze(v.call) if v.call is not None else None
            if v.select is not None:
                v.select = [(c, freeze(e)) for c, e in v.select]
        self.ports = {p: freeze(e) for p, e in self.ports.items()}
        self.functions = [freeze(f) for f in self.functions]
        return self


def value_refs(e: A.Expr) -> set[str]:
    return {name for name, kind in var_refs(e) if kind == A.NameKind.VALUE}


def value_var(v: Value, pos: SourcePos | None = None) -> A.Var:
    out = A.Var(pos, v.name)
    out.kind = A.NameKind.VALUE
    out.ty = v.ty
    return out


__all__ = ["Value", "SurfaceIR", "children", "map_children", "walk", "value_refs", "value_var"]


def dynamic_type(exprs: list[A.Expr], node: Node) -> Ty:
    """Shader Graph's dynamic vector: the smallest vector among the inputs; scalars splat."""
    dims = [e.ty.rows for e in exprs if e.ty.is_vector]
    for e in exprs:
        if not (e.ty.is_scalar or e.ty.is_vector):
            raise CustomLitError(f"node '{node.id}' takes scalars or vectors, not {e.ty}", e.pos or node.pos)
    return Ty("float", min(dims)) if dims else FLOAT
