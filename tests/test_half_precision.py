"""Half precision, emulated (issue 21 item 2): the binary16 rounding run on the GL context
against numpy's float16, and every model probed with ``precision="half"`` on its adversarial set
(under a bright light, where half overflows first) stays finite; the float probe is unchanged."""

from __future__ import annotations

import numpy as np
import pytest

import customlit
from conftest import ROOT
from customlit.emit.glsl_half import round_helper
from customlit.render.context import fullscreen_triangle, gl_context

_VS = "#version 330 core\nin vec2 p;\nvoid main() { gl_Position = vec4(p, 0.0, 1.0); }\n"
# Each channel goes through another overload: float, vec2 (two channels) and vec3.
_FS = """
uniform sampler2D d; out vec4 o;
void main()
{
    vec4 v = texelFetch(d, ivec2(gl_FragCoord.xy), 0);
    o = vec4(cl_h(v.x), cl_h(v.yz), cl_h(vec3(v.w, v.x, v.y)).x);
}
"""


def _round_on_gpu(values: np.ndarray) -> np.ndarray:
    ctx = gl_context()
    n, width = len(values), 256
    height = (n + width - 1) // width
    data = np.zeros((width * height, 4), np.float32)
    data[:n] = values[:, None]
    prog = ctx.program(vertex_shader=_VS, fragment_shader="#version 330 core\n" + round_helper() + _FS)
    tex = ctx.texture((width, height), 4, data.tobytes(), dtype="f4")
    target = ctx.texture((width, height), 4, dtype="f4")
    fbo = ctx.framebuffer(color_attachments=[target])
    try:
        tex.filter = (ctx.NEAREST, ctx.NEAREST)
        tex.use(0)
        prog["d"].value = 0
        fbo.use()
        ctx.viewport = (0, 0, width, height)
        ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE | ctx.BLEND)
        fullscreen_triangle(prog).render()
        return np.frombuffer(target.read(), np.float32).reshape(-1, 4)[:n].copy()
    finally:
        for obj in (fbo, target, tex, prog):
            obj.release()


def _same_bits(got: np.ndarray, want: np.ndarray) -> np.ndarray:
    return (got.view(np.uint32) == want.view(np.uint32)) | (np.isnan(got) & np.isnan(want))


LIMITS = {
    "largest finite": 65504.0, "just under the tie": np.nextafter(np.float32(65520.0), np.float32(0)),
    "tie above 65504 -> Inf": 65520.0, "overflow": 1e6, "-overflow": -70000.0, "Inf": np.inf, "-Inf": -np.inf,
    "NaN": np.nan, "smallest subnormal 2^-24": 2.0 ** -24, "tie 2^-25 -> 0": 2.0 ** -25,
    "above the tie 2^-25": 2.0 ** -25 * 1.0001, "tie 3*2^-25 -> 2^-23": 3 * 2.0 ** -25,
    "smallest normal 2^-14": 2.0 ** -14, "under 2^-14": 2.0 ** -14 * (1 - 2.0 ** -12),
    "tie 1 + 2^-11 -> 1": 1 + 2.0 ** -11, "tie 1 + 3*2^-11 -> 1 + 2^-9": 1 + 3 * 2.0 ** -11,
    "-0": -0.0, "float32 subnormal": 2.0 ** -149, "1/3": 1 / 3, "-0.1": -0.1,
}


@pytest.mark.parametrize("name", list(LIMITS))
def test_rounding_matches_numpy_float16_at_the_limits(name):
    v = np.array([LIMITS[name]], np.float32)
    with np.errstate(over="ignore"):
        want = v.astype(np.float16).astype(np.float32)
    got = _round_on_gpu(v)
    for c in range(4):
        assert _same_bits(got[:, c], want).all(), (name, got[0], want[0])


def test_rounding_matches_numpy_float16_over_the_whole_range():
    """2·10^5 values spread over 2^-45 .. 2^22 in magnitude, both signs: every result bit for bit."""
    rng = np.random.default_rng(21)
    v = (rng.choice([-1.0, 1.0], 200_000) * np.exp2(rng.uniform(-45, 22, 200_000))).astype(np.float32)
    with np.errstate(over="ignore"):
        want = v.astype(np.float16).astype(np.float32)
    got = _round_on_gpu(v)
    for c in range(4):
        bad = ~_same_bits(got[:, c], want)
        assert not bad.any(), (c, v[bad][:5], got[bad, c][:5], want[bad][:5])


def _mirrored_highlight(loh: float, light: float) -> dict[str, np.ndarray]:
    """A smooth metal with H = N and L.H = ``loh``: GGX's peak times the 1/max(0.1, LoH²) of
    URP's visibility, the largest specular lit computes (~6e4 / LoH² per unit of light)."""
    a = np.arccos(loh)
    return {"N": np.array([[0.0, 0.0, 1.0]]), "V": np.array([[np.sin(a), 0.0, np.cos(a)]]),
            "L": np.array([[-np.sin(a), 0.0, np.cos(a)]]), "light_color": np.full((1, 3), light),
            "attenuation": np.ones(1), "BaseColor": np.ones((1, 3)), "Metallic": np.ones(1),
            "Smoothness": np.ones(1)}


def test_lit_half_keeps_urps_specular_clamp():
    """As shipped, without URP's REAL_IS_HALF clamp, a light of 4 overflows half (the float value
    is 7.1e4); with it the half result is URP's clamp, 1000 x light, finite. Float keeps no clamp."""
    s = _mirrored_highlight(0.3, 4.0)
    lit = str(ROOT / "graphs" / "lit.yaml")
    f = customlit.probe(lit, s)
    h = customlit.probe(lit, s, precision="half")
    assert f[0, 0] > 65504.0  # the float value half cannot hold
    assert np.isfinite(h).all()
    np.testing.assert_allclose(h[0], (1000.0 - 2.0 ** -14) * 4.0 * 0.3, rtol=2e-3)  # spec x light x NoL


MODELS = [("lit", "test_probe_lit", "LIT"), ("hair", "test_hair", "HAIR"), ("cloth", "test_cloth", "CLOTH"),
          ("skin", "test_skin", "SKIN"), ("toon", "test_custom_lighting", "TOON")]


@pytest.mark.parametrize("light", [1.0, 8.0])
@pytest.mark.parametrize("model", [m[0] for m in MODELS])
def test_no_nan_or_inf_in_half_on_the_adversarial_set(model, light):
    import importlib

    _, module, graph = next(m for m in MODELS if m[0] == model)
    tests = importlib.import_module(module)
    s = {k: np.asarray(v) for k, v in tests.adversarial_samples().items()}
    s["light_color"] = s["light_color"] * light
    h = customlit.probe(getattr(tests, graph), s, precision="half")
    bad = ~np.isfinite(h).all(axis=1)
    assert not bad.any(), (int(bad.sum()), np.argwhere(bad)[:5].ravel())


def _half_option(graph: str, precision: str = "half", **options):
    """A sample graph with ``precision: half`` (and other model options) in its lighting block."""
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph_text

    path = ROOT / "graphs" / f"{graph}.yaml"
    opts = ", ".join(f"{k}: {v}" for k, v in {**options, "precision": precision}.items())
    block = f"lighting: {{model: {graph}, options: {{{opts}}}}}"
    text = path.read_text().replace(f"lighting: {{model: {graph}}}", block)
    assert opts in text
    return compile_graph(load_graph_text(text, str(path)), "urp17")


HALF_OPTION_CASES = [("lit", {}), ("hair", {}), ("skin", {}), ("cloth", {}), ("cloth", {"visibility": "charlie"}),
                     ("cloth", {"sheen": "zeltner"})]


@pytest.mark.parametrize("light", [1.0, 8.0])
@pytest.mark.parametrize("case", range(len(HALF_OPTION_CASES)))
def test_precision_half_option_is_finite_and_never_collapses(case, light):
    """The model declared half throughout (as a mobile author does for speed), probed in half:
    finite, and never 0 where float is not (hair's R lobe at phi = pi, skin's GGX peak)."""
    import importlib

    model, options = HALF_OPTION_CASES[case]
    module = next(m[1] for m in MODELS if m[0] == model)
    tests = importlib.import_module(module)
    s = {k: np.asarray(v) for k, v in tests.adversarial_samples().items()}
    s["light_color"] = s["light_color"] * light
    h = customlit.probe(_half_option(model, **options), s, precision="half")
    assert np.isfinite(h).all(), np.argwhere(~np.isfinite(h).all(axis=1))[:5].ravel()
    f = customlit.probe(_half_option(model, "float", **options), s)
    collapsed = (np.abs(h).max(axis=1) == 0) & (np.abs(f).max(axis=1) > 1e-3)
    assert not collapsed.any(), np.argwhere(collapsed)[:5].ravel()


def test_cloth_zeltner_as_shipped_stays_finite_on_random_samples_in_half():
    """URP's half3 view vector can be 1 + 2^-11 long: N.V above 1 made the LTC fit's sqrt(1 - NoV)
    NaN until the setup clamped NoV to 1 (4 of these 10^5 samples)."""
    from test_cloth import random_samples, variant

    h = customlit.probe(variant(sheen="zeltner"), random_samples(100_000), precision="half")
    assert np.isfinite(h).all()


def test_hair_r_lobe_at_phi_pi_in_half():
    """Light straight behind the strand's projection (phi = pi), rough hair: float's R lobe has
    width r^2 sqrt(2) 0.005 there; in half 1 + 1e-4 rounds to 1 and the lobe collapsed to 0."""
    from test_hair import HAIR

    s = {"N": np.array([[0.0, 0.0, 1.0]]), "T": np.array([[0.0, 1.0, 0.0]]),
         "V": np.array([[0.0, 0.0, 1.0]]), "L": np.array([[0.0, 0.0, -1.0]]),
         "light_color": np.ones((1, 3)), "attenuation": np.ones(1), "BaseColor": np.ones((1, 3)),
         "Smoothness": np.array([0.2])}
    f = customlit.probe(HAIR, s)
    h = customlit.probe(_half_option("hair"), s, precision="half")
    assert np.isfinite(h).all() and f.max() > 0
    np.testing.assert_allclose(h, f, rtol=0.05, atol=1e-3)


def test_preview_in_half_is_finite_close_to_float_and_not_float():
    """``preview --precision half`` runs the passes with half emulated: every pixel finite, the
    image within half's error of the float render, and not the float render itself."""
    from customlit.render.preview import Renderer, render_graph
    from customlit.render.scene_yaml import load_scene

    scene = str(ROOT / "scenes" / "sphere.yaml")
    lit = str(ROOT / "graphs" / "lit.yaml")
    renderer = Renderer(load_scene(scene), (64, 64))
    f = render_graph(lit, scene, (64, 64), renderer=renderer).hdr
    renderer.precision = "half"
    h = render_graph(lit, scene, (64, 64), renderer=renderer).hdr
    assert np.isfinite(h).all()
    assert not np.array_equal(f, h)
    np.testing.assert_allclose(h, f, rtol=2e-2, atol=2e-3)


def test_probe_cli_precision_half_matches_the_api(tmp_path):
    from customlit.cli import main

    s = _mirrored_highlight(0.5, 2.0)
    np.savez(tmp_path / "in.npz", **s)
    lit = str(ROOT / "graphs" / "lit.yaml")
    assert main(["probe", lit, "--inputs", str(tmp_path / "in.npz"), "--out", str(tmp_path / "out.npy"),
                 "--precision", "half"]) == 0
    np.testing.assert_array_equal(np.load(tmp_path / "out.npy"), customlit.probe(lit, s, precision="half"))
    assert not np.array_equal(np.load(tmp_path / "out.npy"), customlit.probe(lit, s))


def test_precision_half_option_declares_the_model_half_and_compiles():
    """The shipped HLSL of ``precision: half`` says half where the model's source says float (the
    shared light loop keeps its types), and it compiles, GLSL and HLSL, against the URP stub."""
    from customlit.check import check_graph
    from customlit.targets.urp import lighting_include

    cg = _half_option("hair")
    text = lighting_include(cg)
    assert "half CL_HairGaussian(half width, half x)" in text
    assert "float CL_HairGaussian" not in text
    assert "float CL_HairGaussian(float width, float x)" in lighting_include(_half_option("hair", "float"))
    compiled, failures = check_graph(cg, "default")
    assert compiled > 0 and not failures, failures[:1]


@pytest.mark.parametrize("model", [m[0] for m in MODELS])
def test_indirect_in_half_is_finite_and_close_to_float(model):
    import importlib

    module, graph = next((m[1], m[2]) for m in MODELS if m[0] == model)
    tests = importlib.import_module(module)
    s = {k: v for k, v in tests.adversarial_samples().items() if k not in ("L", "light_color", "attenuation")}
    sh = np.random.default_rng(21).uniform(0.0, 1.0, (9, 3))
    f = customlit.probe(getattr(tests, graph), s, indirect=True, sh=sh, env_color=(0.5, 0.5, 0.5))
    h = customlit.probe(getattr(tests, graph), s, indirect=True, sh=sh, env_color=(0.5, 0.5, 0.5), precision="half")
    assert np.isfinite(h).all()
    assert np.abs(h - f).max() <= 2e-2 * max(np.abs(f).max(), 1e-3)
