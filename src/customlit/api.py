"""The public Python API (re-exported by :mod:`customlit`; reference in docs/api.md).

The CLI is a thin layer over these functions, so a pipeline driving customlit from Python gets
what the command line gets: the same checks, the same files, byte for byte, and every bad input
as one :class:`~customlit.errors.CustomLitError` (graphs, scenes, profile names, options), never a
``KeyError`` or a traceback. Nothing here touches process-wide state (signal handlers, the
console, the working directory); results are frozen dataclasses.

Runs over several graphs compile every graph before writing anything and report the errors of
all of them (up to ``limits.MAX_REPORTED_ERRORS``), so a CI log shows every broken material at
once. Heavy modules (the compiler, lark, moderngl) are imported when a function needs them, so
``import customlit`` stays cheap.
"""

from __future__ import annotations

import hashlib
import os
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Union

from customlit.errors import CustomLitError, CustomLitWarning, SourcePos, did_you_mean
from customlit.limits import MAX_REPORTED_ERRORS

if TYPE_CHECKING:
    from customlit.check_distinct import ProgramCounts
    from customlit.compile.pipeline import CompiledGraph
    from customlit.defs.urp import URPProfile
    from customlit.graph.schema import Graph
    from customlit.manifest import GraphRecord
    from customlit.render.scene import Scene
    from customlit.targets.stripping import SceneProfile
    from customlit.targets.variant_report import LineReport

#: A path as the caller gives it: kept as given (relative stays relative) in every message.
PathLike = Union[str, "os.PathLike[str]"]

TARGETS = ("urp", "glsl", "glsles")
VARIANT_MODES = ("default", "each", "pairwise", "all", "keywords", "scene")
LANGUAGES = ("both", "glsl", "hlsl")
#: Output files that get the version/profile/scene comment line (text files with line comments).
STAMPED_SUFFIXES = (".shader", ".hlsl", ".vert", ".frag", ".cs")


@dataclass(frozen=True)
class Note:
    """Something a run did that the caller should know but that is not wrong (a skipped file)."""

    message: str
    pos: SourcePos | None = None
    file: str | None = None  # a file the note is about, without a position (an output removed)

    def format(self) -> str:
        where = self.pos or self.file
        return f"{where}: note: {self.message}" if where else f"note: {self.message}"


@dataclass(frozen=True)
class OutputFile:
    """One file a build wrote: ``name`` relative to the output folder ('/'-separated), ``path``
    the output folder joined with it as the caller spelled the folder."""

    name: str
    path: str
    sha256: str
    size: int


@dataclass(frozen=True)
class PassVariants:
    """A pass's keyword-variant count: Unity compiles ``variants`` programs per pass (``vertex``
    and ``fragment`` per stage); ``scene_kept`` is how many the scene named ``scene`` (its file
    name) keeps, None without one. A build with several scenes gives one per pass and scene.
    ``lines`` are the pass's keyword lines as Unity reads them (kind, scope, stage, URP's or the
    graph's, their values and the values the scene keeps); ``kept_variants`` every kept keyword
    set (the full product without a scene), None past
    ``targets.variant_report.MAX_LISTED_VARIANTS``."""

    graph: str
    shader: str
    pass_name: str
    variants: int
    vertex: int
    fragment: int
    scene_kept: int | None = None
    scene: str | None = None
    light_mode: str = ""
    pass_type: int = 0  # UnityEngine.Rendering.PassType, as a ShaderVariantCollection names it
    lines: tuple[LineReport, ...] = ()
    kept_variants: tuple[tuple[str, ...], ...] | None = None


@dataclass(frozen=True)
class BuildResult:
    """What :func:`build` wrote and found. ``files`` lists every output, the stripping files of
    ``scenes`` included (not the folder's ``.customlit.manifest.json``, which records every build
    into it); ``notes`` include the leftovers of an earlier build it removed or left."""

    out: str
    profile: str
    target: str
    scenes: tuple[str, ...]
    guid_namespace: str
    graphs: tuple[str, ...]
    files: tuple[OutputFile, ...]
    warnings: tuple[CustomLitWarning, ...]
    variants: tuple[PassVariants, ...]
    notes: tuple[Note, ...] = ()


@dataclass(frozen=True)
class VariantResult:
    """One compiled variant of :func:`check`: a pass, a language and a keyword set. ``stage``
    ('vert', 'frag', 'vert+frag', 'link'), ``message`` and ``position`` (in the graph, where the
    failing line came from it) are set when it failed."""

    graph: str
    pass_name: str
    language: str
    keywords: tuple[str, ...]
    ok: bool
    stage: str | None = None
    message: str | None = None
    position: SourcePos | None = None


@dataclass(frozen=True)
class CheckResult:
    """Every variant :func:`check` compiled, in plan order (graph, pass, variant, language)."""

    profile: str
    mode: str
    languages: tuple[str, ...]
    graphs: tuple[str, ...]
    results: tuple[VariantResult, ...]
    warnings: tuple[CustomLitWarning, ...]
    notes: tuple[Note, ...] = ()
    scene: str | None = None  # the scene's file name (``variants="scene"`` compiles its kept set)
    #: Distinct programs among the variants: how many, compiled now or found in the result cache.
    programs: ProgramCounts | None = None

    @property
    def ok(self) -> bool:
        return all(r.ok for r in self.results)

    @property
    def failures(self) -> tuple[VariantResult, ...]:
        return tuple(r for r in self.results if not r.ok)


def version() -> str:
    """customlit's version (the package's, as installed)."""
    from customlit.release import __version__

    return __version__


# ---- Arguments -----------------------------------------------------------------------------


def _choice(value: str, choices: Iterable[str], what: str) -> str:
    """``value`` if it is one of ``choices``, else the error a bad CLI option would get."""
    choices = tuple(choices)
    if value not in choices:
        hint = did_you_mean(str(value), choices) or f"one of {', '.join(choices)}"
        raise CustomLitError(f"unknown {what} {value!r}", None, hint)
    return value


def _profile(name: str | None) -> URPProfile:
    """The record ``--profile``/``profile=`` names (the default's where None): the one place the
    API parses a profile name; everything it calls takes the record."""
    from customlit.defs.urp import DEFAULT_PROFILE, PROFILES

    return DEFAULT_PROFILE if name is None else PROFILES[_choice(name, PROFILES, "URP profile")]


def _scene_path(scene: PathLike | None) -> str | None:
    return None if scene is None else os.fspath(scene)


class _Errors:
    """The errors of one run, collected so that every graph gets its say (up to the limit)."""

    def __init__(self) -> None:
        self.found: list[CustomLitError] = []
        self.truncated = False

    def add(self, exc: CustomLitError) -> None:
        for e in exc.errors:
            if len(self.found) >= MAX_REPORTED_ERRORS:
                self.truncated = True
                return
            self.found.append(e)

    @property
    def full(self) -> bool:
        return len(self.found) >= MAX_REPORTED_ERRORS

    def raise_if_any(self, warnings: list[CustomLitWarning]) -> None:
        if self.found:
            raise CustomLitError.of(self.found, warnings, self.truncated)


# ---- Graphs ----------------------------------------------------------------------------------


def load(path: PathLike) -> Graph:
    """Read and validate one graph file (a positioned :class:`CustomLitError` if it is bad)."""
    from customlit.graph.loader import load_graph

    path = os.fspath(path)
    if not os.path.exists(path):
        raise CustomLitError("no such graph file", SourcePos(path, 1, 1))
    return load_graph(path)


def graph_files(graphs: Iterable[PathLike] | PathLike, errors: _Errors | None = None) -> list[str]:
    """The files a run reads: each path as given, a folder's ``*.yaml``/``*.yml`` files in name
    order (sub-graph files among them are skipped when compiled). A missing path is an error,
    added to ``errors`` so that the run reports it with the others (raised when not given)."""
    own = errors is None
    errors = _Errors() if errors is None else errors
    if isinstance(graphs, (str, os.PathLike)):
        graphs = [graphs]
    paths: list[str] = []
    for given in map(os.fspath, graphs):
        try:
            if os.path.isdir(given):
                found = sorted(e.name for e in os.scandir(given) if e.name.endswith((".yaml", ".yml")) and e.is_file())
                if not found:
                    raise CustomLitError("the folder holds no .yaml graph files", SourcePos(given, 1, 1))
                paths.extend(os.path.join(given, name) for name in found)
            elif os.path.exists(given):
                paths.append(given)
            else:
                raise CustomLitError("no such graph file", SourcePos(given, 1, 1))
        except OSError as exc:
            errors.add(CustomLitError(f"cannot read the folder: {exc.strerror}", SourcePos(given, 1, 1)))
        except CustomLitError as exc:
            errors.add(exc)
    if own:
        errors.raise_if_any([])
    return list(dict.fromkeys(paths))  # a graph named and also in a named folder builds once


def _compile_all(paths: list[str], profile: URPProfile, werror: bool, errors: _Errors
                 ) -> tuple[list[CompiledGraph], list[CustomLitWarning], list[Note]]:
    """Compile every graph, collecting each one's error; warnings in graph order. A sub-graph
    file is skipped with a note: it builds through the graphs that use it."""
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import graph_from_tree, is_subgraph_tree
    from customlit.graph.yamlpos import load_yaml

    compiled, notes = [], []
    for path in paths:
        if errors.full:
            errors.truncated = True
            break
        try:
            root = load_yaml(path)
            if is_subgraph_tree(root):
                notes.append(Note("skipped: a sub-graph file (it is built through the graphs that use it)",
                                  root.key_pos["subgraph"]))
                continue
            compiled.append(compile_graph(graph_from_tree(root, path), profile))
        except CustomLitError as exc:
            errors.add(exc)
    if notes and not compiled and not errors.found:
        errors.add(CustomLitError("this is a sub-graph file, not a material graph; nothing to build", notes[0].pos,
                                  "use it from a graph's node: {type: SubGraph, graph: path/to/it.yaml}"))
    warnings = [w for cg in compiled for w in cg.warnings]
    if warnings and werror and not errors.found:
        errors.add(CustomLitError(f"{len(warnings)} warning(s) treated as errors (--werror); nothing was written"))
    return compiled, warnings, notes


def _load_scene(scene: str, errors: _Errors):
    """The scene, or None with its error added to the run's."""
    from customlit.render.scene_yaml import load_scene

    try:
        if not os.path.isfile(scene):
            raise CustomLitError("no such scene file", SourcePos(scene, 1, 1))
        return load_scene(scene)
    except CustomLitError as exc:
        errors.add(exc)
        return None


def _scene_features(scene: str | None, profile: URPProfile, errors: _Errors) -> set[str] | None:
    """The URP keywords a scene keeps: what it shows and what its ``player:`` uses."""
    from customlit.targets.player import scene_keywords

    loaded = None if scene is None else _load_scene(scene, errors)
    return None if loaded is None else scene_keywords(loaded, profile)


def _scene_list(scene: Iterable[PathLike] | PathLike | None) -> list[str]:
    if scene is None:
        return []
    if isinstance(scene, (str, os.PathLike)):
        return [os.fspath(scene)]
    return [os.fspath(s) for s in scene]


def _scene_profiles(scenes: list[str], profile: URPProfile, errors: _Errors) -> list[SceneProfile]:
    """Every ``scene`` of a build (each one's error reported), then the check that no two claim
    one platform (render/scene_profiles.py)."""
    from customlit.render.scene_profiles import scene_profiles

    if not all([_load_scene(s, errors) is not None for s in scenes]):
        return []
    try:
        return scene_profiles(scenes, profile)
    except CustomLitError as exc:
        errors.add(exc)
        return []


def _guid_namespace(guid_namespace: str | None, out: str) -> str:
    """``guid_namespace``, else the one the output folder's place implies (targets/unity_meta.py)."""
    from customlit.targets.unity_meta import default_guid_namespace

    if guid_namespace is None:
        return default_guid_namespace(out)
    if not guid_namespace.strip():
        raise CustomLitError("--guid-namespace is empty", SourcePos("<command line>", 1, 1),
                             "name the folder, e.g. --guid-namespace Assets/Shaders/Mobile, or leave the option out")
    return guid_namespace


def pass_variants(cg: CompiledGraph, scene_features: set[str] | None = None,
                  scene: str | None = None) -> list[PassVariants]:
    """Each pass's variant counts for one compiled graph (what ``customlit variants`` prints);
    ``scene`` names the scene ``scene_features`` come from. The counts, lines and kept sets are
    targets/variant_report.py's, the ones the stripping script and the collection keep."""
    from customlit.targets.variant_report import graph_report

    with_scene = scene_features is not None
    return [PassVariants(cg.graph.path, cg.graph.shader, r.pass_name, r.total, r.vertex, r.fragment,
                         r.kept if with_scene else None, scene if with_scene else None, r.light_mode, r.pass_type,
                         r.lines, r.variants)
            for r in graph_report(cg, None if scene_features is None else frozenset(scene_features))]


def _max_variants(limit: int | None) -> int | None:
    """A ``max_variants`` budget: None, or a whole number >= 1 (every pass compiles one variant)."""
    if limit is None:
        return None
    if isinstance(limit, bool) or not isinstance(limit, int) or limit < 1:
        raise CustomLitError(f"max_variants {limit!r} is not a whole number of variants >= 1", None,
                             "every pass compiles at least one variant: give 1 or more, or leave it out")
    return limit


def _loaded_scenes(scenes: list[str], profile: URPProfile) -> list[tuple[Scene, frozenset[str]]]:
    """Each scene (already loaded once without error) with the URP keywords it keeps."""
    from customlit.render.scene_yaml import load_scene
    from customlit.targets.player import scene_keywords

    out = []
    for path in scenes:
        loaded = load_scene(path)
        out.append((loaded, frozenset(scene_keywords(loaded, profile))))
    return out


def _check_scenes(compiled: list[CompiledGraph], scenes: list[tuple[Scene, frozenset[str]]],
                  max_variants: int | None, errors: _Errors) -> None:
    """Refuse each scene that contradicts a graph (at the scene, a note at the graph), and each
    pass over ``max_variants`` after each scene (the full product without one): every graph's
    error collected with the run's others (targets/variant_report.py)."""
    from customlit.targets import variant_report as R

    for cg in compiled:
        for scene, keywords in scenes or [(None, None)]:
            try:
                if scene is not None:
                    R.check_scene_fits(cg, scene, keywords)
                if max_variants is not None:
                    R.check_budget(cg, R.graph_report(cg, keywords), max_variants,
                                   None if scene is None else R.scene_position(scene))
            except CustomLitError as exc:
                errors.add(exc)


# ---- build ------------------------------------------------------------------------------------


def header_stamp(profile: URPProfile, scenes: Iterable[str] = ()) -> str:
    """The comment line every generated text file carries: which customlit, profile and scenes
    made it, so a file found in a project says how to rebuild it (scenes by file name, so the
    output does not depend on where the build ran). Only the stripping script names scenes: a
    ``--scene`` build keeps the shader and include whole, byte for byte those of a build without."""
    names = [os.path.basename(s) for s in scenes]
    where = f", for scene{'s' if len(names) > 1 else ''} {', '.join(names)}" if names else ""
    return f"// Built by customlit {version()} for profile {profile.name}{where}."


def stamp(files: dict[str, str | bytes], line: str, lines: Mapping[str, str] | None = None
          ) -> dict[str, str | bytes]:
    """``files`` with ``line`` (or ``lines[name]``) as the second line of each text output (the
    first stays: the ``.shader``'s 'Generated by' line, the include's title, GLSL's ``#version``)."""
    out: dict[str, str | bytes] = {}
    for name, content in files.items():
        if isinstance(content, str) and name.endswith(STAMPED_SUFFIXES):
            own = (lines or {}).get(name, line)
            first, sep, rest = content.partition("\n")
            content = f"{first}\n{own}\n{rest}" if sep else f"{first}\n{own}\n"
        out[name] = content
    return out


def _check_out(out: str) -> None:
    if os.path.exists(out) and not os.path.isdir(out):
        raise CustomLitError(f"--out {out} is a file, not a folder", SourcePos("<command line>", 1, 1),
                             "name a folder; it is created if missing")


def _write(files: dict[str, bytes], out: str) -> None:
    """Write every file or none; an OS refusal (permissions, a full disk, a file where a folder
    must go) is a :class:`CustomLitError` naming the folder as the caller spelled it."""
    from customlit.files import write_atomically

    try:
        write_atomically(files, out)
    except OSError as exc:
        reason = exc.strerror or exc.__class__.__name__
        raise CustomLitError(f"--out {out}: cannot write the build there: {reason}; nothing was written",
                             SourcePos("<command line>", 1, 1), "name a folder you can write") from None


def encoded(files: dict[str, str | bytes]) -> dict[str, bytes]:
    """The bytes of each output: text as UTF-8, where a file name that is not valid in the
    locale's encoding (read with Python's surrogateescape) gives back the bytes it had, so a build
    writes the same bytes in every locale instead of failing on the name in a header."""
    return {name: c.encode("utf-8", "surrogateescape") if isinstance(c, str) else c for name, c in files.items()}


def _file_entry(out: str, name: str, data: bytes) -> OutputFile:
    return OutputFile(name.replace(os.sep, "/"), os.path.join(out, name), hashlib.sha256(data).hexdigest(), len(data))


def _manifest_records(compiled: list[CompiledGraph], owners: dict[str, set[str]], out: str, target: str
                      ) -> dict[str, GraphRecord]:
    """Each graph's entry in the folder's build manifest: the files it wrote and, URP, its
    textures' importer settings with where the graph names them (customlit/manifest.py)."""
    import customlit.manifest as M

    records = {}
    for cg in compiled:
        rec = M.GraphRecord(sorted(n for n, o in owners.items() if cg.graph.path in o))
        if target == "urp":
            from customlit.targets.unity_meta import shipped_textures

            for t in shipped_textures(cg):
                prop = cg.graph.properties.get(t.property)  # None for a model's data texture
                at = prop.pos if prop else SourcePos(cg.graph.path, 1, 1)
                rec.textures[t.path] = M.texture_record(t.settings, at)
        # A graph's URP and GLSL outputs may share a folder: each target's build has its own record.
        records[M.graph_key(cg.graph.path, out) + ("" if target == "urp" else f" --target {target}")] = rec
    return records


def _write_with_manifest(files: dict[str, bytes], records: dict[str, GraphRecord], out: str,
                         notes: list[Note]) -> None:
    """Write the build and the folder's manifest, then remove what the same graphs' previous build
    wrote and this one does not; a texture another build imported here with other settings is
    refused first. What is removed or left goes into ``notes``."""
    import customlit.manifest as M

    def note(path: str, message: str) -> None:
        notes.append(Note(message, file=path))

    previous = M.load_manifest(out, note)
    M.check_textures(previous, records)
    manifest, stale = M.updated(previous, records, files)
    _write({**files, M.MANIFEST: manifest.text().encode("utf-8")}, out)
    M.remove_stale(out, stale, previous.hashes, note)


def build(graphs: Iterable[PathLike] | PathLike, out: PathLike, *, profile: str | None = None, target: str = "urp",
          scene: Iterable[PathLike] | PathLike | None = None, werror: bool = False,
          guid_namespace: str | None = None, variant_collection: bool = False,
          max_variants: int | None = None) -> BuildResult:
    """Compile ``graphs`` (files or folders) and write their outputs into ``out``: all of them, or
    nothing when any graph, scene or option is bad (every error raised at once). ``scene`` (one or
    several, each for its ``player.platforms``) keeps the shader whole and adds the variant lists
    and stripping script (URP target); ``guid_namespace`` keeps this folder's GUIDs apart from
    other folders' in one Unity project (default: from ``out``'s place). ``variant_collection``
    (with ``scene``, URP) also writes ``CustomLit_<scene>.shadervariants`` and its ``.meta`` per
    scene; ``max_variants`` refuses a pass that keeps more variants than that after each scene.
    A scene that contradicts a graph is an error at the scene, with a note at the graph."""
    from customlit.targets.outputs import build_files
    from customlit.targets.stripping import SCRIPT
    from customlit.targets.variant_report import collection_files

    out = os.fspath(out)
    profile = _profile(profile)
    _choice(target, TARGETS, "target")
    scenes = _scene_list(scene)
    _check_out(out)
    namespace = _guid_namespace(guid_namespace, out)
    max_variants = _max_variants(max_variants)
    errors = _Errors()
    if variant_collection and (not scenes or target != "urp"):
        errors.add(CustomLitError("--variant-collection needs --scene (and --target urp)",
                                  SourcePos("<command line>", 1, 1),
                                  "the collection lists the variants a scene keeps: name one with --scene"))
    paths = graph_files(graphs, errors)
    profiles = _scene_profiles(scenes, profile, errors)
    compiled, warnings, notes = _compile_all(paths, profile, werror, errors)
    if profiles or not scenes:
        _check_scenes(compiled, _loaded_scenes(scenes, profile), max_variants, errors)
    errors.raise_if_any(warnings)
    stripping = profiles if target == "urp" else []
    owners: dict[str, set[str]] = {}
    notes = list(notes)
    try:
        made = build_files(compiled, target, None, namespace, stripping, owners)
        if variant_collection:
            for name, text in collection_files(compiled, stripping, namespace).items():
                made[name] = text
                owners[name] = {cg.graph.path for cg in compiled}
        script = {SCRIPT: header_stamp(profile, [s.file for s in stripping])} if stripping else {}
        files = encoded(stamp(made, header_stamp(profile), script))
        _write_with_manifest(files, _manifest_records(compiled, owners, out, target), out, notes)
    except CustomLitError as exc:
        raise CustomLitError.of([exc], warnings) from None
    counts = []
    if target == "urp":
        for cg in compiled:
            if not stripping:
                counts += pass_variants(cg)
            for s in stripping:
                counts += pass_variants(cg, set(s.keywords), s.file)
    return BuildResult(out, profile.name, target, tuple(scenes), namespace, tuple(cg.graph.path for cg in compiled),
                       tuple(_file_entry(out, name, files[name]) for name in sorted(files)),
                       tuple(warnings), tuple(counts), tuple(notes))


# ---- variants and check --------------------------------------------------------------------


def variants(graphs: Iterable[PathLike] | PathLike, *, profile: str | None = None,
             scene: PathLike | None = None, max_variants: int | None = None) -> tuple[PassVariants, ...]:
    """Each pass's keyword-variant count for every graph, its keyword lines, and what ``scene``
    keeps (per line, the count and the kept variants): what ``customlit variants --json``
    prints. A scene that contradicts a graph, and a pass over ``max_variants``, are errors."""
    profile = _profile(profile)
    scene = _scene_path(scene)
    max_variants = _max_variants(max_variants)
    errors = _Errors()
    paths = graph_files(graphs, errors)
    features = _scene_features(scene, profile, errors)
    compiled, warnings, notes = _compile_all(paths, profile, False, errors)
    if scene is None or features is not None:
        _check_scenes(compiled, _loaded_scenes([scene] if scene else [], profile), max_variants, errors)
    errors.raise_if_any(warnings)
    name = None if scene is None else os.path.basename(scene)
    return tuple(v for cg in compiled for v in pass_variants(cg, features, name))


#: ``progress(graph, done, total)`` after each compiled unit of a graph.
Progress = Callable[[str, int, int], None]


def check(graphs: Iterable[PathLike] | PathLike, *, variants: str = "pairwise", language: str = "both",
          profile: str | None = None, werror: bool = False, jobs: int | None = None,
          progress: Progress | None = None, scene: PathLike | None = None,
          max_variants: int | None = None, scheduler: str | None = None) -> CheckResult:
    """Compile the ``variants`` selection of every graph's passes with glslang (GLSL and HLSL)
    and the GL driver; one :class:`VariantResult` per pass, keyword set and language.
    ``variants="scene"`` compiles exactly the variants ``scene`` keeps; a scene that contradicts
    a graph, and a pass over ``max_variants`` (after the scene), are refused before compiling.
    Each distinct preprocessed program is compiled once and remembered (check_distinct.py), on
    ``jobs`` local threads or on the Dask cluster whose scheduler is at ``scheduler``."""
    from customlit.check_batches import connect
    from customlit.targets.variant_report import check_scene_set

    mode = _choice(variants, VARIANT_MODES, "variant selection")
    languages = ("glsl", "hlsl") if _choice(language, LANGUAGES, "language") == "both" else (language,)
    profile = _profile(profile)
    scene = _scene_path(scene)
    max_variants = _max_variants(max_variants)
    errors = _Errors()
    if mode == "scene" and scene is None:
        errors.add(CustomLitError("--variants scene needs --scene", SourcePos("<command line>", 1, 1),
                                  "name the scene whose kept variants to compile, e.g. --scene scenes/skin.yaml"))
    paths = graph_files(graphs, errors)
    features = _scene_features(scene, profile, errors)
    compiled, warnings, notes = _compile_all(paths, profile, werror, errors)
    keywords = None if features is None else frozenset(features)
    if scene is None or features is not None:
        _check_scenes(compiled, _loaded_scenes([scene] if scene else [], profile), max_variants, errors)
    if mode == "scene" and keywords is not None:
        for cg in compiled:
            try:
                check_scene_set(cg, keywords)
            except CustomLitError as exc:
                errors.add(exc)
    errors.raise_if_any(warnings)
    # One client for every graph, and a bad address refused before anything is compiled.
    client = connect(scheduler) if scheduler is not None else None
    try:
        results, counts = _check_compiled(compiled, mode, languages, jobs, client, progress, keywords)
    finally:
        if client is not None:
            client.close()
    return CheckResult(profile.name, mode, languages, tuple(cg.graph.path for cg in compiled), tuple(results),
                       tuple(warnings), tuple(notes), None if scene is None else os.path.basename(scene), counts)


def _check_compiled(compiled: list[CompiledGraph], mode: str, languages: tuple[str, ...], jobs: int | None,
                    client: object, progress: Progress | None,
                    keywords: frozenset[str] | None) -> tuple[list[VariantResult], ProgramCounts]:
    """Every graph's variants compiled (distinct programs once: check_distinct.py), in plan
    order. Each graph's distinct-program check is begun before the last one is finished, so
    the glslang workers answer one graph while this process generates the next and links the
    last (check_distinct.GraphCheck)."""
    from customlit.check import check_units, planned_units
    from customlit.check_distinct import GraphCheck, ProgramCounts

    results: list[VariantResult] = []
    counts = ProgramCounts()

    def finish(cg: CompiledGraph, distinct: GraphCheck) -> None:
        path = cg.graph.path
        report = None if progress is None else (lambda i, n, path=path: progress(path, i, n))
        done, found = distinct.finish()
        counts.add(found)
        units, failures = check_units(cg, mode, languages, jobs=jobs, progress=report, scene_keywords=keywords,
                                      accepted=lambda _units: done, units=distinct.units)
        failed = {f.unit: f for f in failures}
        for unit in units:
            f = failed.get(unit)
            results.append(VariantResult(path, unit.pass_name, unit.language, tuple(sorted(unit.keywords)), f is None,
                                         f and f.stage, f and f.message, f and f.pos))

    begun: list[tuple[CompiledGraph, GraphCheck]] = []  # at most two: the one finishing, the next
    try:
        for cg in compiled:
            begun.append((cg, GraphCheck(cg, planned_units(cg, mode, languages, keywords), jobs, client).begin()))
            if len(begun) == 2:
                finish(*begun.pop(0))
        while begun:
            finish(*begun.pop(0))
    finally:
        for _cg, distinct in begun:  # a check that stopped on an error: forget their files
            distinct.close()
    return results, counts
