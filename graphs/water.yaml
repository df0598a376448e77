# yaml-language-server: $schema=../docs/customlit.schema.json
# Water: a transparent surface that shows the refracted scene behind it (SceneColor) and fades from
# a see-through shallow tint at the shore to a deep colour with the water's depth (SceneDepth, eye
# depth minus the surface's own); previewed with scenes/water.yaml. The refraction starts at 0 (the
# scene read straight behind each pixel); `--set _Refraction=0.02` bends it with the ripple.
customlit: 1
shader: CustomLit/Water
lighting: {model: lit}
surface: {blend: alpha, zwrite: false}
properties:
  _ShallowColor: {order: 0, type: color, default: [0.55, 0.9, 0.85, 1.0], label: "Shallow Tint"}
  _DeepColor:    {order: 1, type: color, default: [0.02, 0.1, 0.16, 1.0], label: "Deep Colour"}
  _FadeDepth:    {order: 2, type: range, range: [0.01, 4.0], default: 1.5, label: "Fade Depth"}
  _Refraction:   {order: 3, type: range, range: [0.0, 0.1], default: 0.0, label: "Refraction"}
nodes:
  ripple: {type: Expression, expr: "float2(sin(positionWS.x * 9.0 + time * 1.5), cos(positionWS.z * 7.0 + time))"}
  behind: {type: SceneColor, uv: "screenPosition + ripple * _Refraction"}
  ground: {type: SceneDepth, mode: eye}
  fade:   {type: Expression, expr: "saturate((ground - (-positionVS.z)) / _FadeDepth)"}
inputs:
  BaseColor: _DeepColor.rgb
  Emission: "behind * _ShallowColor.rgb * (1.0 - fade)"
  Smoothness: 0.92
  Alpha: 1.0
