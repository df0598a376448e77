// What URP's Core API macros (D3D11.hlsl / GLCore.hlsl) expand to, for executing the generated
// HLSL inside the project: glslang's HLSL front end compiles the library, the preview runtime
// printed as HLSL and the pass to SPIR-V, and SPIRV-Cross turns that into GLSL for the GL context.
#define TEXTURE2D(n) Texture2D n
#define TEXTURE2D_SHADOW(n) Texture2D n
#define TEXTURECUBE(n) TextureCube n
#define SAMPLER(n) SamplerState n
#define SAMPLER_CMP(n) SamplerComparisonState n
#define SAMPLE_TEXTURE2D(t, s, uv) t.Sample(s, uv)
#define SAMPLE_TEXTURE2D_LOD(t, s, uv, l) t.SampleLevel(s, uv, l)
#define SAMPLE_TEXTURE2D_SHADOW(t, s, c) t.SampleCmpLevelZero(s, (c).xy, (c).z)
#define SAMPLE_TEXTURECUBE_LOD(t, s, d, l) t.SampleLevel(s, d, l)
#define TEXTURE2D_ARRAY(n) Texture2DArray n
#define TEXTURE3D(n) Texture3D n
#define SAMPLE_TEXTURECUBE(t, s, d) t.Sample(s, d)
#define SAMPLE_TEXTURECUBE_BIAS(t, s, d, b) t.SampleBias(s, d, b)
#define SAMPLE_TEXTURE2D_ARRAY(t, s, uv, i) t.Sample(s, float3(uv, i))
#define SAMPLE_TEXTURE2D_ARRAY_LOD(t, s, uv, i, l) t.SampleLevel(s, float3(uv, i), l)
#define SAMPLE_TEXTURE2D_ARRAY_BIAS(t, s, uv, i, b) t.SampleBias(s, float3(uv, i), b)
#define SAMPLE_TEXTURE2D_ARRAY_GRAD(t, s, uv, i, dx, dy) t.SampleGrad(s, float3(uv, i), dx, dy)
#define SAMPLE_TEXTURE3D(t, s, uvw) t.Sample(s, uvw)
#define SAMPLE_TEXTURE3D_LOD(t, s, uvw, l) t.SampleLevel(s, uvw, l)
// URP's light loop (RealtimeLights.hlsl / Core.hlsl): a walk of the pixel's cluster under
// Forward+, whose local indices follow the directional lights, skipping Subtractive-baked
// lights; otherwise the per-object loop over the count.
#if defined(LIGHTMAP_ON) && defined(LIGHTMAP_SHADOW_MIXING)
#define CL_FORWARD_PLUS_SUBTRACTIVE_LIGHT_CHECK if (_AdditionalLightsColor[lightIndex].a > 0.0) continue;
#else
#define CL_FORWARD_PLUS_SUBTRACTIVE_LIGHT_CHECK
#endif
#if defined(_FORWARD_PLUS) || defined(_CLUSTER_LIGHT_LOOP)
#define LIGHT_LOOP_BEGIN(lightCount) { uint lightIndex; \
    ClusterIterator _urp_internal_clusterIterator = ClusterInit(inputData.normalizedScreenSpaceUV, inputData.positionWS, 0); \
    while (ClusterNext(_urp_internal_clusterIterator, lightIndex)) { \
        lightIndex += URP_FP_DIRECTIONAL_LIGHTS_COUNT; \
        CL_FORWARD_PLUS_SUBTRACTIVE_LIGHT_CHECK
#define LIGHT_LOOP_END } }
#else
#define LIGHT_LOOP_BEGIN(lightCount) for (uint lightIndex = 0u; lightIndex < (lightCount); ++lightIndex) {
#define LIGHT_LOOP_END }
#endif
