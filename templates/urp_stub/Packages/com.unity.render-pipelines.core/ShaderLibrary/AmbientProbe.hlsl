// CustomLit URP compile-check stub (not Unity code).
// core RP AmbientProbe.hlsl: since URP 17, SampleSH lives here as real3 SampleSH(real3).
#ifndef CUSTOMLIT_STUB_AMBIENT_PROBE_INCLUDED
#define CUSTOMLIT_STUB_AMBIENT_PROBE_INCLUDED
#include "Packages/com.unity.render-pipelines.core/ShaderLibrary/EntityLighting.hlsl"

real3 EvaluateAmbientProbe(real3 normalWS)
{
    return SHEvalLinearL0L1(normalWS, unity_SHAr, unity_SHAg, unity_SHAb);
}

real3 EvaluateAmbientProbeSRGB(real3 normalWS)
{
    return EvaluateAmbientProbe(normalWS);
}

real3 SampleSH(real3 normalWS)
{
    return EvaluateAmbientProbeSRGB(normalWS);
}
#endif
