"""The preview's shadows against URP's: each soft-shadow filter, the fade band and soft
additional-light shadows, pixel by pixel against the numpy references of
``customlit.reference.shadows`` (computed from the preview's own shadow maps)."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import ROOT
from customlit.compile.pipeline import compile_graph
from customlit.errors import CustomLitError
from customlit.graph.loader import load_graph
from customlit.reference import shadows as ref
from customlit.render.preview import Renderer, scene_keywords
from customlit.render.scene_yaml import load_scene
from customlit.render.urp_lights import soft_quality

LIT = compile_graph(load_graph(str(ROOT / "graphs" / "lit.yaml")))
SIZE = (96, 96)


def scene_text(name: str, *replacements: tuple[str, str]) -> str:
    text = (ROOT / "scenes" / name).read_text()
    for old, new in replacements:
        assert old in text, old
        text = text.replace(old, new)
    return text


def main_shadow_scene(write, mode: str, extra: str = "", distance: float = 50.0):
    """shadow_test.yaml with the main light's shadow ``mode`` and shadow settings ``extra``; a
    long shadow distance keeps the fade out of the filter tests."""
    text = scene_text("shadow_test.yaml", ("shadows: hard", f"shadows: {mode}"),
                      ("distance: 8}", f"distance: {distance}{extra}}}"))
    return load_scene(str(write("shadows.yaml", text)))


def depth_of(texture) -> np.ndarray:
    return np.frombuffer(texture.read(), dtype="f4").reshape(texture.height, texture.width).astype(np.float64)


def main_shadow_and_reference(scene, keywords=None):
    """The preview's main-light attenuation on the surfaces drawn, and URP's filter (with the
    fade) evaluated in numpy on the same shadow map at the same world positions."""
    kws = scene_keywords(scene) if keywords is None else keywords
    r = Renderer(scene, SIZE)
    value, pos = r.render_debug(LIT, kws, "main_shadow")
    sm = r.main_shadow(LIT, kws)
    drawn = pos[..., 3] > 0.5
    p = pos[drawn][:, :3].astype(np.float64)
    coord = (np.c_[p, np.ones(len(p))] @ np.asarray(sm.world_to_shadow).T)[:, :3]
    light = scene.main_light
    quality = soft_quality(light.shadow) if light.shadows == "soft" else 0.0
    realtime = ref.filtered_shadow(depth_of(sm.raw), coord, quality, light.shadow.strength)
    fade = ref.shadow_fade(np.linalg.norm(p - np.asarray(scene.camera.position), axis=1),
                           light.shadow.distance, light.shadow.fade_border)
    return value[drawn][:, 0].astype(np.float64), realtime + (1.0 - realtime) * fade


def assert_matches(got: np.ndarray, want: np.ndarray) -> None:
    err = np.abs(got - want)
    # GL allows 8 bits of sub-texel precision in the bilinear weights: 1/256 per tap at most. A
    # few pixels may differ by a whole tap: the depth compare of a surface against its own caster
    # texel flips with float32 versus float64 rounding.
    outliers = (err > 2e-2).mean()
    assert np.percentile(err, 99) < 4e-3 and outliers < 2e-3, (np.percentile(err, 99), outliers)


def test_tent_reference_weights_sum_to_one_and_mirror():
    for n in (1, 2, 3):
        off = np.linspace(-0.5, 0.5, 11)
        w = ref.tent_texel_weights(off, n)
        assert np.allclose(w.sum(-1), 1.0, atol=1e-12)
        assert np.allclose(w, ref.tent_texel_weights(-off, n)[:, ::-1], atol=1e-12)
    # Centred, the 5x5 tent's texels weigh 0.125, 1, 2, 2, 1, 0.125 of its area 6.25.
    assert np.allclose(ref.tent_texel_weights(0.0, 2) * 6.25, [0.125, 1, 2, 2, 1, 0.125])


@pytest.mark.parametrize("mode,quality", [("hard", None), ("soft", "low"), ("soft", "medium"), ("soft", "high")])
def test_main_light_filter_matches_urp_per_quality(write, mode, quality):
    extra = f", soft_quality: {quality}" if quality else ""
    scene = main_shadow_scene(write, mode, extra)
    got, want = main_shadow_and_reference(scene)
    penumbra = (want > 0.02) & (want < 0.98)
    assert penumbra.sum() > 50 and (want < 0.02).sum() > 200
    assert_matches(got, want)


@pytest.mark.parametrize("keyword,quality", [("_SHADOWS_SOFT_LOW", 1.0), ("_SHADOWS_SOFT_HIGH", 3.0)])
def test_quality_keywords_fix_the_filter_whatever_the_light_says(write, keyword, quality):
    # URP's static-branch platforms: the keyword, not shadowParams.y, picks the filter.
    scene = main_shadow_scene(write, "soft", ", soft_quality: medium")
    kws = (scene_keywords(scene) - {"_SHADOWS_SOFT"}) | {keyword}
    got, _ = main_shadow_and_reference(scene, kws)
    r = Renderer(scene, SIZE)
    _v, pos = r.render_debug(LIT, kws, "main_shadow")
    sm = r.main_shadow(LIT, kws)
    p = pos[pos[..., 3] > 0.5][:, :3].astype(np.float64)
    coord = (np.c_[p, np.ones(len(p))] @ np.asarray(sm.world_to_shadow).T)[:, :3]
    assert_matches(got, ref.filtered_shadow(depth_of(sm.raw), coord, quality))


def test_quality_is_encoded_as_urp_does():
    from customlit.render.scene import ShadowSettings

    assert [soft_quality(ShadowSettings(soft_quality=q)) for q in ("low", "medium", "high")] == [1.0, 2.0, 3.0]
    assert ShadowSettings().soft_quality == "medium"  # the URP asset's default


def test_penumbra_widens_with_the_quality(write):
    """A rendered shadowed sphere: the penumbra on the ground grows with the filter's footprint
    (hard: one bilinear texel, low: 2, medium: the 5-texel tent, high: 7)."""
    widths = {}
    for q in ("hard", "low", "medium", "high"):
        scene = main_shadow_scene(write, "hard" if q == "hard" else "soft",
                                  "" if q == "hard" else f", soft_quality: {q}")
        r = Renderer(scene, (128, 128))
        frame = r.render(LIT, scene_keywords(scene))
        value, _pos = r.render_debug(LIT, scene_keywords(scene), "main_shadow")
        widths[q] = int(((value[..., 0] > 0.02) & (value[..., 0] < 0.98)).sum())
        assert np.isfinite(frame.hdr).all()
    assert widths["hard"] < widths["low"] < widths["medium"] < widths["high"], widths


def test_fade_band_is_urp_default_and_matches_numpy(write):
    # Shadow distance 4.5 m: the ground behind the sphere (3.5..6 m from the camera) is in the band.
    scene = main_shadow_scene(write, "hard", distance=4.5)
    assert scene.main_light.shadow.fade_border == 0.2
    got, want = main_shadow_and_reference(scene)
    assert ((want > 0.05) & (want < 0.95)).sum() > 100
    assert_matches(got, want)


@pytest.mark.parametrize("border", [0.0, 0.5])
def test_fade_border_setting(write, border):
    scene = main_shadow_scene(write, "hard", f", fade_border: {border}", distance=4.5)
    got, want = main_shadow_and_reference(scene)
    assert_matches(got, want)


def test_fade_border_is_checked(write):
    text = scene_text("shadow_test.yaml", ("distance: 8}", "distance: 8, fade_border: 1.5}"))
    with pytest.raises(CustomLitError) as exc:
        load_scene(str(write("bad.yaml", text)))
    assert "fade_border" in str(exc.value) and exc.value.pos.line == 12
    text = scene_text("lights.yaml", ("near_plane: 0.1}", "near_plane: 0.1, fade_border: 0.3}"))
    with pytest.raises(CustomLitError) as exc:
        load_scene(str(write("bad2.yaml", text)))
    assert "main light" in exc.value.format()


@pytest.mark.parametrize("quality", ["low", "medium", "high"])
def test_soft_additional_light_shadows_filter_as_urp(write, quality):
    text = scene_text("lights.yaml", ("shadows: hard", "shadows: soft"),
                      ("near_plane: 0.1}", f"near_plane: 0.1, soft_quality: {quality}}}"))
    scene = load_scene(str(write("lights.yaml", text)))
    kws = scene_keywords(scene)
    r = Renderer(scene, SIZE)
    value, pos = r.render_debug(LIT, kws, "additional_attenuation", index=1)
    atlas = r.additional_shadows(LIT, kws)
    depth = depth_of(atlas["texture"])
    drawn = pos[..., 3] > 0.5
    p = pos[drawn][:, :3].astype(np.float64)
    clip = np.c_[p, np.ones(len(p))] @ np.asarray(atlas["matrices"][atlas["first"][1]]).T
    coord = clip[:, :3] / clip[:, 3:4]
    inside = (coord[:, 0] > 0.02) & (coord[:, 0] < 0.98) & (coord[:, 1] > 0.02) & (coord[:, 1] < 0.98)
    light = scene.additional_lights[1]
    realtime = ref.filtered_shadow(depth, coord, soft_quality(light.shadow))
    fade = ref.shadow_fade(np.linalg.norm(p - np.asarray(scene.camera.position), axis=1),
                           light.shadow.distance, 0.2)
    want = realtime + (1.0 - realtime) * fade
    got = value[drawn][:, 1].astype(np.float64)
    assert ((want[inside] > 0.02) & (want[inside] < 0.98)).sum() > 20
    assert_matches(got[inside], want[inside])


# ---- cascades ---------------------------------------------------------------------------------

CASCADE_SCENE = """\
customlit_scene: 1
mesh:
  - {type: plane, size: 2, translate: [0, 1.2, -6], scale: [1.5, 1, 8]}
  - {type: sphere, radius: 0.4, translate: [-2, 0.6, 1.5]}
ground: {type: plane, size: 80, subdivisions: 8, albedo: [0.6, 0.6, 0.6]}
camera: {position: [0, 1.4, 5], target: [0, 0, -1], fov: 60}
lights:
  - type: directional
    intensity: 2.5
    direction: [0.3, -1.0, 0.1]
    shadows: MODE
    shadow: {resolution: 1024, distance: 40, CASCADES}
ambient: {color: [0.1, 0.1, 0.1]}
tonemap: none
background: [0.05, 0.05, 0.06]
"""


def cascade_scene(write, cascades: str, mode: str = "hard", sphere: bool = True):
    text = CASCADE_SCENE.replace("MODE", mode).replace("CASCADES", cascades)
    if not sphere:  # the caster plane's shadow alone
        text = text.replace("  - {type: sphere, radius: 0.4, translate: [-2, 0.6, 1.5]}\n", "")
    return load_scene(str(write("cascades.yaml", text)))


def cascaded_shadow_and_reference(scene, size=SIZE):
    """The preview's cascade index and main-light attenuation per drawn pixel, and URP's
    (ComputeCascadeIndex on the spheres, the filter on the atlas with that cascade's matrix)."""
    kws = scene_keywords(scene)
    assert "_MAIN_LIGHT_SHADOWS_CASCADE" in kws
    r = Renderer(scene, size)
    index, pos = r.render_debug(LIT, kws, "cascade_index")
    value, _ = r.render_debug(LIT, kws, "main_shadow")
    sm = r.main_shadow(LIT, kws)
    drawn = pos[..., 3] > 0.5
    p = pos[drawn][:, :3].astype(np.float64)
    centers = np.array([c for c, _r in sm.spheres] + [np.zeros(3)] * (4 - len(sm.spheres)))
    radii = np.array([rad * rad for _c, rad in sm.spheres] + [0.0] * (4 - len(sm.spheres)))
    want_index = ref.cascade_index(p, centers, radii)
    mats = np.array(sm.cascades + [np.zeros((4, 4))] * (5 - len(sm.cascades)))
    coord = np.einsum("nij,nj->ni", mats[want_index], np.c_[p, np.ones(len(p))])[:, :3]
    light = scene.main_light
    quality = soft_quality(light.shadow) if light.shadows == "soft" else 0.0
    realtime = ref.filtered_shadow(depth_of(sm.raw), coord, quality)
    fade = ref.shadow_fade(np.linalg.norm(p - np.asarray(scene.camera.position), axis=1),
                           light.shadow.distance, light.shadow.fade_border)
    return (index[drawn][:, 0], want_index, value[drawn][:, 0].astype(np.float64),
            realtime + (1.0 - realtime) * fade, sm, pos, index[..., 0], value[..., 0])


def test_cascade_spheres_and_atlas_follow_urp():
    from customlit.render.preview import cascade_atlas, cascade_spheres
    from customlit.render.scene import Camera

    assert cascade_atlas(2048, 2) == (1024, (2048, 1024), [(0, 0), (1024, 0)])
    assert cascade_atlas(2048, 4) == (1024, (2048, 2048), [(0, 0), (1024, 0), (0, 1024), (1024, 1024)])
    cam = Camera(position=(0.0, 0.0, 0.0), target=(0.0, 0.0, -1.0), fov=60.0, near=0.1)
    spheres = cascade_spheres(cam, 1.5, 40.0, (0.067, 0.2, 0.467))
    edges = [0.1, 0.067 * 40, 0.2 * 40, 0.467 * 40, 40.0]
    k = np.tan(np.radians(30.0)) * np.hypot(1.0, 1.5)
    for (center, radius), near, far in zip(spheres, edges[:-1], edges[1:], strict=True):
        # Every corner of the slice is inside, and at least one on the surface.
        d = [np.linalg.norm(center - np.array([0.0, 0.0, -z]) - off)
             for z in (near, far) for off in (np.array([z * k, 0.0, 0.0]),)]
        assert max(d) <= radius + 1e-9 and abs(max(d) - radius) < 1e-9
        assert abs(center[0]) < 1e-12 and abs(center[1]) < 1e-12


@pytest.mark.parametrize("cascades", ["cascades: 2", "cascades: 4", "cascades: 4, cascade_splits: [0.05, 0.15, 0.4]"])
def test_cascade_index_and_shadow_match_urp(write, cascades):
    scene = cascade_scene(write, cascades)
    got_index, want_index, got, want, sm, *_ = cascaded_shadow_and_reference(scene)
    n = scene.main_light.shadow.cascades
    assert len(sm.cascades) == n
    # Pixels on a sphere's surface may round either way; all others agree exactly.
    assert (got_index != want_index).mean() < 2e-3
    assert set(np.unique(want_index)) >= set(range(1, n)), np.unique(want_index)
    assert_matches(got, want)


def test_four_cascade_soft_render_matches_urp(write):
    scene = cascade_scene(write, "cascades: 4, soft_quality: high", mode="soft")
    _gi, want_index, got, want, *_ = cascaded_shadow_and_reference(scene)
    assert len(set(np.unique(want_index)) & {0, 1, 2, 3}) >= 3
    assert ((want > 0.02) & (want < 0.98)).sum() > 30
    assert_matches(got, want)
    frame = Renderer(scene, SIZE).render(LIT, scene_keywords(scene))
    assert np.isfinite(frame.hdr).all()


def test_shadow_continues_across_a_cascade_seam(write):
    """The caster's shadow crosses the seam between cascades 1 and 2: along the seam the shadow's
    edge moves on by no more than it does between any other two neighbouring rows, plus one pixel,
    and no lit gap opens inside it."""
    scene = cascade_scene(write, "cascades: 2, cascade_splits: [0.2]", sphere=False)
    *_rest, pos, index, value = cascaded_shadow_and_reference(scene, (128, 128))
    ground = (pos[..., 3] > 0.5) & (np.abs(pos[..., 1]) < 1e-3)
    shadowed = ground & (value < 0.5)
    rows = [y for y in range(value.shape[0]) if shadowed[y].sum() >= 3]
    left = np.array([np.flatnonzero(shadowed[y]).min() for y in rows], dtype=float)
    right = np.array([np.flatnonzero(shadowed[y]).max() for y in rows], dtype=float)
    cascade = np.array([np.median(index[y][shadowed[y]]) for y in rows])
    seam = np.flatnonzero(np.diff(cascade) != 0)
    assert len(seam) >= 1, "the shadow must cross a seam"
    for edge in (left, right):
        steps = np.abs(np.diff(edge))
        others = np.delete(steps, seam)
        assert steps[seam].max() <= others.max() + 1.0, (steps[seam], others.max())
    # No gap: inside the shadow's extent on each row every ground pixel is shadowed.
    for y, lo, hi in zip(rows, left, right, strict=True):
        inner = ground[y, int(lo) + 2:int(hi) - 1]
        assert (value[y, int(lo) + 2:int(hi) - 1][inner] < 0.5).all(), y


def test_cascade_settings_are_checked(write):
    for bad, message, line in (("cascades: 2, cascade_splits: [0.2, 0.5]", "must have 1 ratio", 12),
                               ("cascades: 4, cascade_splits: [0.2, 0.1, 0.5]", "must be greater", 12),
                               ("cascades: 3, cascade_splits: [0.2, 1.0]", "out of range", 12),
                               ("cascade_splits: [0.2]", "one cascade", 12)):
        with pytest.raises(CustomLitError) as exc:
            cascade_scene(write, bad)
        assert message in str(exc.value) and exc.value.pos.line == line, (bad, exc.value.format())


def test_unknown_shadow_values_are_positioned(write):
    text = scene_text("shadow_test.yaml", ("distance: 8}", "distance: 8, soft_quality: ultra}"))
    with pytest.raises(CustomLitError) as exc:
        load_scene(str(write("bad.yaml", text)))
    assert "ultra" in str(exc.value) and "medium" in exc.value.format() and exc.value.pos.line == 12
    text = scene_text("lights.yaml", ("near_plane: 0.1}", "near_plane: 0.1, screen_space: true}"))
    with pytest.raises(CustomLitError) as exc:
        load_scene(str(write("bad2.yaml", text)))
    assert "main light" in exc.value.format()


def test_additional_lights_fade_with_the_main_lights_parameters(write):
    from customlit.render.preview import additional_shadow_fade

    text = scene_text("lights.yaml", ("lights:\n", "lights:\n  - {type: directional, direction: [0, -1, 0], "
                                      "shadows: hard, shadow: {distance: 5, fade_border: 0.4}}\n"))
    scene = load_scene(str(write("mixed.yaml", text)))
    assert additional_shadow_fade(scene) == pytest.approx(ref.shadow_fade_params(5.0, 0.4))
    alone = load_scene(str(ROOT / "scenes" / "lights.yaml"))  # no main light: the spot's distance
    assert additional_shadow_fade(alone) == pytest.approx(ref.shadow_fade_params(10.0, 0.2))
