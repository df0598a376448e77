"""The woven-fabric maps of ``graphs/cloth.yaml``, generated procedurally.

    python -m tools.cloth_texture [--out-dir textures] [--size 256]

Two files (8-bit RGB PNGs; a fixed seed and no timestamps make them byte-for-byte reproducible):

* ``textures/cloth_albedo.png`` (sRGB colour, read with a ``white`` default): a plain weave of warp
  threads (along V, image columns) and weft threads (along U, image rows) in two dyes, each thread
  with its own slight shade, fibre streaks along it, darker in the gaps between threads.
* ``textures/cloth_normal_rough.png`` (linear data, read with a ``bump`` default): R, G the
  tangent-space normal's x (+U) and y (+V) as ``0.5 + 0.5 n`` (z rebuilt by ``UnpackNormalRG``),
  B the roughness (``Smoothness = 1 - B``): fibres at a thread's crown lie flatter (smoother) than
  in the gaps.

The weave: the tile holds ``THREADS`` x ``THREADS`` crossings; at crossing (i, j) the warp thread
lies on top when i + j is even (plain weave). A thread on top arches over the crossing and dips at
both ends where it passes under its neighbours; across its width its section is rounded. The height
field is the higher of the two threads; the normal is its periodic finite-difference gradient. The
tile repeats in U and V.
"""

from __future__ import annotations

import argparse
import os

import numpy as np

from tools.images import TEXTURES_DIR, write_png8

#: Crossings per tile in each direction.
THREADS = 16
SEED = 20170801
#: Dyes (sRGB-ish linear values before encoding) of the warp and weft threads.
WARP_COLOR = np.array([0.50, 0.10, 0.12])
WEFT_COLOR = np.array([0.42, 0.08, 0.16])
#: Per-thread shade variation and fibre-streak strength.
THREAD_SHADE = 0.12
STREAK = 0.10
#: Height of a thread's arch and of its rounded section, in thread widths; the normal's slope scale.
ARCH = 0.35
SECTION = 0.5
SLOPE = 0.9
#: Gap darkening of the albedo, and roughness at a thread's crown and in the gaps.
GAP_DARKEN = 0.45
ROUGH_CROWN, ROUGH_GAP = 0.55, 0.85


def _thread_profile(f: np.ndarray) -> np.ndarray:
    """Rounded section across one thread, f in [0, 1): 1 at the centre, 0 at the edges."""
    return np.sqrt(np.clip(1.0 - (2.0 * f - 1.0) ** 2, 0.0, 1.0))


def weave(size: int = 256, threads: int = THREADS, seed: int = SEED) -> tuple[np.ndarray, np.ndarray]:
    """(albedo, normal_rough) as float ``(size, size, 3)`` in [0, 1], row 0 the top of the image
    (v = 1), column 0 u = 0."""
    rng = np.random.default_rng(seed)
    u = (np.arange(size) + 0.5) / size
    v = 1.0 - (np.arange(size) + 0.5) / size
    qu = u[None, :] * threads + 0.0 * v[:, None]  # crossing coordinate along U (weft runs along U)
    qv = v[:, None] * threads + 0.0 * u[None, :]
    iu, iv = np.floor(qu).astype(int) % threads, np.floor(qv).astype(int) % threads
    fu, fv = qu - np.floor(qu), qv - np.floor(qv)
    warp_top = (iu + iv) % 2 == 0
    # Warp threads run along V: their section is across U (fu), their arch along V (fv).
    arch_warp = np.cos(np.pi * (fv - 0.5)) * np.where(warp_top, 1.0, -1.0)
    arch_weft = np.cos(np.pi * (fu - 0.5)) * np.where(warp_top, -1.0, 1.0)
    h_warp = ARCH * arch_warp + SECTION * _thread_profile(fu)
    h_weft = ARCH * arch_weft + SECTION * _thread_profile(fv)
    warp_visible = h_warp >= h_weft
    height = np.maximum(h_warp, h_weft) / threads  # in tile units
    # Periodic central differences: dh/du and dh/dv (v grows upward, rows downward).
    dhdu = (np.roll(height, -1, axis=1) - np.roll(height, 1, axis=1)) * size / 2.0
    dhdv = -(np.roll(height, -1, axis=0) - np.roll(height, 1, axis=0)) * size / 2.0
    n = np.stack([-SLOPE * dhdu, -SLOPE * dhdv, np.ones_like(height)], axis=-1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    crown = np.where(warp_visible, _thread_profile(fu), _thread_profile(fv))
    shade_warp = 1.0 + THREAD_SHADE * rng.uniform(-1.0, 1.0, threads)
    shade_weft = 1.0 + THREAD_SHADE * rng.uniform(-1.0, 1.0, threads)
    streak_phase = rng.uniform(0.0, 2.0 * np.pi, 3)
    streak_warp = np.sin(2.0 * np.pi * 7.0 * fu + streak_phase[0]) * np.sin(2.0 * np.pi * 3.0 * fu + streak_phase[1])
    streak_weft = np.sin(2.0 * np.pi * 7.0 * fv + streak_phase[2]) * np.sin(2.0 * np.pi * 3.0 * fv + streak_phase[1])
    base = np.where(warp_visible[..., None], WARP_COLOR * (shade_warp[iu] * (1.0 + STREAK * streak_warp))[..., None],
                    WEFT_COLOR * (shade_weft[iv] * (1.0 + STREAK * streak_weft))[..., None])
    albedo = base * (1.0 - GAP_DARKEN * (1.0 - crown))[..., None]
    rough = ROUGH_GAP + (ROUGH_CROWN - ROUGH_GAP) * crown
    normal_rough = np.stack([0.5 + 0.5 * n[..., 0], 0.5 + 0.5 * n[..., 1], rough], axis=-1)
    return np.clip(albedo, 0.0, 1.0), np.clip(normal_rough, 0.0, 1.0)


def _srgb(x: np.ndarray) -> np.ndarray:
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1.0 / 2.4) - 0.055)


def write_pngs(out_dir: str, size: int = 256) -> list[str]:
    """Write both maps (atomically) and return their paths."""

    albedo, normal_rough = weave(size)
    os.makedirs(out_dir, exist_ok=True)
    paths = []
    for name, data in (("cloth_albedo.png", _srgb(albedo)), ("cloth_normal_rough.png", normal_rough)):
        paths.append(write_png8(os.path.join(out_dir, name), data))
    return paths


def default_dir() -> str:
    return TEXTURES_DIR


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out-dir", default=default_dir())
    ap.add_argument("--size", type=int, default=256)
    args = ap.parse_args(argv)
    for p in write_pngs(args.out_dir, args.size):
        print(p)


if __name__ == "__main__":
    main()
