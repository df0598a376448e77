"""Scene colour and depth (``SceneColor``, ``SceneDepth``; URP's ``SampleSceneColor`` and
``SampleSceneDepth``): where a graph may read them, and what each target declares for them.

URP fills ``_CameraOpaqueTexture`` (its CopyColor pass) and ``_CameraDepthTexture`` (a depth
prepass or its CopyDepth pass) after the opaque queue, and only when the pipeline asset asks for
them (Opaque Texture, Depth Texture): a surface drawn after the opaques reads them, which is the
colour pass of a transparent material. An opaque surface would read last frame's copy or none,
and the shadow, depth, depth-normals, motion-vector and meta passes run before the copies (or write
the depth being read), so a read there is a positioned error, as Shader Graph refuses the nodes
outside its transparent forward pass. The .shader includes ``DeclareOpaqueTexture.hlsl`` and
``DeclareDepthTexture.hlsl`` in the pass that reads them; the GLSL target declares the textures
(and ``_ZBufferParams``) for the preview, which copies them after drawing the opaques.
"""

from __future__ import annotations

from customlit.errors import CustomLitError
from customlit.ir.values import walk
from customlit.lang import ast as A

_URP = "Packages/com.unity.render-pipelines.universal/ShaderLibrary"
#: The call, what it reads, and the URP include that declares it.
SCENE_CALLS = {"SampleSceneColor": ("color", "_CameraOpaqueTexture", f"{_URP}/DeclareOpaqueTexture.hlsl"),
               "SampleSceneDepth": ("depth", "_CameraDepthTexture", f"{_URP}/DeclareDepthTexture.hlsl")}
#: The pass URP draws after the copies (a transparent surface's colour pass).
READING_PASS = "ForwardLit"
#: The meta pass (lightmap baking) computes the colour ports too but has no camera: as Shader
#: Graph's fallback outside the colour pass, the scene is black and nothing is in front of the far
#: plane there. Every other pass writes or precedes the depth and refuses a read.
FALLBACK_PASS = "Meta"
_FALLBACK = {"SampleSceneColor": ("float3(0.0, 0.0, 0.0)", "vec3(0.0)"),
             "SampleSceneDepth": ("UNITY_RAW_FAR_CLIP_VALUE", "1.0")}


def _calls(functions: list[A.FuncDef]):
    for f in functions:
        for n in walk(f):
            if isinstance(n, A.Call) and n.name in SCENE_CALLS:
                yield n


def pass_scene_reads(ps) -> list[str]:
    """The scene calls a pass's surface (and its CustomFunctions) make, in SCENE_CALLS order."""
    found = {n.name for n in _calls([ps.function, *ps.custom_functions])}
    return [name for name in SCENE_CALLS if name in found]


def check_scene_reads(cg) -> None:
    """Refuse a scene read in an opaque surface, or in a pass URP draws before the copies."""
    for name, ps in cg.passes.items():
        for call in _calls([ps.function, *ps.custom_functions]):
            _what, texture, _inc = SCENE_CALLS[call.name]
            if not cg.graph.surface.transparent:
                raise CustomLitError(f"{call.name} reads URP's {texture}, which exists only for surfaces drawn after "
                                     "the opaques; this surface is opaque", call.pos,
                                     "make it transparent (surface: {blend: alpha}), as Shader Graph's Scene Color "
                                     "and Scene Depth nodes need")
            if name not in (READING_PASS, FALLBACK_PASS):
                raise CustomLitError(f"{call.name} is read in the {name} pass, which URP draws before it copies "
                                     f"{texture}", call.pos, "read the scene only in what the colour pass alone "
                                     "computes (BaseColor, Emission, ...), not in Alpha with alpha_clip or in "
                                     "a vertex port")


def urp_includes(ps) -> list[str]:
    """URP's declaring includes for the colour pass's reads."""
    return [SCENE_CALLS[c][2] for c in pass_scene_reads(ps)] if ps.spec.name == READING_PASS else []


def urp_defines(ps) -> list[str]:
    """The meta pass's stand-ins for its reads (``#define`` bodies)."""
    if ps.spec.name != FALLBACK_PASS:
        return []
    return [f"{call}(uv) {_FALLBACK[call][0]}  // no camera copy while baking (Shader Graph's fallback)"
            for call in pass_scene_reads(ps)]


def glsl_declarations(ps) -> list[str]:
    """The preview's uniforms and ``cl_`` read functions for the scene reads of one pass (the
    meta pass's are the fallbacks), and ``_ZBufferParams`` where the depth is read."""
    out = []
    for call in pass_scene_reads(ps):
        what, texture, _inc = SCENE_CALLS[call]
        ty, channels = ("vec3", ".rgb") if what == "color" else ("float", ".r")
        if ps.spec.name == READING_PASS:
            out += [f"uniform sampler2D {texture};",
                    f"{ty} cl_{call}(vec2 uv) {{ return texture({texture}, uv){channels}; }}"]
        else:
            out.append(f"{ty} cl_{call}(vec2 uv) {{ return {_FALLBACK[call][1]}; }}")
    if "SampleSceneDepth" in pass_scene_reads(ps) or _reads_zbuffer(ps):
        out.append("uniform vec4 _ZBufferParams;")
    return out


def _reads_zbuffer(ps) -> bool:
    return any(isinstance(n, A.Var) and n.name == "_ZBufferParams"
               for f in (ps.function, *ps.custom_functions) for n in walk(f))


def hlsl_declarations(cg) -> list[str]:
    """URP's declarations and functions as the HLSL execution (render/hlsl_exec.py) needs them,
    for the colour pass's scene reads (its prelude stands in for URP's includes)."""
    ps = cg.passes.get(READING_PASS)
    reads = pass_scene_reads(ps) if ps is not None else []
    out = []
    if "SampleSceneColor" in reads:
        out += ["TEXTURE2D(_CameraOpaqueTexture);", "SAMPLER(sampler_CameraOpaqueTexture);",
                "float3 SampleSceneColor(float2 uv) { return SAMPLE_TEXTURE2D(_CameraOpaqueTexture, "
                "sampler_CameraOpaqueTexture, uv).rgb; }"]
    if "SampleSceneDepth" in reads:
        out += ["TEXTURE2D(_CameraDepthTexture);", "SAMPLER(sampler_CameraDepthTexture);", "float4 _ZBufferParams;",
                "float SampleSceneDepth(float2 uv) { return SAMPLE_TEXTURE2D(_CameraDepthTexture, "
                "sampler_CameraDepthTexture, uv).r; }",
                "float Linear01Depth(float d, float4 z) { return 1.0 / (z.x * d + z.y); }",
                "float LinearEyeDepth(float d, float4 z) { return 1.0 / (z.z * d + z.w); }"]
    return out
