# Additional lights only: a warm unshadowed point light and a cool hard-shadowed spot light in a
# dim, foggy room. Exercises URP's distance and cone attenuation and additional-light shadows.
customlit_scene: 1
mesh: {type: sphere, radius: 0.8}
ground: {type: plane, size: 14, translate: [0, -0.8, 0], albedo: [0.5, 0.5, 0.5]}
camera: {position: [0, 1.2, 4.5], target: [0, -0.2, 0], fov: 38}
lights:
  - {type: point, color: [1.0, 0.55, 0.25], intensity: 4.0, position: [1.6, 0.6, 1.2], range: 6,
     shadows: off}
  - type: spot
    color: [0.45, 0.65, 1.0]
    intensity: 12.0
    position: [-1.8, 2.6, 1.6]
    direction: [1.8, -2.6, -1.6]
    range: 9
    spot_angle: 40
    inner_spot_angle: 25
    shadows: hard
    shadow: {resolution: 1024, depth_bits: 24, bias: [1.0, 1.0], near_plane: 0.1}
ambient: {sky: [0.05, 0.06, 0.08], equator: [0.03, 0.03, 0.035], ground: [0.02, 0.02, 0.02]}
environment: {sky_top: [0.02, 0.03, 0.06], sky_horizon: [0.05, 0.05, 0.06], ground: [0.02, 0.02, 0.02],
              sun_intensity: 0}
fog: {mode: linear, color: [0.04, 0.045, 0.06], start: 4, end: 18}
background: [0.02, 0.02, 0.03]
