"""The IR: a graph as a list of named, typed values (a DAG), plus the master-port expressions.

A value is one local of the generated surface function. Its expression is a typed AST tree
whose references to other values are ``Var`` nodes with ``kind == 'value'``, so passes can
walk, fold, merge and drop values without knowing about YAML or node types.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, field

from customlit.errors import SourcePos
from customlit.lang import ast as A
from customlit.lang.types import Ty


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

    def copy(self) -> SurfaceIR:
        import copy

        return copy.deepcopy(self)


def children(e: A.Expr) -> list[A.Expr]:
    if isinstance(e, A.Unary):
        return [e.operand]
    if isinstance(e, A.Binary):
        return [e.left, e.right]
    if isinstance(e, A.Cond):
        return [e.cond, e.then, e.other]
    if isinstance(e, (A.Call, A.Construct)):
        return list(e.args)
    if isinstance(e, A.Cast):
        return [e.operand]
    if isinstance(e, A.Member):
        return [e.base]
    if isinstance(e, A.Index):
        return [e.base, e.index]
    return []


def map_children(e: A.Expr, fn: Callable[[A.Expr], A.Expr]) -> A.Expr:
    """Replace each direct child ``c`` of ``e`` by ``fn(c)``, in place; returns ``e``."""
    if isinstance(e, A.Unary):
        e.operand = fn(e.operand)
    elif isinstance(e, A.Binary):
        e.left, e.right = fn(e.left), fn(e.right)
    elif isinstance(e, A.Cond):
        e.cond, e.then, e.other = fn(e.cond), fn(e.then), fn(e.other)
    elif isinstance(e, (A.Call, A.Construct)):
        e.args = [fn(a) for a in e.args]
    elif isinstance(e, A.Cast):
        e.operand = fn(e.operand)
    elif isinstance(e, A.Member):
        e.base = fn(e.base)
    elif isinstance(e, A.Index):
        e.base, e.index = fn(e.base), fn(e.index)
    return e


def walk(e: A.Expr) -> Iterator[A.Expr]:
    yield e
    for c in children(e):
        yield from walk(c)


def value_refs(e: A.Expr) -> set[str]:
    return {n.name for n in walk(e) if isinstance(n, A.Var) and n.kind == "value"}


def value_var(v: Value, pos: SourcePos | None = None) -> A.Var:
    out = A.Var(pos, v.name)
    out.kind = "value"
    out.ty = v.ty
    return out
