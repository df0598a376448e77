"""A progress bar for the bench's long steps: tqdm's when the ``[bench]`` extra is installed, else
one line per step on stderr (the bench runs without it)."""

from __future__ import annotations

import sys
from collections.abc import Iterable, Iterator


def steps(items: Iterable, what: str, total: int | None = None, quiet: bool = False) -> Iterator:
    """Iterate ``items`` with a bar labelled ``what`` on stderr."""
    items = list(items)
    if quiet:
        yield from items
        return
    try:
        from tqdm import tqdm  # lazy: the [bench] extra; the plain lines below stand in without it
    except ImportError:
        n = len(items)
        for i, item in enumerate(items):
            print(f"{what}: {i + 1}/{n}", file=sys.stderr, flush=True)
            yield item
        return
    yield from tqdm(items, desc=what, total=total or len(items), file=sys.stderr, leave=False)
