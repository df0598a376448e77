"""The encoding of an input file: a graph saved as UTF-16 or holding a byte that is not UTF-8 is
a positioned error that says how to save it, never a decode traceback."""

from __future__ import annotations

from cli_errors import HEAD, fails_cleanly


def test_utf16_file(run_cli, tmp_path):
    path = tmp_path / "utf16.yaml"
    path.write_bytes(b"\xff\xfe" + HEAD.encode("utf-16-le"))
    code, _, err = run_cli("build", path, "--out", tmp_path / "out")
    fails_cleanly(code, err, f"{path}:1:1:", "UTF-16", "save it as UTF-8")


def test_invalid_utf8_byte_is_located(run_cli, tmp_path):
    path = tmp_path / "latin1.yaml"
    path.write_bytes(HEAD.encode() + "# caf\xe9\n".encode("latin-1"))
    code, _, err = run_cli("build", path, "--out", tmp_path / "out")
    fails_cleanly(code, err, f"{path}:4:6:", "not UTF-8", "0xe9")

