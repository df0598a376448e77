"""The tone map on one BLAS thread (render/blas.py, what to_png does) is bit for bit the tone
map on BLAS's default threads: only the time may change."""

from __future__ import annotations

import numpy as np
import pytest

from customlit.render.blas import one_blas_thread
from customlit.render.tonemap import apply_tonemap


@pytest.mark.parametrize("tonemap", ["aces", "neutral"])
def test_one_blas_thread_gives_the_same_bytes(tonemap):
    rng = np.random.default_rng(7)
    hdr = rng.lognormal(mean=-1.0, sigma=1.5, size=(256, 256, 3))
    threaded = apply_tonemap(hdr, tonemap, 1.3)
    with one_blas_thread():
        single = apply_tonemap(hdr, tonemap, 1.3)
    assert single.dtype == np.uint8 and np.array_equal(single, threaded)
