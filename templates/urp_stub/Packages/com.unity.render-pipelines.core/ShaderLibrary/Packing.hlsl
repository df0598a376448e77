// CustomLit URP compile-check stub (not Unity code).
// core RP Packing.hlsl normal-map unpack signatures. Note: there is no
// UnpackNormalRGNoScale in core RP (checked 14.0.x and 17.x); do not call it.
#ifndef CUSTOMLIT_STUB_PACKING_INCLUDED
#define CUSTOMLIT_STUB_PACKING_INCLUDED

#include "Packages/com.unity.render-pipelines.core/ShaderLibrary/Common.hlsl"

real3 UnpackNormalRGB(real4 packedNormal, real scale = 1.0)
{
    real3 normal = packedNormal.rgb * 2.0 - 1.0;
    normal.xy *= scale;
    return normal;
}

real3 UnpackNormalRGBNoScale(real4 packedNormal)
{
    return packedNormal.rgb * 2.0 - 1.0;
}

real3 UnpackNormalAG(real4 packedNormal, real scale = 1.0)
{
    real3 normal;
    normal.xy = packedNormal.ag * 2.0 - 1.0;
    normal.z = max(1.0e-16, sqrt(1.0 - saturate(dot(normal.xy, normal.xy))));
    normal.xy *= scale;
    return normal;
}

real3 UnpackNormalmapRGorAG(real4 packedNormal, real scale = 1.0)
{
    packedNormal.a *= packedNormal.r;
    return UnpackNormalAG(packedNormal, scale);
}

real3 UnpackNormal(real4 packedNormal)
{
#if defined(UNITY_NO_DXT5nm)
    return UnpackNormalRGBNoScale(packedNormal);
#else
    return UnpackNormalmapRGorAG(packedNormal, 1.0);
#endif
}

real3 UnpackNormalScale(real4 packedNormal, real bumpScale)
{
#if defined(UNITY_NO_DXT5nm)
    return UnpackNormalRGB(packedNormal, bumpScale);
#else
    return UnpackNormalmapRGorAG(packedNormal, bumpScale);
#endif
}

float3 UnpackNormalOctQuadEncode(float2 f)
{
    float3 n = float3(f.x, f.y, 1.0 - abs(f.x) - abs(f.y));
    return normalize(n);
}

float2 PackNormalOctQuadEncode(float3 n)
{
    n *= rcp(max(dot(abs(n), 1.0), 1e-6));
    return n.xy;
}

real2 PackNormalOctRectEncode(real3 n)
{
    return n.xy * rcp(max(dot(abs(n), 1.0), 1e-6));
}

real3 UnpackNormalOctRectEncode(real2 f)
{
    return normalize(real3(f, 1.0 - abs(f.x) - abs(f.y)));
}

// Two [0,1] values packed into three 8-bit channels (used for _GBUFFER_NORMALS_OCT).
float3 PackFloat2To888(float2 f)
{
    return float3(f, 0.0);
}

float2 Unpack888ToFloat2(float3 x)
{
    return x.xy;
}

#endif // CUSTOMLIT_STUB_PACKING_INCLUDED
