// CustomLit URP compile-check stub (not Unity code).
// URP ShaderLibrary/ShaderVariablesFunctions.hlsl signatures (bodies simplified).
#ifndef UNITY_SHADER_VARIABLES_FUNCTIONS_INCLUDED
#define UNITY_SHADER_VARIABLES_FUNCTIONS_INCLUDED

#include "CustomLitStub/Version.hlsl"
#include "Packages/com.unity.render-pipelines.universal/ShaderLibrary/ShaderVariablesFunctions.deprecated.hlsl"

VertexPositionInputs GetVertexPositionInputs(float3 positionOS)
{
    VertexPositionInputs input;
    input.positionWS = TransformObjectToWorld(positionOS);
    input.positionVS = TransformWorldToView(input.positionWS);
    input.positionCS = TransformWorldToHClip(input.positionWS);
    input.positionNDC = input.positionCS * 0.5;
    return input;
}

VertexNormalInputs GetVertexNormalInputs(float3 normalOS)
{
    VertexNormalInputs tbn;
    tbn.tangentWS = real3(1.0, 0.0, 0.0);
    tbn.bitangentWS = real3(0.0, 1.0, 0.0);
    tbn.normalWS = TransformObjectToWorldNormal(normalOS);
    return tbn;
}

VertexNormalInputs GetVertexNormalInputs(float3 normalOS, float4 tangentOS)
{
    VertexNormalInputs tbn;
    real sign = real(tangentOS.w) * GetOddNegativeScale();
    tbn.normalWS = TransformObjectToWorldNormal(normalOS);
    tbn.tangentWS = real3(TransformObjectToWorldDir(tangentOS.xyz));
    tbn.bitangentWS = real3(cross(tbn.normalWS, float3(tbn.tangentWS))) * sign;
    return tbn;
}

float4 GetScaledScreenParams() { return _ScaledScreenParams; }
bool IsPerspectiveProjection() { return (unity_OrthoParams.w == 0); }
float3 GetCameraPositionWS() { return _WorldSpaceCameraPos; }
float3 GetCurrentViewPosition() { return GetCameraPositionWS(); }
float3 GetViewForwardDir() { return -UNITY_MATRIX_V[2].xyz; }

float3 GetWorldSpaceViewDir(float3 positionWS)
{
    return IsPerspectiveProjection() ? GetCurrentViewPosition() - positionWS : GetViewForwardDir();
}

half3 GetObjectSpaceNormalizeViewDir(float3 positionOS)
{
    return half3(normalize(TransformWorldToObject(GetCurrentViewPosition()) - positionOS));
}

half3 GetWorldSpaceNormalizeViewDir(float3 positionWS)
{
    return half3(normalize(GetWorldSpaceViewDir(positionWS)));
}

void GetLeftHandedViewSpaceMatrices(out float4x4 viewMatrix, out float4x4 projMatrix)
{
    viewMatrix = UNITY_MATRIX_V;
    projMatrix = UNITY_MATRIX_P;
}

bool IsSurfaceTypeOpaque(half surfaceType) { return (surfaceType == 0.0); }
bool IsSurfaceTypeTransparent(half surfaceType) { return (surfaceType == 1.0); }

bool IsAlphaToMaskAvailable() { return (_AlphaToMaskAvailable != 0.0); }

#if CUSTOMLIT_URP_17_OR_NEWER
half SharpenAlphaStrict(half alpha, half alphaClipTreshold)
{
    return half(saturate((alpha - alphaClipTreshold) / max(fwidth(alpha), 0.0001) + 0.5));
}
#endif

half AlphaClip(half alpha, half cutoff)
{
    clip(alpha - cutoff);
    return alpha;
}

real AlphaDiscard(real alpha, real cutoff, real offset = real(0.0))
{
#if defined(_ALPHATEST_ON)
    alpha = AlphaClip(alpha, cutoff + offset);
#endif
    return alpha;
}

half OutputAlpha(half alpha, bool isTransparent)
{
    return isTransparent ? alpha : 1.0;
}

half3 AlphaModulate(half3 albedo, half alpha) { return albedo; }
half3 AlphaPremultiply(half3 albedo, half alpha) { return albedo; }

half3 NormalizeNormalPerVertex(half3 normalWS) { return normalize(normalWS); }
half3 NormalizeNormalPerPixel(half3 normalWS) { return normalize(normalWS); }
#if CUSTOMLIT_STUB_DISTINCT_HALF
float3 NormalizeNormalPerVertex(float3 normalWS) { return normalize(normalWS); }
float3 NormalizeNormalPerPixel(float3 normalWS) { return normalize(normalWS); }
#endif

real ComputeFogFactorZ0ToFar(float z)
{
    return real(saturate(z * unity_FogParams.z + unity_FogParams.w));
}

real ComputeFogFactor(float zPositionCS)
{
    float clipZ_0Far = UNITY_Z_0_FAR_FROM_CLIPSPACE(zPositionCS);
    return ComputeFogFactorZ0ToFar(clipZ_0Far);
}

half ComputeFogIntensity(half fogFactor)
{
    return saturate(fogFactor);
}

// URP forces fragment fog evaluation. Defined after ComputeFogFactor, as in URP, so a
// pass file's '#if !defined(_FOG_FRAGMENT)' after this include is always false.
#define _FOG_FRAGMENT 1
real InitializeInputDataFog(float4 positionWS, real vertFogFactor)
{
    float viewZ = -(mul(UNITY_MATRIX_V, positionWS).z);
    return ComputeFogFactorZ0ToFar(max(viewZ - _ProjectionParams.y, 0)) + vertFogFactor * 0.0;
}

half3 MixFogColor(half3 fragColor, half3 fogColor, half fogFactor)
{
    return lerp(fogColor, fragColor, ComputeFogIntensity(fogFactor));
}

half3 MixFog(half3 fragColor, half fogFactor)
{
    return MixFogColor(fragColor, half3(unity_FogColor.rgb), fogFactor);
}

half LinearDepthToEyeDepth(half rawDepth)
{
    return half(_ProjectionParams.z - (_ProjectionParams.z - _ProjectionParams.y) * rawDepth);
}

#if CUSTOMLIT_STUB_DISTINCT_HALF
float ComputeFogIntensity(float fogFactor) { return saturate(fogFactor); }
float3 MixFogColor(float3 fragColor, float3 fogColor, float fogFactor) { return lerp(fogColor, fragColor, fogFactor); }
float3 MixFog(float3 fragColor, float fogFactor) { return MixFogColor(fragColor, unity_FogColor.rgb, fogFactor); }
float LinearDepthToEyeDepth(float rawDepth) { return _ProjectionParams.z - (_ProjectionParams.z - _ProjectionParams.y) * rawDepth; }
#endif

void TransformScreenUV(inout float2 uv, float screenHeight) { uv.y = screenHeight - (uv.y * _ScaledScreenParams.y); }
void TransformScreenUV(inout float2 uv) { uv.y = 1.0 - uv.y; }
void TransformNormalizedScreenUV(inout float2 uv) { uv.y = 1.0 - uv.y; }

float2 GetNormalizedScreenSpaceUV(float2 positionCS)
{
    return positionCS.xy * rcp(GetScaledScreenParams().xy);
}

float2 GetNormalizedScreenSpaceUV(float4 positionCS)
{
    return GetNormalizedScreenSpaceUV(positionCS.xy);
}

uint Select4(uint4 v, uint i) { return v[i & 3u]; }
uint URP_FirstBitLow(uint m) { return firstbitlow(m); }

uint GetMeshRenderingLayer()
{
    return asuint(unity_RenderingLayer.x);
}

float EncodeMeshRenderingLayer(uint renderingLayer)
{
    return float(renderingLayer & _RenderingLayerMaxInt) * _RenderingLayerRcpMaxInt;
}

uint DecodeMeshRenderingLayer(float renderingLayer)
{
    return uint(renderingLayer / _RenderingLayerRcpMaxInt + 0.5);
}

#if CUSTOMLIT_URP_17_OR_NEWER
float GetCurrentExposureMultiplier()
{
    return 1.0;
}
#endif

#endif // UNITY_SHADER_VARIABLES_FUNCTIONS_INCLUDED
