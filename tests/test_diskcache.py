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


def test_a_build_served_from_the_cache_never_imports_lark(tmp_path):
    """lark (and its tables) load only for a text no earlier process parsed, and the checked
    library is kept too: the second build of a graph runs without lark, and its output is the
    first build's."""
    script = (
        "import sys\n"
        "from customlit.cli import main\n"
        f"code = main(['build', {str(ROOT / 'graphs' / 'lit.yaml')!r}, '--out', sys.argv[1]])\n"
        "print(code, 'lark' in sys.modules)\n"
    )
    env = dict(os.environ, CUSTOMLIT_CACHE_DIR=str(tmp_path / "cache"))
    runs = [subprocess.run([sys.executable, "-c", script, str(tmp_path / f"out{i}")], env=env, capture_output=True,
                           text=True, check=True).stdout.split()[-2:] for i in range(2)]
    assert runs == [["0", "True"], ["0", "False"]]
    kinds = {entry.name.split("-")[0] for entry in (tmp_path / "cache").iterdir()}
    assert {"grammar", "module", "checked"} <= kinds  # the second build loaded the checked library too
    first, second = (sorted(p.read_bytes() for p in (tmp_path / f"out{i}").iterdir()) for i in range(2))
    assert first == second
