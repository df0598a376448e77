"""Per-sample sampler states (``sampler:`` and the SamplerState node, graph/samplers.py): Unity's
inline sampler names in the URP output, one GLSL binding per texture and state, GL sampler
objects in the preview that filter and wrap as computed here, an importer .meta that never
depends on them, and positioned errors for what no state can be."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from conftest import ROOT
from customlit.compile.pipeline import compile_graph
from customlit.graph.loader import load_graph
from customlit.render.preview import Renderer
from customlit.render.scene_yaml import load_scene
from customlit.targets.glsl import glsl_programs
from customlit.targets.urp import urp_output

HEAD = """\
customlit: 1
shader: CustomLit/Samplers
lighting: {model: unlit}
properties:
  _Tex: {type: texture2d, default: white, attributes: [Linear], file: tex.png}
"""
W = 4  # texels per side of the test texture: magnified on screen, so mip 0 is read
SCALE = 3.0  # uv0 * 3 - 1 runs from -1 to 2: every wrap mode shows


def _texture(tmp_path) -> np.ndarray:
    rng = np.random.default_rng(7)
    rgba = rng.integers(0, 256, size=(W, W, 4), dtype=np.uint8)
    rgba[..., 3] = 255
    Image.fromarray(rgba, "RGBA").save(tmp_path / "tex.png")
    return rgba


def _graph(write, nodes: str, base: str, name: str = "s.yaml"):
    return write(name, HEAD + "nodes:\n" + nodes + f"inputs:\n  BaseColor: \"{base}\"\n")


def _wrap(i: np.ndarray, mode: str) -> np.ndarray:
    """The texel index GL (and D3D) reads for integer texel coordinate ``i``."""
    if mode == "repeat":
        return np.mod(i, W)
    if mode == "clamp":
        return np.clip(i, 0, W - 1)
    if mode == "mirror":
        m = np.mod(i, 2 * W)
        return np.where(m < W, m, 2 * W - 1 - m)
    return np.clip(np.where(i < 0, -1 - i, i), 0, W - 1)  # mirror_once


def _expected(texels: np.ndarray, uv: np.ndarray, flt: str, wu: str, wv: str) -> np.ndarray:
    x, y = uv[..., 0] * W, uv[..., 1] * W
    if flt == "point":
        return texels[_wrap(np.floor(y).astype(int), wv), _wrap(np.floor(x).astype(int), wu)]
    x, y = x - 0.5, y - 0.5
    x0, y0 = np.floor(x).astype(int), np.floor(y).astype(int)
    fx, fy = (x - x0)[..., None], (y - y0)[..., None]

    def t(ix, iy):
        return texels[_wrap(iy, wv), _wrap(ix, wu)]

    top = t(x0, y0) * (1 - fx) + t(x0 + 1, y0) * fx
    bottom = t(x0, y0 + 1) * (1 - fx) + t(x0 + 1, y0 + 1) * fx
    return top * (1 - fy) + bottom * fy


@pytest.fixture(scope="module")
def renderer():
    return Renderer(load_scene(str(ROOT / "scenes" / "sphere.yaml")), (96, 96))


def _frames(renderer, write, tmp_path, states: dict[str, str]):
    """Per-pixel scaled uv on the sphere, and each state's sampled colour, from one graph that
    samples the same texture with every state."""
    rgba = _texture(tmp_path)
    nodes = "".join(f"  {n}: {{type: SampleTexture2D, texture: _Tex, uv: \"uv0 * {SCALE} - 1\", sampler: {s}}}\n"
                    for n, s in states.items())
    frames = {}
    for n in [*states, "uv"]:
        base = "float3(uv0 * 3 - 1, 2.0)" if n == "uv" else f"{n}.rgb"
        cg = compile_graph(load_graph(str(_graph(write, nodes, base, f"{n}.yaml"))))
        frames[n] = renderer.render(cg, frozenset()).hdr
    uv = frames.pop("uv")
    on = uv[..., 2] == 2.0
    # Away from the silhouette and the u seam: a quarter texel per pixel at most (magnified).
    du = np.abs(np.diff(uv[..., :2], axis=1, append=uv[:, -1:, :2])) * W
    dv = np.abs(np.diff(uv[..., :2], axis=0, append=uv[-1:, :, :2])) * W
    on &= (du.max(axis=2) < 0.25) & (dv.max(axis=2) < 0.25)
    # The image's row 0 is the top; GL's (the texture's v = 0) the bottom.
    texels = rgba[::-1, :, :3].astype(np.float64) / 255.0
    return uv[..., :2].astype(np.float64), on, frames, texels


def test_clamp_repeat_mirror_and_mirror_once_of_one_texture_differ_as_computed(renderer, write, tmp_path):
    states = {"rep": "point_repeat", "cla": "point_clamp", "mir": "point_mirror", "once": "point_mirror_once",
              "mixed": "point_clampU_repeatV"}
    uv, on, frames, texels = _frames(renderer, write, tmp_path, states)
    x, y = uv[..., 0] * W, uv[..., 1] * W
    inner = on & (np.abs(x - np.round(x)) > 0.05) & (np.abs(y - np.round(y)) > 0.05)  # not on a texel edge
    assert inner.sum() > 500
    modes = {"rep": ("repeat", "repeat"), "cla": ("clamp", "clamp"), "mir": ("mirror", "mirror"),
             "once": ("mirror_once", "mirror_once"), "mixed": ("clamp", "repeat")}
    for n, (wu, wv) in modes.items():
        want = _expected(texels, uv, "point", wu, wv)
        err = np.abs(frames[n][..., :3] - want)[inner]
        assert err.max() < 1e-5, (n, err.max())
    # The states really read different texels of the one texture.
    for a, b in (("rep", "cla"), ("rep", "mir"), ("mir", "once"), ("cla", "mixed")):
        assert np.abs(frames[a] - frames[b])[inner].max() > 0.1, (a, b)


def test_point_and_linear_filtering_of_one_texture_differ_as_computed(renderer, write, tmp_path):
    states = {"pt": "point_repeat", "lin": "linear_repeat", "tri": "trilinear_clamp"}
    uv, on, frames, texels = _frames(renderer, write, tmp_path, states)
    for n, (flt, wrap) in {"pt": ("point", "repeat"), "lin": ("linear", "repeat"),
                           "tri": ("linear", "clamp")}.items():
        mask = on
        if flt == "point":
            x, y = uv[..., 0] * W, uv[..., 1] * W
            mask = on & (np.abs(x - np.round(x)) > 0.05) & (np.abs(y - np.round(y)) > 0.05)
        err = np.abs(frames[n][..., :3] - _expected(texels, uv, flt, wrap, wrap))[mask]
        # llvmpipe filters with 8-bit fractional weights: 1/256 of a texel difference at most.
        assert err.max() < 4e-3, (n, err.max())
    assert np.abs(frames["pt"] - frames["lin"])[on].max() > 0.1


def test_urp_names_unitys_inline_sampler_states_and_glsl_binds_each_pair(write, tmp_path):
    _texture(tmp_path)
    g = _graph(write, """\
  ss: {type: SamplerState, filter: point, wrap_u: clamp, wrap_v: mirror_once}
  a: {type: SampleTexture2D, texture: _Tex, sampler: ss}
  b: {type: SampleTexture2D, texture: _Tex, sampler: trilinear_repeat_aniso8}
  c: {type: SampleTexture2D, texture: _Tex, sampler: {filter: linear, wrap: clamp}, lod: 1}
  d: {type: SampleTexture2D, texture: _Tex}
""", "a.rgb + b.rgb + c.rgb + d.rgb")
    cg = compile_graph(load_graph(str(g)))
    shader = urp_output(cg).shader
    for name in ("sampler_point_clampU_mirroronceV", "sampler_trilinear_repeat_aniso8", "sampler_linear_clamp"):
        assert f"SAMPLER({name});" in shader
    assert "SAMPLE_TEXTURE2D(_Tex, sampler_point_clampU_mirroronceV, uv0)" in shader
    assert "SAMPLE_TEXTURE2D_LOD(_Tex, sampler_linear_clamp, uv0, 1.0)" in shader
    assert "SAMPLE_TEXTURE2D(_Tex, sampler_Tex, uv0)" in shader  # no sampler: the texture's own
    frag = glsl_programs(cg)["ForwardLit"].fragment
    assert "uniform sampler2D _Tex_sampler_trilinear_repeat_aniso8;" in frag
    assert "texture(_Tex_sampler_point_clampU_mirroronceV, uv0)" in frag and "texture(_Tex, uv0)" in frag


def test_the_importer_meta_ignores_inline_states_so_two_graphs_share_a_file(run_cli, write, tmp_path):
    _texture(tmp_path)
    a = _graph(write, "  t: {type: SampleTexture2D, texture: _Tex, sampler: point_clamp}\n", "t.rgb", "a.yaml")
    b = write("b.yaml", (tmp_path / "a.yaml").read_text().replace("CustomLit/Samplers", "CustomLit/Other")
              .replace("point_clamp", "linear_mirror"))
    c = write("c.yaml", (tmp_path / "a.yaml").read_text().replace("CustomLit/Samplers", "CustomLit/Third")
              .replace(", sampler: point_clamp", ""))
    code, out, err = run_cli("build", a, b, c, "--out", tmp_path / "out")
    assert code == 0, err
    meta = (tmp_path / "out" / "Textures" / "tex.png.meta").read_text()
    assert "filterMode: 1" in meta and "wrapU: 0" in meta  # the importer's defaults: its own sampler


def test_a_sampler_state_node_named_by_a_sample_is_used(write, tmp_path):
    _texture(tmp_path)
    g = _graph(write, "  ss: {type: SamplerState, filter: point}\n"
               "  t: {type: SampleTexture2D, texture: _Tex, sampler: ss}\n", "t.rgb")
    cg = compile_graph(load_graph(str(g)))
    assert not [w for w in cg.warnings if "not used" in w.message]
    assert "sampler_point_repeat" in urp_output(cg).shader


@pytest.mark.parametrize("sampler, where, message", [
    ("linear_clam", "clam}", "'clam' is not a sampler word"),
    ("point_linear_clamp", "linear_clamp}", "sets the filter twice"),
    ("linear_clamp_repeat", "repeat", "sets the wrap twice"),
    ("linear_clamp_repeatU", "repeatU", "both wrap (every axis) and a per-axis wrap"),
    ("point_clamp_aniso4", "aniso4", "anisotropic filtering with a point filter"),
    ("linear_clamp_aniso3", "aniso3", "aniso must be 2, 4, 8 or 16"),
    ("linear_clamp_compare", "compare", "comparison sampler"),
    ("{filter: bilinear}", "bilinear", "filter must be one of point, linear, trilinear"),
    ("{filter: linear, wrap: clamp, wrap_v: repeat}", "repeat}", "both wrap (every axis) and a per-axis wrap"),
    ("{filter: linear, wrap_w: clamp}", "wrap_w", "unknown sampler setting 'wrap_w'"),
    ("ss2", "ss2", "sampler 'ss2' is no node"),
    ("uvs", "uvs", "sampler 'uvs' is a UV node"),
])
def test_bad_sampler_states_are_positioned_errors(run_cli, write, tmp_path, sampler, where, message):
    _texture(tmp_path)
    line = f"  t: {{type: SampleTexture2D, texture: _Tex, sampler: {sampler}}}\n"
    g = _graph(write, "  uvs: {type: UV}\n" + line, "t.rgb")
    code, out, err = run_cli("check", g)
    assert code == 2 and "Traceback" not in err
    col = line.index(where) + 1  # the offending word's own column
    assert f"{g}:8:{col}: error:" in err and message in err, err


@pytest.mark.parametrize("profile", ["urp14", "urp17", "urp17.1"])
def test_every_sampler_form_compiles_in_both_languages_and_every_profile(run_cli, write, tmp_path, profile):
    _texture(tmp_path)
    g = _graph(write, """\
  ss: {type: SamplerState, filter: point, wrap_u: clamp, wrap_v: mirror_once}
  a: {type: SampleTexture2D, texture: _Tex, uv: "uv0 * 3 - 1", sampler: ss}
  b: {type: SampleTexture2D, texture: _Tex, sampler: trilinear_repeat_aniso8}
  c: {type: SampleTexture2D, texture: _Tex, sampler: {filter: linear, wrap: mirror}, lod: 2}
  d: {type: SampleTexture2D, texture: _Tex}
""", "a.rgb + b.rgb + c.rgb + d.rgb")
    code, out, err = run_cli("check", g, "--variants", "pairwise", "--profile", profile, "--language", "both")
    assert code == 0 and " 0 failed" in out, out + err


def test_a_sub_graph_samples_its_texture_input_with_its_own_sampler_state_node(run_cli, write, tmp_path):
    _texture(tmp_path)
    write("sub.yaml", """\
customlit: 1
subgraph: Clamped
inputs:
  Map: {type: texture2d}
nodes:
  pixel: {type: SamplerState, filter: point, wrap: clamp}
  t: {type: SampleTexture2D, texture: Map, uv: "uv0 * 2", sampler: pixel}
outputs:
  Out: {type: float3, value: t.rgb}
""")
    g = _graph(write, "  s: {type: SubGraph, graph: sub.yaml, Map: _Tex}\n", "s")
    code, out, err = run_cli("build", g, "--werror", "--out", tmp_path / "out")
    assert code == 0 and "warning" not in err, err
    assert "SAMPLE_TEXTURE2D(_Tex, sampler_point_clamp," in (tmp_path / "out" / "Samplers.shader").read_text()


def test_a_custom_function_body_may_read_another_texture_through_an_inline_state(write, tmp_path):
    """GLSL declares a binding for every texture-and-state pair the printed code reads, and the
    preview binds it: here one the body writes, not a node."""
    _texture(tmp_path)
    g = write("cf.yaml", HEAD + """\
  _Other: {type: texture2d, default: black}
nodes:
  a: {type: SampleTexture2D, texture: _Tex, sampler: linear_clamp}
  cf:
    type: CustomFunction
    name: ReadOther
    inputs: {A: a.rgb}
    outputs: {Out: float3}
    body: |
      Out = A * 0.0 + SAMPLE_TEXTURE2D(_Other, sampler_linear_clamp, float2(0.5, 0.5)).rgb + 0.25;
inputs:
  BaseColor: cf
""")
    cg = compile_graph(load_graph(str(g)))
    frag = glsl_programs(cg)["ForwardLit"].fragment
    assert "uniform sampler2D _Other_sampler_linear_clamp;" in frag
    r = Renderer(load_scene(str(ROOT / "scenes" / "sphere.yaml")), (32, 32))
    hdr = r.render(cg, frozenset()).hdr
    assert np.isclose(hdr, 0.25, atol=1e-6).all(axis=2).sum() > 50  # black _Other, bound and read


@pytest.mark.parametrize("state, filt, wraps, aniso", [
    ("trilinear_mirror_aniso8", ("LINEAR_MIPMAP_LINEAR", "LINEAR"), (0x8370, 0x8370), 8.0),
    ("point_clampU_mirroronceV", ("NEAREST_MIPMAP_NEAREST", "NEAREST"), (0x812F, 0x8743), 1.0),
    ("linear_repeat_aniso16", ("LINEAR_MIPMAP_NEAREST", "LINEAR"), (0x2901, 0x2901), 16.0),
])
def test_gl_sampler_objects_carry_each_state(state, filt, wraps, aniso):
    """Filter, per-axis wrap (GL_MIRRORED_REPEAT, GL_MIRROR_CLAMP_TO_EDGE) and anisotropy, read
    back from GL."""
    import ctypes

    from customlit.errors import SourcePos
    from customlit.graph.samplers import sampler_state
    from customlit.graph.yamlpos import YNode
    from customlit.render.context import gl_context
    from customlit.render.libgl import libgl
    from customlit.render.samplers import sampler_object

    ctx = gl_context()
    s = sampler_object(ctx, sampler_state(YNode(state, SourcePos("t.yaml", 1, 1))), mipmapped=True)
    assert s.filter == tuple(getattr(ctx, f) for f in filt)
    assert s.anisotropy == pytest.approx(aniso)
    got = []
    for axis in (0x2802, 0x2803):
        v = ctypes.c_int()
        libgl().glGetSamplerParameteriv(getattr(s, "glo", None) or s._glo, axis, ctypes.byref(v))
        got.append(v.value)
    assert tuple(got) == wraps


def test_a_sampler_state_node_read_as_a_value_is_a_positioned_error(run_cli, write, tmp_path):
    _texture(tmp_path)
    g = _graph(write, "  ss: {type: SamplerState, filter: point}\n", "ss")
    code, out, err = run_cli("check", g)
    assert code == 2 and f"{g}:9:" in err and "SamplerState node 'ss' is not a value" in err, err
    assert "sampler: ss" in err
