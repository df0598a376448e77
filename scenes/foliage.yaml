# A clump of grass cards (vertical planes, uv0.y = height) on a ground plane under a low,
# hard-shadowed sun from behind the camera, for graphs/foliage.yaml: the cards' shadows fall
# across the ground behind them, so a vertex offset shows in both the cards and their shadows.
# `time` is what the graph's `time` reads (URP's _Time.y); `customlit preview --time` overrides it.
customlit_scene: 1
time: 0.0
mesh:
  - {type: plane, size: 1, subdivisions: 10, scale: [0.22, 1, 1], rotate: [90, 0, 0],   translate: [-0.55, 0.5, 0.1]}
  - {type: plane, size: 1, subdivisions: 10, scale: [0.22, 1, 1], rotate: [90, 35, 0],  translate: [-0.2, 0.5, -0.25]}
  - {type: plane, size: 1, subdivisions: 10, scale: [0.22, 1, 1], rotate: [90, -20, 0], translate: [0.1, 0.5, 0.2]}
  - {type: plane, size: 1, subdivisions: 10, scale: [0.22, 1, 1], rotate: [90, 60, 0],  translate: [0.45, 0.5, -0.1]}
  - {type: plane, size: 1, subdivisions: 10, scale: [0.22, 1, 1], rotate: [90, -50, 0], translate: [0.75, 0.5, 0.25]}
ground: {type: plane, size: 6, subdivisions: 4, albedo: [0.45, 0.42, 0.36]}
camera: {position: [0.6, 1.9, 3.2], target: [0.2, 0.2, -0.4], fov: 40}
lights:
  - type: directional
    color: [1.0, 0.96, 0.9]
    intensity: 2.5
    direction: [-0.45, -0.55, -0.7]
    shadows: hard
    shadow: {resolution: 2048, depth_bits: 24, bias: [1.0, 1.0], distance: 10}
ambient: {sky: [0.20, 0.24, 0.30], equator: [0.16, 0.16, 0.15], ground: [0.08, 0.07, 0.06]}
environment: {sun_size: 1.0, sun_intensity: 10}
tonemap: neutral
background: [0.30, 0.40, 0.55]
