// CustomLit URP compile-check stub (not Unity code).
// In Unity this declares '#pragma dynamic_branch _ _FOVEATED_RENDERING_NON_UNIFORM_RASTER'
// on Metal/PS5 only; a dynamic branch adds no variants. Nothing to declare here.
#ifndef CUSTOMLIT_STUB_FOVEATED_RENDERING_KEYWORDS_INCLUDED
#define CUSTOMLIT_STUB_FOVEATED_RENDERING_KEYWORDS_INCLUDED
#endif
