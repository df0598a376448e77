"""Validation: compile the selected variants with real compilers.

* GLSL: glslang's reference front end, then a real link on the moderngl EGL context (the
  driver the preview runs on), so both the spec and a shipping driver accept the code.
* HLSL: glslang's HLSL front end (``-D``), against templates/urp_stub, a header tree that
  declares URP's API with URP's exact signatures for the profile's version.

One line per failed unit, at a YAML position where the failing line came from the graph; the
caller prints ``N variants compiled, M failed`` with M the number of those lines.
"""

from __future__ import annotations

import hashlib
import os
import re
import signal
import subprocess
import tempfile
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from importlib import resources

from customlit.compile.pipeline import CompiledGraph
from customlit.emit.glsl import GLSL
from customlit.emit.hlsl import HLSL
from customlit.emit.printer import Printer
from customlit.errors import SourcePos
from customlit.ir.custom_model import graph_functions as custom_lighting
from customlit.lang import ast as A
from customlit.targets.check_plan import Unit, plan
from customlit.targets.glsl import glsl_programs
from customlit.targets.urp import urp_output
from customlit.tools import locate, tool_env


@dataclass(frozen=True)
class Failure:
    unit: Unit
    stage: str
    message: str
    pos: SourcePos | None = None  # where in the graph the failing line came from, when known

    def format(self, graph_path: str) -> str:
        kws = " ".join(sorted(self.unit.keywords)) or "default"
        where = f"{self.pos}: error" if self.pos is not None else graph_path
        return f"{where}: {self.unit.language} {self.unit.pass_name} {self.stage} [{kws}]: {self.message}"


def per_unit(failures: list[Failure]) -> list[Failure]:
    """One failure per failed unit (its stages joined, 'vert+frag'), so the lines printed and
    the 'M failed' count are the same number."""
    by_unit: dict[Unit, list[Failure]] = {}
    for f in failures:
        by_unit.setdefault(f.unit, []).append(f)
    out = []
    for unit, fs in by_unit.items():
        first = next((f for f in fs if f.pos is not None), fs[0])
        stages = "+".join(dict.fromkeys(f.stage for f in fs))
        out.append(Failure(unit, stages, first.message, first.pos))
    return out


# glslang: "ERROR: /tmp/x/ForwardLit.hlsl:123: 'in' : ..." or "ERROR: 0:123: ..." (GLSL from stdin-like names).
_ERROR_AT = re.compile(r"^(?:ERROR|WARNING):\s*(.*?):(\d+):\s*(.*)$")
_FUNC_HEAD = re.compile(r"^\s*[\w<>]+\s+(\w+)\s*\(")


def graph_position(message: str, source: str, source_name: str, functions: list[A.FuncDef],
                   dialect) -> tuple[SourcePos | None, str]:
    """Map a compiler message about ``source`` back to the graph: the statement of a
    CustomFunction body or of the surface function on the failing line (their statements keep
    YAML positions), else that function. Returns (position or None, message without the
    temporary file's name). ``source_name`` is how the compiler names ``source`` ('0' for GLSL
    text, the file path for HLSL); errors in other files (the lighting include) are left as they are."""
    m = _ERROR_AT.match(message)
    if not m or m.group(1) != source_name:
        return None, message
    line, text = int(m.group(2)), m.group(3)
    lines = source.splitlines()
    by_name = {f.name: f for f in functions}
    for i in range(min(line, len(lines)) - 1, -1, -1):
        head = _FUNC_HEAD.match(lines[i])
        if head is None or head.group(1) not in by_name:
            continue
        func = by_name[head.group(1)]
        if func.pos is None or not func.pos.file.endswith((".yaml", ".yml")):
            return None, text
        p = Printer(dialect)
        indent = " " * (len(lines[i]) - len(lines[i].lstrip()) + 4)
        row = i + 2  # the header, then '{'
        for s in func.body.stmts:
            n = len(p.stmt(s, indent))
            if row <= line - 1 < row + n:
                return (s.pos if s.pos is not None and s.pos.file == func.pos.file else func.pos), text
            row += n
        return func.pos, text
    return None, text


def glslang() -> str:
    """The glslang executable (tools.py: run directly, not through pip's wrapper)."""
    return locate("glslangValidator")[0]


def _glslang_env() -> dict[str, str]:
    """glslang's environment: this process's plus its library folder, passed to each compile
    rather than set on this process (a host calling the API keeps its environment)."""
    return tool_env("glslangValidator")


def _first_error(output: str) -> str:
    for line in output.splitlines():
        if "ERROR" in line or "error" in line:
            return line.strip()
    return output.strip().splitlines()[-1] if output.strip() else "compile failed"


def _compiler_error(r: subprocess.CompletedProcess) -> str | None:
    """None when the compiler accepted the file; else its first error, or, where it died on a
    signal (a crash on what it was given), a line saying so: a crash fails this variant, never
    the check run."""
    if r.returncode == 0:
        return None
    if r.returncode < 0:
        try:
            name = signal.Signals(-r.returncode).name
        except ValueError:
            name = f"signal {-r.returncode}"
        return f"{os.path.basename(str(r.args[0]))} crashed ({name}) compiling this variant"
    return _first_error(r.stdout + r.stderr)


def compile_glsl_stage(text: str, stage: str, workdir: str) -> str | None:
    """None when glslang accepts ``text`` as a ``stage`` ('vert'/'frag') shader, else the error."""
    digest = hashlib.sha1(text.encode()).hexdigest()[:16]
    path = os.path.join(workdir, f"{digest}.{stage}")
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)
    r = subprocess.run([glslang(), path], capture_output=True, text=True, env=_glslang_env())
    return _compiler_error(r)


def compile_hlsl_stage(path: str, stage: str, entry: str, defines: list[str], includes: list[str],
                       workdir: str) -> str | None:
    out = os.path.join(workdir, f"{os.path.basename(path)}.{stage}.{abs(hash(tuple(defines)))}.spv")
    cmd = [glslang(), "-D", "-V", "-S", stage, "-e", entry, *[f"-I{i}" for i in includes],
           *[f"-D{d}" for d in defines], path, "-o", out]
    r = subprocess.run(cmd, capture_output=True, text=True, env=_glslang_env())
    return _compiler_error(r)


def stub_root() -> str:
    return str(resources.files("customlit.templates").joinpath("urp_stub"))


_PROGRAM = re.compile(r'Name "([^"]+)".*?HLSLPROGRAM\n(.*?)\n\s*ENDHLSL', re.S)


def hlsl_pass_sources(shader: str) -> dict[str, str]:
    """Each pass's HLSLPROGRAM text, without the pragma lines (Unity's, not the compiler's)."""
    out = {}
    for name, body in _PROGRAM.findall(shader):
        lines = [ln for ln in body.splitlines() if not ln.strip().startswith(("#pragma", "#include_with_pragmas"))]
        out[name] = "\n".join(lines) + "\n"
    return out


def check_graph(cg: CompiledGraph, mode: str = "pairwise", languages: tuple[str, ...] = ("glsl", "hlsl"),
                jobs: int | None = None, progress=None,
                scene_keywords: frozenset[str] | None = None) -> tuple[int, list[Failure]]:
    """Compile every unit of the plan; returns (units compiled, one failure per failed unit)."""
    units, failures = check_units(cg, mode, languages, jobs, progress, scene_keywords)
    return len(units), failures


def hlsl_defines(unit: Unit, version: int | str) -> list[str]:
    """An HLSL variant's ``-D`` values: Unity defines each enabled keyword as 1 (so URP's own
    '#define KW 1' agrees), and the stub tree is told the profile's URP version."""
    return [f"{k}=1" for k in sorted(unit.keywords)] + [f"CUSTOMLIT_URP_VERSION={version}"]


def planned_units(cg: CompiledGraph, mode: str, languages: tuple[str, ...],
                  scene_keywords: frozenset[str] | None = None) -> list[Unit]:
    """The plan's units in ``languages``, in plan order: what :func:`check_units` compiles."""
    return [u for u in plan(cg, mode, scene_keywords) if u.language in languages]


def check_units(cg: CompiledGraph, mode: str = "pairwise", languages: tuple[str, ...] = ("glsl", "hlsl"),
                jobs: int | None = None, progress=None,
                scene_keywords: frozenset[str] | None = None,
                accepted: Callable[[list[Unit]], frozenset[Unit]] | None = None,
                units: list[Unit] | None = None) -> tuple[list[Unit], list[Failure]]:
    """Compile every unit of the plan; returns (the units, in plan order; one failure per failed
    unit), so a caller can report each variant, passed or not (``customlit check --json``).
    ``accepted(units)``: the units already known to compile (check_distinct.py), which are
    not compiled again one by one. ``units``: the plan's units when the caller has them
    (:func:`planned_units`; a pairwise plan is not free to make twice)."""
    if units is None:
        units = planned_units(cg, mode, languages, scene_keywords)
    known = accepted(units) if accepted is not None else frozenset()
    failures: list[Failure] = []
    with tempfile.TemporaryDirectory(prefix="customlit-check-") as work:
        hlsl_files: dict[str, str] = {}
        hlsl_sources: dict[str, str] = {}
        if any(u.language == "hlsl" and u not in known for u in units):  # none when every variant was accepted
            out = urp_output(cg)
            with open(os.path.join(work, out.include_name), "w", encoding="utf-8") as f:
                f.write(out.include)
            for name, src in hlsl_pass_sources(out.shader).items():
                path = os.path.join(work, f"{name}.hlsl")
                with open(path, "w", encoding="utf-8") as f:
                    f.write(src)
                hlsl_files[name] = path
                hlsl_sources[name] = src
        version = cg.profile.stub_version
        to_link: dict[Unit, tuple[str, str]] = {}

        def graph_functions(pass_name: str) -> list[A.FuncDef]:
            ps = cg.passes[pass_name]
            return [*ps.custom_functions, ps.function, *custom_lighting(cg.library)]

        def failure(unit: Unit, stage: str, err: str, source: str) -> Failure:
            dialect = HLSL() if unit.language == "hlsl" else GLSL()
            name = hlsl_files[unit.pass_name] if unit.language == "hlsl" else "0"
            pos, text = graph_position(err, source, name, graph_functions(unit.pass_name), dialect)
            return Failure(unit, stage, text, pos)

        def run(unit: Unit) -> list[Failure]:
            found = []
            if unit.language == "hlsl":
                defines = hlsl_defines(unit, version)
                for stage, entry in (("vert", "vert"), ("frag", "frag")):
                    err = compile_hlsl_stage(hlsl_files[unit.pass_name], stage, entry, defines, [stub_root(), work],
                                             work)
                    if err:
                        found.append(failure(unit, stage, err, hlsl_sources[unit.pass_name]))
            else:
                prog = glsl_programs(cg, {unit.pass_name: set(unit.keywords)}, only=unit.pass_name)[unit.pass_name]
                for stage, text in (("vert", prog.vertex), ("frag", prog.fragment)):
                    err = compile_glsl_stage(text, stage, work)
                    if err:
                        found.append(failure(unit, stage, err, text))
                if not found:
                    to_link[unit] = (prog.vertex, prog.fragment)
            return found

        # glslang runs in worker threads; linking stays on this thread, where the EGL context
        # is current (a GL context belongs to the thread that made it current).
        with ThreadPoolExecutor(max_workers=jobs or min(4, os.cpu_count() or 2)) as pool:
            for i, result in enumerate(pool.map(run, [u for u in units if u not in known])):
                failures.extend(result)
                if progress is not None:
                    progress(len(known) + i + 1, len(units))
        for unit, (vertex, fragment) in to_link.items():
            err = link_glsl(vertex, fragment)
            if err:
                failures.append(failure(unit, "link", err, fragment))
    return units, per_unit(failures)


def link_glsl(vertex: str, fragment: str) -> str | None:
    """None when the GL driver links the two stages, else its first error line."""
    from customlit.render.context import gl_context  # lazy: moderngl, for the GL driver's link (GLSL only)

    try:
        prog = gl_context().program(vertex_shader=vertex, fragment_shader=fragment)
        prog.release()
    except Exception as exc:  # moderngl raises a plain Error carrying the driver log
        return _first_error(str(exc)) or "link failed"
    return None
