"""Parsing the shading subset into the typed AST.

One grammar serves graph expressions, CustomFunction bodies and library modules. Parses are
cached by content, in the process and on disk (``lang/diskcache.py``), so a build whose texts
were all parsed before never imports lark: lark itself, its tables and the tree-to-AST
transformer live in ``lang/lark_ast.py``, loaded on the first text that needs parsing.
"""

from __future__ import annotations

import functools
from importlib import resources

from customlit.errors import CustomLitError, Origin, SourcePos
from customlit.lang import ast as A
from customlit.lang.diskcache import cached
from customlit.lang.tree import clone, freeze
from customlit.limits import check_expression_depth


def file_origin(file: str) -> Origin:
    return lambda line, col: SourcePos(file, line, col)


def string_origin(start: SourcePos, block: bool = False) -> Origin:
    """Map a (line, col) inside a YAML string value back to the YAML file."""

    def origin(line: int, col: int) -> SourcePos:
        if line == 1:
            return SourcePos(start.file, start.line, start.col + col - 1)
        if block:
            return SourcePos(start.file, start.line + line - 1, start.col + col - 1)
        return SourcePos(start.file, start.line + line - 1, col)

    return origin


_RELATIVE = file_origin("<relative>")
_SHORT_MODULE = 2048


@functools.lru_cache(maxsize=4096)
def _relative_ast(text: str, start: str):
    """The frozen AST of a short text with positions relative to the text itself, by content: a
    build parses the same port defaults, node templates and edges (``uv0``, ``_BaseColor.rgb``)
    for every graph and pass; :func:`_parse` copies it to where each occurrence is."""
    # On disk too: a cold build's own edges and node templates were a fifth of its time in lark.
    # A text that does not parse raises out of build(), so no entry is ever made for it.
    def build():
        from customlit.lang.lark_ast import to_ast  # lazy: lark_ast imports lark; a cached parse never needs it

        return freeze(to_ast(text, start, _RELATIVE))

    return cached("short-" + start, text, build)


def _parse(text: str, start: str, origin: Origin, what: str):
    try:
        # Library modules are parsed once and cached whole (parse_cached); short modules (the
        # signatures and stubs code generates per graph) are cached by content like expressions.
        if start != "module" or len(text) < _SHORT_MODULE:
            return clone(_relative_ast(text, start), origin)
        from customlit.lang.lark_ast import to_ast  # lazy: lark_ast imports lark; a cached parse never needs it

        return to_ast(text, start, origin)
    except CustomLitError as exc:  # a literal float32 cannot hold, found where the parse was relative
        if exc.pos is None or exc.pos.file != _RELATIVE(1, 1).file:
            raise
        raise CustomLitError(exc.message, origin(exc.pos.line, exc.pos.col), exc.hint) from None
    except Exception as exc:
        from customlit.lang.lark_ast import UnexpectedInput, syntax_error  # lazy: imports lark

        if isinstance(exc, UnexpectedInput):
            raise syntax_error(exc, origin, what, text) from None
        raise


def parse_expression(text: str, origin: Origin) -> A.Expr:
    if not text.strip():
        raise CustomLitError("empty expression", origin(1, 1), "write a value such as 0.5 or _BaseColor.rgb")
    check_expression_depth(text, origin, "the expression")
    return _parse(text, "expr_only", origin, "expression")


def parse_body(text: str, origin: Origin) -> list[A.Stmt]:
    check_expression_depth(text, origin, "a statement of the function body")
    return _parse(text, "body_only", origin, "function body")


def parse_module(text: str, file: str) -> A.Module:
    return A.Module(file, _parse(text, "module", file_origin(file), "module"))


@functools.lru_cache(maxsize=64)
def _library_text(package: str, name: str) -> str:
    return resources.files(package).joinpath(name).read_text(encoding="utf-8")


def library_source(package: str, name: str, shown: str | None = None) -> tuple[str, str]:
    """(display path, text) of a module shipped in the package, e.g. ('customlit.models.lit',
    'lit.hlsl'). ``shown``: the display path, where it is not the package's own (the models keep
    the name their modules were printed under before they moved, models.SHOWN_FOLDER)."""
    return shown or f"{package.replace('.', '/')}/{name}", _library_text(package, name)


@functools.lru_cache(maxsize=64)
def parse_cached(text: str, file: str) -> A.Module:
    """A shipped module's frozen parse: once per process, and once per machine through the disk
    cache (lark's parse of the whole lighting library took a cold build most of a second)."""
    return cached("module", file + "\0" + text, lambda: freeze(parse_module(text, file)))


def load_library_module(package: str, name: str, shown: str | None = None) -> A.Module:
    """Parse a shipped library module once per process (the parse is frozen and shared), and
    hand out a fresh copy, which the checker annotates in place (``shown`` as library_source)."""
    path, text = library_source(package, name, shown)
    return clone(parse_cached(text, path))
