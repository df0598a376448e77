"""Scenes, procedural meshes, environments and tone mapping: invariants and positioned errors."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from conftest import ROOT
from customlit.errors import CustomLitError
from customlit.render import environment as E
from customlit.render import meshes as M
from customlit.render import tonemap as T
from customlit.render.scene import Light, ShadowSettings
from customlit.render.scene_yaml import bundled_scenes, load_scene
from customlit.render.urp_lights import attenuation, default_inner_spot_angle, shadow_bias

# Small but representative resolutions keep the whole file well under a few seconds.
SMALL = {
    "sphere": {"segments": 24, "rings": 12},
    "plane": {"subdivisions": 3},
    "hair_cards": {"count": 5, "segments": 8},
    "cloth": {"subdivisions": 48},
    "ear_shell": {"segments": 32, "rings": 24},
    "head_blob": {"segments": 48, "rings": 32},
}
CLOSED = ("sphere", "ear_shell", "head_blob")


def small(name: str) -> M.Mesh:
    return M.MESHES[name](**SMALL[name])


def face_normals(m: M.Mesh) -> np.ndarray:
    p = m.positions.astype(np.float64)[m.indices]
    return np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0])


def triangle_dpdu(m: M.Mesh) -> tuple[np.ndarray, np.ndarray]:
    """Per-triangle dP/du solved from uv0, and |det| of the uv edges (0 where uv is degenerate)."""
    p = m.positions.astype(np.float64)[m.indices]
    t = m.uv0.astype(np.float64)[m.indices]
    e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    d1, d2 = t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]
    det = d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1]
    safe = np.where(np.abs(det) > 1e-12, det, 1.0)
    return (e1 * d2[:, 1:2] - e2 * d1[:, 1:2]) / safe[:, None], np.abs(det)


def uv1_max_coverage(m: M.Mesh, n: int = 192) -> int:
    """Largest number of uv1 triangles covering one sample point of an n x n grid (1 = no overlap)."""
    uv = m.uv1.astype(np.float64)[m.indices]
    count = np.zeros((n, n), dtype=np.int32)
    centres = (np.arange(n) + 0.5) / n
    for a, b, c in uv:
        lo = np.floor(np.minimum(np.minimum(a, b), c) * n - 0.5).astype(int).clip(0, n - 1)
        hi = np.ceil(np.maximum(np.maximum(a, b), c) * n - 0.5).astype(int).clip(0, n - 1)
        xs, ys = centres[lo[0]: hi[0] + 1], centres[lo[1]: hi[1] + 1]
        if not len(xs) or not len(ys):
            continue
        px, py = np.meshgrid(xs, ys)
        den = (b[1] - c[1]) * (a[0] - c[0]) + (c[0] - b[0]) * (a[1] - c[1])
        if abs(den) < 1e-18:
            continue
        w0 = ((b[1] - c[1]) * (px - c[0]) + (c[0] - b[0]) * (py - c[1])) / den
        w1 = ((c[1] - a[1]) * (px - c[0]) + (a[0] - c[0]) * (py - c[1])) / den
        inside = (w0 > 1e-9) & (w1 > 1e-9) & (1.0 - w0 - w1 > 1e-9)
        count[lo[1]: hi[1] + 1, lo[0]: hi[0] + 1] += inside
    return int(count.max())


# --------------------------------------------------------------------------------------------------
# Meshes
# --------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("name", sorted(M.MESHES))
def test_mesh_invariants(name: str) -> None:
    m = small(name)
    n = m.vertex_count
    assert m.positions.dtype == np.float32 and m.indices.dtype == np.uint32
    assert m.normals.shape == (n, 3) and m.tangents.shape == (n, 4) and m.colors.shape == (n, 4)
    for arr in (m.positions, m.normals, m.tangents, m.uv0, m.uv1, m.colors):
        assert np.all(np.isfinite(arr))
    assert m.indices.max() < n
    np.testing.assert_allclose(np.linalg.norm(m.normals, axis=1), 1.0, atol=1e-5)
    np.testing.assert_allclose(np.linalg.norm(m.tangents[:, :3], axis=1), 1.0, atol=1e-5)
    assert np.abs(np.sum(m.normals * m.tangents[:, :3], axis=1)).max() < 1e-5
    assert set(np.unique(m.tangents[:, 3])) <= {-1.0, 1.0}
    assert m.uv1.min() >= 0.0 and m.uv1.max() <= 1.0
    assert m.colors.min() >= 0.0 and m.colors.max() <= 1.0
    # Counter-clockwise front faces: every triangle's geometric normal agrees with its vertices'.
    fn = face_normals(m)
    vn = m.normals[m.indices].astype(np.float64).sum(axis=1)
    assert np.all(np.sum(fn * vn, axis=1) > 0.0)
    # Tangent = direction of increasing U: per-triangle dP/du agrees with the vertex tangents.
    dpdu, det = triangle_dpdu(m)
    vt = m.tangents[m.indices, :3].astype(np.float64).sum(axis=1)
    # Where the UV layout is (nearly) degenerate dP/du is undefined, e.g. the rim band of the ear
    # shell under its planar projection: compare only triangles with a healthy UV / 3D area ratio.
    ratio = det / np.maximum(np.linalg.norm(face_normals(m), axis=1), 1e-30)
    ok = ratio > 0.25 * np.median(ratio)
    norms = np.linalg.norm(dpdu[ok], axis=1) * np.linalg.norm(vt[ok], axis=1)
    cos = np.sum(dpdu[ok] * vt[ok], axis=1) / norms
    assert np.quantile(cos, 0.01) > 0.85, name
    # Bitangent sign: cross(n, t) * w follows increasing V, as Unity reconstructs it.
    x = m.positions.astype(np.float64)[m.indices]
    tv = m.uv0.astype(np.float64)[m.indices]
    e1, e2 = x[:, 1] - x[:, 0], x[:, 2] - x[:, 0]
    d1, d2 = tv[:, 1] - tv[:, 0], tv[:, 2] - tv[:, 0]
    dpdv = (e2 * d1[:, 0:1] - e1 * d2[:, 0:1]) * np.sign(d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1])[:, None]
    first = m.indices[:, 0]
    bt = np.cross(m.normals[first], m.tangents[first, :3]) * m.tangents[first, 3:]
    assert np.mean(np.sum(bt[ok] * dpdv[ok], axis=1) > 0) > 0.99, name


@pytest.mark.parametrize("name", sorted(M.MESHES))
def test_mesh_determinism(name: str) -> None:
    a, b = small(name), small(name)
    for field in ("positions", "normals", "tangents", "uv0", "uv1", "colors", "indices"):
        assert np.array_equal(getattr(a, field), getattr(b, field)), field


@pytest.mark.parametrize("name", CLOSED)
def test_closed_meshes_wind_outward(name: str) -> None:
    m = small(name)
    p = m.positions.astype(np.float64)[m.indices]
    volume = np.sum(np.einsum("ij,ij->i", p[:, 0], np.cross(p[:, 1], p[:, 2]))) / 6.0
    assert volume > 0.0


def test_sphere_geometry() -> None:
    m = M.sphere(radius=2.0, segments=32, rings=16)
    np.testing.assert_allclose(np.linalg.norm(m.positions, axis=1), 2.0, rtol=1e-6)
    np.testing.assert_allclose(m.normals, m.positions / 2.0, atol=1e-6)
    # Every triangle faces away from the centre (outward, counter-clockwise from outside).
    centroid = m.positions.astype(np.float64)[m.indices].mean(axis=1)
    assert np.all(np.sum(face_normals(m) * centroid, axis=1) > 0.0)
    # Tangent is dP/du: east along the parallel, exactly (-sin phi, 0, -cos phi) for u = phi / 2 pi.
    phi = 2.0 * np.pi * m.uv0[:, 0].astype(np.float64)
    east = np.stack([-np.sin(phi), np.zeros_like(phi), -np.cos(phi)], axis=1)
    np.testing.assert_allclose(m.tangents[:, :3], east, atol=1e-5)
    assert np.all(m.tangents[:, 3] == 1.0)
    # v runs from the south pole (v = 0) to the north pole (v = 1).
    assert m.positions[m.uv0[:, 1] == 0.0][:, 1].max() < -1.999
    assert m.positions[m.uv0[:, 1] == 1.0][:, 1].min() > 1.999


def test_plane_conventions() -> None:
    m = M.plane(size=4.0, subdivisions=2)
    assert np.all(m.normals == [0.0, 1.0, 0.0]) and np.allclose(m.tangents, [1.0, 0.0, 0.0, 1.0])
    assert np.all(m.positions[:, 1] == 0.0) and np.allclose(np.abs(m.positions[:, [0, 2]]).max(), 2.0)


def test_hair_cards_tangent_points_root_to_tip() -> None:
    m = M.hair_cards(count=6, segments=10, double_sided=True)
    # colors.r identifies the card, colors.g = u (0 root, 1 tip).
    np.testing.assert_allclose(m.colors[:, 1], m.uv0[:, 0], atol=1e-6)
    for card in np.unique(m.colors[:, 0]):
        sel = m.colors[:, 0] == card
        root = m.positions[sel & (m.uv0[:, 0] == 0.0)].mean(axis=0)
        tip = m.positions[sel & (m.uv0[:, 0] == 1.0)].mean(axis=0)
        assert root[1] > tip[1] + 0.1  # cards hang down
        along = (tip - root) / np.linalg.norm(tip - root)
        assert np.all(m.tangents[sel, :3] @ along > 0.5)
    # Both faces are present: the same tangent, opposite normals and bitangent signs.
    assert {-1.0, 1.0} == set(np.unique(m.tangents[:, 3]))
    assert uv1_max_coverage(m) == 1


def test_uv1_layouts_do_not_overlap() -> None:
    assert uv1_max_coverage(M.sphere(segments=24, rings=12)) == 1
    assert uv1_max_coverage(M.cloth(subdivisions=12, double_sided=True)) == 1
    merged = M.merge(M.sphere(segments=16, rings=8), M.plane(subdivisions=2),
                     M.ear_shell(segments=16, rings=12))
    assert merged.uv1.min() >= 0.0 and merged.uv1.max() <= 1.0
    assert uv1_max_coverage(merged) == 1


def test_merge_offsets_indices() -> None:
    a, b = M.sphere(segments=8, rings=4), M.plane(subdivisions=1)
    m = M.merge(a, b)
    assert m.vertex_count == a.vertex_count + b.vertex_count
    assert m.triangle_count == a.triangle_count + b.triangle_count
    np.testing.assert_array_equal(m.indices[a.triangle_count:], b.indices + a.vertex_count)
    np.testing.assert_array_equal(m.positions[a.vertex_count:], b.positions)


def test_transform_normals_tangents_and_mirroring() -> None:
    s = M.sphere(radius=1.0, segments=24, rings=12)
    scaled = M.transform(s, np.diag([2.0, 1.0, 1.0, 1.0]))
    # Ellipsoid x^2/4 + y^2 + z^2 = 1: normal along the gradient (x/4, y, z).
    grad = scaled.positions.astype(np.float64) * [0.25, 1.0, 1.0]
    grad /= np.linalg.norm(grad, axis=1, keepdims=True)
    np.testing.assert_allclose(scaled.normals, grad, atol=1e-5)
    assert np.abs(np.sum(scaled.normals * scaled.tangents[:, :3], axis=1)).max() < 1e-5
    moved = M.transform(s, M.trs_matrix((1.0, 2.0, 3.0), (0.0, 90.0, 0.0), (1.0, 1.0, 1.0)))
    lo, hi = moved.bounds()
    np.testing.assert_allclose((lo + hi) / 2.0, [1.0, 2.0, 3.0], atol=1e-6)
    mirrored = M.transform(s, np.diag([-1.0, 1.0, 1.0, 1.0]))
    centroid = mirrored.positions.astype(np.float64)[mirrored.indices].mean(axis=1)
    assert np.all(np.sum(face_normals(mirrored) * centroid, axis=1) > 0.0)  # still outward
    assert np.all(mirrored.tangents[:, 3] == -1.0)


def test_trs_matrix_unity_euler_order() -> None:
    # Unity applies Z, then X, then Y: R = Ry Rx Rz.
    r = M.trs_matrix(rotate=(90.0, 90.0, 0.0))[:3, :3]
    np.testing.assert_allclose(r @ [0.0, 0.0, 1.0], [0.0, -1.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(r @ [0.0, 1.0, 0.0], [1.0, 0.0, 0.0], atol=1e-12)


def test_curvature_estimate_and_head_blob() -> None:
    s = M.sphere(radius=0.05, segments=32, rings=16)
    k = M.estimate_curvature(s.positions, s.normals, s.indices)
    np.testing.assert_allclose(M.curvature_to_color(k), 1.0 / 50.0, rtol=1e-3)  # r = 50 mm
    h = small("head_blob")
    r = h.colors[:, 0]
    assert r.min() >= 0.0 and r.max() <= 1.0
    assert r.max() > 3.0 * np.median(r)  # nose and ears are much more curved than the cranium
    assert 0.005 < np.median(r) < 0.03  # a ~9 cm head: 1/r ~ 0.011 mm^-1


def test_ear_shell_is_thin() -> None:
    m = M.ear_shell()
    lo, hi = m.bounds()
    assert 0.05 < hi[1] - lo[1] < 0.08  # about 6.5 cm tall
    thickness_mm = m.colors[:, 1] * 10.0
    assert 1.9 < thickness_mm.min() and thickness_mm.max() < 12.5


def test_mesh_params_cover_signatures() -> None:
    for name in M.MESHES:
        params = M.mesh_params(name)
        assert params and all(isinstance(rng, M.ParamRange) for _, rng in params.values())


# --------------------------------------------------------------------------------------------------
# Scenes
# --------------------------------------------------------------------------------------------------

EXPECTED_FEATURES = {
    "sphere": {"_MAIN_LIGHT_SHADOWS", "_SHADOWS_SOFT"},
    "shadow_test": {"_MAIN_LIGHT_SHADOWS"},
    "lights": {"_ADDITIONAL_LIGHTS", "_ADDITIONAL_LIGHT_SHADOWS", "FOG_LINEAR"},
    "lightmap": {"_MAIN_LIGHT_SHADOWS", "_SHADOWS_SOFT", "LIGHTMAP_ON", "SHADOWS_SHADOWMASK"},
    "hair": {"_MAIN_LIGHT_SHADOWS", "_SHADOWS_SOFT", "_ADDITIONAL_LIGHTS"},
    "cloth": {"_MAIN_LIGHT_SHADOWS", "_SHADOWS_SOFT", "_ADDITIONAL_LIGHTS"},
    "skin": {"_MAIN_LIGHT_SHADOWS", "_ADDITIONAL_LIGHTS"},
    "foliage": {"_MAIN_LIGHT_SHADOWS"},
    "water": {"_MAIN_LIGHT_SHADOWS", "_SHADOWS_SOFT"},
}


def test_every_bundled_scene_loads() -> None:
    paths = bundled_scenes(ROOT / "scenes")
    assert {p.stem for p in paths} == set(EXPECTED_FEATURES)
    for p in paths:
        scene = load_scene(p)
        assert scene.features() == EXPECTED_FEATURES[p.stem], p.stem
        assert scene.objects
        for obj in scene.objects:
            assert obj.type in M.MESHES
        assert scene.ambient_radiance() is not None
        radiance = scene.environment_model().radiance(E.sample_directions_sphere(64, 1))
        assert radiance.shape == (64, 3) and np.all(radiance >= 0.0)
        assert scene.camera.view_matrix().shape == (4, 4)


def test_skin_scene_builds_both_meshes() -> None:
    scene = load_scene(next(p for p in bundled_scenes(ROOT / "scenes") if p.stem == "skin"))
    head, ear = scene.meshes()
    assert ear.positions[:, 0].min() > head.positions[:, 0].max()  # the ear shell sits beside the head
    assert scene.main_light is not None and scene.main_light.casts_shadows


def write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "scene.yaml"
    p.write_text(text, encoding="utf-8")
    return p


def where(text: str, needle: str, nth: int = 0) -> tuple[int, int]:
    """1-based (line, col) of the nth occurrence of needle in text."""
    at = -1
    for _ in range(nth + 1):
        at = text.index(needle, at + 1)
    line = text.count("\n", 0, at) + 1
    col = at - (text.rfind("\n", 0, at) + 1) + 1
    return line, col


def error_for(tmp_path: Path, text: str) -> CustomLitError:
    with pytest.raises(CustomLitError) as info:
        load_scene(write(tmp_path, text))
    return info.value


BASE = "customlit_scene: 1\nmesh: {type: sphere}\n"


def assert_at(err: CustomLitError, text: str, needle: str, nth: int = 0) -> None:
    assert err.pos is not None
    assert (err.pos.line, err.pos.col) == where(text, needle, nth), err.format()


def test_minimal_scene_defaults(tmp_path: Path) -> None:
    scene = load_scene(write(tmp_path, BASE))
    assert scene.lights == [] and scene.features() == set() and scene.tonemap == "aces"
    assert scene.background == "environment" and scene.ground is None


def test_unknown_key_with_suggestion(tmp_path: Path) -> None:
    text = BASE + "camera:\n  positon: [0, 0, 3]\n"
    err = error_for(tmp_path, text)
    assert "unknown key 'positon' in camera" in err.message and "did you mean 'position'?" in (err.hint or "")
    assert_at(err, text, "positon")
    text = BASE + "lights:\n  - {type: directional, direction: [0, -1, 0], shadws: soft}\n"
    err = error_for(tmp_path, text)
    assert "shadows" in (err.hint or "")
    assert_at(err, text, "shadws")
    text = "customlit_scene: 1\nmesh: {type: sphere, raduis: 2}\n"
    err = error_for(tmp_path, text)
    assert "'radius'" in (err.hint or "")
    assert_at(err, text, "raduis")
    text = BASE + "tonemapping: aces\n"
    assert_at(error_for(tmp_path, text), text, "tonemapping")


def test_key_for_another_light_type(tmp_path: Path) -> None:
    text = BASE + "lights:\n  - type: directional\n    direction: [0, -1, 0]\n    range: 5\n"
    err = error_for(tmp_path, text)
    assert "does not apply to a directional light" in err.message
    assert_at(err, text, "range")


def test_wrong_vector_length(tmp_path: Path) -> None:
    text = BASE + "lights:\n  - {type: directional, direction: [0, -1]}\n"
    err = error_for(tmp_path, text)
    assert "must have 3 numbers" in err.message and "got 2" in err.message
    assert_at(err, text, "[0, -1]")
    text = BASE + "camera: {position: [0, 0, 3], target: [0, 0, 0, 1]}\n"
    assert_at(error_for(tmp_path, text), text, "[0, 0, 0, 1]")
    text = BASE + "fog: {color: [0.5, 0.5, 0.5, 1]}\n"
    err = error_for(tmp_path, text)
    assert "without alpha" in (err.hint or "")
    assert_at(err, text, "[0.5, 0.5, 0.5, 1]")


def test_bad_enum(tmp_path: Path) -> None:
    text = BASE + "lights:\n  - {type: directional, direction: [0, -1, 0], shadows: sof}\n"
    err = error_for(tmp_path, text)
    assert "'sof'" in err.message and "did you mean 'soft'?" in (err.hint or "")
    assert_at(err, text, "sof}")
    text = "customlit_scene: 1\nmesh: {type: sphree}\n"
    err = error_for(tmp_path, text)
    assert "did you mean 'sphere'?" in (err.hint or "")
    assert_at(err, text, "sphree")
    text = BASE + "tonemap: acse\n"
    assert_at(error_for(tmp_path, text), text, "acse")
    text = BASE + "lights:\n  - {type: directional, direction: [0, -1, 0], shadows: on}\n"
    err = error_for(tmp_path, text)
    assert "off, hard, soft" in err.message
    assert_at(err, text, "on}")


def test_wrong_types_and_ranges(tmp_path: Path) -> None:
    text = BASE + "camera: {fov: wide}\n"
    err = error_for(tmp_path, text)
    assert "camera.fov must be a number" in err.message
    assert_at(err, text, "wide")
    text = BASE + "camera: {fov: 190}\n"
    err = error_for(tmp_path, text)
    assert "out of range" in err.message and "< 180" in (err.hint or "")
    assert_at(err, text, "190")
    text = BASE + "lights:\n  - type: directional\n    direction: [0, -1, 0]\n    shadows: hard\n" \
                  "    shadow: {resolution: 1000, depth_bits: 24}\n"
    err = error_for(tmp_path, text)
    assert "power of two" in err.message and "1024" in (err.hint or "")
    assert_at(err, text, "1000")
    text = BASE + "lights:\n  - type: directional\n    direction: [0, -1, 0]\n    shadow: {depth_bits: 8}\n"
    err = error_for(tmp_path, text)
    assert "16, 24, 32" in err.message
    assert_at(err, text, "8}")
    text = "customlit_scene: 1\nmesh: {type: sphere, segments: 2}\n"
    err = error_for(tmp_path, text)
    assert "out of range" in err.message and ">= 3" in (err.hint or "")
    assert_at(err, text, "2}")
    text = "customlit_scene: 1\nmesh: {type: sphere, segments: 2.5}\n"
    assert "whole number" in error_for(tmp_path, text).message
    text = BASE + "lights:\n  - {type: spot, position: [0, 1, 0], direction: [0, -1, 0], spot_angle: 30,\n" \
                  "     inner_spot_angle: 40}\n"
    err = error_for(tmp_path, text)
    assert "wider than spot_angle" in err.message
    assert_at(err, text, "40}")


def test_zero_direction_and_degenerate_camera(tmp_path: Path) -> None:
    text = BASE + "lights:\n  - {type: directional, direction: [0, 0, 0]}\n"
    err = error_for(tmp_path, text)
    assert "zero vector" in err.message
    assert_at(err, text, "[0, 0, 0]")
    text = BASE + "camera: {position: [0, 2, 0], target: [0, 0, 0]}\n"
    err = error_for(tmp_path, text)
    assert "parallel" in err.message
    text = BASE + "camera: {near: 2, far: 1}\n"
    assert_at(error_for(tmp_path, text), text, "1}")


def test_missing_keys_and_version(tmp_path: Path) -> None:
    text = BASE + "lights:\n  - {type: point, intensity: 2}\n"
    err = error_for(tmp_path, text)
    assert "missing 'position'" in err.message
    assert_at(err, text, "{type: point")
    text = "customlit_scene: 1\ncamera: {fov: 30}\n"
    assert "missing 'mesh'" in error_for(tmp_path, text).message
    text = "mesh: {type: sphere}\n"
    assert "customlit_scene" in error_for(tmp_path, text).message
    text = "customlit_scene: 2\nmesh: {type: sphere}\n"
    err = error_for(tmp_path, text)
    assert "version 2" in err.message
    assert_at(err, text, "2")


def test_only_the_main_light_shadows_among_directionals(tmp_path: Path) -> None:
    text = BASE + ("lights:\n  - {type: directional, direction: [0, -1, 0], shadows: soft}\n"
                   "  - {type: directional, direction: [1, -1, 0], shadows: hard}\n")
    err = error_for(tmp_path, text)
    assert "not the main light" in err.message
    assert_at(err, text, "hard")
    text = BASE + ("lights:\n  - {type: point, position: [0, 1, 0]}\n"
                   "  - {type: directional, direction: [0, -1, 0], shadows: soft,\n"
                   "     shadow: {cascades: 2}}\n")
    scene = load_scene(write(tmp_path, text))
    assert scene.main_light is scene.lights[1]  # the first directional, wherever it is listed
    assert scene.features() == {"_MAIN_LIGHT_SHADOWS_CASCADE", "_SHADOWS_SOFT", "_ADDITIONAL_LIGHTS"}


def test_malformed_yaml(tmp_path: Path) -> None:
    text = BASE + "camera: {position: [0, 0, 3}\n"
    err = error_for(tmp_path, text)
    assert err.message.startswith("malformed YAML")
    assert err.pos is not None and err.pos.line == where(text, "camera")[0]
    text = BASE + "camera:\n  fov: 30\n   near: 0.1\n"
    err = error_for(tmp_path, text)
    assert err.message.startswith("malformed YAML") and err.pos is not None
    assert err.pos.line == where(text, "near")[0]


def test_paths_resolve_next_to_the_scene(tmp_path: Path) -> None:
    text = BASE + "environment: {type: equirect, path: missing.png}\n"
    err = error_for(tmp_path, text)
    assert "does not exist" in err.message
    assert_at(err, text, "missing.png")
    img = np.zeros((8, 16, 3), np.float32)
    img[:, :, 0] = 2.0
    np.save(tmp_path / "sky.npy", img)
    text = BASE + "environment: {type: equirect, path: sky.npy, intensity: 0.5}\n"
    scene = load_scene(write(tmp_path, text))
    np.testing.assert_allclose(scene.environment_model().radiance(np.array([[0.0, 1.0, 0.0]])), [[1.0, 0, 0]])
    text = BASE + "lightmap: {type: path}\n"
    err = error_for(tmp_path, text)
    assert "type: image" in (err.hint or "")


def test_lightmap_and_fog_features(tmp_path: Path) -> None:
    text = BASE + "lightmap: {shadowmask: true, shadow_mixing: true, directional: true}\nfog: {mode: exp2}\n"
    features = load_scene(write(tmp_path, text)).features()
    assert features == {"LIGHTMAP_ON", "SHADOWS_SHADOWMASK", "LIGHTMAP_SHADOW_MIXING", "DIRLIGHTMAP_COMBINED",
                        "FOG_EXP2"}
    text = BASE + "fog: {mode: exp, start: 3}\n"
    err = error_for(tmp_path, text)
    assert "applies only to linear fog" in err.message
    assert_at(err, text, "start")


def test_urp_light_attenuation_values() -> None:
    assert default_inner_spot_angle(30.0) == pytest.approx(21.80, abs=0.01)
    spot = Light("spot", direction=(0.0, -1.0, 0.0), position=(0.0, 0.0, 0.0), range=5.0, spot_angle=60.0,
                 inner_spot_angle=40.0)
    x, _, z, w = attenuation(spot)
    # URP DistanceAttenuation: (1 - (d^2 x)^2)^2 / d^2 reaches 0 at the range.
    assert (1.0 - (25.0 * x) ** 2) ** 2 == pytest.approx(0.0)
    # URP AngleAttenuation: saturate(cos * z + w)^2 is 1 inside the inner cone, 0 at the outer edge.
    assert min(1.0, math.cos(math.radians(20.0)) * z + w) ** 2 == pytest.approx(1.0)
    assert max(0.0, math.cos(math.radians(30.0)) * z + w) ** 2 == pytest.approx(0.0, abs=1e-12)
    depth, normal = shadow_bias(ShadowSettings(resolution=1024, bias=(1.0, 2.0)), 10.24, soft=True)
    assert (depth, normal) == pytest.approx((-0.025, -0.05))


# --------------------------------------------------------------------------------------------------
# Environment
# --------------------------------------------------------------------------------------------------

AXES = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=np.float64)


def test_cubemap_face_orientation() -> None:
    dirs = E.face_directions(8)
    centre = dirs[:, 3:5, 3:5].mean(axis=(1, 2))
    np.testing.assert_allclose(centre / np.linalg.norm(centre, axis=1, keepdims=True), AXES, atol=1e-12)
    # GL spec: on +X, s grows toward -Z and t toward -Y; on +Y, s toward +X and t toward +Z.
    assert dirs[0, 4, 7, 2] < 0 and dirs[0, 7, 4, 1] < 0
    assert dirs[2, 4, 7, 0] > 0 and dirs[2, 7, 4, 2] > 0
    assert dirs[4, 4, 7, 0] > 0 and dirs[4, 7, 4, 1] < 0
    # Round trip through the spec's selection rule lands on the same texel.
    face, s, t = E.direction_to_face_st(dirs.reshape(-1, 3))
    f_idx, t_idx, s_idx = np.meshgrid(np.arange(6), np.arange(8), np.arange(8), indexing="ij")
    np.testing.assert_array_equal(face, f_idx.ravel())
    np.testing.assert_allclose(s * 8 - 0.5, s_idx.ravel(), atol=1e-9)
    np.testing.assert_allclose(t * 8 - 0.5, t_idx.ravel(), atol=1e-9)
    faces = E.cubemap_faces(lambda d: d * 0.5 + 0.5, 8)
    assert faces.shape == (6, 8, 8, 3) and faces.dtype == np.float32
    assert faces[0, 4, 4, 0] > 0.99 and faces[5, 4, 4, 2] < 0.01


def test_texel_solid_angles_cover_the_sphere() -> None:
    assert 6.0 * E.texel_solid_angles(16).sum() == pytest.approx(4.0 * np.pi, rel=1e-9)


def test_prefiltered_mips() -> None:
    assert E.perceptual_roughness_to_mip(1.0) == pytest.approx(6.0)
    for m in range(7):
        assert E.perceptual_roughness_to_mip(E.mip_perceptual_roughness(m)) == pytest.approx(m)
    flat = E.prefiltered_mips(E.ConstantRadiance((0.3, 0.5, 0.7)), size=16, levels=5)
    assert [f.shape[1] for f in flat] == [16, 8, 4, 2, 1]
    for f in flat:  # the weights are normalised: a uniform sky stays uniform in every mip
        np.testing.assert_allclose(f, np.broadcast_to([0.3, 0.5, 0.7], f.shape), rtol=1e-5)
    sky = E.ProceduralSky(sun_intensity=0.0)
    mips = E.prefiltered_mips(sky, size=32, levels=7)
    np.testing.assert_array_equal(mips[0], E.cubemap_faces(sky, 32))
    # A texel of mip 4 against a brute-force GGX (N = V = R, N.L weighted) integral of the sky.
    k = 5
    r = E.face_directions(mips[4].shape[1]).reshape(-1, 3)[k]
    alpha = E.mip_perceptual_roughness(4) ** 2
    dirs = E.sample_directions_sphere(200_000, 5)
    h = dirs + r
    h /= np.linalg.norm(h, axis=1, keepdims=True)
    nh, nl = h @ r, dirs @ r
    d = alpha**2 / (np.pi * (nh * nh * (alpha**2 - 1.0) + 1.0) ** 2)
    w = np.where(nl > 0.0, d * nl, 0.0)
    ref = (sky.radiance(dirs) * w[:, None]).sum(axis=0) / w.sum()
    np.testing.assert_allclose(mips[4].reshape(-1, 3)[k], ref, rtol=0.06)


def test_procedural_sky_and_sun() -> None:
    sky = E.ProceduralSky(sun_direction=(0.0, 1.0, 0.0), sun_size=2.0, sun_intensity=20.0)
    up, horizon, down = sky.radiance(np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, -1.0, 0.0]]))
    np.testing.assert_allclose(up, np.add(sky.sky_top, 20.0))
    np.testing.assert_allclose(horizon, sky.sky_horizon)
    np.testing.assert_allclose(down, sky.ground)
    no_sun = E.ProceduralSky(sun_direction=(0.0, 1.0, 0.0), sun_intensity=0.0)
    for deg, inside in ((0.75, True), (1.25, False)):  # the disc fades out between 0.8 and 1.2 radii
        d = np.array([[math.sin(math.radians(deg)), math.cos(math.radians(deg)), 0.0]])
        assert (sky.radiance(d)[0, 0] > no_sun.radiance(d)[0, 0] + 1.0) == inside


def test_equirect_longitude_convention() -> None:
    h, w = 32, 64
    v, u = np.meshgrid((np.arange(h) + 0.5) / h, (np.arange(w) + 0.5) / w, indexing="ij")
    img = np.stack([u, v, np.zeros_like(u)], axis=-1).astype(np.float32)
    env = E.EquirectMap(img)
    got = env.radiance(np.array([[0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]))
    np.testing.assert_allclose(got[0, :2], [0.5, 0.5], atol=0.02)  # -Z at the image centre
    np.testing.assert_allclose(got[1, 0], 0.75, atol=0.02)  # +X to the right of centre
    np.testing.assert_allclose(got[2, 0], 0.25, atol=0.02)
    assert got[3, 1] < 0.03  # +Y on the top row
    turned = E.EquirectMap(img, rotation=90.0).radiance(np.array([[1.0, 0.0, 0.0]]))
    np.testing.assert_allclose(turned[0, 0], 0.5, atol=0.02)


# --------------------------------------------------------------------------------------------------
# Tone mapping and output
# --------------------------------------------------------------------------------------------------


@pytest.mark.parametrize("fn", [T.aces, T.neutral])
def test_tonemaps_are_monotonic_and_bounded(fn) -> None:
    x = np.geomspace(1e-5, 1e4, 4000)
    grey = fn(np.stack([x, x, x], axis=1))
    assert grey.min() >= 0.0 and grey.max() <= 1.0
    assert np.all(np.diff(grey @ [0.2126, 0.7152, 0.0722]) >= -1e-12)
    # Per channel from 1e-3 up (below it URP's ACES has a < 2e-4 blue wobble from its xyY clamp,
    # invisible in 8 bits and kept for fidelity).
    assert np.all(np.diff(grey[x >= 1e-3], axis=0) >= -1e-12)
    colours = fn(np.random.default_rng(3).uniform(0.0, 80.0, (5000, 3)))
    assert np.all(np.isfinite(colours)) and colours.min() >= 0.0 and colours.max() <= 1.0
    # Pure primaries: monotonic over the range that matters. (URP's ACES lets pure blue past ~25
    # and pure red past ~40 drift down by < 0.5 % as their hue shifts; we keep that fidelity.)
    top = 20.0 if fn is T.aces else 1e3
    for c in range(3):
        ramp = np.zeros((500, 3))
        ramp[:, c] = np.geomspace(1e-2, top, 500)
        assert np.all(np.diff(fn(ramp)[:, c]) >= -1e-9)


def test_aces_matches_urp_reference_points() -> None:
    # URP ACES of middle grey and of 1.0 (from the same fitted curve and matrices).
    np.testing.assert_allclose(T.aces(np.array([[0.18, 0.18, 0.18]]))[0], 0.1078, atol=2e-4)
    np.testing.assert_allclose(T.aces(np.array([[1.0, 1.0, 1.0]]))[0], 0.6304, atol=2e-4)
    # Khronos PBR Neutral: below the compression start only the toe offset (0.04 here) is removed.
    np.testing.assert_allclose(T.neutral(np.array([[0.5, 0.2, 0.1]])), [[0.46, 0.16, 0.06]], atol=1e-12)


def test_srgb_round_trip() -> None:
    x = np.linspace(0.0, 1.0, 1001)
    np.testing.assert_allclose(T.srgb_to_linear(T.linear_to_srgb(x)), x, atol=2e-6)
    assert T.linear_to_srgb(np.array([0.0031308]))[0] == pytest.approx(0.0031308 * 12.92)
    assert T.linear_to_srgb(np.array([0.5]))[0] == pytest.approx(0.7353569830524495)


def test_png_output_is_deterministic_and_atomic(tmp_path: Path) -> None:
    from PIL import Image

    hdr = np.random.default_rng(1).uniform(0.0, 4.0, (24, 32, 3)).astype(np.float32)
    hdr[0, 0] = np.nan
    a, b = tmp_path / "a.png", tmp_path / "b.png"
    T.to_png(hdr, a, tonemap="aces")
    T.to_png(hdr, b, tonemap="aces")
    assert a.read_bytes() == b.read_bytes()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.png", "b.png"]  # no temporary files left
    with Image.open(a) as im:
        assert im.size == (32, 24) and im.mode == "RGB"
        assert im.getpixel((0, 0)) == (255, 0, 255)  # NaN shows as magenta
    T.to_png(np.full((2, 2, 3), 0.5, np.float32), a, tonemap="none")
    with Image.open(a) as im:
        assert im.getpixel((1, 1)) == (188, 188, 188)
    labels = ["hdr", "black", "a very long label " * 4]
    sheet = T.contact_sheet([hdr, np.zeros((10, 10, 3), np.uint8), a], labels, 2, tmp_path / "sheet.png")
    with Image.open(sheet) as im:
        assert im.width > 2 * 32 and im.height > 2 * 24
