"""Node implementations: the registry next to the specs, the interface build functions use, and
typed parameters read in graph/ (no YAML node past it)."""

from __future__ import annotations

import dataclasses
import pathlib
import typing

import pytest

from conftest import GRAPHS, ROOT
from customlit.compile.pipeline import compile_graph
from customlit.defs.nodes import NODES, NodeSpec, Output, Param, Port
from customlit.emit.hlsl import HLSL
from customlit.emit.printer import Printer
from customlit.errors import CustomLitError
from customlit.graph.loader import load_graph, load_graph_text
from customlit.graph.params import Code, FunctionPort, SamplerState, Setting
from customlit.graph.yamlpos import YNode
from customlit.ir.build import Builder
from customlit.nodes import registry
from customlit.nodes.declarative import build_declarative, builder_for

HEAD = """\
customlit: 1
shader: CustomLit/Nodes
lighting: {model: lit}
properties:
  _Tex: {type: texture2d, default: white}
  _Amount: {type: range, range: [0, 1], default: 0.5}
"""


def test_every_parameterised_node_type_has_a_build_function():
    """A spec with parameters, or with outputs that are no expression, cannot be built from its
    outputs alone; each such type must have a registered function, and each function a spec."""
    for spec in NODES.values():
        needs_code = bool(spec.params) or any(not o.expr for o in spec.outputs)
        assert (builder_for(spec) is not build_declarative) == needs_code, spec.name
    assert set(registry.registered()) <= set(NODES)


def test_every_param_kind_has_a_reader():
    from customlit.graph.params import READERS

    for spec in NODES.values():
        for p in spec.params:
            assert p.kind.split(":", 1)[0] in READERS, (spec.name, p.name, p.kind)


def test_registering_a_type_twice_is_refused():
    with pytest.raises(ValueError, match="already has a build function"):
        registry.node_builder("SampleTexture2D")(lambda ctx, node, spec: None)


def test_builder_implements_the_build_context():
    """Every member the protocol documents exists on the IR builder, so build functions written
    against the protocol (Keyword, SubGraph) run on it."""
    members = set(typing.get_type_hints(registry.BuildContext, include_extras=False,
                                        localns=_protocol_namespace()))
    members |= {n for n, v in vars(registry.BuildContext).items() if callable(v) and not n.startswith("_")}
    assert members >= {"resolve", "edge", "coerce", "new_value", "node_inputs", "template", "set_output"}
    b = Builder(load_graph_text(HEAD + "inputs:\n  BaseColor: 1.0\n", "ctx.yaml"))
    missing = sorted(m for m in members if not hasattr(b, m))
    assert missing == []


def _protocol_namespace() -> dict:
    from customlit.graph.schema import Edge, Graph, Node
    from customlit.ir.values import Value
    from customlit.lang import ast as A
    from customlit.lang.checker import Program, Symbol
    from customlit.lang.types import Ty

    return dict(Edge=Edge, Graph=Graph, Node=Node, Value=Value, A=A, Program=Program, Symbol=Symbol, Ty=Ty,
                NodeSpec=NodeSpec)


def test_a_new_node_type_is_a_spec_and_a_build_function(monkeypatch):
    """The extension path other node types take: a spec in NODES, a function registered for it,
    nothing else. The function reads a typed parameter and uses only the BuildContext."""
    spec = NodeSpec("Bias", "In + bias, bias a whole number.", (Port("In", "T"),), (Output("Out", "T", ""),),
                    params=(Param("bias", "int:0..3", 1),))

    def build_bias(ctx, node, spec):
        inputs = ctx.node_inputs(node, spec)
        e = ctx.template(f"In + {float(node.params['bias'].value)}", inputs, node)
        ctx.set_output(node, "Out", ctx.new_value(node.id, e, e.ty, node.pos))

    monkeypatch.setitem(NODES, "Bias", spec)
    monkeypatch.setitem(registry._BUILDERS, "Bias", build_bias)
    graph = load_graph_text(HEAD + "nodes:\n  b: {type: Bias, In: _Amount, bias: 2}\ninputs:\n  Smoothness: b\n",
                            "bias.yaml")
    assert graph.nodes["b"].params["bias"] == Setting(2, graph.nodes["b"].params["bias"].pos)
    text = "\n".join(Printer(HLSL()).item(compile_graph(graph).passes["ForwardLit"].function))
    assert "_Amount + 2.0" in text
    with pytest.raises(CustomLitError, match=r"bias must be 0, 1, 2 or 3, not 7"):
        load_graph_text(HEAD + "nodes:\n  b: {type: Bias, In: 1.0, bias: 7}\n", "bias.yaml")


def _values(obj) -> typing.Iterator[object]:
    """Everything reachable from a loaded node's fields (dataclasses, tuples, lists, dicts)."""
    yield obj
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        for f in dataclasses.fields(obj):
            yield from _values(getattr(obj, f.name))
    elif isinstance(obj, (list, tuple)):
        for v in obj:
            yield from _values(v)
    elif isinstance(obj, dict):
        for v in obj.values():
            yield from _values(v)


@pytest.mark.parametrize("path", GRAPHS, ids=lambda p: p.stem)
def test_no_yaml_node_travels_past_graph(path):
    graph = load_graph(str(path))
    seen = [type(v).__name__ for n in graph.nodes.values() for v in _values(n)]
    assert "YNode" not in seen
    assert not any(isinstance(v, YNode) for v in _values(graph))


def test_only_graph_and_scene_readers_import_the_yaml_tree():
    src = ROOT / "src" / "customlit"
    users = sorted(p.relative_to(src).as_posix() for p in src.rglob("*.py")
                   if "yamlpos" in p.read_text(encoding="utf-8") and p.parent.name != "graph")
    # The scene reader, the player: section of a scene (targets/player.py), and the API's one
    # look at a file's top level to tell a sub-graph from a material graph.
    assert users == ["api.py", "render/scene_yaml.py", "targets/player.py"]


def test_parameters_arrive_typed():
    graph = load_graph_text(HEAD + """\
nodes:
  t: {type: SampleTexture2D, texture: _Tex, sampler: point_clamp, lod: 2}
  n: {type: Normal, space: tangent}
  s: {type: Swizzle, In: t.RGBA, mask: zyx}
  cf:
    type: CustomFunction
    name: Glow
    inputs: {B: 1.0, A: {type: float3, value: n}}
    outputs: {Out: float3}
    body: |
      Out = A * B;
""", "typed.yaml")
    t, n, s, cf = (graph.nodes[k] for k in ("t", "n", "s", "cf"))
    assert t.params["texture"].value == "_Tex" and t.params["texture_type"].value == "default"
    sampler = t.params["sampler"]
    assert (sampler.filter, sampler.wrap, sampler.explicit) == ("point", "clamp", True)
    assert t.params["lod"].constant == 2.0
    assert n.params["space"].value == "tangent"
    assert s.params["mask"].value == "zyx" and set(s.inputs) == {"In"}
    assert [p.name for p in cf.params["inputs"]] == ["A", "B"]  # sorted: key order never matters
    assert str(cf.params["inputs"][0].type) == "float3" and cf.params["inputs"][1].type is None
    assert isinstance(cf.params["outputs"][0], FunctionPort) and str(cf.params["outputs"][0].type) == "float3"
    assert isinstance(cf.params["body"], Code) and cf.params["body"].block
    assert (cf.params["body"].pos.line, cf.params["body"].pos.col) == (17, 7)  # the block text, not its indicator
    untouched = load_graph_text(HEAD + "nodes:\n  t: {type: SampleTexture2D, texture: _Tex}\n", "d.yaml")
    assert untouched.nodes["t"].params["sampler"] == SamplerState(pos=untouched.nodes["t"].pos)


@pytest.mark.parametrize("node, line, col, message", [
    ("{type: Sauturate, In: 1}", 8, 13, "unknown node type 'Sauturate'"),
    ("{type: UV, channel: true}", 8, 26, "channel must be 0, 1, 2 or 3, not True"),
    ("{type: UV, channel: 1.0}", 8, 26, "channel must be 0, 1, 2 or 3, not 1.0"),
    ("{type: Swizzle, In: 1, mask: [x, y]}", 8, 35, "mask must be a name, not a list"),
    ("{type: Position, space: tangent}", 8, 30, "space must be one of object, world, view, not 'tangent'"),
    ("{type: Property, property: {a: 1}}", 8, 33, "property must be a name, not a mapping"),
    ("{type: CustomFunction, outputs: {Out: float}, body: [x]}", 8, 58, "body must be a string"),
    ("{type: CustomFunction, name: 3d, outputs: {Out: float}, body: 'Out = 1;'}", 8, 35,
     "name must be an identifier"),
])
def test_parameters_are_refused_when_the_graph_is_loaded(node, line, col, message):
    with pytest.raises(CustomLitError) as exc:
        load_graph_text(HEAD + f"nodes:\n  x: {node}\n", "bad.yaml")
    err = exc.value
    assert message in str(err)
    assert (err.pos.line, err.pos.col) == (line, col), str(err)


def test_module_layout():
    """One module per special node kind next to the specs; ir/build.py holds no node code."""
    build = (ROOT / "src" / "customlit" / "ir" / "build.py").read_text(encoding="utf-8")
    for name in ("SAMPLE_TEXTURE2D", "CF_", "_sampler_state", "texture_type", "\"space"):
        assert name not in build, name
    assert pathlib.Path(registry.__file__).parent.name == "nodes"
