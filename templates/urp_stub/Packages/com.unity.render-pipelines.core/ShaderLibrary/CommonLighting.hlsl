// CustomLit URP compile-check stub (not Unity code). core RP CommonLighting.hlsl subset.
#ifndef CUSTOMLIT_STUB_COMMON_LIGHTING_INCLUDED
#define CUSTOMLIT_STUB_COMMON_LIGHTING_INCLUDED
#include "Packages/com.unity.render-pipelines.core/ShaderLibrary/Common.hlsl"

bool IsMatchingLightLayer(uint lightLayers, uint renderingLayers)
{
    return (lightLayers & renderingLayers) != 0;
}

// Micro-shadowing from ambient occlusion (signature as in core RP).
real ComputeMicroShadowing(real AO, real NdotL, real opacity)
{
    real aperture = 2.0 * AO * AO;
    real microshadow = saturate(NdotL + aperture - 1.0);
    return lerp(1.0, microshadow, opacity);
}
#endif
