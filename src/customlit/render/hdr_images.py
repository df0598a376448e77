"""Linear HDR environment images: Radiance ``.hdr`` (RGBE) and OpenEXR ``.exr``.

A studio's sky is an ``.hdr`` or ``.exr`` lat-long capture; both hold linear radiance above 1,
which an 8-bit PNG cannot. Radiance's format is small enough to read here (the header, then
each scanline either flat RGBE or the "new" run-length form: four channel runs, a count byte
above 128 repeating the next byte ``count - 128`` times, else introducing ``count`` literal
bytes); a pixel is ``mantissa * 2^(exponent - 136)``, the decoding of Ward's reference reader
and of stb_image. EXR's compressions (ZIP, PIZ, DWA, half or float channels) are read through
the OpenEXR package, an optional dependency (``pip install customlit[exr]``).
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from customlit.errors import CustomLitError

_RESOLUTION = re.compile(rb"^-Y (\d+) \+X (\d+)$")
HDR_IMAGE_TYPES = (".hdr", ".exr")


def read_hdr_image(path: str | Path) -> np.ndarray:
    """A ``.hdr`` or ``.exr`` file as linear float32 ``(h, w, 3)``."""
    return read_hdr(path) if str(path).lower().endswith(".hdr") else read_exr(path)


def read_hdr(path: str | Path) -> np.ndarray:
    """A Radiance ``.hdr`` file as linear float32 ``(h, w, 3)``, top row first."""
    data = Path(path).read_bytes()
    head_end = data.find(b"\n\n")
    if not data.startswith((b"#?RADIANCE", b"#?RGBE")) or head_end < 0:
        raise CustomLitError(f"{path}: not a Radiance .hdr file (no #?RADIANCE header)")
    header = data[:head_end].split(b"\n")
    if any(line.startswith(b"FORMAT=") and line != b"FORMAT=32-bit_rle_rgbe" for line in header):
        raise CustomLitError(f"{path}: only the RGBE .hdr format is read (FORMAT=32-bit_rle_rgbe, not XYZE)")
    line_end = data.find(b"\n", head_end + 2)
    m = _RESOLUTION.match(data[head_end + 2:line_end])
    if m is None:
        raise CustomLitError(f"{path}: only the standard '-Y H +X W' orientation is read")
    h, w = int(m.group(1)), int(m.group(2))
    rgbe = _scanlines(memoryview(data)[line_end + 1:], h, w, path)
    exponent = rgbe[..., 3].astype(np.int32)
    scale = np.where(exponent > 0, np.ldexp(1.0, exponent - 136), 0.0)
    return (rgbe[..., :3] * scale[..., None]).astype(np.float32)


def _scanlines(buf: memoryview, h: int, w: int, path) -> np.ndarray:
    out = np.empty((h, w, 4), np.uint8)
    pos = 0
    try:
        for y in range(h):
            if 8 <= w < 32768 and buf[pos] == 2 and buf[pos + 1] == 2 and (buf[pos + 2] << 8 | buf[pos + 3]) == w:
                pos += 4
                for c in range(4):
                    x = 0
                    while x < w:
                        count = buf[pos]
                        if count > 128:
                            out[y, x:x + count - 128, c] = buf[pos + 1]
                            x, pos = x + count - 128, pos + 2
                        else:
                            out[y, x:x + count, c] = np.frombuffer(buf[pos + 1:pos + 1 + count], np.uint8)
                            x, pos = x + count, pos + 1 + count
            else:  # a flat scanline
                out[y] = np.frombuffer(buf[pos:pos + 4 * w], np.uint8).reshape(w, 4)
                pos += 4 * w
    except (IndexError, ValueError):
        raise CustomLitError(f"{path}: the .hdr file ends before its {h} x {w} pixels") from None
    return out


def write_hdr(path: str | Path, image: np.ndarray) -> None:
    """Write linear ``(h, w, 3)`` radiance as a run-length ``.hdr`` (literal runs only), for
    test assets and tools: the encoding ``read_hdr`` inverts to within RGBE's 8-bit mantissa."""
    img = np.asarray(image, np.float64)
    h, w, _ = img.shape
    peak = img.max(axis=-1)
    mant, exp = np.frexp(peak)
    keep = peak > 1e-32
    rgbe = np.zeros((h, w, 4), np.uint8)
    scale = np.where(keep, mant * 256.0 / np.where(keep, peak, 1.0), 0.0)
    rgbe[..., :3] = np.clip(np.floor(img * scale[..., None]), 0, 255).astype(np.uint8)
    rgbe[..., 3] = np.where(keep, exp + 128, 0).astype(np.uint8)
    out = bytearray(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n" + f"-Y {h} +X {w}\n".encode())
    for y in range(h):
        out += bytes((2, 2, w >> 8, w & 255))
        for c in range(4):
            row = rgbe[y, :, c].tobytes()
            for i in range(0, w, 128):
                chunk = row[i:i + 128]
                out += bytes((len(chunk),)) + chunk
    Path(path).write_bytes(bytes(out))


def read_exr(path: str | Path) -> np.ndarray:
    """An OpenEXR file's RGB channels as linear float32 ``(h, w, 3)``."""
    try:
        import OpenEXR  # optional, heavy: only environments in .exr need it
    except ImportError:
        raise CustomLitError(f"{path}: reading .exr needs the OpenEXR package",
                             hint="pip install 'customlit[exr]' (or OpenEXR), or convert the sky to .hdr") from None
    try:
        channels = OpenEXR.File(str(path)).channels()
    except Exception as exc:  # the library raises RuntimeError or its own types on a bad file
        raise CustomLitError(f"{path}: not a readable OpenEXR file ({exc})") from None
    if "RGB" in channels or "RGBA" in channels:
        pixels = np.asarray(channels.get("RGB", channels.get("RGBA")).pixels)[..., :3]
    elif {"R", "G", "B"} <= set(channels):
        pixels = np.stack([np.asarray(channels[c].pixels) for c in "RGB"], axis=-1)
    else:
        raise CustomLitError(f"{path}: the .exr file has no R, G, B channels (it has {', '.join(sorted(channels))})")
    return np.ascontiguousarray(pixels, dtype=np.float32)
