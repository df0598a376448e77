"""Small float64 vector helpers shared by the numpy references.

Every helper works on arrays whose *last* axis is the vector axis (``(..., 3)``) and broadcasts the
rest, so the references can be written once for ``n`` samples.  Nothing here depends on a shading
model; the URP-specific ``safe_normalize`` mirrors core ``Common.hlsl``'s ``SafeNormalize``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]

#: ``FLT_MIN`` (smallest normal float32), the floor ``SafeNormalize`` puts under ``dot(v, v)``
#: in Unity core ``ShaderLibrary/Common.hlsl`` (``max(FLT_MIN, dot(inVec, inVec))``).
FLT_MIN = 1.175494351e-38
#: ``HALF_MIN`` (smallest normal float16), used by URP as a floor for ``roughness2`` and distances.
HALF_MIN = 6.103515625e-5
#: ``HALF_MIN_SQRT``, URP's floor for ``roughness``.
HALF_MIN_SQRT = 0.0078125


def as_f64(x: ArrayLike) -> FloatArray:
    """Return ``x`` as a float64 array (no copy when it already is one)."""
    return np.asarray(x, dtype=np.float64)


def vec3(x: ArrayLike, n: int | None = None) -> FloatArray:
    """Return ``x`` as float64 ``(n, 3)`` (a single ``(3,)`` vector or a scalar is broadcast)."""
    a = as_f64(x)
    if a.ndim == 0:
        a = np.full(3, float(a))
    if n is None:
        return a if a.ndim > 1 else a[None, :]
    return np.broadcast_to(a, (n, 3)).astype(np.float64, copy=True)


def scalar_column(x: ArrayLike) -> FloatArray:
    """Return a per-sample scalar (``()`` or ``(n,)``) as ``(n, 1)``/``(1, 1)`` for broadcasting
    against ``(n, 3)`` colours."""
    a = as_f64(x)
    if a.ndim == 0:
        return a.reshape(1, 1)
    if a.ndim == 1:
        return a[:, None]
    return a


def dot(a: ArrayLike, b: ArrayLike, keepdims: bool = False) -> FloatArray:
    """Dot product along the last axis."""
    return np.sum(as_f64(a) * as_f64(b), axis=-1, keepdims=keepdims)


def length(v: ArrayLike, keepdims: bool = False) -> FloatArray:
    """Euclidean length along the last axis."""
    return np.sqrt(dot(v, v, keepdims=keepdims))


def normalize(v: ArrayLike, eps: float = 0.0) -> FloatArray:
    """``v / |v|`` along the last axis; with ``eps > 0`` the squared length is floored at ``eps``
    (a zero vector then stays zero instead of becoming NaN)."""
    a = as_f64(v)
    d2 = dot(a, a, keepdims=True)
    if eps > 0.0:
        d2 = np.maximum(d2, eps)
    with np.errstate(divide="ignore", invalid="ignore"):
        return a / np.sqrt(d2)


def safe_normalize(v: ArrayLike) -> FloatArray:
    """Unity core ``SafeNormalize``: ``v * rsqrt(max(FLT_MIN, dot(v, v)))``.  A zero vector maps to
    zero (not NaN)."""
    return normalize(v, eps=FLT_MIN)


def safe_sqrt(x: ArrayLike) -> FloatArray:
    """``sqrt(max(x, 0))``."""
    return np.sqrt(np.maximum(as_f64(x), 0.0))


def saturate(x: ArrayLike) -> FloatArray:
    """Clamp to ``[0, 1]`` (HLSL ``saturate``).  NaN maps to 0, as HLSL's ``saturate`` does."""
    a = as_f64(x)
    return np.where(a > 0.0, np.minimum(a, 1.0), 0.0)


def lerp(a: ArrayLike, b: ArrayLike, t: ArrayLike) -> FloatArray:
    """HLSL ``lerp(a, b, t) = a + t (b - a)``."""
    a64 = as_f64(a)
    return a64 + as_f64(t) * (as_f64(b) - a64)


def reflect(i: ArrayLike, n: ArrayLike) -> FloatArray:
    """HLSL ``reflect(i, n) = i - 2 dot(n, i) n`` (``i`` points *toward* the surface)."""
    i64 = as_f64(i)
    n64 = as_f64(n)
    return i64 - 2.0 * dot(n64, i64, keepdims=True) * n64


def nan_safe_nonneg(x: ArrayLike) -> FloatArray:
    """``max(x, 0)`` that also maps NaN to 0 (numpy's ``maximum`` propagates NaN, like GLSL)."""
    a = as_f64(x)
    return np.where(a > 0.0, a, 0.0)
