"""Linear 16-bit PNG files for model data textures (LUTs, tables), written and read by hand.

Pillow reads 16-bit RGB PNGs as 8-bit, which would throw away the precision a lookup table
is stored at; the preview must read exactly the texels Unity imports, so customlit writes and
reads these files itself. Encoding is deterministic: no timestamps, fixed zlib level, filter
type 0 on every row, text chunks in the order given.
"""

from __future__ import annotations

import struct
import zlib

import numpy as np

_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_COLOR_TYPES = {1: 0, 3: 2, 4: 6}  # channels -> PNG colour type (grey, RGB, RGBA)


def _chunk(kind: bytes, data: bytes) -> bytes:
    return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


def encode_png16(pixels: np.ndarray, text: dict[str, str] | None = None) -> bytes:
    """``pixels``: (height, width, channels) uint16, row 0 the image's top row."""
    a = np.asarray(pixels)
    if a.ndim == 2:
        a = a[..., None]
    if a.dtype != np.uint16 or a.ndim != 3 or a.shape[2] not in _COLOR_TYPES:
        raise ValueError(f"encode_png16 takes (h, w, 1|3|4) uint16 pixels, not {a.dtype} {a.shape}")
    h, w, c = a.shape
    rows = a.astype(">u2").reshape(h, w * c).view(np.uint8).reshape(h, w * c * 2)
    raw = np.concatenate([np.zeros((h, 1), np.uint8), rows], axis=1).tobytes()
    out = [_SIGNATURE, _chunk(b"IHDR", struct.pack(">IIBBBBB", w, h, 16, _COLOR_TYPES[c], 0, 0, 0))]
    for key, value in (text or {}).items():
        out.append(_chunk(b"tEXt", key.encode("latin-1") + b"\x00" + value.encode("latin-1")))
    out.append(_chunk(b"IDAT", zlib.compress(raw, 9)))
    out.append(_chunk(b"IEND", b""))
    return b"".join(out)


def decode_png16(data: bytes) -> tuple[np.ndarray, dict[str, str]]:
    """(pixels (h, w, c) uint16 with row 0 the top row, text chunks) of a file ``encode_png16``
    wrote. Only what it writes is accepted (16-bit, no interlace, filter type 0)."""
    if not data.startswith(_SIGNATURE):
        raise ValueError("not a PNG file")
    pos = len(_SIGNATURE)
    header = None
    idat = []
    text: dict[str, str] = {}
    while pos < len(data):
        (length,) = struct.unpack(">I", data[pos:pos + 4])
        kind = data[pos + 4:pos + 8]
        body = data[pos + 8:pos + 8 + length]
        pos += 12 + length
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"tEXt":
            key, _, value = body.partition(b"\x00")
            text[key.decode("latin-1")] = value.decode("latin-1")
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
    if header is None:
        raise ValueError("PNG without IHDR")
    w, h, depth, ctype, _comp, _filt, interlace = header
    channels = {v: k for k, v in _COLOR_TYPES.items()}.get(ctype)
    if depth != 16 or channels is None or interlace:
        raise ValueError(f"not a linear 16-bit PNG of customlit's kind (depth {depth}, colour type {ctype})")
    raw = np.frombuffer(zlib.decompress(b"".join(idat)), np.uint8).reshape(h, 1 + w * channels * 2)
    if np.any(raw[:, 0] != 0):
        raise ValueError("PNG rows use a filter customlit does not write")
    pixels = raw[:, 1:].copy().view(">u2").reshape(h, w, channels).astype(np.uint16)
    return pixels, text
