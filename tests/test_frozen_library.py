"""The checked library is shared by every graph, so compiling and emitting must never change it.

The fingerprint is the pickled bytes of every cached library program (its structs, overloads,
globals and modules) and of every cached parse of a shipped module, taken when the cache is
filled and again after every sample graph was compiled and emitted for every profile and both
targets. Freezing makes most edits raise on the spot; the fingerprint also catches what a freeze
cannot see (a symbol table edited through a back door, a list swapped under a node).
"""

from __future__ import annotations

import hashlib
import pathlib
import pickle

import pytest

from customlit.cli import build_files
from customlit.compile.pipeline import compile_graph
from customlit.defs.urp import PROFILES as URP_PROFILES
from customlit.graph.loader import load_graph
from customlit.ir import build, library
from customlit.lang import ast as A
from customlit.lang import parser
from customlit.lang.tree import clone, freeze, key, map_children, replace
from customlit.models import shown_path

ROOT = pathlib.Path(__file__).resolve().parent.parent
GRAPHS = sorted(str(p) for p in (ROOT / "graphs").glob("*.yaml"))
PROFILES = tuple(URP_PROFILES)  # every URP profile record


def _program_state(program) -> tuple:
    return (sorted(program.structs.items()), sorted((k, tuple(v)) for k, v in program.functions.items()),
            sorted(program.globals.items()), list(program.modules))


def fingerprint(obj) -> str:
    return hashlib.sha256(pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)).hexdigest()


def _cached_parses(model: build.ResolvedModel) -> list[A.Module]:
    sources = [parser.library_source("customlit.runtime", "preview.hlsl")]
    sources += [parser.library_source(library.module_package(model.spec, name), name,
                                      shown_path(library.module_package(model.spec, name), name))
                for name in model.spec.modules]
    return [parser.parse_cached(text, path) for path, text in sources]


def _snapshot() -> dict[str, str]:
    """Fingerprint of each cached library and parse, filling the caches for every graph/profile."""
    out: dict[str, str] = {}
    for path in GRAPHS:
        model = build.resolve_model(load_graph(path))
        options = tuple(sorted(model.options.items()))
        for profile in PROFILES:
            program, mods = library._checked_library(model.spec.name, options, URP_PROFILES[profile])
            out[f"{model.spec.name}{options}/{profile}"] = fingerprint((_program_state(program), list(mods.items())))
        for m in _cached_parses(model):
            out[m.name] = fingerprint(m)
    return out


def test_compiling_and_emitting_every_graph_leaves_the_shared_library_unchanged():
    library._checked_library.cache_clear()  # fingerprint each library as it is first checked
    before = _snapshot()
    for profile in PROFILES:
        compiled = [compile_graph(load_graph(path), profile) for path in GRAPHS]
        for target in ("urp", "glsl"):
            files = build_files(compiled, target)
            assert files
    after = _snapshot()
    changed = sorted(k for k in before if before[k] != after[k])
    assert not changed, f"compiling changed the shared library: {changed}"
    assert before.keys() == after.keys()


def test_the_graphs_share_one_library_object():
    a = compile_graph(load_graph(str(ROOT / "graphs" / "lit.yaml")))
    b = compile_graph(load_graph(str(ROOT / "graphs" / "lit.yaml")))
    assert a.library["lit.hlsl"] is b.library["lit.hlsl"]
    assert a.builder.program.base is b.builder.program.base
    # Each graph's own names are in its overlay, not in the shared program.
    assert "_BaseColor" in a.builder.program.globals
    assert "_BaseColor" not in a.builder.program.base.globals


def test_a_shared_tree_refuses_edits():
    cg = compile_graph(load_graph(str(ROOT / "graphs" / "lit.yaml")))
    func = next(i for i in cg.library["lit.hlsl"].items if isinstance(i, A.FuncDef) and i.body is not None)
    with pytest.raises(A.FrozenNodeError):
        func.name = "Renamed"
    with pytest.raises(AttributeError):  # statement lists are tuples once frozen
        func.body.stmts.append(A.Break(None))
    with pytest.raises(A.FrozenNodeError):
        cg.passes["ForwardLit"].function.body = None
    with pytest.raises(TypeError):  # overloads of the shared program are tuples; tables read-only
        cg.builder.program.base.functions["CalculateLighting"] = []


def test_the_fingerprint_sees_a_change():
    m = clone(parser.parse_cached(*reversed(parser.library_source("customlit.models.lit", "lit.hlsl"))))
    before = fingerprint(freeze(clone(m)))
    first = next(i for i in m.items if isinstance(i, A.FuncDef))
    first.name += "_"
    assert fingerprint(freeze(m)) != before


def test_copy_on_write_shares_what_did_not_change():
    e = freeze(parser.parse_expression("a * (b + 1.0)", parser.file_origin("<t>")))
    same = map_children(e, lambda c: c)
    assert same is e
    renamed = map_children(e, lambda c: replace(c, name="z") if isinstance(c, A.Var) else c)
    assert renamed is not e and renamed.right is e.right and e.left.name == "a" and renamed.left.name == "z"
    # Structural keys ignore positions and see every field.
    again = parser.parse_expression("a  *  (b + 1.0)", parser.file_origin("<elsewhere>"))
    assert key(again) == key(e)
    assert key(parser.parse_expression("a * (b + 1.5)", parser.file_origin("<t>"))) != key(e)
    assert key(parser.parse_expression("-0.0", parser.file_origin("<t>"))) != \
        key(parser.parse_expression("0.0", parser.file_origin("<t>")))


def test_a_new_node_type_is_walked_rebuilt_frozen_and_keyed_from_its_fields():
    """Nothing lists node types by hand: a type the traversal has never seen works everywhere."""
    from dataclasses import dataclass

    from customlit.lang.tree import children, walk

    @dataclass(eq=False)
    class Clamp01(A.Expr):  # what a new expression type would look like in lang/ast.py
        operand: A.Expr
        inclusive: bool = True

    x = parser.parse_expression("a + 1.0", parser.file_origin("<t>"))
    node = Clamp01(None, x)
    assert children(node) == [x]
    assert [type(n).__name__ for n in walk(node)] == ["Clamp01", "Binary", "Var", "FloatLit"]
    renamed = map_children(node, lambda c: replace(c, op="-"))
    assert isinstance(renamed, Clamp01) and renamed.operand.op == "-" and node.operand.op == "+"
    frozen = freeze(Clamp01(None, clone(x)))
    with pytest.raises(A.FrozenNodeError):
        frozen.inclusive = False
    assert key(frozen) == key(node) != key(Clamp01(None, clone(x), inclusive=False))
    assert pickle.loads(pickle.dumps(frozen)).operand.op == "+"
