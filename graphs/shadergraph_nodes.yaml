# yaml-language-server: $schema=../docs/customlit.schema.json
# Shader Graph's node library in one lit material: a flipbook-animated, rotated and tiled albedo,
# a parallax-occlusion-mapped height field, triplanar and reoriented-blended normals, noise and
# Voronoi breakup, a shared HLSL file's stripes, and the scene nodes (camera, object, screen, main
# light) driving a rim. See docs/format.md, "Shader Graph nodes".
customlit: 1
shader: CustomLit/ShaderGraphNodes
lighting: {model: lit}
properties:
  _BaseColor:   {order: 0, type: color, default: [0.8, 0.7, 0.55, 1], label: "Base Color"}
  _BaseMap:     {order: 1, type: texture2d, default: white, label: "Albedo"}
  _HeightMap:   {order: 2, type: texture2d, default: grey, label: "Height", attributes: [Linear]}
  _DetailNormal: {order: 3, type: texture2d, default: bump, label: "Triplanar Normal"}
  _Parallax:    {order: 4, type: range, range: [0, 10], default: 2.0, label: "Parallax (cm)"}
  _Frame:       {order: 5, type: float, default: 3.0, label: "Flipbook Frame"}
  _Angle:       {order: 6, type: range, range: [0, 360], default: 30.0, label: "Rotation (degrees)"}
  _Smoothness:  {order: 7, type: range, range: [0, 1], default: 0.5}
nodes:
  tiled:   {type: TilingAndOffset, Tiling: [2.0, 2.0], Offset: [0.1, 0.0]}
  rotated: {type: Rotate, UV: tiled, Rotation: _Angle, unit: degrees}
  pom:     {type: ParallaxOcclusionMapping, heightmap: _HeightMap, Amplitude: _Parallax, Steps: 8, UVs: rotated}
  parallax: {type: ParallaxMapping, heightmap: _HeightMap, Amplitude: _Parallax, UVs: rotated}
  frame:   {type: Flipbook, UV: pom.ParallaxUVs, Width: 4, Height: 4, Tile: _Frame}
  albedo:  {type: SampleTexture2D, texture: _BaseMap, uv: frame}
  polar:   {type: PolarCoordinates, UV: parallax}
  noise:   {type: SimpleNoise, UV: polar, Scale: 60}
  grad:    {type: GradientNoise, Scale: 12}
  cells:   {type: Voronoi, CellDensity: 8}
  stripes: {type: CustomFunction, file: hlsl/stripes.hlsl, function: Stripes,
            inputs: {uv: uv0, count: 6.0, sharpness: 1.5}, outputs: {Out: float}}
  tri:     {type: Triplanar, texture: _DetailNormal, texture_type: normal, Tile: 0.5, Blend: 4.0}
  triColor: {type: Triplanar, texture: _BaseMap, Tile: 0.5}
  bumpH:   {type: NormalFromHeight, In: "grad * 0.2", Strength: 0.05}
  blend:   {type: NormalBlend, A: tri.xyz, B: bumpH, mode: reoriented}
  blendW:  {type: NormalBlend, A: blend, B: [0.0, 0.0, 1.0]}
  strong:  {type: NormalStrength, In: blendW, Strength: 0.8}
  camera:  {type: Camera}
  object:  {type: Object}
  light:   {type: MainLightDirection}
  screen:  {type: ScreenPosition, mode: tiled}
  screenPx: {type: ScreenPosition, mode: pixel}
  view:    {type: Transform, In: "camera.Position - object.Position", from: world, to: tangent, conversion: direction}
  rim:     {type: Fresnel, Normal: strong, ViewDir: view, Power: 4.0}
  lit:     {type: Remap, In: "dot(light.Direction, -normalWS)", InMinMax: [-1.0, 1.0], OutMinMax: [0.2, 1.0]}
inputs:
  BaseColor:  "albedo.rgb * triColor.rgb * _BaseColor.rgb * lerp(0.8, 1.0, noise) * lerp(0.9, 1.0, cells.Cells)"
  NormalTS:   strong
  Smoothness: "_Smoothness * (0.8 + 0.2 * stripes) * (1.0 - 0.1 * frac(screen.x + screenPx.y * 0.001))"
  Occlusion:  "saturate(1.0 - cells * 0.3) * saturate(1.0 - pom.PixelDepthOffset * 10.0)"
  Emission:   "rim * lit * float3(0.2, 0.3, 0.5) * object.Scale.x * (camera.FarPlane > camera.NearPlane ? 1.0 : 0.0)"
