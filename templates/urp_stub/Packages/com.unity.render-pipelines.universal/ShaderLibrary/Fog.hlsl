// CustomLit URP compile-check stub (not Unity code).
// URP 17.1+: the forward pass gets its fog keywords from this file (#include_with_pragmas)
// instead of '#pragma multi_compile_fog'. With the default project setting it is
// multi_compile_fog (_ FOG_LINEAR FOG_EXP FOG_EXP2); with the dynamic-branch setting it is
// '#pragma dynamic_branch _ FOG_LINEAR FOG_EXP FOG_EXP2' (no variants).
#ifndef CUSTOMLIT_STUB_FOG_PRAGMAS_INCLUDED
#define CUSTOMLIT_STUB_FOG_PRAGMAS_INCLUDED
#include "CustomLitStub/Version.hlsl"
#if !CUSTOMLIT_URP_171_OR_NEWER
#error "ShaderLibrary/Fog.hlsl does not exist before URP 17.1"
#endif
#include "Packages/com.unity.render-pipelines.universal-config/Runtime/ShaderConfig.cs.hlsl"
#endif
