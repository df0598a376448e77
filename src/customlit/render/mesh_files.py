"""Preview meshes from files: glTF 2.0 (``.gltf``/``.glb``, read with pygltflib) and Wavefront
OBJ (read here: ``v``, ``vt``, ``vn`` and ``f`` with any of its index forms, polygons as fans).

What a file lacks is made as Unity's importer makes it: normals smoothed over the triangles
sharing a position (area-weighted), tangents by MikkTSpace (render/mikktspace.py), which splits a
vertex on a mirrored UV seam; uv1 (the lightmap layout) is uv0 when the file has no second set;
colours are white. glTF nodes place their meshes (matrix or TRS, parents first); coordinates are
taken as stored (glTF and OBJ are right-handed with +Y up, as the preview's world).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from customlit.errors import CustomLitError, SourcePos
from customlit.render.meshes import Mesh, merge
from customlit.render.mikktspace import mikktspace

MESH_FILE_TYPES = (".gltf", ".glb", ".obj")


def load_mesh_file(path: str | Path) -> Mesh:
    """The mesh a ``.gltf``, ``.glb`` or ``.obj`` file holds, as one :class:`Mesh`."""
    p = Path(path)
    ext = p.suffix.lower()
    if ext == ".obj":
        parts = _read_obj(p)
    elif ext in (".gltf", ".glb"):
        parts = _read_gltf(p)
    else:
        raise CustomLitError(f"{p}: not a mesh file this preview reads (use {', '.join(MESH_FILE_TYPES)})")
    if not parts or not any(len(part["indices"]) for part in parts):
        raise CustomLitError(f"{p}: the file holds no triangles")
    return _complete(parts, p.name)


# ---- OBJ ---------------------------------------------------------------------------------------

def _read_obj(path: Path) -> list[dict]:
    v, vt, vn = [], [], []
    corners: dict[tuple[int, int, int], int] = {}
    tris: list[tuple[int, int, int]] = []
    for lineno, raw in enumerate(path.read_text(encoding="utf-8", errors="replace").splitlines(), 1):
        fields = raw.split("#", 1)[0].split()
        if not fields:
            continue
        try:
            if fields[0] == "v":
                v.append([float(x) for x in fields[1:4]])
            elif fields[0] == "vt":
                vt.append([float(x) for x in (fields[1:3] + ["0"])[:2]])
            elif fields[0] == "vn":
                vn.append([float(x) for x in fields[1:4]])
            elif fields[0] == "f":
                ids = [corners.setdefault(_obj_corner(f, len(v), len(vt), len(vn)), len(corners)) for f in fields[1:]]
                tris.extend((ids[0], ids[i], ids[i + 1]) for i in range(1, len(ids) - 1))
        except (ValueError, IndexError):
            col = len(raw) - len(raw.lstrip()) + 1
            raise CustomLitError(f"cannot read '{raw.strip()}' (v X Y Z, vt U V, vn X Y Z, f V[/T][/N] ...)",
                                 SourcePos(str(path), lineno, col)) from None
    keys = list(corners)
    pos = np.array([v[k[0]] for k in keys], np.float64).reshape(-1, 3)
    part = {"positions": pos, "indices": np.array(tris, np.int64).reshape(-1, 3)}
    if keys and all(k[1] >= 0 for k in keys):
        part["uv0"] = np.array([vt[k[1]] for k in keys], np.float64)
    if keys and all(k[2] >= 0 for k in keys):
        part["normals"] = np.array([vn[k[2]] for k in keys], np.float64)
    part["position_ids"] = np.array([k[0] for k in keys], np.int64)
    return [part]


def _obj_corner(field: str, nv: int, nt: int, nn: int) -> tuple[int, int, int]:
    """(position, uv, normal) indices of ``V``, ``V/T``, ``V//N`` or ``V/T/N``, 0-based, -1 when
    absent; negative OBJ indices count back from the last element read."""
    parts = (field.split("/") + ["", ""])[:3]

    def index(text: str, count: int) -> int:
        if not text:
            return -1
        i = int(text)
        i = i - 1 if i > 0 else count + i
        if not 0 <= i < count:
            raise IndexError(i)
        return i

    pos = index(parts[0], nv)
    if pos < 0:
        raise ValueError(field)
    return pos, index(parts[1], nt), index(parts[2], nn)


# ---- glTF --------------------------------------------------------------------------------------

_COMPONENTS = {5120: np.int8, 5121: np.uint8, 5122: np.int16, 5123: np.uint16, 5125: np.uint32, 5126: np.float32}
_WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}
_NORMALIZED_MAX = {np.uint8: 255.0, np.uint16: 65535.0, np.int8: 127.0, np.int16: 32767.0}


def _read_gltf(path: Path) -> list[dict]:
    try:
        import pygltflib  # optional, only mesh files need it
    except ImportError:
        raise CustomLitError(f"{path}: reading glTF needs the pygltflib package",
                             hint="pip install 'customlit[meshes]' (or pygltflib)") from None
    try:
        gltf = pygltflib.GLTF2().load(str(path))
        gltf.convert_buffers(pygltflib.BufferFormat.BINARYBLOB)
        blob = gltf.binary_blob() or b""
    except Exception as exc:  # pygltflib raises what json/struct/OS raise on a bad file
        raise CustomLitError(f"{path}: not a readable glTF 2.0 file ({exc})") from None
    parts = []
    for mesh_index, matrix in _mesh_instances(gltf):
        for prim in gltf.meshes[mesh_index].primitives:
            if prim.mode not in (None, 4):
                raise CustomLitError(f"{path}: mesh {mesh_index} has a primitive of mode {prim.mode}; "
                                     "only triangles (mode 4) are drawn")
            attrs = prim.attributes
            pos = _accessor(gltf, blob, attrs.POSITION)
            part = {"positions": pos}
            for name, field in (("normals", "NORMAL"), ("tangents", "TANGENT"), ("uv0", "TEXCOORD_0"),
                                ("uv1", "TEXCOORD_1"), ("colors", "COLOR_0")):
                index = getattr(attrs, field, None)
                if index is not None:
                    part[name] = _accessor(gltf, blob, index)
            part["indices"] = (_accessor(gltf, blob, prim.indices).astype(np.int64).reshape(-1, 3)
                               if prim.indices is not None else np.arange(len(pos)).reshape(-1, 3))
            parts.append(_placed(part, matrix))
    return parts


def _accessor(gltf, blob: bytes, index: int) -> np.ndarray:
    acc = gltf.accessors[index]
    dtype = np.dtype(_COMPONENTS[acc.componentType])
    width = _WIDTH[acc.type]
    view = gltf.bufferViews[acc.bufferView]
    start = (view.byteOffset or 0) + (acc.byteOffset or 0)
    stride = view.byteStride or dtype.itemsize * width
    rows = np.frombuffer(blob, np.uint8, count=stride * (acc.count - 1) + dtype.itemsize * width, offset=start)
    rows = np.lib.stride_tricks.as_strided(rows, (acc.count, dtype.itemsize * width), (stride, 1))
    out = np.ascontiguousarray(rows).view(dtype).reshape(acc.count, width)
    if acc.normalized and dtype.type in _NORMALIZED_MAX:
        return np.maximum(out.astype(np.float64) / _NORMALIZED_MAX[dtype.type], -1.0)
    return out.astype(np.float64) if width > 1 else out.reshape(-1)


def _mesh_instances(gltf) -> list[tuple[int, np.ndarray]]:
    """(mesh, world matrix) of every node of the default scene that holds a mesh; with no scene,
    each mesh once, unplaced."""
    scene = gltf.scenes[gltf.scene or 0] if gltf.scenes else None
    if scene is None:
        return [(i, np.eye(4)) for i in range(len(gltf.meshes))]
    out: list[tuple[int, np.ndarray]] = []
    stack = [(node, np.eye(4)) for node in reversed(scene.nodes or [])]
    while stack:
        index, parent = stack.pop()
        node = gltf.nodes[index]
        world = parent @ _node_matrix(node)
        if node.mesh is not None:
            out.append((node.mesh, world))
        stack.extend((child, world) for child in reversed(node.children or []))
    return out


def _node_matrix(node) -> np.ndarray:
    if node.matrix:
        return np.array(node.matrix, np.float64).reshape(4, 4).T  # glTF lists columns
    x, y, z, w = node.rotation or (0.0, 0.0, 0.0, 1.0)
    rot = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                    [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                    [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    m = np.eye(4)
    m[:3, :3] = rot * np.array(node.scale or (1.0, 1.0, 1.0))[None, :]
    m[:3, 3] = node.translation or (0.0, 0.0, 0.0)
    return m


def _placed(part: dict, matrix: np.ndarray) -> dict:
    if np.allclose(matrix, np.eye(4)):
        return part
    lin = matrix[:3, :3]
    part["positions"] = part["positions"] @ lin.T + matrix[:3, 3]
    normal_matrix = np.linalg.inv(lin).T
    if "normals" in part:
        part["normals"] = part["normals"] @ normal_matrix.T
    if "tangents" in part:
        tan = part["tangents"]
        flip = np.sign(np.linalg.det(lin))
        part["tangents"] = np.concatenate([tan[:, :3] @ lin.T, tan[:, 3:4] * flip], axis=1)
    if np.linalg.det(lin) < 0:  # a mirroring transform turns the winding around
        part["indices"] = part["indices"][:, ::-1]
    return part


# ---- what the file leaves out ------------------------------------------------------------------

def _smooth_normals(pos: np.ndarray, tris: np.ndarray, position_ids: np.ndarray) -> np.ndarray:
    """Area-weighted face normals summed over the corners that share a position."""
    face = np.cross(pos[tris[:, 1]] - pos[tris[:, 0]], pos[tris[:, 2]] - pos[tris[:, 0]])
    acc = np.zeros((position_ids.max() + 1, 3))
    for k in range(3):
        np.add.at(acc, position_ids[tris[:, k]], face)
    out = acc[position_ids]
    length = np.linalg.norm(out, axis=1, keepdims=True)
    return np.where(length > 0, out / np.where(length > 0, length, 1.0), np.array([[0.0, 1.0, 0.0]]))


def _welded_ids(pos: np.ndarray) -> np.ndarray:
    _uniq, inverse = np.unique(np.round(pos, 9), axis=0, return_inverse=True)
    return inverse.reshape(-1)


def _complete(parts: list[dict], name: str) -> Mesh:
    meshes = []
    for part in parts:
        pos, tris = part["positions"], part["indices"]
        n = len(pos)
        if "normals" not in part:
            part["normals"] = _smooth_normals(pos, tris, part.get("position_ids", _welded_ids(pos)))
        uv0 = part.get("uv0", np.zeros((n, 2)))
        normals = part["normals"] / np.maximum(np.linalg.norm(part["normals"], axis=1, keepdims=True), 1e-30)
        if "tangents" in part:
            tangents, source, tris = part["tangents"], np.arange(n), tris
        else:
            tangents, source, tris = mikktspace(pos, normals, uv0, tris)
        colors = part.get("colors", np.ones((n, 4)))
        if colors.shape[1] == 3:
            colors = np.concatenate([colors, np.ones((n, 1))], axis=1)
        uv1 = part.get("uv1", uv0)
        meshes.append(Mesh(pos[source], normals[source], tangents, uv0[source], uv1[source], colors[source], tris,
                           name))
    if len(meshes) == 1:
        return meshes[0]
    merged = merge(*meshes)
    merged.name = name
    return merged
