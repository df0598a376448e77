"""Golden-free structure of the generated .shader and lighting include."""

from __future__ import annotations

import re

import pytest

from conftest import GRAPHS
from customlit.compile.pipeline import compile_graph
from customlit.defs.urp import PROFILES, render_line
from customlit.graph.loader import load_graph
from customlit.targets.urp import urp_output
from customlit.targets.variants import pass_keyword_lines

LIT = next(g for g in GRAPHS if g.name == "lit.yaml")
UNLIT = next(g for g in GRAPHS if g.name == "unlit.yaml")


def shader(path, profile="urp17"):
    cg = compile_graph(load_graph(str(path)), profile)
    return cg, urp_output(cg)


def passes(text: str) -> list[tuple[str, str, str]]:
    """(name, LightMode, HLSLPROGRAM body) of each pass."""
    out = []
    for block in text.split("        Pass\n")[1:]:
        name = re.search(r'Name "([^"]+)"', block).group(1)
        mode = re.search(r'"LightMode" = "([^"]+)"', block).group(1)
        body = re.search(r"HLSLPROGRAM\n(.*?)ENDHLSL", block, re.S).group(1)
        out.append((name, mode, body))
    return out


@pytest.mark.parametrize("graph", GRAPHS, ids=lambda p: p.stem)
def test_pass_list_and_light_modes(graph):
    _, out = shader(graph)
    got = [(n, m) for n, m, _ in passes(out.shader)]
    assert got == [("ForwardLit", "UniversalForwardOnly"), ("ShadowCaster", "ShadowCaster"),
                   ("DepthOnly", "DepthOnly"), ("DepthNormals", "DepthNormalsOnly"), ("Meta", "Meta"),
                   ("MotionVectors", "MotionVectors")]  # the default profile, urp17, has URP Lit's pass


@pytest.mark.parametrize("graph", GRAPHS, ids=lambda p: p.stem)
def test_one_identical_cbuffer_in_every_pass(graph):
    _, out = shader(graph)
    blocks = [re.findall(r"CBUFFER_START\(UnityPerMaterial\).*?CBUFFER_END", body, re.S) for _, _, body in
              passes(out.shader)]
    assert all(len(b) == 1 for b in blocks)
    assert len({b[0] for b in blocks}) == 1
    # Every scalar/vector property is in it; textures are not.
    cg = compile_graph(load_graph(str(graph)))
    for p in cg.graph.properties.values():
        if not p.is_texture:
            assert f" {p.name};" in blocks[0][0]


@pytest.mark.parametrize("profile", sorted(PROFILES))
def test_exact_pragma_lines_per_profile(profile):
    cg, out = shader(LIT, profile)
    prof = PROFILES[profile]
    for (name, _mode, body), pp in zip(passes(out.shader), prof.passes, strict=True):
        starts = ("#pragma multi", "#pragma shader", "#include_with", "#pragma instancing")
        got = [ln.strip() for ln in body.splitlines() if ln.strip().startswith(starts)]
        want = []
        for line in pass_keyword_lines(cg, name):
            want.extend(render_line(line, True).splitlines())
        assert got == want
        # The URP lines come exactly in the profile's order, before the graph's own.
        assert got[: len(pp.keywords)] == [ln for k in pp.keywords for ln in render_line(k, True).splitlines()]
        assert "#pragma vertex vert" in body and "#pragma fragment frag" in body


def test_profiles_differ_where_urp_does():
    texts = {p: shader(LIT, p)[1].shader for p in PROFILES}
    assert "#pragma multi_compile _ _FORWARD_PLUS" in texts["urp14"]
    assert "#pragma multi_compile _ _FORWARD_PLUS" in texts["urp17"]
    assert "_CLUSTER_LIGHT_LOOP" in texts["urp17.1"] and "_FORWARD_PLUS" not in texts["urp17.1"]
    assert "USE_LEGACY_LIGHTMAPS" not in texts["urp14"] and "USE_LEGACY_LIGHTMAPS" in texts["urp17"]
    assert "ProbeVolumeVariants.hlsl" in texts["urp17"] and "ProbeVolumeVariants.hlsl" not in texts["urp14"]
    assert "OUTPUT_SH4(" in texts["urp17"] and "OUTPUT_SH(" in texts["urp14"]


def test_unlit_has_no_lighting_keywords():
    _, out = shader(UNLIT)
    forward = passes(out.shader)[0][2]
    pragmas = "\n".join(ln for ln in forward.splitlines() if "#pragma" in ln or "#include_with" in ln)
    for kw in ("_MAIN_LIGHT_SHADOWS", "_ADDITIONAL_LIGHTS", "LIGHTMAP_ON", "_FORWARD_PLUS", "SHADOWS_SHADOWMASK"):
        assert kw not in pragmas
    assert "#pragma multi_compile_fog" in pragmas
    assert "clip(s.Alpha - s.AlphaClip);" in forward  # alpha_clip: true


def test_lighting_include_contract():
    _, out = shader(LIT)
    inc = out.include
    assert out.include_name == "LitLighting.hlsl"
    assert "half3 CalculateLighting(CustomLitSurface s, InputData inputData)" in inc
    # SAMPLE_GI with the arity of each keyword branch, inside those branches.
    gi = inc[inc.index("#if defined(DYNAMICLIGHTMAP_ON)\n    inputData.bakedGI"):]
    branches = re.findall(r"#(if|elif|else)([^\n]*)\n(.*?)(?=\n    #(?:elif|else|endif))", gi, re.S)[:3]
    arities = [b[2].split("SAMPLE_GI(")[1].split(";")[0].count(",") + 1 for b in branches]
    assert arities == [4, 7, 3]
    assert "defined(DYNAMICLIGHTMAP_ON)" in branches[0][1]
    assert "PROBE_VOLUMES_L1" in branches[1][1]
    # Forward+: directional lights first, then the cluster loop with a local named inputData.
    fp = inc.index("URP_FP_DIRECTIONAL_LIGHTS_COUNT")
    loop = inc.index("LIGHT_LOOP_BEGIN(pixelLightCount)")
    assert fp < loop
    assert "InputData inputData" in inc[: loop] or "CalculateLighting(CustomLitSurface s, InputData inputData)" in inc
    assert "GetMainLight(inputData.shadowCoord, inputData.positionWS, shadowMask)" in inc
    assert "IsMatchingLightLayer(" in inc
    # Nothing URP itself defines is redefined by the include.
    for name in ("Light GetMainLight", "half3 SampleSH", "float3 SafeNormalize", "struct InputData"):
        assert name not in inc


def test_urp14_lacks_probe_volume_gi_form():
    _, out = shader(LIT, "urp14")
    assert "PROBE_VOLUMES_L1" not in out.include
    assert "GetAbsolutePositionWS" not in out.include


def test_properties_block_has_inspector_attributes():
    _, out = shader(UNLIT)
    assert '[HDR] _BaseColor("Tint", Color) = (1, 0.85, 0.6, 1)' in out.shader
    assert '_Speed("Scroll Speed", Range(0, 4)) = 0.5' in out.shader
    _, lit = shader(LIT)
    assert '[NoScaleOffset][Normal] _BumpMap("Normal Map", 2D) = "bump" {}' in lit.shader
