// CustomLit URP compile-check stub (not Unity code).
// URP ShaderLibrary/Clustering.hlsl: the cluster iterator behind LIGHT_LOOP_BEGIN.
#ifndef UNIVERSAL_CLUSTERING_INCLUDED
#define UNIVERSAL_CLUSTERING_INCLUDED

#include "Packages/com.unity.render-pipelines.universal/ShaderLibrary/Input.hlsl"

#if CUSTOMLIT_STUB_CLUSTERED
#define URP_FP_DISABLE_ZBINNING 0
#define URP_FP_DISABLE_TILING 0

struct ClusterIterator
{
    uint tileOffset;
    uint zBinOffset;
    uint tileMask;
    uint entityIndexNextMax; // next light index (low 16 bits), max light index (high 16 bits)
};

ClusterIterator ClusterInit(float2 normalizedScreenSpaceUV, float3 positionWS, int headerIndex)
{
    ClusterIterator state = (ClusterIterator)0;
    uint2 tileId = uint2(normalizedScreenSpaceUV * URP_FP_TILE_SCALE);
    state.tileOffset = tileId.y * URP_FP_TILE_COUNT_X + tileId.x;
    state.zBinOffset = uint(max(positionWS.z * URP_FP_ZBIN_SCALE + URP_FP_ZBIN_OFFSET, 0.0));
    state.entityIndexNextMax = uint(headerIndex);
    return state;
}

bool ClusterNext(inout ClusterIterator it, out uint entityIndex)
{
    entityIndex = it.entityIndexNextMax & 0xFFFFu;
    it.entityIndexNextMax += 1u;
    return entityIndex < (it.entityIndexNextMax >> 16);
}
#endif

#endif // UNIVERSAL_CLUSTERING_INCLUDED
