"""``check --execute --precision half``: each checked forward variant rendered by the GLSL
programs in float and with half emulated (emit/glsl_half.py), and the half image measured
against the float one.

A half run has no tolerance to agree within: binary16 keeps 11 significant bits, so a
difference of a few 1e-3 is what a mobile GPU shows. What it must not show is a pixel that is
finite in float and NaN or Inf in half, the failure that turns a face black or a highlight
white on a phone; a variant with one fails the check. The float reference is the GLSL
programs' render, which plain ``check --execute`` shows to agree with the shipped HLSL.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from customlit.errors import CustomLitError
from customlit.render.execute import checked_forward_variants, render_forward_variant, require_scene
from customlit.render.hlsl_exec import FLOOR
from customlit.render.preview import Renderer
from customlit.render.scene_yaml import load_scene


@dataclass(frozen=True)
class HalfExecution:
    """One forward variant rendered in float and in half."""

    keywords: frozenset[str]
    max_rel: float  # the largest relative difference of a finite half pixel channel
    p999_rel: float  # its 99.9th percentile over the image's channels
    nonfinite_pixels: int  # pixels finite in float with a NaN or Inf channel in half
    pixels: int
    error: str | None = None  # why a program did not run

    @property
    def verdict(self) -> str:
        if self.error is not None:
            return f"FAILED ({self.error})"
        return "finite" if self.nonfinite_pixels == 0 else "NON-FINITE"


def compare_half(single: np.ndarray, half: np.ndarray) -> tuple[float, float, int]:
    """(largest and p99.9 relative difference where both are finite, pixels that only half
    turns non-finite) of two HDR images."""
    finite = np.isfinite(single) & np.isfinite(half)
    scale = np.maximum(np.maximum(np.abs(single), np.abs(half)), FLOOR)
    with np.errstate(invalid="ignore"):  # inf - inf where both are infinite: left out by finite
        rel = np.where(finite, np.abs(single - half) / scale, 0.0)
    broken = (np.isfinite(single).all(axis=-1) & ~np.isfinite(half).all(axis=-1)).sum()
    return float(rel.max()), float(np.quantile(rel, 0.999)), int(broken)


def execute_half_variants(cg, scene_path: str, mode: str, size: tuple[int, int] = (64, 64)) -> list[HalfExecution]:
    """Render every checked ForwardLit variant of ``cg`` under the scene in float and in half."""
    scene = load_scene(scene_path)
    variants, own = checked_forward_variants(cg, scene, mode)
    single, half = Renderer(scene, size, "glsl"), Renderer(scene, size, "glsl")
    half.precision = "half"
    pixels = size[0] * size[1]
    out = []
    for kws in variants:
        try:
            frames = render_forward_variant([single, half], cg, kws, own)
        except CustomLitError as exc:
            out.append(HalfExecution(frozenset(kws), float("inf"), float("inf"), pixels, pixels, exc.message))
            continue
        out.append(HalfExecution(frozenset(kws), *compare_half(*frames), pixels))
    return out


def half_report(compiled, scene: str, mode: str, size: tuple[int, int]) -> int:
    """One line per forward variant with half's error against float; how many variants half
    makes non-finite (or could not run)."""
    require_scene(scene)
    failed = 0
    for cg in compiled:
        t0 = time.perf_counter()
        results = execute_half_variants(cg, scene, mode, size)
        for e in results:
            kws = " ".join(sorted(e.keywords)) or "default"
            print(f"{cg.graph.path}: execute ForwardLit [{kws}] in half: max relative difference to float "
                  f"{e.max_rel:.3g}, p99.9 {e.p999_rel:.3g}, {e.nonfinite_pixels}/{e.pixels} pixels NaN or Inf "
                  f"only in half: {e.verdict}")
            failed += e.verdict != "finite"
        print(f"{cg.graph.path}: {len(results)} forward variants executed in half under {scene} "
              f"in {time.perf_counter() - t0:.1f} s")
    return failed
