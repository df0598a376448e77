"""Instanced properties (issue 23 item 7): ``instanced: true`` puts a property into the DOTS
instancing block and the GPU-instancing buffer while UnityPerMaterial keeps every property, the
passes compile against the URP stub in the plain, GPU-instancing and DOTS-instancing variants
of every profile, and what cannot vary per instance is a positioned error."""

from __future__ import annotations

import pytest

from customlit.check import compile_hlsl_stage, hlsl_pass_sources, stub_root
from customlit.compile.pipeline import compile_graph
from customlit.defs.urp import get_profile
from customlit.graph.loader import load_graph
from customlit.targets.urp import urp_output

GRAPH = """\
customlit: 1
shader: CustomLit/Instanced
lighting: {model: lit}
properties:
  _Tint: {type: color, default: [1, 0.5, 0.2, 1], instanced: true}
  _Rough: {type: range, range: [0, 1], default: 0.5, instanced: true}
  _Count: {type: int, default: 2, instanced: true}
  _Plain: {type: float, default: 0.25}
nodes: {}
inputs:
  BaseColor: "_Tint.rgb * (_Plain + float(_Count))"
  Smoothness: "_Rough"
  VertexOffset: "normalOS * _Rough * 0.01"
"""


def _cbuffer(text: str) -> list[str]:
    body = text.split("CBUFFER_START(UnityPerMaterial)", 1)[1].split("CBUFFER_END", 1)[0]
    return [ln.strip() for ln in body.strip().splitlines()]


def test_instanced_properties_join_both_instancing_blocks_and_the_cbuffer_stays_complete(write):
    cg = compile_graph(load_graph(str(write("i.yaml", GRAPH))))
    shader = urp_output(cg).shader
    assert _cbuffer(shader) == ["int _Count;", "float _Plain;", "float _Rough;", "float4 _Tint;"]
    for line in ("UNITY_DOTS_INSTANCING_START(MaterialPropertyMetadata)", "UNITY_DOTS_INSTANCED_PROP(float4, _Tint)",
                 "#define _Tint UNITY_ACCESS_DOTS_INSTANCED_PROP_WITH_DEFAULT(float4, _Tint)",
                 "UNITY_INSTANCING_BUFFER_START(CustomLitPerInstance)", "UNITY_DEFINE_INSTANCED_PROP(int, _Count)",
                 "#define _Rough UNITY_ACCESS_INSTANCED_PROP(CustomLitPerInstance, _Rough)"):
        assert line in shader, line
    assert "_Plain)" not in shader  # a property not marked stays the material's only
    # Every pass that declares the material declares the blocks.
    assert shader.count("UNITY_INSTANCING_BUFFER_START(CustomLitPerInstance)") == \
        shader.count("CBUFFER_START(UnityPerMaterial)")


def test_a_graph_without_instanced_properties_has_no_instancing_block(write):
    cg = compile_graph(load_graph(str(write("p.yaml", GRAPH.replace(", instanced: true", "")))))
    shader = urp_output(cg).shader
    assert "UNITY_DOTS_INSTANCING_START" not in shader and "UNITY_INSTANCING_BUFFER_START" not in shader


@pytest.mark.parametrize("profile", ["urp14", "urp17", "urp17.1"])
def test_passes_compile_in_the_plain_gpu_and_dots_instancing_variants(write, tmp_path, profile):
    cg = compile_graph(load_graph(str(write("i.yaml", GRAPH))), profile=profile)
    out = urp_output(cg)
    (tmp_path / out.include_name).write_text(out.include)
    version = get_profile(profile).stub_version
    compiled = 0
    for name in ("ForwardLit", "ShadowCaster", "DepthOnly"):
        src = tmp_path / f"{name}.hlsl"
        src.write_text(hlsl_pass_sources(out.shader)[name])
        for keywords in ((), ("INSTANCING_ON",), ("DOTS_INSTANCING_ON",)):
            defines = [f"{k}=1" for k in keywords] + [f"CUSTOMLIT_URP_VERSION={version}"]
            for stage in ("vert", "frag"):
                err = compile_hlsl_stage(str(src), stage, stage, defines, [stub_root(), str(tmp_path)], str(tmp_path))
                assert err is None, (name, keywords, stage, err)
                compiled += 1
    assert compiled == 18


def test_a_read_of_a_per_instance_value_that_the_cbuffer_lacks_does_not_compile(write, tmp_path):
    """The variants above can fail: without its cbuffer member, the DOTS read's default and the
    GPU buffer's access have nothing to name."""
    cg = compile_graph(load_graph(str(write("i.yaml", GRAPH))))
    out = urp_output(cg)
    (tmp_path / out.include_name).write_text(out.include)
    src = tmp_path / "ForwardLit.hlsl"
    src.write_text(hlsl_pass_sources(out.shader)["ForwardLit"].replace("float4 _Tint;", "", 1))
    version = cg.profile.stub_version
    err = compile_hlsl_stage(str(src), "frag", "frag", ["DOTS_INSTANCING_ON=1", f"CUSTOMLIT_URP_VERSION={version}"],
                             [stub_root(), str(tmp_path)], str(tmp_path))
    assert err is not None and "_Tint" in err


@pytest.mark.parametrize("prop, message", [
    ("{type: texture2d, instanced: true}", "instanced: on '_X': a texture2d property cannot vary per instance"),
    ("{type: gradient, instanced: true}", "a gradient property cannot vary per instance"),
    ("{type: toggle, keyword: _KW, instanced: true}", "a toggle that switches a keyword cannot vary per instance"),
    ("{type: float, instanced: 3}", "instanced"),
])
def test_what_cannot_vary_per_instance_is_a_positioned_error(run_cli, write, tmp_path, prop, message):
    g = write("bad.yaml", GRAPH.replace("properties:\n", f"properties:\n  _X: {prop}\n"))
    code, _, err = run_cli("build", g, "--out", tmp_path / "o")
    assert code == 2 and "Traceback" not in err, err
    assert message in err and err.startswith(f"{g}:5:"), err
    assert not (tmp_path / "o").exists()
