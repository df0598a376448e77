# Lit with a CustomFunction: a rim light written in HLSL syntax, added as emission.
customlit: 1
shader: CustomLit/RimLit
lighting: {model: lit}
properties:
  _BaseColor:  {type: color, default: [0.18, 0.22, 0.3, 1], label: "Base Color"}
  _RimColor:   {type: color, default: [1.0, 0.55, 0.2, 1], label: "Rim Color", hdr: true}
  _RimPower:   {type: range, range: [0.5, 8], default: 3.0, label: "Rim Power"}
  _Smoothness: {type: range, range: [0, 1], default: 0.4}
nodes:
  rim:
    type: CustomFunction
    name: RimLight
    inputs:
      N: normalWS
      V: viewDirWS
      Power: _RimPower
      Tint: {type: float3, value: _RimColor.rgb}
    outputs: {Out: float3, Mask: float}
    body: |
      float facing = saturate(dot(normalize(N), normalize(V)));
      Mask = pow(1.0 - facing, Power);
      Out = Tint * Mask;
inputs:
  BaseColor: _BaseColor.rgb
  Smoothness: _Smoothness
  Emission: rim.Out
