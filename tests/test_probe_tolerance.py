"""The probe-tolerance checker every model's probe test uses (tests/probe_tolerance.py): it passes
at its bound and fails just past it, on each side of the floor, and each widening (float32
spread, a table's slack) widens only the samples it names."""

from __future__ import annotations

import numpy as np
import pytest
from probe_tolerance import LIT_TOLERANCE, Tolerance, assert_probe_matches

WANT = np.array([[1.0, 0.5, 1e-3], [1e-4, 0.0, 2.0]])


def _at(factor_big: float, factor_small: float) -> np.ndarray:
    """WANT moved by ``factor`` times the bound of each sample (relative above the floor, absolute below)."""
    big = np.abs(WANT) >= LIT_TOLERANCE.floor
    return WANT + np.where(big, factor_big * LIT_TOLERANCE.rel * np.abs(WANT), factor_small * LIT_TOLERANCE.abs)


def test_within_the_bound_on_either_side_of_the_floor_passes():
    assert_probe_matches(_at(0.99, 0.99), WANT, LIT_TOLERANCE)
    assert_probe_matches(_at(-0.99, -0.99), WANT, LIT_TOLERANCE)


@pytest.mark.parametrize("big,small", [(1.01, 0.0), (0.0, 1.01), (-1.01, 0.0)])
def test_just_past_the_bound_fails(big, small):
    with pytest.raises(AssertionError, match="exceeds its bound"):
        assert_probe_matches(_at(big, small), WANT, LIT_TOLERANCE)


def test_the_floor_itself_is_held_to_the_relative_bound():
    """1e-3 is at the floor: its bound is 1e-6 (relative), not the absolute 1e-5."""
    got = WANT.copy()
    got[0, 2] += 2e-6
    with pytest.raises(AssertionError, match=r"at \(0, 2\)"):
        assert_probe_matches(got, WANT, LIT_TOLERANCE)


def test_a_tighter_tolerance_fails_what_the_lit_one_passes():
    got = _at(0.5, 0.5)
    assert_probe_matches(got, WANT, LIT_TOLERANCE)
    with pytest.raises(AssertionError):
        assert_probe_matches(got, WANT, Tolerance(rel=1e-4, abs=1e-6, floor=1e-3))


def test_non_finite_and_negative_values_fail():
    got = WANT.copy()
    got[1, 1] = np.nan
    with pytest.raises(AssertionError, match="not finite"):
        assert_probe_matches(got, WANT, LIT_TOLERANCE)
    got = WANT.copy()
    got[1, 1] = -1e-7  # within the absolute bound, but radiance is never negative
    assert_probe_matches(got, WANT, LIT_TOLERANCE)
    with pytest.raises(AssertionError, match="negative"):
        assert_probe_matches(got, WANT, LIT_TOLERANCE, nonnegative=True)


def test_spread_widens_only_its_samples_and_is_capped_in_count():
    got = _at(0.0, 0.0)
    got[0, 0] += 5e-3  # five times its bound
    spread = np.zeros_like(WANT)
    with pytest.raises(AssertionError, match="exceeds its bound"):
        assert_probe_matches(got, WANT, LIT_TOLERANCE, spread=spread, ill_fraction=1.0)
    spread[0, 0] = 4.1e-3
    assert_probe_matches(got, WANT, LIT_TOLERANCE, spread=spread, ill_fraction=1.0)
    # One sample in six leans on a spread larger than its bound: more than a 1e-3 share.
    with pytest.raises(AssertionError, match="ill-conditioned"):
        assert_probe_matches(got, WANT, LIT_TOLERANCE, spread=spread, ill_fraction=1e-3)


def test_slack_widens_the_bound_by_its_own_amount():
    got = _at(0.0, 0.0)
    got[1, 2] += 2e-3 + 1e-3  # the relative bound of 2.0 plus a slack of 1e-3
    slack = np.zeros_like(WANT)
    slack[1, 2] = 1e-3 * 0.99
    with pytest.raises(AssertionError):
        assert_probe_matches(got, WANT, LIT_TOLERANCE, slack=slack)
    slack[1, 2] = 1e-3 * 1.01
    assert_probe_matches(got, WANT, LIT_TOLERANCE, slack=slack)
