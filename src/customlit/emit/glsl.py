"""The GLSL 330 dialect. GLSL has no implicit conversions, column-major matrices, different
names for a dozen intrinsics and no NaN guarantees in min/max/clamp; each difference is one
entry below.

Matrices: a HLSL ``floatRxC`` (R rows) becomes GLSL ``matCxR`` holding the same mathematical
matrix. HLSL constructors list rows, GLSL columns, hence the ``transpose`` around matrix
constructors, and ``m[i]`` (row i in HLSL) reads a column of the transpose.

``mul`` is printed in the shape the shipped HLSL takes on its way through SPIR-V: glslang stores
a HLSL matrix's rows as SPIR-V columns, so ``mul(M, v)`` becomes ``OpVectorTimesMatrix`` (one dot
product of ``v`` with each row) and ``mul(v, M)`` ``OpMatrixTimesVector``. Printing ``M * v``
instead sums the same products in another order, and the last-bit difference, multiplied by a
shadow map's texel count in a shadow coordinate, is what made the executed HLSL and the GLSL
differ on shadowed pixels; ``v * transpose(M)`` (``transpose`` is exact) sums as the HLSL does.
"""

from __future__ import annotations

from customlit.emit.printer import ATOM_PREC, POSTFIX_PREC, PRECEDENCE, UNARY_PREC, Dialect, Printer
from customlit.errors import CustomLitError
from customlit.lang import ast as A
from customlit.lang.names import GLSL_RESERVED
from customlit.lang.types import TEXDECL_TYPES, Ty

_SCALAR = {"float": "float", "half": "float", "int": "int", "uint": "uint", "bool": "bool"}
_VEC_PREFIX = {"float": "vec", "half": "vec", "int": "ivec", "uint": "uvec", "bool": "bvec"}
_RESOURCES = {"Texture2D": "sampler2D", "Texture2DShadow": "sampler2DShadow", "TextureCube": "samplerCube",
              "Texture2DArray": "sampler2DArray", "Texture3D": "sampler3D"}


_SAT = """
float cl_saturate(float x) { float m = min(x, 1.0); return x >= 0.0 ? m : 0.0; }
vec2 cl_saturate(vec2 x) { return mix(vec2(0.0), min(x, vec2(1.0)), greaterThanEqual(x, vec2(0.0))); }
vec3 cl_saturate(vec3 x) { return mix(vec3(0.0), min(x, vec3(1.0)), greaterThanEqual(x, vec3(0.0))); }
vec4 cl_saturate(vec4 x) { return mix(vec4(0.0), min(x, vec4(1.0)), greaterThanEqual(x, vec4(0.0))); }
"""
_MAX0 = """
float cl_max0(float x) { return x > 0.0 ? x : 0.0; }
vec2 cl_max0(vec2 x) { return mix(vec2(0.0), x, greaterThan(x, vec2(0.0))); }
vec3 cl_max0(vec3 x) { return mix(vec3(0.0), x, greaterThan(x, vec3(0.0))); }
vec4 cl_max0(vec4 x) { return mix(vec4(0.0), x, greaterThan(x, vec4(0.0))); }
"""
# HLSL fmod keeps the sign of x (truncated division); GLSL mod floors.
_FMOD = """
float cl_fmod(float x, float y) { return x - y * trunc(x / y); }
vec2 cl_fmod(vec2 x, vec2 y) { return x - y * trunc(x / y); }
vec3 cl_fmod(vec3 x, vec3 y) { return x - y * trunc(x / y); }
vec4 cl_fmod(vec4 x, vec4 y) { return x - y * trunc(x / y); }
"""

_CMP = {"<": "lessThan", ">": "greaterThan", "<=": "lessThanEqual", ">=": "greaterThanEqual",
        "==": "equal", "!=": "notEqual"}


# The cube, array and volume samples as GLSL spells them (the HLSL macro's texture argument is
# {0}, its sampler {1}): an array slice is the third coordinate, as D3D's Sample(s, float3(uv, i)).
_TEXTURE_KIND_SAMPLES = {
    "SAMPLE_TEXTURECUBE": "texture({0}, {2})", "SAMPLE_TEXTURECUBE_BIAS": "texture({0}, {2}, {3})",
    "SAMPLE_TEXTURE2D_ARRAY": "texture({0}, vec3({2}, {3}))",
    "SAMPLE_TEXTURE2D_ARRAY_LOD": "textureLod({0}, vec3({2}, {3}), {4})",
    "SAMPLE_TEXTURE2D_ARRAY_BIAS": "texture({0}, vec3({2}, {3}), {4})",
    "SAMPLE_TEXTURE2D_ARRAY_GRAD": "textureGrad({0}, vec3({2}, {3}), {4}, {5})",
    "SAMPLE_TEXTURE3D": "texture({0}, {2})", "SAMPLE_TEXTURE3D_LOD": "textureLod({0}, {2}, {3})",
}
_INLINE_SAMPLE = {"SAMPLE_TEXTURE2D": "texture({0}, {2})", "SAMPLE_TEXTURE2D_LOD": "textureLod({0}, {2}, {3})",
                  "SAMPLE_TEXTURECUBE_LOD": "textureLod({0}, {2}, {3})", **_TEXTURE_KIND_SAMPLES}


def sampled_uniform(texture: str, sampler: str) -> str:
    """The ``sampler2D`` uniform of one texture read through one inline sampler state."""
    return f"{texture}_{sampler}"


_SCALAR_OPERAND = ("+", "-", "*", "/")


def _splat_scalar(e: A.Expr) -> A.Expr | None:
    """The scalar a vector splat repeats (``float3(s)`` or an implicit float -> float3), when the
    splat changes nothing but the shape (same base type, so no conversion or half rounding)."""
    if isinstance(e, A.Cast):
        operand = e.operand
    elif isinstance(e, A.Construct) and len(e.args) == 1:
        operand = e.args[0]
    else:
        return None
    ty = e.type_
    if not ty.is_vector or operand.ty is None or not operand.ty.is_scalar:
        return None
    return operand if operand.ty.base == ty.base and ty.base in ("float", "half") else None


def _plain(e: A.Expr) -> bool:
    """A variable, a member of one or a literal: cheap and safe to print more than once."""
    while isinstance(e, A.Member) and not e.swizzle:
        e = e.base
    return isinstance(e, (A.Var, A.IntLit, A.FloatLit))


def _plain_rows(args: list[A.Expr], ty: Ty) -> bool:
    """A matrix constructor's arguments are its rows, each a plain vector of the row's width."""
    return len(args) == ty.rows and all(a.ty is not None and a.ty.is_vector and a.ty.rows == ty.cols and _plain(a)
                                        for a in args)


class GLSL(Dialect):
    def __init__(self, inline_samplers: frozenset[str] = frozenset()):
        """``inline_samplers``: the graph's inline sampler names (``sampler_linear_clamp``): a
        sample through one of them reads its texture's binding for that state."""
        self.inline_samplers = inline_samplers
        self.sampled: set[tuple[str, str]] = set()  # (texture, inline sampler) pairs printed
        super().__init__(
            name="glsl",
            intrinsics={
                "lerp": "mix", "frac": "fract", "rsqrt": "inversesqrt", "atan2": "atan", "ddx": "dFdx",
                "ddy": "dFdy", "saturate": "cl_saturate", "max0": "cl_max0", "fmod": "cl_fmod",
                "rcp": "(1.0 / {0})", "mad": "({0} * {1} + {2})", "mul": "({0} * {1})",
                "SAMPLE_TEXTURE2D": "texture({0}, {2})", "SAMPLE_TEXTURE2D_LOD": "textureLod({0}, {2}, {3})",
                "SAMPLE_TEXTURE2D_SHADOW": "texture({0}, {2})",
                "SAMPLE_TEXTURECUBE_LOD": "textureLod({0}, {2}, {3})",
                "SAMPLE_SHADOW_DEPTH_RAW": "textureLod({0}_Raw, {2}, 0.0).r", **_TEXTURE_KIND_SAMPLES,
                "SampleSceneColor": "cl_SampleSceneColor({0})", "SampleSceneDepth": "cl_SampleSceneDepth({0})",
                "Linear01Depth": "(1.0 / ({1}.x * {0} + {1}.y))", "LinearEyeDepth": "(1.0 / ({1}.z * {0} + {1}.w))",
                "!vec": "not({0})", "clip": "if ({0} < 0.0) discard",
            },
            helpers={"cl_saturate": _SAT, "cl_max0": _MAX0, "cl_fmod": _FMOD},
            intrinsic_helpers={"saturate": ("cl_saturate",), "max0": ("cl_max0",), "fmod": ("cl_fmod",)},
            reserved=GLSL_RESERVED,
        )

    def type_name(self, ty: Ty) -> str:
        if ty.is_struct:
            return ty.name
        if ty.base in _RESOURCES:
            return _RESOURCES[ty.base]
        if ty.base == "void":
            return "void"
        if ty.is_scalar:
            return _SCALAR[ty.base]
        if ty.is_vector:
            return f"{_VEC_PREFIX[ty.base]}{ty.rows}"
        if ty.base not in ("float", "half"):
            raise CustomLitError(f"GLSL has no {ty} matrices; use float matrices")
        # HLSL floatRxC (R rows, C columns) is GLSL matCxR (C columns, R rows).
        return f"mat{ty.rows}" if ty.rows == ty.cols else f"mat{ty.cols}x{ty.rows}"

    def float_lit(self, value: float, half: bool) -> str:
        return super().float_lit(value, False)

    def cast(self, p: Printer, e: A.Cast) -> tuple[str, int]:
        # GLSL constructors splat scalars, truncate vectors and matrices and convert bases.
        if self.type_name(e.operand.ty) == self.type_name(e.type_):
            return p._expr(e.operand)  # half <-> float: one type in GLSL
        return f"{self.type_name(e.type_)}({p.expr(e.operand)})", POSTFIX_PREC

    def scalar_swizzle(self, p: Printer, e: A.Member) -> tuple[str, int] | None:
        # GLSL 330 has no swizzles of scalars (HLSL's 'x.xxx'): the checker allows only x/r, so
        # one component is the scalar and more are its splat.
        n = len(e.name)
        if n == 1:
            return p._expr(e.base)
        return f"{self.type_name(e.ty)}({p.expr(e.base)})", POSTFIX_PREC

    def construct(self, p: Printer, e: A.Construct) -> tuple[str, int]:
        ty = e.type_
        if len(e.args) == 1 and not ty.is_matrix and self.type_name(e.args[0].ty) == self.type_name(ty):
            # float3(v) of a half3 or float3 v is v itself in GLSL: glslang would spend an extract per
            # component and a construct on the copy, which spirv-opt keeps.
            return p._expr(e.args[0])
        args = ", ".join(p.expr(a) for a in e.args)
        if ty.is_matrix and _plain_rows(e.args, ty):
            # HLSL lists rows; GLSL fills columns: component j of every row makes column j. From
            # the rows' components, so a row read back (index below) folds to the row itself.
            comps = [f"{p.expr(row, POSTFIX_PREC)}.{'xyzw'[j]}" for j in range(ty.cols) for row in e.args]
            return f"{self.type_name(ty)}({', '.join(comps)})", POSTFIX_PREC
        if ty.is_matrix and not (len(e.args) == 1 and e.args[0].ty.is_scalar):
            # HLSL lists rows: build the transpose column by column, then transpose it.
            inner = f"mat{ty.rows}" if ty.rows == ty.cols else f"mat{ty.rows}x{ty.cols}"
            return f"transpose({inner}({args}))", POSTFIX_PREC
        if ty.is_matrix:  # floatNxN(s) is s in every component in HLSL, not a diagonal
            inner = f"mat{ty.rows}" if ty.rows == ty.cols else f"mat{ty.rows}x{ty.cols}"
            comps = ", ".join([p.expr(e.args[0])] * (ty.rows * ty.cols))
            return f"{self.type_name(ty)}({comps})", POSTFIX_PREC
        return f"{self.type_name(ty)}({args})", POSTFIX_PREC

    def binary(self, p: Printer, e: A.Binary) -> tuple[str, int] | None:
        if e.op in _CMP and not e.left.ty.is_scalar:
            return f"{_CMP[e.op]}({p.expr(e.left)}, {p.expr(e.right)})", POSTFIX_PREC
        if e.op == "*" and e.left.ty.is_matrix:
            return f"matrixCompMult({p.expr(e.left)}, {p.expr(e.right)})", POSTFIX_PREC
        if e.op in _SCALAR_OPERAND and (_splat_scalar(e.left) or _splat_scalar(e.right)):
            # GLSL's arithmetic takes a scalar beside a vector: vec3(s) * v would cost glslang a
            # composite construct and a vector multiply where s * v is one OpVectorTimesScalar.
            left = _splat_scalar(e.left) or e.left
            right = _splat_scalar(e.right) or e.right
            if left.ty.is_scalar and right.ty.is_scalar:
                return None
            prec = PRECEDENCE[e.op]
            return f"{p.expr(left, prec)} {e.op} {p.expr(right, prec + 1)}", prec
        return None

    def intrinsic_call(self, p: Printer, e: A.Call) -> tuple[str, int] | None:
        if e.name != "mul" or len(e.args) != 2:
            return None
        a, b = e.args
        if not (a.ty.is_matrix or b.ty.is_matrix) or a.ty.is_scalar or b.ty.is_scalar:
            return None
        ta, tb = p.expr(a, 0), p.expr(b, 0)
        if a.ty.is_matrix and b.ty.is_matrix:  # SPIR-V: B' * A', the transpose of the product
            return f"transpose(transpose({tb}) * transpose({ta}))", POSTFIX_PREC
        if a.ty.is_matrix:  # mul(M, v): dot products of v with M's rows
            return f"({p.expr(b, UNARY_PREC)} * transpose({ta}))", ATOM_PREC
        return f"(transpose({tb}) * {p.expr(a, UNARY_PREC)})", ATOM_PREC

    def index(self, p: Printer, e: A.Index) -> tuple[str, int]:
        if e.base.ty.is_matrix and _plain(e.base) and _plain(e.index):
            # Row i of an HLSL matrix is component i of each GLSL column: extracts spirv-opt folds
            # through a constructor, where transpose(m)[i] keeps an OpTranspose.
            base, i = p.expr(e.base, POSTFIX_PREC), p.expr(e.index)
            row = ", ".join(f"{base}[{j}][{i}]" for j in range(e.base.ty.cols))
            return f"{_VEC_PREFIX[e.base.ty.base]}{e.base.ty.cols}({row})", POSTFIX_PREC
        if e.base.ty.is_matrix:
            return f"transpose({p.expr(e.base)})[{p.expr(e.index)}]", POSTFIX_PREC
        return super().index(p, e)

    def global_const(self, p: Printer, g: A.GlobalConst) -> str:
        return f"const {self.type_name(g.type_)} {self.ident(g.name)} = {p.expr(g.value)};"

    def sample(self, p: Printer, e: A.Call) -> tuple[str, int] | None:
        # GL combines texture and sampling state: a texture read through an inline sampler state
        # is bound a second time, with that state, as a uniform of its own.
        if e.name not in _INLINE_SAMPLE or len(e.args) < 2:
            return None
        tex, samp = e.args[0], e.args[1]
        if not (isinstance(tex, A.Var) and isinstance(samp, A.Var)) or samp.name not in self.inline_samplers:
            return None
        self.sampled.add((tex.name, samp.name))
        args = [sampled_uniform(tex.name, samp.name), samp.name, *(p.expr(a) for a in e.args[2:])]
        return _INLINE_SAMPLE[e.name].format(*args), POSTFIX_PREC

    def texture_decl(self, t: A.TextureDecl) -> list[str]:
        if t.macro in ("SAMPLER", "SAMPLER_CMP"):
            return []  # GLSL samplers combine texture and sampling state
        lines = [f"uniform {self.type_name(TEXDECL_TYPES[t.macro])} {t.name};"]
        if t.macro == "TEXTURE2D_SHADOW":
            # GL binds compare mode per sampler: the raw-depth read needs its own binding.
            lines.append(f"uniform sampler2D {t.name}_Raw;")
        return lines

    def local_const(self, d: A.Decl) -> bool:
        return False  # GLSL 3.30 requires constant initialisers for const locals

    def light_loop(self, p: Printer, s: A.LightLoop, indent: str) -> list[str]:
        """URP's LIGHT_LOOP_BEGIN spelled out: under Forward+ (Core.hlsl's USE_FORWARD_PLUS /
        USE_CLUSTER_LIGHT_LOOP) a walk of the cluster of the pixel, whose local light indices
        follow the directional lights, skipping Subtractive-baked lights as
        FORWARD_PLUS_SUBTRACTIVE_LIGHT_CHECK does; otherwise the per-object loop over count."""
        inner = indent + "    "
        body = p.stmts(s.body, inner + "    ")
        return [
            "#if defined(_FORWARD_PLUS) || defined(_CLUSTER_LIGHT_LOOP)",
            indent + "{",
            f"{inner}uint lightIndex;",
            f"{inner}ClusterIterator _urp_internal_clusterIterator = "
            "ClusterInit(inputData.normalizedScreenSpaceUV, inputData.positionWS, 0);",
            f"{inner}while (ClusterNext(_urp_internal_clusterIterator, lightIndex))",
            inner + "{",
            f"{inner}    lightIndex += URP_FP_DIRECTIONAL_LIGHTS_COUNT;",
            "#if defined(LIGHTMAP_ON) && defined(LIGHTMAP_SHADOW_MIXING)",
            f"{inner}    if (_AdditionalLightsColor[lightIndex].a > 0.0) continue;",
            "#endif",
            *body, inner + "}", indent + "}",
            "#else",
            f"{indent}for (uint lightIndex = 0u; lightIndex < {p.expr(s.count)}; ++lightIndex)",
            indent + "{", *p.stmts(s.body, inner), indent + "}",
            "#endif",
        ]


_ = ATOM_PREC
