"""What the repository's measurement scripts share: where the checkout is, and rewriting the
generated section of a doc between its markers. Run the scripts from the repository root as
modules (``python -m bench.hair``); they measure with the package's instruments
(``customlit.measure``) and write the project's docs and charts, which the wheel never does."""

from __future__ import annotations

import os

from customlit.files import write_file_atomically
from customlit.measure.figures import save_figure

#: The repository root: bench/ lives at its top.
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DOCS = os.path.join(ROOT, "docs")

__all__ = ["DOCS", "ROOT", "doc_path", "replace_between", "save_figure"]


def doc_path(name: str) -> str:
    return os.path.join(DOCS, name)


def replace_between(path: str, begin: str, end: str, text: str) -> None:
    """Replace what lies between the ``begin`` and ``end`` markers of ``path`` with ``text`` (on
    lines of its own), keeping the markers and the prose around them; atomically."""
    with open(path, encoding="utf-8") as f:
        doc = f.read()
    if begin not in doc or end not in doc:
        raise RuntimeError(f"{path} has no {begin} ... {end} section")
    head, rest = doc.split(begin, 1)
    _, tail = rest.split(end, 1)
    write_file_atomically(path, head + begin + "\n" + text + "\n" + end + tail)
