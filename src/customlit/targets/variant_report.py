"""What ``customlit variants`` reports, ``check --variants scene`` compiles, ``--max-variants``
limits and ``--variant-collection`` hands to Unity: the kept variants of a scene, per pass.

Everything here is computed from the same keyword lines the shader declares and the stripping
script keeps (:func:`customlit.targets.variants.pass_keyword_lines`,
:func:`customlit.targets.stripping.pass_rules`), so the report, the compile check, the budget and
the ShaderVariantCollection cannot disagree with what ships.

A *kept variant* is one combination of the kept values of every line of a pass: the URP lines
narrowed to what the scene keeps (off values included: Unity draws those where a feature is off)
times every value of the graph's own keyword lines (a material may switch them at any time).
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import product

from customlit.compile.pipeline import emitted_passes
from customlit.defs.urp import PROFILES, KeywordLine, variant_count
from customlit.errors import CustomLitError, SourcePos
from customlit.targets.stripping import _urp_lines
from customlit.targets.unity_meta import file_guid, shader_guid
from customlit.targets.variants import material_lines, pass_keyword_lines

#: Kept variants listed per pass up to this many (the count is always given).
MAX_LISTED_VARIANTS = 4096

#: UnityEngine.Rendering.PassType of each pass's LightMode: Unity's own names map to their pass
#: types, every other SRP LightMode is ScriptableRenderPipeline (13).
PASS_TYPES = {"ShadowCaster": 8, "Meta": 11, "MotionVectors": 12}
SRP_PASS_TYPE = 13


@dataclass(frozen=True)
class LineReport:
    """One keyword line of a pass, as Unity reads it."""

    text: str  # the pragma as the shader writes it
    kind: str  # multi_compile | shader_feature
    scope: str  # global | local
    stage: str  # all | vertex | fragment
    source: str  # urp | graph
    values: tuple[str, ...]  # "_" is the off value
    kept: tuple[str, ...]  # the values the scene keeps (all of them without a scene)

    @property
    def factor(self) -> int:
        return len(self.values)

    @property
    def kept_factor(self) -> int:
        return len(self.kept)


@dataclass(frozen=True)
class PassReport:
    pass_name: str
    light_mode: str
    pass_type: int
    lines: tuple[LineReport, ...]
    total: int  # the full product of the pass
    vertex: int  # the full product the vertex stage sees
    fragment: int
    kept: int  # variants kept by the scene (the total without one)
    variants: tuple[tuple[str, ...], ...] | None  # the kept variants, None past MAX_LISTED_VARIANTS


def pass_type(light_mode: str) -> int:
    """The ``passType`` a ShaderVariantCollection entry of a pass with this LightMode carries."""
    return PASS_TYPES.get(light_mode, SRP_PASS_TYPE)


def _first_directive(line: KeywordLine) -> str:
    """What kind of line an expanding line is: its first expanded pragma, else its own directive."""
    if line.directive == "include_with_pragmas":
        declaring = [e.split()[0] for e in line.expansion
                     if e.split()[0].startswith(("multi_compile", "shader_feature"))]
        return declaring[0] if declaring else "multi_compile"
    if line.directive in ("multi_compile_fog", "multi_compile_instancing", "include_with_pragmas"):
        return "multi_compile"
    return line.directive


def line_text(line: KeywordLine) -> str:
    if line.directive == "include_with_pragmas":
        return f"#include_with_pragmas \"{line.include}\""
    values = [v for v in line.values if not (line.implicit_off and v == "_")]
    if line.directive in ("multi_compile_fog", "multi_compile_instancing"):
        values = []
    return " ".join(["#pragma", line.directive, *values])


def line_report(line: KeywordLine, source: str, kept: tuple[str, ...] | None) -> LineReport:
    directive = _first_directive(line)
    kind = "shader_feature" if directive.startswith("shader_feature") else "multi_compile"
    scope = "local" if "_local" in directive else "global"
    return LineReport(line_text(line), kind, scope, line.stage or "all", source, line.values,
                      line.values if kept is None else kept)


def _narrowed(line: KeywordLine, keywords: frozenset[str]) -> tuple[str, ...]:
    """The values of a URP line a scene keeps: those it turns on, and the off value (a line
    without one keeps its first value when the scene turns none on: Unity always defines one)."""
    kept = tuple(v for v in line.values if v == "_" or v in keywords)
    return kept if kept else line.values[:1]


def pass_report(cg, spec, keywords: frozenset[str] | None) -> PassReport:
    urp = [ln for ln in _urp_lines(cg, spec.name, None) if ln.declares_keywords]
    mat = [ln for ln in material_lines(cg, spec.name) if ln.declares_keywords]
    reports = [line_report(ln, "urp", None if keywords is None else _narrowed(ln, keywords)) for ln in urp]
    reports += [line_report(ln, "graph", None) for ln in mat]
    all_lines = urp + mat
    kept_total = 1
    for r in reports:
        kept_total *= r.kept_factor
    return PassReport(spec.name, spec.light_mode, pass_type(spec.light_mode), tuple(reports),
                      variant_count(all_lines), variant_count(all_lines, "vertex"),
                      variant_count(all_lines, "fragment"), kept_total,
                      kept_variants(reports) if kept_total <= MAX_LISTED_VARIANTS else None)


def kept_variants(reports) -> tuple[tuple[str, ...], ...]:
    """Every kept combination, each as its sorted defined keywords, in sorted order."""
    combos = {tuple(sorted(v for v in combo if v != "_")) for combo in product(*(r.kept for r in reports))}
    return tuple(sorted(combos))


def graph_report(cg, keywords: frozenset[str] | None) -> list[PassReport]:
    return [pass_report(cg, spec, keywords) for spec in emitted_passes(cg)]


def _too_many_to_compile(cg, rep: PassReport) -> CustomLitError:
    return CustomLitError(f"--variants scene: {rep.pass_name} keeps {rep.kept:,} variants (limit "
                          f"{MAX_LISTED_VARIANTS:,})", SourcePos(cg.graph.path, 1, 1),
                          "keep fewer keywords in the scene's player: section, or use --variants pairwise")


def check_scene_set(cg, keywords: frozenset[str]) -> None:
    """Refuse, before anything compiles, a graph whose scene set is too large to compile."""
    for rep in graph_report(cg, keywords):
        if rep.variants is None:
            raise _too_many_to_compile(cg, rep)


def scene_kept_variants(cg, pass_name: str, keywords: frozenset[str]) -> list[frozenset[str]]:
    """``check --variants scene``: exactly the kept variants of one pass (refused when there are
    too many to compile)."""
    spec = next(s for s in emitted_passes(cg) if s.name == pass_name)
    rep = pass_report(cg, spec, keywords)
    if rep.variants is None:
        raise _too_many_to_compile(cg, rep)
    return [frozenset(v) for v in rep.variants]


# ---- the budget ----------------------------------------------------------------------------------

def check_budget(cg, reports: list[PassReport], limit: int, scene_pos: SourcePos | None) -> None:
    """``--max-variants N``: refuse a pass that keeps more than N variants, naming the lines that
    multiply it most (those to strip, or to move into a scene's fewer keywords)."""
    for r in reports:
        if r.kept <= limit:
            continue
        costly = sorted((ln for ln in r.lines if ln.kept_factor > 1), key=lambda ln: -ln.kept_factor)[:4]
        what = "; ".join(f"{ln.text} (x{ln.kept_factor})" for ln in costly)
        after = " under the scene" if scene_pos is not None else ""
        pos = _keyword_pos(cg, costly) or SourcePos(cg.graph.path, 1, 1)
        err = CustomLitError(f"{r.pass_name} keeps {r.kept:,} variants{after}, over --max-variants {limit:,}; "
                             f"the lines that cost most: {what}", pos,
                             "strip keywords (a scene that keeps fewer, a graph keyword removed), "
                             "or raise --max-variants")
        if scene_pos is not None:
            err.notes.append(("the scene whose kept set this counts", scene_pos))
        raise err


def _keyword_pos(cg, costly: list[LineReport]) -> SourcePos | None:
    """The graph keyword among the costliest lines, where the graph declares it."""
    for ln in costly:
        if ln.source == "graph":
            for kw in cg.graph.keywords.values():
                if set(kw.unity_keywords) & set(ln.values):
                    return kw.pos
    return None


# ---- scenes that contradict a graph ---------------------------------------------------------------

#: URP keywords that mean nothing unless one of the others is on, with what URP reads them in.
NEEDS = {
    # Forward+ (each profile's cluster keyword) runs the additional-light loop too.
    "_ADDITIONAL_LIGHT_SHADOWS": (("_ADDITIONAL_LIGHTS", "_ADDITIONAL_LIGHTS_VERTEX",
                                   *sorted({p.cluster_keyword for p in PROFILES.values()})),
                                  "additional-light shadows are read only inside the additional-light loop, "
                                  "which is off"),
    "DIRLIGHTMAP_COMBINED": (("LIGHTMAP_ON", "DYNAMICLIGHTMAP_ON"),
                             "a directional lightmap is read only with a lightmap, and none is on"),
}
MAIN_LIGHT_SHADOWS = ("_MAIN_LIGHT_SHADOWS", "_MAIN_LIGHT_SHADOWS_CASCADE", "_MAIN_LIGHT_SHADOWS_SCREEN")


def check_scene_fits(cg, scene, keywords: frozenset[str]) -> None:
    """Refuse a scene whose kept set contradicts what the graph needs: the error at the scene, a
    note at the graph. Deep scattering reads the main light's shadow map; where the scene keeps no
    main-light shadow variant, a material with it on would ship without its transmittance."""
    forward = pass_keyword_lines(cg, "ForwardLit")
    declared = {v for ln in forward if ln.declares_keywords for v in ln.values}
    kw = cg.graph.keywords.get("_DEEP_SCATTERING")
    if kw is not None and "_DEEP_SCATTERING" in declared and not keywords & set(MAIN_LIGHT_SHADOWS):
        main = scene.main_light
        pos = main.pos if main is not None and main.pos is not None else SourcePos(scene.path, 1, 1)
        what = "its main light casts no shadows" if main is not None else "it has no main (directional) light"
        fix = "give the main light shadows: hard|soft" if main is not None else "add a directional light with shadows"
        err = CustomLitError(f"graph {cg.graph.path} declares _DEEP_SCATTERING, which reads the main light's "
                             f"shadow map, but this scene keeps no main-light shadows: {what}", pos,
                             f"{fix}, or remove _DEEP_SCATTERING from the graph")
        err.notes.append(("_DEEP_SCATTERING is declared here", kw.pos))
        raise err
    for name, (needs, why) in NEEDS.items():
        if name in keywords and name in declared and not keywords & set(needs):
            pos = scene.player.pos or SourcePos(scene.path, 1, 1)
            err = CustomLitError(f"this scene keeps {name} but none of {', '.join(needs)}: {why}", pos,
                                 f"keep one of {', '.join(needs)} too, or drop {name} from player.keywords")
            err.notes.append((f"graph {cg.graph.path} ({cg.graph.lighting.model}) declares {name} in ForwardLit",
                              cg.graph.lighting.pos))
            raise err


# ---- the ShaderVariantCollection -----------------------------------------------------------------

SVC_FILE_ID = 20000000


def collection_variants(reports: list[PassReport]) -> list[tuple[int, str]]:
    """(passType, keywords) of every kept variant, deduplicated (passes that share a pass type
    share entries) and sorted: Unity looks a variant up by pass type and keyword set."""
    out: set[tuple[int, str]] = set()
    for r in reports:
        if r.variants is None:
            raise CustomLitError(f"--variant-collection: {r.pass_name} keeps {r.kept:,} variants, too many to list "
                                 f"(limit {MAX_LISTED_VARIANTS:,})", SourcePos("<command line>", 1, 1),
                                 "use --scene with a scene that keeps fewer keywords")
        out |= {(r.pass_type, " ".join(v)) for v in r.variants}
    return sorted(out)


def shader_variant_collection(name: str, shaders: list[tuple[str, list[tuple[int, str]]]]) -> str:
    """A ``.shadervariants`` asset in Unity's serialized YAML: ``shaders`` is (shader GUID, its
    (passType, keywords) entries), sorted by GUID as Unity's own serialization orders its map."""
    lines = ["%YAML 1.1", "%TAG !u! tag:unity3d.com,2011:", f"--- !u!200 &{SVC_FILE_ID}", "ShaderVariantCollection:",
             "  m_ObjectHideFlags: 0", "  m_CorrespondingSourceObject: {fileID: 0}", "  m_PrefabInstance: {fileID: 0}",
             "  m_PrefabAsset: {fileID: 0}", f"  m_Name: {name}", "  m_Shaders:"]
    for guid, variants in sorted(shaders):
        lines += [f"  - first: {{fileID: 4800000, guid: {guid}, type: 3}}", "    second:", "      variants:"]
        for ptype, keywords in variants:
            lines += [f"      - keywords: {keywords}", f"        passType: {ptype}"]
    return "\n".join(lines) + "\n"


def collection_meta(rel_path: str, namespace: str) -> str:
    return "\n".join(["fileFormatVersion: 2", f"guid: {file_guid(rel_path, namespace)}", "NativeFormatImporter:",
                      "  externalObjects: {}", f"  mainObjectFileID: {SVC_FILE_ID}", "  userData: ",
                      "  assetBundleName: ", "  assetBundleVariant: "]) + "\n"


def collection_files(compiled, scenes, namespace: str) -> dict[str, str]:
    """One ``<Scene>.shadervariants`` per ``--scene`` (with its ``.meta``): the kept variants of
    every shader this build wrote, for ``ShaderVariantCollection.WarmUp`` and a studio's own
    stripping step."""
    files: dict[str, str] = {}
    named: dict[str, object] = {}
    for s in scenes:
        stem = s.file.rsplit(".", 1)[0]
        other = named.setdefault(stem, s)
        if other is not s:  # one collection per scene name: the second would replace the first
            err = CustomLitError(f"--variant-collection: two scenes are named '{stem}' "
                                 f"(CustomLit_{stem}.shadervariants)", s.pos, "rename one of the scene files")
            err.notes.append((f"the other '{stem}' scene", other.pos))
            raise err
        shaders = [(shader_guid(cg.graph.shader, namespace),
                    collection_variants(graph_report(cg, s.keywords))) for cg in compiled]
        name = f"CustomLit_{stem}.shadervariants"
        files[name] = shader_variant_collection(f"CustomLit_{stem}", shaders)
        files[name + ".meta"] = collection_meta(name, namespace)
    return files


# ---- what the commands call ----------------------------------------------------------------------

def scene_position(scene) -> SourcePos:
    return scene.player.pos or SourcePos(scene.path, 1, 1)
