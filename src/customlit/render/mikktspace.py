"""Per-vertex tangents the way Unity generates them for an imported mesh without any:
MikkTSpace (Mikkelsen 2008, the mikktspace.c reference that Unity, Blender and glTF adopt).

The parts of the reference that decide the result are kept:

* each triangle's tangent is its ``dP/du`` (solved from its UV edges), projected onto the
  tangent plane of each corner's normal and normalised there, never Gram–Schmidt'ed against
  ``dP/dv``; its bitangent sign is the sign of the triangle's UV area (orientation);
* a corner's contribution is weighted by the corner's angle, measured between the edges
  projected onto that tangent plane;
* vertices equal in position, normal and UV are welded into one, as the reference does first;
* corners are grouped by the vertex they share *and* by orientation, so a vertex on a mirrored
  UV seam is split into one vertex per side, each with its own sign; the group's tangent is the
  normalised weighted sum;
* a triangle whose UVs are degenerate takes its tangent from the group's other triangles, and a
  vertex none of whose triangles has one gets an arbitrary tangent orthogonal to its normal.

Left out: the reference groups by edge connectivity within a shared vertex's fan, which differs
from grouping by vertex only on non-manifold fans. A bitangent is ``sign * cross(N, T)``, as in
URP's ``CreateTangentToWorld``.
"""

from __future__ import annotations

import numpy as np


def _unit(v: np.ndarray) -> np.ndarray:
    n = np.linalg.norm(v, axis=-1, keepdims=True)
    return np.where(n > 1e-20, v / np.where(n > 1e-20, n, 1.0), 0.0)


def _any_orthogonal(n: np.ndarray) -> np.ndarray:
    axis = np.where(np.abs(n[:, 0:1]) < 0.9, np.array([[1.0, 0.0, 0.0]]), np.array([[0.0, 1.0, 0.0]]))
    return _unit(axis - n * np.sum(axis * n, axis=1, keepdims=True))


def mikktspace(positions: np.ndarray, normals: np.ndarray, uv: np.ndarray,
               indices: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(tangents ``(k, 4)``, the input vertex each output vertex copies ``(k,)``, the triangles
    over the output vertices): a vertex shared by triangles of both UV orientations comes back
    twice, once per sign."""
    p = np.asarray(positions, np.float64)
    n = _unit(np.asarray(normals, np.float64))
    t = np.asarray(uv, np.float64)
    tris = np.asarray(indices, np.int64).reshape(-1, 3)
    e1, e2 = p[tris[:, 1]] - p[tris[:, 0]], p[tris[:, 2]] - p[tris[:, 0]]
    d1, d2 = t[tris[:, 1]] - t[tris[:, 0]], t[tris[:, 2]] - t[tris[:, 0]]
    area = d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1]
    preserving = area > 0.0
    # dP/du up to the positive factor 1/|area| (the reference's vOs; normalised per corner below).
    os_ = (e1 * d2[:, 1:2] - e2 * d1[:, 1:2]) * np.where(preserving, 1.0, -1.0)[:, None]
    usable = np.abs(area) > 1e-20
    corners = tris.reshape(-1)
    tri_of = np.repeat(np.arange(len(tris)), 3)
    nc = n[corners]
    proj = _unit(os_[tri_of] - nc * np.sum(os_[tri_of] * nc, axis=1, keepdims=True))
    # The corner's angle between its two edges, both projected onto the corner's tangent plane.
    nxt, prv = tris[:, [1, 2, 0]].reshape(-1), tris[:, [2, 0, 1]].reshape(-1)
    a, b = p[nxt] - p[corners], p[prv] - p[corners]
    a = _unit(a - nc * np.sum(a * nc, axis=1, keepdims=True))
    b = _unit(b - nc * np.sum(b * nc, axis=1, keepdims=True))
    angle = np.arccos(np.clip(np.sum(a * b, axis=1), -1.0, 1.0))
    weight = np.where(usable[tri_of], angle, 0.0)
    # Vertices equal in position, normal and UV are one (the reference welds them first); one
    # output vertex per (welded vertex, orientation) group, in first-use order (deterministic).
    weld = np.unique(np.concatenate([p, n, t], axis=1), axis=0, return_inverse=True)[1].reshape(-1)
    flag = preserving[tri_of].astype(np.int64)
    key = weld[corners] * 2 + flag
    _uniq, first, group = np.unique(key, return_index=True, return_inverse=True)
    order = np.argsort(first, kind="stable")
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    group = rank[group.reshape(-1)]
    acc = np.zeros((len(order), 3))
    np.add.at(acc, group, proj * weight[:, None])
    source = corners[first[order]]
    sign = np.where(flag[first[order]] == 1, 1.0, -1.0)
    tangent = _unit(acc)
    missing = np.linalg.norm(tangent, axis=1) < 0.5
    if missing.any():
        tangent[missing] = _any_orthogonal(n[source[missing]])
    return np.concatenate([tangent, sign[:, None]], axis=1), source, group.reshape(-1, 3)
