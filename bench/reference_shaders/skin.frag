#version 330 core
// Hand-written reference: the skin model's direct term at its defaults (docs/skin.md): Penner's
// pre-integrated scattering read from the LUT at (N.L * 0.5 + 0.5, curvature) on texel centres,
// times BaseColor, plus URP's GGX specular scaled by F0 and N.L. Inputs as customlit's probe lays
// them out (render/probe.py): ports in spec order (BaseColor, Alpha | AlphaClip, NormalTS |
// Occlusion, Emission | Smoothness, Curvature, F0).
uniform sampler2D probeGeom0;
uniform sampler2D probeGeom1;
uniform sampler2D probeGeom2;
uniform sampler2D probeGeom4;
uniform sampler2D probePort0;
uniform sampler2D probePort3;
uniform sampler2D _SkinLUT;
uniform vec4 _SkinLUT_TexelSize;
out vec4 outValue;

// saturate as HLSL defines it, NaN -> 0 (GLSL's clamp leaves NaN undefined); min first so the
// select has plain operands.
float saturate(float x) { float m = min(x, 1.0); return x >= 0.0 ? m : 0.0; }
vec3 saturate(vec3 x) { return mix(vec3(0.0), min(x, vec3(1.0)), greaterThanEqual(x, vec3(0.0))); }

void main()
{
    ivec2 texel = ivec2(gl_FragCoord.xy);
    vec3 N = texelFetch(probeGeom0, texel, 0).xyz;
    vec3 V = texelFetch(probeGeom1, texel, 0).xyz;
    vec3 L = texelFetch(probeGeom2, texel, 0).xyz;
    vec4 light = texelFetch(probeGeom4, texel, 0);
    vec3 baseColor = texelFetch(probePort0, texel, 0).rgb;
    vec3 p3 = texelFetch(probePort3, texel, 0).xyz;
    float smoothness = p3.x;
    float curvature = p3.y;
    float f0 = p3.z;

    float NoLRaw = clamp(dot(N, L), -1.0, 1.0);
    vec2 lutUV = vec2(NoLRaw * 0.5 + 0.5, saturate(curvature));
    lutUV = lutUV * (1.0 - _SkinLUT_TexelSize.xy) + 0.5 * _SkinLUT_TexelSize.xy;
    vec3 scatter = saturate(textureLod(_SkinLUT, lutUV, 0.0).rgb);

    float perceptualRoughness = 1.0 - smoothness;
    float roughness = max(perceptualRoughness * perceptualRoughness, 0.0078125);
    float roughness2 = max(roughness * roughness, 6.103515625e-5);
    // H as URP's SafeNormalize computes it (a zero L + V gives H = 0, not NaN).
    vec3 HV = L + V;
    vec3 H = HV * inversesqrt(max(dot(HV, HV), 1.175494351e-38));
    float cosNH = dot(N, H);
    float NoH = saturate(cosNH);
    float LoH = saturate(dot(L, H));
    // URP's d = NoH^2 (roughness2 - 1) + 1.00001 with 1 - NoH^2 taken as |N x H|^2 (no
    // cancellation at the peak of a sharp highlight).
    vec3 NxH = cross(N, H);
    float oneMinusNoH2 = cosNH > 0.0 ? dot(NxH, NxH) : 1.0;
    float d = oneMinusNoH2 + NoH * NoH * roughness2 + 1e-5;
    float ggx = roughness2 / (d * d * max(0.1, LoH * LoH) * (roughness * 4.0 + 2.0));
    float specular = f0 * ggx * saturate(NoLRaw);

    vec3 radiance = light.rgb * light.a;
    outValue = vec4((baseColor * scatter + specular) * radiance, 1.0);
}
