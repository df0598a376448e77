"""Writing the generated sample textures (the asset generators in tools/).

Every generator and chart goes through ``customlit/files.py``'s atomic writer, so an interrupted
run never leaves half a PNG in ``textures/`` or ``docs/``, and a new file gets the umask's mode
as ``build``'s output does. 8-bit textures are written without optimisation or timestamps, so
they regenerate byte for byte.
"""

from __future__ import annotations

import io
import os

import numpy as np

#: The repository's textures/ folder, where the sample graphs' generated maps live.
TEXTURES_DIR = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "textures")


def png8_bytes(data: np.ndarray, mode: str) -> bytes:
    """``data`` in [0, 1] (H x W for ``L``, H x W x 3 for ``RGB``) as an 8-bit PNG, rounded."""
    from PIL import Image

    img = np.clip(np.rint(data * 255.0), 0, 255).astype(np.uint8)
    buf = io.BytesIO()
    Image.fromarray(img, mode).save(buf, format="PNG", optimize=False)
    return buf.getvalue()


def write_png8(path: str, data: np.ndarray, mode: str = "RGB") -> str:
    """Write :func:`png8_bytes` atomically (creating the folder) and return the path."""
    from customlit.files import write_file_atomically

    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    write_file_atomically(path, png8_bytes(data, mode))
    return path
