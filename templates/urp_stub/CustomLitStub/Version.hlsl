// CustomLit URP compile-check stub: version selection.
// Not Unity code. Every stub header includes this file first.
//
// CUSTOMLIT_URP_VERSION selects the URP API surface being checked:
//   14  = URP 14.0.x (Unity 2022.3)
//   17  = URP 17.0.x (Unity 6000.0)
//   171 = URP 17.1.x (Unity 6000.1; _FORWARD_PLUS renamed _CLUSTER_LIGHT_LOOP)
#ifndef CUSTOMLIT_STUB_VERSION_INCLUDED
#define CUSTOMLIT_STUB_VERSION_INCLUDED

#ifndef CUSTOMLIT_URP_VERSION
#error "CustomLit URP stub: define CUSTOMLIT_URP_VERSION as 14, 17 or 171 (e.g. -DCUSTOMLIT_URP_VERSION=17)"
#endif

#if CUSTOMLIT_URP_VERSION != 14 && CUSTOMLIT_URP_VERSION != 17 && CUSTOMLIT_URP_VERSION != 171
#error "CustomLit URP stub: CUSTOMLIT_URP_VERSION must be 14, 17 or 171"
#endif

// 1 when the API of URP 17.0 (Unity 6.0) or newer is being checked.
#define CUSTOMLIT_URP_17_OR_NEWER (CUSTOMLIT_URP_VERSION >= 17)
// 1 when the API of URP 17.1 (Unity 6.1) or newer is being checked.
#define CUSTOMLIT_URP_171_OR_NEWER (CUSTOMLIT_URP_VERSION >= 171)

// glslang compiles HLSL 'half' as 32-bit float, so URP overload pairs that differ
// only by half/float (MixFog, NormalizeNormalPerPixel, ...) would be redefinitions.
// The stub declares the half overload only, unless this is set to 1 (for a
// compiler that keeps half distinct, e.g. glslang -hlsl-enable-16bit-types).
#ifndef CUSTOMLIT_STUB_DISTINCT_HALF
#define CUSTOMLIT_STUB_DISTINCT_HALF 0
#endif

#endif // CUSTOMLIT_STUB_VERSION_INCLUDED
