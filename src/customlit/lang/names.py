"""What a name in a graph or a shading-subset program may be: an identifier, and not a word
HLSL or GLSL reserves. The loader refuses reserved property names (Unity binds a property to the
cbuffer member of the same spelling, so it cannot be escaped) and the printers escape reserved
local names; both read the same two tables here."""

from __future__ import annotations

import re

IDENT = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")

# HLSL keywords and reserved words (Microsoft's "Keywords" and "Reserved Words" pages, plus the
# interpolation and geometry modifiers) that the subset's grammar takes as plain names: a graph
# may call a CustomFunction input 'in' or 'sample', and 'float in' does not compile. The printer
# appends '_' to them, as the GLSL table does for GLSL's; both spellings of one name agree.
HLSL_RESERVED = frozenset("""
AppendStructuredBuffer asm asm_fragment BlendState break Buffer ByteAddressBuffer case cbuffer centroid class
column_major compile compile_fragment CompileShader const continue ComputeShader ConsumeStructuredBuffer default
DepthStencilState DepthStencilView discard do double DomainShader dword else export extern false fxgroup
GeometryShader groupshared Hullshader if in inline inout InputPatch interface line lineadj linear LineStream
matrix namespace nointerpolation noperspective NULL out OutputPatch packoffset pass pixelfragment PixelShader
point PointStream precise RasterizerState RenderTargetView return register row_major RWBuffer
RWByteAddressBuffer RWStructuredBuffer RWTexture1D RWTexture1DArray RWTexture2D RWTexture2DArray RWTexture3D
sample sampler SamplerComparisonState shared snorm stateblock stateblock_state static string struct switch
StructuredBuffer tbuffer technique technique10 technique11 texture Texture1D Texture1DArray Texture2DArray
Texture2DMS Texture2DMSArray Texture3D TextureCubeArray true typedef triangle triangleadj TriangleStream uniform
unorm unsigned vector vertexfragment VertexShader void volatile while auto catch char const_cast delete
dynamic_cast enum explicit friend goto long mutable new operator private protected public reinterpret_cast short
signed sizeof static_cast template this throw try typename union using virtual
""".split())

# Names GLSL reserves that are valid HLSL identifiers (GLSL 4.60 keywords and reserved words).
GLSL_RESERVED = frozenset("""
attribute const uniform varying buffer shared coherent volatile restrict readonly writeonly atomic_uint
layout centroid flat smooth noperspective patch sample invariant precise break continue do for while
switch case default if else subroutine in out inout int void bool true false discard return mat2 mat3
mat4 lowp mediump highp precision sampler1D sampler2D sampler3D samplerCube input output filter common
partition active asm class union enum typedef template this resource goto inline noinline public static
extern external interface long short double half fixed unsigned superp sizeof cast namespace using
vec2 vec3 vec4 dvec2 dvec3 dvec4 ivec2 ivec3 ivec4 uvec2 uvec3 uvec4 bvec2 bvec3 bvec4 texture packed hvec2
hvec3 hvec4 fvec2 fvec3 fvec4 sampler2DRect sampler3DRect sampler2DRectShadow
""".split())


def reserved_word(name: str) -> str | None:
    """The target languages that reserve ``name`` ('HLSL and GLSL', ...), or None."""
    langs = [lang for lang, words in (("HLSL", HLSL_RESERVED), ("GLSL", GLSL_RESERVED)) if name in words]
    return " and ".join(langs) or None
