"""The detail normal map of ``graphs/detail_rim.yaml`` (a pebbled, leather-like grain), generated.

    python -m tools.detail_texture [--out-dir textures] [--size 128]

One file, ``textures/detail_pebble_normal.png``: an 8-bit RGB tangent-space normal map
(``0.5 + 0.5 n``, x along +U, y along +V), tiling in U and V, read through ``UnpackNormalScale``
by ``graphs/subgraphs/detail_normal.yaml``. A fixed seed and no timestamps make it byte-for-byte
reproducible.

The grain: ``CELLS`` seed points, jittered on a grid so the cells are even, over the periodic
unit square; each texel belongs to its nearest point (a Voronoi cell) and sits on a dome whose
height falls with the distance to that point relative to the distance to the second nearest, so
the cells meet in creases. The normal is the height's periodic finite-difference gradient.
"""

from __future__ import annotations

import argparse
import os

import numpy as np

from tools.images import TEXTURES_DIR, write_png8

#: Cells per side of the tile and the seed of their jitter.
CELLS = 8
SEED = 20261215
#: How far a cell's point strays from its grid centre (in cells), and the slope scale.
JITTER = 0.35
SLOPE = 0.8
FILE = "detail_pebble_normal.png"


def pebble_normal(size: int = 128, cells: int = CELLS, seed: int = SEED) -> np.ndarray:
    """The normal map as float ``(size, size, 3)`` in [0, 1], row 0 the top of the image (v = 1)."""
    rng = np.random.default_rng(seed)
    grid = (np.stack(np.meshgrid(np.arange(cells), np.arange(cells), indexing="xy"), axis=-1).reshape(-1, 2)
            + 0.5 + rng.uniform(-JITTER, JITTER, (cells * cells, 2))) / cells
    u = (np.arange(size) + 0.5) / size
    v = 1.0 - (np.arange(size) + 0.5) / size
    p = np.stack(np.meshgrid(u, v, indexing="xy"), axis=-1)  # (size, size, 2): (u, v)
    d = p[:, :, None, :] - grid[None, None, :, :]
    d -= np.round(d)  # the nearest periodic copy of each point
    dist = np.sqrt((d ** 2).sum(-1))
    two = np.sort(dist, axis=-1)[..., :2]
    f1, f2 = two[..., 0], two[..., 1]
    height = np.sqrt(np.clip((f2 - f1) / (f2 + f1), 0.0, 1.0)) / cells  # 0 at a crease, in tile units
    dhdu = (np.roll(height, -1, axis=1) - np.roll(height, 1, axis=1)) * size / 2.0
    dhdv = -(np.roll(height, -1, axis=0) - np.roll(height, 1, axis=0)) * size / 2.0
    n = np.stack([-SLOPE * dhdu, -SLOPE * dhdv, np.ones_like(height)], axis=-1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    return np.clip(0.5 + 0.5 * n, 0.0, 1.0)


def write_png(out_dir: str, size: int = 128) -> str:
    """Write the map (atomically) and return its path."""

    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, FILE)
    return write_png8(path, pebble_normal(size))


def default_dir() -> str:
    return TEXTURES_DIR


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out-dir", default=default_dir())
    ap.add_argument("--size", type=int, default=128)
    print(write_png(**vars(ap.parse_args(argv))))


if __name__ == "__main__":
    main()
