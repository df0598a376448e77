// CustomLit URP compile-check stub (not Unity code).
// core RP SpaceTransforms.hlsl signatures. Needs UNITY_MATRIX_* (URP Input.hlsl).
#ifndef CUSTOMLIT_STUB_SPACE_TRANSFORMS_INCLUDED
#define CUSTOMLIT_STUB_SPACE_TRANSFORMS_INCLUDED
// Real core defines this guard name; ProbeVolume/other code tests for it.
#define UNITY_SPACE_TRANSFORMS_INCLUDED

float4x4 GetObjectToWorldMatrix()      { return UNITY_MATRIX_M; }
float4x4 GetWorldToObjectMatrix()      { return UNITY_MATRIX_I_M; }
float4x4 GetPrevObjectToWorldMatrix()  { return UNITY_PREV_MATRIX_M; }
float4x4 GetPrevWorldToObjectMatrix()  { return UNITY_PREV_MATRIX_I_M; }
float4x4 GetWorldToViewMatrix()        { return UNITY_MATRIX_V; }
float4x4 GetViewToWorldMatrix()        { return UNITY_MATRIX_I_V; }
float4x4 GetWorldToHClipMatrix()       { return UNITY_MATRIX_VP; }
float4x4 GetViewToHClipMatrix()        { return UNITY_MATRIX_P; }

float3 GetAbsolutePositionWS(float3 positionRWS) { return positionRWS; }
float3 GetCameraRelativePositionWS(float3 positionWS) { return positionWS; }

real GetOddNegativeScale() { return unity_WorldTransformParams.w >= 0.0 ? 1.0 : -1.0; }

float3 TransformObjectToWorld(float3 positionOS) { return mul(GetObjectToWorldMatrix(), float4(positionOS, 1.0)).xyz; }
float3 TransformWorldToObject(float3 positionWS) { return mul(GetWorldToObjectMatrix(), float4(positionWS, 1.0)).xyz; }
float3 TransformWorldToView(float3 positionWS)   { return mul(GetWorldToViewMatrix(), float4(positionWS, 1.0)).xyz; }
float3 TransformViewToWorld(float3 positionVS)   { return mul(GetViewToWorldMatrix(), float4(positionVS, 1.0)).xyz; }
float4 TransformObjectToHClip(float3 positionOS) { return mul(GetWorldToHClipMatrix(), mul(GetObjectToWorldMatrix(), float4(positionOS, 1.0))); }
float4 TransformWorldToHClip(float3 positionWS)  { return mul(GetWorldToHClipMatrix(), float4(positionWS, 1.0)); }
float4 TransformWViewToHClip(float3 positionVS)  { return mul(GetViewToHClipMatrix(), float4(positionVS, 1.0)); }

float3 TransformObjectToWorldDir(float3 dirOS, bool doNormalize = true)
{
    float3 dirWS = mul((float3x3)GetObjectToWorldMatrix(), dirOS);
    return doNormalize ? SafeNormalize(dirWS) : dirWS;
}

float3 TransformWorldToObjectDir(float3 dirWS, bool doNormalize = true)
{
    float3 dirOS = mul((float3x3)GetWorldToObjectMatrix(), dirWS);
    return doNormalize ? normalize(dirOS) : dirOS;
}

real3 TransformWorldToViewDir(real3 dirWS, bool doNormalize = false)
{
    float3 dirVS = mul((real3x3)GetWorldToViewMatrix(), dirWS).xyz;
    return doNormalize ? normalize(dirVS) : dirVS;
}

real3 TransformViewToWorldDir(real3 dirVS, bool doNormalize = false)
{
    float3 dirWS = mul((real3x3)GetViewToWorldMatrix(), dirVS).xyz;
    return doNormalize ? normalize(dirWS) : dirWS;
}

real3 TransformWorldToViewNormal(real3 normalWS, bool doNormalize = false) { return TransformWorldToViewDir(normalWS, doNormalize); }
real3 TransformViewToWorldNormal(real3 normalVS, bool doNormalize = false) { return TransformViewToWorldDir(normalVS, doNormalize); }

real3 TransformWorldToHClipDir(real3 directionWS, bool doNormalize = false)
{
    float3 dirHCS = mul((real3x3)GetWorldToHClipMatrix(), directionWS).xyz;
    return doNormalize ? normalize(dirHCS) : dirHCS;
}

float3 TransformObjectToWorldNormal(float3 normalOS, bool doNormalize = true)
{
    float3 normalWS = mul(normalOS, (float3x3)GetWorldToObjectMatrix());
    return doNormalize ? SafeNormalize(normalWS) : normalWS;
}

float3 TransformWorldToObjectNormal(float3 normalWS, bool doNormalize = true)
{
    float3 normalOS = mul(normalWS, (float3x3)GetObjectToWorldMatrix());
    return doNormalize ? SafeNormalize(normalOS) : normalOS;
}

real3x3 CreateTangentToWorld(real3 normal, real3 tangent, real flipSign)
{
    real sgn = flipSign * GetOddNegativeScale();
    real3 bitangent = cross(normal, tangent) * sgn;
    return real3x3(tangent, bitangent, normal);
}

real3 TransformTangentToWorld(float3 normalTS, real3x3 tangentToWorld, bool doNormalize = false)
{
    real3 result = mul(normalTS, tangentToWorld);
    return doNormalize ? SafeNormalize(result) : result;
}

real3 TransformWorldToTangent(real3 normalWS, real3x3 tangentToWorld, bool doNormalize = true)
{
    real3 result = mul(tangentToWorld, normalWS);
    return doNormalize ? SafeNormalize(result) : result;
}

real3 TransformTangentToWorldDir(real3 dirWS, real3x3 tangentToWorld, bool doNormalize = false)
{
    real3 result = mul(dirWS, tangentToWorld);
    return doNormalize ? SafeNormalize(result) : result;
}

real3 TransformWorldToTangentDir(real3 dirWS, real3x3 tangentToWorld, bool doNormalize = false)
{
    real3 result = mul(tangentToWorld, dirWS);
    return doNormalize ? SafeNormalize(result) : result;
}

real3 TransformTangentToObject(real3 dirTS, real3x3 tangentToWorld)
{
    return TransformWorldToObjectNormal(mul(dirTS, tangentToWorld));
}

real3 TransformObjectToTangent(real3 dirOS, real3x3 tangentToWorld)
{
    return mul(tangentToWorld, TransformObjectToWorldNormal(dirOS));
}

#endif // CUSTOMLIT_STUB_SPACE_TRANSFORMS_INCLUDED
