// The light loop every lit model shares: main light, additional lights (Forward and
// Forward+), baked/realtime mixing, SSAO, light layers and the micro shadow feature.
//
// A model module defines, before this one:
//   struct CL_ModelData;                                       per-pixel data set up once
//   CL_ModelData CL_ModelSetup(CustomLitSurface s, InputData inputData);
//   half3 CL_ModelDirect(CL_ModelData m, CustomLitSurface s, Light light, InputData inputData);
//   half3 CL_ModelIndirect(CL_ModelData m, CustomLitSurface s, InputData inputData, half occlusion);
// CL_ModelDirect returns radiance for the light's colour and attenuation already applied.
// A model whose spec sets main_light_term (symbol CL_MODEL_MAIN_LIGHT_TERM) also defines
//   half3 CL_ModelMainLightTerm(CL_ModelData m, CustomLitSurface s, Light light, InputData inputData);
// added once for the main light (skin: transmittance read from the main light's shadow map).
// One whose spec sets additional_light_term, at that option (symbol CL_MODEL_ADDITIONAL_LIGHT_TERM),
// defines
//   half3 CL_ModelAdditionalLightTerm(CL_ModelData m, CustomLitSurface s, Light light, uint lightIndex,
//                                     InputData inputData);
// added for each additional light of the light loop (skin: spot-light transmittance).

half3 CL_DirectLight(CL_ModelData m, CustomLitSurface s, Light light, InputData inputData, half directAO)
{
    // As URP's GetMainLight / GetAdditionalLight with an AmbientOcclusionFactor: a transparent
    // surface is not in the depth prepass, so SSAO never darkens it.
    #if defined(_SCREEN_SPACE_OCCLUSION) && !defined(_SURFACE_TYPE_TRANSPARENT)
    light.color *= directAO;
    #endif
    #if defined(_MICRO_SHADOW)
    half NoL = saturate(dot(inputData.normalWS, light.direction));
    light.shadowAttenuation *= CL_MicroShadow(NoL, s.Occlusion, _MicroShadowStrength);
    #endif
    return CL_ModelDirect(m, s, light, inputData);
}

half3 CalculateLighting(CustomLitSurface s, InputData inputData)
{
    CL_ModelData m = CL_ModelSetup(s, inputData);
    half4 shadowMask = inputData.shadowMask;
    AmbientOcclusionFactor aoFactor = CreateAmbientOcclusionFactor(inputData.normalizedScreenSpaceUV, s.Occlusion);
    uint meshRenderingLayers = GetMeshRenderingLayer();
    Light mainLight = GetMainLight(inputData.shadowCoord, inputData.positionWS, shadowMask);
    MixRealtimeAndBakedGI(mainLight, inputData.normalWS, inputData.bakedGI);

    half3 color = CL_ModelIndirect(m, s, inputData, aoFactor.indirectAmbientOcclusion);
    bool mainVisible = true;
    #if defined(_LIGHT_LAYERS)
    mainVisible = IsMatchingLightLayer(mainLight.layerMask, meshRenderingLayers);
    #endif
    if (mainVisible)
    {
        color += CL_DirectLight(m, s, mainLight, inputData, aoFactor.directAmbientOcclusion);
        #if defined(CL_MODEL_MAIN_LIGHT_TERM)
        color += CL_ModelMainLightTerm(m, s, mainLight, inputData);
        #endif
    }

    #if defined(_ADDITIONAL_LIGHTS)
    uint pixelLightCount = GetAdditionalLightsCount();
    #if defined(_FORWARD_PLUS) || defined(_CLUSTER_LIGHT_LOOP)
    // Forward+: directional lights are not in the clusters; they come first.
    for (uint lightIndex = 0u; lightIndex < min(URP_FP_DIRECTIONAL_LIGHTS_COUNT, MAX_VISIBLE_LIGHTS); lightIndex++)
    {
        Light dirLight = GetAdditionalLight(lightIndex, inputData.positionWS, shadowMask);
        bool dirVisible = true;
        #if defined(_LIGHT_LAYERS)
        dirVisible = IsMatchingLightLayer(dirLight.layerMask, meshRenderingLayers);
        #endif
        if (dirVisible)
        {
            color += CL_DirectLight(m, s, dirLight, inputData, aoFactor.directAmbientOcclusion);
        }
    }
    #endif
    LIGHT_LOOP_BEGIN(pixelLightCount)
        Light light = GetAdditionalLight(lightIndex, inputData.positionWS, shadowMask);
        bool visible = true;
        #if defined(_LIGHT_LAYERS)
        visible = IsMatchingLightLayer(light.layerMask, meshRenderingLayers);
        #endif
        if (visible)
        {
            color += CL_DirectLight(m, s, light, inputData, aoFactor.directAmbientOcclusion);
            #if defined(CL_MODEL_ADDITIONAL_LIGHT_TERM)
            color += CL_ModelAdditionalLightTerm(m, s, light, lightIndex, inputData);
            #endif
        }
    LIGHT_LOOP_END
    #endif

    #if defined(_ADDITIONAL_LIGHTS_VERTEX)
    color += inputData.vertexLighting * s.BaseColor * CL_PremultiplyDiffuse(s.Alpha);
    #endif
    return color;
}

half4 CL_ForwardFragment(CustomLitFragment f, CustomLitSurface s)
{
    InputData inputData = CL_InitializeInputData(f, CL_SurfaceNormalTS(s));
    half3 color = CalculateLighting(s, inputData) + s.Emission;
    color = MixFog(color, inputData.fogCoord);
    return half4(color, s.Alpha);
}
