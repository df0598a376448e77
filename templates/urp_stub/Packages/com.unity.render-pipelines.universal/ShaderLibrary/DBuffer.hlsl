// CustomLit URP compile-check stub (not Unity code). Decal buffer (_DBUFFER_MRT*) is not
// modelled beyond the _DBUFFER define URP derives from the keywords.
#ifndef CUSTOMLIT_STUB_DBUFFER_INCLUDED
#define CUSTOMLIT_STUB_DBUFFER_INCLUDED
#if defined(_DBUFFER_MRT1) || defined(_DBUFFER_MRT2) || defined(_DBUFFER_MRT3)
#define _DBUFFER
#endif
#endif
