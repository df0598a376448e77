"""The ramp texture of ``graphs/toon.yaml``, generated so that it can be rebuilt byte for byte.

    python -m tools.toon_ramp [--out textures/toon_ramp.png]

An 8-bit sRGB PNG, :data:`WIDTH` x :data:`HEIGHT` (every row the same): texel ``i`` holds the
colour of the band its centre ``(i + 0.5) / WIDTH`` falls in (:data:`BANDS`). The toon model
reads it at ``u = (N.L * 0.5 + 0.5) * shadowAttenuation`` mapped onto the texel centres, bilinear,
so a band edge is one texel wide on screen-independent terms. No timestamps, no optimisation
passes whose output could change between Pillow versions.
"""

from __future__ import annotations

import argparse
import os

import numpy as np

from tools.images import TEXTURES_DIR, png8_bytes

WIDTH = 64
HEIGHT = 4
#: (start of the band in u, linear RGB): a cool shadow, a lilac half-tone, a warm lit side.
BANDS = ((0.0, (0.20, 0.22, 0.36)), (0.54, (0.52, 0.48, 0.62)), (0.68, (1.0, 0.96, 0.90)))


def ramp_linear() -> np.ndarray:
    """(WIDTH, 3) linear RGB of the ramp's texels, before 8-bit sRGB encoding."""
    u = (np.arange(WIDTH) + 0.5) / WIDTH
    out = np.zeros((WIDTH, 3))
    for start, color in BANDS:
        out[u >= start] = color
    return out


def _srgb(x: np.ndarray) -> np.ndarray:
    return np.where(x <= 0.0031308, 12.92 * x, 1.055 * np.power(x, 1.0 / 2.4) - 0.055)


def png_bytes() -> bytes:


    return png8_bytes(np.repeat(_srgb(ramp_linear())[None], HEIGHT, axis=0), "RGB")


def write_png(path: str) -> str:
    from customlit.files import write_file_atomically

    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    write_file_atomically(path, png_bytes())
    return path


def default_path() -> str:
    return os.path.join(TEXTURES_DIR, "toon_ramp.png")


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=default_path())
    args = ap.parse_args(argv)
    print(write_png(args.out))


if __name__ == "__main__":
    main()
