"""Expanding a SubGraph node: its file's nodes are built into the using graph's IR.

The expansion happens in the IR builder, not by rewriting YAML, so that every expression of the
sub-graph keeps the position of its own file: an error there names the sub-graph's
``file:line:col`` and gets a note naming the using node (one note per level of nesting). The
sub-graph's nodes are built by a :class:`SubGraphBuilder`, which shares the using builder's IR
(values, functions, samplers, warnings) but has its own names: the sub-graph's inputs, node ids
and builtins, plus the using graph's properties. Its values are named ``<node>_<id>`` so the
generated code reads back to the graph, and the order they are made in depends only on sorted
names, never on YAML key order.
"""

from __future__ import annotations

import dataclasses
import os
import re

from customlit.defs.nodes import BUILTINS, NODES
from customlit.errors import CustomLitError, CustomLitWarning, SourcePos, did_you_mean
from customlit.graph.params import Setting
from customlit.graph.schema import Node
from customlit.graph.subgraph import MAX_SUBGRAPH_DEPTH, TEXTURE_TYPE, SubGraph, load_subgraph, resolve_subgraph_path
from customlit.ir.build import Builder
from customlit.ir.lint import named_sampler_nodes
from customlit.ir.passes import live_values
from customlit.ir.values import Value
from customlit.lang import ast as A
from customlit.lang.checker import Symbol
from customlit.lang.types import Ty, parse_type_name
from customlit.limits import MAX_NODES

_UNDEFINED = re.compile(r"undefined name '(\w+)'")


@dataclasses.dataclass
class _Expansion:
    """What every level of one graph's expansion shares: the files read (each read once per
    build) and the node count, which bounds a graph whose sub-graphs use each other many times."""

    files: dict[str, SubGraph]
    nodes: int
    sizes: dict[str, int] = dataclasses.field(default_factory=dict)  # expanded node count per file
    linted: set[str] = dataclasses.field(default_factory=set)  # files whose unused parts were reported


class SubGraphBuilder(Builder):
    """Builds one use of a sub-graph into its parent builder's IR (see the module docstring)."""

    def __init__(self, parent: Builder, sub: SubGraph, prefix: str, chain: tuple[tuple[str, str], ...],
                 textures: dict[str, str]):
        # Share the parent's state (the IR under construction, the checked library, the warnings)
        # by reference; replace only what names mean inside the sub-graph.
        self.state = parent.state
        self.texture_inputs = textures  # texture input name -> the using graph's texture property
        nodes = {nid: _bind_textures(n, textures) for nid, n in sub.nodes.items()}
        self.graph = dataclasses.replace(parent.graph, path=sub.path, nodes=nodes)
        self.node_outputs = {}
        self.scope = {name: sym for name, sym in parent.scope.items() if name in BUILTINS}
        self._parsed = {}
        self.prefix = prefix
        self.input_values: dict[str, str] = {}  # sub-graph input name -> value name
        self.subgraph_chain = chain

    def new_value(self, preferred: str, expr: A.Expr | None, ty: Ty, pos: SourcePos | None) -> Value:
        return super().new_value(f"{self.prefix}_{preferred}", expr, ty, pos)

    def resolve(self, expr: A.Expr, extra: dict[str, Symbol] | None = None) -> A.Expr:
        try:
            return super().resolve(expr, extra)
        except CustomLitError as exc:
            # The checker suggests from the names in scope, which here are the values' prefixed
            # names ('rim_fresnel'); suggest what the sub-graph's text may write instead.
            m = _UNDEFINED.fullmatch(exc.message)
            if m and exc.hint and exc.hint.startswith("did you mean"):
                names = set(self.input_values) | set(self.graph.nodes) | set(BUILTINS) | set(self.graph.properties)
                exc.hint = did_you_mean(m.group(1), names)
            raise

    def _rewrite_refs(self, e: A.Expr) -> A.Expr:
        if isinstance(e, A.Var) and e.name in self.input_values:
            return A.Var(e.pos, self.input_values[e.name])
        return super()._rewrite_refs(e)


def _texture_params(node: Node) -> list[str]:
    return [p.name for p in NODES[node.type].params if p.kind == "property:texture2d"]


def _bind_textures(node: Node, textures: dict[str, str]) -> Node:
    """``node`` with each texture parameter that names a texture input naming the property the
    use connected instead (at the parameter's own position, so errors still point into the file)."""
    bound = {name: Setting(textures[node.params[name].value], node.params[name].pos)
             for name in _texture_params(node) if node.params[name].value in textures}
    return dataclasses.replace(node, params={**node.params, **bound}) if bound else node


def _texture_argument(b: Builder, node: Node, name: str, sub: SubGraph) -> str:
    """The texture property a use connects to the sub-graph's texture input ``name``: a texture
    property of the using graph, or a texture input of the sub-graph the use is in."""
    edge = node.inputs[name]
    text = edge.text.strip() if edge.constant is None else ""
    outer = b.texture_inputs if isinstance(b, SubGraphBuilder) else {}
    if text in outer:
        return outer[text]
    prop = b.graph.properties.get(text)
    if prop is None or not prop.is_texture:
        textures = sorted([k for k, v in b.graph.properties.items() if v.is_texture] + list(outer))
        what = f"'{text}' is a {prop.type} property" if prop else f"'{edge.text}' is not a texture property"
        raise CustomLitError(f"input '{name}' of sub-graph '{sub.name}' is a texture: {what}", edge.pos,
                             did_you_mean(text, textures) or (f"name one of: {', '.join(textures)}" if textures
                                                              else "declare a texture2d property"))
    return text


def subgraph_files(b: Builder) -> list[str]:
    """Every sub-graph file the build read, as its errors name it (what ``watch`` also watches)."""
    state = b.state.subgraph_expansion
    return sorted(state.files) if state is not None else []


def _chain(b: Builder) -> tuple[tuple[str, str], ...]:
    chain = getattr(b, "subgraph_chain", None)
    return chain if chain is not None else ((b.graph.path, os.path.realpath(b.graph.path)),)


def _expansion(b: Builder) -> _Expansion:
    state = b.state.subgraph_expansion
    if state is None:  # the root graph's first use of a sub-graph
        state = b.state.subgraph_expansion = _Expansion({}, len(b.graph.nodes))
    return state


def _load(b: Builder, node: Node) -> tuple[SubGraph, tuple[tuple[str, str], ...]]:
    gpos = node.params["graph"].pos
    display, real = resolve_subgraph_path(node.params["graph"])
    chain = _chain(b)
    if any(real == r for _d, r in chain):
        files = [d for d, _r in chain[[r for _d, r in chain].index(real):]] + [display]
        raise CustomLitError(f"sub-graph cycle: {' -> '.join(files)}", gpos,
                             "a sub-graph cannot use itself, directly or through other sub-graphs")
    if len(chain) > MAX_SUBGRAPH_DEPTH:
        raise CustomLitError(f"sub-graphs nested more than {MAX_SUBGRAPH_DEPTH} deep", gpos,
                             "flatten some of the sub-graphs into their users")
    state = _expansion(b)
    try:
        sub = _read(state, display)
    except CustomLitError as exc:
        exc.notes.append((f"in sub-graph file '{node.params['graph'].value}' used by node '{node.id}'", node.pos))
        raise
    if not isinstance(b, SubGraphBuilder):  # the size counts every level below, once
        state.nodes += _expanded_size(state, sub, [real])
        if state.nodes > MAX_NODES:
            raise CustomLitError(f"with its sub-graphs expanded the graph has more than {MAX_NODES:,} nodes", gpos,
                                 "a sub-graph used many times inside sub-graphs used many times multiplies; "
                                 "share the work in a CustomFunction")
    return sub, chain + ((display, real),)


#: Sub-graph files read, by (path, mtime, size): a watch loop or a build of several graphs reads
#: each file once (parsing YAML with positions is most of a small sub-graph's build time). A
#: SubGraph is never changed once read.
_FILES: dict[tuple[str, int, int], SubGraph] = {}
_MAX_FILES = 64


def _read(state: _Expansion, display: str) -> SubGraph:
    sub = state.files.get(display)
    if sub is None:
        try:
            st = os.stat(display)
            key: tuple[str, int, int] | None = (display, st.st_mtime_ns, st.st_size)
        except OSError:
            key = None  # load_subgraph reports it
        sub = _FILES.get(key) if key is not None else None
        if sub is None:
            sub = load_subgraph(display)
            if key is not None:
                if len(_FILES) >= _MAX_FILES:
                    _FILES.pop(next(iter(_FILES)))
                _FILES[key] = sub
        state.files[display] = sub
    return sub


def _expanded_size(state: _Expansion, sub: SubGraph, stack: list[str]) -> int:
    """Nodes ``sub`` expands to, counted before building any of it, so that a few small files
    that use each other ten times a level cannot make the build run for minutes. Files that
    cannot be read, cycles and over-deep nesting count nothing here: building reports them,
    with their positions."""
    total = len(sub.nodes)
    for n in sub.nodes.values():
        if n.type != "SubGraph" or len(stack) > MAX_SUBGRAPH_DEPTH:
            continue
        try:
            display, real = resolve_subgraph_path(n.params["graph"])
            inner = _read(state, display)
        except CustomLitError:
            continue
        if real in stack:
            continue
        if display not in state.sizes:
            state.sizes[display] = _expanded_size(state, inner, stack + [real])
        total += state.sizes[display]
        if total > MAX_NODES:
            break
    return total


def expand_subgraph(b: Builder, node: Node) -> None:
    """Build the SubGraph ``node`` into ``b``: its inputs, the sub-graph's nodes, its outputs."""
    sub, chain = _load(b, node)
    for key in sorted(node.inputs):
        if key not in sub.inputs:
            names = sorted(sub.inputs)
            hint = did_you_mean(key, names) or (f"its inputs: {', '.join(names)}" if names else "it has no inputs")
            raise CustomLitError(f"sub-graph '{sub.name}' ({sub.path}) has no input '{key}'",
                                 node.key_pos.get(key, node.pos), hint)
    given: dict[str, A.Expr] = {}
    textures: dict[str, str] = {}
    for name in sorted(sub.inputs):
        decl = sub.inputs[name]
        if decl.type == TEXTURE_TYPE and name in node.inputs:
            textures[name] = _texture_argument(b, node, name, sub)
        elif name in node.inputs:
            given[name] = b.edge(node.inputs[name], parse_type_name(decl.type), f"input '{name}' of node '{node.id}'")
        elif decl.default is None:
            raise CustomLitError(f"SubGraph node '{node.id}' is missing input '{name}'", node.pos,
                                 f"add '{name}: <value or node.port>' (sub-graph '{sub.name}' declares it at "
                                 f"{decl.pos} with no default)")
    prefix = f"{b.prefix}_{node.id}" if isinstance(b, SubGraphBuilder) else node.id
    child = SubGraphBuilder(b, sub, prefix, chain, textures)
    first_warning = len(b.warnings)
    results: dict[str, A.Expr] = {}
    try:
        _build_inside(child, sub, given)
        for name in sorted(sub.outputs):
            out = sub.outputs[name]
            ty = parse_type_name(out.type)
            results[name] = child.edge(out.value, ty, f"output '{name}' of sub-graph '{sub.name}'")
    except CustomLitError as exc:  # positioned in the sub-graph's file (or deeper, with its own notes)
        exc.notes.append((f"in sub-graph '{sub.name}' used by node '{node.id}'", node.pos))
        raise
    _lint(b, sub, results)
    for name, expr in results.items():
        b.set_output(node, name, b.new_value(node.id if len(sub.outputs) == 1 else f"{node.id}_{name}", expr,
                                             expr.ty, node.pos))
    # Warnings about the sub-graph's text (a truncated vector, say) name the use they came from.
    for i in range(first_warning, len(b.warnings)):
        w = b.warnings[i]
        if w.pos is not None and w.pos.file == sub.path:
            note = f"in sub-graph '{sub.name}' used by node '{node.id}' at {node.pos}"
            b.warnings[i] = dataclasses.replace(w, hint=f"{w.hint}; {note}" if w.hint else note)


def _lint(b: Builder, sub: SubGraph, results: dict[str, A.Expr]) -> None:
    """Warn, once per file, about inputs and nodes of the sub-graph that none of its outputs read
    (the graph's own unused nodes are ir/lint.py's; a sub-graph is judged by its outputs)."""
    state = _expansion(b)
    if sub.path in state.linted:
        return
    state.linted.add(sub.path)
    live = live_values(b.values, results)
    used = {b.values[n].pos for n in live}
    # A texture input has no value: it is used where a live node samples it, or where a live use
    # of a nested sub-graph passes it on (that file's own lint judges whether it is read there).
    sampled = {n.params[p].value for n in sub.nodes.values() if n.pos in used for p in _texture_params(n)}
    sampled |= _passed_textures(sub, used)
    used |= {decl.pos for name, decl in sub.inputs.items() if name in sampled}
    used |= named_sampler_nodes(sub.nodes, used)
    for name, decl in sorted(sub.inputs.items()):
        if decl.pos not in used:
            b.warnings.append(CustomLitWarning(f"input '{name}' of sub-graph '{sub.name}' is not read by any of its "
                                               "outputs", decl.pos, "use it or delete it"))
    for nid, n in sorted(sub.nodes.items()):
        if n.pos not in used:
            b.warnings.append(CustomLitWarning(f"node '{nid}' of sub-graph '{sub.name}' is not used by any of its "
                                               "outputs", n.pos, "connect it or delete it"))


def _passed_textures(sub: SubGraph, used: set) -> set[str]:
    """Texture inputs of ``sub`` that a live SubGraph node of it names as an input's value."""
    textures = {name for name, decl in sub.inputs.items() if decl.type == TEXTURE_TYPE}
    return {edge.text.strip() for n in sub.nodes.values() if n.type == "SubGraph" and n.pos in used
            for edge in n.inputs.values() if edge.constant is None and edge.text.strip() in textures}


def _build_inside(child: SubGraphBuilder, sub: SubGraph, given: dict[str, A.Expr]) -> None:
    # Defaults first, before any input name is bound: a default names builtins and properties
    # only, so no default depends on the order inputs are declared in.
    values: dict[str, A.Expr] = dict(given)
    for name in sorted(sub.inputs):
        decl = sub.inputs[name]
        if name not in values and decl.type != TEXTURE_TYPE:
            assert decl.default is not None
            values[name] = child.edge(decl.default, parse_type_name(decl.type), f"default of input '{name}'")
    for name in sorted(values):
        expr = values[name]
        child.input_values[name] = child.new_value(name, expr, expr.ty, sub.inputs[name].pos).name
    for nid in child.node_order():
        child.build_node(child.graph.nodes[nid])

