"""Cloth accuracy instruments: every option set against its float64 ground truth.

Ground truth, per target (there is no one "true" cloth: the options model different physics):

* the single-scattering sheens (``sheen: charlie`` with either visibility) against the Charlie
  distribution with the Estevez-Kulla visibility, evaluated in float64 (``reference.cloth``),
  and its exact directional albedo (quadrature) for the environment term;
* ``sheen: zeltner`` against its own model, the multiple-scattering fibre layer as Zeltner, Burley and
  Chiang fitted it, in float64 (``reference.cloth.zeltner_*``, which tests/test_cloth_zeltner.py holds
  equal to MaterialX's GLSL).

:func:`direct_error` is the relative L2 of the sheen lobe the GPU computes (the probe with BaseColor 0,
SheenColor 1, so only the specular lobe is left) against the target over a (theta_V, theta_L, phi,
smoothness) grid. The project's chart and table (docs/cloth.md) are drawn by the repository's
bench/cloth.py.
"""

from __future__ import annotations

import itertools
import statistics

import numpy as np

from customlit.compile.pipeline import CompiledGraph
from customlit.measure import kernel
from customlit.measure.accuracy import Accuracy
from customlit.measure.variants import model_graph
from customlit.reference import cloth as rc
from customlit.render.probe import probe

SMOOTHNESS = (0.2, 0.5, 0.8, 0.95)
OPTION_SETS = [dict(visibility=v, diffuse=d, env=e)
               for v, d, e in itertools.product(rc.VISIBILITIES, rc.DIFFUSES, ("table", "fit"))]
# visibility and env do not apply to the Zeltner sheen (its albedo is a closed-form fit).
OPTION_SETS += [dict(sheen="zeltner", diffuse=d) for d in rc.DIFFUSES]
#: Smoothness values of the albedo chart.
ALBEDO_SMOOTHNESS = (0.0, 0.5, 0.8, 0.95, 1.0)

def cloth_variant(options: dict) -> CompiledGraph:
    return model_graph("cloth", options)


def is_zeltner(options: dict) -> bool:
    return options.get("sheen") == "zeltner"


def label(options: dict) -> str:
    if is_zeltner(options):
        return f"zeltner, {options['diffuse']}"
    return ", ".join(options[k] for k in ("visibility", "diffuse", "env"))


def direct_samples(n_theta: int = 24, n_phi: int = 16) -> dict[str, np.ndarray]:
    tv = np.radians(np.linspace(2.0, 88.0, n_theta))
    tl = np.radians(np.linspace(2.0, 88.0, n_theta))
    ph = np.linspace(0.0, np.pi, n_phi)
    TV, TL, PH, S = np.meshgrid(tv, tl, ph, np.array(SMOOTHNESS), indexing="ij")
    TV, TL, PH, S = (a.ravel() for a in (TV, TL, PH, S))
    n = TV.size
    V = np.stack([np.sin(TV), np.zeros(n), np.cos(TV)], axis=-1)
    L = np.stack([np.sin(TL) * np.cos(PH), np.sin(TL) * np.sin(PH), np.cos(TL)], axis=-1)
    return {k: np.ascontiguousarray(v, dtype=np.float32) for k, v in {
        "N": np.tile([0.0, 0.0, 1.0], (n, 1)), "V": V, "L": L, "light_color": np.ones((n, 3)),
        "BaseColor": np.zeros((n, 3)), "SheenColor": np.ones((n, 3)), "Smoothness": S}.items()}


def ground_truth_direct(s: dict) -> np.ndarray:
    """pi D_Charlie G_EK / (4 NoV) NoL-cancelled, float64 (URP units, white sheen)."""
    return rc.cloth_direct(s["N"], s["V"], s["L"], s["light_color"], 1.0, s["BaseColor"], s["Smoothness"],
                           s["SheenColor"], visibility="charlie", diffuse="lambert")


def zeltner_direct_truth(s: dict) -> np.ndarray:
    """pi E D(L) of the Zeltner sheen in float64 (URP units, white sheen, no diffuse)."""
    return rc.zeltner_direct(s["N"], s["V"], s["L"], s["light_color"], 1.0, s["BaseColor"], s["Smoothness"],
                             s["SheenColor"], diffuse="lambert")


def rel_l2(got: np.ndarray, want: np.ndarray) -> float:
    return float(np.linalg.norm(got - want) / np.linalg.norm(want))


def env_samples(n_nov: int = 40, n_p: int = 24) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray]:
    nov = np.linspace(0.0, 1.0, n_nov) ** 2
    nov = np.maximum(nov, 2e-4)
    p = rc.MIN_PERCEPTUAL_ROUGHNESS * (1.0 / rc.MIN_PERCEPTUAL_ROUGHNESS) ** np.linspace(0.0, 1.0, n_p)
    NV, P = np.meshgrid(nov, p, indexing="ij")
    NV, P = NV.ravel(), P.ravel()
    n = NV.size
    V = np.stack([np.sqrt(1.0 - NV * NV), np.zeros(n), NV], axis=-1)
    s = {k: np.ascontiguousarray(v, dtype=np.float32) for k, v in {
        "N": np.tile([0.0, 0.0, 1.0], (n, 1)), "V": V, "BaseColor": np.zeros((n, 3)),
        "SheenColor": np.ones((n, 3)), "Smoothness": 1.0 - P, "Occlusion": np.ones(n)}.items()}
    return s, NV, P


def kernel_key(opts: dict) -> tuple:
    return (opts.get("sheen", "charlie"), opts.get("visibility"), opts["diffuse"])


def interleaved_ns_per_light(kernels: dict[tuple, CompiledGraph], rounds: int) -> dict[tuple, float]:
    """llvmpipe ns per light of every kernel, timed in ``rounds`` interleaved rounds (each round times
    every kernel once, starting at a different one) and reduced by the median over rounds: on a shared
    machine the load drifts during a run, and interleaving lets every kernel see the same drift."""
    keys = list(kernels)
    times: dict[tuple, list[float]] = {k: [] for k in keys}
    for r in range(rounds):
        for k in keys[r % len(keys):] + keys[: r % len(keys)]:
            times[k].append(kernel.kernel_seconds_per_light(kernels[k], repeat=3) * 1e9)
    return {k: statistics.median(v) for k, v in times.items()}


def albedo_maxima(quick: bool = False) -> dict[str, float]:
    """The largest directional albedo of each sheen (white, unclamped) over NoV in [1e-4, 1] and every
    smoothness: exact quadrature for the single-scattering ones, the fit for Zeltner's."""
    nov = np.concatenate([[rc.MIN_NOV], np.geomspace(2e-4, 1.0, 12 if quick else 48)])
    p = rc.MIN_PERCEPTUAL_ROUGHNESS * (1.0 / rc.MIN_PERCEPTUAL_ROUGHNESS) ** np.linspace(0.0, 1.0, 6 if quick else 24)
    NV, P = np.meshgrid(nov, p, indexing="ij")
    out = {v: float(rc.albedo_quadrature(NV, P * P, v, 96, 48).max()) for v in rc.VISIBILITIES}
    dense_nov = np.linspace(rc.MIN_NOV, 1.0, 2001)[:, None]
    dense_p = np.linspace(rc.MIN_PERCEPTUAL_ROUGHNESS, 1.0, 2001)[None, :]
    out["zeltner"] = float(rc.zeltner_albedo(dense_nov, dense_p).max())
    return out


def albedo_curves(quick: bool = False) -> dict:
    """E against the view angle for the three sheens at ALBEDO_SMOOTHNESS (unclamped: the > 1 region
    of the single-scattering sheens is what the chart shows)."""
    steps = (16, 8) if quick else (60, 30)
    nov = np.concatenate([np.cos(np.radians(np.linspace(0.0, 85.0, steps[0]))),
                          np.geomspace(np.cos(np.radians(85.0)), rc.MIN_NOV, steps[1])[1:]])  # the grazing end
    theta = np.degrees(np.arccos(nov))
    curves: dict = {"ashikhmin": {}, "charlie": {}, "zeltner": {}}
    for smooth in ALBEDO_SMOOTHNESS:
        p = max(1.0 - smooth, rc.MIN_PERCEPTUAL_ROUGHNESS)
        for v in rc.VISIBILITIES:
            curves[v][smooth] = (theta, rc.albedo_quadrature(nov, np.full_like(nov, p * p), v, 96, 48))
        curves["zeltner"][smooth] = (theta, rc.zeltner_albedo(nov, p))
    return curves




def direct_error(options: dict, quick: bool = False) -> float:
    """Relative L2 error of the option set's direct sheen lobe against its own target (the bench's
    accuracy axis for ``cloth``)."""
    ds = direct_samples(12, 8) if quick else direct_samples()
    want = zeltner_direct_truth(ds) if is_zeltner(options) else ground_truth_direct(ds)
    return rel_l2(probe(cloth_variant(options), ds).astype(np.float64), want)


def accuracy(options: dict, quick: bool = False) -> Accuracy:
    """:func:`direct_error` against the option set's own target (the chosen sheen reference)."""
    truth = "Zeltner et al. in float64" if is_zeltner(options) else "Charlie + Estevez-Kulla in float64"
    return Accuracy(direct_error(options, quick), "relative L2 error (sheen lobe)", truth)
