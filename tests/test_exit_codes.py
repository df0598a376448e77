"""The documented exit codes (README's *Exit codes*, docs/api.md), and the hostile cases that once
ended in a traceback: each ends in one clean ``error:`` line (or, for a closed pipe, quietly) with
its code; paths print as the user typed them, in any locale."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys

import pytest

from conftest import ROOT

LIT = ROOT / "graphs" / "lit.yaml"
BAD = "customlit: 1\nname: B\nshader: T/B\nlighting: nonsense\n"


def _clean(code: int, err: str, expected: int, *words: str) -> str:
    """The run ended with ``expected``, no traceback, and a last line saying ``error:``."""
    assert code == expected, err
    assert "Traceback" not in err, err
    last = err.strip().splitlines()[-1]
    assert "error:" in last, last
    for w in words:
        assert w in last, (w, last)
    return last


def _cli(*args, cwd=None, env=None, **kw) -> subprocess.CompletedProcess:
    """The console script's code path (``python -m customlit`` runs ``cli.entry``)."""
    return subprocess.run([sys.executable, "-m", "customlit", *map(str, args)], capture_output=True, cwd=cwd,
                          env={**os.environ, **(env or {})}, **kw)


def test_documented_table_matches_the_code():
    from customlit import cli

    table = {"0": cli.EXIT_OK, "1": cli.EXIT_CHECK_FAILED, "2": cli.EXIT_BAD_INPUT, "64": cli.EXIT_USAGE,
             "70": cli.EXIT_INTERNAL, "130": cli.EXIT_INTERRUPTED, "141": cli.EXIT_BROKEN_PIPE}
    assert len(set(table.values())) == len(table)
    for doc in ("README.md", "docs/api.md"):
        text = (ROOT / doc).read_text(encoding="utf-8")
        for code, value in table.items():
            assert int(code) == value
            assert f"| {code} |" in text, (doc, code)


def test_ok_bad_input_and_usage(run_cli, write, tmp_path):
    assert run_cli("build", LIT, "--out", tmp_path / "ok")[0] == 0
    code, _out, err = run_cli("build", write("b.yaml", BAD), "--out", tmp_path / "bad")
    _clean(code, err, 2, "b.yaml:4:")
    code, _out, err = run_cli("build", LIT, "--out", tmp_path / "x", "--no-such-option")
    _clean(code, err, 64, "unrecognized arguments: --no-such-option")
    code, _out, err = run_cli("check", LIT, "--variants", "most")
    _clean(code, err, 64, "invalid choice: 'most'")


def test_check_failed_is_one(run_cli, monkeypatch):
    import customlit.targets.urp as urp
    from customlit.compile.pipeline import profile_passes
    from customlit.defs.urp import DEFAULT_PROFILE

    real = urp.lighting_include
    monkeypatch.setattr(urp, "lighting_include", lambda cg: real(cg) + "#error sabotaged\n")
    code, out, _err = run_cli("check", LIT, "--variants", "default", "--language", "hlsl")
    n = len(profile_passes(DEFAULT_PROFILE))  # one HLSL variant per pass of the default profile
    assert code == 1 and out.strip().endswith(f"{n} variants compiled, {n} failed"), out


@pytest.mark.parametrize(("raised", "expected", "words"), [
    (KeyboardInterrupt, 130, None),
    (RuntimeError("boom"), 70, "internal error"),
])
def test_interrupted_and_internal_error(run_cli, monkeypatch, tmp_path, raised, expected, words):
    import customlit.compile.pipeline as compile_mod

    def fail(*_a, **_k):
        raise raised

    monkeypatch.setattr(compile_mod, "compile_graph", fail)
    code, _out, err = run_cli("build", LIT, "--out", tmp_path / "out")
    assert code == expected, err
    assert err.strip().splitlines()[-1] == "interrupted" if words is None else words in err.strip().splitlines()[-1]
    assert not (tmp_path / "out").exists()


def test_two_bad_graphs_report_both(run_cli, write, tmp_path):
    a, b = write("a.yaml", BAD), write("b.yaml", BAD.replace("name: B", "name: C"))
    code, _out, err = run_cli("build", a, LIT, b, "--out", tmp_path / "out")
    assert code == 2
    errors = [ln for ln in err.splitlines() if ": error: " in ln]
    assert [ln.split(":")[0] for ln in errors] == [str(a), str(b)]
    assert not (tmp_path / "out").exists()
    code, _out, err = run_cli("variants", a, b)
    assert code == 2 and err.count(": error: ") == 2


def test_an_out_under_a_regular_file_is_a_clean_error(tmp_path):
    (tmp_path / "file.txt").write_text("keep", encoding="utf-8")
    proc = _cli("build", LIT, "--out", "file.txt/out", cwd=tmp_path, text=True)
    last = _clean(proc.returncode, proc.stderr, 2, "--out file.txt/out: cannot write the build there")
    assert "nothing was written" in last
    assert (tmp_path / "file.txt").read_text(encoding="utf-8") == "keep"


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_a_read_only_out_is_a_clean_error(tmp_path):  # pragma: no cover - CI runs as root
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        proc = _cli("build", LIT, "--out", ro / "out", text=True)
        _clean(proc.returncode, proc.stderr, 2, "Permission denied")
    finally:
        ro.chmod(0o700)


def test_an_unwritable_junit_is_a_clean_error(run_cli, tmp_path):
    (tmp_path / "file.txt").write_text("keep", encoding="utf-8")
    code, _out, err = run_cli("check", LIT, "--variants", "default", "--language", "glsl", "--junit",
                              tmp_path / "file.txt" / "r.xml")
    _clean(code, err, 2, "--junit")


def test_a_closed_stdout_ends_quietly():
    """Output into a reader that has gone (``customlit build -v ... | head``): exit 141, no traceback."""
    import tempfile

    with tempfile.TemporaryDirectory() as out:
        proc = subprocess.Popen([sys.executable, "-m", "customlit", "build", "-v", str(ROOT / "graphs"), "--out", out],
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        proc.stdout.close()  # before the build prints anything
        err = proc.stderr.read().decode()
        assert proc.wait(timeout=120) == 141, err
    assert "Traceback" not in err and "BrokenPipe" not in err, err


def test_a_closed_stdout_through_head():
    """The same through a shell pipe; the build itself completes (nothing half-written)."""
    import tempfile

    with tempfile.TemporaryDirectory() as out:
        cmd = f"{sys.executable} -m customlit build -v {ROOT / 'graphs'} --out {out} 2>&1 | head -c 1; echo"
        proc = subprocess.run(["bash", "-c", cmd], capture_output=True, text=True)
        assert "Traceback" not in proc.stdout + proc.stderr
        assert os.path.isfile(os.path.join(out, "Lit.shader"))


def test_a_folder_and_a_sub_graph_passed_as_graphs(tmp_path):
    folder = tmp_path / "mats"
    folder.mkdir()
    shutil.copy(LIT, folder / "lit.yaml")
    shutil.copy(ROOT / "graphs" / "subgraphs" / "rim_light.yaml", folder / "rim_light.yaml")
    proc = _cli("build", "mats", "--out", "out", cwd=tmp_path, text=True)
    assert proc.returncode == 0, proc.stderr
    assert "mats/rim_light.yaml:4:1: note: skipped: a sub-graph file" in proc.stderr
    assert proc.stdout.startswith("built 1 graph(s) into out:")
    proc = _cli("build", "mats/rim_light.yaml", "--out", "out2", cwd=tmp_path, text=True)
    _clean(proc.returncode, proc.stderr, 2, "mats/rim_light.yaml:4:1: error: this is a sub-graph file")
    assert not (tmp_path / "out2").exists()
    (tmp_path / "empty").mkdir()
    proc = _cli("build", "empty", "--out", "out3", cwd=tmp_path, text=True)
    _clean(proc.returncode, proc.stderr, 2, "empty:1:1: error: the folder holds no .yaml graph files")


@pytest.mark.parametrize("env", [{"LC_ALL": "C"}, {"LC_ALL": "C", "PYTHONUTF8": "0", "PYTHONCOERCECLOCALE": "0"},
                                 {"LC_ALL": "C.UTF-8"}])
def test_non_ascii_relative_paths_print_as_typed_in_any_locale(tmp_path, env):
    folder = tmp_path / "matériaux"
    folder.mkdir()
    (folder / "bad.yaml").write_text(BAD, encoding="utf-8")
    shutil.copy(LIT, folder / "éclat.yaml")
    rel = os.path.join("matériaux", "bad.yaml").encode("utf-8")
    proc = subprocess.run([sys.executable.encode(), b"-m", b"customlit", b"build", rel, b"--out", b"out"],
                          capture_output=True, cwd=tmp_path, env={**os.environ, **env})
    assert proc.returncode == 2, proc.stderr
    assert b"Traceback" not in proc.stderr
    assert proc.stderr.strip().splitlines()[-1].startswith(rel + b":4:"), proc.stderr
    good = os.path.join("matériaux", "éclat.yaml").encode("utf-8")
    proc = subprocess.run([sys.executable.encode(), b"-m", b"customlit", b"build", good, b"--out", b"sortie"],
                          capture_output=True, cwd=tmp_path, env={**os.environ, **env})
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith(b"built 1 graph(s) into sortie:"), proc.stdout
    # The graph's file name is in the header; the bytes do not depend on the locale.
    assert "from éclat.yaml".encode() in (tmp_path / "sortie" / "Lit.shader").read_bytes()
