"""The type checker (``lang/checker.py``), rule by rule: every diagnostic it can give, with its
position and its words, and the forms it accepts (implicit conversions, swizzles, intrinsic
overloads, returns on every path, out/inout parameters, loops).

Each error case is a small HLSL module checked as ``t.hlsl``; the expected text is the whole
positioned line a user reads (``file:line:col: error: message (hint)``). Two diagnostics have no
case: ``return outside a function`` and ``'NAME' is a type`` guard states the grammar cannot
produce (both ``# pragma: no cover`` in the checker).
"""

from __future__ import annotations

import pytest
from cli_errors import HEAD, fails_cleanly

from customlit.errors import CustomLitError
from customlit.lang import ast as A
from customlit.lang import checker as checker_module
from customlit.lang.checker import Checker, Symbol
from customlit.lang.parser import file_origin, parse_body, parse_expression, parse_module
from customlit.lang.tree import find_all
from customlit.lang.types import FLOAT, parse_type_name


def check(src: str) -> A.Module:
    m = parse_module(src, "t.hlsl")
    Checker().add_module(m)
    return m


def error_of(src: str) -> str:
    with pytest.raises(CustomLitError) as e:
        check(src)
    return e.value.format_one()


def typed(expr: str, **locals_: str) -> str:
    """The type the checker gives ``expr`` in a scope of locals of the named types."""
    checker = Checker()
    checker.scopes = [{n: Symbol(parse_type_name(t), A.NameKind.LOCAL) for n, t in locals_.items()}]
    return str(checker.expr(parse_expression(expr, file_origin("t.hlsl"))).ty)


RECURSION = "a GPU has no call stack, so shaders cannot recurse: write it as a loop with a constant bound"

#: (source, the positioned error), one per rule; grouped as the checker's sections are.
ERRORS = {
    # ---- Declarations -------------------------------------------------------------------
    "unknown_type": ("struct S {\n    Foo a;\n};",
                     "t.hlsl:2:9: error: unknown type 'Foo'"),
    "unknown_type_did_you_mean": ("struct Light { float3 c; };\nfloat f(Ligth l) { return 1.0; }",
                                  "t.hlsl:2:15: error: unknown type 'Ligth' (did you mean 'Light'?)"),
    "struct_has_no_member": ("struct S { float alpha; };\nfloat f(S s) {\n    return s.alhpa;\n}",
                             "t.hlsl:3:14: error: struct 'S' has no member 'alhpa' (did you mean 'alpha'?)"),
    "struct_defined_twice": ("struct S { float a; };\nstruct S { float b; };",
                             "t.hlsl:2:1: error: struct 'S' is defined twice"),
    "global_declared_twice": ("static const float K = 1.0;\nstatic const float K = 2.0;",
                              "t.hlsl:2:20: error: 'K' is declared twice"),
    "intrinsic_redefined": ("float saturate(float x) { return x; }",
                            "t.hlsl:1:7: error: 'saturate' is an intrinsic and cannot be redefined"),
    "declared_again_with_another_return_type": (
        "float g(float x);\nint g(float x) { return 1; }",
        "t.hlsl:2:5: error: 'g' is declared again with return type int (first float at t.hlsl:1:7)"),
    "function_defined_twice": ("float g(float x) { return x; }\nfloat g(float x) { return x; }",
                               "t.hlsl:2:7: error: function 'float g(float x)' is defined twice (first at t.hlsl:1:7)"),
    "parameter_declared_twice": ("float f(float a,\n        float a) { return a; }",
                                 "t.hlsl:2:15: error: parameter 'a' is declared twice"),
    "a_path_without_return": ("float f(float x) {\n    if (x > 0.0) { return 1.0; }\n}",
                              "t.hlsl:1:7: error: function 'f' must return a float on every path "
                              "(add a return statement at the end)"),
    "declared_twice_in_one_scope": ("float f() {\n    float a = 1.0;\n    float a = 2.0;\n    return a;\n}",
                                    "t.hlsl:3:5: error: 'a' is already declared in this scope"),
    "local_texture": ("float f() {\n    Texture2D t;\n    return 1.0;\n}",
                      "t.hlsl:2:5: error: textures and samplers can only be declared at the top level"),
    "const_without_value": ("float f() {\n    const float a;\n    return 1.0;\n}",
                            "t.hlsl:2:5: error: const 'a' needs an initial value"),
    # ---- Statements ---------------------------------------------------------------------
    "expression_without_effect": ("float f(float x) {\n    x + 1.0;\n    return x;\n}",
                                  "t.hlsl:2:5: error: this expression has no effect (assign it or remove it)"),
    "return_without_value": ("float f() {\n    return;\n}", "t.hlsl:2:5: error: return needs a float value"),
    "void_returns_a_value": ("void f() {\n    return 1.0;\n}",
                             "t.hlsl:2:5: error: a void function cannot return a value"),
    "break_outside_loop": ("void f() {\n    break;\n}", "t.hlsl:2:5: error: 'break' outside a loop"),
    "continue_outside_loop": ("void f() {\n    continue;\n}", "t.hlsl:2:5: error: 'continue' outside a loop"),
    "light_loop_without_input_data": (
        "struct InputData { float3 positionWS; };\nfloat f() {\n    InputData d;\n    LIGHT_LOOP_BEGIN(2u)\n"
        "    LIGHT_LOOP_END\n    return 1.0;\n}",
        "t.hlsl:4:5: error: LIGHT_LOOP_BEGIN needs a local 'InputData inputData' in scope "
        "(URP's Forward+ macro reads inputData.normalizedScreenSpaceUV and inputData.positionWS)"),
    "loop_without_constant_bound": (
        "float f(float x) {\n    for (int i = 0; i < x; i++) {}\n    return x;\n}",
        "t.hlsl:2:5: error: a for loop needs a constant bound: 'for (int i = A; i < B; i++)' with A and B "
        "constants (the shading subset unrolls or bounds every loop at compile time)"),
    "assign_to_a_repeated_swizzle": (
        "float2 f(float2 v) {\n    v.xx = float2(1.0, 2.0);\n    return v;\n}",
        "t.hlsl:2:5: error: the left side of an assignment must be a variable, member or component"),
    "assign_to_a_constant": ("static const float K = 1.0;\nfloat f() {\n    K = 2.0;\n    return K;\n}",
                             "t.hlsl:3:5: error: cannot assign to constant 'K'"),
    "assign_to_a_uniform": ("uniform float _Gain;\nfloat f() {\n    _Gain = 2.0;\n    return _Gain;\n}",
                            "t.hlsl:3:5: error: cannot assign to uniform '_Gain'"),
    "assign_to_the_light_index": (
        "struct InputData { float3 positionWS; };\nvoid f() {\n    InputData inputData;\n"
        "    LIGHT_LOOP_BEGIN(2u)\n        lightIndex = 0u;\n    LIGHT_LOOP_END\n}",
        "t.hlsl:5:9: error: cannot assign to loopvar 'lightIndex'"),
    "increment_a_struct": ("struct S { float a; };\nfloat f(S s) {\n    s++;\n    return s.a;\n}",
                           "t.hlsl:3:5: error: '++' needs a numeric variable, not S"),
    "matrix_times_assign": ("float2x2 f(float2x2 m) {\n    m *= m;\n    return m;\n}",
                            "t.hlsl:2:5: error: '*=' on matrices is component-wise in HLSL; write mul() for a product"),
    "vector_condition": ("float f(float3 v) {\n    if (v) { return 1.0; }\n    return 0.0;\n}",
                         "t.hlsl:2:9: error: a condition must be a scalar, not float3 (use any()/all() for vectors)"),
    # ---- Conversions --------------------------------------------------------------------
    "vector_to_matrix": ("float f(float3 v) {\n    float4x4 m = v;\n    return 1.0;\n}",
                         "t.hlsl:2:18: error: type mismatch: initialiser of 'm' is float3, expected float4x4 "
                         "(a float3 cannot become a matrix; build one with float4x4(...) or use mul())"),
    "vector_widened": ("float4 f(float3 v) {\n    return v;\n}",
                       "t.hlsl:2:12: error: type mismatch: return value is float3, expected float4 "
                       "(widen it explicitly, e.g. float4(value, 0))"),
    "struct_to_float": ("struct S { float a; };\nfloat f(S s) {\n    float x = s;\n    return x;\n}",
                        "t.hlsl:3:15: error: type mismatch: initialiser of 'x' is S, expected float "
                        "(structs convert to nothing else)"),
    "texture_to_float": ("TEXTURE2D(_T);\nfloat f() {\n    float x = _T;\n    return x;\n}",
                         "t.hlsl:3:15: error: type mismatch: initialiser of 'x' is Texture2D, expected float "
                         "(textures and samplers can only be passed to the SAMPLE_* functions)"),
    "cast_vector_to_matrix": ("float f(float3 v) {\n    float4x4 m = (float4x4)v;\n    return 1.0;\n}",
                              "t.hlsl:2:18: error: cannot cast float3 to float4x4 "
                              "(a float3 cannot become a matrix; build one with float4x4(...) or use mul())"),
    # ---- Names --------------------------------------------------------------------------
    "function_used_as_a_value": ("float f(float x) {\n    return saturate;\n}",
                                 "t.hlsl:2:12: error: 'saturate' is a function; call it with ()"),
    "undefined_name_did_you_mean": ("float f(float value) {\n    return valeu;\n}",
                                    "t.hlsl:2:12: error: undefined name 'valeu' (did you mean 'value'?)"),
    "undefined_legacy_name": ("float f(float x) {\n    return discard;\n}",
                              "t.hlsl:2:12: error: undefined name 'discard' "
                              "(outside the shading subset: write clip(-1.0))"),
    # ---- Operators ----------------------------------------------------------------------
    "not_of_a_struct": ("struct S { float a; };\nbool f(S s) {\n    return !s;\n}",
                        "t.hlsl:3:12: error: '!' needs a bool, not S"),
    "complement_of_a_float": ("float f(float x) {\n    return ~x;\n}",
                              "t.hlsl:2:12: error: '~' needs an int or uint, not float"),
    "negated_struct": ("struct S { float a; };\nfloat f(S s) {\n    S t = -s;\n    return t.a;\n}",
                       "t.hlsl:3:11: error: '-' needs a number, not S"),
    "vector_times_matrix_operator": ("float3 f(float3 v, float3x3 m) {\n    return v * m;\n}",
                                     "t.hlsl:2:14: error: '*' cannot combine float3 and float3x3 "
                                     "(use mul() for matrix-vector products)"),
    "struct_operand": ("struct S { float a; };\nfloat f(S s) {\n    return s + 1.0;\n}",
                       "t.hlsl:3:12: error: '+' cannot take a S"),
    "logical_and_of_vectors": ("bool f(float3 v) {\n    return v && v;\n}",
                               "t.hlsl:2:12: error: '&&' needs scalar operands (got float3 and float3) "
                               "(use and()/or() style component logic via any()/all())"),
    "modulo_of_floats": ("float f(float x) {\n    return x % 2.0;\n}",
                         "t.hlsl:2:14: error: '%' on floats differs between HLSL and GLSL (use fmod(a, b))"),
    "bitwise_and_of_floats": ("float f(float x) {\n    return x & 1.0;\n}",
                              "t.hlsl:2:14: error: '&' needs int or uint operands, not float"),
    "ternary_over_textures": ("TEXTURE2D(_T);\nfloat f(float x) {\n    return (x > 0.0 ? _T : _T).x;\n}",
                              "t.hlsl:3:23: error: '?:' chooses between values, not a Texture2D "
                              "(choose between the sampled values: SAMPLE_TEXTURE2D(...) in each branch)"),
    "ternary_of_a_struct_and_a_float": (
        "struct S { float a; };\nfloat f(S s, float x) {\n    return (x > 0.0 ? s : x).a;\n}",
        "t.hlsl:3:13: error: both sides of '?:' must have one type (got S and float)"),
    "constructor_without_arguments": ("float3 f() {\n    return float3();\n}",
                                      "t.hlsl:2:12: error: float3() needs arguments"),
    "constructor_of_a_matrix": ("float4 f(float2x2 m) {\n    return float4(m);\n}",
                                "t.hlsl:2:19: error: float4(...) cannot take a float2x2"),
    "constructor_component_count": ("float3 f(float x) {\n    return float3(x, x);\n}",
                                    "t.hlsl:2:12: error: float3(...) needs 3 components, got 2"),
    # ---- Members and indices ------------------------------------------------------------
    "swizzle_past_the_vector": ("float f(float2 v) {\n    return v.z;\n}",
                                "t.hlsl:2:14: error: swizzle '.z' reads component 'z' of a float2 (a float2 has xy)"),
    "swizzle_mixing_sets": ("float2 f(float2 v) {\n    return v.xg;\n}",
                            "t.hlsl:2:14: error: '.xg' is not a valid swizzle of a float2 "
                            "(use up to four of x, y, z, w (or r, g, b, a))"),
    "member_of_a_matrix": ("float f(float2x2 m) {\n    return m.x;\n}",
                           "t.hlsl:2:14: error: a float2x2 has no members"),
    "float_index": ("float f(float3 v) {\n    return v[0.5];\n}",
                    "t.hlsl:2:14: error: an index must be an int or uint, not float"),
    "indexed_scalar": ("float f(float x) {\n    return x[0];\n}", "t.hlsl:2:12: error: a float cannot be indexed"),
    # ---- Calls --------------------------------------------------------------------------
    "unknown_function_did_you_mean": ("float f(float x) {\n    return satruate(x);\n}",
                                      "t.hlsl:2:12: error: unknown function 'satruate' (did you mean 'saturate'?)"),
    "unknown_legacy_function": ("float f(float x) {\n    return fract(x);\n}",
                                "t.hlsl:2:12: error: unknown function 'fract' (HLSL spells it frac(x))"),
    "no_overload_fits": (
        "struct S { float a; };\nfloat g(float2 a) { return a.x; }\nfloat g(float3 a) { return a.x; }\n"
        "float f(S s) {\n    return g(s);\n}",
        "t.hlsl:5:12: error: no overload of 'g' takes (S) (candidates: float g(float2 a); float g(float3 a))"),
    "out_argument_of_another_type": ("void g(out float a) { a = 1.0; }\nvoid f() {\n    int i;\n    g(i);\n}",
                                     "t.hlsl:4:5: error: no overload of 'g' takes (int) "
                                     "(candidates: void g(out float a))"),
    "ambiguous_overload": (
        "float g(float2 a, float b) { return a.x; }\nfloat g(float a, float2 b) { return a; }\n"
        "float f() {\n    return g(1.0, 1.0);\n}",
        "t.hlsl:4:12: error: call to 'g' is ambiguous for (float, float)"),
    "out_argument_not_a_variable": ("void g(out float a) { a = 1.0; }\nfloat f(float x) {\n    g(x + 1.0);\n"
                                    "    return x;\n}",
                                    "t.hlsl:3:9: error: argument 'a' of 'g' is out and needs a variable"),
    "mul_arity": ("float3 f(float3x3 m) {\n    return mul(m);\n}", "t.hlsl:2:12: error: mul takes 2 arguments, got 1"),
    "mul_matrix_vector_size": ("float2 f(float2x3 m, float2 v) {\n    return mul(m, v);\n}",
                               "t.hlsl:2:12: error: mul(float2x3, float2): the vector must have 3 components"),
    "mul_vector_matrix_size": ("float2 f(float3 v, float2x2 m) {\n    return mul(v, m);\n}",
                               "t.hlsl:2:12: error: mul(float3, float2x2): the vector must have 2 components"),
    "mul_inner_dimensions": ("float2x3 f(float2x3 a) {\n    return mul(a, a);\n}",
                             "t.hlsl:2:12: error: mul(float2x3, float2x3): inner dimensions differ"),
    "mul_without_a_matrix": ("float3 f(float3 v) {\n    return mul(v, v);\n}",
                             "t.hlsl:2:12: error: mul needs a matrix operand (got float3 and float3) "
                             "(use '*' for scalars and vectors)"),
    "intrinsic_arity": ("float f(float x) {\n    return saturate(x, x);\n}",
                        "t.hlsl:2:12: error: saturate takes 1 argument, got 2"),
    "intrinsic_of_a_matrix": ("float2x2 f(float2x2 m) {\n    return saturate(m);\n}",
                              "t.hlsl:2:12: error: 'saturate' takes scalars or vectors, not float2x2"),
    "intrinsic_needs_a_number": ("struct S { float a; };\nbool f(S s) {\n    return any(s);\n}",
                                 "t.hlsl:3:12: error: 'any' takes a number, not S"),
    "intrinsic_needs_a_matrix": ("float3 f(float3 v) {\n    return transpose(v);\n}",
                                 "t.hlsl:2:12: error: 'transpose' takes a matrix, not float3"),
    "intrinsic_needs_a_texture": ("SAMPLER(s_T);\nfloat4 f(float x, float2 uv) {\n"
                                  "    return SAMPLE_TEXTURE2D(x, s_T, uv);\n}",
                                  "t.hlsl:3:12: error: argument of 'SAMPLE_TEXTURE2D' must be a Texture2D, not float"),
    "recursion": ("float f(float x) {\n    return f(x);\n}",
                  f"t.hlsl:2:12: error: function 'f' calls itself ({RECURSION})"),
    "recursion_through_another_function": (
        "float h(float x);\nfloat g(float x) {\n    return h(x);\n}\nfloat h(float x) {\n    return g(x);\n}",
        f"t.hlsl:6:12: error: function 'h' calls itself through g ({RECURSION})"),
}


@pytest.mark.parametrize("src,expected", list(ERRORS.values()), ids=list(ERRORS))
def test_each_rule_gives_its_positioned_error(src: str, expected: str) -> None:
    assert error_of(src) == expected


def test_an_intrinsic_with_several_forms_lists_why_each_failed(monkeypatch) -> None:
    """No shipped intrinsic has two forms today; the rule for one that does names every form's failure."""
    monkeypatch.setitem(checker_module.INTRINSICS, "cl_pick", [("G", ("G",)), ("float4", ("Texture2D", "float2"))])
    assert error_of("float2x2 f(float2x2 m) {\n    return cl_pick(m);\n}") == (
        "t.hlsl:2:12: error: no form of 'cl_pick' fits these arguments "
        "('cl_pick' takes scalars or vectors, not float2x2; cl_pick takes 2 arguments, got 1)")


def test_an_external_name_is_read_only() -> None:
    """Names the environment supplies (a CustomFunction's inputs) are checked as read-only."""
    m = parse_module("float f() {\n    X = 2.0;\n    return X;\n}", "t.hlsl")
    with pytest.raises(CustomLitError) as e:
        Checker().check_function(m.items[0], externals={"X": FLOAT})
    assert e.value.format_one() == "t.hlsl:2:5: error: cannot assign to external 'X'"


def test_a_body_must_return_on_every_path() -> None:
    """``check_body``: statements checked as a function returning ``ret``."""
    stmts = parse_body("float a = 1.0;\nif (a > 0.0) { return a; }", file_origin("t.hlsl"))
    with pytest.raises(CustomLitError) as e:
        Checker().check_body(stmts, FLOAT, {}, stmts[0].pos)
    assert e.value.format_one() == "t.hlsl:1:1: error: the body must return a float on every path " \
        "(end it with 'return ...;')"
    Checker().check_body(parse_body("return 1.0;", file_origin("t.hlsl")), FLOAT, {}, None)


def test_errors_have_positions():
    with pytest.raises(CustomLitError) as e:
        check("float f(float3 v) {\n  float4x4 m = v;\n  return 1; }")
    assert (e.value.pos.line, e.value.pos.col) == (2, 16)
    assert "float3, expected float4x4" in e.value.message
    with pytest.raises(CustomLitError, match="constant bound"):
        check("float f(float x) { for (int i = 0; i < x; i++) {} return x; }")
    with pytest.raises(CustomLitError, match="'%' on floats"):
        check("float f(float x) { return x % 2.0; }")
    with pytest.raises(CustomLitError, match="LIGHT_LOOP_BEGIN needs a local 'InputData inputData'"):
        check("struct InputData { float3 positionWS; };\n"
              "float f() { InputData d; LIGHT_LOOP_BEGIN(2u) LIGHT_LOOP_END return 1; }")


# ---- Accepted forms -------------------------------------------------------------------------

#: (expression, its locals, the type HLSL gives it).
TYPES = [
    # swizzles: either set, any order, a scalar splat
    ("v.xy", {"v": "float4"}, "float2"),
    ("v.bgra", {"v": "float4"}, "float4"),
    ("x.xxx", {"x": "float"}, "float3"),
    # operators: promotion, truncation to the narrower vector, comparisons, bool arithmetic
    ("i + x", {"i": "int", "x": "float"}, "float"),
    ("i + u", {"i": "int", "u": "uint"}, "uint"),
    ("h * h", {"h": "half"}, "half"),
    ("h * x", {"h": "half", "x": "float"}, "float"),
    ("a + w", {"a": "float4", "w": "float3"}, "float3"),
    ("v < w", {"v": "float3", "w": "float3"}, "bool3"),
    ("b + b", {"b": "bool"}, "int"),
    ("-b", {"b": "bool"}, "int"),
    ("!v", {"v": "float3"}, "bool3"),
    ("i << 2", {"i": "int"}, "int"),
    ("x > 0.0 ? v : x", {"x": "float", "v": "float3"}, "float3"),
    # indices: a matrix's row, a vector's component
    ("m[1]", {"m": "float2x3"}, "float3"),
    ("v[2]", {"v": "float3"}, "float"),
    # constructors and casts
    ("float2x2(1, 0, 0, 1)", {}, "float2x2"),
    ("float4(v, 1.0)", {"v": "float3"}, "float4"),
    ("float3(x)", {"x": "float"}, "float3"),
    ("(int)x", {"x": "float"}, "int"),
    # intrinsic overloads: numeric keeps int/uint, float-like splats, half stays half alone
    ("abs(i)", {"i": "int"}, "int"),
    ("abs(b)", {"b": "bool2"}, "int2"),
    ("min(i, u)", {"i": "int", "u": "uint"}, "uint"),
    ("max(x, v)", {"x": "float", "v": "float3"}, "float3"),
    ("saturate(h)", {"h": "half"}, "half"),
    ("pow(h, x)", {"h": "half", "x": "float"}, "float"),
    ("dot(v, w)", {"v": "float3", "w": "float2"}, "float"),
    ("isnan(v)", {"v": "float3"}, "bool3"),
    ("any(v)", {"v": "float3"}, "bool"),
    ("clip(x)", {"x": "float"}, "void"),
    ("transpose(m)", {"m": "float2x3"}, "float3x2"),
    ("SAMPLE_TEXTURE2D(t, s, uv)", {"t": "Texture2D", "s": "SamplerState", "uv": "float2"}, "float4"),
    # mul: column vector, row vector, product
    ("mul(m, v)", {"m": "float2x3", "v": "float3"}, "float2"),
    ("mul(w, m)", {"w": "float2", "m": "float2x3"}, "float3"),
    ("mul(m, n)", {"m": "float2x3", "n": "float3x2"}, "float2x2"),
]


@pytest.mark.parametrize("expr,locals_,ty", TYPES, ids=[t[0] for t in TYPES])
def test_expression_types_follow_hlsl(expr: str, locals_: dict, ty: str) -> None:
    assert typed(expr, **locals_) == ty


#: (declaration, the implicit conversions the checker records as casts: (from, to)).
CONVERSIONS = [
    ("float s = i;", [("int", "float")]),
    ("float3 t = a;", [("float4", "float3")]),
    ("float3 t = x;", [("float", "float3")]),
    ("int k = x;", [("float", "int")]),
    ("float s = 1;", []),  # a literal takes the wanted type: it prints 1.0, no cast
    ("float3 t = 1;", [("float", "float3")]),  # the literal retyped, then splat
    ("bool c = x;", [("float", "bool")]),
]


@pytest.mark.parametrize("decl,casts", CONVERSIONS, ids=[c[0] for c in CONVERSIONS])
def test_implicit_conversions_are_recorded_as_casts(decl: str, casts: list) -> None:
    m = check(f"void f(float4 a, int i, float x) {{ {decl} }}")
    got = [(str(c.operand.ty), str(c.ty)) for c in find_all(m.items[0].body, A.Cast)]
    assert all(c.implicit for c in find_all(m.items[0].body, A.Cast))
    assert got == casts


def test_a_negative_literal_condition_is_a_bool_literal() -> None:
    """``if (-2.0)`` is as true as ``if (2.0)``: the literal becomes ``true``, never ``-true``."""
    m = check("float f() { if (-2.0) { return 1.0; } return 0.0; }")
    cond = m.items[0].body.stmts[0].cond
    assert isinstance(cond, A.BoolLit) and cond.value is True


#: Functions the checker accepts: returns on every path, out/inout parameters, loops, scopes.
ACCEPTED = {
    "if_else_both_return": "float f(float x) { if (x > 0.0) return 1.0; else return 0.0; }",
    "return_in_a_block": "float f(float x) { { return x; } }",
    "return_after_an_if": "float f(float x) { if (x > 0.0) { return 1.0; } return 0.0; }",
    "return_in_every_preprocessor_branch": "float f() {\n#if defined(A)\n return 1.0;\n#else\n return 0.0;\n#endif\n}",
    "void_without_return": "void f(float x) { x = 1.0; }",
    "inout_parameter": "void g(inout float a) { a += 1.0; }\nfloat f() { float x = 1.0; g(x); return x; }",
    "out_into_a_component": "void g(out float a) { a = 1.0; }\nfloat f() { float2 v = 0; g(v.y); return v.y; }",
    "out_into_a_member": "struct S { float a; };\nvoid g(out float a) { a = 1.0; }\n"
                         "float f() { S s; g(s.a); return s.a; }",
    "out_half_from_a_float": "void g(out half a) { a = 1.0; }\nfloat f() { float x; g(x); return x; }",
    "overload_by_argument_type": "float g(float a) { return a; }\nfloat g(float3 a) { return a.x; }\n"
                                 "float f(float3 v) { return g(v) + g(v.x); }",
    "prototype_then_definition": "float g(float x);\nfloat f(float x) { return g(x); }\nfloat g(float x) { return x; }",
    "for_less_than": "float f() { float s = 0.0; for (int i = 0; i < 4; i++) { s += 1.0; } return s; }",
    "for_at_most": "float f() { float s = 0.0; for (int i = 0; i <= 3; i++) { s += 1.0; } return s; }",
    "for_counting_down": "float f() { float s = 0.0; for (int i = 3; i > 0; i--) { s += 1.0; } return s; }",
    "for_to_a_constant": "static const int N = 4;\nfloat f() { float s = 0.0; for (int i = 0; i < N; i++) "
                         "{ s += 1.0; } return s; }",
    "for_to_a_capped_uniform": "uniform int _Count;\nfloat f() { float s = 0.0; for (int i = 0; i < min(_Count, 8); "
                               "i++) { s += 1.0; } return s; }",
    "break_and_continue_in_a_loop": "float f() { float s = 0.0; for (int i = 0; i < 4; i++) { if (s > 2.0) break; "
                                    "if (s > 1.0) continue; s += 1.0; } return s; }",
    "light_loop_with_input_data": "struct InputData { float3 positionWS; };\nfloat f() { InputData inputData; "
                                  "float s = 0.0; LIGHT_LOOP_BEGIN(2u) s += (float)lightIndex; LIGHT_LOOP_END "
                                  "return s; }",
    "shadowing_in_an_inner_scope": "float f() { float a = 1.0; { float a = 2.0; } return a; }",
    "names_declared_in_a_preprocessor_branch": "float f() {\n#if defined(A)\n float a = 1.0;\n#else\n float a = 2.0;\n"
                                              "#endif\n return a; }",
}


@pytest.mark.parametrize("src", list(ACCEPTED.values()), ids=list(ACCEPTED))
def test_accepted_forms_check(src: str) -> None:
    check(src)


# ---- Found by the fuzzer (tests/test_fuzz.py) ---------------------------------------------


def test_fuzz_finding_ternary_over_a_texture_is_a_positioned_error(run_cli, write, tmp_path):
    """``(0 ? _Tex : _BaseColor)`` crashed in type promotion (KeyError 'Texture2D')."""
    path = write("g.yaml", HEAD + "properties:\n  _Tex: {type: texture2d}\n  _C: {type: color}\n"
                 'inputs:\n  BaseColor: "(0 ? _Tex : _C).rgb"\n')
    code, _, err = run_cli("build", path, "--out", tmp_path / "out")
    fails_cleanly(code, err, f"{path}:8:20:", "'?:' chooses between values, not a Texture2D")


def test_fuzz_finding_negative_literal_as_a_condition_compiles():
    """``if (-5.4e16)`` printed ``-true``, which neither glslang front end accepts."""
    from customlit.check import check_graph
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph_text

    text = HEAD + ("nodes:\n  cf:\n    type: CustomFunction\n    inputs: {X: 1.0}\n    outputs: {Out: float}\n"
                   "    body: |\n      float a = X;\n      if (-5.4e16) { a = 0.0; }\n      Out = a;\n"
                   "inputs:\n  Smoothness: cf\n")
    n, failures = check_graph(compile_graph(load_graph_text(text, "neg.yaml")), "default")
    assert n > 0 and not failures, [f.message for f in failures]

