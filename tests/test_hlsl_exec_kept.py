"""Issue 21 item 1: the shipped HLSL and the GLSL agree within 1e-5 relative on every pixel of
every forward variant the scenes in scenes/ keep, for every sample graph, shadows included.

A graph keeps up to a few hundred forward variants over the eight scenes (keyword.yaml: 312),
each two program compilations, so the default run executes a subset that covers every pair of
keyword states the kept variants contain (each variant under the first scene that keeps it);
``pytest --every-variant`` executes all of them (about 3 s a variant on 2 cores)."""

from __future__ import annotations

import concurrent.futures
import itertools
import multiprocessing

import pytest

from conftest import ROOT
from customlit.errors import CustomLitError
from customlit.render import probe as probe_module
from customlit.render.execute import checked_forward_variants, render_forward_variant
from customlit.render.hlsl_exec import REL, compare_frames, spirv_cross

pytestmark = pytest.mark.skipif(spirv_cross() is None, reason="spirv-cross is not installed "
                                "(apt-get install spirv-cross; .ci/run installs it)")

SIZE = (24, 24)
GRAPHS = sorted(p.name for p in (ROOT / "graphs").glob("*.yaml"))
SCENES = sorted(p.stem for p in (ROOT / "scenes").glob("*.yaml"))


def _states(variant: frozenset[str], keywords: frozenset[str]) -> set[tuple]:
    """The pairs of keyword states (on or off) one variant holds."""
    states = sorted((k, k in variant) for k in keywords)
    return set(itertools.combinations(states, 2)) | {(s,) for s in states}


def pairwise_cover(variants: list[frozenset[str]]) -> list[frozenset[str]]:
    """A subset of ``variants`` holding every pair of keyword states any of them holds (greedy:
    the variant that adds most uncovered pairs first, ties by order)."""
    keywords = frozenset().union(*variants) if variants else frozenset()
    held = {v: _states(v, keywords) for v in variants}
    todo = set().union(*held.values()) if held else set()
    chosen = []
    while todo:
        best = max(variants, key=lambda v: len(held[v] & todo))
        chosen.append(best)
        todo -= held[best]
    return chosen


def test_pairwise_cover_holds_every_pair():
    vs = [frozenset(c) for n in range(4) for c in itertools.combinations("ABC", n)]
    cover = pairwise_cover(vs)
    assert len(cover) < len(vs)
    assert set().union(*(_states(v, frozenset("ABC")) for v in cover)) == \
        set().union(*(_states(v, frozenset("ABC")) for v in vs))


def _renderers():
    """(scene, GLSL renderer, HLSL renderer) per scene, shared by the variants drawn under it."""
    from customlit.render.preview import Renderer
    from customlit.render.scene_yaml import load_scene

    cache = {}

    def get(scene: str):
        if scene not in cache:
            s = load_scene(str(ROOT / "scenes" / f"{scene}.yaml"))
            cache[scene] = (s, [Renderer(s, SIZE, "glsl"), Renderer(s, SIZE, "hlsl")])
        return cache[scene]
    return get


def _kept(cg, renderers) -> tuple[dict[frozenset[str], str], set[str]]:
    """Every forward variant a scene keeps, with the first scene that keeps it; the material's
    own keywords. A scene that contradicts the graph (skin's deep scattering under a scene
    without main-light shadows) keeps nothing: building against it is an error."""
    first: dict[frozenset[str], str] = {}
    own: set[str] = set()
    for scene in SCENES:
        try:
            variants, own = checked_forward_variants(cg, renderers(scene)[0], "scene")
        except CustomLitError:
            continue
        for v in variants:
            first.setdefault(frozenset(v), scene)
    return first, own


def _worst(graph: str, every: bool) -> tuple[int, list[tuple]]:
    """(kept variant count, (max relative difference, differing pixels, scene, keywords) per
    executed variant) of one graph."""
    renderers = _renderers()
    cg = probe_module._compiled(str(ROOT / "graphs" / graph))[1]
    first, own = _kept(cg, renderers)
    chosen = list(first) if every else pairwise_cover(list(first))
    worst = []
    for kws in chosen:
        _scene, pair = renderers(first[kws])
        max_rel, _identical, differing = compare_frames(*render_forward_variant(pair, cg, kws, own))
        worst.append((max_rel, differing, first[kws], " ".join(sorted(kws)) or "default"))
    return len(first), worst


@pytest.mark.parametrize("graph", GRAPHS)
def test_hlsl_and_glsl_agree_on_the_kept_variants(request, graph):
    # Each graph draws in a process of its own: llvmpipe keeps every linked program's machine
    # code in the process's one GL context (about 8-15 MB each, even once released), and a
    # graph's hundred-odd variants in two languages would otherwise stay in the suite's memory.
    every = request.config.getoption("--every-variant", default=False)
    spawn = multiprocessing.get_context("spawn")
    with concurrent.futures.ProcessPoolExecutor(max_workers=1, mp_context=spawn) as pool:
        kept, worst = pool.submit(_worst, graph, every).result()
    assert kept, graph
    chosen = worst
    bad = [w for w in worst if w[0] > REL]
    assert not bad, f"{graph}: {len(bad)} of {len(chosen)} kept variants beyond {REL:g}: {sorted(bad)[-3:]}"
