"""The units ``customlit check`` compiles: one per language, pass and keyword set.

The plan is what ``check`` and ``check --execute`` (render/) agree on, so it lives below both: the
renderer that executes the variants must not import the checker that compiles them.
"""

from __future__ import annotations

from dataclasses import dataclass

from customlit.compile.pipeline import CompiledGraph, emitted_passes
from customlit.targets.variant_report import scene_kept_variants
from customlit.targets.variants import graph_keyword_product, is_valid, pass_keyword_lines, select


@dataclass(frozen=True)
class Unit:
    language: str
    pass_name: str
    keywords: frozenset[str]


def plan(cg: CompiledGraph, mode: str, scene_keywords: frozenset[str] | None = None) -> list[Unit]:
    """The units to compile. ``scene``: exactly the variants ``scene_keywords`` keeps
    (targets/variant_report.py, the set the stripping script and the collection keep)."""
    units = []
    for spec in emitted_passes(cg):
        lines = pass_keyword_lines(cg, spec.name)
        if mode == "scene":
            variants = scene_kept_variants(cg, spec.name, scene_keywords or frozenset())
        else:
            variants = graph_keyword_product(cg, spec.name) if mode == "keywords" else select(lines, mode)
        for kws in variants:
            if is_valid(kws):
                for lang in ("glsl", "hlsl"):
                    units.append(Unit(lang, spec.name, kws))
    return units
