"""The skin model (models/skin/skin.hlsl): its pre-integration LUT against the independent direct
integral, the probe of graphs/skin.yaml against ``reference.skin``, options and the URP output.
Deep scattering through a rendered shadow map is in tests/test_skin_deep_scattering.py.

Tolerances: the lit ones (relative 1e-3 where the reference is >= 1e-3, absolute 1e-5 below),
plus, for the diffuse, the LUT's own bilinear error (``LUT_ERROR``, measured by
``test_default_lut_error_is_within_half_an_8bit_step``) times BaseColor and the light.
"""

from __future__ import annotations

import functools

import numpy as np
import pytest
from probe_tolerance import LIT_TOLERANCE, assert_probe_matches

import customlit
from conftest import ROOT
from customlit.compile.pipeline import CompiledGraph, compile_graph
from customlit.graph.loader import load_graph_text
from customlit.models.png16 import decode_png16
from customlit.models.skin import lut as skin_lut
from customlit.models.textures import texels
from customlit.reference import skin as ref

SKIN = str(ROOT / "graphs" / "skin.yaml")
#: Bound of the default 65x32 table's bilinear error against the direct integral (0.466/255
#: measured on a 4x-per-cell grid, held here with a little room) and of llvmpipe's 8-bit filter
#: weights (< 1e-6 measured on this LUT).
LUT_ERROR = 0.5 / 255.0
FILTER_ERROR = 2e-6

_VARIANT = """\
customlit: 1
shader: CustomLit/SkinTest
lighting: {{model: skin, options: {{{options}}}}}
keywords:
  _DEEP_SCATTERING: {{kind: shader_feature, scope: local, stage: fragment, default: off}}
"""


@functools.cache
def variant(**options) -> CompiledGraph:
    text = ", ".join(f"{k}: {v}" for k, v in options.items())
    return compile_graph(load_graph_text(_VARIANT.format(options=text), "<skin-test>"), "urp17")


def _unit(a):
    return a / np.linalg.norm(a, axis=-1, keepdims=True)


# ---- the LUT ---------------------------------------------------------------------------------


def test_profile_weights_sum_to_one_per_channel():
    assert np.allclose(skin_lut.PROFILE_WEIGHTS.sum(axis=0), 1.0, atol=1e-12)
    assert np.allclose(ref.PROFILE[:, 1:].sum(axis=0), 1.0, atol=1e-12)
    # The generator's table and the reference's were typed separately: they must agree.
    assert np.array_equal(skin_lut.PROFILE_VARIANCES, ref.PROFILE[:, 0])
    assert np.array_equal(skin_lut.PROFILE_WEIGHTS, ref.PROFILE[:, 1:])


def test_flat_row_is_lambert_and_values_in_unit_range():
    table = skin_lut.lut_values(65, 32)
    u = skin_lut.column_u(65)
    lambert = np.clip(2.0 * u - 1.0, 0.0, 1.0)
    assert np.abs(table[0] - lambert[:, None]).max() <= 1e-4
    # The direct integral at v -> 0 (not the special case) tends to Lambert too.
    near_flat = ref.direct_integral(u, np.full_like(u, 1e-4))
    assert np.abs(near_flat - lambert[:, None]).max() <= 1e-4
    assert table.min() >= 0.0 and table.max() <= 1.0


def test_red_scatters_further_than_green_and_blue_at_high_curvature():
    u = np.array([0.3, 0.4, 0.5])  # N.L = -0.4, -0.2, 0: light past the terminator
    d = ref.direct_integral(u, np.ones_like(u))
    assert (d[:, 0] > d[:, 1]).all() and (d[:, 1] > d[:, 2]).all()
    # docs/skin.md: red at N.L = 0, r = 1 mm is 0.21 with the 1D normalisation (0.08 with 2D).
    assert d[2, 0] == pytest.approx(0.206, abs=0.005)
    # The lit side loses what the dark side gains: at N.L = 1 every channel is below Lambert.
    top = ref.direct_integral([1.0], [1.0])[0]
    assert (top < 1.0).all() and top[0] < top[1]


def test_generator_matches_the_direct_integral():
    """Two independent quadratures of the same integral (per-Gaussian cumulative sums vs the
    summed profile point by point) agree far below 16-bit resolution."""
    u, v = skin_lut.column_u(33), skin_lut.row_v(9)
    gen = skin_lut.preintegrate(u, v)
    uu, vv = np.meshgrid(u, v)
    direct = ref.direct_integral(uu, vv).reshape(gen.shape)
    assert np.abs(gen - direct).max() < 1e-9


def test_written_png_matches_the_direct_integral_within_16bit_rounding(tmp_path, run_cli):
    out = tmp_path / "lut.png"
    code, stdout, _err = run_cli("lut", "skin", "--size", "65", "32", "--out", out)
    assert code == 0, stdout
    data = out.read_bytes()
    assert data == skin_lut.make_texture({"lut": "65x32"}).png  # the file build ships, byte for byte
    pixels, text = decode_png16(data)
    assert pixels.shape == (32, 65, 3) and pixels.dtype == np.uint16
    assert "1/r = 1 * v per mm" in text["Curvature"]
    table = pixels[::-1].astype(np.float64) / 65535.0  # top row is v = 1
    uu, vv = np.meshgrid(skin_lut.column_u(65), skin_lut.row_v(32))
    direct = ref.direct_integral(uu, vv).reshape(table.shape)
    assert np.abs(table - direct).max() <= 0.5 / 65535.0 + 1e-9
    assert table[-1, 32, 0] == pytest.approx(0.206, abs=0.005)  # top row, N.L = 0: r = 1 mm


def test_fit_lut_and_bad_size(tmp_path, run_cli):
    code, _out, _err = run_cli("lut", "skin", "--fit", "--size", "16", "8", "--out", tmp_path / "fit.png")
    assert code == 0
    pixels, text = decode_png16((tmp_path / "fit.png").read_bytes())
    assert pixels.shape == (8, 16, 3) and "Yeung" in text["Profile"]
    code, _out, err = run_cli("lut", "skin", "--size", "1", "8", "--out", tmp_path / "bad.png")
    assert code == 2 and "error:" in err and not (tmp_path / "bad.png").exists()


def test_default_lut_error_is_within_half_an_8bit_step():
    """The chart's criterion for the default size (docs/skin.md): max bilinear error <= 0.5/255,
    on a grid of 4 points per cell (and N.L = 0) in both directions."""
    w, h = skin_lut.DEFAULT_SIZE
    table = texels(skin_lut.make_texture({"lut": f"{w}x{h}"})).astype(np.float64)
    u = np.unique(np.concatenate([np.arange(4 * (w - 1) + 1) / (4 * (w - 1)), [0.5]]))
    v = np.arange(4 * (h - 1) + 1) / (4 * (h - 1))
    truth = skin_lut.preintegrate(u, v)
    uu, vv = np.meshgrid(u, v)
    err = np.abs(ref.bilinear(table, uu, vv).reshape(truth.shape) - truth).max()
    assert err <= LUT_ERROR
    # One size smaller in height breaks the bound: the default is the smallest that holds it.
    small = texels(skin_lut.make_texture({"lut": f"{w}x{h // 2}"})).astype(np.float64)
    assert np.abs(ref.bilinear(small, uu, vv).reshape(truth.shape) - truth).max() > LUT_ERROR


# ---- the probe ------------------------------------------------------------------------------


def random_samples(n: int, seed: int = 1) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    N = _unit(rng.normal(size=(n, 3)))
    V = _unit(rng.normal(size=(n, 3)))
    L = _unit(rng.normal(size=(n, 3)))
    V = np.where((V * N).sum(1, keepdims=True) < 0, -V, V)
    s = {"N": N, "V": V, "L": L, "light_color": rng.uniform(0.2, 3.0, (n, 3)),
         "attenuation": rng.uniform(0.0, 1.0, n), "BaseColor": rng.uniform(0, 1, (n, 3)),
         "Smoothness": rng.uniform(0, 1, n), "Curvature": rng.uniform(0, 1, n)}
    return {k: np.asarray(a, np.float32) for k, a in s.items()}


def adversarial_samples() -> dict[str, np.ndarray]:
    """Curvature 0 and 1, N.L = +-1 and 0 (and just past 0), smoothness 0 and 1, BaseColor 0
    and 1, grazing and L = -V."""
    z, x = np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0])
    rows = []
    for curv in (0.0, 1.0):
        for smooth in (0.0, 1.0):
            for color in (0.0, 1.0):
                for V, L in ((z, z), (z, -z), (z, x), (x, z), (x, -x), (z, _unit(np.array([1.0, 0, 1e-7]))),
                             (z, _unit(np.array([1.0, 0, -1e-7]))), (_unit(np.array([1.0, 0, 1e-6])), z)):
                    rows.append((V, L, curv, smooth, color))
    n = len(rows)
    s = {"N": np.tile(z, (n, 1)), "V": np.array([r[0] for r in rows]), "L": np.array([r[1] for r in rows]),
         "light_color": np.ones((n, 3)), "attenuation": np.ones(n), "Curvature": np.array([r[2] for r in rows]),
         "Smoothness": np.array([r[3] for r in rows]), "BaseColor": np.array([[r[4]] * 3 for r in rows])}
    return {k: np.asarray(a, np.float32) for k, a in s.items()}


def reference(s, lut=None, f0=ref.SKIN_F0):
    return ref.skin_direct(s["N"], s["V"], s["L"], s["light_color"], s["attenuation"], s["BaseColor"],
                           s["Smoothness"], s["Curvature"], f0=f0, lut=lut)


def _slack(s, bound):
    return bound * s["BaseColor"].astype(np.float64) * s["light_color"] * s["attenuation"][:, None]


@pytest.mark.parametrize("kind", ["random", "adversarial"])
def test_probe_matches_reference_skin(kind):
    s = random_samples(100_000) if kind == "random" else adversarial_samples()
    got = customlit.probe(SKIN, s)
    assert got.shape == (len(s["N"]), 3) and got.dtype == np.float32
    # Against the direct integral: the shader's error plus the table's own.
    assert_probe_matches(got, reference(s), LIT_TOLERANCE, slack=_slack(s, LUT_ERROR + FILTER_ERROR), nonnegative=True)
    # Against the same table sampled bilinearly in numpy: only the shader's arithmetic is left.
    table = texels(skin_lut.make_texture({"lut": "65x32"})).astype(np.float64)
    assert_probe_matches(got, reference(s, lut=table), LIT_TOLERANCE, slack=_slack(s, FILTER_ERROR), nonnegative=True)


def test_specular_f0_port_and_lambert_when_flat():
    s = random_samples(5_000, seed=4)
    s["Curvature"] = np.zeros_like(s["Curvature"])
    s["F0"] = np.full(len(s["N"]), 0.05, np.float32)
    got = customlit.probe(SKIN, s)
    assert_probe_matches(got, reference(s, f0=0.05), LIT_TOLERANCE, slack=_slack(s, FILTER_ERROR), nonnegative=True)
    # Curvature 0: the diffuse is exactly URP's Lambert (BaseColor * NoL).
    s["F0"] = np.zeros_like(s["F0"])
    got = customlit.probe(SKIN, s)
    nol = np.clip((s["N"] * s["L"]).sum(1), 0, 1)[:, None]
    lambert = s["BaseColor"] * nol * s["light_color"] * s["attenuation"][:, None]
    assert np.abs(got - lambert).max() < 2e-5 * max(1.0, lambert.max())


def test_fit_option_matches_its_reference_and_ships_no_texture():
    from customlit.check import check_graph

    cg = variant(lut="fit")
    assert cg.model.textures() == [] and cg.shipped_textures() == []
    n, failures = check_graph(cg, "default", ("hlsl", "glsl"))
    assert n > 0 and not failures, [f.message for f in failures]
    s = random_samples(20_000, seed=5)
    got = customlit.probe(cg, s)
    n, l_ = s["N"].astype(np.float64), s["L"].astype(np.float64)
    cos_nl = np.clip((n * l_).sum(1), -1, 1)
    fit = ref.yeung_fit(cos_nl, s["Curvature"])
    spec = ref.skin_direct(s["N"], s["V"], s["L"], s["light_color"], s["attenuation"], np.zeros((len(n), 3)),
                           s["Smoothness"], s["Curvature"])
    want = s["BaseColor"] * fit * s["light_color"] * s["attenuation"][:, None] + spec
    assert_probe_matches(got, want, LIT_TOLERANCE, slack=0.0, nonnegative=True)


def test_lut_size_option_sets_the_shipped_file():
    cg = variant(lut="129x64")
    assert cg.shipped_textures() == [("_SkinLUT", "Textures/SkinLUT_129x64.png")]
    assert variant(lut=33).shipped_textures() == [("_SkinLUT", "Textures/SkinLUT_33x33.png")]
    from customlit.errors import CustomLitError

    with pytest.raises(CustomLitError, match="option 'lut' must be one of fit or match"):
        compile_graph(load_graph_text(_VARIANT.format(options="lut: big"), "<skin-test>"), "urp17")


def test_graph_ships_lut_and_curvature_map(run_cli, tmp_path):
    code, out, err = run_cli("build", SKIN, "--out", tmp_path / "u")
    assert code == 0, err
    shader = (tmp_path / "u" / "Skin.shader").read_text()
    assert '[NoScaleOffset] _SkinLUT("Skin LUT", 2D) = "white" {}' in shader
    assert "#pragma shader_feature_local_fragment _DEEP_SCATTERING" in shader
    for prop in ("_DSStrength", "_DSThicknessScale", "_DSBias", "_DSNormalBias"):
        assert f"float {prop};" in shader and f"{prop}(" in shader
    assert (tmp_path / "u" / "Textures" / "SkinLUT_65x32.png").read_bytes() == \
        skin_lut.make_texture({"lut": "65x32"}).png
    assert (tmp_path / "u" / "Textures" / "skin_curvature.png").is_file()
    include = (tmp_path / "u" / "SkinLighting.hlsl").read_text()
    assert "CalculateLighting" in include and "SAMPLE_TEXTURE2D_LOD(_SkinLUT, sampler_SkinLUT" in include


def test_shipped_curvature_map_is_the_head_blobs_curvature():
    from PIL import Image

    from tools import skin_curvature as sc

    with Image.open(ROOT / "textures" / "skin_curvature.png") as im:
        stored = np.asarray(im, dtype=np.float64) / 255.0
    assert np.array_equal(np.rint(sc.skin_curvature(stored.shape[::-1]) * 255.0) / 255.0, stored)
    # Texel centres sit half a texel from the grid; the bilinear bake stays within its neighbours.
    grid = sc.head_curvature_grid(stored.shape[1], stored.shape[0]) / sc.MAP_RANGE
    assert stored.max() <= min(1.0, grid.max()) + 0.5 / 255 and stored.min() >= grid.min() - 0.5 / 255
