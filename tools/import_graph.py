"""The package's import graph, measured against its layer order.

The compiler keeps one rule about its packages: every import points *down* the order in
``LAYERS`` (a module may import its own layer and the layers before it, never one after it),
no package reaches into another package's ``_private`` names, and the only imports inside
functions are deliberately lazy ones: of heavy third-party packages (``LAZY_THIRD_PARTY``), in
the modules whose commands import only what they run (``LAZY_MODULES``), or marked on their line
with ``# lazy: <reason>``. ``tests/test_layers.py``
enforces the rule with the functions here; run this file to print the numbers (cycles, upward
arrows, function-local imports, lines per package)::

    python tools/import_graph.py [src/customlit]

It reads the source with ``ast`` only, so it sees imports inside functions and under
``TYPE_CHECKING`` as well as the module-level ones, and it never imports the package.
"""

from __future__ import annotations

import ast
import sys
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from pathlib import Path

PACKAGE = "customlit"

# The layer order, lowest first. A module belongs to the first layer one of whose prefixes it
# starts with (a prefix is a dotted module path below ``customlit``; "" matches the package's
# ``__init__``).
LAYERS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("errors", ("errors", "limits", "files", "tools", "release")),
    ("source", ("source",)),
    ("lang", ("lang",)),
    ("defs", ("defs",)),
    ("graph", ("graph",)),
    ("reference", ("reference",)),
    ("models", ("models",)),
    ("ir", ("ir", "nodes")),
    ("emit", ("emit",)),
    ("compile", ("compile",)),
    ("targets", ("targets", "runtime")),
    ("render", ("render",)),
    ("check", ("check", "check_batches", "check_cache", "check_distinct", "check_glslang", "check_stub",
               "check_worker", "manifest")),
    ("measure", ("measure",)),
    ("serve", ("serve",)),
    ("api", ("api", "junit", "")),
    ("bench", ("bench",)),
    ("cli", ("cli", "__main__")),
)

# Third-party packages a function may import lazily, each with why it is not imported at the
# top of its module.
LAZY_THIRD_PARTY: dict[str, str] = {
    "lark": "the parser generator is built on first parse; a cached program needs none of it",
    "numpy": "only rendering, probes and table generators compute arrays; build and check do not",
    "moderngl": "opens a GL context; only preview, probe and check --execute draw",
    "matplotlib": "charts only; an optional extra",
    "dask": "only check --scheduler dask uses it; an optional extra",
    "playwright": "browser tests only; an optional extra",
    "distributed": "only check --scheduler uses the Dask client; an optional extra",
    "OpenEXR": "only an .exr sky reads it; an optional extra",
    "pygltflib": "only a glTF preview mesh reads it; an optional extra",
    "starlette": "only customlit serve builds its web app; an optional extra",
    "uvicorn": "only customlit serve runs a web server; an optional extra",
    "watchfiles": "only customlit serve watches files; an optional extra",
    "threadpoolctl": "only the preview's tone map pins BLAS to one thread; build and check never load BLAS",
    "MaterialX": "only customlit bench times MaterialX's generator beside ours; an optional extra",
    "tqdm": "only customlit bench draws progress bars, and plain lines do without it; an optional extra",
    "PIL": "image files only where a preview is written",
    "cmeel": "optional: where the PyPI glslang/spirv-tools wheels put their binaries, looked up once",
}


# Modules whose functions may import the package's own modules (and the standard library)
# lazily, each with why. Anywhere else a function-local import of the package or the standard
# library must be hoisted to the top of its module, or carry a ``# lazy: <reason>`` comment on
# its line saying why hoisting it would cost a lighter command something.
LAZY_MODULES: dict[str, str] = {
    "customlit": "`import customlit` stays under a millisecond: the API's names load on first use (PEP 562)",
    "customlit.cli": "each command imports only what it runs, so `customlit --help` and `customlit build` "
                     "load neither the renderer, numpy, moderngl, dask, the serve stack nor the bench",
    "customlit.api": "each API call imports only what it runs, so `import customlit.api` for a build "
                     "does not load the renderer, the checker's schedulers or the serve stack",
}

#: The comment that marks one function-local import as deliberately lazy; a reason must follow.
LAZY_COMMENT = "# lazy:"


@dataclass(frozen=True)
class Import:
    """One imported name (or module) as the importing module sees it."""

    importer: str  # dotted module name
    target: str  # dotted module name imported from (resolved; may be third-party)
    names: tuple[str, ...]  # the names taken from it ('' for a plain ``import target``)
    line: int
    in_function: bool
    type_checking: bool
    lazy_reason: str = ""  # the reason of a ``# lazy: <reason>`` comment on the import's lines


def module_name(root: Path, path: Path) -> str:
    """The dotted name of ``path`` inside the package rooted at ``root``."""
    parts = list(path.relative_to(root.parent).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join(parts)


def modules(root: Path) -> dict[str, Path]:
    """Every module of the package, by dotted name, in a stable order."""
    return {module_name(root, p): p for p in sorted(root.rglob("*.py"))}


def _is_type_checking(test: ast.expr) -> bool:
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING")


def _resolve(importer: str, is_package: bool, node: ast.ImportFrom) -> str:
    if not node.level:
        return node.module or ""
    base = importer.split(".")
    if not is_package:
        base = base[:-1]
    base = base[: len(base) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def imports_of(name: str, path: Path) -> Iterator[Import]:
    """Every import statement of one module, with where it sits."""
    text = path.read_text(encoding="utf-8")
    tree = ast.parse(text, filename=str(path))
    is_package = path.name == "__init__.py"
    source_lines = text.splitlines()

    def lazy_reason(stmt: ast.stmt) -> str:
        for line in source_lines[stmt.lineno - 1: stmt.end_lineno or stmt.lineno]:
            _, mark, reason = line.partition(LAZY_COMMENT)
            if mark:
                return reason.strip()
        return ""

    def walk(node: ast.AST, in_function: bool, type_checking: bool) -> Iterator[Import]:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.Import):
                for alias in child.names:
                    yield Import(name, alias.name, ("",), child.lineno, in_function, type_checking,
                                 lazy_reason(child))
            elif isinstance(child, ast.ImportFrom):
                target = _resolve(name, is_package, child)
                names = tuple(a.name for a in child.names)
                yield Import(name, target, names, child.lineno, in_function, type_checking,
                             lazy_reason(child))
            elif isinstance(child, ast.If) and _is_type_checking(child.test):
                for stmt in child.body:
                    yield from walk(ast.Module(body=[stmt], type_ignores=[]), in_function, True)
                for stmt in child.orelse:
                    yield from walk(ast.Module(body=[stmt], type_ignores=[]), in_function, type_checking)
            elif isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
                yield from walk(child, True, type_checking)
            else:
                yield from walk(child, in_function, type_checking)

    yield from walk(tree, False, False)


def targets_of(imp: Import, known: set[str]) -> list[tuple[str, tuple[str, ...]]]:
    """The package modules an import depends on, each with the names taken from it."""
    if imp.target != PACKAGE and not imp.target.startswith(PACKAGE + "."):
        return []
    out: list[tuple[str, tuple[str, ...]]] = []
    rest: list[str] = []
    for n in imp.names:
        sub = f"{imp.target}.{n}" if n else ""
        if sub in known:
            out.append((sub, ("",)))
        else:
            rest.append(n)
    if rest and imp.target in known:
        out.append((imp.target, tuple(rest)))
    return out


def layer_index(module: str) -> int:
    """Where a module of the package sits in ``LAYERS``."""
    rel = module[len(PACKAGE) + 1:] if module != PACKAGE else ""
    for i, (_, prefixes) in enumerate(LAYERS):
        for prefix in prefixes:
            if rel == prefix or (prefix and rel.startswith(prefix + ".")):
                return i
    raise KeyError(f"{module} is in no layer of tools/import_graph.py's LAYERS")


def subpackages(root: Path) -> frozenset[str]:
    """The packages directly below ``customlit`` (``lang``, ``ir``...)."""
    return frozenset(p.name for p in root.iterdir() if (p / "__init__.py").is_file())


def top_package(module: str, packages: frozenset[str]) -> str:
    """The package below ``customlit`` a module is in; the top-level modules (``api``, ``cli``...)
    are in the package ``customlit`` itself (''), so they share their private names."""
    parts = module.split(".")
    return parts[1] if len(parts) > 1 and parts[1] in packages else ""


@dataclass(frozen=True)
class Edge:
    importer: str
    target: str
    names: tuple[str, ...]
    line: int
    in_function: bool
    type_checking: bool


def edges(root: Path) -> list[Edge]:
    """Every dependency of a package module on a package module."""
    mods = modules(root)
    known = set(mods)
    out: list[Edge] = []
    for name, path in mods.items():
        for imp in imports_of(name, path):
            for target, names in targets_of(imp, known):
                if target != name:
                    out.append(Edge(name, target, names, imp.line, imp.in_function, imp.type_checking))
    return out


def upward(es: Iterable[Edge]) -> list[Edge]:
    """The imports that point up the layer order."""
    return [e for e in es if layer_index(e.target) > layer_index(e.importer)]


def private_uses(es: Iterable[Edge], packages: frozenset[str]) -> list[Edge]:
    """Imports of another package's ``_private`` names (dunder names are not private)."""
    return [e for e in es if top_package(e.importer, packages) != top_package(e.target, packages)
            and any(n.startswith("_") and not n.startswith("__") for n in e.names)]


def function_imports(root: Path) -> list[Import]:
    """Every import statement that sits inside a function (internal or third-party)."""
    return [imp for name, path in modules(root).items() for imp in imports_of(name, path)
            if imp.in_function and not imp.type_checking]


def lazy_module_reason(module: str) -> str:
    """Why ``module``'s functions may import lazily ('' where they may not): its own entry in
    ``LAZY_MODULES`` or its package's."""
    parts = module.split(".")
    for n in range(len(parts), 0, -1):
        reason = LAZY_MODULES.get(".".join(parts[:n]))
        if reason is not None and (n > 1 or n == len(parts)):  # "customlit" covers __init__ only
            return reason
    return ""


def unlisted_function_imports(root: Path) -> list[Import]:
    """Imports inside functions that nothing allows: not of a listed lazy third-party package,
    not in a module of ``LAZY_MODULES``, and with no ``# lazy: <reason>`` comment."""
    return [imp for imp in function_imports(root)
            if imp.target.split(".")[0] not in LAZY_THIRD_PARTY
            and not lazy_module_reason(imp.importer) and not imp.lazy_reason]


def cycles(es: Iterable[Edge]) -> list[list[str]]:
    """The strongly connected components of more than one module (Tarjan)."""
    graph: dict[str, set[str]] = {}
    for e in es:
        graph.setdefault(e.importer, set()).add(e.target)
        graph.setdefault(e.target, set())
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                found.append(sorted(comp))

    sys.setrecursionlimit(max(sys.getrecursionlimit(), 10000))
    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(found)


def lines_per_package(root: Path) -> dict[str, int]:
    """Lines of Python per first-level package (top-level modules count as '(top)')."""
    out: dict[str, int] = {}
    packages = subpackages(root)
    for name, path in modules(root).items():
        key = top_package(name, packages) or "(top)"
        out[key] = out.get(key, 0) + len(path.read_text(encoding="utf-8").splitlines())
    return dict(sorted(out.items()))


def report(root: Path) -> str:
    es = edges(root)
    runtime = [e for e in es if not e.type_checking]
    fn = function_imports(root)
    internal_fn = [i for i in fn if i.target.split(".")[0] == PACKAGE or i.target.startswith(".")]
    lines = [
        f"internal imports: {len(es)} ({len(runtime)} at run time)",
        f"cycles: {len(cycles(runtime))}",
    ]
    for c in cycles(runtime):
        lines.append("  " + " <-> ".join(c))
    up = upward(es)
    lines.append(f"upward arrows: {len(up)}")
    for e in up:
        lines.append(f"  {e.importer}:{e.line} -> {e.target} {','.join(e.names)}")
    priv = private_uses(es, subpackages(root))
    lines.append(f"cross-package _private uses: {len(priv)}")
    for e in priv:
        lines.append(f"  {e.importer}:{e.line} -> {e.target} {','.join(e.names)}")
    lines.append(f"function-local imports: {len(fn)} ({len(internal_fn)} of package modules)")
    kept = [i for i in fn if i.target.split(".")[0] not in LAZY_THIRD_PARTY
            and (lazy_module_reason(i.importer) or i.lazy_reason)]
    lines.append(f"function-local imports kept lazy by module or comment: {len(kept)}")
    lines.append(f"unlisted function-local imports: {len(unlisted_function_imports(root))}")
    lines.append("lines per package:")
    for pkg, n in lines_per_package(root).items():
        lines.append(f"  {pkg:12} {n}")
    return "\n".join(lines)


if __name__ == "__main__":
    print(report(Path(sys.argv[1] if len(sys.argv) > 1 else "src/customlit").resolve()))
