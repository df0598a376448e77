customlit: 1
shader: CustomLit/Lit
lighting: {model: lit}
properties:
  _BaseColor:  {order: 0, type: color, default: [0.8, 0.3, 0.2, 1], label: "Base Color"}
  _BaseMap:    {order: 1, type: texture2d, default: white, label: "Albedo", scale_offset: true}
  _Metallic:   {order: 2, type: range, range: [0, 1], default: 0.0}
  _Smoothness: {order: 3, type: range, range: [0, 1], default: 0.6}
  _BumpMap:    {order: 4, type: texture2d, default: bump, label: "Normal Map"}
  _BumpScale:  {order: 5, type: float, default: 1.0, label: "Normal Strength"}
nodes:
  albedo: {type: SampleTexture2D, texture: _BaseMap, uv: "uv0 * _BaseMap_ST.xy + _BaseMap_ST.zw"}
  bump:   {type: SampleTexture2D, texture: _BumpMap}
  normal: {type: UnpackNormalScale, In: bump.RGBA, Scale: _BumpScale}
inputs:
  BaseColor:  "albedo.rgb * _BaseColor.rgb"
  Metallic:   _Metallic
  Smoothness: _Smoothness
  NormalTS:   normal
  Alpha:      "albedo.a * _BaseColor.a"
