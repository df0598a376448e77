"""The preview's cube, array and volume textures (``graph/texture_kinds.py``), made from the
graph's file as Unity's importer cuts it, or from Unity's default colour.

* a cube from a horizontal strip of six square faces, +X, -X, +Y, -Y, +Z, -Z: GL's cube faces
  are in that order and, unlike its 2D textures, address their rows from the top as D3D's do, so
  each face goes up as the image has it;
* an array or volume from a ``columns x rows`` grid of slices, left to right then top to bottom,
  each slice flipped to GL's bottom-first rows as a 2D texture is (v = 0 at the bottom).

Colour files are decoded from sRGB, as the importer does for a colour texture
(``targets/unity_meta.py`` ``texture_is_srgb``). Textures from files get mipmaps (the importer's
default); the filter and wrap follow the texture's own sampler as ``Renderer.texture_for`` sets a
2D texture's (a cube has no wrap: it is seamless in URP and in GL's core profile).
"""

from __future__ import annotations

import os

import numpy as np

from customlit.errors import CustomLitError
from customlit.graph.schema import Property
from customlit.graph.texture_kinds import CUBE_FACES
from customlit.render.tonemap import srgb_to_linear
from customlit.targets.unity_meta import texture_is_srgb


def _image(path: str, prop: Property) -> np.ndarray:
    """The file's RGBA as linear floats, row 0 the image's top."""
    from PIL import Image  # lazy: Pillow loads only when a graph names a file

    if not os.path.isfile(path):
        raise CustomLitError(f"texture file '{path}' does not exist", prop.pos)
    with Image.open(path) as im:
        img = np.asarray(im.convert("RGBA"), dtype=np.float32) / 255.0
    if texture_is_srgb(prop):
        img[..., :3] = srgb_to_linear(img[..., :3])
    return img


def slices(img: np.ndarray, prop: Property) -> np.ndarray:
    """(n, h, w, 4): the faces of a cube strip, or an array's or volume's grid cells in slice order
    (flipped to GL rows, bottom first)."""
    h, w = img.shape[:2]
    cols, rows = prop.flipbook or (1, 1)
    if (prop.type == "texturecube" and w != CUBE_FACES * h) or w % cols or h % rows:
        # The graph's own file is checked when it is loaded; this is an image --set gives.
        want = "a strip of 6 square faces" if prop.type == "texturecube" else f"a {cols} x {rows} grid of slices"
        raise CustomLitError(f"the image for {prop.type} property '{prop.name}' is {w} x {h}, not {want}", prop.pos)
    if prop.type == "texturecube":
        return np.stack([img[:, i * h:(i + 1) * h] for i in range(CUBE_FACES)])
    ch, cw = img.shape[0] // rows, img.shape[1] // cols
    cells = [img[r * ch:(r + 1) * ch, c * cw:(c + 1) * cw][::-1] for r in range(rows) for c in range(cols)]
    return np.stack(cells)


def kind_texture(ctx, prop: Property, path: str | None, color: tuple[float, ...], state: dict) -> object:
    """The moderngl texture of a cube, array or volume property: ``path``'s image, else a 1-texel
    texture of ``color``; filtered and wrapped per ``state`` ({"filter", "wrap"})."""
    if path is not None:
        data = slices(_image(path, prop), prop)
    else:
        n = CUBE_FACES if prop.type == "texturecube" else 1
        data = np.broadcast_to(np.asarray(color, dtype=np.float32), (n, 1, 1, 4))
    n, h, w = data.shape[:3]
    raw = np.ascontiguousarray(data, dtype=np.float32).tobytes()
    if prop.type == "texturecube":
        tex = ctx.texture_cube((w, h), 4, raw, dtype="f4")
    elif prop.type == "texture2darray":
        tex = ctx.texture_array((w, h, n), 4, raw, dtype="f4")
    else:
        tex = ctx.texture3d((w, h, n), 4, raw, dtype="f4")
    mag = ctx.NEAREST if state["filter"] == "point" else ctx.LINEAR
    minify = mag
    if path is not None:
        tex.build_mipmaps()
        minify = {"point": ctx.NEAREST_MIPMAP_NEAREST, "linear": ctx.LINEAR_MIPMAP_NEAREST,
                  "trilinear": ctx.LINEAR_MIPMAP_LINEAR}[state["filter"]]
    tex.filter = (minify, mag)
    if prop.type != "texturecube":
        repeat = state["wrap"] != "clamp"
        tex.repeat_x = tex.repeat_y = repeat
        if prop.type == "texture3d":
            tex.repeat_z = repeat
    return tex
