"""Scientific notation is a number wherever a number is read (YAML 1.2's float syntax, in graphs,
sub-graphs and scenes alike), and a number float32 cannot hold is a positioned range error, in
YAML and in expressions."""

from __future__ import annotations

import pytest

from customlit.errors import CustomLitError
from customlit.graph import yamlpos
from customlit.graph.loader import load_graph, load_graph_text
from customlit.render.scene_yaml import scene_from_yaml

GRAPH = "customlit: 1\nshader: T/Sci\nlighting: {model: lit}\n"
SCENE = "customlit_scene: 1\nmesh: {type: sphere}\n"


@pytest.mark.parametrize("text,value", [
    ("1e-4", 1e-4), ("1E4", 1e4), ("1e+4", 1e4), (".5e-3", 5e-4), ("-.5", -0.5), ("+2.5e3", 2500.0),
    ("1.0e-4", 1e-4), ("1.5E+2", 150.0), ("-3e0", -3.0), ("3.4028235e38", 3.4028235e38), ("1e-45", 1e-45),
])
def test_scientific_notation_is_a_number(text, value):
    node = yamlpos.load_yaml_text(f"a: {text}\n", "f.yaml").value["a"]
    assert node.value == value and isinstance(node.value, float)


@pytest.mark.parametrize("text", ["'1e-4'", '"1e-4"', "1e-4x", "e4", "1e", "1.2.3", "0x1e4"])
def test_what_is_not_a_plain_float_stays_as_it_was(text):
    value = yamlpos.load_yaml_text(f"a: {text}\n", "f.yaml").value["a"].value
    assert not isinstance(value, float)


def test_a_graph_property_and_a_constant_input_take_scientific_notation():
    g = load_graph_text(GRAPH + "properties:\n  _K: {type: range, range: [0, 1e3], default: 2.5E2}\n"
                        "inputs:\n  Smoothness: 5e-1\n", "g.yaml")
    assert g.properties["_K"].default == 250.0 and g.properties["_K"].range == (0.0, 1000.0)
    assert g.inputs["Smoothness"].constant == 0.5


def test_a_scene_takes_scientific_notation():
    s = scene_from_yaml(yamlpos.load_yaml_text(SCENE + "exposure: 8e-1\ncamera: {near: 5e-2}\n", "s.yaml"), "s.yaml")
    assert s.exposure == pytest.approx(0.8) and s.camera.near == pytest.approx(0.05)


def test_a_sub_graph_default_takes_scientific_notation(write, run_cli, tmp_path):
    write("sub.yaml", "customlit: 1\nsubgraph: Tiny\ninputs:\n  K: {type: float, default: 1e-3}\n"
          "outputs:\n  Out: {type: float, value: K}\n")
    g = write("g.yaml", GRAPH + "nodes:\n  t: {type: SubGraph, graph: sub.yaml}\ninputs:\n  Smoothness: t.Out\n")
    load_graph(str(g))
    code, _out, err = run_cli("build", g, "--out", tmp_path / "out", "--werror")
    assert code == 0, err
    assert "0.001" in (tmp_path / "out" / "Sci.shader").read_text()


@pytest.mark.parametrize("text,words", [
    ("1e39", "the number 1e39 is beyond float32's range (largest 3.4028235e+38)"),
    ("-3.5E38", "the number -3.5E38 is beyond float32's range"),
    ("1" + "0" * 40, f"the number 1{'0' * 40} is beyond float32's range"),
    ("1e-50", "the number 1e-50 is too small for float32: it rounds to 0 (smallest above 0 is 1.401e-45)"),
    ("2.0e-400", "the number 2.0e-400 is too small for float32"),
])
def test_numbers_float32_cannot_hold_are_range_errors_in_graphs_and_scenes(text, words):
    with pytest.raises(CustomLitError) as exc:
        load_graph_text(GRAPH + f"properties:\n  _S: {{type: float, default: {text}}}\n", "g.yaml")
    assert exc.value.format().startswith(f"g.yaml:5:30: error: {words}"), exc.value.format()
    with pytest.raises(CustomLitError) as exc:
        scene_from_yaml(yamlpos.load_yaml_text(SCENE + f"exposure: {text}\n", "s.yaml"), "s.yaml")
    assert exc.value.format().startswith(f"s.yaml:3:11: error: {words}"), exc.value.format()


def test_zero_in_any_spelling_is_zero():
    for text in ("0e-400", "0.0e5", "-0e0", ".0e-3"):
        assert yamlpos.load_yaml_text(f"a: {text}\n", "f.yaml").value["a"].value == 0.0


def test_a_literal_float32_cannot_hold_in_an_expression_is_a_range_error(write, run_cli, tmp_path):
    g = write("g.yaml", GRAPH + "properties:\n  _R: {type: float, default: 1}\n"
              "inputs:\n  Smoothness: \"_R * 1e-4 + _R * 1e39\"\n")
    code, _out, err = run_cli("build", g, "--out", tmp_path / "out")
    assert code == 2 and "Traceback" not in err
    assert f"{g}:7:33: error: the number 1e39 is beyond float32's range" in err
    assert not (tmp_path / "out").exists()
    g = write("h.yaml", GRAPH + "nodes:\n  f:\n    type: CustomFunction\n    inputs: {A: uv0.x}\n"
              "    outputs: {Out: float}\n    body: |\n      float k = 1.0;\n      Out = A * k * 1e-60;\n"
              "inputs:\n  Smoothness: f.Out\n")
    code, _out, err = run_cli("build", g, "--out", tmp_path / "out")
    assert code == 2 and f"{g}:11:21: error: the number 1e-60 is too small for float32" in err, err


@pytest.mark.parametrize("target,spelling", [("urp", "_R * 0.0001 + _R * 0.0005 + _R * 10000.0"),
                                             ("glsl", "_R * 0.0001 + _R * 0.0005 + _R * 10000.0")])
def test_scientific_literals_in_expressions_print_the_same_every_build(write, run_cli, tmp_path, target, spelling):
    g = write("g.yaml", GRAPH + "properties:\n  _R: {type: float, default: 1}\n"
              "inputs:\n  Smoothness: \"_R * 1e-4 + _R * .5e-3 + _R * 1E4\"\n")
    texts = []
    for run in ("a", "b"):
        code, _out, err = run_cli("build", g, "--out", tmp_path / run, "--target", target, "--werror",
                                  "--guid-namespace", "sci")
        assert code == 0, err
        texts.append({p.name: p.read_bytes() for p in sorted((tmp_path / run).iterdir())
                      if p.name != ".customlit.manifest.json"})  # it names the folder built into
    assert texts[0] == texts[1]
    assert any(spelling.encode() in body for body in texts[0].values())
