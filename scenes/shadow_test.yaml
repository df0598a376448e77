# Shadow tests: a sphere floating above a plane, one hard-shadowed light from almost straight
# above, so the shadow is a near-circle under the sphere whose edge and acne are easy to measure.
customlit_scene: 1
mesh: {type: sphere, radius: 0.5, translate: [0, 1.0, 0]}
ground: {type: plane, size: 6, subdivisions: 4, albedo: [0.6, 0.6, 0.6]}
camera: {position: [0, 3.2, 3.2], target: [0, 0.3, 0], fov: 40}
lights:
  - type: directional
    intensity: 2.5
    direction: [0.1, -1.0, 0.05]
    shadows: hard
    shadow: {resolution: 1024, depth_bits: 24, bias: [1.0, 1.0], distance: 8}
ambient: {sky: [0.20, 0.22, 0.25], equator: [0.15, 0.15, 0.15], ground: [0.08, 0.08, 0.08]}
environment: {sun_size: 1.0, sun_intensity: 10}
tonemap: neutral  # values stay readable: no filmic shoulder on the lit plane
background: [0.05, 0.05, 0.06]
