"""Reading ``lighting: {model: custom}`` from the YAML: the ports the graph declares (name,
type, default, range, doc) and its setup, light and indirect functions (body text where it sits,
the setup's outputs), with every name checked against what the functions' scope already holds.

The result is :class:`customlit.defs.custom_model.CustomLighting`, plain data with positions: no
YAML node travels past ``graph/``. Parsing and type-checking the bodies happens when the graph's
library is built, where the properties' and the library's names are known.
"""

from __future__ import annotations

from customlit.defs.custom_model import INPUTS, CustomBody, CustomLighting, FunctionKind, shared_ports
from customlit.defs.models import MODELS, PortSpec
from customlit.defs.nodes import BUILTINS
from customlit.errors import CustomLitError, SourcePos
from customlit.graph.schema import Lighting
from customlit.graph.yamlpos import YNode, check_keys
from customlit.lang.builtins import INTRINSICS
from customlit.lang.checker import Checker
from customlit.lang.names import IDENT, reserved_word
from customlit.lang.parser import parse_expression, string_origin
from customlit.lang.types import Ty, parse_type_name

_PORT_BASES = ("float", "half")


def _value_type(y: YNode, what: str) -> Ty:
    ty = parse_type_name(y.value) if isinstance(y.value, str) else None
    if ty is None or ty.base not in _PORT_BASES or ty.is_matrix:
        raise CustomLitError(f"{what} has type {y.value!r}, not a float or half scalar or vector", y.pos,
                             "use float, float2, float3 or float4 (half works too)")
    return ty


def _reserved(name: str, pos: SourcePos, what: str, taken: dict[str, str]) -> None:
    """Refuse a port or output name that another meaning already has in the functions' scope."""
    if not IDENT.match(name):
        raise CustomLitError(f"{what} '{name}' is not an identifier", pos,
                             "use letters, digits and underscores, not starting with a digit")
    shared = {p.name: p for p in shared_ports()}
    if name in shared:
        p = shared[name]
        raise CustomLitError(f"{what} '{name}' is a port every lit model has ({p.type}, default {p.default})", pos,
                             f"do not declare it: connect it under inputs:, and read it as {name} in the functions")
    vertex = MODELS["custom"].vertex_port(name)
    if vertex is not None:
        raise CustomLitError(f"{what} '{name}' is a vertex-stage port every model has ({vertex.type})", pos,
                             "do not declare it: connect it under inputs:")
    if name in taken:
        raise CustomLitError(f"{what} '{name}' is already {taken[name]}", pos, "give it another name")
    every_input = {k for inputs in INPUTS.values() for k in inputs}
    if name in every_input:
        raise CustomLitError(f"{what} '{name}' is the name of a lighting function input", pos,
                             f"the inputs are {', '.join(sorted(every_input))}; give it another name")
    if name in BUILTINS:
        raise CustomLitError(f"{what} '{name}' is a builtin name of graph expressions", pos,
                             "give it another name; to read the builtin, connect it to a port under inputs:")
    if name in INTRINSICS or parse_type_name(name) is not None or name.startswith("CL_"):
        raise CustomLitError(f"{what} '{name}' is a type, an intrinsic or a library name", pos,
                             "give it another name")
    if (langs := reserved_word(name)) is not None:
        raise CustomLitError(f"{what} '{name}' is a reserved word in {langs}", pos, "give it another name")


def _default_text(y: YNode, ty: Ty, name: str) -> str:
    """A port default as subset text, checked to be a constant of the port's type."""
    v = y.value
    if isinstance(v, bool):
        raise CustomLitError(f"the default of port '{name}' must be a number or an expression, not {v!r}", y.pos)
    if isinstance(v, (int, float)):
        return repr(float(v))
    if y.is_list():
        items = [c.value for c in v]
        if not items or any(isinstance(c, bool) or not isinstance(c, (int, float)) for c in items):
            raise CustomLitError(f"the default of port '{name}' must be a list of numbers", y.pos)
        if len(items) != max(ty.rows, 1):
            raise CustomLitError(f"the default of port '{name}' has {len(items)} numbers, its type {ty} "
                                 f"takes {max(ty.rows, 1)}", y.pos)
        text = ", ".join(repr(float(c)) for c in items)
        return text if ty.rows == 0 else f"{ty}({text})"
    if not isinstance(v, str):
        raise CustomLitError(f"the default of port '{name}' must be a number, a list or an expression", y.pos)
    checker = Checker()
    checker.scopes = [{}]
    try:
        e = checker.expr(parse_expression(v, string_origin(y.pos, y.block)))
    except CustomLitError as exc:
        if exc.message.startswith("undefined name") and exc.hint is None:
            raise CustomLitError(exc.message, exc.pos, "a port default is a constant, e.g. 8.0 or "
                                 "float3(1.0, 1.0, 1.0); connect properties under inputs:") from None
        raise
    checker.coerce(e, ty, y.pos, f"the default of port '{name}'")
    return v


def _ports(y: YNode, taken: dict[str, str]) -> tuple[tuple[PortSpec, ...], tuple[tuple[str, SourcePos], ...]]:

    if not y.is_map():
        raise CustomLitError("ports must map each port name to {type, default}", y.pos,
                             'e.g. ports: {Glossiness: {type: float, default: 32.0}}')
    ports, where = [], []
    for name, py in y.value.items():
        kpos = y.key_pos[name]
        _reserved(name, kpos, "port", taken)
        if isinstance(py.value, str):  # `Glossiness: float`: the type alone, default zero
            py = YNode({"type": py}, py.pos, {"type": py.pos})
        if not py.is_map():
            raise CustomLitError(f"port '{name}' must be {{type, default}} (or just a type)", py.pos,
                                 "e.g. {type: float, default: 32.0}")
        check_keys(py, ("type", "default", "range", "doc"), f"port '{name}'")
        if "type" not in py.value:
            raise CustomLitError(f"port '{name}' needs a type", py.pos, "e.g. type: float3")
        ty = _value_type(py.value["type"], f"port '{name}'")
        default = _default_text(py.value["default"], ty, name) if "default" in py.value else (
            "0.0" if ty.rows == 0 else f"{ty}({', '.join(['0.0'] * ty.rows)})")
        rng = None
        if "range" in py.value:
            r = py.value["range"]
            if ty.rows != 0 or not r.is_list() or len(r.value) != 2 or any(
                    isinstance(c.value, bool) or not isinstance(c.value, (int, float)) for c in r.value):
                raise CustomLitError(f"range of port '{name}' must be [low, high] on a scalar port", r.pos)
            rng = (float(r.value[0].value), float(r.value[1].value))
        doc = py.value["doc"].value if "doc" in py.value else "declared by the graph"
        if not isinstance(doc, str):
            raise CustomLitError(f"doc of port '{name}' must be a string", py.value["doc"].pos)
        ports.append(PortSpec(name, ty, default, doc, rng))
        where.append((name, kpos))
        taken[name] = "a port"
    # By name, as CustomFunction parameters: the generated code never depends on YAML key order.
    return tuple(sorted(ports, key=lambda p: p.name)), tuple(sorted(where))


def _body(kind: str, y: YNode, taken: dict[str, str]) -> CustomBody:

    example = {"setup": "setup: {outputs: {NoV: float}, body: 'NoV = saturate(dot(N, V));'}",
               "light": "light: {body: 'return BaseColor * light.color * saturate(dot(N, light.direction));'}",
               "indirect": "indirect: {body: 'return bakedGI * BaseColor * occlusion;'}"}[kind]
    if isinstance(y.value, str) and kind != "setup":
        return CustomBody(FunctionKind(kind), y.value, y.pos, y.block, y.pos)
    if not y.is_map():
        raise CustomLitError(f"{kind} must be a mapping with a body", y.pos, example)
    check_keys(y, ("outputs", "body") if kind == "setup" else ("body",), f"the {kind} function")
    if "body" not in y.value:
        raise CustomLitError(f"the {kind} function needs a body", y.pos, example)
    b = y.value["body"]
    if not isinstance(b.value, str):
        raise CustomLitError("body must be a string (a YAML block: 'body: |')", b.pos)
    outputs: list[tuple[str, Ty, SourcePos]] = []
    if kind == "setup":
        o = y.value.get("outputs")
        if o is None or not o.is_map() or not o.value:
            raise CustomLitError("the setup function needs outputs: {name: type, ...}", (o or y).pos,
                                 "e.g. outputs: {NoV: float, rim: float}; without outputs, leave setup out")
        for name, ty_node in o.value.items():
            _reserved(name, o.key_pos[name], "setup output", taken)
            outputs.append((name, _value_type(ty_node, f"setup output '{name}'"), o.key_pos[name]))
            taken[name] = "a setup output"
        outputs.sort(key=lambda t: t[0])  # never YAML key order
    return CustomBody(FunctionKind(kind), b.value, b.pos, b.block, y.pos, tuple(outputs))


def read_custom_lighting(sections: dict[str, YNode], lit: Lighting, pos: SourcePos,
                         properties: set[str]) -> CustomLighting:
    """Read ``model: custom``'s sections (structure, names, types, defaults) once the graph's
    properties are known; the bodies are parsed and type-checked when the library is built
    (``ir/custom_model.py``)."""
    if lit.options:
        name = next(iter(lit.options))
        raise CustomLitError(f"lighting model 'custom' has no options (got '{name}')", lit.option_pos.get(name, pos),
                             "the functions are the model: write ports, setup, light and indirect")
    for need in ("light", "indirect"):
        if need not in sections:
            raise CustomLitError(f"lighting: {{model: custom}} needs a '{need}' function", pos,
                                 "see 'Custom lighting' in docs/format.md")
    taken: dict[str, str] = {p: "a graph property" for p in properties}
    ports, where = _ports(sections["ports"], taken) if "ports" in sections else ((), ())
    setup = _body("setup", sections["setup"], taken) if "setup" in sections else None
    return CustomLighting(ports, where, setup, _body("light", sections["light"], taken),
                          _body("indirect", sections["indirect"], taken), pos)
