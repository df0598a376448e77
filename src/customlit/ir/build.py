"""Graph -> IR: resolve every edge to a typed expression and every node to named values.

This is where a graph's meaning is checked: node types and ports, references between nodes
(with cycle detection), expression syntax and types (HLSL rules), CustomFunction bodies, and
the master inputs the lighting model takes. Errors point into the YAML file.
"""

from __future__ import annotations

import dataclasses
import re

from customlit.defs.features import feature_properties
from customlit.defs.models import MODELS
from customlit.defs.nodes import BUILTINS, NODES, NodeSpec, Port
from customlit.defs.urp import DEFAULT_PROFILE, URPProfile
from customlit.errors import CustomLitError, CustomLitWarning, SourcePos, did_you_mean
from customlit.graph.params import node_edges
from customlit.graph.schema import Edge, Graph, Node
from customlit.ir.custom_model import add_custom_modules, graph_functions
from customlit.ir.library import checked_library
from customlit.ir.lint import lint
from customlit.ir.stages import interpolator_exprs, interpolator_ports, vertex_port_exprs
from customlit.ir.values import SurfaceIR, Value, dynamic_type, map_children, value_refs, walk
from customlit.lang import ast as A
from customlit.lang.checker import Checker, Program, Symbol
from customlit.lang.parser import parse_expression, string_origin
from customlit.lang.tree import freeze
from customlit.lang.truncation import truncation_warning
from customlit.lang.types import FLOAT, HALF, INT, Ty, conversion, parse_type_name
from customlit.models.resolve import ResolvedModel, resolve_model
from customlit.nodes.declarative import builder_for
from customlit.nodes.runtime_globals import declare_runtime_globals

_SWIZZLE = re.compile(r"[xyzw]{1,4}|[rgba]{1,4}")

FLOAT4 = Ty("float", 4)


# ---- Building ----------------------------------------------------------------------------

_CONSTANT_DEFAULTS: dict[tuple[int, object], tuple[Program, A.Expr | None]] = {}


def _constant_default(base: Program | None, port) -> A.Expr | None:
    """A model port's default that names no port (``float3(0.0, 0.0, 1.0)``), typed once per
    shared library and frozen, or None for one that does (those stand for what a graph connected,
    and are built per graph). Every graph and pass asks for every default; parsing and checking
    the same dozen constants each time was a fifth of a compile. It is the model's text, not the
    graph's, so it has no position in the graph file."""
    if base is None:
        return None
    hit = _CONSTANT_DEFAULTS.get((id(base), port))
    if hit is not None and hit[0] is base:
        return hit[1]
    tree = parse_expression(port.default, lambda line, col: None)
    e: A.Expr | None = None
    if not any(isinstance(n, A.Var) for n in walk(tree)):
        checker = Checker(base)
        e = freeze(checker.coerce(checker.expr(tree), port.type, None, port.name))
    _CONSTANT_DEFAULTS[(id(base), port)] = (base, e)
    return e



def property_type(ptype: str, precision: str = "float") -> Ty:
    """The cbuffer type backing a property. ShaderLab's ``Integer`` is backed by an ``int``
    (Unity sets it with SetInteger); a ``float`` there would read the int's bits. ``precision:
    half`` backs a number, colour or vector with ``half``/``half4``, as URP Lit's cbuffer does."""
    if ptype == "int":
        return INT
    base = HALF if precision == "half" else FLOAT
    return Ty(base.base, 4) if ptype in ("color", "vector") else base


def _sanitize(name: str) -> str:
    return "".join(c if c.isalnum() or c == "_" else "_" for c in name)


@dataclasses.dataclass
class BuildState:
    """What every builder of one build shares by reference: the graph's own :class:`Builder` and
    each ``SubGraphBuilder`` (``ir/subgraph.py``) that expands a use of a sub-graph into the same
    IR. What names mean (the graph, its scope, node outputs, the parse cache) is each level's own."""

    model: ResolvedModel
    program: Program
    library: dict[str, A.Module]
    taken_names: set[str]
    values: dict[str, Value] = dataclasses.field(default_factory=dict)
    builtins_used: set[str] = dataclasses.field(default_factory=set)
    functions: dict[str, tuple[A.FuncDef, str]] = dataclasses.field(default_factory=dict)
    samplers: dict[str, dict] = dataclasses.field(default_factory=dict)
    inline_samplers: set[str] = dataclasses.field(default_factory=set)
    sampler_states: dict = dataclasses.field(default_factory=dict)  # inline sampler name -> SamplerState
    warnings: list[CustomLitWarning] = dataclasses.field(default_factory=list)
    vertex_ports: dict[str, A.Expr] = dataclasses.field(default_factory=dict)  # VertexOffset/Normal (ir/stages.py)
    interpolators: dict[str, A.Expr] = dataclasses.field(default_factory=dict)  # custom interpolators' values
    #: ``ir/subgraph.py``'s bookkeeping of the expansion (files read, node count), made on first use.
    subgraph_expansion: object | None = None


class _Shared:
    """A builder attribute kept in its :class:`BuildState`, so every level of a build reads and
    writes the same one (``ctx.values``, ``ctx.warnings``... as ``BuildContext`` names them)."""

    def __set_name__(self, owner: type, name: str) -> None:
        self.name = name

    def __get__(self, obj, objtype=None):
        return self if obj is None else getattr(obj.state, self.name)

    def __set__(self, obj, value) -> None:
        setattr(obj.state, self.name, value)


class Builder:
    model = _Shared()
    program = _Shared()
    library = _Shared()
    taken_names = _Shared()
    values = _Shared()
    builtins_used = _Shared()
    functions = _Shared()
    samplers = _Shared()
    inline_samplers = _Shared()
    sampler_states = _Shared()
    warnings = _Shared()
    vertex_ports = _Shared()
    interpolators = _Shared()

    def __init__(self, graph: Graph, profile: URPProfile = DEFAULT_PROFILE):
        self.graph = graph
        model = resolve_model(graph)
        program, library = checked_library(model, profile)
        self.state = BuildState(model, program, library, set(BUILTINS) | set(graph.properties) | {"IN", "surface"})
        self._declare_properties()
        declare_runtime_globals(self.program)  # unity_OrthoParams, unity_RendererBounds_*: nodes/runtime_globals.py
        if self.model.custom is not None:  # the graph's lighting functions may read its properties
            add_custom_modules(self.model, self.program, self.library, self.model.fixed_symbols(profile))
        self.node_outputs: dict[str, dict[str, str]] = {}
        self._parsed: dict[tuple, A.Expr] = {}
        # The names expressions may use, kept up to date as values are made (rebuilding it for each
        # expression made building quadratic in the node count).
        self.scope: dict[str, Symbol] = {name: Symbol(parse_type_name(t), A.NameKind.BUILTIN, writable=False)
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
            if p.type == "gradient":  # compile-time keys the SampleGradient node reads; no uniform
                continue
            if p.is_texture:
                g[p.name] = Symbol(Ty(p.texture_kind.resource), A.NameKind.TEXTURE, writable=False)
                g["sampler" + p.name] = Symbol(Ty("SamplerState"), A.NameKind.TEXTURE, writable=False)
                g[p.name + "_TexelSize"] = Symbol(FLOAT4, A.NameKind.GLOBAL, writable=False)
                if p.scale_offset:
                    g[p.name + "_ST"] = Symbol(FLOAT4, A.NameKind.GLOBAL, writable=False)
            else:
                g[p.name] = Symbol(property_type(p.type, p.precision), A.NameKind.GLOBAL, writable=False)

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
        shared = _constant_default(self.program.base, p)
        if shared is not None:
            return shared
        pos = self.graph.lighting.pos
        earlier = {name: Symbol(port_types[name], A.NameKind.PORT, writable=False) for name in ports}
        e = self.resolve(parse_expression(p.default, string_origin(pos)), extra=earlier)
        for n in walk(e):
            if isinstance(n, A.Var) and n.name in earlier:
                n.kind = A.NameKind.PORT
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
                n.kind = A.NameKind.BUILTIN
                self.builtins_used.add(n.name)
            elif isinstance(n, A.Var) and n.name in self.values:
                n.kind = A.NameKind.VALUE
        return out

    def _rewrite_refs(self, e: A.Expr) -> A.Expr:
        if isinstance(e, A.Member) and isinstance(e.base, A.Var) and e.base.name in self.node_outputs:
            ports = self.node_outputs[e.base.name]
            if e.name in ports:
                return A.Var(e.pos, ports[e.name])
            check_output_name(self.graph.nodes[e.base.name], e.name, ports, e.pos)
        if isinstance(e, A.Var) and e.name in self.node_outputs:
            node = self.graph.nodes[e.name]
            spec = NODES[node.type]
            return A.Var(e.pos, default_output(node, self.node_outputs[e.name], spec.default_output, e.pos))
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
            self.warnings.append(truncation_warning(what, e.ty, want, pos or e.pos))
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
            self.scope[name] = Symbol(ty, A.NameKind.VALUE, writable=False)
        return v

    def build_node(self, node: Node) -> None:
        """Build one node with its type's implementation (``nodes/builders.py``)."""
        spec = NODES[node.type]
        self.node_outputs[node.id] = {}
        builder_for(spec)(self, node, spec)

    # The interface node implementations use (nodes/registry.py: BuildContext) ------------------
    def set_output(self, node: Node, port: str, value: Value) -> None:
        self.node_outputs[node.id][port] = value.name

    def move_to_end(self, values: list[Value]) -> None:
        for v in values:
            self.values[v.name] = self.values.pop(v.name)

    def typecheck(self, expr: A.Expr) -> A.Expr:
        checker = Checker(self.program)
        checker.scopes = [self.scope]
        return checker.expr(expr)

    def node_inputs(self, node: Node, spec: NodeSpec) -> dict[str, A.Expr]:
        raw: dict[str, A.Expr] = {}
        for port in spec.inputs:
            edge = node.inputs.get(port.name)
            if edge is not None:
                raw[port.name] = self.resolve(self.parse_edge(edge))
                raw[port.name].pos = raw[port.name].pos or edge.pos
            else:  # graph/params.py refused a missing port that has no default
                raw[port.name] = self.resolve(parse_expression(port.default, string_origin(node.type_pos)))
        return self._coerce_ports(node, spec.inputs, raw)

    def _coerce_ports(self, node: Node, ports: tuple[Port, ...], raw: dict[str, A.Expr]) -> dict[str, A.Expr]:
        dyn = [raw[p.name] for p in ports if p.type == "T"]
        t_ty = dynamic_type(dyn, node)
        checker = Checker(self.program)
        out = {}
        for p in ports:
            e, what = raw[p.name], f"input '{p.name}' of node '{node.id}'"
            if p.type == "T":  # Shader Graph's dynamic vector: the narrowest input sets it, by design
                out[p.name] = checker.coerce(e, t_ty, e.pos or node.pos, what)
            else:
                out[p.name] = self.coerce(e, parse_type_name(p.type), e.pos or node.pos, what)
        return out

    def template(self, text: str, inputs: dict[str, A.Expr], node: Node) -> A.Expr:
        expr = parse_expression(text, string_origin(node.type_pos))
        extra = {name: Symbol(e.ty, A.NameKind.PORT, writable=False) for name, e in inputs.items()}
        typed = self.resolve(expr, extra)
        return _substitute(typed, inputs)

    # Graph ----------------------------------------------------------------------------------
    def node_order(self) -> list[str]:
        """Topological order (ties broken by id, so YAML key order never matters), with cycle errors."""
        deps: dict[str, list[tuple[str, SourcePos]]] = {}
        for nid in sorted(self.graph.nodes):
            node = self.graph.nodes[nid]  # its type is known: graph/loader.py read it against its spec
            if nid in BUILTINS:
                raise CustomLitError(f"node id '{nid}' is a builtin name", node.pos, "give the node another id")
            deps[nid] = sorted(self._references(node), key=lambda r: (r[0], r[1].line, r[1].col))
        return _topological_order(deps)

    def _references(self, node: Node) -> list[tuple[str, SourcePos]]:
        """The nodes an edge of ``node`` names (a CustomFunction body cannot name nodes)."""
        refs = []
        for edge in node_edges(node.inputs, node.params):
            if edge.constant is not None:
                continue
            try:
                expr = self.parse_edge(edge, keep=True)
            except CustomLitError:
                continue  # reported with its position when the node is built
            for n in walk(expr):
                if isinstance(n, A.Var) and n.name in self.graph.nodes:
                    refs.append((n.name, n.pos))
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
                gated = MODELS[spec.name].port(name) if spec.name in MODELS else None
                if gated is not None and gated.when is not None:
                    option, values = gated.when
                    raise CustomLitError(f"lighting model '{spec.name}' reads input '{name}' only with option "
                                         f"{option}: {' or '.join(values)}", g.input_pos[name],
                                         f"set lighting: {{model: {spec.name}, options: {{{option}: {values[0]}}}}}, "
                                         f"or remove the input")
                raise CustomLitError(f"lighting model '{spec.name}' has no input '{name}'", g.input_pos[name],
                                     did_you_mean(name, names) or f"its inputs: {', '.join(names)}")
        for p in spec.ports:
            port_types[p.name] = p.type
            if p.name in g.inputs:
                ports[p.name] = self.edge(g.inputs[p.name], p.type, f"input '{p.name}'")
            else:
                ports[p.name] = self.port_default(p, ports, port_types)

        self.vertex_ports = vertex_port_exprs(self, g)  # compiled by ir/stages.py
        self.interpolators = interpolator_exprs(self, g)
        builtins = [b for b in BUILTINS if b in self.builtins_used]
        ir = SurfaceIR(self.values, ports, port_types, builtins, [f for f, _sig in self.functions.values()],
                       self.samplers)

        linted = SurfaceIR(ir.values, {**ports, **self.vertex_ports, **interpolator_ports(self.interpolators)},
                           port_types, builtins, ir.functions, ir.samplers)
        self.warnings.extend(lint(g, linted, spec, {p.name for p in feature_properties()},
                                  tuple(graph_functions(self.library))))
        self.warnings.extend(g.surface.warnings)  # render state that builds but draws wrongly (loader)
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
    if isinstance(e, A.Var) and e.kind == A.NameKind.PORT:
        return ports[e.name]  # shared: typed trees are never edited in place
    return map_children(e, lambda c: _substitute_ports(c, ports))


def check_output_name(node: Node, name: str, outputs: dict[str, str], pos: SourcePos | None) -> None:
    """``use.Foo`` where ``use`` is a SubGraph node: an output it lacks is named as such (other
    nodes let the checker call it a bad swizzle, which it may be)."""
    if node.type == "SubGraph" and name not in outputs and not _SWIZZLE.fullmatch(name):
        raise CustomLitError(f"SubGraph node '{node.id}' has no output '{name}'", pos or node.pos,
                             did_you_mean(name, outputs) or f"its outputs: {', '.join(sorted(outputs))}")


def default_output(node: Node, outputs: dict[str, str], preferred: str, pos: SourcePos | None) -> str:
    """The value a bare reference to a node means: its ``preferred`` output, or its only one."""
    if preferred in outputs:
        return outputs[preferred]
    if len(outputs) == 1:
        return next(iter(outputs.values()))
    if node.type == "SamplerState":
        raise CustomLitError(f"SamplerState node '{node.id}' is not a value", pos or node.pos,
                             f"a texture sample takes it: sampler: {node.id}")
    raise CustomLitError(f"node '{node.id}' has no output '{preferred}'; name the one you mean", pos or node.pos,
                         ", ".join(f"{node.id}.{o}" for o in sorted(outputs)) or "it has no outputs")


def _constant_expr(value, pos: SourcePos) -> A.Expr:
    if isinstance(value, list):
        if len(value) == 1:
            return _constant_expr(value[0], pos)
        args = [_constant_expr(v, pos) for v in value]
        e = A.Construct(pos, Ty("float", len(value)), args)
        return e
    return A.FloatLit(pos, float(value))


def _substitute(e: A.Expr, inputs: dict[str, A.Expr]) -> A.Expr:
    if isinstance(e, A.Var) and e.name in inputs and e.kind == A.NameKind.PORT:
        return inputs[e.name]  # shared: typed trees are never edited in place
    return map_children(e, lambda c: _substitute(c, inputs))


def build_ir(graph: Graph, profile: URPProfile = DEFAULT_PROFILE) -> tuple[Builder, SurfaceIR]:
    b = Builder(graph, profile)
    return b, b.build().freeze()


__all__ = ["Builder", "build_ir", "value_refs"]
