"""What ``watch`` skips on a save, and that skipping changes no pixel (issue 22 item 3).

Behaviour only: the speed itself is measured by bench/runtime.py, never asserted here.
"""

from __future__ import annotations

import numpy as np

from conftest import ROOT
from customlit.graph.loader import load_graph_text
from customlit.render.preview import Renderer, scene_keywords
from customlit.render.scene import load_scene
from customlit.targets.compile import compile_graph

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
