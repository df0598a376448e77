"""Warnings about graphs that build but are probably not what was meant, with their exact
positions, and ``--werror`` failing on each: truncations into outputs and out of lighting
functions, a normal map read raw into NormalTS, integer division of literals, an AlphaClip the
surface never uses and a blended surface that is invisible."""

from __future__ import annotations

import pytest
from cli_errors import fails_cleanly

from conftest import ROOT
from customlit.compile.pipeline import compile_graph
from customlit.graph.loader import load_graph

HEAD = "customlit: 1\nshader: T/Warn\nlighting: {model: lit}\n"
CUSTOM = """customlit: 1
shader: T/Warn
lighting:
  model: custom
  setup:
    outputs: {m: float3}
    body: |
      m = float4(N, 1.0);
  light: |
    return float4(BaseColor * light.color * m, 1.0);
  indirect:
    body: |
      float4 ambient = float4(bakedGI, 1.0);
      return ambient * occlusion;
inputs:
  BaseColor: [1, 1, 1]
"""


def _warnings(write, text: str, name: str = "g.yaml") -> tuple[str, list[str]]:
    g = write(name, text)
    return str(g), [w.format() for w in compile_graph(load_graph(str(g))).warnings]


def _fails_under_werror(run_cli, path: str, tmp_path) -> None:
    code, _out, err = run_cli("build", path, "--out", tmp_path / "werror", "--werror")
    assert code == 2 and "--werror" in err and "Traceback" not in err
    assert not (tmp_path / "werror").exists()


# ---- Truncation into outputs and out of lighting functions -------------------------------

def test_a_custom_function_output_and_typed_input_warn_when_truncated(write, run_cli, tmp_path):
    g, got = _warnings(write, HEAD + """properties:
  _C: {type: color, default: [1, 1, 1, 1]}
nodes:
  cf:
    type: CustomFunction
    inputs: {X: {type: float3, value: _C}}
    outputs: {Out: float3}
    body: |
      float4 wide = float4(X, 1.0);
      Out = wide;
      Out *= wide;
inputs:
  BaseColor: cf
""")
    assert got == [
        f"{g}:9:39: warning: input 'X' of 'cf' takes a float3; the float4 value is truncated to .xyz "
        "(add the swizzle you mean, e.g. .xyz)",
        f"{g}:13:7: warning: output 'Out' of CustomFunction 'cf' takes a float3; the float4 value is truncated "
        "to .xyz (add the swizzle you mean, e.g. .xyz)",
        f"{g}:14:7: warning: output 'Out' of CustomFunction 'cf' takes a float3; the float4 value is truncated "
        "to .xyz (add the swizzle you mean, e.g. .xyz)",
    ]
    _fails_under_werror(run_cli, g, tmp_path)


def test_a_narrower_local_or_an_explicit_swizzle_does_not_warn(write):
    _g, got = _warnings(write, HEAD + """nodes:
  cf:
    type: CustomFunction
    inputs: {X: uv0}
    outputs: {Out: float3}
    body: |
      float4 wide = float4(X, 0.0, 1.0);
      Out = wide.xyz;
inputs:
  BaseColor: cf
""")
    assert got == []


def test_lighting_functions_warn_on_truncated_returns_and_outputs(write, run_cli, tmp_path):
    g, got = _warnings(write, CUSTOM)
    hint = "(add the swizzle you mean, e.g. .xyz)"
    assert got == [
        f"{g}:8:7: warning: output 'm' of the setup function takes a float3; the float4 value is truncated to .xyz "
        + hint,
        f"{g}:10:5: warning: the return value of the light function takes a half3; the float4 value is truncated "
        "to .xyz " + hint,
        f"{g}:14:7: warning: the return value of the indirect function takes a half3; the float4 value is "
        "truncated to .xyz " + hint,
    ]
    _fails_under_werror(run_cli, g, tmp_path)


def test_sub_graph_outputs_and_declared_ports_warn_as_before(write):
    write("sub.yaml", "customlit: 1\nsubgraph: Wide\ninputs:\n  C: {type: float3, default: [1, 1, 1]}\n"
          "outputs:\n  Out: {type: float3, value: \"float4(C, 1.0)\"}\n")
    g, got = _warnings(write, HEAD + "nodes:\n  w: {type: SubGraph, graph: sub.yaml}\ninputs:\n  BaseColor: w\n")
    assert len(got) == 1 and ":6:31: warning: output 'Out' of sub-graph 'Wide' takes a float3; the float4 value" \
        in got[0], got


# ---- A normal map read raw into NormalTS -------------------------------------------------

NORMAL = HEAD + """properties:
  _BumpMap: {type: texture2d, default: bump}
  _Packed: {type: texture2d, default: grey}
nodes:
%s
inputs:
  NormalTS: %s
"""
RAW = ("input 'NormalTS' reads the normal map '%s' without unpacking it (sample it with texture_type: normal, "
       "or pass the sample through an UnpackNormal or UnpackNormalScale node (or call))")


@pytest.mark.parametrize("nodes,edge,texture", [
    ("  n: {type: SampleTexture2D, texture: _BumpMap}", "n.RGB", "_BumpMap"),  # a bump default
    ("  n: {type: SampleTexture2D, texture: _BumpMap}", "\"n.RGBA.xyz * 2.0 - 1.0\"", "_BumpMap"),  # by hand
    # unpacked somewhere, so imported as a normal map: its raw texels are swizzled DXT5nm
    ("  n: {type: SampleTexture2D, texture: _Packed, texture_type: normal}\n"
     "  m: {type: SampleTexture2D, texture: _Packed, uv: uv0 * 2.0}", "\"normalize(n.RGB + m.RGB)\"", "_Packed"),
])
def test_a_normal_map_read_raw_into_normal_ts_warns(write, run_cli, tmp_path, nodes, edge, texture):
    g, got = _warnings(write, NORMAL % (nodes, edge))
    got = [w for w in got if "is not read by anything" not in w]  # the other texture of the table
    line, col = 10 + nodes.count("\n"), 13 + edge.startswith('"')
    assert got == [f"{g}:{line}:{col}: warning: " + RAW % texture], got
    _fails_under_werror(run_cli, g, tmp_path)


@pytest.mark.parametrize("nodes,edge", [
    ("  n: {type: SampleTexture2D, texture: _BumpMap, texture_type: normal}", "n.RGB"),
    ("  n: {type: SampleTexture2D, texture: _BumpMap}\n  u: {type: UnpackNormal, In: n.RGBA}", "u"),
    ("  n: {type: SampleTexture2D, texture: _BumpMap}\n  u: {type: UnpackNormalScale, In: n.RGBA, Scale: 0.5}",
     "u"),
    ("  n: {type: SampleTexture2D, texture: _BumpMap}", "\"UnpackNormal(n.RGBA)\""),
    ("  n: {type: SampleTexture2D, texture: _Packed}", "\"n.RGB * 2.0 - 1.0\""),  # not a normal map: data
])
def test_an_unpacked_normal_map_or_a_data_texture_does_not_warn(write, nodes, edge):
    _g, got = _warnings(write, NORMAL % (nodes, edge))
    got = [w for w in got if "is not read by anything" not in w]  # the other texture of the table
    assert got == []


# ---- Integer division of literals --------------------------------------------------------

def test_integer_division_of_literals_warns_at_the_operator(write, run_cli, tmp_path):
    g, got = _warnings(write, HEAD + """nodes:
  cf:
    type: CustomFunction
    inputs: {X: uv0.x}
    outputs: {Out: float}
    body: |
      Out = X * (1/2) + 4/2 + 1.0/2 + 1/2.0 + (7 - 2) / 3;
inputs:
  BaseColor: "float3(1, 1, 1) * (1 / 3)"
  Smoothness: cf
""")
    assert got == [
        f"{g}:10:19: warning: integer division: 1/2 is 0 in HLSL, as in the preview (make an operand a float "
        "(1.0/2 is 0.5), or write 0 if an integer was meant)",
        f"{g}:10:55: warning: integer division: 5/3 is 1 in HLSL, as in the preview (make an operand a float "
        "(5.0/3 is 1.66667), or write 1 if an integer was meant)",
        f"{g}:12:36: warning: integer division: 1/3 is 0 in HLSL, as in the preview (make an operand a float "
        "(1.0/3 is 0.333333), or write 0 if an integer was meant)",
    ]
    _fails_under_werror(run_cli, g, tmp_path)


def test_integer_division_in_a_lighting_function_warns(write):
    g, got = _warnings(write, CUSTOM.replace("return float4(BaseColor * light.color * m, 1.0);",
                                             "return BaseColor * light.color * m.xyz * (-3 / 2);")
                       .replace("m = float4(N, 1.0);", "m = N;").replace("return ambient * occlusion;",
                                                                         "return ambient.rgb * occlusion;"))
    assert got == [f"{g}:10:50: warning: integer division: -3/2 is -1 in HLSL, as in the preview (make an operand "
                   "a float (-3.0/2 is -1.5), or write -1 if an integer was meant)"]


# ---- AlphaClip without alpha_clip, an invisible blended surface ---------------------------

def test_alpha_clip_connected_while_clipping_is_off_warns_at_the_input(write, run_cli, tmp_path):
    g, got = _warnings(write, HEAD + "inputs:\n  Alpha: uv0.x\n  AlphaClip: 0.3\n")
    assert got == [f"{g}:6:3: warning: input 'AlphaClip' is connected but alpha clipping is off: nothing reads it "
                   "(set surface: {alpha_clip: true} to clip, or remove the input)"]
    _fails_under_werror(run_cli, g, tmp_path)
    _g, got = _warnings(write, HEAD + "surface: {alpha_clip: true}\ninputs:\n  Alpha: uv0.x\n  AlphaClip: 0.3\n",
                        "clip.yaml")
    assert got == []


@pytest.mark.parametrize("alpha", ["0", "0.0", "\"1.0 - 1.0\"", "\"0.5 * 0.0\""])
def test_a_constant_zero_alpha_under_alpha_blending_warns(write, run_cli, tmp_path, alpha):
    g, got = _warnings(write, HEAD + f"surface: {{blend: alpha}}\ninputs:\n  Alpha: {alpha}\n")
    col = 10 + alpha.startswith('"')
    assert got == [f"{g}:6:{col}: warning: input 'Alpha' is the constant 0 under blend: alpha: the surface is "
                   "invisible (give Alpha a value above 0, or use blend: opaque)"], got
    _fails_under_werror(run_cli, g, tmp_path)


@pytest.mark.parametrize("surface,alpha", [
    ("{blend: alpha}", "0.01"), ("{blend: alpha}", "uv0.x * 0.0 + _A"),
    ("{blend: additive}", "0"),  # One One: Alpha takes no part in blending
    ("{blend: premultiply}", "0"),  # alpha 0 premultiplied draws only the specular, a known technique
    ("{blend: opaque}", "0"),
])
def test_alpha_that_blending_does_not_make_invisible_does_not_warn(write, surface, alpha):
    _g, got = _warnings(write, HEAD + f"surface: {surface}\nproperties:\n  _A: {{type: float, default: 1}}\n"
                        f"inputs:\n  Alpha: \"{alpha}\"\n")
    assert [w for w in got if "property '_A'" not in w] == []


def test_a_declared_port_whose_default_is_wider_than_its_type_warns_at_the_port(write):
    text = CUSTOM.replace("  setup:", "  ports:\n    Tint: {type: float3, default: \"float4(1.0, 1.0, 1.0, 1.0)\"}\n"
                          "    Plain: {type: float3, default: [1, 1, 1]}\n  setup:", 1)
    text = text.replace("light.color * m, 1.0)", "light.color * m * Tint * Plain, 1.0)")
    g, got = _warnings(write, text)
    assert f"{g}:6:5: warning: the default of port 'Tint' takes a float3; the float4 value is truncated to .xyz " \
        "(add the swizzle you mean, e.g. .xyz)" in got
    assert not any("'Plain'" in w for w in got)
    _g, got = _warnings(write, text + "  Tint: [1, 1, 1]\n", "connected.yaml")
    assert not any("port 'Tint'" in w for w in got)  # connected: the default is not what the model reads


# ---- Truncation, unused declarations and out-of-range constants (from the first user reports) ----


def test_truncated_vector_warns_and_werror_fails(run_cli, write, tmp_path):
    path = write("g.yaml", HEAD + "properties:\n  _C: {type: color, default: [1, 1, 1, 1]}\n"
                 "inputs:\n  BaseColor: _C.rgb\n  Smoothness: _C.rgb\n")
    code, _, err = run_cli("build", path, "--out", tmp_path / "out")
    assert code == 0
    assert f"{path}:8:15: warning: input 'Smoothness' takes a float; the float3 value is truncated to .x" in err
    code, _, err = run_cli("build", path, "--out", tmp_path / "out2", "--werror")
    fails_cleanly(code, err, "--werror")
    assert not (tmp_path / "out2").exists()


def test_warnings_name_what_is_unused_and_out_of_range(write):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph

    path = write("g.yaml", HEAD + "properties:\n  _Unused: {type: float}\nkeywords:\n  _NOPE: {}\n"
                 "nodes:\n  orphan: {type: Saturate, In: uv0.x}\ninputs:\n  Smoothness: 1.2\n")
    text = [w.format() for w in compile_graph(load_graph(str(path))).warnings]
    assert any(":5:3: warning: property '_Unused'" in t for t in text), text
    assert any(":7:3: warning: keyword '_NOPE' has no effect" in t for t in text), text
    assert any(":9:3: warning: node 'orphan' is not used" in t for t in text), text
    assert any(":11:15: warning: input 'Smoothness' is the constant 1.2, outside its range [0, 1]" in t
               for t in text), text


def test_bundled_graphs_have_no_warnings():
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph

    for g in sorted((ROOT / "graphs").glob("*.yaml")):
        assert [w.format() for w in compile_graph(load_graph(str(g))).warnings] == [], g

