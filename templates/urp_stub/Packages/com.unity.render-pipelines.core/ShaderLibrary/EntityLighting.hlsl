// CustomLit URP compile-check stub (not Unity code). core RP EntityLighting.hlsl subset:
// the lightmap sampling macro, which changes form with DOTS instancing.
#ifndef CUSTOMLIT_STUB_ENTITY_LIGHTING_INCLUDED
#define CUSTOMLIT_STUB_ENTITY_LIGHTING_INCLUDED
#include "Packages/com.unity.render-pipelines.core/ShaderLibrary/Common.hlsl"
#include "CustomLitStub/Version.hlsl"

#if defined(UNITY_DOTS_INSTANCING_ENABLED) && (!CUSTOMLIT_URP_17_OR_NEWER || !defined(USE_LEGACY_LIGHTMAPS))
    // Lightmaps bound as texture arrays: one extra (slice) argument.
    #define TEXTURE2D_LIGHTMAP_PARAM TEXTURE2D_ARRAY_PARAM
    #define TEXTURE2D_LIGHTMAP_ARGS TEXTURE2D_ARRAY_ARGS
    #define SAMPLE_TEXTURE2D_LIGHTMAP SAMPLE_TEXTURE2D_ARRAY
    #define LIGHTMAP_EXTRA_ARGS float2 uv, float slice
    #define LIGHTMAP_EXTRA_ARGS_USE uv, slice
#else
    #define TEXTURE2D_LIGHTMAP_PARAM TEXTURE2D_PARAM
    #define TEXTURE2D_LIGHTMAP_ARGS TEXTURE2D_ARGS
    #define SAMPLE_TEXTURE2D_LIGHTMAP SAMPLE_TEXTURE2D
    #define LIGHTMAP_EXTRA_ARGS float2 uv
    #define LIGHTMAP_EXTRA_ARGS_USE uv
#endif
// Note: URP passes "uv, slice" through one macro argument (LIGHTMAP_EXTRA_ARGS_USE,
// SHADOWMASK_SAMPLE_EXTRA_ARGS), which only Microsoft-style preprocessors split into
// two arguments. glslang does not, so the stub samples lightmap arrays through plain
// functions instead of those macro chains.

#if CUSTOMLIT_URP_171_OR_NEWER
// URP 17.1 LIGHTMAP_BICUBIC_SAMPLING path of SAMPLE_SHADOWMASK. The exact core-RP
// declaration was not available to the stub's authors; these overloads accept the
// argument lists URP 17.1 passes (texture, sampler, uv [, slice]).
float4 SampleLightmapBicubic(TEXTURE2D_PARAM(lightmapTex, lightmapSampler), float2 uv)
{
    return SAMPLE_TEXTURE2D(lightmapTex, lightmapSampler, uv);
}
float4 SampleLightmapBicubic(TEXTURE2D_ARRAY_PARAM(lightmapTex, lightmapSampler), float2 uv, float slice)
{
    return SAMPLE_TEXTURE2D_ARRAY(lightmapTex, lightmapSampler, uv, slice);
}
#endif

real3 SHEvalLinearL0L1(real3 N, real4 shAr, real4 shAg, real4 shAb)
{
    real4 vA = real4(N, 1.0);
    return real3(dot(shAr, vA), dot(shAg, vA), dot(shAb, vA));
}
#endif
