"""Normal maps: a SampleTexture2D of ``texture_type: normal`` unpacks what it reads in the forward
pass, feeds NormalTS and compiles. (Reading one raw into NormalTS warns: tests/test_warnings.py.)"""

from __future__ import annotations

from customlit.compile.pipeline import compile_graph
from customlit.graph.loader import load_graph_text
from customlit.targets.urp import urp_output

NORMAL_MAP_GRAPH = """\
customlit: 1
shader: CustomLit/NormalMapped
lighting: {model: lit}
properties:
  _BumpMap: {type: texture2d, default: bump}
nodes:
  bump: {type: SampleTexture2D, texture: _BumpMap, texture_type: normal}
inputs:
  NormalTS: bump.RGB
"""


def test_sample_texture_normal_type_unpacks_the_normal(run_cli, write):
    g = write("nm.yaml", NORMAL_MAP_GRAPH)
    cg = compile_graph(load_graph_text(NORMAL_MAP_GRAPH, str(g)))
    forward = urp_output(cg).shader.split('Name "ForwardLit"')[1].split("ENDHLSL")[0]
    assert "UnpackNormal(" in forward
    assert cg.passes["ForwardLit"].uses_normal_ts
    code, out, err = run_cli("check", g, "--variants", "default")
    assert code == 0, out + err
