"""GLSL that computes ``half`` as a mobile GPU does: every value whose HLSL type is ``half``
is rounded to IEEE binary16 after the operation that produced it.

Desktop GL computes ``mediump`` in float32, so the precision a phone or a Quest runs URP's
``half`` at (binary16: 11 significant bits, largest finite 65504) has to be emulated: an
operation runs in float32 and its result is rounded, round-to-nearest-even, to the nearest
binary16 value (overflow to Inf, subnormals down to 2^-24, NaN kept). Rounding a float32
result once gives the correctly rounded binary16 result of ``+ - * /`` and ``sqrt`` (float32
has more than twice binary16's significand plus two bits), so a run computes what an fp16 ALU
computes for those, and to within one binary16 ulp for the transcendental intrinsics.

What is rounded: arithmetic operators, intrinsic calls, constructors with a non-half
argument and conversions to half, whenever the result's type is ``half``; half literals are
printed as their binary16 value. Values that are already half (variables, struct fields,
swizzles, user-function results) are not rounded again, since rounding is idempotent. The
runtime's ``half`` uniforms (URP's light colours, SH coefficients, shadow parameters) arrive as
float32 from the application, so their reads are rounded.
A literal takes the type of the other operand, as HLSL's untyped literals do, so ``1.0 - h``
with ``h`` half is computed in half (the checker types it float, widening ``h``).
"""

from __future__ import annotations

import functools

import numpy as np

from customlit.emit.glsl import GLSL
from customlit.emit.printer import POSTFIX_PREC, Printer, format_float
from customlit.lang import ast as A
from customlit.lang.parser import load_library_module

ROUND = "cl_h"

# Round-to-nearest-even to binary16 on the float32 bit pattern (GLSL 3.30: no packHalf2x16).
# Normal range: add half an ulp of the 13 dropped bits (less one, plus the kept lsb: ties go to
# even) and drop them. Below 2^-14 (0x38800000) the result is a multiple of 2^-24: scale by 2^24,
# roundEven, scale back (both scalings exact). From 65520 (0x477FF000, the tie above 65504, which
# rounds to the even 65536) up: Inf; Inf and NaN (above 0x7F800000) keep their bits.
_SCALAR = """
float cl_h(float x)
{
    uint u = floatBitsToUint(x);
    uint a = u & 0x7FFFFFFFu;
    uint r = (a + 0x0FFFu + ((a >> 13u) & 1u)) & 0xFFFFE000u;
    if (a < 0x38800000u) r = floatBitsToUint(roundEven(uintBitsToFloat(a) * 16777216.0) * 5.9604644775390625e-8);
    if (a >= 0x477FF000u) r = max(a, 0x7F800000u);
    return uintBitsToFloat(r | (u & 0x80000000u));
}
"""
_VECTOR = """
vec{n} cl_h(vec{n} x)
{{
    uvec{n} u = floatBitsToUint(x);
    uvec{n} a = u & 0x7FFFFFFFu;
    uvec{n} r = (a + 0x0FFFu + ((a >> 13u) & 1u)) & 0xFFFFE000u;
    uvec{n} sub = floatBitsToUint(roundEven(uintBitsToFloat(a) * 16777216.0) * 5.9604644775390625e-8);
    r = cl_select(lessThan(a, uvec{n}(0x38800000u)), sub, r);
    r = cl_select(greaterThanEqual(a, uvec{n}(0x477FF000u)), max(a, uvec{n}(0x7F800000u)), r);
    return uintBitsToFloat(r | (u & 0x80000000u));
}}
"""
# GLSL 3.30's mix() cannot select uints: a bit mask does (all ones where c holds).
_SELECT = """
uvec{n} cl_select(bvec{n} c, uvec{n} a, uvec{n} b) {{ return b ^ ((a ^ b) & (uvec{n}(0u) - uvec{n}(c))); }}
"""
_MATRIX = """
mat{n} cl_h(mat{n} m) {{ return mat{n}({cols}); }}
"""


def round_helper() -> str:
    """The GLSL source of ``cl_h`` for float, vec2-4 and square matrices."""
    parts = [_SCALAR]
    for n in (2, 3, 4):
        parts.append(_SELECT.format(n=n))
        parts.append(_VECTOR.format(n=n))
    for n in (2, 3, 4):
        parts.append(_MATRIX.format(n=n, cols=", ".join(f"cl_h(m[{i}])" for i in range(n))))
    return "".join(parts)


def half_value(value: float) -> float:
    """``value`` rounded to binary16 (numpy's conversion is round-to-nearest-even)."""
    return float(np.float16(value))


@functools.lru_cache(maxsize=1)
def runtime_half_uniforms() -> frozenset[str]:
    """The uniforms the preview runtime declares half (as URP does): their values are set as
    float32, so a half run rounds each read."""
    module = load_library_module("customlit.runtime", "preview.hlsl")
    return frozenset(item.name for item in _uniform_decls(module.items) if item.type_.base == "half")


def _uniform_decls(items) -> list[A.UniformDecl]:
    out = []
    for item in items:
        if isinstance(item, A.UniformDecl):
            out.append(item)
        elif isinstance(item, A.PPTop):
            for _cond, body in item.branches:
                out.extend(_uniform_decls(body))
    return out


def _is_half(ty) -> bool:
    return ty is not None and ty.base == "half" and not ty.array


def _half_valued(e: A.Expr) -> bool:
    """Whether HLSL computes ``e`` in half: a half value, the checker's implicit widening of one,
    or an operation of half values and literals (see :func:`_literal_half`)."""
    if _is_half(e.ty):
        return True
    if isinstance(e, A.Cast):
        return e.implicit and _half_valued(e.operand)
    return _literal_half(e)


def _literal_half(e: A.Expr) -> bool:
    """``h * 2.0`` with ``h`` half: the checker types the literal float and widens ``h``, but
    HLSL's untyped literals take the other operand's type (DXC), so the GPU computes it in half."""
    if isinstance(e, A.Binary) and e.op in ("+", "-", "*", "/"):
        operands = [e.left, e.right]
    elif isinstance(e, A.Call) and e.target == "intrinsic":
        operands = list(e.args)
    else:
        return False
    if e.ty is None or e.ty.base != "float" or e.ty.array:
        return False
    literal = [isinstance(a, (A.FloatLit, A.IntLit)) for a in operands]
    return any(literal) and all(lit or _half_valued(a) for a, lit in zip(operands, literal, strict=True))


class GLSLHalf(GLSL):
    """The GLSL dialect with ``half`` emulated as binary16 (see the module docstring)."""

    def __init__(self, inline_samplers: frozenset[str] = frozenset()):
        super().__init__(inline_samplers)
        self.helpers = {**self.helpers, ROUND: round_helper()}

    def float_lit(self, value: float, half: bool) -> str:
        return format_float(half_value(value) if half else value)

    def _needs_rounding(self, e: A.Expr) -> bool:
        if not _is_half(e.ty):
            return _literal_half(e)
        if isinstance(e, A.Var):
            return e.name in runtime_half_uniforms()
        if isinstance(e, A.Index):
            return isinstance(e.base, A.Var) and e.base.name in runtime_half_uniforms()
        if isinstance(e, A.Binary):
            return e.op in ("+", "-", "*", "/")
        if isinstance(e, A.Call):
            return e.target == "intrinsic"
        if isinstance(e, A.Cast):
            return not _is_half(e.operand.ty)
        if isinstance(e, A.Construct):
            return any(not _is_half(a.ty) for a in e.args)
        return False

    def rounded(self, p: Printer, e: A.Expr, text: str, prec: int) -> tuple[str, int]:
        if not self._needs_rounding(e):
            return text, prec
        p.used_helpers.add(ROUND)
        return f"{ROUND}({text})", POSTFIX_PREC

    def compound_assign(self, p: Printer, s: A.Assign) -> str | None:
        if not _is_half(s.target.ty):
            return None
        target = p.expr(s.target)
        p.used_helpers.add(ROUND)
        return f"{target} = {ROUND}({target} {s.op[0]} ({p.expr(s.value)}))"
