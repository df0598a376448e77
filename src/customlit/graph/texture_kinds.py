"""The texture property types and what each one is in every place a texture reaches.

A ``texture2d``, ``texturecube``, ``texture2darray`` or ``texture3d`` property is one texture
declared the same way in each output, only under another name: the HLSL resource type and URP's
declaration macro, the ShaderLab property type, the GLSL sampler the preview binds, and Unity's
``TextureImporter.textureShape``. One table holds them, so a reader never spells a kind's names
by hand. Array and volume textures come from one image cut into a grid of equal cells
(``flipbook: [columns, rows]``), as Unity's importer makes them from a flipbook layout: cells left
to right, then top to bottom, are the slices. A cube comes from a horizontal strip of six square
faces in Unity's order +X, -X, +Y, -Y, +Z, -Z (one of the layouts the importer's automatic
cubemap detection accepts).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class TextureKind:
    type: str  # the graph's property type
    resource: str  # the HLSL resource type (lang/types.py RESOURCES)
    macro: str  # URP's declaration macro
    shaderlab: str  # the ShaderLab property type
    glsl: str  # the GLSL sampler type
    shape: int  # Unity's TextureImporterShape: 1 2D, 2 Cube, 4 2DArray, 8 3D
    sample_node: str  # the node that samples it


TEXTURE_KINDS: dict[str, TextureKind] = {k.type: k for k in (
    TextureKind("texture2d", "Texture2D", "TEXTURE2D", "2D", "sampler2D", 1, "SampleTexture2D"),
    TextureKind("texturecube", "TextureCube", "TEXTURECUBE", "Cube", "samplerCube", 2, "SampleTextureCube"),
    TextureKind("texture2darray", "Texture2DArray", "TEXTURE2D_ARRAY", "2DArray", "sampler2DArray", 4,
                "SampleTexture2DArray"),
    TextureKind("texture3d", "Texture3D", "TEXTURE3D", "3D", "sampler3D", 8, "SampleTexture3D"),
)}

#: The kinds whose image is a grid of slices (``flipbook:``).
FLIPBOOK_KINDS = ("texture2darray", "texture3d")
#: Faces of a cube strip, in Unity's (and GL's) order.
CUBE_FACES = 6


def texture_kind(type_name: str) -> TextureKind | None:
    return TEXTURE_KINDS.get(type_name)
