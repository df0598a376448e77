"""Variant specialisation: resolve preprocessor conditions whose symbols the compiler fixes.

Profile symbols (``CL_URP17``), model options (``CL_HAIR_ANGLES_FAST``) and features a graph
does not declare are decided at compile time; this pass partially evaluates every ``#if`` on
them, keeping only the live code. Conditions on real keywords survive untouched, so the
output still has exactly the variants URP will compile, and no more.

Also here: function-level dead-code elimination, which drops library functions that nothing
reachable from a target's entry points calls.
"""

from __future__ import annotations

from customlit.lang import ast as A
from customlit.lang.tree import find_all, is_frozen, map_fields, module_functions, replace, same_items


def _partial(c: A.PPCond, fixed: dict[str, bool]) -> bool | A.PPCond:
    """True/False when ``fixed`` decides ``c``, else the residual condition."""
    if isinstance(c, A.PPDefined):
        return fixed.get(c.name, c) if c.name in fixed else c
    if isinstance(c, A.PPNot):
        r = _partial(c.operand, fixed)
        return (not r) if isinstance(r, bool) else A.PPNot(r)
    is_and = isinstance(c, A.PPAnd)
    parts = []
    for p in c.parts:
        r = _partial(p, fixed)
        if isinstance(r, bool):
            if r != is_and:  # False in an AND, True in an OR decides it
                return r
            continue
        parts.append(r)
    if not parts:
        return is_and
    if len(parts) == 1:
        return parts[0]
    return A.PPAnd(parts) if is_and else A.PPOr(parts)


def _branches(branches: list, fixed: dict[str, bool], body_fn) -> tuple[list, list | None]:
    """Specialised branches, or (``[]``, body) when one branch is now unconditional."""
    kept: list = []
    for cond, body in branches:
        r = True if cond is None else _partial(cond, fixed)
        if r is False:
            continue
        body = body_fn(body)
        if r is True:
            if not kept:
                return [], body
            kept.append((None, body))
            return kept, None
        kept.append((r, body))
    return kept, None if kept else []


def specialize_stmts(stmts: list[A.Stmt], fixed: dict[str, bool]) -> list[A.Stmt]:
    """The statements with every ``#if`` that ``fixed`` decides resolved. Copy-on-write: a
    statement with nothing to resolve is the same object, so the cached parse stays shared."""
    out: list[A.Stmt] = []
    for s in stmts:
        if isinstance(s, A.PPIf):
            kept, inline = _branches(s.branches, fixed, lambda b: specialize_stmts(b, fixed))
            if inline is not None:
                out.extend(inline)
            else:
                out.append(A.PPIf(s.pos, kept))
            continue
        out.append(map_fields(s, lambda v: _field(v, fixed)))
    return out


def _field(value: object, fixed: dict[str, bool]) -> object:
    """A statement's field specialised: a statement list is spliced (an ``#if`` decided true
    becomes its statements), a single statement wrapped in a block when it becomes several."""
    if isinstance(value, A.Stmt):
        return _one(value, fixed)
    if isinstance(value, (list, tuple)) and value and all(isinstance(x, A.Stmt) for x in value):
        out = specialize_stmts(list(value), fixed)
        return value if same_items(out, value) else out
    return value


def _one(s: A.Stmt, fixed: dict[str, bool]) -> A.Stmt:
    result = specialize_stmts([s], fixed)
    return result[0] if len(result) == 1 else A.Block(s.pos, result)


def specialize_items(items: list, fixed: dict[str, bool]) -> list:
    out: list = []
    for item in items:
        if isinstance(item, A.PPTop):
            kept, inline = _branches(item.branches, fixed, lambda b: specialize_items(b, fixed))
            if inline is not None:
                out.extend(inline)
            elif kept:
                out.append(A.PPTop(item.pos, kept))
            continue
        if isinstance(item, A.FuncDef) and item.body is not None:
            stmts = specialize_stmts(list(item.body.stmts), fixed)
            if not same_items(stmts, item.body.stmts):
                item = replace(item, body=replace(item.body, stmts=stmts))
        out.append(item)
    return out


def specialize_module(module: A.Module, fixed: dict[str, bool]) -> A.Module:
    return A.Module(module.name, specialize_items(module.items, fixed))


# ---- Function-level dead-code elimination ------------------------------------------------


def called_functions(f: A.FuncDef) -> set[str]:
    """Names the function calls. Kept on a frozen function (the shared library's), so pruning
    the library for a target does not walk every body again."""
    d = f.__dict__
    hit = d.get("_calls")
    if hit is None:
        hit = frozenset() if f.body is None else \
            frozenset(n.name for n in find_all(f.body, A.Call) if n.target == "function") \
            | frozenset(c for _loop in find_all(f.body, A.LightLoop) for c in A.LightLoop.PLATFORM_CALLS)
        if is_frozen(f):
            d["_calls"] = hit
    return set(hit)


def reachable_functions(modules: list[A.Module], roots: set[str]) -> set[str]:
    """Names of the functions reachable from ``roots`` (all overloads of a name count)."""
    calls: dict[str, set[str]] = {}
    for m in modules:
        for f in module_functions(m.items):
            calls.setdefault(f.name, set()).update(called_functions(f))
    seen: set[str] = set()
    todo = [r for r in roots if r in calls]
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        todo.extend(c for c in calls.get(name, ()) if c not in seen)
    return seen


def prune_items(items: list, keep: set[str]) -> list:
    out = []
    for item in items:
        if isinstance(item, A.PPTop):
            branches = [(c, prune_items(b, keep)) for c, b in item.branches]
            if any(b for _c, b in branches):
                out.append(A.PPTop(item.pos, branches))
        elif isinstance(item, A.FuncDef):
            if item.name in keep:
                out.append(item)
        else:
            out.append(item)
    return out
