// CustomLit URP compile-check stub (not Unity code).
// Instancing / stereo macros with core RP's names and parameter lists. Under
// INSTANCING_ON or DOTS_INSTANCING_ON the instance-ID macros expand to real
// struct members, so a Varyings struct without UNITY_VERTEX_INPUT_INSTANCE_ID
// fails UNITY_TRANSFER_INSTANCE_ID here exactly as it does in Unity.
#ifndef CUSTOMLIT_STUB_UNITY_INSTANCING_INCLUDED
#define CUSTOMLIT_STUB_UNITY_INSTANCING_INCLUDED

#if defined(INSTANCING_ON)
    #define UNITY_INSTANCING_ENABLED
#endif
#if defined(DOTS_INSTANCING_ON)
    #define UNITY_DOTS_INSTANCING_ENABLED
#endif

#if defined(UNITY_INSTANCING_ENABLED) || defined(UNITY_DOTS_INSTANCING_ENABLED) || defined(UNITY_PROCEDURAL_INSTANCING_ENABLED) || defined(UNITY_STEREO_INSTANCING_ENABLED)
    #define UNITY_ANY_INSTANCING_ENABLED 1
#else
    #define UNITY_ANY_INSTANCING_ENABLED 0
#endif

#if UNITY_ANY_INSTANCING_ENABLED
    #define DEFAULT_UNITY_VERTEX_INPUT_INSTANCE_ID uint instanceID : SV_InstanceID;
    #define UNITY_GET_INSTANCE_ID(input) input.instanceID
    static uint unity_InstanceID;
    void UnitySetupInstanceID(uint inputInstanceID) { unity_InstanceID = inputInstanceID; }
    #define DEFAULT_UNITY_SETUP_INSTANCE_ID(input) { UnitySetupInstanceID(UNITY_GET_INSTANCE_ID(input)); }
    #define UNITY_TRANSFER_INSTANCE_ID(input, output) output.instanceID = UNITY_GET_INSTANCE_ID(input)
#else
    #define DEFAULT_UNITY_VERTEX_INPUT_INSTANCE_ID
    #define DEFAULT_UNITY_SETUP_INSTANCE_ID(input)
    #define UNITY_TRANSFER_INSTANCE_ID(input, output)
#endif

#define UNITY_VERTEX_INPUT_INSTANCE_ID DEFAULT_UNITY_VERTEX_INPUT_INSTANCE_ID
#define UNITY_SETUP_INSTANCE_ID(input) DEFAULT_UNITY_SETUP_INSTANCE_ID(input)

// Stereo (single-pass instanced / multiview) is not modelled: these expand to nothing,
// as they do in every non-XR variant.
#define UNITY_VERTEX_OUTPUT_STEREO
#define UNITY_INITIALIZE_VERTEX_OUTPUT_STEREO(output)
#define UNITY_TRANSFER_VERTEX_OUTPUT_STEREO(input, output)
#define UNITY_SETUP_STEREO_EYE_INDEX_POST_VERTEX(input)

// Per-instance property buffers, in core RP's array form: a cbuffer holding an array of one
// struct per instance, read at unity_InstanceID (so a property may also be a UnityPerMaterial
// member of the same name, as Shader Graph's per-instance properties are).
#define UNITY_INSTANCED_ARRAY_SIZE              500
#define UNITY_INSTANCING_BUFFER_START(buf)      CBUFFER_START(UnityInstancing_##buf) struct {
#define UNITY_INSTANCING_BUFFER_END(arr)        } arr##Array[UNITY_INSTANCED_ARRAY_SIZE]; CBUFFER_END
#define UNITY_DEFINE_INSTANCED_PROP(type, var)  type var;
#define UNITY_ACCESS_INSTANCED_PROP(arr, var)   arr##Array[unity_InstanceID].var

#include "Packages/com.unity.render-pipelines.core/ShaderLibrary/UnityDOTSInstancing.hlsl"

#endif // CUSTOMLIT_STUB_UNITY_INSTANCING_INCLUDED
