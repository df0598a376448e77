"""Executing the generated HLSL: glslang's HLSL front end -> SPIR-V -> SPIRV-Cross -> GLSL.

The GLSL emitter's output is what the preview and the probe run; the HLSL emitter's output is
what users ship. To show the two are one shader, the HLSL of a program (the lighting library and
the preview runtime printed by the HLSL dialect, with a prelude for URP's resource and
light-loop macros, ``templates/hlsl/exec_prelude.hlsl``) is compiled with
``glslangValidator -D -V -e main`` to SPIR-V and translated back to GLSL by ``spirv-cross``, which
the moderngl context links like any other program.

Names differ on the way: HLSL's loose globals become members of glslang's ``$Global`` block
(emitted as a uniform struct, ``_N.name``), and each texture/sampler pair becomes a combined
``SPIRV_Cross_Combined<texture><sampler>``. :class:`MappedProgram` maps the names the GLSL
programs use (a uniform's name; a texture's name; ``NAME_Raw`` for a shadow map read without
comparison) onto those, so the renderer and the probe bind either program the same way.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass

import numpy as np

from customlit.compile.pipeline import PASSES
from customlit.compile.scene_textures import SCENE_CALLS
from customlit.compile.scene_textures import hlsl_declarations as scene_hlsl_declarations
from customlit.emit.glsl import sampled_uniform
from customlit.emit.hlsl import HLSL
from customlit.errors import CustomLitError
from customlit.lang.tree import module_functions
from customlit.lang.types import parse_type_name
from customlit.nodes.runtime_globals import hlsl_declarations as runtime_hlsl_declarations
from customlit.targets.library import print_library, target_modules
from customlit.targets.surface import surface_defines
from customlit.targets.templates import template_text
from customlit.targets.urp import include_name, lighting_include, pass_body
from customlit.tools import tool

LANGUAGES = ("glsl", "hlsl")
_STRUCT_UNIFORM = re.compile(r"^uniform\s+(_Global|cl_Global_\w+)\s+(\w+)\s*;", re.M)
_SAMPLER_UNIFORM = re.compile(r"^uniform\s+(sampler\w+)\s+SPIRV_Cross_Combined(\w+)\s*;", re.M)
_DUMMY = "SPIRV_Cross_DummySampler"
_MEMBER = re.compile(r"(\w+)\s+(\w+)(?:\[\d+\])?\s*;")


def spirv_cross() -> str | None:
    """The ``spirv-cross`` executable, or None where it is not installed (Debian: spirv-cross)."""
    return shutil.which("spirv-cross")


def require_spirv_cross() -> str:
    exe = spirv_cross()
    if exe is None:
        raise CustomLitError("executing HLSL needs spirv-cross, which is not installed",
                             hint="apt-get install spirv-cross (or use --language glsl)")
    return exe


def check_language(language: str) -> None:
    if language not in LANGUAGES:
        raise CustomLitError(f"unknown language '{language}' (expected one of: {', '.join(LANGUAGES)})")


def prelude() -> str:
    return template_text("hlsl/exec_prelude.hlsl")


@functools.lru_cache(maxsize=64)
def hlsl_to_glsl(source: str, stage: str, version: int) -> tuple[str, tuple[tuple[str, str, str], ...]]:
    """GLSL for HLSL ``source`` (entry ``main``) of ``stage`` ('vert'/'frag'), and the combined
    samplers SPIRV-Cross made: (GLSL sampler type, texture name, sampler name)."""
    cross = require_spirv_cross()
    with tempfile.TemporaryDirectory(prefix="customlit-hlsl-") as tmp:
        src = os.path.join(tmp, f"program.{stage}.hlsl")
        spv = os.path.join(tmp, f"program.{stage}.spv")
        with open(src, "w", encoding="utf-8") as f:
            f.write(source)
        r = subprocess.run([tool("glslangValidator"), "-D", "-V", "-S", stage, "-e", "main", src, "-o", spv],
                           capture_output=True, text=True)
        if r.returncode != 0:
            raise CustomLitError(f"glslang rejected the executed HLSL ({stage}): {_first_error(r.stdout + r.stderr)}")
        reflect = subprocess.run([cross, spv, "--reflect"], capture_output=True, text=True, check=True).stdout
        r = subprocess.run([cross, spv, "--version", str(version), "--glsl-emit-ubo-as-plain-uniforms"],
                           capture_output=True, text=True)
        if r.returncode != 0:
            raise CustomLitError(f"spirv-cross failed on the executed HLSL ({stage}): {r.stderr.strip()}")
    glsl = r.stdout
    return glsl, _combined_samplers(glsl, json.loads(reflect))


def _first_error(output: str) -> str:
    for line in output.splitlines():
        if "ERROR" in line:
            return line.strip()
    return output.strip().splitlines()[-1] if output.strip() else "compile failed"


def _combined_samplers(glsl: str, reflect: dict) -> tuple[tuple[str, str, str], ...]:
    """Split each ``SPIRV_Cross_Combined<texture><sampler>`` name with the module's own texture
    and sampler names (longest texture first, so ``unity_LightmapInd`` is not ``unity_Lightmap``)."""
    images = sorted({r["name"] for r in reflect.get("separate_images", [])}, key=lambda s: (-len(s), s))
    samplers = {r["name"] for r in reflect.get("separate_samplers", [])} | {_DUMMY}
    out = []
    for ty, combined in _SAMPLER_UNIFORM.findall(glsl):
        for img in images:
            if combined.startswith(img) and combined[len(img):] in samplers:
                out.append((ty, img, combined[len(img):]))
                break
    return tuple(out)


class _Targets:
    """Sets one value on every GL uniform that a GLSL-side name stands for. A matrix member of
    ``$Global`` is row-major in SPIR-V (HLSL's layout) and SPIRV-Cross reads it as ``v * M``: its
    plain GL uniform takes the transpose of the GLSL program's bytes, so writes are transposed."""

    def __init__(self, members: list, matrix_dims: list[int]):
        self._members = members
        self._dims = matrix_dims

    @property
    def value(self):
        return self._members[0].value

    @value.setter
    def value(self, v) -> None:
        for m, n in zip(self._members, self._dims, strict=True):
            m.value = tuple(_transposed(np.asarray(v, dtype="f4"), n).ravel()) if n else v

    def write(self, data) -> None:
        for m, n in zip(self._members, self._dims, strict=True):
            m.write(_transposed(np.frombuffer(data, dtype="f4"), n).tobytes() if n else data)

    def __getattr__(self, name):
        return getattr(self._members[0], name)


def _transposed(flat: np.ndarray, n: int) -> np.ndarray:
    return flat.reshape(-1, n, n).transpose(0, 2, 1).copy()


class MappedProgram:
    """A moderngl program from executed HLSL, indexed by the names its GLSL twin uses. The
    underlying program (for vertex arrays) is ``program``."""

    def __init__(self, program, names: dict[str, list[str]], matrices: dict[str, int] | None = None):
        self.program = program
        self._names = {k: [g for g in v if g in program] for k, v in names.items()}
        self._names = {k: v for k, v in self._names.items() if v}
        self._matrices = matrices or {}

    def __contains__(self, name: str) -> bool:
        return name in self._names or (name in _ATTRIBUTE_FIELDS and name in self.program)

    def __getitem__(self, name: str) -> _Targets:
        if name not in self._names:
            if name in _ATTRIBUTE_FIELDS and name in self.program:
                return self.program[name]
            raise KeyError(name)
        gl = self._names[name]
        return _Targets([self.program[g] for g in gl], [self._matrices.get(g, 0) for g in gl])

    def gl_names(self, name: str) -> list[str]:
        """The translated program's uniforms that ``name`` stands for."""
        return list(self._names.get(name, []))

    def get(self, name: str, default=None):
        return self[name] if name in self else default

    def __getattr__(self, name):
        return getattr(self.program, name)


def matrix_members(glsl: str) -> dict[str, int]:
    """GL name -> n of each square ``matN`` member of the translated ``$Global`` struct."""
    m = _STRUCT_UNIFORM.search(glsl)
    if m is None:
        return {}
    block = re.search(rf"struct\s+{m.group(1)}\s*\{{(.*?)\}};", glsl, re.S)
    out = {}
    for member in _MEMBER.finditer(block.group(1) if block else ""):
        ty = member.group(1)
        if re.fullmatch(r"mat[234]", ty):
            out[f"{m.group(2)}.{member.group(2)}"] = int(ty[3])
    return out


def glsl_names(glsl: str, combined: tuple[tuple[str, str, str], ...]) -> dict[str, list[str]]:
    """GLSL-side name -> the GL uniform names of the translated program."""
    names: dict[str, list[str]] = {}
    m = _STRUCT_UNIFORM.search(glsl)
    if m is not None:
        struct_name, inst = m.group(1), m.group(2)
        block = re.search(rf"struct\s+{struct_name}\s*\{{(.*?)\}};", glsl, re.S)
        for member in _MEMBER.finditer(block.group(1) if block else ""):
            names.setdefault(member.group(2), []).append(f"{inst}.{member.group(2)}")
    shadowed = {img for ty, img, _s in combined if ty.endswith("Shadow")}
    for ty, img, smp in combined:
        name = img + "_Raw" if img in shadowed and not ty.endswith("Shadow") else img
        if _INLINE_SAMPLER.match(smp):  # a sample's inline state: bound as the GLSL target's pair uniform
            name = sampled_uniform(img, smp)
        names.setdefault(name, []).append(f"SPIRV_Cross_Combined{img}{smp}")
    return names


_PROGRAMS: dict[tuple[int, str, str], MappedProgram] = {}
#: Unity's inline sampler names as graph/samplers.py writes them (``sampler_point_clamp``): the
#: preview binds a texture read through one with a GL sampler object of that state.
_INLINE_SAMPLER = re.compile(r"^sampler_(point|linear|trilinear)_")


def _digest(text: str) -> str:
    return hashlib.sha256(text.encode()).hexdigest()


def hlsl_program(ctx, vertex_glsl: str, fragment_hlsl: str) -> MappedProgram:
    """A linked program of a GLSL vertex shader and an executed HLSL fragment shader."""
    key = (id(ctx), _digest(vertex_glsl), _digest(fragment_hlsl))
    if key not in _PROGRAMS:
        version = min(int(ctx.version_code), 450)
        glsl, combined = hlsl_to_glsl(fragment_hlsl, "frag", version)
        prog = ctx.program(vertex_shader=vertex_glsl, fragment_shader=glsl)
        _PROGRAMS[key] = MappedProgram(prog, glsl_names(glsl, combined), matrix_members(glsl))
    return _PROGRAMS[key]


def material_hlsl(cg) -> list[str]:
    """The material's declarations as the .shader's block has them (``urp/_material.j2``), as
    loose globals: the uniforms, the graph's textures with their samplers, the inline samplers."""
    hlsl = HLSL()
    out = [f"{hlsl.type_name(parse_type_name(t))} {name};" for t, name in cg.uniforms()]
    for t in cg.textures():
        out += [f"{cg.graph.properties[t].texture_kind.macro}({t});", f"SAMPLER(sampler{t});"]
    out += [f"SAMPLER({s});" for s in sorted(cg.builder.inline_samplers)]
    return out + scene_hlsl_declarations(cg) + runtime_hlsl_declarations(cg.referenced_names())


def hlsl_source(cg, roots, keywords, body: str) -> str:
    """A whole HLSL fragment program: the keywords, what URP derives from them, the macro
    prelude, the material, the library (the preview runtime included) printed by the HLSL
    dialect for ``roots``, and ``body`` (the entry point)."""
    library = print_library(target_modules(cg.library, "glsl"), roots, HLSL())
    defines = [f"#define {k}" for k in sorted(keywords)]
    return "\n".join([*defines, template_text("glsl/urp_defines.glsl"), prelude(), *material_hlsl(cg),
                      *library.lines(), body])


# ---- whole passes: the shipped pass text, with the preview runtime standing in for URP -------

_URP_LIBRARY = "Packages/com.unity.render-pipelines.universal/ShaderLibrary"
# The preview's vertex attributes (render/preview.py ATTRIBUTES), by the HLSL Attributes field.
_ATTRIBUTE_FIELDS = ("positionOS", "normalOS", "tangentOS", "texcoord0", "texcoord1", "texcoord2", "texcoord3",
                     "color")


# The preview draws no LOD group: unity_LODFade.x is 1, where URP's LODFadeCrossFade clips
# nothing (the GLSL programs leave the call out).
_LOD_CROSS_FADE = "void LODFadeCrossFade(float4 positionCS)\n{\n}\n"


def runtime_core(cg) -> str:
    """The stand-in for URP's Core.hlsl + Lighting.hlsl: URP's derived defines, the macro
    preludes and the preview runtime (the module the GLSL programs print) printed as HLSL."""
    runtime = cg.library["runtime"]
    library = print_library([runtime], {f.name for f in module_functions(runtime.items)}, HLSL())
    return "\n".join(["#ifndef CUSTOMLIT_EXEC_CORE", "#define CUSTOMLIT_EXEC_CORE",
                      template_text("glsl/urp_defines.glsl"), prelude(), template_text("hlsl/exec_core.hlsl"),
                      *runtime_hlsl_declarations(cg.referenced_names()),  # URP's UnityInput.hlsl has them
                      *library.lines(), "#endif"]) + "\n"


def pass_source(cg, pass_name: str, keywords: frozenset[str]) -> tuple[str, dict[str, str]]:
    """The HLSL of pass ``pass_name`` exactly as the .shader ships it (``urp.pass_body``), with
    the variant's keywords defined as the pragmas would, and the files it includes."""
    spec = next(s for s in PASSES if s.name == pass_name)
    defines = [f"#define {k} 1" for k in sorted(keywords)]
    defines += [f"#define {d} 1" for d in surface_defines(cg, pass_name)]
    core = runtime_core(cg)
    files = {f"{_URP_LIBRARY}/Core.hlsl": core, f"{_URP_LIBRARY}/Lighting.hlsl": "",
             f"{_URP_LIBRARY}/LODCrossFade.hlsl": _LOD_CROSS_FADE, f"{_URP_LIBRARY}/MetaInput.hlsl": "",
             include_name(cg): lighting_include(cg)}
    scene = "\n".join(scene_hlsl_declarations(cg)) + "\n"  # both includes: one stand-in, guarded once
    for _call, (_what, _tex, inc) in SCENE_CALLS.items():
        files[inc] = "#ifndef CL_EXEC_SCENE\n#define CL_EXEC_SCENE\n" + scene + "#endif\n"
    return "\n".join([*defines, pass_body(cg, spec)]) + "\n", files


@functools.lru_cache(maxsize=64)
def _translate(source: str, files: tuple[tuple[str, str], ...], stage: str, entry: str, version: int) -> tuple:
    """glslang (HLSL, entry ``entry``) then SPIRV-Cross: (GLSL text, reflection JSON)."""
    cross = require_spirv_cross()
    with tempfile.TemporaryDirectory(prefix="customlit-hlsl-") as tmp:
        for rel, text in files:
            path = os.path.join(tmp, rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w", encoding="utf-8") as f:
                f.write(text)
        src = os.path.join(tmp, f"pass.{stage}.hlsl")
        spv = os.path.join(tmp, f"pass.{stage}.spv")
        with open(src, "w", encoding="utf-8") as f:
            f.write(source)
        r = subprocess.run([tool("glslangValidator"), "-D", "-V", "-S", stage, "-e", entry, f"-I{tmp}", src,
                            "-o", spv], capture_output=True, text=True)
        if r.returncode != 0:
            raise CustomLitError(f"glslang rejected the executed HLSL ({stage}): {_first_error(r.stdout + r.stderr)}")
        reflect = json.loads(subprocess.run([cross, spv, "--reflect"], capture_output=True, text=True,
                                            check=True).stdout)
        args = [cross, spv, "--version", str(version), "--glsl-emit-ubo-as-plain-uniforms"]
        if stage == "vert":  # the preview binds its vertex buffer by attribute name
            for inp in reflect.get("inputs", []):
                field = inp["name"].rsplit(".", 1)[-1]
                if field in _ATTRIBUTE_FIELDS:
                    args += ["--rename-interface-variable", "in", str(inp["location"]), field]
        r = subprocess.run(args, capture_output=True, text=True)
        if r.returncode != 0:
            raise CustomLitError(f"spirv-cross failed on the executed HLSL ({stage}): {r.stderr.strip()}")
    return r.stdout, reflect


def _stage_glsl(glsl: str, tag: str) -> str:
    """Give this stage's ``$Global`` struct and instance their own names: each stage declares
    only the members it reads, and GL links same-named uniforms across stages."""
    m = _STRUCT_UNIFORM.search(glsl)
    if m is None:
        return glsl
    glsl = re.sub(rf"\b{re.escape(m.group(2))}\b", f"cl_globals_{tag}", glsl)
    return re.sub(r"\b_Global\b", f"cl_Global_{tag}", glsl)


_PASS_PROGRAMS: dict[tuple, MappedProgram] = {}


def forget_pass_programs(ctx) -> None:
    """Forget the cached programs of ``ctx`` (their renderer releases them)."""
    for key in [k for k in _PASS_PROGRAMS if k[0] == id(ctx)]:
        del _PASS_PROGRAMS[key]


def pass_program(ctx, cg, pass_name: str, keywords: frozenset[str]) -> MappedProgram:
    """The linked program of the shipped HLSL of one pass variant (vertex and fragment)."""
    source, files = pass_source(cg, pass_name, keywords)
    key = (id(ctx), _digest(source), _digest(json.dumps(sorted(files.items()))))
    if key not in _PASS_PROGRAMS:
        version = min(int(ctx.version_code), 450)
        items = tuple(sorted(files.items()))
        vert, vref = _translate(source, items, "vert", "vert", version)
        frag, fref = _translate(source, items, "frag", "frag", version)
        vert, frag = _stage_glsl(vert, "v"), _stage_glsl(frag, "f")
        prog = ctx.program(vertex_shader=vert, fragment_shader=frag)
        names: dict[str, list[str]] = {}
        matrices = {**matrix_members(vert), **matrix_members(frag)}
        for text, ref in ((vert, vref), (frag, fref)):
            for k, v in glsl_names(text, _combined_samplers(text, ref)).items():
                names.setdefault(k, []).extend(g for g in v if g not in names.get(k, []))
        _PASS_PROGRAMS[key] = MappedProgram(prog, names, matrices)
    return _PASS_PROGRAMS[key]


# ---- check --execute: the forward pass's variants rendered in both languages -----------------

#: Per pixel and channel: agreement within this relative difference (of the larger magnitude,
#: at least FLOOR) counts as the same value.
REL = 1e-5
FLOOR = 1e-6
#: Both languages sum the same products in the same order (the GLSL dialect prints mul in the
#: shape SPIR-V gives HLSL's, emit/glsl.py), so no pixel may differ by more than REL: before that,
#: a last-bit difference of a shadow, lightmap or LUT coordinate moved a filter weight by the
#: texel count times an ulp (up to 2e-4, and 6e-3 for skin's deep scattering, on shadow edges).


@dataclass(frozen=True)
class Execution:
    """One forward variant rendered in both languages."""

    keywords: frozenset[str]
    max_rel: float  # the largest relative difference (0: bit for bit; inf: not executed)
    identical: float  # fraction of pixel channels bit for bit
    differing_pixels: int  # pixels with a channel beyond REL
    pixels: int
    error: str | None = None  # why the HLSL did not run (glslang, SPIRV-Cross or the driver)

    @property
    def verdict(self) -> str:
        if self.error is not None:
            return f"FAILED ({self.error})"
        return "agree" if self.max_rel <= REL else "DIFFER"


def compare_frames(glsl: np.ndarray, hlsl: np.ndarray) -> tuple[float, float, int]:
    """(largest relative difference, fraction bit for bit, pixels beyond REL) of two HDR images;
    NaN against a number is an infinite difference."""
    same = (glsl == hlsl) | (np.isnan(glsl) & np.isnan(hlsl))
    scale = np.maximum(np.maximum(np.abs(glsl), np.abs(hlsl)), FLOOR)
    with np.errstate(invalid="ignore"):
        rel = np.where(same, 0.0, np.nan_to_num(np.abs(glsl - hlsl) / scale, nan=np.inf))
    return float(rel.max()), float(same.mean()), int((rel.max(axis=-1) > REL).sum())
