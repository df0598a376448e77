#version 330 core
// Hand-written reference: URP Lit's direct term for one light (docs/format.md, "lit"), written
// the way a graphics programmer would from URP's BRDF: metallic workflow, GGX with URP's
// combined visibility/normalisation term, Lambert diffuse. Inputs as customlit's probe lays
// them out (render/probe.py): geometry in probeGeom0..4, ports in probePort0.. in spec order
// (BaseColor, Alpha | AlphaClip, NormalTS | Occlusion, Emission | Metallic, Smoothness).
uniform sampler2D probeGeom0;  // N
uniform sampler2D probeGeom1;  // V
uniform sampler2D probeGeom2;  // L
uniform sampler2D probeGeom4;  // light colour, attenuation
uniform sampler2D probePort0;
uniform sampler2D probePort3;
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
    vec2 ms = texelFetch(probePort3, texel, 0).xy;
    float metallic = ms.x;
    float smoothness = ms.y;

    float oneMinusReflectivity = 0.96 - 0.96 * metallic;
    vec3 diffuse = baseColor * oneMinusReflectivity;
    vec3 specular = mix(vec3(0.04), baseColor, metallic);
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
    float specularTerm = roughness2 / (d * d * max(0.1, LoH * LoH) * (roughness * 4.0 + 2.0));

    float NoL = saturate(dot(N, L));
    vec3 radiance = light.rgb * (light.a * NoL);
    outValue = vec4((diffuse + specular * specularTerm) * radiance, 1.0);
}
