# yaml-language-server: $schema=../../docs/customlit.schema.json
# A tiled detail normal map blended onto a base normal. Map is a texture input: the using node
# names one of its texture properties. The blend is the BlendNormals sub-graph.
customlit: 1
subgraph: DetailNormal
doc: "Base normal with a tiled, scaled detail normal map blended on (Whiteout)"
inputs:
  Map:      {type: texture2d, doc: "the detail normal map (a texture property of the using graph)"}
  Base:     {type: float3, default: [0, 0, 1], doc: "the base tangent-space normal"}
  UV:       {type: float2, default: uv0, doc: "texture coordinates of the detail map, before tiling"}
  Tiling:   {type: float2, default: [3, 3]}
  Strength: {type: float, default: 1.0, doc: "detail slope scale (0: none)"}
nodes:
  texel:  {type: SampleTexture2D, texture: Map, uv: "UV * Tiling"}
  detail: {type: UnpackNormalScale, In: texel.RGBA, Scale: Strength}
  blend:  {type: SubGraph, graph: blend_normals.yaml, A: Base, B: detail}
outputs:
  Out: {type: float3, value: blend}
