// CustomLit URP compile-check stub (not Unity code). core RP Color.hlsl subset.
#ifndef CUSTOMLIT_STUB_COLOR_INCLUDED
#define CUSTOMLIT_STUB_COLOR_INCLUDED
#include "Packages/com.unity.render-pipelines.core/ShaderLibrary/Common.hlsl"
real3 LinearToSRGB(real3 c) { return pow(max(c, 0.0), 1.0 / 2.2); }
real3 SRGBToLinear(real3 c) { return pow(max(c, 0.0), 2.2); }
real Luminance(real3 linearRgb) { return dot(linearRgb, real3(0.2126729, 0.7151522, 0.0721750)); }
#endif
