"""One YAML reader for graphs and scenes: the same typed readers, so the same rules and the same
words for quoting, booleans, choices and non-finite numbers in either file."""

from __future__ import annotations

import pytest

from customlit.errors import CustomLitError
from customlit.graph import loader, params, yamlpos
from customlit.graph.loader import load_graph_text
from customlit.render import scene_yaml
from customlit.render.scene_yaml import scene_from_yaml

GRAPH = "customlit: 1\nlighting: {model: lit}\n"
SCENE = "customlit_scene: 1\nmesh: {type: sphere}\n"


def _graph_error(text: str) -> CustomLitError:
    with pytest.raises(CustomLitError) as exc:
        load_graph_text(GRAPH + text, "g.yaml")
    return exc.value


def _scene_error(text: str) -> CustomLitError:
    with pytest.raises(CustomLitError) as exc:
        scene_from_yaml(yamlpos.load_yaml_text(SCENE + text, "s.yaml"), "s.yaml")
    return exc.value


def test_graph_and_scene_modules_use_the_same_readers():
    for name in ("read_number", "read_boolean", "read_choice", "read_vector", "read_string"):
        shared = getattr(yamlpos, name)
        assert getattr(scene_yaml, name) is shared
        assert getattr(loader, name, shared) is shared
    assert params.read_vector is yamlpos.read_vector
    assert issubclass(scene_yaml._Reader, yamlpos.MapReader)


@pytest.mark.parametrize("graph, scene_text, words", [
    # a quoted number is a string in both
    ("properties:\n  _S: {type: float, default: '0.5'}\n", "exposure: '0.5'\n",
     ["must be a number, got the string '0.5'"]),
    # a quoted boolean is a string in both
    ("surface: {zwrite: 'true'}\n", "lightmap: {type: procedural, shadowmask: 'true'}\n",
     ["must be true/false (or on/off), got the string 'true'"]),
    # non-finite numbers are refused while parsing, in both
    ("properties:\n  _S: {type: float, default: .inf}\n", "exposure: .inf\n", ["the number .inf is not finite"]),
    # a choice misspelt
    ("surface: {cull: bak}\n", "tonemap: acse\n", ["must be one of", "did you mean"]),
    # a bare on where 'on' is no choice
    ("surface: {blend: on}\n", "tonemap: on\n", ["must be one of", "got true (YAML reads on/yes/true as true)"]),
    # a vector of the wrong length
    ("properties:\n  _C: {type: vector, default: [1, 2]}\n", "camera: {position: [1, 2]}\n",
     ["must have", "numbers [x, y, z", "got 2"]),
])
def test_graphs_and_scenes_follow_the_same_rules(graph, scene_text, words):
    for err, text in ((_graph_error(graph), graph), (_scene_error(scene_text), scene_text)):
        assert err.pos is not None and err.pos.line == 2 + text.count("\n"), err.format()  # the last line
        for w in words:
            assert w in err.format(), (w, err.format())


def test_bare_off_is_the_word_off_where_it_is_a_choice():
    g = load_graph_text(GRAPH + "surface: {cull: off}\n", "g.yaml")
    assert g.surface.cull == "off"
    s = scene_from_yaml(yamlpos.load_yaml_text(SCENE + "tonemap: none\n", "s.yaml"), "s.yaml")
    assert s.tonemap == "none"
