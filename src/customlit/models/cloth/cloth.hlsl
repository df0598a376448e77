// Cloth: the "Charlie" sheen (Estevez & Kulla 2017) with Ashikhmin's visibility (Neubelt &
// Pettineo's form) or the Estevez-Kulla masking, a wrapped diffuse and a subsurface colour
// (Filament's cloth model, material guide 4.12), exactly as docs/cloth.md specifies:
// same formulas, clamps and constants as the numpy reference customlit.reference.cloth, which the
// probe tests hold this code to.
//
// Units: URP's. The sheen is a physically normalised BRDF D V F and contributes pi D V F NoL; the
// diffuse is URP's Lambert without 1/pi. A light contributes
//   (BaseColor wrap(N.L) saturate(SubsurfaceColor + NoL) + pi D V SheenColor NoL) lightColor attenuation
// (diffuse: wrapped), or (BaseColor NoL + pi D V SheenColor NoL) lightColor attenuation (diffuse:
// lambert, Filament's cloth without a subsurface colour: no wrap, no tint).
// Roughness is how far the fibres stray from the normal: alpha = max(1 - Smoothness, 0.045)^2.
//
// Options (compile-time symbols, fixed before printing):
//   CL_CLOTH_VISIBILITY_ASHIKHMIN / _CHARLIE   1 / (4 (NoL + NoV - NoL NoV)) / G / (4 NoL NoV) with
//                                             the Estevez-Kulla Lambda fit (no terminator softening)
//   CL_CLOTH_DIFFUSE_WRAPPED / _LAMBERT        wrapped diffuse with subsurface tint / plain Lambert
//   CL_CLOTH_ENV_TABLE / _FIT                  environment albedo E(NoV, alpha) from the shipped
//                                             table _ClothDFG / from an analytic fit
//   CL_CLOTH_SHEEN_CHARLIE / _ZELTNER          the Charlie sheen above / Zeltner, Burley and Chiang's
//                                             multiple-scattering LTC sheen, layered over the diffuse
//                                             by its albedo (visibility and env do not apply)
//
// Every quantity is float: the Charlie lobe raises sin^2(theta_h) to 1/(2 alpha), up to 247, and
// half precision would lose it.

// ---- Constants --------------------------------------------------------------------------------
// Filament's floor on the perceptual roughness of cloth: alpha >= 0.045^2 = 0.002025.
static const float CL_CLOTH_MIN_PERCEPTUAL_ROUGHNESS = 0.045;
// Filament's MIN_N_DOT_V: NoV = max(N.V, 1e-4) keeps 1/NoV finite at the silhouette.
static const float CL_CLOTH_MIN_NOV = 1.0e-4;
// Filament's floor on sin^2(theta_h) in D_Charlie, 2^-7 (so that sin2h^2 is a normal half).
static const float CL_CLOTH_MIN_SIN2_H = 0.0078125;
// Floor of the Ashikhmin denominator 4 (NoL + NoV - NoL NoV): V <= 65274, inside half range.
static const float CL_CLOTH_MIN_ASHIKHMIN_DENOM = 1.532e-5;
// Diffuse wrap w = 0.5: saturate((N.L + w) / (1 + w)^2), energy conserving over the sphere.
static const float CL_CLOTH_WRAP = 0.5;
static const float CL_CLOTH_WRAP_SCALE = 0.4444444444;   // 1 / (1 + w)^2
static const float CL_CLOTH_INV_TWO_PI = 0.1591549431;
// Estevez-Kulla Lambda fit L(x) = a / (1 + b x^c) + d x + e: each coefficient is lerped from its
// value at alpha = 1 (_1) to its value at alpha = 0 (_0) over t = (1 - alpha)^2.
static const float CL_CLOTH_EK_A_1 = 21.5473;
static const float CL_CLOTH_EK_A_0 = 25.3245;
static const float CL_CLOTH_EK_B_1 = 3.82987;
static const float CL_CLOTH_EK_B_0 = 3.32435;
static const float CL_CLOTH_EK_C_1 = 0.19823;
static const float CL_CLOTH_EK_C_0 = 0.16801;
static const float CL_CLOTH_EK_D_1 = -1.97760;
static const float CL_CLOTH_EK_D_0 = -1.27393;
static const float CL_CLOTH_EK_E_1 = -4.32054;
static const float CL_CLOTH_EK_E_0 = -4.85967;

// ---- Specular: the Charlie sheen ----------------------------------------------------------------
// D_Charlie = (2 + 1/alpha) max(1 - NoH^2, 2^-7)^(1/(2 alpha)) / (2 pi): an inverted lobe in
// sin(theta_h), brightest for half vectors at the horizon (light grazing along the fibres).
float CL_ClothDistribution(float alpha, float NoH)
{
    float invAlpha = 1.0 / alpha;
    float sin2h = max(1.0 - NoH * NoH, CL_CLOTH_MIN_SIN2_H);
    return (2.0 + invAlpha) * pow(sin2h, 0.5 * invAlpha) * CL_CLOTH_INV_TWO_PI;
}

// The Lambda fit's coefficients at one alpha (visibility: charlie; zero otherwise).
struct CL_ClothLambdaFit
{
    float a;
    float b;
    float c;
    float d;
    float e;
    float twoLHalf;   // 2 L(0.5): the mirror term of the upper branch
};

float CL_ClothLambdaL(CL_ClothLambdaFit k, float x)
{
    return k.a / (1.0 + k.b * pow(x, k.c)) + k.d * x + k.e;
}

CL_ClothLambdaFit CL_ClothLambdaCoefficients(float alpha)
{
    float t = (1.0 - alpha) * (1.0 - alpha);
    CL_ClothLambdaFit k;
    k.a = lerp(CL_CLOTH_EK_A_1, CL_CLOTH_EK_A_0, t);
    k.b = lerp(CL_CLOTH_EK_B_1, CL_CLOTH_EK_B_0, t);
    k.c = lerp(CL_CLOTH_EK_C_1, CL_CLOTH_EK_C_0, t);
    k.d = lerp(CL_CLOTH_EK_D_1, CL_CLOTH_EK_D_0, t);
    k.e = lerp(CL_CLOTH_EK_E_1, CL_CLOTH_EK_E_0, t);
    k.twoLHalf = 0.0;
    k.twoLHalf = 2.0 * CL_ClothLambdaL(k, 0.5);
    return k;
}

CL_ClothLambdaFit CL_ClothNoLambdaFit()
{
    CL_ClothLambdaFit k;
    k.a = 0.0;
    k.b = 0.0;
    k.c = 0.0;
    k.d = 0.0;
    k.e = 0.0;
    k.twoLHalf = 0.0;
    return k;
}

#if defined(CL_CLOTH_VISIBILITY_CHARLIE)
// Lambda(c) = exp(L(c)) for c < 0.5, exp(2 L(0.5) - L(1 - c)) above: the fit is only accurate on
// the lower half, so the upper half mirrors it (Lambda(1) ~ 1e-8, Lambda(0) ~ exp(17)).
float CL_ClothLambda(CL_ClothLambdaFit k, float cosTheta)
{
    float c = saturate(cosTheta);
    float l = c < 0.5 ? CL_ClothLambdaL(k, c) : k.twoLHalf - CL_ClothLambdaL(k, 1.0 - c);
    return exp(l);
}

// V NoL for the Estevez-Kulla visibility G / (4 NoL NoV), G = 1 / (1 + Lambda(NoV) + Lambda(NoL)):
// the NoL cancels, and the lobe is 0 where the light is below the surface.
float CL_ClothVisibilityNoL(float NoV, float NoL, CL_ClothLambdaFit k, float lambdaV)
{
    float G = 1.0 / (1.0 + lambdaV + CL_ClothLambda(k, NoL));
    return NoL > 0.0 ? G / (4.0 * NoV) : 0.0;
}
#else
// V NoL for Ashikhmin's visibility 1 / (4 (NoL + NoV - NoL NoV)), not saturated: V may exceed 1.
float CL_ClothVisibilityNoL(float NoV, float NoL)
{
    return NoL / max(4.0 * (NoL + NoV - NoL * NoV), CL_CLOTH_MIN_ASHIKHMIN_DENOM);
}
#endif

// ---- Diffuse --------------------------------------------------------------------------------------
#if defined(CL_CLOTH_DIFFUSE_LAMBERT)
// URP's Lambert, BaseColor NoL.
float3 CL_ClothDiffuse(float3 baseColor, float3 subsurfaceColor, float NoLUnclamped, float NoL)
{
    return baseColor * NoL;
}
#else
// Filament's energy-conserving wrap on the unclamped N.L, times the cheap subsurface tint
// saturate(SubsurfaceColor + NoL), which colours the side turned away from the light.
float CL_ClothWrap(float cosTheta)
{
    return saturate((cosTheta + CL_CLOTH_WRAP) * CL_CLOTH_WRAP_SCALE);
}

float3 CL_ClothSubsurfaceTint(float3 subsurfaceColor, float cosTheta)
{
    return saturate(subsurfaceColor + float3(cosTheta, cosTheta, cosTheta));
}

float3 CL_ClothDiffuse(float3 baseColor, float3 subsurfaceColor, float NoLUnclamped, float NoL)
{
    return baseColor * CL_ClothWrap(NoLUnclamped) * CL_ClothSubsurfaceTint(subsurfaceColor, NoL);
}
#endif

// ---- Environment albedo E(NoV, alpha) ----------------------------------------------------------
// E = int D V NoL dw_L of a white sheen: what the reflection probe is scaled by. It exceeds 1 for
// smooth cloth seen at grazing angles (both visibilities); the caller clamps it to [0, 1].
// Both forms read the roughness as y = ln(p / 0.045) / ln(1 / 0.045): the sheen of smooth cloth
// lives at NoV ~ p, so equal steps in log p see equal changes (customlit.models.cloth.dfg).
static const float CL_CLOTH_INV_LOG_P_RANGE = 0.3225403068;   // 1 / ln(1 / 0.045)

float CL_ClothLogRoughness(float perceptualRoughness)
{
    return saturate(log(perceptualRoughness * (1.0 / CL_CLOTH_MIN_PERCEPTUAL_ROUGHNESS)) * CL_CLOTH_INV_LOG_P_RANGE);
}

#if defined(CL_CLOTH_ENV_TABLE) && !defined(CL_CLOTH_SHEEN_ZELTNER)
// _ClothDFG (customlit.models.cloth.dfg) holds E / (1 + E): R for Ashikhmin's visibility, G for
// the Estevez-Kulla one, 257 x 129 texels whose centres sit at x = (NoV (1 + p) / (NoV + p))^(1/3)
// and y = the log roughness, in steps of 1 / (size - 1). E / (1 + E) is smooth where E crosses 1
// (a clamped table has a kink there), so the clamp comes after filtering and decoding.
static const float CL_CLOTH_DFG_WIDTH = 257.0;
static const float CL_CLOTH_DFG_HEIGHT = 129.0;

float CL_ClothEnvironmentAlbedo(float NoV, float perceptualRoughness)
{
    float p = perceptualRoughness;
    float x = pow(NoV * (1.0 + p) / (NoV + p), 1.0 / 3.0);
    float2 size = float2(CL_CLOTH_DFG_WIDTH, CL_CLOTH_DFG_HEIGHT);
    float2 uv = (saturate(float2(x, CL_ClothLogRoughness(p))) * (size - 1.0) + 0.5) / size;
    float4 texel = SAMPLE_TEXTURE2D_LOD(_ClothDFG, sampler_ClothDFG, uv, 0.0);
    #if defined(CL_CLOTH_VISIBILITY_CHARLIE)
    float t = texel.g;
    #else
    float t = texel.r;
    #endif
    // t <= 1/2 is E <= 1, all of E the indirect term takes (it saturates E): a missing or wrong
    // texture (Unity's white, t = 1) would otherwise decode to E = 1e6.
    t = clamp(t, 0.0, 0.5);
    return t / (1.0 - t);
}
#else
// The fit (tools/cloth_fit.py): E ~ exp(a NoV + b) + c + d NoV, with a..d polynomials in the
// log roughness y (Horner form, highest power first). The exponential is the grazing peak of smooth
// cloth, the linear part the slow fall-off of rough cloth. Max error of saturate(E) against the exact
// albedo: 0.026 (Ashikhmin), 0.12 (Charlie; docs/cloth.md).
float CL_ClothEnvironmentAlbedo(float NoV, float perceptualRoughness)
{
    float y = CL_ClothLogRoughness(perceptualRoughness);
    #if defined(CL_CLOTH_VISIBILITY_CHARLIE)
    float a = (((81.1666 * y - 181.103) * y + 100.633) * y + 23.4407) * y - 25.9027;
    float b = (((-11.9737 * y + 28.5408) * y - 20.3755) * y + 2.37299) * y + 1.19001;
    float c = (((-0.120363 * y + 1.66607) * y - 2.12017) * y + 0.705257) * y - 0.0400868;
    float d = 0.0;
    #else
    float a = ((11.9924 * y - 52.9266) * y + 59.785) * y - 26.3992;
    float b = ((0.587824 * y - 2.34557) * y - 1.76314) * y + 1.83046;
    float c = ((-0.550031 * y + 0.486103) * y + 0.5552) * y - 0.0577981;
    float d = ((-1.21602 * y + 3.12202) * y - 2.29041) * y + 0.0751690;
    #endif
    return exp(min(a * NoV + b, 8.0)) + c + d * NoV;
}
#endif

// ---- Model interface ----------------------------------------------------------------------------
#if !defined(CL_CLOTH_SHEEN_ZELTNER)
struct CL_ModelData
{
    float alpha;              // max(1 - smoothness, 0.045)^2
    float perceptualRoughness;
    float NoV;                // max(N.V, 1e-4)
    float3 sheenColor;
    float3 subsurfaceColor;
    CL_ClothLambdaFit lambdaFit;   // visibility: charlie (zero otherwise)
    float lambdaV;                 // Lambda(NoV): the view's share of G, per pixel (charlie)
};

CL_ModelData CL_ModelSetup(CustomLitSurface s, InputData inputData)
{
    CL_ModelData m;
    m.perceptualRoughness = max(1.0 - s.Smoothness, CL_CLOTH_MIN_PERCEPTUAL_ROUGHNESS);
    m.alpha = m.perceptualRoughness * m.perceptualRoughness;
    m.NoV = max(dot(inputData.normalWS, inputData.viewDirectionWS), CL_CLOTH_MIN_NOV);
    m.sheenColor = s.SheenColor;
    m.subsurfaceColor = s.SubsurfaceColor;
    #if defined(CL_CLOTH_VISIBILITY_CHARLIE)
    m.lambdaFit = CL_ClothLambdaCoefficients(m.alpha);
    m.lambdaV = CL_ClothLambda(m.lambdaFit, m.NoV);
    #else
    m.lambdaFit = CL_ClothNoLambdaFit();
    m.lambdaV = 0.0;
    #endif
    return m;
}

// pi D V NoL F: the sheen of one light in URP units.
float3 CL_ClothSheen(CL_ModelData m, float NoL, float NoH)
{
    float D = CL_ClothDistribution(m.alpha, NoH);
    #if defined(CL_CLOTH_VISIBILITY_CHARLIE)
    float visNoL = CL_ClothVisibilityNoL(m.NoV, NoL, m.lambdaFit, m.lambdaV);
    #else
    float visNoL = CL_ClothVisibilityNoL(m.NoV, NoL);
    #endif
    return (PI * D * visNoL) * m.sheenColor;
}

half3 CL_ModelDirect(CL_ModelData m, CustomLitSurface s, Light light, InputData inputData)
{
    float3 N = inputData.normalWS;
    float3 L = light.direction;
    float NoLUnclamped = dot(N, L);
    float NoL = saturate(NoLUnclamped);
    float3 H = SafeNormalize(L + float3(inputData.viewDirectionWS));
    float NoH = saturate(dot(N, H));
    float3 diffuse = CL_ClothDiffuse(s.BaseColor, m.subsurfaceColor, NoLUnclamped, NoL);
    float3 radiance = float3(light.color) * (light.distanceAttenuation * light.shadowAttenuation);
    // NaN-safe in both languages (GLSL's max keeps NaN).
    return max0((diffuse + CL_ClothSheen(m, NoL, NoH)) * radiance);
}

// SH diffuse with the view-side wrap and tint (docs/cloth.md, "Indirect"), and the reflection probe along
// reflect(-V, N) times the sheen colour times the cloth directional albedo clamped to [0, 1]
// (Ashikhmin's albedo exceeds 1 for smooth cloth at grazing angles).
half3 CL_ModelIndirect(CL_ModelData m, CustomLitSurface s, InputData inputData, half occlusion)
{
    float3 V = inputData.viewDirectionWS;
    float3 N = inputData.normalWS;
    float3 diffuse = float3(inputData.bakedGI) * s.BaseColor;
    #if !defined(CL_CLOTH_DIFFUSE_LAMBERT)
    diffuse *= CL_ClothWrap(m.NoV) * CL_ClothSubsurfaceTint(m.subsurfaceColor, m.NoV);
    #endif
    float3 R = reflect(-V, N);
    half3 probe = GlossyEnvironmentReflection(R, inputData.positionWS, m.perceptualRoughness, 1.0,
                                              inputData.normalizedScreenSpaceUV);
    float E = saturate(CL_ClothEnvironmentAlbedo(m.NoV, m.perceptualRoughness));
    return max0(diffuse + float3(probe) * m.sheenColor * E) * occlusion;
}
#else
// ---- sheen: zeltner ---------------------------------------------------------------------------
// Zeltner, Burley and Chiang, "Practical Multiple-Scattering Sheen Using Linearly Transformed
// Cosines" (2022): the reflectance of a layer of fibres with every order of scattering, fitted per
// (NoV, r) by a linearly transformed cosine D(L), which integrates to 1 and holds the cosine, and a
// directional albedo E(NoV, r), which is at most 0.75: the layer never reflects more than it gets.
// The closed-form fits are the ones MaterialX evaluates (mx_microfacet_sheen.glsl, OpenPBR's fuzz);
// customlit.reference.cloth.zeltner_* restates them and tests/test_cloth_zeltner.py holds this code to
// MaterialX's own GLSL. A light contributes, in URP units (pi f NoL with f NoL = E D):
//   (diffuse (1 - E) + pi E D(L) SheenColor) lightColor attenuation
// the albedo scaling with which OpenPBR layers fuzz over its base (a grey transmittance 1 - E, the
// untinted albedo). r is the perceptual roughness max(1 - Smoothness, 0.045) (docs/cloth.md says why;
// it never reaches the fits' lower end, 0.01).
// The LTC's inverse matrix is [[a, 0, b], [0, a, 0], [0, 0, 1]] in the frame (X, Y, N), X the view's
// direction in the tangent plane: D(w) = max(w.z, 0) a^2 / (pi |M^-1 w|^4). Only X's coordinate of L
// and the square of Y's are needed (the lobe is symmetric in Y), so the frame is one axis per pixel and one dot product per light.
static const float CL_CLOTH_INV_SQRT_TWO_PI = 0.3989422804;

// E(NoV, r): a Gaussian in NoV whose width, centre and offset are rational in r.
float CL_ClothZeltnerAlbedo(float x, float y)
{
    float s = y * (0.0206607 + 1.58491 * y) / (0.0379424 + y * (1.32227 + y));
    float m = y * (-0.193854 + y * (-1.14885 + y * (1.7932 - 0.95943 * y * y))) / (0.046391 + y);
    float o = y * (0.000654023 + (-0.0207818 + 0.119681 * y) * y) / (1.26264 + y * (-1.92021 + y));
    float z = (x - m) / s;
    return exp(-0.5 * z * z) * CL_CLOTH_INV_SQRT_TWO_PI / s + o;
}

// (a, b) of the inverse LTC matrix at (NoV, r).
float2 CL_ClothZeltnerLTC(float x, float y)
{
    float a = (2.58126 * x + 0.813703 * y) * y / (1.0 + 0.310327 * x * x + 2.60994 * x * y);
    float b = sqrt(1.0 - x) * (y - 1.0) * y * y * y / (0.0000254053 + 1.71228 * x - 1.71506 * x * y + 1.34174 * y * y);
    return float2(a, b);
}

struct CL_ModelData
{
    float perceptualRoughness;   // r of the fits, and the reflection probe's roughness
    float NoV;                   // N.V clamped to [1e-4, 1]
    float3 tangent;              // the frame's X axis, V - N (N.V) normalised; 0 when V is along N (wx = 0)
    float albedo;                // E(NoV, r), clamped to [0, 1] (the fit dips 2e-5 below 0)
    float2 ltc;                  // (a, b)
    float3 sheenColor;
    float3 subsurfaceColor;
};

CL_ModelData CL_ModelSetup(CustomLitSurface s, InputData inputData)
{
    CL_ModelData m;
    m.perceptualRoughness = max(1.0 - s.Smoothness, CL_CLOTH_MIN_PERCEPTUAL_ROUGHNESS);
    float NoVRaw = dot(inputData.normalWS, inputData.viewDirectionWS);
    // At most 1: URP's half3 view vector is 1 + 2^-11 long at worst, and the LTC fit's
    // sqrt(1 - NoV) turns NaN above 1 (a mobile GPU's half input, not only the precision: half option).
    m.NoV = clamp(NoVRaw, CL_CLOTH_MIN_NOV, 1.0);
    // X = V - N (N.V), as MaterialX builds it: 1 - (N.V)^2 would lose the tangent part of a view
    // 1e-3 off the normal to float32 cancellation (and assume |V| = 1 exactly).
    m.tangent = inputData.viewDirectionWS - inputData.normalWS * NoVRaw;
    float tangent2 = dot(m.tangent, m.tangent);
    m.tangent *= tangent2 > 0.0 ? rsqrt(tangent2) : 0.0;
    m.albedo = saturate(CL_ClothZeltnerAlbedo(m.NoV, m.perceptualRoughness));
    m.ltc = CL_ClothZeltnerLTC(m.NoV, m.perceptualRoughness);
    m.sheenColor = s.SheenColor;
    m.subsurfaceColor = s.SubsurfaceColor;
    return m;
}

// pi E D(L) SheenColor: the sheen of one light in URP units (the pi of D's 1/pi cancels).
float3 CL_ClothZeltnerSheen(CL_ModelData m, float NoLUnclamped, float3 L)
{
    float wx = dot(L, m.tangent);
    float wy2 = max(1.0 - wx * wx - NoLUnclamped * NoLUnclamped, 0.0);
    float a = m.ltc.x;
    float ox = a * wx + m.ltc.y * NoLUnclamped;
    float len2 = ox * ox + a * a * wy2 + NoLUnclamped * NoLUnclamped;
    float q = a / max(len2, 1.0e-30);
    float lobe = NoLUnclamped > 0.0 ? NoLUnclamped * q * q : 0.0;
    return (m.albedo * lobe) * m.sheenColor;
}

half3 CL_ModelDirect(CL_ModelData m, CustomLitSurface s, Light light, InputData inputData)
{
    float3 N = inputData.normalWS;
    float3 L = light.direction;
    float NoLUnclamped = dot(N, L);
    float NoL = saturate(NoLUnclamped);
    float3 diffuse = CL_ClothDiffuse(s.BaseColor, m.subsurfaceColor, NoLUnclamped, NoL) * (1.0 - m.albedo);
    float3 radiance = float3(light.color) * (light.distanceAttenuation * light.shadowAttenuation);
    return max0((diffuse + CL_ClothZeltnerSheen(m, NoLUnclamped, L)) * radiance);
}

// The same layering for the environment: the SH diffuse (wrapped and tinted as above) times 1 - E,
// and the reflection probe along reflect(-V, N) times SheenColor times E, from the same fit.
half3 CL_ModelIndirect(CL_ModelData m, CustomLitSurface s, InputData inputData, half occlusion)
{
    float3 V = inputData.viewDirectionWS;
    float3 N = inputData.normalWS;
    float3 diffuse = float3(inputData.bakedGI) * s.BaseColor * (1.0 - m.albedo);
    #if !defined(CL_CLOTH_DIFFUSE_LAMBERT)
    diffuse *= CL_ClothWrap(m.NoV) * CL_ClothSubsurfaceTint(m.subsurfaceColor, m.NoV);
    #endif
    float3 R = reflect(-V, N);
    half3 probe = GlossyEnvironmentReflection(R, inputData.positionWS, m.perceptualRoughness, 1.0,
                                              inputData.normalizedScreenSpaceUV);
    return max0(diffuse + float3(probe) * m.sheenColor * m.albedo) * occlusion;
}
#endif
