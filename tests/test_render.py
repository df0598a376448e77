"""Renderer tests: numbers, not pictures. Shadows, additional lights, SH, lightmaps and region
statistics of rendered images, against analytic values and the numpy references."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import ROOT
from customlit.compile.pipeline import compile_graph
from customlit.graph.loader import load_graph
from customlit.reference.attenuation import additional_light, light_params, spot_direction_from_forward
from customlit.reference.sh import sample_sh
from customlit.render.preview import Renderer, procedural_lightmap, scene_keywords
from customlit.render.scene_yaml import load_scene

LIT = compile_graph(load_graph(str(ROOT / "graphs" / "lit.yaml")))
UNLIT = compile_graph(load_graph(str(ROOT / "graphs" / "unlit.yaml")))


def scene_from(write, name: str, replace: tuple[str, str] | None = None):
    text = (ROOT / "scenes" / name).read_text()
    if replace:
        assert replace[0] in text
        text = text.replace(*replace)
    return load_scene(str(write(name, text)))


def shadow_profile(scene, size=(320, 320)):
    """Main-light shadow attenuation on ground pixels against the signed distance (in shadow-map
    texels, light space) from the analytic shadow edge of the sphere."""
    r = Renderer(scene, size)
    value, pos = r.render_debug(LIT, scene_keywords(scene), "main_shadow")
    att, p = value[..., 0], pos[..., :3]
    ground = (pos[..., 3] > 0.5) & (np.abs(p[..., 1]) < 1e-3)
    d = -np.asarray(scene.main_light.direction) / np.linalg.norm(scene.main_light.direction)
    obj = scene.objects[0]
    c, radius = np.asarray(obj.matrix, dtype=float)[:3, 3], obj.params["radius"]
    rel = c - p[ground]
    dist = np.linalg.norm(np.cross(rel, d), axis=1)
    in_front = rel @ d > 0  # the sphere is between the point and the light
    edge = np.where(in_front, dist - radius, np.inf)
    _center, bound = r.scene_bounds()
    texel = 2.0 * bound / scene.main_light.shadow.resolution
    return edge / texel, att[ground]


def transition_width(e, a):
    band = (a > 0.1) & (a < 0.9)
    return (e[band].max() - e[band].min()) if band.any() else 0.0


def edge_center(e, a):
    """Where the attenuation crosses 1/2, in texels from the analytic edge."""
    bins = np.arange(-10.0, 10.0, 0.25)
    means = np.array([a[(e >= b) & (e < b + 0.25)].mean() if ((e >= b) & (e < b + 0.25)).any() else np.nan
                      for b in bins])
    i = np.nanargmax(means > 0.5)
    return bins[i]


@pytest.mark.parametrize("mode,normal_bias_texels", [("hard", 1.0), ("soft", 2.5)])
def test_shadow_is_zero_inside_one_outside_with_the_expected_penumbra(write, mode, normal_bias_texels):
    scene = scene_from(write, "shadow_test.yaml", ("shadows: hard", f"shadows: {mode}"))
    e, a = shadow_profile(scene)
    assert (e < -6).sum() > 500 and (e > 6).sum() > 500
    # URP's caster-side normal bias (1 texel, x2.5 for soft shadows' kernel) shrinks the
    # caster, so the edge sits that much inside the analytic silhouette.
    c = edge_center(e, a)
    assert abs(c + normal_bias_texels) <= 1.0, c
    assert a[e < c - 3].max() < 0.02
    assert a[e > c + 3].min() > 0.98
    width = transition_width(e, a)
    if mode == "hard":
        assert width < 2.0  # one bilinear comparison texel
    else:
        assert 2.0 <= width <= 5.0  # URP's default (medium) filter: the 5x5-texel tent


def test_additional_light_attenuation_matches_urp():
    scene = load_scene(str(ROOT / "scenes" / "lights.yaml"))
    r = Renderer(scene, (200, 200))
    for i, lt in enumerate(scene.additional_lights):
        value, pos = r.render_debug(LIT, scene_keywords(scene) - {"_ADDITIONAL_LIGHT_SHADOWS"},
                                    "additional_attenuation", index=i)
        mask = pos[..., 3] > 0.5
        p = pos[mask][:, :3].astype(np.float64)
        inner = lt.inner_spot_angle if lt.type == "spot" else None
        params = light_params(lt.range, lt.spot_angle if lt.type == "spot" else None, inner, lt.type)
        fwd = lt.direction if lt.direction is not None else (0.0, 0.0, 1.0)
        _L, want = additional_light(p, np.array([*lt.position, 1.0]), params, spot_direction_from_forward(fwd))
        got = value[mask][:, 0]
        assert np.isfinite(got).all()
        np.testing.assert_allclose(got, want, rtol=2e-3, atol=1e-6)
        assert (want > 1e-3).mean() > 0.2  # the light reaches a good part of the view
        if lt.type == "spot":
            assert (want == 0).any()  # and the cone cuts it off


@pytest.mark.parametrize("kind", ["spot", "point"])
def test_additional_light_shadow_darkens_behind_the_sphere(write, kind):
    # The point light of lights.yaml casts no shadow; switch it on (six atlas slices).
    scene = scene_from(write, "lights.yaml", ("range: 6,\n     shadows: off", "range: 6,\n     shadows: hard"))
    r = Renderer(scene, (200, 200))
    index = next(i for i, lt in enumerate(scene.additional_lights) if lt.type == kind)
    value, pos = r.render_debug(LIT, scene_keywords(scene), "additional_attenuation", index=index)
    lit_ground = (pos[..., 3] > 0.5) & (pos[..., 1] < -0.79) & (value[..., 0] > 1e-3)
    shadow = value[..., 1][lit_ground]
    assert (shadow < 0.05).mean() > 0.02 and (shadow > 0.95).mean() > 0.3
    # The shadowed ground is on the far side of the sphere from the light.
    light = np.asarray(scene.additional_lights[index].position)
    dark = pos[lit_ground][shadow < 0.05][:, [0, 2]]
    assert np.all((dark - light[[0, 2]]) @ -light[[0, 2]] > 0)


def test_sh_ambient_matches_numpy_evaluation():
    scene = load_scene(str(ROOT / "scenes" / "sphere.yaml"))
    r = Renderer(scene, (128, 128))
    value, pos = r.render_debug(LIT, frozenset(), "sh")
    normal, _ = r.render_debug(LIT, frozenset(), "normal")
    mask = pos[..., 3] > 0.5
    want = sample_sh(normal[mask][:, :3].astype(np.float64), r.sh)
    np.testing.assert_allclose(value[mask][:, :3], want, rtol=1e-4, atol=1e-5)


def test_lightmap_and_shadowmask_are_used_when_the_scene_has_them():
    scene = load_scene(str(ROOT / "scenes" / "lightmap.yaml"))
    r = Renderer(scene, (160, 160))
    kws = scene_keywords(scene)
    assert {"LIGHTMAP_ON", "SHADOWS_SHADOWMASK"} <= kws
    baked, pos = r.render_debug(LIT, kws, "baked_gi")
    sh, _ = r.render_debug(LIT, kws - {"LIGHTMAP_ON", "SHADOWS_SHADOWMASK"}, "baked_gi")
    mask = pos[..., 3] > 0.5
    light, _ = procedural_lightmap(scene.lightmap.resolution, r.sh)
    levels = np.unique(np.round(light[..., 1], 6))
    got = baked[mask][:, 1]
    # Lightmapped GI takes the lightmap's two checker levels (bilinear blends between them)...
    near_level = np.min(np.abs(got[:, None] - levels[None, :]), axis=1) < 1e-4
    assert near_level.mean() > 0.8
    # ...and differs from the SH the scene uses without a lightmap.
    assert np.abs(baked[mask][:, :3] - sh[mask][:, :3]).max() > 0.05
    smask, _ = r.render_debug(LIT, kws, "shadowmask")
    assert (smask[mask][:, 0] < 0.01).mean() > 0.01 and (smask[mask][:, 0] > 0.99).mean() > 0.3
    # With shadow mixing the baked shadow darkens the main light where the mask is 0.
    att, _ = r.render_debug(LIT, kws | {"LIGHTMAP_SHADOW_MIXING"}, "main_shadow")
    assert att[mask][smask[mask][:, 0] < 0.01][:, 0].max() < 0.01


def test_unlit_pixels_are_exactly_the_base_color():
    scene = load_scene(str(ROOT / "scenes" / "sphere.yaml"))
    r = Renderer(scene, (160, 160))
    frame = r.render(UNLIT, frozenset())
    tint = np.array([1.0, 0.85, 0.6], dtype=np.float32)
    exact = np.all(np.abs(frame.hdr - tint) < 1e-6, axis=2)
    assert exact.mean() > 0.1  # the sphere's visible stripes
    # Alpha-clipped stripes let the sky through: the sphere is not one solid blob of tint.
    rows = exact[40:120, 80]
    assert 0 < rows.mean() < 1


def test_lit_sphere_region_statistics():
    scene = load_scene(str(ROOT / "scenes" / "sphere.yaml"))
    r = Renderer(scene, (160, 160))
    frame = r.render(LIT, scene_keywords(scene))
    normal, pos = r.render_debug(LIT, frozenset(), "normal")
    hdr = frame.hdr
    assert np.isfinite(hdr).all() and (hdr >= 0).all()
    L = -np.asarray(scene.main_light.direction)
    L /= np.linalg.norm(L)
    sphere = (pos[..., 3] > 0.5) & (np.linalg.norm(pos[..., :3], axis=2) < 1.05)
    ndl = normal[..., :3] @ L
    lum = hdr @ np.array([0.2126, 0.7152, 0.0722])
    lit, dark = lum[sphere & (ndl > 0.6)], lum[sphere & (ndl < -0.3)]
    assert np.median(lit) > 3 * np.median(dark)
    assert np.percentile(lit, 5) > np.percentile(dark, 95)


def test_rendering_is_deterministic():
    scene = load_scene(str(ROOT / "scenes" / "sphere.yaml"))
    a = Renderer(scene, (96, 96)).render(LIT, scene_keywords(scene)).hdr
    b = Renderer(scene, (96, 96)).render(LIT, scene_keywords(scene)).hdr
    assert np.array_equal(a, b)


@pytest.mark.parametrize("bits", [16, 24, 32])
def test_shadow_depth_precision_has_no_acne_on_the_lit_plane(write, bits):
    scene = scene_from(write, "shadow_test.yaml", ("depth_bits: 24", f"depth_bits: {bits}"))
    e, a = shadow_profile(scene, (200, 200))
    assert a[e > 3].min() > 0.98  # URP's default bias keeps the receiver clean at every depth format


def test_linear_fog_blends_towards_the_fog_colour_by_view_depth(write):
    scene = scene_from(write, "lights.yaml", ("start: 4, end: 18", "start: 2, end: 7"))
    r = Renderer(scene, (120, 120))
    kws = scene_keywords(scene)
    fogged = r.render(LIT, kws).hdr
    clear = r.render(LIT, kws - {"FOG_LINEAR"}).hdr
    _n, pos = r.render_debug(LIT, kws - {"FOG_LINEAR"}, "normal")
    # URP computes the fog factor per fragment (_FOG_FRAGMENT) from view depth minus the near plane.
    mask = (pos[..., 3] > 0.5) & (np.linalg.norm(pos[..., :3], axis=2) < 0.85) & (pos[..., 1] > -0.75)
    cam = scene.camera
    view_z = -(cam.view_matrix() @ np.c_[pos[mask][:, :3], np.ones(mask.sum())].T).T[:, 2]
    z = np.maximum(view_z - cam.near, 0.0)
    f = np.clip(z * (-1.0 / (scene.fog.end - scene.fog.start)) + scene.fog.end /
                (scene.fog.end - scene.fog.start), 0.0, 1.0)[:, None]
    want = np.asarray(scene.fog.color) * (1 - f) + clear[mask] * f
    inside = f[:, 0] < 0.999
    np.testing.assert_allclose(fogged[mask][inside], want[inside], rtol=3e-3, atol=2e-4)
    assert inside.mean() > 0.9 and (1 - f).max() > 0.3  # the sphere is visibly fogged
