"""The toon model of ``graphs/toon.yaml`` in float64 numpy, written from its formulas (the
README's *Custom lighting* section and the graph's comments), not generated from its bodies.

Per light (URP units, like every model here: radiance for the light's colour, no 1/pi)::

    shadow   = lerp(1, shadowAttenuation, saturate(4 N.L))        # faded in over N.L in [0, 1/4]
    x        = saturate(N.L / 2 + 1/2) * shadow
    ramp     = bilinear(ramp texels, u = lerp(1/(2W), 1 - 1/(2W), x))     # texel centres, clamped
    spec     = saturate(N.H)^glossiness * saturate(N.L) * shadow,  H = (L + V) / |L + V|
    banded   = (floor(spec * bands) + smoothstep(0.45, 0.55, frac(spec * bands))) / bands
    rim      = (1 - saturate(N.V))^rim_power * saturate(N.L / 2 + 1/2) * shadow
    radiance = (base * ramp + specular_color * banded + rim_color * rim) * light_color * attenuation

Indirect: ``base * E(N) * occlusion`` with ``E`` URP's ``SampleSH`` (``reference.sh.sample_sh``).

The ramp's texels come from its PNG, decoded from 8-bit sRGB with the IEC 61966-2-1 curve (what a
Unity sRGB import and the preview's loader do), every row alike; ``banded`` is continuous (each
step is a smoothstep), so float32 and float64 agree to rounding everywhere.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from customlit.reference.sh import sample_sh
from customlit.reference.vec import FloatArray, as_f64, dot, safe_normalize, saturate, scalar_column, vec3


def srgb_decode(v8: ArrayLike) -> FloatArray:
    """8-bit sRGB codes -> linear values in [0, 1]."""
    c = as_f64(v8) / 255.0
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def load_ramp(path: str) -> FloatArray:
    """(W, 3) linear RGB of a ramp PNG's first row (the toon ramp's rows are all the same)."""
    from PIL import Image

    with Image.open(path) as im:
        rgb = np.asarray(im.convert("RGB"))
    return srgb_decode(rgb[0])


def sample_ramp(ramp: FloatArray, x: ArrayLike) -> FloatArray:
    """Bilinear lookup of ``ramp`` (W, 3) at ``u = lerp(0.5/W, 1 - 0.5/W, x)``: texel ``i``'s centre
    is ``(i + 0.5) / W``, so ``x`` in [0, 1] runs exactly from the first centre to the last."""
    w = ramp.shape[0]
    half = 0.5 / w
    u = half + saturate(x) * (1.0 - 2.0 * half)
    t = u * w - 0.5
    i0 = np.clip(np.floor(t).astype(np.int64), 0, w - 1)
    i1 = np.clip(i0 + 1, 0, w - 1)
    f = (t - i0)[..., None]
    return ramp[i0] * (1.0 - f) + ramp[i1] * f


def smoothstep(e0: float, e1: float, x: ArrayLike) -> FloatArray:
    t = np.clip((as_f64(x) - e0) / (e1 - e0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def toon_direct(N: ArrayLike, V: ArrayLike, L: ArrayLike, light_color: ArrayLike, attenuation: ArrayLike,
                base_color: ArrayLike, ramp: FloatArray, *, specular_color: ArrayLike = 1.0,
                glossiness: ArrayLike = 48.0, bands: ArrayLike = 2.0, rim_color: ArrayLike = 0.0,
                rim_power: ArrayLike = 4.0, shadow: ArrayLike = 1.0) -> FloatArray:
    """Radiance of one light, (n, 3)."""
    N, V, L = as_f64(N), as_f64(V), as_f64(L)
    n = N.shape[0]
    nol = dot(N, L)
    sh = 1.0 + (np.broadcast_to(as_f64(shadow), (n,)) - 1.0) * saturate(4.0 * nol)
    half_lambert = saturate(nol * 0.5 + 0.5)
    ramp_rgb = sample_ramp(ramp, half_lambert * sh)
    H = safe_normalize(L + V)
    spec = saturate(dot(N, H)) ** np.broadcast_to(as_f64(glossiness), (n,)) * saturate(nol) * sh
    b = np.broadcast_to(as_f64(bands), (n,))
    steps = spec * b
    banded = (np.floor(steps) + smoothstep(0.45, 0.55, steps - np.floor(steps))) / b
    rim = (1.0 - saturate(dot(N, V))) ** np.broadcast_to(as_f64(rim_power), (n,)) * half_lambert * sh
    color = (vec3(base_color, n) * ramp_rgb + vec3(specular_color, n) * banded[:, None]
             + vec3(rim_color, n) * rim[:, None])
    return color * vec3(light_color, n) * scalar_column(attenuation)


def toon_indirect(N: ArrayLike, base_color: ArrayLike, occlusion: ArrayLike, sh) -> FloatArray:
    """SH ambient times the base colour and the occlusion, (n, 3)."""
    N = as_f64(N)
    return vec3(base_color, N.shape[0]) * sample_sh(N, sh) * scalar_column(occlusion)
