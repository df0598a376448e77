// CustomLit URP compile-check stub (not Unity code).
// URP 17+ only, included with #include_with_pragmas; declares
//   #pragma multi_compile _ PROBE_VOLUMES_L1 PROBE_VOLUMES_L2
//   #pragma target 4.5 PROBE_VOLUMES_L1 / PROBE_VOLUMES_L2
#ifndef UNIVERSAL_PROBE_VOLUME_VARIANTS_INCLUDED
#define UNIVERSAL_PROBE_VOLUME_VARIANTS_INCLUDED
#include "CustomLitStub/Version.hlsl"
#if !CUSTOMLIT_URP_17_OR_NEWER
#error "ProbeVolumeVariants.hlsl does not exist in URP 14"
#endif
#pragma multi_compile _ PROBE_VOLUMES_L1 PROBE_VOLUMES_L2
#endif
