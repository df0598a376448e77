"""Errors that carry a source position, so every failure names ``file:line:col``.

All user-facing failures (bad YAML, bad graph, bad shading code, bad scene) are
raised as :class:`CustomLitError`; the CLI prints them one per line and exits 2.
Anything else escaping is a bug in customlit, not in the user's input.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class SourcePos:
    """A 1-based position in a source file (a YAML graph, a scene or a shading-subset module)."""

    file: str
    line: int
    col: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.col}"

    def offset(self, line_delta: int, col: int) -> SourcePos:
        """Position of a point inside a string that starts at this position."""
        if line_delta == 0:
            return SourcePos(self.file, self.line, self.col + col - 1)
        return SourcePos(self.file, self.line + line_delta, col)


#: Where a parsed text's (line, column) is in its file: the parser reports positions through it,
#: so an error in a YAML string value points into the YAML.
Origin = Callable[[int, int], SourcePos]


class CustomLitError(ValueError):
    """A problem with the user's input, reported as ``file:line:col: error: message``.

    The one exception type customlit raises for bad input, from the CLI and the Python API alike
    (graphs, scenes, probe samples, options). It is a ``ValueError``, so code that caught the
    ``ValueError`` the probe raised before keeps working. ``pos`` is None where there is no file
    (arrays passed to the Python API); the message then names the argument. ``notes`` are
    (text, position) lines printed after the error, as compilers print ``note:`` lines: an error
    inside a sub-graph file gets one naming the node that uses it."""

    def __init__(self, message: str, pos: SourcePos | None = None, hint: str | None = None):
        super().__init__(message)
        self.message = message
        self.pos = pos
        self.hint = hint
        self.notes: list[tuple[str, SourcePos | None]] = []
        # A run over several graphs reports every graph's error (customlit.build): the first is
        # this one, the rest follow; and the warnings it found before failing, so they are not lost.
        self.others: tuple[CustomLitError, ...] = ()
        self.warnings: tuple[CustomLitWarning, ...] = ()
        self.truncated = False  # more errors than MAX_REPORTED_ERRORS were found

    @property
    def position(self) -> SourcePos | None:
        """Where the error is (None for a bad argument that has no file)."""
        return self.pos

    @property
    def file(self) -> str | None:
        return self.pos.file if self.pos else None

    @property
    def line(self) -> int | None:
        return self.pos.line if self.pos else None

    @property
    def col(self) -> int | None:
        return self.pos.col if self.pos else None

    @property
    def errors(self) -> tuple[CustomLitError, ...]:
        """Every error of the run, this one first (one, unless several graphs were bad)."""
        return (self, *self.others)

    @classmethod
    def of(cls, errors: list[CustomLitError], warnings: list[CustomLitWarning] | tuple[CustomLitWarning, ...] = (),
           truncated: bool = False) -> CustomLitError:
        """One exception for a run's errors (at least one): the first, carrying the others."""
        first = errors[0]
        first.others = tuple(errors[1:])
        first.warnings = tuple(warnings)
        first.truncated = truncated
        return first

    def format_one(self) -> str:
        """This error alone, with its notes: ``file:line:col: error: message (hint)``."""
        where = f"{self.pos}: " if self.pos else ""
        text = f"{where}error: {self.message}"
        if self.hint:
            text += f" ({self.hint})"
        for note, pos in self.notes:
            text += f"\n{pos}: note: {note}" if pos else f"\nnote: {note}"
        return text

    def format(self) -> str:
        """Every error of the run, one per line (each with its notes)."""
        lines = [e.format_one() for e in self.errors]
        if self.truncated:
            lines.append(f"note: stopped after {len(self.errors)} errors")
        return "\n".join(lines)

    def __str__(self) -> str:
        return self.format()


@dataclass(frozen=True)
class CustomLitWarning:
    """Something that builds but is probably not what the author meant (an unused node, a
    truncated vector). Printed to stderr; ``--werror`` makes it fail the build."""

    message: str
    pos: SourcePos | None = None
    hint: str | None = None

    def format(self) -> str:
        where = f"{self.pos}: " if self.pos else ""
        return f"{where}warning: {self.message}" + (f" ({self.hint})" if self.hint else "")


def closest(name: str, candidates: list[str] | tuple[str, ...] | set[str]) -> str | None:
    """The candidate a typo most likely meant, for 'did you mean' hints."""
    import difflib  # lazy: did-you-mean hints only on an error; --help skips difflib

    found = difflib.get_close_matches(name, sorted(candidates), n=1, cutoff=0.6)
    if not found:
        lowered = {c.lower(): c for c in candidates}
        found = difflib.get_close_matches(name.lower(), sorted(lowered), n=1, cutoff=0.6)
        return lowered[found[0]] if found else None
    return found[0]


def did_you_mean(name: str, candidates) -> str | None:
    match = closest(name, candidates)
    return f"did you mean '{match}'?" if match else None
