// CustomLit URP compile-check stub (not Unity code). Placeholder for core RP Texture.hlsl
// (Shader Graph's UnityTexture2D wrappers are not modelled).
#ifndef CUSTOMLIT_STUB_TEXTURE_INCLUDED
#define CUSTOMLIT_STUB_TEXTURE_INCLUDED
#include "Packages/com.unity.render-pipelines.core/ShaderLibrary/Common.hlsl"
#endif
