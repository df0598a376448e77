"""One function prints the pruned library for a set of roots (issue 10 item 3):
``targets/library.print_library``, used by the URP include, the GLSL programs, the probe and the
benchmark kernels."""

from __future__ import annotations

import pathlib
import re

from customlit.emit.glsl import GLSL
from customlit.emit.hlsl import HLSL
from customlit.lang.checker import Checker
from customlit.lang.parser import parse_module
from customlit.targets.library import glsl_uniforms, print_library, target_modules

SRC = pathlib.Path(__file__).resolve().parent.parent / "src" / "customlit"

A = """float A1(float x) { return saturate(x); }
float A2(float x) { return x * 2.0; }
float A2(float2 x) { return x.x; }
"""
B = """float B1(float x) { return A2(x) + fmod(x, 2.0); }
float B2(float x) { return A1(x); }
"""


def _modules():
    a, b = parse_module(A, "lib/a.hlsl"), parse_module(B, "lib/b.hlsl")
    checker = Checker()
    checker.add_module(a)
    checker.add_module(b)
    return [a, b]


def test_keeps_what_the_roots_reach_with_every_overload():
    text = print_library(_modules(), {"B1"}, HLSL())
    names = [(m, re.findall(r"^float (\w+)\((\w+)", "\n".join(body), re.M)) for m, body in text.sections]
    assert names == [("lib/a.hlsl", [("A2", "float"), ("A2", "float2")]), ("lib/b.hlsl", [("B1", "float")])]
    assert text.helpers == ()


def test_a_module_left_empty_has_no_section():
    text = print_library(_modules(), {"A1"}, HLSL())
    assert [m for m, _ in text.sections] == ["lib/a.hlsl"]
    assert "A2" not in "\n".join(text.lines())


def test_dialect_helpers_are_those_the_printed_code_calls_and_come_first():
    reach_b1 = print_library(_modules(), {"B1"}, GLSL())
    assert any("cl_fmod" in h for h in reach_b1.helpers)
    assert not any("cl_saturate" in h for h in reach_b1.helpers)  # only A1 calls saturate, pruned
    lines = reach_b1.lines()
    assert lines[: len(reach_b1.helpers)] == list(reach_b1.helpers)
    both = print_library(_modules(), {"B1", "B2"}, GLSL())
    assert any("cl_saturate" in h for h in both.helpers)


def test_headers_wrap_each_section():
    text = print_library(_modules(), {"B1"}, HLSL())
    lines = text.lines(lambda name: f"// ---- {name}")
    assert lines[0] == "// ---- lib/a.hlsl" and lines.count("") >= 2
    assert lines[lines.index("// ---- lib/b.hlsl") - 1] == ""
    # Without a header the sections run on, with no separators of their own.
    assert text.lines() == [ln for _m, body in text.sections for ln in body]


def test_each_target_prints_its_modules():
    library = {name: parse_module("", name) for name in ("runtime", "features", "textures", "surface", "lit.hlsl")}
    assert [m.name for m in target_modules(library, "urp")] == ["surface", "lit.hlsl"]
    assert [m.name for m in target_modules(library, "glsl")] == ["runtime", "textures", "surface", "lit.hlsl"]


def test_glsl_uniforms_spell_glsl_types():
    assert glsl_uniforms([("float4", "_BaseColor"), ("float", "_Smoothness"), ("int", "_Count")]) == \
        ["uniform vec4 _BaseColor;", "uniform float _Smoothness;", "uniform int _Count;"]


def test_no_other_module_prunes_the_library_itself():
    """Pruning and printing the library happens in targets/library.py only: a target, the probe or
    a benchmark that assembles it again would drift (the reason for this module)."""
    offenders = []
    for path in sorted(SRC.rglob("*.py")):
        rel = path.relative_to(SRC).as_posix()
        if rel in ("targets/library.py", "ir/specialize.py"):
            continue
        text = path.read_text(encoding="utf-8")
        if re.search(r"\b(reachable_functions|prune_items)\(", text):
            offenders.append(rel)
    assert offenders == []
