"""Skin deep scattering from additional lights (``deep_lights: additional``): the thickness read
from a spot's slice, or a point light's cube face, of URP's additional-light shadow atlas, its
perspective depth linearised, on the GPU against a numpy reference that linearises with the
light's own near and far planes; the biased read (receiver biases in world units, URP's caster
bias added back) against a reference built from the light's own parameters, both Z directions;
the cases that transmit nothing; the SPIR-V of the forward pass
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
from test_skin_deep_scattering import DEFAULT_FILTER, SKIN, _raw_shadow_reads, _unit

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
def skin_spots(filter: str = "point"):
    """The sample skin graph with ``deep_lights: additional`` under ``filter`` (the point read
    unless a test names a filter: the tests of the linearisation compare single texels)."""
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph_text

    text = open(SKIN).read().replace(
        "lighting: {model: skin}", f"lighting: {{model: skin, options: {{deep_lights: additional, filter: {filter}}}}}")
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


@pytest.mark.parametrize("filter", sa.FILTERS)
def test_spirv_reads_the_atlas_only_with_the_option_keyword_and_shadows(filter):
    from test_skin_deep_scattering import skin

    lights = ["-D_ADDITIONAL_LIGHTS=1", "-D_ADDITIONAL_LIGHT_SHADOWS=1"]
    on = ["-D_DEEP_SCATTERING=1"]
    assert _atlas_raw_reads(forward_spirv(skin_spots(filter), lights + on)) >= 1
    assert _atlas_raw_reads(forward_spirv(skin_spots(filter), lights)) == 0  # keyword off
    assert _atlas_raw_reads(forward_spirv(skin_spots(filter), ["-D_ADDITIONAL_LIGHTS=1"] + on)) == 0  # no shadows
    if filter == "point":
        assert _atlas_raw_reads(forward_spirv(skin(), lights + on)) == 0  # deep_lights: main


@pytest.mark.parametrize("filter", ["point", DEFAULT_FILTER])
def test_preview_spot_behind_the_ear_transmits(filter):
    """scenes/skin.yaml with its key spot moved behind the ear and casting shadows: the ear's
    transmitted red is larger with deep_lights: additional than with the main light alone, under
    the point read and the default filter (the preview's own atlas, tiles and spot attenuation)."""
    import dataclasses

    from test_skin_deep_scattering import SCENE, skin

    from customlit.render.preview import Renderer, scene_keywords
    from customlit.render.scene_yaml import load_scene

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
    main_only = skin() if filter == DEFAULT_FILTER else sf_graph(filter)
    for name, cg in (("main", main_only), ("spots", skin_spots(filter))):
        img = Renderer(scene, (96, 96)).render(cg, kws).hdr
        frames[name] = img
    diff = frames["spots"] - frames["main"]
    assert diff.min() > -1e-6  # only adds light
    assert diff[..., 0].max() > 0.02 and diff[..., 0].sum() > diff[..., 2].sum()
    assert math.isfinite(float(diff.sum()))


# ---- The filters (filter: bilinear | tent | poisson) on spot and point lights ----------------------

def _tent_weight(i, f, w: float = 2.5):
    def cdf(x):
        a = np.clip(x, -w, w)
        return np.where(a <= 0, (a + w) ** 2 / (2 * w * w), 1 - (w - a) ** 2 / (2 * w * w))
    return cdf(i + 0.5 - f) - cdf(i - 0.5 - f)


def reference_filtered(raw: np.ndarray, mats, P, L, filter: str, tiles, clamp: bool = True, lookup=None):
    """(thickness, coverage) in float64 of the bilinear and tent filters (and the one-texel point
    read) through perspective slices: per sample its slice matrix and tile (first column, first
    row, last column, last row, texels); every tap's depth linearised along the ray from P toward
    the light, t = (d w.p - z.p) / (z.L - d w.L), the thickness averaged over the taps with a
    caster and renormalised; ``clamp``: taps held in the tile (off: what an unclamped read would
    average, for the border test); ``lookup``: where the map is read, if not at P (the biases)."""
    h, w = raw.shape
    taps = {"point": range(0, 1), "bilinear": range(0, 2), "tent2": range(-1, 2)}.get(filter, range(-2, 4))
    lookup = P if lookup is None else lookup
    out = np.zeros((len(P), 2))
    for k in range(len(P)):
        m = np.asarray(mats[k], np.float64)
        c = m @ np.append(P[k], 1.0)
        at = m @ np.append(lookup[k], 1.0)
        zl, wl = m[2, :3] @ L[k], m[3, :3] @ L[k]
        t = at[:2] / at[3] * [w, h] - (0.0 if filter == "point" else 0.5)
        base = np.floor(t + 0.5) if filter == "tent2" else np.floor(t)  # tent2: around the nearest texel
        f = t - base
        x0, y0, x1, y1 = tiles[k] if clamp else (0, 0, w - 1, h - 1)
        num = den = tot = 0.0
        for j in taps:
            for i in taps:
                if filter == "point":
                    wgt = 1.0
                elif filter == "bilinear":
                    wgt = (f[0] if i else 1 - f[0]) * (f[1] if j else 1 - f[1])
                else:
                    half_width = 1.0 if filter == "tent2" else 2.5
                    wgt = float(_tent_weight(i, f[0], half_width) * _tent_weight(j, f[1], half_width))
                x = int(np.clip(base[0] + i, x0, x1))
                y = int(np.clip(base[1] + j, y0, y1))
                d = float(raw[y, x])
                tot += wgt
                if abs(d - 1.0) > 1e-7:
                    num += wgt * max((d * c[3] - c[2]) / (zl - d * wl), 0.0)
                    den += wgt
        out[k] = (num / den, den / tot) if den > 0 else (-1.0, 0.0)
    return out


def slice_points(u, v, depth):
    """World points at slice uv (u, v in 0..1 of the spot's slice) and view depth ``depth``."""
    view, proj, _m = spot_slice()
    x, y = (2.0 * u - 1.0) / proj[0, 0], (2.0 * v - 1.0) / proj[1, 1]
    rays = np.stack([x, y, -np.ones_like(x)], axis=-1) @ view[:3, :3]
    return LIGHT + rays * depth[:, None]


def filtered_samples(n: int, seed: int, u_range=(0.0, 1.0)):
    """Receivers at random sub-texel positions of the slice (``u_range`` of its width), 0..12 mm
    (view depth) behind the caster plane."""
    rng = np.random.default_rng(seed)
    u, v = rng.uniform(*u_range, n), rng.uniform(0.02, 0.98, n)
    n_, p0 = _unit([0.3, 0.2, 1.0]), np.array([0.0, 0.0, 1.0])
    ray_pts = slice_points(u, v, np.ones(n))
    rays = ray_pts - LIGHT  # unit view depth
    depth = (n_ @ (p0 - LIGHT)) / (rays @ n_) + rng.uniform(0.0, 0.012, n)
    P = LIGHT + rays * depth[:, None]
    L = _unit(LIGHT - P)
    Ng = _unit(-L + rng.normal(scale=0.4, size=(n, 3)))
    return P, Ng, L, rng.uniform(0.2, 1.0, n)


SPOT_TILE = (SLICE, 0, ATLAS - 1, SLICE - 1)


def _term_reference(want, L, Ng, att):
    valid = want[:, 0] >= 0
    n = int(valid.sum())
    full = ref.deep_scattering(np.ones(3), want[valid, 0] * 1000.0, L[valid], Ng[valid], np.ones(3), att[valid],
                               np.ones(n))
    return valid, full * np.minimum(4.0 * want[valid, 1:2], 1.0)


@pytest.mark.parametrize("filter", ["bilinear", "tent2", "tent"])
def test_filtered_spot_matches_the_linearised_reference(filter):
    """The filtered spot read against numpy's: every tap linearised with the light's near/far (the
    slice's rows), averaged over the taps with a caster, the term faded with the coverage; the
    slice's clear columns (CLEAR_FROM on) make a rim."""
    P, Ng, L, att = filtered_samples(1024, 21)
    got, thick = sa.evaluate_additional_deep_scattering(skin_spots(filter), P, Ng, L, att, atlas(), spot_slice()[2],
                                                        spot_angle=FOV)
    m = spot_slice()[2]
    want = reference_filtered(atlas(), [m] * len(P), P, L, filter, [SPOT_TILE] * len(P))
    assert ((thick < 0) == (want[:, 0] < 0)).all()
    valid, term = _term_reference(want, L, Ng, att)
    assert valid.sum() > 700 and (~valid).sum() > 20
    # float32 perspective depth at 1 m from the light, as the point read's 1e-5.
    assert np.abs(thick[valid] - want[valid, 0]).max() < 1e-5
    # The thickness error times T's slope (<= ~7 per mm): measured 4.7e-4 (bilinear), 2.4e-4 (tent).
    assert np.abs(got[valid] - term).max() < 5e-3
    assert (got[~valid] == 0.0).all()
    assert ((want[:, 1] > 0.0) & (want[:, 1] < 1.0)).sum() > 10  # lookups on the rim, partly covered


def test_filtered_taps_stay_in_the_spots_tile():
    """A neighbouring slice (the atlas's left half) holds a caster much nearer the light: lookups
    within the filter's reach of the slice's left edge average only their own tile's texels, as
    the clamped reference; the unclamped average would differ by millimetres."""
    raw = atlas()
    raw[:, :SLICE] = 0.2  # another light's caster, just in front of its near plane
    P, Ng, L, att = filtered_samples(512, 22, u_range=(0.0, 3.0 / SLICE))
    m = spot_slice()[2]
    for filter in ("bilinear", "tent", "poisson"):
        _got, thick = sa.evaluate_additional_deep_scattering(skin_spots(filter), P, Ng, L, att, raw, m,
                                                             spot_angle=FOV)
        _same, own = sa.evaluate_additional_deep_scattering(skin_spots(filter), P, Ng, L, att, atlas(), m,
                                                            spot_angle=FOV)
        assert np.abs(thick - own).max() < 1e-7, filter  # the neighbour's texels never count
        if filter == "poisson":
            continue
        want = reference_filtered(raw, [m] * len(P), P, L, filter, [SPOT_TILE] * len(P))
        leak = reference_filtered(raw, [m] * len(P), P, L, filter, [SPOT_TILE] * len(P), clamp=False)
        assert np.abs(thick - want[:, 0]).max() < 1e-5
        assert np.abs(leak[:, 0] - want[:, 0]).max() > 0.01  # the test would see a leak


@pytest.mark.parametrize("filter", sa.FILTERS[1:])
def test_filtered_point_faces_never_read_a_neighbouring_face(filter):
    """Each cube face's samples against an atlas whose other five tiles hold a caster at the near
    plane: the thickness is what the unmodified atlas gives, to the bit."""
    atlas_, mats, P, Ng, L, att, _want, face = point_scene(1536, 26)
    rng = np.random.default_rng(27)
    P = P + rng.uniform(-0.02, 0.02, P.shape)  # some lookups within a texel or two of the face's edge
    L = _unit(LIGHT - P)
    params = (1.0, 0.0, 1.0, 0.0)
    _g, own = sa.evaluate_additional_deep_scattering(skin_spots(filter), P, Ng, L, att, atlas_, mats,
                                                     shadow_params=params)
    for k in range(6):
        cx, cy = k % 3, k // 3
        other = np.full_like(atlas_, 0.05)
        other[cy * FACE:(cy + 1) * FACE, cx * FACE:(cx + 1) * FACE] = atlas_[cy * FACE:(cy + 1) * FACE,
                                                                             cx * FACE:(cx + 1) * FACE]
        _g, thick = sa.evaluate_additional_deep_scattering(skin_spots(filter), P, Ng, L, att, other, mats,
                                                           shadow_params=params)
        mine = face_of(L) == k
        assert mine.sum() > 100
        assert np.abs(thick[mine] - own[mine]).max() < 1e-7, (filter, k)


def face_of(L: np.ndarray) -> np.ndarray:
    """CubeMapFaceID(-L) in numpy: the major axis of the light-to-pixel direction."""
    d = -L
    axis = np.argmax(np.abs(d), axis=1)
    return 2 * axis + (d[np.arange(len(d)), axis] < 0)


@pytest.mark.parametrize("filter", ["bilinear", "tent"])
def test_filtered_point_light_matches_the_linearised_reference(filter):
    """Six 90° cube faces: each sample's taps linearised with its face's rows and clamped into
    its face's tile."""
    atlas_, mats, P, Ng, L, att, _want_point, face = point_scene(1024, 23)
    rng = np.random.default_rng(24)
    P = P + rng.uniform(-0.01, 0.01, P.shape)  # off the texel centres
    L = _unit(LIGHT - P)
    got, thick = sa.evaluate_additional_deep_scattering(skin_spots(filter), P, Ng, L, att, atlas_, mats,
                                                        shadow_params=(1.0, 0.0, 1.0, 0.0))
    tiles = [((k % 3) * FACE, (k // 3) * FACE, (k % 3 + 1) * FACE - 1, (k // 3 + 1) * FACE - 1) for k in range(6)]
    want = reference_filtered(atlas_, [mats[k] for k in face], P, L, filter, [tiles[k] for k in face])
    valid, term = _term_reference(want, L, Ng, att)
    assert valid.mean() > 0.9 and ((thick < 0) == (want[:, 0] < 0)).all()
    assert np.abs(thick[valid] - want[valid, 0]).max() < 1e-5
    assert np.abs(got[valid] - term).max() < 5e-3 and got[:, 0].max() > 0.1  # measured 1.4e-3


def test_poisson_spot_reads_a_caster_at_one_view_depth():
    """The rotated Poisson taps (hashed per position, no numpy twin) on a caster at one view depth
    (z = 1, every texel the same raw depth): each tap's linearised thickness along the pixel's ray
    is then the same, (z_pixel - 1) / cos, so the average is that whatever taps it takes."""
    raw = atlas()
    raw[:, SLICE:] = FAR * (1.0 - NEAR) / (1.0 * (FAR - NEAR))
    P, Ng, L, att = filtered_samples(512, 25, u_range=(0.1, 0.9))
    _g, thick = sa.evaluate_additional_deep_scattering(skin_spots("poisson"), P, Ng, L, att, raw, spot_slice()[2],
                                                       spot_angle=FOV)
    want = ((P - LIGHT) @ AXIS - linearised(raw[0, SLICE:SLICE + 1])[0]) / (-(L @ AXIS))
    assert (want > 0).mean() > 0.5
    assert np.abs(thick - np.maximum(want, 0.0)).max() < 1e-5


def sf_graph(filter: str):
    """The sample skin graph (deep_lights: main) under ``filter``."""
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph_text

    text = open(SKIN).read().replace("lighting: {model: skin}",
                                     f"lighting: {{model: skin, options: {{filter: {filter}}}}}")
    return compile_graph(load_graph_text(text, SKIN), "urp17")


def test_each_filter_reads_the_atlas_with_its_own_taps():
    """The additional term's SPIR-V holds the filter's reads (besides the LUT's): one for point,
    four for bilinear, the tents' rolled loops one each, eight Poisson taps: the spot path takes the
    graph's filter, not the point read."""
    from customlit.measure.variants import model_graph

    costs = {}
    for f in sa.FILTERS:
        cg = model_graph("skin", {"lut": "65x32", "filter": f, "deep_lights": "additional"}, sa._EXTRA)
        costs[f] = sa.spirv_counts(cg, deep=False, spot=True).texture - sa.spirv_counts(cg, deep=False).texture
    assert costs == {"point": 1, "bilinear": 4, "tent2": 1, "tent": 1, "poisson": 8}


# ---- The receiver's and the caster's biases, in world units (issue 20, items 3 and 7) -------------

#: The feature's reference tile width (skin.hlsl's CL_SKIN_ADDITIONAL_BIAS_REFERENCE_TEXELS).
REFERENCE_TEXELS = 1024.0


def reference_biased_points(P, Ng, L, depth, tan_half_fov, caster_texel, biases, kernel: float, point_light: bool):
    """(lookup, compared) points of the biased read, in float64, from the light's own parameters
    (not its matrix): one reference texel is 2 d tan(fov/2) / 1024 at view depth d; the lookup
    moves along -Ng by the normal bias in it; the compared point is where the lookup's ray toward
    the light crosses the pixel's tangent plane, nb (Ng.L) / max((Ng.L)^2, 1/16) along L, moved
    toward the light by the depth bias on faces that look at the light, and back by URP's caster
    offset: (caster bias + caster normal bias (1 - x) / max(x, 1/4)), x = saturate(-Ng.L), in
    URP's texel for the slice (tan(fov/2) range / tile) times the soft-shadow kernel; no normal
    part for a point light."""
    bias, normal_bias, caster_bias, caster_normal_bias = biases
    texel = 2.0 * depth * tan_half_fov / REFERENCE_TEXELS
    lookup = P - Ng * (normal_bias * texel)[:, None]
    cos_nl = np.einsum("ij,ij->i", Ng, L)
    along = normal_bias * texel * cos_nl / np.maximum(cos_nl * cos_nl, 1.0 / 16.0)
    toward = bias * texel * np.clip(cos_nl, 0.0, 1.0)
    front = np.clip(-cos_nl, 0.0, 1.0)
    inset = 0.0 if point_light else caster_normal_bias * (1.0 - front) / np.maximum(front, 0.25)
    offset = (caster_bias + inset) * caster_texel * kernel
    return lookup, lookup + L * (along + toward - offset)[:, None]


def _bias_uniforms(biases) -> dict:
    return dict(zip(("_DSBias", "_DSNormalBias", "_DSCasterBias", "_DSCasterNormalBias"), biases, strict=True))


@pytest.mark.parametrize("filter", ["point", "bilinear", "tent"])
@pytest.mark.parametrize("soft", [0.0, 2.0])
def test_spot_biases_are_world_distances_as_the_reference(filter, soft):
    """The spot's biased read against numpy's: the receiver's biases in reference texels at the
    pixel's distance (1 each), URP's caster bias added back in the slice's own texel (tan(fov/2)
    far / 64 here: 28 mm, so the caster bias is set small) times the kernel of the soft-shadow
    quality (_AdditionalShadowParams.y: 0 hard, 2 medium, 2.5x)."""
    biases = (1.0, 1.0, 0.02, 0.02)
    P, Ng, L, att = filtered_samples(1024, 31, u_range=(0.05, 0.95))
    m = spot_slice()[2]
    _got, thick = sa.evaluate_additional_deep_scattering(
        skin_spots(filter), P, Ng, L, att, atlas(), m, spot_angle=FOV, shadow_params=(1.0, soft, 0.0, 0.0),
        uniforms=_bias_uniforms(biases))
    tan_half = math.tan(math.radians(FOV / 2))
    lookup, compared = reference_biased_points(P, Ng, L, (P - LIGHT) @ AXIS, tan_half, tan_half * FAR / SLICE, biases,
                                               soft + 0.5 if soft else 1.0, point_light=False)
    want = reference_filtered(atlas(), [m] * len(P), compared, L, filter, [SPOT_TILE] * len(P),
                              clamp=filter != "point", lookup=lookup)
    assert ((thick < 0) == (want[:, 0] < 0)).all()
    valid = want[:, 0] >= 0
    assert valid.sum() > 600
    assert np.abs(thick[valid] - want[valid, 0]).max() < 1e-5
    _g, unbiased = sa.evaluate_additional_deep_scattering(skin_spots(filter), P, Ng, L, att, atlas(), m,
                                                          spot_angle=FOV)
    both = valid & (unbiased >= 0) & (thick > 0)
    assert np.abs(thick[both] - unbiased[both]).mean() > 2e-4  # the biases did move the read


@pytest.mark.parametrize("filter", ["point", "bilinear"])
def test_point_light_biases_are_world_distances_as_the_reference(filter):
    """Each cube face: reference texels over its 90° at the pixel's depth along the face's axis,
    URP's caster depth bias in the face's texel (far / 32 here) and no caster normal bias (URP
    sets it to 0 for point lights)."""
    biases = (1.0, 1.0, 0.004, 0.5)
    atlas_, mats, P, Ng, L, att, _want, _face = point_scene(1024, 32)
    rng = np.random.default_rng(33)
    P = P + rng.uniform(-0.01, 0.01, P.shape)
    L = _unit(LIGHT - P)
    face = face_of(L)
    _got, thick = sa.evaluate_additional_deep_scattering(skin_spots(filter), P, Ng, L, att, atlas_, mats,
                                                         shadow_params=(1.0, 0.0, 1.0, 0.0),
                                                         uniforms=_bias_uniforms(biases))
    depth = np.einsum("ij,ij->i", P - LIGHT, FACE_AXES[face])
    lookup, compared = reference_biased_points(P, Ng, L, depth, 1.0, FAR / FACE, biases, 1.0, point_light=True)
    tiles = [((k % 3) * FACE, (k // 3) * FACE, (k % 3 + 1) * FACE - 1, (k // 3 + 1) * FACE - 1) for k in range(6)]
    want = reference_filtered(atlas_, [mats[k] for k in face], compared, L, filter, [tiles[k] for k in face],
                              clamp=filter != "point", lookup=lookup)
    valid = want[:, 0] >= 0
    assert valid.mean() > 0.9 and ((thick < 0) == (want[:, 0] < 0)).all()
    assert np.abs(thick[valid] - want[valid, 0]).max() < 1e-5


@pytest.mark.parametrize("filter", ["point", "bilinear"])
def test_biased_spot_read_is_the_same_under_reversed_z(filter):
    """UNITY_REVERSED_Z (D3D, Vulkan, Metal): the slice's depth row reversed (w - z: near 1, far 0)
    and the atlas 1 - d, whose clear value is then 0: the biased read, URP's caster offset included
    (its range is where the slice's depth reaches the far clip value), recovers the same thickness."""
    biases = (1.0, 1.0, 0.02, 0.02)
    P, Ng, L, att = filtered_samples(512, 34, u_range=(0.05, 0.95))
    m = spot_slice()[2]
    flipped = m.copy()
    flipped[2] = m[3] - m[2]
    kw = {"spot_angle": FOV, "shadow_params": (1.0, 2.0, 0.0, 0.0), "uniforms": _bias_uniforms(biases)}
    _g, normal = sa.evaluate_additional_deep_scattering(skin_spots(filter), P, Ng, L, att, atlas(), m, **kw)
    _g, reversed_ = sa.evaluate_additional_deep_scattering(skin_spots(filter), P, Ng, L, att, 1.0 - atlas(), flipped,
                                                           reversed_z=True, **kw)
    assert ((normal < 0) == (reversed_ < 0)).all() and (normal >= 0).sum() > 300
    assert np.abs(normal - reversed_).max() < 1e-5
