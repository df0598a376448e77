// CustomLit URP compile-check stub (not Unity code). Foveated rendering is not modelled.
#ifndef CUSTOMLIT_STUB_FOVEATED_RENDERING_INCLUDED
#define CUSTOMLIT_STUB_FOVEATED_RENDERING_INCLUDED
#endif
