# A hanging sheet with soft folds: grazing key light across the folds (sheen and retro-reflection
# show at the fold crests), a cool fill from the other side, gradient ambient.
customlit_scene: 1
mesh: {type: cloth, width: 1.0, height: 1.2, folds: 5, amplitude: 0.045, subdivisions: 96, double_sided: true}
camera: {position: [0.55, 0.15, 2.1], target: [0, 0, 0], fov: 38}
lights:
  - type: directional
    color: [1.0, 0.96, 0.9]
    intensity: 2.8
    direction: [0.75, -0.45, -0.5]
    shadows: soft
    shadow: {resolution: 2048, depth_bits: 24, bias: [1.0, 1.0], distance: 6}
  - {type: point, color: [0.6, 0.7, 1.0], intensity: 1.5, position: [-1.5, 0.4, 1.5], range: 6}
ambient: {sky: [0.30, 0.34, 0.40], equator: [0.22, 0.22, 0.22], ground: [0.10, 0.09, 0.08]}
environment: {type: procedural, sun_size: 2.0, sun_intensity: 15}
tonemap: aces
background: [0.12, 0.125, 0.14]
