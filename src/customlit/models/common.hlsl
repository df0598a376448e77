// customlit common lighting code: what every CustomLit forward pass does around its model.
//
// Names start with CL_ so they never collide with URP's ShaderLibrary (URP and core define
// D_GGX, SafeNormalize, BRDFData, ...). The symbols CL_URP14 / CL_URP17 / CL_URP171 and
// CL_NORMAL_TS are fixed by the compiler before printing (they select the URP version's
// call forms and whether the graph perturbs the normal); keywords stay as #if blocks.
//
// Requires: struct CustomLitSurface (generated from the model's ports) and the URP API.

// What the pass's vertex stage hands to the fragment stage, in one struct for both targets.
struct CustomLitFragment
{
    float3 positionWS;
    float4 positionCS;          // SV_Position: pixel coordinates in the fragment stage
    float3 normalWS;            // interpolated, not renormalised
    float4 tangentWS;           // xyz tangent, w bitangent sign
    float4 shadowCoord;         // valid under REQUIRES_VERTEX_SHADOW_COORD_INTERPOLATOR
    half fogFactor;
    half3 vertexLighting;
    float2 staticLightmapUV;
    float2 dynamicLightmapUV;
    half3 vertexSH;
    float4 probeOcclusion;
    float4 uv0;
    float4 uv1;
    float4 uv2;
    float4 uv3;
    float4 color;
};

half3x3 CL_TangentToWorld(CustomLitFragment f)
{
    float3 bitangent = f.tangentWS.w * cross(f.normalWS, f.tangentWS.xyz);
    return half3x3(f.tangentWS.xyz, bitangent, f.normalWS);
}

// Tangent-space normal from two channels (packed maps keep RG for the normal, B/A for data).
half3 CL_UnpackNormalRG(half2 rg, half scale)
{
    half2 xy = (rg * 2.0 - 1.0) * scale;
    half z = max(1.0e-16, sqrt(1.0 - saturate(dot(xy, xy))));
    return half3(xy, z);
}

// Uncharted 4's micro shadow (Unity core's ComputeMicroShadowing): AO darkens direct light
// where the surface turns away from the light. strength 0 disables it.
half CL_MicroShadow(half NoL, half ao, half strength)
{
    half aperture = 2.0 * ao * ao;
    half microShadow = saturate(NoL + aperture - 1.0);
    return lerp(1.0, microShadow, strength);
}

// Premultiplied alpha (surface blend: premultiply, Blend One OneMinusSrcAlpha). As URP's
// _ALPHAPREMULTIPLY_ON does, the diffuse part of the surface is scaled by its coverage while
// specular reflection is not, so a clear coat or glass keeps its highlights. Every model
// multiplies its diffuse albedo by this; the pass defines CL_ALPHA_PREMULTIPLY for premultiply
// graphs (the include is shared by graphs with other blend modes, so it stays an #if).
half CL_PremultiplyDiffuse(half alpha)
{
    half scale = 1.0;
    #if defined(CL_ALPHA_PREMULTIPLY)
    scale = alpha;
    #endif
    return scale;
}

InputData CL_InitializeInputData(CustomLitFragment f, half3 normalTS)
{
    InputData inputData;
    inputData.positionWS = f.positionWS;
    inputData.positionCS = f.positionCS;
    half3 viewDirWS = GetWorldSpaceNormalizeViewDir(f.positionWS);
    // Every model may read the frame (hair takes its strand from row 0), normal map or not.
    half3x3 tangentToWorld = CL_TangentToWorld(f);
    inputData.tangentToWorld = tangentToWorld;
    #if defined(CL_NORMAL_TS)
    inputData.normalWS = TransformTangentToWorld(normalTS, tangentToWorld);
    #else
    inputData.normalWS = f.normalWS;
    #endif
    inputData.normalWS = NormalizeNormalPerPixel(inputData.normalWS);
    inputData.viewDirectionWS = viewDirWS;
    #if defined(REQUIRES_VERTEX_SHADOW_COORD_INTERPOLATOR)
    inputData.shadowCoord = f.shadowCoord;
    #elif defined(MAIN_LIGHT_CALCULATE_SHADOWS)
    inputData.shadowCoord = TransformWorldToShadowCoord(inputData.positionWS);
    #else
    inputData.shadowCoord = float4(0.0, 0.0, 0.0, 0.0);
    #endif
    inputData.fogCoord = InitializeInputDataFog(float4(f.positionWS, 1.0), f.fogFactor);
    #if defined(_ADDITIONAL_LIGHTS_VERTEX)
    inputData.vertexLighting = f.vertexLighting;
    #else
    inputData.vertexLighting = half3(0.0, 0.0, 0.0);
    #endif
    inputData.normalizedScreenSpaceUV = GetNormalizedScreenSpaceUV(f.positionCS);
    // SAMPLE_GI's argument list depends on the keywords (and on the URP version): each call
    // sits in the branch where URP's own Lit forward pass makes it.
    #if defined(DYNAMICLIGHTMAP_ON)
    inputData.bakedGI = SAMPLE_GI(f.staticLightmapUV, f.dynamicLightmapUV, f.vertexSH, inputData.normalWS);
    inputData.shadowMask = SAMPLE_SHADOWMASK(f.staticLightmapUV);
    #elif defined(CL_URP17) && !defined(LIGHTMAP_ON) && (defined(PROBE_VOLUMES_L1) || defined(PROBE_VOLUMES_L2))
    inputData.shadowMask = half4(1.0, 1.0, 1.0, 1.0);
    inputData.bakedGI = SAMPLE_GI(f.vertexSH, GetAbsolutePositionWS(inputData.positionWS), inputData.normalWS,
                                  inputData.viewDirectionWS, f.positionCS.xy, f.probeOcclusion, inputData.shadowMask);
    #else
    inputData.bakedGI = SAMPLE_GI(f.staticLightmapUV, f.vertexSH, inputData.normalWS);
    inputData.shadowMask = SAMPLE_SHADOWMASK(f.staticLightmapUV);
    #endif
    return inputData;
}
