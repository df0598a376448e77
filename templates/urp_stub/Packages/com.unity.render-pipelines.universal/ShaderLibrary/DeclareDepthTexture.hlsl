// CustomLit URP compile-check stub (not Unity code).
// The scene depth URP's depth prepass or CopyDepth pass writes, with the names and
// signatures of DeclareDepthTexture.hlsl.
#ifndef UNITY_DECLARE_DEPTH_TEXTURE_INCLUDED
#define UNITY_DECLARE_DEPTH_TEXTURE_INCLUDED
#include "Packages/com.unity.render-pipelines.universal/ShaderLibrary/Core.hlsl"

TEXTURE2D_X_FLOAT(_CameraDepthTexture);
SAMPLER(sampler_CameraDepthTexture);
float4 _CameraDepthTexture_TexelSize;

float SampleSceneDepth(float2 uv)
{
    return SAMPLE_TEXTURE2D(_CameraDepthTexture, sampler_CameraDepthTexture, uv).r;
}

float LoadSceneDepth(uint2 uv)
{
    return LOAD_TEXTURE2D(_CameraDepthTexture, uv).r;
}
#endif
