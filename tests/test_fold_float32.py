"""Constant folding computes in float32 without numpy (a build no longer imports it): each
operation, on float32 inputs, must give exactly the float32 numpy gives, bit for bit."""

from __future__ import annotations

import math
import struct

import numpy as np
import pytest

from customlit.ir.passes import _BIN, _EXACT, f32

RNG = np.random.default_rng(10)
SPECIAL = np.array([0.0, -0.0, 1.0, -1.0, 0.5, 2.0, 3.0, 1e-45, -1e-45, 1e-38, 3.4e38, -3.4e38, 1e20, 7.0, 0.1],
                   dtype=np.float32)


def _samples(n: int = 400) -> np.ndarray:
    wide = (RNG.standard_normal(n) * 10.0 ** RNG.integers(-8, 9, n)).astype(np.float32)
    return np.concatenate([SPECIAL, wide, RNG.uniform(-2, 2, n).astype(np.float32)])


def _bits(x: float) -> bytes:
    return struct.pack("<f", x) if not math.isnan(x) else b"nan"


NUMPY_EXACT = {
    "saturate": lambda x: np.clip(x, 0, 1), "abs": np.abs, "sqrt": np.sqrt, "floor": np.floor, "ceil": np.ceil,
    "frac": lambda x: x - np.floor(x), "rsqrt": lambda x: 1 / np.sqrt(x), "rcp": lambda x: 1 / x,
    "min": np.minimum, "max": np.maximum, "step": lambda a, x: (x >= a).astype(np.float32),
    "clamp": lambda x, a, b: np.minimum(np.maximum(x, a), b), "lerp": lambda a, b, t: a + (b - a) * t,
    "smoothstep": lambda a, b, x: (lambda t: t * t * (3 - 2 * t))(np.clip((x - a) / (b - a), 0, 1)),
}
NUMPY_BIN = {"+": np.add, "-": np.subtract, "*": np.multiply, "/": np.divide}
ARITY = {"min": 2, "max": 2, "step": 2, "clamp": 3, "lerp": 3, "smoothstep": 3}


def _compare(ours, theirs, args) -> None:
    with np.errstate(all="ignore"):
        want = np.asarray(theirs(*args), dtype=np.float32)
    got = [ours(*(float(a[i]) for a in args)) for i in range(len(args[0]))]
    bad = [(tuple(float(a[i]) for a in args), g, float(w)) for i, (g, w) in enumerate(zip(got, want, strict=True))
           if _bits(f32(g)) != _bits(float(w))]
    assert not bad, bad[:5]


@pytest.mark.parametrize("name", sorted(NUMPY_EXACT))
def test_each_folded_intrinsic_is_numpys_float32(name):
    n = ARITY.get(name, 1)
    x = _samples()
    args = [x] + [np.roll(_samples(), k + 1) for k in range(n - 1)]
    if name == "clamp":  # clamp(x, lo, hi) with lo <= hi, as graphs write it
        lo, hi = np.minimum(args[1], args[2]), np.maximum(args[1], args[2])
        args = [x, lo, hi]
    _compare(_EXACT[name], NUMPY_EXACT[name], args)


@pytest.mark.parametrize("op", sorted(NUMPY_BIN))
def test_each_folded_operator_is_numpys_float32(op):
    a = _samples()
    _compare(_BIN[op], NUMPY_BIN[op], [a, np.roll(a, 7)])
    _compare(_BIN[op], NUMPY_BIN[op], [a, a])


def test_float32_rounding_overflows_to_infinity():
    assert f32(1e39) == math.inf and f32(-1e39) == -math.inf
    assert f32(0.1) == float(np.float32(0.1))
