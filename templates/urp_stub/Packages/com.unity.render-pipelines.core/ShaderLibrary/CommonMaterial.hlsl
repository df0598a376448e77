// CustomLit URP compile-check stub (not Unity code). core RP CommonMaterial.hlsl subset.
#ifndef CUSTOMLIT_STUB_COMMON_MATERIAL_INCLUDED
#define CUSTOMLIT_STUB_COMMON_MATERIAL_INCLUDED
#include "Packages/com.unity.render-pipelines.core/ShaderLibrary/Common.hlsl"
real PerceptualRoughnessToRoughness(real perceptualRoughness) { return perceptualRoughness * perceptualRoughness; }
real RoughnessToPerceptualRoughness(real roughness) { return sqrt(roughness); }
real PerceptualSmoothnessToPerceptualRoughness(real perceptualSmoothness) { return 1.0 - perceptualSmoothness; }
real PerceptualRoughnessToMipmapLevel(real perceptualRoughness) { return perceptualRoughness * 6.0; }
#endif
