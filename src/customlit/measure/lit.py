"""Lit's accuracy instrument: the shader's direct light (through the probe) against URP's own
math in float64 (:mod:`customlit.reference.lit`). At ``precision: float`` this is float32 round-off;
at ``precision: half`` it is what half costs."""

from __future__ import annotations

import numpy as np

from customlit.measure.accuracy import Accuracy, rel_l2
from customlit.measure.kernel import timing_samples
from customlit.measure.variants import model_graph
from customlit.reference.lit import lit_direct
from customlit.render.probe import probe

#: Samples of the accuracy grid (random directions; the light always above the surface).
SAMPLES, QUICK_SAMPLES = 1 << 16, 1 << 12


def accuracy(options: dict, quick: bool = False) -> Accuracy:
    s = timing_samples(QUICK_SAMPLES if quick else SAMPLES, seed=5)
    s["L"] = np.where((np.sum(s["L"] * s["N"], axis=1) < 0.0)[:, None], -s["L"], s["L"]).astype(np.float32)
    s["Metallic"] = np.linspace(0.0, 1.0, len(s["N"]), dtype=np.float32)
    precision = options.get("precision", "float")
    got = probe(model_graph("lit", options), s, precision=precision)
    want = lit_direct(s["N"], s["V"], s["L"], s["light_color"], s["attenuation"], s["BaseColor"], s["Metallic"],
                      s["Smoothness"])
    return Accuracy(rel_l2(got, want), "relative L2 error", "URP Lit in float64 (reference.lit)")
