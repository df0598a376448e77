"""Build-time variant stripping for ``build --scene``: the shader source stays whole, and Unity
strips while it builds the player.

Rewriting the ``.shader`` with only one scene's keyword values made a shader that could not
coexist with the full one (same name, different variants) and that could not be instanced. So a
``--scene`` build writes the full shader and, from the same keyword data ``variants`` counts
with (:func:`customlit.targets.variants.pass_keyword_lines`):

* ``<Graph>.variants.json``: per scene and pass, the URP keywords the pass declares, those the
  scene keeps, and the kept pipeline keyword sets;
* ``Editor/CustomLitStripping.cs``: an ``IPreprocessShaders`` that, in a player build, removes the
  variants of the shaders this build wrote that enable a URP keyword the scene for the build's
  target platform does not keep. Material keywords (the graph's own) are never stripped: a
  material may turn them on. A variant without a kept keyword (its off value) is kept: Unity
  draws it where the feature is off. Shaders other builds wrote are left alone, and so is every
  variant on a platform no scene names.

Several ``--scene``s in one build each name their platforms (a scene's ``player.platforms``,
``targets/player.py``); one scene may name none (every other platform). So one build folder holds
one shader and ships it stripped for Quest and whole, or differently stripped, for desktop. Each
folder's script class is named after the folder's GUID namespace, so two folders' scripts compile
side by side.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from itertools import product

from customlit.compile.pipeline import emitted_passes
from customlit.defs.urp import KeywordLine, variant_count
from customlit.errors import SourcePos
from customlit.targets.templates import environment
from customlit.targets.unity_meta import folder_meta, script_meta, text_meta
from customlit.targets.variants import material_lines, pass_keyword_lines

SCRIPT = "Editor/CustomLitStripping.cs"
#: Kept pipeline keyword sets listed in the variant JSON up to this many per pass (the count is
#: always there).
MAX_LISTED_SETS = 4096


@dataclass(frozen=True)
class SceneProfile:
    """One ``--scene`` of a build: which platforms it is for and which URP keywords it keeps."""

    file: str  # the scene's file name, as the outputs name it (no folder: the same on every machine)
    platforms: tuple[str, ...]  # () is every platform no other scene names
    keywords: frozenset[str]
    pos: SourcePos


@dataclass(frozen=True)
class PassRule:
    """What stripping does to one pass of one shader for one scene."""

    pass_name: str
    declared: tuple[str, ...]  # URP keywords the pass declares, sorted
    kept: tuple[str, ...]  # those the scene keeps, sorted
    kept_lines: tuple[KeywordLine, ...]  # the pass's URP lines narrowed to the kept values
    total: int  # variants of the whole pass (URP and material lines)
    kept_total: int


def _urp_lines(cg, pass_name: str, keywords: set[str] | frozenset[str] | None) -> list[KeywordLine]:
    """The pass's URP lines (narrowed to ``keywords``), without the graph's own."""
    lines = pass_keyword_lines(cg, pass_name, None if keywords is None else set(keywords))
    return lines[:len(lines) - len(material_lines(cg, pass_name))]


def _values(lines) -> set[str]:
    return {v for ln in lines if ln.declares_keywords for v in ln.values if v != "_"}


def pass_rules(cg, scene: SceneProfile) -> list[PassRule]:
    rules = []
    for spec in emitted_passes(cg):
        full = _urp_lines(cg, spec.name, None)
        kept = _urp_lines(cg, spec.name, scene.keywords)
        mat = material_lines(cg, spec.name)
        rules.append(PassRule(spec.name, tuple(sorted(_values(full))), tuple(sorted(_values(kept))), tuple(kept),
                              variant_count(full + mat), variant_count(kept + mat)))
    return rules


def _kept_sets(lines: tuple[KeywordLine, ...]) -> list[list[str]] | None:
    choices = [ln.values for ln in lines if ln.declares_keywords]
    if variant_count(list(lines)) > MAX_LISTED_SETS:
        return None
    return sorted(sorted(v for v in combo if v != "_") for combo in product(*choices))


def variants_json(cg, shader_file: str, scenes: list[SceneProfile]) -> str:
    """``<Graph>.variants.json``: per scene and pass, what the stripping script keeps."""
    doc = {
        "generator": "customlit",
        "shader": cg.graph.shader,
        "file": shader_file,
        "profile": cg.profile.name,
        "scenes": [{
            "scene": s.file,
            "platforms": list(s.platforms),  # []: every platform no other scene names
            "keywords": sorted(s.keywords),
            "passes": {r.pass_name: {
                "variants": r.kept_total,
                "of": r.total,
                "declared": list(r.declared),
                "kept": list(r.kept),
                "stripped": [k for k in r.declared if k not in r.kept],
                "kept_pipeline_sets": _kept_sets(r.kept_lines),
            } for r in pass_rules(cg, s)},
        } for s in scenes],
    }
    return json.dumps(doc, indent=1, sort_keys=False) + "\n"


def class_name(namespace: str) -> str:
    """A C# class name unique to the build folder (its GUID namespace)."""
    return "CustomLitStripping_" + hashlib.md5(f"customlit:{namespace}".encode()).hexdigest()[:12]


def _cs(text: str) -> str:
    """A C# string literal."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def script_rules(compiled, scenes: list[SceneProfile]) -> list[tuple[str, str, str, str, str, str]]:
    """The script's table: (scene, platforms, shader, pass, declared, kept), space/comma lists, in
    scene order, then shader path, then pass order."""
    return [(s.file, ",".join(s.platforms), cg.graph.shader, r.pass_name, " ".join(r.declared), " ".join(r.kept))
            for s in scenes for cg in sorted(compiled, key=lambda c: c.graph.shader) for r in pass_rules(cg, s)]


def stripping_script(compiled, scenes: list[SceneProfile], namespace: str) -> str:
    rows = [", ".join(_cs(cell) for cell in row) for row in script_rules(compiled, scenes)]
    return environment().get_template("unity/CustomLitStripping.cs.j2").render(
        class_name=class_name(namespace), rows=rows, scenes=", ".join(s.file for s in scenes),
        shaders=sorted({cg.graph.shader for cg in compiled}))


def stripping_files(compiled, scenes: list[SceneProfile], namespace: str) -> dict[str, str]:
    """The variant lists, the stripping script and their ``.meta`` files."""
    files: dict[str, str] = {}
    for cg in compiled:
        name = f"{cg.graph.name}.variants.json"
        files[name] = variants_json(cg, f"{cg.graph.name}.shader", scenes)
        files[name + ".meta"] = text_meta(name, namespace)
    files[SCRIPT] = stripping_script(compiled, scenes, namespace)
    files[SCRIPT + ".meta"] = script_meta(SCRIPT, namespace)
    files["Editor.meta"] = folder_meta("Editor", namespace)
    return files
