"""Skin deep scattering (_DEEP_SCATTERING): the raw shadow-map thickness and T(d) of
models/skin/skin.hlsl on the GPU against ``reference.skin``, on synthetic shadow maps (exact
thicknesses, the map's edges, its depth range, no caster) and on the skin scene's rendered one
(thin ear against thick head, 16/24/32-bit depth, flicker with and without the bias controls),
and the SPIR-V of the forward pass with the keyword off.
"""

from __future__ import annotations

import dataclasses
import functools
import os
import re
import subprocess
import tempfile

import numpy as np
import pytest

from bench import skin_flicker as sf
from conftest import ROOT
from customlit.defs.models import MODELS
from customlit.defs.urp import PROFILES
from customlit.measure import skin as sa
from customlit.reference import skin as ref

SCENE = str(ROOT / "scenes" / "skin.yaml")
SKIN = str(ROOT / "graphs" / "skin.yaml")
#: The skin model's default thickness filter, which graphs/skin.yaml (no ``filter`` option) reads.
DEFAULT_FILTER = next(o for o in MODELS["skin"].options if o.name == "filter").default


@functools.cache
def skin():
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph

    return compile_graph(load_graph(SKIN), "urp17")


def _unit(a):
    a = np.asarray(a, dtype=np.float64)
    return a / np.linalg.norm(a, axis=-1, keepdims=True)


# ---- T(d) and the thickness read, on synthetic shadow maps ---------------------------------------


def test_transmittance_is_one_at_zero_and_decreasing():
    d = np.linspace(0.0, 40.0, 4001)
    t = ref.transmittance(d)
    assert np.allclose(t[0], 1.0, atol=1e-12)
    assert (np.diff(t, axis=0) <= 0).all() and (np.diff(t, axis=0)[:200] < 0).all()
    assert t[-1].max() < 1e-12 and np.isfinite(ref.transmittance(np.inf)).all()


def _synthetic(n_side: int = 16):
    """A 16x16 raw map: depth 0.5 on the left half, the clear value (1, GL's far) on the right."""
    dm = np.full((n_side, n_side), 0.5, np.float32)
    dm[:, n_side // 2:] = 1.0
    return dm, np.eye(4)  # shadow coordinates = world position (x, y in the map, z the depth)


def test_thickness_and_transmitted_term_match_the_reference():
    dm, m = _synthetic()
    rng = np.random.default_rng(2)
    n = 4096
    z = 0.5 + rng.uniform(0.0, 0.01, n)  # 0..10 mm behind the caster at 1000 mm per unit
    z[:8] = 0.5  # thickness exactly 0
    P = np.stack([rng.uniform(0.02, 0.45, n), rng.uniform(0.02, 0.98, n), z], axis=1)
    Ng = _unit(rng.normal(size=(n, 3)))
    L = _unit(rng.normal(size=(n, 3)))
    att = rng.uniform(0.0, 1.0, n)
    got, thick = sa.evaluate_deep_scattering(skin(), P, Ng, L, att, dm, m)
    assert np.abs(thick - (z - 0.5)).max() < 2e-7  # float32 depth, no bias
    # T at the shader's own (float32) thickness: 2e-7 units are 2e-4 mm, where T's slope reaches 7/mm.
    want = ref.deep_scattering(np.ones(3), thick * 1000.0, L, Ng, np.ones(3), att, np.ones(n))
    assert np.abs(got - want).max() < 2e-6
    assert np.allclose(got[:8], ref.deep_scattering(np.ones(3), np.zeros(8), L[:8], Ng[:8], np.ones(3), att[:8],
                                                    np.ones(8)), atol=1e-6)  # T(0) = 1
    # Decreasing in thickness: the same geometry pushed further behind the caster transmits less.
    deeper, _ = sa.evaluate_deep_scattering(skin(), P + [0.0, 0.0, 0.001], Ng, L, att, dm, m)
    assert (deeper <= got + 1e-7).all()


def test_no_transmission_outside_the_map_beyond_its_range_or_without_a_caster():
    dm, m = _synthetic()
    P = np.array([
        [0.25, 0.5, 0.502],   # inside, 2 mm behind: transmits
        [-0.1, 0.5, 0.502],   # left of the map
        [0.25, 1.2, 0.502],   # above it
        [0.25, 0.5, 1.3],     # beyond the depth range
        [0.25, 0.5, -0.2],    # in front of the near plane
        [0.75, 0.5, 0.6],     # over a texel with no caster (clear value)
    ])
    n = len(P)
    Ng = np.tile([0.0, 0.0, 1.0], (n, 1))
    L = np.tile([0.0, 0.0, -1.0], (n, 1))  # light exactly behind the surface
    got, thick = sa.evaluate_deep_scattering(skin(), P, Ng, L, np.ones(n), dm, m)
    assert got[0, 0] > 0.05 and thick[0] == pytest.approx(0.002, abs=1e-6)
    assert (got[1:] == 0.0).all() and (thick[1:] == -1.0).all()


def test_finite_for_degenerate_inputs():
    """Thickness 0 and 'infinite' (a light matrix with no depth scale), light exactly behind,
    grazing, zero-length and denormal normals: finite and non-negative."""
    dm, m = _synthetic()
    flat = m.copy()
    flat[2, :3] = 0.0  # zScale 0: the thickness would be infinite
    flat[2, 3] = 0.7
    P = np.array([[0.25, 0.5, 0.5], [0.25, 0.5, 0.9], [0.25, 0.5, 0.5 + 1e-9]] * 4)
    n = len(P)
    Ng = np.array([[0, 0, 1.0], [0, 0, 1.0], [1.0, 0, 0], [0, 0, 0.0], [0, 0, 1e-40], [0, 1.0, 0]] * 2)
    L = np.array([[0, 0, -1.0], [1.0, 0, 0], [0, 0, 1.0], [0, 0, -1.0], [0, 1.0, 0], [0, 0, -1.0]] * 2)
    for matrix in (m, flat):
        got, thick = sa.evaluate_deep_scattering(skin(), P, Ng, L, np.ones(n), dm, matrix)
        assert np.isfinite(got).all() and np.isfinite(thick).all() and (got >= 0).all()
    got, _ = sa.evaluate_deep_scattering(skin(), P, Ng, L, np.ones(n), dm, flat)
    assert (got == 0).all()


# ---- the rendered shadow map of the skin scene ---------------------------------------------------


@functools.cache
def scene_frame(depth_bits: int = 24, size=(160, 160), shadow_distance: float | None = None,
                filter: str = DEFAULT_FILTER):
    from customlit.render.preview import Renderer, scene_keywords
    from customlit.render.scene_yaml import load_scene

    scene = load_scene(SCENE)
    main = scene.main_light
    shadow = dataclasses.replace(main.shadow, depth_bits=depth_bits,
                                 **({"distance": shadow_distance} if shadow_distance else {}))
    scene.lights[scene.lights.index(main)] = dataclasses.replace(main, shadow=shadow)
    r = Renderer(scene, size)
    kws = frozenset(scene_keywords(scene) | {"_DEEP_SCATTERING"})
    cg = skin() if filter == DEFAULT_FILTER else sf.flicker_graph(None, None, filter)
    val, pos = r.render_debug(cg, kws, "deep_scattering")
    normal, _ = r.render_debug(cg, kws, "normal")
    return val.astype(np.float64), pos.astype(np.float64), normal.astype(np.float64), scene


def test_thin_shell_transmits_more_than_the_thick_blob():
    val, pos, _n, _scene = scene_frame()
    covered = pos[..., 3] > 0
    ear = covered & (pos[..., 0] > 0.17)
    head = covered & (pos[..., 0] < 0.12)
    assert ear.sum() > 200 and head.sum() > 2000
    thick = val[..., 3]
    assert 0.001 < np.median(thick[ear & (thick > 0)]) < 0.008  # the shell is 2..12 mm
    assert np.median(thick[head]) > 0.05
    t_ear = val[..., :3][ear].mean(axis=0)
    t_head = val[..., :3][head].mean(axis=0)
    assert t_ear[0] > 0.1 and t_ear[0] > 50 * t_head[0]  # measured: 0.15 against 0.0011
    assert t_ear[0] > t_ear[1] > t_ear[2]  # red travels furthest


@pytest.mark.parametrize("filter", ["point", "bilinear", "tent2"])
def test_rendered_term_matches_the_reference_per_pixel(filter):
    """The debug channel's thickness is the one the term read (the point read's, bilinear's or the
    default tent2's); every covered pixel's taps find enough caster that the coverage fade is 1
    here."""
    val, pos, normal, scene = scene_frame(filter=filter)
    covered = (pos[..., 3] > 0) & (val[..., 3] >= 0)
    main = scene.main_light
    base = np.array([0.80, 0.57, 0.47])
    Ng = _unit(normal[..., :3][covered])
    L = np.broadcast_to(_unit(main.to_light), Ng.shape)
    n = Ng.shape[0]
    strength = skin().graph.properties["_DSStrength"].default
    want = ref.deep_scattering(base, val[..., 3][covered] * 1000.0, L, Ng, main.radiance, np.ones(n),
                               np.full(n, strength))
    assert np.abs(val[..., :3][covered] - want).max() < 1e-4 * max(1.0, want.max())


def test_nothing_beyond_the_shadow_distance():
    near, pos, _n, _scene = scene_frame()
    far, pos2, _n2, _s2 = scene_frame(shadow_distance=0.3)  # the camera is 0.85 from the meshes
    covered = pos2[..., 3] > 0
    assert near[..., :3][covered].max() > 0.1
    assert (far[..., :3][covered] == 0).all()


def test_same_picture_with_16_24_and_32_bit_depth():
    terms = {b: scene_frame(b)[0][..., :3] for b in (16, 24, 32)}
    covered = scene_frame(24)[1][..., 3] > 0
    scale = terms[32][covered].mean()
    for b in (16, 24):
        diff = np.abs(terms[b] - terms[32])[covered]
        assert diff.mean() < 0.02 * scale, (b, diff.mean() / scale)
        assert np.percentile(diff, 99) < 0.25 * terms[32][covered].max()


def test_bias_controls_cut_16bit_flicker_at_least_fourfold():
    """The chart's sequence (docs/skin.md): FRAMES frames of sub-texel light jitter, 16-bit depth,
    the scene's 2048² map, URP caster bias 0; the ratio is what the chart reports for that row
    (4.2x measured; at 1024² it is only 1.3x, see docs/skin.md)."""
    res = 2048
    at_zero = sf.flicker(res, 16, 0.0, 0.0)
    at_default = sf.flicker(res, 16, None, None)
    assert at_zero > 0
    assert at_zero / at_default >= 4.0, (at_zero, at_default)


# ---- compiled out -----------------------------------------------------------------------------------


def _raw_shadow_reads(spirv_dis: str) -> int:
    """Non-comparison samples of _MainLightShadowmapTexture in a SPIR-V disassembly."""
    texture_ids = set(re.findall(r"(%\S+) = OpLoad %\S+ %_MainLightShadowmapTexture\b", spirv_dis))
    sampled = {m.group(1) for m in re.finditer(r"(%\S+) = OpSampledImage %\S+ (%\S+) ", spirv_dis)
               if m.group(2) in texture_ids}
    return sum(1 for m in re.finditer(r"OpImageSample(?:Implicit|Explicit)Lod %\S+ (%\S+)", spirv_dis)
               if m.group(1) in sampled)


@pytest.mark.parametrize("profile", list(PROFILES))
def test_forward_spirv_has_no_raw_read_with_the_keyword_off(profile):
    from customlit.check import hlsl_pass_sources, stub_root
    from customlit.compile.pipeline import compile_graph
    from customlit.defs.urp import get_profile
    from customlit.graph.loader import load_graph
    from customlit.targets.urp import urp_output

    cg = compile_graph(load_graph(SKIN), profile)
    out = urp_output(cg)
    counts = {}
    with tempfile.TemporaryDirectory() as tmp:
        with open(os.path.join(tmp, out.include_name), "w") as f:
            f.write(out.include)
        src = os.path.join(tmp, "forward.hlsl")
        with open(src, "w") as f:
            f.write(hlsl_pass_sources(out.shader)["ForwardLit"])
        version = get_profile(profile).stub_version
        for on in (False, True):
            for shadows in ("_MAIN_LIGHT_SHADOWS", "_MAIN_LIGHT_SHADOWS_CASCADE"):
                defines = [f"-D{shadows}=1", f"-DCUSTOMLIT_URP_VERSION={version}"] + (["-D_DEEP_SCATTERING=1"] if on
                                                                                      else [])
                spv = os.path.join(tmp, "f.spv")
                r = subprocess.run(["glslangValidator", "-D", "-V", "-S", "frag", "-e", "frag", f"-I{stub_root()}",
                                    f"-I{tmp}", *defines, src, "-o", spv], capture_output=True, text=True)
                assert r.returncode == 0, r.stdout + r.stderr
                dis = subprocess.run(["spirv-dis", spv], capture_output=True, text=True, check=True).stdout
                counts[(on, shadows)] = _raw_shadow_reads(dis)
    assert counts[(False, "_MAIN_LIGHT_SHADOWS")] == 0 and counts[(False, "_MAIN_LIGHT_SHADOWS_CASCADE")] == 0
    assert counts[(True, "_MAIN_LIGHT_SHADOWS")] >= 1 and counts[(True, "_MAIN_LIGHT_SHADOWS_CASCADE")] >= 1
