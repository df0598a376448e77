"""Skin deep scattering under URP's cascaded main-light shadows (2 and 4 cascades): each pixel's
thickness is read from the cascade ``ComputeCascadeIndex`` selects, with that cascade's matrix and
depth range, so the thickness does not jump where the selection changes. The splits put a seam
across the thin ear shell of scenes/skin.yaml (half its pixels on each side).
"""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
import pytest
from test_skin_deep_scattering import SCENE

from bench import skin_flicker as sf

#: Splits whose seam (the first cascade sphere, as URP selects) crosses the ear shell.
SEAMS = {2: (0.258,), 4: (0.1, 0.2435, 0.6)}
#: The receiver biases at 0: the point read's are in shadow texels of the pixel's cascade, a
#: different world distance in each (docs/skin.md, Cascades), which makes a seam of their own.
NO_RECEIVER_BIAS = {"_DSBias": 0.0, "_DSNormalBias": 0.0}


@functools.cache
def cascaded_frame(cascades: int, filter: str = "bilinear", receiver_bias: bool = True, size=(160, 160)):
    """(thickness (h, w), cascade index (h, w), ear mask) with the scene's own caster bias, which
    the material repeats (_DSCasterBias, _DSCasterNormalBias), as a user sets it to the light's."""
    from customlit.render.material import material_settings
    from customlit.render.preview import Renderer, scene_keywords
    from customlit.render.scene import load_scene

    scene = load_scene(SCENE)
    main = scene.main_light
    shadow = dataclasses.replace(main.shadow, cascades=cascades, cascade_splits=SEAMS[cascades])
    scene.lights[scene.lights.index(main)] = dataclasses.replace(main, shadow=shadow)
    r = Renderer(scene, size)
    cg = sf.flicker_graph(None, None, filter, shadow.bias)
    if not receiver_bias:
        r.set_material(cg, material_settings(cg, None, NO_RECEIVER_BIAS, tool="preview", emulated=frozenset()))
    kws = frozenset(scene_keywords(scene) | {"_DEEP_SCATTERING"})
    assert "_MAIN_LIGHT_SHADOWS_CASCADE" in kws
    val, pos = r.render_debug(cg, kws, "deep_scattering")
    index, _ = r.render_debug(cg, kws, "cascade_index")
    ear = (pos[..., 3] > 0) & (pos[..., 0] > 0.17)
    return val[..., 3].astype(np.float64), np.rint(index[..., 0]).astype(int), ear


def neighbour_jumps(thickness: np.ndarray, index: np.ndarray, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """|thickness change| between horizontally and vertically adjacent pixels of ``mask`` that
    both hold a valid read: (pairs across a cascade seam, pairs inside one cascade)."""
    seam, same = [], []
    for axis in (0, 1):
        n = thickness.shape[axis] - 1
        a, b = (np.take(x, range(n), axis=axis) for x in (thickness, index))
        a2, b2 = (np.take(x, range(1, n + 1), axis=axis) for x in (thickness, index))
        ok = np.take(mask, range(n), axis=axis) & np.take(mask, range(1, n + 1), axis=axis) & (a >= 0) & (a2 >= 0)
        jump = np.abs(a - a2)
        seam.append(jump[ok & (b != b2)])
        same.append(jump[ok & (b == b2)])
    return np.concatenate(seam), np.concatenate(same)


#: Measured (world units, 1 = 1000 mm): across the seam mean / p90 against inside a cascade
#: mean / p95, per (filter, receiver biases, cascades).
MEASURED = {
    ("bilinear", True, 2): "0.00105 / 0.00134 against 0.00084 / 0.00224",
    ("bilinear", True, 4): "0.00096 / 0.00156 against 0.00085 / 0.00238",
    ("point", False, 2): "0.00086 / 0.0022 against 0.0010 / 0.0028",
    ("point", False, 4): "0.00056 / 0.0012 against 0.00085 / 0.0021",
}


@pytest.mark.parametrize("cascades", [2, 4])
@pytest.mark.parametrize("filter, receiver_bias", [("bilinear", True), ("point", False)],
                         ids=["default-filter-default-biases", "point-no-receiver-bias"])
def test_no_thickness_jump_across_a_cascade_seam(cascades, filter, receiver_bias):
    """The default read with the default biases, whose receiver biases are a world distance (a
    texel of a 1024-wide map over the first cascade), and the point read without receiver biases
    (in its own cascade's texels they made the seam mean 5.5x (2 cascades) and 2.5x (4) the
    change inside a cascade). Neighbouring pixels inside one cascade differ by the shell's own
    slope; across the seam the filtered read's mean is 1.1-1.25x that (about 40 pairs: the
    caster's normal bias, which URP applies per cascade and the read can only add back as a
    plane's), its p90 below the p95 inside."""
    thickness, index, ear = cascaded_frame(cascades, filter, receiver_bias)
    counts = np.bincount(index[ear])
    assert (counts > 40).sum() == 2, counts  # the seam splits the ear between two cascades
    seam, same = neighbour_jumps(thickness, index, ear)
    assert len(seam) >= 20 and len(same) >= 200
    bound = 1.0 if filter == "point" else 1.3
    assert seam.mean() <= bound * same.mean(), (seam.mean(), same.mean(), MEASURED[filter, receiver_bias, cascades])
    assert np.percentile(seam, 90) <= np.percentile(same, 95), (np.percentile(seam, 90), np.percentile(same, 95))
    assert 0.001 < np.median(thickness[ear & (thickness > 0)]) < 0.008  # the shell's 2..12 mm, as with one map
