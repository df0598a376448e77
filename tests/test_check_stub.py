"""The stub tree cut to what a pass can reach (check_stub.py): only whole functions nothing
can name are blanked, every line keeps its number, and a check against the cut tree gives the
full tree's verdicts, failures included."""

from __future__ import annotations

import importlib
import os

import pytest

import customlit
from customlit import check_distinct
from customlit.check import hlsl_defines, stub_root
from customlit.check_glslang import Stage
from customlit.check_stub import cut_tree, function_spans, macro, reachable, stub_files

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LIT = os.path.join(ROOT, "graphs", "lit.yaml")

REGULAR = """\
// A(): not a definition
half One() { return 1; }
real3 Unpack(real4 packed, real scale = 1.0)
{
#if defined(X)
    return packed.xyz * scale;
#else
    return packed.xyz;
#endif
}
float4 Frag(float4 p : SV_Position) : SV_Target
{
    { float x = One(); }
    return p; /* } */
}
"""


def test_regular_definitions_are_found_with_their_lines_and_names():
    spans = {s.name: s for s in function_spans(REGULAR)}
    assert set(spans) == {"One", "Unpack", "Frag"}
    assert (spans["One"].first, spans["One"].last) == (1, 1)
    assert (spans["Unpack"].first, spans["Unpack"].last) == (2, 9)  # default argument, #if inside
    assert (spans["Frag"].first, spans["Frag"].last) == (10, 14)  # a nested block, a '}' in a comment
    assert "One" in spans["Frag"].names and "scale" in spans["Unpack"].names


@pytest.mark.parametrize("text", [
    "#if A\nhalf F(float a)\n#else\nhalf F(float2 a)\n#endif\n{\n    return 0;\n}\n",  # a header split by #if
    "half F() {\n#if A\n    return 1; }\n#else\n    return 0; }\n#endif\n",  # a body split by #if
    "void F() {} void G() {}\n",  # two on one line
    "float x; half F() { return 0; }\n",  # not on a line of its own
    "struct S { float a; };\nstatic const float k[2] = { 1, 2 };\n",  # no function at all
    "CBUFFER_END\nhalf F() { return 0; }\n",  # a header that may be a macro's tail
])
def test_irregular_text_is_kept_whole(text):
    assert [s.name for s in function_spans(text) if s.name == "F" or s.name == "G"] == []


def test_a_pasting_macro_reaches_the_functions_it_can_name():
    m = macro("LOAD", "(type, var) CL_Load_##type(meta_##var, var)")
    assert m.prefixes == {"CL_Load_", "meta_"} and "type" not in m.names and not m.any_name
    assert macro("CAT", "(a, b) a##b").any_name
    assert macro("TEX", "(name) name##_ST.xy").suffixes == {"_ST"}


def test_the_cut_tree_keeps_every_line_and_blanks_only_unreachable_functions():
    files = stub_files(stub_root())
    kept = reachable(files, ["float4 frag() : SV_Target { return SampleSH(half3(0, 0, 1)).xyzz; }"])
    assert "SampleSH" in kept and "GetShadowFade" not in kept
    cut = cut_tree(stub_root(), ["float4 frag() : SV_Target { return SampleSH(half3(0, 0, 1)).xyzz; }"])
    assert set(cut) == {f.path for f in files}
    blanked = 0
    for f in files:
        old, new = f.text.split("\n"), cut[f.path].split("\n")
        assert len(old) == len(new)
        gone = {s.name for s in f.spans if s.name not in kept}
        for s in f.spans:
            region = new[s.first:s.last + 1]
            assert all(not ln for ln in region) == (s.name in gone), (f.path, s.name)
        changed = [n for n, (a, b) in enumerate(zip(old, new, strict=True)) if a != b]
        assert all(any(s.first <= n <= s.last and s.name in gone for s in f.spans) for n in changed)
        blanked += len(gone)
    assert blanked > 50  # a pass that calls one function leaves most of the tree blank


def test_a_call_the_rest_of_the_tree_never_makes_keeps_its_function():
    files = stub_files(stub_root())
    assert "GetShadowFade" not in reachable(files, ["half4 frag() : SV_Target { return 1; }"])
    kept = reachable(files, ["half4 frag() : SV_Target { return GetShadowFade(float3(0, 0, 0)); }"])
    assert {"GetShadowFade", "GetMainLightShadowFade"} <= kept  # and what it calls


def test_every_lit_hlsl_variant_gets_the_full_trees_verdict(pool, tmp_path, monkeypatch):
    monkeypatch.setenv("CUSTOMLIT_CACHE_DIR", str(tmp_path / "cache"))
    from customlit.api import _compile_all, _Errors, _profile
    from customlit.targets.check_plan import plan

    (cg,), _w, _n = _compile_all([LIT], _profile(None), False, _Errors())
    files = check_distinct._hlsl_files(cg)
    check_distinct.write_files(str(tmp_path), files)
    sources = dict(files)
    stages = {"cut": [], "full": []}
    units = [u for u in plan(cg, "pairwise", None) if u.language == "hlsl"]
    for u in units:
        for stage in ("vert", "frag"):
            for tree, root in (("cut", str(tmp_path / check_distinct.STUB)), ("full", stub_root())):
                stages[tree].append(Stage("hlsl", stage, sources[f"{u.pass_name}.hlsl"], entry=stage,
                                          defines=tuple(hlsl_defines(u, cg.profile.stub_version)),
                                          include_dirs=(root, str(tmp_path)), folder=str(tmp_path)))
    verdicts = {tree: [r[2].ok for r in pool.map("compile", st, chunk=16)] for tree, st in stages.items()}
    assert verdicts["cut"] == verdicts["full"] and all(verdicts["full"]) and len(units) > 40


@pytest.mark.parametrize("call, ok", [("GetShadowFade(input.positionWS)", True),
                                      ("GetShadowFade(input.positionWS, 1.0)", False)])
def test_a_call_to_a_function_nothing_else_calls_is_checked_as_against_the_full_tree(tmp_path, monkeypatch, call, ok):
    """The lighting include, under LIGHTMAP_ON only, calls a stub function nothing else calls:
    rightly (every variant passes) or with one argument too many (exactly the LIGHTMAP_ON
    variants fail, with glslang's message)."""
    monkeypatch.setenv("CUSTOMLIT_CACHE_DIR", str(tmp_path / "cache"))
    import customlit.targets.urp as urp

    real = urp.lighting_include

    def calling(cg):
        return real(cg).replace("\nhalf3 CalculateLighting(", "\n#if defined(LIGHTMAP_ON)\n"
                                f"float CustomLitTestFade(InputData input) {{ return {call}; }}\n"
                                "#endif\nhalf3 CalculateLighting(", 1)

    monkeypatch.setattr(urp, "lighting_include", calling)
    check = importlib.import_module("customlit.check")  # the module ('customlit.check' is also the API's function)
    again = []  # variants compiled one by one against the full tree (check.py), after failing the cut one
    one_by_one = check.compile_hlsl_stage
    monkeypatch.setattr(check, "compile_hlsl_stage", lambda *a, **k: again.append(a) or one_by_one(*a, **k))
    result = customlit.check(LIT, variants="pairwise", language="hlsl")
    failed = [r for r in result.results if not r.ok]
    lightmapped = [r for r in result.results if "LIGHTMAP_ON" in r.keywords]
    assert lightmapped
    if ok:
        assert not failed and not again  # the cut tree kept the function: no variant needed the full one
    else:
        assert [(r.pass_name, r.keywords) for r in failed] == [(r.pass_name, r.keywords) for r in lightmapped]
        assert all("GetShadowFade" in r.message for r in failed), failed[0].message
