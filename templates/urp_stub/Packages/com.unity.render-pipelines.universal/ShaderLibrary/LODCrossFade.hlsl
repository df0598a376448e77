// CustomLit URP compile-check stub (not Unity code). URP ShaderLibrary/LODCrossFade.hlsl.
#ifndef UNIVERSAL_PIPELINE_LODCROSSFADE_INCLUDED
#define UNIVERSAL_PIPELINE_LODCROSSFADE_INCLUDED

#include "Packages/com.unity.render-pipelines.core/ShaderLibrary/GlobalSamplers.hlsl"

float _DitheringTextureInvSize;
TEXTURE2D(_DitheringTexture);

half CopySign(half x, half s)
{
    return (s >= 0) ? abs(x) : -abs(x);
}

// Dithered LOD cross-fade: clips the pixel (fragment stage only).
void LODFadeCrossFade(float4 positionCS)
{
    half2 uv = half2(positionCS.xy * _DitheringTextureInvSize);
    half d = half(SAMPLE_TEXTURE2D(_DitheringTexture, sampler_PointRepeat, uv).a);
    clip(half(unity_LODFade.x) - CopySign(d, half(unity_LODFade.x)));
}
#endif
