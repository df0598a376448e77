// CustomLit URP compile-check stub (not Unity code).
// URP's DOTS.hlsl is included with #include_with_pragmas (URP 14 and 17) and declares:
//   #pragma multi_compile _ DOTS_INSTANCING_ON
//   #pragma target 4.5 DOTS_INSTANCING_ON   (3.5 on Android / WebGL / UWP)
// A compile checker selects the variant with -DDOTS_INSTANCING_ON instead.
#ifndef UNIVERSAL_DOTS_PRAGMAS_INCLUDED
#define UNIVERSAL_DOTS_PRAGMAS_INCLUDED
#pragma multi_compile _ DOTS_INSTANCING_ON
#endif
