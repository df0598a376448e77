"""The package's import graph keeps its layer order (``tools/import_graph.py``'s ``LAYERS``).

Every import, at the top of a module, inside a function or under ``TYPE_CHECKING``, points
down the order errors -> source -> lang -> defs -> graph -> reference -> models -> ir -> emit ->
compile -> targets -> render -> check -> cli; no package imports another's ``_private`` names;
no two modules import each other, even lazily; and a function imports only the listed heavy
third-party packages, or sits in a module of ``LAZY_MODULES``, or marks its import
``# lazy: <reason>`` -- each with its reason. The checks read the source with ``ast`` and never
import the package, so a violation is reported by file and line.
"""

from __future__ import annotations

import ast
import importlib.util
import sys
from pathlib import Path

import pytest
import tomllib

ROOT = Path(__file__).resolve().parent.parent
PACKAGE_ROOT = ROOT / "src" / "customlit"


def _load_tool():
    spec = importlib.util.spec_from_file_location("import_graph", ROOT / "tools" / "import_graph.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules.setdefault("import_graph", mod)
    spec.loader.exec_module(mod)
    return mod


G = _load_tool()


@pytest.fixture(scope="module")
def edges():
    return G.edges(PACKAGE_ROOT)


def _where(e) -> str:
    return f"{e.importer} (line {e.line}) imports {e.target} ({', '.join(n or '*' for n in e.names)})"


def test_every_module_is_in_a_layer():
    for name in G.modules(PACKAGE_ROOT):
        G.layer_index(name)  # raises for a module no layer claims


def test_no_import_points_up_the_layer_order(edges):
    up = [_where(e) for e in G.upward(edges)]
    assert not up, "imports against the layer order:\n" + "\n".join(up)


def test_no_package_uses_another_packages_private_names(edges):
    priv = G.private_uses(edges, G.subpackages(PACKAGE_ROOT))
    assert not priv, "private names used across packages:\n" + "\n".join(_where(e) for e in priv)


def test_no_import_cycles(edges):
    """Any cycle fails, including one closed only by an import inside a function."""
    found = G.cycles([e for e in edges if not e.type_checking])
    assert found == [], "modules that import each other:\n" + "\n".join(" <-> ".join(c) for c in found)


def test_functions_import_only_listed_lazy_packages():
    fn = G.function_imports(PACKAGE_ROOT)
    third = {i.target.split(".")[0] for i in fn} - {G.PACKAGE} - set(sys.stdlib_module_names)
    assert third <= set(G.LAZY_THIRD_PARTY), f"unlisted lazy imports: {sorted(third - set(G.LAZY_THIRD_PARTY))}"
    unlisted = G.unlisted_function_imports(PACKAGE_ROOT)
    assert unlisted == [], \
        "imports inside functions (import at the top of the module, or say why not with `# lazy: <reason>`):\n" \
        + "\n".join(f"{i.importer} (line {i.line}) imports {i.target}" for i in unlisted)


def test_every_lazy_module_exists_and_says_why():
    """A stale entry would silently allow lazy imports in whatever module takes its name next."""
    mods = set(G.modules(PACKAGE_ROOT))
    for module, reason in G.LAZY_MODULES.items():
        assert module in mods, f"LAZY_MODULES names {module}, which is gone"
        assert reason.strip(), f"LAZY_MODULES gives {module} no reason"


# ---- The checker itself, on a synthetic package ---------------------------------------------


def _tree(tmp_path: Path, files: dict[str, str]) -> Path:
    root = tmp_path / "customlit"
    for rel, text in files.items():
        path = root / rel
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    for d in [root, *(p for p in root.rglob("*") if p.is_dir())]:
        (d / "__init__.py").touch()
    return root


def test_the_checker_finds_an_upward_import_at_the_top_and_inside_a_function(tmp_path):
    root = _tree(tmp_path, {
        "lang/ast.py": "from customlit.errors import SourcePos\n",
        "errors.py": "class SourcePos: ...\n",
        "graph/loader.py": "def f():\n    from customlit.emit import hlsl\n",
        "emit/hlsl.py": "from customlit.lang import ast\n",
        "defs/nodes.py": "from ..graph.loader import f\n",  # relative, and up
    })
    up = sorted((e.importer, e.target, e.in_function) for e in G.upward(G.edges(root)))
    assert up == [("customlit.defs.nodes", "customlit.graph.loader", False),
                  ("customlit.graph.loader", "customlit.emit.hlsl", True)]


def test_the_checker_finds_private_names_cycles_and_lazy_imports(tmp_path):
    root = _tree(tmp_path, {
        "lang/a.py": "from customlit.lang.b import x\n",
        "lang/b.py": "def g():\n    from customlit.lang.a import y\n    import numpy\n    import os\n",
        "ir/build.py": "from customlit.lang.a import _helper, __version__\n",
        "api.py": "_x = 1\n",
        "cli.py": "from customlit.api import _x\n",  # one package: customlit itself
    })
    es = G.edges(root)
    assert [(e.importer, e.names) for e in G.private_uses(es, G.subpackages(root))] == \
        [("customlit.ir.build", ("_helper", "__version__"))]
    assert G.cycles(es) == [["customlit.lang.a", "customlit.lang.b"]]
    assert sorted(i.target for i in G.unlisted_function_imports(root)) == ["customlit.lang.a", "os"]


def test_the_checker_allows_a_lazy_import_only_with_its_reason(tmp_path, monkeypatch):
    root = _tree(tmp_path, {
        "lang/a.py": "x = 1\n",
        "lang/b.py": ("def g():\n"
                      "    from customlit.lang.a import x  # lazy: keeps lang.b light\n"
                      "    import json  # lazy:\n"
                      "    import os\n"),
        "cli.py": "def main():\n    from customlit.lang import b\n",  # cli is in LAZY_MODULES
    })
    found = G.unlisted_function_imports(root)
    assert [(i.importer, i.target) for i in found] == [("customlit.lang.b", "json"), ("customlit.lang.b", "os")]
    assert G.lazy_module_reason("customlit.lang.b") == ""
    assert G.lazy_module_reason("customlit.api")
    # A package's entry covers its modules; the bare package's, only its __init__.
    monkeypatch.setitem(G.LAZY_MODULES, "customlit.models.skin", "a reason")
    assert G.lazy_module_reason("customlit.models.skin.lut") == "a reason"
    assert G.lazy_module_reason("customlit") and G.lazy_module_reason("customlit.models.cloth.dfg") == ""


def _literal(path: Path, name: str):
    """A module-level literal of a package module, read without importing it."""
    for node in ast.parse(path.read_text(encoding="utf-8")).body:
        if isinstance(node, ast.Assign) and any(isinstance(t, ast.Name) and t.id == name for t in node.targets):
            return ast.literal_eval(node.value)
    raise AssertionError(f"{path} has no {name}")


@pytest.mark.parametrize(("module", "name"), [("ir/library.py", "_CHECKER_SOURCES"),
                                              ("lang/diskcache.py", "_DEPENDENCIES")])
def test_the_disk_caches_key_on_files_that_exist(module, name):
    """The caches key on these sources and skip caching when one is missing, so a moved file
    left here would silently make every build cold."""
    for package, file in _literal(PACKAGE_ROOT / module, name):
        folder = PACKAGE_ROOT.joinpath(*package.split(".")[1:])
        assert (folder / file).is_file(), f"{module}'s {name} names {package}/{file}, which is gone"


def test_every_package_folder_ships():
    """pyproject.toml lists the packages (customlit.templates lives outside src/), so a new layer's
    folder missing there would be left out of the wheel."""
    listed = set(tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["setuptools"]["packages"])
    folders = {"customlit." + ".".join(p.parent.relative_to(PACKAGE_ROOT).parts)
               for p in PACKAGE_ROOT.rglob("__init__.py") if p.parent != PACKAGE_ROOT}
    assert folders - listed == set()
