// Standard lit: URP's metallic workflow, term for term as URP's BRDF.hlsl and Lighting.hlsl
// compute it (InitializeBRDFData, DirectBRDFSpecular, LightingPhysicallyBased,
// EnvironmentBRDF, GlobalIllumination). It is the baseline every cost ratio is taken against.

// Dielectric F0 of 4% (kDielectricSpec.rgb); its alpha 0.96 = 1 - 0.04 is the diffuse share.
static const float CL_DIELECTRIC_F0 = 0.04;
static const float CL_DIELECTRIC_ONE_MINUS_F0 = 0.96;

struct CL_BRDFData
{
    half3 albedo;
    half3 diffuse;
    half3 specular;
    half reflectivity;
    half perceptualRoughness;
    half roughness;
    half roughness2;
    half grazingTerm;
    half normalizationTerm;     // roughness * 4 + 2
    half roughness2MinusOne;    // roughness^2 - 1
};

CL_BRDFData CL_InitializeBRDFData(half3 albedo, half metallic, half smoothness)
{
    CL_BRDFData b;
    half oneMinusReflectivity = CL_DIELECTRIC_ONE_MINUS_F0 - metallic * CL_DIELECTRIC_ONE_MINUS_F0;
    b.albedo = albedo;
    b.reflectivity = 1.0 - oneMinusReflectivity;
    b.diffuse = albedo * oneMinusReflectivity;
    b.specular = lerp(half3(CL_DIELECTRIC_F0, CL_DIELECTRIC_F0, CL_DIELECTRIC_F0), albedo, metallic);
    b.perceptualRoughness = 1.0 - smoothness;
    // URP's floors: roughness >= sqrt(HALF_MIN) and roughness^2 >= HALF_MIN keep half precision finite.
    b.roughness = max(b.perceptualRoughness * b.perceptualRoughness, HALF_MIN_SQRT);
    b.roughness2 = max(b.roughness * b.roughness, HALF_MIN);
    b.grazingTerm = saturate(smoothness + b.reflectivity);
    b.normalizationTerm = b.roughness * 4.0 + 2.0;
    b.roughness2MinusOne = b.roughness2 - 1.0;
    return b;
}

// GGX NDF times a visibility/Fresnel approximation (Lagarde's LoH form), in URP units (pi * f).
half CL_DirectBRDFSpecular(CL_BRDFData b, half3 normalWS, half3 lightDirectionWS, half3 viewDirectionWS)
{
    float3 halfDir = SafeNormalize(float3(lightDirectionWS) + float3(viewDirectionWS));
    float cosNH = dot(float3(normalWS), halfDir);
    float NoH = saturate(cosNH);
    half LoH = saturate(dot(float3(lightDirectionWS), halfDir));
    // URP's d = NoH^2 (roughness2 - 1) + 1.00001, rearranged as (1 - NoH^2) + NoH^2 roughness2
    // + 0.00001 with 1 - NoH^2 = |N x H|^2 (Filament's trick): the same value, but without the
    // cancellation that costs float32 its last digits at the peak of a sharp highlight.
    // 0.00001 keeps d > 0 when roughness2 -> 0 and NoH -> 1.
    float3 NxH = cross(float3(normalWS), halfDir);
    float oneMinusNoH2 = cosNH > 0.0 ? dot(NxH, NxH) : 1.0;
    float d = oneMinusNoH2 + NoH * NoH * b.roughness2 + 0.00001;
    half LoH2 = LoH * LoH;
    half specularTerm = b.roughness2 / ((d * d) * max(0.1, LoH2) * b.normalizationTerm);
    // URP's guard where real is half (mobile): a smooth highlight reaches ~6e4, so one light's
    // specular times its colour would overflow half; URP clamps it to 1000 (HALF_MAX over twice the
    // mobile light count) after taking off HALF_MIN. CL_REAL_IS_HALF is URP's REAL_IS_HALF (the
    // lighting include defines it from URP's macro; the half probe defines it).
    #if defined(CL_REAL_IS_HALF)
    specularTerm = specularTerm - HALF_MIN;
    specularTerm = clamp(specularTerm, 0.0, 1000.0);
    #endif
    return specularTerm;
}

half3 CL_LightingPhysicallyBased(CL_BRDFData b, Light light, half3 normalWS, half3 viewDirectionWS)
{
    half NdotL = saturate(dot(normalWS, light.direction));
    half3 radiance = light.color * (light.distanceAttenuation * light.shadowAttenuation * NdotL);
    half3 brdf = b.diffuse + b.specular * CL_DirectBRDFSpecular(b, normalWS, light.direction, viewDirectionWS);
    return brdf * radiance;
}

half3 CL_EnvironmentBRDF(CL_BRDFData b, half3 indirectDiffuse, half3 indirectSpecular, half fresnelTerm)
{
    half3 c = indirectDiffuse * b.diffuse;
    float surfaceReduction = 1.0 / (b.roughness2 + 1.0);
    c += indirectSpecular * (surfaceReduction * lerp(b.specular, half3(b.grazingTerm, b.grazingTerm, b.grazingTerm),
                                                     fresnelTerm));
    return c;
}

half3 CL_GlobalIllumination(CL_BRDFData b, half3 bakedGI, half occlusion, float3 positionWS, half3 normalWS,
                            half3 viewDirectionWS, float2 normalizedScreenSpaceUV)
{
    half3 reflectVector = reflect(-viewDirectionWS, normalWS);
    half NoV = saturate(dot(normalWS, viewDirectionWS));
    half oneMinusNoV = 1.0 - NoV;
    half fresnelTerm = oneMinusNoV * oneMinusNoV * oneMinusNoV * oneMinusNoV;
    half3 indirectDiffuse = bakedGI;
    // The screen-space UV form: the only one that exists under Forward+ (it reads the probe atlas).
    half3 indirectSpecular = GlossyEnvironmentReflection(reflectVector, positionWS, b.perceptualRoughness, 1.0,
                                                         normalizedScreenSpaceUV);
    return CL_EnvironmentBRDF(b, indirectDiffuse, indirectSpecular, fresnelTerm) * occlusion;
}

// ---- Model interface ---------------------------------------------------------------------
struct CL_ModelData
{
    CL_BRDFData brdf;
};

CL_ModelData CL_ModelSetup(CustomLitSurface s, InputData inputData)
{
    CL_ModelData m;
    m.brdf = CL_InitializeBRDFData(s.BaseColor, s.Metallic, s.Smoothness);
    m.brdf.diffuse *= CL_PremultiplyDiffuse(s.Alpha);  // URP's InitializeBRDFData under _ALPHAPREMULTIPLY_ON
    return m;
}

half3 CL_ModelDirect(CL_ModelData m, CustomLitSurface s, Light light, InputData inputData)
{
    return CL_LightingPhysicallyBased(m.brdf, light, inputData.normalWS, inputData.viewDirectionWS);
}

half3 CL_ModelIndirect(CL_ModelData m, CustomLitSurface s, InputData inputData, half occlusion)
{
    return CL_GlobalIllumination(m.brdf, inputData.bakedGI, occlusion, inputData.positionWS, inputData.normalWS,
                                 inputData.viewDirectionWS, inputData.normalizedScreenSpaceUV);
}
