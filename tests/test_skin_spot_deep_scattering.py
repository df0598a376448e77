"""Skin deep scattering from additional lights (``deep_lights: additional``): the thickness read
from a spot's slice, or a point light's cube face, of URP's additional-light shadow atlas, its
perspective depth linearised, on the GPU against a numpy reference that linearises with the
light's own near and far planes; the cases that transmit nothing; the SPIR-V of the forward pass
(the atlas read only with the option, the keyword and additional-light shadows); and the
preview's shadowed spot behind the ear.
"""

from __future__ import annotations

import functools
import math
import os
import subprocess
import tempfile

import numpy as np
import pytest
from test_skin_deep_scattering import SKIN, _raw_shadow_reads, _unit

from customlit.measure import skin as sa
from customlit.reference import skin as ref
from customlit.render.preview import TEXTURE_FROM_CLIP
from customlit.render.transforms import look_at, perspective

LIGHT = np.array([0.1, -0.05, 2.0])
AXIS = _unit([0.05, 0.02, -1.0])
FOV, NEAR, FAR = 40.0, 0.1, 5.0
SLICE, ATLAS = 64, 128  # the spot's 64² slice in the right half of a 128x64 atlas
CLEAR_FROM = 56  # slice columns from here on hold no caster


@functools.cache
def skin_spots(extra: str = ""):
    from customlit.graph.loader import load_graph_text
    from customlit.targets.compile import compile_graph

    text = open(SKIN).read().replace("lighting: {model: skin}",
                                     f"lighting: {{model: skin, options: {{deep_lights: additional{extra}}}}}")
    return compile_graph(load_graph_text(text, SKIN), "urp17")


def spot_slice():
    """(view, projection, world-to-atlas) of the spot's slice."""
    view = look_at(LIGHT, LIGHT + AXIS, np.array([0.0, 1.0, 0.0]))
    proj = perspective(FOV, 1.0, NEAR, FAR)
    tile = np.array([[SLICE / ATLAS, 0, 0, 0.5], [0, 1.0, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
    return view, proj, tile @ TEXTURE_FROM_CLIP @ proj @ view


def texel_rays():
    """World direction (unit view depth) through every slice texel centre, (SLICE, SLICE, 3)."""
    view, proj, _m = spot_slice()
    c = (np.arange(SLICE) + 0.5) / SLICE * 2.0 - 1.0
    x, y = np.meshgrid(c / proj[0, 0], c / proj[1, 1])  # [row = v, column = u]
    dir_view = np.stack([x, y, -np.ones_like(x)], axis=-1)
    return dir_view @ view[:3, :3]  # the view rotation's inverse is its transpose


def caster_depth_along_axis():
    """The caster, a tilted plane: its view depth through every texel centre (SLICE, SLICE)."""
    n, p0 = _unit([0.3, 0.2, 1.0]), np.array([0.0, 0.0, 1.0])
    rays = texel_rays()
    return (n @ (p0 - LIGHT)) / (rays @ n)


def atlas():
    """The raw atlas as the GPU would hold it: D3D-style [0, 1] depth of the plane, float32."""
    z = caster_depth_along_axis()
    depth = FAR * (z - NEAR) / (z * (FAR - NEAR))
    depth[:, CLEAR_FROM:] = 1.0
    out = np.ones((SLICE, ATLAS), np.float32)
    out[:, SLICE:] = depth
    return out


def linearised(raw: np.ndarray) -> np.ndarray:
    """View depth of a raw depth, from the light's near and far planes."""
    raw = raw.astype(np.float64)
    return NEAR * FAR / (FAR - raw * (FAR - NEAR))


def samples(n: int, seed: int, behind=(0.0, 0.012)):
    """Points on texel-centre rays of the caster's columns, ``behind`` (view depth) past it."""
    rng = np.random.default_rng(seed)
    row, col = rng.integers(0, SLICE, n), rng.integers(0, CLEAR_FROM, n)
    rays = texel_rays()[row, col]
    depth = caster_depth_along_axis()[row, col] + rng.uniform(*behind, n)
    P = LIGHT + rays * depth[:, None]
    L = _unit(LIGHT - P)
    Ng = _unit(-L + rng.normal(scale=0.4, size=(n, 3)))  # facing away from the light, more or less
    return P, Ng, L, rng.uniform(0.2, 1.0, n), row, col


def reference_thickness(P, L, row, col):
    """Distance from P toward the light to the caster: (view depth of P - the texel's linearised
    depth) / cos(angle between the ray and the axis)."""
    z_pixel = (P - LIGHT) @ AXIS
    z_caster = linearised(atlas()[row, SLICE + col])
    return (z_pixel - z_caster) / (-(L @ AXIS))


def test_spot_thickness_and_term_match_the_linearised_reference():
    P, Ng, L, att, row, col = samples(4096, 11)
    got, thick = sa.evaluate_additional_deep_scattering(skin_spots(), P, Ng, L, att, atlas(), spot_slice()[2])
    want_thick = reference_thickness(P, L, row, col)
    assert (want_thick > 0).mean() > 0.95
    err = np.abs(thick - np.maximum(want_thick, 0.0))
    # 0.01 mm at 1000 mm per unit; measured 3.8e-6 (mean 1.0e-6): a float32 perspective depth of ~0.9
    # holds the distance to ~1e-6 units at 1 m from the light.
    assert err.max() < 1e-5, err.max()
    want = ref.deep_scattering(np.ones(3), thick * 1000.0, L, Ng, np.ones(3), att, np.ones(len(P)))
    assert np.abs(got - want).max() < 2e-6
    want_ref = ref.deep_scattering(np.ones(3), np.maximum(want_thick, 0.0) * 1000.0, L, Ng, np.ones(3), att,
                                   np.ones(len(P)))
    # The thickness error times T's slope (up to ~7 per mm): measured 0.014.
    assert np.abs(got - want_ref).max() < 0.05
    assert got[:, 0].max() > 0.1


def test_lit_side_is_zero_thickness():
    P, Ng, L, att, _r, _c = samples(256, 12, behind=(-0.05, -0.001))  # in front of the caster
    _got, thick = sa.evaluate_additional_deep_scattering(skin_spots(), P, Ng, L, att, atlas(), spot_slice()[2])
    assert (thick == 0.0).all()


@pytest.mark.parametrize("case", ["no caster", "behind the light", "no shadows", "gl-family read",
                                  "beyond the shadow distance"])
def test_nothing_where_the_slice_has_nothing(case):
    P, Ng, L, att, _r, _c = samples(256, 13)
    kw: dict = {}
    if case == "no caster":
        P = LIGHT + texel_rays()[10, CLEAR_FROM + 3] * 1.2 + np.zeros_like(P)
    elif case == "behind the light":
        P = LIGHT - AXIS * 0.5 + np.zeros_like(P)
    elif case == "no shadows":
        kw["shadow_params"] = (1.0, 0.0, 0.0, -1.0)
    elif case == "gl-family read":
        kw["defines"] = ("SHADER_API_GLCORE",)
    else:
        kw["uniforms"] = {"_AdditionalShadowFadeParams": (0.0, 1.0, 0.0, 0.0)}
    got, thick = sa.evaluate_additional_deep_scattering(skin_spots(), P, Ng, L, att, atlas(), spot_slice()[2], **kw)
    assert (got == 0.0).all()
    if case in ("no caster", "behind the light", "gl-family read"):
        assert (thick == -1.0).all()


def test_half_the_fade_halves_the_term():
    P, Ng, L, att, _r, _c = samples(256, 14)
    full, _ = sa.evaluate_additional_deep_scattering(skin_spots(), P, Ng, L, att, atlas(), spot_slice()[2])
    half, _ = sa.evaluate_additional_deep_scattering(skin_spots(), P, Ng, L, att, atlas(), spot_slice()[2],
                                               uniforms={"_AdditionalShadowFadeParams": (0.0, 0.5, 0.0, 0.0)})
    assert np.abs(half - 0.5 * full).max() < 1e-6 and full.max() > 0.1


FACE_AXES = np.array([[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0], [0, 0, 1], [0, 0, -1]], dtype=np.float64)
FACE = 32  # each cube face a 32² slice of a 96x64 atlas (3 x 2)


def point_faces():
    """(view, world-to-atlas) of a point light's six faces, in CubeMapFaceID order, each a 90°
    perspective with the light's near/far (the preview's frames: up +Y, or +Z for the Y faces)."""
    proj = perspective(90.0, 1.0, NEAR, FAR)
    out = []
    for k, axis in enumerate(FACE_AXES):
        up = np.array([0.0, 1.0, 0.0]) if abs(axis[1]) < 0.5 else np.array([0.0, 0.0, 1.0])
        view = look_at(LIGHT, LIGHT + axis, up)
        cx, cy = k % 3, k // 3
        tile = np.array([[1 / 3, 0, 0, cx / 3], [0, 0.5, 0, cy / 2], [0, 0, 1, 0], [0, 0, 0, 1]])
        out.append((view, tile @ TEXTURE_FROM_CLIP @ proj @ view))
    return out


def point_scene(n: int, seed: int):
    """A caster sphere of radius 1 round the light, its depth in every face texel, and receivers
    0..12 mm outside it on texel-centre rays of random faces."""
    proj = perspective(90.0, 1.0, NEAR, FAR)
    c = (np.arange(FACE) + 0.5) / FACE * 2.0 - 1.0
    x, y = np.meshgrid(c / proj[0, 0], c / proj[1, 1])
    dir_view = np.stack([x, y, -np.ones_like(x)], axis=-1)
    z_caster = 1.0 / np.linalg.norm(dir_view, axis=-1)  # view depth of the unit sphere
    raw = (FAR * (z_caster - NEAR) / (z_caster * (FAR - NEAR))).astype(np.float32)
    atlas_ = np.ones((2 * FACE, 3 * FACE), np.float32)
    faces = point_faces()
    for k in range(6):
        cx, cy = k % 3, k // 3
        atlas_[cy * FACE:(cy + 1) * FACE, cx * FACE:(cx + 1) * FACE] = raw
    rng = np.random.default_rng(seed)
    face, row, col = rng.integers(0, 6, n), rng.integers(0, FACE, n), rng.integers(0, FACE, n)
    rays = np.stack([dir_view[r, q] @ faces[k][0][:3, :3] for k, r, q in zip(face, row, col, strict=True)])
    depth = z_caster[row, col] + rng.uniform(0.0, 0.012, n)
    P = LIGHT + rays * depth[:, None]
    L = _unit(LIGHT - P)
    Ng = _unit(-L + rng.normal(scale=0.4, size=(n, 3)))
    z_ref = NEAR * FAR / (FAR - raw[row, col].astype(np.float64) * (FAR - NEAR))
    axes = FACE_AXES[face]
    thickness = (np.einsum("ij,ij->i", P - LIGHT, axes) - z_ref) / np.einsum("ij,ij->i", -L, axes)
    return atlas_, [m for _v, m in faces], P, Ng, L, rng.uniform(0.2, 1.0, n), thickness, face


def test_point_light_reads_the_pixels_cube_face():
    atlas_, mats, P, Ng, L, att, want_thick, face = point_scene(3072, 15)
    assert len(set(face.tolist())) == 6
    got, thick = sa.evaluate_additional_deep_scattering(skin_spots(), P, Ng, L, att, atlas_, mats,
                                                        shadow_params=(1.0, 0.0, 1.0, 0.0))
    err = np.abs(thick - np.maximum(want_thick, 0.0))
    assert err.max() < 1e-5, err.max()
    want = ref.deep_scattering(np.ones(3), thick * 1000.0, L, Ng, np.ones(3), att, np.ones(len(P)))
    assert np.abs(got - want).max() < 2e-6 and got[:, 0].max() > 0.1


def _atlas_raw_reads(dis: str) -> int:
    return _raw_shadow_reads(dis.replace("_AdditionalLightsShadowmapTexture", "_MainLightShadowmapTexture"))


def forward_spirv(cg, defines: list[str]) -> str:
    from customlit.check import hlsl_pass_sources, stub_root
    from customlit.defs.urp import get_profile
    from customlit.targets.urp import urp_output

    out = urp_output(cg)
    with tempfile.TemporaryDirectory() as tmp:
        with open(os.path.join(tmp, out.include_name), "w") as f:
            f.write(out.include)
        src = os.path.join(tmp, "forward.hlsl")
        with open(src, "w") as f:
            f.write(hlsl_pass_sources(out.shader)["ForwardLit"])
        spv = os.path.join(tmp, "f.spv")
        r = subprocess.run(["glslangValidator", "-D", "-V", "-S", "frag", "-e", "frag", f"-I{stub_root()}",
                            f"-I{tmp}", *defines, f"-DCUSTOMLIT_URP_VERSION={get_profile('urp17').stub_version}",
                            src, "-o", spv], capture_output=True, text=True)
        assert r.returncode == 0, r.stdout + r.stderr
        return subprocess.run(["spirv-dis", spv], capture_output=True, text=True, check=True).stdout


def test_spirv_reads_the_atlas_only_with_the_option_keyword_and_shadows():
    from test_skin_deep_scattering import skin

    lights = ["-D_ADDITIONAL_LIGHTS=1", "-D_ADDITIONAL_LIGHT_SHADOWS=1"]
    on = ["-D_DEEP_SCATTERING=1"]
    assert _atlas_raw_reads(forward_spirv(skin_spots(), lights + on)) >= 1
    assert _atlas_raw_reads(forward_spirv(skin_spots(), lights)) == 0  # keyword off
    assert _atlas_raw_reads(forward_spirv(skin_spots(), ["-D_ADDITIONAL_LIGHTS=1"] + on)) == 0  # no shadows
    assert _atlas_raw_reads(forward_spirv(skin(), lights + on)) == 0  # deep_lights: main


def test_preview_spot_behind_the_ear_transmits():
    """scenes/skin.yaml with its key spot moved behind the ear and casting shadows: the ear's
    transmitted red is larger with deep_lights: additional than with the main light alone."""
    import dataclasses

    from test_skin_deep_scattering import SCENE, skin

    from customlit.render.preview import Renderer, scene_keywords
    from customlit.render.scene import load_scene

    scene = load_scene(SCENE)
    spot = next(lt for lt in scene.lights if lt.type == "spot")
    position = np.array([0.33, 0.05, -0.6])
    target = np.array([0.25, 0.0, 0.0])
    moved = dataclasses.replace(spot, position=tuple(position), direction=tuple(_unit(target - position)),
                                shadows="hard", spot_angle=30.0)
    scene.lights[scene.lights.index(spot)] = moved
    kws = frozenset(scene_keywords(scene) | {"_DEEP_SCATTERING"})
    assert "_ADDITIONAL_LIGHT_SHADOWS" in kws
    frames = {}
    for name, cg in (("main", skin()), ("spots", skin_spots())):
        img = Renderer(scene, (96, 96)).render(cg, kws).hdr
        frames[name] = img
    diff = frames["spots"] - frames["main"]
    assert diff.min() > -1e-6  # only adds light
    assert diff[..., 0].max() > 0.02 and diff[..., 0].sum() > diff[..., 2].sum()
    assert math.isfinite(float(diff.sum()))
