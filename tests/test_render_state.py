"""Render state (issue 16 item 18): ztest, zwrite per pass, stencil, color_mask, offset, queue,
alpha_to_mask, cast_shadows and receive_shadows, written as ShaderLab in the .shader, refused with
positions when invalid, and drawn by the preview where GL can (depth test, depth write, colour
mask, stencil, offset, draw order, both shadow switches)."""

from __future__ import annotations

import re

import numpy as np
import pytest

HEAD = """\
customlit: 1
shader: Test/State
lighting: {model: lit}
"""
INPUTS = """\
inputs:
  BaseColor: [0.8, 0.5, 0.2]
"""
FULL = HEAD + """\
surface:
  alpha_clip: true
  ztest: less
  color_mask: BGR
  offset: [-1, -2]
  stencil: {ref: 3, read_mask: 7, comp: equal, pass: replace, zfail: incr_wrap}
  queue: AlphaTest+5
  alpha_to_mask: true
  cast_shadows: false
  receive_shadows: false
  passes:
    DepthOnly:
      zwrite: off
      ztest: greater_equal
      stencil: {ref: 1, write_mask: 2, front: {comp: always, pass: replace}, back: {comp: never}}
""" + INPUTS


def _shader(write, text: str, name: str = "state.yaml") -> str:
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.targets.urp import urp_output

    return urp_output(compile_graph(load_graph(str(write(name, text))))).shader


def _pass_head(shader: str, name: str) -> list[str]:
    """The state lines of a pass (between its Tags and HLSLPROGRAM), stripped."""
    m = re.search(r'Name "' + name + r'"\n\s*Tags[^\n]*\n(.*?)\n\s*HLSLPROGRAM', shader, re.S)
    assert m is not None, f"no {name} pass"
    return [ln.strip() for ln in m.group(1).splitlines() if ln.strip()]


def test_render_state_is_written_as_shaderlab(write):
    shader = _shader(write, FULL)
    assert '"Queue" = "AlphaTest+5"' in shader
    assert _pass_head(shader, "ForwardLit") == [
        "Blend One Zero", "ZWrite On", "Cull Back", "ZTest Less", "ColorMask RGB", "Offset -1, -2", "AlphaToMask On",
        "Stencil", "{", "Ref 3", "ReadMask 7", "WriteMask 255", "Comp Equal", "Pass Replace", "Fail Keep",
        "ZFail IncrWrap", "}"]
    assert _pass_head(shader, "DepthOnly") == [
        "ZWrite Off", "ColorMask R", "Cull Back", "ZTest GEqual", "Stencil", "{", "Ref 1", "ReadMask 255",
        "WriteMask 2",
        "CompFront Always", "PassFront Replace", "FailFront Keep", "ZFailFront Keep",
        "CompBack Never", "PassBack Keep", "FailBack Keep", "ZFailBack Keep", "}"]
    assert _pass_head(shader, "DepthNormals") == ["ZWrite On", "Cull Back"]  # untouched
    assert 'Name "ShadowCaster"' not in shader  # cast_shadows: false
    forward = shader.split('Name "ShadowCaster"')[0].split('Name "DepthOnly"')[0]
    define = forward.index("#define _RECEIVE_SHADOWS_OFF")
    assert define < forward.index('#include "Packages/com.unity.render-pipelines.universal/ShaderLibrary/Core.hlsl"')
    assert shader.count("#define _RECEIVE_SHADOWS_OFF") == 1  # the lit pass only


def test_a_graph_without_render_state_keys_gets_todays_lines(write):
    shader = _shader(write, HEAD + INPUTS)
    assert _pass_head(shader, "ForwardLit") == ["Blend One Zero", "ZWrite On", "Cull Back"]
    assert _pass_head(shader, "ShadowCaster") == ["ZWrite On", "ZTest LEqual", "ColorMask 0", "Cull Back"]
    assert '"Queue" = "Geometry"' in shader and "_RECEIVE_SHADOWS_OFF" not in shader


def test_a_number_queue_and_a_shadow_caster_override(write):
    shader = _shader(write, HEAD + "surface:\n  queue: 2600\n  passes:\n    ShadowCaster: {offset: [1, 1]}\n" + INPUTS)
    assert '"Queue" = "2600"' in shader
    assert _pass_head(shader, "ShadowCaster")[-1] == "Offset 1, 1"


def test_the_rendered_shader_compiles_in_both_languages(write):
    from customlit.check import check_graph
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph

    cg = compile_graph(load_graph(str(write("state.yaml", FULL))))
    _n, failures = check_graph(cg, "default")
    assert failures == [], [f.format("state.yaml") for f in failures]


BAD = [
    ("  stencil: {ref: 256}\n", 5, 18, "surface.stencil.ref is out of range: 256 (it must be >= 0 and <= 255)"),
    ("  stencil: {write_mask: -1}\n", 5, 25, "surface.stencil.write_mask is out of range: -1"),
    ("  color_mask: RGBX\n", 5, 15, "surface.color_mask must be 0 or letters of R, G, B, A (each at most once), "
     "got the string 'RGBX'"),
    ("  color_mask: RR\n", 5, 15, "surface.color_mask must be 0 or letters of R, G, B, A (each at most once)"),
    ("  ztest: lequal\n", 5, 10, "surface.ztest must be one of less, greater, less_equal, greater_equal, equal, "
     "not_equal, always, got the string 'lequal'"),
    ("  queue: Transparent+3000\n", 5, 10, "surface.queue is out of range: Transparent+3000 is queue 6000"),
    ("  queue: Opaque\n", 5, 10, "surface.queue must be a queue name with an optional offset or a number 0..5000"),
    ("  stencil: {comp: equal, front: {comp: always}}\n", 5, 13,
     "surface.stencil mixes 'comp' (both faces) with 'front:' (one face)"),
    ("  stencil: {comp: sometimes}\n", 5, 19, "surface.stencil.comp must be one of"),
    ("  passes: {Meta: {ztest: always}}\n", 5, 12, "'Meta' cannot be overridden"),
    ("  passes: {ForwardLit: {cull: off}}\n", 5, 25, "unknown key 'cull' in surface.passes.ForwardLit"),
    ("  alpha_to_mask: true\n", 5, 3, "alpha_to_mask turns the clipped alpha into MSAA coverage: it needs "
     "alpha_clip: true and an opaque blend"),
    ("  cast_shadows: false\n  passes: {ShadowCaster: {ztest: always}}\n", 6, 12,
     "surface.passes.ShadowCaster sets the state of a pass cast_shadows: false leaves out"),
    ("  zwrite: false\n  passes: {ForwardLit: {zwrite: true}}\n", 6, 12, "the ForwardLit pass's zwrite is set twice"),
    ("  offset: [1]\n", 5, 11, "surface.offset must have 2 numbers"),
]


@pytest.mark.parametrize("surface, line, col, message", BAD, ids=[b[3][:40] for b in BAD])
def test_invalid_render_state_is_a_positioned_error(write, run_cli, tmp_path, surface, line, col, message):
    path = write("bad.yaml", HEAD + "surface:\n" + surface + INPUTS)
    code, out, err = run_cli("build", path, "--out", tmp_path / "out")
    assert code == 2, out + err
    assert f"{path}:{line}:{col}: error: {message}" in err, err
    assert "Traceback" not in err and not (tmp_path / "out").exists()


# ---- The preview ----------------------------------------------------------------------------

# Two flat cards facing the camera: A far (drawn first), B near (second), overlapping in the
# middle; no ground, black background, so every covered pixel is one card's colour.
CARDS = """\
customlit_scene: 1
mesh:
  - {type: plane, size: 1, rotate: [90, 0, 0], translate: [-0.25, 0, -0.5]}
  - {type: plane, size: 1, rotate: [90, 0, 0], translate: [0.25, 0, 0.5]}
ground: false
camera: {position: [0, 0, 4], target: [0, 0, 0], fov: 40}
lights:
  - {type: directional, intensity: 1, direction: [0, 0, -1]}
background: [0, 0, 0]
"""
SIZE = (48, 48)


def _render(write, surface: str, scene: str = CARDS, name: str = "g.yaml", keywords=None):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.render.preview import Renderer, scene_keywords
    from customlit.render.scene_yaml import load_scene

    sc = load_scene(write("scene.yaml", scene))
    cg = compile_graph(load_graph(str(write(name, HEAD + ("surface:\n" + surface if surface else "") + INPUTS))))
    renderer = Renderer(sc, SIZE)
    return renderer.render(cg, scene_keywords(sc) if keywords is None else keywords).hdr


def _masks(write):
    """Pixels only card A covers, only B covers, and both (from one-colour renders of each)."""
    far, near = CARDS.splitlines(keepends=True)[2:4]
    a = _render(write, "", CARDS.replace(near, ""))
    b = _render(write, "", CARDS.replace(far, ""))
    in_a, in_b = a.sum(-1) > 0, b.sum(-1) > 0
    return in_a & ~in_b, in_b & ~in_a, in_a & in_b, a, b


def test_the_preview_honours_the_depth_test(write):
    only_a, only_b, both, a, b = _masks(write)
    assert only_a.sum() > 20 and only_b.sum() > 20 and both.sum() > 20
    default = _render(write, "")
    assert np.allclose(default[both], b[both])  # the near card hides the far one
    nothing = _render(write, "  ztest: greater\n")  # every fragment is nearer than the cleared depth
    assert np.abs(nothing).max() == 0.0
    always = _render(write, "  ztest: always\n")  # the later (near) card wins in either order
    assert np.allclose(always[both], b[both])
    no_write = _render(write, "  zwrite: false\n  ztest: always\n")
    assert np.allclose(no_write[both], b[both])


def test_the_preview_honours_depth_write(write):
    """The near card drawn first: with depth writes it hides the far one drawn after it;
    without them (ForwardLit's zwrite override) the far card paints over it."""
    only_a, only_b, both, a, b = _masks(write)
    lines = CARDS.splitlines(keepends=True)
    near_first = "".join(lines[:2] + [lines[3], lines[2]] + lines[4:])
    assert np.allclose(_render(write, "", near_first)[both], b[both])
    painted = _render(write, "  passes: {ForwardLit: {zwrite: false}}\n", near_first)
    assert np.allclose(painted[both], a[both])


def test_the_preview_honours_the_colour_mask(write):
    default = _render(write, "")
    red = _render(write, "  color_mask: R\n")
    covered = default.sum(-1) > 0
    assert covered.sum() > 100
    assert np.allclose(red[..., 0], default[..., 0])
    assert np.abs(red[covered][:, 1:]).max() == 0.0  # green and blue kept the background
    none = _render(write, "  color_mask: 0\n")
    assert np.abs(none).max() == 0.0


def test_the_preview_honours_the_stencil(write):
    only_a, only_b, both, a, b = _masks(write)
    # Each card writes 1 where it draws; the second (near) card draws only where none did.
    masked = _render(write, "  stencil: {ref: 1, comp: not_equal, pass: replace}\n")
    assert np.allclose(masked[both], a[both])  # B is kept out of A's pixels despite being nearer
    assert np.allclose(masked[only_b], b[only_b]) and np.allclose(masked[only_a], a[only_a])
    # The buffer is cleared to 0: Equal 1 passes nowhere, Equal 0 everywhere.
    assert np.abs(_render(write, "  stencil: {ref: 1, comp: equal}\n")).max() == 0.0
    assert np.allclose(_render(write, "  stencil: {ref: 0, comp: equal}\n"), _render(write, ""))
    # A read mask of 0 makes every Equal compare 0 == 0.
    assert np.allclose(_render(write, "  stencil: {ref: 1, read_mask: 0, comp: equal}\n"), _render(write, ""))


def test_the_preview_honours_the_depth_offset(write):
    """Offset pushes the far card's depth towards the camera past the near one: it wins."""
    only_a, only_b, both, a, b = _masks(write)
    pulled = _render(write, "  offset: [0, -400000]\n")  # units of the depth buffer's resolution
    assert np.allclose(pulled[both], a[both])
    assert np.allclose(_render(write, "  offset: [0, 0]\n")[both], b[both])


SHADOW_SCENE = """\
customlit_scene: 1
mesh:
  - {type: sphere, radius: 0.5, translate: [0, 1.0, 0]}
  - {type: plane, size: 4, translate: [0, 0, 0]}
ground: false
camera: {position: [0, 3.2, 3.2], target: [0, 0.3, 0], fov: 40}
lights:
  - {type: directional, intensity: 2.5, direction: [0.1, -1.0, 0.05], shadows: hard,
     shadow: {resolution: 512, depth_bits: 24, bias: [1.0, 1.0], distance: 8}}
background: [0, 0, 0]
"""


def test_receive_shadows_off_removes_the_shadowing(write):
    lit = _render(write, "", SHADOW_SCENE)
    unshadowed = _render(write, "", SHADOW_SCENE, keywords=frozenset())  # no shadow keyword at all
    off = _render(write, "  receive_shadows: false\n", SHADOW_SCENE)
    assert np.abs(lit - unshadowed).max() > 0.1  # the sphere shadows the plane (and itself)
    assert np.abs(off - unshadowed).max() < 1e-6


def test_cast_shadows_off_casts_no_shadow(write):
    unshadowed = _render(write, "", SHADOW_SCENE, keywords=frozenset())
    off = _render(write, "  cast_shadows: false\n", SHADOW_SCENE)
    assert np.abs(off - unshadowed).max() < 1e-6


def test_the_preview_names_what_it_ignores(write, run_cli, tmp_path):
    scene = write("scene.yaml", CARDS)
    g = write("g.yaml", HEAD + "surface:\n  alpha_clip: true\n  alpha_to_mask: true\n"
                              "  passes: {DepthOnly: {zwrite: false}}\n" + INPUTS)
    code, out, err = run_cli("preview", g, "--scene", scene, "--size", "16", "16", "--out", tmp_path / "p.png")
    assert code == 0, out + err
    notes = [ln for ln in out.splitlines() if "note:" in ln]
    assert notes == [f"{g}: note: the preview ignores alpha_to_mask (the preview renders without MSAA); the state "
                     "of surface.passes DepthOnly (it draws ForwardLit, and shadow maps with the casters' own depth "
                     "state)"]
    plain = write("p.yaml", HEAD + INPUTS)
    code, out, err = run_cli("preview", plain, "--scene", scene, "--size", "16", "16", "--out", tmp_path / "q.png")
    assert code == 0 and "note:" not in out


def test_an_explicit_queue_orders_the_preview_draws(write):
    """Without a queue: opaque first, blended back to front (today's order). With one: by queue
    number (Background before the rest, Overlay+1 after the Transparent ones), back to front
    within Unity's transparent range (queues after 2500)."""
    from customlit.render.preview import draw_order

    class S:
        def __init__(self, queue, transparent):
            self.queue, self.transparent, self.alpha_clip = queue, transparent, False

    class G:
        def __init__(self, s):
            self.graph = type("Gr", (), {"surface": s})()

    class M:
        def __init__(self, z):
            self.positions = np.array([[0.0, 0.0, z], [0.1, 0.1, z]])

    near, far = (G(S(None, True)), M(1.0), None), (G(S(None, True)), M(-1.0), None)
    cam = np.array([0.0, 0.0, 5.0])
    assert draw_order([near, far], cam) == [far, near]
    background = (G(S("Background", False)), M(0.0), None)
    assert draw_order([near, far, background], cam) == [background, far, near]
    overlay = (G(S("Overlay+1", True)), M(3.0), None)
    assert draw_order([overlay, near, far], cam) == [far, near, overlay]


def test_the_json_schema_takes_the_render_state_and_refuses_what_the_loader_refuses():
    import jsonschema
    import yaml

    from customlit.graph.json_schema import json_schema

    schema = json_schema()
    jsonschema.Draft7Validator.check_schema(schema)
    v = jsonschema.Draft7Validator(schema)
    assert [e.message for e in v.iter_errors(yaml.safe_load(FULL))] == []
    assert [e.message for e in v.iter_errors(yaml.safe_load(HEAD + "surface: {queue: 2600, color_mask: 0}\n"))] == []
    # (A queue's sum past 5000 and a stencil mixing both-face and per-face keys are the loader's alone.)
    for surface, _line, _col, _message in [b for i, b in enumerate(BAD[:9]) if i not in (5, 7)]:
        assert list(v.iter_errors(yaml.safe_load(HEAD + "surface:\n" + surface + INPUTS))), surface


WARNINGS = [
    ("  blend: alpha\n  zwrite: true\n", 6, 11, "zwrite: true with blend: alpha: the blended surface hides"),
    ("  blend: additive\n  queue: Geometry+10\n", 6, 10, "queue Geometry+10 is in URP's opaque range (up to 2500) "
     "but blend is additive"),
    ("  stencil: {write_mask: 0, pass: replace, zfail: zero}\n", 5, 12,
     "surface.stencil has write_mask: 0, so its zero, replace operations write nothing"),
    ("  passes: {DepthOnly: {stencil: {write_mask: 0, front: {fail: invert}, back: {}}}}\n", 5, 33,
     "surface.passes.DepthOnly.stencil has write_mask: 0, so its invert operations write nothing"),
]


@pytest.mark.parametrize("surface, line, col, message", WARNINGS, ids=[w[3][:30] for w in WARNINGS])
def test_render_state_that_draws_wrongly_is_a_positioned_warning(write, run_cli, tmp_path, surface, line, col,
                                                                 message):
    path = write("warn.yaml", HEAD + "surface:\n" + surface + INPUTS)
    code, out, err = run_cli("build", path, "--out", tmp_path / "out")
    assert code == 0 and f"{path}:{line}:{col}: warning: {message}" in err, err
    code, out, err = run_cli("build", path, "--out", tmp_path / "strict", "--werror")
    assert code == 2 and not (tmp_path / "strict").exists()


def test_blend_without_an_explicit_zwrite_does_not_warn(write, run_cli, tmp_path):
    path = write("b.yaml", HEAD + "surface: {blend: alpha, queue: Transparent+1}\n" + INPUTS)
    code, out, err = run_cli("build", path, "--out", tmp_path / "out", "--werror")
    assert code == 0 and "warning" not in err, err


def test_a_motion_vector_override_under_urp14_is_a_warning(write, run_cli, tmp_path):
    path = write("mv.yaml", HEAD + "surface:\n  passes:\n    MotionVectors: {ztest: always}\n" + INPUTS)
    code, out, err = run_cli("build", path, "--out", tmp_path / "a", "--profile", "urp14")
    assert code == 0 and f"{path}:6:5: warning: surface.passes.MotionVectors sets the state of a pass profile " \
        "urp14 does not have (URP 14.0.11's Lit has no MotionVectors pass), so it changes nothing" in err, err
    code, out, err = run_cli("build", path, "--out", tmp_path / "b", "--werror")  # urp17: the pass takes it
    assert code == 0 and "warning" not in err, err
    assert "ZTest Always" in _pass_head((tmp_path / "b" / "State.shader").read_text(), "MotionVectors")


def test_the_debug_shadow_channel_follows_receive_shadows(write):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.render.preview import Renderer, scene_keywords
    from customlit.render.scene_yaml import load_scene

    sc = load_scene(write("scene.yaml", SHADOW_SCENE))
    renderer = Renderer(sc, SIZE)
    shadow = {}
    for name, surface in (("on", ""), ("off", "surface: {receive_shadows: false}\n")):
        cg = compile_graph(load_graph(str(write(f"{name}.yaml", HEAD + surface + INPUTS))))
        shadow[name], _pos = renderer.render_debug(cg, scene_keywords(sc), "main_shadow")
    _v, position = renderer.render_debug(cg, scene_keywords(sc), "main_shadow")
    covered = np.abs(position[..., :3]).sum(-1) > 0  # the debug target is cleared to 0
    assert covered.sum() > 100
    assert shadow["on"][..., 0][covered].min() < 0.5  # the sphere's shadow on the plane
    assert np.allclose(shadow["off"][..., 0][covered], 1.0)
