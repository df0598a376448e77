"""The packed hair normal/AO map shipped as ``textures/hair_normal_ao.png``, generated procedurally.

    python -m tools.hair_texture [--out textures/hair_normal_ao.png] [--size 256]

Layout (linear data, 8-bit RGB; a graph reads it with a ``bump`` default, so no sRGB decode):

* **R, G** the tangent-space normal's x (along +U, the strand) and y (along +V, across strands),
  encoded ``0.5 + 0.5 n``; z is rebuilt by ``UnpackNormalRG``.
* **B** ambient occlusion: dark in the gaps between strands and in strands that sit deeper in the
  clump, which also drives the micro shadow.

Strands run along U (image columns): V (image rows) is cut into ``STRANDS`` cylinders, each wiggling
slightly across V as U changes, with its own slow noise *along U* that tilts the normal along the
strand (what breaks a hair card's highlight into a strand-by-strand sparkle). The map tiles in U and
V: every noise is a sum of sinusoids with integer frequencies. A fixed seed makes the PNG byte for
byte reproducible (Pillow writes no timestamp).
"""

from __future__ import annotations

import argparse
import os

import numpy as np

from tools.images import TEXTURES_DIR, write_png8

#: Strands across V per texture tile (the card's width).
STRANDS = 48
#: Seed of every random choice (phases, amplitudes, depths).
SEED = 20160724
#: Sinusoid count of each periodic noise and the highest frequency used along U (cycles per tile):
#: low, so features are long along the strand and narrow across it.
NOISE_TERMS = 4
NOISE_MAX_FREQ = 6
#: Cross-section tilt of the normal at a strand's edge (sin of the angle): a rounded fibre bundle.
ACROSS_TILT = 0.55
#: Largest along-strand tilt of the normal from the per-strand noise.
ALONG_TILT = 0.18
#: Wiggle of a strand's centre across V, in strand widths.
WIGGLE = 0.3
#: AO: gap darkening at a strand's edge, and the range of per-strand depth in the clump.
GAP_AO = 0.55
DEPTH_AO = (0.7, 1.0)


def periodic_noise(rng: np.random.Generator, u: np.ndarray, count: int) -> np.ndarray:
    """``count`` independent periodic noises in [-1, 1] over ``u`` in [0, 1): rows of sums of
    sinusoids with integer frequencies 1..NOISE_MAX_FREQ (so they tile) -> ``(count, len(u))``."""
    freqs = rng.integers(1, NOISE_MAX_FREQ + 1, size=(count, NOISE_TERMS, 1))
    phases = rng.uniform(0.0, 2.0 * np.pi, size=(count, NOISE_TERMS, 1))
    amps = rng.uniform(0.3, 1.0, size=(count, NOISE_TERMS, 1)) / freqs
    n = np.sum(amps * np.sin(2.0 * np.pi * freqs * u[None, None, :] + phases), axis=1)
    return n / np.maximum(np.abs(n).max(axis=1, keepdims=True), 1e-12)


def hair_normal_ao(size: int = 256, strands: int = STRANDS, seed: int = SEED) -> np.ndarray:
    """The map as float ``(size, size, 3)`` in [0, 1], row 0 = v = 1 (the top of the image, as the
    PNG stores it and the preview flips), column 0 = u = 0."""
    rng = np.random.default_rng(seed)
    u = (np.arange(size) + 0.5) / size
    v = 1.0 - (np.arange(size) + 0.5) / size  # image rows run top (v = 1) to bottom
    wiggle = periodic_noise(rng, u, 1)[0]  # one shared slow wave: neighbouring strands stay parallel
    along = periodic_noise(rng, u, strands)  # per strand, along U
    depth = rng.uniform(*DEPTH_AO, size=strands)
    shade = periodic_noise(rng, u, strands)
    q = v[:, None] * strands + WIGGLE * wiggle[None, :]  # strand coordinate across V
    k = np.floor(q).astype(int) % strands
    f = q - np.floor(q)  # 0..1 across one strand
    cols = np.arange(size)[None, :]
    across = (2.0 * f - 1.0) * ACROSS_TILT
    nx = ALONG_TILT * along[k, cols]
    ao = (1.0 - GAP_AO * (2.0 * f - 1.0) ** 4) * depth[k] * (0.92 + 0.08 * shade[k, cols])
    return np.stack([0.5 + 0.5 * nx, 0.5 + 0.5 * across, np.clip(ao, 0.0, 1.0)], axis=-1)


def write_png(path: str, size: int = 256) -> str:
    """Write the map as an 8-bit RGB PNG (atomically) and return the path."""

    return write_png8(path, hair_normal_ao(size))


def default_path() -> str:
    return os.path.join(TEXTURES_DIR, "hair_normal_ao.png")


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=default_path())
    ap.add_argument("--size", type=int, default=256)
    args = ap.parse_args(argv)
    print(write_png(args.out, args.size))


if __name__ == "__main__":
    main()
