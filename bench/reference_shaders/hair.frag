#version 330 core
// Hand-written reference: the hair model's direct term at its defaults (docs/hair.md): Karis'
// R, TT and TRT lobes (Gaussian longitudinal terms, fitted azimuthal terms, Schlick Fresnel,
// absorption from BaseColor) with the angles from dot products (angles: fast), the strand
// running along -T (root to tip), plus a Lambert diffuse. Inputs as customlit's probe lays them
// out (render/probe.py): ports in spec order (BaseColor, Alpha | AlphaClip, NormalTS |
// Occlusion, Emission | Smoothness, TangentTS).
uniform sampler2D probeGeom0;  // N
uniform sampler2D probeGeom1;  // V
uniform sampler2D probeGeom2;  // L
uniform sampler2D probeGeom3;  // T
uniform sampler2D probeGeom4;  // light colour, attenuation
uniform sampler2D probePort0;
uniform sampler2D probePort3;
out vec4 outValue;

// saturate as HLSL defines it, NaN -> 0 (GLSL's clamp leaves NaN undefined); min first so the
// select has plain operands.
float saturate(float x) { float m = min(x, 1.0); return x >= 0.0 ? m : 0.0; }
vec3 saturate(vec3 x) { return mix(vec3(0.0), min(x, vec3(1.0)), greaterThanEqual(x, vec3(0.0))); }

const float PI = 3.14159265;
const float F0 = 0.046520569;  // n = 1.55
const float SIN_ALPHA = -0.0699428473;  // the cuticle tilt, -4 degrees
const float COS_ALPHA = 0.9975510003;

float fresnel(float c)
{
    float m = 1.0 - c;
    return F0 + (1.0 - F0) * (m * m * m * m * m);
}

float gaussian(float width, float x)
{
    float b = max(width, 1e-4);
    return exp(-0.5 * x * x / (b * b)) * (0.3989422804 / b);
}

void main()
{
    ivec2 texel = ivec2(gl_FragCoord.xy);
    vec3 N = texelFetch(probeGeom0, texel, 0).xyz;
    vec3 V = texelFetch(probeGeom1, texel, 0).xyz;
    vec3 L = texelFetch(probeGeom2, texel, 0).xyz;
    // The strand: -T normalised, guarded like URP's SafeNormalize (a zero T gives t = 0, not NaN).
    vec3 T = texelFetch(probeGeom3, texel, 0).xyz;
    vec3 t = -T * inversesqrt(max(dot(T, T), 1.175494351e-38));
    vec4 light = texelFetch(probeGeom4, texel, 0);
    vec3 baseColor = texelFetch(probePort0, texel, 0).rgb;
    float smoothness = texelFetch(probePort3, texel, 0).x;

    float r = clamp(1.0 - smoothness, 1.0 / 255.0, 1.0);
    float r2 = r * r;

    // Longitudinal angles from the strand, azimuth from the projections on its normal plane.
    float sinThetaV = clamp(dot(t, V), -1.0, 1.0);
    float sinThetaL = clamp(dot(t, L), -1.0, 1.0);
    float cosThetaV = sqrt(max(1.0 - sinThetaV * sinThetaV, 0.0));
    vec3 Vp = V - sinThetaV * t;
    vec3 Lp = L - sinThetaL * t;
    float VpLen2 = dot(Vp, Vp);
    float LpLen2 = dot(Lp, Lp);
    float cosPhi = dot(Lp, Vp) * inversesqrt(LpLen2 * VpLen2 + 1e-4);
    float cosHalfPhi = sqrt(saturate(0.5 + 0.5 * cosPhi));
    float cosThetaD = sqrt(saturate(0.5 + 0.5 * (sqrt(LpLen2 * VpLen2) + sinThetaL * sinThetaV)));
    cosThetaD = max(cosThetaD, 0.001);
    float sinSum = sinThetaL + sinThetaV;

    // R: shifted by twice the cuticle tilt, Fresnel at the half angle.
    float shiftR = 2.0 * SIN_ALPHA * (COS_ALPHA * cosHalfPhi * cosThetaV + SIN_ALPHA * sinThetaV);
    float mR = gaussian(r2 * 1.4142135624 * cosHalfPhi, sinSum - shiftR);
    float R = mR * 0.25 * cosHalfPhi * fresnel(sqrt(saturate(0.5 + 0.5 * dot(V, L))));

    // TT: the modified index, the exit offset h, absorption along the path inside.
    vec3 c = max(baseColor, vec3(1e-4));
    float nPrime = 1.19 / cosThetaD + 0.36 * cosThetaD;
    float h = cosHalfPhi * (1.0 + (0.6 - 0.8 * cosPhi) / nPrime);
    float hOverN = h / nPrime;
    float tt = 1.0 - fresnel(cosThetaD * sqrt(max(1.0 - h * h, 0.0)));
    vec3 aTT = tt * tt * pow(c, vec3(0.5 * sqrt(max(1.0 - hOverN * hOverN, 0.0)) / cosThetaD));
    vec3 TT = gaussian(0.5 * r2, sinSum - 0.035) * exp(-3.65 * cosPhi - 3.98) * aTT;

    // TRT: Fresnel at half the angle, absorption over twice the path.
    float f = fresnel(0.5 * cosThetaD);
    vec3 aTRT = (1.0 - f) * (1.0 - f) * f * pow(c, vec3(0.8 / cosThetaD));
    vec3 TRT = gaussian(2.0 * r2, sinSum - 0.14) * exp(17.0 * cosPhi - 16.78) * aTRT;

    // max0, NaN-safe as docs/hair.md specifies (GLSL's max does not scrub NaN).
    vec3 sum = vec3(R) + TT + TRT;
    vec3 S = mix(vec3(0.0), sum, greaterThan(sum, vec3(0.0)));
    vec3 diffuse = baseColor * saturate(dot(N, L));
    outValue = vec4((PI * S + diffuse) * light.rgb * light.a, 1.0);
}
