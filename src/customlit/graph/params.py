"""A node's ports and parameters read from YAML into typed values, driven by its ``NodeSpec``.

This is the one place that looks at a node's raw YAML: the loader hands each node's mapping here
and keeps only what comes out (edges for ports and value parameters, :class:`Setting`,
:class:`SamplerState`, :class:`FunctionPort` lists, :class:`Code`), so no YAML node travels past
``graph/``. Everything a node's text alone can get wrong (an unknown key, a missing parameter, a
choice that is not one, a malformed sampler or CustomFunction signature) is refused here with the
position of the offending text; what needs the rest of the graph (a property that does not exist,
an expression's types) is checked when the IR is built (``nodes/``).

Each :class:`~customlit.defs.nodes.Param` kind has one reader below (``READERS``); a new kind
is one more function there.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from customlit.defs.nodes import NodeSpec, Param
from customlit.errors import CustomLitError, SourcePos, did_you_mean
from customlit.graph.samplers import SamplerState, sampler_state
from customlit.graph.schema import Code, Edge, FunctionPort, ParamValue, Setting  # noqa: F401 (readers' values)
from customlit.graph.yamlpos import YNode, read_vector
from customlit.lang.types import Ty, parse_type_name

# ---- Values shared with the loader ---------------------------------------------------------


def edge_from(node: YNode, what: str) -> Edge:
    """An edge from a YAML value: expression text, a number, or a list of 1-4 numbers."""
    v = node.value
    if isinstance(v, bool):
        return Edge("true" if v else "false", node.pos, constant=1.0 if v else 0.0)
    if isinstance(v, (int, float)):
        return Edge(repr(float(v)), node.pos, constant=float(v))
    if isinstance(v, str):
        return Edge(v, node.pos, block=node.block)
    if node.is_list():
        values = list(read_vector(node, what, (1, 2, 3, 4)))
        return Edge("", node.pos, constant=values)
    raise CustomLitError(f"{what} must be an expression, a number or a list of numbers", node.pos)


def value_type(y: YNode) -> Ty:
    """A numeric type name (``float3``, ``float4x4``, ``int``)."""
    ty = parse_type_name(str(y.value)) if isinstance(y.value, str) else None
    if ty is None or not ty.is_numeric:
        raise CustomLitError(f"'{y.value}' is not a value type", y.pos, "use float, float2, float3, float4, ...")
    return ty


def _alternatives(items: list[str]) -> str:
    """'a or b', 'a, b or c'."""
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " or " + items[-1]


# ---- One reader per Param kind --------------------------------------------------------------


def _scalar_name(y: YNode, p: Param) -> Setting[str]:
    """A name the builder looks up (a property, a mask): the checks that need the graph come later,
    so any scalar is kept as its text and reported there ("undefined property '3'")."""
    if y.is_map() or y.is_list():
        raise CustomLitError(f"{p.name} must be a name, not a {'mapping' if y.is_map() else 'list'}", y.pos,
                             p.doc or None)
    return Setting(y.value if isinstance(y.value, str) else str(y.value), y.pos)


def _choice(y: YNode, p: Param) -> Setting[str]:
    allowed = p.kind.split(":", 1)[1].split("|")
    if y.value not in allowed:
        which = f"one of {', '.join(allowed)}" if len(allowed) > 2 else _alternatives(allowed)
        raise CustomLitError(f"{p.name} must be {which}, not {y.value!r}", y.pos,
                             did_you_mean(str(y.value), allowed))
    return Setting(y.value, y.pos)


def _int_range(y: YNode, p: Param) -> Setting[int]:
    lo, hi = (int(x) for x in p.kind.split(":", 1)[1].split(".."))
    v = y.value
    if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
        raise CustomLitError(f"{p.name} must be {_alternatives([str(i) for i in range(lo, hi + 1)])}, not {v!r}",
                             y.pos)
    return Setting(v, y.pos)


def _identifier(y: YNode, p: Param) -> Setting[str]:
    if not isinstance(y.value, str) or not y.value.isidentifier():
        raise CustomLitError(f"{p.name} must be an identifier", y.pos)
    return Setting(y.value, y.pos)


def _path(y: YNode, p: Param) -> Setting[str]:
    """A file path, relative to the file it is written in (checked when the file is read)."""
    if not isinstance(y.value, str) or not y.value.strip():
        raise CustomLitError(f"{p.name} must be a file path", y.pos, p.doc or None)
    return Setting(y.value, y.pos)


def _value(y: YNode, p: Param) -> Edge:
    return edge_from(y, p.name)


def _code(y: YNode, p: Param) -> Code:
    if not isinstance(y.value, str):
        raise CustomLitError(f"{p.name} must be a string (a YAML block: '{p.name}: |')", y.pos)
    return Code(y.value, y.pos, y.block)


def _sampler(y: YNode, p: Param) -> SamplerState:
    return sampler_state(y)


def _sampler_field(y: YNode, p: Param) -> Setting:
    """One setting of a ``SamplerState`` node, kept raw: the node checks them together
    (``graph/samplers.py``), as a ``sampler:`` mapping's."""
    if y.is_map() or y.is_list():
        raise CustomLitError(f"{p.name} must be a word or a number", y.pos)
    return Setting(y.value, y.pos)


def _function_inputs(y: YNode, p: Param) -> tuple[FunctionPort, ...]:
    if not y.is_map():
        raise CustomLitError("inputs must map names to values (or to {type, value})", y.pos)
    out = []
    # Sorted by name so that the generated code never depends on YAML key order.
    for name, v in sorted(y.value.items()):
        kpos = y.key_pos[name]
        if not name.isidentifier():
            raise CustomLitError(f"input name '{name}' is not an identifier", kpos)
        declared: Ty | None = None
        value_node = v
        if v.is_map():
            if "type" not in v.value or "value" not in v.value:
                raise CustomLitError(f"input '{name}' needs 'type' and 'value'", v.pos)
            declared = value_type(v.value["type"])
            value_node = v.value["value"]
        out.append(FunctionPort(name, kpos, declared, edge_from(value_node, f"input '{name}'")))
    return tuple(out)


def _function_outputs(y: YNode, p: Param) -> tuple[FunctionPort, ...]:
    if not y.is_map() or not y.value:
        raise CustomLitError("outputs must map each output name to its type, e.g. {Out: float3}", y.pos)
    out = []
    for name, v in sorted(y.value.items()):
        if not name.isidentifier():
            raise CustomLitError(f"output name '{name}' is not an identifier", y.key_pos[name])
        out.append(FunctionPort(name, y.key_pos[name], value_type(v)))
    return tuple(out)


Reader = Callable[[YNode, Param], Any]

#: Param kind (the part before ':') -> its reader. Kinds are documented on ``Param``.
READERS: dict[str, Reader] = {
    "property": _scalar_name,
    "swizzle": _scalar_name,
    "choice": _choice,
    "int": _int_range,
    "identifier": _identifier,
    "path": _path,
    "value": _value,
    "code": _code,
    "sampler": _sampler,
    "sampler_field": _sampler_field,
    "function_inputs": _function_inputs,
    "function_outputs": _function_outputs,
}


def _default(p: Param, pos: SourcePos) -> ParamValue | None:
    if p.kind == "sampler":
        return SamplerState(pos=pos)
    return None if p.default is None else Setting(p.default, pos)


def read_node(spec: NodeSpec, node_id: str, fields: dict[str, YNode], key_pos: dict[str, SourcePos],
              pos: SourcePos) -> tuple[dict[str, Edge], dict[str, ParamValue]]:
    """A node's connected ports (edges; unconnected ports are left to the builder, which knows
    their defaults) and its parameters (typed; defaults filled in), from its YAML mapping less the
    ``type`` key."""
    ports = [p.name for p in spec.inputs]
    names = ports + [p.name for p in spec.params]
    # A node whose ports a file declares (SubGraph: ``NodeSpec.extra["declared_ports"]``) takes any
    # other key as an edge; the builder checks the names against the file it reads.
    declared = spec.extra.get("declared_ports", False)
    for key in fields:
        if key not in names and not declared:
            hint = did_you_mean(key, names) or (f"{spec.name} takes: {', '.join(names)}" if names
                                                else f"{spec.name} takes no inputs")
            raise CustomLitError(f"{spec.name} node '{node_id}' has no port '{key}'", key_pos.get(key, pos), hint)
    inputs: dict[str, Edge] = {}
    if declared:
        for key in sorted(fields):
            if key not in names:
                inputs[key] = edge_from(fields[key], f"input '{key}'")
    for port in spec.inputs:
        if port.name in fields:
            inputs[port.name] = edge_from(fields[port.name], f"input '{port.name}'")
        elif port.default is None:
            raise CustomLitError(f"{spec.name} node '{node_id}' is missing input '{port.name}'", pos,
                                 f"add '{port.name}: <value or node.port>'")
    params: dict[str, ParamValue] = {}
    for p in spec.params:
        if p.name in fields:
            params[p.name] = READERS[p.kind.split(":", 1)[0]](fields[p.name], p)
        elif p.missing is not None:
            raise CustomLitError(f"{spec.name} node '{node_id}' is missing {p.missing}", pos, p.hint)
        elif (d := _default(p, pos)) is not None:
            params[p.name] = d
    return inputs, params


def node_edges(inputs: dict[str, Edge], params: dict[str, ParamValue]):
    """Every edge of a node, ports first: where its references to other nodes can be."""
    yield from inputs.values()
    for v in params.values():
        if isinstance(v, Edge):
            yield v
        elif isinstance(v, tuple):
            yield from (fp.value for fp in v if fp.value is not None)
