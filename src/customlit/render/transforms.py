"""View and projection matrices (OpenGL conventions: the camera looks down -Z, clip z in [-w, w]),
4x4 float64 for column vectors. The scene camera and the shadow passes both build theirs here."""

from __future__ import annotations

import math

import numpy as np


def look_at(eye, target, up) -> np.ndarray:
    """World -> view. An ``up`` parallel to the view direction is replaced by another axis, so
    lights looking straight down (shadow slices) still get a valid frame."""
    eye, target, up = (np.asarray(v, dtype=np.float64) for v in (eye, target, up))
    f = target - eye
    f = f / np.linalg.norm(f)
    if abs(np.dot(f, up)) > 0.999 * np.linalg.norm(up):
        up = np.array([1.0, 0.0, 0.0]) if abs(f[0]) < 0.9 else np.array([0.0, 0.0, 1.0])
    s = np.cross(f, up)
    s /= np.linalg.norm(s)
    u = np.cross(s, f)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = s, u, -f
    m[:3, 3] = -m[:3, :3] @ eye
    return m


def perspective(fov_deg: float, aspect: float, near: float, far: float) -> np.ndarray:
    """Perspective projection; ``fov_deg`` is the vertical field of view, ``aspect = w / h``."""
    f = 1.0 / math.tan(math.radians(fov_deg) / 2.0)
    m = np.zeros((4, 4))
    m[0, 0], m[1, 1] = f / aspect, f
    m[2, 2] = (far + near) / (near - far)
    m[2, 3] = 2.0 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


def ortho(half_w: float, half_h: float, near: float, far: float) -> np.ndarray:
    """Orthographic projection of the box [-half_w, half_w] x [-half_h, half_h] x [near, far]."""
    m = np.eye(4)
    m[0, 0], m[1, 1] = 1.0 / half_w, 1.0 / half_h
    m[2, 2] = -2.0 / (far - near)
    m[2, 3] = -(far + near) / (far - near)
    return m
