# yaml-language-server: $schema=../docs/customlit.schema.json
# Lit with two sub-graphs: a tiled detail normal (itself using a normal-blend sub-graph) and a
# Fresnel rim that follows the blended normal. See graphs/subgraphs/.
customlit: 1
shader: CustomLit/DetailRim
lighting: {model: lit}
properties:
  _BaseColor:       {order: 0, type: color, default: [0.55, 0.42, 0.32, 1], label: "Base Color"}
  _BaseMap:         {order: 1, type: texture2d, default: white, label: "Albedo", scale_offset: true}
  _BumpMap:         {order: 2, type: texture2d, default: bump, label: "Normal Map"}
  _DetailNormalMap: {order: 3, type: texture2d, default: bump, label: "Detail Normal", scale_offset: true,
                     file: ../textures/detail_pebble_normal.png}
  _DetailStrength:  {order: 4, type: range, range: [0, 2], default: 0.6, label: "Detail Strength"}
  _RimColor:        {order: 5, type: color, default: [0.4, 0.6, 1.0, 1], label: "Rim Color", hdr: true}
  _RimPower:        {order: 6, type: range, range: [0.5, 8], default: 4.0, label: "Rim Power"}
  _Smoothness:      {order: 7, type: range, range: [0, 1], default: 0.5}
nodes:
  albedo: {type: SampleTexture2D, texture: _BaseMap, uv: "uv0 * _BaseMap_ST.xy + _BaseMap_ST.zw"}
  bump:   {type: SampleTexture2D, texture: _BumpMap}
  normal: {type: UnpackNormal, In: bump.RGBA}
  detail:
    type: SubGraph
    graph: subgraphs/detail_normal.yaml
    Map: _DetailNormalMap
    Base: normal
    UV: "uv0 * _DetailNormalMap_ST.xy + _DetailNormalMap_ST.zw"
    Strength: _DetailStrength
  rim: {type: SubGraph, graph: subgraphs/rim_light.yaml, NormalTS: detail, Color: _RimColor.rgb, Power: _RimPower}
inputs:
  BaseColor:  "albedo.rgb * _BaseColor.rgb"
  Smoothness: _Smoothness
  NormalTS:   detail
  Emission:   rim.Out
