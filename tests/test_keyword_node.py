"""The Keyword node (issue 11, item 2): boolean and enum material keywords that branch the graph,
compiled to #if blocks in exactly the passes that read them, declared per the graph's keywords:,
switched by a [Toggle]/[KeywordEnum] property, counted and compiled by variants/check, previewed."""

from __future__ import annotations

import itertools
import re

import numpy as np
import pytest
from test_preview_variants import declared_keywords

from conftest import ROOT
from customlit.compile.pipeline import PASSES, compile_graph
from customlit.defs.urp import variant_count
from customlit.errors import CustomLitError
from customlit.graph.loader import load_graph, load_graph_text
from customlit.targets.glsl import glsl_programs
from customlit.targets.urp import urp_output
from customlit.targets.variants import material_keywords_on, pass_keyword_lines, pass_variant, select

KEYWORD = ROOT / "graphs" / "keyword.yaml"
LIT = ROOT / "graphs" / "lit.yaml"
TINTS = ("_TINT_WARM", "_TINT_COOL", "_TINT_MONO")


@pytest.fixture(scope="module")
def cg():
    return compile_graph(load_graph(str(KEYWORD)))


@pytest.fixture(scope="module")
def shader(cg):
    return urp_output(cg).shader


def _pass_text(shader: str, name: str) -> str:
    start = shader.index(f'Name "{name}"')
    end = shader.find('Name "', start + 1)
    return shader[start:end if end > 0 else len(shader)]


def _surface(text: str) -> str:
    return text[text.index("CustomLitSurface CL_Surface"):text.index("return surface;")]


# ---- the .shader ---------------------------------------------------------------------------------

def test_keyword_lines_are_declared_in_exactly_the_passes_that_read_them(shader):
    kws = declared_keywords(shader)
    lit = declared_keywords(urp_output(compile_graph(load_graph(str(LIT)))).shader)
    own = {"_DETAIL", *TINTS}
    # _DETAIL feeds NormalTS (DepthNormals) and BaseColor (ForwardLit, Meta); _TINT only BaseColor.
    assert kws["ForwardLit"] - lit["ForwardLit"] == own
    assert kws["Meta"] - lit["Meta"] == own
    assert kws["DepthNormals"] - lit["DepthNormals"] == {"_DETAIL"}
    assert kws["ShadowCaster"] == lit["ShadowCaster"] and kws["DepthOnly"] == lit["DepthOnly"]
    forward = _pass_text(shader, "ForwardLit")
    assert "#pragma shader_feature_local_fragment _DETAIL\n" in forward
    # An enum has no off value: one of its keywords is always on, as for Unity's KeywordEnum.
    assert "#pragma shader_feature_local_fragment _TINT_WARM _TINT_COOL _TINT_MONO\n" in forward
    for name in ("ShadowCaster", "DepthOnly"):
        assert "_DETAIL" not in _pass_text(shader, name) and "_TINT" not in _pass_text(shader, name)


def test_toggle_and_keyword_enum_properties(shader):
    props = shader.split("SubShader")[0]
    assert '[Toggle(_DETAIL)] _Detail("Detail", Float) = 1' in props
    # KeywordEnum makes PROPERTY_ENTRY (upper-cased) keywords: _Tint + Cool -> _TINT_COOL.
    assert '[KeywordEnum(Warm, Cool, Mono)] _Tint("Tint", Float) = 0' in props
    text = KEYWORD.read_text().replace("default: WARM", "default: MONO")
    other = urp_output(compile_graph(load_graph_text(text, str(KEYWORD)))).shader
    assert '[KeywordEnum(Warm, Cool, Mono)] _Tint("Tint", Float) = 2' in other


def test_multi_compile_and_stage_follow_the_keywords_entry():
    text = KEYWORD.read_text().replace(
        "_TINT:   {kind: shader_feature,", "_TINT:   {kind: multi_compile, stage: all,").replace(
        "_DETAIL: {kind: shader_feature,", "_DETAIL: {kind: multi_compile,")
    shader = urp_output(compile_graph(load_graph_text(text, str(KEYWORD)))).shader
    forward = _pass_text(shader, "ForwardLit")
    assert "#pragma multi_compile_local _TINT_WARM _TINT_COOL _TINT_MONO\n" in forward
    assert "#pragma multi_compile_local_fragment _ _DETAIL\n" in forward


def test_if_blocks_compute_each_branch_inside_it(shader):
    forward = _surface(_pass_text(shader, "ForwardLit"))
    tint = forward[forward.index("float3 tint;"):]
    assert re.search(r"#if defined\(_TINT_WARM\)\n\s*tint = .*\n\s*#elif defined\(_TINT_COOL\)\n\s*tint = .*\n"
                     r"\s*#else\n\s*tint = float3\(dot\(|#else\n\s*tint = dot\(", tint), tint
    # 'height' is read only by the On branch of 'shade': it is computed inside that branch.
    shade = forward[forward.index("float shade;"):forward.index("float3 tint;")]
    on, off = shade.split("#else")
    assert "#if defined(_DETAIL)" in on and "float height = sin(phase.x) * sin(phase.y);" in on
    assert "height" not in off and "shade = 1.0;" in off
    # 'phase' is shared by two Keyword nodes in ForwardLit: computed once, before both blocks...
    assert forward.index("float2 phase") < forward.index("#if defined(_DETAIL)")
    # ...while in DepthNormals only 'bump' reads it, so it moves into bump's branch.
    normals = _surface(_pass_text(shader, "DepthNormals"))
    assert normals.index("#if defined(_DETAIL)") < normals.index("float2 phase") < normals.index("#else")
    assert "_TINT" not in normals and "shade" not in normals


def test_keyword_node_whose_branches_fold_to_one_value_tests_nothing(write):
    g = write("same.yaml", """\
customlit: 1
shader: Test/Same
lighting: {model: lit}
keywords:
  _SAME: {}
nodes:
  pick: {type: Keyword, keyword: _SAME, On: "float3(0.5, 0.5, 0.5)", Off: [0.5, 0.5, 0.5]}
inputs:
  BaseColor: pick
""")
    cg = compile_graph(load_graph(str(g)))
    shader = urp_output(cg).shader
    assert "_SAME)" not in shader.split("SubShader")[1] and "#pragma shader_feature_local_fragment _SAME" not in shader


# ---- variants and check --------------------------------------------------------------------------

def test_variants_command_counts_the_keyword_lines(run_cli, cg):
    lit = compile_graph(load_graph(str(LIT)))
    code, out, _err = run_cli("variants", KEYWORD, LIT)
    assert code == 0
    counts = dict(re.findall(r"^\s+(\w+)\s+([\d,]+) variants", out, re.M)[:5])
    factor = {"ForwardLit": 6, "ShadowCaster": 1, "DepthOnly": 1, "DepthNormals": 2, "Meta": 6}
    for spec in PASSES:
        base = variant_count(pass_keyword_lines(lit, spec.name))
        assert int(counts[spec.name].replace(",", "")) == base * factor[spec.name], spec.name


def test_pairwise_plan_compiles_every_combination_of_the_graph_keywords(cg):
    """Every pair of values of two lines appears in the pairwise set, so with two graph keywords
    every (_DETAIL, _TINT) combination is compiled, in every pass that declares them; 'each'
    compiles every value at least once."""
    for spec in PASSES:
        lines = pass_keyword_lines(cg, spec.name)
        own = [ln for ln in lines if set(ln.values) & {"_DETAIL", *TINTS}]
        combos = set(itertools.product(*[ln.values for ln in own]))
        for mode, needed in (("pairwise", combos), ("each", {(v,) for ln in own for v in ln.values})):
            seen = set()
            for variant in select(lines, mode):
                picked = tuple(next((v for v in ln.values if v in variant), "_") for ln in own)
                seen |= {picked} if mode == "pairwise" else {(v,) for v in picked}
            assert needed <= seen, (spec.name, mode, needed - seen)


def test_check_each_compiles_every_keyword_value(run_cli):
    code, out, err = run_cli("check", KEYWORD, "--variants", "each")
    assert code == 0, out + err
    assert re.search(r"(\d+) variants compiled, 0 failed", out)


@pytest.mark.parametrize("profile", ("urp14", "urp17.1"))
def test_check_pairwise_both_languages_every_profile(run_cli, profile):
    """The issue's bar for a new sample graph: pairwise in both languages and every URP profile
    (urp17: test_check.py's pairwise run over every sample graph)."""
    code, out, err = run_cli("check", KEYWORD, "--variants", "pairwise", "--profile", profile)
    assert code == 0 and ", 0 failed" in out, out + err


def test_check_keywords_compiles_every_keyword_variant(run_cli, cg):
    """--variants keywords: the full product of the graph's keyword values in each pass (the URP
    lines off): 6 in ForwardLit and Meta, 2 in DepthNormals, 1 in the others (MotionVectors
    too), both languages.
    (The pairwise test above compiles these combinations under every profile.)"""
    from customlit.check import plan

    units = plan(cg, "keywords")
    per_pass = {spec.name: {u.keywords for u in units if u.pass_name == spec.name} for spec in PASSES}
    assert per_pass["ForwardLit"] == per_pass["Meta"] == {frozenset(c) for c in itertools.product(
        ("_DETAIL",), TINTS)} | {frozenset({t}) for t in TINTS}
    assert per_pass["DepthNormals"] == {frozenset(), frozenset({"_DETAIL"})}
    assert per_pass["ShadowCaster"] == per_pass["DepthOnly"] == {frozenset()}
    assert {u.keywords for u in units if u.pass_name == "MotionVectors"} == {frozenset()}
    code, out, err = run_cli("check", KEYWORD, "--variants", "keywords")
    assert code == 0 and "34 variants compiled, 0 failed" in out, out + err


def test_glsl_programs_compile_each_branch(cg):
    """The preview's GLSL for each keyword value defines exactly that keyword and keeps the code."""
    progs = {kw: glsl_programs(cg, {"ForwardLit": {"_DETAIL", kw}}, only="ForwardLit")["ForwardLit"]
             for kw in TINTS}
    for kw, prog in progs.items():
        assert f"#define {kw}\n" in prog.fragment and "#if defined(_TINT_WARM)" in prog.fragment


# ---- material defaults and the preview -----------------------------------------------------------

def test_material_default_and_overrides_pick_the_variant(cg):
    assert material_keywords_on(cg) == {"_DETAIL", "_TINT_WARM"}
    assert material_keywords_on(cg, {"_TINT_COOL": True, "_DETAIL": False}) == {"_TINT_COOL"}
    assert pass_variant(cg, "Meta", set()) == {"_DETAIL", "_TINT_WARM"}
    # With no entry on (an override turning the default off), Unity draws the line's first value.
    assert pass_variant(cg, "Meta", set(), {"_TINT_WARM": False}) == {"_DETAIL", "_TINT_WARM"}
    assert pass_variant(cg, "DepthNormals", set(), {"_TINT_MONO": True}) == {"_DETAIL"}
    assert pass_variant(cg, "ShadowCaster", set()) == frozenset()
    mono = compile_graph(load_graph_text(KEYWORD.read_text().replace("default: WARM", "default: MONO"), str(KEYWORD)))
    assert pass_variant(mono, "ForwardLit", set()) >= {"_DETAIL", "_TINT_MONO"}


def test_preview_pixels_follow_the_keyword_values(cg):
    from customlit.render.preview import Renderer, scene_keywords
    from customlit.render.scene_yaml import load_scene

    scene = load_scene(str(ROOT / "scenes" / "sphere.yaml"))
    r = Renderer(scene, (64, 64))
    kws = scene_keywords(scene)
    frames = {name: r.render(cg, kws, over) for name, over in (
        ("default", None), ("explicit", {"_DETAIL": True, "_TINT_WARM": True}),
        ("flat", {"_DETAIL": False}), ("cool", {"_TINT_COOL": True}), ("mono", {"_TINT_MONO": True}))}
    assert frames["default"].keywords >= {"_DETAIL", "_TINT_WARM"}
    assert "_DETAIL" not in frames["flat"].keywords and "_TINT_COOL" in frames["cool"].keywords
    np.testing.assert_array_equal(frames["default"].hdr, frames["explicit"].hdr)
    img = {k: f.hdr[..., :3] for k, f in frames.items()}
    for other in ("flat", "cool", "mono"):
        assert np.abs(img[other] - img["default"]).max() > 0.05, other
    centre = (slice(24, 40), slice(24, 40))
    warm, cool, mono = (img[k][centre].mean(axis=(0, 1)) for k in ("default", "cool", "mono"))
    assert warm[0] > warm[2] and cool[2] > cool[0]  # the tint's hue
    assert abs(mono[0] - mono[2]) < 0.05 * mono.mean()  # grey
    # Off removes the bumps: the flat sphere's shading varies less from pixel to pixel.
    rough = lambda a: np.abs(np.diff(a[centre].mean(axis=2), axis=0)).mean()  # noqa: E731
    assert rough(img["flat"]) < rough(img["default"])


def test_preview_cli_variant_names(run_cli, tmp_path):
    out = tmp_path / "k.png"
    code, stdout, err = run_cli("preview", KEYWORD, "--scene", ROOT / "scenes" / "sphere.yaml", "--size", "24", "24",
                                "--out", out, "--variant", "_TINT_MONO=on")
    assert code == 0 and "_TINT_MONO" in stdout + err and out.exists(), stdout + err
    code, stdout, err = run_cli("preview", KEYWORD, "--scene", ROOT / "scenes" / "sphere.yaml", "--out", out,
                                "--variant", "_TINT=on")
    assert code == 2 and "enum keyword" in err and "_TINT_COOL=on" in err and "Traceback" not in err


# ---- CustomFunction #if on graph keywords --------------------------------------------------------

CF = """\
customlit: 1
shader: Test/KeywordCF
lighting: {model: lit}
properties:
  _BaseColor: {type: color, default: [0.5, 0.5, 0.5, 1]}
keywords:
  _GLOW: {default: off}
  _LOOK: {entries: [A, B]}
nodes:
  glow:
    type: CustomFunction
    inputs: {C: _BaseColor.rgb}
    outputs: {Out: float3}
    body: |
      #if defined(_GLOW)
      Out = C * 2.0;
      #else
      Out = float3(0.0, 0.0, 0.0);
      #endif
  look: {type: Keyword, keyword: _LOOK, A: glow, B: "glow * 0.5"}
inputs:
  BaseColor: _BaseColor.rgb
  Emission: look
"""


def test_custom_function_if_on_a_graph_keyword(write, run_cli):
    g = write("cf.yaml", CF)
    cg = compile_graph(load_graph(str(g)))
    kws = declared_keywords(urp_output(cg).shader)
    # Emission is read by ForwardLit and Meta only: the CustomFunction's keyword is declared there.
    for name in ("ForwardLit", "Meta"):
        assert {"_GLOW", "_LOOK_A", "_LOOK_B"} <= kws[name]
    for name in ("ShadowCaster", "DepthOnly", "DepthNormals"):
        assert not kws[name] & {"_GLOW", "_LOOK_A", "_LOOK_B"}
    # The call is read by both branches of 'look', so it runs before the #if block.
    meta = _surface(_pass_text(urp_output(cg).shader, "Meta"))
    assert meta.index("CF_glow(") < meta.index("#if defined(_LOOK_A)")
    code, out, err = run_cli("check", g, "--variants", "each")
    assert code == 0, out + err


def test_custom_function_read_by_one_branch_runs_inside_it(write):
    text = CF.replace('B: "glow * 0.5"', 'B: "_BaseColor.rgb * 0.5"')
    cg = compile_graph(load_graph_text(text, "cf.yaml"))
    meta = _surface(_pass_text(urp_output(cg).shader, "Meta"))
    block = meta[meta.index("#if defined(_LOOK_A)"):meta.index("#else", meta.index("#if defined(_LOOK_A)"))]
    assert "float3 glow;" in block and "CF_glow(" in block


# ---- errors -------------------------------------------------------------------------------------

HEAD = """\
customlit: 1
shader: Test/KeywordErr
lighting: {model: lit}
keywords:
  _DETAIL: {default: on}
  _TINT: {entries: [WARM, COOL, MONO], default: COOL}
nodes:
"""


def _error(text: str) -> CustomLitError:
    with pytest.raises(CustomLitError) as e:
        compile_graph(load_graph_text(text, "kw.yaml"))
    return e.value


@pytest.mark.parametrize("node, line, col, message, hint", [
    ("  k: {type: Keyword, keyword: _DETAL, On: 1.0, Off: 0.0}", 8, 31, "unknown keyword '_DETAL'", "_DETAIL"),
    ("  k: {type: Keyword, keyword: _WEAR, On: 1.0, Off: 0.0}", 8, 31, "'_WEAR' has no entry under keywords:",
     "{_WEAR: {kind: shader_feature"),
    ("  k: {type: Keyword, keyword: _MAIN_LIGHT_SHADOWS, On: 1.0, Off: 0.0}", 8, 31, "URP's own", "keywords:"),
    ("  k: {type: Keyword, keyword: _TINT_COOL, WARM: 1.0}", 8, 31, "one entry of the enum keyword '_TINT'",
     "keyword: _TINT"),
    ("  k: {type: Keyword, On: 1.0, Off: 0.0}", 8, 3, "missing 'keyword'", "keyword: _DETAIL"),
    ("  k: {type: Keyword, keyword: 3, On: 1.0, Off: 0.0}", 8, 31, "keyword must be an identifier", "keyword"),
    ("  k: {type: Keyword, keyword: _TINT, WARM: 1.0, COOL: 0.5}", 8, 3, "missing input 'MONO'",
     "MONO: <value"),
    ("  k: {type: Keyword, keyword: _DETAIL, On: 1.0}", 8, 3, "missing input 'Off'", "Off:"),
    ("  k: {type: Keyword, keyword: _DETAIL, On: 1.0, Of: 0.0}", 8, 49, "has no input 'Of'", "did you mean 'Off'"),
    ("  k: {type: Keyword, keyword: _TINT, WARM: 1.0, COOL: 0.5, MONO: 0.2, GREEN: 0.0}", 8, 71,
     "has no input 'GREEN'", "entries of _TINT: WARM, COOL, MONO"),
    ("  k: {type: Keyword, keyword: _DETAIL, On: tangentToWorld, Off: 0.0}", 8, 44, "is a float3x3",
     "scalars or vectors"),
])
def test_keyword_node_errors_are_positioned(node, line, col, message, hint):
    text = HEAD + node + "\ninputs:\n  BaseColor: k\n"
    err = _error(text)
    assert (err.pos.line, err.pos.col) == (line, col), err.format()
    assert message in err.message, err.format()
    assert hint in err.format(), err.format()


@pytest.mark.parametrize("entry, message", [
    ("[WARM, 2COOL]", "entry '2COOL' of keyword '_TINT' is not an identifier"),
    ("[WARM, COOL-ISH]", "not an identifier"),
    ("[WARM, ON]", "reads as the boolean true"),
    ("[WARM, warm]", "repeats the entry"),
    ("[WARM]", "needs 2 to 9"),
    ("WARM", "must be a list"),
])
def test_enum_entry_errors_are_positioned(entry, message):
    text = HEAD.replace("[WARM, COOL, MONO], default: COOL", entry) + "  k: {type: Constant, value: 1.0}\n" \
        "inputs:\n  BaseColor: k\n"
    with pytest.raises(CustomLitError) as e:
        load_graph_text(text, "kw.yaml")
    assert message in e.value.message and e.value.pos.line == 6, e.value.format()


def test_enum_declaration_errors():
    head = HEAD.replace("nodes:\n", "")
    err = _error(head.replace("default: COOL", "default: BLUE") + "inputs:\n  BaseColor: [1, 1, 1]\n")
    assert "default 'BLUE' of keyword '_TINT' is not one of its entries" in err.message and err.pos.line == 6
    clash = head.replace("  _DETAIL: {default: on}\n", "  _TINT_COOL: {default: on}\n")
    err = _error(clash + "inputs:\n  BaseColor: [1, 1, 1]\n")
    assert "and '_TINT_COOL' both declare the Unity keyword '_TINT_COOL'" in err.message
    taken = head.replace("keywords:", "properties:\n  _Tint: {type: float}\nkeywords:")
    err = _error(taken + "inputs:\n  BaseColor: [1, 1, 1]\n")
    assert "needs the material property '_Tint'" in err.message and err.pos.line == 8
    toggle = head.replace("keywords:", "properties:\n  _Sw: {type: toggle, keyword: _TINT}\nkeywords:")
    with pytest.raises(CustomLitError) as e:
        load_graph_text(toggle + "inputs:\n  BaseColor: [1, 1, 1]\n", "kw.yaml")
    assert "an enum keyword" in e.value.message and e.value.pos.line == 5


def test_mismatched_input_types_follow_the_dynamic_vector_rule():
    """Shader Graph's dynamic vector: the narrowest input sets the type (a wider one is truncated,
    with a warning), a scalar splats."""
    text = HEAD + '  k: {type: Keyword, keyword: _DETAIL, On: "float3(1.0, 0.5, 0.25)", Off: "uv0"}\n' \
        "inputs:\n  BaseColor: \"float3(k, 1.0)\"\n"
    cg = compile_graph(load_graph_text(text, "kw.yaml"))
    v = cg.passes["ForwardLit"].ir.values["k"]
    assert str(v.ty) == "float2"
    assert any("truncated to .xy" in w.message and w.pos.line == 8 for w in cg.warnings)
    splat = HEAD + '  k: {type: Keyword, keyword: _DETAIL, On: "float3(1.0, 0.5, 0.25)", Off: 0.5}\n' \
        "inputs:\n  BaseColor: k\n"
    cg = compile_graph(load_graph_text(splat, "kw.yaml"))
    assert str(cg.passes["ForwardLit"].ir.values["k"].ty) == "float3"
    assert not [w for w in cg.warnings if "truncated" in w.message]


def test_cli_error_exit_code_and_no_output(run_cli, write, tmp_path):
    g = write("bad.yaml", HEAD + "  k: {type: Keyword, keyword: _DETAL, On: 1.0, Off: 0.0}\ninputs:\n  BaseColor: k\n")
    out = tmp_path / "out"
    code, _stdout, err = run_cli("build", g, "--out", out)
    assert code == 2 and f"{g}:8:31: error: unknown keyword '_DETAL'" in err and "Traceback" not in err
    assert not out.exists()


def test_unused_keyword_warning_knows_keyword_nodes():
    text = HEAD + "  k: {type: Keyword, keyword: _DETAIL, On: 1.0, Off: 0.0}\ninputs:\n  BaseColor: k\n"
    cg = compile_graph(load_graph_text(text, "kw.yaml"))
    msgs = [w.message for w in cg.warnings]
    assert not any("'_DETAIL' has no effect" in m for m in msgs)
    assert any("'_TINT' has no effect" in m for m in msgs)


def test_cse_merges_a_value_two_branches_compute_and_hoists_it():
    """Two nodes computing the same expression, one in each branch, are one value: computed once,
    before the #if (each variant computes it once either way)."""
    text = HEAD + """\
  a1: {type: Expression, expr: "sin(uv0.x * 7.0)"}
  a2: {type: Expression, expr: "sin(uv0.x * 7.0)"}
  b1: {type: Expression, expr: "cos(uv0.y * 5.0)"}
  k: {type: Keyword, keyword: _DETAIL, On: "a1 * 2.0 + b1", Off: "a2 * 3.0"}
inputs:
  BaseColor: k
"""
    surface = _surface(_pass_text(urp_output(compile_graph(load_graph_text(text, "kw.yaml"))).shader, "ForwardLit"))
    assert surface.count("sin(uv0.x * 7.0)") == 1
    assert surface.index("sin(uv0.x * 7.0)") < surface.index("#if defined(_DETAIL)")
    on = surface[surface.index("#if defined(_DETAIL)"):surface.index("#else")]
    assert "cos(uv0.y * 5.0)" in on  # only On reads b1


def test_vertex_only_keyword_read_by_the_surface_is_an_error():
    text = HEAD.replace("_DETAIL: {default: on}", "_DETAIL: {default: on, stage: vertex}") + \
        "  k: {type: Keyword, keyword: _DETAIL, On: 1.0, Off: 0.0}\ninputs:\n  BaseColor: k\n"
    with pytest.raises(CustomLitError, match="vertex stage only") as exc:
        compile_graph(load_graph_text(text, "kw.yaml"))
    assert (exc.value.pos.line, exc.value.pos.col) == (5, 3) and "stage: all" in exc.value.hint
    # Read by the vertex stage only, a vertex keyword is what it should be: no warning.
    sway = HEAD.replace("_DETAIL: {default: on}", "_DETAIL: {default: on, stage: vertex}") + \
        "  k: {type: Keyword, keyword: _DETAIL, On: [0, 0.1, 0], Off: [0, 0, 0]}\ninputs:\n  VertexOffset: k\n"
    cg = compile_graph(load_graph_text(sway, "kw.yaml"))
    assert not [w for w in cg.warnings if "vertex stage only" in w.message]


NESTED = """\
customlit: 1
shader: Test/Nest
lighting: {model: lit}
properties:
  _Tex: {type: texture2d, default: white}
keywords:
  _OUTER: {default: on}
  _INNER: {entries: [A, B, C], default: B}
nodes:
  tex: {type: SampleTexture2D, texture: _Tex}
  inner: {type: Keyword, keyword: _INNER, A: tex.rgb, B: "tex.rgb * 0.5", C: 0.25}
  outer: {type: Keyword, keyword: _OUTER, On: inner, Off: [0.1, 0.2, 0.3]}
inputs:
  BaseColor: outer
"""


def test_nested_keyword_nodes_nest_their_blocks(write, run_cli):
    """A Keyword node read only by another's branch is a block inside that branch; the texture its
    entries A and B share is sampled once, inside _OUTER's On branch, never when _OUTER is off."""
    g = write("nest.yaml", NESTED)
    meta = _surface(_pass_text(urp_output(compile_graph(load_graph(str(g)))).shader, "Meta"))
    lines = [ln.strip() for ln in meta.splitlines() if ln.strip()]
    start = lines.index("#if defined(_OUTER)")
    assert lines[start + 1].startswith("float4 tex = SAMPLE_TEXTURE2D(")
    assert lines[start + 2:start + 4] == ["float3 inner;", "#if defined(_INNER_A)"]
    assert lines.index("#elif defined(_INNER_B)") < lines.index("outer = inner;") < \
        lines.index("outer = float3(0.10000000149011612, 0.20000000298023224, 0.30000001192092896);")
    assert meta.count("SAMPLE_TEXTURE2D") == 1
    code, out, err = run_cli("check", g, "--variants", "keywords", "--language", "glsl")
    assert code == 0 and "16 variants compiled, 0 failed" in out, out + err


def test_yaml_boolean_spellings_of_on_and_off_are_the_inputs():
    """YAML 1.1 reads a bare On:/Off: key as a boolean, and a tool that round-trips the file
    writes it back as true:/false:; both spellings name the inputs (given twice is an error)."""
    text = HEAD + "  k: {type: Keyword, keyword: _DETAIL, true: 1.0, false: 0.0}\ninputs:\n  BaseColor: k\n"
    cg = compile_graph(load_graph_text(text, "kw.yaml"))
    assert "#if defined(_DETAIL)" in urp_output(cg).shader
    err = _error(HEAD + "  k: {type: Keyword, keyword: _DETAIL, On: 1.0, true: 0.5, Off: 0.0}\ninputs:\n"
                 "  BaseColor: k\n")
    assert "gives input 'On' twice ('On' and 'true')" in err.message and (err.pos.line, err.pos.col) == (8, 49)


def test_custom_function_if_on_an_enum_name_or_a_misspelt_keyword_warns(write):
    """#if defined(_LOOK) never holds (Unity defines _LOOK_A or _LOOK_B), nor does a near miss of a
    declared keyword: both warn at the #if line in the YAML."""
    text = CF.replace("#if defined(_GLOW)", "#if defined(_LOOK)").replace(
        "      #else\n", "      #elif defined(_GLOWW)\n      Out = C;\n      #else\n")
    g = write("cfw.yaml", text)
    cg = compile_graph(load_graph(str(g)))
    found = {(w.pos.line, w.message.split(":")[0]) for w in cg.warnings}
    line = next(i for i, ln in enumerate(text.splitlines(), 1) if "#if defined(_LOOK)" in ln)
    assert (line, "'_LOOK' is an enum keyword") in found, cg.warnings
    assert any("'_GLOWW' is not a keyword this material declares" in w.message and "_GLOW" in w.hint
               for w in cg.warnings), cg.warnings
    # URP's own keywords and names that resemble nothing the graph declares stay quiet.
    quiet = CF.replace("#if defined(_GLOW)", "#if defined(_MAIN_LIGHT_SHADOWS) || defined(SHADER_API_MOBILE)")
    cg = compile_graph(load_graph_text(quiet, "cfq.yaml"))
    assert not [w for w in cg.warnings if "keyword this material" in w.message or "enum keyword" in w.message]
