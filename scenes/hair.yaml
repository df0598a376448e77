# Hair cards (strands along U, root -> tip) under a soft-shadowed key light from the camera side
# and a warm back light shining through the clump toward the camera, which shows transmission (TT).
customlit_scene: 1
mesh: {type: hair_cards, count: 11, length: 0.24, width: 0.03, bend: 0.3, twist: 0.6, seed: 7}
camera: {position: [0, -0.07, 0.55], target: [0, -0.12, 0], fov: 35, near: 0.01, far: 10}
lights:
  - type: directional          # key light, the main light
    color: [1.0, 0.97, 0.92]
    intensity: 2.5
    direction: [0.35, -0.55, -0.75]
    shadows: soft
    shadow: {resolution: 2048, depth_bits: 24, bias: [0.5, 0.5], distance: 2}
  - type: directional          # back light: an additional light travelling toward the camera
    color: [1.0, 0.8, 0.6]
    intensity: 4.0
    direction: [0.1, -0.25, 1.0]
    shadows: off
ambient: {sh: environment, intensity: 0.6}
environment: {type: procedural, sun_size: 2.0, sun_intensity: 20}
tonemap: aces
exposure: 0.55
background: [0.08, 0.085, 0.1]
