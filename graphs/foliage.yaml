# Wind-swayed grass / leaf cards: a lit, alpha-clipped blade whose vertices bend with the wind.
# The sway is an object-space VertexOffset, evaluated in the vertex stage of every pass, so the
# shadow the cards cast (ShadowCaster) and the depth they write move with them:
#   offset = windDirection * sin(time * frequency + phase(positionWS)) * amplitude * height^2
# height is uv0.y (0 at the root, 1 at the tip): the root stays put, the tip sways most. The
# phase varies with the world position so neighbouring cards do not move in lock step.
# VertexNormal bends the card's normal towards +Y (_NormalUp), the usual trick that lights a
# clump of grass like one soft surface instead of a set of flat cards. Only a little (0.2): the
# ShadowCaster's normal bias follows the vertex normal too (as in URP), and a card whose normal
# no longer faces away from its own surface shadows itself in stripes.
customlit: 1
shader: CustomLit/Foliage
lighting: {model: lit}
surface: {alpha_clip: true, cull: off}
properties:
  _BaseColor:     {order: 0, type: color, default: [0.16, 0.36, 0.08, 1], label: "Root Color"}
  _TipColor:      {order: 1, type: color, default: [0.55, 0.70, 0.22, 1], label: "Tip Color"}
  _Smoothness:    {order: 2, type: range, range: [0, 1], default: 0.35}
  _WindDirection: {order: 3, type: vector, default: [1, 0, 0.3, 0], label: "Wind Direction (object space)"}
  _WindAmplitude: {order: 4, type: range, range: [0, 1], default: 0.25, label: "Sway Amplitude (m)"}
  _WindFrequency: {order: 5, type: range, range: [0, 10], default: 1.7, label: "Sway Frequency (rad/s)"}
  _WindPhase:     {order: 6, type: range, range: [0, 10], default: 1.3, label: "Phase per Metre"}
  _NormalUp:      {order: 7, type: range, range: [0, 1], default: 0.2, label: "Normal towards Up"}
  _Cutoff:        {order: 8, type: range, range: [0, 1], default: 0.5, label: "Alpha Cutoff"}
nodes:
  # Vertex stage: what VertexOffset and VertexNormal read.
  height: {type: Saturate, In: uv0.y}
  bend:   {type: Multiply, A: height, B: height}
  phase:  {type: Dot, A: positionWS.xz, B: "float2(0.8, 0.6) * _WindPhase"}
  wave:   {type: Expression, expr: "sin(time * _WindFrequency + phase)"}
  sway:   {type: Expression, expr: "normalize(_WindDirection.xyz) * (wave * _WindAmplitude * bend)"}
  upNormal: {type: Normalize, In: "lerp(normalOS, float3(0.0, 1.0, 0.0), _NormalUp)"}
  # Fragment stage: a blade that narrows from the root to a pointed tip, darker at the root.
  across: {type: Expression, expr: "abs(uv0.x - 0.5) * 2.0"}
  blade:  {type: Expression, expr: "(1.0 - height) * 1.15 - across + 0.5"}
inputs:
  BaseColor:    "lerp(_BaseColor.rgb, _TipColor.rgb, height)"
  Smoothness:   _Smoothness
  Occlusion:    "lerp(0.4, 1.0, height)"
  Alpha:        blade
  AlphaClip:    _Cutoff
  VertexOffset: sway
  VertexNormal: upNormal
