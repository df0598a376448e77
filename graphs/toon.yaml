# A toon model written in the graph (lighting: {model: custom}): diffuse from a ramp texture,
# a banded Blinn-Phong specular and a rim light, inside the shared light loop (every shadow,
# Forward+, light-layer and lightmap variant of lit). The ramp is textures/toon_ramp.png
# (python -m tools.toon_ramp writes it); reference/toon.py is the same maths in numpy.
customlit: 1
shader: CustomLit/Toon
lighting:
  model: custom
  ports:
    SpecularColor: {type: float3, default: [1.0, 1.0, 1.0], doc: "colour of the specular bands"}
    Glossiness:    {type: float, default: 48.0, range: [1, 512], doc: "Blinn-Phong exponent of the highlight"}
    SpecularBands: {type: float, default: 2.0, range: [1, 16], doc: "how many flat steps the highlight has"}
    RimColor:      {type: float3, default: [0.0, 0.0, 0.0], doc: "colour of the light's rim, 0 for none"}
    RimPower:      {type: float, default: 4.0, range: [0.5, 16], doc: "rim width: higher is thinner"}
  setup:                                   # once per pixel
    outputs: {rimMask: float}
    body: |
      rimMask = pow(1.0 - saturate(dot(N, V)), RimPower);
  light:                                   # for each light: its radiance, attenuation applied
    body: |
      half NoL = dot(N, light.direction);
      // Shadows fade in over N.L in [0, 0.25]: at the terminator the ramp shades already, and a
      // shadow map's self-shadowing there would flicker between bands (acne a cosine hides).
      half shadow = lerp(1.0, light.shadowAttenuation, saturate(NoL * 4.0));
      // The ramp over half-Lambert, darkened in shadow; read on the texel centres, mip 0.
      half x = saturate(NoL * 0.5 + 0.5) * shadow;
      float halfTexel = 0.5 * _RampTex_TexelSize.x;
      float2 rampUV = float2(lerp(halfTexel, 1.0 - halfTexel, x), 0.5);
      half3 ramp = SAMPLE_TEXTURE2D_LOD(_RampTex, sampler_RampTex, rampUV, 0.0).rgb;
      // Banded specular: round(spec * bands) / bands, each step smoothed over 0.1 of a band.
      float3 H = SafeNormalize(float3(light.direction) + float3(V));
      half spec = pow(saturate(dot(N, H)), Glossiness) * saturate(NoL) * shadow;
      half steps = spec * SpecularBands;
      half banded = (floor(steps) + smoothstep(0.45, 0.55, frac(steps))) / SpecularBands;
      // Rim: the silhouette's mask where the light reaches round.
      half rim = rimMask * saturate(NoL * 0.5 + 0.5) * shadow;
      half3 radiance = light.color * light.distanceAttenuation;
      return (BaseColor * ramp + SpecularColor * banded + RimColor * rim) * radiance;
  indirect:                                # ambient: SH or lightmap, times occlusion
    body: |
      return BaseColor * bakedGI * occlusion;
properties:
  _BaseColor:     {order: 0, type: color, default: [0.85, 0.42, 0.32, 1], label: "Base Color"}
  _RampTex:       {order: 1, type: texture2d, default: white, label: "Ramp (u: lighting)",
                   file: ../textures/toon_ramp.png}
  _SpecularColor: {order: 2, type: color, default: [1.0, 0.95, 0.85, 1], label: "Specular Color"}
  _Glossiness:    {order: 3, type: range, range: [1, 256], default: 40.0, label: "Glossiness"}
  _SpecularBands: {order: 4, type: range, range: [1, 8], default: 2.0, label: "Specular Bands"}
  _RimColor:      {order: 5, type: color, default: [0.45, 0.55, 0.9, 1], label: "Rim Color", hdr: true}
  _RimPower:      {order: 6, type: range, range: [0.5, 16], default: 3.0, label: "Rim Power"}
inputs:
  BaseColor:     _BaseColor.rgb
  SpecularColor: _SpecularColor.rgb
  Glossiness:    _Glossiness
  SpecularBands: _SpecularBands
  RimColor:      _RimColor.rgb
  RimPower:      _RimPower
