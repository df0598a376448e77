"""The on-disk compiler cache: entries are reused, a damaged or unwritable cache only costs the
rebuild, an empty CUSTOMLIT_CACHE_DIR turns it off, and a fresh process builds from it."""

from __future__ import annotations

import os
import pathlib
import subprocess
import sys

from customlit.lang import diskcache

ROOT = pathlib.Path(__file__).resolve().parent.parent


def _counting():
    calls = []

    def build():
        calls.append(1)
        return {"value": len(calls)}

    return build, calls


def test_an_entry_is_built_once_and_reused(tmp_path, monkeypatch):
    monkeypatch.setenv("CUSTOMLIT_CACHE_DIR", str(tmp_path))
    build, calls = _counting()
    assert diskcache.cached("test", "some text", build) == {"value": 1}
    assert diskcache.cached("test", "some text", build) == {"value": 1}
    assert len(calls) == 1
    assert diskcache.cached("test", "other text", build) == {"value": 2}  # another text, another entry
    assert len(list(tmp_path.iterdir())) == 2


def test_a_damaged_entry_is_rebuilt(tmp_path, monkeypatch):
    monkeypatch.setenv("CUSTOMLIT_CACHE_DIR", str(tmp_path))
    build, calls = _counting()
    diskcache.cached("test", "t", build)
    (tmp_path / diskcache.entry_name("test", "t")).write_bytes(b"not a pickle")
    assert diskcache.cached("test", "t", build) == {"value": 2}
    assert diskcache.cached("test", "t", build) == {"value": 2}  # and stored again, whole


def test_an_unwritable_or_disabled_cache_still_builds(tmp_path, monkeypatch):
    blocked = tmp_path / "file"
    blocked.write_text("a file where the cache folder would be")
    monkeypatch.setenv("CUSTOMLIT_CACHE_DIR", str(blocked / "cache"))
    build, calls = _counting()
    assert diskcache.cached("test", "t", build) == {"value": 1}
    monkeypatch.setenv("CUSTOMLIT_CACHE_DIR", "")
    assert diskcache.cache_dir() is None
    assert diskcache.cached("test", "t", build) == {"value": 2}


def test_builds_with_an_empty_and_a_filled_cache_write_the_same_bytes(tmp_path):
    env = dict(os.environ, CUSTOMLIT_CACHE_DIR=str(tmp_path / "cache"))
    outs = []
    for run in ("first", "second"):
        out = tmp_path / run
        subprocess.run([sys.executable, "-m", "customlit", "build", str(ROOT / "graphs" / "lit.yaml"),
                        "--target", "glsl", "--out", str(out)], check=True, capture_output=True, env=env)
        outs.append({p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()})
    assert outs[0] == outs[1] and outs[0]
    names = {p.name.split("-")[0] for p in (tmp_path / "cache").iterdir()}
    assert {"grammar", "module", "jinja"} <= names
