// CustomLit URP compile-check stub (not Unity code). The rendering debugger is not modelled.
#ifndef CUSTOMLIT_STUB_DEBUGGING3D_INCLUDED
#define CUSTOMLIT_STUB_DEBUGGING3D_INCLUDED
#define SETUP_DEBUG_TEXTURE_DATA(inputData, uv)
#endif
