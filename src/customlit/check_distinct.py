"""Check throughput: compile each distinct preprocessed program once, and remember it.

Most keyword variants of a pass differ only in lines that preprocess away. So every variant's
stages are first preprocessed by glslang, in the worker processes that hold its library
(check_worker.py; glslangValidator's ``-E`` where the library cannot be loaded), so the defines
and include tree are resolved by the compiler itself. The preprocessed text, with its line
bookkeeping (blank lines, ``#line``) dropped, plus the language, stage, entry point, flags and
the compiler's identity make a stage's key; a GLSL program's link key adds the GL driver's name
and version. A worker that preprocesses a stage whose key is new parses it at once; each
distinct key is compiled once, for one variant that has it (on a Dask cluster in batches,
check_batches.py, with ``--scheduler``). Keys that passed are recorded in the result cache
(check_cache.py), and so is each variant's exact input (its text, or its pass files and
defines) with the key it preprocessed to, so an unchanged variant is not even preprocessed
again; variants whose inputs differ only in keywords nothing tests share one input key.
HLSL variants read the URP stub tree cut to what their graph can reach (check_stub.py).

A graph is checked in two halves (:class:`GraphCheck`), so the workers answer one graph while
this process generates the next one's stages and links the last one's programs.

A variant every one of whose keys was accepted is done. Every other variant (a key failed, or
preprocessing failed) is compiled as before, on its own (check.py, against the full stub
tree), so a failing variant reports its own keyword line, stage and message: the dedupe only
ever skips variants that pass.
"""
from __future__ import annotations

import functools
import hashlib
import os
import re
import shutil
import subprocess
import tempfile
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import customlit.check_cache as check_cache
import customlit.check_worker as check_worker
from customlit.check import Unit, compile_hlsl_stage, hlsl_defines, hlsl_pass_sources, link_glsl, stub_root
from customlit.check_batches import default_jobs, run_batches
from customlit.check_cache import accepted, record
from customlit.check_glslang import Stage, digest, normalized, text_digest
from customlit.check_stub import IDENT, cut_tree
from customlit.compile.pipeline import CompiledGraph
from customlit.targets.glsl import glsl_programs
from customlit.targets.urp import urp_output
from customlit.tools import locate, tool_env

#: Changes whenever what a key covers changes (a new key scheme leaves old entries unread).
KEY_FORMAT = "customlit-check-key/2"
#: The first line of each preprocessed file names its unit in the concatenated ``-E`` output.
_MARK = "#pragma customlit_unit_"
_MARK_LINE = re.compile(r"^#pragma customlit_unit_(\d+)\s*$")
#: Files per glslang process when preprocessing or compiling GLSL (the command line stays short).
GLSL_FILES_PER_PROCESS = 24
#: HLSL stage compiles per batch: each is its own process (``-V`` links every file it is given).
HLSL_COMPILES_PER_BATCH = 3
#: Stages (or HLSL define sets) per request to a glslang worker: few enough to spread evenly
#: over the workers, enough that a loaded machine's wake-up latency is paid rarely.
CHECK_ITEMS_PER_REQUEST = 8
_STAGE_ENTRY = {"vert": "vert", "frag": "frag"}
#: The folder, beside a graph's HLSL files, of the stub tree cut to what they reach (check_stub.py).
STUB = "urp_stub"


@dataclass
class ProgramCounts:
    """What ``check`` prints: variants, the distinct programs among them, and where each came from."""

    variants: int = 0
    distinct: int = 0
    compiled: int = 0
    cached: int = 0
    #: The glslang library could not be loaded: glslangValidator compiled (much slower).
    without_library: bool = False

    def add(self, other: ProgramCounts) -> None:
        self.variants += other.variants
        self.distinct += other.distinct
        self.compiled += other.compiled
        self.cached += other.cached
        self.without_library |= other.without_library


@dataclass(frozen=True)
class StageJob:
    """One stage of one representative variant: GLSL text, or an HLSL pass file and its defines."""

    language: str
    stage: str
    text: str = ""
    pass_name: str = ""
    defines: tuple[str, ...] = ()


@dataclass(frozen=True)
class Batch:
    """What one task compiles: its stage jobs, and for HLSL the files they include."""

    jobs: tuple[StageJob, ...]
    files: tuple[tuple[str, str], ...] = ()


@dataclass
class _Variant:
    unit: Unit
    stage_keys: list[str | None] = field(default_factory=list)
    texts: tuple[str, str] | None = None  # GLSL (vertex, fragment), for the link

    def program_key(self) -> str | None:
        if None in self.stage_keys:
            return None
        return _digest("program", self.unit.language, *self.stage_keys)


_digest = digest  # check_glslang's, which the workers use for the keys they compute


def glslang_identity() -> str:
    """Which glslang compiles: the executable and its libraries, by path, size and mtime (a
    rebuilt or upgraded compiler is a new identity, so its verdicts are not reused)."""
    exe, lib = locate("glslangValidator")
    paths = [exe]
    if lib is not None and os.path.isdir(lib):
        libs = ("libglslang", "libSPIRV", "libHLSL")
        paths += sorted(os.path.join(lib, n) for n in os.listdir(lib) if n.startswith(libs))
    parts = []
    for p in paths:
        try:
            st = os.stat(p)
        except OSError:
            continue
        parts.append(f"{os.path.realpath(p)}:{st.st_size}:{st.st_mtime_ns}")
    return _digest("glslang", *parts)


def gl_identity() -> str:
    """Which GL driver links the GLSL programs (vendor, renderer, version)."""
    from customlit.render.context import gl_context  # lazy: moderngl, for the GL driver's identity (GLSL only)

    info = gl_context().info
    return _digest("gl", *(str(info.get(k, "")) for k in ("GL_VENDOR", "GL_RENDERER", "GL_VERSION")))


def _split_marked(output: str) -> dict[int, str]:
    """The concatenated ``-E`` output of marked files, by file number."""
    parts: dict[int, list[str]] = {}
    current: list[str] | None = None
    for line in output.splitlines():
        m = _MARK_LINE.match(line.strip())
        if m:
            current = parts.setdefault(int(m.group(1)), [])
            continue
        if current is not None:
            current.append(line)
    return {i: "\n".join(lines) for i, lines in parts.items()}


def _glslang(args: list[str]) -> subprocess.CompletedProcess:
    return subprocess.run([locate("glslangValidator")[0], *args], capture_output=True, text=True,
                          env=tool_env("glslangValidator"))


def _preprocess_glsl(texts: list[tuple[str, str]], work: str) -> list[str | None]:
    """Each (stage, text) preprocessed by glslang, normalized; None where it could not be."""
    out: list[str | None] = [None] * len(texts)
    for start in range(0, len(texts), GLSL_FILES_PER_PROCESS * 8):
        paths = []
        for i in range(start, min(start + GLSL_FILES_PER_PROCESS * 8, len(texts))):
            stage, text = texts[i]
            head, _, rest = text.partition("\n")  # '#version' stays the first line
            path = os.path.join(work, f"pp{i}.{stage}")
            with open(path, "w", encoding="utf-8") as f:
                f.write(f"{head}\n{_MARK}{i}\n{rest}")
            paths.append(path)
        found = _split_marked(_glslang(["-E", *paths]).stdout)
        for i, text in found.items():
            out[i] = normalized(text)
    return out


def _preprocess_hlsl(pass_name: str, stage: str, defines: list[tuple[str, ...]], work: str) -> list[str | None]:
    """Each define set's ``pass_name`` source preprocessed as ``stage`` by glslang, in one process."""
    paths = []
    for i, ds in enumerate(defines):
        lines = [f"{_MARK}{i}", *(f"#define {d.partition('=')[0]} {d.partition('=')[2]}" for d in ds),
                 f'#include "{pass_name}.hlsl"', ""]
        path = os.path.join(work, f"pp-{pass_name}-{stage}-{i}.hlsl")
        with open(path, "w", encoding="utf-8") as f:
            f.write("\n".join(lines))
        paths.append(path)
    r = _glslang(["-D", "-E", "-S", stage, "-e", _STAGE_ENTRY[stage], f"-I{os.path.join(work, STUB)}", f"-I{work}",
                  *paths])
    found = _split_marked(r.stdout)
    return [normalized(found[i]) if i in found else None for i in range(len(defines))]


def compile_batch(batch: Batch) -> tuple[str, tuple[bool, ...]]:
    """Compile every job of ``batch`` in a folder of its own; (this compiler's identity, whether
    each job compiled). A pure function of the batch, so a Dask worker may run it, and run it
    again after a lost worker, with the same answer."""
    with tempfile.TemporaryDirectory(prefix="customlit-batch-") as work:
        write_files(work, batch.files)
        oks: list[bool] = [False] * len(batch.jobs)
        glsl = [i for i, j in enumerate(batch.jobs) if j.language == "glsl"]
        for start in range(0, len(glsl), GLSL_FILES_PER_PROCESS):
            chunk = glsl[start:start + GLSL_FILES_PER_PROCESS]
            for i, ok in zip(chunk, _compile_glsl_files([batch.jobs[i] for i in chunk], work), strict=True):
                oks[i] = ok
        for i, job in enumerate(batch.jobs):
            if job.language == "hlsl":
                err = compile_hlsl_stage(os.path.join(work, f"{job.pass_name}.hlsl"), job.stage,
                                         _STAGE_ENTRY[job.stage], list(job.defines), [os.path.join(work, STUB), work],
                                         work)
                oks[i] = err is None
    return glslang_identity(), tuple(oks)


def _compile_glsl_files(jobs: list[StageJob], work: str) -> list[bool]:
    """GLSL stages compiled by one glslang process (which compiles each file on its own and
    prints each file's name before its log)."""
    paths = []
    for i, job in enumerate(jobs):
        path = os.path.join(work, f"c{i}.{job.stage}")
        with open(path, "w", encoding="utf-8") as f:
            f.write(job.text)
        paths.append(path)
    r = _glslang(paths)
    if len(paths) == 1:
        return [r.returncode == 0]
    failed: set[int] = set()
    current = None
    index = {p: i for i, p in enumerate(paths)}
    for line in (r.stdout + r.stderr).splitlines():
        if line.strip() in index:
            current = index[line.strip()]
        elif current is not None and line.startswith("ERROR"):
            failed.add(current)
    if r.returncode != 0 and not failed:  # a failure it did not attribute: trust no file of the process
        return [False] * len(paths)
    return [i not in failed for i in range(len(paths))]


def _hlsl_files(cg: CompiledGraph) -> tuple[tuple[str, str], ...]:
    """What an HLSL variant of ``cg`` reads besides its defines: the lighting include, each
    pass's source, and the stub tree cut to what they can reach (check_stub.py), under
    :data:`STUB`."""
    out = urp_output(cg)
    files = [(out.include_name, out.include)]
    files += [(f"{name}.hlsl", src) for name, src in hlsl_pass_sources(out.shader).items()]
    cut = cut_tree(stub_root(), [text for _name, text in files])
    files += [(f"{STUB}/{path}", text) for path, text in sorted(cut.items())]
    return tuple(files)


def write_files(folder: str, files: tuple[tuple[str, str], ...]) -> None:
    """``files`` (relative '/'-separated path, text) written under ``folder``."""
    for name, text in files:
        path = os.path.join(folder, *name.split("/"))
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)


@functools.lru_cache(maxsize=1)
def stub_tree_digest() -> str:
    """The URP stub headers' contents (HLSL variants include them)."""
    h = hashlib.sha256()
    for folder, dirs, names in sorted(os.walk(stub_root())):
        dirs.sort()
        for name in sorted(names):
            path = os.path.join(folder, name)
            h.update(os.path.relpath(path, stub_root()).encode() + b"\0")
            with open(path, "rb") as f:
                h.update(f.read() + b"\0")
    return h.hexdigest()[:40]


_Slot = tuple[_Variant, int, StageJob, str]  # a variant, its stage's index, the job, the input's key


class GraphCheck:
    """One graph's check of distinct programs, in two halves: :meth:`begin` generates every
    variant's stages and hands the new ones to the glslang workers, and returns at once;
    :meth:`finish` waits for their answers, compiles what is left, links the GLSL programs
    (on this thread, the GL context's) and records the verdicts. ``customlit check`` begins
    the next graph before it finishes this one (api.py), so the workers preprocess and parse
    while this process generates code and links."""

    def __init__(self, cg: CompiledGraph, units: list[Unit], jobs: int | None = None, scheduler: object = None,
                 progress: Callable[[int, int], None] | None = None) -> None:
        self.cg, self.units, self.jobs, self.scheduler, self.progress = cg, units, jobs, scheduler, progress
        self.counts = ProgramCounts(variants=len(units))
        self.work: str | None = None
        self.lib = _Library(jobs)
        self.variants: list[_Variant] = []
        self.files: tuple[tuple[str, str], ...] = ()
        self.identity = ""
        self.keys: _Keys | None = None

    def begin(self) -> GraphCheck:
        if not self.units:
            return self
        self.identity = glslang_identity()
        self.variants = [_Variant(u) for u in self.units]
        self.files = _hlsl_files(self.cg) if any(u.language == "hlsl" for u in self.units) else ()
        slots = _slots(self.cg, self.variants, self.files, self.identity)
        self.work = tempfile.mkdtemp(prefix="customlit-distinct-")
        try:
            write_files(self.work, self.files)
            self.keys = _Keys(slots, self.files, self.identity, self.jobs, self.work, self.lib,
                              parse=self.scheduler is None)
        except BaseException:
            self.close()
            raise
        return self

    def finish(self) -> tuple[frozenset[Unit], ProgramCounts]:
        """The units whose every stage (and GLSL link) a compiler accepted, now or in an
        earlier run; the others are for check.py to compile one by one. Also the program counts."""
        if not self.units:
            return frozenset(), self.counts
        try:
            return self._finish()
        finally:
            self.close()

    def _finish(self) -> tuple[frozenset[Unit], ProgramCounts]:
        assert self.keys is not None and self.work is not None
        counts, variants, lib = self.counts, self.variants, self.lib
        rep = self.keys.result()
        link_identity = gl_identity() if any(u.language == "glsl" for u in self.units) else ""
        link_keys = {id(v): _digest("link", link_identity, *v.stage_keys)
                     for v in variants if v.unit.language == "glsl" and None not in v.stage_keys}
        every_key = sorted(set(rep) | set(link_keys.values()))
        known = accepted(every_key)
        todo = sorted(k for k in rep if k not in known)
        if not todo:
            ok_now: set[str] = set()
        elif self.scheduler is None and lib.workers() is not None:
            ok_now = lib.compile(todo, rep, self.files, self.work)
        else:
            ok_now = _compile_distinct(todo, rep, self.files, self.identity, self.jobs, self.scheduler, self.progress)
        counts.without_library = lib.unavailable
        ok = known | ok_now
        linked = _link_distinct(variants, link_keys, ok)
        ok |= linked
        record(sorted(ok_now | linked))
        done = set()
        programs: dict[str, bool] = {}
        for v in variants:
            keys = list(v.stage_keys) + ([link_keys.get(id(v))] if v.unit.language == "glsl" else [])
            if None in keys:
                counts.distinct += 1
                counts.compiled += 1
                continue
            pk = v.program_key()
            if pk not in programs:
                programs[pk] = all(k in known for k in keys)
            if all(k in ok for k in keys):
                done.add(v.unit)
        counts.distinct += len(programs)
        counts.cached += sum(programs.values())
        counts.compiled += len(programs) - sum(programs.values())
        return frozenset(done), counts

    def close(self) -> None:
        """Forget the graph's files (a check that stops between the halves calls this too)."""
        if self.keys is not None:
            self.keys.result()  # the workers may still read the files
            self.keys = None
        self.lib.verdicts.clear()
        if self.work is not None:
            shutil.rmtree(self.work, ignore_errors=True)
            self.work = None


def _slots(cg: CompiledGraph, variants: list[_Variant], files: tuple[tuple[str, str], ...],
           identity: str) -> list[_Slot]:
    """Every stage of every variant, with the key of its exact input (text or pass files,
    defines, stub tree, compiler)."""
    version = cg.profile.stub_version
    files_key = _digest("files", *(f"{n}\0{t}" for n, t in files), stub_tree_digest()) if files else ""
    named = {n for _name, text in files for n in IDENT.findall(text)}  # every name the HLSL files use
    out: list[_Slot] = []
    for v in variants:
        if v.unit.language == "glsl":
            prog = glsl_programs(cg, {v.unit.pass_name: set(v.unit.keywords)},
                                 only=v.unit.pass_name)[v.unit.pass_name]
            v.texts = (prog.vertex, prog.fragment)
            for i, (stage, text) in enumerate((("vert", prog.vertex), ("frag", prog.fragment))):
                job = StageJob("glsl", stage, text=text)
                out.append((v, i, job, _digest("input", KEY_FORMAT, identity, stage, unnamed_defines_dropped(text))))
        else:
            defines = tuple(hlsl_defines(v.unit, version))
            used = [d for d in defines if d.partition("=")[0] in named]
            for i, stage in enumerate(("vert", "frag")):
                job = StageJob("hlsl", stage, pass_name=v.unit.pass_name, defines=defines)
                out.append((v, i, job, _digest("input", KEY_FORMAT, identity, stage, v.unit.pass_name, files_key,
                                               *used)))
        v.stage_keys = [None, None]
    return out


_BARE_DEFINE = re.compile(r"#define[ \t]+([A-Za-z_]\w*)[ \t]*")


@functools.lru_cache(maxsize=64)
def _names(text: str) -> frozenset[str]:
    return frozenset(IDENT.findall(text))


def unnamed_defines_dropped(text: str) -> str:
    """A GLSL stage without the bare ``#define NAME`` lines of its head (the variant's
    keywords, templates/glsl/program.j2) whose name appears nowhere after the head (a keyword
    the stage never tests): what preprocesses to the same text as ``text``, so a variant that
    differs from another only in such keywords shares its input key, and only one of them is
    preprocessed. The rest of the text is the same for every variant of a pass and stage, so
    its names are found once. (An HLSL variant's ``-D`` list is cut the same way, against
    every name its files use.)"""
    head: list[tuple[str, str | None]] = []  # each head line, and the name it defines bare
    pos = 0
    while True:
        end = text.find("\n", pos)
        if end < 0:
            return text
        line = text[pos:end]
        m = _BARE_DEFINE.fullmatch(line)
        if m is None and not (line.startswith(("#version", "//")) and not any(n for _l, n in head)):
            break
        head.append((line, m.group(1) if m else None))
        pos = end + 1
    defined = [n for _l, n in head if n]
    rest = text[pos:]
    named = _names(rest)
    drop = {n for n in defined if n not in named and defined.count(n) == 1}
    if not drop:
        return text
    return "".join(f"{line}\n" for line, n in head if n not in drop) + rest


class _Keys:
    """Set each variant's stage keys: from the cache for an input seen before, else by
    preprocessing (in the glslang workers, which keep each shader for its parse, or by
    glslangValidator without them). The workers' part is only queued here; :meth:`result`
    waits for it and returns one job per distinct stage key (the first variant that has it).
    ``parse``: the workers also parse each new key (not when a Dask cluster compiles)."""

    def __init__(self, slots: list[_Slot], files: tuple[tuple[str, str], ...], identity: str,
                 jobs: int | None, work: str, lib: _Library, parse: bool = True) -> None:
        self.identity = identity
        self.rep: dict[str, StageJob] = {}
        self.tasks: list[tuple[object, list[_Slot]]] = []
        self.results: list[list[str | None]] | None = None
        self.pending: _Pending | None = None
        self.copies: list[tuple[_Slot, _Slot]] = []  # (a slot, the slot with its input that is preprocessed)
        self.done = False
        known = check_cache.read(sorted({s[3] for s in slots}))
        missing = []
        for slot in slots:
            v, i, job, input_key = slot
            key = known.get(input_key, b"").decode("ascii", "replace").strip()
            if len(key) == 40:
                v.stage_keys[i] = key
                self.rep.setdefault(key, job)
            else:
                missing.append(slot)
        if not missing:
            return
        # One slot per input key is preprocessed; the others (the same input: a keyword that
        # nothing tests) take its answer.
        first: dict[str, _Slot] = {}
        for slot in missing:
            if slot[3] in first:
                self.copies.append((slot, first[slot[3]]))
            else:
                first[slot[3]] = slot
        missing = list(first.values())
        if lib.workers() is not None:
            self.tasks = [(None, missing)]
            self.pending = lib.submit_preprocess([job for _v, _i, job, _k in missing], files, work, identity, parse)
            return
        pp_work = os.path.join(work, "pp")
        os.makedirs(pp_work)
        write_files(pp_work, files)
        self.tasks = _preprocess_tasks(missing, pp_work)
        with ThreadPoolExecutor(max_workers=jobs or min(4, os.cpu_count() or 2)) as pool:
            results = list(pool.map(lambda t: t[0](), self.tasks))
        self.results = [[None if t is None else text_digest(t, already_normalized=True) for t in texts]
                        for texts in results]

    def result(self) -> dict[str, StageJob]:
        if self.done:
            return self.rep
        self.done = True
        if self.pending is not None:
            self.results = [self.pending.result()]
        if self.results is None:
            return self.rep
        learned: dict[str, bytes] = {}
        for (_run, group), digests in zip(self.tasks, self.results, strict=True):
            for (v, i, job, input_key), text in zip(group, digests, strict=True):
                if text is None:
                    continue
                key = _digest(KEY_FORMAT, self.identity, job.language, job.stage, _STAGE_ENTRY[job.stage], text)
                v.stage_keys[i] = key
                self.rep.setdefault(key, job)
                learned[input_key] = key.encode("ascii")
        for (v, i, _job, _k), (source, at, _j, _key) in self.copies:
            v.stage_keys[i] = source.stage_keys[at]
        check_cache.write(learned)
        return self.rep


class _Library:
    """The glslang workers (check_worker.py) for one graph's check, started only when something
    must be preprocessed or compiled (a warm run needs neither), and the verdicts they gave."""

    def __init__(self, jobs: int | None) -> None:
        self.size = jobs or default_jobs()
        self.pool: check_worker.Pool | None = None
        self.asked = False
        self.unavailable = False
        self.verdicts: dict[str, bool] = {}  # stage key -> compiled, for the keys parsed so far

    def workers(self) -> check_worker.Pool | None:
        if not self.asked:
            self.asked = True
            self.pool = check_worker.pool(self.size)
            self.unavailable = self.pool is None
        return self.pool

    def submit_preprocess(self, jobs: list[StageJob], files: tuple[tuple[str, str], ...], work: str,
                          identity: str, parse: bool = True) -> _Pending:
        """Queue every job's preprocess; the answer (:meth:`_Pending.result`) is each job's
        preprocessed-text digest (None where preprocessing failed or its worker died). A worker
        that has just preprocessed a stage computes its key and, when the key is new (no verdict
        in the result cache, and no other worker claimed it: a claim is a file created in
        ``work``), parses it at once, from the shader it kept: nothing is preprocessed twice, and
        a request carries many stages, so a worker never waits on this process between them.
        An HLSL pass with one define set is preprocessed once for both stages: glslang's HLSL
        front end defines no macro that depends on the stage, so the text is the same
        (tests/test_check_glslang.py), and the other stage is parsed from that text."""
        assert self.pool is not None
        groups: list[list[int]] = []
        by_defines: dict[tuple[str, tuple[str, ...]], int] = {}
        for n, job in enumerate(jobs):
            if job.language == "hlsl" and (job.pass_name, job.defines) in by_defines:
                groups[by_defines[(job.pass_name, job.defines)]].append(n)
                continue
            if job.language == "hlsl":
                by_defines[(job.pass_name, job.defines)] = len(groups)
            groups.append([n])
        claims: str | None = os.path.join(work, "claims") if parse else None
        if claims is not None:
            os.makedirs(claims, exist_ok=True)
        folder = check_cache.result_dir()
        items = []
        for g in groups:
            targets = [((KEY_FORMAT, identity, jobs[n].language, jobs[n].stage, _STAGE_ENTRY[jobs[n].stage]),
                        None if n == g[0] else jobs[n].stage, _STAGE_ENTRY[jobs[n].stage]) for n in g]
            items.append((_library_stage(jobs[g[0]], files, work), targets, claims, folder))
        return _Pending(self, len(jobs), groups, items, self.pool.submit("check", items, chunk=CHECK_ITEMS_PER_REQUEST))

    def collect(self, pending: _Pending) -> list[str | None]:
        """:meth:`submit_preprocess`'s answers, the stages of a worker that died asked once
        more, one a request (claims keep the dead one's); the verdicts of the keys parsed."""
        assert self.pool is not None
        out: list[str | None] = [None] * pending.size
        answers = pending.job.result()
        lost = [i for i, a in enumerate(answers) if a is None]
        if lost:
            for i, a in zip(lost, self.pool.map("check", [pending.items[i] for i in lost], chunk=1), strict=True):
                answers[i] = a
        for g, answer in zip(pending.groups, answers, strict=True):
            if answer is None or answer[2][0] is None:
                continue
            text, verdicts = answer[2]
            for n in g:
                out[n] = text
            for key, ok in verdicts:
                if ok is not None:
                    self.verdicts[key] = ok
        return out

    def compile(self, todo: list[str], rep: dict[str, StageJob], files: tuple[tuple[str, str], ...],
                work: str) -> set[str]:
        """The keys of ``todo`` that compiled: parsed already while preprocessing, else compiled
        whole now (a key known from the cache's input map but without a verdict, or one whose
        worker died parsing it). A stage whose worker died is tried once more on its own; if
        that worker dies too, the stage counts as not compiled (its variants are then compiled
        by glslangValidator, check.py, and reported as it reports them)."""
        assert self.pool is not None
        ok = {k for k in todo if self.verdicts.get(k)}
        whole = [k for k in todo if k not in self.verdicts]
        for chunk in (4, 1):
            if not whole:
                break
            stages = [_library_stage(rep[k], files, work) for k in whole]
            answers = self.pool.map("compile", stages, chunk=chunk)
            ok.update(k for k, a in zip(whole, answers, strict=True) if a is not None and a[2].ok)
            whole = [k for k, a in zip(whole, answers, strict=True) if a is None]
        return ok



@dataclass
class _Pending:
    """A :meth:`_Library.submit_preprocess` in the workers' queue."""

    lib: _Library
    size: int  # jobs
    groups: list[list[int]]  # the jobs of each item (an HLSL define set's two stages are one)
    items: list[tuple]
    job: check_worker.Job
    answer: list[str | None] | None = None

    def result(self) -> list[str | None]:
        if self.answer is None:
            self.answer = self.lib.collect(self)
        return self.answer


def _library_stage(job: StageJob, files: tuple[tuple[str, str], ...], work: str) -> Stage:
    """A stage job as the command line would be given it (check.py): GLSL text, or the pass
    file in ``work`` with its defines, entry point and include folders."""
    if job.language == "glsl":
        return Stage("glsl", job.stage, job.text)
    return Stage("hlsl", job.stage, dict(files)[f"{job.pass_name}.hlsl"], entry=_STAGE_ENTRY[job.stage],
                 defines=job.defines, include_dirs=(os.path.join(work, STUB), work), folder=work)


def _preprocess_tasks(slots: list[_Slot], work: str):
    """(a call returning preprocessed texts, the slots they belong to): GLSL in chunks of
    files, HLSL one call per pass and stage."""
    tasks = []
    glsl_slots = [s for s in slots if s[2].language == "glsl"]
    step = GLSL_FILES_PER_PROCESS * 8
    for start in range(0, len(glsl_slots), step):
        group = glsl_slots[start:start + step]
        texts = [(job.stage, job.text) for _v, _i, job, _k in group]
        sub = os.path.join(work, f"glsl{start}")
        os.makedirs(sub)
        tasks.append(((lambda texts=texts, sub=sub: _preprocess_glsl(texts, sub)), group))
    by_pass: dict[tuple[str, str], list[_Slot]] = {}
    for slot in slots:
        if slot[2].language == "hlsl":
            by_pass.setdefault((slot[2].pass_name, slot[2].stage), []).append(slot)
    for (pass_name, stage), group in by_pass.items():
        ds = [job.defines for _v, _i, job, _k in group]
        tasks.append(((lambda p=pass_name, s=stage, ds=ds: _preprocess_hlsl(p, s, ds, work)), group))
    return tasks


def batches_of(todo: list[str], rep: dict[str, StageJob], files: tuple[tuple[str, str], ...]) -> list[Batch]:
    """The distinct stages to compile, in batches: GLSL by glslang process, HLSL a few a task
    (each task is then tens to hundreds of milliseconds of work, against about 1 ms of a
    scheduler's overhead)."""
    glsl = [rep[k] for k in todo if rep[k].language == "glsl"]
    hlsl = [rep[k] for k in todo if rep[k].language == "hlsl"]
    out = [Batch(tuple(glsl[i:i + GLSL_FILES_PER_PROCESS])) for i in range(0, len(glsl), GLSL_FILES_PER_PROCESS)]
    out += [Batch(tuple(hlsl[i:i + HLSL_COMPILES_PER_BATCH]), files)
            for i in range(0, len(hlsl), HLSL_COMPILES_PER_BATCH)]
    return out


def _compile_distinct(todo: list[str], rep: dict[str, StageJob], files: tuple[tuple[str, str], ...],
                      identity: str, jobs: int | None, scheduler: object,
                      progress: Callable[[int, int], None] | None) -> set[str]:
    """The keys of ``todo`` that compiled (a worker with another glslang counts as not run:
    its verdicts would be cached under this compiler's name)."""
    glsl = [k for k in todo if rep[k].language == "glsl"]
    hlsl = [k for k in todo if rep[k].language == "hlsl"]
    keys = [glsl[i:i + GLSL_FILES_PER_PROCESS] for i in range(0, len(glsl), GLSL_FILES_PER_PROCESS)]
    keys += [hlsl[i:i + HLSL_COMPILES_PER_BATCH] for i in range(0, len(hlsl), HLSL_COMPILES_PER_BATCH)]
    batches = batches_of(todo, rep, files)
    ok: set[str] = set()
    for batch_keys, result in zip(keys, run_batches(compile_batch, batches, jobs, scheduler, progress), strict=True):
        if result is None or result[0] != identity:
            continue
        ok.update(k for k, passed in zip(batch_keys, result[1], strict=True) if passed)
    return ok


def _link_distinct(variants: list[_Variant], link_keys: dict[int, str], ok: set[str]) -> set[str]:
    """Link each distinct GLSL program whose stages compiled and whose link is not known good,
    on this thread (the GL context's)."""
    linked: set[str] = set()
    tried: set[str] = set()
    for v in variants:
        key = link_keys.get(id(v))
        if key is None or key in ok or key in tried or not all(k in ok for k in v.stage_keys):
            continue
        tried.add(key)
        assert v.texts is not None
        if link_glsl(*v.texts) is None:
            linked.add(key)
    return linked

