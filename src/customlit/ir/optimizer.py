"""The IR optimiser as a list of named passes, each a function from a ``SurfaceIR`` to a new one.

``optimize`` runs :data:`PASSES` in order. Each pass reads the IR its predecessor left and builds a
new one, sharing every tree it does not change (the trees are frozen: a pass never edits one), so
a pass can be run, tested and reasoned about alone; ``tests/fixtures/passes/`` holds an input and
the expected output of each (``tests/test_passes.py``). The examples below write an IR as its
values in order, then the ports (``value = expression``; ``Port <- expression``).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable

from customlit.defs.nodes import BUILTINS
from customlit.ir.passes import called_functions, const_value, fold, live_values
from customlit.ir.values import SurfaceIR, Value, map_children
from customlit.lang import ast as A
from customlit.lang.tree import key, var_refs


@dataclasses.dataclass(frozen=True)
class Pass:
    """One named step of :func:`optimize`."""

    name: str
    run: Callable[[SurfaceIR], SurfaceIR]


def _replace_refs(e: A.Expr, subst: dict[str, A.Expr]) -> A.Expr:
    if isinstance(e, A.Var) and e.kind == A.NameKind.VALUE and e.name in subst:
        return subst[e.name]  # shared: passes build new nodes and never edit one
    return map_children(e, lambda c: _replace_refs(c, subst))


def _is_trivial(e: A.Expr) -> bool:
    """Worth substituting into every user: a constant, a name, or a swizzle of a name."""
    if isinstance(e, A.Member) and e.swizzle:
        e = e.base
    return const_value(e) is not None or isinstance(e, A.Var)


def _with(ir: SurfaceIR, values: dict[str, Value], ports: dict[str, A.Expr]) -> SurfaceIR:
    return SurfaceIR(values, ports, ir.port_types, ir.builtins, ir.functions, ir.samplers)


def reachable(ir: SurfaceIR) -> SurfaceIR:
    """Keep only the values the ports reach, so what a pass never reads costs it nothing::

        a = uv0.x * 2.0;  b = time;   BaseColor <- a      =>   a = uv0.x * 2.0;   BaseColor <- a
    """
    live = live_values(ir.values, ir.ports)
    return _with(ir, {n: v for n, v in ir.values.items() if n in live}, dict(ir.ports))


def _fold_select(v: Value, subst: dict[str, A.Expr]) -> Value:
    """A Keyword value with its branches folded; when they all came out the same, a plain value
    (``expr``), so the keyword is not tested (nor declared) where it changes nothing."""
    select = [(c, fold(_replace_refs(e, subst))) for c, e in v.select]
    first = select[0][1]
    if all(key(e) == key(first) for _c, e in select[1:]):
        return dataclasses.replace(v, expr=first, select=None)
    return dataclasses.replace(v, select=select)


def fold_and_propagate(ir: SurfaceIR) -> SurfaceIR:
    """Fold constants (in float32, as the GPU computes) and substitute every value that came out
    trivial (a constant, a name or a swizzle of one) into its users, in evaluation order, so a
    chain of them folds through; a Keyword value whose branches fold alike becomes a plain one::

        a = 2.0 * 0.5;  b = uv0 * a;  c = b.x;   Alpha <- c      =>   b = uv0 * 1.0;   Alpha <- b.x
    """
    subst: dict[str, A.Expr] = {}
    kept: dict[str, Value] = {}
    for name, v in ir.values.items():
        if v.select is not None:
            v = _fold_select(v, subst)
            if v.select is not None:
                kept[name] = v  # its branches differ per variant
                continue
        if v.call is not None:
            call = map_children(_replace_refs(v.call, subst), fold)
            kept[name] = v if call is v.call else dataclasses.replace(v, call=call)
            continue
        if v.expr is None:
            kept[name] = v
            continue
        expr = fold(_replace_refs(v.expr, subst))
        if _is_trivial(expr):
            subst[name] = expr
            continue
        kept[name] = v if expr is v.expr else dataclasses.replace(v, expr=expr)
    return _with(ir, kept, {p: fold(_replace_refs(e, subst)) for p, e in ir.ports.items()})


def merge_common(ir: SurfaceIR) -> SurfaceIR:
    """Merge values whose expressions are the same tree (common-subexpression elimination): the
    later one's users read the first. A Keyword value is never merged (its branches differ per
    variant) but becomes a plain value where its branches now read the same, as in
    :func:`fold_and_propagate`; a CustomFunction call is never merged::

        a = sin(time);  b = sin(time);   Alpha <- a * b      =>   a = sin(time);   Alpha <- a * a
    """
    subst: dict[str, A.Expr] = {}
    seen: dict[tuple, str] = {}
    kept: dict[str, Value] = {}
    for name, v in ir.values.items():
        if v.select is not None:
            select = [(c, _replace_refs(e, subst)) for c, e in v.select]
            first = select[0][1]
            if not all(key(e) == key(first) for _c, e in select[1:]):
                same = all(e is e0 for (_c, e), (_c0, e0) in zip(select, v.select, strict=True))
                kept[name] = v if same else dataclasses.replace(v, select=select)
                continue
            v = dataclasses.replace(v, expr=first, select=None)  # its branches merged into one
        if v.call is not None:
            call = _replace_refs(v.call, subst)
            kept[name] = v if call is v.call else dataclasses.replace(v, call=call)
            continue
        if v.expr is None:
            kept[name] = v
            continue
        expr = _replace_refs(v.expr, subst)
        if _is_trivial(expr):  # a Keyword value whose branches merged into one name
            subst[name] = expr
            continue
        k = key(expr)
        if k in seen:
            ref = A.Var(v.pos, seen[k])
            ref.kind, ref.ty = A.NameKind.VALUE, v.ty
            subst[name] = ref
            continue
        seen[k] = name
        kept[name] = v if expr is v.expr else dataclasses.replace(v, expr=expr)
    return _with(ir, kept, {p: _replace_refs(e, subst) for p, e in ir.ports.items()})


def prune(ir: SurfaceIR) -> SurfaceIR:
    """Drop the values, builtins and CustomFunction definitions nothing reads any more (the
    earlier passes leave values whose users now read something else)::

        a = uv0.x;  b = a * 2.0 (users merged away);   Alpha <- a   =>   a = uv0.x;   Alpha <- a
    """
    live = live_values(ir.values, ir.ports)
    values = {n: v for n, v in ir.values.items() if n in live}
    used_builtins: set[str] = set()
    for e in list(ir.ports.values()) + [t for v in values.values() for t in v.trees()]:
        used_builtins |= {name for name, kind in var_refs(e) if kind == A.NameKind.BUILTIN}
    functions = called_functions(ir.functions, [*values.values()], list(ir.ports.values()))
    return SurfaceIR(values, dict(ir.ports), ir.port_types, [b for b in BUILTINS if b in used_builtins],
                     functions, ir.samplers)


#: What :func:`optimize` runs, in order.
PASSES: tuple[Pass, ...] = (
    Pass("reachable", reachable),
    Pass("fold_and_propagate", fold_and_propagate),
    Pass("merge_common", merge_common),
    Pass("prune", prune),
)


def optimize(ir: SurfaceIR, needed_ports: list[str] | None = None) -> SurfaceIR:
    """Run :data:`PASSES` over the ports a pass reads (``needed_ports``; None = all): values no
    needed port reaches are dropped."""
    ports = {p: e for p, e in ir.ports.items() if needed_ports is None or p in needed_ports}
    ir = _with(ir, ir.values, ports)
    for step in PASSES:
        ir = step.run(ir)
    return ir
