"""The graph's number literals as uniforms, so that a ``watch`` save that changes only numbers
draws with the program linked before.

On llvmpipe most of a save is the driver compiling the changed ForwardLit program at its first
draw (LLVM code generation of the whole lighting loop, about a second on two busy cores), even
when the save moved one constant of the surface code (``_Smoothness * 0.8`` to ``* 0.7``), the
edit a user tuning a material makes most. Here the float literals of the graph's own code (the
``<graph>`` section the GLSL target prints: surface, vertex and custom functions) become
elements of one uniform array per stage; the program text is then the same for every value of
them, render/linked.py hands back the program linked for the first, and the renderer sets the
values before each draw. A structural edit (another node, another function) is new text and is
linked as before.

A literal is a float32 constant, and the uniform holds the same float32: the surface computes
the same numbers, except where the GL compiler would have folded a constant into an inexact
rewrite (``pow(x, 2.0)`` as ``x * x``): a few ulps of the HDR value. So this is ``watch``'s
alone (``Renderer.lift_constants``); ``preview`` draws the literal text. Lines the GLSL rules
keep constant are left alone: preprocessor lines and ``const`` declarations; a program the
driver still rejects is drawn unlifted.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, replace

import numpy as np

#: The header the GLSL target prints above the graph's own functions (targets/glsl.py).
GRAPH_SECTION = "// ---- <graph> ----"
#: A float literal (a point or an exponent), not part of a name, a swizzle or a double (``lf``).
_FLOAT = re.compile(r"(?<![\w.])(?:\d+\.\d*(?:[eE][-+]?\d+)?|\.\d+(?:[eE][-+]?\d+)?|\d+[eE][-+]?\d+)[fF]?(?![\w.])")
_STAGE_ARRAYS = {"vertex": "CL_LiftedVertex", "fragment": "CL_LiftedFragment"}


@dataclass(frozen=True)
class LiftedStage:
    text: str
    values: tuple[float, ...]


def _section_end(text: str, start: int) -> int:
    """Where the graph's functions that begin at ``start`` end: before the first top-level item
    that is not a function definition (the stage's own declarations follow them)."""
    pos = start
    while True:
        brace, semi = text.find("{", pos), text.find(";", pos)
        header = text[pos:brace] if brace >= 0 else ""
        if brace < 0 or (0 <= semi < brace) or "#" in header or "// ----" in header:
            return pos
        depth, i = 0, brace
        while i < len(text):
            depth += {"{": 1, "}": -1}.get(text[i], 0)
            if depth == 0:
                break
            i += 1
        pos = i + 1


def _lift_line(line: str, array: str, values: list[float]) -> str:
    code, sep, comment = line.partition("//")
    if code.lstrip().startswith("#") or re.search(r"\bconst\b", code):
        return line

    def element(m: re.Match) -> str:
        values.append(float(m.group(0).rstrip("fF")))
        return f"{array}[{len(values) - 1}]"

    return _FLOAT.sub(element, code) + sep + comment


def lift_stage(text: str, stage: str) -> LiftedStage:
    """``text`` with the graph section's float literals as ``CL_Lifted<Stage>[i]`` (declared
    just above the section), and their values; unchanged text when there is none."""
    head = text.find(GRAPH_SECTION)
    if head < 0:
        return LiftedStage(text, ())
    start = head + len(GRAPH_SECTION)
    end = _section_end(text, start)
    array = _STAGE_ARRAYS[stage]
    values: list[float] = []
    body = "\n".join(_lift_line(line, array, values) for line in text[start:end].split("\n"))
    if not values:
        return LiftedStage(text, ())
    declaration = f"uniform float {array}[{len(values)}];\n"
    return LiftedStage(text[:head] + declaration + text[head:start] + body + text[end:], tuple(values))


@dataclass(frozen=True)
class LiftedProgram:
    source: object  # the GLSLProgram with lifted text
    vertex: tuple[float, ...]
    fragment: tuple[float, ...]


def lift_program(source) -> LiftedProgram:
    """A ``GLSLProgram`` with both stages lifted (:func:`lift_stage`)."""
    v, f = lift_stage(source.vertex, "vertex"), lift_stage(source.fragment, "fragment")
    return LiftedProgram(replace(source, vertex=v.text, fragment=f.text), v.values, f.values)


def set_lifted(prog, lifted: LiftedProgram) -> None:
    """Write the literal values into the program's arrays (the elements it still reads: the
    driver drops the unused tail of an array)."""
    for stage, values in (("vertex", lifted.vertex), ("fragment", lifted.fragment)):
        name = _STAGE_ARRAYS[stage]
        if values and name in prog:
            uniform = prog[name]
            n = getattr(uniform, "array_length", len(values))
            uniform.write(np.asarray(values[:n], dtype="f4").tobytes())


class LiftedPrograms:
    """A renderer's lifted programs: which literal values each of its program keys draws with."""

    def __init__(self) -> None:
        self._lifted: dict[tuple, LiftedProgram] = {}
        #: id(GL program) -> the values last written into it (what its next draw computes with).
        self.current: dict[int, tuple[float, ...]] = {}

    def program(self, linked, ctx, key: tuple, source) -> object:
        """The linked program of ``source`` lifted (through ``linked``, a LinkedPrograms), or of
        ``source`` itself when it has no literal or the driver rejects the lifted text."""
        lifted = lift_program(source)
        self._lifted.pop(key, None)
        if lifted.vertex or lifted.fragment:
            try:
                prog = linked.program(ctx, lifted.source)
            except RuntimeError:  # e.g. a literal GLSL wants constant: draw the text as printed
                return linked.program(ctx, source)
            self._lifted[key] = lifted
            return prog
        return linked.program(ctx, source)

    def apply(self, key: tuple, prog) -> object:
        """``prog`` with the values of ``key``'s graph written (a no-op for an unlifted one)."""
        lifted = self._lifted.get(key)
        if lifted is not None:
            set_lifted(prog, lifted)
            self.current[id(prog)] = lifted.vertex + lifted.fragment
        return prog

    def forget(self) -> None:
        """Let go of the values of graphs the renderer no longer keeps."""
        self._lifted.clear()
