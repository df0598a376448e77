// Unlit: the surface colour as is, with fog. It still gets the CustomLit passes (shadow
// casting, depth, depth-normals, meta), which Shader Graph's Unlit target handles too, but no
// light or shadow keywords: an unlit surface has no use for those variants.

half3 CalculateLighting(CustomLitSurface s, InputData inputData)
{
    return s.BaseColor;
}

half4 CL_ForwardFragment(CustomLitFragment f, CustomLitSurface s)
{
    InputData inputData;
    inputData.positionWS = f.positionWS;
    inputData.fogCoord = InitializeInputDataFog(float4(f.positionWS, 1.0), f.fogFactor);
    // URP's UniversalFragmentUnlit premultiplies the whole colour (all of it is "diffuse").
    half3 color = MixFog(CalculateLighting(s, inputData) * CL_PremultiplyDiffuse(s.Alpha), inputData.fogCoord);
    return half4(color, s.Alpha);
}
