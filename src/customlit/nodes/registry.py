"""Node implementations by node type, and the interface they build with.

A node type is its :class:`~customlit.defs.nodes.NodeSpec` (in ``defs/nodes.py``) and, when
its outputs are not expressions over its ports (it has parameters, or makes a function), a build
function registered here for the type's name::

    @node_builder("UV")
    def build_uv(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
        channel = node.params["channel"]          # Setting[int], 0..3, checked by graph/params.py
        expr = ctx.resolve(A.Var(node.pos, f"uv{channel.value}"))
        ctx.set_output(node, "Out", ctx.new_value(node.id, expr, expr.ty, node.pos))

and its module listed in ``nodes/builders.py`` (the one list of implementations; the pipeline
driver, ``compile/pipeline.py``, imports it, so every registration has run before the first
lookup, and the IR builder imports no implementation). Types with no build function are built
from their spec's output expressions (``nodes/declarative.py``). The IR builder
(``ir/build.py: Builder``) implements :class:`BuildContext`; a build function uses only what
the protocol lists, so it never depends on how the builder stores its state.

What a build function receives is already read and checked against the spec by
``graph/params.py``: ``node.inputs`` holds the connected ports as edges, ``node.params`` the
typed parameters (``Setting``, ``Edge``, ``SamplerState``, ``FunctionPort`` tuples, ``Code``) with
defaults filled in. It checks what needs the rest of the graph (that a named property exists,
the types of expressions) and raises :class:`~customlit.errors.CustomLitError` at the position of
the parameter it rejects.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Protocol

if TYPE_CHECKING:
    from customlit.defs.nodes import NodeSpec
    from customlit.errors import SourcePos
    from customlit.graph.schema import Edge, Graph, Node
    from customlit.ir.values import Value
    from customlit.lang import ast as A
    from customlit.lang.checker import Program, Symbol
    from customlit.lang.types import Ty


class BuildContext(Protocol):
    """What a node's build function may use of the IR builder."""

    #: The graph being built (its ``properties`` are what a parameter may name).
    graph: Graph
    #: The graph's overlay over the shared, frozen library (``Program.overlay``): ``globals`` takes
    #: new globals (an inline sampler state), ``functions`` new names, by assignment of a new
    #: overload list (``fns[name] = [*fns.get(name, ()), f]``); what the library shares is never edited.
    program: Program
    #: Texture property -> the state of its own sampler (``{"filter", "wrap"}``); ``sampler:``
    #: states are inline samplers (below) and never enter it.
    samplers: dict[str, dict[str, str]]
    #: The inline sampler names (``sampler_linear_clamp``) the graph's samples use.
    inline_samplers: set[str]
    #: Inline sampler name -> its state (the preview binds one GL sampler object per state).
    sampler_states: dict
    #: Generated function name -> (its definition, a signature that tells two definitions apart).
    functions: dict[str, tuple[A.FuncDef, tuple]]
    #: ``CustomLitWarning``s: what builds but is probably not meant; a node may add its own.
    warnings: list

    def resolve(self, expr: A.Expr, extra: dict[str, Symbol] | None = None) -> A.Expr:
        """Node references rewritten to values, then type-checked in the graph's scope (``extra``:
        more names, e.g. a template's ports)."""

    def typecheck(self, expr: A.Expr) -> A.Expr:
        """Type-check an expression whose references are already values (no rewriting)."""

    def edge(self, edge: Edge, want: Ty | None, what: str) -> A.Expr:
        """An edge (a port or ``value`` parameter) parsed, resolved and converted to ``want``."""

    def coerce(self, e: A.Expr, want: Ty, pos: SourcePos | None, what: str) -> A.Expr:
        """HLSL's implicit conversion to ``want``, warning where it drops components."""

    def node_inputs(self, node: Node, spec: NodeSpec) -> dict[str, A.Expr]:
        """The node's input ports, typed: connected edges or the ports' defaults, dynamic (``T``)
        ports resolved to their common vector size, each converted to its port type."""

    def template(self, text: str, inputs: dict[str, A.Expr], node: Node) -> A.Expr:
        """An expression written over port names (``lerp(A, B, T)``), typed, with ``inputs``
        substituted for the names."""

    def new_value(self, preferred: str, expr: A.Expr | None, ty: Ty, pos: SourcePos | None) -> Value:
        """A new named value in evaluation order (a unique name made from ``preferred``);
        ``expr`` None for a value a call assigns, ``ty`` void for a call statement."""

    def set_output(self, node: Node, port: str, value: Value) -> None:
        """Make ``value`` what ``node.port`` (and, for the default output, ``node``) refers to."""

    def move_to_end(self, values: list[Value]) -> None:
        """Move values, in this order, to the end of the evaluation order."""


#: A node type's build function: makes the node's values and sets each of its outputs.
NodeBuild = Callable[["BuildContext", "Node", "NodeSpec"], None]

_BUILDERS: dict[str, NodeBuild] = {}


def node_builder(*types: str) -> Callable[[NodeBuild], NodeBuild]:
    """Register the decorated function as the implementation of the named node types."""

    def register(fn: NodeBuild) -> NodeBuild:
        for t in types:
            if t in _BUILDERS:
                raise ValueError(f"node type {t!r} already has a build function ({_BUILDERS[t].__qualname__})")
            _BUILDERS[t] = fn
        return fn

    return register


def build_function(node_type: str) -> NodeBuild | None:
    """The function registered for ``node_type``, None for a declarative type."""
    return _BUILDERS.get(node_type)


def registered() -> dict[str, NodeBuild]:
    """Node type -> build function, for those registered so far (see ``nodes/builders.py``)."""
    return dict(_BUILDERS)
