"""The vertex stage: the master ports ``VertexOffset`` and ``VertexNormal``, computed per vertex.

Every pass (ForwardLit, ShadowCaster, DepthOnly, DepthNormals, Meta) calls one generated
function, ``CL_VertexSurface``, before its own vertex work, so shadows, depth and normals follow
the moved surface. The function is pruned to the values the connected vertex ports reach; a value
the fragment stage also reads is computed in each stage (nothing is passed between them).

The builtins keep their meaning: the function fills a ``CustomLitFragment`` from the vertex
attributes (world position, normal and tangent from the object-space attributes, UVs, vertex
colour) and evaluates the builtins' own expressions over it, so ``positionWS`` or
``viewDirWS`` mean in the vertex stage what they mean per pixel, before the offset; the
object-space ones (:data:`VERTEX_FORMS`) are the attributes themselves.

What only the fragment stage can compute (screen position, derivatives, discarding, textures
sampled with an implicit mip level) is refused with the position of the value that reads it and
the port it feeds. A graph that connects no vertex port gets no vertex stage at all: its output
is byte-identical to a compiler without this module.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

from customlit.defs.nodes import BUILTINS
from customlit.errors import CustomLitError, CustomLitWarning, SourcePos
from customlit.ir.branches import value_statements
from customlit.ir.optimizer import optimize
from customlit.ir.passes import const_value
from customlit.ir.values import SurfaceIR, Value, value_refs
from customlit.lang import ast as A
from customlit.lang.checker import Checker, Program
from customlit.lang.parser import parse_body, parse_expression
from customlit.lang.tree import freeze, stmt_exprs, walk
from customlit.lang.types import Ty, parse_type_name
from customlit.nodes.functions import is_shipped
from customlit.nodes.interpolator import INTERPOLATOR_PREFIX

VERTEX_FUNCTION = "CL_VertexSurface"
#: The same stage at the previous frame's time, for the motion-vector pass (URP 17+).
PREVIOUS_VERTEX_FUNCTION = "CL_VertexSurfacePrevious"
#: What ``time`` reads in :data:`PREVIOUS_VERTEX_FUNCTION`: URP's previous-frame time, the value
#: Shader Graph's motion-vector pass gives its vertex description (``_LastTimeParameters.x``).
PREVIOUS_TIME = "_LastTimeParameters.x"

#: Intrinsics the vertex stage has no meaning for, with what to say about each.
FRAGMENT_ONLY_CALLS: dict[str, tuple[str, str]] = {
    "ddx": ("a screen-space derivative (ddx)", "derivatives exist only between neighbouring pixels"),
    "ddy": ("a screen-space derivative (ddy)", "derivatives exist only between neighbouring pixels"),
    "fwidth": ("a screen-space derivative (fwidth)", "derivatives exist only between neighbouring pixels"),
    "clip": ("clip()", "a vertex cannot be discarded; clip with the Alpha and AlphaClip ports"),
    "SAMPLE_TEXTURE2D": ("a texture sample without an explicit mip level",
                         "give the SampleTexture2D node 'lod: 0', which samples with SAMPLE_TEXTURE2D_LOD"),
    "SAMPLE_TEXTURE2D_SHADOW": ("a shadow-map comparison sample", "sample the shadow map in the fragment stage"),
    "SampleSceneColor": ("the scene colour", "URP copies it for the fragment stage of transparent surfaces"),
    "SampleSceneDepth": ("the scene depth", "URP copies it for the fragment stage of transparent surfaces"),
    **{call: ("a texture sample without an explicit mip level", f"give the {node} node 'lod: 0'")
       for call, node in (("SAMPLE_TEXTURECUBE", "SampleTextureCube"), ("SAMPLE_TEXTURECUBE_BIAS", "SampleTextureCube"),
                          ("SAMPLE_TEXTURE2D_ARRAY", "SampleTexture2DArray"),
                          ("SAMPLE_TEXTURE2D_ARRAY_BIAS", "SampleTexture2DArray"),
                          ("SAMPLE_TEXTURE3D", "SampleTexture3D"))},
}
#: Builtins whose value exists only per pixel (they read the fragment's SV_Position).
FRAGMENT_ONLY_BUILTINS: dict[str, tuple[str, str]] = {
    "screenPosition": ("the screen position", "the vertex stage has no pixel yet; compute it from positionWS "
                       "and the view-projection matrix if you need it there"),
}

#: Custom interpolators enter the vertex stage as ports under this prefix (``@sway``), a name no
#: master port can have, so they are optimised and checked with the vertex ports.
INTERPOLATOR_PORT = "@"
#: The out parameter of CL_VertexSurface that returns an interpolator's value.
INTERPOLATOR_OUT = "clOut_"

# The CustomLitFragment fields the vertex stage fills from the attributes (the rest are zero).
# ``cl*`` are the parameters of CL_VertexSurface; the pass glue passes its attributes.
_FIELD_FORMS = {
    "positionWS": "TransformObjectToWorld(clPositionOS)",
    "normalWS": "TransformObjectToWorldNormal(clNormalOS)",
    "tangentWS": "float4(TransformObjectToWorldDir(clTangentOS.xyz), clTangentOS.w * GetOddNegativeScale())",
    "uv0": "clUV0", "uv1": "clUV1", "uv2": "clUV2", "uv3": "clUV3", "color": "clColor",
}
# Builtins the vertex stage reads straight from the attributes instead of back-transforming the
# world-space forms (the fragment stage has only those): the same values, without the round trip.
VERTEX_FORMS = {
    "positionOS": "clPositionOS",
    "normalOS": "normalize(clNormalOS)",
    "tangentOS": "normalize(clTangentOS.xyz)",
}
# Optional attribute parameters, in signature order: (field, parameter, URP Attributes member, GLSL attribute).
ATTRIBUTE_ARGS = (("uv0", "clUV0", "texcoord0", "texcoord0"), ("uv1", "clUV1", "texcoord1", "texcoord1"),
                  ("uv2", "clUV2", "texcoord2", "texcoord2"), ("uv3", "clUV3", "texcoord3", "texcoord3"),
                  ("color", "clColor", "color", "color"))


@dataclass
class VertexStage:
    """What the pass glue needs: the checked function, the CustomFunctions it calls, and which
    optional attributes (``uv0``..``uv3``, ``color``) it takes after position, normal and tangent."""

    ports: list[str]  # connected vertex ports, in VERTEX_PORTS order
    function: A.FuncDef
    custom_functions: list[A.FuncDef]
    builtins: list[str]
    fields: list[str]  # optional attributes the function takes, in ATTRIBUTE_ARGS order
    ir: SurfaceIR
    # CL_VertexSurfacePrevious: the stage at the previous frame's time; None when the stage
    # reads no time (the previous frame then moved the vertex exactly as this one).
    previous: A.FuncDef | None = None
    # Custom interpolators (name, type), in declaration order: out parameters after the attributes.
    interpolators: list[tuple[str, Ty]] = field(default_factory=list)

    @property
    def previous_name(self) -> str:
        """The function the motion-vector pass calls for the previous frame's position."""
        return VERTEX_FUNCTION if self.previous is None else PREVIOUS_VERTEX_FUNCTION

    def urp_args(self) -> list[str]:
        """``Attributes`` members passed after ``positionOS.xyz, normalOS, tangentOS``."""
        return [urp for f, _p, urp, _g in ATTRIBUTE_ARGS if f in self.fields]

    def glsl_args(self) -> list[str]:
        return [glsl for f, _p, _u, glsl in ATTRIBUTE_ARGS if f in self.fields]


def vertex_port_exprs(builder, graph) -> dict[str, A.Expr]:
    """The typed expressions of the vertex ports the graph connects (after its nodes are built)."""
    out: dict[str, A.Expr] = {}
    for p in builder.model.spec.vertex_ports:
        if p.name in graph.inputs:
            out[p.name] = builder.edge(graph.inputs[p.name], p.type, f"input '{p.name}'")
    return out


def interpolator_exprs(builder, graph) -> dict[str, A.Expr]:
    """The typed values of the graph's custom interpolators, converted to their declared types."""
    return {name: builder.edge(i.value, parse_type_name(i.type), f"interpolator '{name}'")
            for name, i in graph.interpolators.items()}


def interpolator_ports(exprs: dict[str, A.Expr]) -> dict[str, A.Expr]:
    """The interpolators as vertex-stage ports (``@name``)."""
    return {INTERPOLATOR_PORT + name: e for name, e in exprs.items()}


def _port_phrase(port: str) -> str:
    if port.startswith(INTERPOLATOR_PORT):
        return f"the custom interpolator '{port[len(INTERPOLATOR_PORT):]}'"
    return f"the vertex port '{port}'"


# ---- Fragment-only values -----------------------------------------------------------------


def check_vertex_values(ir: SurfaceIR, ports: dict[str, A.Expr], program: Program) -> None:
    """Refuse a vertex port that reaches a fragment-only value, at the position of the expression
    that reads it, naming the value (node), the port and the chain between them. Values are
    visited from the port backwards, nearest first, so the error names the closest culprit."""
    functions = {f.name: f for f in ir.functions}
    bodies: dict[str, tuple[str, str, SourcePos | None] | None] = {}
    for port, expr in ports.items():
        chain: dict[str, str | None] = {}
        todo: list[tuple[str, str | None]] = []
        found = _fragment_only(expr, functions, program, bodies)
        if found is not None:
            _raise(port, None, [], found, expr.pos)
        for name in sorted(value_refs(expr)):
            todo.append((name, None))
        while todo:
            name, parent = todo.pop(0)
            if name in chain or name not in ir.values:
                continue
            chain[name] = parent
            v = ir.values[name]
            trees = v.trees()  # the expression, a CustomFunction call, or each Keyword branch
            for t in trees:
                found = _fragment_only(t, functions, program, bodies)
                if found is not None:
                    _raise(port, v, _path(chain, name), found, v.pos, ir.values)
            nexts = set()
            for t in trees:
                nexts |= value_refs(t)
            if v.owner is not None:
                nexts.add(v.owner)
            todo.extend((n, name) for n in sorted(nexts))


def _path(chain: dict[str, str | None], name: str) -> list[str]:
    out = [name]
    while chain.get(out[-1]) is not None:
        out.append(chain[out[-1]])  # type: ignore[arg-type]
    return out[::-1]


def _raise(port: str, value: Value | None, path: list[str], found: tuple[str, str, SourcePos | None],
           fallback: SourcePos | None, values: dict[str, Value] | None = None) -> None:
    what, hint, pos = found
    name = value.name if value is not None else None
    if value is not None and value.call is not None and len(path) > 1:
        # A CustomFunction's call statement is reached through its output: name that, the node's value.
        path = path[:-1]
        name = path[-1]
    via = f" through {' -> '.join(repr(p) for p in path)}" if path else ""
    subject = f"value '{name}'" if name is not None else (
        f"interpolator '{port[1:]}'" if port.startswith(INTERPOLATOR_PORT) else f"input '{port}'")
    err = CustomLitError(f"{subject} reads {what}, which only the fragment stage has, and it feeds "
                         f"{_port_phrase(port)}{via}", pos or fallback, hint)
    # Inside a sub-graph file the chain leaves it through the nodes that use it: name each one
    # where the file changes, as the sub-graph's own errors do.
    file = (pos or fallback).file if (pos or fallback) is not None else None
    for name in reversed(path[:-1]):
        at = values[name].pos if values and name in values else None
        if at is not None and at.file != file:
            err.notes.append((f"reached through value '{name}', which uses {file}", at))
            file = at.file
    raise err


def _fragment_only(e: A.Expr, functions: dict[str, A.FuncDef], program: Program,
                   memo: dict) -> tuple[str, str, SourcePos | None] | None:
    """(what, hint, position) of the first fragment-only thing ``e`` computes, also inside the
    CustomFunction and library functions it calls."""
    for n in walk(e):
        if isinstance(n, A.Var) and n.kind == A.NameKind.GLOBAL and n.name.startswith(INTERPOLATOR_PREFIX):
            return (f"the custom interpolator '{n.name[len(INTERPOLATOR_PREFIX):]}' (a CustomInterpolator node)",
                    "an interpolator carries a vertex value to the fragment stage; in the vertex stage read "
                    "the nodes of its value directly", n.pos)
        if isinstance(n, A.Var) and n.kind == A.NameKind.BUILTIN and n.name in FRAGMENT_ONLY_BUILTINS:
            what, hint = FRAGMENT_ONLY_BUILTINS[n.name]
            return f"{what} ('{n.name}')", hint, n.pos
        if isinstance(n, A.Call):
            if n.name in FRAGMENT_ONLY_CALLS:
                what, hint = FRAGMENT_ONLY_CALLS[n.name]
                return what, hint, n.pos
            if n.target == "function":
                inner = _function_fragment_only(n.name, functions, program, memo)
                if inner is not None:
                    what, hint, pos = inner
                    # Inside a CustomFunction body the inner position is in the graph; inside a
                    # library function it is not, so point at the call.
                    # The package's node functions are the node's: point at the call too.
                    inside = n.name in functions and not is_shipped(pos)
                    return f"{what} in '{n.name}'", hint, pos if inside else n.pos
    return None


def _function_fragment_only(name: str, functions: dict[str, A.FuncDef], program: Program, memo: dict):
    if name in memo:
        return memo[name]
    memo[name] = None  # recursion is not in the subset; this also guards against it
    defs = [functions[name]] if name in functions else program.functions.get(name, [])
    for f in defs:
        if f.body is None:
            continue
        for e in _body_exprs(f.body):
            found = _fragment_only(e, functions, program, memo)
            if found is not None:
                memo[name] = found
                return found
    return None


def _body_exprs(s: A.Stmt) -> Iterator[A.Expr]:
    yield from stmt_exprs(s)


# ---- Lowering -----------------------------------------------------------------------------


def compile_vertex_stage(builder, ir: SurfaceIR, ports: dict[str, A.Expr],
                         interpolators: dict[str, A.Expr] | None = None) -> VertexStage | None:
    """The vertex stage for the connected vertex ports and the custom interpolators, or None when
    the graph has neither."""
    interp = interpolator_ports(interpolators or {})
    if not ports and not interp:
        return None
    spec = builder.model.spec
    order = [p.name for p in spec.vertex_ports if p.name in ports] + list(interp)
    types = {p.name: p.type for p in spec.vertex_ports} | {k: e.ty for k, e in interp.items()}
    vir = SurfaceIR(ir.values, {**{p: ports[p] for p in order if p in ports}, **interp}, types,
                    ir.builtins, ir.functions, ir.samplers)
    check_vertex_values(vir, vir.ports, builder.program)
    opt = optimize(vir, order)
    # A port that folds to its default changes nothing: no vertex stage for it (a graph that
    # writes VertexOffset: [0, 0, 0] compiles exactly as one that leaves it out).
    kept = [p for p in order if p in interp or not _is_default(p, opt.ports[p])]
    if not kept:
        return None
    if kept != order:
        order = kept
        opt = optimize(vir, order)
    if "VertexNormal" in order:
        _warn_constant_zero_normal(builder, opt.ports["VertexNormal"])
    fields = _fields_read(opt.builtins)
    func = _vertex_function(opt, order, fields, builder.program)
    Checker(builder.program).check_function(func)
    previous = None
    if "time" in opt.builtins:
        previous = _vertex_function(opt, order, fields, builder.program, PREVIOUS_VERTEX_FUNCTION,
                                    {"time": PREVIOUS_TIME})
        Checker(builder.program).check_function(previous)
        previous = freeze(previous)
    # Checked, so frozen, like the passes' surface functions: the targets share the trees.
    declared = [(p[len(INTERPOLATOR_PORT):], interp[p].ty) for p in order if p in interp]
    return VertexStage([p for p in order if p not in interp], freeze(func), list(opt.functions), opt.builtins,
                       fields, opt.freeze(), previous, declared)


def _warn_constant_zero_normal(builder, e: A.Expr) -> None:
    """A VertexNormal that folds to zero has no direction: the vertex stage keeps the mesh normal
    (:func:`_safe_vertex_normal`), which is surely not what the graph meant."""
    v = const_value(e)
    if v is None or any(float(x) for x in v):
        return
    edge = builder.graph.inputs.get("VertexNormal")
    builder.warnings.append(CustomLitWarning(
        "input 'VertexNormal' is the zero vector: a normal needs a direction, so the mesh normal is used",
        edge.pos if edge is not None else None,
        "connect a non-zero object-space normal, or disconnect VertexNormal to keep the mesh normal"))


def _is_default(port: str, e: A.Expr) -> bool:
    if port == "VertexNormal":
        return isinstance(e, A.Var) and e.kind == A.NameKind.BUILTIN and e.name == "normalOS"
    v = const_value(e)
    return v is not None and not any(float(x) for x in v)


def _fields_read(builtins: list[str]) -> list[str]:
    """Optional attributes the builtins in use read (through ``IN.uv0`` ... ``IN.color``)."""
    texts = [BUILTINS[b][1] for b in builtins]
    return [f for f, _p, _u, _g in ATTRIBUTE_ARGS if any(f"IN.{f}" in t for t in texts)]


def _zero(ty: Ty) -> str:
    if ty.is_scalar:
        return "0.0"
    return f"{ty}({', '.join(['0.0'] * ty.rows)})"


#: Below this squared length a VertexNormal has no direction: the mesh normal stays (a length of
#: 1e-6 against a unit normal; float32 normalises far shorter vectors, but they are noise).
VERTEX_NORMAL_MIN_LENGTH2 = 1.0e-12


def _safe_vertex_normal(port: A.Expr, normal: A.Var) -> list[A.Stmt]:
    """``clNormalOS`` from the VertexNormal port, normalised, or left the mesh normal where the
    port has no direction (zero, or NaN: the comparison fails). Unity's own normalisation of a zero
    normal gives NaN shading while GL drivers differ, so the shipped pass and the preview print
    this one tree and agree on every vertex."""
    no_pos = lambda line, col: None  # noqa: E731 - generated text has no YAML position
    length2 = parse_expression("dot(clVertexNormal, clVertexNormal)", no_pos)
    keep = parse_expression(f"clVertexNormalLength2 > {VERTEX_NORMAL_MIN_LENGTH2!r}", no_pos)
    unit = parse_expression("clVertexNormal * rsqrt(clVertexNormalLength2)", no_pos)
    return [A.Decl(None, Ty("float", 3), ["clVertexNormal"], [port]),
            A.Decl(None, Ty("float"), ["clVertexNormalLength2"], [length2]),
            A.If(None, keep, A.Block(None, [A.Assign(None, normal, "=", unit)]), None)]


def _vertex_function(ir: SurfaceIR, order: list[str], fields: list[str], program: Program,
                     name: str = VERTEX_FUNCTION, forms: dict[str, str] | None = None) -> A.FuncDef:
    """``void CL_VertexSurface(inout float3 clPositionOS, inout float3 clNormalOS, float4
    clTangentOS, [float4 clUV0 ... clColor])``: the fragment input's vertex-stage form, the
    builtins and values the ports reach, then the ports applied to position and normal.
    ``forms`` replaces builtins' expressions (the previous frame's ``time``) under ``name``."""
    no_pos = lambda line, col: None  # noqa: E731 - generated text has no YAML position
    struct = program.structs["CustomLitFragment"]
    given = {"positionWS", "normalWS", "tangentWS", *fields}
    text = ["CustomLitFragment IN;"]
    for fld in struct.fields:
        form = _FIELD_FORMS[fld.name] if fld.name in given else _zero(fld.type_)
        text.append(f"IN.{fld.name} = {form};")
    stmts: list[A.Stmt] = parse_body("\n".join(text), no_pos)

    for b in ir.builtins:
        ty_name, btext, _doc = BUILTINS[b]
        init = parse_expression((forms or {}).get(b, VERTEX_FORMS.get(b, btext)), no_pos)
        stmts.append(A.Decl(None, parse_type_name(ty_name), [b], [init]))

    # As in the fragment surface: Keyword values become #if blocks (the passes declare them).
    stmts.extend(value_statements(ir.values, ir.ports))
    position, normal = A.Var(None, "clPositionOS"), A.Var(None, "clNormalOS")
    if "VertexOffset" in order:
        stmts.append(A.Assign(None, position, "+=", ir.ports["VertexOffset"]))
    if "VertexNormal" in order:
        stmts.extend(_safe_vertex_normal(ir.ports["VertexNormal"], normal))
    outs = [(p[len(INTERPOLATOR_PORT):], ir.ports[p]) for p in order if p.startswith(INTERPOLATOR_PORT)]
    for interp, e in outs:
        stmts.append(A.Assign(None, A.Var(None, INTERPOLATOR_OUT + interp), "=", e))
    float3, float4 = Ty("float", 3), Ty("float", 4)
    params = [A.Param("inout", float3, "clPositionOS"), A.Param("inout", float3, "clNormalOS"),
              A.Param("in", float4, "clTangentOS")]
    params += [A.Param("in", float4, p) for f, p, _u, _g in ATTRIBUTE_ARGS if f in fields]
    params += [A.Param("out", e.ty, INTERPOLATOR_OUT + interp) for interp, e in outs]
    return A.FuncDef(None, Ty("void"), name, params, A.Block(None, stmts))
