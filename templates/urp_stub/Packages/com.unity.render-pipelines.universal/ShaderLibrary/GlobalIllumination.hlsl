// CustomLit URP compile-check stub (not Unity code).
// URP ShaderLibrary/GlobalIllumination.hlsl: SH / lightmap / probe-volume sampling,
// SAMPLE_GI with the argument list each keyword branch of the selected version takes,
// reflection-probe lookups and MixRealtimeAndBakedGI.
#ifndef UNIVERSAL_GLOBAL_ILLUMINATION_INCLUDED
#define UNIVERSAL_GLOBAL_ILLUMINATION_INCLUDED

#include "CustomLitStub/Version.hlsl"
#include "Packages/com.unity.render-pipelines.core/ShaderLibrary/EntityLighting.hlsl"
#include "Packages/com.unity.render-pipelines.core/ShaderLibrary/ImageBasedLighting.hlsl"
#include "Packages/com.unity.render-pipelines.universal/ShaderLibrary/RealtimeLights.hlsl"
#if CUSTOMLIT_URP_17_OR_NEWER
    #define AMBIENT_PROBE_BUFFER 0
    #include "Packages/com.unity.render-pipelines.core/ShaderLibrary/AmbientProbe.hlsl"
    #if defined(PROBE_VOLUMES_L1) || defined(PROBE_VOLUMES_L2)
        #include "Packages/com.unity.render-pipelines.core/Runtime/Lighting/ProbeVolume/ProbeVolume.hlsl"
    #endif
#endif

// LIGHTMAP_SHADOW_MIXING without SHADOWS_SHADOWMASK is subtractive mixed lighting.
#if !defined(_MIXED_LIGHTING_SUBTRACTIVE) && defined(LIGHTMAP_SHADOW_MIXING) && !defined(SHADOWS_SHADOWMASK)
    #define _MIXED_LIGHTING_SUBTRACTIVE
#endif

#if !CUSTOMLIT_URP_17_OR_NEWER
// URP 14: SampleSH is URP's own, half precision (URP 17 takes real3 SampleSH(real3) from core AmbientProbe.hlsl).
half3 SampleSH(half3 normalWS)
{
    return half3(SHEvalLinearL0L1(normalWS, unity_SHAr, unity_SHAg, unity_SHAb));
}
#endif

// EVALUATE_SH_VERTEX: full SH per vertex; EVALUATE_SH_MIXED: L2 per vertex, L0L1 per pixel.
half3 SampleSHVertex(half3 normalWS)
{
#if defined(EVALUATE_SH_VERTEX) || defined(EVALUATE_SH_MIXED)
    return half3(SampleSH(normalWS));
#else
    return half3(0.0, 0.0, 0.0);
#endif
}

half3 SampleSHPixel(half3 L2Term, half3 normalWS)
{
#if defined(EVALUATE_SH_VERTEX)
    return L2Term;
#else
    return L2Term + half3(SampleSH(normalWS));
#endif
}

#if CUSTOMLIT_URP_17_OR_NEWER
#if defined(PROBE_VOLUMES_L1) || defined(PROBE_VOLUMES_L2)
half3 SampleProbeVolumeVertex(in float3 absolutePositionWS, in float3 normalWS, in float3 viewDir, out float4 probeOcclusion)
{
    probeOcclusion = 1.0;
    return half3(0.0, 0.0, 0.0);
}

half3 SampleProbeVolumePixel(in half3 vertexValue, in float3 absolutePositionWS, in float3 normalWS, in float3 viewDir, in float2 positionSS, in float4 vertexProbeOcclusion, out float4 probeOcclusion)
{
    probeOcclusion = vertexProbeOcclusion;
    return vertexValue + half3(SampleSH(normalWS));
}

half3 SampleProbeVolumePixel(in half3 vertexValue, in float3 absolutePositionWS, in float3 normalWS, in float3 viewDir, in float2 positionSS)
{
    return vertexValue + half3(SampleSH(normalWS));
}
#endif

half3 SampleProbeSHVertex(in float3 absolutePositionWS, in float3 normalWS, in float3 viewDir, out float4 probeOcclusion)
{
    probeOcclusion = 1.0;
    return SampleSHVertex(half3(normalWS));
}

half3 SampleProbeSHVertex(in float3 absolutePositionWS, in float3 normalWS, in float3 viewDir)
{
    return SampleSHVertex(half3(normalWS));
}
#endif // CUSTOMLIT_URP_17_OR_NEWER

#if defined(UNITY_DOTS_INSTANCING_ENABLED) && (!CUSTOMLIT_URP_17_OR_NEWER || !defined(USE_LEGACY_LIGHTMAPS))
    #define LIGHTMAP_NAME unity_Lightmaps
    #define LIGHTMAP_INDIRECTION_NAME unity_LightmapsInd
    #define LIGHTMAP_SAMPLER_NAME samplerunity_Lightmaps
    #define LIGHTMAP_SAMPLE_EXTRA_ARGS staticLightmapUV, unity_LightmapIndex.x
#else
    #define LIGHTMAP_NAME unity_Lightmap
    #define LIGHTMAP_INDIRECTION_NAME unity_LightmapInd
    #define LIGHTMAP_SAMPLER_NAME samplerunity_Lightmap
    #define LIGHTMAP_SAMPLE_EXTRA_ARGS staticLightmapUV
#endif

half3 SampleLightmap(float2 staticLightmapUV, float2 dynamicLightmapUV, half3 normalWS)
{
    half3 diffuseLighting = 0;
#if defined(LIGHTMAP_ON)
    #if defined(UNITY_DOTS_INSTANCING_ENABLED) && (!CUSTOMLIT_URP_17_OR_NEWER || !defined(USE_LEGACY_LIGHTMAPS))
    diffuseLighting += half3(SAMPLE_TEXTURE2D_ARRAY(LIGHTMAP_NAME, LIGHTMAP_SAMPLER_NAME, staticLightmapUV, unity_LightmapIndex.x).rgb);
    #else
    diffuseLighting += half3(SAMPLE_TEXTURE2D(LIGHTMAP_NAME, LIGHTMAP_SAMPLER_NAME, staticLightmapUV).rgb);
    #endif
#endif
#if defined(DYNAMICLIGHTMAP_ON)
    diffuseLighting += half3(SAMPLE_TEXTURE2D(unity_DynamicLightmap, samplerunity_DynamicLightmap, dynamicLightmapUV).rgb);
#endif
    return diffuseLighting;
}

half3 SampleLightmap(float2 staticLightmapUV, half3 normalWS)
{
    float2 dummyDynamicLightmapUV = float2(0, 0);
    return SampleLightmap(staticLightmapUV, dummyDynamicLightmapUV, normalWS);
}

// SAMPLE_GI: URP picks the argument list by keyword, so every call site must sit in
// the same #if branches URP's LitForwardPass.hlsl uses. Arguments a branch does not
// use are dropped unexpanded (e.g. input.vertexSH under LIGHTMAP_ON).
#if defined(LIGHTMAP_ON) && defined(DYNAMICLIGHTMAP_ON)
    #define SAMPLE_GI(staticLmName, dynamicLmName, shName, normalWSName) SampleLightmap(staticLmName, dynamicLmName, normalWSName)
#elif defined(DYNAMICLIGHTMAP_ON)
    #define SAMPLE_GI(staticLmName, dynamicLmName, shName, normalWSName) SampleLightmap(0, dynamicLmName, normalWSName)
#elif defined(LIGHTMAP_ON)
    #define SAMPLE_GI(staticLmName, shName, normalWSName) SampleLightmap(staticLmName, 0, normalWSName)
#elif CUSTOMLIT_URP_17_OR_NEWER && (defined(PROBE_VOLUMES_L1) || defined(PROBE_VOLUMES_L2))
    #ifdef USE_APV_PROBE_OCCLUSION
        #define SAMPLE_GI(shName, absolutePositionWS, normalWS, viewDir, positionSS, vertexProbeOcclusion, probeOcclusion) SampleProbeVolumePixel(shName, absolutePositionWS, normalWS, viewDir, positionSS, vertexProbeOcclusion, probeOcclusion)
    #else
        #define SAMPLE_GI(shName, absolutePositionWS, normalWS, viewDir, positionSS, vertexProbeOcclusion, probeOcclusion) SampleProbeVolumePixel(shName, absolutePositionWS, normalWS, viewDir, positionSS)
    #endif
#else
    #define SAMPLE_GI(staticLmName, shName, normalWSName) SampleSHPixel(shName, normalWSName)
#endif

half3 BoxProjectedCubemapDirection(half3 reflectionWS, float3 positionWS, float4 cubemapPositionWS, float4 boxMin, float4 boxMax)
{
    return reflectionWS;
}

float CalculateProbeWeight(float3 positionWS, float4 probeBoxMin, float4 probeBoxMax)
{
    return 1.0;
}

half CalculateProbeVolumeSqrMagnitude(float4 probeBoxMin, float4 probeBoxMax)
{
    half3 maxToMin = half3(probeBoxMax.xyz - probeBoxMin.xyz);
    return dot(maxToMin, maxToMin);
}

half3 CalculateIrradianceFromReflectionProbes(half3 reflectVector, float3 positionWS, half perceptualRoughness, float2 normalizedScreenSpaceUV)
{
    half mip = PerceptualRoughnessToMipmapLevel(perceptualRoughness);
    half4 encodedIrradiance = half4(SAMPLE_TEXTURECUBE_LOD(unity_SpecCube0, samplerunity_SpecCube0, reflectVector, mip));
    return encodedIrradiance.rgb * half(unity_SpecCube0_HDR.x);
}

#if !CUSTOMLIT_URP_17_OR_NEWER && !USE_FORWARD_PLUS
half3 CalculateIrradianceFromReflectionProbes(half3 reflectVector, float3 positionWS, half perceptualRoughness)
{
    return CalculateIrradianceFromReflectionProbes(reflectVector, positionWS, perceptualRoughness, float2(0.0, 0.0));
}
#endif

half3 GlossyEnvironmentReflection(half3 reflectVector, float3 positionWS, half perceptualRoughness, half occlusion, float2 normalizedScreenSpaceUV)
{
#if !defined(_ENVIRONMENTREFLECTIONS_OFF)
    return CalculateIrradianceFromReflectionProbes(reflectVector, positionWS, perceptualRoughness, normalizedScreenSpaceUV) * occlusion;
#else
    return _GlossyEnvironmentColor.rgb * occlusion;
#endif
}

// NOTE: this positionWS overload without normalizedScreenSpaceUV does not exist under
// the clustered (Forward+) loop in any version: use the 5-argument form there.
#if !CUSTOMLIT_STUB_CLUSTERED
half3 GlossyEnvironmentReflection(half3 reflectVector, float3 positionWS, half perceptualRoughness, half occlusion)
{
    return GlossyEnvironmentReflection(reflectVector, positionWS, perceptualRoughness, occlusion, float2(0.0, 0.0));
}
#endif

half3 GlossyEnvironmentReflection(half3 reflectVector, half perceptualRoughness, half occlusion)
{
#if !defined(_ENVIRONMENTREFLECTIONS_OFF)
    half mip = PerceptualRoughnessToMipmapLevel(perceptualRoughness);
    half4 encodedIrradiance = half4(SAMPLE_TEXTURECUBE_LOD(unity_SpecCube0, samplerunity_SpecCube0, reflectVector, mip));
    return encodedIrradiance.rgb * half(unity_SpecCube0_HDR.x) * occlusion;
#else
    return _GlossyEnvironmentColor.rgb * occlusion;
#endif
}

half3 SubtractDirectMainLightFromLightmap(Light mainLight, half3 normalWS, half3 bakedGI)
{
    half3 directEstimate = mainLight.color * saturate(dot(mainLight.direction, normalWS)) * (half(1.0) - mainLight.shadowAttenuation);
    return min(bakedGI, max(bakedGI - directEstimate, _SubtractiveShadowColor.xyz));
}

half3 GlobalIllumination(BRDFData brdfData, BRDFData brdfDataClearCoat, float clearCoatMask,
    half3 bakedGI, half occlusion, float3 positionWS,
    half3 normalWS, half3 viewDirectionWS, float2 normalizedScreenSpaceUV)
{
    half3 reflectVector = reflect(-viewDirectionWS, normalWS);
    half fresnelTerm = half(pow(1.0 - saturate(dot(normalWS, viewDirectionWS)), 4.0));
    half3 indirectSpecular = GlossyEnvironmentReflection(reflectVector, positionWS, brdfData.perceptualRoughness, half(1.0), normalizedScreenSpaceUV);
    return EnvironmentBRDF(brdfData, bakedGI, indirectSpecular, fresnelTerm) * occlusion;
}

#if !CUSTOMLIT_STUB_CLUSTERED
half3 GlobalIllumination(BRDFData brdfData, BRDFData brdfDataClearCoat, float clearCoatMask,
    half3 bakedGI, half occlusion, float3 positionWS,
    half3 normalWS, half3 viewDirectionWS)
{
    return GlobalIllumination(brdfData, brdfDataClearCoat, clearCoatMask, bakedGI, occlusion, positionWS, normalWS, viewDirectionWS, float2(0.0, 0.0));
}
#endif

half3 GlobalIllumination(BRDFData brdfData, half3 bakedGI, half occlusion, float3 positionWS, half3 normalWS, half3 viewDirectionWS)
{
    const BRDFData noClearCoat = (BRDFData)0;
    return GlobalIllumination(brdfData, noClearCoat, 0.0, bakedGI, occlusion, positionWS, normalWS, viewDirectionWS, float2(0.0, 0.0));
}

half3 GlobalIllumination(BRDFData brdfData, BRDFData brdfDataClearCoat, float clearCoatMask,
    half3 bakedGI, half occlusion,
    half3 normalWS, half3 viewDirectionWS)
{
    half3 reflectVector = reflect(-viewDirectionWS, normalWS);
    half fresnelTerm = half(pow(1.0 - saturate(dot(normalWS, viewDirectionWS)), 4.0));
    half3 indirectSpecular = GlossyEnvironmentReflection(reflectVector, brdfData.perceptualRoughness, half(1.0));
    return EnvironmentBRDF(brdfData, bakedGI, indirectSpecular, fresnelTerm) * occlusion;
}

half3 GlobalIllumination(BRDFData brdfData, half3 bakedGI, half occlusion, half3 normalWS, half3 viewDirectionWS)
{
    const BRDFData noClearCoat = (BRDFData)0;
    return GlobalIllumination(brdfData, noClearCoat, 0.0, bakedGI, occlusion, normalWS, viewDirectionWS);
}

void MixRealtimeAndBakedGI(inout Light light, half3 normalWS, inout half3 bakedGI)
{
#if defined(LIGHTMAP_ON) && defined(_MIXED_LIGHTING_SUBTRACTIVE)
    bakedGI = SubtractDirectMainLightFromLightmap(light, normalWS, bakedGI);
#endif
}

void MixRealtimeAndBakedGI(inout Light light, half3 normalWS, inout half3 bakedGI, half4 shadowMask)
{
    MixRealtimeAndBakedGI(light, normalWS, bakedGI);
}

void MixRealtimeAndBakedGI(inout Light light, half3 normalWS, inout half3 bakedGI, AmbientOcclusionFactor aoFactor)
{
    bakedGI *= aoFactor.indirectAmbientOcclusion;
    MixRealtimeAndBakedGI(light, normalWS, bakedGI);
}

#endif // UNIVERSAL_GLOBAL_ILLUMINATION_INCLUDED
