// CustomLit URP compile-check stub (not Unity code). Placeholder for core RP ImageBasedLighting.hlsl.
#ifndef CUSTOMLIT_STUB_IMAGE_BASED_LIGHTING_INCLUDED
#define CUSTOMLIT_STUB_IMAGE_BASED_LIGHTING_INCLUDED
#include "Packages/com.unity.render-pipelines.core/ShaderLibrary/CommonMaterial.hlsl"
#endif
