"""The HLSL dialect: the subset *is* HLSL, so this table is short. Implicit truncations are
printed as swizzles to keep Unity's compiler free of truncation warnings; other implicit
conversions are left to HLSL, which performs them exactly as the checker recorded."""

from __future__ import annotations

from customlit.emit.printer import ATOM_PREC, POSTFIX_PREC, UNARY_PREC, Dialect, Printer, format_float
from customlit.lang import ast as A
from customlit.lang.names import HLSL_RESERVED
from customlit.lang.types import conversion

_COMPONENTS = "xyzw"



class HLSL(Dialect):
    def __init__(self):
        super().__init__(
            name="hlsl",
            intrinsics={
                "max0": "max({0}, 0.0)",  # D3D10+ max() returns the non-NaN operand
                "SAMPLE_SHADOW_DEPTH_RAW": "SAMPLE_TEXTURE2D_LOD({0}, {1}, {2}, 0).r",
            },
            reserved=HLSL_RESERVED,
        )

    def float_lit(self, value: float, half: bool) -> str:
        return format_float(value) + ("h" if half else "")

    def cast(self, p: Printer, e: A.Cast) -> tuple[str, int]:
        src, dst = e.operand.ty, e.type_
        kind = conversion(src, dst)
        if kind == "truncate" and (src.is_vector and not dst.is_matrix):
            base = p.expr(e.operand, POSTFIX_PREC)
            n = dst.dim
            text = f"{base}.{_COMPONENTS[:n]}"
            if dst.base != src.base:
                return f"({dst}){text}", UNARY_PREC
            return text, POSTFIX_PREC
        if e.implicit and kind in ("splat", "convert"):
            return p._expr(e.operand)
        return f"({self.type_name(dst)}){p.expr(e.operand, UNARY_PREC)}", UNARY_PREC

    def light_loop(self, p: Printer, s: A.LightLoop, indent: str) -> list[str]:
        return [f"{indent}LIGHT_LOOP_BEGIN({p.expr(s.count)})", *p.stmts(s.body, indent + "    "),
                f"{indent}LIGHT_LOOP_END"]


_ = ATOM_PREC
