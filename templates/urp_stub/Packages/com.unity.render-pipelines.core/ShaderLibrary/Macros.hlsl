// CustomLit URP compile-check stub (not Unity code).
// Constants and helper macros under the names core RP's Macros.hlsl uses.
#ifndef CUSTOMLIT_STUB_MACROS_INCLUDED
#define CUSTOMLIT_STUB_MACROS_INCLUDED

#define PI          3.14159265358979323846
#define TWO_PI      6.28318530717958647693
#define FOUR_PI     12.5663706143591729538
#define INV_PI      0.31830988618379067154
#define INV_TWO_PI  0.15915494309189533577
#define INV_FOUR_PI 0.07957747154594766788
#define HALF_PI     1.57079632679489661923
#define INV_HALF_PI 0.63661977236758134308

#define FLT_INF  asfloat(0x7F800000)
#define FLT_EPS  5.960464478e-8
#define FLT_MIN  1.175494351e-38
#define FLT_MAX  3.402823466e+38
#define HALF_EPS 4.8828125e-4
#define HALF_MIN 6.103515625e-5
#define HALF_MIN_SQRT 0.0078125
#define HALF_MAX 65504.0

// name##_ST must exist: the same naming contract as Unity's TRANSFORM_TEX.
#define TRANSFORM_TEX(tex, name) ((tex.xy) * name##_ST.xy + name##_ST.zw)
#define GET_TEXELSIZE_NAME(name) (name##_TexelSize)

#endif // CUSTOMLIT_STUB_MACROS_INCLUDED
