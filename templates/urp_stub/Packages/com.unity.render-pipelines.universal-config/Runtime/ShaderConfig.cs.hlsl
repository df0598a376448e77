// CustomLit URP compile-check stub (not Unity code).
// Stand-in for URP's generated universal-config ShaderConfig.cs.hlsl (default values).
#ifndef CUSTOMLIT_STUB_UNIVERSAL_SHADER_CONFIG_INCLUDED
#define CUSTOMLIT_STUB_UNIVERSAL_SHADER_CONFIG_INCLUDED
#define MAX_VISIBLE_LIGHT_COUNT_LOW_END_MOBILE (16)
#define MAX_VISIBLE_LIGHT_COUNT_MOBILE (32)
#define MAX_VISIBLE_LIGHT_COUNT_DESKTOP (256)
// URP 17.1 Fog.hlsl: 0 = fog keywords are multi_compile (the default project setting).
#define USE_DYNAMIC_BRANCH_FOG_KEYWORD (0)
#endif
