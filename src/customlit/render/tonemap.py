"""Tone mapping, sRGB encoding and deterministic image (PNG, JPEG, ...) / contact-sheet output.

Preview images are meant to be compared with what Unity shows, so the default ``aces`` is URP's own
ACES path rather than a generic filmic curve. Images are ``(h, w, 3)`` arrays with **row 0 at the
top** (flip a GL read-back, whose row 0 is the bottom, with ``img[::-1]`` before writing).

Files are written atomically (a temporary file in the same folder, then ``os.replace``) so a
crashed or interrupted run never leaves a half-written PNG, and carry no time stamps or other
metadata, so the same pixels always give the same bytes.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from customlit.files import stage_file
from customlit.render.blas import one_blas_thread

TONEMAPS = ("aces", "neutral", "none")

# ACES matrices from Unity core ShaderLibrary/ACES.hlsl (row-major, applied as M @ rgb).
_SRGB_TO_AP0 = np.array([[0.4397010, 0.3829780, 0.1773350],
                         [0.0897923, 0.8134230, 0.0967616],
                         [0.0175440, 0.1115440, 0.8707040]])
_AP0_TO_AP1 = np.array([[1.4514393161, -0.2365107469, -0.2149285693],
                        [-0.0765537734, 1.1762296998, -0.0996759264],
                        [0.0083161484, -0.0060324498, 0.9977163014]])
_AP1_TO_XYZ = np.array([[0.6624541811, 0.1340042065, 0.1561876870],
                        [0.2722287168, 0.6740817658, 0.0536895174],
                        [-0.0055746495, 0.0040607335, 1.0103391003]])
_XYZ_TO_AP1 = np.array([[1.6410233797, -0.3248032942, -0.2364246952],
                        [-0.6636628587, 1.6153315917, 0.0167563477],
                        [0.0117218943, -0.0082844420, 0.9883948585]])
_D60_TO_D65 = np.array([[0.98722400, -0.00611327, 0.0159533],
                        [-0.00759836, 1.00186000, 0.0053302],
                        [0.00307257, -0.00509595, 1.0816800]])
_XYZ_TO_REC709 = np.array([[3.2409699419, -1.5373831776, -0.4986107603],
                           [-0.9692436363, 1.8759675015, 0.0415550574],
                           [0.0556300797, -0.2039769589, 1.0569715142]])
_AP1_RGB2Y = np.array([0.272229, 0.674082, 0.0536895])
_RRT_GLOW_GAIN, _RRT_GLOW_MID = 0.05, 0.08
_RRT_RED_SCALE, _RRT_RED_PIVOT, _RRT_RED_HUE, _RRT_RED_WIDTH = 0.82, 0.03, 0.0, 135.0
_RRT_SAT_FACTOR, _ODT_SAT_FACTOR, _DIM_SURROUND_GAMMA = 0.96, 0.93, 0.9811


def _mat(m: np.ndarray, x: np.ndarray) -> np.ndarray:
    return x @ m.T


def aces(x: np.ndarray) -> np.ndarray:
    """URP's ACES tone mapping: linear sRGB-primaries HDR -> linear display RGB in [0, 1].

    This is ``AcesTonemap(unity_to_ACES(x))`` from Unity's core ``Color.hlsl`` / ``ACES.hlsl``, the
    path URP's colour-grading LUT takes in ACES mode (with neutral grading): the RRT's glow and
    red-hue modules, the AP1 global desaturation, the fitted RRT + ODT (RGB monitor, 100 nits, dim)
    luminance curve ``x (2.785085 x + 0.107772) / (x (2.936045 x + 0.887122) + 0.806889)``, the
    dim-surround gamma, the ODT desaturation and the D60 -> D65, AP1 -> Rec.709 conversion. Chosen
    over Narkowicz's one-line fit because preview images are compared with Unity's, and the two
    differ visibly in saturated colours and in white (URP's curve tops out near 0.95, not 1).
    The result is clipped to [0, 1], as the UNORM back buffer does. It is monotonic on grey ramps;
    like URP's, pure primaries far past white (blue > ~25, red > ~40) drift down by < 0.5 % as their
    hue shifts, and near-black greys carry a < 2e-4 tint from the xyY clamp.
    """
    rgb = np.asarray(x, dtype=np.float64)
    shape = rgb.shape
    a = _mat(_SRGB_TO_AP0, rgb.reshape(-1, 3))
    # --- Glow module (per channel on contiguous copies: the same values, fewer strided passes)
    r, g, b = (np.ascontiguousarray(c) for c in a.T)
    mn, mx = np.minimum(np.minimum(r, g), b), np.maximum(np.maximum(r, g), b)
    sat = (np.maximum(mx, 1e-4) - np.maximum(mn, 1e-4)) / np.maximum(mx, 1e-2)
    chroma = np.sqrt(np.maximum(b * (b - g) + g * (g - r) + r * (r - b), 0.0))
    yc = (b + g + r + 1.75 * chroma) / 3.0
    t = np.maximum(1.0 - np.abs((sat - 0.4) / 0.2 / 2.0), 0.0)
    s = (1.0 + np.sign((sat - 0.4) / 0.2) * (1.0 - t * t)) / 2.0
    gain = _RRT_GLOW_GAIN * s
    mid = gain * (_RRT_GLOW_MID / np.maximum(yc, 1e-10) - 0.5)
    glow = np.where(yc <= 2.0 / 3.0 * _RRT_GLOW_MID, gain, np.where(yc >= 2.0 * _RRT_GLOW_MID, 0.0, mid))
    gained = 1.0 + glow
    r, g, b = r * gained, g * gained, b * gained
    # --- Red modifier
    equal = (r == g) & (g == b)
    hue = np.where(equal, 0.0, np.degrees(np.arctan2(np.sqrt(3.0) * (g - b), 2.0 * r - g - b)))
    hue = np.where(hue < 0.0, hue + 360.0, hue)
    centred = hue - _RRT_RED_HUE
    centred = np.where(centred < -180.0, centred + 360.0, np.where(centred > 180.0, centred - 360.0, centred))
    hw = np.clip(1.0 - np.abs(2.0 * centred / _RRT_RED_WIDTH), 0.0, 1.0)
    hw = hw * hw * (3.0 - 2.0 * hw)
    hw = hw * hw
    r = r + hw * sat * (_RRT_RED_PIVOT - r) * (1.0 - _RRT_RED_SCALE)
    # --- ACES -> ACEScg, global desaturation, fitted tone curve
    cg = np.maximum(_mat(_AP0_TO_AP1, np.stack([r, g, b], axis=1)), 0.0)
    lum = (cg @ _AP1_RGB2Y)[:, None]
    cg = lum + (cg - lum) * _RRT_SAT_FACTOR
    post = (cg * (2.785085 * cg + 0.107772)) / (cg * (2.936045 * cg + 0.887122) + 0.806889)
    # --- Dark -> dim surround (gamma on Y in xyY)
    x_, y_, z_ = (np.ascontiguousarray(c) for c in _mat(_AP1_TO_XYZ, post).T)
    div = np.maximum(x_ + y_ + z_, 1e-4)
    cx, cy = x_ / div, y_ / div
    big_y = np.clip(y_, 0.0, 65504.0) ** _DIM_SURROUND_GAMMA
    m = big_y / np.maximum(cy, 1e-4)
    xyz = np.stack([cx * m, big_y, (1.0 - cx - cy) * m], axis=1)
    lin = _mat(_XYZ_TO_AP1, xyz)
    # --- ODT desaturation, to display primaries
    lum = (lin @ _AP1_RGB2Y)[:, None]
    lin = lum + (lin - lum) * _ODT_SAT_FACTOR
    out = _mat(_XYZ_TO_REC709, _mat(_D60_TO_D65, _mat(_AP1_TO_XYZ, lin)))
    return np.clip(out, 0.0, 1.0).reshape(shape)


def neutral(x: np.ndarray) -> np.ndarray:
    """Khronos PBR Neutral tone mapper (linear in, linear display out in [0, 1]).

    Colours below ~0.76 pass through unchanged (after a tiny toe offset), so base colours keep
    their hue and value -- useful when a preview must show albedo faithfully; highlights compress
    toward white with a slight desaturation.
    """
    c = np.asarray(x, dtype=np.float64)
    shape = c.shape
    c = np.maximum(c.reshape(-1, 3), 0.0)
    start, desat = 0.8 - 0.04, 0.15
    lo = c.min(axis=1)
    offset = np.where(lo < 0.08, lo - 6.25 * lo * lo, 0.04)
    c = c - offset[:, None]
    peak = c.max(axis=1)
    d = 1.0 - start
    new_peak = 1.0 - d * d / (peak + d - start)
    scaled = c * (new_peak / np.maximum(peak, 1e-12))[:, None]
    gmix = 1.0 - 1.0 / (desat * (peak - new_peak) + 1.0)
    compressed = scaled * (1.0 - gmix[:, None]) + new_peak[:, None] * gmix[:, None]
    out = np.where((peak < start)[:, None], c, compressed)
    return np.clip(out, 0.0, 1.0).reshape(shape)


def linear_to_srgb(x: np.ndarray) -> np.ndarray:
    """The exact sRGB OETF (IEC 61966-2-1) on values clipped to [0, 1]."""
    c = np.clip(np.asarray(x, dtype=np.float64), 0.0, 1.0)
    return np.where(c <= 0.0031308, 12.92 * c, 1.055 * np.power(c, 1.0 / 2.4) - 0.055)


def srgb_to_linear(x: np.ndarray) -> np.ndarray:
    """The exact sRGB EOTF (inverse of :func:`linear_to_srgb`), float32 out."""
    c = np.clip(np.asarray(x, dtype=np.float64), 0.0, 1.0)
    return np.where(c <= 0.04045, c / 12.92, np.power((c + 0.055) / 1.055, 2.4)).astype(np.float32)


def apply_tonemap(hdr: np.ndarray, tonemap: str = "aces", exposure: float = 1.0) -> np.ndarray:
    """HDR linear -> 8-bit sRGB ``(h, w, 3)`` uint8. Non-finite pixels become magenta so a NaN or
    infinity from a shader is seen, not hidden as black."""
    if tonemap not in TONEMAPS:
        raise ValueError(f"unknown tonemap '{tonemap}', expected one of {', '.join(TONEMAPS)}")
    img = np.asarray(hdr, dtype=np.float64)
    if img.ndim != 3 or img.shape[2] not in (3, 4):
        raise ValueError(f"expected an (h, w, 3) image, got {img.shape}")
    img = img[:, :, :3]
    bad = ~np.all(np.isfinite(img), axis=2)
    img = np.where(bad[:, :, None], 0.0, img) * exposure
    mapped = aces(img) if tonemap == "aces" else neutral(img) if tonemap == "neutral" else np.clip(img, 0, 1)
    out = np.round(linear_to_srgb(mapped) * 255.0).astype(np.uint8)
    out[bad] = (255, 0, 255)
    return out


# Image formats a preview can be written as, by file extension: Pillow's format name and the
# options that keep the bytes deterministic and the pixels faithful (JPEG: no chroma subsampling).
_FORMATS = {
    ".png": ("PNG", {"optimize": False, "compress_level": 6}),
    ".jpg": ("JPEG", {"quality": 95, "subsampling": 0}),
    ".jpeg": ("JPEG", {"quality": 95, "subsampling": 0}),
    ".bmp": ("BMP", {}),
    ".tga": ("TGA", {}),
    ".tif": ("TIFF", {}),
    ".tiff": ("TIFF", {}),
    ".webp": ("WEBP", {"lossless": True}),
    ".ppm": ("PPM", {}),
}


def image_extensions() -> list[str]:
    """The extensions :func:`image_format` accepts (those this Pillow build can write)."""
    from PIL import Image

    Image.init()
    return sorted(ext for ext, (fmt, _opts) in _FORMATS.items() if fmt in Image.SAVE)


def image_format(path: str | Path) -> tuple[str, dict]:
    """Pillow's format (and save options) for the extension of ``path``; a ``ValueError``
    naming the possible extensions for any other (a ``.jpg`` name must not get PNG bytes)."""
    from PIL import Image

    ext = Path(path).suffix.lower()
    Image.preinit()  # PNG, JPEG, BMP, PPM: without importing every plugin Pillow has (0.3 s)
    if ext in _FORMATS and _FORMATS[ext][0] in Image.SAVE:
        return _FORMATS[ext]
    if ext not in image_extensions():
        raise ValueError(f"cannot write an image as '{ext or Path(path).name}' (use one of: "
                         f"{' '.join(image_extensions())})")
    return _FORMATS[ext]


def _save_atomic(image: object, path: str | Path, fast: bool = False) -> Path:
    """Save a PIL image in the format its extension names (:func:`image_format`) through a
    temporary file in the target folder, then rename. ``fast``: a PNG at zlib level 1 (the same
    pixels, about a third of level 6's encode time and a third more bytes: ``watch``'s)."""
    p = Path(path)
    fmt, options = image_format(p)
    if fast and fmt == "PNG":
        options = {**options, "compress_level": 1}
    p.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = stage_file(str(p))  # the mode a plain open() gives, not mkstemp's 0600
    try:
        with os.fdopen(fd, "wb") as f:
            image.save(f, format=fmt, **options)  # type: ignore[attr-defined]
        os.replace(tmp, p)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise
    return p


def to_png(hdr: np.ndarray, path: str | Path, tonemap: str = "aces", exposure: float = 1.0) -> Path:
    """Tone map ``hdr`` (linear, ``(h, w, 3)``, row 0 at the top), encode sRGB, write an 8-bit
    image in the format ``path``'s extension names (PNG, JPEG, ...: :func:`image_format`)."""
    from PIL import Image

    with one_blas_thread():  # the colour matrices: same bytes, without OpenBLAS's thread contention
        rgb8 = apply_tonemap(hdr, tonemap, exposure)
    return _save_atomic(Image.fromarray(rgb8), path)


def save_rgb8(rgb8: np.ndarray, path: str | Path, fast: bool = False) -> Path:
    """Write an 8-bit sRGB ``(h, w, 3)`` image (:func:`apply_tonemap`'s) as :func:`to_png` does
    (``fast``: see :func:`_save_atomic`)."""
    from PIL import Image

    return _save_atomic(Image.fromarray(np.ascontiguousarray(rgb8, dtype=np.uint8)), path, fast)


def _as_rgb8(img: object, tonemap: str, exposure: float) -> np.ndarray:
    from PIL import Image

    if isinstance(img, (str, Path)):
        with Image.open(img) as im:
            return np.asarray(im.convert("RGB"))
    if isinstance(img, Image.Image):
        return np.asarray(img.convert("RGB"))
    arr = np.asarray(img)
    if arr.ndim == 2:
        arr = np.repeat(arr[:, :, None], 3, axis=2)
    if arr.dtype == np.uint8:
        return arr[:, :, :3]
    return apply_tonemap(arr.astype(np.float64), tonemap, exposure)


def contact_sheet(images: Sequence[object], labels: Sequence[str], columns: int, path: str | Path, *,
                  tonemap: str = "aces", exposure: float = 1.0, tile: tuple[int, int] | None = None) -> Path:
    """Compose labelled tiles into one image (atomically, in the format ``path``'s extension
    names), for eyeballing many previews at once.

    ``images`` may be uint8 sRGB arrays, float arrays (linear HDR, tone mapped with ``tonemap`` /
    ``exposure``), PIL images or PNG paths. Tiles are ``tile = (w, h)`` if given (images scaled to
    fit, aspect kept) or else the largest image's size (smaller ones centred). Labels are drawn
    under each tile with Pillow's default font and cut with an ellipsis to fit.
    """
    from PIL import Image, ImageDraw, ImageFont

    if len(images) != len(labels):
        raise ValueError(f"{len(images)} images but {len(labels)} labels")
    if columns < 1:
        raise ValueError("columns must be >= 1")
    arrays = [_as_rgb8(im, tonemap, exposure) for im in images]
    if tile is None:
        tw = max((a.shape[1] for a in arrays), default=64)
        th = max((a.shape[0] for a in arrays), default=64)
    else:
        tw, th = tile
    font = ImageFont.load_default()
    probe = ImageDraw.Draw(Image.new("RGB", (1, 1)))
    box = probe.textbbox((0, 0), "Ag", font=font)
    text_h = box[3] - box[1]
    gap, label_h = 8, text_h + 10
    cols = min(columns, max(1, len(arrays)))
    rows = max(1, -(-len(arrays) // cols))
    sheet = Image.new("RGB", (gap + cols * (tw + gap), gap + rows * (th + label_h + gap)), (22, 23, 27))
    draw = ImageDraw.Draw(sheet)
    for k, (arr, label) in enumerate(zip(arrays, labels, strict=True)):
        x0 = gap + (k % cols) * (tw + gap)
        y0 = gap + (k // cols) * (th + label_h + gap)
        draw.rectangle([x0 - 1, y0 - 1, x0 + tw, y0 + th], outline=(52, 54, 60), fill=(32, 33, 38))
        im = Image.fromarray(np.ascontiguousarray(arr, dtype=np.uint8))
        if tile is not None and (im.width != tw or im.height != th):
            scale = min(tw / im.width, th / im.height)
            size = (max(1, round(im.width * scale)), max(1, round(im.height * scale)))
            im = im.resize(size, Image.Resampling.LANCZOS)
        sheet.paste(im, (x0 + (tw - im.width) // 2, y0 + (th - im.height) // 2))
        text = str(label)
        if draw.textlength(text, font=font) > tw:
            while text and draw.textlength(text + "...", font=font) > tw:
                text = text[:-1]
            text += "..."
        tx = x0 + max(0, (tw - int(draw.textlength(text, font=font))) // 2)
        draw.text((tx, y0 + th + 4 - box[1]), text, fill=(214, 216, 222), font=font)
    return _save_atomic(sheet, path)


def aces_constants() -> dict[str, object]:
    """:func:`aces`'s matrices (row-major, applied as ``M @ rgb``) and scalars, for a GPU port of
    it (``customlit serve``'s page) that must tone map with the same numbers."""
    mats = {"srgb_to_ap0": _SRGB_TO_AP0, "ap0_to_ap1": _AP0_TO_AP1, "ap1_to_xyz": _AP1_TO_XYZ,
            "xyz_to_ap1": _XYZ_TO_AP1, "d60_to_d65": _D60_TO_D65, "xyz_to_rec709": _XYZ_TO_REC709}
    out: dict[str, object] = {k: [[float(x) for x in row] for row in m] for k, m in mats.items()}
    out["ap1_rgb2y"] = [float(x) for x in _AP1_RGB2Y]
    out.update(glow_gain=_RRT_GLOW_GAIN, glow_mid=_RRT_GLOW_MID, red_scale=_RRT_RED_SCALE,
               red_pivot=_RRT_RED_PIVOT, red_hue=_RRT_RED_HUE, red_width=_RRT_RED_WIDTH,
               rrt_sat=_RRT_SAT_FACTOR, odt_sat=_ODT_SAT_FACTOR, dim_surround_gamma=_DIM_SURROUND_GAMMA)
    return out
