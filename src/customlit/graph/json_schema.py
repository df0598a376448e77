"""A JSON Schema (draft-07) of the graph format, made from the registries customlit itself reads.

Editors with the YAML language server use it to complete and check graphs as they are typed.
Nothing here lists a node, a model, a port or an option by hand: node types and their ports and
parameters come from ``defs/nodes.py`` (``NODES``), lighting models with their ports and
options from ``defs/models.py`` (``MODELS``), the keys and choices of properties, keywords
and surface settings from ``graph/schema.py``, sub-graph files from ``graph/subgraph.py``. A node
type or model added there is in the next ``customlit schema --json``.

The schema checks what a graph's text alone can get wrong (unknown keys, node types, models,
options, ports; choice values; the shapes of defaults). What needs types or the rest of the graph
(an expression's type, a property that does not exist, a cycle) is left to ``customlit build``,
whose errors name ``file:line:col``.
"""

from __future__ import annotations

import json
from typing import Any

from customlit.defs.models import MODELS, ModelSpec, OptionSpec
from customlit.defs.nodes import BUILTINS, NODES, NodeSpec, Param
from customlit.graph import render_state as rs
from customlit.graph.gradient import GRADIENT_MODES, MAX_KEYS
from customlit.graph.interpolators import INTERPOLATOR_TYPES
from customlit.graph.loader import TOP_KEYS
from customlit.graph.samplers import SAMPLER_ANISO, SAMPLER_KEYS
from customlit.graph.schema import (
    BLEND_MODES,
    CULL_MODES,
    FORMAT_VERSION,
    KEYWORD_KEYS,
    KEYWORD_KINDS,
    KEYWORD_SCOPES,
    KEYWORD_STAGES,
    KIND_TEXTURE_DEFAULTS,
    LIGHTING_KEYS,
    PROPERTY_KEYS,
    PROPERTY_TYPES,
    SAMPLER_FILTERS,
    SAMPLER_WRAPS,
    SURFACE_KEYS,
    TEXTURE_DEFAULTS,
)
from customlit.graph.subgraph import INPUT_KEYS, OUTPUT_KEYS, SUBGRAPH_KEYS, SUBGRAPH_TYPES, TEXTURE_TYPE, VALUE_TYPES
from customlit.graph.toggles import ADDITIONAL_LIGHTS, FOG_MODES, PROBE_KEYS

DRAFT = "http://json-schema.org/draft-07/schema#"
IDENT = "^[A-Za-z_][A-Za-z0-9_]*$"
Schema = dict[str, Any]


def _ref(name: str, description: str | None = None) -> Schema:
    """A reference to a definition. Draft-07 ignores keywords beside a ``$ref``, so a description
    goes on an ``allOf`` around it, where editors show it."""
    ref = {"$ref": f"#/definitions/{name}"}
    return {"allOf": [ref], "description": description} if description else ref


def _onoff(description: str) -> Schema:
    # YAML 1.1 (PyYAML, customlit) reads a bare on/off as a boolean, YAML 1.2 (the language
    # server) as a string: both are accepted.
    return {"description": description, "anyOf": [{"type": "boolean"}, {"enum": ["on", "off"]}]}


def _choice(values: tuple[str, ...]) -> Schema:
    """One of ``values`` as the loader reads it: a bare YAML 1.1 on/off (a boolean to PyYAML)
    stands for the word."""
    extra = [b for word, b in (("off", False), ("on", True)) if word in values]
    return {"enum": list(values) + extra}


def _edge() -> Schema:
    names = ", ".join(f"{n} ({t})" for n, (t, _e, _d) in BUILTINS.items())
    return {
        "description": "A value: a node reference (node or node.Output), a swizzle of one, a number, a list of "
                       "1-4 numbers, or an expression of the shading subset (HLSL syntax) over properties, "
                       f"node ids and the builtins {names}.",
        "anyOf": [{"type": "string", "minLength": 1}, {"type": "number"}, {"type": "boolean"},
                  {"type": "array", "items": {"type": "number"}, "minItems": 1, "maxItems": 4}],
    }


def _sampler() -> Schema:
    # A string is Unity's inline-sampler words (linear_clamp, point_clampU_repeatV,
    # trilinear_repeat_aniso8; graph/samplers.py) or a SamplerState node's id: both identifiers.
    return {
        "description": "an inline sampler state: filter_wrap words (linear_clamp, point_clampU_repeatV, "
                       "trilinear_mirror_once_aniso8), {filter, wrap | wrap_u, wrap_v, aniso}, or the id of a "
                       "SamplerState node",
        "anyOf": [{"type": "string", "pattern": IDENT},
                  {"type": "object", "additionalProperties": False,
                   "properties": {key: _sampler_field(key) for key in SAMPLER_KEYS}}],
    }


def _sampler_field(name: str) -> Schema:
    """One key of a sampler mapping or a SamplerState node."""
    if name == "filter":
        return {"enum": list(SAMPLER_FILTERS)}
    if name == "aniso":
        return {"enum": list(SAMPLER_ANISO)}
    return {"enum": list(SAMPLER_WRAPS)}


def _function_ports(values: Schema) -> Schema:
    return {"type": "object", "propertyNames": {"pattern": IDENT}, "additionalProperties": values}


def _value_type() -> Schema:
    return {"type": "string", "pattern": r"^(float|half|int|uint|bool)([1-4](x[1-4])?)?$",
            "description": "a value type: float, float2, float3, float4, float3x3, int, ..."}


def _param(p: Param) -> Schema:
    """The schema of one node parameter, by its kind (see ``Param``)."""
    kind, _, arg = p.kind.partition(":")
    if kind == "choice":
        out: Schema = {"enum": arg.split("|")}
    elif kind == "int":
        lo, hi = (int(x) for x in arg.split(".."))
        out = {"type": "integer", "minimum": lo, "maximum": hi}
    elif kind == "property":
        out = {"type": "string", "pattern": IDENT, "description": f"the name of a {arg or 'value'} property"}
    elif kind == "swizzle":
        out = {"type": "string", "pattern": "^([xyzw]{1,4}|[rgba]{1,4})$"}
    elif kind in ("code", "path"):
        out = {"type": "string"}
    elif kind == "identifier":
        out = {"type": "string", "pattern": IDENT}
    elif kind == "sampler":
        out = _ref("sampler")
    elif kind == "sampler_field":
        out = _sampler_field(p.name)
    elif kind == "value":
        out = _ref("edge")
    elif kind == "function_inputs":
        out = _function_ports({"anyOf": [_ref("edge"), {"type": "object", "required": ["type", "value"],
                                                        "additionalProperties": False,
                                                        "properties": {"type": _value_type(), "value": _ref("edge")}}]})
    elif kind == "function_outputs":
        out = _function_ports(_value_type())
    else:
        raise ValueError(f"node parameter kind {p.kind!r} has no JSON Schema (graph/json_schema.py: _param)")
    doc = p.doc or out.get("description", "")
    if p.default is not None:
        doc = f"{doc} (default {p.default})".strip()
    if doc and "$ref" in out:
        return {"allOf": [out], "description": doc}
    return {**out, "description": doc} if doc else out


def _port_doc(port) -> str:
    default = "required" if port.default is None else f"default {port.default}"
    return " ".join(x for x in (f"{port.type}, {default}.", port.doc) if x)


def _node(spec: NodeSpec) -> Schema:
    props: Schema = {"type": {"const": spec.name, "description": spec.doc}}
    for port in spec.inputs:
        props[port.name] = _ref("edge", _port_doc(port))
    for p in spec.params:
        props[p.name] = _param(p)
    outs = ", ".join(f"{o.name}: {o.type}" for o in spec.outputs)
    out: Schema = {"type": "object", "description": spec.doc + (f" Outputs: {outs}." if outs else ""),
                   "properties": props}
    required = [p.name for p in spec.inputs if p.default is None]
    required += [p.name for p in spec.params if p.missing is not None]
    # A SubGraph's input ports are declared by the file it names, a Keyword node's by its keyword
    # (On/Off, or the enum's entries): any other key is a port.
    out["additionalProperties"] = _ref("edge") if spec.extra.get("declared_ports") else False
    if required:
        out["required"] = sorted(required)
    return out


def _nodes() -> Schema:
    chooser: Schema = {
        "type": "object",
        "required": ["type"],
        "properties": {"type": {"enum": sorted(NODES), "description": "the node type"}},
        "allOf": [{"if": {"properties": {"type": {"const": name}}, "required": ["type"]},
                   "then": _ref(f"node.{name}")} for name in sorted(NODES)],
    }
    return {"type": "object", "propertyNames": {"pattern": IDENT}, "additionalProperties": chooser,
            "description": "node id -> {type: NodeType, ports and parameters}"}


def _option(o: OptionSpec) -> Schema:
    one: Schema = {"enum": list(o.values)}
    if o.pattern:
        one = {"anyOf": [one, {"type": "string", "pattern": f"^(?:{o.pattern})$"},
                         {"type": "integer", "minimum": 1}]}
    default = "+".join(o.default) if isinstance(o.default, tuple) else o.default
    doc = f"{o.doc} (default {default})"
    if o.multi:
        return {"description": doc, "anyOf": [one, {"type": "array", "items": one, "minItems": 1,
                                                   "uniqueItems": True}]}
    return {**one, "description": doc}


def _model_is(name: str) -> Schema:
    return {"properties": {"lighting": {"anyOf": [
        {"const": name}, {"type": "object", "properties": {"model": {"const": name}}, "required": ["model"]}]}},
        "required": ["lighting"]}


def _model_inputs(m: ModelSpec) -> Schema:
    # The surface ports, then the vertex-stage ports every model takes (VertexOffset, VertexNormal).
    ports = {p.name: _ref("edge", f"{p.type}, default {p.default}. {p.doc}".strip())
             for p in (*m.ports, *m.vertex_ports)}
    if m.name == "custom":  # and whatever ports the graph declares under lighting.ports
        return {"type": "object", "additionalProperties": _ref("edge"), "properties": ports,
                "description": "model: custom's shared master ports and the ports declared under lighting.ports"}
    return {"type": "object", "additionalProperties": False, "properties": ports,
            "description": f"the '{m.name}' model's master ports"}


def _custom_sections() -> Schema:
    """lighting: {model: custom}'s ports and functions (graph/custom_lighting.py reads them)."""
    body = {"type": "string", "description": "the function body in the shading subset (HLSL syntax)"}
    port = {"anyOf": [_value_type(), {
        "type": "object", "required": ["type"], "additionalProperties": False,
        "properties": {"type": _value_type(), "default": {"type": ["number", "array"], "items": {"type": "number"}},
                       "range": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2},
                       "doc": {"type": "string"}}}]}
    function = {"anyOf": [body, {"type": "object", "required": ["body"], "additionalProperties": False,
                                 "properties": {"body": body}}]}
    return {
        "ports": {"type": "object", "propertyNames": {"pattern": IDENT}, "additionalProperties": port,
                  "description": "the master ports the graph declares (name: {type, default, range, doc})"},
        "setup": {"type": "object", "required": ["outputs", "body"], "additionalProperties": False,
                  "properties": {"outputs": {"type": "object", "minProperties": 1, "propertyNames": {"pattern": IDENT},
                                             "additionalProperties": _value_type()}, "body": body},
                  "description": "computed once per pixel; its outputs are visible to light and indirect"},
        "light": dict(function, description="one light's radiance (attenuation applied): returns half3"),
        "indirect": dict(function, description="ambient light (bakedGI, occlusion): returns half3"),
    }


def _lighting_toggles() -> Schema:
    """The per-material lighting toggles (graph/toggles.py)."""
    flag = {"type": "boolean"}
    return {
        "additional_lights": {"enum": list(ADDITIONAL_LIGHTS), "description": "per_pixel (default), per_vertex or "
                              "off: drops the other additional-light keywords and their code"},
        "light_cookies": {**flag, "description": "false drops _LIGHT_COOKIES"},
        "fog": {"enum": list(FOG_MODES), "description": "none drops the fog keywords"},
        "lightmaps": {**flag, "description": "false drops the lightmap keywords (LIGHTMAP_ON, ...)"},
        "reflection_probes": {"description": "false, or {blending: false, box_projection: false}",
                              "anyOf": [flag, {"type": "object", "additionalProperties": False,
                                               "properties": {k: flag for k in PROBE_KEYS}}]},
    }


def _lighting() -> Schema:
    models = sorted(MODELS)
    obj: Schema = {
        "type": "object",
        "required": ["model"],
        "additionalProperties": False,
        "properties": {k: {} for k in LIGHTING_KEYS},
        "allOf": [],
    }
    obj["properties"]["model"] = {"enum": models, "description": "; ".join(f"{n}: {MODELS[n].doc}" for n in models)}
    obj["properties"]["options"] = {"type": "object"}
    custom = _custom_sections()
    obj["properties"].update(custom)
    obj["properties"].update(_lighting_toggles())
    for name in models:
        m = MODELS[name]
        options = {"type": "object", "additionalProperties": False,
                   "properties": {o.name: _option(o) for o in m.options}}
        then: Schema = {"options": options}
        if name != "custom":  # the functions and ports belong to model: custom only
            then.update({k: False for k in custom})
        obj["allOf"].append({"if": {"properties": {"model": {"const": name}}}, "then": {"properties": then}})
    return {"description": "the lighting model: {model: NAME, options: {...}} or just NAME",
            "anyOf": [{"enum": models}, obj]}


#: The ``default:`` each property type takes (the loader's rules for each type).
PROPERTY_DEFAULTS: dict[str, Schema] = {
    "float": {"type": "number"},
    "range": {"type": "number"},
    "int": {"type": "integer"},
    "color": {"type": "array", "items": {"type": "number"}, "minItems": 4, "maxItems": 4},
    "vector": {"type": "array", "items": {"type": "number"}, "minItems": 4, "maxItems": 4},
    "texture2d": {"enum": list(TEXTURE_DEFAULTS)},
    "toggle": _onoff("on for a new material"),
    **{t: {"enum": list(KIND_TEXTURE_DEFAULTS)} for t in ("texturecube", "texture2darray", "texture3d")},
    "gradient": False,  # a gradient's value is its keys (colors, alphas)
}


def _property() -> Schema:
    props: Schema = {k: {} for k in PROPERTY_KEYS}
    props.update({
        "type": _choice(PROPERTY_TYPES),
        "label": {"type": "string", "description": "inspector label (default: the name without its leading _)"},
        "range": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2,
                  "description": "[min, max] of a Range slider"},
        "keyword": {"type": "string", "pattern": IDENT, "description": "toggles: the keyword [Toggle(KEYWORD)] sets"},
        "scale_offset": {"type": "boolean", "description": "textures: tiling/offset, NAME_ST"},
        "hdr": {"type": "boolean", "description": "colours: [HDR]"},
        "attributes": {"type": "array", "items": {"type": "string"}, "description": "extra inspector attributes"},
        "order": {"type": "integer", "description": "inspector position (ties sorted by name)"},
        "file": {"type": "string", "description": "textures: an image beside the graph that builds ship"},
        "precision": {"enum": ["float", "half"],
                      "description": "float, range, color, vector: half declares the cbuffer member half"},
        "flipbook": {"type": "array", "items": {"type": "integer", "minimum": 1}, "minItems": 2, "maxItems": 2,
                     "description": "texture2darray/texture3d: the file's [columns, rows] of slices"},
        "mode": _choice(GRADIENT_MODES),
        "instanced": {"type": "boolean", "description": "numbers, colours, vectors: per instance (GPU instancing "
                      "buffer and DOTS block), the SRP Batcher cbuffer keeps it too"},
        "colors": {"type": "array", "minItems": 1, "maxItems": MAX_KEYS,
                   "items": {"type": "array", "items": {"type": "number"}, "minItems": 4, "maxItems": 4},
                   "description": "gradients: colour keys [r, g, b, time]"},
        "alphas": {"type": "array", "minItems": 1, "maxItems": MAX_KEYS,
                   "items": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2},
                   "description": "gradients: alpha keys [alpha, time]"},
    })
    rules = [{"if": {"properties": {"type": {"const": t}}, "required": ["type"]},
              "then": {"properties": {"default": PROPERTY_DEFAULTS[t]}}} for t in PROPERTY_TYPES]
    rules.append({"if": {"properties": {"type": {"const": "range"}}, "required": ["type"]},
                  "then": {"required": ["range"]}})
    return {"type": "object", "required": ["type"], "additionalProperties": False, "properties": props,
            "allOf": rules}


def _keyword() -> Schema:
    props: Schema = {k: {} for k in KEYWORD_KEYS}
    props.update({"kind": _choice(KEYWORD_KINDS), "scope": _choice(KEYWORD_SCOPES),
                  "stage": _choice(KEYWORD_STAGES), "default": {},
                  "entries": {"type": "array", "minItems": 2, "uniqueItems": True,
                              "items": {"type": "string", "pattern": IDENT},
                              "description": "an enum keyword's entries: Unity keywords NAME_ENTRY"}})
    # An enum keyword's default is one of its entries (the loader checks which).
    enum_default = {"type": "string", "pattern": IDENT, "description": "the entry a new material has"}
    return {"type": "object", "additionalProperties": False, "properties": props,
            "if": {"required": ["entries"]}, "then": {"properties": {"default": enum_default}},
            "else": {"properties": {"default": _onoff("on for a new material")}}}


def _stencil_face() -> Schema:
    ops = _choice(tuple(rs.STENCIL_OPS))
    return {"comp": _choice(tuple(rs.STENCIL_COMPARES)), "pass": ops, "fail": ops, "zfail": ops}


def _pass_state() -> Schema:
    """The per-pass render state (graph/render_state.py), as surface: and surface.passes take it."""
    mask = {"type": "integer", "minimum": 0, "maximum": 255}
    face = {"type": "object", "additionalProperties": False, "properties": _stencil_face()}
    stencil = {"type": "object", "additionalProperties": False,
               "properties": {"ref": mask, "read_mask": mask, "write_mask": mask, **_stencil_face(),
                              "front": face, "back": face}}
    return {"ztest": _choice(tuple(rs.ZTESTS)), "zwrite": {"type": "boolean"},
            "color_mask": {"anyOf": [{"enum": [0, "0"]}, {"type": "string", "pattern": "^(?!.*(.).*\\1)[RGBA]+$"}],
                           "description": "0 or letters of R, G, B, A"},
            "offset": {"type": "array", "items": {"type": "number"}, "minItems": 2, "maxItems": 2,
                       "description": "[factor, units]"},
            "stencil": stencil}


def _surface() -> Schema:
    props: Schema = {k: {} for k in SURFACE_KEYS}
    state = _pass_state()
    props.update({"alpha_clip": {"type": "boolean"}, "cull": _choice(CULL_MODES),
                  "blend": _choice(BLEND_MODES), "zwrite": {"type": "boolean"}})
    props.update({k: state[k] for k in ("ztest", "color_mask", "offset", "stencil")})
    queue = "^(" + "|".join(rs.QUEUES) + ")\\s*([+-]\\s*[0-9]+)?$"
    props.update({
        "queue": {"anyOf": [{"type": "integer", "minimum": 0, "maximum": 5000}, {"type": "string", "pattern": queue}],
                  "description": "a queue name with an optional offset (Transparent+1) or 0..5000"},
        "alpha_to_mask": {"type": "boolean"}, "cast_shadows": {"type": "boolean"},
        "receive_shadows": {"type": "boolean"},
        "passes": {"type": "object", "additionalProperties": False,
                   "properties": {name: _ref("pass_state") for name in rs.STATE_PASSES}}})
    return {"type": "object", "additionalProperties": False, "properties": props}


def _graph() -> Schema:
    props: Schema = {k: {} for k in TOP_KEYS}
    props.update({
        "customlit": {"const": FORMAT_VERSION, "description": "the format version"},
        "shader": {"type": "string", "description": "Unity shader path, e.g. CustomLit/Lit"},
        "name": {"type": "string", "pattern": IDENT, "description": "output file base name"},
        "lighting": _ref("lighting"),
        "properties": {"type": "object", "propertyNames": {"pattern": IDENT},
                       "additionalProperties": _ref("property")},
        "keywords": {"type": "object", "propertyNames": {"pattern": IDENT}, "additionalProperties": _ref("keyword")},
        "nodes": _ref("nodes"),
        "inputs": {"type": "object", "description": "the lighting model's master ports -> values",
                   "additionalProperties": _ref("edge")},
        "interpolators": {"type": "object", "propertyNames": {"pattern": IDENT},
                          "description": "custom interpolators: values the vertex stage computes and "
                                         "CustomInterpolator nodes read per pixel",
                          "additionalProperties": {"type": "object", "required": ["type", "value"],
                                                   "additionalProperties": False,
                                                   "properties": {"type": {"enum": list(INTERPOLATOR_TYPES)},
                                                                  "value": _ref("edge")}}},
        "surface": _ref("surface"),
    })
    return {"type": "object", "required": ["customlit", "lighting"], "additionalProperties": False,
            "properties": props,
            "allOf": [{"if": _model_is(n), "then": {"properties": {"inputs": _ref(f"inputs.{n}")}}}
                      for n in sorted(MODELS)]}


def _subgraph() -> Schema:
    doc = {"type": "string"}
    inp: Schema = {k: {} for k in INPUT_KEYS}
    inp.update({"type": {"enum": list(SUBGRAPH_TYPES)}, "default": _ref("edge"), "doc": doc})
    out: Schema = {k: {} for k in OUTPUT_KEYS}
    out.update({"type": {"enum": list(VALUE_TYPES)}, "value": _ref("edge"), "doc": doc})
    no_default = {"if": {"properties": {"type": {"const": TEXTURE_TYPE}}, "required": ["type"]},
                  "then": {"not": {"required": ["default"]}}}
    props: Schema = {k: {} for k in SUBGRAPH_KEYS}
    props.update({
        "customlit": {"const": FORMAT_VERSION},
        "subgraph": {"type": "string", "pattern": IDENT, "description": "the sub-graph's name"},
        "doc": doc,
        "inputs": {"type": "object", "propertyNames": {"pattern": IDENT, "not": {"enum": sorted(BUILTINS)}},
                   "additionalProperties": {"type": "object", "required": ["type"], "additionalProperties": False,
                                            "properties": inp, "allOf": [no_default]}},
        "outputs": {"type": "object", "minProperties": 1, "propertyNames": {"pattern": IDENT},
                    "additionalProperties": {"type": "object", "required": ["type", "value"],
                                             "additionalProperties": False, "properties": out}},
        "nodes": _ref("nodes"),
    })
    return {"type": "object", "required": ["customlit", "subgraph", "outputs"], "additionalProperties": False,
            "properties": props,
            "description": "a sub-graph file, used from a graph as {type: SubGraph, graph: path}"}


def json_schema() -> Schema:
    """The schema of a graph file or a sub-graph file (told apart by the ``subgraph:`` key)."""
    definitions: Schema = {
        "edge": _edge(),
        "sampler": _sampler(),
        "nodes": _nodes(),
        "lighting": _lighting(),
        "property": _property(),
        "keyword": _keyword(),
        "surface": _surface(),
        "pass_state": {"type": "object", "additionalProperties": False, "properties": _pass_state()},
        "graph": _graph(),
        "subgraph": _subgraph(),
    }
    for name, spec in NODES.items():
        definitions[f"node.{name}"] = _node(spec)
    for name, m in MODELS.items():
        definitions[f"inputs.{name}"] = _model_inputs(m)
    return {
        "$schema": DRAFT,
        "title": f"customlit graph (format {FORMAT_VERSION})",
        "description": "A customlit material graph, or a sub-graph file. Generated by 'customlit schema --json'.",
        "definitions": definitions,
        "if": {"type": "object", "required": ["subgraph"]},
        "then": _ref("subgraph"),
        "else": _ref("graph"),
    }


def json_schema_text() -> str:
    """The schema as the CLI prints it: sorted keys, so the same registries give the same bytes."""
    return json.dumps(json_schema(), indent=2, sort_keys=True, ensure_ascii=False) + "\n"
