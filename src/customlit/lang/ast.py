"""The typed AST shared by every stage: the parser builds it, the checker fills in ``ty``,
the IR builds new trees of it for graphs, and both emitters print it."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum

from customlit.errors import SourcePos
from customlit.lang.types import Ty


@dataclass(eq=False)
class Node:
    pos: SourcePos | None


# Expressions ------------------------------------------------------------------------------


@dataclass(eq=False)
class Expr(Node):
    ty: Ty | None = field(default=None, init=False)


class NameKind(StrEnum):
    """What a name refers to: the checker sets it on each ``Var`` from the ``Symbol`` it resolves
    to, and the IR builder marks graph references (``BUILTIN``, ``PORT``, ``VALUE``). A ``StrEnum``,
    so a kind prints, compares and hashes as its word ('value'), and structural keys, messages and
    output read as before."""

    UNRESOLVED = ""  # not yet checked
    LOCAL = "local"
    PARAM = "param"
    GLOBAL = "global"
    UNIFORM = "uniform"
    TEXTURE = "texture"
    EXTERNAL = "external"  # supplied by the environment, e.g. a graph input
    LOOPVAR = "loopvar"  # the light loop's lightIndex
    BUILTIN = "builtin"  # a graph builtin (uv0, positionWS...), computed once from IN
    PORT = "port"  # a master or model port an expression may read (a port default)
    VALUE = "value"  # an IR value (ir/values.py)


@dataclass(eq=False)
class Var(Expr):
    name: str
    # What the name refers to, set by the checker (and for graph references by the IR builder).
    kind: NameKind = field(default=NameKind.UNRESOLVED, init=False)


@dataclass(eq=False)
class FloatLit(Expr):
    value: float
    half: bool = False


@dataclass(eq=False)
class IntLit(Expr):
    value: int
    unsigned: bool = False


@dataclass(eq=False)
class BoolLit(Expr):
    value: bool


@dataclass(eq=False)
class Unary(Expr):
    op: str
    operand: Expr


@dataclass(eq=False)
class Binary(Expr):
    op: str
    left: Expr
    right: Expr


@dataclass(eq=False)
class Cond(Expr):
    cond: Expr
    then: Expr
    other: Expr


@dataclass(eq=False)
class Call(Expr):
    name: str
    args: list[Expr]
    # 'intrinsic' or 'function', set by the checker.
    target: str = field(default="", init=False)


@dataclass(eq=False)
class Construct(Expr):
    type_: Ty
    args: list[Expr]


@dataclass(eq=False)
class Cast(Expr):
    """A conversion. ``implicit`` casts are inserted by the checker where HLSL converts silently."""

    type_: Ty
    operand: Expr
    implicit: bool = False


@dataclass(eq=False)
class Member(Expr):
    base: Expr
    name: str
    swizzle: bool = field(default=False, init=False)


@dataclass(eq=False)
class Index(Expr):
    base: Expr
    index: Expr


# Preprocessor conditions ------------------------------------------------------------------


@dataclass(eq=False)
class PPDefined:
    name: str


@dataclass(eq=False)
class PPNot:
    operand: PPCond


@dataclass(eq=False)
class PPAnd:
    parts: list[PPCond]


@dataclass(eq=False)
class PPOr:
    parts: list[PPCond]


PPCond = PPDefined | PPNot | PPAnd | PPOr


def pp_text(c: PPCond, top: bool = True) -> str:
    """The condition as both preprocessors read it."""
    if isinstance(c, PPDefined):
        return f"defined({c.name})"
    if isinstance(c, PPNot):
        return "!" + pp_text(c.operand, False)
    joiner = " && " if isinstance(c, PPAnd) else " || "
    text = joiner.join(pp_text(p, False) for p in c.parts)
    return text if top else f"({text})"


def pp_eval(c: PPCond, defined: set[str] | frozenset[str]) -> bool:
    if isinstance(c, PPDefined):
        return c.name in defined
    if isinstance(c, PPNot):
        return not pp_eval(c.operand, defined)
    if isinstance(c, PPAnd):
        return all(pp_eval(p, defined) for p in c.parts)
    return any(pp_eval(p, defined) for p in c.parts)


def pp_names(c: PPCond) -> set[str]:
    if isinstance(c, PPDefined):
        return {c.name}
    if isinstance(c, PPNot):
        return pp_names(c.operand)
    out: set[str] = set()
    for p in c.parts:
        out |= pp_names(p)
    return out


# Statements -------------------------------------------------------------------------------


@dataclass(eq=False)
class Stmt(Node):
    pass


@dataclass(eq=False)
class Block(Stmt):
    stmts: list[Stmt]


@dataclass(eq=False)
class Decl(Stmt):
    type_: Ty
    names: list[str]
    inits: list[Expr | None]
    const: bool = False


@dataclass(eq=False)
class ExprStmt(Stmt):
    expr: Expr


@dataclass(eq=False)
class Assign(Stmt):
    target: Expr
    op: str  # '=', '+=', '-=', '*=', '/=', '++', '--'
    value: Expr | None


@dataclass(eq=False)
class If(Stmt):
    cond: Expr
    then: Stmt
    other: Stmt | None


@dataclass(eq=False)
class For(Stmt):
    init: Stmt | None
    cond: Expr | None
    step: Stmt | None
    body: Stmt


@dataclass(eq=False)
class Return(Stmt):
    value: Expr | None


@dataclass(eq=False)
class Break(Stmt):
    pass


@dataclass(eq=False)
class Continue(Stmt):
    pass


@dataclass(eq=False)
class PPIf(Stmt):
    """``#if c0 ... #elif c1 ... #else ... #endif``; the else branch has cond None."""

    branches: list[tuple[PPCond | None, list]]


@dataclass(eq=False)
class LightLoop(Stmt):
    """URP's ``LIGHT_LOOP_BEGIN(count) ... LIGHT_LOOP_END``: a platform statement, because under
    Forward+ it is a macro that walks the light clusters and needs a local named ``inputData``.
    The body sees the loop index as ``lightIndex`` (uint), exactly as URP's macro names it."""

    count: Expr
    body: list[Stmt]

    #: The platform functions the statement calls where a dialect spells the macro out (the
    #: GLSL preview's Forward+ cluster walk), so library pruning keeps them.
    PLATFORM_CALLS = ("ClusterInit", "ClusterNext")


@dataclass(eq=False)
class Raw(Stmt):
    """Verbatim target text, produced only by targets (never by the parser)."""

    text: str


# Top level --------------------------------------------------------------------------------


@dataclass(eq=False)
class Field:
    type_: Ty
    name: str
    pos: SourcePos | None = None


@dataclass(eq=False)
class StructDef(Node):
    name: str
    fields: list[Field]
    extern: bool = False  # declared by the platform (URP) in HLSL; defined by the runtime in GLSL


@dataclass(eq=False)
class Param:
    qual: str  # 'in', 'out', 'inout'
    type_: Ty
    name: str
    pos: SourcePos | None = None


@dataclass(eq=False)
class FuncDef(Node):
    ret: Ty
    name: str
    params: list[Param]
    body: Block | None  # None for a prototype
    extern: bool = False

    @property
    def signature(self) -> str:
        args = ", ".join(f"{'' if p.qual == 'in' else p.qual + ' '}{p.type_} {p.name}" for p in self.params)
        return f"{self.ret} {self.name}({args})"


@dataclass(eq=False)
class GlobalConst(Node):
    type_: Ty
    name: str
    value: Expr


@dataclass(eq=False)
class TextureDecl(Node):
    macro: str  # TEXTURE2D, SAMPLER, ...
    name: str


@dataclass(eq=False)
class UniformDecl(Node):
    type_: Ty  # with .array set for arrays
    name: str


@dataclass(eq=False)
class PPTop(Node):
    branches: list[tuple[PPCond | None, list]]


@dataclass(eq=False)
class Module:
    name: str
    items: list[Node]


# Frozen twins -----------------------------------------------------------------------------
#
# Once checked, a tree is shared (the cached library, a graph's IR across its passes) and must
# not change. ``customlit.lang.tree.freeze`` turns a node into its class's frozen twin: the same
# name and fields, a subclass (so ``isinstance`` and the printer see no difference), whose
# ``__setattr__`` raises. Swapping the class costs nothing on the live nodes a pass builds,
# which a per-instance flag checked in ``__setattr__`` would (every field of every new node).


class FrozenNodeError(AttributeError):
    """A pass tried to change a shared, checked tree in place."""


def _refuse(self, name: str, value: object = None) -> None:
    raise FrozenNodeError(f"{type(self).__name__} is part of a frozen (checked, shared) tree: build a new node "
                          f"with customlit.lang.tree.replace() instead of setting '{name}'")


def _state(self) -> dict:
    """Pickled/copied state without the caches a frozen node keeps (``_key``, ``_folded``), so a
    fingerprint of a shared tree sees its meaning, not which passes have looked at it."""
    return {k: v for k, v in self.__dict__.items() if not k.startswith("_")}


class FROZEN:
    """Namespace of the frozen twins (``FROZEN.Var`` ...), so pickle can find them by name."""


#: Frozen twin -> the class it freezes, and the other way round.
THAWED: dict[type, type] = {}
FROZEN_OF: dict[type, type] = {}


def frozen_twin(cls: type) -> type:
    """The frozen twin of a tree class, made on first use: a node type added later (in this module
    or beside it) is frozen like the others without being registered anywhere."""
    twin = FROZEN_OF.get(cls)
    if twin is None:
        twin = type(cls.__name__, (cls,), {"__setattr__": _refuse, "__delattr__": _refuse, "__getstate__": _state,
                                           "__module__": __name__, "__qualname__": f"FROZEN.{cls.__name__}",
                                           "__doc__": cls.__doc__})
        setattr(FROZEN, cls.__name__, twin)
        THAWED[twin] = cls
        FROZEN_OF[cls] = twin
    return twin


def is_tree_class(cls: type) -> bool:
    """A class whose instances are parts of a tree: this module's dataclasses and any subclass of
    :class:`Node` (not the value types they hold, such as ``Ty`` and ``SourcePos``)."""
    return hasattr(cls, "__dataclass_fields__") and (cls.__module__ == __name__ or issubclass(cls, Node)) \
        and cls not in THAWED


for _cls in list(globals().values()):
    if isinstance(_cls, type) and is_tree_class(_cls):
        frozen_twin(_cls)
del _cls
