"""The preview's baked and screen-space GI against URP (issue 16): directional lightmaps read
their own direction texture, Subtractive mode's shadow colour is set, and (below) Forward+,
SSAO, light cookies and reflection-probe blending / box projection are emulated."""

from __future__ import annotations

import re

import numpy as np
import pytest
from PIL import Image
from runtime_glsl import evaluate, runtime_program

from conftest import ROOT
from customlit.compile.pipeline import compile_graph
from customlit.graph.loader import load_graph
from customlit.render.preview import (
    Renderer,
    procedural_lightmap_direction,
    scene_keywords,
    subtractive_shadow_color,
)
from customlit.render.scene_yaml import load_scene
from customlit.render.tonemap import srgb_to_linear

LIT = compile_graph(load_graph(str(ROOT / "graphs" / "lit.yaml")))

LIGHTMAPPED = """\
customlit_scene: 1
mesh: {type: sphere, radius: 1.0, segments: 48, rings: 24}
camera: {position: [0, 0.5, 3.2], target: [0, 0, 0], fov: 40}
lights:
  - {type: directional, intensity: 2, direction: [-0.3, -0.8, -0.5], shadows: hard}
lightmap: {LIGHTMAP}
background: [0, 0, 0]
"""

BASE_MAPPED = """\
customlit: 1
shader: Test/BaseMapped
lighting: {model: lit}
properties:
  _BaseMap: {type: texture2d, default: white, file: red.png}
nodes:
  base: {type: SampleTexture2D, texture: _BaseMap}
inputs:
  BaseColor: base.RGB
"""


def _png(path, rgba) -> str:
    Image.fromarray(np.full((8, 8, 4), rgba, dtype=np.uint8), "RGBA").save(path)
    return path.name


def test_directional_lightmap_reads_its_direction_texture(tmp_path):
    _png(tmp_path / "light.png", (200, 150, 100, 255))
    _png(tmp_path / "dir.png", (191, 230, 140, 204))  # a texture no other binding holds
    _png(tmp_path / "red.png", (255, 0, 0, 255))      # the material's base map, on texture unit 0
    scene_path = tmp_path / "scene.yaml"
    scene_path.write_text(LIGHTMAPPED.replace(
        "{LIGHTMAP}", "{type: image, path: light.png, directional: true, direction_path: dir.png}"))
    graph_path = tmp_path / "base.yaml"
    graph_path.write_text(BASE_MAPPED)
    cg = compile_graph(load_graph(str(graph_path)))
    scene = load_scene(str(scene_path))
    r = Renderer(scene, (64, 64))
    kws = scene_keywords(scene)
    assert "DIRLIGHTMAP_COMBINED" in kws
    baked, pos = r.render_debug(cg, kws, "baked_gi")
    normal, _ = r.render_debug(cg, kws, "normal")
    mask = pos[..., 3] > 0.5
    n = normal[mask][:, :3].astype(np.float64)
    # URP's DecodeDirectionalLightmap: illuminance * (dot(n, dir.xyz - 0.5) + 0.5) / max(1e-4, dir.w).
    illuminance = srgb_to_linear(np.array([200, 150, 100]) / 255.0)
    direction = np.array([191, 230, 140, 204]) / 255.0
    half_lambert = n @ (direction[:3] - 0.5) + 0.5
    want = illuminance[None, :] * (half_lambert / max(1e-4, direction[3]))[:, None]
    np.testing.assert_allclose(baked[mask][:, :3], want, rtol=2e-3, atol=1e-4)
    assert np.ptp(half_lambert) > 0.3  # the normal matters: the direction texture was read


def test_procedural_directional_lightmap_binds_a_generated_direction_texture(tmp_path):
    scene_path = tmp_path / "scene.yaml"
    scene_path.write_text(LIGHTMAPPED.replace("{LIGHTMAP}", "{type: procedural, resolution: 64, directional: true}"))
    scene = load_scene(str(scene_path))
    r = Renderer(scene, (64, 64))
    kws = scene_keywords(scene)
    on, pos = r.render_debug(LIT, kws, "baked_gi")
    off, _ = r.render_debug(LIT, kws - {"DIRLIGHTMAP_COMBINED"}, "baked_gi")
    mask = pos[..., 3] > 0.5
    ratio = on[mask][:, 1] / np.maximum(off[mask][:, 1], 1e-6)
    d = procedural_lightmap_direction(64)
    # The half-Lambert factor over the rebalancing w stays within what the texture allows.
    lo = (0.5 - 0.5 * 0.8) / d[0, 0, 3]
    hi = (0.5 + 0.5 * 0.8) / d[0, 0, 3]
    assert ratio.min() >= lo - 1e-3 and ratio.max() <= hi + 1e-3
    assert np.ptp(ratio) > 0.3
    assert np.array_equal(d, procedural_lightmap_direction(64))  # deterministic


# ---- Subtractive mode ---------------------------------------------------------------------------


def urp_subtract_main_light(light_dir, light_color, shadow_atten, normal, baked_gi, strength, shadow_color):
    """URP's SubtractDirectMainLightFromLightmap (GlobalIllumination.hlsl)."""
    contribution = np.clip(normal @ light_dir, 0.0, 1.0)
    lambert = light_color[None, :] * contribution[:, None]
    subtracted = baked_gi - lambert * (1.0 - shadow_atten)[:, None]
    realtime_shadow = np.maximum(subtracted, shadow_color[None, :])
    realtime_shadow = baked_gi + (realtime_shadow - baked_gi) * strength
    return np.minimum(baked_gi, realtime_shadow)


@pytest.mark.parametrize("color", [None, (0.1, 0.2, 0.05)])
def test_subtractive_lighting_floors_shadowed_lightmaps_at_the_realtime_shadow_colour(tmp_path, color):
    extra = "" if color is None else f", realtime_shadow_color: [{color[0]}, {color[1]}, {color[2]}]"
    scene_path = tmp_path / "scene.yaml"
    scene_path.write_text(LIGHTMAPPED.replace("{LIGHTMAP}", "{type: procedural, shadow_mixing: true" + extra + "}"))
    scene = load_scene(str(scene_path))
    uniform = subtractive_shadow_color(scene)
    srgb = (0.42, 0.478, 0.627) if color is None else color  # Unity's default Realtime Shadow Color
    np.testing.assert_allclose(uniform[:3], srgb_to_linear(np.asarray(srgb)), rtol=1e-12)
    prog = runtime_program(
        "vec4 evaluate(vec4 IN) {\n"
        "    Light light = GetMainLight();\n"
        "    light.shadowAttenuation = IN.w;\n"
        "    return vec4(SubtractDirectMainLightFromLightmap(light, normalize(IN.xyz), vec3(0.6, 0.5, 0.4)), 0.0);\n}",
        {"SubtractDirectMainLightFromLightmap", "GetMainLight"})
    rng = np.random.default_rng(4)
    n = rng.normal(size=(128, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    atten = rng.uniform(0.0, 1.0, 128)
    to_light = np.array([0.3, 0.8, 0.5]) / np.linalg.norm([0.3, 0.8, 0.5])
    got = evaluate(prog, np.c_[n, atten].astype("f4"), {
        "_MainLightPosition": (*to_light, 0.0), "_MainLightColor": (2.0, 2.0, 2.0, 1.0),
        "_MainLightShadowParams": (0.9, 0.0, 0.0, 1.0), "_SubtractiveShadowColor": uniform})
    want = urp_subtract_main_light(to_light, np.full(3, 2.0), atten, n, np.array([[0.6, 0.5, 0.4]]), 0.9,
                                   np.asarray(uniform[:3]))
    np.testing.assert_allclose(got[:, :3], want, atol=2e-6, rtol=0)
    floor = 0.1 * np.array([0.6, 0.5, 0.4]) + 0.9 * np.asarray(uniform[:3])
    assert np.isclose(want, floor[None, :], atol=1e-9).all(axis=1).sum() > 5  # on the floor (black before)


def test_subtractive_shadow_colour_is_bound_in_the_preview(tmp_path):
    scene_path = tmp_path / "scene.yaml"
    scene_path.write_text(LIGHTMAPPED.replace("{LIGHTMAP}", "{type: procedural, shadow_mixing: true}"))
    scene = load_scene(str(scene_path))
    r = Renderer(scene, (32, 32))
    kws = scene_keywords(scene)
    assert {"LIGHTMAP_ON", "LIGHTMAP_SHADOW_MIXING"} <= kws and "SHADOWS_SHADOWMASK" not in kws
    from customlit.targets.variants import pass_variant

    prog = r.program(LIT, "ForwardLit", pass_variant(LIT, "ForwardLit", kws))
    r.light_uniforms(prog, None, None)
    assert prog["_SubtractiveShadowColor"].value == pytest.approx(subtractive_shadow_color(scene))


def test_lightmap_direction_keys_are_checked(tmp_path):
    from customlit.errors import CustomLitError

    _png(tmp_path / "light.png", (200, 150, 100, 255))
    bad = {"{type: image, path: light.png, directional: true}": "no direction texture",
           "{type: image, path: light.png, direction_path: light.png}": "directional is false",
           "{type: procedural, direction_path: light.png}": "applies only to type: image",
           "{type: procedural, realtime_shadow_color: [1.5, 0, 0]}": "out of range"}
    for text, message in bad.items():
        path = tmp_path / "bad.yaml"
        path.write_text(LIGHTMAPPED.replace("{LIGHTMAP}", text))
        with pytest.raises(CustomLitError, match=message) as exc:
            load_scene(str(path))
        assert exc.value.pos.line == 6, text



# ---- Forward+ -----------------------------------------------------------------------------------


def urp_cluster_walk(zbins: np.ndarray, tiles: np.ndarray, fp0, fp1, uv, view_z: float,
                     header_index: int = 0) -> list[int]:
    """The entity indices URP's ClusterInit / ClusterNext (Clustering.hlsl, the path with
    reflection probes in the clusters) visit, transcribed to Python integers."""
    words = int(fp1[3])
    tile = int(uv[1] * fp1[1]) * int(fp1[2]) + int(uv[0] * fp1[0])
    tile_offset = tile * words
    zbase = int(np.log2(view_z) * fp0[0] + fp0[1])
    zbase = min(4 * 64 - 1, zbase) * (2 + words)
    next_max = int(zbins[zbase + header_index])
    zoffset = zbase + 2
    mask, out = 0, []
    while True:
        max_index = next_max >> 16
        while mask == 0 and (next_max & 0xFFFF) <= max_index:
            word = (next_max & 0xFFFF) >> 5
            mask = int(tiles[tile_offset + word]) & int(zbins[zoffset + word]) \
                & ((0xFFFFFFFF << (next_max & 31)) & 0xFFFFFFFF) \
                & (0xFFFFFFFF >> (31 - min(31, max_index - word * 32)))
            next_max = (next_max + 32) & ~31
        if mask == 0:
            return out
        bit = (mask & -mask).bit_length() - 1
        mask ^= 1 << bit
        out.append(((next_max - 32) & (0xFFFF & ~31)) + bit)


def test_the_cluster_walk_follows_urps_data_layout():
    rng = np.random.default_rng(17)
    words = 2  # 64 entities per cluster: the walk crosses a word boundary
    tiles_x, tiles_y, zbin_count = 4, 3, 5
    tiles = np.zeros(256, dtype=np.uint32)
    tiles[: tiles_x * tiles_y * words] = rng.integers(0, 2**32, tiles_x * tiles_y * words, dtype=np.uint64)
    zbins = np.zeros(256, dtype=np.uint32)
    for b in range(zbin_count):
        first, last = sorted(rng.integers(0, 50, 2))
        zbins[b * (2 + words): (b + 1) * (2 + words)] = [
            (int(last) << 16) | int(first), 0xFFFF, *rng.integers(0, 2**32, words, dtype=np.uint64)]
    near, far = 0.1, 40.0
    scale = zbin_count / (np.log2(far) - np.log2(near))
    fp0 = (scale, -np.log2(near) * scale, 50.0, 2.0)
    fp1 = (tiles_x * 0.999, tiles_y * 0.999, float(tiles_x), float(words))
    samples = np.c_[rng.uniform(0, 1, (40, 2)), rng.uniform(near * 1.01, far * 0.99, 40)]
    # Each sample is a view-space point straight ahead: its view depth is -z.
    prog = runtime_program(
        "vec4 evaluate(vec4 IN) {\n"
        "    ClusterIterator it = ClusterInit(IN.xy, vec3(0.0, 0.0, -IN.z), 0);\n"
        "    uint lightIndex;\n    float count = 0.0;\n    float lo = 0.0;\n    float hi = 0.0;\n"
        "    while (ClusterNext(it, lightIndex)) {\n"
        "        if (lightIndex < 24u) lo += exp2(float(lightIndex)); else hi += exp2(float(lightIndex - 24u));\n"
        "        count += 1.0;\n    }\n"
        "    return vec4(count, lo, hi, 0.0);\n}", {"ClusterInit", "ClusterNext", "TransformWorldToView"})
    from customlit.render.preview import _mat_bytes

    got = evaluate(prog, samples.astype("f4"), {
        "_FPParams0": fp0, "_FPParams1": fp1, "unity_MatrixV": _mat_bytes(np.eye(4)),
        "urp_ZBins": zbins.astype("u4").reshape(64, 4), "urp_Tiles": tiles.astype("u4").reshape(64, 4)})
    visited = 0
    for (u, v, z), (count, lo, hi, _) in zip(samples, got, strict=True):
        want = urp_cluster_walk(zbins, tiles, fp0, fp1, (u, v), float(np.float32(z)))
        assert count == len(want)
        assert lo == sum(2.0 ** i for i in want if i < 24) and hi == sum(2.0 ** (i - 24) for i in want if i >= 24)
        visited += len(want)
    assert visited > 100


FORWARD_PLUS_SCENE = """\
customlit_scene: 1
mesh: {type: sphere, radius: 0.8, segments: 48, rings: 24}
ground: {type: plane, size: 8, translate: [0, -0.8, 0]}
camera: {position: [0, 1.2, 4.0], target: [0, -0.2, 0], fov: 40}
rendering_path: PATH
lights:
  - {type: directional, intensity: 1.5, direction: [-0.3, -0.8, -0.5], shadows: hard}
  - {type: point, color: [1.0, 0.55, 0.25], intensity: 4.0, position: [1.6, 0.6, 1.2], range: 6}
  - {type: directional, color: [0.3, 0.4, 1.0], intensity: 1.0, direction: [0.6, -0.2, -0.7]}
  - {type: spot, color: [0.45, 0.65, 1.0], intensity: 12.0, position: [-1.8, 2.6, 1.6],
     direction: [1.8, -2.6, -1.6], range: 9, spot_angle: 40, shadows: hard}
ambient: {color: [0.05, 0.05, 0.05]}
background: [0, 0, 0]
"""


@pytest.mark.parametrize("graph", ["lit", "hair", "toon"])
def test_a_forward_plus_render_equals_the_per_object_render(tmp_path, graph):
    cg = compile_graph(load_graph(str(ROOT / "graphs" / f"{graph}.yaml")))
    frames = {}
    for path in ("forward", "forward_plus"):
        scene_path = tmp_path / f"{path}.yaml"
        scene_path.write_text(FORWARD_PLUS_SCENE.replace("PATH", path))
        scene = load_scene(str(scene_path))
        kws = scene_keywords(scene)
        assert ("_FORWARD_PLUS" in kws) == (path == "forward_plus")
        assert ("_ADDITIONAL_LIGHTS" in kws) == (path == "forward")  # URP turns it off under Forward+
        r = Renderer(scene, (64, 64))
        frames[path] = r.render(cg, kws).hdr
        if path == "forward_plus":  # the clustered loop really draws the lights
            dark = r.render(cg, kws - {"_FORWARD_PLUS"}).hdr
    np.testing.assert_allclose(frames["forward_plus"], frames["forward"], atol=2e-5, rtol=1e-5)
    assert np.abs(frames["forward"] - dark).max() > 0.1


# ---- Reflection probes --------------------------------------------------------------------------


def urp_probe_weight(p: np.ndarray, box_min, box_max, blend: float) -> np.ndarray:
    """URP's CalculateProbeWeight."""
    d = np.minimum(p - np.asarray(box_min), np.asarray(box_max) - p) / blend
    return np.clip(d.min(axis=1), 0.0, 1.0)


def urp_probe_blend(p, u: dict, colors) -> tuple[np.ndarray, np.ndarray]:
    """URP's CalculateIrradianceFromReflectionProbes for constant-colour cubemaps (probe 0,
    probe 1, sky), and the weights it used (w0, w1, total) for the threshold guard."""
    lo0, hi0 = np.array(u["unity_SpecCube0_BoxMin"]), np.array(u["unity_SpecCube0_BoxMax"])
    lo1, hi1 = np.array(u["unity_SpecCube1_BoxMin"]), np.array(u["unity_SpecCube1_BoxMax"])
    diff = np.sum((hi0[:3] - lo0[:3]) ** 2) - np.sum((hi1[:3] - lo1[:3]) ** 2)
    sign = lo1[3]
    p0_dominant = sign > 0 or (sign == 0 and diff < -1e-4)
    p1_dominant = sign < 0 or (sign == 0 and diff > 1e-4)
    d0 = urp_probe_weight(p, lo0[:3], hi0[:3], hi0[3])
    d1 = urp_probe_weight(p, lo1[:3], hi1[:3], hi1[3])
    w0 = np.minimum(d0, 1 - d1) if p1_dominant else d0
    w1 = np.minimum(d1, 1 - d0) if p0_dominant else d1
    total = w0 + w1
    w0, w1 = w0 / np.maximum(total, 1.0), w1 / np.maximum(total, 1.0)
    c0 = np.asarray(colors[0]) * u["unity_SpecCube0_HDR"][0]
    c1 = np.asarray(colors[1]) * u["unity_SpecCube1_HDR"][0]
    out = np.where((w0 > 0.01)[:, None], w0[:, None] * c0, 0.0) + np.where((w1 > 0.01)[:, None], w1[:, None] * c1, 0.0)
    out += np.where((total < 0.99)[:, None], (1 - total)[:, None] * np.asarray(colors[2]), 0.0)
    return out, np.stack([w0, w1, total], axis=1)


PROBES_SCENE = """\
customlit_scene: 1
mesh: {type: sphere, radius: 0.5}
reflection_probes:
  blending: BLEND
  box_projection: BOX
  probes:
    - {position: [0, 0.5, 0], box_size: [4, 3, 4], blend_distance: 1.0, importance: IMP0}
    - {position: [2.5, 0.5, 0], box_size: [3, 3, 3], box_offset: [0.5, 0, 0], blend_distance: 0.6,
       intensity: 1.5, tint: [0.2, 0.9, 0.4]}
"""


def _constant_cube(color):
    from customlit.render.context import gl_context

    data = np.tile(np.asarray(color, dtype="f4"), 6)
    cube = gl_context().texture_cube((1, 1), 3, None, dtype="f4")
    for face in range(6):
        cube.write(face, data[face * 3: face * 3 + 3].tobytes())
    return cube


@pytest.mark.parametrize("importance", [1, 2, 0])
def test_reflection_probe_blending_weights_follow_urp(tmp_path, importance):
    from customlit.render.preview import reflection_probe_uniforms

    path = tmp_path / "probes.yaml"
    path.write_text(PROBES_SCENE.replace("BLEND", "true").replace("BOX", "false").replace("IMP0", str(importance)))
    scene = load_scene(str(path))
    assert "_REFLECTION_PROBE_BLENDING" in scene_keywords(scene)
    u = reflection_probe_uniforms(scene)
    assert u["unity_SpecCube1_BoxMin"][3] == np.sign(importance - 1)
    colors = [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)]
    textures = {"unity_SpecCube0": _constant_cube(colors[0]), "unity_SpecCube1": _constant_cube(colors[1]),
                "_GlossyEnvironmentCubeMap": _constant_cube(colors[2])}
    prog = runtime_program("vec4 evaluate(vec4 IN) { return vec4(GlossyEnvironmentReflection("
                           "vec3(0.3, 0.8, 0.52), IN.xyz, 0.4, 1.0), 0.0); }",
                           {"GlossyEnvironmentReflection"}, ("_REFLECTION_PROBE_BLENDING",))
    rng = np.random.default_rng(importance)
    p = np.c_[rng.uniform(-2.5, 5.0, 600), rng.uniform(-1.5, 2.5, 600), rng.uniform(-2.5, 2.5, 600)]
    got = evaluate(prog, p.astype("f4"), u, textures)[:, :3]
    want, w = urp_probe_blend(p.astype("f4").astype(np.float64), u, colors)
    away = (np.abs(w[:, :2] - 0.01) > 1e-3).all(axis=1) & (np.abs(w[:, 2] - 0.99) > 1e-3)
    np.testing.assert_allclose(got[away], want[away], atol=2e-4, rtol=0)
    assert ((w[:, 0] > 0.05) & (w[:, 1] > 0.05)).sum() > 5  # real blends, not one probe at a time
    assert (w[:, 2] < 0.5).sum() > 5  # and the sky takes what is left outside both boxes


def urp_box_projected_direction(r, p, probe_position, box_min, box_max, enabled: bool):
    """URP's BoxProjectedCubemapDirection."""
    if not enabled:
        return r
    bounds = np.where(r > 0.0, np.asarray(box_max), np.asarray(box_min))
    fa = ((bounds - p) / r).min(axis=1)
    return (p - np.asarray(probe_position)) + r * fa[:, None]


def test_box_projection_follows_urp(tmp_path):
    from customlit.render.preview import reflection_probe_uniforms

    path = tmp_path / "probes.yaml"
    path.write_text(PROBES_SCENE.replace("BLEND", "false").replace("BOX", "true").replace("IMP0", "1"))
    scene = load_scene(str(path))
    assert {"_REFLECTION_PROBE_BOX_PROJECTION"} <= scene_keywords(scene)
    u = reflection_probe_uniforms(scene)
    assert u["unity_SpecCube0_ProbePosition"] == (0.0, 0.5, 0.0, 1.0)  # the probe's toggle follows the asset's
    prog = runtime_program(
        "vec4 evaluate(vec4 IN) { return vec4(BoxProjectedCubemapDirection(normalize(vec3(IN.w, 0.7, -0.4)), IN.xyz, "
        "unity_SpecCube0_ProbePosition, unity_SpecCube0_BoxMin, unity_SpecCube0_BoxMax), 0.0); }",
        {"BoxProjectedCubemapDirection"})
    rng = np.random.default_rng(5)
    p = np.c_[rng.uniform(-1.9, 1.9, 200), rng.uniform(-0.9, 1.9, 200), rng.uniform(-1.9, 1.9, 200),
              rng.uniform(-1.0, 1.0, 200)].astype("f4")
    got = evaluate(prog, p, u)[:, :3]
    r = np.c_[p[:, 3], np.full(200, 0.7), np.full(200, -0.4)].astype(np.float64)
    r /= np.linalg.norm(r, axis=1, keepdims=True)
    want = urp_box_projected_direction(r, p[:, :3].astype(np.float64), u["unity_SpecCube0_ProbePosition"][:3],
                                       u["unity_SpecCube0_BoxMin"][:3], u["unity_SpecCube0_BoxMax"][:3], True)
    np.testing.assert_allclose(got, want, atol=2e-4, rtol=1e-4)
    # The projected direction points from the capture position to where the ray leaves the box.
    exit_point = want + np.asarray(u["unity_SpecCube0_ProbePosition"][:3])
    lo, hi = np.asarray(u["unity_SpecCube0_BoxMin"][:3]), np.asarray(u["unity_SpecCube0_BoxMax"][:3])
    on_face = (np.abs(exit_point - lo) < 1e-5) | (np.abs(exit_point - hi) < 1e-5)
    assert on_face.any(axis=1).all()


def test_reflection_probes_change_the_preview_only_where_the_scene_asks(tmp_path):
    path = tmp_path / "probes.yaml"
    path.write_text(PROBES_SCENE.replace("BLEND", "true").replace("BOX", "true").replace("IMP0", "1")
                    + "camera: {position: [1.2, 0.8, 3.0], target: [0.8, 0.4, 0]}\nbackground: [0, 0, 0]\n")
    scene = load_scene(str(path))
    kws = scene_keywords(scene)
    r = Renderer(scene, (48, 48))
    blended = r.render(LIT, kws).hdr
    plain = r.render(LIT, kws - {"_REFLECTION_PROBE_BLENDING", "_REFLECTION_PROBE_BOX_PROJECTION"}).hdr
    assert np.abs(blended - plain).max() > 0.01
    no_probes = Renderer(load_scene(str(ROOT / "scenes" / "sphere.yaml")), (48, 48))
    assert not {"_REFLECTION_PROBE_BLENDING", "_REFLECTION_PROBE_BOX_PROJECTION"} & scene_keywords(no_probes.scene)


def test_reflection_probe_keys_are_checked(tmp_path):
    from customlit.errors import CustomLitError

    base = "customlit_scene: 1\nmesh: {type: sphere}\nreflection_probes:\n  probes:\n"
    bad = {"    - {box_size: [1, 0, 1]}\n": ("box_size[1] must be greater than 0", 5),
           "    - {}\n    - {}\n    - {}\n": ("too many reflection probes: 3", 7),
           "    - {blend: 1}\n": ("blend", 5)}
    for text, (message, line) in bad.items():
        path = tmp_path / "bad.yaml"
        path.write_text(base + text)
        with pytest.raises(CustomLitError, match=re.escape(message)) as exc:
            load_scene(str(path))
        assert exc.value.pos.line == line, text


# ---- Light cookies ------------------------------------------------------------------------------


def urp_oct_quad_encode(n: np.ndarray) -> np.ndarray:
    """core's PackNormalOctQuadEncode."""
    n = n / np.maximum(np.abs(n).sum(axis=1, keepdims=True), 1e-6)
    t = np.clip(-n[:, 2], 0.0, 1.0)
    return n[:, :2] + np.stack([np.where(n[:, 0] >= 0, t, -t), np.where(n[:, 1] >= 0, t, -t)], axis=1)


def urp_cookie_uv(kind: str, m: np.ndarray, p: np.ndarray, rect, repeat: bool = True) -> np.ndarray:
    """URP's ComputeLightCookieUVDirectional / Spot / Point (LightCookie.hlsl)."""
    h = np.c_[p, np.ones(len(p))] @ m.T
    if kind == "directional":
        uv = h[:, :2] * 0.5 + 0.5
        if repeat:
            uv = uv - np.floor(uv)
    elif kind == "spot":
        uv = np.clip(h[:, :2] / h[:, 3:4] * 0.5 + 0.5, 0.0, 1.0)
    else:
        d = h[:, :3] / h[:, 3:4]
        uv = np.clip(urp_oct_quad_encode(d / np.linalg.norm(d, axis=1, keepdims=True)) * 0.5 + 0.5, 0.0, 1.0)
    return np.asarray(rect[:2]) * uv + np.asarray(rect[2:])


def _nearest_texture(img: np.ndarray, repeat: bool):
    from customlit.render.context import gl_context

    ctx = gl_context()
    tex = ctx.texture((img.shape[1], img.shape[0]), 4, np.ascontiguousarray(img, dtype="f4").tobytes(), dtype="f4")
    tex.filter = (ctx.NEAREST, ctx.NEAREST)
    tex.repeat_x = tex.repeat_y = repeat
    return tex


def _lookup(img: np.ndarray, uv: np.ndarray, repeat: bool) -> tuple[np.ndarray, np.ndarray]:
    """Nearest texel of ``img`` at ``uv`` and whether uv is safely inside a texel."""
    h, w = img.shape[:2]
    xy = uv * np.array([w, h])
    safe = (np.abs(xy - np.round(xy)) > 0.03).all(axis=1)
    ij = np.floor(xy).astype(int)
    ij = np.mod(ij, [w, h]) if repeat else np.clip(ij, 0, [w - 1, h - 1])
    return img[ij[:, 1], ij[:, 0]], safe


def test_main_light_cookie_follows_urp(tmp_path):
    from customlit.render.preview import _mat_bytes, cookie_world_to_light
    from customlit.render.scene import Cookie, Light

    rng = np.random.default_rng(8)
    img = rng.uniform(0.0, 1.0, (4, 4, 4)).astype("f4")
    light = Light("directional", direction=(0.3, -0.9, -0.2), cookie=Cookie(tmp_path / "c.png", (3.0, 2.0)))
    m = cookie_world_to_light(light)
    p = rng.uniform(-4.0, 4.0, (300, 3))
    for fmt, channels in ((0.0, slice(0, 3)), (1.0, [3, 3, 3]), (2.0, [0, 0, 0])):
        prog = runtime_program("vec4 evaluate(vec4 IN) { return vec4(SampleMainLightCookie(IN.xyz), 0.0); }",
                               {"SampleMainLightCookie"})
        got = evaluate(prog, p.astype("f4"), {"_MainLightWorldToLight": _mat_bytes(m),
                                              "_MainLightCookieTextureFormat": fmt},
                       {"_MainLightCookieTexture": _nearest_texture(img, True)})[:, :3]
        texel, safe = _lookup(img, urp_cookie_uv("directional", m, p, (1, 1, 0, 0), repeat=False), True)
        np.testing.assert_allclose(got[safe], texel[safe][:, channels], atol=1e-6)
        assert safe.mean() > 0.7
    got = evaluate(prog, p.astype("f4"), {"_MainLightCookieTextureFormat": -1.0})  # no cookie: white
    assert np.all(got[:, :3] == 1.0)


@pytest.mark.parametrize("kind", ["spot", "directional", "point"])
def test_additional_light_cookie_follows_urp(tmp_path, kind):
    from customlit.render.preview import UNITY_LIGHT_TYPES, cookie_world_to_light
    from customlit.render.scene import Cookie, Light

    rng = np.random.default_rng(9)
    atlas = rng.uniform(0.0, 1.0, (4, 8, 4)).astype("f4")  # two 4x4 rects side by side
    cookie = Cookie(tmp_path / "c.png", (2.5, 2.5))
    light = {"spot": Light("spot", position=(0.5, 3.0, 0.5), direction=(0.0, -1.0, 0.1), range=8.0, spot_angle=70.0,
                           cookie=cookie),
             "directional": Light("directional", direction=(0.2, -0.8, -0.5), cookie=cookie),
             "point": Light("point", position=(0.2, 1.0, -0.3), range=6.0, cookie=cookie)}[kind]
    m = cookie_world_to_light(light)
    rect = (0.5, 1.0, 0.5, 0.0)  # the light's cookie is the right half of the atlas
    p = np.c_[rng.uniform(-1.5, 1.5, 400), rng.uniform(-1.0, 0.5, 400), rng.uniform(-1.5, 1.5, 400)]
    prog = runtime_program("vec4 evaluate(vec4 IN) { return vec4(SampleAdditionalLightCookie(1, IN.xyz), 0.0); }",
                           {"SampleAdditionalLightCookie"})
    mats = np.stack([np.eye(4), m.T]).astype("f4")
    uniforms = {"_AdditionalLightsCookieEnableBits": np.array([0b10], "u4"),
                "_AdditionalLightsCookieAtlasUVRects": np.array([[0, 0, 0, 0], rect] + [[0] * 4] * 6, "f4"),
                "_AdditionalLightsLightTypes": np.array([0, UNITY_LIGHT_TYPES[kind]] + [0] * 6, "f4"),
                "_AdditionalLightsWorldToLights": np.concatenate([mats, np.tile(np.eye(4), (6, 1, 1))]).astype("f4"),
                "_AdditionalLightsCookieAtlasTextureFormat": 0.0}
    textures = {"_AdditionalLightsCookieAtlasTexture": _nearest_texture(atlas, False)}
    got = evaluate(prog, p.astype("f4"), uniforms, textures)
    texel, safe = _lookup(atlas, urp_cookie_uv(kind, m, p, rect), False)
    np.testing.assert_allclose(got[safe][:, :3], texel[safe][:, :3], atol=1e-6)
    assert safe.mean() > 0.7 and np.ptp(texel[safe][:, 0]) > 0.3
    uniforms["_AdditionalLightsCookieEnableBits"] = np.array([0b01], "u4")  # light 1 has none
    assert np.all(evaluate(prog, p[:8].astype("f4"), uniforms)[:, :3] == 1.0)


COOKIE_SCENE = """\
customlit_scene: 1
mesh: {type: plane, size: 4, subdivisions: 4}
camera: {position: [0, 4, 0.01], target: [0, 0, 0], fov: 50}
lights:
  - {type: directional, intensity: 2, direction: [0, -1, 0], cookie: {path: cookie.png, size: [2, 2]}}
ambient: {color: [0, 0, 0]}
environment: {sky_top: [0, 0, 0], sky_horizon: [0, 0, 0], ground: [0, 0, 0], sun_intensity: 0}
background: [0, 0, 0]
"""


def test_a_main_light_cookie_modulates_the_preview(tmp_path):
    img = np.full((8, 8, 4), 255, dtype=np.uint8)
    img[:4, :4, :3] = 60  # one dark quadrant
    Image.fromarray(img, "RGBA").save(tmp_path / "cookie.png")
    path = tmp_path / "scene.yaml"
    path.write_text(COOKIE_SCENE)
    scene = load_scene(str(path))
    kws = scene_keywords(scene)
    assert "_LIGHT_COOKIES" in kws
    r = Renderer(scene, (64, 64))
    with_cookie = r.render(LIT, kws).hdr
    without = r.render(LIT, kws - {"_LIGHT_COOKIES"}).hdr
    lit = without[..., 1] > 1e-3
    ratio = with_cookie[..., 1][lit] / without[..., 1][lit]
    # The cookie's dark texel (60/255, bilinear at its edges) and white ones, tiling every 2 m.
    assert ratio.min() == pytest.approx(60 / 255, abs=0.02) and ratio.max() == pytest.approx(1.0, abs=1e-3)
    assert 0.1 < (ratio < 0.5).mean() < 0.4


# ---- SSAO ---------------------------------------------------------------------------------------


def urp_ao_factor(ssao_texel: np.ndarray, param, occlusion: float, transparent: bool) -> np.ndarray:
    """URP's GetScreenSpaceAmbientOcclusion then CreateAmbientOcclusionFactor: (indirect, direct)."""
    if transparent:
        ao = np.ones_like(ssao_texel)
        return np.stack([np.minimum(ao, occlusion), ao], axis=1)
    ao = np.clip(ssao_texel + (1.0 - param[0]), 0.0, 1.0)
    return np.stack([np.minimum(ao, occlusion), 1.0 + (ao - 1.0) * param[3]], axis=1)


@pytest.mark.parametrize(("transparent", "param"), [(False, (1.0, 0, 0, 0.25)), (False, (0.0, 0, 0, 0.0)),
                                                    (True, (1.0, 0, 0, 0.25))])
def test_ssao_factor_follows_urp(transparent, param):
    rng = np.random.default_rng(6)
    ao = rng.uniform(0.0, 1.0, (1, 64, 4)).astype("f4")
    defines = ("_SCREEN_SPACE_OCCLUSION",) + (("_SURFACE_TYPE_TRANSPARENT",) if transparent else ())
    prog = runtime_program(
        "vec4 evaluate(vec4 IN) {\n"
        "    AmbientOcclusionFactor f = CreateAmbientOcclusionFactor(IN.xy, 0.7);\n"
        "    return vec4(f.indirectAmbientOcclusion, f.directAmbientOcclusion, 0.0, 0.0);\n}",
        {"CreateAmbientOcclusionFactor"}, defines)
    uv = np.c_[(np.arange(64) + 0.5) / 64, np.full(64, 0.5)]
    got = evaluate(prog, uv.astype("f4"), {"_AmbientOcclusionParam": param},
                   {"_ScreenSpaceOcclusionTexture": _nearest_texture(ao, False)})
    np.testing.assert_allclose(got[:, :2], urp_ao_factor(ao[0, :, 0].astype(np.float64), param, 0.7, transparent),
                               atol=1e-6)


SSAO_SCENE = """\
customlit_scene: 1
mesh: {type: sphere, radius: 0.5, translate: [0, 0.45, 0]}
ground: {type: plane, size: 6}
camera: {position: [0, 1.6, 2.6], target: [0, 0.3, 0], fov: 40}
lights:
  - {type: directional, intensity: 2, direction: [-0.3, -0.8, -0.5]}
ambient: {color: [0.4, 0.4, 0.4]}
ssao: {intensity: 2, radius: 0.3, direct_lighting_strength: 0.5}
background: [0, 0, 0]
"""


def test_ssao_darkens_the_contact_and_not_the_open_ground_nor_transparent_surfaces(tmp_path):
    path = tmp_path / "ssao.yaml"
    path.write_text(SSAO_SCENE)
    scene = load_scene(str(path))
    kws = scene_keywords(scene)
    assert "_SCREEN_SPACE_OCCLUSION" in kws
    r = Renderer(scene, (96, 96))
    ao, pos = r.render_debug(LIT, kws, "ambient_occlusion")
    ground = (pos[..., 3] > 0.5) & (np.abs(pos[..., 1]) < 1e-3)
    d = np.linalg.norm(pos[..., [0, 2]], axis=-1)
    contact = ground & (d < 0.35)
    open_ground = ground & (d > 1.2)
    assert contact.sum() > 20 and open_ground.sum() > 200
    assert ao[..., 0][contact].mean() < 0.75
    assert np.median(ao[..., 0][open_ground]) > 0.97
    # The direct-light factor is URP's lerp(1, ssao, direct lighting strength).
    np.testing.assert_allclose(ao[..., 1][ground], 1.0 + (ao[..., 0][ground] - 1.0) * 0.5, atol=1e-5)
    # URP's rule: a transparent surface gets no SSAO.
    clear, _ = r.render_debug(LIT, kws | {"_SURFACE_TYPE_TRANSPARENT"}, "ambient_occlusion")
    assert np.all(clear[..., :2][pos[..., 3] > 0.5] == 1.0)
    on = r.render(LIT, kws).hdr
    off = r.render(LIT, kws - {"_SCREEN_SPACE_OCCLUSION"}).hdr
    assert (on[contact] < off[contact] - 1e-3).all(axis=1).mean() > 0.9


def test_the_preview_ssao_is_deterministic_and_leaves_a_flat_floor_open():
    from customlit.render.preview import ssao_from_depth
    from customlit.render.scene import SSAO, Camera

    cam = Camera(position=(0.0, 1.0, 2.0), target=(0.0, 0.0, 0.0), near=0.1, far=20.0)
    proj, view = cam.projection_matrix(1.0), cam.view_matrix()
    # The depth buffer of the plane y = 0, ray-cast per pixel.
    n = 48
    xs = (np.arange(n) + 0.5) / n * 2 - 1
    nx, ny = np.meshgrid(xs, xs)
    inv = np.linalg.inv(proj @ view)
    far = np.einsum("ij,hwj->hwi", inv, np.stack([nx, ny, np.ones_like(nx), np.ones_like(nx)], -1))
    far = far[..., :3] / far[..., 3:]
    eye = np.asarray(cam.position)
    t = -eye[1] / (far[..., 1] - eye[1])
    hit = eye + (far - eye) * t[..., None]
    clip = np.einsum("ij,hwj->hwi", proj @ view, np.concatenate([hit, np.ones((n, n, 1))], -1))
    raw = np.where((t > 0) & (t < 1), clip[..., 2] / clip[..., 3] * 0.5 + 0.5, 1.0).astype("f4")
    ao = ssao_from_depth(raw, proj, SSAO())
    sky = raw >= 1.0
    near_sky = sky | np.roll(sky, 1, 0) | np.roll(sky, -1, 0)  # the floor's far-plane edge
    assert (~near_sky).sum() > n * n // 3
    assert ao[~near_sky].min() > 0.97 and np.array_equal(ao, ssao_from_depth(raw, proj, SSAO()))
