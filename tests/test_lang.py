"""The shading subset: parsing, printing in both dialects, and that GLSL computes what HLSL would
(the typing rules: tests/test_checker.py)."""

from __future__ import annotations

import numpy as np
from golden import assert_golden
from test_urp_shader_declarations import LIT_GRAPH

from customlit.emit.glsl import GLSL
from customlit.emit.hlsl import HLSL
from customlit.emit.printer import Printer
from customlit.lang.checker import Checker
from customlit.lang.parser import parse_module


def check(src: str):
    m = parse_module(src, "t.hlsl")
    Checker().add_module(m)
    return m


def glsl(src: str) -> str:
    m = check(src)
    p = Printer(GLSL())
    body = p.items(m.items)
    return "\n".join(p.helper_text() + body)


def hlsl(src: str) -> str:
    return "\n".join(Printer(HLSL()).items(check(src).items))


def test_implicit_conversions_become_explicit_in_glsl():
    """GLSL prints each conversion HLSL makes silently (the truncation to vec3, int to float, the
    literal 1 as 1.0); a float beside a vector needs no splat in GLSL (one OpVectorTimesScalar, not
    a construct); HLSL prints the truncation as a swizzle, with no warning."""
    src = "float3 f(float4 a, int i) { float3 b = a; float s = i; return b * s + 1; }"
    assert_golden("lang/implicit_conversions.glsl", glsl(src))
    assert_golden("lang/implicit_conversions.hlsl", hlsl(src))


def test_dialect_table_names():
    """HLSL's names printed as GLSL's (lerp -> mix, frac -> fract, rsqrt -> inversesqrt, atan2 ->
    atan) or as a helper where GLSL's builtin differs (saturate, fmod), each helper emitted only
    when used."""
    out = glsl("float4 f(float4 a, float4 b) { return lerp(a, b, 0.5) + frac(a) + rsqrt(b) + saturate(a)"
               " + atan2(a, b) + fmod(a, b); }")
    assert_golden("lang/dialect_names.glsl", out)


def test_preprocessor_blocks_print_in_both_languages():
    src = ("float f(float x) {\n#if defined(A) && !defined(B)\n x *= 2;\n#elif defined(C)\n x = 3;\n#else\n x = 4;\n"
           "#endif\n return x; }")
    assert_golden("lang/preprocessor_blocks.glsl", glsl(src))
    assert_golden("lang/preprocessor_blocks.hlsl", hlsl(src))


# Semantics executed on the GPU: GLSL output must compute HLSL's results (matrix layout,
# fmod sign, NaN-safe saturate), checked against numpy doing what HLSL defines.
KERNEL = """
float4 run(float4 a, float4 b)
{
    float3x3 m = float3x3(a.xyz, b.xyz, float3(1.0, 2.0, 3.0));
    float3 v = mul(m, float3(1.0, -1.0, 0.5));
    float3 w = mul(float3(0.25, 0.5, 2.0), m);
    float r = m[1].z + m[2][0];
    float fm = fmod(-a.x * 7.0, 2.0);
    float s = saturate(a.w / 0.0 - a.w / 0.0);
    return float4(v.x + w.y * 10.0, v.z - w.x, r + fm, s);
}
"""


def _run_on_gpu(a: np.ndarray, b: np.ndarray, kernel: str = KERNEL) -> np.ndarray:
    from customlit.render.context import gl_context

    ctx = gl_context()
    body = glsl(kernel)
    vs = "#version 330 core\nin vec2 p; void main() { gl_Position = vec4(p, 0.0, 1.0); }"
    fs = ("#version 330 core\nuniform vec4 ua; uniform vec4 ub; out vec4 o;\n" + body +
          "\nvoid main() { o = run(ua, ub); }")
    prog = ctx.program(vertex_shader=vs, fragment_shader=fs)
    prog["ua"].value = tuple(map(float, a))
    prog["ub"].value = tuple(map(float, b))
    fbo = ctx.framebuffer(color_attachments=[ctx.texture((1, 1), 4, dtype="f4")])
    fbo.use()
    ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE | ctx.BLEND)
    vbo = ctx.buffer(np.array([-1, -1, 3, -1, -1, 3], dtype="f4").tobytes())
    ctx.vertex_array(prog, [(vbo, "2f", "p")]).render()
    return np.frombuffer(fbo.color_attachments[0].read(), dtype="f4")


def test_glsl_matches_hlsl_semantics_on_the_gpu():
    a = np.array([0.3, -0.7, 1.5, 1.0], dtype=np.float32)
    b = np.array([2.0, 0.5, -1.25, 0.0], dtype=np.float32)
    m = np.stack([a[:3], b[:3], np.array([1.0, 2.0, 3.0])])  # HLSL: constructor lists rows
    v = m @ np.array([1.0, -1.0, 0.5])                         # mul(M, v): column vector
    w = np.array([0.25, 0.5, 2.0]) @ m                         # mul(v, M): row vector
    r = m[1, 2] + m[2, 0]                                      # m[i] is row i
    fm = np.fmod(-a[0] * 7.0, 2.0)                             # HLSL fmod keeps the sign of x
    want = np.array([v[0] + w[1] * 10.0, v[2] - w[0], r + fm, 0.0])  # saturate(NaN) = 0
    got = _run_on_gpu(a, b)
    np.testing.assert_allclose(got, want, rtol=1e-5, atol=1e-5)


MATMUL_KERNEL = """
float4 run(float4 a, float4 b)
{
    float2x3 m = float2x3(a.xyz, b.xyz);
    float3x2 n = float3x2(a.w, 2.0, -1.0, b.w, 0.5, 3.0);
    float2x2 mn = mul(m, n);
    float3x3 nm = mul(n, m);
    return float4(mn[0][1], mn[1][0], nm[2][1], nm[0][2]);
}
"""


def test_glsl_matrix_products_match_hlsl_on_the_gpu():
    """mul of two (non-square) matrices prints as the transposed product SPIR-V computes."""
    a = np.array([0.3, -0.7, 1.5, 1.25], dtype=np.float32)
    b = np.array([2.0, 0.5, -1.25, -2.0], dtype=np.float32)
    m = np.stack([a[:3], b[:3]])
    n = np.array([[a[3], 2.0], [-1.0, b[3]], [0.5, 3.0]])
    mn, nm = m @ n, n @ m
    got = _run_on_gpu(a, b, MATMUL_KERNEL)
    np.testing.assert_allclose(got, [mn[0, 1], mn[1, 0], nm[2, 1], nm[0, 2]], rtol=1e-5, atol=1e-5)


def test_scalar_swizzle_compiles_in_glsl_too(run_cli, write):
    """HLSL's 'x.xxx' (a scalar splat) has no GLSL 330 spelling: the GLSL table prints vec3(x)."""
    g = write("swz.yaml", LIT_GRAPH.format(shader="CustomLit/Swizzle").replace(
        "BaseColor: _BaseColor.rgb", 'BaseColor: "frac(uv0.x * 3.0).xxx * _BaseColor.r.x"'))
    code, out, err = run_cli("check", g, "--variants", "default", "--language", "glsl")
    assert code == 0, out + err
