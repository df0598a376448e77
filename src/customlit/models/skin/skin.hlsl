// Skin: Penner's pre-integrated subsurface scattering (GPU Pro 2, 2011) for the diffuse, URP's
// GGX for the specular, and deep scattering (Jimenez et al. 2010) through the main light's
// shadow map. docs/skin.md.
//
// Diffuse = BaseColor * LUT(N.L * 0.5 + 0.5, curvature): the table (models/skin/lut.py, the
// model's _SkinLUT texture) holds the light a ring of radius r receives through the skin's
// diffusion profile, with 1/r = curvature per mm. Options: lut: <size> (the texture) or fit
// (Simon Yeung's analytic curves, no texture: CL_SKIN_LUT_FIT).

// ---- Diffuse: the pre-integrated table ------------------------------------------------------

#if defined(CL_SKIN_LUT_FIT)
// Yeung's fit, for x = N.L*0.5+0.5 and his curvature c in [0, 1] (r = 16 mm .. 2 mm, linear in
// 1/r). Our v is 1/r per mm, so c = saturate((v - 1/16) / (1/2 - 1/16)).
static const float CL_SKIN_FIT_INV_R_MIN = 0.0625;  // 1/16 mm: his flattest curve
static const float CL_SKIN_FIT_INV_R_MAX = 0.5;     // 1/2 mm: his most curved

// High curvature: a quadratic toe (each channel starting later) lerped into a steep line.
float3 CL_SkinFitCurved(float x)
{
    float3 toeStart = float3(0.0, 0.36, 0.36);   // range min + offset
    float3 toeWidth = float3(1.0, 0.4, 0.4);     // range max - range min
    float3 t = saturate((float3(x, x, x) - toeStart) / toeWidth);
    float3 toe = t * t * float3(0.65, 0.5, 0.9);
    toe.x += 0.045;
    toe.z *= t.z;
    float3 steep = saturate(float3(1.75, 2.0, 1.97) * (x - 1.0) + 0.99);
    float3 blendStart = float3(0.0, 0.35, 0.35);
    float3 blendWidth = float3(1.0, 0.35, 0.25);
    float3 b = saturate((float3(x, x, x) - blendStart) / blendWidth);
    return lerp(toe, steep, b * b);
}

// Low curvature: nearly Lambert, a line through (1, 0.99).
float3 CL_SkinFitFlat(float x)
{
    return saturate(float3(1.95, 2.0, 2.0) * (x - 1.0) + float3(0.99, 0.99, 1.0));
}

float3 CL_SkinScattering(float cosNL, float curvature)
{
    float x = cosNL * 0.5 + 0.5;
    float c = saturate((curvature - CL_SKIN_FIT_INV_R_MIN) / (CL_SKIN_FIT_INV_R_MAX - CL_SKIN_FIT_INV_R_MIN));
    float radius = 1.0 / (CL_SKIN_FIT_INV_R_MIN + c * (CL_SKIN_FIT_INV_R_MAX - CL_SKIN_FIT_INV_R_MIN));
    float q = 1.0 - (radius - 2.0) / 14.0;     // 1 at 2 mm, 0 at 16 mm
    float q2 = q * q;
    return lerp(CL_SkinFitFlat(x), CL_SkinFitCurved(x), q2 * q2);
}
#else
// The table's end samples sit on the ends of both coordinates (u = N.L*0.5+0.5 = 0 and 1, v = 0
// and 1), so a texel centre falls on N.L = 0 for odd widths and nothing is clamped: sample at
// x (1 - 1/size) + 0.5/size. Read at mip 0: the light loop is a dynamic loop (no derivatives).
float3 CL_SkinScattering(float cosNL, float curvature)
{
    float2 x = float2(cosNL * 0.5 + 0.5, saturate(curvature));
    float2 uv = x * (1.0 - _SkinLUT_TexelSize.xy) + 0.5 * _SkinLUT_TexelSize.xy;
    // saturate: the table holds [0, 1]; a missing or wrong texture (Unity's white, an HDR image)
    // then still scatters at most the light that arrives.
    return saturate(SAMPLE_TEXTURE2D_LOD(_SkinLUT, sampler_SkinLUT, uv, 0.0).rgb);
}
#endif

// ---- Specular: URP's DirectBRDFSpecular -------------------------------------------------------

// GGX with Lagarde's LoH visibility/Fresnel term, in URP units (pi * f), as lit.hlsl's
// CL_DirectBRDFSpecular: d = |N x H|^2 + NoH^2 a2 + 1e-5 is URP's NoH^2 (a2 - 1) + 1.00001
// without float32's cancellation at the peak.
float CL_SkinSpecularGGX(float roughness2, float normalizationTerm, float3 N, float3 L, float3 V)
{
    float3 H = SafeNormalize(L + V);
    float cosNH = dot(N, H);
    float NoH = saturate(cosNH);
    float LoH = saturate(dot(L, H));
    float3 NxH = cross(N, H);
    float oneMinusNoH2 = cosNH > 0.0 ? dot(NxH, NxH) : 1.0;
    float d = oneMinusNoH2 + NoH * NoH * roughness2 + 0.00001;
    #if defined(CL_SKIN_PRECISION_HALF)
    // In half, d * d underflows (d >= 7e-5 at the peak of a smooth highlight, d^2 < 2^-24) and
    // the term turns Inf. Filament's mediump GGX squares k = roughness / d instead (k <= ~110), and
    // its saturateMediump keeps the result under HALF_MAX.
    float k = sqrt(roughness2) / d;
    return min((k * k) / (max(0.1, LoH * LoH) * normalizationTerm), 65504.0);
    #else
    return roughness2 / ((d * d) * max(0.1, LoH * LoH) * normalizationTerm);
    #endif
}

// ---- Deep scattering: transmittance through the main light's shadow map ---------------------

// d'Eon & Luebke's six Gaussians (variance mm^2; weights R, G, B), as the LUT uses them.
static const float CL_SKIN_V0 = 0.0064;
static const float CL_SKIN_V1 = 0.0484;
static const float CL_SKIN_V2 = 0.187;
static const float CL_SKIN_V3 = 0.567;
static const float CL_SKIN_V4 = 1.99;
static const float CL_SKIN_V5 = 7.41;

// Jimenez et al.'s T(d) = sum w_i exp(-d^2 / v_i), d in mm: T(0) = 1, decreasing, 0 at infinity.
float3 CL_SkinTransmittance(float d)
{
    float d2 = d * d;
    return float3(0.233, 0.455, 0.649) * exp(-d2 / CL_SKIN_V0)
         + float3(0.100, 0.336, 0.344) * exp(-d2 / CL_SKIN_V1)
         + float3(0.118, 0.198, 0.000) * exp(-d2 / CL_SKIN_V2)
         + float3(0.113, 0.007, 0.007) * exp(-d2 / CL_SKIN_V3)
         + float3(0.358, 0.004, 0.000) * exp(-d2 / CL_SKIN_V4)
         + float3(0.078, 0.000, 0.000) * exp(-d2 / CL_SKIN_V5);
}

#if defined(_DEEP_SCATTERING)
// A shadow-map texel holding the clear value has no caster: below this distance from it.
static const float CL_SKIN_NO_CASTER_EPS = 1.0e-7;
#endif

#if defined(_DEEP_SCATTERING) && defined(MAIN_LIGHT_CALCULATE_SHADOWS)

// The one place the shadow map is read raw (a platform fallback changes only this function).
// D3D11, Vulkan and Metal sample a depth texture with a plain sampler; GL binds compare mode per
// texture, so under GL-family APIs Unity gets no raw depth and this reports the clear value
// (deep scattering contributes nothing there). The preview binds a second, raw copy.
float CL_SkinShadowDepthRaw(float2 uv)
{
    #if defined(SHADER_API_GLES3) || defined(SHADER_API_GLCORE)
    return UNITY_RAW_FAR_CLIP_VALUE;
    #else
    return SAMPLE_SHADOW_DEPTH_RAW(_MainLightShadowmapTexture, sampler_PointClamp, uv);
    #endif
}

// Thickness in world units between the (biased) pixel and the first caster toward the light, or
// -1 where the map holds nothing usable: outside the map, beyond its depth range, or no caster.
// The normal bias moves the point into the surface (along -Ng), the depth bias toward the light,
// both in shadow texels: URP applies _ShadowBias on the caster side only, so the receiver needs
// its own. The normal bias moves a lookup near a silhouette (as the light sees it) inside the
// caster, so sub-texel light motion no longer flips it between the caster and the clear value;
// the depth bias keeps a lit surface, its own caster, at thickness 0.
float CL_SkinShadowThickness(float3 positionWS, float3 Ng, float3 L)
{
    #if defined(_MAIN_LIGHT_SHADOWS_CASCADE)
    int cascadeIndex = (int)ComputeCascadeIndex(positionWS);
    #else
    int cascadeIndex = 0;
    #endif
    float4x4 worldToShadow = _MainLightWorldToShadow[cascadeIndex];
    // Both biases are in shadow texels of the pixel's cascade, as URP's own caster bias: one
    // texel is 1/width of the map over the x scale of the light matrix (world units per texel).
    float3 xRow = float3(worldToShadow[0][0], worldToShadow[0][1], worldToShadow[0][2]);
    float texel = _MainLightShadowmapSize.x / max(length(xRow), 1.0e-8);
    float3 p = positionWS - Ng * (_DSNormalBias * texel) + L * (_DSBias * texel);
    float3 c = mul(worldToShadow, float4(p, 1.0)).xyz;
    // Depth per world unit along the light: the z row of the orthographic light matrix (the
    // pixel's own cascade's, so every cascade converts with its own range).
    float3 zRow = float3(worldToShadow[2][0], worldToShadow[2][1], worldToShadow[2][2]);
    float zScale = length(zRow);
    float mapDepth = CL_SkinShadowDepthRaw(saturate(c.xy));
    bool inMap = c.x >= 0.0 && c.x <= 1.0 && c.y >= 0.0 && c.y <= 1.0;
    bool inRange = c.z > 0.0 && c.z < 1.0 && zScale > 0.0;
    bool caster = abs(mapDepth - UNITY_RAW_FAR_CLIP_VALUE) > CL_SKIN_NO_CASTER_EPS;
    // How far the pixel lies behind the caster, away from the light: depth grows away from the
    // light unless UNITY_REVERSED_Z, whose far value is 0 (2 far - 1 is the direction's sign).
    // A pixel in front of the map's surface (the lit side, once biased) has thickness 0.
    float behind = (c.z - mapDepth) * (2.0 * UNITY_RAW_FAR_CLIP_VALUE - 1.0);
    return (inMap && inRange && caster) ? max(behind, 0.0) / max(zScale, 1.0e-8) : -1.0;
}

#endif

// ---- Deep scattering from additional spot lights (deep_lights: additional) -----------------------
// (The atlas's raw read comes before the filters, which read both maps; the term comes after.)

#if defined(_DEEP_SCATTERING) && defined(CL_SKIN_DEEP_LIGHTS_ADDITIONAL) && defined(ADDITIONAL_LIGHT_CALCULATE_SHADOWS)
// A texel of the atlas holding the clear value has no caster (as CL_SKIN_NO_CASTER_EPS).
static const float CL_SKIN_ATLAS_NO_CASTER_EPS = 1.0e-7;

// The additional-light atlas read raw, with CL_SkinShadowDepthRaw's platform rule: GL-family
// targets get the clear value (no transmission from spots there).
float CL_SkinAdditionalShadowDepthRaw(float2 uv)
{
    #if defined(SHADER_API_GLES3) || defined(SHADER_API_GLCORE)
    return UNITY_RAW_FAR_CLIP_VALUE;
    #else
    return SAMPLE_SHADOW_DEPTH_RAW(_AdditionalLightsShadowmapTexture, sampler_PointClamp, uv);
    #endif
}

// Row i of a matrix (the subset indexes elements).
float4 CL_SkinMatrixRow(float4x4 m, int i)
{
    return float4(m[i][0], m[i][1], m[i][2], m[i][3]);
}

// The receiver's biases of a spot's or cube face's read count texels of a tile this wide over
// the light's field of view, at the pixel's distance: a fixed world distance there, whatever tile
// URP gives the light (its tier, and how many shadowed lights share the atlas). The main light's
// filtered read counts the same 1024 over its first cascade.
static const float CL_SKIN_ADDITIONAL_BIAS_REFERENCE_TEXELS = 1024.0;

// tan of half a spot's cone, from URP's spot attenuation (z = 1 / (cos inner - cos outer),
// w = -cos outer z): URP renders a spot's slice with the cone's full angle as its field of view.
float CL_SkinSpotTanHalfAngle(int perObjectLightIndex)
{
    // (URP's structured light buffer, USE_STRUCTURED_BUFFER_FOR_LIGHT_DATA, is a GL-family option,
    // where the atlas's raw read has nothing anyway.)
    float4 attenuation = _AdditionalLightsAttenuation[perObjectLightIndex];
    float cosOuter = clamp(-attenuation.w / max(attenuation.z, 1.0e-8), 1.0e-4, 1.0);
    return sqrt(max(1.0 - cosOuter * cosOuter, 0.0)) / cosOuter;
}

// One reference texel at the pixel's distance from the light, world units: a perspective texel
// grows with the view depth d (the slice's w row), 2 d tan(fov/2) over the tile's width.
float CL_SkinPerspectiveReferenceTexel(float4x4 worldToShadow, float3 positionWS, float tanHalfFov)
{
    float4 wRow = CL_SkinMatrixRow(worldToShadow, 3);
    float depth = dot(wRow, float4(positionWS, 1.0)) * rsqrt(max(dot(wRow.xyz, wRow.xyz), 1.0e-16));
    return 2.0 * max(depth, 0.0) * tanHalfFov / CL_SKIN_ADDITIONAL_BIAS_REFERENCE_TEXELS;
}

// How far URP's caster bias moved a spot's or point light's front surface away from the light,
// world units. URP's GetShadowBias counts it in one texel for the whole slice, tan(fov/2) range /
// tile resolution (as if orthographic), so it shrinks the chord by more on a smaller tile; the
// read adds it back, as the main light's (CL_SkinCasterOffset: the material repeats the light's
// Depth and Normal Bias). The matrix gives that texel without the field of view: the tile is
// 2 tan(fov/2) |x - u0 w| / |w| of the atlas's width W (CL_SkinSliceTile), so the texel is
// range / (2 W |x - u0 w| / |w|); the range is the slice's far plane (URP's spot and cube-face
// slices end at the light's range), where the depth z.p / w.p = a + b / w.p reaches the far clip
// value. Times the soft-shadow kernel (_AdditionalShadowParams.y, as the main light's); the normal
// bias's inset along the light as the main light's, none for a point light (URP sets it to 0).
float CL_SkinPerspectiveCasterOffset(float4x4 worldToShadow, float3 Ng, float3 L, float4 params)
{
    float3 xRow = CL_SkinMatrixRow(worldToShadow, 0).xyz;
    float4 zRow = CL_SkinMatrixRow(worldToShadow, 2);
    float4 wRow = CL_SkinMatrixRow(worldToShadow, 3);
    float ww = max(dot(wRow.xyz, wRow.xyz), 1.0e-16);
    float slope = length(xRow - (dot(xRow, wRow.xyz) / ww) * wRow.xyz) * rsqrt(ww);
    float a = dot(zRow.xyz, wRow.xyz) / ww;
    float b = zRow.w - a * wRow.w;
    float toFar = UNITY_RAW_FAR_CLIP_VALUE - a;
    float range = abs(toFar) > 1.0e-8 ? abs(b / toFar) * rsqrt(ww) : 0.0;
    float texel = range / max(2.0 * _AdditionalShadowmapSize.z * slope, 1.0e-8);
    float kernel = params.y > 0.0 ? params.y + 0.5 : 1.0;
    float cosFront = saturate(dot(-Ng, L));
    float normalInset = params.z > 0.5 ? 0.0 : _DSCasterNormalBias * (1.0 - cosFront) / max(cosFront, 0.25);
    return (_DSCasterBias + normalInset) * texel * kernel;
}

// Where a spot's or cube face's map is read: moved along -Ng by _DSNormalBias reference texels,
// so a lookup near a silhouette, as the light sees it, lands inside the caster.
float3 CL_SkinPerspectiveLookupPoint(float3 positionWS, float3 Ng, float texel)
{
    return positionWS - Ng * (_DSNormalBias * texel);
}

// The point whose distance to the caster, toward the light, is the thickness: as the main
// light's filtered read (CL_SkinShadowComparedPoint), where the lookup's ray crosses the pixel's
// tangent plane (a plane-parallel shell keeps its whole chord), toward the light by _DSBias
// reference texels on faces that look at the light only, and back by URP's caster offset; so no
// bias takes its length off the chord.
float3 CL_SkinPerspectiveComparedPoint(float3 positionWS, float3 Ng, float3 L, float texel, float casterOffset)
{
    float cosNL = dot(Ng, L);
    float alongRay = (_DSNormalBias * texel) * cosNL / max(cosNL * cosNL, 0.0625);
    float towardLight = _DSBias * texel * saturate(cosNL);
    return CL_SkinPerspectiveLookupPoint(positionWS, Ng, texel) + L * (alongRay + towardLight - casterOffset);
}
#endif

#if defined(_DEEP_SCATTERING) && !defined(CL_SKIN_FILTER_POINT) && (defined(MAIN_LIGHT_CALCULATE_SHADOWS) || (defined(CL_SKIN_DEEP_LIGHTS_ADDITIONAL) && defined(ADDITIONAL_LIGHT_CALCULATE_SHADOWS)))
// ---- Filtered thickness (option filter: bilinear | tent | poisson) ----------------------------
// A silhouette, as the light sees it, is where a point read flips between a caster and the clear
// value under sub-texel light motion. The filters read raw depths around the lookup and average
// the *thickness* of the texels that hold a caster (averaging depths across the rim would mix
// the caster with the far plane), renormalising the weights over those texels; the share of the
// weight that found a caster (the coverage) fades the term out over its last quarter, so a rim
// fades instead of switching off in one frame, while a lookup most of whose taps find the shell
// keeps its full term (scaling by the coverage itself dims every thin part's outline by a band
// as wide as the filter, in the map's texels: its energy then depends on the map's resolution).
static const float CL_SKIN_COVERAGE_FADE = 4.0;

float CL_SkinShadowFade(float coverage)
{
    return saturate(CL_SKIN_COVERAGE_FADE * coverage);
}

// The raw depth of one texel of the map a filter reads: CL_SKIN_MAP_MAIN, the main light's map;
// CL_SKIN_MAP_ADDITIONAL, the additional-light atlas. The map is a constant at every call, so the
// compiler keeps one read.
static const int CL_SKIN_MAP_MAIN = 0;
static const int CL_SKIN_MAP_ADDITIONAL = 1;

float CL_SkinFilterDepthRaw(int map, float2 uv)
{
    #if defined(CL_SKIN_DEEP_LIGHTS_ADDITIONAL) && defined(ADDITIONAL_LIGHT_CALCULATE_SHADOWS)
    if (map == CL_SKIN_MAP_ADDITIONAL)
    {
        return CL_SkinAdditionalShadowDepthRaw(uv);
    }
    #endif
    #if defined(MAIN_LIGHT_CALCULATE_SHADOWS)
    return CL_SkinShadowDepthRaw(uv);
    #else
    return UNITY_RAW_FAR_CLIP_VALUE;
    #endif
}

// The thickness one raw texel gives the lookup (world units, 0 in front of the caster), or -1
// where the texel holds the clear value. lin linearises the map's depth d along the ray from the
// compared point q toward the light, q + tL: lin = (z.q, w.q, z.L, w.L) with z and w the light
// matrix's depth and w rows, and the caster at t = (d w.q - z.q) / (z.L - d w.L). An orthographic
// map (the main light's) has w = (0, 0, 0, 1): lin = (z.q, 1, z.L, 0), t = (d - z.q) / z.L; a
// perspective slice's depth is linearised with its own near and far planes, which those rows hold.
float CL_SkinShadowTexelThickness(float4 lin, int map, float2 uv)
{
    float mapDepth = CL_SkinFilterDepthRaw(map, uv);
    bool caster = abs(mapDepth - UNITY_RAW_FAR_CLIP_VALUE) > CL_SKIN_NO_CASTER_EPS;
    float t;
    if (map == CL_SKIN_MAP_MAIN)
    {
        // Orthographic (z.L never 0): the w terms are constants the compiler cannot drop itself.
        t = (mapDepth - lin.x) / lin.z;
    }
    else
    {
        float denominator = lin.z - mapDepth * lin.w;
        caster = caster && abs(denominator) > 1.0e-12;
        t = (mapDepth * lin.y - lin.x) / (caster ? denominator : 1.0);
    }
    return caster ? max(t, 0.0) : -1.0;
}

// One weighted tap into the running sums: x = sum of w * thickness over casters, y = their
// weight, z = the weight of every tap (casters or not). An atlas tap is clamped into the lookup's
// tile (tile = its first and last texel centres, uv), so a lookup near a slice's edge never reads
// the neighbouring light's slice; the main light's map is clamped at its edges by the sampler.
float3 CL_SkinShadowTap(float3 sums, float4 lin, int map, float4 tile, float2 uv, float w)
{
    float2 at = map == CL_SKIN_MAP_MAIN ? uv : clamp(uv, tile.xy, tile.zw);
    float t = CL_SkinShadowTexelThickness(lin, map, at);
    return t >= 0.0 ? sums + float3(w * t, w, w) : sums + float3(0.0, 0.0, w);
}

// The cumulative area of a tent of half-width w texels (area 1) left of x texels from its
// centre: piecewise quadratic.
float CL_SkinTentCdf(float x, float w)
{
    float a = clamp(x, -w, w);
    return a <= 0.0 ? (a + w) * (a + w) / (2.0 * w * w) : 1.0 - (w - a) * (w - a) / (2.0 * w * w);
}

// The tent's area over texel i (0 is the texel left of the lookup, f 0..1 texels past its
// centre) along one axis, for a tent of half-width w texels.
float CL_SkinTentWeight(float i, float f, float w)
{
    return CL_SkinTentCdf(i + 0.5 - f, w) - CL_SkinTentCdf(i - 0.5 - f, w);
}

#if defined(CL_SKIN_FILTER_TENT2)
// The tent2 filter's sums: a tent of half-width one texel (the bilinear fetch's hat) centred on
// the lookup uv, each of the 3x3 texels around the nearest one weighted by the tent's *area* on
// it. A bilinear fetch weights its 4 texels by the hat's value at their centres, so a rim texel
// whose caster appears or vanishes as the light moves can hold most of the weight; the area
// weights spread it over 9 texels and change smoothly as the lookup crosses a texel (at 1024² the
// ear's relative flicker under the half-texel sweep 0.029 against bilinear's 0.041). Its
// footprint stays the hat's, so it averages a thin part's rim toward its thicker inside far less
// than the 5-texel tent (the ear transmits 8 % under the ray cast at 1024², the tent 18 %). The
// half-width is one texel of the pixel's own cascade: one of the first cascade's in every
// cascade (a fixed world width) shrank it below a texel in the farther ones, where the read
// then jumped across the seam as a one-texel read does. size, tile: CL_SkinShadowFilterSums's.
static const float CL_SKIN_TENT2_HALF_WIDTH = 1.0;

float3 CL_SkinShadowTent2Sums(float2 uv, float4 lin, int map, float4 size, float4 tile)
{
    float2 t = uv * size.zw - 0.5;
    float2 nearest = floor(t + 0.5);
    float2 f = t - nearest;
    float3 sums = float3(0.0, 0.0, 0.0);
    for (int j = -1; j < 2; j++)
    {
        float wv = CL_SkinTentWeight(float(j), f.y, CL_SKIN_TENT2_HALF_WIDTH);
        for (int i = -1; i < 2; i++)
        {
            float2 at = (nearest + float2(float(i), float(j)) + 0.5) * size.xy;
            float wu = CL_SkinTentWeight(float(i), f.x, CL_SKIN_TENT2_HALF_WIDTH);
            sums = CL_SkinShadowTap(sums, lin, map, tile, at, wu * wv);
        }
    }
    return sums;
}
#endif

// The sums over the filter's taps around the lookup uv, in map (size: (1/w, 1/h, w, h) of the
// whole texture; tile: CL_SkinShadowTap's clamp). One loop for both maps: the main light's and
// every spot's and point light's read average the same taps with the same weights.
float3 CL_SkinShadowFilterSums(float2 uv, float4 lin, float3 positionWS, int map, float4 size, float4 tile)
{
    float2 inv = size.xy;
    float3 sums = float3(0.0, 0.0, 0.0);
    #if defined(CL_SKIN_FILTER_BILINEAR)
    // The 4 texels a bilinear fetch would blend, with its weights.
    float2 t = uv * size.zw - 0.5;
    float2 base = floor(t);
    float2 f = t - base;
    float2 uv0 = (base + 0.5) * inv;
    sums = CL_SkinShadowTap(sums, lin, map, tile, uv0, (1.0 - f.x) * (1.0 - f.y));
    sums = CL_SkinShadowTap(sums, lin, map, tile, uv0 + float2(inv.x, 0.0), f.x * (1.0 - f.y));
    sums = CL_SkinShadowTap(sums, lin, map, tile, uv0 + float2(0.0, inv.y), (1.0 - f.x) * f.y);
    sums = CL_SkinShadowTap(sums, lin, map, tile, uv0 + inv, f.x * f.y);
    #elif defined(CL_SKIN_FILTER_TENT2)
    sums = CL_SkinShadowTent2Sums(uv, lin, map, size, tile);
    #elif defined(CL_SKIN_FILTER_TENT)
    // URP's 5-texel soft-shadow tent (its medium quality) over the 6x6 texels it covers, each
    // texel weighted by the tent's area on it.
    float2 t = uv * size.zw - 0.5;
    float2 base = floor(t);
    float2 f = t - base;
    for (int j = -2; j < 4; j++)
    {
        float wv = CL_SkinTentWeight(float(j), f.y, 2.5);
        for (int i = -2; i < 4; i++)
        {
            float2 at = (base + float2(float(i), float(j)) + 0.5) * inv;
            sums = CL_SkinShadowTap(sums, lin, map, tile, at, CL_SkinTentWeight(float(i), f.x, 2.5) * wv);
        }
    }
    #else
    // 8 Poisson-disc taps within 1.5 texels, rotated per surface point (a hash of the world
    // position, so the pattern holds still while the light moves), equal weights.
    float angle = 6.2831853 * frac(dot(frac(positionWS * float3(443.897, 441.423, 437.195)),
                                       float3(19.19, 47.77, 31.33)) * 53.93);
    float2 r = float2(cos(angle), sin(angle)) * 1.5;
    float2x2 rot = float2x2(r.x, -r.y, r.y, r.x);
    sums = CL_SkinShadowTap(sums, lin, map, tile, uv + mul(rot, float2(-0.9420, -0.3990)) * inv, 1.0);
    sums = CL_SkinShadowTap(sums, lin, map, tile, uv + mul(rot, float2(0.9456, -0.7689)) * inv, 1.0);
    sums = CL_SkinShadowTap(sums, lin, map, tile, uv + mul(rot, float2(-0.0942, -0.9294)) * inv, 1.0);
    sums = CL_SkinShadowTap(sums, lin, map, tile, uv + mul(rot, float2(0.3450, 0.2939)) * inv, 1.0);
    sums = CL_SkinShadowTap(sums, lin, map, tile, uv + mul(rot, float2(-0.9159, 0.4577)) * inv, 1.0);
    sums = CL_SkinShadowTap(sums, lin, map, tile, uv + mul(rot, float2(-0.8154, -0.8791)) * inv, 1.0);
    sums = CL_SkinShadowTap(sums, lin, map, tile, uv + mul(rot, float2(-0.3828, 0.2768)) * inv, 1.0);
    sums = CL_SkinShadowTap(sums, lin, map, tile, uv + mul(rot, float2(0.9748, 0.7565)) * inv, 1.0);
    #endif
    return sums;
}
#endif

#if defined(_DEEP_SCATTERING) && defined(MAIN_LIGHT_CALCULATE_SHADOWS)
#if !defined(CL_SKIN_FILTER_POINT)

// The receiver's biases under a filter, resolution-independent: _DSNormalBias along -Ng and
// _DSBias in texels of a CL_SKIN_BIAS_REFERENCE_TEXELS-wide map of the pixel's cascade, a fixed
// world distance whatever the map's resolution. They decide *where* the map is read, never the
// depth it is compared with: a bias that moved the compared point toward the light (as the point
// read's does) takes its own length off every thickness, about half a millimetre of a 2-6 mm ear
// at 1024², and T(d) is steep enough there to quadruple the ear's term.
static const float CL_SKIN_BIAS_REFERENCE_TEXELS = 1024.0;

// One texel of a reference-width map over the first cascade, in world units: the same distance
// in every cascade (a texel of the pixel's own cascade grows from one to the next, and a bias in
// it makes the thickness jump at the seam) and at every map resolution.
float CL_SkinReferenceTexel()
{
    float4x4 first = _MainLightWorldToShadow[0];
    float3 xRow = float3(first[0][0], first[0][1], first[0][2]);
    return 1.0 / (CL_SKIN_BIAS_REFERENCE_TEXELS * max(length(xRow), 1.0e-8));
}

// The normal bias's length (world units): _DSNormalBias reference texels times 1 - |Ng.L|, as
// URP scales its caster's normal bias. The lookup needs it near a silhouette as the light sees
// it, where the surface turns edge-on (Ng.L near 0); on a face turned to the light or away from
// it the move only carries the lookup sideways across the part's own thickness gradient, which
// took 0.1 mm off the ear shell's 1-4 mm chords (its back faces the light at |Ng.L| 0.8-1.0).
float CL_SkinReceiverNormalBias(float3 Ng, float3 L)
{
    return _DSNormalBias * CL_SkinReferenceTexel() * (1.0 - abs(dot(Ng, L)));
}

// The normal bias's move of the lookup (along -Ng): it carries a lookup near a silhouette, as
// the light sees it, inside the caster, so sub-texel light motion does not flip it off the rim.
float3 CL_SkinShadowThicknessBias(float4x4 worldToShadow, float3 Ng, float3 L)
{
    return -Ng * CL_SkinReceiverNormalBias(Ng, L);
}

// One texel of the map over the cascade worldToShadow maps, in world units.
float CL_SkinCascadeTexel(float4x4 worldToShadow)
{
    float3 xRow = float3(worldToShadow[0][0], worldToShadow[0][1], worldToShadow[0][2]);
    return _MainLightShadowmapSize.x / max(length(xRow), 1.0e-8);
}

// 1 where a raw depth holds a caster, 0 where it holds the clear value.
float CL_SkinHasCaster(float mapDepth)
{
    return abs(mapDepth - UNITY_RAW_FAR_CLIP_VALUE) > CL_SKIN_NO_CASTER_EPS ? 1.0 : 0.0;
}

// The raw depths of the 2x2 texels around the lookup uv (x: the texel left of and below it, y:
// right, z: above, w: above right), the texels a bilinear fetch would blend.
float4 CL_SkinShadowQuad(float2 uv)
{
    float2 inv = _MainLightShadowmapSize.xy;
    float2 uv0 = (floor(uv * _MainLightShadowmapSize.zw - 0.5) + 0.5) * inv;
    return float4(CL_SkinShadowDepthRaw(uv0), CL_SkinShadowDepthRaw(uv0 + float2(inv.x, 0.0)),
                  CL_SkinShadowDepthRaw(uv0 + float2(0.0, inv.y)), CL_SkinShadowDepthRaw(uv0 + inv));
}

// (1 - x) / x, x the cosine between the caster's front surface and the light (clamped at 1/4, as
// at a grazing rim the inset's depth change grows without bound): the depth URP's normal inset
// adds at a fixed lookup, per unit of inset. x comes from the front surface's own slope, the
// depth change across the quad of texels around the lookup (CL_SkinShadowQuad; rows and columns
// whose two texels both hold a caster), since a thin part's front need not face the way its back
// does: the ear shell's front is steeper than its back (x 0.5-0.9 against 0.8-1.0), and its back
// normal standing in for it took 0.1 mm off the chord at 1024², 0.05 mm at 2048². Where no pair
// holds a caster the back face's cosine (-Ng.L) stands in.
float CL_SkinFrontInset(float4 quad, float4x4 worldToShadow, float zScale, float3 Ng, float3 L)
{
    float c00 = CL_SkinHasCaster(quad.x);
    float c10 = CL_SkinHasCaster(quad.y);
    float c01 = CL_SkinHasCaster(quad.z);
    float c11 = CL_SkinHasCaster(quad.w);
    float2 pairs = float2(c00 * c10 + c01 * c11, c00 * c01 + c10 * c11);
    float2 change = float2(c00 * c10 * (quad.y - quad.x) + c01 * c11 * (quad.w - quad.z),
                           c00 * c01 * (quad.z - quad.x) + c10 * c11 * (quad.w - quad.y));
    // World depth per world unit across the map: the depth change per texel over the cascade's
    // depth scale and texel size.
    float2 slope = change / (max(pairs, 1.0) * max(zScale, 1.0e-8) * CL_SkinCascadeTexel(worldToShadow));
    float fromMap = rsqrt(1.0 + dot(slope, slope));
    float cosFront = (pairs.x > 0.0 && pairs.y > 0.0) ? fromMap : saturate(dot(-Ng, L));
    return (1.0 - cosFront) / max(cosFront, 0.25);
}

#if defined(CL_SKIN_FILTER_BILINEAR)
// One texel's share of the bilinear sums (CL_SkinShadowTap's, from a depth already read).
float3 CL_SkinQuadTap(float3 sums, float4 lin, float mapDepth, float w)
{
    float t = (mapDepth - lin.x) / lin.z;
    return CL_SkinHasCaster(mapDepth) > 0.0 ? sums + float3(w * max(t, 0.0), w, w) : sums + float3(0.0, 0.0, w);
}

// The main light's bilinear sums from the quad its front slope was read from: the same taps and
// weights as CL_SkinShadowFilterSums's, without reading the four texels twice.
float3 CL_SkinQuadSums(float4 quad, float2 uv, float4 lin)
{
    float2 t = uv * _MainLightShadowmapSize.zw - 0.5;
    float2 f = t - floor(t);
    float3 sums = float3(0.0, 0.0, 0.0);
    sums = CL_SkinQuadTap(sums, lin, quad.x, (1.0 - f.x) * (1.0 - f.y));
    sums = CL_SkinQuadTap(sums, lin, quad.y, f.x * (1.0 - f.y));
    sums = CL_SkinQuadTap(sums, lin, quad.z, (1.0 - f.x) * f.y);
    sums = CL_SkinQuadTap(sums, lin, quad.w, f.x * f.y);
    return sums;
}
#endif

// How far URP's caster bias (ApplyShadowBias) moved the front surface away from the light, in
// world units: its depth bias, and its normal bias's inset (1 - N.L) along -N, whose share along
// the light at a fixed lookup is (1 - N.L) / N.L (frontInset, CL_SkinFrontInset); both in texels
// of the pixel's cascade (the map's own: this one is resolution-dependent by construction), times
// the soft-shadow kernel (1.5, 2.5, 3.5 for _MainLightShadowParams.y = 1, 2, 3). URP does not pass
// the light's biases to the forward pass, so the material repeats them (_DSCasterBias,
// _DSCasterNormalBias).
float CL_SkinCasterOffset(float4x4 worldToShadow, float frontInset)
{
    float kernel = _MainLightShadowParams.y > 0.0 ? _MainLightShadowParams.y + 0.5 : 1.0;
    return (_DSCasterBias + _DSCasterNormalBias * frontInset) * CL_SkinCascadeTexel(worldToShadow) * kernel;
}

// The point the map's depth is compared with. The normal bias reads the map along the ray
// through p - Ng nb; the compared point is where that ray crosses the pixel's tangent plane, so a
// plane-parallel shell keeps its whole chord (comparing the moved point itself shortens it by nb
// toward the light and lengthens it again by the slope it moved along: both resolution-dependent
// for a bias in the map's texels, and 20 % of the ear's term for one in reference texels).
// s = nb / (Ng.L) puts it on the plane; nb (Ng.L) / max((Ng.L)^2, 1/16) is that for |Ng.L| >= 1/4
// and falls to 0 at the terminator, where the plane holds the ray. The depth bias moves it toward
// the light on faces that look at the light only, the ones read against their own caster (URP
// draws front faces into the map): a back face, where transmission leaves, keeps its chord.
// Then it moves back by the caster's own offset.
float3 CL_SkinShadowComparedPoint(float4x4 worldToShadow, float3 positionWS, float3 Ng, float3 L, float frontInset)
{
    float texel = CL_SkinReferenceTexel();
    float cosNL = dot(Ng, L);
    float alongRay = CL_SkinReceiverNormalBias(Ng, L) * cosNL / max(cosNL * cosNL, 0.0625);
    float towardLight = _DSBias * texel * saturate(cosNL);
    return positionWS + CL_SkinShadowThicknessBias(worldToShadow, Ng, L)
         + L * (alongRay + towardLight - CL_SkinCasterOffset(worldToShadow, frontInset));
}

// (thickness in world units or -1, coverage 0..1): the filtered counterpart of
// CL_SkinShadowThickness, with its cascade and validity rules and the biases above. The map is
// read around the normal-biased lookup, and every tap compares CL_SkinShadowComparedPoint's
// depth, so neither the receiver's biases nor the caster's take length off the chord.
float2 CL_SkinShadowThicknessFiltered(float3 positionWS, float3 Ng, float3 L)
{
    // The cascade is the one that holds the lookup (the normal-biased point the map is read
    // around), not the pixel: the bias is a fixed world distance (CL_SkinReferenceTexel), so the
    // lookup is known before the cascade, and a read then takes its texels from the cascade its
    // own footprint sits in. Selected with the pixel, tent2's 4-cascade seam read 1.02x the same
    // pixel pairs' jump inside the farther cascade; with the lookup 0.95x (docs/skin.md, Cascades).
    float3 lookupWS = positionWS + CL_SkinShadowThicknessBias(_MainLightWorldToShadow[0], Ng, L);
    #if defined(_MAIN_LIGHT_SHADOWS_CASCADE)
    int cascadeIndex = (int)ComputeCascadeIndex(lookupWS);
    #else
    int cascadeIndex = 0;
    #endif
    float4x4 worldToShadow = _MainLightWorldToShadow[cascadeIndex];
    float3 lookup = mul(worldToShadow, float4(lookupWS, 1.0)).xyz;
    float3 zRow = float3(worldToShadow[2][0], worldToShadow[2][1], worldToShadow[2][2]);
    float zScale = length(zRow);
    float4 quad = CL_SkinShadowQuad(lookup.xy);
    float frontInset = CL_SkinFrontInset(quad, worldToShadow, zScale, Ng, L);
    float3 compared = CL_SkinShadowComparedPoint(worldToShadow, positionWS, Ng, L, frontInset);
    float3 c = float3(lookup.xy, mul(worldToShadow, float4(compared, 1.0)).z);
    bool inMap = c.x >= 0.0 && c.x <= 1.0 && c.y >= 0.0 && c.y <= 1.0;
    bool inRange = c.z > 0.0 && c.z < 1.0 && zScale > 0.0;
    // The orthographic map's linearisation (CL_SkinShadowTexelThickness): depth grows away from
    // the light unless UNITY_REVERSED_Z (2 far - 1 is the direction's sign), zScale per world unit.
    float4 lin = float4(c.z, 1.0, -(2.0 * UNITY_RAW_FAR_CLIP_VALUE - 1.0) * max(zScale, 1.0e-8), 0.0);
    #if defined(CL_SKIN_FILTER_BILINEAR)
    float3 sums = CL_SkinQuadSums(quad, c.xy, lin);
    #else
    float3 sums = CL_SkinShadowFilterSums(c.xy, lin, positionWS, CL_SKIN_MAP_MAIN, _MainLightShadowmapSize,
                                          float4(0.0, 0.0, 1.0, 1.0));
    #endif
    bool found = inMap && inRange && sums.y > 0.0;
    return found ? float2(sums.x / sums.y, sums.y / max(sums.z, 1.0e-8)) : float2(-1.0, 0.0);
}
#endif

// The thickness (world units, -1: none) the shadow mode's term reads under the graph's filter:
// the preview's deep_scattering debug channel reports it.
float CL_SkinShadowThicknessRead(float3 positionWS, float3 Ng, float3 L)
{
    #if defined(CL_SKIN_FILTER_POINT)
    return CL_SkinShadowThickness(positionWS, Ng, L);
    #else
    return CL_SkinShadowThicknessFiltered(positionWS, Ng, L).x;
    #endif
}

#if defined(CL_SKIN_THICKNESS_SHADOW)
// BaseColor * T(d) * saturate(0.3 + dot(L, -Ng)) * lightColor * distanceAttenuation * strength,
// unshadowed, faded out with URP's shadow fade so T = 0 beyond the shadow distance.
half3 CL_SkinDeepScattering(CustomLitSurface s, Light light, InputData inputData)
{
    float3 Ng = SafeNormalize(float3(inputData.tangentToWorld[2]));
    float3 L = light.direction;
    #if defined(CL_SKIN_FILTER_POINT)
    float thickness = CL_SkinShadowThickness(inputData.positionWS, Ng, L);
    float3 T = thickness >= 0.0 ? CL_SkinTransmittance(thickness * _DSThicknessScale) : float3(0.0, 0.0, 0.0);
    #else
    float2 filtered = CL_SkinShadowThicknessFiltered(inputData.positionWS, Ng, L);
    float3 T = filtered.x >= 0.0 ? CL_SkinTransmittance(filtered.x * _DSThicknessScale) * CL_SkinShadowFade(filtered.y)
                                 : float3(0.0, 0.0, 0.0);
    #endif
    float wrap = saturate(0.3 + dot(L, -Ng));
    float fade = 1.0 - GetMainLightShadowFade(inputData.positionWS);
    return s.BaseColor * T * (wrap * fade * light.distanceAttenuation * _DSStrength) * light.color;
}
#endif
#endif

#if defined(_DEEP_SCATTERING) && !defined(CL_SKIN_THICKNESS_SHADOW)
// thickness: baked | combined. The Thickness port is millimetres of tissue (a graph scales its
// baked 0 thin .. 1 thick map to mm); it needs no shadow map, so these work with main-light
// shadows off and on GL-family targets, where the raw read has nothing.
float3 CL_SkinBakedTransmittance(CustomLitSurface s)
{
    return CL_SkinTransmittance(max(s.Thickness, 0.0));
}

// Where the transmittance comes from: the baked port (thickness: baked, or combined without
// main-light shadows); combined: the shadow map's thickness where its read is valid, blended
// into the baked one across URP's shadow fade, the baked one where the read is not (outside the
// map or its depth range, no caster, the GL-family read), so the effect never drops to 0.
float3 CL_SkinThicknessTransmittance(CustomLitSurface s, float3 positionWS, float3 Ng, float3 L)
{
    float3 baked = CL_SkinBakedTransmittance(s);
    #if defined(CL_SKIN_THICKNESS_COMBINED) && defined(MAIN_LIGHT_CALCULATE_SHADOWS)
    #if defined(CL_SKIN_FILTER_POINT)
    float thickness = CL_SkinShadowThickness(positionWS, Ng, L);
    float inShadowRange = 1.0 - GetMainLightShadowFade(positionWS);
    #else
    // Under a filter the map's share also fades with its coverage: a rim the taps half miss
    // leans on the baked value instead of flickering between the two.
    float2 filtered = CL_SkinShadowThicknessFiltered(positionWS, Ng, L);
    float thickness = filtered.x;
    float inShadowRange = (1.0 - GetMainLightShadowFade(positionWS)) * CL_SkinShadowFade(filtered.y);
    #endif
    float3 fromMap = CL_SkinTransmittance(max(thickness, 0.0) * _DSThicknessScale);
    return thickness >= 0.0 ? lerp(baked, fromMap, inShadowRange) : baked;
    #else
    return baked;
    #endif
}

// As the shadow mode's term, with the transmittance of thickness: baked or combined (no fade:
// the baked value already stands in beyond the shadow distance).
half3 CL_SkinDeepScattering(CustomLitSurface s, Light light, InputData inputData)
{
    float3 Ng = SafeNormalize(float3(inputData.tangentToWorld[2]));
    float3 L = light.direction;
    float3 T = CL_SkinThicknessTransmittance(s, inputData.positionWS, Ng, L);
    float wrap = saturate(0.3 + dot(L, -Ng));
    return s.BaseColor * T * (wrap * light.distanceAttenuation * _DSStrength) * light.color;
}
#endif

#if defined(_DEEP_SCATTERING) && defined(CL_SKIN_DEEP_LIGHTS_ADDITIONAL) && defined(ADDITIONAL_LIGHT_CALCULATE_SHADOWS)

// Thickness in world units through a spot light's perspective slice, or -1 where the slice holds
// nothing usable (behind the light, beyond its depth range, no caster). A perspective depth is
// not linear in distance, so it is linearised with the slice's own projection: along the ray
// from the pixel toward the light, q(t) = p + t L, the slice's depth is (z.q)/(w.q) with z and w
// the matrix's depth and w rows, which hold the light's near and far planes; the caster lies at
// the t where that equals the map's depth d: t = (d w.p - z.p) / (z.L - d w.L). bias: (one
// reference texel, URP's caster offset), world units: the map is read at the lookup point and the
// depth compared at the compared point (CL_SkinPerspectiveLookupPoint, ...ComparedPoint).
float CL_SkinPerspectiveShadowThickness(float4x4 worldToShadow, float3 positionWS, float3 Ng, float3 L, float2 bias)
{
    float4 zRow = CL_SkinMatrixRow(worldToShadow, 2);
    float4 wRow = CL_SkinMatrixRow(worldToShadow, 3);
    float4 lookup = mul(worldToShadow, float4(CL_SkinPerspectiveLookupPoint(positionWS, Ng, bias.x), 1.0));
    float4 c = mul(worldToShadow, float4(CL_SkinPerspectiveComparedPoint(positionWS, Ng, L, bias.x, bias.y), 1.0));
    float w = max(c.w, 1.0e-8);
    float z = c.z / w;
    float mapDepth = CL_SkinAdditionalShadowDepthRaw(lookup.xy / max(lookup.w, 1.0e-8));
    float zL = dot(zRow.xyz, L);
    float wL = dot(wRow.xyz, L);
    float denominator = zL - mapDepth * wL;
    bool inRange = c.w > 0.0 && lookup.w > 0.0 && z > 0.0 && z < 1.0 && abs(denominator) > 1.0e-12;
    bool caster = abs(mapDepth - UNITY_RAW_FAR_CLIP_VALUE) > CL_SKIN_ATLAS_NO_CASTER_EPS;
    float t = (mapDepth * c.w - c.z) / (abs(denominator) > 1.0e-12 ? denominator : 1.0);
    return (inRange && caster) ? max(t, 0.0) : -1.0;
}

#if !defined(CL_SKIN_FILTER_POINT)
// The first and last texel centres (uv) of the atlas tile a slice's matrix maps its frustum to.
// URP passes no tile rectangles, so they come from the matrix: its x and w rows are a u0 w + a x'
// with x' the view's x axis, orthogonal to w's direction, so the tile's centre u0 is x's share
// along w and its half-width the rest's length over w's, times tan of half the field of view
// (a cube face's 90°: 1; URP widens a face's field of view a little for its filters, which puts
// the true edge slightly outside this one, never inside). Same for v.
float4 CL_SkinSliceTile(float4x4 worldToShadow, float tanHalfFov)
{
    float3 xRow = CL_SkinMatrixRow(worldToShadow, 0).xyz;
    float3 yRow = CL_SkinMatrixRow(worldToShadow, 1).xyz;
    float3 wRow = CL_SkinMatrixRow(worldToShadow, 3).xyz;
    float ww = max(dot(wRow, wRow), 1.0e-16);
    float2 centre = float2(dot(xRow, wRow), dot(yRow, wRow)) / ww;
    float2 extent = float2(length(xRow - centre.x * wRow), length(yRow - centre.y * wRow)) * (tanHalfFov * rsqrt(ww));
    float2 inset = 0.5 * _AdditionalShadowmapSize.xy;
    return float4(centre - extent + inset, centre + extent - inset);
}

// (thickness in world units or -1, coverage 0..1): CL_SkinPerspectiveShadowThickness under the
// graph's filter, through the main light's tap loop (CL_SkinShadowFilterSums), every tap
// linearised with the slice's own rows and clamped into the slice's tile; the taps sit round the
// lookup point and every one compares the compared point's depth, as the point read's.
float2 CL_SkinPerspectiveShadowThicknessFiltered(float4x4 worldToShadow, float3 positionWS, float3 Ng, float3 L,
                                                 float tanHalfFov, float2 bias)
{
    float4 lookup = mul(worldToShadow, float4(CL_SkinPerspectiveLookupPoint(positionWS, Ng, bias.x), 1.0));
    float4 c = mul(worldToShadow, float4(CL_SkinPerspectiveComparedPoint(positionWS, Ng, L, bias.x, bias.y), 1.0));
    float w = max(c.w, 1.0e-8);
    float z = c.z / w;
    float4 lin = float4(c.z, c.w, dot(CL_SkinMatrixRow(worldToShadow, 2).xyz, L),
                        dot(CL_SkinMatrixRow(worldToShadow, 3).xyz, L));
    float4 tile = CL_SkinSliceTile(worldToShadow, tanHalfFov);
    float3 sums = CL_SkinShadowFilterSums(lookup.xy / max(lookup.w, 1.0e-8), lin, positionWS, CL_SKIN_MAP_ADDITIONAL,
                                          _AdditionalShadowmapSize, tile);
    bool found = c.w > 0.0 && lookup.w > 0.0 && z > 0.0 && z < 1.0 && sums.y > 0.0;
    return found ? float2(sums.x / sums.y, sums.y / max(sums.z, 1.0e-8)) : float2(-1.0, 0.0);
}
#endif

// (thickness in world units or -1, coverage 0..1) of additional light perObjectLightIndex's read
// under the graph's filter: its slice (a point light's cube face: the one the pixel lies in, as
// URP's AdditionalLightRealtimeShadow picks it; the ray toward the light stays in that face), or
// -1 for a light without shadows. The point read's coverage is 1.
float2 CL_SkinAdditionalThickness(int perObjectLightIndex, float3 positionWS, float3 Ng, float3 L)
{
    half4 params = GetAdditionalLightShadowParams(perObjectLightIndex);
    int slice = (int)params.w;
    if (slice < 0)
    {
        return float2(-1.0, 0.0);
    }
    bool isPoint = params.z > 0.5;
    slice += isPoint ? (int)CubeMapFaceID(-L) : 0;
    float4x4 worldToShadow = _AdditionalLightsWorldToShadow[slice];
    // A cube face's 90° (URP widens it slightly: the caster's texel reads it from the matrix).
    float tanHalfFov = isPoint ? 1.0 : CL_SkinSpotTanHalfAngle(perObjectLightIndex);
    float2 bias = float2(CL_SkinPerspectiveReferenceTexel(worldToShadow, positionWS, tanHalfFov),
                         CL_SkinPerspectiveCasterOffset(worldToShadow, Ng, L, float4(params)));
    #if defined(CL_SKIN_FILTER_POINT)
    return float2(CL_SkinPerspectiveShadowThickness(worldToShadow, positionWS, Ng, L, bias), 1.0);
    #else
    return CL_SkinPerspectiveShadowThicknessFiltered(worldToShadow, positionWS, Ng, L, tanHalfFov, bias);
    #endif
}

// A spot or point light's transmitted term, as the main light's (thickness: shadow): T from its
// own shadow slice (a point light's cube face) under the graph's filter, faded with the filter's
// coverage and URP's additional-light shadow fade. Lights without shadows transmit nothing.
half3 CL_SkinAdditionalDeepScattering(CustomLitSurface s, Light light, uint lightIndex, InputData inputData)
{
    float3 Ng = SafeNormalize(float3(inputData.tangentToWorld[2]));
    float3 L = light.direction;
    float2 read = CL_SkinAdditionalThickness(GetPerObjectLightIndex(lightIndex), inputData.positionWS, Ng, L);
    #if defined(CL_SKIN_FILTER_POINT)
    float coverageFade = 1.0;
    #else
    float coverageFade = CL_SkinShadowFade(read.y);
    #endif
    float3 T = read.x >= 0.0 ? CL_SkinTransmittance(read.x * _DSThicknessScale) * coverageFade : float3(0.0, 0.0, 0.0);
    float wrap = saturate(0.3 + dot(L, -Ng));
    float fade = 1.0 - GetAdditionalLightShadowFade(inputData.positionWS);
    return s.BaseColor * T * (wrap * fade * light.distanceAttenuation * _DSStrength) * light.color;
}
#endif

// ---- Model interface ---------------------------------------------------------------------
struct CL_ModelData
{
    float roughness2;
    float normalizationTerm;    // roughness * 4 + 2
    float perceptualRoughness;
};

CL_ModelData CL_ModelSetup(CustomLitSurface s, InputData inputData)
{
    CL_ModelData m;
    m.perceptualRoughness = 1.0 - s.Smoothness;
    // URP's floors (InitializeBRDFData): roughness >= sqrt(HALF_MIN), roughness^2 >= HALF_MIN.
    float roughness = max(m.perceptualRoughness * m.perceptualRoughness, HALF_MIN_SQRT);
    m.roughness2 = max(roughness * roughness, HALF_MIN);
    m.normalizationTerm = roughness * 4.0 + 2.0;
    return m;
}

half3 CL_ModelDirect(CL_ModelData m, CustomLitSurface s, Light light, InputData inputData)
{
    float3 N = inputData.normalWS;
    float3 L = light.direction;
    float cosNL = clamp(dot(N, L), -1.0, 1.0);  // unclamped N.L indexes the table
    float3 diffuse = s.BaseColor * CL_SkinScattering(cosNL, s.Curvature);
    float specular = s.F0 * CL_SkinSpecularGGX(m.roughness2, m.normalizationTerm, N, L, inputData.viewDirectionWS)
                     * saturate(cosNL);
    float3 radiance = float3(light.color) * (light.distanceAttenuation * light.shadowAttenuation);
    return (diffuse + float3(specular, specular, specular)) * radiance;
}

// The main light's transmitted term (the light loop calls it once, after the main light).
half3 CL_ModelMainLightTerm(CL_ModelData m, CustomLitSurface s, Light light, InputData inputData)
{
    #if defined(_DEEP_SCATTERING) && (defined(MAIN_LIGHT_CALCULATE_SHADOWS) || !defined(CL_SKIN_THICKNESS_SHADOW))
    return CL_SkinDeepScattering(s, light, inputData);
    #else
    return half3(0.0, 0.0, 0.0);
    #endif
}

#if defined(CL_SKIN_DEEP_LIGHTS_ADDITIONAL)
// Each additional light's transmitted term (deep_lights: additional; the light loop calls it).
half3 CL_ModelAdditionalLightTerm(CL_ModelData m, CustomLitSurface s, Light light, uint lightIndex, InputData inputData)
{
    #if defined(_DEEP_SCATTERING) && defined(ADDITIONAL_LIGHT_CALCULATE_SHADOWS)
    return CL_SkinAdditionalDeepScattering(s, light, lightIndex, inputData);
    #else
    return half3(0.0, 0.0, 0.0);
    #endif
}
#endif

// SH diffuse times BaseColor, and the reflection probe through URP's EnvironmentBRDFSpecular
// with F0 as the specular colour.
half3 CL_ModelIndirect(CL_ModelData m, CustomLitSurface s, InputData inputData, half occlusion)
{
    float3 N = inputData.normalWS;
    float3 V = inputData.viewDirectionWS;
    half3 reflectVector = reflect(-V, N);
    float NoV = saturate(dot(N, V));
    float oneMinusNoV = 1.0 - NoV;
    float fresnelTerm = oneMinusNoV * oneMinusNoV * oneMinusNoV * oneMinusNoV;
    half3 probe = GlossyEnvironmentReflection(reflectVector, inputData.positionWS, m.perceptualRoughness, 1.0,
                                              inputData.normalizedScreenSpaceUV);
    float grazingTerm = saturate(s.Smoothness + s.F0);
    float surfaceReduction = 1.0 / (m.roughness2 + 1.0);
    float specular = surfaceReduction * lerp(s.F0, grazingTerm, fresnelTerm);
    half3 color = inputData.bakedGI * s.BaseColor + probe * specular;
    return color * occlusion;
}
