"""Per-material lighting toggles (graph/toggles.py): each drops its keyword values from the
passes (the variant product falls by exactly those lines' factors, computed here from the
profile's declared lines), its code from the lighting include, and still compiles; the preview
draws no additional light when they are off."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

from conftest import ROOT
from customlit.compile.pipeline import PASSES, compile_graph
from customlit.graph.loader import load_graph
from customlit.graph.toggles import removed_keywords
from customlit.render.preview import Renderer, scene_keywords
from customlit.render.scene_yaml import load_scene
from customlit.targets.urp import urp_output
from customlit.targets.variants import count, pass_keyword_lines

LIT = (ROOT / "graphs" / "lit.yaml").read_text()
TOGGLES = {
    "additional_lights: off": ("GetAdditionalLight", "_ADDITIONAL_LIGHTS"),
    "additional_lights: per_vertex": ("defined(_ADDITIONAL_LIGHTS)",),
    "fog: none": ("FOG_LINEAR", "FOG_EXP2"),
    "light_cookies: false": ("_LIGHT_COOKIES",),
    "lightmaps: false": ("LIGHTMAP_ON",),
    "reflection_probes: {blending: false}": ("_REFLECTION_PROBE_BLENDING",),
    "reflection_probes: {box_projection: false}": ("_REFLECTION_PROBE_BOX_PROJECTION",),
}


def _graph(write, toggles: str, name: str = "t.yaml"):
    text = LIT.replace("lighting: {model: lit}", f"lighting: {{model: lit, {toggles}}}" if toggles else
                       "lighting: {model: lit}")
    assert "lighting: {model: lit" in text
    return compile_graph(load_graph(str(write(name, text))))


def _expected_factor(profile, pass_name: str, removed: frozenset[str]) -> Fraction:
    """What the toggle divides the pass's product by, from the profile's declared lines."""
    pp = profile.pass_profile(pass_name)
    f = Fraction(1)
    for line in pp.keywords:
        if line.declares_keywords and set(line.values) & removed:
            f *= Fraction(len(line.values), max(1, len([v for v in line.values if v not in removed])))
    return f


@pytest.mark.parametrize("toggle", sorted(TOGGLES))
def test_each_toggle_divides_the_variants_by_its_lines_and_removes_its_code(write, toggle):
    base, cg = _graph(write, "", "base.yaml"), _graph(write, toggle)
    removed = removed_keywords(cg.graph.lighting.toggles)
    assert removed
    for spec in PASSES:
        before, after = count(pass_keyword_lines(base, spec.name)), count(pass_keyword_lines(cg, spec.name))
        assert Fraction(before, after) == _expected_factor(cg.profile, spec.name, removed), spec.name
    include = urp_output(cg).include
    for text in TOGGLES[toggle]:
        assert text not in include, text
    assert "_ADDITIONAL_LIGHTS" in urp_output(base).include
    shader = urp_output(cg).shader
    declared = {w for ln in shader.splitlines() if "#pragma" in ln for w in ln.split()}
    assert not removed & declared


@pytest.mark.parametrize("toggles", [
    "additional_lights: off, fog: none, light_cookies: false, lightmaps: false, reflection_probes: false",
    "additional_lights: per_vertex, reflection_probes: {box_projection: false}",
])
def test_toggled_graphs_compile_in_both_languages(run_cli, write, toggles):
    g = write("off.yaml", LIT.replace("lighting: {model: lit}", f"lighting: {{model: lit, {toggles}}}"))
    code, out, err = run_cli("check", g, "--variants", "pairwise", "--language", "both")
    assert code == 0 and " 0 failed" in out, out + err


def test_the_preview_draws_no_additional_light_when_they_are_off(write):
    # Without the ground: it is another material, whose additional lights stay on.
    text = (ROOT / "scenes" / "lights.yaml").read_text()
    ground = next(ln for ln in text.splitlines() if ln.startswith("ground:"))
    scene = load_scene(str(write("lights.yaml", text.replace(ground + "\n", ""))))
    kws = scene_keywords(scene)
    assert "_ADDITIONAL_LIGHTS" in kws
    r = Renderer(scene, (64, 64))
    base, off = _graph(write, "", "base.yaml"), _graph(write, "additional_lights: off")
    with_lights = r.render(base, kws).hdr
    without = r.render(base, kws - {"_ADDITIONAL_LIGHTS", "_ADDITIONAL_LIGHTS_VERTEX", "_ADDITIONAL_LIGHT_SHADOWS"}).hdr
    toggled = r.render(off, kws).hdr
    assert np.abs(with_lights - without).max() > 0.05  # the scene's additional lights show
    assert np.abs(toggled - without).max() < 1e-5
    # per_vertex keeps only the vertex-lights variant: drawn as the base graph's under a per-vertex
    # pipeline, and (as Unity picks the off variant of an undeclared keyword) unlit by a per-pixel one.
    per_vertex = _graph(write, "additional_lights: per_vertex", "pv.yaml")
    vertex_kws = (kws - {"_ADDITIONAL_LIGHTS", "_ADDITIONAL_LIGHT_SHADOWS"}) | {"_ADDITIONAL_LIGHTS_VERTEX"}
    vertex_lit = r.render(base, vertex_kws).hdr
    assert np.abs(vertex_lit - without).max() > 0.05
    assert np.abs(r.render(per_vertex, vertex_kws).hdr - vertex_lit).max() < 1e-5
    assert np.abs(r.render(per_vertex, kws).hdr - without).max() < 1e-5


@pytest.mark.parametrize("text, message", [
    ("additional_lights: sometimes", "additional_lights must be one of per_pixel, per_vertex, off"),
    ("fog: linear", "fog must be one of standard, none"),
    ("light_cookies: 3", "light_cookies must be true or false"),
    ("reflection_probes: {blend: false}", "unknown reflection_probes setting 'blend'"),
])
def test_bad_toggles_are_positioned_errors(run_cli, write, text, message):
    g = write("bad.yaml", LIT.replace("lighting: {model: lit}", f"lighting: {{model: lit, {text}}}"))
    code, out, err = run_cli("check", g)
    assert code == 2 and message in err and f"{g}:" in err and "Traceback" not in err, err


def test_lighting_toggles_on_an_unlit_model_warn_but_fog_counts(run_cli, write):
    text = (ROOT / "graphs" / "unlit.yaml").read_text()
    g = write("u.yaml", text.replace("lighting: {model: unlit}",
                                     "lighting: {model: unlit, fog: none, lightmaps: false}"))
    code, out, err = run_cli("check", g, "--werror")
    assert code == 2 and "lighting toggle 'lightmaps' does nothing for the unlit model" in err
    line = next(i for i, ln in enumerate(g.read_text().splitlines(), 1) if ln.startswith("lighting:"))
    assert f"{g}:{line}:{g.read_text().splitlines()[line - 1].index('lightmaps') + 1}: warning:" in err, err
    assert "'fog'" not in err
    cg = compile_graph(load_graph(str(g)))
    assert count(pass_keyword_lines(cg, "ForwardLit")) * 4 == count(
        pass_keyword_lines(compile_graph(load_graph(str(ROOT / "graphs" / "unlit.yaml"))), "ForwardLit"))
