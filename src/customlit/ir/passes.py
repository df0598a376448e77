"""IR passes: constant folding and the values the ports reach (what ``ir/optimizer.py``'s named
passes are built from), then lowering to the ``CL_Surface`` function a pass calls.

Folding works in float32, the precision both targets compute in, so a folded constant is the
value the GPU would have produced.
"""

from __future__ import annotations

import functools
import math
import struct

from customlit.defs.nodes import BUILTINS
from customlit.ir.branches import value_statements
from customlit.ir.values import SurfaceIR, Value, map_children, value_refs
from customlit.lang import ast as A
from customlit.lang.builtins import FOLDABLE
from customlit.lang.parser import parse_expression
from customlit.lang.tree import clone, find_all, freeze
from customlit.lang.types import Ty, parse_type_name

# ---- Constant folding --------------------------------------------------------------------


Const = tuple[float, ...]
_F32 = struct.Struct("<f")


def f32(x: float) -> float:
    """``x`` rounded to float32 (to infinity past float32's range), as the GPU stores it."""
    try:
        return _F32.unpack(_F32.pack(x))[0]
    except OverflowError:
        return math.copysign(math.inf, x)


def const_value(e: A.Expr) -> Const | None:
    """The float32 components of a constant float/int expression (scalar or vector), else None."""
    if isinstance(e, (A.FloatLit, A.IntLit)) and e.ty is not None and e.ty.is_scalar:
        return (f32(float(e.value)),)
    if isinstance(e, A.Unary) and e.op == "-":
        v = const_value(e.operand)
        return None if v is None else tuple(-x for x in v)
    if isinstance(e, A.Construct) and e.ty.is_vector:
        parts = [const_value(a) for a in e.args]
        if any(p is None for p in parts):
            return None
        out = tuple(x for p in parts for x in p)
        return out * e.ty.dim if len(out) == 1 else out
    if isinstance(e, A.Cast) and e.ty.is_floatlike and (e.ty.is_scalar or e.ty.is_vector):
        v = const_value(e.operand)
        if v is None:
            return None
        if len(v) == 1:
            return v * e.ty.dim
        return v[: e.ty.dim]
    return None


def literal(values: Const, ty: Ty, pos) -> A.Expr | None:
    vals = [f32(x) for x in values]
    if any(not math.isfinite(v) for v in vals):
        return None
    if ty.is_scalar:
        out: A.Expr = A.FloatLit(pos, vals[0], ty.base == "half")
        out.ty = ty
        return out
    args = []
    for v in vals:
        a = A.FloatLit(pos, v, ty.base == "half")
        a.ty = Ty(ty.base)
        args.append(a)
    out = A.Construct(pos, ty, args)
    out.ty = ty
    return out


# Float32 arithmetic in Python floats: each IEEE operation of two float32 values computed in
# double and rounded once to float32 is exactly the float32 operation (a double has more than
# twice float32's precision), and so is sqrt; min, max, abs, floor, ceil and comparisons are
# exact. The transcendental functions (exp, log, sin, pow ...) are numpy's float32 routines, as
# before, imported only when a graph folds one: numpy is a fifth of a cold build's start-up.


def _div(a: float, b: float) -> float:
    if b == 0.0:
        if a == 0.0 or a != a:
            return math.nan
        return math.copysign(math.inf, a) * math.copysign(1.0, b)
    return f32(a / b)


def _sqrt(x: float) -> float:
    return f32(math.sqrt(x)) if x >= 0.0 else math.nan


def _rounded(fn, x: float) -> float:
    """floor/ceil as C computes them: an integral float keeping the sign of a zero result
    (``ceil(-0.25)`` is ``-0.0``, which prints differently from ``0.0``)."""
    return math.copysign(float(fn(x)), x)


def _min(a: float, b: float) -> float:
    return a if a < b else b  # of two equal values (0.0 and -0.0) the second, as numpy's minimum


def _max(a: float, b: float) -> float:
    return a if a > b else b


def _clip(x: float, lo: float, hi: float) -> float:
    return x if x != x else min(max(x, lo), hi)


def _smoothstep(a: float, b: float, x: float) -> float:
    t = _clip(_div(f32(x - a), f32(b - a)), 0.0, 1.0)
    return f32(f32(t * t) * f32(3.0 - f32(2.0 * t)))


_EXACT: dict[str, object] = {
    "saturate": lambda x: _clip(x, 0.0, 1.0), "abs": abs, "sqrt": _sqrt,
    "floor": lambda x: _rounded(math.floor, x), "ceil": lambda x: _rounded(math.ceil, x),
    "frac": lambda x: f32(x - _rounded(math.floor, x)), "rsqrt": lambda x: _div(1.0, _sqrt(x)),
    "rcp": lambda x: _div(1.0, x),
    "min": lambda a, b: _min(a, b), "max": lambda a, b: _max(a, b),
    "step": lambda a, x: 1.0 if x >= a else 0.0, "clamp": lambda x, a, b: _min(_max(x, a), b),
    "lerp": lambda a, b, t: f32(a + f32(f32(b - a) * t)), "smoothstep": _smoothstep,
}
_NUMPY = ("exp", "exp2", "log", "log2", "sin", "cos", "pow")
_BIN = {"+": lambda a, b: f32(a + b), "-": lambda a, b: f32(a - b), "*": lambda a, b: f32(a * b), "/": _div}


def _numpy_call(name: str, vals: list[Const]) -> Const:
    import numpy as np

    fn = {"exp": np.exp, "exp2": np.exp2, "log": np.log, "log2": np.log2, "sin": np.sin, "cos": np.cos,
          "pow": np.power}[name]
    with np.errstate(all="ignore"):
        out = fn(*(np.array(v, dtype=np.float32) for v in vals)).astype(np.float32)
    return tuple(float(x) for x in out)


def _broadcast(vals: list[Const], n: int) -> list[Const]:
    return [v * n if len(v) == 1 else v for v in vals]


def fold(e: A.Expr) -> A.Expr:
    """Fold constant subtrees and the identities x*1, x+0, x-0, x/1 (bottom-up).

    Folding is a pure function of the tree, so a frozen tree's result is kept on it (frozen in
    turn): a graph's five passes fold its shared values once, not five times."""
    if type(e) in A.THAWED:
        d = e.__dict__
        done = d.get("_folded")
        if done is None:
            done = d["_folded"] = freeze(_fold(e))
        return done
    return _fold(e)


def _fold(e: A.Expr) -> A.Expr:
    e = map_children(e, fold)
    if not (e.ty is not None and e.ty.is_floatlike and (e.ty.is_scalar or e.ty.is_vector)):
        return e
    if isinstance(e, A.Binary) and e.op in _BIN:
        a, b = const_value(e.left), const_value(e.right)
        if a is not None and b is not None:
            a, b = _broadcast([a, b], max(len(a), len(b)))
            op = _BIN[e.op]
            return literal(tuple(op(x, y) for x, y in zip(a, b, strict=True)), e.ty, e.pos) or e
        if b is not None and all(x == (1 if e.op in "*/" else 0) for x in b) and e.left.ty == e.ty:
            return e.left
        if a is not None and e.op in "+*" and all(x == (1 if e.op == "*" else 0) for x in a) and e.right.ty == e.ty:
            return e.right
    if isinstance(e, A.Call) and e.target == "intrinsic" and e.name in FOLDABLE and \
            (e.name in _EXACT or e.name in _NUMPY):
        vals = [const_value(a) for a in e.args]
        if all(v is not None for v in vals):
            vals = _broadcast(vals, e.ty.dim)
            if e.name in _NUMPY:
                out = _numpy_call(e.name, vals)
            else:
                fn = _EXACT[e.name]
                out = tuple(fn(*xs) for xs in zip(*vals, strict=True))
            return literal(out, e.ty, e.pos) or e
    if isinstance(e, (A.Cast, A.Construct, A.Unary)):
        v = const_value(e)
        if v is not None:
            return literal(v, e.ty, e.pos) or e
    if isinstance(e, A.Member) and e.swizzle:
        v = const_value(e.base)
        if v is not None:
            idx = ["xyzw".index(c) if c in "xyzw" else "rgba".index(c) for c in e.name]
            if len(v) == 1:
                v = v * 4
            return literal(tuple(v[i] for i in idx), e.ty, e.pos) or e
    return e


# ---- Value-level passes ------------------------------------------------------------------


def live_values(values: dict[str, Value], ports: dict[str, A.Expr]) -> set[str]:
    """The values the ports reach (a CustomFunction's outputs keep its call, and the call its outputs)."""
    live: set[str] = set()
    todo = [r for e in ports.values() for r in value_refs(e)]
    while todo:
        n = todo.pop()
        if n in live or n not in values:
            continue
        live.add(n)
        v = values[n]
        if v.owner is not None:
            todo.append(v.owner)
        if v.call is not None:
            todo.extend(value_refs(v.call))
            todo.extend(v.outputs)
        if v.expr is not None:
            todo.extend(value_refs(v.expr))
        for _c, e in v.select or ():
            todo.extend(value_refs(e))
    return live


# ---- Lowering ----------------------------------------------------------------------------


@functools.lru_cache(maxsize=64)
def _builtin_expr(text: str) -> A.Expr:
    """A builtin's defining expression, parsed once per process (the checker types a clone)."""
    return freeze(parse_expression(text, lambda line, col: None))


def called_functions(functions: list[A.FuncDef], values: list[Value], ports: list[A.Expr]) -> list[A.FuncDef]:
    """The graph's functions the values and ports call, directly (a CustomFunction's call, a
    node expression's) or through other graph functions (a file's helpers), in definition order."""
    defs = {f.name: f for f in functions}
    trees = [t for v in values for t in v.trees()] + ports
    todo = [c.name for t in trees for c in find_all(t, A.Call) if c.name in defs]
    called: set[str] = set()
    while todo:
        name = todo.pop()
        if name not in called:
            called.add(name)
            todo.extend(c.name for c in find_all(defs[name].body, A.Call) if c.name in defs)
    return [f for f in functions if f.name in called]


def surface_function(ir: SurfaceIR, all_ports: list[str], defaults: dict[str, A.Expr]) -> A.FuncDef:
    """``CustomLitSurface CL_Surface(CustomLitFragment IN)``: builtins, values, then each port.
    Ports the pass does not read get the model's default (a constant the compiler drops)."""
    stmts: list[A.Stmt] = []
    for b in ir.builtins:
        ty_name, text, _doc = BUILTINS[b]
        stmts.append(A.Decl(None, parse_type_name(ty_name), [b], [clone(_builtin_expr(text))]))
    stmts.extend(value_statements(ir.values, ir.ports))
    stmts.append(A.Decl(None, Ty("struct", name="CustomLitSurface"), ["surface"], [None]))
    for port in all_ports:
        value = ir.ports.get(port, defaults[port])
        target = A.Member(None, A.Var(None, "surface"), port)
        stmts.append(A.Assign(None, target, "=", value))
    stmts.append(A.Return(None, A.Var(None, "surface")))
    frag = A.Param("in", Ty("struct", name="CustomLitFragment"), "IN")
    return A.FuncDef(None, Ty("struct", name="CustomLitSurface"), "CL_Surface", [frag], A.Block(None, stmts))
