#version 330 core
// Hand-written reference: the cloth model's direct term at its defaults (docs/cloth.md): the
// Charlie sheen distribution with Ashikhmin's visibility, times pi and SheenColor, plus the
// energy-conserving wrapped diffuse (w = 0.5) tinted by saturate(SubsurfaceColor + NoL).
// Inputs as customlit's probe lays them out (render/probe.py): ports in spec order
// (BaseColor, Alpha | AlphaClip, NormalTS | Occlusion, Emission | Smoothness, SheenColor |
// SubsurfaceColor).
uniform sampler2D probeGeom0;
uniform sampler2D probeGeom1;
uniform sampler2D probeGeom2;
uniform sampler2D probeGeom4;
uniform sampler2D probePort0;
uniform sampler2D probePort3;
uniform sampler2D probePort4;
out vec4 outValue;

// saturate as HLSL defines it, NaN -> 0 (GLSL's clamp leaves NaN undefined); min first so the
// select has plain operands.
float saturate(float x) { float m = min(x, 1.0); return x >= 0.0 ? m : 0.0; }
vec3 saturate(vec3 x) { return mix(vec3(0.0), min(x, vec3(1.0)), greaterThanEqual(x, vec3(0.0))); }

const float PI = 3.14159265;

void main()
{
    ivec2 texel = ivec2(gl_FragCoord.xy);
    vec3 N = texelFetch(probeGeom0, texel, 0).xyz;
    vec3 V = texelFetch(probeGeom1, texel, 0).xyz;
    vec3 L = texelFetch(probeGeom2, texel, 0).xyz;
    vec4 light = texelFetch(probeGeom4, texel, 0);
    vec3 baseColor = texelFetch(probePort0, texel, 0).rgb;
    vec4 p3 = texelFetch(probePort3, texel, 0);
    float smoothness = p3.x;
    vec3 sheenColor = p3.yzw;
    vec3 subsurfaceColor = texelFetch(probePort4, texel, 0).rgb;

    float perceptualRoughness = max(1.0 - smoothness, 0.045);
    float alpha = perceptualRoughness * perceptualRoughness;
    float NoV = max(dot(N, V), 1e-4);
    float NoLRaw = dot(N, L);
    float NoL = saturate(NoLRaw);
    vec3 HV = L + V;  // SafeNormalize(L + V), as docs/cloth.md specifies
    vec3 H = HV * inversesqrt(max(dot(HV, HV), 1.175494351e-38));
    float NoH = saturate(dot(N, H));

    // Charlie: D = (2 + 1/a) sin^(1/a)(theta_h) / (2 pi), sin^2 floored against pow(0, x).
    float invAlpha = 1.0 / alpha;
    float sin2h = max(1.0 - NoH * NoH, 0.0078125);
    float D = (2.0 + invAlpha) * pow(sin2h, 0.5 * invAlpha) / (2.0 * PI);
    float vis = 1.0 / max(4.0 * (NoL + NoV - NoL * NoV), 1.532e-5);
    vec3 sheen = sheenColor * (PI * D * vis * NoL);

    float wrap = saturate((NoLRaw + 0.5) / 2.25);
    vec3 diffuse = baseColor * wrap * saturate(subsurfaceColor + NoL);

    vec3 radiance = light.rgb * light.a;
    outValue = vec4(max((diffuse + sheen) * radiance, 0.0), 1.0);
}
