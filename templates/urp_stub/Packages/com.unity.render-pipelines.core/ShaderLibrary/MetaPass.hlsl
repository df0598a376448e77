// CustomLit URP compile-check stub (not Unity code).
// core RP MetaPass.hlsl: the lightmap-baking meta pass API (UnityMetaInput etc.).
#ifndef CUSTOMLIT_STUB_META_PASS_INCLUDED
#define CUSTOMLIT_STUB_META_PASS_INCLUDED
#include "Packages/com.unity.render-pipelines.core/ShaderLibrary/Color.hlsl"
#include "Packages/com.unity.render-pipelines.core/ShaderLibrary/EntityLighting.hlsl"

CBUFFER_START(UnityMetaPass)
    bool4 unity_MetaVertexControl;   // x: uv1 as raster position, y: uv2
    bool4 unity_MetaFragmentControl; // x: return albedo, y: return normal
    int unity_VisualizationMode;
CBUFFER_END

float unity_OneOverOutputBoost;
float unity_MaxOutputValue;
float unity_UseLinearSpace;

struct UnityMetaInput
{
    half3 Albedo;
    half3 Emission;
#ifdef EDITOR_VISUALIZATION
    float2 VizUV;
    float4 LightCoord;
#endif
};

void UnityEditorVizData(float3 positionOS, float2 uv0, float2 uv1, float2 uv2, float4 st, out float2 VizUV, out float4 LightCoord)
{
    VizUV = uv0 * st.xy + st.zw;
    LightCoord = float4(positionOS, 1.0);
}

void UnityEditorVizData(float3 positionOS, float2 uv0, float2 uv1, float2 uv2, out float2 VizUV, out float4 LightCoord)
{
    UnityEditorVizData(positionOS, uv0, uv1, uv2, float4(1, 1, 0, 0), VizUV, LightCoord);
}

float4 UnityMetaVertexPosition(float3 vertex, float2 uv1, float2 uv2, float4 lightmapST, float4 dynlightmapST)
{
    if (unity_MetaVertexControl.x)
        vertex.xy = uv1 * lightmapST.xy + lightmapST.zw;
    if (unity_MetaVertexControl.y)
        vertex.xy = uv2 * dynlightmapST.xy + dynlightmapST.zw;
    return TransformWorldToHClip(vertex);
}

float4 UnityMetaVertexPosition(float3 vertex, float2 uv1, float2 uv2)
{
    return UnityMetaVertexPosition(vertex, uv1, uv2, unity_LightmapST, unity_DynamicLightmapST);
}

half4 UnityMetaFragment(UnityMetaInput IN)
{
    half4 res = 0;
    if (unity_MetaFragmentControl.x)
        res = half4(IN.Albedo, 1.0);
    if (unity_MetaFragmentControl.y)
        res = half4(IN.Emission, 1.0);
    return res;
}
#endif
