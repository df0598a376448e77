"""Keyword lines per pass, counts, scene stripping and covering sets."""

from __future__ import annotations

from itertools import combinations

from conftest import GRAPHS, ROOT
from customlit.compile.pipeline import compile_graph
from customlit.defs.urp import variant_count
from customlit.graph.loader import load_graph
from customlit.render.scene_yaml import load_scene
from customlit.targets.variants import _choices, each_value, pairwise, pass_keyword_lines

LIT = compile_graph(load_graph(str(next(g for g in GRAPHS if g.name == "lit.yaml"))))


def _value_of(variant, values):
    hit = [v for v in values if v in variant]
    return hit[0] if hit else "_"


def test_pairwise_covers_every_pair_of_values():
    lines = pass_keyword_lines(LIT, "ForwardLit")
    choices = _choices(lines)
    variants = pairwise(lines)
    seen = {(i, _value_of(v, choices[i]), j, _value_of(v, choices[j]))
            for v in variants for i, j in combinations(range(len(choices)), 2)}
    want = {(i, a, j, b) for i, j in combinations(range(len(choices)), 2) for a in choices[i] for b in choices[j]}
    assert want <= seen
    # A covering set is far smaller than the product.
    assert len(variants) < 40 < variant_count(lines)


def test_each_value_appears():
    lines = pass_keyword_lines(LIT, "ForwardLit")
    got = set().union(*each_value(lines))
    assert got == {v for c in _choices(lines) for v in c if v != "_"}


def test_scene_profile_keeps_only_what_the_scene_uses():
    scene = load_scene(str(ROOT / "scenes" / "sphere.yaml"))
    full = pass_keyword_lines(LIT, "ForwardLit")
    kept = pass_keyword_lines(LIT, "ForwardLit", scene.features())
    assert variant_count(kept) < variant_count(full)
    flat = {v for ln in kept for v in ln.values}
    assert "_MAIN_LIGHT_SHADOWS" in flat and "LIGHTMAP_ON" not in flat and "_ADDITIONAL_LIGHTS" not in flat


def test_forward_product_is_reported_per_stage(run_cli):
    code, out, _ = run_cli("variants", str(ROOT / "graphs" / "lit.yaml"))
    assert code == 0
    line = next(ln for ln in out.splitlines() if "ForwardLit" in ln)
    lines = pass_keyword_lines(LIT, "ForwardLit")
    assert f"{variant_count(lines):,}" in line
    assert f"fragment {variant_count(lines, 'fragment')}" in line
