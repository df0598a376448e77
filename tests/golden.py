"""Small expected outputs kept as readable files: ``tests/fixtures/golden/<name>``.

Where a test's expected output is a short, stable text (a generated function, an error with its
notes), the whole text in a file says more than a few substrings of it: a reviewer sees every
line the compiler prints, and a change shows as a diff. (Whole builds stay hashed, in
``tests/test_output_identity.py``.)

A test calls ``assert_golden(name, text)``. When an output is *meant* to change, record the files
again and review the diff before committing it, in a commit of its own:

    python tests/golden.py --record

which runs the tests that use golden files with ``CUSTOMLIT_RECORD_GOLDEN=1`` (each call then writes
its file instead of comparing: a recording run checks nothing) and names the files it changed.
"""

from __future__ import annotations

import difflib
import os
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
GOLDEN = ROOT / "tests" / "fixtures" / "golden"
RECORD = "CUSTOMLIT_RECORD_GOLDEN"


def assert_golden(name: str, text: str) -> None:
    """``text`` is the content of ``fixtures/golden/name`` (a final newline is added if missing)."""
    path = GOLDEN / name
    text = text if text.endswith("\n") else text + "\n"
    if os.environ.get(RECORD) == "1":
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8", newline="\n")
        return
    if not path.is_file():
        pytest.fail(f"no golden file {path.relative_to(ROOT)}: record it with 'python tests/golden.py --record'",
                    pytrace=False)
    want = path.read_text(encoding="utf-8")
    if text != want:
        diff = "".join(difflib.unified_diff(want.splitlines(keepends=True), text.splitlines(keepends=True),
                                            f"golden/{name}", "generated"))
        pytest.fail(f"the output differs from {path.relative_to(ROOT)}:\n{diff}", pytrace=False)


def modules_using_golden_files() -> list[str]:
    """The test modules that call assert_golden: what a recording run must run."""
    return sorted(str(p.relative_to(ROOT)) for p in (ROOT / "tests").glob("test_*.py")
                  if "assert_golden(" in p.read_text(encoding="utf-8"))


def main(argv: list[str]) -> int:
    if argv != ["--record"]:
        print("usage: python tests/golden.py --record", file=sys.stderr)
        return 64
    before = _contents()
    env = dict(os.environ, **{RECORD: "1"})
    cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *modules_using_golden_files()]
    code = subprocess.run(cmd, cwd=ROOT, env=env).returncode
    after = _contents()
    changed = sorted(name for name in after if before.get(name) != after[name])
    print(f"{len(after)} golden files, {len(changed)} changed" + "".join(f"\n  {name}" for name in changed))
    return code


def _contents() -> dict[str, bytes]:
    return {str(p.relative_to(GOLDEN)): p.read_bytes() for p in sorted(GOLDEN.rglob("*")) if p.is_file()}


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
