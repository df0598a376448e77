# Skin lit by the pre-integrated skin model (lighting/skin.hlsl, docs/skin.md): the scattering LUT
# over N.L and curvature for the diffuse, URP's GGX with F0 = 0.028 for the specular, and deep
# scattering (_DEEP_SCATTERING, off unless a material enables it) from a raw read of the main
# light's shadow map. `build` writes the LUT (Textures/SkinLUT_65x32.png) beside the shader.
#
# Curvature (v: 1/r per mm, 1 = a 1 mm sphere) comes from the mesh's vertex colour r, which the
# scene's meshes carry (render/meshes.py), or, with _CurvatureFromMap = 1, from a baked curvature
# map: the shipped one is the head blob's own curvature in its UV0 layout
# (python -m tools.skin_curvature), stored normalised, v / _CurvatureMapRange.
# _CurvatureScale then exaggerates or calms the effect, as Penner's curvature scale does.
customlit: 1
shader: CustomLit/Skin
# The model's defaults: lut 65x32 (the smallest table within 0.5/255 of the direct integral).
lighting: {model: skin}
properties:
  _BaseColor:  {order: 0, type: color, default: [0.80, 0.57, 0.47, 1], label: "Base Color"}
  _Smoothness: {order: 1, type: range, range: [0, 1], default: 0.55}
  _CurvatureScale: {order: 2, type: range, range: [0, 20], default: 10.0, label: "Curvature Scale"}
  _CurvatureFromMap: {order: 3, type: range, range: [0, 1], default: 0.0, label: "Curvature From Map"}
  _CurvatureMap: {order: 4, type: texture2d, default: linearGrey, label: "Curvature Map (normalised)",
                  file: ../textures/skin_curvature.png}
  _CurvatureMapRange: {order: 5, type: float, default: 0.125, label: "Curvature Map Range (1/mm at 1)"}
  # Deep scattering's strength (the feature's other controls keep their defaults).
  _DSStrength: {order: 6, type: range, range: [0, 4], default: 2.5, label: "Deep Scattering Strength"}
keywords:
  _DEEP_SCATTERING: {kind: shader_feature, scope: local, stage: fragment, default: off}
nodes:
  curvatureMap: {type: SampleTexture2D, texture: _CurvatureMap, uv: uv0}
  vertex: {type: VertexColor}
inputs:
  BaseColor:  _BaseColor.rgb
  Smoothness: _Smoothness
  Curvature:  "saturate(lerp(vertex.Out.r, curvatureMap.r * _CurvatureMapRange, _CurvatureFromMap) * _CurvatureScale)"
