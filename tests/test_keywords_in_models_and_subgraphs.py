"""Material keywords read outside the graph's own nodes: a custom model's functions may branch on the graph's
keywords (``#if defined(KW)``), as CustomFunction bodies do: the lit pass declares them, nothing
warns that they are unused, and the preview follows ``--variant``. A Keyword node inside a
sub-graph branches the graph that uses it. (A Keyword node feeding a vertex port:
test_keyword_vertex.py.)"""

from __future__ import annotations

import numpy as np
from PIL import Image

from conftest import ROOT

TOON = ROOT / "graphs" / "toon.yaml"
RETURN = "      return (BaseColor * ramp + SpecularColor * banded + RimColor * rim) * radiance;"


def _toon_with_keyword(write):
    text = TOON.read_text().replace("../textures/", str(ROOT / "textures") + "/")
    assert RETURN in text
    text = text.replace("lighting:\n", "keywords:\n  _NO_RIM: {kind: shader_feature, default: off}\nlighting:\n", 1)
    text = text.replace(RETURN, "      #if defined(_NO_RIM)\n      rim = 0.0;\n      #endif\n" + RETURN)
    return write("toon_kw.yaml", text)


def test_the_lit_pass_declares_a_keyword_the_light_function_tests(run_cli, write, tmp_path):
    g = _toon_with_keyword(write)
    code, _, err = run_cli("build", g, "--out", tmp_path / "o")
    assert code == 0, err
    assert "has no effect" not in err
    shader = (tmp_path / "o" / "Toon.shader").read_text()
    passes = shader.split("Pass\n")[1:]
    declares = ["#pragma shader_feature_local_fragment _NO_RIM" in p for p in passes]
    assert declares == [True, False, False, False, False, False]  # ForwardLit only (of six, with MotionVectors)
    include = next((tmp_path / "o").glob("*Lighting.hlsl")).read_text()
    assert "#if defined(_NO_RIM)" in include


def test_the_preview_follows_the_keyword_in_a_light_function(run_cli, write, tmp_path):
    g = _toon_with_keyword(write)
    images = {}
    for name, extra in (("off", ()), ("on", ("--variant", "_NO_RIM=on"))):
        out = tmp_path / f"{name}.png"
        code, _, err = run_cli("preview", g, "--scene", ROOT / "scenes" / "sphere.yaml", "--out", out,
                               "--size", "96", "96", *extra)
        assert code == 0, err
        images[name] = np.asarray(Image.open(out), dtype=np.int16)
    diff = np.abs(images["on"] - images["off"]).max(axis=2)
    assert (diff > 8).mean() > 0.01  # the rim is gone on the silhouette
    assert np.percentile(diff, 50) == 0  # and nothing else changed


SUBGRAPH = """\
customlit: 1
subgraph: Tint
inputs:
  C: {type: float3}
nodes:
  pick: {type: Keyword, keyword: _WARM, On: "C * float3(1.0, 0.8, 0.6)", Off: C}
outputs:
  Out: {type: float3, value: pick}
"""

USER = """\
customlit: 1
shader: CustomLit/Tinted
lighting: {model: lit}
keywords:
  _WARM: {kind: shader_feature, default: on}
nodes:
  t: {type: SubGraph, graph: tint.yaml, C: [0.5, 0.5, 0.5]}
inputs:
  BaseColor: t.Out
"""


def test_a_keyword_node_in_a_sub_graph_branches_the_graph_that_uses_it(run_cli, write, tmp_path):
    write("tint.yaml", SUBGRAPH)
    g = write("tinted.yaml", USER)
    code, _, err = run_cli("build", g, "--out", tmp_path / "o")
    assert code == 0, err
    assert "has no effect" not in err
    shader = (tmp_path / "o" / "Tinted.shader").read_text()
    passes = shader.split("Pass\n")[1:]
    # BaseColor is read by ForwardLit and Meta only (not MotionVectors, the sixth).
    assert ["_WARM" in p for p in passes] == [True, False, False, False, True, False]
    assert shader.count("#if defined(_WARM)") == 2
    counts = {}
    plain = write("plain.yaml", USER.replace("BaseColor: t.Out", "BaseColor: [0.5, 0.5, 0.5]"))
    for name, graph in (("keyword", g), ("plain", plain)):
        code, out, err = run_cli("variants", graph)
        assert code == 0, err
        counts[name] = {line.split()[0]: int(line.split()[1].replace(",", "")) for line in out.splitlines()[1:]}
    # The keyword doubles the fragment variants of the two passes that read it, and only theirs.
    assert {p: counts["keyword"][p] / counts["plain"][p] for p in counts["plain"]} == {
        "ForwardLit": 2, "ShadowCaster": 1, "DepthOnly": 1, "DepthNormals": 1, "Meta": 2, "MotionVectors": 1}
