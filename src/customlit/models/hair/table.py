"""The hair model's azimuthal table ``_HairChiang`` (``fit: tabulated``).

    python -m customlit.models.hair.table [--phi 64 --sin 32] [--out src/customlit/models/hair/HairChiang_130x32.png]

Chiang's far field factors per lobe p into a longitudinal term ``Mp(theta_i, theta_o)``, which the
shader evaluates in closed form, and an azimuthal term ``Np(phi, h) Ap(h)`` that, averaged over the
fibre offset h, depends on phi, sin(theta_o) and the absorption only. That average is what this
table holds, computed in float64 from ``reference.hair_chiang`` (pbrt-v3's ``Np``, ``Ap``,
``FrDielectric``; beta_n = 0.3, eta = 1.55).

Absorption. ``Ap`` carries ``T(h)^p`` with ``T = exp(-sigma_a l(h))``, ``l = 2 cos(gamma_t) /
cos(theta_t)``; sigma_a is per channel and per pixel, so it cannot be an axis of a small table. The
table stores, per lobe, the average at sigma_a = 0, ``E_p = <Np Ap>`` and the mean path ``L_p =
<Np Ap p l> / E_p`` weighted by it, and the shader returns ``E_p exp(-sigma_a L_p)``: exact at
sigma_a = 0 and to first order in sigma_a (the cumulant expansion of ``<exp(-sigma p l)>``); the
bench measures what the second order leaves (docs/hair.md).

Layout, (2 phi + 2) x sin texels of linear 16-bit RGBA:

* columns ``0 .. phi-1``: ``E_R, E_TT, E_TRT`` in RGB (A = 1), texel centre i at ``sin(phi / 2) =
  i / (phi - 1)`` (the average is even in phi; sin(phi / 2) = sqrt(0.5 - 0.5 cos(phi)) is the
  shader's one square root, where phi / pi would need an acos, and charts as accurately), rows at
  ``|sin(theta_o)| = j / (sin - 1)`` (clamped at ``MAX_SIN``, where eta' = sqrt(eta^2 - sin^2) / cos
  diverges);
* columns ``phi .. 2 phi - 1``: ``L_TT / PATH_SCALE, L_TRT / PATH_SCALE`` in RG;
* column ``2 phi``: the azimuthal integrals ``int E_p dphi`` over [-pi, pi] (the indirect term's
  energy), column ``2 phi + 1``: their mean paths ``/ PATH_SCALE``.

Quadrature: h = sin(gamma_o) with Gauss-Legendre nodes in gamma_o (``QUAD_GAMMA``; dh = cos(gamma)
dgamma puts the nodes where Phi(p, h) turns fastest, near the fibre's edges), Gauss-Legendre in phi
for the integrals. Deterministic, so the table has no sampling noise and needs no roughness clamp
(HDRP clamps smoothness to 0.6 because its uniformly sampled bake is noisy).

``make_texture`` reads the shipped file in this folder; ``main`` regenerates it byte for
byte (``tests/test_hair_tabulated.py``).
"""

from __future__ import annotations

import argparse
import functools

import numpy as np

from customlit.defs.models import TextureData
from customlit.models import textures
from customlit.models.png16 import encode_png16
from customlit.reference import hair_chiang as hc

#: Table size (texels along phi and along |sin(theta_o)|), chosen by the error it leaves (docs/hair.md).
TABLE_PHI, TABLE_SIN = 64, 32
#: Chiang's azimuthal roughness and the fibre's index (pbrt's defaults; the table is for these).
BETA_N = 0.3
ETA = hc.DEFAULT_ETA
#: |sin(theta_o)| is clamped here: at 1 the fibre is seen end on and eta' is infinite.
MAX_SIN = 0.9999
#: Paths are stored divided by this (the TRT path reaches 2 * 2 / cos(theta_t) ~ 5.3).
PATH_SCALE = 8.0
#: Gauss-Legendre nodes in gamma_o per texel, and in phi for the integrals.
QUAD_GAMMA = 256
QUAD_PHI = 256


def _h_nodes(n: int = QUAD_GAMMA) -> tuple[np.ndarray, np.ndarray]:
    """h = sin(gamma) and the weights of (1/2) int dh = (1/2) int cos(gamma) dgamma."""
    g, w = np.polynomial.legendre.leggauss(n)
    gamma = 0.5 * np.pi * g
    return np.sin(gamma), 0.25 * np.pi * w * np.cos(gamma)


def azimuthal_averages(phi: np.ndarray, sin_o: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``E_p`` and ``L_p`` (p = R, TT, TRT) at the broadcast (phi, |sin(theta_o)|) -> two (3, ...)."""
    h, wh = _h_nodes()
    phi = np.asarray(phi, dtype=np.float64)[..., None]
    so = np.minimum(np.abs(np.asarray(sin_o, dtype=np.float64)), MAX_SIN)[..., None]
    phi, so, h = np.broadcast_arrays(phi, so, h)
    co = np.sqrt(1.0 - so * so)
    etap = np.sqrt(ETA * ETA - so * so) / co
    sin_gt = h / etap
    gamma_t = np.arcsin(sin_gt)
    gamma_o = np.arcsin(h)
    cos_t = np.sqrt(1.0 - (so / ETA) ** 2)
    path = 2.0 * np.sqrt(1.0 - sin_gt * sin_gt) / cos_t
    f = hc.fresnel_dielectric(co * np.sqrt(1.0 - h * h), 1.0, ETA)
    attenuation = (f, (1.0 - f) ** 2, (1.0 - f) ** 2 * f)
    s = hc.azimuthal_scale(BETA_N)
    energy, mean_path = [], []
    for p in range(3):
        w = wh * hc.np_azimuthal(phi, p, s, gamma_o, gamma_t) * attenuation[p]
        e = np.sum(w, axis=-1)
        energy.append(e)
        mean_path.append(np.sum(w * (p * path), axis=-1) / np.maximum(e, 1e-300))
    return np.array(energy), np.array(mean_path)


def azimuthal_integrals(sin_o: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``int_{-pi}^{pi} E_p dphi`` and the E-weighted mean of ``L_p`` over phi -> two (3, n)."""
    x, w = np.polynomial.legendre.leggauss(QUAD_PHI)
    phi = 0.5 * np.pi * (x + 1.0)  # [0, pi]; the average is even in phi
    e, lp = azimuthal_averages(phi[None, :], np.asarray(sin_o, dtype=np.float64)[:, None])
    ww = np.pi * w[None, None, :]  # 2 * (pi / 2) w: both halves of [-pi, pi]
    total = np.sum(ww * e, axis=-1)
    return total, np.sum(ww * e * lp, axis=-1) / np.maximum(total, 1e-300)


def table_axes(n_phi: int = TABLE_PHI, n_sin: int = TABLE_SIN) -> tuple[np.ndarray, np.ndarray]:
    """phi and |sin(theta_o)| at the texel centres (sin(phi / 2) and |sin(theta_o)| evenly spaced)."""
    return 2.0 * np.arcsin(np.linspace(0.0, 1.0, n_phi)), np.linspace(0.0, 1.0, n_sin)


def table_values(n_phi: int = TABLE_PHI, n_sin: int = TABLE_SIN) -> np.ndarray:
    """(n_sin, 2 n_phi + 2, 4) float64 texel values, row 0 = sin(theta_o) = 0 (the bottom row)."""
    phi, so = table_axes(n_phi, n_sin)
    e, lp = azimuthal_averages(phi[None, :], so[:, None])  # (3, n_sin, n_phi)
    te, tl = azimuthal_integrals(so)  # (3, n_sin)
    out = np.zeros((n_sin, 2 * n_phi + 2, 4))
    out[:, :n_phi, :3] = np.moveaxis(e, 0, -1)
    out[:, n_phi:2 * n_phi, 0] = lp[1] / PATH_SCALE
    out[:, n_phi:2 * n_phi, 1] = lp[2] / PATH_SCALE
    out[:, 2 * n_phi, :3] = te.T
    out[:, 2 * n_phi + 1, 0] = tl[1] / PATH_SCALE
    out[:, 2 * n_phi + 1, 1] = tl[2] / PATH_SCALE
    out[..., 3] = 1.0
    return out


def quantise(values: np.ndarray) -> np.ndarray:
    return np.clip(np.rint(values * 65535.0), 0, 65535).astype(np.uint16)


#: The shipped file's ``Software`` tag: the generator's name when the file was made, before the
#: models had a folder each. The tag is part of the file's bytes, which every build copies, so it
#: changes only with an output re-record (tests/output_hashes.py).
SOFTWARE_TAG = "python -m customlit.lighting.hair_table"


def table_png(n_phi: int = TABLE_PHI, n_sin: int = TABLE_SIN) -> bytes:
    values = table_values(n_phi, n_sin)
    if values[..., :3].max() > 1.0:
        raise ValueError("hair table value above 1: raise PATH_SCALE or scale the energies")
    pixels = quantise(values)[::-1]  # the file's top row is |sin(theta_o)| = 1
    return encode_png16(np.ascontiguousarray(pixels), {
        "Description": "customlit hair (Chiang, h-averaged, beta_n 0.3): RGB E_R E_TT E_TRT | RG paths/8 "
                       "| int E dphi | mean paths/8; x = sin(phi / 2), y = |sin(theta_o)|",
        "Software": SOFTWARE_TAG})


def file_name(n_phi: int = TABLE_PHI, n_sin: int = TABLE_SIN) -> str:
    return f"HairChiang_{2 * n_phi + 2}x{n_sin}.png"


def shipped_path(n_phi: int = TABLE_PHI, n_sin: int = TABLE_SIN) -> str:
    return textures.shipped_path(__file__, file_name(n_phi, n_sin))


@functools.lru_cache(maxsize=4)
def _png(n_phi: int, n_sin: int) -> bytes:
    return textures.shipped_or_generated(shipped_path(n_phi, n_sin), lambda: table_png(n_phi, n_sin))


def make_texture(options: dict) -> TextureData:
    """``ModelTexture.make`` for ``_HairChiang``: one table for every option set."""
    return TextureData(file_name(), _png(TABLE_PHI, TABLE_SIN), 2 * TABLE_PHI + 2, TABLE_SIN)


def shipped_texels() -> np.ndarray:
    """The shipped table's texels as the shader samples them (decoded, row 0 at |sin(theta_o)|
    = 0): what ``reference.hair_tabulated`` is given, since the reference, below the models,
    cannot read the models' data itself."""
    return textures.texels(make_texture({}))


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--phi", type=int, default=TABLE_PHI)
    ap.add_argument("--sin", type=int, default=TABLE_SIN)
    ap.add_argument("--out", default=None)
    args = ap.parse_args(argv)
    textures.write_table(args.out or shipped_path(args.phi, args.sin), table_png(args.phi, args.sin))


if __name__ == "__main__":
    main()
