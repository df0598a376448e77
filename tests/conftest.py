"""Shared fixtures: paths to the bundled graphs and scenes, and a CLI runner."""

from __future__ import annotations

import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
GRAPHS = sorted((ROOT / "graphs").glob("*.yaml"))
SCENES = sorted((ROOT / "scenes").glob("*.yaml"))


#: The head of a one-error graph, and a CustomFunction graph whose body line ``%s`` carries the
#: error: the fixtures the invalid-graph and body-syntax tables share.
BAD_GRAPH_HEAD = "customlit: 1\nshader: CustomLit/Bad\nlighting: {model: lit}\n"
CF_BODY_GRAPH = """nodes:
  cf:
    type: CustomFunction
    inputs: {X: 1.0}
    outputs: {Out: float}
    body: |
      float a = X;
      %s
      Out = a;
inputs:
  Smoothness: cf
"""


def reverse_keys(obj):
    """``obj`` with every mapping's keys in reverse order, recursively (the key-order tests)."""
    if isinstance(obj, dict):
        return {k: reverse_keys(obj[k]) for k in reversed(list(obj))}
    if isinstance(obj, list):
        return [reverse_keys(v) for v in obj]
    return obj


def one_worker_pool():
    """A glslang worker pool of one process (check_worker.py), closed after its tests, which
    are skipped where glslang's shared library cannot be loaded."""
    from customlit import check_worker

    p = check_worker.Pool(1)
    if not p.available():
        p.close()
        pytest.skip("glslang's shared library is not loadable here")
    yield p
    p.close()


@pytest.fixture
def pool():
    """:func:`one_worker_pool`, per test (a test may crash its worker)."""
    yield from one_worker_pool()


@pytest.fixture
def run_cli(capsys):
    """Run ``customlit ARGS`` in-process; returns (exit code, stdout, stderr)."""
    from customlit.cli import main

    def run(*args: str):
        code = main([str(a) for a in args])
        out = capsys.readouterr()
        return code, out.out, out.err

    return run


@pytest.fixture
def write(tmp_path):
    """Write a text file under tmp_path and return its path."""

    def _write(name: str, text: str) -> pathlib.Path:
        p = tmp_path / name
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text, encoding="utf-8")
        return p

    return _write


def pytest_addoption(parser):
    parser.addoption("--fuzz-long", action="store_true",
                     help="run the fuzz properties (tests/test_fuzz.py) with many more, fresh examples")
    parser.addoption("--every-variant", action="store_true",
                     help="execute every forward variant the scenes keep in both languages "
                          "(tests/test_hlsl_exec_kept.py), not a pairwise-covering subset of them")


def pytest_configure(config):
    os.environ.setdefault("PYTHONHASHSEED", "0")
    if config.getoption("--fuzz-long", default=False):
        os.environ["CUSTOMLIT_FUZZ"] = "long"
