// CustomLit URP compile-check stub (not Unity code).
// core RP ProbeVolume.hlsl (URP 17+, included under PROBE_VOLUMES_L1/L2). What matters
// for compiling user code is USE_APV_PROBE_OCCLUSION, which decides whether
// SAMPLE_GI / OUTPUT_SH4 use their probe-occlusion arguments.
#ifndef CUSTOMLIT_STUB_PROBE_VOLUME_INCLUDED
#define CUSTOMLIT_STUB_PROBE_VOLUME_INCLUDED
#include "Packages/com.unity.render-pipelines.core/ShaderLibrary/Common.hlsl"

#ifndef USE_APV_PROBE_OCCLUSION
#if !defined(LIGHTMAP_ON) && (defined(PROBE_VOLUMES_L1) || defined(PROBE_VOLUMES_L2)) && (defined(LIGHTMAP_SHADOW_MIXING) || defined(SHADOWS_SHADOWMASK))
#define USE_APV_PROBE_OCCLUSION 1
#endif
#endif

#endif
