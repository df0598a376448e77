# yaml-language-server: $schema=../../docs/customlit.schema.json
# Whiteout blend of two tangent-space normals (Barré-Brisebois and Hill, "Blending in Detail"):
# the slopes add, the heights multiply, so a detail map keeps its strength on a tilted base.
customlit: 1
subgraph: BlendNormals
doc: "Whiteout blend: normalize(float3(A.xy + B.xy, A.z * B.z))"
inputs:
  A: {type: float3, doc: "the base normal (tangent space)"}
  B: {type: float3, doc: "the detail normal (tangent space)"}
nodes:
  whiteout: {type: Expression, expr: "float3(A.xy + B.xy, A.z * B.z)"}
  unit:     {type: Normalize, In: whiteout}
outputs:
  Out: {type: float3, value: unit}
