// Shader Graph's nodes that sample a texture, in the shading subset. SG_Texture stands for the
// node's texture property (and samplerSG_Texture for its own sampler): nodes/texture_nodes.py
// defines each function once per texture, with the property's name in place of SG_Texture.

// Triplanar: three planar projections of the texture blended by the normal.
float4 SG_Triplanar_SG_Texture(float3 Position, float3 Normal, float Tile, float Blend)
{
    float3 uv = Position * Tile;
    float3 blend = pow(abs(Normal), Blend);
    blend /= dot(blend, float3(1.0, 1.0, 1.0));
    float4 x = SAMPLE_TEXTURE2D(SG_Texture, samplerSG_Texture, uv.zy);
    float4 y = SAMPLE_TEXTURE2D(SG_Texture, samplerSG_Texture, uv.xz);
    float4 z = SAMPLE_TEXTURE2D(SG_Texture, samplerSG_Texture, uv.xy);
    return x * blend.x + y * blend.y + z * blend.z;
}

// Triplanar with type Normal: the three unpacked normals swizzled into world space (whiteout
// blend with the surface normal), blended, and brought into tangent space.
float3 SG_TriplanarNormal_SG_Texture(float3 Position, float3 Normal, float Tile, float Blend, float3x3 tangentToWorld)
{
    float3 uv = Position * Tile;
    float3 blend = max(pow(abs(Normal), Blend), 0.0);
    blend /= (blend.x + blend.y + blend.z);
    float3 x = UnpackNormal(SAMPLE_TEXTURE2D(SG_Texture, samplerSG_Texture, uv.zy));
    float3 y = UnpackNormal(SAMPLE_TEXTURE2D(SG_Texture, samplerSG_Texture, uv.xz));
    float3 z = UnpackNormal(SAMPLE_TEXTURE2D(SG_Texture, samplerSG_Texture, uv.xy));
    x = float3(x.xy + Normal.zy, abs(x.z) * Normal.x);
    y = float3(y.xy + Normal.xz, abs(y.z) * Normal.y);
    z = float3(z.xy + Normal.xy, abs(z.z) * Normal.z);
    float3 world = normalize(x.zyx * blend.x + y.xzy * blend.y + z.xyz * blend.z);
    return mul(tangentToWorld, world);
}

// Parallax Mapping: core's ParallaxMappingChannel, one step (ParallaxOffset1Step).
float2 SG_ParallaxOffset_SG_Texture(float2 uv, float amplitude, float3 viewDirTS, float4 channel)
{
    float height = dot(SAMPLE_TEXTURE2D(SG_Texture, samplerSG_Texture, uv), channel);
    height = height * amplitude - amplitude / 2.0;
    float3 v = normalize(viewDirTS);
    v.z += 0.42;
    return height * (v.xy / v.z);
}

float SG_HeightAt_SG_Texture(float2 uv, float lod, float4 channel)
{
    return dot(SAMPLE_TEXTURE2D_LOD(SG_Texture, samplerSG_Texture, uv, lod), channel);
}

// Parallax Occlusion Mapping: core's PerPixelDisplacement.hlsl ParallaxOcclusionMapping (a linear
// search of numSteps, then three secant steps), returning (the UV offset, the height found).
float3 SG_ParallaxOcclusion_SG_Texture(float lod, float lodThreshold, int numSteps, float3 viewDirTS, float2 uv,
                                       float4 channel)
{
    float stepSize = 1.0 / float(numSteps);
    float2 texOffsetPerStep = stepSize * (viewDirTS.xy / -viewDirTS.z);
    float2 texOffsetCurrent = float2(0.0, 0.0);
    float prevHeight = SG_HeightAt_SG_Texture(uv + texOffsetCurrent, lod, channel);
    texOffsetCurrent += texOffsetPerStep;
    float currHeight = SG_HeightAt_SG_Texture(uv + texOffsetCurrent, lod, channel);
    float rayHeight = 1.0 - stepSize;
    for (int stepIndex = 0; stepIndex < 256; stepIndex++)
    {
        if (stepIndex >= numSteps || currHeight > rayHeight)
        {
            break;
        }
        prevHeight = currHeight;
        rayHeight -= stepSize;
        texOffsetCurrent += texOffsetPerStep;
        currHeight = SG_HeightAt_SG_Texture(uv + texOffsetCurrent, lod, channel);
    }
    float pt0 = rayHeight + stepSize;
    float pt1 = rayHeight;
    float delta0 = pt0 - prevHeight;
    float delta1 = pt1 - currHeight;
    float2 offset = float2(0.0, 0.0);
    for (int i = 0; i < 3; i++)
    {
        float intersectionHeight = (pt0 * delta1 - pt1 * delta0) / (delta1 - delta0);
        offset = (1.0 - intersectionHeight) * texOffsetPerStep * float(numSteps);
        currHeight = SG_HeightAt_SG_Texture(uv + offset, lod, channel);
        float delta = intersectionHeight - currHeight;
        if (delta >= -0.01 && delta <= 0.01)
        {
            break;
        }
        if (delta < 0.0)
        {
            delta1 = delta;
            pt1 = intersectionHeight;
        }
        else
        {
            delta0 = delta;
            pt0 = intersectionHeight;
        }
    }
    offset *= (1.0 - saturate(lod - lodThreshold));
    return float3(offset, currHeight);
}
