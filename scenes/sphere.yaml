# A unit sphere on a ground plane under a soft-shadowed sun, lit by a procedural sky whose
# projection gives the ambient SH. The default look-development scene.
customlit_scene: 1
mesh: {type: sphere, radius: 1.0, segments: 96, rings: 48}
ground: {type: plane, size: 16, translate: [0, -1, 0], albedo: [0.45, 0.45, 0.45]}
camera: {position: [0, 0.9, 4.4], target: [0, -0.15, 0], fov: 35, near: 0.05, far: 50}
lights:
  - type: directional
    color: [1.0, 0.96, 0.9]
    intensity: 2.0
    direction: [-0.4, -0.8, -0.45]
    shadows: soft
    shadow: {resolution: 2048, depth_bits: 24, bias: [1.0, 1.0], distance: 10}
ambient: {sh: environment}
environment:
  type: procedural
  sky_top: [0.16, 0.30, 0.62]
  sky_horizon: [0.60, 0.64, 0.70]
  ground: [0.20, 0.18, 0.16]
  sun_size: 2.0
  sun_intensity: 20
tonemap: aces
exposure: 0.8
background: environment
