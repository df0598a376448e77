"""Functions a graph defines from a file of shading-subset code: the package's Shader Graph node
functions (``nodes/shadergraph.hlsl``) and a CustomFunction's ``file:``.

A file's functions may call one another, in any order. Only the functions the graph asks for
and what they call are defined, each once however many nodes (or sub-graph uses) ask: they go
into the graph's overlay of the library (``BuildContext.program``) and into
``BuildContext.functions``, in the file's order, which the passes print before the surface
function. Two files that define one name differently are an error at the second asker.
"""

from __future__ import annotations

import functools

from customlit.errors import CustomLitError, SourcePos
from customlit.lang import ast as A
from customlit.lang.checker import Checker
from customlit.lang.diskcache import cached
from customlit.lang.parser import library_source, load_library_module, parse_module
from customlit.lang.tree import clone, find_all, freeze
from customlit.lang.truncation import body_truncations
from customlit.nodes.registry import BuildContext

#: The package's file of Shader Graph node functions (``extra["functions"]`` names them).
SHADER_GRAPH_FILE = ("customlit.nodes", "shadergraph.hlsl")
#: The package's files of node functions, as their positions name them: an error found inside
#: one is the using node's, not a place the user can edit.
SHIPPED_FILES = frozenset({"customlit/nodes/shadergraph.hlsl", "customlit/nodes/shadergraph_textures.hlsl"})


def is_shipped(pos: SourcePos | None) -> bool:
    """Whether ``pos`` is inside one of the package's node-function files."""
    return pos is not None and pos.file in SHIPPED_FILES


@functools.lru_cache(maxsize=64)
def _frozen_parse(text: str, display: str) -> A.Module:
    return cached("module", display + "\0" + text, lambda: freeze(parse_module(text, display)))


def parsed_module(text: str, display: str) -> A.Module:
    """A file's parse, its positions naming ``display``: parsed once per process per content
    (and once per machine: lang/diskcache.py), a fresh copy each call for the checker to annotate."""
    return clone(_frozen_parse(text, display))


def module_functions(module: A.Module) -> dict[str, A.FuncDef]:
    """The module's function definitions by name (a prototype defines nothing)."""
    return {f.name: f for f in module.items if isinstance(f, A.FuncDef) and f.body is not None}


def needed(module: A.Module, names: list[str]) -> list[A.FuncDef]:
    """``names`` and every function of the module they call, directly or through others, each
    after the functions it calls (HLSL and GLSL need a definition before its use), else in the
    module's order."""
    defs = module_functions(module)
    order: list[A.FuncDef] = []
    seen: set[str] = set()

    def visit(name: str) -> None:
        if name in seen:
            return
        seen.add(name)
        for callee in sorted({c.name for c in find_all(defs[name].body, A.Call) if c.name in defs},
                             key=list(defs).index):
            visit(callee)
        order.append(defs[name])

    for n in names:
        if n in defs:
            visit(n)
    return order


def define_functions(ctx: BuildContext, module: A.Module, names: list[str], source: str,
                     pos: SourcePos | None) -> None:
    """Define ``names`` of ``module`` (and their callees) in the graph, checked, once each.

    ``source`` tells two definitions of one name apart (a file's path and text); ``pos`` is
    where a clash is reported (the node that asked)."""
    funcs = needed(module, names)
    new = []
    for f in funcs:
        known = ctx.functions.get(f.name)
        if known is not None:
            if known[1] != ("file", source):
                raise CustomLitError(f"function '{f.name}' is defined twice, differently (by {source} and "
                                     "another file or CustomFunction)", pos, "rename one of them")
            continue
        new.append(f)
    if not new:
        return
    fns = ctx.program.functions  # the graph's overlay: the shared library is never edited
    for f in new:  # all first: a file's functions may call one defined below them
        fns[f.name] = [*fns.get(f.name, ()), f]
    for f in new:
        Checker(ctx.program).check_function(f)
        ctx.warnings.extend(body_truncations(f, f"function '{f.name}'"))
        ctx.functions[f.name] = (f, ("file", source))


@functools.lru_cache(maxsize=1)
def _shader_graph_text() -> str:
    path, text = library_source(*SHADER_GRAPH_FILE)
    return path + "\0" + text


def define_node_functions(ctx: BuildContext, names: tuple[str, ...], pos: SourcePos | None) -> None:
    """The package's Shader Graph functions a node spec calls (``extra["functions"]``)."""
    if names:
        define_functions(ctx, load_library_module(*SHADER_GRAPH_FILE), list(names), _shader_graph_text(), pos)
