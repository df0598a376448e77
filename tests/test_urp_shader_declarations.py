"""What the ``.shader`` declares for Unity, as Unity reads it: the shader path and the file it
names, property types in the Properties block and the cbuffer, the blend a premultiplied surface
needs (and the diffuse it scales), and the [Toggle] that switches each material keyword."""

from __future__ import annotations

import re

import numpy as np

from conftest import ROOT
from customlit.compile.pipeline import compile_graph
from customlit.graph.loader import load_graph_text
from customlit.targets.urp import urp_output

LIT_GRAPH = """\
customlit: 1
shader: {shader}
lighting: {{model: lit}}
properties:
  _BaseColor: {{type: color, default: [1, 1, 1, 1]}}
inputs:
  BaseColor: _BaseColor.rgb
"""


def test_shader_path_with_spaces_names_the_file_without_them(run_cli, write, tmp_path):
    g = write("hero.yaml", LIT_GRAPH.format(shader='"Studio/Skin Hero"'))
    code, _, err = run_cli("build", g, "--out", tmp_path / "out")
    assert code == 0, err
    text = (tmp_path / "out" / "SkinHero.shader").read_text()
    assert 'Shader "Studio/Skin Hero"' in text.splitlines()[:4]  # after the generated-by and stamp lines
    # name: still wins, and URP's own kind of path ("Universal Render Pipeline/Lit") is accepted.
    g2 = write("named.yaml", LIT_GRAPH.format(shader='"Universal Render Pipeline/My Lit"') + "name: MyLit\n")
    assert run_cli("build", g2, "--out", tmp_path / "out2")[0] == 0
    head = (tmp_path / "out2" / "MyLit.shader").read_text().splitlines()[:4]
    assert 'Shader "Universal Render Pipeline/My Lit"' in head
    code, out, err = run_cli("check", g, "--variants", "default")
    assert code == 0, out + err


INT_GRAPH = """\
customlit: 1
shader: CustomLit/IntProp
lighting: {model: lit}
properties:
  _Bands: {type: int, default: 3}
inputs:
  BaseColor: "float3(frac(uv0.x * _Bands), 0.5, 0.5)"
"""


def test_int_property_is_an_int_in_the_cbuffer(run_cli, write, tmp_path):
    g = write("int.yaml", INT_GRAPH)
    shader = urp_output(compile_graph(load_graph_text(INT_GRAPH, str(g)))).shader
    assert '_Bands("Bands", Integer) = 3' in shader
    cbuffers = re.findall(r"CBUFFER_START\(UnityPerMaterial\)(.*?)CBUFFER_END", shader, re.S)
    assert len(cbuffers) == 6 and all(re.search(r"^\s*int _Bands;$", c, re.M) for c in cbuffers)  # with MotionVectors
    code, out, err = run_cli("check", g, "--variants", "default")
    assert code == 0, out + err
    # The preview binds the int uniform (moderngl refuses a float for an int uniform).
    code, _, err = run_cli("preview", g, "--scene", ROOT / "scenes" / "sphere.yaml", "--out", tmp_path / "p.png",
                           "--size", 16, 16)
    assert code == 0, err


# model: custom needs its functions; the smallest: Lambert and SH ambient.
_CUSTOM = ("{model: custom, light: 'return BaseColor * light.color * saturate(dot(N, light.direction));', "
           "indirect: 'return BaseColor * bakedGI * occlusion;'}")


def _graph(model: str, blend: str, extra: str = "") -> str:
    lighting = _CUSTOM if model == "custom" else f"{{model: {model}}}"
    return (f"customlit: 1\nshader: CustomLit/Blend_{model}_{blend}\nlighting: {lighting}\n"
            f"surface: {{blend: {blend}, zwrite: false}}\n{extra}")


def test_premultiply_scales_the_diffuse_by_alpha_like_urp():
    """URP's Premultiply (Blend One OneMinusSrcAlpha) multiplies the diffuse by alpha, not the
    specular; the probe runs the shipped forward code, compared with the numpy reference."""
    import customlit
    from customlit.reference.lit import direct_brdf_specular, initialize_brdf_data

    rng = np.random.default_rng(7)
    n = 4096
    N = np.tile([[0.0, 0.0, 1.0]], (n, 1))
    V = rng.normal(size=(n, 3))
    V[:, 2] = np.abs(V[:, 2]) + 0.2
    L = rng.normal(size=(n, 3))
    L[:, 2] = np.abs(L[:, 2]) + 0.1
    V /= np.linalg.norm(V, axis=1, keepdims=True)
    L /= np.linalg.norm(L, axis=1, keepdims=True)
    s = {"N": N, "V": V, "L": L, "light_color": np.ones((n, 3)), "BaseColor": rng.uniform(0, 1, (n, 3)),
         "Metallic": rng.uniform(0, 1, n), "Smoothness": rng.uniform(0, 0.9, n), "Alpha": rng.uniform(0, 1, n)}
    got = customlit.probe(load_graph_text(_graph("lit", "premultiply"), "pm.yaml"), s)
    opaque = customlit.probe(load_graph_text(_graph("lit", "alpha"), "a.yaml"), s)
    brdf = initialize_brdf_data(s["BaseColor"], s["Metallic"], s["Smoothness"])
    nol = np.clip((N * L).sum(1, keepdims=True), 0, 1)
    want = (brdf.diffuse * s["Alpha"][:, None] + brdf.specular * direct_brdf_specular(brdf, N, L, V)) * nol
    big = np.abs(want) > 1e-3
    assert np.max(np.abs(got - want)[big] / np.abs(want)[big]) < 1e-3
    assert np.max(np.abs(got - want)[~big]) < 1e-5
    assert np.mean(np.abs(opaque - got)) > 0.01  # alpha blending does not premultiply


def test_premultiply_is_honoured_by_every_model_and_compiles(run_cli, write):
    from customlit.defs.models import MODELS

    for model in sorted(MODELS):
        text = _graph(model, "premultiply")
        out = urp_output(compile_graph(load_graph_text(text, f"{model}.yaml")))
        forward = out.shader.split('Name "ForwardLit"')[1].split("ENDHLSL")[0]
        assert "Blend One OneMinusSrcAlpha" in forward and "#define CL_ALPHA_PREMULTIPLY" in forward
        assert "CL_PremultiplyDiffuse(s.Alpha)" in out.include, f"model '{model}' ignores premultiply"
        other = urp_output(compile_graph(load_graph_text(_graph(model, "alpha"), f"{model}.yaml"))).shader
        assert "CL_ALPHA_PREMULTIPLY" not in other
    for model in ("lit", "unlit"):
        g = write(f"pm_{model}.yaml", _graph(model, "premultiply"))
        code, stdout, err = run_cli("check", g, "--variants", "default")
        assert code == 0, stdout + err


def test_material_keywords_get_a_toggle_with_the_graph_default():
    """Unity switches a material keyword only through a property: hair.yaml's _MICRO_SHADOW
    (default: on) must come with [Toggle(_MICRO_SHADOW)] ... = 1, or every new material has it off."""
    hair = urp_output(compile_graph(load_graph_text((ROOT / "graphs" / "hair.yaml").read_text(),
                                                    str(ROOT / "graphs" / "hair.yaml")))).shader
    props = hair.split("Properties")[1].split("SubShader")[0]
    assert props.count("[Toggle(_MICRO_SHADOW)]") == 1
    assert '[Toggle(_MICRO_SHADOW)] _MicroShadow("Micro Shadow", Float) = 1' in props
    # The graph's own keywords get the same switch, with their default; a global multi_compile
    # (set by scripts) gets none, and a keyword the graph already switches gets no second one.
    text = _graph("lit", "opaque", """\
properties:
  _Wet: {type: toggle, keyword: _WET, default: on}
keywords:
  _MICRO_SHADOW: {default: off}
  _RIM_LIGHT: {kind: multi_compile, default: on}
  _WET: {kind: shader_feature}
  _WEATHER: {kind: multi_compile, scope: global}
""")
    props = urp_output(compile_graph(load_graph_text(text, "kw.yaml"))).shader.split("SubShader")[0]
    assert '[Toggle(_MICRO_SHADOW)] _MicroShadow("Micro Shadow", Float) = 0' in props
    assert '[Toggle(_RIM_LIGHT)] _RimLight("Rim Light", Float) = 1' in props
    assert props.count("Toggle(_WET)") == 1 and "Toggle(_WEATHER)" not in props
    assert '_MicroShadowStrength("Micro Shadow Strength", Range(0, 1)) = 1' in props


def test_keyword_toggle_name_taken_is_an_error():
    import pytest

    from customlit.errors import CustomLitError

    text = _graph("lit", "opaque", "properties:\n  _RimLight: {type: float}\nkeywords:\n  _RIM_LIGHT: {}\n")
    with pytest.raises(CustomLitError) as e:
        compile_graph(load_graph_text(text, "kw.yaml"))
    assert e.value.pos.line == 8 and "needs a material toggle" in e.value.message
    assert "{type: toggle, keyword: _RIM_LIGHT}" in e.value.format()
