"""A compiler that crashes on a variant fails that variant with a line saying so; the check run
itself (and every other variant) goes on (issue 22, item 4)."""

from __future__ import annotations

import importlib
import os
import stat

import pytest

from customlit.api import check
from customlit.bench.scale import chain_graph
from customlit.tools import locate

REAL, LIB = locate("glslangValidator")
# By module path: the package exports a function named check, which hides the module.
check_module = importlib.import_module("customlit.check")
distinct_module = importlib.import_module("customlit.check_distinct")
worker_module = importlib.import_module("customlit.check_worker")


@pytest.fixture
def crashing_glslang(tmp_path, monkeypatch):
    """A glslangValidator that dies on SIGSEGV compiling any file marked CRASHME (preprocessing
    passes through, so the distinct-program step sees the variant) and runs the real one otherwise."""
    fake = tmp_path / "glslangValidator"
    fake.write_text(f"""#!/bin/sh
case " $* " in *" -E "*) exec "{REAL}" "$@";; esac
for a in "$@"; do
  if [ -f "$a" ] && grep -q CRASHME "$a"; then kill -SEGV $$; fi
done
exec "{REAL}" "$@"
""")
    fake.chmod(fake.stat().st_mode | stat.S_IXUSR)
    monkeypatch.setattr(check_module, "glslang", lambda: str(fake))
    monkeypatch.setattr(distinct_module, "locate", lambda name: (str(fake), LIB))
    # The command-line path (no in-process glslang workers, which test_check_worker.py crashes),
    # with a result cache of its own (another run's verdicts would skip the marked programs).
    monkeypatch.setattr(worker_module, "pool", lambda size: None)
    monkeypatch.setenv("CUSTOMLIT_CACHE_DIR", str(tmp_path / "cache"))
    return fake


def test_a_crashing_compiler_fails_the_variant_not_the_run(tmp_path, crashing_glslang):
    text = chain_graph(3).replace('"uv0.x"', '"uv0.x + CRASHME_ONE"')
    text = text.replace("nodes:", "properties:\n  CRASHME_ONE: {type: float, default: 0.0}\nnodes:")
    path = tmp_path / "crash.yaml"
    path.write_text(text)
    result = check(str(path), variants="default", language="glsl")
    failed = [r for r in result.results if not r.ok]
    assert failed, "the marked programs must fail"
    assert all("crashed (SIGSEGV)" in (r.message or "") for r in failed), [r.message for r in failed]
    assert os.path.basename(str(crashing_glslang)) in failed[0].message
