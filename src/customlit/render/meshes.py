"""Procedural meshes for previews, probes and tests.

Every mesh the preview draws is generated here, deterministically, so an image or a probe number
never depends on an asset file and a test can rebuild exactly what a scene renders.

Conventions (all generators)
----------------------------
* **Units**: 1 unit = 1 metre. A world is right-handed with +Y up (OpenGL's); a Unity scene is its
  mirror image in Z.
* **Winding**: triangles are counter-clockwise seen from the side their normals point to (from
  outside, for closed meshes), i.e. OpenGL's default ``front_face = 'ccw'``.
* **UV0** is the surface parameter of the generator (documented per generator); V grows "up" as
  in OpenGL textures (the origin is the bottom-left texel).
* **Tangent** ``xyz`` is the unit direction of increasing U (``dP/du``), made orthogonal to the
  normal; ``w`` is the bitangent sign, with Unity's reconstruction
  ``bitangent = cross(normal, tangent.xyz) * tangent.w`` pointing along increasing V (``dP/dv``).
  A surface whose normal is ``dP/du x dP/dv`` has ``w = +1``; a back face emitted for a
  double-sided card has ``w = -1``.
* **Double-sided** meshes (hair cards, ``cloth(double_sided=True)``) carry each sheet twice, the
  added back faces marked in :attr:`Mesh.doubled`, so one-sided culling shows both sides; a
  ``cull: off`` material draws :meth:`Mesh.for_cull`'s single-sided form instead.
* **UV1** is a non-overlapping lightmap layout inside ``[0, 1]``: every grid surface is one chart
  (its own ``(u, v)`` parameter domain, which is injective), and meshes with several charts (hair
  cards, both faces of a double-sided sheet, :func:`merge`) get one grid cell per chart with a
  padding gutter. Texel density follows the parameterisation, not the area (good enough for the
  procedural lightmaps of the preview).
* **Colors** default to opaque white; :func:`hair_cards`, :func:`head_blob` and :func:`ear_shell`
  store data there (documented per generator).
* Arrays are float32 (indices uint32), C-contiguous, ready for a vertex buffer: see
  :meth:`Mesh.interleaved` and :data:`VERTEX_FORMAT`.
"""

from __future__ import annotations

import inspect
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

#: moderngl buffer format of :meth:`Mesh.interleaved`: position, normal, tangent, uv0, uv1, color.
VERTEX_FORMAT = "3f 3f 4f 2f 2f 4f"
#: Attribute order matching :data:`VERTEX_FORMAT`.
VERTEX_ATTRIBUTES = ("position", "normal", "tangent", "uv0", "uv1", "color")

_UV1_PADDING = 0.02  # fraction of a chart cell kept empty on each side (lightmap bleed gutter)


@dataclass
class Mesh:
    """An indexed triangle mesh with everything a URP vertex stream carries.

    Fields are coerced to float32/uint32 and checked on construction so that a renderer can upload
    them without further checks.
    """

    positions: np.ndarray  # (n, 3) metres
    normals: np.ndarray  # (n, 3) unit
    tangents: np.ndarray  # (n, 4) xyz unit, w = bitangent sign (+1 / -1)
    uv0: np.ndarray  # (n, 2)
    uv1: np.ndarray  # (n, 2) lightmap layout in [0, 1], non-overlapping
    colors: np.ndarray  # (n, 4) vertex colour
    indices: np.ndarray  # (m, 3) uint32, counter-clockwise front faces
    name: str = ""
    # (m,) bool: triangles that are the added back face of a double-sided sheet (see for_cull).
    doubled: np.ndarray | None = None

    def __post_init__(self) -> None:
        self.positions = _f32(self.positions, 3, "positions")
        n = self.positions.shape[0]
        self.normals = _f32(self.normals, 3, "normals", n)
        self.tangents = _f32(self.tangents, 4, "tangents", n)
        self.uv0 = _f32(self.uv0, 2, "uv0", n)
        self.uv1 = _f32(self.uv1, 2, "uv1", n)
        self.colors = _f32(self.colors, 4, "colors", n)
        idx = np.asarray(self.indices)
        if idx.ndim != 2 or idx.shape[1] != 3:
            raise ValueError(f"indices must be (m, 3), got {idx.shape}")
        if idx.size and (idx.min() < 0 or idx.max() >= n):
            raise ValueError(f"indices out of range [0, {n})")
        self.indices = np.ascontiguousarray(idx, dtype=np.uint32)
        m = self.indices.shape[0]
        self.doubled = np.zeros(m, dtype=bool) if self.doubled is None else np.asarray(self.doubled, dtype=bool)
        if self.doubled.shape != (m,):
            raise ValueError(f"doubled must be ({m},), got {self.doubled.shape}")

    @property
    def vertex_count(self) -> int:
        return int(self.positions.shape[0])

    @property
    def triangle_count(self) -> int:
        return int(self.indices.shape[0])

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """Axis-aligned bounds ``(min, max)``, e.g. to fit a directional shadow frustum."""
        return self.positions.min(axis=0), self.positions.max(axis=0)

    def for_cull(self, cull: str) -> Mesh:
        """The triangles a material with ShaderLab ``Cull cull`` is drawn with. A double-sided
        mesh carries each sheet twice (front and reversed back face) so that one-sided culling
        shows both sides; ``Cull Off`` already draws both sides of every triangle, and both
        copies at the same depth would z-fight, so it gets the single-sided form (as in Unity,
        where a two-sided material is used on a one-sided mesh)."""
        if cull != "off" or not self.doubled.any():
            return self
        keep = ~self.doubled
        return Mesh(self.positions, self.normals, self.tangents, self.uv0, self.uv1, self.colors,
                    self.indices[keep], self.name)

    def interleaved(self) -> np.ndarray:
        """``(n, 18)`` float32 vertex data in :data:`VERTEX_FORMAT` order, for one VBO."""
        return np.ascontiguousarray(
            np.concatenate([self.positions, self.normals, self.tangents, self.uv0, self.uv1, self.colors],
                           axis=1),
            dtype=np.float32,
        )


def _f32(a: np.ndarray, width: int, what: str, n: int | None = None) -> np.ndarray:
    arr = np.ascontiguousarray(a, dtype=np.float32)
    if arr.ndim != 2 or arr.shape[1] != width or (n is not None and arr.shape[0] != n):
        want = f"({n if n is not None else 'n'}, {width})"
        raise ValueError(f"{what} must be {want}, got {arr.shape}")
    return arr


# --------------------------------------------------------------------------------------------------
# Shared construction: parametric grid surfaces
# --------------------------------------------------------------------------------------------------

Surface = Callable[[np.ndarray, np.ndarray], np.ndarray]


def _normalize(v: np.ndarray, eps: float = 1e-30) -> np.ndarray:
    length = np.linalg.norm(v, axis=-1, keepdims=True)
    return v / np.maximum(length, eps)


@dataclass
class _Grid:
    """A parametric surface sampled on a regular (u, v) grid, before it becomes a :class:`Mesh`."""

    positions: np.ndarray  # (n, 3) float64
    normals: np.ndarray
    dpdu: np.ndarray
    dpdv: np.ndarray
    uv: np.ndarray  # (n, 2) the grid parameter
    indices: np.ndarray  # (m, 3) degenerate triangles removed


def _grid(fn: Surface, nu: int, nv: int, *, flip: bool = False, pole_clamp: bool = False) -> _Grid:
    """Sample ``fn(u, v) -> (..., 3)`` on ``(nu + 1) x (nv + 1)`` vertices over ``[0, 1]^2``.

    Derivatives are central differences of ``fn`` itself (float64), so the tangent is ``dP/du``
    of the true surface, not of the triangulation. ``pole_clamp`` evaluates derivatives a hair
    inside ``v = 0`` / ``v = 1``, where a sphere-like surface collapses to a point and ``dP/du``
    vanishes: its direction there is the limit from inside. ``flip`` makes the normal
    ``-(dP/du x dP/dv)`` and reverses the winding to match.
    """
    u = np.linspace(0.0, 1.0, nu + 1)
    v = np.linspace(0.0, 1.0, nv + 1)
    uu, vv = np.meshgrid(u, v)  # (nv+1, nu+1): row j = v_j
    uu, vv = uu.ravel(), vv.ravel()
    pos = np.asarray(fn(uu, vv), dtype=np.float64)
    h = 1e-6
    vd = np.clip(vv, 1e-4, 1.0 - 1e-4) if pole_clamp else vv
    dpdu = (np.asarray(fn(uu + h, vd)) - np.asarray(fn(uu - h, vd))) / (2 * h)
    dpdv = (np.asarray(fn(uu, vd + h)) - np.asarray(fn(uu, vd - h))) / (2 * h)
    normals = _normalize(np.cross(dpdu, dpdv))
    if flip:
        normals = -normals

    j, i = np.meshgrid(np.arange(nv), np.arange(nu), indexing="ij")
    a = (j * (nu + 1) + i).ravel()
    b, c, d = a + 1, a + nu + 2, a + nu + 1
    tris = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    if flip:
        tris = tris[:, [0, 2, 1]]
    # Drop zero-area triangles (sphere poles, collapsed rims): they only waste rasteriser time and
    # break per-triangle tangent or curvature estimates.
    p = pos[tris]
    area2 = np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    extent = float(np.ptp(pos, axis=0).max()) or 1.0
    tris = tris[area2 > 1e-12 * extent * extent]
    return _Grid(pos, normals, dpdu, dpdv, np.stack([uu, vv], 1), tris.astype(np.int64))


def _frame(normals: np.ndarray, dpdu: np.ndarray, dpdv: np.ndarray) -> np.ndarray:
    """Tangent ``(n, 4)``: Gram-Schmidt ``dP/du`` against the normal; ``w`` from ``dP/dv``."""
    t = dpdu - normals * np.sum(normals * dpdu, axis=1, keepdims=True)
    bad = np.linalg.norm(t, axis=1) < 1e-12
    if np.any(bad):  # fall back to any direction orthogonal to the normal
        helper = np.where(np.abs(normals[bad, 0:1]) < 0.9, [[1.0, 0.0, 0.0]], [[0.0, 1.0, 0.0]])
        t[bad] = np.cross(normals[bad], np.cross(helper, normals[bad]))
    t = _normalize(t)
    w = np.where(np.sum(np.cross(normals, t) * dpdv, axis=1) < 0.0, -1.0, 1.0)
    return np.concatenate([t, w[:, None]], axis=1)


def _uv_tangents(positions: np.ndarray, normals: np.ndarray, uv: np.ndarray, tris: np.ndarray) -> np.ndarray:
    """Per-vertex tangents from a UV layout that is *not* the grid parameter (MikkTSpace-like).

    Each triangle's ``dP/du`` and ``dP/dv`` are solved from its UV edges and accumulated
    (area-weighted by construction) onto its vertices, then orthogonalised by :func:`_frame`.
    """
    p = positions[tris]
    t = uv[tris]
    e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    d1, d2 = t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]
    det = d1[:, 0] * d2[:, 1] - d2[:, 0] * d1[:, 1]
    sign = np.where(det < 0, -1.0, 1.0)[:, None]
    # Multiply through by |det| instead of dividing: keeps near-degenerate UV triangles harmless.
    su = (e1 * d2[:, 1:2] - e2 * d1[:, 1:2]) * sign
    sv = (e2 * d1[:, 0:1] - e1 * d2[:, 0:1]) * sign
    du = np.zeros_like(positions)
    dv = np.zeros_like(positions)
    for k in range(3):
        np.add.at(du, tris[:, k], su)
        np.add.at(dv, tris[:, k], sv)
    return _frame(normals, du, dv)


def _chart_cells(count: int) -> list[tuple[float, float, float]]:
    """``count`` square cells ``(x0, y0, size)`` tiling ``[0, 1]^2`` row by row."""
    cols = max(1, math.ceil(math.sqrt(count)))
    rows = max(1, math.ceil(count / cols))
    size = 1.0 / max(cols, rows)
    return [((k % cols) * size, (k // cols) * size, size) for k in range(count)]


def _place(uv: np.ndarray, cell: tuple[float, float, float]) -> np.ndarray:
    """Map a chart in ``[0, 1]^2`` into a cell, keeping the padding gutter free."""
    x0, y0, size = cell
    inner = size * (1.0 - 2.0 * _UV1_PADDING)
    pad = size * _UV1_PADDING
    return np.stack([x0 + pad + uv[:, 0] * inner, y0 + pad + uv[:, 1] * inner], axis=1)


def _mesh_from_grid(g: _Grid, *, name: str, uv0: np.ndarray | None = None, colors: np.ndarray | None = None,
                    tangents: np.ndarray | None = None) -> Mesh:
    n = g.positions.shape[0]
    return Mesh(
        positions=g.positions,
        normals=g.normals,
        tangents=_frame(g.normals, g.dpdu, g.dpdv) if tangents is None else tangents,
        uv0=g.uv if uv0 is None else uv0,
        uv1=_place(g.uv, (0.0, 0.0, 1.0)),
        colors=np.ones((n, 4)) if colors is None else colors,
        indices=g.indices,
        name=name,
    )


def _combine(parts: list[Mesh], name: str) -> Mesh:
    """Concatenate meshes and lay their uv1 charts into separate cells (used by :func:`merge`)."""
    cells = _chart_cells(len(parts))
    offset = 0
    idx = []
    for m in parts:
        idx.append(m.indices.astype(np.int64) + offset)
        offset += m.vertex_count
    return Mesh(
        positions=np.concatenate([m.positions for m in parts]),
        normals=np.concatenate([m.normals for m in parts]),
        tangents=np.concatenate([m.tangents for m in parts]),
        uv0=np.concatenate([m.uv0 for m in parts]),
        uv1=np.concatenate([_place(m.uv1.astype(np.float64), c) for m, c in zip(parts, cells, strict=True)]),
        colors=np.concatenate([m.colors for m in parts]),
        indices=np.concatenate(idx) if idx else np.zeros((0, 3)),
        doubled=np.concatenate([m.doubled for m in parts]) if parts else None,
        name=name,
    )


def _back_face(m: Mesh) -> Mesh:
    """The other side of a sheet: same points and UVs, negated normal, reversed winding, w = -w."""
    tan = m.tangents.copy()
    tan[:, 3] = -tan[:, 3]
    return Mesh(m.positions, -m.normals, tan, m.uv0, m.uv1, m.colors, m.indices[:, [0, 2, 1]], m.name,
                np.ones(m.triangle_count, dtype=bool))


# --------------------------------------------------------------------------------------------------
# Curvature
# --------------------------------------------------------------------------------------------------


def estimate_curvature(positions: np.ndarray, normals: np.ndarray, indices: np.ndarray) -> np.ndarray:
    """Per-vertex mean curvature (1/length units, signed: > 0 convex) from the edges around a vertex.

    Each edge ``ij`` gives the normal curvature ``(n_i - n_j).(p_i - p_j) / |p_i - p_j|^2`` along
    its direction (exact, ``1/R``, on a sphere); averaging over a vertex's edges approximates the
    mean curvature. It needs only smooth vertex normals, so it behaves at poles and seams where a
    parametric second-derivative formula would not. Coincident vertices with the same normal
    (a pole's fan of copies, a UV seam) are pooled first, so a pole sees edges in every direction
    rather than the one or two of its own copy; the two faces of a double-sided sheet (opposite
    normals) stay apart.
    """
    p = np.asarray(positions, dtype=np.float64)
    n = np.asarray(normals, dtype=np.float64)
    tri = np.asarray(indices, dtype=np.int64)
    scale = float(np.ptp(p, axis=0).max()) if len(p) else 1.0
    key = np.concatenate([np.round(p / max(scale, 1e-30) * 1e6), np.round(n * 8.0)], axis=1)
    _, weld = np.unique(key, axis=0, return_inverse=True)
    weld = weld.ravel()
    edges = np.concatenate([tri[:, [0, 1]], tri[:, [1, 2]], tri[:, [2, 0]]])
    edges = np.unique(np.sort(edges, axis=1), axis=0)
    i, j = edges[:, 0], edges[:, 1]
    dp = p[i] - p[j]
    d2 = np.sum(dp * dp, axis=1)
    keep = d2 > 1e-24 * scale * scale
    i, j, dp, d2 = i[keep], j[keep], dp[keep], d2[keep]
    kappa = np.sum((n[i] - n[j]) * dp, axis=1) / d2
    groups = int(weld.max()) + 1 if len(weld) else 0
    total = np.zeros(groups)
    count = np.zeros(groups)
    np.add.at(total, weld[i], kappa)
    np.add.at(total, weld[j], kappa)
    np.add.at(count, weld[i], 1.0)
    np.add.at(count, weld[j], 1.0)
    return (total / np.maximum(count, 1.0))[weld]


def curvature_to_color(kappa_per_metre: np.ndarray) -> np.ndarray:
    """The skin curvature map value ``v = clamp(1/r_mm, 0, 1)`` from curvature in 1/m.

    ``1/r`` in mm^-1 is the curvature in 1/m divided by 1000 (docs/skin.md, curvature mapping: ``v = 1`` means
    r = 1 mm, ``v -> 0`` flat). Concave regions have no meaningful radius for the LUT and map to
    their absolute curvature. A 9 cm head gives ~0.011; a 1 cm nose tip ~0.1.
    """
    return np.clip(np.abs(kappa_per_metre) / 1000.0, 0.0, 1.0)


# --------------------------------------------------------------------------------------------------
# Generators
# --------------------------------------------------------------------------------------------------

#: name -> generator, for the scene loader (``mesh: {type: <name>, <param>: <value>}``).
MESHES: dict[str, Callable[..., Mesh]] = {}


@dataclass(frozen=True)
class ParamRange:
    """Allowed values of one generator parameter, for the scene loader's positioned errors."""

    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False

    def contains(self, x: float) -> bool:
        if self.lo is not None and (x <= self.lo if self.lo_open else x < self.lo):
            return False
        return not (self.hi is not None and x > self.hi)

    def describe(self) -> str:
        if self.lo is not None and self.hi is not None:
            return f"{'>' if self.lo_open else '>='} {_fmt(self.lo)} and <= {_fmt(self.hi)}"
        if self.lo is not None:
            return f"{'>' if self.lo_open else '>='} {_fmt(self.lo)}"
        return f"<= {_fmt(self.hi)}" if self.hi is not None else "any value"


def _fmt(x: float) -> str:
    return f"{x:g}"


#: name -> parameter -> range; every parameter of a registered generator has an entry.
MESH_PARAM_RANGES: dict[str, dict[str, ParamRange]] = {}

POSITIVE = ParamRange(0.0, None, lo_open=True)
NON_NEGATIVE = ParamRange(0.0, None)


def _register(name: str, **ranges: ParamRange) -> Callable[[Callable[..., Mesh]], Callable[..., Mesh]]:
    def deco(fn: Callable[..., Mesh]) -> Callable[..., Mesh]:
        params = inspect.signature(fn).parameters
        missing = set(params) - set(ranges)
        if missing:  # pragma: no cover - a developer error caught at import
            raise TypeError(f"{name}: no range for parameter(s) {sorted(missing)}")
        MESHES[name] = fn
        MESH_PARAM_RANGES[name] = dict(ranges)
        return fn

    return deco


def mesh_params(name: str) -> dict[str, tuple[object, ParamRange]]:
    """``param -> (default, range)`` of a registered generator (the loader checks types against the
    default's type: float, int, bool)."""
    params = inspect.signature(MESHES[name]).parameters
    return {k: (p.default, MESH_PARAM_RANGES[name][k]) for k, p in params.items()}


@_register("sphere", radius=POSITIVE, segments=ParamRange(3, 2048), rings=ParamRange(2, 1024))
def sphere(radius: float = 1.0, segments: int = 64, rings: int = 32) -> Mesh:
    """A UV sphere centred at the origin.

    UV0: u = longitude (0..1 around +Y, the seam at +X; increasing u turns from +X toward -Z), v =
    latitude from the south pole (v = 0, -Y) to the north pole (v = 1, +Y). The tangent is
    ``dP/du`` (east), exact at the poles as the limit of the row next to them; normals are exact.
    """

    def fn(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        phi = 2.0 * np.pi * u
        theta = np.pi * (1.0 - v)  # polar angle from +Y
        s = np.sin(theta)
        return radius * np.stack([s * np.cos(phi), np.cos(theta), -s * np.sin(phi)], axis=-1)

    g = _grid(fn, segments, rings, pole_clamp=True)
    g.normals = _normalize(g.positions)
    # Pole vertices: the exact normal is +-Y; positions there are exactly on the axis.
    g.normals[g.uv[:, 1] == 0.0] = (0.0, -1.0, 0.0)
    g.normals[g.uv[:, 1] == 1.0] = (0.0, 1.0, 0.0)
    return _mesh_from_grid(g, name="sphere")


@_register("plane", size=POSITIVE, subdivisions=ParamRange(1, 1024))
def plane(size: float = 10.0, subdivisions: int = 1) -> Mesh:
    """A square ground plane in XZ at y = 0, normal +Y, ``size`` metres on a side.

    UV0: u along +X, v along -Z (seen from above with +X to the right, v grows away from a camera on
    +Z); tangent +X, w = +1.
    """

    def fn(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        return np.stack([(u - 0.5) * size, np.zeros_like(u), (0.5 - v) * size], axis=-1)

    g = _grid(fn, subdivisions, subdivisions)
    return _mesh_from_grid(g, name="plane")


@_register(
    "hair_cards",
    count=ParamRange(1, 256), length=POSITIVE, width=POSITIVE, bend=NON_NEGATIVE, twist=ParamRange(-10, 10),
    spread=NON_NEGATIVE, taper=ParamRange(0, 0.95), segments=ParamRange(1, 512), across=ParamRange(1, 64),
    seed=ParamRange(0, 2**31 - 1), double_sided=ParamRange(),
)
def hair_cards(count: int = 9, length: float = 0.24, width: float = 0.03, bend: float = 0.3,
               twist: float = 0.6, spread: float = 0.05, taper: float = 0.4, segments: int = 16,
               across: int = 2, seed: int = 7, double_sided: bool = True) -> Mesh:
    """A clump of curved, slightly twisted hair cards hanging from roots near the origin.

    Roots lie along X in ``[-spread, spread]`` at y ~ 0; cards fall toward -Y, lean toward +Z and
    curve back toward -Z (``bend`` = tip displacement as a fraction of ``length``); each twists
    about its spine by up to ``twist`` radians root to tip and narrows by ``taper``. Card faces look
    roughly along +-Z.

    UV0: **u runs along the strand, 0 at the root, 1 at the tip**, so the tangent ``dP/du`` points
    root -> tip (the hair model's strand direction); v runs across the card. ``double_sided`` emits
    a back face per card (negated normal, w = -1) so one-sided culling still shows both sides.
    Colors: r = a per-card random value in [0, 1) (strand variation), g = u (root -> tip), b = 0,
    a = 1. Seeded, hence deterministic.
    """
    rng = np.random.default_rng(seed)
    parts: list[Mesh] = []
    xs = np.linspace(-spread, spread, count) if count > 1 else np.zeros(1)
    for k in range(count):
        root = np.array([xs[k] + rng.uniform(-0.15, 0.15) * spread / max(count, 1),
                         rng.uniform(-0.004, 0.004), rng.uniform(-0.006, 0.006)])
        fan = (xs[k] / spread if spread > 0 else 0.0) * 0.18
        d0 = _normalize(np.array([fan + rng.uniform(-0.05, 0.05), -1.0, 0.35 + rng.uniform(-0.1, 0.1)]))
        curl = np.array([0.0, 0.0, -1.0]) * bend * rng.uniform(0.8, 1.2)
        turns = twist * rng.uniform(0.5, 1.0) * (1.0 if rng.uniform() < 0.5 else -1.0)
        phase = rng.uniform(-0.25, 0.25)
        w0 = width * rng.uniform(0.85, 1.15)
        variation = rng.uniform()

        def fn(u: np.ndarray, v: np.ndarray, root=root, d0=d0, curl=curl, turns=turns, phase=phase,
               w0=w0) -> np.ndarray:
            s = u[..., None]
            spine = root + length * (s * d0 + s * s * curl)
            tang = _normalize(d0 + 2.0 * s * curl)
            side = np.array([1.0, 0.0, 0.0]) - tang * tang[..., 0:1]
            side = _normalize(side)
            ang = (turns * u + phase)[..., None]
            side = side * np.cos(ang) + np.cross(tang, side) * np.sin(ang)
            half = 0.5 * w0 * (1.0 - taper * s)
            return spine + (v[..., None] - 0.5) * 2.0 * half * side

        g = _grid(fn, segments, across)
        n = g.positions.shape[0]
        colors = np.stack([np.full(n, variation), g.uv[:, 0], np.zeros(n), np.ones(n)], axis=1)
        front = _mesh_from_grid(g, name="hair_cards", colors=colors)
        parts.append(front)
        if double_sided:
            parts.append(_back_face(front))
    return _combine(parts, "hair_cards")


@_register(
    "cloth",
    width=POSITIVE, height=POSITIVE, folds=ParamRange(0, 64), amplitude=NON_NEGATIVE,
    subdivisions=ParamRange(2, 1024), double_sided=ParamRange(),
)
def cloth(width: float = 1.0, height: float = 1.2, folds: int = 5, amplitude: float = 0.045,
          subdivisions: int = 64, double_sided: bool = False) -> Mesh:
    """A hanging sheet (a curtain) in the XY plane facing +Z, with soft sinusoidal folds.

    Folds run vertically, deepen toward the hem (``amplitude`` is the depth at the bottom, 60 % of
    it at the top), drift slightly sideways with height and carry a small second harmonic so they
    are not perfectly regular. The sheet spans ``x in [-width/2, width/2]``,
    ``y in [-height/2, height/2]``.

    UV0: u along +X, v along +Y (tangent ~ +X, w = +1 on the front). ``double_sided`` adds the back
    face (normal ~ -Z, w = -1).
    """

    def fn(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        amp = amplitude * (0.6 + 0.4 * (1.0 - v))
        ph = 2.0 * np.pi * folds * u + 0.9 * (1.0 - v)
        z = amp * (np.sin(ph) + 0.18 * np.sin(2.0 * ph + 1.3))
        x = (u - 0.5) * width + 0.15 * amp * np.cos(ph)
        y = (v - 0.5) * height - 0.02 * height * np.sin(np.pi * u) * (1.0 - v)
        return np.stack([x, y, z], axis=-1)

    nv = max(2, round(subdivisions * height / width))
    front = _mesh_from_grid(_grid(fn, subdivisions, nv), name="cloth")
    return _combine([front, _back_face(front)], "cloth") if double_sided else front


def _smoothstep(e0: float, e1: float, x: np.ndarray) -> np.ndarray:
    t = np.clip((x - e0) / (e1 - e0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


@_register(
    "ear_shell",
    height=POSITIVE, width=POSITIVE, cup=NON_NEGATIVE, rim_thickness=POSITIVE, lobe_thickness=POSITIVE,
    base_thickness=POSITIVE, segments=ParamRange(8, 1024), rings=ParamRange(4, 512),
)
def ear_shell(height: float = 0.065, width: float = 0.038, cup: float = 0.012, rim_thickness: float = 0.002,
              lobe_thickness: float = 0.005, base_thickness: float = 0.012, segments: int = 96,
              rings: int = 64) -> Mesh:
    """A thin, closed, cupped ear-like shell for transmission (deep scattering) tests.

    The outline is an egg shape ``width`` x ``height`` in XY (narrower at the lobe, -Y), centred on
    the origin, the cup opening toward +Z (the front). The shell is one closed surface (front and
    back joined by a rounded rim, superellipse profile), so a shadow map sees two depths everywhere.
    Full thickness is ``rim_thickness`` (2 mm) along the upper rim, ``lobe_thickness`` (5 mm) at the
    lobe, and grows toward the base (the centre and the -X side, where it would join a head) up to
    ``base_thickness``.

    UV0: a planar projection of the outline, u = x / width + 0.5, v = y / height + 0.5, on both
    sides (tangents from that layout, ~ +X; w = +1 on the front, -1 on the back).
    Colors: r = curvature map value ``clamp(1/r_mm, 0, 1)`` (as :func:`head_blob`), g = full local
    thickness in cm (clamped to [0, 1]), b = 1, a = 1.
    """
    e = 0.5  # superellipse exponent: rho^4 + zeta^4 = 1, a flat face with a rounded rim

    def fields(u: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, ...]:
        alpha = 2.0 * np.pi * u
        # beta: 0 = front pole, pi/2 = rim, pi = back pole, eased with a smoothstep on each side so
        # the profile is sampled about evenly in both rho (across the face) and zeta (around the
        # rim) -- uniform beta would leave the centre and the rim edge with one coarse ring each.
        t = np.where(v <= 0.5, 2.0 * v, 2.0 * v - 1.0)
        ease = 0.5 * np.pi * t * t * (3.0 - 2.0 * t)
        beta = np.where(v <= 0.5, ease, 0.5 * np.pi + ease)
        sb, cb = np.sin(beta), np.cos(beta)
        sb = np.where(np.abs(sb) < 1e-12, 0.0, sb)  # sin(pi) != 0 in floats: keep the poles exact
        rho = np.abs(sb) ** e
        zeta = np.sign(cb) * np.abs(cb) ** e
        # Unit-disc coordinates of the outline. Every shape term below is a smooth function of
        # (xd, yd), not of the angle alone, so the poles stay single points with one thickness and
        # no crease or curvature star where all the alpha values meet.
        xd, yd = rho * np.cos(alpha), rho * np.sin(alpha)
        x = 0.5 * width * xd * (0.85 + 0.15 * yd)  # narrower toward the lobe (-Y)
        y = 0.5 * height * yd
        t_edge = rim_thickness + (lobe_thickness - rim_thickness) * ((1.0 - yd) * 0.5) ** 2
        toward_base = ((1.0 - xd) * 0.5) ** 2  # 1 at the -X (head) side, 1/4 at the centre
        t_base = base_thickness * (0.5 + 0.5 * toward_base)
        thick = t_base + (t_edge - t_base) * rho**3
        z_mid = -cup * (1.0 - rho * rho) + 0.3 * cup * (rho * rho * (1.0 + yd) * 0.5) ** 2
        return x, y, z_mid + 0.5 * thick * zeta, thick

    def fn(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        x, y, z, _ = fields(u, v)
        return np.stack([x, y, z], axis=-1)

    # Increasing alpha turns counter-clockwise seen from +Z and increasing beta moves outward, so
    # dP/du x dP/dv points into the shell on the front: flip for outward normals.
    g = _grid(fn, segments, rings, flip=True, pole_clamp=True)
    # Close the poles exactly: every pole vertex gets the axis normal.
    g.normals[g.uv[:, 1] == 0.0] = (0.0, 0.0, 1.0)
    g.normals[g.uv[:, 1] == 1.0] = (0.0, 0.0, -1.0)
    uv0 = np.stack([g.positions[:, 0] / width + 0.5, g.positions[:, 1] / height + 0.5], axis=1)
    tangents = _uv_tangents(g.positions, g.normals, uv0, g.indices)
    _, _, _, thick = fields(g.uv[:, 0], g.uv[:, 1])
    n = g.positions.shape[0]
    kappa = estimate_curvature(g.positions, g.normals, g.indices)
    thickness_cm = np.clip(thick * 100.0, 0.0, 1.0)
    colors = np.stack([curvature_to_color(kappa), thickness_cm, np.ones(n), np.ones(n)], axis=1)
    return _mesh_from_grid(g, name="ear_shell", uv0=uv0, colors=colors, tangents=tangents)


@_register(
    "head_blob",
    radius=POSITIVE, segments=ParamRange(8, 2048), rings=ParamRange(4, 1024), nose=NON_NEGATIVE,
    ears=NON_NEGATIVE, brow=NON_NEGATIVE, chin=NON_NEGATIVE,
)
def head_blob(radius: float = 0.09, segments: int = 128, rings: int = 96, nose: float = 0.022,
              ears: float = 0.012, brow: float = 0.006, chin: float = 0.01) -> Mesh:
    """A head-like blob: a squashed sphere (``radius`` x 0.82 wide, x 1.12 tall, x 1.0 deep) with
    smooth radial bumps for a nose (+Z), ears (+-X), brow ridges and a chin, so that ``1/r`` ranges
    from ~0.01 mm^-1 on the cranium to several times that on the nose and ears.

    UV0 as :func:`sphere` (u around +Y, v from the chin-side pole -Y to the top +Y); the face looks
    along +Z. Colors: r = the skin curvature map value ``clamp(1/r_mm, 0, 1)`` from
    :func:`estimate_curvature` (absolute mean curvature), g = b = a = 1.
    """
    axes = np.array([0.82, 1.12, 1.0]) * radius
    bumps = [  # (centre direction, angular sigma (rad), height (m))
        ((0.0, -0.12, 1.0), 0.13, nose),
        ((0.0, 0.06, 1.0), 0.11, 0.5 * nose),
        ((1.0, 0.0, -0.05), 0.2, ears),
        ((-1.0, 0.0, -0.05), 0.2, ears),
        ((0.35, 0.28, 1.0), 0.17, brow),
        ((-0.35, 0.28, 1.0), 0.17, brow),
        ((0.0, -0.75, 0.65), 0.2, chin),
    ]
    centres = [(_normalize(np.array(c)), s, h) for c, s, h in bumps]

    def fn(u: np.ndarray, v: np.ndarray) -> np.ndarray:
        phi = 2.0 * np.pi * u
        theta = np.pi * (1.0 - v)
        s = np.sin(theta)
        d = np.stack([s * np.cos(phi), np.cos(theta), -s * np.sin(phi)], axis=-1)
        r = 1.0 / np.sqrt(np.sum((d / axes) ** 2, axis=-1))
        for c, sigma, h in centres:
            r = r + h * np.exp(-(1.0 - d @ c) / (sigma * sigma))
        return d * r[..., None]

    g = _grid(fn, segments, rings, pole_clamp=True)
    for pole in (0.0, 1.0):  # one normal per pole: the mean of the limits from around it
        sel = g.uv[:, 1] == pole
        g.normals[sel] = _normalize(np.mean(g.normals[sel], axis=0, keepdims=True))
    kappa = estimate_curvature(g.positions, g.normals, g.indices)
    n = g.positions.shape[0]
    colors = np.stack([curvature_to_color(kappa), np.ones(n), np.ones(n), np.ones(n)], axis=1)
    return _mesh_from_grid(g, name="head_blob", colors=colors)


# --------------------------------------------------------------------------------------------------
# Combining and transforming
# --------------------------------------------------------------------------------------------------


def merge(*meshes: Mesh) -> Mesh:
    """One mesh from several (one draw call). Indices are offset; each input's uv1 layout is scaled
    into its own grid cell of the atlas so the merged lightmap layout stays non-overlapping."""
    if not meshes:
        raise ValueError("merge() needs at least one mesh")
    if len(meshes) == 1:
        return meshes[0]
    return _combine(list(meshes), "+".join(m.name for m in meshes if m.name))


def transform(mesh: Mesh, matrix: np.ndarray) -> Mesh:
    """``mesh`` under a 4x4 model matrix (column vectors: ``p' = M @ [p, 1]``).

    Normals use the inverse transpose of the upper 3x3 (correct under non-uniform scale), tangents
    the matrix itself (they are surface directions). A mirroring matrix (negative determinant)
    flips the bitangent sign and the winding, so front faces stay counter-clockwise and outward.
    """
    m = np.asarray(matrix, dtype=np.float64)
    if m.shape != (4, 4):
        raise ValueError(f"matrix must be 4x4, got {m.shape}")
    a = m[:3, :3]
    det = float(np.linalg.det(a))
    if abs(det) < 1e-20:
        raise ValueError("matrix is singular")
    p = mesh.positions.astype(np.float64) @ a.T + m[:3, 3]
    wrow = mesh.positions.astype(np.float64) @ m[3, :3] + m[3, 3]
    if not np.allclose(wrow, 1.0):
        p = p / wrow[:, None]
    nrm = _normalize(mesh.normals.astype(np.float64) @ np.linalg.inv(a))  # == (inv(a).T @ n.T).T
    tan = mesh.tangents.astype(np.float64).copy()
    tan[:, :3] = _normalize(tan[:, :3] @ a.T)
    idx = mesh.indices
    if det < 0:
        tan[:, 3] = -tan[:, 3]
        idx = idx[:, [0, 2, 1]]
    return Mesh(p, nrm, tan, mesh.uv0, mesh.uv1, mesh.colors, idx, mesh.name, mesh.doubled)


def trs_matrix(translate: tuple[float, float, float] = (0.0, 0.0, 0.0),
               rotate: tuple[float, float, float] = (0.0, 0.0, 0.0),
               scale: tuple[float, float, float] = (1.0, 1.0, 1.0)) -> np.ndarray:
    """``T @ R @ S`` with Unity's Euler convention: degrees, applied Z, then X, then Y
    (``R = Ry @ Rx @ Rz``), so angles copied from a Unity transform mean the same rotation order."""
    rx, ry, rz = (math.radians(a) for a in rotate)
    cx, sx = math.cos(rx), math.sin(rx)
    cy, sy = math.cos(ry), math.sin(ry)
    cz, sz = math.cos(rz), math.sin(rz)
    mx = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    my = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    mz = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    out = np.eye(4)
    out[:3, :3] = my @ mx @ mz @ np.diag(scale)
    out[:3, 3] = translate
    return out
