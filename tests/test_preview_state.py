"""The preview draws with the material's render state as Unity does: blend, zwrite and the
Transparent queue's back-to-front order (issue 7, item 10), and cull (item 13)."""

from __future__ import annotations

import numpy as np

from customlit.compile.pipeline import compile_graph
from customlit.graph.loader import load_graph_text
from customlit.render.preview import Renderer, scene_keywords
from customlit.render.scene_yaml import load_scene
from customlit.targets.urp import urp_output

BACKGROUND = np.array([0.1, 0.3, 0.6], dtype=np.float32)
# Unlit, so a pixel is exactly BaseColor: red in front of z = 0 and blue behind it.
GLASS = """\
customlit: 1
shader: Test/Glass
lighting: {model: unlit}
surface: {blend: BLEND, zwrite: ZWRITE}
inputs:
  BaseColor: "lerp(float3(0.1, 0.2, 0.9), float3(0.9, 0.2, 0.1), step(0.0, positionWS.z))"
  Alpha: 0.4
"""
RED, BLUE, ALPHA = np.array([0.9, 0.2, 0.1]), np.array([0.1, 0.2, 0.9]), 0.4


def glass(blend: str = "alpha", zwrite: bool = False):
    text = GLASS.replace("BLEND", blend).replace("ZWRITE", "true" if zwrite else "false")
    return compile_graph(load_graph_text(text, f"glass_{blend}.yaml"))


def two_spheres(write, front_first: bool, background=BACKGROUND):
    """A small sphere at z = +0.5 in front of a large one at z = -1.5, seen along -Z, the small
    one inside the large one's silhouette; no lights, no ground, a flat background."""
    front = "{type: sphere, radius: 0.4, translate: [0, 0, 0.5]}"
    back = "{type: sphere, radius: 1.0, translate: [0, 0, -1.5]}"
    meshes = f"[{front}, {back}]" if front_first else f"[{back}, {front}]"
    text = (f"customlit_scene: 1\nmesh: {meshes}\ncamera: {{position: [0, 0, 4], target: [0, 0, 0], fov: 35}}\n"
            f"background: {[float(c) for c in background]}\ntonemap: none\n")
    return load_scene(str(write(f"spheres_{front_first}_{background[0]}.yaml", text)))


def test_shader_and_preview_share_the_blend_factors():
    assert "Blend SrcAlpha OneMinusSrcAlpha" in urp_output(glass("alpha")).shader
    assert "Blend One OneMinusSrcAlpha" in urp_output(glass("premultiply")).shader


def test_alpha_blended_surfaces_blend_over_what_is_behind_back_to_front(write):
    """Centre pixels see the red sphere over the blue one over the background: with URP's
    SrcAlpha/OneMinusSrcAlpha, back to front, a*red + (1-a)*(a*blue + (1-a)*bg), whichever order
    the scene lists the meshes in; a pixel of the large sphere alone is a*blue + (1-a)*bg."""
    over_bg = ALPHA * BLUE + (1 - ALPHA) * BACKGROUND
    both = ALPHA * RED + (1 - ALPHA) * over_bg
    cg = glass()
    for front_first in (True, False):
        scene = two_spheres(write, front_first)
        r = Renderer(scene, (64, 64))
        hdr = r.render(cg, scene_keywords(scene)).hdr
        np.testing.assert_allclose(hdr[30:34, 30:34], np.broadcast_to(both, (4, 4, 3)), atol=1e-5)
        np.testing.assert_allclose(hdr[32, 18], over_bg, atol=1e-5)  # the large sphere only
        np.testing.assert_allclose(hdr[1, 1], BACKGROUND, atol=1e-6)
        # The opaque form of the same graph shows the front sphere's colour as is.
        opaque = r.render(glass("opaque", True), scene_keywords(scene)).hdr
        np.testing.assert_allclose(opaque[30:34, 30:34], np.broadcast_to(RED, (4, 4, 3)), atol=1e-6)
        assert np.abs(opaque - hdr).max() > 0.2


def test_transparent_surfaces_with_zwrite_hide_what_is_drawn_after_them_only(write):
    """ZWrite On in the Transparent queue: sorted back to front, the far sphere is drawn first,
    so the near one still blends over it (the same colour as with ZWrite Off)."""
    scene = two_spheres(write, True)
    r = Renderer(scene, (64, 64))
    on = r.render(glass("alpha", True), scene_keywords(scene)).hdr
    off = r.render(glass("alpha", False), scene_keywords(scene)).hdr
    np.testing.assert_allclose(on, off, atol=1e-6)


def test_additive_and_premultiplied_blends_follow_the_shader_factors(write):
    """Additive adds onto what is behind; premultiply keeps (1 - alpha) of it. Measured on the
    destination side (two backgrounds), so the test holds whatever colour the fragment returns."""
    weight = {"One": 1.0, "SrcAlpha": ALPHA}
    bg2 = np.array([0.5, 0.05, 0.2], dtype=np.float32)
    for blend, dst_weight in (("additive", 1.0), ("premultiply", 1.0 - ALPHA), ("alpha", 1.0 - ALPHA)):
        cg = glass(blend)
        src, dst = cg.graph.surface.blend_factors
        one = [Renderer(two_spheres(write, True, bg), (64, 64)).render(cg, frozenset()).hdr for bg in (BACKGROUND, bg2)]
        # The large sphere alone over each background: only the destination term differs.
        np.testing.assert_allclose(one[0][32, 18] - one[1][32, 18], dst_weight * (BACKGROUND - bg2), atol=1e-5)
        if blend == "additive":
            np.testing.assert_allclose(one[0][32, 32], weight[src] * (RED + BLUE) + BACKGROUND, atol=1e-5)


def test_cull_off_on_a_double_sided_mesh_draws_each_pixel_once(write):
    """The cloth sheet is double-sided (a back face per triangle, for one-sided culling); a
    `cull: off` material draws both faces of every triangle itself, so it gets the single-sided
    form. Seen from the front it must render exactly like `cull: back` (without shadows: with them
    the caster's normal bias legitimately differs on fold flanks turned away from the light, where
    a cull-off caster draws the front triangle's back). Drawing both copies z-fought: speckles and
    moire over most of the sheet."""
    from conftest import ROOT

    scene = load_scene(str(ROOT / "scenes" / "cloth.yaml"))
    assert scene.objects[0].params["double_sided"]
    text = (ROOT / "graphs" / "lit.yaml").read_text()
    back = compile_graph(load_graph_text(text, "lit.yaml"))
    off = compile_graph(load_graph_text(text.replace("lighting: {model: lit}",
                                                     "lighting: {model: lit}\nsurface: {cull: off}"), "lit.yaml"))
    r = Renderer(scene, (160, 160))
    _n, pos = r.render_debug(back, frozenset(), "normal")
    sheet = pos[..., 3] > 0.5
    assert sheet.mean() > 0.3
    unshadowed = scene_keywords(scene) - {"_MAIN_LIGHT_SHADOWS"}
    np.testing.assert_array_equal(r.render(off, unshadowed).hdr, r.render(back, unshadowed).hdr)
    kws = scene_keywords(scene)
    diff = np.abs(r.render(off, kws).hdr - r.render(back, kws).hdr).max(axis=2)
    # Measured on llvmpipe: 2.7 % of the sheet's pixels; drawing both copies z-fought on 53 %.
    assert (diff[sheet] > 1e-3).mean() < 0.05, (diff[sheet] > 1e-3).mean()


def test_only_double_sided_meshes_lose_faces_under_cull_off():
    from customlit.render import meshes

    cards = meshes.hair_cards(count=3)
    single = cards.for_cull("off")
    assert single.triangle_count * 2 == cards.triangle_count and not single.doubled.any()
    assert cards.for_cull("back") is cards and cards.for_cull("front") is cards
    moved = meshes.transform(cards, np.diag([1.0, 1.0, -1.0, 1.0]))  # mirrored: the marks travel
    assert moved.for_cull("off").triangle_count == single.triangle_count
    one = meshes.hair_cards(count=3, double_sided=False)
    assert one.for_cull("off") is one
