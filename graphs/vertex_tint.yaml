# yaml-language-server: $schema=../docs/customlit.schema.json
# Vertex tint: custom interpolators (Shader Graph's custom interpolator blocks). The vertex stage
# computes a gradient noise over the object-space position and a height gradient once per vertex;
# the fragment stage reads both, interpolated, through CustomInterpolator nodes, instead of
# evaluating the noise per pixel. The two pack into one float4 varying (tint.xyz, height.w) in the
# passes whose surface reads them (ForwardLit, Meta); the depth and shadow passes carry neither.
customlit: 1
shader: CustomLit/VertexTint
lighting: {model: lit}
properties:
  _LowColor:   {order: 0, type: color, default: [0.20, 0.35, 0.55, 1], label: "Low Color"}
  _HighColor:  {order: 1, type: color, default: [0.95, 0.80, 0.45, 1], label: "High Color"}
  _NoiseScale: {order: 2, type: range, range: [0, 40], default: 8, label: "Noise Scale"}
  _Smoothness: {order: 3, type: range, range: [0, 1], default: 0.45}
interpolators:
  tint:   {type: float3, value: tintOS}
  height: {type: float, value: "saturate(positionOS.y + 0.5)"}
nodes:
  # Vertex stage: what the interpolators' values read.
  noise:  {type: GradientNoise, UV: "positionOS.xz + positionOS.yy", Scale: _NoiseScale}
  tintOS: {type: Expression, expr: "lerp(float3(0.8, 0.8, 0.8), float3(1.1, 1.1, 1.1), noise)"}
  # Fragment stage: the interpolated values.
  vtint:  {type: CustomInterpolator, name: tint}
  vheight: {type: CustomInterpolator, name: height}
inputs:
  BaseColor:  "lerp(_LowColor.rgb, _HighColor.rgb, vheight) * vtint"
  Smoothness: _Smoothness
