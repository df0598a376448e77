// CustomLit URP compile-check stub (not Unity code). Deprecated helpers URP still ships.
#ifndef UNITY_SHADER_VARIABLES_FUNCTIONS_DEPRECATED_INCLUDED
#define UNITY_SHADER_VARIABLES_FUNCTIONS_DEPRECATED_INCLUDED
// Deprecated: screen position for texture sampling (use GetNormalizedScreenSpaceUV).
float4 ComputeScreenPos(float4 positionCS)
{
    float2 xy = float2(positionCS.x, positionCS.y * _ProjectionParams.x);
    return float4((xy + positionCS.w) * 0.5, positionCS.zw);
}
#endif
