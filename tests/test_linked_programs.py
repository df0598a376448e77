"""The preview links each distinct pass program once, by its text: a save that recompiles the
graph without changing a pass reuses that pass's program, and a changed pass gets its own
(never a freed graph's program whose id() the new graph happens to reuse)."""

from __future__ import annotations

import os

from customlit.compile.pipeline import compile_graph
from customlit.graph.loader import load_graph, load_graph_text
from customlit.render.preview import Renderer, scene_keywords
from customlit.render.scene_yaml import load_scene

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
UNLIT = os.path.join(ROOT, "graphs", "unlit.yaml")


def test_unchanged_passes_are_reused_and_changed_ones_relinked():
    scene = load_scene(os.path.join(ROOT, "scenes", "sphere.yaml"))
    r = Renderer(scene, (32, 32))
    keywords = scene_keywords(scene)
    first = compile_graph(load_graph(UNLIT))
    a = r.render(first, keywords)
    before = {k[1]: p for k, p in r._programs.items() if k[0] == id(first)}
    same = compile_graph(load_graph(UNLIT))  # a save that changed nothing: a new graph, the same code
    b = r.render(same, keywords)
    again = {k[1]: p for k, p in r._programs.items() if k[0] == id(same)}
    assert again and all(again[n] is before[n] for n in again)
    assert (a.hdr == b.hdr).all()

    text = open(UNLIT).read().replace("Edge: 0.25", "Edge: 0.75")
    edited = compile_graph(load_graph_text(text, UNLIT))
    c = r.render(edited, keywords)
    changed = {k[1]: p for k, p in r._programs.items() if k[0] == id(edited)}
    assert changed["ForwardLit"] is not before["ForwardLit"]
    assert not (c.hdr == a.hdr).all()  # the edit is what is drawn
