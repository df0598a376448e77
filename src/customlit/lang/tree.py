"""Generic traversal, copy-on-write rebuilding, freezing and structural identity of AST trees.

Every function here reads a node's children from its dataclass fields, so a new node type in
``lang/ast.py`` is walked, rebuilt, frozen and compared without being listed anywhere else (the
way sqlglot's ``Expression.walk``/``transform`` read ``arg_types``). Trees are shared once they
are checked: a pass never edits a node, it asks :func:`map_children`/:func:`replace` for a new
one, and :func:`freeze` makes any edit of a shared tree raise.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Iterator
from typing import TypeVar

from customlit.lang import ast as A

N = TypeVar("N")

# Field annotations that never hold a child node: skipping them keeps the walk to the few fields
# that can. Anything not listed is looked at (and filtered by type) at run time.
_LEAF_ANNOTATIONS = frozenset({
    "str", "bool", "int", "float", "NameKind", "Ty", "Ty | None", "SourcePos | None", "list[str]", "str | None",
    "PPCond",
})
_CHILD_FIELDS: dict[type, tuple[str, ...]] = {}
_FROZEN_OF = A.FROZEN_OF
_ALL_FIELDS: dict[type, tuple[str, ...]] = {}


def _child_fields(cls: type) -> tuple[str, ...]:
    names = _CHILD_FIELDS.get(cls)
    if names is None:
        names = tuple(f.name for f in dataclasses.fields(cls) if f.type not in _LEAF_ANNOTATIONS)
        _CHILD_FIELDS[cls] = names
    return names


def _fields(cls: type) -> tuple[str, ...]:
    names = _ALL_FIELDS.get(cls)
    if names is None:
        names = tuple(f.name for f in dataclasses.fields(cls))
        _ALL_FIELDS[cls] = names
    return names


def _collect(value: object, out: list) -> None:
    if isinstance(value, A.Node):
        out.append(value)
    elif isinstance(value, (list, tuple)):
        for item in value:
            _collect(item, out)


def _flat(value: object) -> list:
    out: list = []
    _collect(value, out)
    return out


# How a field's annotation says to read its children: a node, an optional node, a list of nodes;
# anything else is flattened and filtered at run time.
_SINGLE = frozenset({"Expr", "Stmt", "Block"})
_OPTIONAL = frozenset({"Expr | None", "Stmt | None", "Block | None"})
_LIST = frozenset({"list[Expr]", "list[Stmt]", "list[Node]"})
_GETTERS: dict[type, Callable[[object], list]] = {}


def _getter(cls: type) -> Callable[[object], list]:
    """A function returning a node's children, generated once per class from its fields (a
    walk calls it for every node, and a generic loop over getattr/isinstance was most of it)."""
    parts = []
    for f in dataclasses.fields(cls):
        if f.type in _LEAF_ANNOTATIONS:
            continue
        if f.type in _SINGLE:
            parts.append(f"[n.{f.name}]")
        elif f.type in _OPTIONAL:
            parts.append(f"([] if n.{f.name} is None else [n.{f.name}])")
        elif f.type in _LIST:
            parts.append(f"list(n.{f.name})")
        else:
            parts.append(f"_flat(n.{f.name})")
    fn = eval("lambda n: " + (" + ".join(parts) if parts else "[]"), {"_flat": _flat})  # noqa: S307
    _GETTERS[cls] = fn
    return fn


def children(node: A.Node) -> list[A.Node]:
    """The direct child nodes, in field order (lists and ``#if`` branches flattened)."""
    get = _GETTERS.get(type(node))
    if get is None:
        get = _getter(type(node))
    return get(node)


def walk(node: A.Node) -> Iterator[A.Node]:
    """``node`` and every node below it, pre-order. Iterative: a 10^4-deep expression chain
    must not reach Python's recursion limit."""
    getters = _GETTERS
    stack = [node]
    while stack:
        n = stack.pop()
        yield n
        get = getters.get(type(n))
        kids = (get or _getter(type(n)))(n)
        if kids:
            kids.reverse()
            stack.extend(kids)


def var_refs(node: A.Node) -> frozenset[tuple[str, str]]:
    """(name, kind) of every ``Var`` under ``node``. Kept on frozen nodes: a graph's passes share
    its value trees, and liveness asks each pass for the references of every value."""
    d = node.__dict__
    hit = d.get("_vars")
    if hit is not None:
        return hit
    if isinstance(node, A.Var):
        out = frozenset(((node.name, node.kind),))
    else:
        kids = children(node)
        out = frozenset().union(*(var_refs(c) for c in kids)) if kids else frozenset()
    if type(node) in A.THAWED:
        d["_vars"] = out
    return out


def find_all(node: A.Node, *types: type[N]) -> Iterator[N]:
    """The nodes under ``node`` (itself included) of the given types, pre-order."""
    return (n for n in walk(node) if isinstance(n, types))


def replace(node: N, **changes: object) -> N:
    """A new, unfrozen node like ``node`` with ``changes`` to its fields (copy-on-write: the
    fields not changed are shared, not copied)."""
    cls = type(node)
    cls = A.THAWED.get(cls, cls)
    new = cls.__new__(cls)
    d = new.__dict__
    d.update(node.__dict__)
    for cache in _CACHES:
        d.pop(cache, None)
    d.update(changes)
    return new


def _map_value(value: object, fn: Callable[[A.Node], A.Node]) -> object:
    if isinstance(value, A.Node):
        return fn(value)
    if isinstance(value, (list, tuple)):
        items = [_map_value(v, fn) for v in value]
        if all(a is b for a, b in zip(items, value, strict=True)):
            return value
        return type(value)(items)
    return value


def map_children(node: N, fn: Callable[[A.Node], A.Node]) -> N:
    """``node`` with each direct child ``c`` replaced by ``fn(c)``: ``node`` itself when nothing
    changed, else a new node sharing the unchanged children. Never edits ``node``."""
    changes = {}
    for name in _child_fields(type(node)):
        old = getattr(node, name)
        new = _map_value(old, fn)
        if new is not old:
            changes[name] = new
    return replace(node, **changes) if changes else node


def map_fields(node: N, fn: Callable[[object], object]) -> N:
    """Like :func:`map_children`, but ``fn`` gets each child-holding field's whole value (a node,
    or a list of them), for passes that rewrite a statement list as a list (splicing)."""
    changes = {}
    for name in _child_fields(type(node)):
        old = getattr(node, name)
        new = fn(old)
        if new is not old:
            changes[name] = new
    return replace(node, **changes) if changes else node


def same_items(a: list | tuple, b: list | tuple) -> bool:
    """Whether two sequences hold the same objects (a copy-on-write pass changed nothing)."""
    return len(a) == len(b) and all(x is y for x, y in zip(a, b, strict=True))


def transform(node: A.Node, fn: Callable[[A.Node], A.Node]) -> A.Node:
    """Bottom-up rewrite: children first, then ``fn`` on the (possibly rebuilt) node."""
    return fn(map_children(node, lambda c: transform(c, fn)))


_CACHES = ("_key", "_folded", "_vars", "_calls", "_printed", "_function_names")


def clone(value: N, place: Callable[[int, int], object] | None = None) -> N:
    """A deep, unfrozen copy of a tree, with lists for the tuples :func:`freeze` made (types and
    positions, which are immutable, are shared).
    For the checker, which annotates the trees it is given: a cached parse is cloned, not
    re-parsed, and this is several times faster than ``copy.deepcopy``'s memo bookkeeping.
    ``place``: map each position's (line, col) to the position to give the copy (a parse cached
    by its text is placed where this occurrence of the text is)."""
    if isinstance(value, (list, tuple)):
        return [clone(v, place) for v in value]  # type: ignore[return-value]  # freeze made the lists tuples
    cls = type(value)
    cls = A.THAWED.get(cls, cls)
    if cls not in _FROZEN_OF and not isinstance(value, A.Node):
        return value
    new = cls.__new__(cls)
    d = new.__dict__
    thawed = A.THAWED
    for k, v in value.__dict__.items():
        if k in _CACHES:
            continue
        t = type(v)
        if t is list or t is tuple or t in _FROZEN_OF or t in thawed or isinstance(v, A.Node):
            d[k] = clone(v, place)
        elif k == "pos" and place is not None and v is not None:
            d[k] = place(v.line, v.col)
        else:
            d[k] = v
    return new


def is_frozen(value: object) -> bool:
    return type(value) in A.THAWED


def freeze(value: N) -> N:
    """Make a tree immutable in place, and return it: lists become tuples and each node becomes
    its class's frozen twin (see ``lang/ast.py``). Already-frozen subtrees are not walked again,
    so freezing a graph's trees, which share the library's, costs only the graph's own nodes."""
    if isinstance(value, (list, tuple)):
        return tuple([freeze(v) for v in value])  # type: ignore[return-value]
    cls = type(value)
    twin = _FROZEN_OF.get(cls)
    if twin is None:
        if cls in A.THAWED or not A.is_tree_class(cls):
            return value  # frozen already, or not a tree class (Ty, SourcePos, str ...)
        twin = A.frozen_twin(cls)
    d = value.__dict__
    for k, v in d.items():
        t = type(v)
        if t is list or t is tuple or t in _FROZEN_OF or isinstance(v, A.Node):
            d[k] = freeze(v)
    value.__class__ = twin
    return value


def _key_of(value: object) -> object:
    if isinstance(value, float):
        return repr(value)  # 0.0 and -0.0 print differently, so they are different constants
    if isinstance(value, (list, tuple)):
        return tuple(_key_of(v) for v in value)
    if type(value) in A.FROZEN_OF or type(value) in A.THAWED or isinstance(value, A.Node):
        return key(value)  # type: ignore[arg-type]
    return value


def key(node: object) -> tuple:
    """Structural identity: equal for trees that mean the same (class, types, names, values and
    children), whatever their positions. Cached on frozen nodes, which cannot change under it.
    This, not printed text, is what CSE merges on, so the IR does not need a printer."""
    d = node.__dict__
    cached = d.get("_key")
    if cached is not None:
        return cached
    cls = type(node)
    cls = A.THAWED.get(cls, cls)
    out = (cls.__name__, *(_key_of(getattr(node, f)) for f in _fields(cls) if f != "pos"))
    if type(node) in A.THAWED:
        d["_key"] = out
    return out


def stmt_exprs(s: A.Stmt):
    """The outermost expressions of a statement tree (those not inside another expression)."""
    stack = [s]
    while stack:
        n = stack.pop()
        if isinstance(n, A.Expr):
            yield n
            continue
        kids = children(n)
        kids.reverse()
        stack.extend(kids)


def module_functions(items: list):
    """The functions of a module's items, including those under a top-level ``#if``."""
    for item in items:
        if isinstance(item, A.PPTop):
            for _c, body in item.branches:
                yield from module_functions(body)
        elif isinstance(item, A.FuncDef):
            yield item


def always_returns(stmts: list[A.Stmt]) -> bool:
    """Whether every path through ``stmts`` ends in a return (conservatively)."""
    for s in reversed(stmts):
        if isinstance(s, A.Return):
            return True
        if isinstance(s, A.Block):
            if always_returns(s.stmts):
                return True
        elif isinstance(s, A.If):
            if s.other is not None and always_returns([s.then]) and always_returns([s.other]):
                return True
        elif isinstance(s, A.PPIf):
            if s.branches[-1][0] is None and all(always_returns(b) for _c, b in s.branches):
                return True
    return False


def assigns(stmts: list[A.Stmt], name: str) -> bool:
    """Whether the statements assign ``name`` (or a part of it), or pass it to a call, which may
    take it as an out argument."""
    for s in stmts:
        for t in find_all(s, A.Assign, A.Call):
            if isinstance(t, A.Call):
                if any(isinstance(a, A.Var) and a.name == name for a in t.args):
                    return True  # passed on as an out argument
                continue
            root = t.target
            while isinstance(root, (A.Member, A.Index)):
                root = root.base
            if isinstance(root, A.Var) and root.name == name:
                return True
    return False


__all__ = ["children", "walk", "find_all", "replace", "map_children", "map_fields", "same_items", "transform",
           "clone", "freeze", "is_frozen", "key", "var_refs",
           "stmt_exprs", "module_functions", "always_returns", "assigns"]
