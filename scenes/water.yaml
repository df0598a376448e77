# A water plane over a sloping sandy ground that rises out of it at the back: graphs/water.yaml's
# refraction and depth fade (URP's CopyColor/CopyDepth after the opaques, as the preview draws it).
customlit_scene: 1
mesh: {type: plane, size: 4, subdivisions: 8}
ground: {type: plane, size: 8, translate: [0, -0.35, 0], rotate: [6, 0, 0], albedo: [0.62, 0.5, 0.32]}
camera: {position: [0, 2.0, 3.6], target: [0, -0.2, 0], fov: 40, near: 1.0, far: 12}  # a tight depth range: depth fade reads the depth buffer
lights:
  - type: directional
    intensity: 2.0
    direction: [-0.3, -1.0, -0.4]
    shadows: soft
ambient: {sky: [0.30, 0.36, 0.45], equator: [0.2, 0.2, 0.2], ground: [0.1, 0.09, 0.08]}
tonemap: neutral
background: [0.45, 0.55, 0.65]
