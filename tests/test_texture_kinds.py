"""Cube, array and volume textures and gradients (issue 23 item 1): SampleTextureCube,
SampleTexture2DArray, SampleTexture3D and SampleGradient drawn by the preview in both languages
(the GLSL emitter's code and the shipped HLSL) against numpy references of what D3D and GL
compute, the URP declarations and the importer's .meta, pairwise variants against the URP stub
for every profile, and positioned errors for what cannot be meant."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from conftest import ROOT
from customlit.compile.pipeline import compile_graph
from customlit.graph.loader import load_graph
from customlit.render.preview import Renderer
from customlit.render.scene_yaml import load_scene
from customlit.targets.urp import urp_output

FACE = 4  # texels per cube face side
CELL = 4  # texels per array/volume slice side
GRID = (2, 2)  # columns, rows of slices: 4 slices
HEAD = """\
customlit: 1
shader: CustomLit/Kinds
lighting: {model: unlit}
properties:
  _Cube: {type: texturecube, file: cube.png, attributes: [Linear]}
  _Arr: {type: texture2darray, file: arr.png, flipbook: [2, 2], attributes: [Linear]}
  _Vol: {type: texture3d, file: vol.png, flipbook: [2, 2], attributes: [Linear]}
  _Blend: {type: gradient, colors: [[1, 0, 0, 0.1], [0, 1, 0, 0.5], [0.2, 0.4, 1, 0.9]], alphas: [[1, 0], [0.25, 1]]}
  _Fixed: {type: gradient, mode: fixed, colors: [[1, 0, 0, 0], [0, 1, 0, 0.6], [0, 0, 1, 0.8]]}
"""


def _images(tmp_path) -> dict[str, np.ndarray]:
    """Deterministic test textures (8-bit, linear): the image rows as the file has them."""
    rng = np.random.default_rng(23)
    out = {"cube": rng.integers(0, 256, size=(FACE, 6 * FACE, 4), dtype=np.uint8),
           "arr": rng.integers(0, 256, size=(GRID[1] * CELL, GRID[0] * CELL, 4), dtype=np.uint8),
           "vol": rng.integers(0, 256, size=(GRID[1] * CELL, GRID[0] * CELL, 4), dtype=np.uint8)}
    for name, rgba in out.items():
        rgba[..., 3] = 255
        Image.fromarray(rgba, "RGBA").save(tmp_path / f"{name}.png")
    return {k: v.astype(np.float64) / 255.0 for k, v in out.items()}


def _slices(img: np.ndarray) -> np.ndarray:
    """(slice, row from the bottom, column): Unity's flipbook order, GL's v = 0 at the bottom."""
    cells = [img[r * CELL:(r + 1) * CELL, c * CELL:(c + 1) * CELL] for r in range(GRID[1]) for c in range(GRID[0])]
    return np.stack([c[::-1] for c in cells])


def _cube_lookup(d: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Face index and (s, t) in [0, 1] of each direction: the D3D/GL cube face selection, t
    from the face's top row."""
    x, y, z = d[..., 0], d[..., 1], d[..., 2]
    ax, ay, az = np.abs(x), np.abs(y), np.abs(z)
    face = np.where((ax >= ay) & (ax >= az), np.where(x > 0, 0, 1),
                    np.where(ay >= az, np.where(y > 0, 2, 3), np.where(z > 0, 4, 5)))
    sc = np.choose(face, [-z, z, x, x, x, -x])
    tc = np.choose(face, [-y, -y, z, -z, -y, -y])
    ma = np.choose(face, [ax, ax, ay, ay, az, az])
    return face, (sc / ma + 1) / 2, (tc / ma + 1) / 2


def _gradient(t: np.ndarray, colors, alphas, fixed: bool) -> np.ndarray:
    """Shader Graph's Unity_SampleGradient, transcribed: each next key lerps in by the
    saturated position between the two keys' times (step(0.01, pos) when fixed)."""
    def run(keys, value):
        out = np.broadcast_to(value(keys[0]), t.shape + np.shape(value(keys[0]))).astype(np.float64)
        for a, b in zip(keys, keys[1:], strict=False):
            pos = np.clip((t - a[-1]) / (b[-1] - a[-1]), 0.0, 1.0)
            if fixed:
                pos = (pos >= 0.01).astype(np.float64)
            pos = pos[..., None] if out.ndim > t.ndim else pos
            out = out + (np.asarray(value(b)) - out) * pos
        return out
    return np.concatenate([run(colors, lambda k: np.asarray(k[:3], float)), run(alphas, lambda k: k[0])[..., None]],
                          axis=-1)


@pytest.fixture(scope="module", params=["glsl", "hlsl"])
def renderer(request):
    return Renderer(load_scene(str(ROOT / "scenes" / "sphere.yaml")), (64, 64), request.param)


_ALIVE: list = []  # the Renderer caches programs by id(cg): a freed graph's id may be reused


def _draw(renderer, write, nodes: str, base: str, name: str) -> np.ndarray:
    body = ("nodes:\n" + nodes if nodes else "nodes: {}\n") + f"inputs:\n  BaseColor: \"{base}\"\n"
    g = write(f"{name}.yaml", HEAD + body)
    _ALIVE.append(compile_graph(load_graph(str(g))))
    return renderer.render(_ALIVE[-1], frozenset()).hdr[..., :3].astype(np.float64)


def _on_sphere(renderer, write) -> np.ndarray:
    return np.all(_draw(renderer, write, "", "float3(7.0, 7.0, 7.0)", "mark") == 7.0, axis=-1)


def _magnified(coords: np.ndarray) -> np.ndarray:
    """Pixels whose texel coordinates move less than a quarter texel to the next pixel: mip 0 is
    read there (a mipmapped file texture minified near the silhouette reads a smaller mip)."""
    du = np.abs(np.diff(coords, axis=1, append=coords[:, -1:]))
    dv = np.abs(np.diff(coords, axis=0, append=coords[-1:]))
    return (du.max(axis=-1) < 0.25) & (dv.max(axis=-1) < 0.25)


def test_cube_sample_reads_the_face_and_texel_d3d_selects(renderer, write, tmp_path):
    img = _images(tmp_path)["cube"]
    on = _on_sphere(renderer, write)
    d = _draw(renderer, write, "", "normalWS", "dir")
    got = _draw(renderer, write, "  c: {type: SampleTextureCube, texture: _Cube, sampler: point_clamp, lod: 0}\n",
                "c.RGB", "cube")
    face, s, t = _cube_lookup(d)
    fs, ft = s * FACE, t * FACE
    # Away from texel edges and the faces' borders (a direction there may pick either face).
    major = np.sort(np.abs(d), axis=-1)
    inner = on & (np.abs(fs - np.round(fs)) > 0.05) & (np.abs(ft - np.round(ft)) > 0.05) & \
        (major[..., 2] - major[..., 1] > 0.02)
    assert inner.sum() > 300
    col = np.clip(np.floor(fs).astype(int), 0, FACE - 1) + face * FACE
    row = np.clip(np.floor(ft).astype(int), 0, FACE - 1)
    want = img[row, col, :3]
    err = np.abs(got - want)[inner]
    assert err.max() <= 1e-5 * np.abs(want[inner]).max() + 1e-6, err.max()
    assert len(np.unique(face[inner])) >= 4  # the view sees several faces


def test_array_slice_and_volume_texel_are_read_as_computed(renderer, write, tmp_path):
    imgs = _images(tmp_path)
    on = _on_sphere(renderer, write)
    uv = _draw(renderer, write, "", "float3(uv0, 0.0)", "uv")[..., :2]
    nodes = ("  a: {type: SampleTexture2DArray, texture: _Arr, sampler: point_repeat, uv: \"uv0 * 2.0\", "
             "index: \"floor(uv0.y * 4.0)\"}\n"
             "  v: {type: SampleTexture3D, texture: _Vol, sampler: point_clamp, uv: \"float3(uv0, uv0.y)\"}\n")
    arr = _draw(renderer, write, nodes, "a.RGB + v.RGB * 0.0", "arr")
    vol = _draw(renderer, write, nodes, "v.RGB + a.RGB * 0.0", "vol")
    x, y = uv[..., 0] * 2.0 * CELL, uv[..., 1] * 2.0 * CELL
    index = np.floor(uv[..., 1] * 4.0)
    w = uv[..., 1] * 4  # 4 slices deep
    inner = on & (np.abs(x - np.round(x)) > 0.05) & (np.abs(y - np.round(y)) > 0.05) & \
        (np.abs(uv[..., 1] * 4.0 - np.round(uv[..., 1] * 4.0)) > 0.02) & (np.abs(w - np.round(w)) > 0.05) & \
        (np.abs(uv[..., 0] * CELL - np.round(uv[..., 0] * CELL)) > 0.05) & \
        (np.abs(uv[..., 1] * CELL - np.round(uv[..., 1] * CELL)) > 0.05)
    inner &= _magnified(np.stack([x, y, uv[..., 0] * CELL, uv[..., 1] * CELL, w], axis=-1))
    assert inner.sum() > 300
    sa = _slices(imgs["arr"])
    want = sa[np.clip(index, 0, 3).astype(int), np.mod(np.floor(y), CELL).astype(int),
              np.mod(np.floor(x), CELL).astype(int), :3]
    assert np.abs(arr - want)[inner].max() <= 1e-5
    sv = _slices(imgs["vol"])
    want = sv[np.clip(np.floor(w), 0, 3).astype(int), np.clip(np.floor(uv[..., 1] * CELL), 0, CELL - 1).astype(int),
              np.clip(np.floor(uv[..., 0] * CELL), 0, CELL - 1).astype(int), :3]
    assert np.abs(vol - want)[inner].max() <= 1e-5
    assert len(np.unique(index[inner])) >= 3 and len(np.unique(np.floor(w)[inner])) >= 3  # the sphere shows 3 of 4


def test_array_lod_one_reads_the_box_filtered_mip(renderer, write, tmp_path):
    imgs = _images(tmp_path)
    on = _on_sphere(renderer, write)
    uv = _draw(renderer, write, "", "float3(uv0, 0.0)", "uv")[..., :2]
    got = _draw(renderer, write, "  a: {type: SampleTexture2DArray, texture: _Arr, sampler: point_repeat, "
                "index: 2, lod: 1}\n", "a.RGB", "lod")
    s = _slices(imgs["arr"])[2]
    mip1 = s.reshape(CELL // 2, 2, CELL // 2, 2, 4).mean(axis=(1, 3))
    x, y = uv[..., 0] * CELL / 2, uv[..., 1] * CELL / 2
    inner = on & (np.abs(x - np.round(x)) > 0.05) & (np.abs(y - np.round(y)) > 0.05)
    assert inner.sum() > 300
    want = mip1[np.mod(np.floor(y), CELL // 2).astype(int), np.mod(np.floor(x), CELL // 2).astype(int), :3]
    # GL's mipmap generation rounds to the texture's float format: exact for RGBA32F.
    assert np.abs(got - want)[inner].max() <= 1e-5


def test_sample_gradient_is_unity_sample_gradient_in_blend_and_fixed_modes(renderer, write, tmp_path):
    _images(tmp_path)
    on = _on_sphere(renderer, write)
    t = _draw(renderer, write, "", "float3(uv0.x, 0.0, 0.0)", "t")[..., 0]
    nodes = ("  b: {type: SampleGradient, gradient: _Blend, time: uv0.x}\n"
             "  f: {type: SampleGradient, gradient: _Fixed, time: uv0.x}\n")
    for node, colors, alphas, fixed in (
            ("b", [[1, 0, 0, 0.1], [0, 1, 0, 0.5], [0.2, 0.4, 1, 0.9]], [[1, 0], [0.25, 1]], False),
            ("f", [[1, 0, 0, 0], [0, 1, 0, 0.6], [0, 0, 1, 0.8]], [[1, 0], [1, 1]], True)):
        other = "f" if node == "b" else "b"
        rgb = _draw(renderer, write, nodes, f"{node}.Out.xyz + {other}.Out.xyz * 0.0", f"g{node}")
        alpha = _draw(renderer, write, nodes, f"float3({node}.Out.w, 0.0, 0.0) + {other}.Out.xyz * 0.0",
                      f"a{node}")[..., 0]
        want = _gradient(t, colors, alphas, fixed)
        mask = on
        if fixed:  # away from the 1% step after each key
            mask = on & np.all([np.abs(t - (k[-1] + 0.01 * (b[-1] - k[-1]))) > 1e-3
                                for k, b in zip(colors, colors[1:], strict=False)], axis=0)
        err = np.abs(rgb - want[..., :3])[mask]
        assert err.max() <= 1e-5, (node, err.max())
        assert np.abs(alpha - want[..., 3])[mask].max() <= 1e-5
        assert np.ptp(want[..., :3][mask], axis=0).max() > 0.5  # the keys really vary over the sphere


def test_urp_declares_each_kind_with_urps_macros_and_shaderlab_types(write, tmp_path):
    _images(tmp_path)
    g = write("u.yaml", HEAD + """nodes:
  c: {type: SampleTextureCube, texture: _Cube, bias: 0.5}
  a: {type: SampleTexture2DArray, texture: _Arr, index: 1, ddx: "float2(0.5, 0.0)", ddy: "float2(0.0, 0.25)"}
  a2: {type: SampleTexture2DArray, texture: _Arr, index: 2, bias: 1}
  v: {type: SampleTexture3D, texture: _Vol, lod: 1, sampler: trilinear_clamp}
  g: {type: SampleGradient, gradient: _Blend, time: uv0.y}
inputs:
  BaseColor: "c.RGB + a.RGB + a2.RGB + v.RGB + g.Out.xyz"
""")
    cg = compile_graph(load_graph(str(g)))
    shader = urp_output(cg).shader
    for line in ('[NoScaleOffset][Linear] _Cube("Cube", Cube) = "white" {}',
                 '[NoScaleOffset][Linear] _Arr("Arr", 2DArray) = "white" {}',
                 '[NoScaleOffset][Linear] _Vol("Vol", 3D) = "white" {}', "TEXTURECUBE(_Cube);",
                 "TEXTURE2D_ARRAY(_Arr);",
                 "TEXTURE3D(_Vol);", "SAMPLE_TEXTURECUBE_BIAS(_Cube, sampler_Cube, normalWS, 0.5)",
                 "SAMPLE_TEXTURE2D_ARRAY_GRAD(_Arr, sampler_Arr, uv0, 1.0, float2(0.5, 0.0), float2(0.0, 0.25))",
                 "SAMPLE_TEXTURE2D_ARRAY_BIAS(_Arr, sampler_Arr, uv0, 2.0, 1.0)",
                 "SAMPLE_TEXTURE3D_LOD(_Vol, sampler_trilinear_clamp, float3(uv0, 0.0), 1.0)"):
        assert line in shader, line
    assert "_Blend" not in shader and "_Fixed" not in shader  # a gradient is compiled in, as Shader Graph's


def test_meta_gives_each_kind_its_texture_shape_and_grid(run_cli, write, tmp_path):
    _images(tmp_path)
    g = write("m.yaml", HEAD + """nodes:
  c: {type: SampleTextureCube, texture: _Cube}
  a: {type: SampleTexture2DArray, texture: _Arr}
  v: {type: SampleTexture3D, texture: _Vol}
inputs:
  BaseColor: "c.RGB + a.RGB + v.RGB"
""")
    code, _, err = run_cli("build", g, "--out", tmp_path / "out")
    assert code == 0, err
    metas = {n: (tmp_path / "out" / "Textures" / f"{n}.png.meta").read_text() for n in ("cube", "arr", "vol")}
    assert "  textureShape: 2\n" in metas["cube"] and "flipbook" not in metas["cube"]
    for n, shape in (("arr", 4), ("vol", 8)):
        assert f"  textureShape: {shape}\n  flipbookRows: 2\n  flipbookColumns: 2\n" in metas[n]


@pytest.mark.parametrize("profile", ["urp14", "urp17", "urp17.1"])
def test_every_kind_and_form_compiles_pairwise_against_the_urp_stub(run_cli, write, tmp_path, profile):
    _images(tmp_path)
    g = write("p.yaml", HEAD + """nodes:
  c: {type: SampleTextureCube, texture: _Cube}
  cl: {type: SampleTextureCube, texture: _Cube, lod: 2, sampler: linear_clamp}
  cb: {type: SampleTextureCube, texture: _Cube, bias: 1}
  a: {type: SampleTexture2DArray, texture: _Arr, index: 1}
  al: {type: SampleTexture2DArray, texture: _Arr, index: 1, lod: 1}
  ab: {type: SampleTexture2DArray, texture: _Arr, index: 1, bias: 1, sampler: point_repeat}
  ag: {type: SampleTexture2DArray, texture: _Arr, index: 1, ddx: "ddx(uv0)", ddy: "ddy(uv0)"}
  v: {type: SampleTexture3D, texture: _Vol}
  vl: {type: SampleTexture3D, texture: _Vol, lod: 1}
  g: {type: SampleGradient, gradient: _Blend, time: uv0.x}
  f: {type: SampleGradient, gradient: _Fixed, time: uv0.y}
inputs:
  BaseColor: "c.RGB + cl.RGB + cb.RGB + a.RGB + al.RGB + ab.RGB + ag.RGB + v.RGB + vl.RGB + g.Out.xyz + f.Out.xyz"
""")
    code, out, err = run_cli("check", g, "--variants", "pairwise", "--profile", profile)
    assert code == 0, out + err
    assert " 0 failed" in out + err


def test_a_vertex_offset_may_sample_a_volume_only_at_an_explicit_mip(run_cli, write, tmp_path):
    _images(tmp_path)
    g = write("vs.yaml", HEAD + """nodes:
  v: {type: SampleTexture3D, texture: _Vol, uv: positionOS}
inputs:
  VertexOffset: "v.RGB * 0.1"
""")
    code, _, err = run_cli("build", g, "--out", tmp_path / "o")
    assert code == 2 and "Traceback" not in err
    assert "without an explicit mip level" in err and "SampleTexture3D node 'lod: 0'" in err


@pytest.mark.parametrize("props, nodes, message", [
    ("", "  c: {type: SampleTexture2D, texture: _Cube}\n",
     "'_Cube' is a texturecube property, not a texture2d (sample it with a SampleTextureCube node)"),
    ("", "  c: {type: SampleTextureCube, texture: _Arr}\n", "'_Arr' is a texture2darray property, not a texturecube"),
    ("", "  c: {type: SampleTextureCube, texture: _Cube, lod: 1, bias: 1}\n", "sets lod and bias: a sample picks"),
    ("", "  a: {type: SampleTexture2DArray, texture: _Arr, ddx: \"float2(1, 0)\"}\n", "sets ddx but not ddy"),
    ("", "  v: {type: SampleTexture3D, texture: _Vol, bias: 1}\n", "has no port 'bias'"),
    ("", "  g: {type: SampleGradient, gradient: _Cube, time: 0.5}\n",
     "'_Cube' is a texturecube property, not a gradient"),
    ("", "  p: {type: Property, property: _Blend}\n", "'_Blend' is a gradient; read it with a SampleGradient node"),
    ("  _G2: {type: gradient, colors: [[0, 0, 0, 0.5], [1, 1, 1, 0.5]]}\n", "",
     "colors of '_G2'[1] has time 0.5, not after the key before it"),
    ("  _G2: {type: gradient, alphas: [[0, 0], [1, 1.5]]}\n", "", "alphas of '_G2'[1] has time 1.5, outside [0, 1]"),
    ("  _G2: {type: gradient, colors: [" + ", ".join(f"[0, 0, 0, {i / 10}]" for i in range(9)) + "]}\n", "",
     "has 9 keys; a gradient holds at most 8"),
    ("  _C2: {type: texturecube, flipbook: [2, 2]}\n", "", "flipbook on texturecube property '_C2'"),
    ("  _C2: {type: texturecube, scale_offset: true}\n", "", "tiling and offset (NAME_ST) are a 2D texture's"),
    ("  _C2: {type: texturecube, default: bump}\n", "",
     "texture default 'bump' is not one of Unity's for a texturecube"),
    ("  _C2: {type: texture2d, flipbook: [2, 2]}\n", "", "flipbook: on texture2d property '_C2'"),
    ("  _C2: {type: float, colors: [[0, 0, 0, 0]]}\n", "", "colors: on float property '_C2'"),
    ("  _C2: {type: texture2darray, file: cube.png}\n", "", "names a file but no flipbook"),
    ("  _C2: {type: texture3d, file: cube.png, flipbook: [5, 1]}\n", "", "is 24 x 4: texture3d property '_C2' needs a "
     "width divisible by 5"),
    ("  _C2: {type: texturecube, file: arr.png}\n", "", "needs a strip of 6 square faces"),
])
def test_what_cannot_be_meant_is_a_positioned_error(run_cli, write, tmp_path, props, nodes, message):
    _images(tmp_path)
    head = HEAD.replace("properties:\n", "properties:\n" + props)
    g = write("bad.yaml", head + "nodes:\n  k: {type: Constant, value: [1, 1, 1]}\n" + nodes +
              "inputs:\n  BaseColor: k\n")
    code, _, err = run_cli("build", g, "--out", tmp_path / "o")
    assert code == 2 and "Traceback" not in err, err
    assert message in err, err
    assert err.startswith(str(g) + ":"), err
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("setting, message", [
    ("_Blend=1", "a gradient's keys are compiled into the shader"),
    ("_Cube={arr}", "the image for texturecube property '_Cube' is 8 x 8, not a strip of 6 square faces"),
])
def test_preview_set_refuses_a_gradient_and_an_image_of_the_wrong_layout(run_cli, write, tmp_path, setting, message):
    _images(tmp_path)
    g = write("s.yaml", HEAD + """nodes:
  c: {type: SampleTextureCube, texture: _Cube}
  b: {type: SampleGradient, gradient: _Blend, time: uv0.x}
inputs:
  BaseColor: "c.RGB + b.Out.xyz"
""")
    code, _, err = run_cli("preview", g, "--scene", ROOT / "scenes" / "sphere.yaml", "--size", "32", "32",
                           "--set", setting.format(arr=tmp_path / "arr.png"), "--out", tmp_path / "p.png")
    assert code == 2 and "Traceback" not in err, err
    assert message in err, err
    assert not (tmp_path / "p.png").exists()
