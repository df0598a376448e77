// Shader Graph's node functions, in the shading subset, as Unity's Shader Graph node docs give
// their generated code (the noise nodes with the LegacySine hash). A node spec names the ones
// it calls in extra["functions"] (defs/nodes.py); nodes/functions.py defines those and what
// they call in the graph, once however many nodes use them.

float2 SG_Rotate(float2 UV, float2 Center, float Rotation)
{
    UV -= Center;
    float s = sin(Rotation);
    float c = cos(Rotation);
    // Shader Graph's code scales the matrix by 0.5, adds 0.5, then undoes both (* 2 - 1): the
    // same matrix, one rounding apart, so it is left out.
    float2x2 rMatrix = float2x2(c, -s, s, c);
    UV.xy = mul(UV.xy, rMatrix);
    UV += Center;
    return UV;
}

float2 SG_PolarCoordinates(float2 UV, float2 Center, float RadialScale, float LengthScale)
{
    float2 delta = UV - Center;
    float radius = length(delta) * 2.0 * RadialScale;
    float angle = atan2(delta.x, delta.y) * 1.0 / 6.28 * LengthScale;
    return float2(radius, angle);
}

// Shader Graph 12+ (Unity_Flipbook_InvertY_float and its siblings): the tile index is floored
// after a small bias, and an axis that is not inverted counts tiles from 0 upwards.
float2 SG_Flipbook(float2 UV, float Width, float Height, float Tile, float2 Invert)
{
    Tile = floor(fmod(Tile + 0.00001, Width * Height));
    float2 tileCount = float2(1.0, 1.0) / float2(Width, Height);
    float base = floor((Tile + 0.5) * tileCount.x);
    float tileX = Invert.x > 0.5 ? Invert.x * Width - ((Tile - Width * base) + Invert.x * 1.0) : Tile - Width * base;
    float tileY = Invert.y > 0.5 ? Invert.y * Height - (base + Invert.y * 1.0) : base;
    return (UV + float2(tileX, tileY)) * tileCount;
}

float3 SG_NormalBlendReoriented(float3 A, float3 B)
{
    float3 t = A.xyz + float3(0.0, 0.0, 1.0);
    float3 u = B.xyz * float3(-1.0, -1.0, 1.0);
    return (t / t.z) * dot(t, u) - u;
}

float SG_NoiseRandomValue(float2 uv)
{
    return frac(sin(dot(uv, float2(12.9898, 78.233))) * 43758.5453);
}

float SG_NoiseInterpolate(float a, float b, float t)
{
    return (1.0 - t) * a + (t * b);
}

float SG_ValueNoise(float2 uv)
{
    float2 i = floor(uv);
    float2 f = frac(uv);
    f = f * f * (3.0 - 2.0 * f);
    float2 c0 = i + float2(0.0, 0.0);
    float2 c1 = i + float2(1.0, 0.0);
    float2 c2 = i + float2(0.0, 1.0);
    float2 c3 = i + float2(1.0, 1.0);
    float r0 = SG_NoiseRandomValue(c0);
    float r1 = SG_NoiseRandomValue(c1);
    float r2 = SG_NoiseRandomValue(c2);
    float r3 = SG_NoiseRandomValue(c3);
    float bottomOfGrid = SG_NoiseInterpolate(r0, r1, f.x);
    float topOfGrid = SG_NoiseInterpolate(r2, r3, f.x);
    return SG_NoiseInterpolate(bottomOfGrid, topOfGrid, f.y);
}

float SG_SimpleNoise(float2 UV, float Scale)
{
    float t = 0.0;
    for (int octave = 0; octave < 3; octave++)
    {
        float freq = pow(2.0, float(octave));
        float amp = pow(0.5, float(3 - octave));
        t += SG_ValueNoise(float2(UV.x * Scale / freq, UV.y * Scale / freq)) * amp;
    }
    return t;
}

float2 SG_GradientNoiseDir(float2 p)
{
    p = fmod(p, 289.0);
    float x = fmod((34.0 * p.x + 1.0) * p.x, 289.0) + p.y;
    x = fmod((34.0 * x + 1.0) * x, 289.0);
    x = frac(x / 41.0) * 2.0 - 1.0;
    return normalize(float2(x - floor(x + 0.5), abs(x) - 0.5));
}

float SG_GradientNoise(float2 UV, float Scale)
{
    float2 p = UV * Scale;
    float2 ip = floor(p);
    float2 fp = frac(p);
    float d00 = dot(SG_GradientNoiseDir(ip), fp);
    float d01 = dot(SG_GradientNoiseDir(ip + float2(0.0, 1.0)), fp - float2(0.0, 1.0));
    float d10 = dot(SG_GradientNoiseDir(ip + float2(1.0, 0.0)), fp - float2(1.0, 0.0));
    float d11 = dot(SG_GradientNoiseDir(ip + float2(1.0, 1.0)), fp - float2(1.0, 1.0));
    fp = fp * fp * fp * (fp * (fp * 6.0 - 15.0) + 10.0);
    return lerp(lerp(d00, d01, fp.y), lerp(d10, d11, fp.y), fp.x) + 0.5;
}

float2 SG_VoronoiRandomVector(float2 UV, float offset)
{
    float2x2 m = float2x2(15.27, 47.63, 99.41, 89.98);
    UV = frac(sin(mul(UV, m)) * 46839.32);
    return float2(sin(UV.y * offset) * 0.5 + 0.5, cos(UV.x * offset) * 0.5 + 0.5);
}

// (Out, Cells): the distance to the nearest cell point and that cell's random value.
float2 SG_Voronoi(float2 UV, float AngleOffset, float CellDensity)
{
    float2 g = floor(UV * CellDensity);
    float2 f = frac(UV * CellDensity);
    float3 res = float3(8.0, 0.0, 0.0);
    for (int y = -1; y <= 1; y++)
    {
        for (int x = -1; x <= 1; x++)
        {
            float2 lattice = float2(float(x), float(y));
            float2 offset = SG_VoronoiRandomVector(lattice + g, AngleOffset);
            float d = distance(lattice + offset, f);
            if (d < res.x)
            {
                res = float3(d, offset.x, offset.y);
            }
        }
    }
    return res.xy;
}

// Shader Graph's ScreenPosition in its URP targets: ComputeScreenPos of the clip-space position,
// computed per pixel from the world position (so it holds in the vertex stage too).
float4 SG_ScreenPositionRaw(float3 positionWS)
{
    float4 positionCS = mul(unity_MatrixVP, float4(positionWS, 1.0));
    float4 o = positionCS * 0.5;
    o.xy = float2(o.x, o.y * _ProjectionParams.x) + o.w;
    o.zw = positionCS.zw;
    return o;
}

float3 SG_ObjectPosition()
{
    return float3(unity_ObjectToWorld[0].w, unity_ObjectToWorld[1].w, unity_ObjectToWorld[2].w);
}

float3 SG_ObjectScale()
{
    float3 x = float3(unity_ObjectToWorld[0].x, unity_ObjectToWorld[1].x, unity_ObjectToWorld[2].x);
    float3 y = float3(unity_ObjectToWorld[0].y, unity_ObjectToWorld[1].y, unity_ObjectToWorld[2].y);
    float3 z = float3(unity_ObjectToWorld[0].z, unity_ObjectToWorld[1].z, unity_ObjectToWorld[2].z);
    return float3(length(x), length(y), length(z));
}

// Parallax Occlusion Mapping's GetDisplacementObjectScale: the object's x and z scale, from the
// rows of the world-to-object matrix (y is 1).
float3 SG_DisplacementObjectScale()
{
    return float3(length(unity_WorldToObject[0].xyz), 1.0, length(unity_WorldToObject[2].xyz));
}

// The view matrix is a rotation and a translation, so its inverse is its transpose around the
// translation (the runtime has no inverse view matrix).
float3 SG_ViewToWorldPosition(float3 positionVS)
{
    float3 t = float3(unity_MatrixV[0].w, unity_MatrixV[1].w, unity_MatrixV[2].w);
    return mul(positionVS - t, (float3x3)unity_MatrixV);
}

float3 SG_ViewToWorldDir(float3 dirVS)
{
    return SafeNormalize(mul(dirVS, (float3x3)unity_MatrixV));
}

float3 SG_WorldToViewDir(float3 dirWS)
{
    return SafeNormalize(mul((float3x3)unity_MatrixV, dirWS));
}

// Normal From Height: the surface gradient of the height In from its screen-space derivatives
// and those of the position (Mikkelsen's bump mapping), in world space, or in tangent space
// where toTangent is 1.
float3 SG_NormalFromHeight(float In, float Strength, float3 Position, float3x3 TangentMatrix, float toTangent)
{
    float3 worldDerivativeX = ddx(Position);
    float3 worldDerivativeY = ddy(Position);
    float3 crossX = cross(TangentMatrix[2].xyz, worldDerivativeX);
    float3 crossY = cross(worldDerivativeY, TangentMatrix[2].xyz);
    float d = dot(worldDerivativeX, crossY);
    float sgn = d < 0.0 ? -1.0 : 1.0;
    float surface = sgn / max(0.000000000000001192093, abs(d));
    float dHdx = ddx(In);
    float dHdy = ddy(In);
    float3 surfGrad = surface * (dHdx * crossY + dHdy * crossX);
    float3 n = SafeNormalize(TangentMatrix[2].xyz - (Strength * surfGrad));
    return toTangent > 0.5 ? mul(TangentMatrix, n) : n;
}
