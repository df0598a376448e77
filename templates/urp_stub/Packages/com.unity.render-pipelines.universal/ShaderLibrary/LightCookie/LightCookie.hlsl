// CustomLit URP compile-check stub (not Unity code). Light cookies are not modelled
// (URP applies them inside GetAdditionalLight / GetMainLight under _LIGHT_COOKIES).
#ifndef CUSTOMLIT_STUB_LIGHT_COOKIE_INCLUDED
#define CUSTOMLIT_STUB_LIGHT_COOKIE_INCLUDED
#endif
