"""The one printer both dialects share; everything that differs sits in a :class:`Dialect` table.

This follows sqlglot's split of one AST and per-dialect generator tables: a dialect is a set
of name maps and small format strings, and the printer never asks "am I GLSL?" outside them.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from customlit.errors import CustomLitError
from customlit.lang import ast as A
from customlit.lang.types import Ty

# Binding strength of each operator (higher binds tighter), shared by HLSL and GLSL (both C).
PRECEDENCE = {
    "?:": 1, "||": 2, "&&": 3, "|": 4, "^": 5, "&": 6, "==": 7, "!=": 7,
    "<": 8, ">": 8, "<=": 8, ">=": 8, "<<": 9, ">>": 9, "+": 10, "-": 10, "*": 11, "/": 11, "%": 11,
}
_CALL_SHAPED = re.compile(r"^\w+\(")
UNARY_PREC = 12
POSTFIX_PREC = 13
ATOM_PREC = 14


@dataclass
class Dialect:
    """What one target language spells differently. Subclasses fill the tables."""

    name: str = ""
    # Intrinsic name -> format string over {0}, {1}... (or a plain renamed name).
    intrinsics: dict[str, str] = field(default_factory=dict)
    # Helper functions some intrinsics need (emitted once, only when used): name -> source.
    helpers: dict[str, str] = field(default_factory=dict)
    # Which helpers each intrinsic needs.
    intrinsic_helpers: dict[str, tuple[str, ...]] = field(default_factory=dict)
    reserved: frozenset[str] = frozenset()

    # Hooks with a default C spelling -------------------------------------------------------
    def type_name(self, ty: Ty) -> str:
        return str(ty)

    def float_lit(self, value: float, half: bool) -> str:
        return format_float(value)

    def int_lit(self, value: int, unsigned: bool) -> str:
        return f"{value}u" if unsigned else str(value)

    def ident(self, name: str) -> str:
        return name + "_" if name in self.reserved else name

    def cast(self, p: Printer, e: A.Cast) -> tuple[str, int]:
        raise NotImplementedError

    def scalar_swizzle(self, p: Printer, e: A.Member) -> tuple[str, int] | None:
        """A swizzle of a scalar (HLSL's ``x.xxx``), or None to print it as written."""
        return None

    def construct(self, p: Printer, e: A.Construct) -> tuple[str, int]:
        return f"{self.type_name(e.type_)}({', '.join(p.expr(a) for a in e.args)})", POSTFIX_PREC

    def binary(self, p: Printer, e: A.Binary) -> tuple[str, int] | None:
        """A non-operator spelling of a binary operation, or None for the C operator."""
        return None

    def sample(self, p: Printer, e: A.Call) -> tuple[str, int] | None:
        """A texture sample printed its own way (None: by the intrinsic's format)."""
        return None

    def intrinsic_call(self, p: Printer, e: A.Call) -> tuple[str, int] | None:
        """An intrinsic whose spelling depends on its argument types (None: by its format)."""
        return None

    def index(self, p: Printer, e: A.Index) -> tuple[str, int]:
        return f"{p.expr(e.base, POSTFIX_PREC)}[{p.expr(e.index)}]", POSTFIX_PREC

    def global_const(self, p: Printer, g: A.GlobalConst) -> str:
        return f"static const {self.type_name(g.type_)} {self.ident(g.name)} = {p.expr(g.value)};"

    def texture_decl(self, t: A.TextureDecl) -> list[str]:
        return [f"{t.macro}({t.name});"]

    def local_const(self, d: A.Decl) -> bool:
        return d.const

    def light_loop(self, p: Printer, s: A.LightLoop, indent: str) -> list[str]:
        raise NotImplementedError

    def struct_field(self, f: A.Field) -> str:
        return f"{self.type_name(f.type_)} {self.ident(f.name)};"

    def rounded(self, p: Printer, e: A.Expr, text: str, prec: int) -> tuple[str, int]:
        """The printed value of ``e`` as the target stores it (a dialect that emulates a narrower
        precision rounds here); by default the value is printed as computed."""
        return text, prec

    def compound_assign(self, p: Printer, s: A.Assign) -> str | None:
        """A spelling of ``x op= y`` other than C's, or None for C's."""
        return None


def format_float(value: float) -> str:
    """Shortest text that reads back as the same float32-rounded value, always with a '.'/'e'."""
    if value != value or value in (float("inf"), float("-inf")):
        raise CustomLitError(f"a constant evaluates to {value}, which no shading language can spell")
    text = repr(float(value))
    if "e" in text:
        mant, exp = text.split("e")
        if "." not in mant:
            mant += ".0"
        text = f"{mant}e{int(exp)}"
    elif "." not in text:
        text += ".0"
    return text


class Printer:
    """Prints statements and expressions of the typed AST in one dialect."""

    def __init__(self, dialect: Dialect):
        self.d = dialect
        self.used_helpers: set[str] = set()

    # Expressions ---------------------------------------------------------------------------
    def expr(self, e: A.Expr, min_prec: int = 0) -> str:
        text, prec = self._expr(e)
        return f"({text})" if prec < min_prec else text

    def _expr(self, e: A.Expr) -> tuple[str, int]:
        text, prec = self._expr_computed(e)
        return self.d.rounded(self, e, text, prec)

    def _expr_computed(self, e: A.Expr) -> tuple[str, int]:
        d = self.d
        if isinstance(e, A.FloatLit):
            text = d.float_lit(e.value, e.half)
            return text, (UNARY_PREC if text.startswith("-") else ATOM_PREC)
        if isinstance(e, A.IntLit):
            text = d.int_lit(e.value, e.unsigned)
            return text, (UNARY_PREC if text.startswith("-") else ATOM_PREC)
        if isinstance(e, A.BoolLit):
            return ("true" if e.value else "false"), ATOM_PREC
        if isinstance(e, A.Var):
            return d.ident(e.name), ATOM_PREC
        if isinstance(e, A.Unary):
            inner = self.expr(e.operand, UNARY_PREC)
            if e.op == "!" and not e.operand.ty.is_scalar:
                return d.intrinsics.get("!vec", "!{0}").format(inner), POSTFIX_PREC
            # Avoid '--x' from '-' applied to a negative literal.
            sep = " " if inner.startswith(e.op) else ""
            return f"{e.op}{sep}{inner}", UNARY_PREC
        if isinstance(e, A.Binary):
            special = d.binary(self, e)
            if special is not None:
                return special
            prec = PRECEDENCE[e.op]
            left = self.expr(e.left, prec)
            right = self.expr(e.right, prec + 1)
            return f"{left} {e.op} {right}", prec
        if isinstance(e, A.Cond):
            c = self.expr(e.cond, PRECEDENCE["||"])
            return f"{c} ? {self.expr(e.then, 1)} : {self.expr(e.other, 1)}", PRECEDENCE["?:"]
        if isinstance(e, A.Cast):
            return d.cast(self, e)
        if isinstance(e, A.Construct):
            return d.construct(self, e)
        if isinstance(e, A.Member):
            if e.swizzle and e.base.ty is not None and e.base.ty.is_scalar:
                scalar = d.scalar_swizzle(self, e)
                if scalar is not None:
                    return scalar
            return f"{self.expr(e.base, POSTFIX_PREC)}.{e.name if e.swizzle else d.ident(e.name)}", POSTFIX_PREC
        if isinstance(e, A.Index):
            if e.base.ty.array:
                return f"{self.expr(e.base, POSTFIX_PREC)}[{self.expr(e.index)}]", POSTFIX_PREC
            return d.index(self, e)
        if isinstance(e, A.Call):
            return self.call(e)
        raise AssertionError(type(e))  # pragma: no cover

    def call(self, e: A.Call) -> tuple[str, int]:
        d = self.d
        if e.target == "intrinsic":
            key = e.name
            if key.startswith("SAMPLE_") and (own := d.sample(self, e)) is not None:
                return own
            if (own := d.intrinsic_call(self, e)) is not None:
                return own
            fmt = d.intrinsics.get(key)
            for h in d.intrinsic_helpers.get(key, ()):
                self.used_helpers.add(h)
            if fmt is None:
                fmt = key
            if "{" not in fmt:
                return f"{fmt}({', '.join(self.expr(a) for a in e.args)})", POSTFIX_PREC
            # A call-shaped format passes arguments between commas; an operator-shaped one
            # ('({0} * {1})') needs each argument bound tighter than any operator.
            call_shaped = _CALL_SHAPED.match(fmt) is not None
            args = [self.expr(a, 0 if call_shaped else UNARY_PREC) for a in e.args]
            text = fmt.format(*args)
            return text, POSTFIX_PREC if call_shaped else ATOM_PREC
        return f"{d.ident(e.name)}({', '.join(self.expr(a) for a in e.args)})", POSTFIX_PREC

    # Statements ----------------------------------------------------------------------------
    def stmts(self, stmts: list[A.Stmt], indent: str) -> list[str]:
        out: list[str] = []
        for s in stmts:
            out.extend(self.stmt(s, indent))
        return out

    def stmt(self, s: A.Stmt, indent: str) -> list[str]:
        d = self.d
        if isinstance(s, A.Block):
            return [indent + "{", *self.stmts(s.stmts, indent + "    "), indent + "}"]
        if isinstance(s, A.Decl):
            parts = []
            for name, init in zip(s.names, s.inits, strict=True):
                parts.append(d.ident(name) if init is None else f"{d.ident(name)} = {self.expr(init)}")
            const = "const " if d.local_const(s) else ""
            return [f"{indent}{const}{d.type_name(s.type_)} {', '.join(parts)};"]
        if isinstance(s, A.ExprStmt):
            return [f"{indent}{self.expr(s.expr)};"]
        if isinstance(s, A.Assign):
            return [indent + self.assign_text(s) + ";"]
        if isinstance(s, A.If):
            lines = [f"{indent}if ({self.expr(s.cond)})", *self._body(s.then, indent)]
            other = s.other
            while other is not None:
                if isinstance(other, A.If):
                    lines.append(f"{indent}else if ({self.expr(other.cond)})")
                    lines.extend(self._body(other.then, indent))
                    other = other.other
                else:
                    lines.append(f"{indent}else")
                    lines.extend(self._body(other, indent))
                    other = None
            return lines
        if isinstance(s, A.For):
            init = self.stmt(s.init, "")[0].rstrip(";") if s.init is not None else ""
            cond = self.expr(s.cond) if s.cond is not None else ""
            step = self.assign_text(s.step) if s.step is not None else ""
            return [f"{indent}for ({init}; {cond}; {step})", *self._body(s.body, indent)]
        if isinstance(s, A.Return):
            return [f"{indent}return;" if s.value is None else f"{indent}return {self.expr(s.value)};"]
        if isinstance(s, A.Break):
            return [f"{indent}break;"]
        if isinstance(s, A.Continue):
            return [f"{indent}continue;"]
        if isinstance(s, A.PPIf):
            return self.pp_block(s.branches, indent, lambda body: self.stmts(body, indent))
        if isinstance(s, A.LightLoop):
            return d.light_loop(self, s, indent)
        if isinstance(s, A.Raw):
            return [indent + line if line else "" for line in s.text.splitlines()]
        raise AssertionError(type(s))  # pragma: no cover

    def _body(self, s: A.Stmt, indent: str) -> list[str]:
        if isinstance(s, A.Block):
            return self.stmt(s, indent)
        return [indent + "{", *self.stmt(s, indent + "    "), indent + "}"]

    def assign_text(self, s: A.Assign) -> str:
        target = self.expr(s.target)
        if s.op in ("++", "--"):
            return f"{target}{s.op}"
        special = self.d.compound_assign(self, s) if s.op != "=" else None
        if special is not None:
            return special
        return f"{target} {s.op} {self.expr(s.value)}"

    def pp_block(self, branches, indent: str, body_fn) -> list[str]:
        lines = []
        for i, (cond, body) in enumerate(branches):
            if i == 0:
                lines.append(f"{indent}#if {A.pp_text(cond)}")
            elif cond is not None:
                lines.append(f"{indent}#elif {A.pp_text(cond)}")
            else:
                lines.append(f"{indent}#else")
            lines.extend(body_fn(body))
        lines.append(f"{indent}#endif")
        return lines

    # Top level -----------------------------------------------------------------------------
    def items(self, items: list, skip=None) -> list[str]:
        """Module items, separated by blank lines. ``skip(item)`` drops items (e.g. prototypes)."""
        out: list[str] = []
        for item in items:
            if skip is not None and skip(item):
                continue
            text = self.item(item, skip)
            if not text:
                continue
            if out and not (isinstance(item, (A.GlobalConst, A.TextureDecl, A.UniformDecl)) and out[-1] and
                            not out[-1].endswith("}")):
                out.append("")
            out.extend(text)
        return out

    def item(self, item, skip=None) -> list[str]:
        d = self.d
        if isinstance(item, A.StructDef):
            return [f"struct {item.name}", "{", *["    " + d.struct_field(f) for f in item.fields], "};"]
        if isinstance(item, A.FuncDef):
            params = ", ".join(
                f"{'' if p.qual == 'in' else p.qual + ' '}{d.type_name(p.type_)} {d.ident(p.name)}"
                for p in item.params)
            head = f"{d.type_name(item.ret)} {d.ident(item.name)}({params})"
            if item.body is None:
                return [head + ";"]
            return [head, "{", *self.stmts(item.body.stmts, "    "), "}"]
        if isinstance(item, A.GlobalConst):
            return [d.global_const(self, item)]
        if isinstance(item, A.TextureDecl):
            return d.texture_decl(item)
        if isinstance(item, A.UniformDecl):
            arr = f"[{item.type_.array}]" if item.type_.array else ""
            return [f"uniform {d.type_name(item.type_.element)} {d.ident(item.name)}{arr};"]
        if isinstance(item, A.PPTop):
            return self.pp_block(item.branches, "", lambda body: self.items(body, skip))
        if isinstance(item, A.Raw):
            return item.text.splitlines()
        raise AssertionError(type(item))  # pragma: no cover

    def helper_text(self) -> list[str]:
        """Source of the helpers the printed code used, in a fixed order."""
        out = []
        for name in sorted(self.used_helpers):
            out.extend(self.d.helpers[name].strip("\n").splitlines())
            out.append("")
        return out
