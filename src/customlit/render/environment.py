"""Environment lighting: radiance by direction, cubemaps in OpenGL's layout, URP-style prefiltered mips.

The preview needs the same three things a URP scene gets from its skybox: a background, an ambient
probe (SH, projected by :func:`customlit.reference.sh.project_sh9` from :meth:`radiance`) and a
reflection cubemap whose mip ``m`` holds the environment convolved for the perceptual roughness URP
maps to that mip. Everything is linear HDR, in world space (right-handed, +Y up).

Conventions
-----------
* **Directions** are unit vectors *toward* the sky point seen (the direction a reflection vector
  points), world space.
* **Equirect (lat-long) images**: row 0 is the zenith (+Y), the last row the nadir; the horizontal
  centre of the image (u = 0.5) is the -Z direction -- what the default camera, looking down -Z,
  sees behind the subject -- and u grows toward +X (so the image is not mirrored when viewed from
  inside): ``u = 0.5 + atan2(x, -z) / (2 pi)``, ``v = acos(y) / pi`` from the top. The seam is at
  +Z. ``rotation`` (degrees) turns the environment about +Y (counter-clockwise seen from above).
* **Cubemap faces** follow the OpenGL spec (section "Cube Map Texture Selection"): order +X, -X,
  +Y, -Y, +Z, -Z; the major axis picks the face and ``(sc, tc, ma)`` give
  ``s = (sc/|ma| + 1)/2``, ``t = (tc/|ma| + 1)/2``. Arrays are ``(6, size, size, 3)`` indexed
  ``[face, t_row, s_col]`` with row 0 at t = 0, i.e. exactly the byte order ``glTexImage2D``
  expects per face: upload each face as-is (no flips).
* **Prefiltered mips**: mip ``m`` (size ``max(1, size >> m)``) is convolved for the perceptual
  roughness ``p`` with ``PerceptualRoughnessToMipmapLevel(p) = p (1.7 - 0.7 p) * 6 = m``
  (URP ``ImageBasedLighting.hlsl``, ``UNITY_SPECCUBE_LOD_STEPS = 6``): mip 0 is the mirror image,
  mip 6 is ``p = 1``. URP reflection probes carry 7 such levels; a renderer that allocates a full
  chain must set ``GL_TEXTURE_MAX_LEVEL`` to ``levels - 1``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from customlit.render.hdr_images import HDR_IMAGE_TYPES, read_hdr_image

RadianceFn = Callable[[np.ndarray], np.ndarray]

#: URP's ``UNITY_SPECCUBE_LOD_STEPS``: the last convolved mip index of a reflection probe.
UNITY_SPECCUBE_LOD_STEPS = 6
#: Filtered importance sampling reads source lod ``0.5 log2(sample / texel solid angle) + LOD_BIAS``;
#: GPU Gems 3's bias of 1 keeps small bright features (the sun) from aliasing.
LOD_BIAS = 1.0

_VEC3 = tuple[float, float, float]


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.maximum(np.linalg.norm(v, axis=-1, keepdims=True), 1e-30)


def _smoothstep(e0: float, e1: float, x: np.ndarray) -> np.ndarray:
    t = np.clip((x - e0) / (e1 - e0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def _as_fn(env: RadianceFn | object) -> RadianceFn:
    """Accept a callable or anything with a ``radiance(dirs)`` method."""
    fn = getattr(env, "radiance", env)
    if not callable(fn):
        raise TypeError("expected a radiance function dirs (n, 3) -> (n, 3) or an object with .radiance")
    return fn  # type: ignore[return-value]


# --------------------------------------------------------------------------------------------------
# Environments
# --------------------------------------------------------------------------------------------------


@dataclass
class ProceduralSky:
    """A smooth sky gradient (ground / horizon / zenith) with a sun disc, in linear HDR.

    Above the horizon the colour goes from ``sky_horizon`` to ``sky_top`` with ``sqrt(y)`` (a bright
    band at the horizon, like a real sky); below it fades to ``ground`` within ~7 degrees. The sun
    is a disc of angular diameter ``sun_size`` degrees around ``sun_direction`` (*toward* the sun,
    i.e. minus the light's travel direction) with radiance ``sun_color * sun_intensity``, full
    inside 80 % of its radius and fading to zero at 120 % (smoothstep), so it prefilters and
    antialiases without a hard edge. ``intensity`` scales everything.
    """

    sky_top: _VEC3 = (0.16, 0.30, 0.62)
    sky_horizon: _VEC3 = (0.60, 0.64, 0.70)
    ground: _VEC3 = (0.20, 0.18, 0.16)
    sun_direction: _VEC3 = (0.38, 0.76, 0.43)
    sun_color: _VEC3 = (1.0, 1.0, 1.0)
    sun_size: float = 2.0
    sun_intensity: float = 20.0
    intensity: float = 1.0

    def radiance(self, dirs: np.ndarray) -> np.ndarray:
        """Radiance ``(n, 3)`` float64 for unit directions ``(n, 3)``."""
        d = _unit(np.asarray(dirs, dtype=np.float64).reshape(-1, 3))
        y = d[:, 1:2]
        colors = (self.sky_top, self.sky_horizon, self.ground)
        top, hor, gnd = (np.asarray(c, dtype=np.float64) for c in colors)
        sky = hor + (top - hor) * np.sqrt(np.clip(y, 0.0, 1.0))
        below = hor + (gnd - hor) * _smoothstep(0.0, 0.12, -y)
        out = np.where(y >= 0.0, sky, below)
        if self.sun_intensity > 0.0 and self.sun_size > 0.0:
            s = _unit(np.asarray(self.sun_direction, dtype=np.float64))
            ang = np.arccos(np.clip(d @ s, -1.0, 1.0))
            r = math.radians(self.sun_size) * 0.5
            disc = 1.0 - _smoothstep(0.8 * r, 1.2 * r, ang)
            out = out + disc[:, None] * (np.asarray(self.sun_color, dtype=np.float64) * self.sun_intensity)
        return out * self.intensity

    __call__ = radiance


@dataclass
class EquirectMap:
    """A lat-long environment image (linear HDR ``(h, w, 3)``), bilinearly sampled.

    See the module docstring for the longitude convention; u wraps, v clamps.
    """

    image: np.ndarray
    intensity: float = 1.0
    rotation: float = 0.0  # degrees about +Y
    source: str = ""

    def __post_init__(self) -> None:
        img = np.asarray(self.image, dtype=np.float32)
        if img.ndim != 3 or img.shape[2] < 3 or img.shape[0] < 1 or img.shape[1] < 1:
            raise ValueError(f"an equirect image must be (h, w, 3), got {img.shape}")
        self.image = np.ascontiguousarray(img[:, :, :3])

    def radiance(self, dirs: np.ndarray) -> np.ndarray:
        d = _unit(np.asarray(dirs, dtype=np.float64).reshape(-1, 3))
        h, w, _ = self.image.shape
        lon = np.arctan2(d[:, 0], -d[:, 2]) - math.radians(self.rotation)
        u = 0.5 + lon / (2.0 * np.pi)
        v = np.arccos(np.clip(d[:, 1], -1.0, 1.0)) / np.pi
        x = u * w - 0.5
        yy = np.clip(v * h - 0.5, 0.0, h - 1.0)
        x0 = np.floor(x)
        y0 = np.floor(yy)
        fx = (x - x0)[:, None]
        fy = (yy - y0)[:, None]
        x0i = x0.astype(np.int64) % w
        x1i = (x0i + 1) % w
        y0i = y0.astype(np.int64)
        y1i = np.minimum(y0i + 1, h - 1)
        img = self.image
        top = img[y0i, x0i] * (1 - fx) + img[y0i, x1i] * fx
        bot = img[y1i, x0i] * (1 - fx) + img[y1i, x1i] * fx
        return (top * (1 - fy) + bot * fy).astype(np.float64) * self.intensity

    __call__ = radiance


def load_equirect(path: str | Path, intensity: float = 1.0, rotation: float = 0.0) -> EquirectMap:
    """Load an equirect environment: ``.npy`` float HDR ``(h, w, 3)``, Radiance ``.hdr`` or OpenEXR
    ``.exr``, taken as linear, or an 8/16-bit PNG/JPEG taken as sRGB-encoded and decoded to linear.
    Raises ``ValueError`` for other formats."""
    p = Path(path)
    ext = p.suffix.lower()
    if ext == ".npy":
        img = np.load(p, allow_pickle=False).astype(np.float32)
    elif ext in HDR_IMAGE_TYPES:  # linear HDR captures
        img = read_hdr_image(p)
    elif ext in (".png", ".jpg", ".jpeg"):
        from PIL import Image

        from customlit.render.tonemap import srgb_to_linear  # lazy: only an sRGB sky image needs the tone map

        with Image.open(p) as im:
            if im.mode in ("I;16", "I;16B", "I"):
                arr = np.asarray(im, dtype=np.float32) / 65535.0
                arr = np.repeat(arr[:, :, None], 3, axis=2)
            else:
                arr = np.asarray(im.convert("RGB"), dtype=np.float32) / 255.0
        img = srgb_to_linear(arr)
    else:
        raise ValueError(f"unsupported environment image '{p.name}': use .hdr, .exr, .png, .jpg or .npy (linear float)")
    return EquirectMap(img, intensity=intensity, rotation=rotation, source=str(p))


@dataclass
class GradientAmbient:
    """Unity's "Gradient" ambient source as a radiance function: ``sky`` overhead, ``equator`` at the
    horizon, ``ground`` below, linearly in ``y`` on each hemisphere. Projected to SH like any sky."""

    sky: _VEC3 = (0.40, 0.48, 0.60)
    equator: _VEC3 = (0.30, 0.30, 0.30)
    ground: _VEC3 = (0.12, 0.11, 0.10)
    intensity: float = 1.0

    def radiance(self, dirs: np.ndarray) -> np.ndarray:
        d = _unit(np.asarray(dirs, dtype=np.float64).reshape(-1, 3))
        y = d[:, 1:2]
        sky, eq, gnd = (np.asarray(c, dtype=np.float64) for c in (self.sky, self.equator, self.ground))
        up = eq + (sky - eq) * np.clip(y, 0.0, 1.0)
        down = eq + (gnd - eq) * np.clip(-y, 0.0, 1.0)
        return np.where(y >= 0.0, up, down) * self.intensity

    __call__ = radiance


@dataclass
class ConstantRadiance:
    """A uniform environment (Unity's "Color" ambient source, or a test sky)."""

    color: _VEC3 = (1.0, 1.0, 1.0)
    intensity: float = 1.0
    _c: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self._c = np.asarray(self.color, dtype=np.float64) * self.intensity

    def radiance(self, dirs: np.ndarray) -> np.ndarray:
        n = np.asarray(dirs).reshape(-1, 3).shape[0]
        return np.broadcast_to(self._c, (n, 3)).copy()

    __call__ = radiance


def sample_directions_sphere(n: int, seed: int = 0) -> np.ndarray:
    """``n`` uniformly distributed unit directions ``(n, 3)`` float64, reproducible from ``seed``."""
    rng = np.random.default_rng(seed)
    z = rng.uniform(-1.0, 1.0, n)
    phi = rng.uniform(0.0, 2.0 * np.pi, n)
    r = np.sqrt(np.maximum(0.0, 1.0 - z * z))
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)


# --------------------------------------------------------------------------------------------------
# Cubemaps
# --------------------------------------------------------------------------------------------------

#: OpenGL face order (GL_TEXTURE_CUBE_MAP_POSITIVE_X + i).
FACE_NAMES = ("+X", "-X", "+Y", "-Y", "+Z", "-Z")


def face_directions(size: int) -> np.ndarray:
    """Unit directions through texel centres, ``(6, size, size, 3)`` float64, ``[face, t, s]``.

    Inverse of the GL spec table with ``a = 2s - 1``, ``b = 2t - 1``:
    +X (1, -b, -a), -X (-1, -b, a), +Y (a, 1, b), -Y (a, -1, -b), +Z (a, -b, 1), -Z (-a, -b, -1).
    """
    c = (np.arange(size) + 0.5) / size * 2.0 - 1.0
    b, a = np.meshgrid(c, c, indexing="ij")  # b follows t (rows), a follows s (columns)
    one = np.ones_like(a)
    faces = [
        (one, -b, -a),
        (-one, -b, a),
        (a, one, b),
        (a, -one, -b),
        (a, -b, one),
        (-a, -b, -one),
    ]
    return _unit(np.stack([np.stack(f, axis=-1) for f in faces]))


def direction_to_face_st(dirs: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """GL cube map texture selection: ``(face index, s, t)`` for directions ``(n, 3)``.

    Ties between major axes go to X, then Y, then Z (the spec leaves them to the implementation).
    """
    d = np.asarray(dirs, dtype=np.float64).reshape(-1, 3)
    x, y, z = d[:, 0], d[:, 1], d[:, 2]
    ax, ay, az = np.abs(x), np.abs(y), np.abs(z)
    use_x = (ax >= ay) & (ax >= az)
    use_y = ~use_x & (ay >= az)
    face_z = np.where(z >= 0, 4, 5)
    face = np.where(use_x, np.where(x >= 0, 0, 1), np.where(use_y, np.where(y >= 0, 2, 3), face_z))
    sc = np.select([face == 0, face == 1, face == 2, face == 3, face == 4], [-z, z, x, x, x], -x)
    tc = np.select([face == 2, face == 3], [z, -z], -y)
    ma = np.where(use_x, ax, np.where(use_y, ay, az))
    ma = np.maximum(ma, 1e-30)
    return face, (sc / ma + 1.0) * 0.5, (tc / ma + 1.0) * 0.5


def texel_solid_angles(size: int) -> np.ndarray:
    """Solid angle of each texel of one face, ``(size, size)`` (same for all six; sums to 4 pi / 6)."""
    edges = np.linspace(-1.0, 1.0, size + 1)

    def area(xv: np.ndarray, yv: np.ndarray) -> np.ndarray:
        return np.arctan2(xv * yv, np.sqrt(xv * xv + yv * yv + 1.0))

    x0, y0 = np.meshgrid(edges[:-1], edges[:-1], indexing="xy")
    x1, y1 = np.meshgrid(edges[1:], edges[1:], indexing="xy")
    return area(x0, y0) - area(x0, y1) - area(x1, y0) + area(x1, y1)


def cubemap_faces(radiance_fn: RadianceFn | object, size: int) -> np.ndarray:
    """The environment sampled at texel centres: ``(6, size, size, 3)`` float32, GL layout."""
    fn = _as_fn(radiance_fn)
    dirs = face_directions(size).reshape(-1, 3)
    return np.asarray(fn(dirs), dtype=np.float32).reshape(6, size, size, 3)


def sample_cube(faces: np.ndarray, dirs: np.ndarray) -> np.ndarray:
    """Bilinear lookup in one cube level ``(6, s, s, 3)`` -> ``(n, 3)`` float64 (weights float64,
    texel arithmetic in the level's dtype).

    Filtering stays within a face (edge texels clamp, no cross-face blending), which is what a
    GL cube map does without ``GL_TEXTURE_CUBE_MAP_SEAMLESS``; good enough for a numpy reference.
    """
    f = np.asarray(faces)
    size = f.shape[1]
    face, s, t = direction_to_face_st(dirs)
    x = np.clip(s * size - 0.5, 0.0, size - 1.0)
    y = np.clip(t * size - 0.5, 0.0, size - 1.0)
    x0 = np.floor(x).astype(np.int64)
    y0 = np.floor(y).astype(np.int64)
    x1 = np.minimum(x0 + 1, size - 1)
    y1 = np.minimum(y0 + 1, size - 1)
    fx = (x - x0)[:, None]
    fy = (y - y0)[:, None]
    flat = f.reshape(-1, f.shape[-1])
    base = face * size * size

    def at(yi: np.ndarray, xi: np.ndarray) -> np.ndarray:
        return flat[base + yi * size + xi]

    top = at(y0, x0) * (1 - fx) + at(y0, x1) * fx
    bot = at(y1, x0) * (1 - fx) + at(y1, x1) * fx
    return (top * (1 - fy) + bot * fy).astype(np.float64, copy=False)


def _downsample(level: np.ndarray) -> np.ndarray:
    """2x2 box filter of every face (an unconvolved mip chain for filtered importance sampling)."""
    s = level.shape[1]
    if s == 1:
        return level
    if s % 2:
        level = level[:, : s - 1, : s - 1]
    return 0.25 * (level[:, 0::2, 0::2] + level[:, 1::2, 0::2] + level[:, 0::2, 1::2] + level[:, 1::2, 1::2])


# --------------------------------------------------------------------------------------------------
# Prefiltered reflection mips
# --------------------------------------------------------------------------------------------------


def perceptual_roughness_to_mip(p: np.ndarray | float) -> np.ndarray | float:
    """URP ``PerceptualRoughnessToMipmapLevel``: ``p (1.7 - 0.7 p) * UNITY_SPECCUBE_LOD_STEPS``."""
    return p * (1.7 - 0.7 * p) * UNITY_SPECCUBE_LOD_STEPS


def mip_perceptual_roughness(mip: float) -> float:
    """Inverse of :func:`perceptual_roughness_to_mip` (the root in [0, 1]); mips past 6 give 1."""
    m = min(max(mip / UNITY_SPECCUBE_LOD_STEPS, 0.0), 1.0)
    # 0.7 p^2 - 1.7 p + m = 0  ->  p = (1.7 - sqrt(2.89 - 2.8 m)) / 1.4
    return (1.7 - math.sqrt(max(2.89 - 2.8 * m, 0.0))) / 1.4


def _hammersley(n: int) -> np.ndarray:
    i = np.arange(n, dtype=np.uint32)
    bits = i.copy()
    bits = ((bits << 16) | (bits >> 16)) & 0xFFFFFFFF
    bits = ((bits & 0x55555555) << 1) | ((bits & 0xAAAAAAAA) >> 1)
    bits = ((bits & 0x33333333) << 2) | ((bits & 0xCCCCCCCC) >> 2)
    bits = ((bits & 0x0F0F0F0F) << 4) | ((bits & 0xF0F0F0F0) >> 4)
    bits = ((bits & 0x00FF00FF) << 8) | ((bits & 0xFF00FF00) >> 8)
    return np.stack([(i + 0.5) / n, bits.astype(np.float64) / 2.0**32], axis=1)


def _ggx_lobe(alpha: float, count: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Light directions around +Z for N = V = R, their N.L weights and pdf over L (GGX D(h)/4)."""
    xi = _hammersley(count)
    a2 = alpha * alpha
    cos_h = np.sqrt((1.0 - xi[:, 1]) / (1.0 + (a2 - 1.0) * xi[:, 1]))
    sin_h = np.sqrt(np.maximum(0.0, 1.0 - cos_h * cos_h))
    phi = 2.0 * np.pi * xi[:, 0]
    h = np.stack([sin_h * np.cos(phi), sin_h * np.sin(phi), cos_h], axis=1)
    lz = 2.0 * cos_h * cos_h - 1.0
    light = 2.0 * cos_h[:, None] * h - np.array([0.0, 0.0, 1.0])
    d = a2 / (np.pi * (cos_h * cos_h * (a2 - 1.0) + 1.0) ** 2)
    keep = lz > 1e-4
    return light[keep], lz[keep], (d / 4.0)[keep]


def prefiltered_mips(radiance_fn: RadianceFn | object, size: int = 128, levels: int = 7,
                     samples: int = 64) -> list[np.ndarray]:
    """URP-style reflection probe mips: ``levels`` arrays ``(6, s_m, s_m, 3)`` float32, ``s_m = max(1,
    size >> m)``, mip ``m`` convolved for ``p = mip_perceptual_roughness(m)`` (``alpha = p^2``).

    Mip 0 is the environment itself at texel centres. Each rougher mip is a GGX lobe integral with
    ``N = V = R`` and ``N.L`` weighting (the split-sum prefilter that Unity's and UE4's convolution
    use), estimated with ``samples`` Hammersley points by **filtered importance sampling** (Krivanek &
    Colbert, GPU Gems 3 ch. 20): each sample reads an unconvolved box-filtered mip of the source
    whose texel solid angle matches the sample's share of the lobe (:data:`LOD_BIAS`), so a few
    dozen samples give a smooth result without noise. Mip ``m`` takes ``samples * 2^(m - 3)``
    samples, clamped to ``[8, 4 * samples]``: the narrow lobes of mips 1-2 cover about one source
    texel, the wide ones of the small rough mips are cheap to sample densely. The same pattern is
    used for every texel (rotated into its frame), so the result is deterministic. Against a
    brute-force GGX integral of the default sky the texel values are within ~6 % (worst at the
    sharp horizon; ~1-2 % elsewhere, sun included). Cost: ~0.4 s for 128 x 7 levels on two cores.
    """
    fn = _as_fn(radiance_fn)
    base = cubemap_faces(fn, size)
    chain = [base]
    while chain[-1].shape[1] > 1:
        chain.append(_downsample(chain[-1]))
    texel_omega0 = 4.0 * np.pi / (6.0 * size * size)
    out = [base]
    for m in range(1, levels):
        s_m = max(1, size >> m)
        p = mip_perceptual_roughness(m)
        alpha = max(p * p, 1e-4)
        light, weight, pdf = _ggx_lobe(alpha, int(np.clip(samples * 2.0 ** (m - 3), 8, 4 * samples)))
        # Filtered importance sampling: source lod from the ratio of sample to texel solid angle.
        omega_s = 1.0 / (len(weight) * pdf)
        lod = np.clip(0.5 * np.log2(omega_s / texel_omega0) + LOD_BIAS, 0.0, len(chain) - 1.0)
        r = face_directions(s_m).reshape(-1, 3)
        up = np.where(np.abs(r[:, 1:2]) < 0.999, [[0.0, 1.0, 0.0]], [[1.0, 0.0, 0.0]])
        tx = _unit(np.cross(up, r))
        ty = np.cross(r, tx)
        acc = np.zeros_like(r)
        lo = np.floor(lod).astype(np.int64)
        frac = lod - lo
        # One lookup per source level (samples grouped by level), not one per sample: the rough
        # mips have few texels but many samples, and per-call overhead would dominate.
        for level in np.unique(lo):
            ks = np.nonzero(lo == level)[0]
            lk = light[ks][None, :, :]
            ldir = (tx[:, None, :] * lk[..., 0:1] + ty[:, None, :] * lk[..., 1:2]
                    + r[:, None, :] * lk[..., 2:3]).reshape(-1, 3)
            f = np.broadcast_to(frac[ks][None, :], (len(r), len(ks))).reshape(-1, 1)
            val = sample_cube(chain[level], ldir)
            if level + 1 < len(chain):
                val = val * (1.0 - f) + sample_cube(chain[level + 1], ldir) * f
            acc += np.einsum("nkc,k->nc", val.reshape(len(r), len(ks), 3), weight[ks])
        out.append((acc / weight.sum()).reshape(6, s_m, s_m, 3).astype(np.float32))
    return out
