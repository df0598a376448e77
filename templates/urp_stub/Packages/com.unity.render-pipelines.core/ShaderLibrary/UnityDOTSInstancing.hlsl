// CustomLit URP compile-check stub (not Unity code).
// The DOTS instancing property block with core RP's macro names and parameter lists: a
// property's metadata word per UNITY_DOTS_INSTANCED_PROP in a cbuffer named for the block, and
// UNITY_ACCESS_DOTS_INSTANCED_PROP_WITH_DEFAULT loading the instance's value from
// unity_DOTSInstanceData where the metadata's high bit says it is overridden, else the
// material's value of the same name. Only float, float2-4 and int properties are modelled.
#ifndef CUSTOMLIT_STUB_UNITY_DOTS_INSTANCING_INCLUDED
#define CUSTOMLIT_STUB_UNITY_DOTS_INSTANCING_INCLUDED

#if defined(UNITY_DOTS_INSTANCING_ENABLED)
ByteAddressBuffer unity_DOTSInstanceData;

#define UNITY_DOTS_INSTANCING_START(name)       cbuffer UnityDOTSInstancing_##name {
#define UNITY_DOTS_INSTANCING_END(name)         };
#define UNITY_DOTS_INSTANCED_PROP(type, var)    uint unity_DOTSInstancingMetadata_##var;

uint CL_StubDOTSAddress(uint metadata) { return (metadata & 0x7FFFFFFF) + unity_InstanceID * 16; }
float CL_StubDOTSLoad_float(uint m, float d) { return (m & 0x80000000) ? asfloat(unity_DOTSInstanceData.Load(CL_StubDOTSAddress(m))) : d; }
float2 CL_StubDOTSLoad_float2(uint m, float2 d) { return (m & 0x80000000) ? asfloat(unity_DOTSInstanceData.Load2(CL_StubDOTSAddress(m))) : d; }
float3 CL_StubDOTSLoad_float3(uint m, float3 d) { return (m & 0x80000000) ? asfloat(unity_DOTSInstanceData.Load3(CL_StubDOTSAddress(m))) : d; }
float4 CL_StubDOTSLoad_float4(uint m, float4 d) { return (m & 0x80000000) ? asfloat(unity_DOTSInstanceData.Load4(CL_StubDOTSAddress(m))) : d; }
int CL_StubDOTSLoad_int(uint m, int d) { return (m & 0x80000000) ? asint(unity_DOTSInstanceData.Load(CL_StubDOTSAddress(m))) : d; }

#define UNITY_ACCESS_DOTS_INSTANCED_PROP_WITH_DEFAULT(type, var) CL_StubDOTSLoad_##type(unity_DOTSInstancingMetadata_##var, var)
#endif

#endif // CUSTOMLIT_STUB_UNITY_DOTS_INSTANCING_INCLUDED
