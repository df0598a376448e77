"""Keeping a GL driver from re-nesting a long chain of temporaries into one deep expression.

The emitter prints a graph one node per statement, so no printed expression is deeper than one
node's. Mesa's GLSL compiler (llvmpipe's, and every Mesa driver's) undoes that before it
optimises: its tree-grafting pass pastes each temporary that is assigned once and read once into
the one expression that reads it, so a chain of N such temporaries becomes a single expression
N levels deep. The passes after it walk that tree recursively, and the grafting itself rescans
the rest of the block for every temporary: a 10,000-node chain took minutes and then overflowed
the stack (a segmentation fault inside the link, in ``customlit check``'s own process).

Grafting leaves alone a variable written through a component mask, so every
:data:`MAX_GRAFT_DEPTH` levels of such a chain the temporary is written into the first
components of a vector one wider and read back::

    vec2 n256_unnest;
    n256_unnest.x = n255 * 0.5 + uv0.y;
    float n256 = n256_unnest.x;

which costs nothing at run time (the wider vector's last component is never read) and bounds the
driver's trees at about :data:`MAX_GRAFT_DEPTH` levels. A 4-vector has no wider vector; it is
kept in a copy read twice (a variable read twice is not pasted either)::

    vec4 n256_unnest = n255 * 0.5 + uv0.yxyx;
    vec4 n256 = vec4(n256_unnest.xy, n256_unnest.zw);

A function without a chain that deep is returned as it is, so ordinary graphs print byte for
byte as before. A chain of matrices or structs is cut at its next scalar or vector link."""

from __future__ import annotations

from customlit.lang import ast as A
from customlit.lang.tree import children, replace, walk
from customlit.lang.types import vec

#: The deepest expression tree (operators and reads, counted the way the driver nests them) a
#: chain of single-use temporaries may reach before it is cut. Far above what a hand-made
#: material's chains reach (the sample graphs' deepest is 18), far below what overflows Mesa's
#: recursion (the 10,000-node chain, about 20,000 levels, crashed 20,000 driver frames deep).
MAX_GRAFT_DEPTH = 192

_COMPONENTS = "xyz"


def bounded(func: A.FuncDef, limit: int = MAX_GRAFT_DEPTH) -> A.FuncDef:
    """``func`` with a masked-write cut wherever a chain of single-use temporaries would grow
    past ``limit`` levels; ``func`` itself when none does."""
    if func.body is None:
        return func
    uses = _read_counts(func)
    taken = {n for s in walk(func) if isinstance(s, A.Decl) for n in s.names} | set(uses)
    state = _Cutter(uses, taken, limit)
    stmts = state.stmts(list(func.body.stmts))
    if not state.cuts:
        return func
    return replace(func, body=replace(func.body, stmts=stmts))


class _Cutter:
    """The running depth of each temporary through one function, and the cuts made."""

    def __init__(self, uses: dict[str, int], taken: set[str], limit: int):
        self.uses, self.taken, self.limit = uses, taken, limit
        self.depth: dict[str, int] = {}
        self.cuts = 0

    def stmts(self, stmts: list[A.Stmt]) -> list[A.Stmt]:
        out: list[A.Stmt] = []
        for s in stmts:
            out.extend(self.stmt(s))
        return out

    def stmt(self, s: A.Stmt) -> list[A.Stmt]:
        if isinstance(s, A.Decl):
            return self.decl(s)
        if isinstance(s, A.Block):
            return [replace(s, stmts=self.stmts(list(s.stmts)))]
        if isinstance(s, A.PPIf):
            return [replace(s, branches=[(c, self.stmts(list(body))) for c, body in s.branches])]
        if isinstance(s, A.If):
            return [replace(s, then=self.nested(s.then), other=None if s.other is None else self.nested(s.other))]
        if isinstance(s, A.For):
            return [replace(s, body=self.nested(s.body))]
        return [s]

    def nested(self, s: A.Stmt) -> A.Stmt:
        got = self.stmt(s)
        return got[0] if len(got) == 1 else A.Block(s.pos, got)

    def decl(self, s: A.Decl) -> list[A.Stmt]:
        if len(s.names) != 1 or s.inits[0] is None:
            for n in s.names:
                self.depth[n] = 0
            return [s]
        name, init = s.names[0], s.inits[0]
        d = _tree_depth(init, self.depth, self.uses)
        if d <= self.limit or not _cuttable(s):
            self.depth[name] = d
            return [s]
        self.depth[name] = 1
        self.cuts += 1
        return _cut(s, self._fresh(name + "_unnest"))

    def _fresh(self, name: str) -> str:
        base, i = name, 1
        while name in self.taken:
            i += 1
            name = f"{base}{i}"
        self.taken.add(name)
        return name


def _cuttable(s: A.Decl) -> bool:
    ty = s.type_
    return not s.const and ty.is_numeric and not ty.is_matrix and not ty.array


def _swizzle(pos, name: str, ty, comps: str):
    """``name.comps`` of the local ``name`` of type ``ty``, typed for the printer."""
    base = A.Var(pos, name)
    base.kind, base.ty = A.NameKind.LOCAL, ty
    m = A.Member(pos, base, comps)
    m.swizzle, m.ty = True, vec(ty.base, len(comps))
    return m


def _cut(s: A.Decl, held: str) -> list[A.Stmt]:
    """``T name = init;`` as ``T' held; held.xy = init; T name = held.xy;`` (T' one wider), or
    for a 4-vector ``T held = init; T name = T(held.xy, held.zw);``."""
    ty, pos, name, init = s.type_, s.pos, s.names[0], s.inits[0]
    if ty.dim == 4:
        halves = A.Construct(pos, ty, [_swizzle(pos, held, ty, "xy"), _swizzle(pos, held, ty, "zw")])
        halves.ty = ty
        return [A.Decl(pos, ty, [held], [init]), A.Decl(pos, ty, [name], [halves])]
    wide = vec(ty.base, ty.dim + 1)
    comps = _COMPONENTS[:ty.dim]
    return [A.Decl(pos, wide, [held], [None]), A.Assign(pos, _swizzle(pos, held, wide, comps), "=", init),
            A.Decl(pos, ty, [name], [_swizzle(pos, held, wide, comps)])]


def _read_counts(func: A.FuncDef) -> dict[str, int]:
    """How many times each name is referenced in ``func`` (reads and assignment targets: a
    temporary assigned again is no single-use temporary, to the driver either)."""
    counts: dict[str, int] = {}
    for n in walk(func):
        if isinstance(n, A.Var):
            counts[n.name] = counts.get(n.name, 0) + 1
    return counts


def _tree_depth(e: A.Expr, depth: dict[str, int], uses: dict[str, int]) -> int:
    """The depth of ``e`` with each single-use temporary's own tree in place of its read.
    Iterative: an expression may be ``MAX_EXPRESSION_DEPTH`` deep."""
    best: dict[int, int] = {}
    stack: list[tuple[A.Node, bool]] = [(e, False)]
    while stack:
        node, done = stack.pop()
        kids = children(node)
        if not done and kids:
            stack.append((node, True))
            stack.extend((k, False) for k in kids)
            continue
        if isinstance(node, A.Var) and uses.get(node.name) == 1:
            best[id(node)] = depth.get(node.name, 0) + 1
        else:
            best[id(node)] = 1 + max((best[id(k)] for k in kids), default=0)
    return best[id(e)]
