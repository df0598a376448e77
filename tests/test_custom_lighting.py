"""lighting: {model: custom}: graph-written functions in the shared light loop, graphs/toon.yaml
probed against its independent numpy reference, the keyword lines of lit, positioned errors."""

from __future__ import annotations

import re

import numpy as np
import pytest
from probe_tolerance import LIT_TOLERANCE, assert_probe_matches

import customlit
from conftest import ROOT
from customlit.defs.urp import PROFILES
from customlit.reference.toon import load_ramp, toon_direct, toon_indirect

TOON = str(ROOT / "graphs" / "toon.yaml")
LIT = str(ROOT / "graphs" / "lit.yaml")
RAMP = str(ROOT / "textures" / "toon_ramp.png")


def _unit(a):
    return a / np.linalg.norm(a, axis=-1, keepdims=True)


def random_samples(n: int, seed: int = 11) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    N = _unit(rng.normal(size=(n, 3)))
    V = _unit(rng.normal(size=(n, 3)))
    V = np.where((V * N).sum(1, keepdims=True) < 0, -V, V)  # the camera sees the front
    return {"N": N, "V": V, "L": _unit(rng.normal(size=(n, 3))), "light_color": rng.uniform(0.2, 3.0, (n, 3)),
            "attenuation": rng.uniform(0.0, 1.0, n), "BaseColor": rng.uniform(0, 1, (n, 3)),
            "SpecularColor": rng.uniform(0, 1, (n, 3)), "Glossiness": rng.uniform(1.0, 128.0, n),
            "SpecularBands": rng.uniform(1.0, 4.0, n), "RimColor": rng.uniform(0, 1, (n, 3)),
            "RimPower": rng.uniform(0.5, 8.0, n)}


def adversarial_samples() -> dict[str, np.ndarray]:
    """Grazing N.L = N.V = 0, L = -V (H degenerate: SafeNormalize of zero), L = N = V (the peak of
    every band and the ramp's last texel), L = -N (the ramp's first texel), colours 0 and 1,
    one band, a very sharp highlight."""
    z, x, y = np.eye(3)[2], np.eye(3)[0], np.eye(3)[1]
    tilt = _unit(np.array([0.0, 1e-3, 1.0]))
    rows = []
    for V, L in ((z, z), (z, tilt), (x, y), (x, -x), (z, -z), (tilt, tilt), (_unit(np.array([1.0, 0, 1e-6])), z),
                 (z, _unit(np.array([1.0, 0.0, -1e-7]))), (z, x)):
        for color in (0.0, 1.0):
            for gloss, bands in ((1.0, 1.0), (48.0, 2.0), (512.0, 3.0)):
                rows.append((V, L, color, gloss, bands))
    n = len(rows)
    return {"N": np.tile(z, (n, 1)), "V": np.array([r[0] for r in rows]), "L": np.array([r[1] for r in rows]),
            "light_color": np.ones((n, 3)), "attenuation": np.ones(n),
            "BaseColor": np.array([[r[2]] * 3 for r in rows]), "SpecularColor": np.array([[r[2]] * 3 for r in rows]),
            "Glossiness": np.array([r[3] for r in rows]), "SpecularBands": np.array([r[4] for r in rows]),
            "RimColor": np.array([[r[2]] * 3 for r in rows]), "RimPower": np.full(n, 4.0)}


def reference(s):
    return toon_direct(s["N"], s["V"], s["L"], s["light_color"], s["attenuation"], s["BaseColor"], load_ramp(RAMP),
                       specular_color=s["SpecularColor"], glossiness=s["Glossiness"], bands=s["SpecularBands"],
                       rim_color=s["RimColor"], rim_power=s["RimPower"])


@pytest.mark.parametrize("kind", ["random", "adversarial"])
def test_toon_probe_matches_its_reference(kind):
    s = random_samples(100_000) if kind == "random" else adversarial_samples()
    got = customlit.probe(TOON, s)
    assert got.shape == (len(s["N"]), 3) and got.dtype == np.float32
    want = reference(s)
    assert_probe_matches(got, want, LIT_TOLERANCE)
    assert (got >= 0).all()
    if kind == "random":  # the samples do reach every band of the ramp and of the highlight
        ramp = load_ramp(RAMP)
        assert len(np.unique(np.round(ramp, 6), axis=0)) == 3
        assert (want > 1.0).any() and (want < 0.05).any()


def test_toon_indirect_matches_its_reference():
    s = random_samples(20_000, seed=3)
    rng = np.random.default_rng(4)
    occ = rng.uniform(0, 1, 20_000)
    sh = rng.uniform(0.0, 0.3, (9, 3))
    sh[0] += 0.8
    got = customlit.probe(TOON, {"N": s["N"], "V": s["V"], "BaseColor": s["BaseColor"], "Occlusion": occ},
                          indirect=True, sh=sh)
    assert_probe_matches(got, toon_indirect(s["N"], s["BaseColor"], occ, sh), LIT_TOLERANCE)


def test_the_reference_is_not_the_probe_of_something_else():
    """The reference's terms each matter: dropping the rim or the bands moves it past tolerance."""
    s = random_samples(2_000, seed=5)
    got = customlit.probe(TOON, s)
    no_rim = dict(s, RimColor=np.zeros_like(s["RimColor"]))
    with pytest.raises(AssertionError):
        assert_probe_matches(got, reference(no_rim), LIT_TOLERANCE)
    unbanded = toon_direct(s["N"], s["V"], s["L"], s["light_color"], s["attenuation"], s["BaseColor"],
                           load_ramp(RAMP), specular_color=s["SpecularColor"], glossiness=s["Glossiness"],
                           bands=1e6, rim_color=s["RimColor"], rim_power=s["RimPower"])
    with pytest.raises(AssertionError):
        assert_probe_matches(got, unbanded, LIT_TOLERANCE)


def test_ramp_png_is_reproducible():
    from tools.toon_ramp import HEIGHT, WIDTH, png_bytes

    assert png_bytes() == (ROOT / "textures" / "toon_ramp.png").read_bytes()
    assert load_ramp(RAMP).shape == (WIDTH, 3) and HEIGHT >= 1


# ---- the light loop and its variants ----------------------------------------------------------


@pytest.mark.parametrize("profile", list(PROFILES))
def test_custom_model_has_the_keyword_lines_of_lit(profile):
    from customlit.compile.pipeline import PASSES, compile_graph
    from customlit.graph.loader import load_graph
    from customlit.targets.variants import pass_keyword_lines

    toon = compile_graph(load_graph(TOON), profile)
    lit = compile_graph(load_graph(LIT), profile)
    assert not toon.graph.keywords and not lit.graph.keywords
    for spec in PASSES:
        assert pass_keyword_lines(toon, spec.name) == pass_keyword_lines(lit, spec.name), spec.name
    assert len(pass_keyword_lines(toon, "ForwardLit")) > 10  # the URP lines are there, not an empty match


def test_custom_include_wraps_the_graph_functions_in_the_light_loop(tmp_path, run_cli):
    code, _out, err = run_cli("build", TOON, "--out", tmp_path, "--werror")
    assert code == 0, err
    inc = (tmp_path / "CustomToonLighting.hlsl").read_text()
    shader = (tmp_path / "Toon.shader").read_text()
    assert '#include "CustomToonLighting.hlsl"' in shader
    assert (tmp_path / "Textures" / "toon_ramp.png").read_bytes() == (ROOT / "textures" / "toon_ramp.png").read_bytes()
    # Only the names a body reads are parameters: shared ports, declared ports by name, setup outputs, inputs.
    assert "half3 CL_CustomLight(float3 BaseColor, float Glossiness, float3 RimColor, float SpecularBands, " \
           "float3 SpecularColor, float rimMask, Light light, half3 N, half3 V)" in inc
    assert "void CL_CustomSetup(float RimPower, half3 N, half3 V, out float rimMask)" in inc
    assert "half3 CL_CustomIndirect(float3 BaseColor, half3 bakedGI, half occlusion)" in inc
    for needle in ("GetMainLight(inputData.shadowCoord, inputData.positionWS, shadowMask)", "LIGHT_LOOP_BEGIN",
                   "_FORWARD_PLUS", "IsMatchingLightLayer", "_ADDITIONAL_LIGHTS_VERTEX", "CL_MicroShadow",
                   "MixRealtimeAndBakedGI", "CreateAmbientOcclusionFactor"):
        assert needle in inc, needle
    assert "float4 _RampTex_TexelSize;" in shader  # read only by the light function, still declared


def test_custom_model_without_setup_is_lambert(write):
    """A custom Lambert: no setup, the smallest model; probed against N.L by hand. Under
    premultiply it sees BaseColor x Alpha, as every built-in model's diffuse."""
    g = write("lambert.yaml", LAMBERT)
    rng = np.random.default_rng(2)
    n = 4096
    N, L = _unit(rng.normal(size=(n, 3))), _unit(rng.normal(size=(n, 3)))
    base, c, a = rng.uniform(0, 1, (n, 3)), rng.uniform(0, 2, (n, 3)), rng.uniform(0, 1, n)
    got = customlit.probe(str(g), {"N": N, "V": N, "L": L, "light_color": c, "attenuation": a, "BaseColor": base})
    want = base * c * a[:, None] * np.clip((N * L).sum(1), 0, 1)[:, None]
    assert_probe_matches(got, want, LIT_TOLERANCE)
    pm = write("lambert_pm.yaml", LAMBERT + "surface: {blend: premultiply}\n")
    alpha = rng.uniform(0, 1, n)
    got = customlit.probe(str(pm), {"N": N, "V": N, "L": L, "light_color": c, "attenuation": a, "BaseColor": base,
                                    "Alpha": alpha})
    assert_probe_matches(got, want * alpha[:, None], LIT_TOLERANCE)


LAMBERT = """\
customlit: 1
shader: Test/Lambert
lighting:
  model: custom
  light: |
    return BaseColor * light.color * (light.distanceAttenuation * light.shadowAttenuation
                                      * saturate(dot(N, light.direction)));
  indirect: {body: "return BaseColor * bakedGI * occlusion;"}
properties:
  _BaseColor: {type: color, default: [1, 1, 1, 1]}
inputs:
  BaseColor: _BaseColor.rgb
"""


def test_micro_shadow_reaches_a_custom_model(write):
    g = write("lambert_ms.yaml", LAMBERT + "keywords:\n  _MICRO_SHADOW: {kind: shader_feature, default: on}\n")
    n = 256
    N = np.tile([0.0, 0.0, 1.0], (n, 1))
    L = _unit(np.column_stack([np.linspace(0, 1, n), np.zeros(n), np.ones(n)]))
    s = {"N": N, "V": N, "L": L, "light_color": np.ones((n, 3)), "BaseColor": np.ones((n, 3)),
         "Occlusion": np.full(n, 0.3)}
    # The keyword defaults to on, so the probe (as the preview) runs with it unless told otherwise.
    plain = customlit.probe(str(g), s, variant={"_MICRO_SHADOW": False})
    shadowed = customlit.probe(str(g), s)
    assert np.array_equal(shadowed, customlit.probe(str(g), s, keywords={"_MICRO_SHADOW"}))
    nol = L[:, 2]
    micro = np.clip(nol + 2 * 0.3 ** 2 - 1, 0, 1)  # Uncharted 4's, strength 1
    assert_probe_matches(shadowed, plain * micro[:, None], LIT_TOLERANCE)


# ---- bad input: positioned errors ------------------------------------------------------------

BASE = """\
customlit: 1
shader: Test/Bad
lighting:
  model: custom
  ports:
    Gloss: {type: float, default: 8.0}
  setup:
    outputs: {NoV: float}
    body: |
      NoV = saturate(dot(N, V));
  light:
    body: |
      half NoL = saturate(dot(N, light.direction));
      return BaseColor * light.color * NoL * NoV;
  indirect:
    body: |
      return BaseColor * bakedGI * occlusion;
properties:
  _Ramp: {type: texture2d, default: white}
inputs:
  Gloss: 4.0
"""

# (name, replace this, with this, line, col, message fragment, hint fragment or None)
ERRORS = [
    ("body_syntax", "half NoL = saturate", "half NoL = = saturate", 13, 18, "", None),
    ("unknown_name", "* NoL * NoV;", "* NoL * Nov;", 14, 46, "Nov", "NoV"),
    ("unknown_name_builtin", "* NoL * NoV;", "* NoL * uv0.x;", 14, 46, "uv0", "connect uv0 to it"),
    ("wrong_type", "return BaseColor * light.color * NoL * NoV;", "return light;", 14, 14, "Light", None),
    ("missing_return", "      return BaseColor * light.color * NoL * NoV;\n", "      NoL += 1.0;\n", 13, 7,
     "must return a half3 on every path", "return"),
    ("unknown_port_type", "{type: float, default: 8.0}", "{type: flaot, default: 8.0}", 6, 19, "'flaot'",
     "float3"),
    ("matrix_port_type", "{type: float, default: 8.0}", "{type: float3x3}", 6, 19, "float3x3", None),
    ("shared_port", "Gloss: {type", "BaseColor: {type", 6, 5, "every lit model has", "inputs"),
    ("port_is_builtin", "Gloss: {type", "uv0: {type", 6, 5, "builtin", None),
    ("port_is_vertex_port", "Gloss: {type", "VertexOffset: {type", 6, 5, "vertex-stage port", "inputs"),
    ("port_is_input", "Gloss: {type", "N: {type", 6, 5, "lighting function input", None),
    ("port_is_property", "Gloss: {type", "_Ramp: {type", 6, 5, "graph property", None),
    ("port_is_intrinsic", "Gloss: {type", "dot: {type", 6, 5, "intrinsic", None),
    ("output_collides_with_port", "outputs: {NoV: float}", "outputs: {Gloss: float}", 8, 15, "already a port", None),
    ("output_never_assigned", "NoV = saturate(dot(N, V));", "half k = saturate(dot(N, V));", 10, 7,
     "never assigns output 'NoV'", "NoV = "),
    ("local_redeclares_input", "half NoL = saturate", "half N = saturate", 13, 7, "input of the light", None),
    ("bad_default", "{type: float, default: 8.0}", "{type: float3, default: \"float2(1.0, 2.0)\"}", 6, 37,
     "float2", None),
    ("default_not_constant", "default: 8.0}", "default: _Gloss}", 6, 35, "_Gloss", "constant"),
    ("missing_light", "  light:\n    body: |\n      half NoL = saturate(dot(N, light.direction));\n"
     "      return BaseColor * light.color * NoL * NoV;\n", "", 4, 3, "needs a 'light' function", None),
    ("light_without_body", "  light:\n    body: |", "  light:\n    bdy: |", 12, 5, "unknown key 'bdy'", "body"),
    ("options_on_custom", "  model: custom\n", "  model: custom\n  options: {diffuse: lambert}\n", 5, 13,
     "has no options", None),
    ("sections_on_lit", "  model: custom\n", "  model: lit\n", 5, 3, "belongs to lighting: {model: custom}", None),
    ("unknown_section", "  setup:\n", "  setpu:\n", 7, 3, "unknown key 'setpu'", "setup"),
    ("input_of_another_function", "* NoL * NoV;", "* NoL * bakedGI;", 14, 46, "bakedGI", "input of the indirect"),
    ("texture_misused", "* NoL * NoV;", "* NoL * _Ramp;", 14, 46, "Texture2D", None),
]


@pytest.mark.parametrize("name,old,new,line,col,msg,hint", ERRORS, ids=[e[0] for e in ERRORS])
def test_bad_custom_lighting_is_a_positioned_error(name, old, new, line, col, msg, hint, write, run_cli, tmp_path):
    assert old in BASE, name
    g = write(f"{name}.yaml", BASE.replace(old, new, 1))
    out = tmp_path / "out"
    code, _stdout, err = run_cli("build", g, "--out", out)
    assert code == 2, err
    assert "Traceback" not in err
    first = err.strip().splitlines()[0]
    m = re.match(rf"{re.escape(str(g))}:(\d+):(\d+): error: (.*)", first)
    assert m, first
    assert (int(m.group(1)), int(m.group(2))) == (line, col), first
    assert msg in m.group(3), first
    if hint is not None:
        assert hint in err, err
    assert not out.exists()


def test_yaml_key_order_does_not_change_the_output(write):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.targets.urp import urp_output

    text = (ROOT / "graphs" / "toon.yaml").read_text()
    lines = text.splitlines(keepends=True)
    start = next(i for i, ln in enumerate(lines) if ln.startswith("    SpecularColor:"))
    swapped = lines[:start] + lines[start:start + 5][::-1] + lines[start + 5:]
    assert swapped != lines and sorted(swapped) == sorted(lines)
    a = write("textures/toon_ramp.png", "")  # the graph names ../textures/toon_ramp.png
    a.write_bytes((ROOT / "textures" / "toon_ramp.png").read_bytes())
    g = write("graphs/toon.yaml", "".join(swapped))
    one = urp_output(compile_graph(load_graph(TOON)))
    two = urp_output(compile_graph(load_graph(str(g))))
    assert one.include == two.include and one.shader.replace("toon.yaml", "") == two.shader.replace("toon.yaml", "")


def test_the_base_of_the_error_cases_builds(write, run_cli, tmp_path):
    g = write("good.yaml", BASE)
    code, _out, err = run_cli("build", g, "--out", tmp_path / "out")
    assert code == 0, err


def test_probe_cli_evaluates_a_custom_model(run_cli, tmp_path):
    s = random_samples(500, seed=9)
    np.savez(tmp_path / "in.npz", **s)
    code, _out, err = run_cli("probe", TOON, "--inputs", tmp_path / "in.npz", "--out", tmp_path / "out.npy")
    assert code == 0, err
    assert_probe_matches(np.load(tmp_path / "out.npy"), reference(s), LIT_TOLERANCE)


def test_toon_compiles_in_both_languages(run_cli):
    """The default variant of every pass through glslang (GLSL and HLSL against the URP stub) and
    the GL driver; `check --variants pairwise` over every profile is the slow, complete form."""
    code, out, err = run_cli("check", TOON, "--variants", "default")
    assert code == 0, out + err
    assert "0 failed" in out


# ---- through the real light loop: the preview -------------------------------------------------

SHADOW_SCENE = """\
customlit_scene: 1
mesh:
  - {type: sphere, radius: 0.5, translate: [0, 1.0, 0]}
  - {type: plane, size: 4, subdivisions: 4}
ground: {type: plane, size: 1, translate: [0, -60, 0], albedo: [0, 0, 0]}  # out of view
camera: {position: [0, 3.2, 3.2], target: [0, 0.3, 0], fov: 40}
lights:
  - {type: directional, intensity: 1.0, direction: [0.1, -1.0, 0.05], shadows: hard,
     shadow: {resolution: 1024, depth_bits: 24, bias: [1.0, 1.0], distance: 8}}
  - {type: point, color: [1, 1, 1], intensity: 1.0, position: [1.5, 0.4, 1.5], range: 3, shadows: off}
ambient: {color: [0, 0, 0]}
tonemap: none
background: [0, 0, 0]
"""

# Writes each light's terms into its own channel: red the main light's shadow (only the main light
# is directional here), green the point light's distance attenuation.
PROBE_LIGHTS = """\
customlit: 1
shader: Test/LightTerms
lighting:
  model: custom
  light: |
    half directional = step(0.99, light.distanceAttenuation) * step(light.distanceAttenuation, 1.01);
    return half3(directional * light.shadowAttenuation, (1.0 - directional) * light.distanceAttenuation, 0.0);
  indirect: {body: "return half3(0.0, 0.0, 0.0);"}
inputs: {}
"""


def test_the_light_loop_hands_shadows_and_additional_lights_to_the_custom_functions(write):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.render.preview import Renderer, scene_keywords
    from customlit.render.scene_yaml import load_scene

    scene = load_scene(str(write("shadow.yaml", SHADOW_SCENE)))
    cg = compile_graph(load_graph(str(write("terms.yaml", PROBE_LIGHTS))))
    r = Renderer(scene, (160, 160))
    kws = scene_keywords(scene)
    assert {"_MAIN_LIGHT_SHADOWS", "_ADDITIONAL_LIGHTS"} <= kws
    off = r.render(cg, kws - {"_MAIN_LIGHT_SHADOWS", "_ADDITIONAL_LIGHTS"}).hdr
    ours = np.abs(off[..., 0] - 1.0) < 1e-6  # without the shadow variant every pixel of the graph reads 1
    assert ours.mean() > 0.3
    assert np.abs(off[..., 1][ours]).max() == 0.0  # no additional-light variant: no point light
    on = r.render(cg, kws).hdr
    shadow = on[..., 0][ours]
    # The sphere's shadow on the plane: some pixels fully shadowed, most fully lit.
    assert (shadow < 0.02).mean() > 0.02 and (shadow > 0.98).mean() > 0.5
    assert (on[..., 1][ours] > 0.05).mean() > 0.02  # the point light reaches the plane through LIGHT_LOOP


def test_a_compiler_error_in_a_lighting_function_points_at_its_yaml_line():
    """``check`` maps a GLSL compiler message on a line of the graph's light function back to the
    body statement it was printed from (the function sits in the program's library text)."""
    from customlit.check import graph_position
    from customlit.compile.pipeline import compile_graph
    from customlit.emit.glsl import GLSL
    from customlit.graph.loader import load_graph
    from customlit.ir.custom_model import graph_functions
    from customlit.targets.glsl import glsl_programs

    cg = compile_graph(load_graph(TOON))
    frag = glsl_programs(cg, only="ForwardLit")["ForwardLit"].fragment
    lines = frag.splitlines()
    row = next(i for i, ln in enumerate(lines) if "banded = " in ln) + 1  # 1-based, as compilers count
    ps = cg.passes["ForwardLit"]
    functions = [*ps.custom_functions, ps.function, *graph_functions(cg.library)]
    assert {f.name for f in graph_functions(cg.library)} == {"CL_CustomSetup", "CL_CustomLight", "CL_CustomIndirect"}
    pos, text = graph_position(f"ERROR: 0:{row}: 'frac' : sabotaged", frag, "0", functions, GLSL())
    yaml_row = next(i for i, ln in enumerate((ROOT / "graphs" / "toon.yaml").read_text().splitlines())
                    if "half banded = " in ln) + 1
    assert pos is not None and pos.file == TOON and pos.line == yaml_row, pos
    assert text == "'frac' : sabotaged"


def test_preview_sets_texel_size_of_graph_textures_as_unity_does():
    """Unity fills NAME_TexelSize = (1/w, 1/h, w, h) for a texture property; the toon's light
    function reads it to stay on the ramp's texel centres, so the preview must set it too."""
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.render.preview import Renderer, scene_keywords
    from customlit.render.scene_yaml import load_scene
    from tools.toon_ramp import HEIGHT, WIDTH

    scene = load_scene(str(ROOT / "scenes" / "sphere.yaml"))
    cg = compile_graph(load_graph(TOON))
    r = Renderer(scene, (32, 32))
    prog = r.program(cg, "ForwardLit", frozenset(scene_keywords(scene)))
    r.material_uniforms(prog, cg, 0)
    assert prog["_RampTex_TexelSize"].value == pytest.approx((1 / WIDTH, 1 / HEIGHT, WIDTH, HEIGHT))


def test_a_keyword_tested_in_a_lighting_function_is_used(write, run_cli, tmp_path):
    """#if defined(KW) in a light body: no 'has no effect' warning, and each variant compiles."""
    g = write("kw.yaml", LAMBERT.replace("  light: |\n    return BaseColor", "  light: |\n"
              "    #if defined(_WARM)\n    return half3(1.0, 0.8, 0.6) * BaseColor * light.color;\n    #endif\n"
              "    return BaseColor", 1) + "keywords:\n  _WARM: {kind: shader_feature, default: off}\n")
    code, _out, err = run_cli("build", g, "--out", tmp_path / "out", "--werror")
    assert code == 0, err
    assert "#if defined(_WARM)" in (tmp_path / "out" / "CustomLambertLighting.hlsl").read_text()
    code, out, err = run_cli("check", g, "--variants", "each", "--language", "glsl")
    assert code == 0 and out.strip().endswith(" 0 failed"), out + err


def test_a_custom_model_takes_the_vertex_stage_ports(write, run_cli, tmp_path):
    g = write("sway.yaml", LAMBERT.replace("inputs:\n  BaseColor: _BaseColor.rgb\n",
                                           "inputs:\n  BaseColor: _BaseColor.rgb\n"
                                           "  VertexOffset: \"float3(0.1 * sin(time), 0.0, 0.0)\"\n"))
    assert "VertexOffset" in g.read_text()
    code, _out, err = run_cli("build", g, "--out", tmp_path / "out", "--werror")
    assert code == 0, err
    shader = (tmp_path / "out" / "Lambert.shader").read_text()
    assert shader.count("sin(") >= 5  # every pass's vertex stage moves the vertex
    code, out, err = run_cli("check", g, "--variants", "default")
    assert code == 0 and out.strip().endswith(" 0 failed"), out + err
