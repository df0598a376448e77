# Baked lighting: a procedural lightmap on UV1 plus a shadowmask for the main (mixed) light, which
# also casts realtime soft shadows near the camera (URP's Shadowmask mixed lighting).
customlit_scene: 1
mesh: {type: sphere, radius: 1.0}
ground: {type: plane, size: 12, subdivisions: 8, translate: [0, -1, 0], albedo: [0.5, 0.5, 0.5]}
camera: {position: [2.4, 1.4, 3.6], target: [0, -0.2, 0], fov: 35}
lights:
  - type: directional
    color: [1.0, 0.95, 0.88]
    intensity: 2.5
    direction: [-0.5, -0.7, -0.5]
    shadows: soft
    shadow: {resolution: 2048, depth_bits: 24, bias: [1.0, 1.0], distance: 6}
lightmap: {type: procedural, resolution: 256, intensity: 1.0, shadowmask: true}
ambient: {sh: environment}
environment: {type: procedural, sun_size: 2.0, sun_intensity: 20}
tonemap: aces
background: environment
