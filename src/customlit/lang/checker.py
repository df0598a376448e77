"""Type checking with HLSL's rules, recording every implicit conversion as an explicit cast.

HLSL silently splats scalars, truncates vectors and converts between scalar types; GLSL does
none of that. By turning each implicit conversion into a :class:`~customlit.lang.ast.Cast`
node here, both emitters print exactly the conversions HLSL would have made, and the GLSL
output computes what the HLSL computes.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass, field
from types import MappingProxyType

from customlit.errors import CustomLitError, SourcePos, did_you_mean
from customlit.lang import ast as A
from customlit.lang.builtins import INTRINSICS
from customlit.lang.tree import always_returns, clone, find_all, freeze
from customlit.lang.types import (
    BOOL,
    FLOAT,
    INT,
    SCALARS,
    TEXDECL_TYPES,
    UINT,
    VOID,
    Ty,
    conversion,
    conversion_cost,
    parse_type_name,
    promote_base,
    vec,
)

SWIZZLE_SETS = ("xyzw", "rgba")


@dataclass(frozen=True)
class Symbol:
    ty: Ty
    kind: A.NameKind
    const: bool = False
    writable: bool = True


@dataclass
class Program:
    """Declarations visible to every function: structs, functions (with overloads), constants,
    textures/samplers. Modules are added in dependency order (runtime, common, model, graph)."""

    structs: dict[str, A.StructDef] = field(default_factory=dict)
    functions: dict[str, list[A.FuncDef]] = field(default_factory=dict)
    globals: dict[str, Symbol] = field(default_factory=dict)
    # Every module item with the module it came from, for emitters.
    modules: list[A.Module] = field(default_factory=list)
    # The shared program this one overlays (None for a base program).
    base: Program | None = None

    def freeze(self) -> Program:
        """Freeze a checked program to share it: its trees become immutable, its tables read-only
        (an overload list becomes a tuple, so appending to the shared one raises)."""
        self.modules = [freeze(m) for m in self.modules]
        self.structs = MappingProxyType(dict(self.structs))  # type: ignore[assignment]
        self.functions = MappingProxyType({k: tuple(v) for k, v in self.functions.items()})  # type: ignore[assignment]
        self.globals = MappingProxyType(dict(self.globals))  # type: ignore[assignment]
        return self

    def __reduce__(self):
        """Pickling (the disk cache keeps checked libraries): read-only tables travel as dicts and
        are made read-only again when loaded; the trees are frozen already."""
        frozen = isinstance(self.structs, MappingProxyType)
        return (_program, (dict(self.structs), dict(self.functions), dict(self.globals), list(self.modules),
                           self.base, frozen))

    def overlay(self) -> Program:
        """A program for one graph's own declarations (properties, samplers, CustomFunctions) over
        this shared one. Its tables start as shallow copies, so a graph's names land in the
        overlay and never in the library; the values they share (checked trees, symbols, overload
        tuples) are immutable. A copy of a few hundred entries costs microseconds, where a
        ``ChainMap`` would cost a Python call on every name the checker looks up."""
        return Program(dict(self.structs), dict(self.functions), dict(self.globals), list(self.modules), self)


def _program(structs, functions, globals_, modules, base, frozen: bool) -> Program:
    program = Program(structs, functions, globals_, modules, base)
    if frozen:
        program.structs = MappingProxyType(structs)  # type: ignore[assignment]
        program.functions = MappingProxyType(functions)  # type: ignore[assignment]
        program.globals = MappingProxyType(globals_)  # type: ignore[assignment]
    return program


def _err(msg: str, pos: SourcePos | None, hint: str | None = None) -> CustomLitError:
    return CustomLitError(msg, pos, hint)


def _is_lvalue(e: A.Expr) -> bool:
    if isinstance(e, A.Var):
        return True
    if isinstance(e, A.Member):
        if e.swizzle and len(set(e.name)) != len(e.name):
            return False
        return _is_lvalue(e.base)
    if isinstance(e, A.Index):
        return _is_lvalue(e.base)
    return False


class Checker:
    """Checks modules into a :class:`Program`, and expressions against it."""

    def __init__(self, program: Program | None = None):
        self.program = program or Program()
        self.scopes: list[dict[str, Symbol]] = []
        self.ret: Ty | None = None
        self.loop_depth = 0

    # ------------------------------------------------------------------------------------
    # Types
    def resolve(self, ty: Ty, pos: SourcePos | None) -> Ty:
        if ty.base == "struct":
            if ty.name not in self.program.structs:
                known = list(self.program.structs) + [f"float{n}" for n in (2, 3, 4)]
                raise _err(f"unknown type '{ty.name}'", pos, did_you_mean(ty.name, known))
        return ty

    def struct_field(self, ty: Ty, name: str, pos: SourcePos | None) -> Ty:
        sd = self.program.structs[ty.name]
        for f in sd.fields:
            if f.name == name:
                return f.type_
        raise _err(f"struct '{ty.name}' has no member '{name}'", pos,
                   did_you_mean(name, [f.name for f in sd.fields]))

    # ------------------------------------------------------------------------------------
    # Modules
    def add_module(self, module: A.Module) -> A.Module:
        self.program.modules.append(module)
        self._declare_items(module.items, in_pp=False)
        self._check_items(module.items)
        return module

    def _declare_items(self, items: list, in_pp: bool) -> None:
        for item in items:
            if isinstance(item, A.PPTop):
                for _cond, body in item.branches:
                    self._declare_items(body, in_pp=True)
            elif isinstance(item, A.StructDef):
                if item.name in self.program.structs and not in_pp:
                    raise _err(f"struct '{item.name}' is defined twice", item.pos)
                for f in item.fields:
                    self.resolve(f.type_, f.pos)
                self.program.structs[item.name] = item
            elif isinstance(item, A.FuncDef):
                self._declare_function(item, in_pp)
            elif isinstance(item, A.GlobalConst):
                self._declare_global(item.name, Symbol(self.resolve(item.type_, item.pos), A.NameKind.GLOBAL,
                                                       const=True, writable=False), item.pos, in_pp)
            elif isinstance(item, A.UniformDecl):
                self.resolve(item.type_.element, item.pos)
                self._declare_global(item.name, Symbol(item.type_, A.NameKind.UNIFORM, writable=False), item.pos, in_pp)
            elif isinstance(item, A.TextureDecl):
                self._declare_global(item.name, Symbol(TEXDECL_TYPES[item.macro], A.NameKind.TEXTURE, writable=False),
                                     item.pos, in_pp)

    def _declare_global(self, name: str, sym: Symbol, pos, in_pp: bool) -> None:
        if name in self.program.globals and not in_pp:
            raise _err(f"'{name}' is declared twice", pos)
        self.program.globals[name] = sym

    def _declare_function(self, f: A.FuncDef, in_pp: bool) -> None:
        self.resolve(f.ret, f.pos)
        for p in f.params:
            self.resolve(p.type_, p.pos)
        if f.name in INTRINSICS:
            raise _err(f"'{f.name}' is an intrinsic and cannot be redefined", f.pos)
        overloads = self.program.functions.get(f.name, ())
        for other in overloads:
            if [p.type_ for p in other.params] == [p.type_ for p in f.params]:
                if other.ret != f.ret:
                    raise _err(f"'{f.name}' is declared again with return type {f.ret} "
                               f"(first {other.ret} at {other.pos})", f.pos)
                if other.body is not None and f.body is not None and not in_pp:
                    raise _err(f"function '{f.signature}' is defined twice (first at {other.pos})", f.pos)
        self.program.functions[f.name] = [*overloads, f]

    def _check_items(self, items: list) -> None:
        for item in items:
            if isinstance(item, A.PPTop):
                for _cond, body in item.branches:
                    self._check_items(body)
            elif isinstance(item, A.FuncDef) and item.body is not None:
                self.check_function(item)
            elif isinstance(item, A.GlobalConst):
                self.scopes = [{}]
                item.value = self.coerce(self.expr(item.value), item.type_, item.value.pos, "initialiser")
                self.scopes = []

    # ------------------------------------------------------------------------------------
    # Functions and statements
    def check_function(self, f: A.FuncDef, externals: dict[str, Ty] | None = None) -> None:
        scope = {name: Symbol(ty, A.NameKind.EXTERNAL, writable=False) for name, ty in (externals or {}).items()}
        for p in f.params:
            if p.name in scope and scope[p.name].kind == A.NameKind.PARAM:
                raise _err(f"parameter '{p.name}' is declared twice", p.pos)
            scope[p.name] = Symbol(p.type_, A.NameKind.PARAM)
        self.scopes = [scope]
        self.ret = f.ret
        self.loop_depth = 0
        self.block(f.body.stmts, new_scope=True)
        if f.ret != VOID and not always_returns(f.body.stmts):
            raise _err(f"function '{f.name}' must return a {f.ret} on every path", f.pos,
                       "add a return statement at the end")
        self.scopes = []
        self.ret = None
        _refuse_recursion(f, self.program)

    def check_body(self, stmts: list[A.Stmt], ret: Ty, scope: dict[str, Symbol], pos: SourcePos | None) -> None:
        """Check a CustomFunction body as if it were a function returning ``ret``."""
        self.scopes = [scope]
        self.ret = ret
        self.block(stmts, new_scope=True)
        if ret != VOID and not always_returns(stmts):
            raise _err(f"the body must return a {ret} on every path", pos, "end it with 'return ...;'")
        self.scopes = []

    def lookup(self, name: str) -> Symbol | None:
        for scope in reversed(self.scopes):
            if name in scope:
                return scope[name]
        return self.program.globals.get(name)

    def visible_names(self) -> list[str]:
        names = set(self.program.globals)
        for s in self.scopes:
            names |= set(s)
        return sorted(names)

    def block(self, stmts: list[A.Stmt], new_scope: bool) -> None:
        if new_scope:
            self.scopes.append({})
        for s in stmts:
            self.stmt(s)
        if new_scope:
            self.scopes.pop()

    def declare_local(self, name: str, sym: Symbol, pos) -> None:
        if name in self.scopes[-1]:
            raise _err(f"'{name}' is already declared in this scope", pos)
        self.scopes[-1][name] = sym

    def stmt(self, s: A.Stmt) -> None:
        if isinstance(s, A.Block):
            self.block(s.stmts, new_scope=True)
        elif isinstance(s, A.Decl):
            ty = self.resolve(s.type_, s.pos)
            if ty.is_resource:
                raise _err("textures and samplers can only be declared at the top level", s.pos)
            for i, name in enumerate(s.names):
                init = s.inits[i]
                if init is not None:
                    s.inits[i] = self.coerce(self.expr(init), ty, init.pos, f"initialiser of '{name}'")
                elif s.const:
                    raise _err(f"const '{name}' needs an initial value", s.pos)
                self.declare_local(name, Symbol(ty, A.NameKind.LOCAL, const=s.const, writable=not s.const), s.pos)
        elif isinstance(s, A.ExprStmt):
            s.expr = self.expr(s.expr)
            if not isinstance(s.expr, A.Call):
                raise _err("this expression has no effect", s.pos, "assign it or remove it")
        elif isinstance(s, A.Assign):
            self.assign(s)
        elif isinstance(s, A.If):
            s.cond = self.condition(s.cond)
            self.block([s.then], new_scope=True)
            if s.other is not None:
                self.block([s.other], new_scope=True)
        elif isinstance(s, A.For):
            self.for_stmt(s)
        elif isinstance(s, A.Return):
            if self.ret is None:  # pragma: no cover
                raise _err("return outside a function", s.pos)
            if s.value is None:
                if self.ret != VOID:
                    raise _err(f"return needs a {self.ret} value", s.pos)
            else:
                if self.ret == VOID:
                    raise _err("a void function cannot return a value", s.pos)
                s.value = self.coerce(self.expr(s.value), self.ret, s.value.pos, "return value")
        elif isinstance(s, (A.Break, A.Continue)):
            if self.loop_depth == 0:
                raise _err(f"'{type(s).__name__.lower()}' outside a loop", s.pos)
        elif isinstance(s, A.PPIf):
            self.pp_branches(s)
        elif isinstance(s, A.LightLoop):
            self.light_loop(s)
        else:  # pragma: no cover
            raise AssertionError(type(s))

    def pp_branches(self, s: A.PPIf) -> None:
        """Each branch is checked from the same starting scope; names any branch declares stay
        visible after ``#endif``, as with the textual preprocessor the targets run."""
        before = self.scopes[-1]
        merged = dict(before)
        for _cond, body in s.branches:
            self.scopes[-1] = dict(before)
            for st in body:
                self.stmt(st)
            for k, v in self.scopes[-1].items():
                merged.setdefault(k, v)
        self.scopes[-1] = merged

    def light_loop(self, s: A.LightLoop) -> None:
        sym = self.lookup("inputData")
        if sym is None or sym.ty != Ty("struct", name="InputData"):
            raise _err("LIGHT_LOOP_BEGIN needs a local 'InputData inputData' in scope", s.pos,
                       "URP's Forward+ macro reads inputData.normalizedScreenSpaceUV and inputData.positionWS")
        s.count = self.coerce(self.expr(s.count), UINT, s.count.pos, "light count")
        self.scopes.append({"lightIndex": Symbol(UINT, A.NameKind.LOOPVAR, writable=False)})
        self.loop_depth += 1
        self.block(s.body, new_scope=False)
        self.loop_depth -= 1
        self.scopes.pop()

    def for_stmt(self, s: A.For) -> None:
        self.scopes.append({})
        if s.init is not None:
            self.stmt(s.init)
        if s.cond is not None:
            s.cond = self.condition(s.cond)
        if not _constant_bound(s, self):
            raise _err("a for loop needs a constant bound: 'for (int i = A; i < B; i++)' with A and B constants",
                       s.pos, "the shading subset unrolls or bounds every loop at compile time")
        if s.step is not None:
            self.stmt(s.step)
        self.loop_depth += 1
        self.block([s.body], new_scope=True)
        self.loop_depth -= 1
        self.scopes.pop()

    def assign(self, s: A.Assign) -> None:
        target = self.expr(s.target)
        s.target = target
        if not _is_lvalue(target):
            raise _err("the left side of an assignment must be a variable, member or component", s.pos)
        root = target
        while isinstance(root, (A.Member, A.Index)):
            root = root.base
        sym = self.lookup(root.name) if isinstance(root, A.Var) else None
        if sym is not None and not sym.writable:
            what = "constant" if sym.const else sym.kind
            raise _err(f"cannot assign to {what} '{root.name}'", s.pos)
        if s.op in ("++", "--"):
            if not target.ty.is_numeric:
                raise _err(f"'{s.op}' needs a numeric variable, not {target.ty}", s.pos)
            return
        value = self.expr(s.value)
        if s.op == "=":
            s.value = self.coerce(value, target.ty, value.pos, "assigned value")
        else:
            op = s.op[0]
            if op == "*" and target.ty.is_matrix and value.ty.is_matrix:
                raise _err("'*=' on matrices is component-wise in HLSL; write mul() for a product", s.pos)
            s.value = self.coerce(value, target.ty, value.pos, "assigned value")

    def condition(self, e: A.Expr) -> A.Expr:
        e = self.expr(e)
        if not e.ty.is_scalar:
            raise _err(f"a condition must be a scalar, not {e.ty}", e.pos, "use any()/all() for vectors")
        return self.coerce(e, BOOL, e.pos, "condition")

    # ------------------------------------------------------------------------------------
    # Conversions
    def coerce(self, e: A.Expr, ty: Ty, pos: SourcePos | None, what: str) -> A.Expr:
        kind = conversion(e.ty, ty)
        if kind is None:
            raise _err(f"type mismatch: {what} is {e.ty}, expected {ty}", pos or e.pos,
                       _conversion_hint(e.ty, ty))
        if kind == "same":
            return e
        if _is_literal(e) and ty.is_numeric:
            # Literals take the wanted type directly ('1' used as a float prints '1.0').
            e = _retype_literal(e, Ty(ty.base))
            if ty.is_scalar:
                return e
        c = A.Cast(e.pos, ty, e, implicit=True)
        c.ty = ty
        return c

    # ------------------------------------------------------------------------------------
    # Expressions
    def expr(self, e: A.Expr) -> A.Expr:
        if e.ty is not None and type(e) in A.THAWED:
            return e  # frozen means checked (the library, a graph's IR): trusted, and never edited
        method = getattr(self, "e_" + type(e).__name__)
        out = method(e)
        assert out.ty is not None, e
        return out

    def e_FloatLit(self, e: A.FloatLit) -> A.Expr:
        e.ty = Ty("half") if e.half else FLOAT
        return e

    def e_IntLit(self, e: A.IntLit) -> A.Expr:
        e.ty = UINT if e.unsigned else INT
        return e

    def e_BoolLit(self, e: A.BoolLit) -> A.Expr:
        e.ty = BOOL
        return e

    def e_Var(self, e: A.Var) -> A.Expr:
        sym = self.lookup(e.name)
        if sym is None:
            if e.name in self.program.functions or e.name in INTRINSICS:
                raise _err(f"'{e.name}' is a function; call it with ()", e.pos)
            hint = LEGACY_FUNCTIONS.get(e.name) or did_you_mean(e.name, self.visible_names())
            raise _err(f"undefined name '{e.name}'", e.pos, hint)
        e.ty = sym.ty
        e.kind = sym.kind
        return e

    def e_Unary(self, e: A.Unary) -> A.Expr:
        x = self.expr(e.operand)
        if e.op == "!":
            if not x.ty.is_numeric:
                raise _err(f"'!' needs a bool, not {x.ty}", e.pos)
            e.operand = self.coerce(x, x.ty.with_base("bool"), x.pos, "operand of '!'")
            e.ty = e.operand.ty
        elif e.op == "~":
            if x.ty.base not in ("int", "uint"):
                raise _err(f"'~' needs an int or uint, not {x.ty}", e.pos)
            e.operand, e.ty = x, x.ty
        else:
            if not x.ty.is_numeric:
                raise _err(f"'{e.op}' needs a number, not {x.ty}", e.pos)
            if x.ty.base == "bool":
                x = self.coerce(x, x.ty.with_base("int"), x.pos, "operand")
            e.operand, e.ty = x, x.ty
        return e

    def _common_shape(self, a: Ty, b: Ty, pos, op: str) -> Ty:
        """The operand type of a component-wise binary operation under HLSL's rules."""
        base = promote_base(a.base, b.base)
        if a.is_scalar:
            return b.with_base(base)
        if b.is_scalar:
            return a.with_base(base)
        if a.is_vector and b.is_vector:
            return vec(base, min(a.rows, b.rows))
        if a.is_matrix and b.is_matrix:
            return Ty(base, min(a.rows, b.rows), min(a.cols, b.cols))
        raise _err(f"'{op}' cannot combine {a} and {b}", pos,
                   "use mul() for matrix-vector products" if op == "*" else None)

    def e_Binary(self, e: A.Binary) -> A.Expr:
        left, right = self.expr(e.left), self.expr(e.right)
        for side in (left, right):
            if not side.ty.is_numeric:
                raise _err(f"'{e.op}' cannot take a {side.ty}", side.pos)
        op = e.op
        if op in ("&&", "||"):
            if not (left.ty.is_scalar and right.ty.is_scalar):
                raise _err(f"'{op}' needs scalar operands (got {left.ty} and {right.ty})", e.pos,
                           "use and()/or() style component logic via any()/all()")
            e.left = self.coerce(left, BOOL, left.pos, "operand")
            e.right = self.coerce(right, BOOL, right.pos, "operand")
            e.ty = BOOL
            return e
        shape = self._common_shape(left.ty, right.ty, e.pos, op)
        if op in ("&", "|", "^", "<<", ">>", "%") and shape.base not in ("int", "uint", "bool"):
            if op == "%":
                raise _err("'%' on floats differs between HLSL and GLSL", e.pos, "use fmod(a, b)")
            raise _err(f"'{op}' needs int or uint operands, not {shape}", e.pos)
        if op in ("+", "-", "*", "/") and shape.base == "bool":
            shape = shape.with_base("int")
        e.left = self.coerce(left, shape, left.pos, f"left operand of '{op}'")
        e.right = self.coerce(right, shape, right.pos, f"right operand of '{op}'")
        e.ty = shape.with_base("bool") if op in ("<", ">", "<=", ">=", "==", "!=") else shape
        return e

    def e_Cond(self, e: A.Cond) -> A.Expr:
        e.cond = self.condition(e.cond)
        a, b = self.expr(e.then), self.expr(e.other)
        for side in (a, b):
            if not (side.ty.is_numeric or side.ty.is_struct):
                raise _err(f"'?:' chooses between values, not a {side.ty}", side.pos or e.pos,
                           "choose between the sampled values: SAMPLE_TEXTURE2D(...) in each branch")
        if a.ty.is_struct or b.ty.is_struct:
            if a.ty != b.ty:
                raise _err(f"both sides of '?:' must have one type (got {a.ty} and {b.ty})", e.pos)
            shape = a.ty
        else:
            shape = self._common_shape(a.ty, b.ty, e.pos, "?:")
        e.then = self.coerce(a, shape, a.pos, "'?' branch")
        e.other = self.coerce(b, shape, b.pos, "':' branch")
        e.ty = shape
        return e

    def e_Cast(self, e: A.Cast) -> A.Expr:
        x = self.expr(e.operand)
        e.operand = x
        if conversion(x.ty, e.type_) is None:
            raise _err(f"cannot cast {x.ty} to {e.type_}", e.pos, _conversion_hint(x.ty, e.type_))
        e.ty = e.type_
        return e

    def e_Construct(self, e: A.Construct) -> A.Expr:
        ty = e.type_
        args = [self.expr(a) for a in e.args]
        if not args:
            raise _err(f"{ty}() needs arguments", e.pos)
        if len(args) == 1 and args[0].ty.is_scalar:
            # float3(x) splats, as in both languages.
            e.args = [self.coerce(args[0], Ty(ty.base), args[0].pos, "argument")]
            e.ty = ty
            return e
        need = ty.dim if not ty.is_matrix else ty.rows * ty.cols
        have = 0
        out = []
        for a in args:
            if not a.ty.is_numeric or a.ty.is_matrix:
                raise _err(f"{ty}(...) cannot take a {a.ty}", a.pos)
            have += a.ty.dim
            out.append(self.coerce(a, a.ty.with_base(ty.base), a.pos, "argument"))
        if have != need:
            raise _err(f"{ty}(...) needs {need} components, got {have}", e.pos)
        e.args = out
        e.ty = ty
        return e

    def e_Member(self, e: A.Member) -> A.Expr:
        base = self.expr(e.base)
        e.base = base
        if base.ty.is_struct:
            e.ty = self.struct_field(base.ty, e.name, e.pos)
            return e
        if base.ty.is_scalar or base.ty.is_vector:
            for comps in SWIZZLE_SETS:
                if all(c in comps for c in e.name) and 1 <= len(e.name) <= 4:
                    limit = base.ty.dim
                    bad = [c for c in e.name if comps.index(c) >= limit]
                    if bad:
                        raise _err(f"swizzle '.{e.name}' reads component '{bad[0]}' of a {base.ty}", e.pos,
                                   f"a {base.ty} has {comps[:limit]}")
                    e.swizzle = True
                    e.ty = vec(base.ty.base, len(e.name))
                    return e
            raise _err(f"'.{e.name}' is not a valid swizzle of a {base.ty}", e.pos,
                       "use up to four of x, y, z, w (or r, g, b, a)")
        raise _err(f"a {base.ty} has no members", e.pos)

    def e_Index(self, e: A.Index) -> A.Expr:
        base = self.expr(e.base)
        idx = self.expr(e.index)
        if not idx.ty.is_scalar or idx.ty.base not in ("int", "uint"):
            raise _err(f"an index must be an int or uint, not {idx.ty}", idx.pos)
        e.base, e.index = base, idx
        if base.ty.array:
            e.ty = base.ty.element
        elif base.ty.is_vector:
            e.ty = Ty(base.ty.base)
        elif base.ty.is_matrix:
            e.ty = vec(base.ty.base, base.ty.cols)  # HLSL: m[i] is row i
        else:
            raise _err(f"a {base.ty} cannot be indexed", e.pos)
        return e

    def e_Call(self, e: A.Call) -> A.Expr:
        args = [self.expr(a) for a in e.args]
        if e.name == "mul":
            return self._mul(e, args)
        if e.name in INTRINSICS:
            return self._intrinsic(e, args)
        overloads = self.program.functions.get(e.name)
        if not overloads:
            if parse_type_name(e.name) is not None:  # pragma: no cover - grammar routes types
                raise _err(f"'{e.name}' is a type", e.pos)
            known = list(self.program.functions) + list(INTRINSICS) + ["mul"]
            hint = LEGACY_FUNCTIONS.get(e.name) or did_you_mean(e.name, known)
            raise _err(f"unknown function '{e.name}'", e.pos, hint)
        return self._user_call(e, args, overloads)

    def _user_call(self, e: A.Call, args: list[A.Expr], overloads: list[A.FuncDef]) -> A.Expr:
        best: tuple[int, A.FuncDef] | None = None
        tie = False
        for f in overloads:
            if len(f.params) != len(args):
                continue
            cost = 0
            for p, a in zip(f.params, args, strict=True):
                c = 0 if p.type_ == a.ty else conversion_cost(a.ty, p.type_)
                if c is None or (p.qual != "in" and c != 0 and not {p.type_.base, a.ty.base} <= {"half", "float"}):
                    cost = -1
                    break
                cost += c
            if cost < 0:
                continue
            if best is None or cost < best[0]:
                best, tie = (cost, f), False
            elif cost == best[0] and [p.type_ for p in f.params] != [p.type_ for p in best[1].params]:
                tie = True
        if best is None:
            sigs = "; ".join(sorted({f.signature for f in overloads}))
            got = ", ".join(str(a.ty) for a in args)
            raise _err(f"no overload of '{e.name}' takes ({got})", e.pos, f"candidates: {sigs}")
        if tie:
            raise _err(f"call to '{e.name}' is ambiguous for ({', '.join(str(a.ty) for a in args)})", e.pos)
        f = best[1]
        out = []
        for p, a in zip(f.params, args, strict=True):
            if p.qual != "in":
                if not _is_lvalue(a):
                    raise _err(f"argument '{p.name}' of '{e.name}' is {p.qual} and needs a variable", a.pos)
                out.append(a)
            else:
                out.append(self.coerce(a, p.type_, a.pos, f"argument '{p.name}' of '{e.name}'"))
        e.args = out
        e.target = "function"
        e.ty = f.ret
        return e

    def _mul(self, e: A.Call, args: list[A.Expr]) -> A.Expr:
        if len(args) != 2:
            raise _err(f"mul takes 2 arguments, got {len(args)}", e.pos)
        a, b = args
        base = promote_base(a.ty.base, b.ty.base) if a.ty.is_numeric and b.ty.is_numeric else "float"
        ta, tb = a.ty, b.ty
        if ta.is_matrix and tb.is_vector:
            if ta.cols != tb.rows:
                raise _err(f"mul({ta}, {tb}): the vector must have {ta.cols} components", e.pos)
            ty = vec(base, ta.rows)
        elif ta.is_vector and tb.is_matrix:
            if ta.rows != tb.rows:
                raise _err(f"mul({ta}, {tb}): the vector must have {tb.rows} components", e.pos)
            ty = vec(base, tb.cols)
        elif ta.is_matrix and tb.is_matrix:
            if ta.cols != tb.rows:
                raise _err(f"mul({ta}, {tb}): inner dimensions differ", e.pos)
            ty = Ty(base, ta.rows, tb.cols)
        else:
            raise _err(f"mul needs a matrix operand (got {ta} and {tb})", e.pos,
                       "use '*' for scalars and vectors")
        e.args = [self.coerce(a, a.ty.with_base(base), a.pos, "argument"),
                  self.coerce(b, b.ty.with_base(base), b.pos, "argument")]
        e.target = "intrinsic"
        e.ty = ty
        return e

    def _intrinsic(self, e: A.Call, args: list[A.Expr]) -> A.Expr:
        errors = []
        for ret, params in INTRINSICS[e.name]:
            if len(params) != len(args):
                plural = "" if len(params) == 1 else "s"
                errors.append(f"{e.name} takes {len(params)} argument{plural}, got {len(args)}")
                continue
            try:
                return self._bind(e, args, ret, params)
            except CustomLitError as exc:
                errors.append(exc.message)
        raise _err(errors[0] if len(errors) == 1 else f"no form of '{e.name}' fits these arguments", e.pos,
                   None if len(errors) == 1 else "; ".join(errors))

    def _bind(self, e: A.Call, args: list[A.Expr], ret: str, params: tuple[str, ...]) -> A.Expr:
        gen = [a for a, p in zip(args, params, strict=True) if p in ("G", "N")]
        for a in gen:
            if not (a.ty.is_scalar or a.ty.is_vector):
                raise _err(f"'{e.name}' takes scalars or vectors, not {a.ty}", a.pos)
        g_ty: Ty | None = None
        if gen:
            dims = [a.ty.rows for a in gen if a.ty.is_vector]
            n = min(dims) if dims else 0
            if "N" in params:
                base = promote_base(*(a.ty.base for a in gen))
                base = "int" if base == "bool" else base
            else:
                base = "half" if all(a.ty.base == "half" for a in gen) else "float"
            g_ty = Ty(base, n) if n else Ty(base)
        out = []
        for a, p in zip(args, params, strict=True):
            if p in ("G", "N"):
                out.append(self.coerce(a, g_ty, a.pos, f"argument of '{e.name}'"))
            elif p == "S":
                out.append(self.coerce(a, FLOAT if a.ty.base != "half" else a.ty, a.pos,
                                       f"argument of '{e.name}'"))
            elif p == "A":
                if not a.ty.is_numeric:
                    raise _err(f"'{e.name}' takes a number, not {a.ty}", a.pos)
                out.append(a)
            elif p == "M":
                if not a.ty.is_matrix:
                    raise _err(f"'{e.name}' takes a matrix, not {a.ty}", a.pos)
                out.append(a)
            else:
                want = parse_type_name(p)
                if want.is_resource:
                    if a.ty != want:
                        raise _err(f"argument of '{e.name}' must be a {want}, not {a.ty}", a.pos)
                    out.append(a)
                else:
                    out.append(self.coerce(a, want, a.pos, f"argument of '{e.name}'"))
        e.args = out
        e.target = "intrinsic"
        if ret == "G" or ret == "N":
            e.ty = g_ty
        elif ret == "S":
            e.ty = Ty(g_ty.base) if g_ty is not None else FLOAT
        elif ret == "B":
            e.ty = g_ty.with_base("bool")
        elif ret == "T":
            m = out[0].ty
            e.ty = Ty(m.base, m.cols, m.rows)
        elif ret == "void":
            e.ty = VOID
        else:
            e.ty = parse_type_name(ret)
        return e


#: Names of older HLSL / Cg and GLSL that the subset (like URP) spells differently or leaves out.
LEGACY_FUNCTIONS = {
    "discard": "outside the shading subset: write clip(-1.0)",
    "tex2D": "outside the shading subset: write SAMPLE_TEXTURE2D(tex, sampler_tex, uv)",
    "tex2Dlod": "outside the shading subset: write SAMPLE_TEXTURE2D_LOD(tex, sampler_tex, uv, lod)",
    "mix": "HLSL spells it lerp(a, b, t)",
    "fract": "HLSL spells it frac(x)",
    "mod": "HLSL spells it fmod(x, y)",
    "inversesqrt": "HLSL spells it rsqrt(x)",
    "texture": "outside the shading subset: write SAMPLE_TEXTURE2D(tex, sampler_tex, uv)",
}


#: The functions each checked function calls (see :func:`_callees`), kept while the function lives.
_CALLEES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def _callees(f: A.FuncDef, program: Program) -> list[tuple[A.Call, A.FuncDef]]:
    """The user functions ``f``'s body calls, each with the call. A checked call's arguments
    carry the parameter types after coercion, so the overload is the one whose types match (an
    out argument may differ between half and float: then every overload of that arity). A body
    not checked yet has unresolved calls and no edges: its own check finds what it closes."""
    known = _CALLEES.get(f)
    if known is not None:
        return known
    out: list[tuple[A.Call, A.FuncDef]] = []
    resolved = True
    for call in find_all(f.body, A.Call):
        if call.target != "function":
            resolved = resolved and call.target == "intrinsic"
            continue
        overloads = [g for g in program.functions.get(call.name, ()) if len(g.params) == len(call.args)]
        exact = [g for g in overloads if [p.type_ for p in g.params] == [a.ty for a in call.args]]
        for g in exact or overloads:
            body = g if g.body is not None else _definition(g, overloads)
            if body is not None:
                out.append((call, body))
    if resolved:
        _CALLEES[f] = out
    return out


def _definition(proto: A.FuncDef, overloads: list[A.FuncDef]) -> A.FuncDef | None:
    """The defined function a prototype declares (same parameter types), if any."""
    types = [p.type_ for p in proto.params]
    return next((g for g in overloads if g.body is not None and [p.type_ for p in g.params] == types), None)


def _refuse_recursion(f: A.FuncDef, program: Program) -> None:
    """Shaders cannot recurse (HLSL refuses it, GLSL's compilers fail with a position-less error
    at link time), so a call that leads back to ``f``, directly or through other functions, is an
    error at that call."""
    for call, callee in _callees(f, program):
        path = _path_to(callee, f, program, set())
        if path is not None:
            through = [g.name for g in path[:-1]]
            message = f"function '{f.name}' calls itself" + (f" through {' -> '.join(through)}" if through else "")
            raise _err(message, call.pos, "a GPU has no call stack, so shaders cannot recurse: write it as a loop "
                       "with a constant bound")


def _path_to(start: A.FuncDef, goal: A.FuncDef, program: Program, seen: set[int]) -> list[A.FuncDef] | None:
    """The functions from ``start`` to ``goal`` along calls (``start`` first, ``goal`` last), or None."""
    if start is goal:
        return [goal]
    if id(start) in seen:
        return None
    seen.add(id(start))
    for _call, callee in _callees(start, program):
        rest = _path_to(callee, goal, program, seen)
        if rest is not None:
            return [start, *rest]
    return None


def _conversion_hint(src: Ty, dst: Ty) -> str | None:
    if src.is_vector and dst.is_matrix:
        return f"a {src} cannot become a matrix; build one with {dst}(...) or use mul()"
    if src.is_vector and dst.is_vector and dst.rows > src.rows:
        extra = ", ".join(["0"] * (dst.rows - src.rows))
        return f"widen it explicitly, e.g. {dst}(value, {extra})"
    if src.is_struct or dst.is_struct:
        return "structs convert to nothing else"
    if src.is_resource or dst.is_resource:
        return "textures and samplers can only be passed to the SAMPLE_* functions"
    return None


def _is_literal(e: A.Expr) -> bool:
    if isinstance(e, A.Unary) and e.op == "-":
        return isinstance(e.operand, (A.FloatLit, A.IntLit))
    return isinstance(e, (A.FloatLit, A.IntLit)) and e.ty is not None and e.ty.is_scalar


def _retype_literal(e: A.Expr, ty: Ty) -> A.Expr:
    """A numeric literal given a new scalar type (``1`` used as a float prints ``1.0``)."""
    if isinstance(e, A.Unary) and ty.base == "bool":  # -x is as true as x
        out = A.BoolLit(e.pos, bool(e.operand.value))
        out.ty = ty
        return out
    if isinstance(e, A.Unary):
        inner = _retype_literal(e.operand, ty)
        if isinstance(inner, A.Cast):
            return inner
        out = A.Unary(e.pos, "-", inner)
        out.ty = ty
        return out
    value = e.value
    if ty.base in ("float", "half"):
        out: A.Expr = A.FloatLit(e.pos, float(value), ty.base == "half")
    elif ty.base == "bool":
        out = A.BoolLit(e.pos, bool(value))
    else:
        if isinstance(e, A.FloatLit) and value != int(value):
            c = A.Cast(e.pos, ty, e, implicit=True)
            c.ty = ty
            return c
        out = A.IntLit(e.pos, int(value), ty.base == "uint")
    out.ty = ty
    return out


def _const_int(e: A.Expr | None, checker: Checker) -> bool:
    if isinstance(e, A.Cast):
        return _const_int(e.operand, checker)
    if isinstance(e, (A.IntLit, A.FloatLit)):
        return True
    if isinstance(e, A.Var):
        sym = checker.lookup(e.name)
        return sym is not None and sym.kind == A.NameKind.GLOBAL and sym.const
    if isinstance(e, A.Call) and e.name in ("min", "max"):
        return all(_const_int(a, checker) for a in e.args)
    return False


def _bounded_above(e: A.Expr | None, checker: Checker) -> bool:
    """A constant, or ``min`` of anything with a constant: URP's Forward+ loop runs to
    ``min(URP_FP_DIRECTIONAL_LIGHTS_COUNT, MAX_VISIBLE_LIGHTS)``, a uniform count capped by a constant."""
    if isinstance(e, A.Cast):
        return _bounded_above(e.operand, checker)
    if isinstance(e, A.Call) and e.name == "min":
        return any(_bounded_above(a, checker) for a in e.args)
    return _const_int(e, checker)


def _constant_bound(s: A.For, checker: Checker) -> bool:
    cond = s.cond
    if isinstance(cond, A.Cast):
        cond = cond.operand
    if not isinstance(cond, A.Binary) or cond.op not in ("<", "<=", ">", ">="):
        return False
    if cond.op in ("<", "<=") and _bounded_above(cond.right, checker):
        return True
    return _const_int(cond.right, checker) or _const_int(cond.left, checker)


def check_program(modules: list[A.Module]) -> Program:
    checker = Checker()
    for m in modules:
        checker.add_module(clone(m))  # the checker annotates what it checks
    return checker.program


__all__ = ["Checker", "Program", "Symbol", "check_program", "SCALARS", "INT"]
