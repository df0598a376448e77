"""Where deep scattering's thickness comes from (skin's ``thickness: shadow | baked | combined``):
the baked ``Thickness`` port and the combined mode's fallback to it (outside the map, beyond its
depth range, no caster, beyond the shadow distance, the GL-family raw read, shadows off), run on
the GPU through the model's own CL_SkinDeepScattering against ``reference.skin``; the port's
gating by the option; and the SPIR-V of thickness: baked, which never reads the shadow map.
"""

from __future__ import annotations

import functools
import os
import subprocess
import tempfile

import numpy as np
import pytest
from test_skin_deep_scattering import _raw_shadow_reads, _synthetic, _unit

from conftest import ROOT
from customlit.errors import CustomLitError
from customlit.measure import skin as sa
from customlit.reference import skin as ref

SKIN = ROOT / "graphs" / "skin.yaml"
BAKED_CASES = 2048


@functools.cache
def skin_with(thickness: str, connect: bool = True, expr: str = "vertex.Out.g"):
    """graphs/skin.yaml with ``thickness: <mode>`` and, where ``connect``, a Thickness input."""
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph_text

    text = SKIN.read_text().replace("lighting: {model: skin}",
                                    f"lighting: {{model: skin, options: {{thickness: {thickness}}}}}")
    if connect:
        text = text.replace("  Curvature:", f"  Thickness: \"{expr}\"\n  Curvature:")
    return compile_graph(load_graph_text(text, str(SKIN)), "urp17")


def _samples(n: int, seed: int):
    """Points over the synthetic map's caster half (0..10 mm behind it), random normals and light."""
    rng = np.random.default_rng(seed)
    P = np.stack([rng.uniform(0.02, 0.45, n), rng.uniform(0.02, 0.98, n), 0.5 + rng.uniform(0.0, 0.01, n)], axis=1)
    return P, _unit(rng.normal(size=(n, 3))), _unit(rng.normal(size=(n, 3))), rng.uniform(0.0, 1.0, n), \
        rng.uniform(0.0, 8.0, n)


def _want(mode, baked, shadow_units, L, Ng, att, in_range):
    n = len(baked)
    shadow_mm = np.where(shadow_units >= 0, shadow_units * 1000.0, -1.0)
    return ref.deep_scattering_from(mode, np.ones(3), baked, shadow_mm, np.broadcast_to(in_range, (n,)), L, Ng,
                                    np.ones(3), att, np.ones(n))


@pytest.mark.parametrize("shadows", [True, False])
def test_baked_matches_the_reference_and_ignores_the_shadow_map(shadows):
    dm, m = _synthetic()
    P, Ng, L, att, baked = _samples(BAKED_CASES, 5)
    baked[:8] = 0.0  # T(0) = 1
    got, _thick = sa.evaluate_deep_scattering(skin_with("baked"), P, Ng, L, att, dm, m, baked=baked,
                                              shadows=shadows)
    want = _want("baked", baked, np.full(len(baked), -1.0), L, Ng, att, 1.0)
    assert np.abs(got - want).max() < 2e-6, np.abs(got - want).max()
    assert got[:, 0].max() > 0.1  # not trivially 0


def test_combined_uses_the_map_where_valid_and_the_baked_value_where_not():
    dm, m = _synthetic()
    P, Ng, L, att, baked = _samples(BAKED_CASES, 6)
    # The last rows leave the map, its depth range, or sit over a texel with no caster.
    k = 64
    P[-k:-48, 0] = -0.1
    P[-48:-32, 1] = 1.2
    P[-32:-16, 2] = 1.3
    P[-16:, 0] = 0.75
    got, thick = sa.evaluate_deep_scattering(skin_with("combined"), P, Ng, L, att, dm, m, baked=baked)
    assert (thick[:-k] >= 0).all() and (thick[-k:] == -1.0).all()
    assert np.abs(thick[:-k] - (P[:-k, 2] - 0.5)).max() < 2e-7
    want = _want("combined", baked, thick, L, Ng, att, 1.0)
    assert np.abs(got - want).max() < 2e-6, np.abs(got - want).max()
    # Where the map is valid the baked value does not matter; where it is not, only it does.
    other, _ = sa.evaluate_deep_scattering(skin_with("combined"), P, Ng, L, att, dm, m, baked=baked + 0.5)
    assert np.abs(other[:-k] - got[:-k]).max() < 1e-7
    assert np.abs(other - _want("combined", baked + 0.5, thick, L, Ng, att, 1.0)).max() < 2e-6
    assert np.abs(other[-k:] - got[-k:]).max() > 0.01


@pytest.mark.parametrize("fade", [0.0, 0.25, 1.0])
def test_combined_blends_into_the_baked_value_across_the_shadow_fade(fade):
    """URP's fade = saturate(d^2 z + w): w alone sets it everywhere; 1 is beyond the distance."""
    dm, m = _synthetic()
    P, Ng, L, att, baked = _samples(512, 7)
    params = {"_MainLightShadowParams": (1.0, 0.0, 0.0, fade)}
    got, thick = sa.evaluate_deep_scattering(skin_with("combined"), P, Ng, L, att, dm, m, baked=baked,
                                             uniforms=params)
    want = _want("combined", baked, thick, L, Ng, att, 1.0 - fade)
    assert np.abs(got - want).max() < 2e-6
    shadow, _ = sa.evaluate_deep_scattering(skin(), P, Ng, L, att, dm, m, uniforms=params)
    assert np.abs(shadow - _want("shadow", baked, thick, L, Ng, att, 1.0 - fade)).max() < 2e-6
    if fade == 1.0:  # beyond the shadow distance: shadow mode has nothing, combined the baked term
        assert (shadow == 0).all() and np.abs(got - _want("baked", baked, thick, L, Ng, att, 1.0)).max() < 2e-6


@pytest.mark.parametrize("how", ["gl-family read", "shadows off"])
def test_combined_falls_back_to_baked_where_the_map_gives_nothing(how):
    """Under SHADER_API_GLCORE (and GLES3) the raw read reports the clear value, and with main-light
    shadows off there is no map: shadow mode transmits nothing, combined the baked term."""
    dm, m = _synthetic()
    P, Ng, L, att, baked = _samples(512, 8)
    kw = {"defines": ("SHADER_API_GLCORE",)} if how == "gl-family read" else {"shadows": False}
    got, _ = sa.evaluate_deep_scattering(skin_with("combined"), P, Ng, L, att, dm, m, baked=baked, **kw)
    want = _want("baked", baked, np.full(len(baked), -1.0), L, Ng, att, 1.0)
    assert np.abs(got - want).max() < 2e-6 and got[:, 0].max() > 0.1
    if how == "gl-family read":  # today's behaviour, kept for thickness: shadow
        shadow, _ = sa.evaluate_deep_scattering(skin(), P, Ng, L, att, dm, m, **kw)
        assert (shadow == 0).all()


@functools.cache
def skin():
    return skin_with("shadow", connect=False)


def test_the_thickness_input_needs_baked_or_combined():
    with pytest.raises(CustomLitError) as e:
        skin_with("shadow")
    msg = str(e.value)
    assert "reads input 'Thickness' only with option thickness: baked or combined" in msg
    assert e.value.pos is not None and e.value.pos.line > 0
    assert skin().spec.port("Thickness") is None and skin_with("baked").spec.port("Thickness") is not None


def test_unconnected_thickness_defaults_to_no_transmission():
    dm, m = _synthetic()
    P, Ng, L, att, _b = _samples(256, 9)
    P[:, 0] = 0.75  # no caster: combined takes the port's default, 16 mm
    cg = skin_with("combined", connect=False)
    got, _ = sa.evaluate_deep_scattering(cg, P, Ng, L, att, dm, m, baked=np.full(len(P), 16.0))
    assert cg.spec.port("Thickness").default == "16.0" and got.max() < 1e-12
    # ... which the author of thickness: combined did not mean: a warning at the option's value.
    msgs = [w for w in cg.warnings if "reads input 'Thickness'" in str(w)]
    assert len(msgs) == 1 and msgs[0].pos is not None and msgs[0].pos.line > 0, cg.warnings
    assert not [w for w in skin_with("combined").warnings if "Thickness" in str(w)]


def test_baked_spirv_never_reads_the_shadow_map():
    """thickness: baked with main-light shadows and the keyword on: no raw shadow-map read;
    combined still has one."""
    from customlit.check import hlsl_pass_sources, stub_root
    from customlit.defs.urp import get_profile
    from customlit.targets.urp import urp_output

    counts = {}
    with tempfile.TemporaryDirectory() as tmp:
        for mode in ("baked", "combined"):
            out = urp_output(skin_with(mode))
            with open(os.path.join(tmp, out.include_name), "w") as f:
                f.write(out.include)
            src = os.path.join(tmp, f"forward_{mode}.hlsl")
            with open(src, "w") as f:
                f.write(hlsl_pass_sources(out.shader)["ForwardLit"])
            defines = ["-D_MAIN_LIGHT_SHADOWS=1", "-D_DEEP_SCATTERING=1",
                       f"-DCUSTOMLIT_URP_VERSION={get_profile('urp17').stub_version}"]
            spv = os.path.join(tmp, "f.spv")
            r = subprocess.run(["glslangValidator", "-D", "-V", "-S", "frag", "-e", "frag", f"-I{stub_root()}",
                                f"-I{tmp}", *defines, src, "-o", spv], capture_output=True, text=True)
            assert r.returncode == 0, r.stdout + r.stderr
            counts[mode] = _raw_shadow_reads(subprocess.run(["spirv-dis", spv], capture_output=True, text=True,
                                                            check=True).stdout)
    assert counts == {"baked": 0, "combined": counts["combined"]} and counts["combined"] >= 1


@pytest.mark.parametrize("distance", [3.0, 0.3])
def test_preview_combined_keeps_the_effect_beyond_the_shadow_distance(distance):
    """scenes/skin.yaml drawn with thickness: combined and a 2 mm Thickness: inside the shadow
    distance (3 m) every pixel with a valid read shows the shadow mode's term (the others the
    baked one); beyond it (0.3 m: the camera is 0.85 m away) every pixel shows the baked one, where
    shadow mode shows nothing (test_skin_deep_scattering.test_nothing_beyond_the_shadow_distance)."""
    import dataclasses

    from test_skin_deep_scattering import SCENE

    from customlit.render.preview import Renderer, scene_keywords
    from customlit.render.scene_yaml import load_scene

    scene = load_scene(SCENE)
    main = scene.main_light
    scene.lights[scene.lights.index(main)] = dataclasses.replace(
        main, shadow=dataclasses.replace(main.shadow, distance=distance))
    kws = frozenset(scene_keywords(scene) | {"_DEEP_SCATTERING"})
    r = Renderer(scene, (96, 96))
    combined, pos = r.render_debug(skin_with("combined", expr="2.0"), kws, "deep_scattering")
    shadow, _ = r.render_debug(skin(), kws, "deep_scattering")
    normal, _ = r.render_debug(skin(), kws, "normal")
    covered = pos[..., 3] > 0
    Ng = _unit(normal[..., :3][covered].astype(np.float64))
    n = len(Ng)
    L = np.broadcast_to(_unit(main.to_light), Ng.shape)
    strength = np.full(n, skin().graph.properties["_DSStrength"].default)
    baked = ref.deep_scattering(np.array([0.80, 0.57, 0.47]), np.full(n, 2.0), L, Ng, main.radiance, np.ones(n),
                                strength)
    got = combined[..., :3][covered].astype(np.float64)
    valid = combined[..., 3][covered] >= 0
    scale = max(1.0, baked.max())
    if distance < 1.0:  # everything beyond the shadow distance: the baked term everywhere
        assert (shadow[..., :3][covered] == 0).all()
        assert np.abs(got - baked).max() < 1e-4 * scale and got[:, 0].max() > 0.1
    else:  # the fade is 0 here: the map's term where valid, the baked one elsewhere
        assert valid.sum() > 1000  # (a rim pixel or so may have no caster: the probe tests cover that case)
        assert np.abs(got[valid] - shadow[..., :3][covered][valid]).max() < 1e-5 * scale
        if (~valid).any():  # the default read finds a caster for every pixel here
            assert np.abs(got[~valid] - baked[~valid]).max() < 1e-4 * scale
