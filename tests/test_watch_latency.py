"""What ``watch`` skips on a save, and that skipping changes no pixel (issue 22 item 3).

Behaviour only: the speed itself is measured by bench/runtime.py, never asserted here.
"""

from __future__ import annotations

import numpy as np

from conftest import ROOT
from customlit.compile.pipeline import compile_graph
from customlit.graph.loader import load_graph_text
from customlit.render.preview import Renderer, scene_keywords
from customlit.render.scene_yaml import load_scene

LIT = (ROOT / "graphs" / "lit.yaml").read_text()
SPHERE = ROOT / "scenes" / "sphere.yaml"
SIZE = (48, 48)


def _compiled(text: str, path: str):
    return compile_graph(load_graph_text(text, path), "urp17")


def _smoothness(k: float) -> str:
    return LIT.replace("Smoothness: _Smoothness", f'Smoothness: "_Smoothness * {k}"')


def _reusing_renderer() -> Renderer:
    r = Renderer(load_scene(SPHERE), SIZE)
    r.reuse_shadow_map = True
    return r


def test_a_save_that_changes_only_the_colour_code_keeps_the_shadow_map(tmp_path):
    r = _reusing_renderer()
    path = str(tmp_path / "g.yaml")
    first = r.render(_compiled(_smoothness(0.5), path), scene_keywords(r.scene))
    assert r.shadow_reuse.drawn == 1
    edited = _compiled(_smoothness(0.25), path)
    frame = r.render(edited, scene_keywords(r.scene))
    assert r.shadow_reuse.drawn == 1 and frame.main_shadow is first.main_shadow
    # The reused map draws what a fresh renderer that draws its own map does.
    fresh = Renderer(load_scene(SPHERE), SIZE).render(edited, scene_keywords(r.scene))
    assert np.array_equal(frame.hdr, fresh.hdr)
    assert not np.array_equal(frame.hdr, first.hdr)  # the edit did reach the picture


def test_a_change_the_casters_see_draws_the_map_again(tmp_path):
    r = _reusing_renderer()
    path = str(tmp_path / "g.yaml")
    kws = scene_keywords(r.scene)
    r.render(_compiled(LIT, path), kws)
    # Alpha clipping: the ShadowCaster program's text changes.
    clipped = LIT.replace("lighting: {model: lit}", "lighting: {model: lit}\nsurface: {alpha_clip: true}")
    r.render(_compiled(clipped, path), kws)
    assert r.shadow_reuse.drawn == 2
    # A property value the casters' uniforms take (same program text).
    r.render(_compiled(clipped.replace("[0.8, 0.3, 0.2, 1]", "[0.8, 0.3, 0.2, 0.25]"), path), kws)
    assert r.shadow_reuse.drawn == 3
    # Another time: vertex animation reads _Time.
    r.time += 1.0
    r.render(_compiled(clipped, path), kws)
    assert r.shadow_reuse.drawn == 4
    # Shadows off, then on again.
    assert r.render(_compiled(clipped, path), kws - {"_MAIN_LIGHT_SHADOWS"}).main_shadow is None
    r.render(_compiled(clipped, path), kws)
    assert r.shadow_reuse.drawn == 5


def test_a_renderer_draws_every_shadow_map_unless_asked():
    r = Renderer(load_scene(SPHERE), SIZE)
    cg = compile_graph(load_graph_text(LIT, "lit.yaml"), "urp17")
    a, b = r.render(cg, scene_keywords(r.scene)), r.render(cg, scene_keywords(r.scene))
    assert not r.reuse_shadow_map and r.shadow_reuse.drawn == 0
    assert a.main_shadow is not b.main_shadow


# ---- the graph's numbers as uniforms (render/lifted_constants.py) -----------------------------

FRAGMENT = """\
uniform float _Gain;
// ---- <graph> ----
float CL_Helper(float x)
{
    return x * 2.5e-1 + .5;  // 0.75 in a comment stays
}

CustomLitSurface CL_Surface(CustomLitFragment IN)
{
    const float k = 0.25;
#if defined(X) && X > 1.5
    float v = vUV0.x * 1.0f + float(3) + 1e3;
#endif
    surface.Smoothness = _Gain * 0.7 + CL_Helper(k);
    return surface;
}

in vec4 vUV0;
out vec4 outColor;
void main() { outColor = vec4(0.5); }
"""


def test_the_graph_section_s_float_literals_become_one_uniform_array():
    from customlit.render.lifted_constants import lift_stage

    lifted = lift_stage(FRAGMENT, "fragment")
    assert lifted.values == (0.25, 0.5, 1.0, 1000.0, 0.7)
    text = lifted.text
    assert "uniform float CL_LiftedFragment[5];\n// ---- <graph> ----" in text
    assert "return x * CL_LiftedFragment[0] + CL_LiftedFragment[1];  // 0.75 in a comment stays" in text
    assert "float v = vUV0.x * CL_LiftedFragment[2] + float(3) + CL_LiftedFragment[3];" in text
    assert "surface.Smoothness = _Gain * CL_LiftedFragment[4] + CL_Helper(k);" in text
    # Constant by GLSL's rules: const initialisers and preprocessor lines; ints and names untouched.
    assert "const float k = 0.25;" in text and "#if defined(X) && X > 1.5" in text
    # After the graph's functions: the stage's own code is left as printed.
    assert text.endswith("in vec4 vUV0;\nout vec4 outColor;\nvoid main() { outColor = vec4(0.5); }\n")
    assert lift_stage("void main() { x = 0.5; }", "vertex").text == "void main() { x = 0.5; }"


def _linked(r: Renderer) -> set[int]:
    """The programs the renderer has linked (by identity; their order is the LRU's)."""
    return {id(p) for p in r._linked.programs()}


def _lifting_renderer() -> Renderer:
    r = _reusing_renderer()
    r.lift_constants = True
    return r


def test_a_save_that_changes_only_numbers_draws_with_the_program_linked_before(tmp_path):
    r = _lifting_renderer()
    path = str(tmp_path / "g.yaml")
    kws = scene_keywords(r.scene)
    first = r.render(_compiled(_smoothness(0.5), path), kws)
    linked = _linked(r)
    edited = _compiled(_smoothness(0.25), path)
    frame = r.render(edited, kws)
    assert _linked(r) == linked  # nothing linked again
    assert r.shadow_reuse.drawn == 1
    # The same picture as the literal text draws, to float32 rounding of the folded constants.
    plain = Renderer(load_scene(SPHERE), SIZE).render(edited, kws)
    np.testing.assert_allclose(frame.hdr, plain.hdr, rtol=1e-5, atol=1e-6)
    assert np.abs(frame.hdr - first.hdr).max() > 1e-3  # the new number did reach the picture
    # A structural edit is new text: linked.
    r.render(_compiled(LIT.replace("Smoothness: _Smoothness", 'Smoothness: "_Smoothness * _Metallic"'), path), kws)
    assert len(_linked(r)) == len(linked) + 1


def test_a_number_the_shadow_casters_read_draws_the_map_again(tmp_path):
    r = _lifting_renderer()
    path = str(tmp_path / "g.yaml")
    kws = scene_keywords(r.scene)
    clip = LIT.replace("lighting: {model: lit}", "lighting: {model: lit}\nsurface: {alpha_clip: true}")
    lo, hi = (clip + f"  AlphaClip: {t}\n" for t in ("0.25", "0.75"))
    r.render(_compiled(lo, path), kws)
    casters = _linked(r)
    r.render(_compiled(hi, path), kws)
    assert _linked(r) == casters and r.shadow_reuse.drawn == 2


def test_half_precision_draws_the_literal_text(tmp_path):
    r = _lifting_renderer()
    r.precision = "half"
    r.render(_compiled(_smoothness(0.5), str(tmp_path / "g.yaml")), scene_keywords(r.scene))
    assert not any("CL_Lifted" in name for prog in r._linked.programs() for name in prog)


# ---- tone mapping the changed pixels only (render/changed_pixels.py) --------------------------

def test_a_save_tone_maps_only_the_pixels_it_changed_and_writes_the_same_bytes(tmp_path):
    from customlit.render.changed_pixels import ChangedPixelToneMap
    from customlit.render.tonemap import apply_tonemap

    r = _lifting_renderer()
    path = str(tmp_path / "g.yaml")
    kws = scene_keywords(r.scene)
    tm = ChangedPixelToneMap()
    frames = [r.render(_compiled(_smoothness(k), path), kws).hdr for k in (0.5, 0.25)]
    for hdr in frames:
        np.testing.assert_array_equal(tm.rgb8(hdr, "aces", 0.8), apply_tonemap(hdr, "aces", 0.8))
    changed = int(np.any(frames[0] != frames[1], axis=2).sum())
    assert 0 < tm.mapped == changed < SIZE[0] * SIZE[1]  # the sky kept its bytes
    # A NaN is mapped (magenta) every time; other settings map the whole frame again.
    bad = frames[1].copy()
    bad[0, 0] = np.nan
    np.testing.assert_array_equal(tm.rgb8(bad, "aces", 0.8), apply_tonemap(bad, "aces", 0.8))
    assert tm.rgb8(bad, "aces", 0.8)[0, 0].tolist() == [255, 0, 255] and tm.mapped == 1
    np.testing.assert_array_equal(tm.rgb8(bad, "neutral", 0.8), apply_tonemap(bad, "neutral", 0.8))
    assert tm.mapped == SIZE[0] * SIZE[1]


# ---- the watch command end to end ------------------------------------------------------------

def test_watch_redraws_on_a_scene_save_and_a_graph_save_as_preview_draws_them(run_cli, write, tmp_path):
    import threading
    import time

    from PIL import Image

    graph = write("g.yaml", _smoothness(0.5))
    scene = write("s.yaml", SPHERE.read_text())
    out = tmp_path / "w.png"
    pngs: list[bytes] = []

    def next_png(before: int | None) -> None:
        deadline = time.time() + 120
        while time.time() < deadline:
            if out.exists() and out.stat().st_mtime_ns != before:
                pngs.append(out.read_bytes())
                return
            time.sleep(0.02)

    def edit() -> None:
        next_png(None)
        stamp = out.stat().st_mtime_ns
        scene.write_text(SPHERE.read_text().replace("intensity: 2.0", "intensity: 0.5"))
        next_png(stamp)
        stamp = out.stat().st_mtime_ns
        graph.write_text(_smoothness(0.125))
        next_png(stamp)

    t = threading.Thread(target=edit)
    t.start()
    code, stdout, err = run_cli("watch", graph, "--scene", scene, "--out", out, "--size", 48, 48, "--renders", 3)
    t.join()
    assert code == 0, err
    assert stdout.count("rendered") == 3 and len(pngs) == 3
    assert pngs[0] != pngs[1] != pngs[2]
    code, _, err = run_cli("preview", graph, "--scene", scene, "--out", tmp_path / "p.png", "--size", 48, 48)
    assert code == 0, err
    watched, previewed = (np.asarray(Image.open(p), dtype=int) for p in (out, tmp_path / "p.png"))
    assert np.abs(watched - previewed).max() <= 1  # the lifted numbers: float32 rounding at most
