"""The light commands stay light: `customlit --help` and a cached `customlit build` load none of the
heavy packages, so an import hoisted to the top of a low-layer module cannot quietly make them
slower (the imports that must stay inside functions for this say so with ``# lazy: <reason>``)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

from conftest import ROOT

# What each command may not import: the GL stack, the parser generator (a cached build parses
# nothing), the charts, the schedulers and the web stack. numpy is allowed in a build: its scene
# reader loads it today.
HEAVY = ("moderngl", "lark", "matplotlib", "dask", "distributed", "starlette", "uvicorn", "MaterialX")

_PROBE = """
import json, sys
from customlit.cli import main
try:
    main(sys.argv[2:])
except SystemExit:
    pass
with open(sys.argv[1], "w") as f:
    names = {m.split(".")[0] for m in sys.modules} | {m for m in sys.modules if m.startswith("customlit.")}
    json.dump(sorted(names), f)
"""


def _imported(tmp_path, *argv: str) -> set[str]:
    out = tmp_path / "modules.json"
    env = {**os.environ, "XDG_CACHE_HOME": str(tmp_path / "cache")}
    subprocess.run([sys.executable, "-c", _PROBE, str(out), *argv], check=True, capture_output=True, env=env,
                   cwd=ROOT)
    return set(json.loads(out.read_text(encoding="utf-8")))


def test_help_loads_neither_the_compiler_nor_a_heavy_package(tmp_path):
    for argv in (["--help"], ["check", "--help"], ["build", "--help"]):
        loaded = _imported(tmp_path, *argv)
        assert not loaded & {*HEAVY, "numpy"}, (argv, sorted(loaded & {*HEAVY, "numpy"}))
        assert not {m for m in loaded if m.startswith(("customlit.render.", "customlit.compile.", "customlit.ir."))}


def test_a_cached_build_loads_no_heavy_package_and_no_glsl_emitter(tmp_path):
    argv = ("build", str(ROOT / "graphs" / "lit.yaml"), "--out", str(tmp_path / "out"))
    _imported(tmp_path, *argv)  # fills the disk cache
    loaded = _imported(tmp_path, *argv)
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))
    assert not loaded & {"customlit.emit.glsl", "customlit.targets.glsl", "customlit.render.tonemap",
                         "customlit.lang.lark_ast", "customlit.ir.subgraph"}
