"""Printing the lighting library for a set of roots: the one place that prunes and prints it.

Every consumer of printed library code wants the same thing: the library's modules cut down to
the functions its entry points reach, printed in one dialect, with the dialect helpers that code
calls (GLSL's ``cl_fmod`` ...). The URP lighting include, the GLSL preview programs, the probe and
the benchmark kernels differ only in which modules they print (:func:`target_modules`: URP
provides the runtime in Unity), their roots, and how the sections are labelled, so a change to
pruning or helper placement is made here once.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

from customlit.emit.printer import Dialect, Printer
from customlit.graph.toggles import removed_keywords
from customlit.ir.specialize import prune_items, reachable_functions, specialize_module
from customlit.lang import ast as A
from customlit.lang.tree import is_frozen, module_functions
from customlit.lang.types import parse_type_name

# Library modules each target does not print. URP: what URP itself provides in Unity (the
# runtime) or the .shader's material block declares (feature properties, model data textures).
# GLSL: the feature module only declares properties for type checking; the programs get the
# real uniforms from the material's property list.
NOT_PRINTED = {"urp": ("runtime", "features", "textures"), "glsl": ("features",)}


@dataclass(frozen=True)
class LibraryText:
    """The printed library: the dialect helpers the code uses (they go before it), and one
    section of lines per module that kept anything, in module order."""

    helpers: tuple[str, ...]
    sections: tuple[tuple[str, tuple[str, ...]], ...]

    def lines(self, header: Callable[[str], str] | None = None) -> list[str]:
        """Helpers, then the sections. With ``header``, each section is ``header(module name)``,
        its lines and a blank line; without, the sections' lines run on."""
        out = list(self.helpers)
        for name, body in self.sections:
            if header is None:
                out.extend(body)
            else:
                out.extend([header(name), *body, ""])
        return out


def print_library(modules: Sequence[A.Module], roots: Iterable[str], dialect: Dialect) -> LibraryText:
    """The functions of ``modules`` reachable from ``roots`` (every overload of a reached name),
    with the structs, globals and declarations around them, printed in ``dialect``. The modules
    are already specialised for the profile and options (``ir/library.py`` ``library_modules``)."""
    keep = reachable_functions(list(modules), set(roots))
    helpers: set[str] = set()
    sections = []
    for m in modules:
        body, used = _printed_module(m, keep, dialect)
        helpers |= used
        if body:
            sections.append((m.name, body))
    p = Printer(dialect)
    p.used_helpers = helpers
    return LibraryText(tuple(p.helper_text()), tuple(sections))


def _printed_module(m: A.Module, keep: set[str], dialect: Dialect) -> tuple[tuple[str, ...], frozenset[str]]:
    """One module pruned to ``keep`` and printed, with the helpers it used. A frozen (shared
    library) module keeps its text per dialect and kept-function set: every graph of a model,
    and every pass and stage of a GLSL build, prints the same library modules."""
    frozen = is_frozen(m)
    if frozen:
        names = m.__dict__.get("_function_names")
        if names is None:
            names = m.__dict__["_function_names"] = frozenset(f.name for f in module_functions(m.items))
        memo_key = (type(dialect).__name__, frozenset(keep & names))
        memo = m.__dict__.setdefault("_printed", {})
        hit = memo.get(memo_key)
        if hit is not None:
            return hit
    p = Printer(dialect)
    out = (tuple(p.items(prune_items(m.items, keep))), frozenset(p.used_helpers))
    if frozen:
        memo[memo_key] = out
    return out


def target_modules(library: dict[str, A.Module], target: str) -> list[A.Module]:
    """The library modules ``target`` (``urp`` or ``glsl``) prints, in dependency order."""
    skip = NOT_PRINTED[target]
    return [m for name, m in library.items() if name not in skip]


def graph_target_modules(cg, target: str) -> list[A.Module]:
    """``target_modules`` for one graph: the code its lighting toggles switch off removed
    (``graph/toggles.py``: each removed keyword fixed undefined, as the specialisation pass
    fixes a profile's symbols), so the include holds no code no variant can run."""
    mods = target_modules(cg.library, target)
    removed = removed_keywords(cg.graph.lighting.toggles)
    if not removed:
        return mods
    fixed = dict.fromkeys(sorted(removed), False)
    return [specialize_module(m, fixed) for m in mods]


def glsl_uniforms(uniforms: Iterable[tuple[str, str]]) -> list[str]:
    """``uniform`` declarations for (type, name) material properties (``CompiledGraph.uniforms``)."""
    from customlit.emit.glsl import GLSL  # lazy: the GLSL emitter loads only for a GLSL target

    glsl = GLSL()
    return [f"uniform {glsl.type_name(parse_type_name(t))} {name};" for t, name in uniforms]
