"""The wheel ships the templates, grammar and library modules: a non-editable install works."""

from __future__ import annotations

import subprocess
import sys
import zipfile

from conftest import ROOT


def test_wheel_contains_templates_and_library(tmp_path):
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w",
                    str(tmp_path), str(ROOT)], check=True, capture_output=True)
    wheel = next(tmp_path.glob("customlit-*.whl"))
    names = set(zipfile.ZipFile(wheel).namelist())
    for rel in (ROOT / "templates").rglob("*"):
        if rel.is_file() and "__pycache__" not in rel.parts:
            assert "customlit/templates/" + rel.relative_to(ROOT / "templates").as_posix() in names
    for must in ("customlit/lang/grammar.lark", "customlit/runtime/preview.hlsl", "customlit/lighting/lit.hlsl",
                 "customlit/lighting/lightloop.hlsl"):
        assert must in names
