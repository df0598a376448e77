"""Command-line arguments refused before any work: a preview size out of range, a contact sheet
with no graphs to draw, ``check --variants all`` over the variant limit."""

from __future__ import annotations

import pytest
from cli_errors import fails_cleanly

from conftest import ROOT

LIT = str(ROOT / "graphs" / "lit.yaml")
SPHERE = str(ROOT / "scenes" / "sphere.yaml")


@pytest.mark.parametrize("size", [("0", "0"), ("-4", "64"), ("64", "x"), ("99999", "64")])
def test_preview_size_is_checked(run_cli, tmp_path, size, capsys):
    code, _out, err = run_cli("preview", LIT, "--scene", SPHERE, "--out", tmp_path / "x.png", "--size", *size)
    assert code == 64  # a usage error (README's exit codes)
    assert "argument --size" in err
    assert not (tmp_path / "x.png").exists()


def test_sheet_without_graphs_folder(run_cli, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = run_cli("preview", "--sheet", "--scene", SPHERE, "--out", tmp_path / "s.png", "--size", 32, 32)
    fails_cleanly(code, err, "--sheet found no graphs")


def test_check_all_variants_over_the_limit(run_cli):
    code, _, err = run_cli("check", LIT, "--variants", "all")
    fails_cleanly(code, err, "full product", "pairwise")

