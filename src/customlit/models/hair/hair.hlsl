// Hair: Karis 2016 ("Physically Based Hair Shading in Unreal"), the approximation of the
// Marschner / d'Eon fibre model that Unreal's HairShading evaluates, exactly as
// docs/hair.md ("The model, formula by formula") specifies it: same formulas, guards and constants as the numpy
// reference customlit.reference.hair_karis, which the probe tests hold this code to.
//
// Units: URP's. S is the fibre scattering value (it multiplies the light with no N.L and no
// 1/pi); a light contributes (pi * S + diffuse) * lightColor * attenuation. The Lambert diffuse
// is BaseColor * NoL (URP's, no 1/pi) and stands in for the multiple scattering Karis leaves out.
// The micro shadow is not here: the shared light loop applies it to every model's direct light.
//
// Strand tangent. T is the world tangent, the direction of increasing U (tangent: uv) or the
// TangentTS port taken to world space by tangentToWorld (tangent: map). The Karis formulas want
// t pointing toward the root; with U growing root -> tip (strand: root_to_tip, the default)
// t = -T, with strand: tip_to_root t = +T.
//
// Options (compile-time symbols, fixed before printing):
//   CL_HAIR_ANGLES_FAST / _REFERENCE     cos(theta_d), cos(phi/2) from dot-product identities /
//                                        from asin/acos
//   CL_HAIR_DIFFUSE_LAMBERT / _KAJIYA    BaseColor * NoL / Unreal's Kajiya-Kay multi-scatter hack
//   CL_HAIR_LOBES_R, _TT, _TRT           which lobes S sums (any non-empty subset)
//   CL_HAIR_TANGENT_UV / _MAP            where T comes from
//   CL_HAIR_STRAND_ROOT_TO_TIP / _TIP_TO_ROOT   which way U runs along a strand
//
// Every quantity of the BSDF is float by default: the narrowest lobe is 1e-4 wide in sin(theta)
// and a 16-bit float cannot resolve it. The precision: half option declares it half for speed
// (CL_HAIR_PRECISION_HALF guards what half breaks; docs/hair.md charts what it costs).

// ---- Constants --------------------------------------------------------------------------------
// Fresnel reflectance at normal incidence of keratin, ((1 - eta) / (1 + eta))^2 with eta = 1.55.
static const float CL_HAIR_F0 = 0.0465205690;
// Cuticle scale tilt, alpha_R = -2 * 0.035 rad (Unreal's Shift = 0.035): the R shift uses its
// sine and cosine, written out so that the fast path carries no trigonometry at all.
static const float CL_HAIR_SIN_ALPHA_R = -0.0699428473;   // sin(-0.07)
static const float CL_HAIR_COS_ALPHA_R = 0.9975510003;    // cos(-0.07)
// TT and TRT shifts are used as offsets in sin(theta) directly: alpha_TT = 0.035, alpha_TRT = 0.14.
static const float CL_HAIR_ALPHA_TT = 0.035;
static const float CL_HAIR_ALPHA_TRT = 0.14;
// Roughness clamp [1/255, 1] (Unreal's ClampedRoughness).
static const float CL_HAIR_MIN_ROUGHNESS = 0.00392156863;
// Guards (docs/hair.md): lobe width floor, cos(theta_d) floor, colour floor inside pow, and the
// +1e-4 inside the rsqrt of cos(phi) that keeps L = +-t or V = +-t (zero projections) finite.
static const float CL_HAIR_MIN_WIDTH = 1.0e-4;
static const float CL_HAIR_MIN_COS_THETA_D = 1.0e-3;
static const float CL_HAIR_MIN_BASE_COLOR = 1.0e-4;
static const float CL_HAIR_COS_PHI_EPS = 1.0e-4;
// 1 / sqrt(2 pi): the normalisation of the unit-area Gaussian g.
static const float CL_HAIR_INV_SQRT_2PI = 0.3989422804;
// sqrt(2): the R width B_R * sqrt(2) * cos(phi/2).
static const float CL_HAIR_SQRT2 = 1.4142135624;
// Karis' fit of the modified index for eta = 1.55: n' = 1.19 / cos(theta_d) + 0.36 cos(theta_d).
static const float CL_HAIR_N_PRIME_A = 1.19;
static const float CL_HAIR_N_PRIME_B = 0.36;
// Azimuthal fits: N_TT = exp(-3.65 cos(phi) - 3.98), N_TRT = exp(17 cos(phi) - 16.78).
static const float CL_HAIR_TT_N_SLOPE = -3.65;
static const float CL_HAIR_TT_N_OFFSET = -3.98;
static const float CL_HAIR_TRT_N_SLOPE = 17.0;
static const float CL_HAIR_TRT_N_OFFSET = -16.78;
// TT fibre-offset fit h = cos(phi/2) (1 + (0.6 - 0.8 cos(phi)) / n').
static const float CL_HAIR_TT_H_A = 0.6;
static const float CL_HAIR_TT_H_B = 0.8;
// Absorption path-length scales: TT 0.5 sqrt(1 - (h/n')^2) / cos(theta_d), TRT 0.8 / cos(theta_d),
// and the TRT Fresnel argument F(0.5 cos(theta_d)) (fixed h = sqrt(3)/2).
static const float CL_HAIR_TT_ABSORPTION = 0.5;
static const float CL_HAIR_TRT_ABSORPTION = 0.8;
static const float CL_HAIR_TRT_FRESNEL = 0.5;
// Kajiya-Kay hack (Unreal's KajiyaKayDiffuseAttenuation): lerp weight toward 1 - |t.L|; wrap 1
// gives saturate((fakeN.L + 1) / 4).
static const float CL_HAIR_KK_LERP = 0.33;
static const float CL_HAIR_KK_WRAP = 1.0;
// Environment lobe integrals (indirect specular): the azimuthal terms integrated over phi in
// [-pi, pi]. R: int 0.25 cos(phi/2) = 1. TT: 2 pi e^-3.98 I0(3.65). TRT: 2 pi e^-16.78 I0(17).
// (I0 the modified Bessel function; values computed to 1e-12 by its series and by quadrature.)
static const float CL_HAIR_ENV_N_R = 1.0;
static const float CL_HAIR_ENV_N_TT = 0.9832831286;
static const float CL_HAIR_ENV_N_TRT = 0.7633151500;

// ---- Angles -----------------------------------------------------------------------------------
struct CL_HairAngles
{
    float sinThetaL;
    float sinThetaV;
    float cosThetaD;   // cos(|theta_V - theta_L| / 2), >= 1e-3
    float cosPhi;      // cosine of the azimuth between L and V around the strand (guarded)
    float cosHalfPhi;  // cos(phi / 2)
    float VoL;
};

#if defined(CL_HAIR_ANGLES_REFERENCE)
// The angles themselves. Drivers implement asin/acos as short polynomials (Mesa llvmpipe:
// 3.9e-4 rad / 1.6e-4 rad worst error, measured by customlit.measure.hair), which would
// make 'reference' less accurate than 'fast'. One Newton step against sin/cos (accurate to 6e-8
// there) brings them to ~1e-6 rad; the floor keeps the step finite at |x| = 1.
float CL_HairAsin(float x)
{
    float a = asin(x);
    return a - (sin(a) - x) / max(cos(a), 1.0e-4);
}

float CL_HairAcos(float x)
{
    float a = acos(x);
    return a + (cos(a) - x) / max(sin(a), 1.0e-4);
}
#endif

// cos(phi) from the projections of L and V on the plane normal to t (Unreal's form, with the
// +1e-4 guard: 0 when either projection vanishes, i.e. L = +-t or V = +-t).
float CL_HairCosPhi(float3 Lp, float3 Vp, float LpLen2, float VpLen2)
{
    return dot(Lp, Vp) * rsqrt(LpLen2 * VpLen2 + CL_HAIR_COS_PHI_EPS);
}

// The angle terms of one light. sinThetaV, thetaV, Vp and |Vp|^2 depend on the pixel only and
// come from CL_ModelSetup.
CL_HairAngles CL_HairLightAngles(float3 t, float3 L, float3 V, float sinThetaV, float thetaV, float3 Vp,
                                 float VpLen2)
{
    CL_HairAngles a;
    a.sinThetaV = sinThetaV;
    a.sinThetaL = clamp(dot(t, L), -1.0, 1.0);
    float3 Lp = L - a.sinThetaL * t;
    float LpLen2 = dot(Lp, Lp);
    a.cosPhi = CL_HairCosPhi(Lp, Vp, LpLen2, VpLen2);
    a.VoL = dot(V, L);
    #if defined(CL_HAIR_ANGLES_REFERENCE)
    float thetaL = CL_HairAsin(a.sinThetaL);
    a.cosThetaD = cos(0.5 * abs(thetaV - thetaL));
    a.cosHalfPhi = cos(0.5 * CL_HairAcos(clamp(a.cosPhi, -1.0, 1.0)));
    #else
    // cos(theta_d)^2 = (1 + cos(theta_V - theta_L)) / 2 with cos(theta_V - theta_L) =
    // cosL cosV + sinL sinV; cosL cosV = |Lp| |Vp| (the projections' lengths: exact for unit
    // vectors and better conditioned than sqrt(1 - sin^2) near the poles). Half angles likewise.
    a.cosThetaD = sqrt(saturate(0.5 + 0.5 * (sqrt(LpLen2 * VpLen2) + a.sinThetaL * sinThetaV)));
    a.cosHalfPhi = sqrt(saturate(0.5 + 0.5 * a.cosPhi));
    #endif
    #if defined(CL_HAIR_PRECISION_HALF)
    // In half, 1 + CL_HAIR_COS_PHI_EPS rounds to 1 (half's ulp at 1 is 2^-10), so at phi = pi
    // cos(phi) is -1 and cos(phi/2) 0, where float gives sqrt(eps / 4) = 0.005: the R lobe's width
    // r^2 sqrt(2) cos(phi/2) would collapse to the 1e-4 floor. Floor cos(phi/2) where float has it
    // (a literal: a new global would change the float include's text).
    a.cosHalfPhi = max(a.cosHalfPhi, 0.005);
    #endif
    a.cosThetaD = max(a.cosThetaD, CL_HAIR_MIN_COS_THETA_D);
    return a;
}

// ---- Shared terms -----------------------------------------------------------------------------
// Unit-area Gaussian g(B, x) = exp(-x^2 / (2 B^2)) / (sqrt(2 pi) B), the longitudinal term M
// of every lobe; B >= 1e-4 keeps the smoothest hair finite.
float CL_HairGaussian(float width, float x)
{
    float b = max(width, CL_HAIR_MIN_WIDTH);
    #if defined(CL_HAIR_PRECISION_HALF)
    // In half, b * b underflows to 0 for b < 2^-12 (the R lobe at phi = pi, TT above smoothness
    // 0.985): x^2 / 0 is Inf (0 / 0 NaN at the peak). x / b does not underflow.
    float z = x / b;
    return exp(-0.5 * z * z) * (CL_HAIR_INV_SQRT_2PI / b);
    #else
    return exp(-0.5 * x * x / (b * b)) * (CL_HAIR_INV_SQRT_2PI / b);
    #endif
}

// Schlick's Fresnel for eta = 1.55: F0 + (1 - F0)(1 - c)^5.
float CL_HairFresnel(float cosTheta)
{
    float m = 1.0 - cosTheta;
    float m2 = m * m;
    return CL_HAIR_F0 + (1.0 - CL_HAIR_F0) * (m2 * m2 * m);
}

// Karis' modified index for the azimuthal plane, n' = 1.19 / cos(theta_d) + 0.36 cos(theta_d).
float CL_HairModifiedIndex(float cosThetaD)
{
    return CL_HAIR_N_PRIME_A / cosThetaD + CL_HAIR_N_PRIME_B * cosThetaD;
}

// Absorption along a path: BaseColor^exponent, with the colour floored so pow stays finite.
float3 CL_HairAbsorption(float3 baseColor, float exponent)
{
    float3 c = max(baseColor, float3(CL_HAIR_MIN_BASE_COLOR, CL_HAIR_MIN_BASE_COLOR, CL_HAIR_MIN_BASE_COLOR));
    return pow(c, float3(exponent, exponent, exponent));
}

// ---- R: reflection off the cuticle ------------------------------------------------------------
// The R peak sits at sinL + sinV = s_R, s_R = 2 sin(a_R) (cos(a_R) cos(phi/2) cosV + sin(a_R) sinV):
// the cuticle tilt a_R < 0 moves the reflection toward the tip.
float CL_HairShiftR(float cosHalfPhi, float sinThetaV, float cosThetaV)
{
    return 2.0 * CL_HAIR_SIN_ALPHA_R * (CL_HAIR_COS_ALPHA_R * cosHalfPhi * cosThetaV + CL_HAIR_SIN_ALPHA_R * sinThetaV);
}

// M_R = g(r^2 sqrt(2) cos(phi/2), sinL + sinV - s_R): narrower toward back-scattering.
float CL_HairLongitudinalR(CL_HairAngles a, float roughness2, float cosThetaV)
{
    float width = roughness2 * CL_HAIR_SQRT2 * a.cosHalfPhi;
    return CL_HairGaussian(width, a.sinThetaL + a.sinThetaV - CL_HairShiftR(a.cosHalfPhi, a.sinThetaV, cosThetaV));
}

// N_R = 0.25 cos(phi/2).
float CL_HairAzimuthalR(CL_HairAngles a)
{
    return 0.25 * a.cosHalfPhi;
}

// A_R = F(sqrt(saturate(0.5 + 0.5 V.L))): Fresnel at the half angle between V and L.
float CL_HairAttenuationR(CL_HairAngles a)
{
    return CL_HairFresnel(sqrt(saturate(0.5 + 0.5 * a.VoL)));
}

float CL_HairLobeR(CL_HairAngles a, float roughness2, float cosThetaV)
{
    return CL_HairLongitudinalR(a, roughness2, cosThetaV) * CL_HairAzimuthalR(a) * CL_HairAttenuationR(a);
}

// ---- TT: transmission through the fibre -------------------------------------------------------
// M_TT = g(r^2 / 2, sinL + sinV - a_TT).
float CL_HairLongitudinalTT(CL_HairAngles a, float roughness2)
{
    return CL_HairGaussian(0.5 * roughness2, a.sinThetaL + a.sinThetaV - CL_HAIR_ALPHA_TT);
}

// N_TT = exp(-3.65 cos(phi) - 3.98): peaks when the light is behind the strand (phi = pi).
float CL_HairAzimuthalTT(CL_HairAngles a)
{
    return exp(CL_HAIR_TT_N_SLOPE * a.cosPhi + CL_HAIR_TT_N_OFFSET);
}

// A_TT = (1 - F(cos(theta_d) sqrt(1 - h^2)))^2 BaseColor^(0.5 sqrt(1 - (h/n')^2) / cos(theta_d)),
// h = cos(phi/2) (1 + (0.6 - 0.8 cos(phi)) / n'): two Fresnel transmissions and one chord of
// absorption (docs/hair.md's colour-as-absorption form, Unreal's legacy path).
float3 CL_HairAttenuationTT(CL_HairAngles a, float3 baseColor)
{
    float nPrime = CL_HairModifiedIndex(a.cosThetaD);
    float h = a.cosHalfPhi * (1.0 + (CL_HAIR_TT_H_A - CL_HAIR_TT_H_B * a.cosPhi) / nPrime);
    float hOverN = h / nPrime;
    float transmit = 1.0 - CL_HairFresnel(a.cosThetaD * sqrt(max0(1.0 - h * h)));
    float exponent = CL_HAIR_TT_ABSORPTION * sqrt(max0(1.0 - hOverN * hOverN)) / a.cosThetaD;
    return (transmit * transmit) * CL_HairAbsorption(baseColor, exponent);
}

float3 CL_HairLobeTT(CL_HairAngles a, float roughness2, float3 baseColor)
{
    return (CL_HairLongitudinalTT(a, roughness2) * CL_HairAzimuthalTT(a)) * CL_HairAttenuationTT(a, baseColor);
}

// ---- TRT: internal reflection -----------------------------------------------------------------
// M_TRT = g(2 r^2, sinL + sinV - a_TRT).
float CL_HairLongitudinalTRT(CL_HairAngles a, float roughness2)
{
    return CL_HairGaussian(2.0 * roughness2, a.sinThetaL + a.sinThetaV - CL_HAIR_ALPHA_TRT);
}

// N_TRT = exp(17 cos(phi) - 16.78): a forward glint around phi = 0.
float CL_HairAzimuthalTRT(CL_HairAngles a)
{
    return exp(CL_HAIR_TRT_N_SLOPE * a.cosPhi + CL_HAIR_TRT_N_OFFSET);
}

// A_TRT = (1 - f)^2 f BaseColor^(0.8 / cos(theta_d)), f = F(0.5 cos(theta_d)).
float3 CL_HairAttenuationTRT(float cosThetaD, float3 baseColor)
{
    float f = CL_HairFresnel(CL_HAIR_TRT_FRESNEL * cosThetaD);
    return ((1.0 - f) * (1.0 - f) * f) * CL_HairAbsorption(baseColor, CL_HAIR_TRT_ABSORPTION / cosThetaD);
}

float3 CL_HairLobeTRT(CL_HairAngles a, float roughness2, float3 baseColor)
{
    return (CL_HairLongitudinalTRT(a, roughness2) * CL_HairAzimuthalTRT(a)) * CL_HairAttenuationTRT(a.cosThetaD,
                                                                                                     baseColor);
}

// ---- Diffuse ------------------------------------------------------------------------------------
#if defined(CL_HAIR_DIFFUSE_KAJIYA)
// Unreal's KajiyaKayDiffuseAttenuation in URP units (times pi), with Scatter = 1 and no
// transmission shadow (URP has no deep shadow map, so the ScatterTint is 1):
// sqrt(BaseColor) lerp(saturate((fakeN.L + 1) / 4), 1 - |t.L|, 0.33); no N.L (the wrap replaces it).
float3 CL_HairDiffuseKajiya(float3 baseColor, float3 fakeNormal, float3 L, float sinThetaL)
{
    float wrapNoL = saturate((dot(fakeNormal, L) + CL_HAIR_KK_WRAP) / ((1.0 + CL_HAIR_KK_WRAP) * (1.0 + CL_HAIR_KK_WRAP)));
    float kajiya = 1.0 - abs(sinThetaL);
    return sqrt(abs(baseColor)) * lerp(wrapNoL, kajiya, CL_HAIR_KK_LERP);
}
#else
// URP's Lambert, BaseColor * NoL (no 1/pi): the stand-in for multiple scattering.
float3 CL_HairDiffuseLambert(float3 baseColor, float3 N, float3 L)
{
    return baseColor * saturate(dot(N, L));
}
#endif

// ---- Indirect -----------------------------------------------------------------------------------
// Karis' environment approximation, in the pre-integrated form (docs/hair.md, "Indirect"): a lobe
// under a radiance that varies slowly across it returns that radiance times the lobe's integral
// over directions. With dw = d(sin theta) d(phi), a Gaussian M integrates to 1 (when the lobe
// fits inside [-1, 1]) and N integrates to CL_HAIR_ENV_N_*, so lobe p returns
// E_p = A_p(V, L_p) * int N_p, with A_p evaluated toward the lobe's fake light L_p:
//   R, TRT: L_p = the mirror of V about the strand's normal plane, V - 2 (V.t) t
//           (sinL = -sinV, phi = 0, so V.L = 1 - 2 sinV^2 and cos(theta_d) = cosV);
//   TT:     L_p = -V (sinL = -sinV, phi = pi, h = 0), the light straight through the strand.
// R and TRT read the reflection probe along their fake light; TT reads the SH ambient from
// behind the strand, SampleSH(-V).
float CL_HairEnvironmentR(float cosThetaV)
{
    return CL_HAIR_ENV_N_R * CL_HairFresnel(cosThetaV);
}

float3 CL_HairEnvironmentTT(float cosThetaD, float3 baseColor)
{
    float transmit = 1.0 - CL_HairFresnel(cosThetaD);
    return CL_HAIR_ENV_N_TT * (transmit * transmit) * CL_HairAbsorption(baseColor, CL_HAIR_TT_ABSORPTION / cosThetaD);
}

float3 CL_HairEnvironmentTRT(float cosThetaD, float3 baseColor)
{
    return CL_HAIR_ENV_N_TRT * CL_HairAttenuationTRT(cosThetaD, baseColor);
}

// ---- Model interface ----------------------------------------------------------------------------
#if defined(CL_HAIR_FIT_TABULATED) || defined(CL_HAIR_ANGLES_NORMAL)
// With fit: tabulated or angles: normal the per-pixel data grows (N for the normal shortcut, the
// tabulated lobes' tilts, variances and absorption; fields a variant does not use stay 0).
struct CL_ModelData
{
    float3 t;              // unit strand tangent toward the root
    float sinThetaV;
    float cosThetaV;       // sqrt(1 - sinV^2)
    float thetaV;          // asin(sinV) (angles: reference only; 0 otherwise)
    float3 Vp;             // V projected on the plane normal to t
    float VpLen2;
    float roughness2;      // r^2, r = clamp(1 - smoothness, 1/255, 1)
    float3 fakeNormal;     // kajiya: normalize(V - t (V.t)); 0 otherwise
    float3 N;              // the shading normal (angles: normal)
    float NoV;
    float absSinO;         // |sin(theta_o)|, the table's y
    float3 tiltSin;        // sin / cos of theta_o tilted for R, TT, TRT
    float3 tiltCos;
    float3 invVar;         // 1 / v_p
    float3 norm;           // 1 / (v_p (1 - exp(-2 / v_p)))
    float3 sigma;          // sigma_a per channel
};
#else
struct CL_ModelData
{
    float3 t;              // unit strand tangent toward the root
    float sinThetaV;
    float cosThetaV;       // sqrt(1 - sinV^2)
    float thetaV;          // asin(sinV) (angles: reference only; 0 otherwise)
    float3 Vp;             // V projected on the plane normal to t
    float VpLen2;
    float roughness2;      // r^2, r = clamp(1 - smoothness, 1/255, 1)
    float3 fakeNormal;     // kajiya: normalize(V - t (V.t)); 0 otherwise
};
#endif

#if defined(CL_HAIR_FIT_TABULATED)
// ---- fit: tabulated -----------------------------------------------------------------------------
// Chiang et al. 2016 as pbrt-v3 evaluates it, averaged over the fibre offset h (the ground truth of
// docs/hair.md): per lobe p, S_p = M_p(theta_i, theta_o) * E_p(phi, theta_o) * exp(-sigma_a L_p).
// M_p is d'Eon's longitudinal term in closed form; E_p (the h-averaged N_p A_p of a clear fibre) and
// L_p (its mean absorption path) come from _HairChiang (customlit.models.hair.table). Chiang's
// angles: sin(theta) along the root -> tip axis, -t; theta_o the view. No trigonometry: the table's
// x is sin(phi / 2) = sqrt(0.5 - 0.5 cos(phi)), the cuticle tilts are constant rotations.
// No diffuse term: the lobes (and the table's absorption) carry what Karis' Lambert stands in for.
static const float CL_HAIR_TAB_PHI = 64.0;       // texels per tile along phi
static const float CL_HAIR_TAB_SIN = 32.0;       // texels along |sin(theta_o)|
static const float CL_HAIR_TAB_WIDTH = 130.0;    // 2 tiles + 2 columns of azimuthal integrals
static const float CL_HAIR_TAB_PATH_SCALE = 8.0; // paths are stored / 8
// pbrt's cuticle tilts for alpha = 0.035 rad: R rotates theta_o by -2 alpha, TT by +alpha, TRT by +4 alpha.
static const float3 CL_HAIR_TAB_TILT_SIN = float3(-0.0699428473, 0.0349928549, 0.1395431088);
static const float3 CL_HAIR_TAB_TILT_COS = float3(0.9975510003, 0.9993875637, 0.9902160016);
// sigma_a = (ln c / D(beta_n))^2 at beta_n = 0.3 (Chiang 2016 eq. 9, pbrt's SigmaAFromReflectance).
static const float CL_HAIR_TAB_INV_D2 = 0.0288405286;
// Variance of the R lobe from smoothness: sqrt(v0) = r^2 * (polynomial in r), fitted to the
// width-matched roughness mapping of docs/hair.md; floor 1e-4 (as Karis' lobe width floor).
static const float4 CL_HAIR_TAB_STD = float4(1.3495834, 1.0102444, -1.6094460, 0.2579700);
static const float CL_HAIR_TAB_MIN_STD = 1.0e-4;
// I0(a) e^-a ~ (1 + A a + B a^2)^(-1/4) (1 + C a) / (1 + D a), B = 4 pi^2 (C / D)^4: exact at 0 and
// as a -> infinity (1 / sqrt(2 pi a)), 1.4 % at worst in between (minimax fit, docs/hair.md).
static const float CL_HAIR_TAB_I0_A = -1.519454776;
static const float CL_HAIR_TAB_I0_B = 4.984264279;
static const float CL_HAIR_TAB_I0_C = 2.753829232;
static const float CL_HAIR_TAB_I0_D = 4.619837230;

float CL_HairBesselI0Scaled(float a)
{
    float base = 1.0 + a * (CL_HAIR_TAB_I0_A + CL_HAIR_TAB_I0_B * a);
    return rsqrt(sqrt(base)) * ((1.0 + CL_HAIR_TAB_I0_C * a) / (1.0 + CL_HAIR_TAB_I0_D * a));
}

// d'Eon's M_p = exp((cos(theta_i + theta_o') - 1) / v) I0e(cos_i cos_o' / v) / (v (1 - exp(-2 / v))),
// theta_o' the tilted view. 1 - cos is taken as sin^2 / (1 + cos) where cos > 0.5: exact to the
// last bit at the peak of a lobe 1e-4 wide, where 1 - cos itself would cancel (and, with angles:
// normal's non-unit (sin, cos) pairs, the same choice for a denormal cos in every evaluation).
float CL_HairLongitudinalTabulated(float sinI, float cosI, float sinO, float cosO, float invVar, float norm)
{
    float cosSum = cosI * cosO - sinI * sinO;
    float sinSum = sinI * cosO + cosI * sinO;
    float oneMinusCos = cosSum > 0.5 ? sinSum * sinSum / (1.0 + cosSum) : 1.0 - cosSum;
    return exp(-oneMinusCos * invVar) * CL_HairBesselI0Scaled(cosI * cosO * invVar) * norm;
}

// Texel-centre coordinates: column i of a tile holds sin(phi / 2) = i / (CL_HAIR_TAB_PHI - 1).
float2 CL_HairTableUV(float column, float y)
{
    return float2((column + 0.5) / CL_HAIR_TAB_WIDTH,
                  (saturate(y) * (CL_HAIR_TAB_SIN - 1.0) + 0.5) / CL_HAIR_TAB_SIN);
}

// The largest lobe energies the generator writes (customlit.models.hair.table: the phi tiles
// E_R, E_TT, E_TRT, then their phi integrals), rounded up; tests/test_hair_tabulated.py holds
// them above the table. A lost table binds Unity's white default, and E_p = 1 with a narrow
// longitudinal lobe gives hundreds; clamped, a wrong table can give no more than the real one's
// brightest texel.
static const float4 CL_HAIR_TAB_ENERGY_MAX = float4(0.2295, 0.5928, 0.1165, 1.0);
static const float4 CL_HAIR_TAB_INTEGRAL_MAX = float4(0.9387, 0.8618, 0.1366, 1.0);

// The texels of _HairChiang at (column, |sin theta_o|) as the model reads them: lobe energies
// bounded by the table's own maxima, mean paths (stored / 8) by 1.
float4 CL_HairTableEnergy(float column, float y)
{
    float4 t = SAMPLE_TEXTURE2D_LOD(_HairChiang, sampler_HairChiang, CL_HairTableUV(column, y), 0.0);
    return clamp(t, float4(0.0, 0.0, 0.0, 0.0), CL_HAIR_TAB_ENERGY_MAX);
}

float4 CL_HairTableIntegral(float column, float y)
{
    float4 t = SAMPLE_TEXTURE2D_LOD(_HairChiang, sampler_HairChiang, CL_HairTableUV(column, y), 0.0);
    return clamp(t, float4(0.0, 0.0, 0.0, 0.0), CL_HAIR_TAB_INTEGRAL_MAX);
}

float4 CL_HairTablePath(float column, float y)
{
    return saturate(SAMPLE_TEXTURE2D_LOD(_HairChiang, sampler_HairChiang, CL_HairTableUV(column, y), 0.0));
}

float3 CL_HairScatteringTabulated(CL_ModelData m, float sinL, float cosL, float cosPhi)
{
    float sinI = -sinL;
    float3 S = float3(0.0, 0.0, 0.0);
    float x = sqrt(saturate(0.5 - 0.5 * cosPhi)) * (CL_HAIR_TAB_PHI - 1.0);
    float4 energy = CL_HairTableEnergy(x, m.absSinO);
    #if defined(CL_HAIR_LOBES_TT) || defined(CL_HAIR_LOBES_TRT)
    float4 path = CL_HairTablePath(x + CL_HAIR_TAB_PHI, m.absSinO);
    #endif
    #if defined(CL_HAIR_LOBES_R)
    float mR = CL_HairLongitudinalTabulated(sinI, cosL, m.tiltSin.x, m.tiltCos.x, m.invVar.x, m.norm.x);
    S += float3(mR, mR, mR) * energy.r;
    #endif
    #if defined(CL_HAIR_LOBES_TT)
    float mTT = CL_HairLongitudinalTabulated(sinI, cosL, m.tiltSin.y, m.tiltCos.y, m.invVar.y, m.norm.y);
    S += (mTT * energy.g) * exp(-m.sigma * (path.r * CL_HAIR_TAB_PATH_SCALE));
    #endif
    #if defined(CL_HAIR_LOBES_TRT)
    float mTRT = CL_HairLongitudinalTabulated(sinI, cosL, m.tiltSin.z, m.tiltCos.z, m.invVar.z, m.norm.z);
    S += (mTRT * energy.b) * exp(-m.sigma * (path.g * CL_HAIR_TAB_PATH_SCALE));
    #endif
    return max0(S);
}

// Per pixel: the tilted views, the three variances (v0, v0 / 4, 4 v0 as pbrt) with their
// normalisations, and the absorption.
void CL_HairSetupTabulated(inout CL_ModelData m, float smoothness, float3 baseColor, float cosO)
{
    float sinO = -m.sinThetaV;
    m.absSinO = abs(sinO);
    m.tiltSin = sinO * CL_HAIR_TAB_TILT_COS + cosO * CL_HAIR_TAB_TILT_SIN;
    m.tiltCos = abs(cosO * CL_HAIR_TAB_TILT_COS - sinO * CL_HAIR_TAB_TILT_SIN);
    float r = clamp(1.0 - smoothness, CL_HAIR_MIN_ROUGHNESS, 1.0);
    float stdDev = max(r * r * (CL_HAIR_TAB_STD.x + r * (CL_HAIR_TAB_STD.y + r * (CL_HAIR_TAB_STD.z + r * CL_HAIR_TAB_STD.w))),
                       CL_HAIR_TAB_MIN_STD);
    float v0 = stdDev * stdDev;
    float3 v = float3(v0, 0.25 * v0, 4.0 * v0);
    m.invVar = 1.0 / v;
    m.norm = m.invVar / (1.0 - exp(-2.0 * m.invVar));
    float3 lnC = log(max(baseColor, float3(CL_HAIR_MIN_BASE_COLOR, CL_HAIR_MIN_BASE_COLOR, CL_HAIR_MIN_BASE_COLOR)));
    m.sigma = lnC * lnC * CL_HAIR_TAB_INV_D2;
}

// Indirect: under radiance that varies slowly across a lobe, lobe p returns it times int S_p dw =
// int M_p (= 1) times int E_p exp(-sigma L_p) dphi, the table's last two columns (their paths are
// E-weighted means over phi). The same split as Karis': R and TRT read the probe along the mirror
// direction, TT the SH from behind.
float3 CL_HairEnvironmentTabulated(CL_ModelData m, out float3 reflected)
{
    float4 energy = CL_HairTableIntegral(2.0 * CL_HAIR_TAB_PHI, m.absSinO);
    float4 path = CL_HairTablePath(2.0 * CL_HAIR_TAB_PHI + 1.0, m.absSinO);
    reflected = float3(0.0, 0.0, 0.0);
    #if defined(CL_HAIR_LOBES_R)
    reflected += float3(energy.r, energy.r, energy.r);
    #endif
    #if defined(CL_HAIR_LOBES_TRT)
    reflected += energy.b * exp(-m.sigma * (path.g * CL_HAIR_TAB_PATH_SCALE));
    #endif
    #if defined(CL_HAIR_LOBES_TT)
    return energy.g * exp(-m.sigma * (path.r * CL_HAIR_TAB_PATH_SCALE));
    #else
    return float3(0.0, 0.0, 0.0);
    #endif
}
#endif

#if defined(CL_HAIR_ANGLES_NORMAL)
// angles: normal, the design note's shortcut as it writes it: cos(theta_L) = N.L and
// cos(theta_V) = N.V in cos(theta_d). Exact only for L and V in the plane of N and t (and in front of
// the card: a light behind it gets N.L < 0). cos(phi) as the other modes.
CL_HairAngles CL_HairLightAnglesNormal(CL_ModelData m, float3 L, float3 V)
{
    CL_HairAngles a;
    a.sinThetaV = m.sinThetaV;
    a.sinThetaL = clamp(dot(m.t, L), -1.0, 1.0);
    float3 Lp = L - a.sinThetaL * m.t;
    a.cosPhi = CL_HairCosPhi(Lp, m.Vp, dot(Lp, Lp), m.VpLen2);
    a.VoL = dot(V, L);
    float cosLcosV = dot(m.N, L) * m.NoV;
    a.cosThetaD = max(sqrt(saturate(0.5 + 0.5 * (cosLcosV + a.sinThetaL * m.sinThetaV))), CL_HAIR_MIN_COS_THETA_D);
    a.cosHalfPhi = sqrt(saturate(0.5 + 0.5 * a.cosPhi));
    return a;
}
#endif

CL_ModelData CL_ModelSetup(CustomLitSurface s, InputData inputData)
{
    CL_ModelData m;
    #if defined(CL_HAIR_TANGENT_MAP)
    // TangentTS (x along the mesh tangent = +U, y along the bitangent, z along the normal) to world.
    float3 T = TransformTangentToWorld(s.TangentTS, inputData.tangentToWorld);
    #else
    float3 T = inputData.tangentToWorld[0];
    #endif
    #if defined(CL_HAIR_STRAND_TIP_TO_ROOT)
    m.t = SafeNormalize(T);
    #else
    m.t = -SafeNormalize(T);
    #endif
    float3 V = inputData.viewDirectionWS;
    m.sinThetaV = clamp(dot(m.t, V), -1.0, 1.0);
    m.cosThetaV = sqrt(max0(1.0 - m.sinThetaV * m.sinThetaV));
    #if defined(CL_HAIR_ANGLES_REFERENCE)
    m.thetaV = CL_HairAsin(m.sinThetaV);
    #else
    m.thetaV = 0.0;
    #endif
    m.Vp = V - m.sinThetaV * m.t;
    m.VpLen2 = dot(m.Vp, m.Vp);
    float r = clamp(1.0 - s.Smoothness, CL_HAIR_MIN_ROUGHNESS, 1.0);
    m.roughness2 = r * r;
    #if defined(CL_HAIR_DIFFUSE_KAJIYA)
    m.fakeNormal = SafeNormalize(V - m.t * dot(V, m.t));
    #else
    m.fakeNormal = float3(0.0, 0.0, 0.0);
    #endif
    #if defined(CL_HAIR_FIT_TABULATED) || defined(CL_HAIR_ANGLES_NORMAL)
    m.N = inputData.normalWS;
    m.NoV = dot(m.N, V);
    m.absSinO = 0.0;
    m.tiltSin = float3(0.0, 0.0, 0.0);
    m.tiltCos = float3(0.0, 0.0, 0.0);
    m.invVar = float3(0.0, 0.0, 0.0);
    m.norm = float3(0.0, 0.0, 0.0);
    m.sigma = float3(0.0, 0.0, 0.0);
    #endif
    #if defined(CL_HAIR_FIT_TABULATED)
    #if defined(CL_HAIR_ANGLES_NORMAL)
    CL_HairSetupTabulated(m, s.Smoothness, s.BaseColor, abs(m.NoV));
    #else
    CL_HairSetupTabulated(m, s.Smoothness, s.BaseColor, sqrt(m.VpLen2));
    #endif
    #endif
    return m;
}

// S = max0(sum of the chosen lobes): NaN-safe in both languages (GLSL's max keeps NaN).
float3 CL_HairScattering(CL_ModelData m, CL_HairAngles a, float3 baseColor)
{
    float3 S = float3(0.0, 0.0, 0.0);
    #if defined(CL_HAIR_LOBES_R)
    float r = CL_HairLobeR(a, m.roughness2, m.cosThetaV);
    S += float3(r, r, r);
    #endif
    #if defined(CL_HAIR_LOBES_TT)
    S += CL_HairLobeTT(a, m.roughness2, baseColor);
    #endif
    #if defined(CL_HAIR_LOBES_TRT)
    S += CL_HairLobeTRT(a, m.roughness2, baseColor);
    #endif
    return max0(S);
}

half3 CL_ModelDirect(CL_ModelData m, CustomLitSurface s, Light light, InputData inputData)
{
    float3 L = light.direction;
    float3 V = inputData.viewDirectionWS;
    #if defined(CL_HAIR_FIT_TABULATED)
    float sinL = clamp(dot(m.t, L), -1.0, 1.0);
    float3 Lp = L - sinL * m.t;
    float LpLen2 = dot(Lp, Lp);
    #if defined(CL_HAIR_ANGLES_NORMAL)
    float cosL = abs(dot(m.N, L));
    #else
    float cosL = sqrt(LpLen2);
    #endif
    float3 St = CL_HairScatteringTabulated(m, sinL, cosL, CL_HairCosPhi(Lp, m.Vp, LpLen2, m.VpLen2));
    return PI * St * (float3(light.color) * (light.distanceAttenuation * light.shadowAttenuation));
    #else
    #if defined(CL_HAIR_ANGLES_NORMAL)
    CL_HairAngles a = CL_HairLightAnglesNormal(m, L, V);
    #else
    CL_HairAngles a = CL_HairLightAngles(m.t, L, V, m.sinThetaV, m.thetaV, m.Vp, m.VpLen2);
    #endif
    float3 S = CL_HairScattering(m, a, s.BaseColor);
    #if defined(CL_HAIR_DIFFUSE_KAJIYA)
    float3 diffuse = CL_HairDiffuseKajiya(s.BaseColor, m.fakeNormal, L, a.sinThetaL);
    #else
    float3 diffuse = CL_HairDiffuseLambert(s.BaseColor, inputData.normalWS, L);
    #endif
    diffuse *= CL_PremultiplyDiffuse(s.Alpha);
    float3 radiance = float3(light.color) * (light.distanceAttenuation * light.shadowAttenuation);
    return (PI * S + diffuse) * radiance;
    #endif
}

half3 CL_ModelIndirect(CL_ModelData m, CustomLitSurface s, InputData inputData, half occlusion)
{
    float3 V = inputData.viewDirectionWS;
    #if defined(CL_HAIR_FIT_TABULATED)
    float3 reflectedT;
    float3 transmittedT = CL_HairEnvironmentTabulated(m, reflectedT);
    float3 colorT = float3(0.0, 0.0, 0.0);
    #if defined(CL_HAIR_LOBES_R) || defined(CL_HAIR_LOBES_TRT)
    half3 probeT = GlossyEnvironmentReflection(V - 2.0 * m.sinThetaV * m.t, inputData.positionWS, 1.0 - s.Smoothness,
                                               1.0, inputData.normalizedScreenSpaceUV);
    colorT += reflectedT * probeT;
    #endif
    #if defined(CL_HAIR_LOBES_TT)
    colorT += transmittedT * SampleSH(-V);
    #endif
    return colorT * occlusion;
    #else
    float3 color = inputData.bakedGI * s.BaseColor * CL_PremultiplyDiffuse(s.Alpha);
    float cosThetaD = max(m.cosThetaV, CL_HAIR_MIN_COS_THETA_D);
    #if defined(CL_HAIR_LOBES_R) || defined(CL_HAIR_LOBES_TRT)
    float3 mirror = V - 2.0 * m.sinThetaV * m.t;
    float3 reflected = float3(0.0, 0.0, 0.0);
    #if defined(CL_HAIR_LOBES_R)
    float er = CL_HairEnvironmentR(cosThetaD);
    reflected += float3(er, er, er);
    #endif
    #if defined(CL_HAIR_LOBES_TRT)
    reflected += CL_HairEnvironmentTRT(cosThetaD, s.BaseColor);
    #endif
    half3 probe = GlossyEnvironmentReflection(mirror, inputData.positionWS, 1.0 - s.Smoothness, 1.0,
                                              inputData.normalizedScreenSpaceUV);
    color += reflected * probe;
    #endif
    #if defined(CL_HAIR_LOBES_TT)
    color += CL_HairEnvironmentTT(cosThetaD, s.BaseColor) * SampleSH(-V);
    #endif
    return color * occlusion;
    #endif
}
