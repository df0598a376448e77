"""The one check of a probe's output against its numpy reference, for every model's tests.

A float32 GPU evaluation cannot match a float64 reference exactly, so each sample is allowed a
bound: a relative error where the reference is at least ``floor`` (a visible value) and an
absolute error below it (residue near black, where a relative bound would demand more than
float32 holds). Two widenings are added per sample when a test knows them:

* ``spread``: how far the reference itself moves when its inputs move by a float32 ulp (the
  accuracy limit of any float32 evaluation there: grazing angles, near-degenerate half vectors);
  ``ill_fraction`` caps how many samples may lean on it, so a test cannot pass by being
  ill-conditioned everywhere;
* ``slack``: a known, separately measured error of the model's own data (a table's
  interpolation error times the light it scales).

Each call names its tolerance (``LIT_TOLERANCE`` or an explicit :class:`Tolerance`), so a reader sees at
the call what the test holds the model to.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Tolerance:
    """Relative error ``rel`` where ``|want| >= floor``, absolute error ``abs`` below it."""

    rel: float
    abs: float
    floor: float


#: The lit probe's tolerances (tests/test_probe_lit.py), which every other model's probe is held to.
LIT_TOLERANCE = Tolerance(rel=1e-3, abs=1e-5, floor=1e-3)


def assert_probe_matches(got: np.ndarray, want: np.ndarray, tol: Tolerance, *, spread: np.ndarray | None = None,
                         ill_fraction: float = 1e-3, slack: np.ndarray | float | None = None,
                         nonnegative: bool = False) -> None:
    """``got`` (the probe, float32) within ``tol`` of ``want`` (the reference) at every sample,
    each sample's bound widened by ``spread`` and ``slack`` where given; finite everywhere, and
    at least 0 where ``nonnegative`` (radiance)."""
    got = np.asarray(got, dtype=np.float64)
    want = np.asarray(want, dtype=np.float64)
    assert np.isfinite(got).all(), f"{int((~np.isfinite(got)).sum())} values are not finite"
    if nonnegative:
        assert (got >= 0).all(), f"{int((got < 0).sum())} values are negative (min {got.min():.3g})"
    bound = np.where(np.abs(want) >= tol.floor, tol.rel * np.abs(want), tol.abs)
    allowed = bound + (0.0 if spread is None else spread) + (0.0 if slack is None else slack)
    err = np.abs(got - want)
    excess = err - allowed
    worst = tuple(int(i) for i in np.unravel_index(int(np.argmax(excess)), excess.shape))
    assert excess[worst] <= 0, (
        f"error {err[worst]:.3g} at {worst} exceeds its bound {allowed[worst]:.3g} (got {got[worst]:.6g}, "
        f"want {want[worst]:.6g}; {tol}); {int((excess > 0).sum())} of {excess.size} values exceed theirs")
    if spread is not None:
        ill = spread > bound
        assert ill.mean() <= ill_fraction, f"{ill.mean():.2%} of the samples are float32-ill-conditioned"
