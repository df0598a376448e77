"""``customlit schema --json``: a draft-07 JSON Schema made from the registries, which every
bundled graph and sub-graph passes and which refuses what ``customlit build`` refuses."""

from __future__ import annotations

import json
import re

import jsonschema
import pytest
import yaml

from conftest import GRAPHS, ROOT
from customlit.defs.models import MODELS
from customlit.defs.nodes import NODES, NodeSpec, Output, Param, Port
from customlit.graph.json_schema import PROPERTY_DEFAULTS, json_schema, json_schema_text
from customlit.graph.schema import PROPERTY_TYPES

SUBGRAPHS = sorted((ROOT / "graphs" / "subgraphs").glob("*.yaml"))
SHIPPED = ROOT / "docs" / "customlit.schema.json"


@pytest.fixture(scope="module")
def validator():
    schema = json_schema()
    jsonschema.Draft7Validator.check_schema(schema)
    return jsonschema.Draft7Validator(schema)


def _errors(validator, text: str) -> list[str]:
    return [e.message for e in validator.iter_errors(yaml.safe_load(text))]


def _best(validator, text: str) -> str:
    """The message an editor shows first (jsonschema's most relevant error)."""
    error = jsonschema.exceptions.best_match(validator.iter_errors(yaml.safe_load(text)))
    return error.message if error is not None else ""


def test_cli_prints_the_schema_with_sorted_keys(run_cli):
    code, out, _ = run_cli("schema", "--json")
    assert code == 0
    assert out == json_schema_text()
    assert out == json.dumps(json.loads(out), indent=2, sort_keys=True, ensure_ascii=False) + "\n"
    assert run_cli("schema", "--json")[1] == out


def test_shipped_schema_is_current():
    """docs/customlit.schema.json is what the bundled graphs' modelines name. After adding a node
    type, model, option or port: customlit schema --json > docs/customlit.schema.json"""
    assert SHIPPED.read_text(encoding="utf-8") == json_schema_text(), \
        "regenerate: customlit schema --json > docs/customlit.schema.json"


@pytest.mark.parametrize("path", GRAPHS + SUBGRAPHS, ids=lambda p: str(p.relative_to(ROOT / "graphs")))
def test_every_bundled_graph_and_subgraph_is_valid(validator, path):
    assert _errors(validator, path.read_text(encoding="utf-8")) == []


class _Yaml12(yaml.SafeLoader):
    """YAML 1.2's core schema, as the YAML language server reads files: only true/false are
    booleans, so a bare on/off is a string (PyYAML, YAML 1.1, reads it as a boolean)."""


_Yaml12.yaml_implicit_resolvers = {
    first: [(tag, rx) for tag, rx in resolvers if tag != "tag:yaml.org,2002:bool"]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()}
_Yaml12.add_implicit_resolver("tag:yaml.org,2002:bool", re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"),
                              list("tTfF"))


@pytest.mark.parametrize("path", GRAPHS + SUBGRAPHS, ids=lambda p: str(p.relative_to(ROOT / "graphs")))
def test_bundled_graphs_are_valid_as_the_language_server_reads_them(validator, path):
    data = yaml.load(path.read_text(encoding="utf-8"), Loader=_Yaml12)  # noqa: S506 (a safe loader)
    assert [e.message for e in validator.iter_errors(data)] == []


def test_bare_on_off_is_valid_in_both_yaml_versions(validator):
    text = HEAD + "keywords:\n  _FX: {default: off}\nsurface: {cull: off, zwrite: true}\n"
    assert isinstance(yaml.load(text, Loader=_Yaml12)["surface"]["cull"], str)  # noqa: S506
    assert [e.message for e in validator.iter_errors(yaml.load(text, Loader=_Yaml12))] == []  # noqa: S506
    assert _errors(validator, text) == []


def test_node_types_models_options_and_ports_come_from_the_registries():
    schema = json_schema()
    defs = schema["definitions"]
    chooser = defs["nodes"]["additionalProperties"]
    assert chooser["properties"]["type"]["enum"] == sorted(NODES)
    for name, spec in NODES.items():
        props = defs[f"node.{name}"]["properties"]
        params = {p.name for p in spec.params}
        assert set(props) == {"type"} | {p.name for p in spec.inputs} | params, name
    model_enum = defs["lighting"]["anyOf"][0]["enum"]
    assert model_enum == sorted(MODELS)
    for name, m in MODELS.items():
        assert set(defs[f"inputs.{name}"]["properties"]) == {p.name for p in (*m.ports, *m.vertex_ports)}
    rules = defs["lighting"]["anyOf"][1]["allOf"]
    options = {r["if"]["properties"]["model"]["const"]: set(r["then"]["properties"]["options"]["properties"])
               for r in rules}
    assert options == {n: {o.name for o in m.options} for n, m in MODELS.items()}
    assert set(PROPERTY_DEFAULTS) == set(PROPERTY_TYPES)


def test_a_node_type_added_to_the_registry_appears(monkeypatch):
    spec = NodeSpec("Posterize", "Quantise to Steps levels.", (Port("In", "T"), Port("Steps", "float", "4.0")),
                    (Output("Out", "T", "floor(In * Steps) / Steps"),),
                    params=(Param("mode", "choice:floor|round", "floor"),))
    monkeypatch.setitem(NODES, "Posterize", spec)
    v = jsonschema.Draft7Validator(json_schema())
    head = "customlit: 1\nlighting: {model: lit}\nnodes:\n  p: "
    assert _errors(v, head + "{type: Posterize, In: uv0.x, mode: round}\n") == []
    assert _errors(v, head + "{type: Posterize, In: uv0.x, mode: ceil}\n")
    assert _errors(v, head + "{type: Posterize, Steps: 3}\n")  # In is required


HEAD = "customlit: 1\nshader: CustomLit/S\nlighting: {model: lit}\n"
INVALID = [
    # (id, graph text, the schema's message): each is refused by the schema and by customlit build
    ("unknown_node_type", HEAD + "nodes:\n  m: {type: Multipy, A: 1, B: 2}\ninputs:\n  Smoothness: m\n",
     "'Multipy' is not one of"),
    ("unknown_model", HEAD.replace("{model: lit}", "{model: hiar}"), "'hiar' is not one of"),
    ("unknown_model_short_form", HEAD.replace("{model: lit}", "hiar"), "'hiar'"),
    ("bad_option_value", HEAD.replace("{model: lit}", "{model: hair, options: {angles: quick}}"),
     "'quick' is not one of"),
    ("bad_multi_option_value", HEAD.replace("{model: lit}", "{model: hair, options: {lobes: [R, TX]}}"),
     "'TX' is not one of"),
    ("bad_pattern_option_value", HEAD.replace("{model: lit}", "{model: skin, options: {lut: 64y}}"),
     "'64y' does not match"),
    ("option_of_another_model", HEAD.replace("{model: lit}", "{model: lit, options: {angles: fast}}"),
     "'angles' was unexpected"),
    ("wrong_port_name", HEAD + "nodes:\n  m: {type: Multiply, A: 1, C: 2}\ninputs:\n  Smoothness: m\n",
     "'C' was unexpected"),
    ("missing_required_port", HEAD + "nodes:\n  m: {type: Multiply, A: 1}\ninputs:\n  Smoothness: m\n",
     "'B' is a required property"),
    ("bad_param_choice", HEAD + "nodes:\n  n: {type: Normal, space: screen}\ninputs:\n  NormalTS: n\n",
     "'screen' is not one of"),
    ("bad_uv_channel", HEAD + "nodes:\n  u: {type: UV, channel: 4}\ninputs:\n  Smoothness: u.x\n",
     "greater than the maximum of 3"),
    ("custom_function_on_lit", HEAD.replace("{model: lit}", "{model: lit, light: 'return half3(0, 0, 0);'}"),
     "is not valid under any of the given schemas"),
    ("custom_port_without_type", HEAD.replace("{model: lit}", "{model: custom, ports: {Gloss: {default: 1.0}}}"),
     "'type' is a required property"),
    ("master_port_of_another_model", HEAD + "inputs:\n  TangentTS: [1, 0, 0]\n", "'TangentTS' was unexpected"),
    ("misspelt_master_port", HEAD + "inputs:\n  BaseColr: [1, 0, 0]\n", "'BaseColr' was unexpected"),
    ("unknown_top_key", HEAD + "node:\n  m: {type: Multiply, A: 1, B: 2}\n", "'node' was unexpected"),
    ("bad_property_type", HEAD + "properties:\n  _C: {type: colour}\n", "'colour' is not one of"),
    ("bad_texture_default", HEAD + "properties:\n  _T: {type: texture2d, default: blue}\n", "'blue' is not one of"),
    ("range_without_range", HEAD + "properties:\n  _R: {type: range, default: 0.5}\n",
     "'range' is a required property"),
    ("bad_keyword_kind", HEAD + "keywords:\n  _FX: {kind: shader_features}\n", "'shader_features' is not one of"),
    ("bad_cull", HEAD + "surface: {cull: both}\n", "'both' is not one of"),
    ("no_lighting", "customlit: 1\nshader: CustomLit/S\n", "'lighting' is a required property"),
    ("wrong_version", HEAD.replace("customlit: 1", "customlit: 2"), "1 was expected"),
]


@pytest.mark.parametrize(("text", "message"), [c[1:] for c in INVALID], ids=[c[0] for c in INVALID])
def test_invalid_graph_fails_the_schema_and_the_build(validator, run_cli, write, tmp_path, text, message):
    assert message in _best(validator, text)
    code, _, err = run_cli("build", write("bad.yaml", text), "--out", tmp_path / "out")
    assert code == 2 and "error:" in err


SUB = "customlit: 1\nsubgraph: S\ninputs:\n  X: {type: float}\noutputs:\n  Out: {type: float, value: X}\n"
INVALID_SUBGRAPHS = [
    ("bad_input_type", SUB.replace("{type: float}", "{type: float5}"), "'float5' is not one of"),
    ("builtin_input_name", SUB.replace("  X:", "  uv0:"), "'uv0' should not be valid"),
    ("output_without_value", SUB.replace(", value: X}", "}"), "'value' is a required property"),
    ("no_outputs", SUB[: SUB.index("outputs:")], "'outputs' is a required property"),
    ("texture_input_with_default", SUB.replace("{type: float}", "{type: texture2d, default: white}"),
     "should not be valid"),
    ("texture_output", SUB.replace("{type: float, value: X}", "{type: texture2d, value: X}"),
     "'texture2d' is not one of"),
    ("unknown_key", SUB + "properties: {}\n", "'properties' was unexpected"),
    ("unknown_node_type", SUB + "nodes:\n  n: {type: Nope}\n", "'Nope' is not one of"),
]


@pytest.mark.parametrize(("text", "message"), [c[1:] for c in INVALID_SUBGRAPHS],
                         ids=[c[0] for c in INVALID_SUBGRAPHS])
def test_invalid_subgraph_fails_the_schema_and_the_build(validator, run_cli, write, tmp_path, text, message):
    assert message in _best(validator, text)
    write("sub.yaml", text)
    graph = write("g.yaml", HEAD + "nodes:\n  s: {type: SubGraph, graph: sub.yaml, X: 0.5}\ninputs:\n  Smoothness: s\n")
    code, _, err = run_cli("build", graph, "--out", tmp_path / "out")
    assert code == 2 and "error:" in err


def test_valid_forms_the_loader_accepts(validator):
    assert _errors(validator, HEAD.replace("{model: lit}", "lit")) == []
    assert _errors(validator, HEAD.replace("{model: lit}", "{model: skin, options: {lut: 64}}")) == []
    assert _errors(validator, HEAD.replace("{model: lit}", "{model: skin, options: {lut: 128x16}}")) == []
    assert _errors(validator, HEAD.replace("{model: lit}", "{model: hair, options: {lobes: TT}}")) == []
    assert _errors(validator, HEAD + "keywords:\n  _FX: {default: on}\nsurface: {cull: off}\n") == []
    assert _errors(validator, HEAD + "nodes:\n  s: {type: SubGraph, graph: x.yaml, AnyInput: 1}\n") == []
