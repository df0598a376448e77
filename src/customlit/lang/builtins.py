"""Intrinsic functions of the subset, declared as data.

A signature is ``(return, (param, ...))`` over a few type variables, the way HLSL's
intrinsic tables describe them:

* ``G``  float-like scalar or vector; every ``G`` in a call takes one shape (scalars splat);
* ``N``  numeric scalar or vector (keeps int/uint, as ``abs``/``min``/``max`` do);
* ``B``  bool of the shape of ``G``;
* ``S``  float scalar;
* anything else is a concrete type name (``float3``, ``Texture2D``...).

``mul`` is resolved by hand in the checker, since its shape rule is matrix algebra.
"""

from __future__ import annotations

GEN = ("G", ("G",))

INTRINSICS: dict[str, list[tuple[str, tuple[str, ...]]]] = {
    # Component-wise float functions
    **{name: [GEN] for name in (
        "floor", "ceil", "round", "trunc", "frac", "sqrt", "rsqrt", "rcp", "exp", "exp2", "log", "log2",
        "sin", "cos", "tan", "asin", "acos", "atan", "sinh", "cosh", "tanh", "saturate", "degrees",
        "radians", "ddx", "ddy", "fwidth", "normalize",
    )},
    "abs": [("N", ("N",))],
    "sign": [("N", ("N",))],
    "min": [("N", ("N", "N"))],
    "max": [("N", ("N", "N"))],
    "clamp": [("N", ("N", "N", "N"))],
    "pow": [("G", ("G", "G"))],
    "fmod": [("G", ("G", "G"))],
    "atan2": [("G", ("G", "G"))],
    "step": [("G", ("G", "G"))],
    "lerp": [("G", ("G", "G", "G"))],
    "smoothstep": [("G", ("G", "G", "G"))],
    "mad": [("G", ("G", "G", "G"))],
    "dot": [("S", ("G", "G"))],
    "length": [("S", ("G",))],
    "distance": [("S", ("G", "G"))],
    "cross": [("float3", ("float3", "float3"))],
    "reflect": [("G", ("G", "G"))],
    "refract": [("G", ("G", "G", "S"))],
    "isnan": [("B", ("G",))],
    "isinf": [("B", ("G",))],
    "any": [("bool", ("A",))],
    # Discard the fragment when x < 0 (HLSL's clip).
    "clip": [("void", ("S",))],
    # max(x, 0) that maps NaN to 0 in both languages (GLSL's max leaves NaN undefined).
    "max0": [("G", ("G",))],
    "all": [("bool", ("A",))],
    "transpose": [("T", ("M",))],
    # Resource access (URP's macro names; the GLSL table maps them to texture()).
    "SAMPLE_TEXTURE2D": [("float4", ("Texture2D", "SamplerState", "float2"))],
    "SAMPLE_TEXTURE2D_LOD": [("float4", ("Texture2D", "SamplerState", "float2", "float"))],
    "SAMPLE_TEXTURE2D_SHADOW": [("float", ("Texture2DShadow", "SamplerComparisonState", "float3"))],
    "SAMPLE_TEXTURECUBE_LOD": [("float4", ("TextureCube", "SamplerState", "float3", "float"))],
    # The cube, array and volume forms core RP's API headers define (D3D11.hlsl and the others).
    "SAMPLE_TEXTURECUBE": [("float4", ("TextureCube", "SamplerState", "float3"))],
    "SAMPLE_TEXTURECUBE_BIAS": [("float4", ("TextureCube", "SamplerState", "float3", "float"))],
    "SAMPLE_TEXTURE2D_ARRAY": [("float4", ("Texture2DArray", "SamplerState", "float2", "float"))],
    "SAMPLE_TEXTURE2D_ARRAY_LOD": [("float4", ("Texture2DArray", "SamplerState", "float2", "float", "float"))],
    "SAMPLE_TEXTURE2D_ARRAY_BIAS": [("float4", ("Texture2DArray", "SamplerState", "float2", "float", "float"))],
    "SAMPLE_TEXTURE2D_ARRAY_GRAD": [("float4", ("Texture2DArray", "SamplerState", "float2", "float", "float2",
                                                "float2"))],
    "SAMPLE_TEXTURE3D": [("float4", ("Texture3D", "SamplerState", "float3"))],
    "SAMPLE_TEXTURE3D_LOD": [("float4", ("Texture3D", "SamplerState", "float3", "float"))],
    # URP's scene colour and depth (DeclareOpaqueTexture.hlsl, DeclareDepthTexture.hlsl) and core's
    # depth linearisation (Common.hlsl); compile/scene_textures.py says where they may be read.
    "SampleSceneColor": [("float3", ("float2",))],
    "SampleSceneDepth": [("float", ("float2",))],
    "Linear01Depth": [("float", ("float", "float4"))],
    "LinearEyeDepth": [("float", ("float", "float4"))],
    # Raw depth of a shadow map (no comparison): one function so a platform fallback is one change.
    "SAMPLE_SHADOW_DEPTH_RAW": [("float", ("Texture2DShadow", "SamplerState", "float2"))],
}

# Intrinsics whose result is exact for constant arguments and cheap to evaluate in Python:
# the folding pass uses them.
FOLDABLE = {"saturate", "abs", "min", "max", "clamp", "lerp", "sqrt", "rsqrt", "rcp", "floor", "ceil", "frac",
            "exp", "exp2", "log", "log2", "pow", "sin", "cos", "step", "smoothstep"}
