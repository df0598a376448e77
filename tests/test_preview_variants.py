"""Which keyword variant the preview compiles: exactly the one Unity would draw for the scene and
the material (issue 7, items 2, 11 and 12)."""

from __future__ import annotations

import re

import numpy as np
import pytest

from conftest import GRAPHS, ROOT, SCENES
from customlit.compile.pipeline import compile_graph
from customlit.graph.loader import load_graph, load_graph_text
from customlit.render.preview import Renderer, scene_keywords
from customlit.render.scene_yaml import load_scene
from customlit.targets.urp import urp_output

# Unity's expansion of the built-in shortcut lines (the documented keyword sets).
_SHORTCUTS = {"multi_compile_fog": {"FOG_LINEAR", "FOG_EXP", "FOG_EXP2"}, "multi_compile_instancing": {"INSTANCING_ON"}}
_PRAGMA = re.compile(r"^\s*#pragma\s+((?:multi_compile|shader_feature)\w*)(.*)$")


def declared_keywords(shader: str) -> dict[str, set[str]]:
    """Pass name -> every keyword the pass's pragma lines declare, read from the .shader text."""
    out: dict[str, set[str]] = {}
    current = None
    for line in shader.splitlines():
        m = re.match(r'^\s*Name\s+"([^"]+)"', line)
        if m:
            current = m.group(1)
            out[current] = set()
            continue
        m = _PRAGMA.match(line)
        if m and current is not None:
            directive, rest = m.group(1), m.group(2).split()
            out[current] |= _SHORTCUTS.get(directive, set()) | {k for k in rest if k != "_"}
    return out


def test_declared_keywords_reader_sees_the_shader_lines():
    shader = urp_output(compile_graph(load_graph(str(ROOT / "graphs" / "hair.yaml")))).shader
    kws = declared_keywords(shader)
    assert {"_MAIN_LIGHT_SHADOWS", "FOG_EXP2", "_MICRO_SHADOW"} <= kws["ForwardLit"]
    assert kws["ShadowCaster"] == {"INSTANCING_ON", "LOD_FADE_CROSSFADE", "_CASTING_PUNCTUAL_LIGHT_SHADOW"}


@pytest.fixture(scope="module")
def sample_graphs():
    return [(path, compile_graph(load_graph(str(path)))) for path in GRAPHS]


_DECLARED: dict[int, dict[str, set[str]]] = {}


@pytest.mark.parametrize("scene_path", SCENES, ids=[p.stem for p in SCENES])
def test_preview_keywords_are_a_subset_of_what_the_shader_declares(scene_path, sample_graphs):
    """For every sample graph under every scene: each program the preview draws (shadow casters and
    forward, the preview's ground included) uses only keywords its pass declares in the .shader."""
    scene = load_scene(str(scene_path))
    r = Renderer(scene, (16, 16))
    for path, cg in sample_graphs:
        frame = r.render(cg, scene_keywords(scene))
        passes = {p for _g, p, _k in frame.variants}
        assert "ForwardLit" in passes
        for g, pass_name, kws in frame.variants:
            if id(g) not in _DECLARED:
                _DECLARED[id(g)] = declared_keywords(urp_output(g).shader)
            declared = _DECLARED[id(g)][pass_name]
            assert kws <= declared, (path.name, scene_path.name, g.graph.name, pass_name, sorted(kws - declared))
        if cg.spec.lit and scene.main_light is not None and scene.main_light.casts_shadows:
            assert frame.keywords & {"_MAIN_LIGHT_SHADOWS", "_MAIN_LIGHT_SHADOWS_CASCADE"}


SHADOWED_UNLIT = """\
customlit: 1
shader: Test/ShadowedUnlit
lighting: {model: unlit}
nodes:
  shade:
    type: CustomFunction
    name: MainShadow
    inputs: {P: positionWS}
    outputs: {Out: float}
    body: |
      Out = GetMainLight(TransformWorldToShadowCoord(P)).shadowAttenuation;
inputs:
  BaseColor: "float3(1.0, 1.0, 1.0) * shade.Out"
"""


def test_unlit_graph_reading_the_main_light_shadow_shows_none_as_in_unity():
    """An unlit .shader declares no _MAIN_LIGHT_SHADOWS, so in Unity GetMainLight's shadow is 1
    everywhere on it: the preview's unlit sphere is uniformly white, while the lit ground still
    shows the sphere's cast shadow."""
    cg = compile_graph(load_graph_text(SHADOWED_UNLIT, "shadowed_unlit.yaml"))
    assert "_MAIN_LIGHT_SHADOWS" not in urp_output(cg).shader
    scene = load_scene(str(ROOT / "scenes" / "shadow_test.yaml"))
    r = Renderer(scene, (96, 96))
    kws = scene_keywords(scene)
    assert "_MAIN_LIGHT_SHADOWS" in kws
    frame = r.render(cg, kws)
    assert frame.keywords == frozenset()
    _n, pos = r.render_debug(cg, frozenset(), "normal")
    sphere = (pos[..., 3] > 0.5) & (pos[..., 1] > 0.45)
    assert sphere.sum() > 200
    np.testing.assert_array_equal(frame.hdr[sphere], 1.0)  # no self-shadowed lower half
    ground_kws = {k for g, p, k in frame.variants if g is not cg and p == "ForwardLit"}
    assert ground_kws == {frozenset({"_MAIN_LIGHT_SHADOWS"})}


def test_micro_shadow_variant_follows_the_material_default_and_the_override(run_cli, tmp_path):
    """_MICRO_SHADOW is the graph's keyword (default: on): --variant _MICRO_SHADOW=off compiles
    the forward pass without it, which brightens the cards (the micro shadow only darkens direct
    light); a graph whose default is off renders like the override."""
    hair_path = ROOT / "graphs" / "hair.yaml"
    text = hair_path.read_text()
    hair = compile_graph(load_graph(str(hair_path)))
    hair_off = compile_graph(load_graph_text(text.replace("default: on}", "default: off}"), str(hair_path)))
    scene = load_scene(str(ROOT / "scenes" / "hair.yaml"))
    r = Renderer(scene, (64, 64))
    kws = scene_keywords(scene)
    on = r.render(hair, kws)
    off = r.render(hair, kws, {"_MICRO_SHADOW": False})
    assert "_MICRO_SHADOW" in on.keywords and "_MICRO_SHADOW" not in off.keywords
    assert (off.hdr >= on.hdr - 1e-6).all()
    assert np.abs(off.hdr - on.hdr).max() > 0.05
    np.testing.assert_array_equal(r.render(hair_off, kws).hdr, off.hdr)
    np.testing.assert_array_equal(r.render(hair_off, kws, {"_MICRO_SHADOW": True}).hdr, on.hdr)
    # The command line: the override reaches the picture.
    a, b = tmp_path / "on.png", tmp_path / "off.png"
    code, out_on, err = run_cli("preview", hair_path, "--scene", ROOT / "scenes" / "hair.yaml", "--out", a,
                                "--size", 48, 48)
    assert code == 0, err
    code, out_off, err = run_cli("preview", hair_path, "--scene", ROOT / "scenes" / "hair.yaml", "--out", b,
                                 "--size", 48, 48, "--variant", "_MICRO_SHADOW=off")
    assert code == 0, err
    assert "_MICRO_SHADOW" in out_on and "_MICRO_SHADOW" not in out_off
    assert a.read_bytes() != b.read_bytes()
