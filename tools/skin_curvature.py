"""The skin curvature map shipped as ``textures/skin_curvature.png``: the head blob's curvature
(``render.meshes.head_blob``, the mesh ``scenes/skin.yaml`` shows) baked into its UV0 layout.

    python -m tools.skin_curvature [--out textures/skin_curvature.png] [--size 256 128]

Like a curvature map baked in Substance Painter it is greyscale in [0, 1], normalised: a texel
holds ``v / MAP_RANGE`` (v = 1/r per mm, the mesh's vertex-colour curvature), so 8 bits resolve
the head's 0.01..0.1 mm⁻¹ range; ``graphs/skin.yaml`` multiplies it back by ``MAP_RANGE``
(``_CurvatureMapRange``) before its ``_CurvatureScale``. Deterministic (Pillow writes no time).
"""

from __future__ import annotations

import argparse
import os

import numpy as np

from tools.images import TEXTURES_DIR, write_png8

#: The curvature (1/r per mm) stored as 1.0: r = 8 mm, above the head blob's tightest bumps.
MAP_RANGE = 0.125


def head_curvature_grid(segments: int = 256, rings: int = 128) -> np.ndarray:
    """The head blob's per-vertex curvature v on its (rings+1, segments+1) UV grid, row j = v_j."""
    from customlit.render.meshes import head_blob

    mesh = head_blob(segments=segments, rings=rings)
    return np.asarray(mesh.colors[:, 0], dtype=np.float64).reshape(rings + 1, segments + 1)


def skin_curvature(size: tuple[int, int] = (256, 128)) -> np.ndarray:
    """The map as float (h, w) in [0, 1], row 0 = v of 1 (the image's top), bilinear from the grid
    at texel centres."""
    w, h = size
    grid = head_curvature_grid(w, h)
    u = (np.arange(w) + 0.5) / w * w  # grid columns are u = i/w
    v = (np.arange(h) + 0.5) / h * h
    i0 = np.minimum(np.floor(u).astype(int), w - 1)
    j0 = np.minimum(np.floor(v).astype(int), h - 1)
    fu, fv = (u - i0)[None, :], (v - j0)[:, None]
    g = grid
    val = ((g[j0][:, i0] * (1 - fu) + g[j0][:, i0 + 1] * fu) * (1 - fv)
           + (g[j0 + 1][:, i0] * (1 - fu) + g[j0 + 1][:, i0 + 1] * fu) * fv)
    return np.clip(val[::-1] / MAP_RANGE, 0.0, 1.0)


def write_png(path: str, size: tuple[int, int] = (256, 128)) -> str:

    return write_png8(path, skin_curvature(size), "L")


def default_path() -> str:
    return os.path.join(TEXTURES_DIR, "skin_curvature.png")


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=default_path())
    ap.add_argument("--size", type=int, nargs=2, default=[256, 128], metavar=("W", "H"))
    args = ap.parse_args(argv)
    print(write_png(args.out, tuple(args.size)))


if __name__ == "__main__":
    main()
