"""Graph -> IR: resolve every edge to a typed expression and every node to named values.

This is where a graph's meaning is checked: node types and ports, references between nodes
(with cycle detection), expression syntax and types (HLSL rules), CustomFunction bodies, and
the master inputs the lighting model takes. Errors point into the YAML file.
"""

from __future__ import annotations

import copy
import functools
from dataclasses import dataclass

from customlit.errors import CustomLitError, CustomLitWarning, SourcePos, did_you_mean
from customlit.graph.schema import Edge, Graph, Node
from customlit.graph.yamlpos import YNode
from customlit.ir.specialize import specialize_module
from customlit.ir.values import SurfaceIR, Value, map_children, value_refs, value_var, walk
from customlit.lang import ast as A
from customlit.lang.checker import Checker, Program, Symbol
from customlit.lang.parser import load_library_module, parse_body, parse_expression, string_origin
from customlit.lang.types import FLOAT, INT, Ty, conversion, parse_type_name
from customlit.lighting.features import feature_properties
from customlit.lighting.models import MODELS, ModelSpec, OptionSpec
from customlit.nodes.library import BUILTINS, NODES, NodeSpec, Port

FLOAT4 = Ty("float", 4)
PROFILE_SYMBOLS = {"urp14": "CL_URP14", "urp17": "CL_URP17", "urp17.1": "CL_URP171", "preview": "CL_URP17"}


@dataclass(frozen=True)
class ResolvedModel:
    spec: ModelSpec
    options: dict[str, object]

    def fixed_symbols(self, profile: str) -> dict[str, bool]:
        fixed = {sym: False for sym in set(PROFILE_SYMBOLS.values())}
        fixed[PROFILE_SYMBOLS[profile]] = True
        if profile in ("urp17.1",):
            fixed["CL_URP17"] = True
        fixed["CL_MODEL_MAIN_LIGHT_TERM"] = self.spec.main_light_term
        for opt in self.spec.options:
            for sym in opt.all_symbols(self.spec.name):
                fixed[sym] = False
            for sym in opt.symbols(self.spec.name, self.options[opt.name]):
                fixed[sym] = True
        return fixed

    def textures(self) -> list:
        """The model's data textures these options use (``ModelSpec.textures`` whose ``when`` holds)."""
        from customlit.lighting.textures import used_textures

        return used_textures(self.spec, self.options, self.fixed_symbols("urp17"))

    @property
    def option_tag(self) -> str:
        """A file-name suffix naming the non-default options ('' for the defaults)."""
        parts = []
        for opt in self.spec.options:
            value = self.options[opt.name]
            if value != opt.default:
                text = "+".join(value) if isinstance(value, tuple) else str(value)
                parts.append(f"{opt.name}-{text}")
        return ("_" + "_".join(parts)) if parts else ""


def _option_value(opt: OptionSpec, raw, pos: SourcePos):
    if opt.multi:
        items = raw if isinstance(raw, list) else [raw]
        for it in items:
            if it not in opt.values:
                raise CustomLitError(f"option '{opt.name}' has no value {it!r}", pos,
                                     did_you_mean(str(it), opt.values) or f"choose from {', '.join(opt.values)}")
        if not items:
            raise CustomLitError(f"option '{opt.name}' needs at least one of {', '.join(opt.values)}", pos)
        return tuple(v for v in opt.values if v in items)
    if isinstance(raw, int) and not isinstance(raw, bool):
        raw = str(raw)  # YAML reads `lut: 64` as a number
    if raw not in opt.values and opt.pattern and isinstance(raw, str):
        import re

        if re.fullmatch(opt.pattern, raw):
            return raw
        raise CustomLitError(f"option '{opt.name}' must be one of {', '.join(opt.values)} or match "
                             f"{opt.pattern}, not {raw!r}", pos, did_you_mean(raw, opt.values))
    if raw not in opt.values:
        raise CustomLitError(f"option '{opt.name}' must be one of {', '.join(opt.values)}, not {raw!r}", pos,
                             did_you_mean(str(raw), opt.values))
    return raw


def resolve_model(graph: Graph) -> ResolvedModel:
    lit = graph.lighting
    spec = MODELS.get(lit.model)
    if spec is None:
        raise CustomLitError(f"unknown lighting model '{lit.model}'", lit.pos,
                             did_you_mean(lit.model, MODELS) or f"models: {', '.join(sorted(MODELS))}")
    options: dict[str, object] = {}
    known = {o.name: o for o in spec.options}
    for name, raw in lit.options.items():
        if name not in known:
            hint = did_you_mean(name, known) or (
                f"'{spec.name}' options: {', '.join(known)}" if known else f"'{spec.name}' has no options")
            raise CustomLitError(f"unknown option '{name}' for lighting model '{spec.name}'",
                                 lit.option_pos.get(name, lit.pos), hint)
        options[name] = _option_value(known[name], raw, lit.option_pos.get(name + ".value", lit.pos))
    for o in spec.options:
        options.setdefault(o.name, o.default)
    return ResolvedModel(spec, {o.name: options[o.name] for o in spec.options})  # spec order, not YAML's


# ---- Library programs --------------------------------------------------------------------


def surface_module(spec: ModelSpec) -> A.Module:
    """``struct CustomLitSurface`` with the model's ports, and the accessor the light loop uses."""
    fields = [A.Field(p.type, p.name) for p in spec.ports]
    items: list = [A.StructDef(None, "CustomLitSurface", fields)]
    normal = "s.NormalTS" if spec.port("NormalTS") else "float3(0.0, 0.0, 1.0)"
    items += load_text_module(f"half3 CL_SurfaceNormalTS(CustomLitSurface s) {{ return {normal}; }}\n",
                              "<generated>").items
    return A.Module("<surface>", items)


@functools.lru_cache(maxsize=32)
def _text_module(text: str, name: str) -> A.Module:
    from customlit.lang.parser import parse_module

    return parse_module(text, name)


def load_text_module(text: str, name: str) -> A.Module:
    return copy.deepcopy(_text_module(text, name))


def feature_module() -> A.Module:
    """Declarations of the properties feature keywords read, so every branch type-checks."""
    items = [A.UniformDecl(None, FLOAT, p.name) for p in feature_properties()]
    return A.Module("<features>", items)


def texture_module(model: ResolvedModel) -> A.Module:
    """``TEXTURE2D``/``SAMPLER`` globals for the model's data textures, so the model code that
    samples them type-checks. The URP target declares them in the .shader's material block
    (with the property); GLSL prints this module as the ``uniform sampler2D`` it binds."""
    # NAME_TexelSize (1/w, 1/h, w, h), which Unity sets for every texture property, lets the model
    # put its table's end samples exactly on the ends of the coordinate range.
    text = "".join(f"TEXTURE2D({t.name});\nSAMPLER(sampler{t.name});\nuniform float4 {t.name}_TexelSize;\n"
                   for t in model.textures())
    return load_text_module(text, "<model textures>") if text else A.Module("<model textures>", [])


def library_modules(model: ResolvedModel, profile: str) -> dict[str, A.Module]:
    """Specialised, unchecked modules in dependency order: runtime, features, textures, surface,
    model..."""
    fixed = model.fixed_symbols(profile)
    mods = {"runtime": specialize_module(load_library_module("customlit.runtime", "preview.hlsl"), fixed),
            "features": feature_module(),
            "textures": texture_module(model),
            "surface": surface_module(model.spec)}
    for name in model.spec.modules:
        mods[name] = specialize_module(load_library_module("customlit.lighting", name), fixed)
    return mods


@functools.lru_cache(maxsize=16)
def _checked_library(model_name: str, options_key: tuple, profile: str) -> tuple[Program, dict[str, A.Module]]:
    spec = MODELS[model_name]
    model = ResolvedModel(spec, dict(options_key))
    checker = Checker()
    mods = library_modules(model, profile)
    for m in mods.values():
        checker.add_module(m)
    return checker.program, mods


def checked_library(model: ResolvedModel, profile: str) -> tuple[Program, dict[str, A.Module]]:
    """The type-checked library for a model, cached: a build checks it once per model/profile."""
    key = tuple(sorted(model.options.items()))
    program, mods = _checked_library(model.spec.name, key, profile)
    return copy.deepcopy(program), copy.deepcopy(mods)


# ---- Building ----------------------------------------------------------------------------


def property_type(ptype: str) -> Ty:
    """The cbuffer type backing a property. ShaderLab's ``Integer`` is backed by an ``int``
    (Unity sets it with SetInteger); a ``float`` there would read the int's bits."""
    if ptype == "int":
        return INT
    return FLOAT4 if ptype in ("color", "vector") else FLOAT


def _sanitize(name: str) -> str:
    return "".join(c if c.isalnum() or c == "_" else "_" for c in name)


class Builder:
    def __init__(self, graph: Graph, profile: str = "urp17"):
        self.graph = graph
        self.model = resolve_model(graph)
        program, self.library = checked_library(self.model, profile)
        self.program = program
        self._declare_properties()
        self.values: dict[str, Value] = {}
        self.node_outputs: dict[str, dict[str, str]] = {}
        self.builtins_used: set[str] = set()
        self.functions: dict[str, tuple[A.FuncDef, str]] = {}
        self.samplers: dict[str, dict] = {}
        self.inline_samplers: set[str] = set()
        self.taken_names: set[str] = set(BUILTINS) | set(graph.properties) | {"IN", "surface"}
        # The names expressions may use, kept up to date as values are made (rebuilding it for each
        # expression made building quadratic in the node count).
        self._parsed: dict[tuple, A.Expr] = {}
        self.warnings: list[CustomLitWarning] = []
        self.vertex_ports: dict[str, A.Expr] = {}  # connected VertexOffset/VertexNormal (ir/stages.py)
        self.scope: dict[str, Symbol] = {name: Symbol(parse_type_name(t), "builtin", writable=False)
                                         for name, (t, _e, _d) in BUILTINS.items()}

    # Scope ----------------------------------------------------------------------------------
    def _declare_properties(self) -> None:
        g = self.program.globals
        feature_props = {p.name for p in feature_properties()}
        for p in self.graph.properties.values():
            if p.name in feature_props:  # declared by the features module; the graph sets its UI
                if p.type not in ("float", "range"):
                    raise CustomLitError(f"property '{p.name}' is read by a feature keyword as a float", p.pos,
                                         "declare it as type: range or float")
                continue
            if p.name in g:
                raise CustomLitError(f"property name '{p.name}' is already used by the URP library", p.pos,
                                     "rename the property")
            if p.is_texture:
                g[p.name] = Symbol(Ty("Texture2D"), "texture", writable=False)
                g["sampler" + p.name] = Symbol(Ty("SamplerState"), "texture", writable=False)
                g[p.name + "_TexelSize"] = Symbol(FLOAT4, "global", writable=False)
                if p.scale_offset:
                    g[p.name + "_ST"] = Symbol(FLOAT4, "global", writable=False)
            else:
                g[p.name] = Symbol(property_type(p.type), "global", writable=False)

    # Expressions ----------------------------------------------------------------------------
    def parse_edge(self, edge: Edge, keep: bool = False) -> A.Expr:
        """The untyped tree of an edge. ``keep``: also keep it for the one later call that builds the
        edge (finding a node's references parses every edge first; parsing it again doubled the
        cost of a large graph). The builder rewrites trees in place, so a kept tree is handed out once."""
        if edge.constant is not None:
            return _constant_expr(edge.constant, edge.pos)
        key = (edge.text, edge.pos, edge.block)
        tree = self._parsed.pop(key, None)
        if tree is None:
            tree = parse_expression(edge.text, string_origin(edge.pos, edge.block))
            if keep:
                self._parsed[key] = tree
        return tree

    def port_default(self, p, ports: dict[str, A.Expr], port_types: dict[str, Ty]) -> A.Expr:
        """A port's default expression. It may name ports declared before it (the cloth model's
        SheenColor defaults to ``sqrt(BaseColor)``), which then stand for whatever the graph
        connected to them."""
        pos = self.graph.lighting.pos
        earlier = {name: Symbol(port_types[name], "port", writable=False) for name in ports}
        e = self.resolve(parse_expression(p.default, string_origin(pos)), extra=earlier)
        for n in walk(e):
            if isinstance(n, A.Var) and n.name in earlier:
                n.kind = "port"
        e = _substitute_ports(e, ports)
        return Checker(self.program).coerce(e, p.type, pos, p.name)

    def resolve(self, expr: A.Expr, extra: dict[str, Symbol] | None = None) -> A.Expr:
        """Rewrite node references to values, then type-check against the graph's scope."""
        expr = self._rewrite_refs(expr)
        checker = Checker(self.program)
        checker.scopes = [self.scope, extra] if extra else [self.scope]
        out = checker.expr(expr)
        for n in walk(out):
            if isinstance(n, A.Var) and n.name in BUILTINS and (not extra or n.name not in extra):
                n.kind = "builtin"
                self.builtins_used.add(n.name)
            elif isinstance(n, A.Var) and n.name in self.values:
                n.kind = "value"
        return out

    def _rewrite_refs(self, e: A.Expr) -> A.Expr:
        if isinstance(e, A.Member) and isinstance(e.base, A.Var) and e.base.name in self.node_outputs:
            ports = self.node_outputs[e.base.name]
            if e.name in ports:
                return A.Var(e.pos, ports[e.name])
        if isinstance(e, A.Var) and e.name in self.node_outputs:
            node = self.graph.nodes[e.name]
            spec = NODES[node.type]
            return A.Var(e.pos, self.node_outputs[e.name][spec.default_output])
        return map_children(e, self._rewrite_refs)

    def edge(self, edge: Edge, want: Ty | None, what: str) -> A.Expr:
        expr = self.resolve(self.parse_edge(edge))
        if want is None:
            return expr
        return self.coerce(expr, want, edge.pos, what)

    def coerce(self, e: A.Expr, want: Ty, pos: SourcePos | None, what: str) -> A.Expr:
        """HLSL's implicit conversion, with a warning where it drops components: HLSL truncates a
        float3 given to a float silently, which is how a colour ends up as its red channel."""
        if conversion(e.ty, want) == "truncate":
            kept = "xyzw"[: want.rows] if want.is_vector else "x"
            self.warnings.append(CustomLitWarning(
                f"{what} takes a {want}; the {e.ty} value is truncated to .{kept}", pos or e.pos,
                f"add the swizzle you mean, e.g. .{kept}"))
        return Checker(self.program).coerce(e, want, pos, what)

    # Nodes ----------------------------------------------------------------------------------
    def new_value(self, preferred: str, expr: A.Expr | None, ty: Ty, pos: SourcePos | None) -> Value:
        name = _sanitize(preferred)
        base, i = name, 2
        while name in self.taken_names or name in self.values:
            name = f"{base}_{i}"
            i += 1
        self.taken_names.add(name)
        v = Value(name, ty, expr, pos)
        self.values[name] = v
        if ty != Ty("void"):  # a CustomFunction's call value is a statement, not a name
            self.scope[name] = Symbol(ty, "value", writable=False)
        return v

    def build_node(self, node: Node) -> None:
        spec = NODES[node.type]
        outs: dict[str, str] = {}
        self.node_outputs[node.id] = outs
        builder = spec.builder
        if builder == "custom_function":
            self._custom_function(node)
            return
        if builder in ("property", "constant", "expression"):
            expr = self._value_node(node, builder)
            v = self.new_value(node.id, expr, expr.ty, node.pos)
            outs["Out"] = v.name
            return
        inputs = self._node_inputs(node, spec)
        if builder == "sample_texture":
            self._sample_texture(node, spec, inputs, outs)
            return
        if builder is not None:
            expr = self._param_output(node, spec, inputs)
            v = self.new_value(node.id, expr, expr.ty, node.pos)
            outs[spec.default_output] = v.name
            return
        single = len(spec.outputs) == 1
        for out in spec.outputs:
            expr = self._template(out.expr, out.type, inputs, node)
            v = self.new_value(node.id if single else f"{node.id}_{out.name}", expr, expr.ty, node.pos)
            outs[out.name] = v.name

    def _check_params(self, node: Node, spec: NodeSpec, allowed_inputs: bool = True) -> None:
        ports = [p.name for p in spec.inputs] if allowed_inputs else []
        names = ports + [p.name for p in spec.params]
        for key in node.params:
            if key not in names:
                pos = node.key_pos.get(key, node.pos)
                hint = did_you_mean(key, names) or (f"{spec.name} takes: {', '.join(names)}" if names
                                                    else f"{spec.name} takes no inputs")
                raise CustomLitError(f"{spec.name} node '{node.id}' has no port '{key}'", pos, hint)

    def _node_inputs(self, node: Node, spec: NodeSpec) -> dict[str, A.Expr]:
        from customlit.graph.loader import edge_from

        self._check_params(node, spec)
        raw: dict[str, A.Expr] = {}
        for port in spec.inputs:
            if port.name in node.params:
                edge = edge_from(node.params[port.name], f"input '{port.name}'")
                raw[port.name] = self.resolve(self.parse_edge(edge))
                raw[port.name].pos = raw[port.name].pos or edge.pos
            elif port.default is not None:
                raw[port.name] = self.resolve(parse_expression(port.default, string_origin(node.type_pos)))
            else:
                raise CustomLitError(f"{spec.name} node '{node.id}' is missing input '{port.name}'", node.pos,
                                     f"add '{port.name}: <value or node.port>'")
        return self._coerce_ports(node, spec.inputs, raw)

    def _coerce_ports(self, node: Node, ports: tuple[Port, ...], raw: dict[str, A.Expr]) -> dict[str, A.Expr]:
        dyn = [raw[p.name] for p in ports if p.type == "T"]
        t_ty = _dynamic_type(dyn, node)
        checker = Checker(self.program)
        out = {}
        for p in ports:
            e, what = raw[p.name], f"input '{p.name}' of node '{node.id}'"
            if p.type == "T":  # Shader Graph's dynamic vector: the narrowest input sets it, by design
                out[p.name] = checker.coerce(e, t_ty, e.pos or node.pos, what)
            else:
                out[p.name] = self.coerce(e, parse_type_name(p.type), e.pos or node.pos, what)
        return out

    def _template(self, text: str, out_type: str, inputs: dict[str, A.Expr], node: Node) -> A.Expr:
        expr = parse_expression(text, string_origin(node.type_pos))
        extra = {name: Symbol(e.ty, "port", writable=False) for name, e in inputs.items()}
        typed = self.resolve(expr, extra)
        return _substitute(typed, inputs)

    def _value_node(self, node: Node, kind: str) -> A.Expr:
        spec = NODES[node.type]
        self._check_params(node, spec, allowed_inputs=False)
        key = {"property": "property", "constant": "value", "expression": "expr"}[kind]
        if key not in node.params:
            raise CustomLitError(f"{spec.name} node '{node.id}' is missing '{key}'", node.pos)
        param = node.params[key]
        if kind == "property":
            name = param.value
            if name not in self.graph.properties:
                raise CustomLitError(f"undefined property '{name}'", param.pos,
                                     did_you_mean(str(name), self.graph.properties))
            if self.graph.properties[name].is_texture:
                raise CustomLitError(f"'{name}' is a texture; sample it with a SampleTexture2D node", param.pos)
            return self.resolve(A.Var(param.pos, name))
        from customlit.graph.loader import edge_from

        edge = edge_from(param, key)
        if kind == "expression" and edge.constant is None and not isinstance(param.value, str):
            raise CustomLitError("expr must be an expression string", param.pos)
        return self.resolve(self.parse_edge(edge))

    def _texture_param(self, node: Node) -> str:
        if "texture" not in node.params:
            raise CustomLitError(f"SampleTexture2D node '{node.id}' is missing input 'texture'", node.pos,
                                 "add 'texture: <a texture2d property>'")
        p = node.params["texture"]
        name = p.value
        prop = self.graph.properties.get(name) if isinstance(name, str) else None
        if prop is None:
            textures = [k for k, v in self.graph.properties.items() if v.is_texture]
            raise CustomLitError(f"undefined property '{name}'", p.pos, did_you_mean(str(name), textures))
        if not prop.is_texture:
            raise CustomLitError(f"'{name}' is a {prop.type} property, not a texture2d", p.pos)
        return name

    def _sample_texture(self, node: Node, spec: NodeSpec, inputs: dict[str, A.Expr], outs: dict[str, str]) -> None:
        tex = self._texture_param(node)
        sampler = _sampler_state(node.params.get("sampler"))
        prev = self.samplers.setdefault(tex, sampler)
        if prev != sampler:
            raise CustomLitError(f"texture '{tex}' is sampled with two sampler states ({prev} and {sampler})",
                                 node.params["sampler"].pos if "sampler" in node.params else node.pos,
                                 "use one sampler state per texture")
        # An explicit state uses one of Unity's inline sampler names (sampler_linear_clamp, ...).
        samp = "sampler" + tex if "sampler" not in node.params else f"sampler_{sampler['filter']}_{sampler['wrap']}"
        self.program.globals.setdefault(samp, Symbol(Ty("SamplerState"), "texture", writable=False))
        if "sampler" in node.params:
            self.inline_samplers.add(samp)
        uv = "uv"
        if "lod" in node.params:
            from customlit.graph.loader import edge_from

            lod = self.edge(edge_from(node.params["lod"], "lod"), FLOAT, "lod")
            text = f"SAMPLE_TEXTURE2D_LOD({tex}, {samp}, uv, lod)"
            inputs = dict(inputs, lod=lod)
        else:
            text = f"SAMPLE_TEXTURE2D({tex}, {samp}, {uv})"
        kind = node.params["texture_type"].value if "texture_type" in node.params else "default"
        if kind not in ("default", "normal"):
            raise CustomLitError(f"texture_type must be default or normal, not {kind!r}",
                                 node.params["texture_type"].pos, did_you_mean(str(kind), ("default", "normal")))
        rgba = self._template(text, "float4", inputs, node)
        v = self.new_value(f"{node.id}", rgba, rgba.ty, node.pos)
        outs["RGBA"] = v.name
        if kind == "normal":
            n = self._template("UnpackNormal(t)", "float3", {"t": value_var(v)}, node)
            nv = self.new_value(f"{node.id}_normal", n, n.ty, node.pos)
            outs["RGB"] = nv.name
        for port, comp in (("RGB", "xyz"), ("R", "x"), ("G", "y"), ("B", "z"), ("A", "w")):
            if port in outs:
                continue
            e = A.Member(node.pos, value_var(v), comp)
            e.swizzle = True
            e.ty = Ty("float", 3) if len(comp) == 3 else FLOAT
            outs[port] = self.new_value(f"{node.id}_{port}", e, e.ty, node.pos).name

    def _param_output(self, node: Node, spec: NodeSpec, inputs: dict[str, A.Expr]) -> A.Expr:
        b = spec.builder
        if b == "uv":
            ch = node.params.get("channel")
            c = ch.value if ch is not None else 0
            if c not in (0, 1, 2, 3):
                raise CustomLitError(f"channel must be 0, 1, 2 or 3, not {c!r}", ch.pos)
            return self.resolve(A.Var(node.pos, f"uv{c}"))
        if b.startswith("space:"):
            what = b.split(":")[1]
            sp = node.params.get("space")
            space = sp.value if sp is not None else "world"
            allowed = spec.params[0].kind.split(":")[1].split("|")
            if space not in allowed:
                raise CustomLitError(f"space must be one of {', '.join(allowed)}, not {space!r}",
                                     sp.pos, did_you_mean(str(space), allowed))
            suffix = {"object": "OS", "world": "WS", "view": "VS", "tangent": "TS"}[space]
            return self.resolve(A.Var(node.pos, f"{what}{suffix}"))
        if b == "swizzle":
            mp = node.params.get("mask")
            mask = mp.value if mp is not None else "xyzw"
            e = A.Member(mp.pos if mp else node.pos, copy.deepcopy(inputs["In"]), str(mask))
            checker = Checker(self.program)
            checker.scopes = [self.scope]
            return checker.expr(e)
        raise AssertionError(b)  # pragma: no cover

    # CustomFunction -------------------------------------------------------------------------
    def _custom_function(self, node: Node) -> None:
        from customlit.graph.loader import edge_from

        spec = NODES["CustomFunction"]
        self._check_params(node, spec, allowed_inputs=False)
        for key in ("outputs", "body"):
            if key not in node.params:
                raise CustomLitError(f"CustomFunction node '{node.id}' is missing '{key}'", node.pos,
                                     "e.g. outputs: {Out: float3}" if key == "outputs" else "e.g. body: 'Out = X;'")
        fname = node.params["name"].value if "name" in node.params else node.id
        if not isinstance(fname, str) or not fname.isidentifier():
            raise CustomLitError("name must be an identifier", node.params["name"].pos)
        params: list[A.Param] = []
        args: list[A.Expr] = []
        checker = Checker(self.program)
        inputs = node.params.get("inputs")
        if inputs is not None and not inputs.is_map():
            raise CustomLitError("inputs must map names to values (or to {type, value})", inputs.pos)
        # Parameters are sorted by name so that the generated code never depends on YAML key order.
        for pname, pnode in (sorted(inputs.value.items()) if inputs is not None else []):
            ppos = inputs.key_pos[pname]
            if not pname.isidentifier():
                raise CustomLitError(f"input name '{pname}' is not an identifier", ppos)
            declared: Ty | None = None
            value_node: YNode = pnode
            if pnode.is_map():
                if "type" not in pnode.value or "value" not in pnode.value:
                    raise CustomLitError(f"input '{pname}' needs 'type' and 'value'", pnode.pos)
                declared = _type_param(pnode.value["type"])
                value_node = pnode.value["value"]
            expr = self.resolve(self.parse_edge(edge_from(value_node, f"input '{pname}'")))
            ty = declared or expr.ty
            args.append(checker.coerce(expr, ty, value_node.pos, f"input '{pname}' of '{fname}'"))
            params.append(A.Param("in", ty, pname, ppos))
        outputs = node.params["outputs"]
        if not outputs.is_map() or not outputs.value:
            raise CustomLitError("outputs must map each output name to its type, e.g. {Out: float3}", outputs.pos)
        out_vals: list[Value] = []
        outs = self.node_outputs[node.id]
        for oname, onode in sorted(outputs.value.items()):
            if not oname.isidentifier():
                raise CustomLitError(f"output name '{oname}' is not an identifier", outputs.key_pos[oname])
            ty = _type_param(onode)
            params.append(A.Param("out", ty, oname, outputs.key_pos[oname]))
            ov = self.new_value(f"{node.id}_{oname}" if len(outputs.value) > 1 else node.id, None, ty, node.pos)
            out_vals.append(ov)
            outs[oname] = ov.name
        body_node = node.params["body"]
        if not isinstance(body_node.value, str):
            raise CustomLitError("body must be a string (a YAML block: 'body: |')", body_node.pos)
        stmts = parse_body(body_node.value, string_origin(body_node.pos, body_node.block))
        func = A.FuncDef(node.pos, Ty("void"), "CF_" + fname, params, A.Block(body_node.pos, stmts))
        signature = (tuple((p.qual, str(p.type_)) for p in params), body_node.value)
        if func.name in self.functions:
            prev, prev_sig = self.functions[func.name]
            if prev_sig != signature:
                raise CustomLitError(f"two CustomFunction nodes define '{fname}' differently", node.pos,
                                     "give one of them another name")
        else:
            fc = Checker(self.program)
            fc.program.functions.setdefault(func.name, []).append(func)
            fc.check_function(func)
            for p in params:
                if p.qual == "out" and not _assigns(stmts, p.name):
                    raise CustomLitError(f"the body of '{fname}' never assigns output '{p.name}'", body_node.pos,
                                         f"add '{p.name} = ...;'")
            self.functions[func.name] = (func, signature)
        call = A.Call(node.pos, func.name, args + [value_var(v) for v in out_vals])
        call.target = "function"
        call.ty = Ty("void")
        cv = self.new_value(f"{node.id}_call", None, Ty("void"), node.pos)
        cv.call = call
        cv.outputs = [v.name for v in out_vals]
        for v in out_vals:
            v.owner = cv.name
        # Out locals must come before the call in evaluation order.
        for v in out_vals:
            self.values[v.name] = self.values.pop(v.name)
        self.values[cv.name] = self.values.pop(cv.name)

    # Graph ----------------------------------------------------------------------------------
    def node_order(self) -> list[str]:
        """Topological order (ties broken by id, so YAML key order never matters), with cycle errors."""
        deps: dict[str, list[tuple[str, SourcePos]]] = {}
        for nid in sorted(self.graph.nodes):
            node = self.graph.nodes[nid]
            if node.type not in NODES:
                raise CustomLitError(f"unknown node type '{node.type}'", node.type_pos,
                                     did_you_mean(node.type, NODES) or "see 'customlit schema' for node types")
            if nid in BUILTINS:
                raise CustomLitError(f"node id '{nid}' is a builtin name", node.pos, "give the node another id")
            deps[nid] = sorted(self._references(node), key=lambda r: (r[0], r[1].line, r[1].col))
        return _topological_order(deps)

    def _references(self, node: Node) -> list[tuple[str, SourcePos]]:
        from customlit.graph.loader import edge_from

        refs = []

        def scan(y: YNode, where: str) -> None:
            if isinstance(y.value, str) and y is not node.params.get("body") and where not in (
                    "texture", "property", "name", "mask", "space", "texture_type", "sampler"):
                try:
                    expr = self.parse_edge(edge_from(y, where), keep=True)
                except CustomLitError:
                    return  # reported with its position when the node is built
                for n in walk(expr):
                    if isinstance(n, A.Var) and n.name in self.graph.nodes:
                        refs.append((n.name, n.pos))
            elif y.is_map():
                for k, v in y.value.items():
                    scan(v, k if where in ("inputs",) or not where else where)
            elif y.is_list():
                for v in y.value:
                    scan(v, where)

        for key, value in node.params.items():
            if key == "outputs":
                continue
            scan(value, "" if key == "inputs" else key)
        return refs

    def build(self) -> SurfaceIR:
        g = self.graph
        for nid in self.node_order():
            self.build_node(g.nodes[nid])
        # Inputs referenced from the master node also need their targets to exist.
        ports: dict[str, A.Expr] = {}
        port_types: dict[str, Ty] = {}
        spec = self.model.spec
        for name in g.inputs:
            if spec.port(name) is None and spec.vertex_port(name) is None:
                names = [p.name for p in spec.ports + spec.vertex_ports]
                raise CustomLitError(f"lighting model '{spec.name}' has no input '{name}'", g.input_pos[name],
                                     did_you_mean(name, names) or f"its inputs: {', '.join(names)}")
        for p in spec.ports:
            port_types[p.name] = p.type
            if p.name in g.inputs:
                ports[p.name] = self.edge(g.inputs[p.name], p.type, f"input '{p.name}'")
            else:
                ports[p.name] = self.port_default(p, ports, port_types)
        from customlit.ir.stages import vertex_port_exprs

        self.vertex_ports = vertex_port_exprs(self, g)  # compiled by ir/stages.py
        builtins = [b for b in BUILTINS if b in self.builtins_used]
        ir = SurfaceIR(self.values, ports, port_types, builtins, [f for f, _sig in self.functions.values()],
                       self.samplers)
        from customlit.ir.lint import lint

        linted = SurfaceIR(ir.values, {**ports, **self.vertex_ports}, port_types, builtins, ir.functions, ir.samplers)
        self.warnings.extend(lint(g, linted, spec, {p.name for p in feature_properties()}))
        return ir


def _topological_order(deps: dict[str, list[tuple[str, SourcePos]]]) -> list[str]:
    """Depth-first post-order over ``deps``, iterative so that a 10^5-node chain cannot reach
    Python's recursion limit, and linear: the path is one list, popped as the walk returns."""
    order: list[str] = []
    state: dict[str, int] = {}  # 1: on the current path, 2: done
    for root in sorted(deps):
        if root in state:
            continue
        path: list[str] = [root]
        cursor: list[int] = [0]
        state[root] = 1
        while path:
            nid = path[-1]
            refs = deps[nid]
            i = cursor[-1]
            if i == len(refs):
                path.pop()
                cursor.pop()
                state[nid] = 2
                order.append(nid)
                continue
            cursor[-1] = i + 1
            ref, pos = refs[i]
            if state.get(ref) == 1:
                cycle = path[path.index(ref):] + [ref]
                raise CustomLitError(f"reference cycle: {' -> '.join(cycle)}", pos, "a node cannot depend on itself")
            if ref not in state:
                state[ref] = 1
                path.append(ref)
                cursor.append(0)
    return order


def _substitute_ports(e: A.Expr, ports: dict[str, A.Expr]) -> A.Expr:
    """Replace each reference to a port by a copy of that port's (already typed) expression."""
    if isinstance(e, A.Var) and e.kind == "port":
        return copy.deepcopy(ports[e.name])
    return map_children(e, lambda c: _substitute_ports(c, ports))


def _assigns(stmts: list[A.Stmt], name: str) -> bool:
    from customlit.ir.specialize import _stmt_exprs

    for s in stmts:
        for t in _walk_stmts(s):
            if isinstance(t, A.Assign):
                root = t.target
                while isinstance(root, (A.Member, A.Index)):
                    root = root.base
                if isinstance(root, A.Var) and root.name == name:
                    return True
        for e in _stmt_exprs(s):
            for n in walk(e):
                if isinstance(n, A.Call) and any(isinstance(a, A.Var) and a.name == name for a in n.args):
                    return True  # passed on as an out argument
    return False


def _walk_stmts(s: A.Stmt):
    yield s
    if isinstance(s, A.Block):
        for t in s.stmts:
            yield from _walk_stmts(t)
    elif isinstance(s, A.If):
        yield from _walk_stmts(s.then)
        if s.other is not None:
            yield from _walk_stmts(s.other)
    elif isinstance(s, A.For):
        if s.init is not None:
            yield from _walk_stmts(s.init)
        if s.step is not None:
            yield from _walk_stmts(s.step)
        yield from _walk_stmts(s.body)
    elif isinstance(s, A.PPIf):
        for _c, body in s.branches:
            for t in body:
                yield from _walk_stmts(t)


def _type_param(y: YNode) -> Ty:
    ty = parse_type_name(str(y.value)) if isinstance(y.value, str) else None
    if ty is None or not ty.is_numeric:
        raise CustomLitError(f"'{y.value}' is not a value type", y.pos, "use float, float2, float3, float4, ...")
    return ty


def _sampler_state(y: YNode | None) -> dict:
    state = {"filter": "linear", "wrap": "repeat"}
    if y is None:
        return state
    if isinstance(y.value, str):
        parts = y.value.split("_")
        y_map = {"filter": parts[0], "wrap": parts[1] if len(parts) > 1 else "repeat"}
        pos = {"filter": y.pos, "wrap": y.pos}
    elif y.is_map():
        y_map = {k: v.value for k, v in y.value.items()}
        pos = {k: v.pos for k, v in y.value.items()}
        for k in y_map:
            if k not in ("filter", "wrap"):
                raise CustomLitError(f"unknown sampler setting '{k}'", y.key_pos[k], "use filter and wrap")
    else:
        raise CustomLitError("sampler must be like 'linear_clamp' or {filter: ..., wrap: ...}", y.pos)
    for key, allowed in (("filter", ("point", "linear", "trilinear")), ("wrap", ("repeat", "clamp", "mirror"))):
        if key in y_map:
            if y_map[key] not in allowed:
                raise CustomLitError(f"sampler {key} must be one of {', '.join(allowed)}, not {y_map[key]!r}",
                                     pos[key], did_you_mean(str(y_map[key]), allowed))
            state[key] = y_map[key]
    return state


def _dynamic_type(exprs: list[A.Expr], node: Node) -> Ty:
    """Shader Graph's dynamic vector: the smallest vector among the inputs; scalars splat."""
    dims = [e.ty.rows for e in exprs if e.ty.is_vector]
    for e in exprs:
        if not (e.ty.is_scalar or e.ty.is_vector):
            raise CustomLitError(f"node '{node.id}' takes scalars or vectors, not {e.ty}", e.pos or node.pos)
    return Ty("float", min(dims)) if dims else FLOAT


def _constant_expr(value, pos: SourcePos) -> A.Expr:
    if isinstance(value, list):
        if len(value) == 1:
            return _constant_expr(value[0], pos)
        args = [_constant_expr(v, pos) for v in value]
        e = A.Construct(pos, Ty("float", len(value)), args)
        return e
    return A.FloatLit(pos, float(value))


def _substitute(e: A.Expr, inputs: dict[str, A.Expr]) -> A.Expr:
    if isinstance(e, A.Var) and e.name in inputs and e.kind == "port":
        return copy.deepcopy(inputs[e.name])
    return map_children(e, lambda c: _substitute(c, inputs))


def build_ir(graph: Graph, profile: str = "urp17") -> tuple[Builder, SurfaceIR]:
    b = Builder(graph, profile)
    return b, b.build()


__all__ = ["Builder", "build_ir", "resolve_model", "ResolvedModel", "value_refs", "PROFILE_SYMBOLS"]
