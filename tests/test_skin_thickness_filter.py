"""Deep scattering's thickness filters (the skin model's ``filter`` option): each filter against a
numpy reference of the renormalised thickness average on synthetic maps, silhouettes that fade,
UNITY_REVERSED_Z both ways, 16-bit against 32-bit depth, a caster exactly at the near plane, the
map's edges and texel boundaries, the keyword off compiling the read out, and the per-object
flicker ratios of the skin scene (docs/skin.md, Flicker) at a reduced size.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest

from bench import skin_flicker as sf
from customlit.defs.models import MODELS
from customlit.measure import skin as sa

FILTERS = sa.FILTERS
NO_BIAS = {"_DSBias": 0.0, "_DSNormalBias": 0.0}


@functools.cache
def graph(filter: str):
    return sf.flicker_graph(None, None, filter)


def _tent_weight(i: np.ndarray, f: np.ndarray, w: float) -> np.ndarray:
    def cdf(x):
        a = np.clip(x, -w, w)
        return np.where(a <= 0, (a + w) ** 2 / (2 * w * w), 1 - (w - a) ** 2 / (2 * w * w))
    return cdf(i + 0.5 - f) - cdf(i - 0.5 - f)


def reference_filtered(dm: np.ndarray, c: np.ndarray, filter: str, far: float = 1.0):
    """(thickness, coverage) of the bilinear, tent2 and tent filters, in float64: the thickness of
    each texel with a caster, weighted and renormalised over those texels (identity light matrix).
    tent2: a tent of half-width 1 over the 3x3 texels around the nearest one, area-weighted."""
    h, w = dm.shape
    t = c[:, :2] * [w, h] - 0.5
    base = np.floor(t + 0.5) if filter == "tent2" else np.floor(t)
    f = t - base
    taps = {"bilinear": range(0, 2), "tent2": range(-1, 2)}.get(filter, range(-2, 4))
    half_width = 1.0 if filter == "tent2" else 2.5
    out = np.zeros((len(c), 2))
    for k in range(len(c)):
        num = den = tot = 0.0
        for j in taps:
            for i in taps:
                if filter == "bilinear":
                    wgt = (f[k, 0] if i else 1 - f[k, 0]) * (f[k, 1] if j else 1 - f[k, 1])
                else:
                    wgt = _tent_weight(i, f[k, 0], half_width) * _tent_weight(j, f[k, 1], half_width)
                x = int(np.clip(base[k, 0] + i, 0, w - 1))
                y = int(np.clip(base[k, 1] + j, 0, h - 1))
                d = float(dm[y, x])
                tot += wgt
                if abs(d - far) > 1e-7:
                    num += wgt * max((c[k, 2] - d) * (2 * far - 1), 0.0)
                    den += wgt
        out[k] = (num / den, den / tot) if den > 0 else (-1.0, 0.0)
    return out


def _stepped_map(n: int = 16, seed: int = 4) -> np.ndarray:
    """Depths 0.40..0.50 per texel on the left half, the clear value on the right."""
    dm = np.random.default_rng(seed).uniform(0.40, 0.50, (n, n)).astype(np.float32)
    dm[:, n // 2:] = 1.0
    return dm


def _lookups(n: int, seed: int = 5) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    P = np.stack([rng.uniform(0.05, 0.95, n), rng.uniform(0.05, 0.95, n), rng.uniform(0.50, 0.51, n)], axis=1)
    return P, np.tile([0.0, 0.0, 1.0], (n, 1)), np.tile([0.0, 0.0, -1.0], (n, 1))


@pytest.mark.parametrize("filter", ["bilinear", "tent2", "tent"])
def test_filtered_thickness_matches_the_reference(filter):
    dm = _stepped_map()
    P, Ng, L = _lookups(512)
    got, thick = sa.evaluate_deep_scattering(graph(filter), P, Ng, L, np.ones(len(P)), dm, np.eye(4), NO_BIAS)
    want = reference_filtered(dm, P, filter)
    assert ((thick < 0) == (want[:, 0] < 0)).all()
    valid = want[:, 0] >= 0
    assert valid.sum() > 100 and (~valid).sum() > 50
    assert np.abs(thick[valid] - want[valid, 0]).max() < 2e-6  # float32 depth and weights
    # The term is T(thickness) faded over the last quarter of the coverage (the share of the
    # weight that found a caster).
    from customlit.reference import skin as ref

    n = int(valid.sum())
    full = ref.deep_scattering(np.ones(3), want[valid, 0] * 1000.0, L[valid], Ng[valid], np.ones(3), np.ones(n),
                               np.ones(n))
    assert np.abs(got[valid] - full * np.minimum(4.0 * want[valid, 1:2], 1.0)).max() < 2e-4


@pytest.mark.parametrize("filter", FILTERS)
def test_silhouette_fades_instead_of_flipping(filter):
    """A lookup swept across a caster's rim, 1/64 texel a step: the point read drops from the full
    term to 0 in one step; bilinear and tent fade over the last quarter of their coverage in
    small steps, never rising on the way."""
    dm = np.full((16, 16), 0.5, np.float32)
    dm[:, 8:] = 1.0
    x = np.linspace(0.3, 0.7, 410)  # 0.5 is the rim; the tent reaches 2.5 texels (0.16) past it
    P = np.stack([x, np.full_like(x, 0.5), np.full_like(x, 0.502)], axis=1)
    Ng, L = np.tile([0.0, 0.0, 1.0], (len(x), 1)), np.tile([0.0, 0.0, -1.0], (len(x), 1))
    got, _ = sa.evaluate_deep_scattering(graph(filter), P, Ng, L, np.ones(len(x)), dm, np.eye(4), NO_BIAS)
    r = got[:, 0] / got[0, 0]
    biggest_step = np.abs(np.diff(r)).max()
    if filter == "point":
        assert biggest_step == pytest.approx(1.0)
    else:
        # Poisson's 8 equal taps, rotated differently at each position, can leave the rim
        # together (measured: its last 2 at once), so only the gathers fade smoothly.
        if filter != "poisson":
            assert biggest_step < 0.15, biggest_step
            assert (np.diff(r) <= 1e-5).all()
        assert r[0] == pytest.approx(1.0) and r[-1] == 0.0


@pytest.mark.parametrize("filter", FILTERS)
def test_reversed_z_gives_the_same_thickness(filter):
    dm = _stepped_map()
    P, Ng, L = _lookups(256, seed=6)
    flip = np.eye(4)
    flip[2, 2], flip[2, 3] = -1.0, 1.0  # z' = 1 - z: near is 1, the clear value (far) 0
    normal = sa.evaluate_deep_scattering(graph(filter), P, Ng, L, np.ones(len(P)), dm, np.eye(4))
    reversed_ = sa.evaluate_deep_scattering(graph(filter), P, Ng, L, np.ones(len(P)), 1.0 - dm, flip,
                                            reversed_z=True)
    assert ((normal[1] < 0) == (reversed_[1] < 0)).all() and (normal[1] >= 0).sum() > 50
    assert np.abs(normal[1] - reversed_[1]).max() < 1e-6
    assert np.abs(normal[0] - reversed_[0]).max() < 1e-4


@pytest.mark.parametrize("filter", FILTERS)
def test_16_bit_depth_is_within_one_step(filter):
    """A 16-bit map (depths quantised to 1/65535) moves each texel's thickness by at most one step
    (the filters average texel thicknesses, so the average moves no more)."""
    dm = _stepped_map()
    q = np.where(dm < 1.0, np.round(dm * 65535.0) / 65535.0, 1.0).astype(np.float32)
    P, Ng, L = _lookups(256, seed=7)
    a = sa.evaluate_deep_scattering(graph(filter), P, Ng, L, np.ones(len(P)), dm, np.eye(4))[1]
    b = sa.evaluate_deep_scattering(graph(filter), P, Ng, L, np.ones(len(P)), q, np.eye(4))[1]
    assert ((a < 0) == (b < 0)).all()
    assert np.abs(a - b).max() <= 0.5 / 65535.0 + 1e-6


@pytest.mark.parametrize("reversed_z", [False, True])
@pytest.mark.parametrize("filter", FILTERS)
def test_caster_exactly_at_the_near_plane(filter, reversed_z):
    """A caster at depth exactly 0 (1 under reversed Z) is a caster, not the clear value."""
    near = 1.0 if reversed_z else 0.0
    dm = np.full((8, 8), near, np.float32)
    m = np.eye(4)
    if reversed_z:
        m[2, 2], m[2, 3] = -1.0, 1.0
    P = np.array([[0.5, 0.5, 0.003], [0.3, 0.7, 0.0101]])
    Ng, L = np.tile([0.0, 0.0, 1.0], (2, 1)), np.tile([0.0, 0.0, -1.0], (2, 1))
    got, thick = sa.evaluate_deep_scattering(graph(filter), P, Ng, L, np.ones(2), dm, m, NO_BIAS,
                                             reversed_z=reversed_z)
    assert thick == pytest.approx([0.003, 0.0101], abs=1e-6)
    assert got[0, 0] > got[1, 0] > 0.0


@pytest.mark.parametrize("filter", FILTERS)
def test_map_edges_and_texel_boundaries(filter):
    """Lookups exactly on texel boundaries, texel centres and the map's border rows: a uniform
    caster gives the exact thickness everywhere (the clamped taps repeat the border texel)."""
    n = 8
    dm = np.full((n, n), 0.25, np.float32)
    u = np.concatenate([np.arange(n + 1) / n, (np.arange(n) + 0.5) / n])
    P = np.stack(np.meshgrid(u, u), axis=-1).reshape(-1, 2)
    P = np.concatenate([P, np.full((len(P), 1), 0.2625)], axis=1)
    Ng, L = np.tile([0.0, 0.0, 1.0], (len(P), 1)), np.tile([0.0, 0.0, -1.0], (len(P), 1))
    _got, thick = sa.evaluate_deep_scattering(graph(filter), P, Ng, L, np.ones(len(P)), dm, np.eye(4), NO_BIAS)
    assert np.abs(thick - 0.0125).max() < 1e-6


@pytest.mark.parametrize("filter", FILTERS[1:])
def test_keyword_off_compiles_the_filtered_read_out(filter):
    import os
    import subprocess
    import tempfile

    from test_skin_deep_scattering import _raw_shadow_reads

    from customlit.check import hlsl_pass_sources, stub_root
    from customlit.targets.urp import urp_output
    from customlit.tools import tool as _tool

    cg = graph(filter)
    out = urp_output(cg)
    counts = {}
    with tempfile.TemporaryDirectory() as tmp:
        with open(os.path.join(tmp, out.include_name), "w") as f:
            f.write(out.include)
        src = os.path.join(tmp, "forward.hlsl")
        with open(src, "w") as f:
            f.write(hlsl_pass_sources(out.shader)["ForwardLit"])
        for on in (False, True):
            defines = ["-D_MAIN_LIGHT_SHADOWS=1", f"-DCUSTOMLIT_URP_VERSION={cg.profile.stub_version}"]
            defines += ["-D_DEEP_SCATTERING=1"] if on else []
            spv = os.path.join(tmp, "f.spv")
            r = subprocess.run([_tool("glslangValidator"), "-D", "-V", "-S", "frag", "-e", "frag", f"-I{stub_root()}",
                                f"-I{tmp}", *defines, src, "-o", spv], capture_output=True, text=True)
            assert r.returncode == 0, r.stdout + r.stderr
            dis = subprocess.run([_tool("spirv-dis"), spv], capture_output=True, text=True, check=True).stdout
            counts[on] = _raw_shadow_reads(dis)
    assert counts[False] == 0 and counts[True] >= 1  # the tent reads in a loop: one sample instruction


@functools.cache
def _scene_flicker(filter: str, sequence: str, resolution: int = 1024, frames: int = 16):
    """The chart's measurement at a reduced size (16-bit depth, the scene's own caster bias, 16
    frames of 112² pixels), which shows the same ordering as the full one."""
    return sf.per_object_flicker(resolution, 16, filter, sequence, frames=frames, size=(112, 112))


def test_ear_energy_barely_changes_with_the_map_resolution():
    """Under a filter the biases move the lookup a fixed world distance, so the ear transmits
    about the same at 1024² and 2048²; the point read's texel biases transmit about twice as
    much at 1024² (measured at this size: tent 0.076 against 0.081, 6 %; point 0.46 against 0.18)."""
    ear = {(f, res): _scene_flicker(f, "jitter", res, 8)["ear"].mean for f in ("point", "tent")
           for res in (1024, 2048)}
    assert ear[("point", 1024)] > 1.5 * ear[("point", 2048)], ear
    tent = sorted((ear[("tent", 1024)], ear[("tent", 2048)]))
    assert tent[1] < 1.10 * tent[0], ear


@functools.cache
def _bar_flicker(filter: str, sequence: str, resolution: int):
    """The issue's measurement as docs/skin.md charts it (32 frames of 160², the scene's own caster
    bias, the feature's default biases), at 16-bit depth."""
    return sf.per_object_flicker(resolution, 16, filter, sequence, frames=sf.FRAMES, size=sf.FLICKER_SIZE)


#: The skin model's default thickness filter: the issue's rule makes it the cheapest one that
#: meets the flicker bars below.
DEFAULT_FILTER = next(o for o in MODELS["skin"].options if o.name == "filter").default


@pytest.mark.parametrize("resolution, bar", [(1024, 3.0), (2048, 4.0)])
@pytest.mark.parametrize("sequence", ["jitter", "sweep"])
@pytest.mark.parametrize("filter", sorted({DEFAULT_FILTER, "tent2", "tent"}))
def test_default_and_tent_filters_meet_the_issues_flicker_bars(filter, sequence, resolution, bar):
    """The ear's relative flicker, the point read's over the filter's: at least 3x at 1024² and 4x
    at 2048², on both sequences, with no false transmission on the thick head (its mean term and
    its flicker only go down), for the default filter (tent2) and tent. Measured (docs/skin.md):
    tent2 4.83x and 3.65x at 1024², 8.07x and 8.72x at 2048²; tent 4.26x and 5.65x, 6.71x and
    8.89x; bilinear, the cheaper read and the default before, reads 4.18x and 2.59x at 1024²
    (under the bar on the sweep), 6.92x and 8.21x at 2048²."""
    point, got = _bar_flicker("point", sequence, resolution), _bar_flicker(filter, sequence, resolution)
    assert point["ear"].mean > 0.05 and got["ear"].mean > 0.05  # the ear still transmits
    assert point["ear"].relative / got["ear"].relative >= bar, (point["ear"], got["ear"])
    assert got["head"].mean <= point["head"].mean and got["head"].flicker <= point["head"].flicker


def test_an_unknown_filter_is_a_positioned_error():
    from customlit.compile.pipeline import compile_graph
    from customlit.errors import CustomLitError
    from customlit.graph.loader import load_graph_text

    text = "customlit: 1\nshader: T/S\nlighting: {model: skin, options: {filter: gauss}}\ninputs: {}\n"
    with pytest.raises(CustomLitError) as e:
        compile_graph(load_graph_text(text, "g.yaml"), "urp17")
    msg = str(e.value)
    assert "g.yaml:3:" in msg and "point, bilinear, tent2, tent, poisson" in msg and "gauss" in msg


def test_a_filter_without_the_deep_scattering_keyword_is_warned_about():
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph_text

    head = "customlit: 1\nshader: T/S\nlighting: {model: skin, options: {filter: tent}}\ninputs: {}\n"
    cg = compile_graph(load_graph_text(head, "g.yaml"), "urp17")
    warned = [w for w in cg.warnings if "'filter'" in w.message]
    assert len(warned) == 1 and warned[0].pos.line == 3 and "_DEEP_SCATTERING" in warned[0].message
    kw = "keywords:\n  _DEEP_SCATTERING: {kind: shader_feature, scope: local, stage: fragment, default: off}\n"
    cg = compile_graph(load_graph_text(head + kw, "g.yaml"), "urp17")
    assert not [w for w in cg.warnings if "'filter'" in w.message]


def test_unbiased_ear_energy_matches_the_ray_cast_chords():
    """Without biases (the material's and URP's caster bias at 0) every read recovers the ear's
    energy from the exact chords of the scene's own meshes (a ray cast, ``reference.skin``) to
    within 12 % at 1024² and 2048² (measured: analytic 0.085; tent 0.076 and 0.081, bilinear 0.082
    and 0.086, point 0.082 and 0.087). The default biases raise it about 4x (docs/skin.md)."""
    size = (112, 112)
    analytic, ear = sf.ear_energy_analytic(size)
    assert ear.sum() > 50 and analytic > 0.02
    for f in ("point", "bilinear", "tent"):
        for res in (1024, 2048):
            terms, _t, _c = sf.transmitted_frames(res, 16, 0.0, 0.0, 1, size, caster_bias=(0.0, 0.0),
                                                  offsets=np.zeros((1, 2)), filter=f)
            got = float(terms[0][ear].mean())
            assert abs(got - analytic) < 0.12 * analytic, (f, res, got, analytic)


def test_default_read_and_biases_transmit_the_ears_analytic_energy():
    """With the default filter and biases (the material's 1 + 1 reference texels, the scene's URP
    caster bias 0.5 + 0.5, repeated in the material) the ear transmits, at 1024² and 2048², within
    10 % of the exact chords' energy and of each other, over the ear's pixels of a 448² view
    (``sf.EAR_ENERGY_SIZE``: at 112²-160² a handful of pixels on the rounded rim, whose chord
    nears 0, carried 28-59 % of the analytic mean). Measured for the default tent2: 0.0733 and
    0.0755 against 0.0798 (-8.1 %, -5.4 %). For bilinear before the caster's inset was added back
    with the front's own slope and the receiver's normal bias scaled by 1 - |Ng.L|, 0.0873 and
    0.0829 (+9 %, +4 %) here and +18 %, +9 % at 112². The point read's texel biases still shorten
    the chord (2.5x and more at 1024²)."""
    analytic, ear = sf.ear_energy_analytic(sf.EAR_ENERGY_SIZE)
    assert ear.sum() > 1000 and analytic > 0.02
    default = next(o for o in MODELS["skin"].options if o.name == "filter").default
    got = {}
    for f, res in ((default, 1024), (default, 2048), ("point", 1024)):
        terms, _t, _c = sf.transmitted_frames(res, 16, None, None, 1, sf.EAR_ENERGY_SIZE, caster_bias=None,
                                              offsets=np.zeros((1, 2)), filter=f)
        got[f, res] = float(terms[0][ear].mean())
    low, high = sorted((got[default, 1024], got[default, 2048]))
    assert high < 1.10 * low, got
    for res in (1024, 2048):
        assert abs(got[default, res] - analytic) < 0.10 * analytic, (res, got, analytic)
    assert got["point", 1024] > 2.5 * analytic, got  # what the receiver biases did to the chord


def test_bilinear_transmits_the_ears_analytic_energy():
    """bilinear (the default before tent2) under the default biases, as the default read above:
    within 10 % of the exact chords' energy at 1024² and 2048² and of each other, over the ear's
    pixels of the 448² view. Measured: 0.0746 and 0.0762 against 0.0798 (-6.5 %, -4.5 %; tent2
    -8.1 %, -5.4 %; tent -18 %, -10.5 %)."""
    analytic, ear = sf.ear_energy_analytic(sf.EAR_ENERGY_SIZE)
    got = []
    for res in (1024, 2048):
        terms, _t, _c = sf.transmitted_frames(res, 16, None, None, 1, sf.EAR_ENERGY_SIZE, caster_bias=None,
                                              offsets=np.zeros((1, 2)), filter="bilinear")
        got.append(float(terms[0][ear].mean()))
    assert max(got) < 1.10 * min(got), got
    for value in got:
        assert abs(value - analytic) < 0.10 * analytic, (got, analytic)
