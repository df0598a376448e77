"""lark's side of parsing: the LALR parser (its tables kept in the disk cache), syntax errors
in our words, and the transformer from lark's tree to the typed AST.

Only ``lang/parser.py`` imports this module, and only when a text is not in its caches: a build
whose texts were all parsed before never pays for importing lark (a sixth of a cold start).
"""

from __future__ import annotations

import functools
import io
import re
from importlib import resources

from lark import Lark, Token, Transformer, Tree, v_args
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken, VisitError

from customlit.errors import CustomLitError, Origin, SourcePos
from customlit.lang import ast as A
from customlit.lang.diskcache import cached
from customlit.lang.types import Ty, parse_type_name
from customlit.limits import float32_range_error

#: HLSL that the shading subset leaves out, with the subset's way to write it. A syntax error in
#: text that contains one of these is reported as the construct, not as the token lark stopped at.
OUTSIDE_SUBSET: tuple[tuple[re.Pattern, str, str], ...] = tuple((re.compile(p), what, fix) for p, what, fix in (
    (r"\bwhile\s*\(|\bdo\s*\{", "'while' and 'do' loops",
     "write a for loop with a constant bound, e.g. for (int i = 0; i < 8; i++) { if (done) break; }"),
    (r"\bswitch\s*\(", "'switch'", "write if / else if"),
    (r"#\s*define\b", "#define", "use a const (const float k = 2.0; in a body, static const at a module's top "
     "level), a property, or a keyword tested with #if defined(NAME)"),
    (r"#\s*ifn?def\b", "#ifdef and #ifndef", "write #if defined(NAME) or #if !defined(NAME)"),
    (r"#\s*include\b", "#include", "URP's library is included for you: call its functions directly"),
    (r"\.\s*Sample(Level|Bias|Grad|CmpLevelZero)?\s*\(", "texture methods such as .Sample()",
     "write SAMPLE_TEXTURE2D(tex, sampler_tex, uv) or SAMPLE_TEXTURE2D_LOD(tex, sampler_tex, uv, lod)"),
    (r"\[\s*(unroll|loop|branch|flatten|fastopt)\b[^\]]*\]", "attributes such as [unroll]",
     "drop it: loops have constant bounds, and the compilers unroll them"),
    (r"\bdiscard\b", "'discard'", "write clip(-1.0)"),
    (r"\bgoto\b", "'goto'", "structure the code with if and for"),
    (r"\bstatic\s+(?!const\b)\w", "static variables", "write static const for a constant"),
    (r":\s*SV_\w+", "semantics such as ': SV_Target'",
     "CustomFunction inputs and outputs are declared by name under inputs: and outputs:"),
))


#: What a function body leaves out besides OUTSIDE_SUBSET: HLSL allows a ``static const`` local,
#: whose initialiser runs once per program rather than per call; GLSL has no such thing.
OUTSIDE_BODY: tuple[tuple[re.Pattern, str, str], ...] = tuple((re.compile(p), what, fix) for p, what, fix in (
    (r"\bstatic\s+const\b", "'static const' declarations",
     "write const float k = ...; (static const is for a module's top level)"),
    (r"\bstatic\s+(?!const\b)\w", "static variables", "write const float k = ...; for a constant"),
))


def outside_subset(text: str, body: bool = False) -> tuple[str, str, int] | None:
    """The first construct of OUTSIDE_SUBSET (and, in a function ``body``, of OUTSIDE_BODY) in
    ``text``: (what, the subset's way, offset)."""
    tables = ((0, OUTSIDE_BODY), (1, OUTSIDE_SUBSET)) if body else ((1, OUTSIDE_SUBSET),)
    found = [(m.start(), rank, what, fix) for rank, table in tables for pattern, what, fix in table
             if (m := pattern.search(text))]
    if not found:
        return None
    start, _rank, what, fix = min(found)  # at one offset, a body's own words first
    return what, fix, start


@functools.lru_cache(maxsize=1)
def _lark() -> Lark:
    """The LALR parser, its tables loaded from the disk cache when a previous process built them
    (building them is most of a cold start; see ``lang/diskcache.py``)."""
    grammar = resources.files("customlit.lang").joinpath("grammar.lark").read_text(encoding="utf-8")

    def build() -> Lark:
        return Lark(grammar, start=["module", "expr_only", "body_only"], parser="lalr", propagate_positions=True,
                    maybe_placeholders=True)

    def dump(parser: Lark) -> bytes:
        buf = io.BytesIO()
        parser.save(buf)
        return buf.getvalue()

    return cached("grammar", grammar, build, dump, lambda data: Lark.load(io.BytesIO(data)))


_TOKEN_WORDS = {
    "SEMICOLON": "';'", "RPAR": "')'", "LPAR": "'('", "RBRACE": "'}'", "LBRACE": "'{'", "COMMA": "','",
    "RSQB": "']'", "NAME": "a name", "FLOAT": "a number", "INT": "a number", "TYPE_NAME": "a type",
    "EQUAL": "'='", "DOT": "'.'", "COLON": "':'", "$END": "end of text", "ADD_OP": "'+' or '-'",
    "MUL_OP": "an operator", "UNARY_OP": "'!'", "BOOL": "true/false", "ASSIGN_OP": "'='", "QMARK": "'?'",
}


def _describe_expected(expected: set[str]) -> str:
    words = sorted({_TOKEN_WORDS.get(e, e.lower().replace("_", " ")) for e in expected if not e.startswith("__")})
    if len(words) > 6:
        words = words[:6] + ["..."]
    return ", ".join(words)


def _line_col(text: str, offset: int) -> tuple[int, int]:
    return text.count("\n", 0, offset) + 1, offset - (text.rfind("\n", 0, offset) + 1) + 1


_COMMENTS = re.compile(r"//[^\n]*|/\*(?:.|\n)*?\*/")


def _missing_semicolon(exc: UnexpectedToken, origin: Origin, what: str, text: str) -> CustomLitError | None:
    """A ';' the parser wanted where the statement's line ended: lark stops at the next line's
    first token, so point at the end of the line that lacks it instead."""
    if "SEMICOLON" not in exc.expected:
        return None
    at = len(text) if exc.token.type == "$END" else getattr(exc.token, "start_pos", None)
    if at is None:
        return None
    code = _COMMENTS.sub(lambda m: re.sub(r"[^\n]", " ", m.group()), text[:at]).rstrip()
    if not code or (exc.token.type != "$END" and "\n" not in text[len(code):at]):
        return None  # the next token is on the same line: lark's own words say it best
    statement = re.split(r"[;{}]", code)[-1]
    if statement.count("(") != statement.count(")") or statement.count("[") != statement.count("]"):
        return None  # an unclosed bracket, which lark's expected set names with the ';'
    line, col = _line_col(text, len(code))
    last = code.rsplit("\n", 1)[-1].strip()
    last = last if len(last) <= 60 else "..." + last[-57:]
    return CustomLitError(f"syntax error in {what}: expected ';' after '{last}' at the end of the line",
                          origin(line, col), "end each statement with ';'")


def syntax_error(exc: UnexpectedInput, origin: Origin, what: str, text: str = "") -> CustomLitError:
    hit = outside_subset(text, body=what == "function body")
    if hit is not None:
        construct, fix, start = hit
        line, col = _line_col(text, start)
        return CustomLitError(f"{construct} in {what}: outside the shading subset", origin(line, col), fix)
    line, col = getattr(exc, "line", 1) or 1, getattr(exc, "column", 1) or 1
    if isinstance(exc, UnexpectedToken):
        missing = _missing_semicolon(exc, origin, what, text)
        if missing is not None:
            return missing
        tok = exc.token
        found = "end of text" if tok.type == "$END" else f"'{tok}'"
        if tok.type == "$END":
            line, col = exc.line if exc.line != -1 else 1, exc.column if exc.column != -1 else 1
        msg = f"syntax error in {what}: unexpected {found}"
        expected = _describe_expected(set(exc.expected))
        return CustomLitError(msg, origin(line, col), f"expected {expected}" if expected else None)
    if isinstance(exc, UnexpectedCharacters):
        return CustomLitError(f"syntax error in {what}: unexpected character '{exc.char}'", origin(line, col))
    if isinstance(exc, UnexpectedEOF):
        return CustomLitError(f"syntax error in {what}: the text ends too early", origin(line, col))
    return CustomLitError(f"syntax error in {what}", origin(line, col))  # pragma: no cover


def _type(tok: Token | str) -> Ty:
    ty = parse_type_name(str(tok))
    if ty is None:  # a struct name; resolved by the checker
        return Ty("struct", name=str(tok))
    return ty


class _ToAst(Transformer):
    """lark tree -> AST, attaching a file position to every node."""

    def __init__(self, origin: Origin):
        super().__init__(visit_tokens=False)
        self.origin = origin

    def _pos(self, meta) -> SourcePos | None:
        if getattr(meta, "empty", True):
            return None
        return self.origin(meta.line, meta.column)

    def _tpos(self, tok: Token) -> SourcePos:
        return self.origin(tok.line, tok.column)

    # Top level ---------------------------------------------------------------------------
    def module(self, items):
        return list(items)

    def expr_only(self, items):
        return items[0]

    def body_only(self, items):
        return list(items)

    @v_args(meta=True)
    def struct_def(self, meta, items):
        name, *fields = items
        return A.StructDef(self._pos(meta), str(name), list(fields))

    @v_args(meta=True)
    def field(self, meta, items):
        ty, name = items
        return A.Field(ty, str(name), self._tpos(name))

    @v_args(meta=True)
    def func_def(self, meta, items):
        ret, name, params, body = items
        return A.FuncDef(self._tpos(name), ret, str(name), params or [], body)

    @v_args(meta=True)
    def func_proto(self, meta, items):
        ext, ret, name, params = items
        return A.FuncDef(self._tpos(name), ret, str(name), params or [], None, extern=ext is not None)

    def params(self, items):
        return list(items)

    def param(self, items):
        qual, ty, name = items
        return A.Param(str(qual) if qual else "in", ty, str(name), self._tpos(name))

    @v_args(meta=True)
    def global_const(self, meta, items):
        ty, name, value = items
        return A.GlobalConst(self._tpos(name), ty, str(name), value)

    @v_args(meta=True)
    def texture_decl(self, meta, items):
        macro, name = items
        return A.TextureDecl(self._tpos(name), str(macro), str(name))

    @v_args(meta=True)
    def uniform_decl(self, meta, items):
        ty, name, count = items
        if count is not None:
            ty = Ty(ty.base, ty.rows, ty.cols, ty.name, int(str(count).rstrip("uU"), 0))
        return A.UniformDecl(self._tpos(name), ty, str(name))

    @v_args(meta=True)
    def pp_top(self, meta, items):
        return A.PPTop(self._pos(meta), self._split_pp(items, ("pp_top_elif", "pp_top_else")))

    @v_args(meta=True)
    def pp_stmt(self, meta, items):
        return A.PPIf(self._pos(meta), self._split_pp(items, ("pp_elif", "pp_else")))

    def _split_pp(self, items, _names):
        cond, *rest = items
        branches: list = [(cond, [])]
        for it in rest:
            if isinstance(it, tuple) and it and it[0] in ("elif", "else"):
                branches.append((it[1], it[2]))
            else:
                branches[-1][1].append(it)
        return branches

    def pp_top_elif(self, items):
        return ("elif", items[0], list(items[1:]))

    pp_elif = pp_top_elif

    def pp_top_else(self, items):
        return ("else", None, list(items))

    pp_else = pp_top_else

    def pp_or(self, items):
        return items[0] if len(items) == 1 else A.PPOr(list(items))

    def pp_andx(self, items):
        return items[0] if len(items) == 1 else A.PPAnd(list(items))

    def pp_not(self, items):
        return A.PPNot(items[0])

    def pp_defined(self, items):
        return A.PPDefined(str(items[0]))

    # Types -------------------------------------------------------------------------------
    def builtin_type(self, items):
        return _type(items[0])

    def named_type(self, items):
        return _type(items[0])

    # Statements --------------------------------------------------------------------------
    @v_args(meta=True)
    def block(self, meta, items):
        return A.Block(self._pos(meta), list(items))

    @v_args(meta=True)
    def decl(self, meta, items):
        const_tok, ty, *decls = items
        const = const_tok is not None
        return A.Decl(self._pos(meta), ty, [d[0] for d in decls], [d[1] for d in decls], const)

    def declarator(self, items):
        return (str(items[0]), items[1])

    @v_args(meta=True)
    def expr_stmt(self, meta, items):
        return A.ExprStmt(self._pos(meta), items[0])

    @v_args(meta=True)
    def assign(self, meta, items):
        target, op, value = items
        return A.Assign(self._pos(meta), target, str(op), value)

    @v_args(meta=True)
    def postinc(self, meta, items):
        return A.Assign(self._pos(meta), items[0], str(items[1]), None)

    @v_args(meta=True)
    def preinc(self, meta, items):
        return A.Assign(self._pos(meta), items[1], str(items[0]), None)

    @v_args(meta=True)
    def if_stmt(self, meta, items):
        return A.If(self._pos(meta), items[0], items[1], items[2])

    @v_args(meta=True)
    def for_stmt(self, meta, items):
        return A.For(self._pos(meta), items[0], items[1], items[2], items[3])

    @v_args(meta=True)
    def return_stmt(self, meta, items):
        return A.Return(self._pos(meta), items[0])

    @v_args(meta=True)
    def break_stmt(self, meta, items):
        return A.Break(self._pos(meta))

    @v_args(meta=True)
    def continue_stmt(self, meta, items):
        return A.Continue(self._pos(meta))

    @v_args(meta=True)
    def light_loop(self, meta, items):
        return A.LightLoop(self._pos(meta), items[0], list(items[1:]))

    @v_args(meta=True)
    def empty_stmt(self, meta, items):
        return A.Block(self._pos(meta), [])

    # Expressions -------------------------------------------------------------------------
    @v_args(meta=True)
    def cond(self, meta, items):
        return A.Cond(self._pos(meta), *items)

    @v_args(meta=True)
    def binop(self, meta, items):
        left, op, right = items
        return A.Binary(self._tpos(op), str(op), left, right)

    @v_args(meta=True)
    def binop_or(self, meta, items):
        return A.Binary(self._pos(meta), "||", items[0], items[1])

    @v_args(meta=True)
    def binop_and(self, meta, items):
        return A.Binary(self._pos(meta), "&&", items[0], items[1])

    @v_args(meta=True)
    def unop(self, meta, items):
        op, operand = items
        return A.Unary(self._tpos(op), str(op), operand)

    @v_args(meta=True)
    def cast(self, meta, items):
        tok, operand = items
        return A.Cast(self._pos(meta), _type(tok), operand)

    @v_args(meta=True)
    def member(self, meta, items):
        base, name = items
        return A.Member(self._tpos(name), base, str(name))

    @v_args(meta=True)
    def index(self, meta, items):
        return A.Index(self._pos(meta), items[0], items[1])

    @v_args(meta=True)
    def call(self, meta, items):
        name, args = items
        return A.Call(self._tpos(name), str(name), args or [])

    @v_args(meta=True)
    def construct(self, meta, items):
        tok, args = items
        return A.Construct(self._tpos(tok), _type(tok), args or [])

    def args(self, items):
        return list(items)

    @v_args(meta=True)
    def var(self, meta, items):
        return A.Var(self._tpos(items[0]), str(items[0]))

    @v_args(meta=True)
    def float_lit(self, meta, items):
        text = str(items[0])
        half = text[-1] in "hH"
        digits = text.rstrip("fFhH")
        error = float32_range_error(float(digits), digits, self._tpos(items[0]))
        if error is not None:
            raise error
        return A.FloatLit(self._tpos(items[0]), float(digits), half)

    @v_args(meta=True)
    def int_lit(self, meta, items):
        text = str(items[0])
        unsigned = text[-1] in "uU"
        return A.IntLit(self._tpos(items[0]), int(text.rstrip("uU"), 0), unsigned)

    @v_args(meta=True)
    def bool_lit(self, meta, items):
        return A.BoolLit(self._tpos(items[0]), str(items[0]) == "true")


@functools.lru_cache(maxsize=4096)
def _syntax_tree(text: str, start: str) -> Tree:
    """lark's parse of a text, by content: a build parses the same port defaults, node templates
    and builtins for every graph and pass, and lark's LALR loop is most of a parse's cost. The
    tree holds no positions of ours, so one parse serves every place the text appears (the
    transform below attaches each place's positions); lark's Transformer never edits it."""
    return _lark().parse(text, start=start)



def to_ast(text: str, start: str, origin: Origin):
    """The AST of ``text`` from rule ``start``, positions through ``origin``; lark's
    ``UnexpectedInput`` propagates (the caller words it with :func:`syntax_error`)."""
    try:
        result = _ToAst(origin).transform(_syntax_tree(text, start) if start != "module" else
                                          _lark().parse(text, start=start))
    except VisitError as exc:  # a literal the transform refuses (float32's range): our error, unwrapped
        if isinstance(exc.orig_exc, CustomLitError):
            raise exc.orig_exc from None
        raise
    if isinstance(result, Tree):  # pragma: no cover - every rule is transformed
        raise AssertionError(result)
    return result


__all__ = ["UnexpectedInput", "syntax_error", "to_ast"]
