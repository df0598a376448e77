// CustomLit URP compile-check stub (not Unity code).
// URP 17.1+: keeps shaders that still use _FORWARD_PLUS / USE_FORWARD_PLUS compiling
// by aliasing them to the cluster names. (Unity also emits a #warning here; glslang has
// no #warning directive, so the stub stays silent.)
#ifndef UNIVERSAL_FORWARD_PLUS_KEYWORD_DEPRECATED_INCLUDED
#define UNIVERSAL_FORWARD_PLUS_KEYWORD_DEPRECATED_INCLUDED
#include "CustomLitStub/Version.hlsl"
#if !CUSTOMLIT_URP_171_OR_NEWER
#error "ForwardPlusKeyword.deprecated.hlsl does not exist before URP 17.1"
#endif
#if defined(_FORWARD_PLUS)
    #define USE_FORWARD_PLUS USE_CLUSTER_LIGHT_LOOP
    #define FORWARD_PLUS_SUBTRACTIVE_LIGHT_CHECK CLUSTER_LIGHT_LOOP_SUBTRACTIVE_LIGHT_CHECK
    #if !defined(_CLUSTER_LIGHT_LOOP)
        #define _CLUSTER_LIGHT_LOOP 1
    #endif
#endif
#endif
