"""Tone mapping only the pixels a ``watch`` save changed.

URP's ACES (render/tonemap.py) is some sixty float64 passes over every pixel: at 512² about a
quarter of a second on llvmpipe's machine, as much as drawing the frame once a save relinks
nothing (render/lifted_constants.py). A save of the material changes the pixels its surface
covers; the sky, and the ground beside an unchanged shadow, come out of the GPU bit for bit
as before. Each output pixel is a function of that pixel's HDR value alone (the 3x3 colour
products are row by row), so the pixels whose HDR value is bit-identical to the last frame's
keep their last 8-bit value, and only the others are tone mapped: the same bytes as tone
mapping the whole frame (tests/test_watch_latency.py compares them).
"""

from __future__ import annotations

import numpy as np

from customlit.render.blas import one_blas_thread
from customlit.render.tonemap import apply_tonemap


class ChangedPixelToneMap:
    """``apply_tonemap`` for a sequence of frames, recomputing the pixels that changed."""

    def __init__(self) -> None:
        self._hdr: np.ndarray | None = None
        self._rgb8: np.ndarray | None = None
        self._settings: tuple[str, float] | None = None
        #: Pixels tone mapped by the last call (the tests' witness that the rest were kept).
        self.mapped = 0

    def rgb8(self, hdr: np.ndarray, tonemap: str = "aces", exposure: float = 1.0) -> np.ndarray:
        """8-bit sRGB ``(h, w, 3)`` of ``hdr`` (``apply_tonemap``'s bytes)."""
        hdr = np.asarray(hdr)
        settings = (tonemap, float(exposure))
        prev = self._hdr
        with one_blas_thread():  # as to_png: same bytes without OpenBLAS's thread contention
            if prev is None or prev.shape != hdr.shape or prev.dtype != hdr.dtype or settings != self._settings:
                out = apply_tonemap(hdr, tonemap, exposure)
                self.mapped = out.shape[0] * out.shape[1]
            else:
                changed = np.any(hdr != prev, axis=2)  # a NaN differs from itself: always mapped again
                out = self._rgb8.copy()
                self.mapped = int(changed.sum())
                if self.mapped:
                    out[changed] = apply_tonemap(hdr[changed][:, None, :], tonemap, exposure)[:, 0]
        self._hdr, self._rgb8, self._settings = hdr.copy(), out, settings
        return out
