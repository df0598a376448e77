"""How a refused input must end through the CLI, shared by the modules that run bad input."""

from __future__ import annotations

#: A minimal lit graph's first three lines, which the refused-input modules extend.
HEAD = "customlit: 1\nshader: CustomLit/Hard\nlighting: {model: lit}\n"


def fails_cleanly(code: int, err: str, *words: str) -> str:
    """Exit 2, no traceback, and every word in the last line of stderr (the error itself, after
    any notes); returns that line so a caller can check more of it."""
    assert code == 2, err
    assert "Traceback" not in err
    last = err.strip().splitlines()[-1]
    for w in words:
        assert w in last, (w, last)
    return last
