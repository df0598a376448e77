"""The skin model's pre-integrated scattering table (Penner 2011), generated with numpy.

``D(θ, r)`` is the diffuse light a point on a ring (a great circle of a sphere of radius ``r``)
receives when every point of the ring scatters Lambert light to it through the skin's
diffusion profile ``R(d)``, ``d`` the chord length between the two points::

    D(θ, r) = ∫ saturate(cos(θ + x)) R(2r sin(|x|/2)) dx / ∫ R(2r sin(|x|/2)) dx,   x ∈ [-π, π]

``R`` is d'Eon & Luebke's sum of six Gaussians (GPU Gems 3 ch. 14) with the **1D**
normalisation ``1/sqrt(2π v)``: along the ring the kernel is the 2D profile's marginal across
the other axis, so each Gaussian keeps its weight (docs/skin.md, "The pre-integration table").

Texture layout (what the shader and the generator share):

* x: ``u = N·L·0.5 + 0.5``, ``θ = acos(2u - 1)``; texel centres hold ``u = i/(W-1)``, so
  the first and last columns are N·L = -1 and 1 exactly and nothing is clamped (a texel-centred
  ``(i+0.5)/W`` layout clamps the last half texel, an error of 1/W at N·L = 1), and an odd
  width puts a column on N·L = 0, Lambert's kink;
* y: curvature ``v ∈ [0, 1]`` with ``1/r = v`` mm⁻¹ (``v = 1``: r = 1 mm; ``v = 0``: flat,
  plain Lambert), row centres at ``v = j/(H-1)``: the bottom row is exactly flat, the top row
  exactly r = 1 mm.

The shader samples at ``x (1 - 1/size) + 0.5/size`` per axis (``_SkinLUT_TexelSize``). The
PNG's top row is the highest curvature, so Unity's texture v = 0 is the flat row.

The integral is split per Gaussian and, since ``cos(θ + x) = cos θ cos x - sin θ sin x``, into
two θ-independent cumulative integrals of ``cos x · g(x)`` and ``sin x · g(x)`` evaluated at the
ends of the lit arc of each column: one Gauss-Legendre rule per interval between breakpoints
(the arc ends, 0, ±π and points a fixed number of standard deviations out, so every interval is
smooth and narrow against the Gaussian). The independent ground truth is
``customlit.reference.skin``, which integrates each point directly.
"""

from __future__ import annotations

import functools
import os
import time

import numpy as np

from customlit.defs.models import TextureData
from customlit.errors import CustomLitError, SourcePos
from customlit.models.png16 import encode_png16
from customlit.models.skin.lut_args import DEFAULT_SIZE, add_arguments  # noqa: F401 (the command's home)
from customlit.reference.skin import yeung_fit

#: d'Eon & Luebke's profile: variances in mm², and the R, G, B weight of each Gaussian.
PROFILE_VARIANCES = np.array([0.0064, 0.0484, 0.187, 0.567, 1.99, 7.41])
PROFILE_WEIGHTS = np.array([
    [0.233, 0.455, 0.649],
    [0.100, 0.336, 0.344],
    [0.118, 0.198, 0.000],
    [0.113, 0.007, 0.007],
    [0.358, 0.004, 0.000],
    [0.078, 0.000, 0.000],
])
#: Curvature v -> inverse radius: 1/r = v * INV_RADIUS_PER_V mm⁻¹ (v = 1 is a 1 mm sphere).
INV_RADIUS_PER_V = 1.0

#: Breakpoints in standard deviations out from the centre: each interval between them spans at
#: most 2 σ, where an 8-point Gauss-Legendre rule is exact to ~1e-12 on a Gaussian.
_SIGMA_STEPS = np.array([0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0, 14.0])
_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(4)
#: Extra breakpoints every π/32 around the ring, so no interval is wider than that whatever the
#: table's width (a few columns leave long intervals between their arc ends otherwise).
_RING_STEPS = np.linspace(-np.pi, np.pi, 65)[1:-1]


def inverse_radius(v) -> np.ndarray:
    """1/r in mm⁻¹ for curvature v (the mapping the README documents and the PNG records)."""
    return np.asarray(v, dtype=np.float64) * INV_RADIUS_PER_V


def column_u(width: int) -> np.ndarray:
    """u of each column, left (N·L = -1) to right (N·L = 1); an odd width has one at N·L = 0."""
    return np.arange(width) / (width - 1)


def row_v(height: int) -> np.ndarray:
    """Curvature of each row, bottom (v = 0, flat) to top (v = 1)."""
    return np.arange(height) / (height - 1)


def _ring_integrals(theta: np.ndarray, inv_r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(A, B) of shape (rows, 6, columns) and (rows, 6): A = ∫ saturate(cos(θ+x)) g_i dx and
    B = ∫ g_i dx over the ring, for every row's radius (inv_r > 0) and Gaussian i."""
    rows, cols = inv_r.size, theta.size
    r = 1.0 / inv_r[:, None]  # (rows, 1)
    sigma = np.sqrt(PROFILE_VARIANCES)
    # Ends of the lit arc of each column: x in (a, b) and (c, π] (the latter empty for θ <= π/2).
    a = np.maximum(-np.pi, -0.5 * np.pi - theta)
    b = 0.5 * np.pi - theta
    c = np.minimum(np.pi, 1.5 * np.pi - theta)
    ends = np.concatenate([a, b, c, [-np.pi, 0.0, np.pi], _RING_STEPS])
    # Points k σ_i out along the chord for every Gaussian, as angles: x = 2 asin(k σ_i / 2r).
    ks = (_SIGMA_STEPS[None, :] * sigma[:, None]).ravel()[None, :]
    scaled = 2.0 * np.arcsin(np.minimum(1.0, ks / (2.0 * r)))
    pts = np.concatenate([np.broadcast_to(ends, (rows, ends.size)), scaled, -scaled], axis=1)
    order = np.argsort(pts, axis=1, kind="stable")
    srt = np.take_along_axis(pts, order, axis=1)
    half = 0.5 * (srt[:, 1:] - srt[:, :-1])
    x = (srt[:, :-1] + half)[..., None] + half[..., None] * _GL_NODES  # (rows, P-1, nodes)
    cos_x, sin_x = np.cos(x), np.sin(x)
    w = half[..., None] * _GL_WEIGHTS
    # Chord² = (2r sin(|x|/2))² = 2r²(1 - cos x): the Gaussian without another sine.
    var = PROFILE_VARIANCES[None, :, None, None]
    g = np.exp((r[:, :, None, None] ** 2 / var) * (cos_x - 1.0)[:, None]) * (w[:, None] / np.sqrt(2.0 * np.pi * var))
    parts = np.stack([(g * cos_x[:, None]).sum(-1), (g * sin_x[:, None]).sum(-1), g.sum(-1)], axis=-1)
    cum = np.concatenate([np.zeros((rows, 6, 1, 3)), np.cumsum(parts, axis=2)], axis=2)
    # Cumulative integral from -π at each original point (invert the sort).
    where = np.argsort(order, axis=1)[:, None, :, None]
    at = np.take_along_axis(cum, np.broadcast_to(where, (rows, 6, where.shape[2], 1)), axis=2)  # (rows, 6, P, 3)
    ca, cb, cc = at[:, :, :cols], at[:, :, cols:2 * cols], at[:, :, 2 * cols:3 * cols]
    full = at[:, :, 3 * cols + 2] - at[:, :, 3 * cols]  # ∫ over [-π, π]
    arc = (cb - ca) + (at[:, :, 3 * cols + 2, None, :] - cc)  # (a, b) plus (c, π]
    cos_t, sin_t = np.cos(theta), np.sin(theta)
    A = cos_t * arc[..., 0] - sin_t * arc[..., 1]
    return np.maximum(A, 0.0), full[..., 2]


def preintegrate(u: np.ndarray, v: np.ndarray, chunk: int = 16) -> np.ndarray:
    """D for every (v row, u column): float64 (len(v), len(u), 3) in [0, 1]."""
    u = np.asarray(u, dtype=np.float64)
    v = np.asarray(v, dtype=np.float64)
    theta = np.arccos(np.clip(2.0 * u - 1.0, -1.0, 1.0))
    out = np.empty((v.size, u.size, 3))
    inv_r = inverse_radius(v)
    flat = inv_r <= 0.0
    out[flat] = np.clip(np.cos(theta), 0.0, 1.0)[:, None]  # v = 0: the kernel is a delta
    idx = np.nonzero(~flat)[0]
    for s in range(0, idx.size, chunk):
        rows = idx[s:s + chunk]
        A, B = _ring_integrals(theta, inv_r[rows])
        num = np.einsum("rig,ic->rgc", A, PROFILE_WEIGHTS)
        den = np.einsum("ri,ic->rc", B, PROFILE_WEIGHTS)
        out[rows] = num / den[:, None, :]
    return np.clip(out, 0.0, 1.0)


def lut_values(width: int, height: int) -> np.ndarray:
    """The table at texel centres, float64 (height, width, 3), row 0 = v of 0 (flat)."""
    return preintegrate(column_u(width), row_v(height))


def quantize(values: np.ndarray) -> np.ndarray:
    return np.round(np.clip(values, 0.0, 1.0) * 65535.0).astype(np.uint16)


def png_text(width: int, height: int) -> dict[str, str]:
    return {
        "Software": "customlit lut skin",
        "Description": (f"Pre-integrated skin scattering LUT {width}x{height}, linear 16-bit RGB. "
                        "texel centres at u = N.L*0.5+0.5 = i/(W-1) and curvature v = j/(H-1), top row v = 1; "
                        "sample at u*(1-1/W)+0.5/W, v*(1-1/H)+0.5/H."),
        "Curvature": f"1/r = {INV_RADIUS_PER_V:g} * v per mm (v = 1: r = 1 mm; v = 0: flat)",
        "Profile": "d'Eon & Luebke 2007 six Gaussians, 1D-normalised along the ring",
    }


def lut_file_name(width: int, height: int) -> str:
    return f"SkinLUT_{width}x{height}.png"


@functools.lru_cache(maxsize=8)
def lut_png(width: int, height: int) -> bytes:
    """The PNG bytes (linear 16-bit RGB, top row v = 1): deterministic."""
    table = quantize(lut_values(width, height))[::-1]
    return encode_png16(table, png_text(width, height))


def parse_size(value: str) -> tuple[int, int]:
    """``"256"`` (square) or ``"256x32"`` -> (width, height)."""
    w, _, h = str(value).lower().partition("x")
    return int(w), int(h or w)


def make_texture(options: dict) -> TextureData:
    """``ModelTexture.make`` of the skin model: the LUT for ``lut: <size>``."""
    width, height = parse_size(options["lut"])
    return TextureData(lut_file_name(width, height), lut_png(width, height), width, height)


def lut_command(args) -> int:
    """``customlit lut skin [--size W H] [--fit] --out FILE.png``."""
    w, h = args.size
    if not (2 <= w <= 4096 and 2 <= h <= 4096):
        raise CustomLitError(f"--size {w} {h} is out of range", SourcePos("<command line>", 1, 1),
                             "use two sizes between 2 and 4096")
    t0 = time.perf_counter()
    if args.fit:
        u, v = np.meshgrid(column_u(w), row_v(h))
        table = yeung_fit(2.0 * u - 1.0, v).reshape(h, w, 3)
        text = png_text(w, h) | {"Software": "customlit lut skin --fit",
                                 "Profile": "Simon Yeung's analytic fit of the pre-integrated table"}
        data = encode_png16(quantize(table)[::-1], text)
    else:
        data = lut_png(w, h)
    tmp = args.out + ".tmp"
    os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
    with open(tmp, "wb") as f:
        f.write(data)
    os.replace(tmp, args.out)
    print(f"wrote {args.out}: {w}x{h} skin LUT{' (fit)' if args.fit else ''} in {time.perf_counter() - t0:.2f} s")
    return 0
