# yaml-language-server: $schema=../../docs/customlit.schema.json
# A Fresnel rim for the Emission port, from a tangent-space normal (so it follows normal maps).
customlit: 1
subgraph: RimLight
doc: "Color * (1 - N.V)^Power with N the tangent-space normal taken to world space"
inputs:
  NormalTS: {type: float3, default: [0, 0, 1]}
  Color:    {type: float3, doc: "rim colour (linear, may be HDR)"}
  Power:    {type: float, default: 4.0, doc: "higher: a thinner rim"}
nodes:
  worldNormal: {type: TransformNormalTangentToWorld, In: NormalTS}
  fresnel:     {type: Fresnel, Normal: worldNormal, Power: Power}
outputs:
  Out:  {type: float3, value: "Color * fresnel"}
  Mask: {type: float, value: fresnel}
