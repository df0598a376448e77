"""The ``customlit`` command: build, check, variants, schema, preview, watch, probe, lut, cache and bench.

``build``, ``check`` and ``variants`` are thin layers over the public API (:mod:`customlit.api`):
this module parses options, prints results (text, ``--json``, ``--junit``) and maps outcomes to
the exit codes below. Bad input (graphs, scenes, options) is a :class:`CustomLitError`: its
``file:line:col: error:`` lines on stderr, nothing written. :func:`main` runs in-process (tests,
hosts) without touching process-wide state; :func:`entry`, the console script, adds what only a
process of its own may do: signal handlers, a closed pipe, the interpreter's exit.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from collections.abc import Sequence
from typing import TYPE_CHECKING

from customlit.errors import CustomLitError, CustomLitWarning, SourcePos

if TYPE_CHECKING:
    from customlit.api import BuildResult, CheckResult, Note, PassVariants, VariantResult
from customlit.files import check_output_names  # noqa: F401  (re-exported: tests and tools import it here)


def __getattr__(name: str):
    """``build_files`` and ``check_unique_shader_paths`` moved to targets/outputs.py; still
    importable from here, without importing the compiler with this module (``customlit --version``
    and the cold start stay cheap)."""
    if name in ("build_files", "check_unique_shader_paths"):
        from customlit.targets import outputs

        return getattr(outputs, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

#: Exit codes (README's *Exit codes*, docs/api.md). Bad input keeps the 2 customlit always used;
#: usage errors take sysexits.h's EX_USAGE so a CI script can tell a typo in its own command line
#: from a broken graph, and internal errors EX_SOFTWARE.
EXIT_OK = 0
EXIT_CHECK_FAILED = 1
EXIT_BAD_INPUT = 2
EXIT_USAGE = 64
EXIT_INTERNAL = 70
EXIT_INTERRUPTED = 130  # 128 + SIGINT, as a shell reports a Ctrl-C'd command
EXIT_BROKEN_PIPE = 141  # 128 + SIGPIPE, as a shell reports a command whose reader went away

#: How much ``build`` and ``check`` print: -q errors only, default a summary, -v every file/variant.
QUIET, NORMAL, VERBOSE = 0, 1, 2


def _verbosity(args: argparse.Namespace) -> int:
    return QUIET if getattr(args, "quiet", False) else VERBOSE if getattr(args, "verbose", False) else NORMAL


def _print_diagnostics(args: argparse.Namespace, warnings: Sequence[CustomLitWarning],
                       notes: Sequence[Note] = ()) -> None:
    """Warnings and notes on stderr, unless -q."""
    if _verbosity(args) == QUIET:
        return
    for w in warnings:
        print(w.format(), file=sys.stderr)
    for n in notes:
        print(n.format(), file=sys.stderr)


def _position(pos: SourcePos | None) -> dict:
    return {"file": pos.file, "line": pos.line, "col": pos.col} if pos else {"file": None, "line": None, "col": None}


def _diagnostic_json(d: CustomLitError | CustomLitWarning) -> dict:
    """A warning or error as JSON: position, message, hint (docs/schemas/*.json)."""
    return {**_position(d.pos), "message": d.message, "hint": d.hint}


def _print_json(doc: dict) -> None:
    sys.stdout.write(json.dumps(doc, indent=1, sort_keys=False) + "\n")


def _failed_json(kind: str, args: argparse.Namespace, exc: CustomLitError) -> dict:
    """The document ``--json`` prints when the run refused its input (exit 2)."""
    from customlit.release import __version__

    return {"schema": f"customlit-{kind}/1", "version": __version__, "ok": False,
            "errors": [_diagnostic_json(e) for e in exc.errors], "errors_truncated": exc.truncated,
            "warnings": [_diagnostic_json(w) for w in exc.warnings]}


def _report_error(args: argparse.Namespace, kind: str, exc: CustomLitError) -> int:
    if getattr(args, "json", False):
        _print_json(_failed_json(kind, args, exc))
    if _verbosity(args) != QUIET:
        for w in exc.warnings:
            print(w.format(), file=sys.stderr)
    print(exc.format(), file=sys.stderr)
    return EXIT_BAD_INPUT


def cmd_build(args: argparse.Namespace) -> int:
    import customlit

    t0 = time.perf_counter()
    try:
        result = customlit.build(args.graphs, args.out, profile=args.profile, target=args.target, scene=args.scene,
                                 werror=args.werror, guid_namespace=args.guid_namespace,
                                 variant_collection=args.variant_collection, max_variants=args.max_variants)
    except CustomLitError as exc:
        return _report_error(args, "build", exc)
    dt = time.perf_counter() - t0
    _print_diagnostics(args, result.warnings, result.notes)
    if args.json:
        _print_json(build_json(result))
        return EXIT_OK
    level = _verbosity(args)
    if level >= NORMAL:
        print(f"built {len(result.graphs)} graph(s) into {result.out}: {len(result.files)} files in {dt:.2f} s")
    if level >= VERBOSE:
        for f in result.files:
            print(f"  {f.path}  {f.sha256[:16]}  {f.size:,} bytes")
    return EXIT_OK


def build_json(result: BuildResult) -> dict:
    """``build --json``: the manifest (docs/schemas/build.schema.json)."""
    from customlit.release import __version__

    return {"schema": "customlit-build/1", "version": __version__, "ok": True, "out": result.out,
            "profile": result.profile, "target": result.target, "scenes": list(result.scenes),
            "guid_namespace": result.guid_namespace, "graphs": list(result.graphs),
            "files": [{"name": f.name, "path": f.path, "sha256": f.sha256, "size": f.size} for f in result.files],
            "variants": [_variants_json(v) for v in result.variants],
            "warnings": [_diagnostic_json(w) for w in result.warnings],
            "notes": [_note_json(n) for n in result.notes], "errors": []}


def _note_json(n: Note) -> dict:
    return {**_position(n.pos), "message": n.message} if n.pos or not n.file else \
        {"file": n.file, "line": None, "col": None, "message": n.message}


def _variants_json(v: PassVariants) -> dict:
    return {"graph": v.graph, "shader": v.shader, "pass": v.pass_name, "variants": v.variants, "vertex": v.vertex,
            "fragment": v.fragment, "scene_kept": v.scene_kept, "scene": v.scene}


def _variant_line(r: VariantResult) -> str:
    kws = " ".join(r.keywords) or "default"
    where = f"{r.position}: error" if r.position is not None else r.graph
    return f"{where}: {r.language} {r.pass_name} {r.stage} [{kws}]: {r.message}"


def cmd_check(args: argparse.Namespace) -> int:
    import customlit

    interactive = sys.stderr.isatty() and _verbosity(args) != QUIET and not args.json

    def progress(path: str, i: int, n: int) -> None:
        print(f"\r{path}: {i}/{n} variants", end="\n" if i == n else "", file=sys.stderr, flush=True)

    try:
        result = customlit.check(args.graphs, variants=args.variants, language=args.language, profile=args.profile,
                                 werror=args.werror, progress=progress if interactive else None, scene=args.scene,
                                 max_variants=args.max_variants, jobs=args.jobs, scheduler=args.scheduler)
    except CustomLitError as exc:
        if args.junit:
            _write_junit(args.junit, None, exc)
        return _report_error(args, "check", exc)
    _print_diagnostics(args, result.warnings, result.notes)
    if args.junit:
        _write_junit(args.junit, result, None)
    code = EXIT_OK if result.ok else EXIT_CHECK_FAILED
    if args.json:
        _print_json(check_json(result))
        return code
    level = _verbosity(args)
    for r in result.results:
        if not r.ok:
            print(_variant_line(r), file=sys.stdout if level != QUIET else sys.stderr)
        elif level >= VERBOSE:
            print(f"{r.graph}: ok: {r.language} {r.pass_name} [{' '.join(r.keywords) or 'default'}]")
    if level >= NORMAL:
        if result.programs is not None and result.programs.variants:
            p = result.programs
            print(f"{p.distinct} distinct programs for {p.variants} variants: {p.compiled} compiled, "
                  f"{p.cached} from the cache")
            if p.without_library and level >= VERBOSE:
                print("note: glslang's shared library could not be loaded; every program was compiled by "
                      "glslangValidator, one process per compile")
        print(f"{len(result.results)} variants compiled, {len(result.failures)} failed")
    if args.execute:
        try:
            differ = _execute(args)
        except CustomLitError as exc:
            return _report_error(args, "check", exc)
        code = EXIT_CHECK_FAILED if differ else code
    return code


def _execute(args: argparse.Namespace) -> int:
    """``check --execute``: render each checked ForwardLit variant under ``--scene`` from the GLSL
    programs and from the shipped HLSL passes (render/execute.py); how many differ."""
    from customlit.api import _compile_all, _Errors, _profile, graph_files
    from customlit.render.execute import execute_report

    errors = _Errors()
    compiled, _warnings, _notes = _compile_all(graph_files(args.graphs, errors), _profile(args.profile), False, errors)
    errors.raise_if_any([])
    if getattr(args, "precision", "float") == "half":
        from customlit.render.half_execute import half_report

        differ = half_report(compiled, args.scene, args.variants, tuple(args.size))
        print(f"{differ} variants turn NaN or Inf in half")
        return differ
    differ = execute_report(compiled, args)
    print(f"{differ} executed variants differ")
    return differ


def check_json(result: CheckResult) -> dict:
    """``check --json``: every variant and its result (docs/schemas/check.schema.json)."""
    from customlit.release import __version__

    return {"schema": "customlit-check/1", "version": __version__, "ok": result.ok, "profile": result.profile,
            "variants_mode": result.mode, "scene": result.scene, "languages": list(result.languages),
            "graphs": list(result.graphs),
            "total": len(result.results), "failed": len(result.failures),
            "results": [{"graph": r.graph, "pass": r.pass_name, "language": r.language, "keywords": list(r.keywords),
                         "result": "pass" if r.ok else "fail", "ok": r.ok, "stage": r.stage, "message": r.message,
                         **_position(r.position)} for r in result.results],
            "warnings": [_diagnostic_json(w) for w in result.warnings],
            "notes": [_note_json(n) for n in result.notes], "errors": []}


def _write_junit(path: str, result: CheckResult | None, error: CustomLitError | None) -> None:
    """Write ``--junit FILE`` (whole or not at all); an unwritable FILE is bad input."""
    from customlit.files import write_file_atomically
    from customlit.junit import junit_xml

    try:
        write_file_atomically(path, junit_xml(result, error))
    except OSError as exc:
        raise CustomLitError(f"--junit {path}: cannot write it: {exc.strerror or exc.__class__.__name__}",
                             SourcePos("<command line>", 1, 1), "name a file in a folder you can write") from None


def cmd_variants(args: argparse.Namespace) -> int:
    import customlit

    try:
        counts = customlit.variants(args.graphs, profile=args.profile, scene=args.scene, max_variants=args.max_variants)
    except CustomLitError as exc:
        return _report_error(args, "variants", exc)
    if args.json:
        _print_json(variants_json(counts, args.profile, args.scene))
        return EXIT_OK
    scene_given = args.scene is not None
    for graph, passes in _by_graph(counts):
        print(f"{graph} ({passes[0].shader}, profile {args.profile})")
        for v in passes:
            print("\n".join(_pass_text(v, scene_given, args.lines or scene_given)))
    return EXIT_OK


def _by_graph(counts: Sequence[PassVariants]) -> list[tuple[str, list[PassVariants]]]:
    groups: dict[str, list[PassVariants]] = {}
    for v in counts:
        groups.setdefault(v.graph, []).append(v)
    return list(groups.items())


def _pass_text(v: PassVariants, scene_given: bool, list_lines: bool) -> list[str]:
    """What ``customlit variants`` prints for one pass: the counts, then (``--lines``, on with
    ``--scene``) each keyword line and, with a scene, what it keeps and the kept variants."""
    text = f"  {v.pass_name:<13} {v.variants:>12,} variants (vertex {v.vertex}, fragment {v.fragment})"
    if v.scene_kept is not None:
        text += f"; scene keeps {v.scene_kept:,} of {v.variants:,}"
    out = [text]
    if not list_lines:
        return out
    for ln in v.lines:
        kept = f"  keeps {' '.join(ln.kept)}" if scene_given and ln.kept != ln.values else ""
        out.append(f"      {ln.kind:<14} {ln.scope:<6} {ln.stage:<8} {ln.source:<5} x{ln.factor:<2} {ln.text}{kept}")
    if scene_given:
        if v.kept_variants is None:
            out.append(f"      kept variants: {v.scene_kept:,} (too many to list)")
        else:
            out += [f"      kept: {' '.join(k) or '(no keyword)'}" for k in v.kept_variants]
    return out


def variants_json(counts: Sequence[PassVariants], profile: str, scene: str | None) -> dict:
    """``variants --json``: per graph and pass, every keyword line, the full product, the kept
    count and the kept variants (docs/schemas/variants.schema.json)."""
    from customlit.release import __version__

    graphs = []
    for graph, passes in _by_graph(counts):
        graphs.append({"graph": graph, "shader": passes[0].shader, "profile": profile, "scene": scene, "passes": [{
            "pass": v.pass_name, "light_mode": v.light_mode, "pass_type": v.pass_type, "variants": v.variants,
            "vertex_variants": v.vertex, "fragment_variants": v.fragment,
            "kept": v.variants if v.scene_kept is None else v.scene_kept,
            "lines": [{"pragma": ln.text, "kind": ln.kind, "scope": ln.scope, "stage": ln.stage, "source": ln.source,
                       "values": list(ln.values), "kept": list(ln.kept)} for ln in v.lines],
            "kept_variants": None if v.kept_variants is None else [list(k) for k in v.kept_variants],
        } for v in passes]})
    return {"schema": "customlit-variants/1", "version": __version__, "ok": True, "generator": "customlit",
            "graphs": graphs, "errors": []}


def cmd_schema(args) -> int:
    from customlit.defs.models import MODELS
    from customlit.defs.nodes import BUILTINS, NODES

    if args.json:  # the JSON Schema editors validate graphs with (graph/json_schema.py)
        from customlit.graph.json_schema import json_schema_text

        sys.stdout.write(json_schema_text())
        return 0

    print("Lighting models:")
    for m in MODELS.values():
        print(f"  {m.name}: {m.doc}")
        for p in m.ports:
            print(f"    {p.name}: {p.type} = {p.default}  ({p.doc})")
        for p in m.vertex_ports:
            print(f"    {p.name}: {p.type} = {p.default}  (vertex stage: {p.doc})")
        for o in m.options:
            default = "+".join(o.default) if isinstance(o.default, tuple) else o.default
            print(f"    option {o.name}: {' | '.join(o.values)} (default {default}) {o.doc}")
        if m.name == "custom":  # the graph's functions and what they see (ir/custom_model.py)
            from customlit.ir.custom_model import describe

            print(describe())
    print("\nNodes:")
    for n in NODES.values():
        ins = ", ".join(f"{p.name}: {p.type}" + ("" if p.default is None else f" = {p.default}") for p in n.inputs)
        outs = ", ".join(f"{o.name}: {o.type}" for o in n.outputs)
        params = ", ".join(p.name for p in n.params)
        print(f"  {n.name}({ins}) -> {outs}" + (f"  [params: {params}]" if params else ""))
        print(f"      {n.doc}")
    print("\nBuiltin names usable in any expression:")
    for name, (ty, _expr, doc) in BUILTINS.items():
        print(f"  {name}: {ty}  {doc}")
    return 0


def cmd_preview(args) -> int:
    from customlit.render.preview_cli import preview_command

    return preview_command(args)


def cmd_watch(args) -> int:
    from customlit.render.preview_cli import watch_command

    return watch_command(args)


def cmd_serve(args) -> int:
    import importlib.util

    missing = [m for m in ("starlette", "uvicorn", "watchfiles", "websockets") if importlib.util.find_spec(m) is None]
    if missing:
        raise CustomLitError(f"serve needs the [serve] extra ({', '.join(missing)} missing)",
                             SourcePos("<command line>", 1, 1), "pip install 'customlit[serve]'")
    from customlit.serve.run import serve

    host = args.host or "127.0.0.1"
    return serve(args.graphs, args.scene, host, args.port, args.open, (args.host,) if args.host else ())


def cmd_probe(args) -> int:
    from customlit.render.probe import probe_command

    return probe_command(args)


#: Largest preview side, in pixels: a float32 RGBA target of 16384^2 is 4 GiB.
MAX_IMAGE_SIDE = 16384


def _whole_number(text: str, unit: str) -> int:
    """An option's whole number, or the argparse error naming what it counts."""
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a whole number of {unit}") from None


def _image_side(text: str) -> int:
    """An image width or height for ``--size``: a whole number of pixels in [1, MAX_IMAGE_SIDE]."""
    value = _whole_number(text, "pixels")
    if not 1 <= value <= MAX_IMAGE_SIDE:
        raise argparse.ArgumentTypeError(f"{value} is outside 1..{MAX_IMAGE_SIDE} pixels")
    return value


def _seconds(text: str) -> float:
    """A ``--time``: finite, non-negative seconds (URP's ``_Time.y`` counts up from 0)."""
    import math

    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number of seconds") from None
    if not math.isfinite(value) or value < 0.0:
        raise argparse.ArgumentTypeError(f"{text} must be a finite number of seconds >= 0")
    return value


def _variant_budget(text: str) -> int:
    """A ``--max-variants``: a whole number of variants >= 1 (every pass compiles at least one)."""
    value = _whole_number(text, "variants")
    if value < 1:
        raise argparse.ArgumentTypeError(f"{value} must be at least 1 (every pass compiles one variant)")
    return value


def _jobs(text: str) -> int:
    """A ``--jobs``: a whole number of local compile threads, 1 to 256."""
    value = _whole_number(text, "jobs")
    if not 1 <= value <= 256:
        raise argparse.ArgumentTypeError(f"{value} is outside 1..256 jobs")
    return value


def cmd_cache(args: argparse.Namespace) -> int:
    """``customlit cache info|clear``: where the compiler cache is, what it holds, its cap."""
    from customlit.lang import diskcache

    folder = diskcache.cache_dir()
    if folder is None:
        print("compiler cache: off (CUSTOMLIT_CACHE_DIR is empty)")
        return EXIT_OK
    exists = os.path.isdir(folder)
    if args.action == "clear":
        n, size = diskcache.clear(folder) if exists else (0, 0)
        print(f"cleared {n} entries ({size / 1e6:.1f} MB) from {folder}")
        return EXIT_OK
    found = diskcache.entries(folder) if exists else []
    size = sum(s for _m, s, _p in found)
    print(f"location: {folder}{'' if exists else ' (not created yet)'}")
    print(f"entries:  {len(found)}")
    print(f"size:     {size / 1e6:.1f} MB")
    print(f"cap:      {diskcache.cap_bytes() / 1e6:.1f} MB (CUSTOMLIT_CACHE_MAX_MB; default "
          f"{diskcache.DEFAULT_CAP_MB}), least recently used entries pruned first")
    setting = os.environ.get("CUSTOMLIT_CACHE_MAX_MB", "").strip()
    if setting and not diskcache.valid_cap(setting):
        print(f"note: CUSTOMLIT_CACHE_MAX_MB={setting!r} is not a number of megabytes >= 0: the default applies",
              file=sys.stderr)
    return EXIT_OK


def cmd_bench(args) -> int:
    from customlit.bench.command import bench_command

    return bench_command(args)


def cmd_lut(args) -> int:
    from customlit.models.skin.lut import lut_command

    return lut_command(args)


SET_HELP = ("a material property for this run: a number, R,G,B[,A], on|off (a toggle, with its keyword), "
            "an enum entry, or an image file (a texture)")


class _Parser(argparse.ArgumentParser):
    """argparse that returns usage errors to :func:`main` instead of exiting the process."""

    def error(self, message: str):
        self.print_usage(sys.stderr)
        raise _UsageError(f"{self.prog}: error: {message}")

    def exit(self, status: int = 0, message: str | None = None):
        if message:
            print(message, end="", file=sys.stderr)
        raise _ParserExit(status)


class _UsageError(Exception):
    """A command line argparse refused (exit EXIT_USAGE)."""


class _ParserExit(Exception):
    """``--help`` or ``--version`` printed what was asked: stop with this status."""

    def __init__(self, status: int):
        super().__init__(status)
        self.status = status


def _output_options() -> argparse.ArgumentParser:
    """-q/-v and --json, shared by build and check."""
    common = argparse.ArgumentParser(add_help=False)
    level = common.add_mutually_exclusive_group()
    level.add_argument("-q", "--quiet", action="store_true", help="print errors only")
    level.add_argument("-v", "--verbose", action="store_true", help="also list every file (build) or variant (check)")
    common.add_argument("--json", action="store_true",
                        help="print the result as one JSON document on stdout (docs/schemas/)")
    return common


def parser() -> argparse.ArgumentParser:
    # The URP versions are the profile records' names, read when the parser is made.
    from customlit.api import LANGUAGES, TARGETS, VARIANT_MODES
    from customlit.defs.urp import DEFAULT_PROFILE, PROFILES
    from customlit.release import __version__

    profiles = list(PROFILES)
    ap = _Parser(prog="customlit", description=__doc__.splitlines()[0])
    ap.add_argument("--version", action="version", version=f"customlit {__version__}")
    sub = ap.add_subparsers(dest="command", required=True, parser_class=_Parser)
    output = _output_options()

    b = sub.add_parser("build", parents=[output],
                       help="compile graphs to a URP .shader + lighting include (or GLSL)")
    b.add_argument("graphs", nargs="+", metavar="GRAPH", help="graph files, or folders of them")
    b.add_argument("--out", required=True, metavar="DIR")
    b.add_argument("--profile", choices=profiles, default=DEFAULT_PROFILE.name)
    b.add_argument("--target", choices=TARGETS, default="urp")
    b.add_argument("--scene", action="append", metavar="SCENE",
                   help="write the variant list and Editor/CustomLitStripping.cs that keep only the variants "
                        "this scene uses, on its player.platforms (repeatable: one scene per platform set)")
    b.add_argument("--variant-collection", action="store_true",
                   help="with --scene: also write CustomLit_<scene>.shadervariants, a Unity ShaderVariantCollection "
                        "of the kept variants per pass (for WarmUp and a studio's own stripping)")
    b.add_argument("--max-variants", type=_variant_budget, metavar="N",
                   help="fail when a pass keeps more than N variants (after each --scene)")
    b.add_argument("--werror", action="store_true", help="treat warnings as errors")
    b.add_argument("--guid-namespace", metavar="NAME",
                   help="what makes this folder's .meta GUIDs unique in the Unity project "
                        "(default: the --out path from Assets/ on, else --out as given)")
    b.set_defaults(func=cmd_build)

    c = sub.add_parser("check", parents=[output],
                       help="compile variants with glslang (GLSL and HLSL) and the GL driver")
    c.add_argument("graphs", nargs="+", metavar="GRAPH", help="graph files, or folders of them")
    c.add_argument("--variants", choices=VARIANT_MODES,
                   default="pairwise", help="keywords: every combination of the graph's own keyword values; "
                                            "scene: exactly the variants --scene keeps")
    c.add_argument("--scene", metavar="SCENE",
                   help="the scene whose kept variants --variants scene compiles, and that --execute renders under")
    c.add_argument("--max-variants", type=_variant_budget, metavar="N",
                   help="fail when a pass keeps more than N variants (after --scene)")
    c.add_argument("--profile", choices=profiles, default=DEFAULT_PROFILE.name)
    c.add_argument("--language", choices=LANGUAGES, default="both")
    c.add_argument("--werror", action="store_true", help="treat warnings as errors")
    c.add_argument("--junit", metavar="FILE", help="also write the results as JUnit XML, one testcase per variant")
    c.add_argument("--execute", action="store_true",
                   help="also render each checked ForwardLit variant under --scene as GLSL and as the shipped HLSL "
                        "and compare the HDR images")
    c.add_argument("--size", nargs=2, type=_image_side, default=(64, 64), metavar=("W", "H"),
                   help="--execute's image size (default 64 64)")
    c.add_argument("--precision", choices=("float", "half"), default="float",
                   help="with --execute: half renders each variant with half emulated against float and fails on "
                        "a NaN or Inf pixel that only half has")
    c.add_argument("--jobs", type=_jobs, metavar="N",
                   help="compile on N local threads, each driving one glslang process (default: up to 4)")
    c.add_argument("--scheduler", metavar="ADDRESS",
                   help="compile the distinct programs on the Dask cluster whose scheduler is at ADDRESS "
                        "(e.g. tcp://10.0.0.5:8786; pip install 'customlit[dask]')")
    c.set_defaults(func=cmd_check)

    v = sub.add_parser("variants", help="count keyword variants per pass")
    v.add_argument("graphs", nargs="+", metavar="GRAPH", help="graph files, or folders of them")
    v.add_argument("--profile", choices=profiles, default=DEFAULT_PROFILE.name)
    v.add_argument("--scene", help="also count, per line and pass, what this scene keeps, and list the kept variants")
    v.add_argument("--json", action="store_true",
                   help="print the report as one JSON document on stdout (docs/schemas/variants.schema.json)")
    v.add_argument("--lines", action="store_true",
                   help="also list every keyword line of each pass (kind, scope, stage); on with --scene")
    v.add_argument("--max-variants", type=_variant_budget, metavar="N",
                   help="fail when a pass keeps more than N variants (after --scene)")
    v.set_defaults(func=cmd_variants)

    s = sub.add_parser("schema", help="list lighting models, nodes and builtin names (--json: a JSON Schema)")
    s.add_argument("--json", action="store_true",
                   help="print a JSON Schema of graph and sub-graph files, for editors (the YAML language server)")
    s.set_defaults(func=cmd_schema)

    p = sub.add_parser("preview", help="render a graph under a scene to an image (PNG, JPEG, ...: by extension)")
    p.add_argument("graph", nargs="?", metavar="GRAPH")
    p.add_argument("--scene", required=True)
    p.add_argument("--out", required=True, metavar="FILE.png", help="the extension picks the format (png, jpg, ...)")
    p.add_argument("--size", nargs=2, type=_image_side, default=(512, 512), metavar=("W", "H"))
    p.add_argument("--variant", action="append", default=[], metavar="KW=on|off")
    p.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help=SET_HELP)
    p.add_argument("--time", type=_seconds, default=None, metavar="SECONDS",
                   help="the time graphs read (_Time.y); default: the scene's time, else 0")
    p.add_argument("--sheet", nargs="*", metavar="GRAPH", help="a contact sheet of these graphs (default: graphs/)")
    p.add_argument("--mesh", metavar="FILE", help="draw this glTF (.gltf, .glb) or OBJ mesh, not the scene objects")
    p.add_argument("--precision", choices=("float", "half"), default="float",
                   help="half: round every value the HLSL declares half to binary16, as a mobile GPU computes it")
    p.add_argument("--language", choices=("glsl", "hlsl"), default="glsl",
                   help="draw the GLSL emitter's programs (default) or the shipped HLSL passes")
    p.set_defaults(func=cmd_preview)

    w = sub.add_parser("watch", help="re-render a preview every time the graph or scene is saved")
    w.add_argument("graph", metavar="GRAPH")
    w.add_argument("--scene", required=True)
    w.add_argument("--out", required=True, metavar="FILE.png")
    w.add_argument("--size", nargs=2, type=_image_side, default=(512, 512), metavar=("W", "H"))
    w.add_argument("--variant", action="append", default=[], metavar="KW=on|off")
    w.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help=SET_HELP)
    w.add_argument("--time", type=_seconds, default=None, metavar="SECONDS",
                   help="the time graphs read (_Time.y); default: the scene's time, else 0")
    w.add_argument("--mesh", metavar="FILE", help="draw this glTF (.gltf, .glb) or OBJ mesh, not the scene objects")
    w.add_argument("--precision", choices=("float", "half"), default="float",
                   help="half: round every value the HLSL declares half to binary16, as a mobile GPU computes it")
    w.add_argument("--interval", type=float, default=0.05,
                   help="seconds between checks for changes (a stat of each watched file: cheap)")
    w.add_argument("--renders", type=int, default=None, help=argparse.SUPPRESS)  # for tests: stop after N
    w.set_defaults(func=cmd_watch)

    sv = sub.add_parser("serve", help="a live viewer in the browser (WebGL2): orbit, lights, a parameter panel, "
                                      "reload on save (needs the [serve] extra)")
    sv.add_argument("graphs", nargs="+", metavar="GRAPH", help="graph files (the page switches between them)")
    sv.add_argument("--scene", required=True, help="the scene shown first; the page offers the scenes beside it too")
    sv.add_argument("--port", type=int, default=8765, help="0: any free port (the URL is printed)")
    sv.add_argument("--host", default=None,
                    help="listen on this address and accept it as Host (default: 127.0.0.1, local requests only)")
    sv.add_argument("--open", action="store_true", help="open the page in the default browser")
    sv.set_defaults(func=cmd_serve)

    t = sub.add_parser("lut", help="write a lighting model's lookup table (skin: the pre-integration LUT)")
    from customlit.models.skin.lut_args import add_arguments

    add_arguments(t)
    t.set_defaults(func=cmd_lut)

    k = sub.add_parser("cache", help="show (info) or empty (clear) the compiler's disk cache")
    k.add_argument("action", choices=("info", "clear"))
    k.set_defaults(func=cmd_cache)

    q = sub.add_parser("probe", help="evaluate a graph's lighting model on arbitrary samples")
    q.add_argument("graph", metavar="GRAPH")
    q.add_argument("--inputs", required=True, metavar="in.npz")
    q.add_argument("--out", required=True, metavar="out.npy")
    q.add_argument("--indirect", action="store_true")
    q.add_argument("--variant", action="append", default=[], metavar="KW=on|off",
                   help="a material keyword on or off (default: the material's keyword defaults)")
    q.add_argument("--set", action="append", default=[], metavar="NAME=VALUE", help=SET_HELP)
    q.add_argument("--precision", choices=("float", "half"), default="float",
                   help="half: round every value the HLSL declares half to binary16, as a mobile GPU computes it")
    q.add_argument("--language", choices=("glsl", "hlsl"), default="glsl",
                   help="run the GLSL emitter's code (default) or the shipped HLSL (through SPIR-V and SPIRV-Cross)")
    q.set_defaults(func=cmd_probe)

    m = sub.add_parser("bench", help="measure speed against accuracy for every model and option set, your graphs, "
                                     "codegen, check, preview and probe (report.md, results.json, charts)")
    from customlit.bench.arguments import add_arguments as bench_arguments

    bench_arguments(m)
    m.set_defaults(func=cmd_bench)
    return ap


def _terminate(signum, frame):
    """SIGTERM unwinds like Ctrl-C, so a killed build deletes its staged files (SIGKILL cannot be
    caught: the next build in that folder deletes what it left)."""
    raise KeyboardInterrupt


def main(argv: list[str] | None = None) -> int:
    """Run one ``customlit`` command in this process and return its exit code (never raises
    SystemExit, installs no signal handler: safe to call from a host program or a test)."""
    try:
        args = parser().parse_args(argv)
    except _UsageError as exc:
        print(exc, file=sys.stderr)
        return EXIT_USAGE
    except _ParserExit as exc:
        return exc.status
    try:
        return args.func(args)
    except CustomLitError as exc:
        print(exc.format(), file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        return EXIT_BROKEN_PIPE  # the reader (head, less) has gone: nothing left to say to it
    except Exception:  # a bug in customlit: say so plainly, with the traceback to report
        import traceback

        traceback.print_exc()
        print("error: internal error in customlit (a bug: please report it with the traceback above)",
              file=sys.stderr)
        return EXIT_INTERNAL


def entry() -> None:
    """The console script: :func:`main` plus what belongs to a process of its own. SIGTERM
    unwinds like Ctrl-C; paths that are not valid in the locale's encoding print as the bytes the
    user typed (surrogateescape), in any locale; a closed stdout ends quietly, as Python's
    documentation recommends (stdout pointed at devnull so the interpreter's final flush is quiet)."""
    import signal

    signal.signal(signal.SIGTERM, _terminate)
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.reconfigure(errors="surrogateescape")
        except (AttributeError, ValueError):  # not a text file we own (a test's capture)
            pass
    code = main()
    try:
        sys.stdout.flush()
    except BrokenPipeError:
        code = EXIT_BROKEN_PIPE
    if code == EXIT_BROKEN_PIPE:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    sys.exit(code)


if __name__ == "__main__":
    entry()
