// A shared HLSL file for CustomFunction's file: and function: (see docs/format.md). Stripes calls
// Wave, which is defined below it; only what a graph calls is emitted, once.
void Stripes(float2 uv, float count, float sharpness, out float Out)
{
    Out = saturate(Wave(uv.x * count) * sharpness);
}

float Wave(float x)
{
    return 0.5 + 0.5 * sin(x * 6.2831853);
}
