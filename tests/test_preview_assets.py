"""Issue 23 item 8: preview assets. glTF 2.0 and OBJ meshes (tangents by MikkTSpace where the
file has none), Radiance .hdr and OpenEXR .exr environments; each rendered deterministically.
The assets are written by the tests themselves (a .glb of the project's own sphere, an .exr sky)."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import ROOT
from customlit.errors import CustomLitError
from customlit.render.hdr_images import read_hdr, read_hdr_image, write_hdr
from customlit.render.mesh_files import load_mesh_file
from customlit.render.meshes import sphere
from customlit.render.mikktspace import mikktspace

LIT = str(ROOT / "graphs" / "lit.yaml")
SIZE = (32, 32)


# ---- Radiance .hdr and OpenEXR ------------------------------------------------------------------

def test_rgbe_known_pixels_flat_and_run_length(tmp_path):
    """Pixels built byte by byte: (128, 64, 32, e=129) is (1, 0.5, 0.25); e = 0 is black; a
    run byte above 128 repeats the next byte."""
    flat = b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 2\n" + bytes([128, 64, 32, 129, 9, 9, 9, 0])
    (tmp_path / "flat.hdr").write_bytes(flat)
    np.testing.assert_array_equal(read_hdr(tmp_path / "flat.hdr"), [[[1.0, 0.5, 0.25], [0, 0, 0]]])
    w = 8
    runs = b"".join(bytes([128 + w, v]) for v in (200, 100, 50, 130))  # each channel one run of 8
    rle = b"#?RADIANCE\n\n-Y 1 +X 8\n" + bytes([2, 2, 0, w]) + runs
    (tmp_path / "rle.hdr").write_bytes(rle)
    want = np.array([200, 100, 50]) * 2.0 ** (130 - 136)
    np.testing.assert_array_equal(read_hdr(tmp_path / "rle.hdr"), np.tile(want, (1, w, 1)))


def test_hdr_round_trip_keeps_rgbe_precision(tmp_path):
    img = np.random.default_rng(8).uniform(0.0, 50.0, (5, 37, 3)).astype(np.float32)
    write_hdr(tmp_path / "x.hdr", img)
    back = read_hdr(tmp_path / "x.hdr")
    assert back.shape == img.shape
    assert np.all(np.abs(back - img) <= img.max(axis=-1, keepdims=True) / 128.0)


def test_truncated_hdr_is_an_error(tmp_path):
    write_hdr(tmp_path / "x.hdr", np.ones((4, 16, 3)))
    data = (tmp_path / "x.hdr").read_bytes()
    (tmp_path / "cut.hdr").write_bytes(data[:-20])
    with pytest.raises(CustomLitError, match="ends before"):
        read_hdr(tmp_path / "cut.hdr")


def _sky(h: int = 16, w: int = 32) -> np.ndarray:
    """A blue-to-brown lat-long gradient with a bright sun texel block (linear HDR)."""
    v = (np.arange(h) + 0.5)[:, None] / h
    img = np.zeros((h, w, 3), np.float32)
    img[...] = (np.array([0.2, 0.35, 0.8]) * (1 - v) + np.array([0.25, 0.2, 0.15]) * v)[:, None, :]
    img[3:5, 20:22] = (40.0, 36.0, 30.0)
    return img


def _write_exr(path, img) -> None:
    OpenEXR = pytest.importorskip("OpenEXR", reason="the [test] extra installs OpenEXR")  # noqa: N806

    header = {"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage}
    OpenEXR.File(header, {"RGB": np.ascontiguousarray(img, np.float32)}).write(str(path))


def _scene(tmp_path, env_file: str, mesh: str = "{type: sphere, radius: 1.0, segments: 48, rings: 24}") -> str:
    text = (ROOT / "scenes" / "sphere.yaml").read_text()
    head, _, _rest = text.partition("environment:")
    tail = text.split("tonemap:", 1)[1]
    body = head.replace("mesh: {type: sphere, radius: 1.0, segments: 96, rings: 48}", f"mesh: {mesh}")
    out = tmp_path / f"scene_{env_file.replace('.', '_')}_{abs(hash(mesh)) % 10**6}.yaml"
    out.write_text(body + f"environment: {{type: equirect, path: {env_file}}}\ntonemap:" + tail)
    return str(out)


def _render(scene: str) -> np.ndarray:
    from customlit.render.preview import render_graph

    return render_graph(LIT, scene, SIZE).hdr


def test_an_exr_environment_renders_deterministically_as_its_pixels_do(tmp_path):
    sky = _sky()
    _write_exr(tmp_path / "sky.exr", sky)
    np.testing.assert_array_equal(read_hdr_image(tmp_path / "sky.exr"), sky)
    np.save(tmp_path / "sky.npy", sky)
    a = _render(_scene(tmp_path, "sky.exr"))
    b = _render(_scene(tmp_path, "sky.exr"))
    np.testing.assert_array_equal(a, b)  # deterministic
    # The same radiance from .npy: the same prefiltered probe and SH, so the same image.
    np.testing.assert_array_equal(a, _render(_scene(tmp_path, "sky.npy")))
    # And the environment matters: a dimmer sky darkens the ambient-lit sphere.
    _write_exr(tmp_path / "dim.exr", sky * 0.25)
    assert _render(_scene(tmp_path, "dim.exr")).mean() < a.mean()


def test_an_hdr_environment_renders(tmp_path):
    write_hdr(tmp_path / "sky.hdr", _sky())
    hdr = _render(_scene(tmp_path, "sky.hdr"))
    assert np.isfinite(hdr).all() and hdr.max() > 0
    np.testing.assert_array_equal(hdr, _render(_scene(tmp_path, "sky.hdr")))


def test_a_bad_environment_file_is_a_positioned_error(tmp_path):
    from customlit.render.scene_yaml import load_scene

    (tmp_path / "bad.exr").write_bytes(b"not an exr")
    scene = _scene(tmp_path, "bad.exr")
    with pytest.raises(CustomLitError) as e:
        load_scene(scene)
    assert e.value.pos is not None and e.value.pos.line > 1 and "not a readable OpenEXR file" in e.value.message


# ---- MikkTSpace ----------------------------------------------------------------------------------

QUAD = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]], np.float64)
UP = np.tile([0.0, 0.0, 1.0], (4, 1))
TRIS = np.array([[0, 1, 2], [0, 2, 3]])


def test_mikktspace_of_a_flat_quad_and_its_mirror():
    t, source, tris = mikktspace(QUAD, UP, QUAD[:, :2], TRIS)
    np.testing.assert_allclose(t, np.tile([1.0, 0.0, 0.0, 1.0], (4, 1)), atol=1e-12)
    mirrored = QUAD[:, :2] * [-1.0, 1.0]
    t, source, tris = mikktspace(QUAD, UP, mirrored, TRIS)
    # u runs along -x: the tangent is -x, and sign * cross(N, T) = +y = dP/dv needs sign -1.
    np.testing.assert_allclose(t, np.tile([-1.0, 0.0, 0.0, -1.0], (4, 1)), atol=1e-12)


def test_mikktspace_welds_equal_vertices():
    """A quad stored as two unshared triangles (a glTF without indices): the corners equal in
    position, normal and UV are one vertex, as the reference welds them."""
    pos = QUAD[TRIS.reshape(-1)]
    t, source, tris = mikktspace(pos, np.tile([0.0, 0.0, 1.0], (6, 1)), pos[:, :2], np.arange(6).reshape(2, 3))
    assert len(source) == 4 and tris.max() == 3
    np.testing.assert_array_equal(pos[source][tris], pos[np.arange(6).reshape(2, 3)])


def test_mikktspace_splits_a_vertex_on_a_mirrored_seam():
    """Two quads sharing the edge x = 1, the second with its u mirrored about the seam: the seam's
    vertices come back once per side, with opposite signs, as MikkTSpace splits them."""
    pos = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0], [2, 0, 0], [2, 1, 0]], np.float64)
    uv = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0, 0], [0, 1]], np.float64)
    tris = np.array([[0, 1, 2], [0, 2, 3], [1, 4, 5], [1, 5, 2]])
    t, source, out = mikktspace(pos, np.tile([0.0, 0.0, 1.0], (6, 1)), uv, tris)
    assert len(source) == 8 and sorted(source.tolist()).count(1) == 2 and sorted(source.tolist()).count(2) == 2
    for v in (1, 2):
        signs = sorted(t[source == v, 3].tolist())
        assert signs == [-1.0, 1.0]
    np.testing.assert_array_equal(source[out], tris)  # the triangles keep their vertices


def test_mikktspace_tangent_is_the_projected_dp_du_not_an_orthogonalised_one():
    """A sheared UV layout: dP/du is not perpendicular to dP/dv; MikkTSpace keeps dP/du (projected
    onto the normal's plane), which a numpy solve of the triangle gives."""
    p = np.array([[0, 0, 0], [2, 0, 0.5], [0.3, 1, 0]], np.float64)
    uv = np.array([[0, 0], [1, 0.2], [0.1, 1]], np.float64)
    n = np.cross(p[1] - p[0], p[2] - p[0])
    n /= np.linalg.norm(n)
    dpdu, _dpdv = np.linalg.solve(np.array([uv[1] - uv[0], uv[2] - uv[0]]), np.array([p[1] - p[0], p[2] - p[0]]))
    want = dpdu / np.linalg.norm(dpdu)
    t, _s, _o = mikktspace(p, np.tile(n, (3, 1)), uv, np.array([[0, 1, 2]]))
    np.testing.assert_allclose(t[:, :3], np.tile(want, (3, 1)), atol=1e-12)
    assert (t[:, 3] == 1.0).all()


def test_mikktspace_matches_the_spheres_analytic_tangents():
    s = sphere(1.0, 32, 16)
    t, source, _ = mikktspace(s.positions, s.normals, s.uv0, s.indices)
    cos = np.sum(t[:, :3] * s.tangents[source, :3], axis=1)
    assert np.median(cos) > 1 - 1e-6 and cos.min() > 0.99  # the seam and pole rows average neighbours
    np.testing.assert_array_equal(t[:, 3], s.tangents[source, 3])


# ---- glTF and OBJ --------------------------------------------------------------------------------

def write_glb(path, mesh, with_tangents: bool = False) -> None:
    """The mesh as a one-node binary glTF (float32 attributes, uint32 indices)."""
    G = pytest.importorskip("pygltflib", reason="the [test] extra installs pygltflib")  # noqa: N806

    arrays = [("POSITION", mesh.positions, "VEC3"), ("NORMAL", mesh.normals, "VEC3"),
              ("TEXCOORD_0", mesh.uv0, "VEC2")] + ([("TANGENT", mesh.tangents, "VEC4")] if with_tangents else [])
    blob, views, accessors, attrs = b"", [], [], {}
    for name, arr, kind in arrays:
        data = np.ascontiguousarray(arr, np.float32).tobytes()
        views.append(G.BufferView(buffer=0, byteOffset=len(blob), byteLength=len(data), target=G.ARRAY_BUFFER))
        acc = G.Accessor(bufferView=len(views) - 1, componentType=G.FLOAT, count=len(arr), type=kind)
        if name == "POSITION":
            acc.min, acc.max = arr.min(axis=0).tolist(), arr.max(axis=0).tolist()
        accessors.append(acc)
        attrs[name] = len(accessors) - 1
        blob += data
    idx = np.ascontiguousarray(mesh.indices, np.uint32).tobytes()
    views.append(G.BufferView(buffer=0, byteOffset=len(blob), byteLength=len(idx), target=G.ELEMENT_ARRAY_BUFFER))
    accessors.append(G.Accessor(bufferView=len(views) - 1, componentType=G.UNSIGNED_INT,
                                count=mesh.indices.size, type="SCALAR"))
    blob += idx
    prim = G.Primitive(attributes=G.Attributes(**attrs), indices=len(accessors) - 1)
    gltf = G.GLTF2(scene=0, scenes=[G.Scene(nodes=[0])], nodes=[G.Node(mesh=0)], meshes=[G.Mesh(primitives=[prim])],
                   buffers=[G.Buffer(byteLength=len(blob))], bufferViews=views, accessors=accessors)
    gltf.set_binary_blob(blob)
    gltf.save_binary(str(path))


def test_a_gltf_mesh_without_tangents_gets_mikktspace_ones(tmp_path):
    s = sphere(1.0, 48, 24)
    write_glb(tmp_path / "ball.glb", s)
    m = load_mesh_file(tmp_path / "ball.glb")
    assert m.triangle_count == s.triangle_count
    # each loaded vertex copies one of the sphere's; its tangent is the analytic one to 1 %
    nearest = np.argmin(((m.positions[:, None, :] - s.positions[None, :, :]) ** 2).sum(-1)
                        + ((m.uv0[:, None, :] - s.uv0[None, :, :]) ** 2).sum(-1), axis=1)
    assert np.sum(m.tangents[:, :3] * s.tangents[nearest, :3], axis=1).min() > 0.99
    write_glb(tmp_path / "tangents.glb", s, with_tangents=True)
    np.testing.assert_allclose(load_mesh_file(tmp_path / "tangents.glb").tangents, s.tangents, atol=1e-7)


def test_a_gltf_mesh_renders_deterministically_like_the_procedural_one(tmp_path):
    s = sphere(1.0, 48, 24)
    write_glb(tmp_path / "ball.glb", s, with_tangents=True)
    np.save(tmp_path / "sky.npy", _sky())
    from_file = _render(_scene(tmp_path, "sky.npy", "{type: file, path: ball.glb}"))
    np.testing.assert_array_equal(from_file, _render(_scene(tmp_path, "sky.npy", "{type: file, path: ball.glb}")))
    procedural = _render(_scene(tmp_path, "sky.npy"))
    # The same vertices, normals, UVs and tangents (uv1 and colours differ: white, uv0).
    assert np.abs(from_file - procedural).mean() < 1e-2 * np.abs(procedural).mean()


OBJ = """# a unit quad in two triangles, one of them with negative indices
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
vt 0 0
vt 1 0
vt 1 1
vt 0 1
vn 0 0 1
f 1/1/1 2/2/1 3/3/1
f -4/-4/-1 -2/-2/-1 -1/-1/-1
"""


def test_an_obj_mesh_reads_every_index_form(tmp_path):
    (tmp_path / "quad.obj").write_text(OBJ)
    m = load_mesh_file(tmp_path / "quad.obj")
    assert m.triangle_count == 2 and m.vertex_count == 4
    np.testing.assert_allclose(m.tangents, np.tile([1.0, 0.0, 0.0, 1.0], (4, 1)), atol=1e-12)
    np.testing.assert_allclose(m.normals, np.tile([0.0, 0.0, 1.0], (4, 1)))
    (tmp_path / "poly.obj").write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n")
    p = load_mesh_file(tmp_path / "poly.obj")  # a polygon as a fan; normals smoothed from the faces
    assert p.triangle_count == 2
    np.testing.assert_allclose(p.normals, np.tile([0.0, 0.0, 1.0], (4, 1)), atol=1e-12)


def test_a_bad_obj_line_is_positioned(tmp_path):
    (tmp_path / "bad.obj").write_text("v 0 0 0\nv 1 0 0\nf 1 2 7\n")
    with pytest.raises(CustomLitError) as e:
        load_mesh_file(tmp_path / "bad.obj")
    assert e.value.format().endswith("bad.obj:3:1: error: cannot read 'f 1 2 7' (v X Y Z, vt U V, vn X Y Z, "
                                     "f V[/T][/N] ...)"), e.value.format()


def test_a_scene_mesh_file_that_is_missing_is_a_positioned_error(tmp_path):
    from customlit.render.scene_yaml import load_scene

    np.save(tmp_path / "sky.npy", _sky())
    scene = _scene(tmp_path, "sky.npy", "{type: file, path: nothing.glb}")
    with pytest.raises(CustomLitError) as e:
        load_scene(scene)
    assert "mesh.path 'nothing.glb' does not exist" in e.value.message
    assert (e.value.pos.line, e.value.pos.col) == (4, 26)


def test_preview_mesh_flag(run_cli, tmp_path):
    (tmp_path / "quad.obj").write_text(OBJ)
    out = tmp_path / "q.png"
    code, stdout, err = run_cli("preview", LIT, "--scene", ROOT / "scenes" / "sphere.yaml", "--out", out,
                                "--size", 24, 24, "--mesh", tmp_path / "quad.obj")
    assert code == 0 and out.stat().st_size > 0, stdout + err
    code, stdout, err = run_cli("preview", LIT, "--scene", ROOT / "scenes" / "sphere.yaml", "--out", out,
                                "--mesh", tmp_path / "none.obj")
    assert code == 2 and "<command line>:1:1: error: --mesh" in err and "no such file" in err
