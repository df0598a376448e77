# An unlit surface: a tinted texture with a scrolling stripe mask, alpha clipped.
customlit: 1
shader: CustomLit/Unlit
lighting: {model: unlit}
surface: {alpha_clip: true, cull: off}
properties:
  _BaseColor: {type: color, default: [1.0, 0.85, 0.6, 1.0], label: "Tint", hdr: true}
  _BaseMap:   {type: texture2d, default: white, label: "Texture", scale_offset: true}
  _Stripes:   {type: float, default: 8.0, label: "Stripe Count"}
  _Speed:     {type: range, range: [0, 4], default: 0.5, label: "Scroll Speed"}
nodes:
  tex: {type: SampleTexture2D, texture: _BaseMap, uv: "uv0 * _BaseMap_ST.xy + _BaseMap_ST.zw"}
  stripe: {type: Fraction, In: "uv0.y * _Stripes + time * _Speed"}
  mask: {type: Step, Edge: 0.25, In: stripe}
inputs:
  BaseColor: "tex.rgb * _BaseColor.rgb"
  Alpha: "tex.a * mask"
  AlphaClip: 0.5
