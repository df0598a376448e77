"""Output safety: ``build`` never writes outside its --out folder, into a name Windows reserves
or one that differs from another only in case, over a file where a folder should be, or half an
output when it is killed: the earlier build stays byte-identical."""

from __future__ import annotations

import signal
import subprocess
import sys
import time

import pytest
from cli_errors import HEAD, fails_cleanly

from conftest import ROOT
from customlit.errors import CustomLitError

LIT = str(ROOT / "graphs" / "lit.yaml")


def test_out_naming_a_file(run_cli, tmp_path):
    target = tmp_path / "afile"
    target.write_text("keep me", encoding="utf-8")
    code, _, err = run_cli("build", LIT, "--out", target)
    fails_cleanly(code, err, "is a file, not a folder")
    assert target.read_text(encoding="utf-8") == "keep me"


@pytest.mark.parametrize("name,words", [
    ("../escape.shader", "would leave the --out folder"),
    ("/abs/x.shader", "would leave the --out folder"),
    ("Textures/../../x.png", "would leave the --out folder"),
    ("CON.shader", "Windows reserves"),
    ("Textures/nul.png", "Windows reserves"),
    ("a:b.shader", "character Windows cannot store"),
])
def test_output_names_cannot_escape_or_be_reserved(name, words):
    from customlit.cli import check_output_names

    with pytest.raises(CustomLitError, match=words.replace(".", r"\.")):
        check_output_names({name: ""})


def test_reserved_shader_name_is_refused_at_its_line(run_cli, write, tmp_path):
    path = write("g.yaml", HEAD.replace("CustomLit/Hard", "CustomLit/Aux"))
    code, _, err = run_cli("build", path, "--out", tmp_path / "out")
    fails_cleanly(code, err, f"{path}:2:9:", "Windows reserves")


def test_outputs_differing_only_in_case(run_cli, write, tmp_path):
    a = write("a.yaml", HEAD.replace("CustomLit/Hard", "CustomLit/lit"))
    code, _, err = run_cli("build", a, LIT, "--out", tmp_path / "out")
    fails_cleanly(code, err, "differ only in case")
    assert not (tmp_path / "out").exists()


def test_killed_build_leaves_the_previous_output_intact(tmp_path):
    """Kill builds at many points (SIGTERM while compiling or writing, and SIGKILL): every file of
    the earlier build is byte-identical afterwards and no staging file is left behind."""
    out = tmp_path / "out"
    graphs = sorted(str(g) for g in (ROOT / "graphs").glob("*.yaml"))
    cmd = [sys.executable, "-m", "customlit.cli", "build", *graphs, "--guid-namespace", "same", "--out", str(out)]
    subprocess.run(cmd, check=True, capture_output=True)
    before = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    first = dict(before)
    # A different profile writes different bytes, so a partial write would show.
    other = cmd + ["--profile", "urp14"]
    ref = tmp_path / "ref"
    subprocess.run([*cmd[:-1], str(ref), "--profile", "urp14"], check=True, capture_output=True)
    complete = {p.relative_to(ref): p.read_bytes() for p in ref.rglob("*") if p.is_file()}
    for delay, sig in ((0.3, signal.SIGTERM), (0.8, signal.SIGTERM), (1.5, signal.SIGKILL), (0.5, signal.SIGKILL)):
        proc = subprocess.Popen(other, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(delay)
        proc.send_signal(sig)
        proc.wait()
        after = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
        staged = [p for p in after if p.name.startswith(".customlit-")]
        after = {p: b for p, b in after.items() if not p.name.startswith(".customlit-")}
        if proc.returncode == 0 or after == complete:
            # It finished first, or was killed after its last rename (on its way out): the output
            # is now the new build, whole.
            before = after
            continue
        assert after == before, (delay, sig)
        if sig == signal.SIGTERM:
            assert not staged, staged
    # A later build cleans whatever a SIGKILL left.
    subprocess.run(cmd, check=True, capture_output=True)
    assert not list(out.rglob(".customlit-*"))
    assert {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()} == first

