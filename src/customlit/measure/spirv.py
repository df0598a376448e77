"""SPIR-V instruction counts after ``spirv-opt -O``, split into ALU, transcendental and texture
work: the compiler-independent cost measure the bench charts and the hand-written reference
comparison (bench/reference_shaders/) use. Counts are deterministic for a given glslang and
spirv-tools, so tests may assert on them (they are not timings)."""

from __future__ import annotations

import dataclasses
import os
import re
import subprocess
import tempfile
from collections import Counter

from customlit.tools import tool

#: GLSL.std.450 extended instructions counted as trigonometry (none in hair's angles: fast).
TRIG_OPS = ("Sin", "Cos", "Tan", "Asin", "Acos", "Atan", "Atan2")
#: Square roots: ``Normalize`` hides one inverse square root but is listed separately.
SQRT_OPS = ("Sqrt", "InverseSqrt")
#: What a GPU runs on its special-function unit rather than its ALUs.
TRANSCENDENTAL_OPS = TRIG_OPS + SQRT_OPS + ("Exp", "Exp2", "Log", "Log2", "Pow", "Normalize", "Sinh", "Cosh",
                                            "Tanh", "Asinh", "Acosh", "Atanh")
#: Core instructions that read a texture (the fetch or sample itself, not the image load before it).
TEXTURE_OPS = ("OpImageFetch", "OpImageSampleImplicitLod", "OpImageSampleExplicitLod", "OpImageSampleDrefImplicitLod",
               "OpImageSampleDrefExplicitLod", "OpImageSampleProjImplicitLod", "OpImageSampleProjExplicitLod",
               "OpImageGather", "OpImageDrefGather")


@dataclasses.dataclass(frozen=True)
class SpirvCounts:
    """Instruction counts of the optimised SPIR-V of one program."""

    total: int  # instructions inside function bodies (after -O everything is inlined into main)
    ext: dict[str, int]  # GLSL.std.450 instructions by name
    texture: int = 0  # texture reads (TEXTURE_OPS)

    @property
    def trig(self) -> int:
        return sum(self.ext.get(op, 0) for op in TRIG_OPS)

    @property
    def sqrt(self) -> int:
        return sum(self.ext.get(op, 0) for op in SQRT_OPS)

    @property
    def transcendental(self) -> int:
        return sum(self.ext.get(op, 0) for op in TRANSCENDENTAL_OPS)

    @property
    def alu(self) -> int:
        """Everything that is neither a transcendental nor a texture read."""
        return self.total - self.transcendental - self.texture

    def split(self) -> dict[str, int]:
        return {"total": self.total, "alu": self.alu, "transcendental": self.transcendental, "texture": self.texture}


def count_spirv(disassembly: str) -> SpirvCounts:
    """Count the instructions between ``OpFunction`` and ``OpFunctionEnd`` of a ``spirv-dis`` listing
    (labels excluded: they are block markers, not work)."""
    total = texture = 0
    ext: Counter[str] = Counter()
    inside = False
    for line in disassembly.splitlines():
        ops = re.findall(r"\bOp[A-Za-z0-9]+", line)
        if not ops:
            continue
        op = ops[0]
        if op == "OpFunction":
            inside = True
            continue
        if op == "OpFunctionEnd":
            inside = False
            continue
        if inside and op != "OpLabel":
            total += 1
            texture += op in TEXTURE_OPS
            if op == "OpExtInst":
                m = re.search(r"OpExtInst %\S+ %\S+ (\w+)", line)
                if m:
                    ext[m.group(1)] += 1
    return SpirvCounts(total, dict(ext), texture)


def optimized_counts(spv: str, workdir: str) -> SpirvCounts:
    """``spirv-opt -O`` the module at ``spv`` and count its disassembly."""
    opt = os.path.join(workdir, "opt.spv")
    subprocess.run([tool("spirv-opt"), "-O", spv, "-o", opt], check=True, capture_output=True)
    return count_spirv(subprocess.run([tool("spirv-dis"), opt], check=True, capture_output=True, text=True).stdout)


def glsl_fragment_counts(source: str) -> SpirvCounts:
    """Counts of a ``#version 330`` fragment shader as the GL driver gets it (customlit's preview and
    probe programs, the hand-written references): glslang's OpenGL SPIR-V front end, with locations
    and bindings assigned as a GL linker would."""
    with tempfile.TemporaryDirectory(prefix="customlit-spirv-") as tmp:
        src, spv = os.path.join(tmp, "program.frag"), os.path.join(tmp, "program.spv")
        with open(src, "w", encoding="utf-8") as f:
            f.write(source)
        r = subprocess.run([tool("glslangValidator"), "-G", "--auto-map-locations", "--auto-map-bindings", "-S", "frag",
                            src, "-o", spv], capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError(f"glslang rejected the fragment shader:\n{r.stdout}{r.stderr}")
        return optimized_counts(spv, tmp)
