"""Lowering a surface's values to statements, with each Keyword node as an ``#if`` block.

A Keyword value selects one branch per variant, so a value only one branch reads is computed
inside that branch: the other variants neither sample its textures nor pay for its math. A value
two branches (or anything outside) read is computed once before the block. Each value's *home*
is the innermost branch that contains every use of it: the common prefix of its users' homes,
where a home is the path of (Keyword value, branch index) pairs from the function's top level.
"""

from __future__ import annotations

from customlit.ir.values import Value, value_refs, value_var
from customlit.lang import ast as A

Home = tuple[tuple[str, int], ...]


def _common(a: Home, b: Home) -> Home:
    n = 0
    while n < len(a) and n < len(b) and a[n] == b[n]:
        n += 1
    return a[:n]


def value_homes(values: dict[str, Value], ports: dict[str, A.Expr]) -> dict[str, Home]:
    """The branch each value is computed in (``()``: before any ``#if``). ``values`` are in
    evaluation order, so walking them backwards meets every user before what it uses."""
    uses: dict[str, Home] = {}

    def use(name: str, home: Home) -> None:
        uses[name] = _common(uses[name], home) if name in uses else home

    for e in ports.values():
        for r in value_refs(e):
            use(r, ())
    homes: dict[str, Home] = {}
    for name in reversed(list(values)):
        v = values[name]
        if v.owner is not None:  # a CustomFunction's out local lives where its call does
            homes[name] = homes.get(v.owner, uses.get(name, ()))
            continue
        home = uses.get(name, ())
        if v.call is not None:  # the call sits where every one of its outputs is read
            found = [uses[o] for o in v.outputs if o in uses]
            home = found[0] if found else ()
            for h in found[1:]:
                home = _common(home, h)
        homes[name] = home
        if v.select is not None:
            for i, (_c, e) in enumerate(v.select):
                for r in value_refs(e):
                    use(r, (*home, (name, i)))
        for t in ([v.expr] if v.expr is not None else []) + ([v.call] if v.call is not None else []):
            for r in value_refs(t):
                use(r, home)
    return homes


def value_statements(values: dict[str, Value], ports: dict[str, A.Expr]) -> list[A.Stmt]:
    """The statements computing ``values``, Keyword values as ``#if``/``#elif``/``#else``
    blocks assigning a local declared just before them."""
    homes = value_homes(values, ports)
    buckets: dict[Home, list[Value]] = {}
    for name, v in values.items():
        buckets.setdefault(homes[name], []).append(v)

    def emit(home: Home) -> list[A.Stmt]:
        out: list[A.Stmt] = []
        for v in buckets.get(home, ()):
            if v.select is not None:
                out.append(A.Decl(v.pos, v.ty, [v.name], [None]))
                branches = []
                for i, (cond, e) in enumerate(v.select):
                    body = emit((*home, (v.name, i)))
                    body.append(A.Assign(e.pos or v.pos, value_var(v), "=", e))
                    branches.append((cond, body))
                out.append(A.PPIf(v.pos, branches))
            elif v.call is not None:
                out.append(A.ExprStmt(v.pos, v.call))
            else:
                out.append(A.Decl(v.pos, v.ty, [v.name], [v.expr]))
        return out

    return emit(())
