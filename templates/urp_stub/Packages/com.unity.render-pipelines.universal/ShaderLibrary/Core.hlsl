// CustomLit URP compile-check stub (not Unity code).
// Stands in for URP ShaderLibrary/Core.hlsl: the Forward+/cluster keyword handling,
// the vertex input structs and the includes a URP shader gets from Core.hlsl.
#ifndef UNIVERSAL_PIPELINE_CORE_INCLUDED
#define UNIVERSAL_PIPELINE_CORE_INCLUDED

#include "CustomLitStub/Version.hlsl"

#define FORCE_VIRTUAL_TEXTURING_OFF 1

#if CUSTOMLIT_URP_171_OR_NEWER
    // URP 17.1: _FORWARD_PLUS is deprecated and aliased to _CLUSTER_LIGHT_LOOP.
    #include "Packages/com.unity.render-pipelines.universal/ShaderLibrary/ForwardPlusKeyword.deprecated.hlsl"
    #if defined(_CLUSTER_LIGHT_LOOP)
        #define USE_CLUSTER_LIGHT_LOOP 1
    #else
        #define USE_CLUSTER_LIGHT_LOOP 0
    #endif
    #if USE_CLUSTER_LIGHT_LOOP
        #if !defined(_ADDITIONAL_LIGHTS) // URP: unconditional '#define _ADDITIONAL_LIGHTS 1' (see below)
        #define _ADDITIONAL_LIGHTS 1
        #endif
        #undef _ADDITIONAL_LIGHTS_VERTEX
    #endif
    // Stub-internal: 1 when the clustered (Forward+) light loop is compiled.
    #define CUSTOMLIT_STUB_CLUSTERED USE_CLUSTER_LIGHT_LOOP
#else
    // URP 14 / 17.0: _FORWARD_PLUS. (_CLUSTER_LIGHT_LOOP means nothing here.)
    #if defined(_FORWARD_PLUS)
        // URP defines this unconditionally; guarded so that a keyword passed as a bare
        // -D_ADDITIONAL_LIGHTS (empty in glslang, 1 in Unity) is not a redefinition error.
        #if !defined(_ADDITIONAL_LIGHTS)
        #define _ADDITIONAL_LIGHTS 1
        #endif
        #undef _ADDITIONAL_LIGHTS_VERTEX
        #define USE_FORWARD_PLUS 1
    #else
        #define USE_FORWARD_PLUS 0
    #endif
    #define CUSTOMLIT_STUB_CLUSTERED USE_FORWARD_PLUS
#endif

#include "Packages/com.unity.render-pipelines.core/ShaderLibrary/Common.hlsl"
#include "Packages/com.unity.render-pipelines.core/ShaderLibrary/Packing.hlsl"
#include "Packages/com.unity.render-pipelines.core/ShaderLibrary/Version.hlsl"
#if CUSTOMLIT_URP_17_OR_NEWER
#include "Packages/com.unity.render-pipelines.core/ShaderLibrary/GlobalSamplers.hlsl"
#endif
#include "Packages/com.unity.render-pipelines.universal/ShaderLibrary/Input.hlsl"

// Reversed-Z D3D form.
#define UNITY_Z_0_FAR_FROM_CLIPSPACE(coord) max(((1.0-(coord)/_ProjectionParams.y)*_ProjectionParams.z),0)

// Non-stereo XR texture macros.
#define SLICE_ARRAY_INDEX 0
#define TEXTURE2D_X(textureName)                                        TEXTURE2D(textureName)
#define TEXTURE2D_X_PARAM(textureName, samplerName)                     TEXTURE2D_PARAM(textureName, samplerName)
#define TEXTURE2D_X_ARGS(textureName, samplerName)                      TEXTURE2D_ARGS(textureName, samplerName)
#define TEXTURE2D_X_HALF(textureName)                                   TEXTURE2D_HALF(textureName)
#define TEXTURE2D_X_FLOAT(textureName)                                  TEXTURE2D_FLOAT(textureName)
#define LOAD_TEXTURE2D_X(textureName, unCoord2)                         LOAD_TEXTURE2D(textureName, unCoord2)
#define LOAD_TEXTURE2D_X_LOD(textureName, unCoord2, lod)                LOAD_TEXTURE2D_LOD(textureName, unCoord2, lod)
#define SAMPLE_TEXTURE2D_X(textureName, samplerName, coord2)            SAMPLE_TEXTURE2D(textureName, samplerName, coord2)
#define SAMPLE_TEXTURE2D_X_LOD(textureName, samplerName, coord2, lod)   SAMPLE_TEXTURE2D_LOD(textureName, samplerName, coord2, lod)

struct VertexPositionInputs
{
    float3 positionWS;  // World space position
    float3 positionVS;  // View space position
    float4 positionCS;  // Homogeneous clip space position
    float4 positionNDC; // Homogeneous normalized device coordinates
};

struct VertexNormalInputs
{
    real3 tangentWS;
    real3 bitangentWS;
    float3 normalWS;
};

#include "Packages/com.unity.render-pipelines.universal/ShaderLibrary/ShaderVariablesFunctions.hlsl"
#include "Packages/com.unity.render-pipelines.universal/ShaderLibrary/Deprecated.hlsl"

#endif // UNIVERSAL_PIPELINE_CORE_INCLUDED
