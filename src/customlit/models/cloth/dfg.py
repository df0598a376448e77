"""The cloth model's environment albedo table ``_ClothDFG`` (``env: table``).

    python -m customlit.models.cloth.dfg [--width 257 --height 129]
        [--out src/customlit/models/cloth/ClothDFG_257x129.png]

``E(NoV, alpha) = int D_Charlie V NoL dw_L`` of a white sheen (``reference.cloth.albedo_quadrature``,
float64 Gauss-Legendre in the Charlie distribution's own sampling variables), for Ashikhmin's
visibility in R and the Estevez-Kulla one in G (B is 0), as a linear 16-bit PNG.

Why this layout (measured in docs/cloth.md, "The E table"):

* **Stored as** ``E / (1 + E)``, not ``saturate(E)``: E exceeds 1 for smooth cloth at grazing views
  (up to 8.8), and a clamped table has a kink where E crosses 1 that bilinear filtering can only
  follow to O(texel); ``E / (1 + E)`` is smooth, and the shader decodes ``t / (1 - t)`` and clamps
  after filtering.
* **Coordinates.** The sheen of smooth cloth lives at NoV of the order of its perceptual roughness p
  (the lobe is ~p wide around half vectors at the horizon), and the Estevez-Kulla Lambda varies
  steeply for NoV < 0.01. So ``y = ln(p / 0.045) / ln(1 / 0.045)`` (log roughness) and
  ``x = (NoV (1 + p) / (NoV + p))^(1/3)``: NoV measured in units of p, cube-rooted to open up the
  grazing end (square root and fourth root measured worse); both map onto [0, 1].
* **Size.** The bilinear error is set by x: at 129 x 129 texels it is 0.45/255 (Ashikhmin) and
  0.56/255 (Charlie), at 257 x 129 0.11/255 and 0.14/255 (docs/cloth.md has the table), so the shipped
  table is 257 wide and 129 high: the smallest of the measured sizes within 0.5/255.
* Texel centres hold the grid points ``(i / (width - 1), j / (height - 1))``, so bilinear filtering
  interpolates between exact values and the table's edges are exact.

Generating the table takes about four minutes, so it is shipped in this folder;
``make_dfg`` reads that file, and this module's ``main`` regenerates it byte for byte
(``test_cloth.py`` checks that).
"""

from __future__ import annotations

import argparse
import functools

import numpy as np

from customlit.defs.models import TextureData
from customlit.models import textures
from customlit.models.png16 import encode_png16
from customlit.reference import cloth as rc

#: Texels (x = NoV, y = roughness), chosen by error (docs/cloth.md): the smallest measured size whose
#: bilinear error after decoding and clamping is <= 0.5/255 against the exact E for both visibilities.
DFG_WIDTH, DFG_HEIGHT = 257, 129
#: Quadrature nodes in u and phi per table entry (within ~2e-5 of 512 x 256 nodes, test_cloth.py).
QUAD_U, QUAD_PHI = 96, 48
#: x = (NoV (1 + p) / (NoV + p))^X_POWER.
X_POWER = 1.0 / 3.0
MIN_P = rc.MIN_PERCEPTUAL_ROUGHNESS
_LOG_P_RANGE = float(np.log(1.0 / MIN_P))


def table_coordinates(nov: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(x, y) in [0, 1]^2 of (NoV, perceptual roughness): the mapping the shader uses."""
    nov = np.asarray(nov, dtype=np.float64)
    p = np.maximum(np.asarray(p, dtype=np.float64), MIN_P)
    x = (nov * (1.0 + p) / (nov + p)) ** X_POWER
    y = np.log(p / MIN_P) / _LOG_P_RANGE
    return x, y


def grid_values(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The inverse mapping: (NoV, p) at table coordinates (x, y); NoV is floored at 1e-4 as the
    shader's NoV is."""
    p = MIN_P * np.exp(np.asarray(y, dtype=np.float64) * _LOG_P_RANGE)
    x3 = np.asarray(x, dtype=np.float64) ** (1.0 / X_POWER)
    nov = x3 * p / (1.0 + p - x3)
    return np.maximum(nov, rc.MIN_NOV), p


def exact_albedo(x: np.ndarray, y: np.ndarray, visibility: str) -> np.ndarray:
    """E at table coordinates, unclamped."""
    nov, p = grid_values(x, y)
    return rc.albedo_quadrature(nov, p * p, visibility, QUAD_U, QUAD_PHI)


def encode(e: np.ndarray) -> np.ndarray:
    """``E / (1 + E)``: smooth where E crosses 1, and inside [0, 1) for any E >= 0."""
    return e / (1.0 + e)


def decode(t: np.ndarray) -> np.ndarray:
    """What the shader does after filtering: ``saturate(t / (1 - t))``."""
    return np.clip(t / np.maximum(1.0 - t, 1e-6), 0.0, 1.0)


def exact_table(width: int = DFG_WIDTH, height: int = DFG_HEIGHT) -> np.ndarray:
    """(height, width, 2) encoded values, [y, x, visibility], row 0 = y = 0 (smoothest)."""
    x, y = np.meshgrid(np.linspace(0.0, 1.0, width), np.linspace(0.0, 1.0, height))
    return np.stack([encode(exact_albedo(x, y, v)) for v in rc.VISIBILITIES], axis=-1)


#: The shipped file's ``Software`` tag: the generator's name when the file was made, before the
#: models had a folder each. The tag is part of the file's bytes, which every build copies, so it
#: changes only with an output re-record (tests/output_hashes.py).
SOFTWARE_TAG = "python -m customlit.lighting.cloth_dfg"


def table_png(width: int = DFG_WIDTH, height: int = DFG_HEIGHT) -> bytes:
    t = exact_table(width, height)
    q = np.clip(np.rint(t * 65535.0), 0, 65535).astype(np.uint16)
    pixels = np.concatenate([q, np.zeros(q.shape[:2] + (1,), np.uint16)], axis=-1)[::-1]  # top row = y = 1
    return encode_png16(np.ascontiguousarray(pixels), {
        "Description": "customlit cloth directional albedo E/(1+E): R Ashikhmin, G Estevez-Kulla; "
                       "x = (NoV (1 + p) / (NoV + p))^(1/3), y = ln(p / 0.045) / ln(1 / 0.045)",
        "Software": SOFTWARE_TAG})


def file_name(width: int = DFG_WIDTH, height: int = DFG_HEIGHT) -> str:
    return f"ClothDFG_{width}x{height}.png"


def shipped_path(width: int = DFG_WIDTH, height: int = DFG_HEIGHT) -> str:
    return textures.shipped_path(__file__, file_name(width, height))


@functools.lru_cache(maxsize=4)
def _png(width: int, height: int) -> bytes:
    return textures.shipped_or_generated(shipped_path(width, height), lambda: table_png(width, height))


def make_dfg(options: dict) -> TextureData:
    """``ModelTexture.make`` for ``_ClothDFG``: the same table for every option set (the shader picks
    the channel of its visibility)."""
    return TextureData(file_name(), _png(DFG_WIDTH, DFG_HEIGHT), DFG_WIDTH, DFG_HEIGHT)


def sample_bilinear(table: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Bilinear lookup of a [y, x, ...] grid table at coordinates in [0, 1] (texel centres at
    i / (size - 1)), as the GPU filters it."""
    h, w = table.shape[:2]
    fx = np.clip(np.asarray(x), 0.0, 1.0) * (w - 1)
    fy = np.clip(np.asarray(y), 0.0, 1.0) * (h - 1)
    i = np.minimum(np.floor(fx).astype(int), w - 2)
    j = np.minimum(np.floor(fy).astype(int), h - 2)
    ax, ay = fx - i, fy - j
    if table.ndim == 3:
        ax, ay = ax[..., None], ay[..., None]
    return ((table[j, i] * (1 - ax) + table[j, i + 1] * ax) * (1 - ay)
            + (table[j + 1, i] * (1 - ax) + table[j + 1, i + 1] * ax) * ay)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--width", type=int, default=DFG_WIDTH)
    ap.add_argument("--height", type=int, default=DFG_HEIGHT)
    ap.add_argument("--out", default=None)
    args = ap.parse_args(argv)
    textures.write_table(args.out or shipped_path(args.width, args.height), table_png(args.width, args.height))


if __name__ == "__main__":
    main()


# ---- env: fit ---------------------------------------------------------------------------------
#: Polynomial degree in y of each fit coefficient, per visibility (tools/cloth_fit.py in the repository).
FIT_DEGREE = {"ashikhmin": 3, "charlie": 4}
#: E ~ exp(a(y) NoV + b(y)) + c(y) + d(y) NoV; rows a, b, c, d, coefficients highest power of y first,
#: as ``python -m tools.cloth_fit`` prints them (and models/cloth/cloth.hlsl holds them).
FIT_COEFFS: dict[str, tuple[tuple[float, ...], ...]] = {
    "ashikhmin": ((11.9924, -52.9266, 59.785, -26.3992), (0.587824, -2.34557, -1.76314, 1.83046),
                  (-0.550031, 0.486103, 0.5552, -0.0577981), (-1.21602, 3.12202, -2.29041, 0.0751690)),
    "charlie": ((81.1666, -181.103, 100.633, 23.4407, -25.9027), (-11.9737, 28.5408, -20.3755, 2.37299, 1.19001),
                (-0.120363, 1.66607, -2.12017, 0.705257, -0.0400868), (0.0, 0.0, 0.0, 0.0, 0.0)),
}


def fit_albedo(nov: np.ndarray, y: np.ndarray, coeffs) -> np.ndarray:
    """The fit's E (unclamped) at NoV and table y (log roughness)."""
    a, b, c, d = (np.polyval(np.asarray(row, dtype=np.float64), y) for row in coeffs)
    return np.exp(np.minimum(a * nov + b, 8.0)) + c + d * nov  # the shader's overflow guard, saturated anyway


def fit_albedo_at(nov: np.ndarray, p: np.ndarray, visibility: str) -> np.ndarray:
    """``saturate`` of the shipped fit at (NoV, perceptual roughness)."""
    _x, y = table_coordinates(np.asarray(nov), p)
    return np.clip(fit_albedo(np.asarray(nov, dtype=np.float64), y, FIT_COEFFS[visibility]), 0.0, 1.0)
