// CustomLit URP compile-check stub (not Unity code).
// DOTS instanced property loading is not modelled: unity_ObjectToWorld etc. stay plain
// globals (declared in UnityInput.hlsl) even with DOTS_INSTANCING_ON.
#ifndef CUSTOMLIT_STUB_UNIVERSAL_DOTS_INSTANCING_INCLUDED
#define CUSTOMLIT_STUB_UNIVERSAL_DOTS_INSTANCING_INCLUDED
#endif
