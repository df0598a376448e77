"""The preview's screen-space ambient occlusion (a simple, deterministic one, not URP's own
algorithm), computed on the CPU from the depth buffer the renderer reads back.
"""

from __future__ import annotations

import math

import numpy as np

from customlit.render.scene import SSAO


def ssao_kernel(samples: int) -> np.ndarray:
    """The preview SSAO's fixed sample kernel: ``samples`` directions on a Fibonacci spiral over
    the +Z hemisphere, their lengths growing as ((k + 1) / samples)^2 (denser near the point)."""
    k = np.arange(samples, dtype=np.float64)
    z = 1.0 - (k + 0.5) / samples
    phi = k * math.pi * (3.0 - math.sqrt(5.0))
    r = np.sqrt(1.0 - z * z)
    dirs = np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)
    return dirs * (((k + 1.0) / samples) ** 2 * 0.9 + 0.1)[:, None]


def ssao_from_depth(raw: np.ndarray, proj: np.ndarray, settings: SSAO) -> np.ndarray:
    """A simple, deterministic SSAO (not URP's own algorithm) from a GL depth buffer (rows bottom
    up, as read back): view positions from depth, normals from the depth gradient (the smaller of
    the one-sided differences, so silhouettes keep their own normal), and for each pixel the
    kernel turned into the normal's hemisphere and scaled by ``radius``. A sample counts as
    occluded when the depth buffer at its pixel is in front of it by more than 2 % of the radius
    plus 1 % of its distance,
    weighted down when the occluder is farther than ``radius`` away; the AO is
    ``(1 - occluded fraction) ^ intensity`` (1: unoccluded; sky pixels are 1)."""
    h, w = raw.shape
    p00, p11, p22, p23 = proj[0, 0], proj[1, 1], proj[2, 2], proj[2, 3]
    ndc_z = raw.astype(np.float64) * 2.0 - 1.0
    view_z = -p23 / (ndc_z + p22)  # negative in front of the camera (GL view space)
    sky = raw >= 1.0
    xs = (np.arange(w) + 0.5) / w * 2.0 - 1.0
    ys = (np.arange(h) + 0.5) / h * 2.0 - 1.0
    nx, ny = np.meshgrid(xs, ys)
    pos = np.stack([nx * -view_z / p00, ny * -view_z / p11, view_z], axis=-1)

    def gradient(axis: int) -> np.ndarray:
        n = pos.shape[axis]
        fwd = np.take(pos, np.minimum(np.arange(n) + 1, n - 1), axis=axis) - pos
        back = pos - np.take(pos, np.maximum(np.arange(n) - 1, 0), axis=axis)
        # At the image border one side is zero: take the other.
        use_fwd = (np.abs(fwd[..., 2]) < np.abs(back[..., 2])) & (np.abs(fwd).sum(-1) > 0) | (np.abs(back).sum(-1) == 0)
        return np.where(use_fwd[..., None], fwd, back)

    normal = np.cross(gradient(1), gradient(0))
    normal /= np.maximum(np.linalg.norm(normal, axis=-1, keepdims=True), 1e-12)
    normal = np.where((normal[..., 2:3] < 0.0), -normal, normal)  # towards the camera
    # A frame around the normal turns the +Z kernel into its hemisphere.
    helper = np.where((np.abs(normal[..., 0:1]) < 0.9), np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]))
    tangent = np.cross(helper, normal)
    tangent /= np.linalg.norm(tangent, axis=-1, keepdims=True)
    bitangent = np.cross(normal, tangent)
    occlusion = np.zeros((h, w))
    radius = settings.radius
    for d in ssao_kernel(settings.samples):
        sample = pos + radius * (d[0] * tangent + d[1] * bitangent + d[2] * normal)
        sz = np.minimum(sample[..., 2], -1e-6)
        fx = ((sample[..., 0] * p00 / -sz) * 0.5 + 0.5) * w
        fy = ((sample[..., 1] * p11 / -sz) * 0.5 + 0.5) * h
        on_screen = (fx >= 0) & (fx < w) & (fy >= 0) & (fy < h)  # nothing is known off screen
        px = np.clip(fx, 0, w - 1).astype(int)
        py = np.clip(fy, 0, h - 1).astype(int)
        scene_z = view_z[py, px]
        # The depth read at the nearest pixel centre, not at the sample: the bias grows with
        # distance, where one pixel spans more depth (grazing floors would occlude themselves).
        in_front = on_screen & (scene_z > sample[..., 2] + 0.02 * radius + 0.01 * -sample[..., 2])
        falloff = np.clip(radius / np.maximum(np.abs(view_z - scene_z), 1e-6), 0.0, 1.0)
        occlusion += np.where(in_front & ~sky[py, px], falloff, 0.0)
    ao = (1.0 - occlusion / settings.samples) ** settings.intensity
    return np.where(sky, 1.0, ao).astype(np.float32)
