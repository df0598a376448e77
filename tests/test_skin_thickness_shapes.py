"""The shadow-map thickness against closed-form chords: a sphere and a tilted slab lit from
behind (bench ``customlit.measure.skin.sphere_case``/``slab_case``), every filter, with and without the
receiver biases: the recovered thickness is within one texel's depth over the filter's reach
(plus the configured bias) everywhere on the lit range (docs/skin.md, Thickness against
analytic shapes)."""

from __future__ import annotations

import functools

import numpy as np
import pytest

from customlit.measure import skin as sa

BIASES = [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)]


@functools.cache
def case(shape: str) -> sa.ShapeCase:
    return sa.sphere_case() if shape == "sphere" else sa.slab_case()


@pytest.mark.parametrize("bias,normal_bias", BIASES)
@pytest.mark.parametrize("filter", sa.FILTERS)
@pytest.mark.parametrize("shape", ["sphere", "slab"])
def test_thickness_within_one_texel_depth_plus_bias(shape, filter, bias, normal_bias):
    c = case(shape)
    thick = sa.shape_thickness(c, filter, bias, normal_bias)
    assert (thick >= 0).all()  # every receiver finds its caster
    err = np.abs(thick - c.chord)
    bound = sa.shape_error_bound(c, filter, bias, normal_bias)
    assert (err <= bound + 2e-6).all(), (err.max(), bound[np.argmax(err - bound)])
    # The bound is not vacuous: a whole texel's depth plus bias is well under the chord itself.
    assert np.median(bound / c.chord) < 0.5


def test_filters_average_a_sloped_front_without_bias():
    """On the sphere, with no bias, bilinear and tent read the sloped front surface as its
    average over the taps: closer to the chord than the point read (measured: 0.004 and 0.021 mm
    mean error against 0.052; the tent's wider reach sees more of the sphere's curvature)."""
    c = case("sphere")
    err = {f: np.abs(sa.shape_thickness(c, f, 0.0, 0.0) - c.chord).mean() for f in ("point", "bilinear", "tent")}
    assert err["bilinear"] < err["point"] / 5 and err["tent"] < err["point"] / 2, err
