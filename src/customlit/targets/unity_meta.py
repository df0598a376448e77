"""Unity ``.meta`` files for what ``build`` writes: GUIDs and importer settings.

Unity keeps an asset's identity in its ``.meta``: a material references its shader and textures
by GUID, not by path. Without metas, Unity invents random GUIDs on import, so deleting and
re-copying a build folder breaks every material. Here a GUID is the md5 of a *namespace* and a
stable name (the Unity shader path for a shader, the path in the build folder for other files):
32 hex digits as Unity's are, the same on every machine and every rebuild.

A GUID must be unique in the whole Unity project, and two build folders write files of the same
names (``LitLighting.hlsl``, ``Textures/``, one shader built in full and for a scene), so the
name alone would collide. The namespace is the folder's identity: ``--guid-namespace``, else
:func:`default_guid_namespace` (the folder's path from ``Assets/`` on, which Unity itself keys
assets by, so it is the same on every machine that checks the project out).

Importer settings follow what the graph does with a texture:

* ``sRGBTexture``: colour textures are sRGB; data (``default: bump`` / ``linearGrey`` or the
  ``Linear`` attribute) is linear, which is also what the preview assumes
  (:func:`texture_is_srgb`);
* ``textureType: 1`` (Normal map) only where the graph samples the texture through Unity's normal
  unpack (``texture_type: normal`` or an ``UnpackNormal``/``UnpackNormalScale`` of its sample):
  Unity then re-encodes it for ``UnpackNormal`` (BC5/DXT5nm), which would destroy a packed map's
  other channels (hair's normal RG + AO B goes through ``CL_UnpackNormalRG``);
* linear filter and repeat wrap, mipmaps on: the texture's own sampler. A sample's `sampler:` is an
  inline sampler state (graph/samplers.py) that Unity applies whatever the importer says, so
  it never reaches the .meta and graphs sharing a file with different states agree on it.

The ShaderImporter lists ``defaultTextures`` for graph properties that ship a file, so a new
material gets the shipped texture, and ``nonModifiableTextures`` for the model's data textures (a
LUT): every material reads the shipped table and none can replace it, as Shader Graph does for
its ``[NonModifiableTextureData]`` properties. :func:`shader_meta` takes both as generic lists of
(property, file) pairs.
"""

from __future__ import annotations

import hashlib
import os
from dataclasses import dataclass
from pathlib import PurePath

from customlit.graph.schema import Property
from customlit.ir.normal_maps import unpacked_textures

# Unity's enum values, as TextureImporter serialises them.
_WRAP = {"repeat": 0, "clamp": 1, "mirror": 2}  # TextureWrapMode
_FILTER = {"point": 0, "linear": 1, "trilinear": 2}  # FilterMode
_TEXTURE_TYPE = {"default": 0, "normal": 1}  # TextureImporterType


def guid(kind: str, name: str, namespace: str) -> str:
    """A stable 32-hex-digit GUID for an asset: md5 of its folder's namespace, kind and name."""
    return hashlib.md5(f"customlit:{namespace}:{kind}:{name}".encode()).hexdigest()


def shader_guid(shader_path: str, namespace: str) -> str:
    return guid("shader", shader_path, namespace)


def file_guid(rel_path: str, namespace: str) -> str:
    """GUID of a non-shader output, by its path in the build folder ('Textures/x.png')."""
    return guid("file", rel_path.replace("\\", "/"), namespace)


def default_guid_namespace(out: str) -> str:
    """The namespace of a build folder without ``--guid-namespace``: inside a Unity project (a
    folder named ``Assets`` above it; the outermost one) its path from ``Assets`` on, which is
    where Unity keys the asset and the same on every checkout; otherwise ``out`` as given,
    normalised ('./x/' and 'x' are one folder), '/'-separated."""
    parts = PurePath(os.path.abspath(out)).parts
    if "Assets" in parts:
        return "/".join(parts[parts.index("Assets"):])
    return PurePath(os.path.normpath(out)).as_posix()


def texture_is_srgb(prop: Property) -> bool:
    """Colour textures are sRGB-encoded; data textures (normal maps, masks) are linear."""
    return prop.default not in ("bump", "linearGrey") and "Linear" not in prop.attributes


def normal_unpacked_textures(cg) -> set[str]:
    """Texture properties some pass samples through Unity's normal unpack (see module doc)."""
    found: set[str] = set()
    for ps in cg.passes.values():
        found |= _unpacked_in_pass(ps)
    return found


def _unpacked_in_pass(ps) -> set[str]:
    return unpacked_textures(ps.ir.values, ps.ir.ports, ps.custom_functions)


@dataclass(frozen=True)
class TextureSettings:
    srgb: bool
    normal_map: bool
    wrap: str = "repeat"
    filter: str = "linear"
    mipmaps: bool = True
    # Block compression is fine for art; a data table (a LUT read at exact coordinates) would be
    # quantised to 5-6 bits per channel by it, so model data textures import uncompressed.
    compressed: bool = True
    shape: int = 1  # TextureImporterShape (graph/texture_kinds.py): 1 2D, 2 Cube, 4 2DArray, 8 3D
    flipbook: tuple[int, int] | None = None  # array and 3D: the image's (columns, rows) of slices


@dataclass(frozen=True)
class ShippedTexture:
    """A texture file the build writes, and the shader property whose default it is."""

    property: str
    path: str  # in the build folder, '/'-separated: 'Textures/hair_normal_ao.png'
    settings: TextureSettings


def texture_settings(cg, prop: Property) -> TextureSettings:
    state = cg.builder.samplers.get(prop.name, {"filter": "linear", "wrap": "repeat"})
    normal = prop.name in normal_unpacked_textures(cg)
    return TextureSettings(srgb=texture_is_srgb(prop) and not normal, normal_map=normal, wrap=state["wrap"],
                           filter=state["filter"], shape=prop.texture_kind.shape, flipbook=prop.flipbook)


def shipped_textures(cg) -> list[ShippedTexture]:
    """Every texture one graph's build writes, with its importer settings: the files graph
    properties name (settings from how the graph samples them) and the model's data textures
    (linear, clamped, no mipmaps: tables read at exact coordinates), in
    ``CompiledGraph.shipped_textures`` order."""
    props = cg.graph.properties
    data = {"Textures/" + d.file: d for _t, d in cg.model_textures()}
    out = []
    for prop, rel in cg.shipped_textures():
        if rel in data:
            d = data[rel]
            settings = TextureSettings(srgb=d.srgb, normal_map=False, wrap=d.wrap, filter=d.filter, mipmaps=d.mipmaps,
                                       compressed=False)
        else:
            settings = texture_settings(cg, props[prop])
        out.append(ShippedTexture(prop, rel, settings))
    return out


def _tail(importer: str) -> list[str]:
    return [f"{importer}:", "  externalObjects: {}", "  userData: ", "  assetBundleName: ",
            "  assetBundleVariant: "]


def shader_meta(shader_path: str, default_textures: list[tuple[str, str]], namespace: str,
                non_modifiable: list[tuple[str, str]] = ()) -> str:
    """ShaderImporter meta. ``default_textures``: (property, file path in the build folder) that a
    new material starts with and may replace; ``non_modifiable``: the same for textures no
    material can replace (a model's data table, declared ``[NonModifiableTextureData]``)."""
    lines = ["fileFormatVersion: 2", f"guid: {shader_guid(shader_path, namespace)}", "ShaderImporter:",
             "  externalObjects: {}"]
    lines += _texture_list("defaultTextures", default_textures, namespace)
    lines += _texture_list("nonModifiableTextures", non_modifiable, namespace)
    lines += ["  userData: ", "  assetBundleName: ", "  assetBundleVariant: "]
    return "\n".join(lines) + "\n"


def _texture_list(key: str, textures: list[tuple[str, str]], namespace: str) -> list[str]:
    """One ShaderImporter texture list: ``- property: {texture reference by GUID}`` lines."""
    if not textures:
        return [f"  {key}: []"]
    return [f"  {key}:"] + [f"  - {prop}: {{fileID: 2800000, guid: {file_guid(rel, namespace)}, type: 3}}"
                            for prop, rel in sorted(textures)]


def include_meta(rel_path: str, namespace: str) -> str:
    return "\n".join(["fileFormatVersion: 2", f"guid: {file_guid(rel_path, namespace)}",
                      *_tail("ShaderIncludeImporter")]) + "\n"


def script_meta(rel_path: str, namespace: str) -> str:
    """MonoImporter meta of a generated C# script (the stripping script, targets/stripping.py)."""
    return "\n".join(["fileFormatVersion: 2", f"guid: {file_guid(rel_path, namespace)}", "MonoImporter:",
                      "  externalObjects: {}", "  serializedVersion: 2", "  defaultReferences: []",
                      "  executionOrder: 0", "  icon: {instanceID: 0}", "  userData: ", "  assetBundleName: ",
                      "  assetBundleVariant: "]) + "\n"


def text_meta(rel_path: str, namespace: str) -> str:
    """TextScriptImporter meta of a generated text file (a variant list)."""
    return "\n".join(["fileFormatVersion: 2", f"guid: {file_guid(rel_path, namespace)}",
                      *_tail("TextScriptImporter")]) + "\n"


def folder_meta(rel_path: str, namespace: str) -> str:
    return "\n".join(["fileFormatVersion: 2", f"guid: {file_guid(rel_path + '/', namespace)}", "folderAsset: yes",
                      *_tail("DefaultImporter")]) + "\n"


def texture_meta(rel_path: str, s: TextureSettings, namespace: str) -> str:
    """TextureImporter meta with the settings that matter; Unity fills the rest with defaults."""
    wrap, flt = _WRAP[s.wrap], _FILTER[s.filter]
    lines = [
        "fileFormatVersion: 2",
        f"guid: {file_guid(rel_path, namespace)}",
        "TextureImporter:",
        "  internalIDToNameTable: []",
        "  externalObjects: {}",
        "  serializedVersion: 12",
        "  mipmaps:",
        "    mipMapMode: 0",
        f"    enableMipMap: {int(s.mipmaps)}",
        f"    sRGBTexture: {int(s.srgb)}",
        "    linearTexture: 0",
        "    fadeOut: 0",
        "    borderMipMap: 0",
        "    mipMapsPreserveCoverage: 0",
        "    alphaTestReferenceValue: 0.5",
        "    mipMapFadeDistanceStart: 1",
        "    mipMapFadeDistanceEnd: 3",
        "  bumpmap:",
        "    convertToNormalMap: 0",
        "    externalNormalMap: 0",
        "    heightScale: 0.25",
        "    normalMapFilter: 0",
        "    flipGreenChannel: 0",
        "  isReadable: 0",
        "  streamingMipmaps: 0",
        "  streamingMipmapsPriority: 0",
        "  grayScaleToAlpha: 0",
        "  generateCubemap: 6",
        "  cubemapConvolution: 0",
        "  seamlessCubemap: 0",
        "  textureFormat: 1",
        "  maxTextureSize: 2048",
        "  textureSettings:",
        "    serializedVersion: 2",
        f"    filterMode: {flt}",
        "    aniso: 1",
        "    mipBias: 0",
        f"    wrapU: {wrap}",
        f"    wrapV: {wrap}",
        f"    wrapW: {wrap}",
        "  nPOTScale: 1",
        "  lightmap: 0",
        "  compressionQuality: 50",
        "  spriteMode: 0",
        "  alphaUsage: 1",
        "  alphaIsTransparency: 0",
        f"  textureType: {_TEXTURE_TYPE['normal' if s.normal_map else 'default']}",
        f"  textureShape: {s.shape}",
        *_flipbook_lines(s),
        "  singleChannelComponent: 0",
        "  maxTextureSizeSet: 0",
        "  compressionQualitySet: 0",
        "  textureFormatSet: 0",
        "  ignorePngGamma: 0",
        "  applyGammaDecoding: 0",
        "  platformSettings:",
        "  - serializedVersion: 3",
        "    buildTarget: DefaultTexturePlatform",
        "    maxTextureSize: 2048",
        "    resizeAlgorithm: 0",
        "    textureFormat: -1",
        f"    textureCompression: {int(s.compressed)}",
        "    compressionQuality: 50",
        "    crunchedCompression: 0",
        "    allowsAlphaSplitting: 0",
        "    overridden: 0",
        "  spriteSheet:",
        "    serializedVersion: 2",
        "    sprites: []",
        "    outline: []",
        "    physicsShape: []",
        "  spritePackingTag: ",
        "  pSDRemoveMatte: 0",
        "  userData: ",
        "  assetBundleName: ",
        "  assetBundleVariant: ",
    ]
    return "\n".join(lines) + "\n"


def _flipbook_lines(s: TextureSettings) -> list[str]:
    """An array or volume texture's grid: Unity cuts the image into ``columns x rows`` slices,
    left to right, then top to bottom (only written for those shapes, so a 2D .meta is unchanged)."""
    if s.flipbook is None:
        return []
    cols, rows = s.flipbook
    return [f"  flipbookRows: {rows}", f"  flipbookColumns: {cols}"]


def meta_files(cg, shader_name: str, include_name: str, shipped: list[ShippedTexture],
               namespace: str) -> dict[str, str]:
    """The ``.meta`` of each file one graph's build writes. ``shipped``: the texture files it
    ships (graph ``file:`` textures; model data textures join the same list), which are also
    the shader's default textures. ``namespace``: the build folder's (see the module doc)."""
    tables = {t.name for t, _data in cg.model_textures()}
    defaults = [(t.property, t.path) for t in shipped if t.property not in tables]
    fixed = [(t.property, t.path) for t in shipped if t.property in tables]
    out = {shader_name + ".meta": shader_meta(cg.graph.shader, defaults, namespace, fixed),
           include_name + ".meta": include_meta(include_name, namespace)}
    folders = set()
    for t in shipped:
        out[t.path + ".meta"] = texture_meta(t.path, t.settings, namespace)
        parts = t.path.split("/")[:-1]
        for i in range(1, len(parts) + 1):
            folders.add("/".join(parts[:i]))
    for folder in sorted(folders):
        out[folder + ".meta"] = folder_meta(folder, namespace)
    return out
