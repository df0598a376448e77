"""The preview's prefiltered environment comes from the compiler cache once computed: the same
arrays as a fresh prefilter, and a changed sky is a new entry, never the old one."""

from __future__ import annotations

import dataclasses
import os

import numpy as np

from customlit.render import env_cache
from customlit.render import environment as envmod


def _same(a: list[np.ndarray], b: list[np.ndarray]) -> bool:
    return len(a) == len(b) and all(x.dtype == y.dtype and np.array_equal(x, y) for x, y in zip(a, b, strict=True))


def test_cached_mips_are_the_computed_ones_and_a_new_sky_is_a_new_entry(tmp_path, monkeypatch):
    monkeypatch.setenv("CUSTOMLIT_CACHE_DIR", str(tmp_path))
    sky = envmod.ProceduralSky()
    fresh = envmod.prefiltered_mips(sky, 16, 3)
    first = env_cache.prefiltered_mips(sky, 16, 3)
    entries = [n for n in os.listdir(tmp_path) if n.startswith("envmips-")]
    assert _same(first, fresh) and len(entries) == 1

    calls = []
    monkeypatch.setattr(envmod, "prefiltered_mips", lambda *a: calls.append(a) or [])
    assert _same(env_cache.prefiltered_mips(sky, 16, 3), fresh) and not calls  # read, not recomputed

    monkeypatch.undo()
    monkeypatch.setenv("CUSTOMLIT_CACHE_DIR", str(tmp_path))
    brighter = dataclasses.replace(sky, intensity=2.0)
    assert _same(env_cache.prefiltered_mips(brighter, 16, 3), envmod.prefiltered_mips(brighter, 16, 3))
    assert not _same(env_cache.prefiltered_mips(brighter, 16, 3), fresh)
    assert len([n for n in os.listdir(tmp_path) if n.startswith("envmips-")]) == 2
