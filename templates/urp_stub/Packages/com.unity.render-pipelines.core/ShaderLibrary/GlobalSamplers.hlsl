// CustomLit URP compile-check stub (not Unity code). core RP inline samplers.
#ifndef CUSTOMLIT_STUB_GLOBAL_SAMPLERS_INCLUDED
#define CUSTOMLIT_STUB_GLOBAL_SAMPLERS_INCLUDED
SamplerState sampler_PointClamp;
SamplerState sampler_LinearClamp;
SamplerState sampler_PointRepeat;
SamplerState sampler_LinearRepeat;
#endif
