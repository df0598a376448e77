# Lit with material keywords that branch the graph: a boolean _DETAIL (a procedural bump and
# shading pattern) and an enum _TINT of three entries. Each Keyword node compiles to #if blocks
# in the passes that read it: _DETAIL in ForwardLit, DepthNormals and Meta (it feeds the normal
# and the colour), _TINT in ForwardLit and Meta; ShadowCaster and DepthOnly declare neither.
customlit: 1
shader: CustomLit/Keyword
lighting: {model: lit}
properties:
  _BaseColor:      {order: 0, type: color, default: [0.85, 0.8, 0.75, 1], label: "Base Color"}
  _Smoothness:     {order: 1, type: range, range: [0, 1], default: 0.5}
  _DetailScale:    {order: 2, type: range, range: [1, 64], default: 10, label: "Detail Scale"}
  _DetailStrength: {order: 3, type: range, range: [0, 1], default: 0.6, label: "Detail Strength"}
keywords:
  _DETAIL: {kind: shader_feature, default: on}
  _TINT:   {kind: shader_feature, entries: [WARM, COOL, MONO], default: WARM}
nodes:
  # A grid of bumps h = sin(2 pi s u) sin(2 pi s v), darker in its hollows.
  phase:  {type: Expression, expr: "uv0 * (_DetailScale * 6.2831853)"}
  height: {type: Expression, expr: "sin(phase.x) * sin(phase.y)"}
  slope:  {type: Expression, expr: "float2(cos(phase.x) * sin(phase.y), sin(phase.x) * cos(phase.y))"}
  shade:
    type: Keyword
    keyword: _DETAIL
    On: "lerp(1.0, 0.55 + 0.45 * height, _DetailStrength)"
    Off: 1.0
  bump:
    type: Keyword
    keyword: _DETAIL
    On: "normalize(float3(-slope * (0.35 * _DetailStrength), 1.0))"
    Off: "float3(0.0, 0.0, 1.0)"
  tint:
    type: Keyword
    keyword: _TINT
    WARM: "_BaseColor.rgb * float3(1.0, 0.62, 0.38)"
    COOL: "_BaseColor.rgb * float3(0.38, 0.62, 1.0)"
    MONO: "dot(_BaseColor.rgb, float3(0.2126, 0.7152, 0.0722))"  # a scalar: splats to the float3
inputs:
  BaseColor:  "tint * shade"
  Smoothness: _Smoothness
  NormalTS:   bump
