"""Sub-graph files: a reusable piece of node graph with declared inputs and outputs.

A graph uses one as a node, ``{type: SubGraph, graph: subgraphs/rim.yaml}``: the sub-graph's
inputs are the node's input ports and its outputs the node's outputs (``rim.Out``). This module
reads and validates the file; ``ir/subgraph.py`` expands a use of it into the using graph's IR.

A sub-graph declares no properties of its own: its expressions may name the *using* graph's
properties, builtins, its own inputs and its own node ids. A sub-graph that reads a property the
using graph lacks is an error at the sub-graph's text, with a note naming the using node. Inputs
are what varies per use (a ``texture2d`` input names one of the user's texture properties);
properties are what the material exposes, and they belong to the material.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field

from customlit.defs.nodes import BUILTINS
from customlit.errors import CustomLitError, SourcePos, did_you_mean
from customlit.graph.loader import _ident, _node
from customlit.graph.params import Setting, edge_from
from customlit.graph.schema import FORMAT_VERSION, Edge, Node
from customlit.graph.yamlpos import YNode, check_keys, expect_map, load_yaml, read_string
from customlit.limits import MAX_NODES

#: The value types a sub-graph output (and input) may declare: fixed types, as Shader Graph's
#: sub-graph ports are (a dynamic ``T`` would make the outputs' types depend on each use).
VALUE_TYPES = ("float", "float2", "float3", "float4")
#: An input of this type is a texture: the using node names one of its graph's texture
#: properties, and the sub-graph's SampleTexture2D nodes name the input as their ``texture``.
TEXTURE_TYPE = "texture2d"
SUBGRAPH_TYPES = VALUE_TYPES + (TEXTURE_TYPE,)
#: The keys a sub-graph file may have; ``subgraph:`` (its name) is what marks it as one.
SUBGRAPH_KEYS = ("customlit", "subgraph", "doc", "inputs", "outputs", "nodes")
INPUT_KEYS = ("type", "default", "doc")
OUTPUT_KEYS = ("type", "value", "doc")
#: Deepest nesting of sub-graphs inside sub-graphs. Expansion recurses once per level; a material
#: nests two or three, and the bound keeps a long chain of files far from Python's recursion limit.
MAX_SUBGRAPH_DEPTH = 16


@dataclass(frozen=True)
class SubGraphInput:
    name: str
    type: str  # one of SUBGRAPH_TYPES
    default: Edge | None  # None: the using node must connect it
    pos: SourcePos  # the name's key in the sub-graph file
    doc: str = ""


@dataclass(frozen=True)
class SubGraphOutput:
    name: str
    type: str
    value: Edge  # over the sub-graph's inputs, nodes, builtins and the using graph's properties
    pos: SourcePos
    doc: str = ""


@dataclass
class SubGraph:
    path: str
    name: str
    pos: SourcePos  # the file's root
    inputs: dict[str, SubGraphInput]
    outputs: dict[str, SubGraphOutput]
    nodes: dict[str, Node] = field(default_factory=dict)
    doc: str = ""

    @property
    def default_output(self) -> str | None:
        """What a bare reference to the using node means: ``Out``, or the only output."""
        if "Out" in self.outputs:
            return "Out"
        return next(iter(self.outputs)) if len(self.outputs) == 1 else None


def is_subgraph_tree(root: YNode) -> bool:
    return root.is_map() and "subgraph" in root.value


def _type(node: YNode, what: str, types: tuple[str, ...]) -> str:
    value = node.value
    if not isinstance(value, str) or value not in types:
        raise CustomLitError(f"{what} must be one of {', '.join(types)}, not {value!r}", node.pos,
                             did_you_mean(str(value), types))
    return value


def _doc(m: dict[str, YNode]) -> str:
    return read_string(m["doc"], "doc") if "doc" in m else ""


def _inputs(node: YNode) -> dict[str, SubGraphInput]:
    out: dict[str, SubGraphInput] = {}
    for name, value in expect_map(node, "inputs").items():
        kpos = node.key_pos[name]
        _ident(name, kpos, "sub-graph input name")
        if name in BUILTINS:
            raise CustomLitError(f"sub-graph input '{name}' is a builtin name", kpos, "give the input another name")
        m = expect_map(value, f"input '{name}'")
        check_keys(value, INPUT_KEYS, f"input '{name}'")
        if "type" not in m:
            raise CustomLitError(f"sub-graph input '{name}' needs a type", value.pos,
                                 f"one of: {', '.join(SUBGRAPH_TYPES)}")
        ty = _type(m["type"], f"type of input '{name}'", SUBGRAPH_TYPES)
        if ty == TEXTURE_TYPE and "default" in m:
            raise CustomLitError(f"texture input '{name}' takes no default", value.key_pos["default"],
                                 "the using node names one of its texture properties")
        default = edge_from(m["default"], f"default of input '{name}'") if "default" in m else None
        out[name] = SubGraphInput(name, ty, default, kpos, _doc(m))
    return out


def _outputs(node: YNode) -> dict[str, SubGraphOutput]:
    out: dict[str, SubGraphOutput] = {}
    for name, value in expect_map(node, "outputs").items():
        kpos = node.key_pos[name]
        _ident(name, kpos, "sub-graph output name")
        m = expect_map(value, f"output '{name}'")
        check_keys(value, OUTPUT_KEYS, f"output '{name}'")
        for key in ("type", "value"):
            if key not in m:
                raise CustomLitError(f"sub-graph output '{name}' needs a {key}", value.pos,
                                     "e.g. Out: {type: float3, value: mix.Out}")
        ty = _type(m["type"], f"type of output '{name}'", VALUE_TYPES)
        out[name] = SubGraphOutput(name, ty, edge_from(m["value"], f"value of output '{name}'"), kpos, _doc(m))
    return out


def subgraph_from_tree(root: YNode, path: str) -> SubGraph:
    m = expect_map(root, "a sub-graph file")
    check_keys(root, SUBGRAPH_KEYS, "the sub-graph")
    if "customlit" not in m:
        raise CustomLitError("not a customlit sub-graph: it needs 'customlit: 1'", root.pos)
    if m["customlit"].value != FORMAT_VERSION:
        raise CustomLitError(f"unsupported format version {m['customlit'].value!r}", m["customlit"].pos,
                             f"this customlit reads version {FORMAT_VERSION}")
    name = _ident(read_string(m["subgraph"], "subgraph"), m["subgraph"].pos, "sub-graph name")
    inputs = _inputs(m["inputs"]) if "inputs" in m else {}
    if "outputs" not in m or not expect_map(m["outputs"], "outputs"):
        where = m["outputs"].pos if "outputs" in m else root.pos
        raise CustomLitError(f"sub-graph '{name}' declares no outputs", where,
                             "add outputs: {Out: {type: float3, value: ...}}")
    outputs = _outputs(m["outputs"])
    nodes: dict[str, Node] = {}
    if "nodes" in m:
        nm = expect_map(m["nodes"], "nodes")
        if len(nm) > MAX_NODES:
            raise CustomLitError(f"the sub-graph has {len(nm):,} nodes; customlit compiles at most {MAX_NODES:,}",
                                 root.key_pos["nodes"])
        for k, v in nm.items():
            kpos = m["nodes"].key_pos[k]
            if k in inputs:
                raise CustomLitError(f"node id '{k}' is already an input of the sub-graph (at {inputs[k].pos})",
                                     kpos, "give the node another id")
            nodes[k] = _node(k, v, kpos)
    return SubGraph(path, name, root.pos, inputs, outputs, nodes, _doc(m))


def resolve_subgraph_path(graph_param: Setting[str]) -> tuple[str, str]:
    """The file a ``graph:`` value names, relative to the file it is written in, as
    (the path its errors will name, its real path, which identifies it in cycle checks); a
    positioned error at the value if it is not a string or names no file."""
    rel = graph_param.value
    if not isinstance(rel, str) or not rel.strip():
        raise CustomLitError("graph must be the path of a sub-graph file", graph_param.pos,
                             "e.g. graph: subgraphs/rim.yaml (relative to this file)")
    display = os.path.normpath(os.path.join(os.path.dirname(graph_param.pos.file), rel))
    full = os.path.abspath(display)
    if not os.path.isfile(full):
        where = ("is a folder, not a file" if os.path.isdir(full)
                 else f"does not exist (looked in {os.path.dirname(full)})")
        raise CustomLitError(f"sub-graph file '{rel}' {where}", graph_param.pos,
                             "paths are relative to the file that uses the sub-graph")
    return display, os.path.realpath(full)


def load_subgraph(path: str) -> SubGraph:
    """Read a sub-graph file; its positions name ``path``, so pass the path as the user wrote it
    (joined to the using file's folder), and errors read like those of the graph itself."""
    name = path
    root = load_yaml(name)
    if not is_subgraph_tree(root):
        hint = "a sub-graph file starts with 'customlit: 1' and 'subgraph: Name'"
        if root.is_map() and "lighting" in root.value:
            hint = "this is a material graph; a SubGraph node needs a sub-graph file (with 'subgraph: Name', " \
                   "inputs and outputs)"
        raise CustomLitError("not a sub-graph file: it has no 'subgraph:' key", root.pos, hint)
    return subgraph_from_tree(root, name)
