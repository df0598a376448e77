"""A CustomFunction's ``file:`` and ``function:``: a studio's shared ``.hlsl`` library.

The file (shading-subset code: functions, ``static const``s are not allowed, only functions) is
found relative to the YAML file the node is written in; a path that leaves that folder is refused
unless the folder it reaches is listed in ``CUSTOMLIT_HLSL_DIRS`` (``os.pathsep``-separated), so a
graph never reads a file its author did not mean to share. The file is parsed and checked like
library code, its errors at its own ``file:line:col``. The node calls ``function:`` with its
parameters matched by name: each ``in`` parameter is the node's input of that name, each ``out``
parameter its output. The function and the file's functions it calls are defined once in the
graph however many nodes (and sub-graph uses) call them (``nodes/functions.py``).
"""

from __future__ import annotations

import os

from customlit.errors import CustomLitError, did_you_mean
from customlit.graph.params import Setting
from customlit.lang import ast as A
from customlit.lang.types import VOID
from customlit.nodes.functions import define_functions, module_functions, parsed_module
from customlit.nodes.registry import BuildContext

#: Folders outside a graph's own folder whose HLSL files its CustomFunction nodes may read.
ALLOW_ENV = "CUSTOMLIT_HLSL_DIRS"
#: The ``source`` key of functions a file defines starts with this, then the path and the text.
FILE_SOURCE = "hlsl-file:"


def _allowed_roots() -> list[str]:
    return [os.path.realpath(p) for p in os.environ.get(ALLOW_ENV, "").split(os.pathsep) if p.strip()]


def _inside(path: str, folder: str) -> bool:
    return os.path.commonpath([path, folder]) == folder


def resolve_hlsl_path(param: Setting[str]) -> tuple[str, str]:
    """(the path errors name, the real path) of a ``file:`` value; a positioned error at the
    value when it names no file or leaves the graph's folder without being allowed."""
    rel = param.value
    base = os.path.dirname(param.pos.file)
    display = os.path.normpath(os.path.join(base, rel))
    real = os.path.realpath(display)
    if not os.path.isfile(real):
        where = ("is a folder, not a file" if os.path.isdir(real)
                 else f"does not exist (looked in {os.path.dirname(real)})")
        raise CustomLitError(f"HLSL file '{rel}' {where}", param.pos, "paths are relative to the file the node is in")
    folder = os.path.realpath(base or ".")
    if not _inside(real, folder) and not any(_inside(real, root) for root in _allowed_roots()):
        raise CustomLitError(f"HLSL file '{rel}' is outside the graph's folder ({folder})", param.pos,
                             f"move it under that folder, or allow its folder: {ALLOW_ENV}={os.path.dirname(real)}")
    return display, real


def load_hlsl_file(param: Setting[str]) -> tuple[str, str, A.Module]:
    """(display path, text, a fresh module the checker may annotate) of the file ``param`` names."""
    display, real = resolve_hlsl_path(param)
    try:
        with open(real, encoding="utf-8") as f:
            text = f.read()
    except (OSError, UnicodeDecodeError) as exc:
        raise CustomLitError(f"cannot read HLSL file '{param.value}': {exc}", param.pos) from None
    return display, text, parsed_module(text, display)


def hlsl_files(functions: dict[str, tuple[A.FuncDef, tuple]]) -> list[str]:
    """The HLSL files whose functions a build defined (``BuildContext.functions``), as their
    errors name them: what ``watch`` watches besides the graph and its sub-graphs."""
    out = set()
    for _f, sig in functions.values():
        if len(sig) == 2 and sig[0] == "file" and isinstance(sig[1], str) and sig[1].startswith(FILE_SOURCE):
            out.add(sig[1][len(FILE_SOURCE):].split("\0", 1)[0])
    return sorted(out)


def file_function(ctx: BuildContext, file: Setting[str], function: Setting[str]) -> A.FuncDef:
    """Define the function ``function`` of the file (and what it calls) in the graph; returns it."""
    try:
        display, text, module = load_hlsl_file(file)
        return _define(ctx, file, function, display, text, module)
    except CustomLitError as exc:
        if exc.pos is not None and exc.pos.file != file.pos.file:  # inside the file: say who read it
            exc.notes.append((f"in HLSL file '{file.value}' used by function: {function.value}", function.pos))
        raise


def _define(ctx: BuildContext, file: Setting[str], function: Setting[str], display: str, text: str,
            module: A.Module) -> A.FuncDef:
    defs = module_functions(module)
    if function.value not in defs:
        raise CustomLitError(f"HLSL file '{file.value}' defines no function '{function.value}'", function.pos,
                             did_you_mean(function.value, list(defs)) or
                             (f"it defines: {', '.join(defs)}" if defs else "it defines no functions"))
    fn = defs[function.value]
    if fn.ret != VOID:
        raise CustomLitError(f"function '{fn.name}' returns {fn.ret}; a CustomFunction's function returns void and "
                             "assigns its out parameters", fn.pos, f"write void {fn.name}(..., out float Out)")
    define_functions(ctx, module, [fn.name], FILE_SOURCE + display + "\0" + text, function.pos)
    return ctx.functions[fn.name][0]
