// CustomLit URP compile-check stub (not Unity code). core RP EntityLighting.hlsl subset:
// the lightmap sampling macro, which changes form with DOTS instancing.
#ifndef CUSTOMLIT_STUB_ENTITY_LIGHTING_INCLUDED
#define CUSTOMLIT_STUB_ENTITY_LIGHTING_INCLUDED
#include "Packages/com.unity.render-pipelines.core/ShaderLibrary/Common.hlsl"
#include "CustomLitStub/Version.hlsl"

#if defined(UNITY_DOTS_INSTANCING_ENABLED) && (!CUSTOMLIT_URP_17_OR_NEWER || !defined(USE_LEGACY_LIGHTMAPS))
    // Lightmaps bound as texture arrays: one extra (slice) argument.
    #define SAMPLE_TEXTURE2D_LIGHTMAP SAMPLE_TEXTURE2D_ARRAY
#else
    #define SAMPLE_TEXTURE2D_LIGHTMAP SAMPLE_TEXTURE2D
#endif

real3 SHEvalLinearL0L1(real3 N, real4 shAr, real4 shAg, real4 shAb)
{
    real4 vA = real4(N, 1.0);
    return real3(dot(shAr, vA), dot(shAg, vA), dot(shAb, vA));
}
#endif
