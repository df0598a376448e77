"""The URP stub tree cut down to the functions a graph can reach, for the check's compiles.

Most of what glslang reads for an HLSL variant is the stub tree (templates/urp_stub), and it
parses every function it reads, called or not: ForwardLit's preprocessed text was 52,000
non-blank characters, with 204 stub functions (by name) of which lit's passes can reach 92.
Preprocessing and parsing cost in proportion to the text, so the check (check_distinct.py)
compiles each graph against its own copy of the tree in which the functions its passes cannot
reach are blank lines (so every line keeps its number): 32,000 characters, and an HLSL stage
compiles in about three quarters of the time.

What may be blanked, and why the verdict cannot change:

* Only a whole top-level function definition: a header on lines of its own, whose return type
  begins its first line, then a braced body, nothing else on its first or last line, and the
  preprocessor conditionals inside it balanced. Anything less regular (a header split by
  ``#if`` branches, a one-line ``a() {} b() {}``) is kept. Macros, structs, cbuffers, globals
  and declarations are always kept.
* A function is kept when its name is reachable: named anywhere in the graph's generated files
  (its passes' sources and the lighting include: comments, macro bodies and ``#if`` branches
  not taken count too), in the code the tree always keeps (struct fields, initializers,
  declarations, the functions too irregular to blank), in the body of a macro that is itself
  reachable (a ``##`` paste reaches every function whose name it can form), or in the body of
  a kept function. Every overload and every ``#if`` alternative of a reachable name is kept.
  So every call a pass can make, directly or through a macro, still finds every candidate it
  found before, and a pass's own function that collides with a stub function still collides;
  a blanked function is one nothing can name, and glslang's verdict on a program does not
  depend on a function nothing names.

The one thing the full tree checks that a cut copy does not is the blanked functions
themselves: tests/test_urp_stub.py compiles its programs against the whole tree. And a variant that fails here is
compiled again against the full tree (check.py), so what a failure reports is unchanged.
"""

from __future__ import annotations

import functools
import os
import re
from collections.abc import Iterable
from dataclasses import dataclass

#: An identifier (the name graph of the tree, and check_distinct.py's names of a stage).
IDENT = re.compile(r"[A-Za-z_]\w*")
#: A header's first line: qualifiers, a return type, the function's name and its '('.
_HEAD = re.compile(r"^\s*(?:(?:static|inline|precise|const)\s+)*[A-Za-z_]\w*\s+([A-Za-z_]\w*)\s*\(")
#: How a header ends: its ')' and an optional return semantic (``: SV_Target``). An '=' before
#: the '(' is an initializer, not a header; after it, a default argument.
_HEAD_END = re.compile(r"\)\s*(?::\s*\w+\s*)?$")
_CONDITIONAL_OPEN = ("if", "ifdef", "ifndef")
_DIRECTIVE = re.compile(r"^\s*#\s*(\w+)")
_DEFINE = re.compile(r"^\s*#\s*define\s+([A-Za-z_]\w*)(.*)$", re.S)


@dataclass(frozen=True)
class Span:
    """A blankable function: its name, its first and last line (0-based, inclusive), and the
    identifiers it names."""

    name: str
    first: int
    last: int
    names: frozenset[str]


def code_lines(text: str) -> list[str]:
    """``text``'s lines with comments replaced by spaces (line structure kept), so braces and
    names inside comments count for nothing."""
    out: list[str] = []
    in_block = False
    for line in text.split("\n"):
        chars = []
        i = 0
        while i < len(line):
            if in_block:
                end = line.find("*/", i)
                if end < 0:
                    chars.append(" " * (len(line) - i))
                    i = len(line)
                else:
                    chars.append(" " * (end + 2 - i))
                    i = end + 2
                    in_block = False
                continue
            two = line[i:i + 2]
            if two == "//":
                chars.append(" " * (len(line) - i))
                break
            if two == "/*":
                in_block = True
                continue
            chars.append(line[i])
            i += 1
        out.append("".join(chars))
    return out


def _directive_lines(lines: list[str]) -> list[bool]:
    """Which lines belong to a preprocessor directive (a '#' line and its '\\' continuations)."""
    out = []
    continued = False
    for line in lines:
        is_directive = continued or line.lstrip().startswith("#")
        out.append(is_directive)
        continued = is_directive and line.rstrip().endswith("\\")
    return out


def _balanced(lines: list[str], directive: list[bool], first: int, last: int) -> bool:
    """Whether the conditionals inside lines first..last open and close there, with no
    ``#else``/``#elif``/``#endif`` of an enclosing conditional among them."""
    depth = 0
    for n in range(first, last + 1):
        if not directive[n]:
            continue
        m = _DIRECTIVE.match(lines[n])
        if m is None:
            continue
        word = m.group(1)
        if word in _CONDITIONAL_OPEN:
            depth += 1
        elif word in ("else", "elif", "endif"):
            if depth == 0:
                return False
            if word == "endif":
                depth -= 1
    return depth == 0


def function_spans(text: str) -> list[Span]:
    """Every top-level function definition of ``text`` regular enough to blank (the module
    docstring says which)."""
    lines = code_lines(text)
    directive = _directive_lines(lines)
    spans: list[Span] = []
    depth = 0
    pending: list[tuple[int, str]] = []  # (line, text) since the last terminator
    opened: tuple[int, str] | None = None  # (header's first line, name) of the function being read
    clean_start = True
    for n, line in enumerate(lines):
        if directive[n]:
            if depth == 0:
                pending, clean_start = [], True
            continue
        col = 0
        for i, ch in enumerate(line):
            if ch not in "{};":
                continue
            if depth == 0:
                pending.append((n, line[col:i]))
                if ch == "{":
                    opened = _header(pending, clean_start)
                    depth = 1
                else:
                    clean_start = not line[i + 1:].strip()
                pending = []
            elif ch == "{":
                depth += 1
            elif ch == "}":
                depth -= 1
                if depth == 0:
                    if opened is not None and not line[i + 1:].strip():
                        first, name = opened
                        if _balanced(lines, directive, first, n):
                            body = "\n".join(lines[first:n + 1])
                            spans.append(Span(name, first, n, frozenset(IDENT.findall(body))))
                    opened = None
                    clean_start = not line[i + 1:].strip()
            col = i + 1
        if depth == 0:
            rest = line[col:]
            if rest.strip():
                pending.append((n, rest))
            elif not pending:
                clean_start = True
    return spans


def _header(pending: list[tuple[int, str]], clean_start: bool) -> tuple[int, str] | None:
    """(the header's first line, the function's name) when ``pending``, the text before a
    top-level '{', is a function header that begins its own line, else None."""
    parts = [(n, t) for n, t in pending if t.strip()]
    if not parts or not clean_start:
        return None
    first_line, first_text = parts[0]
    m = _HEAD.match(first_text)
    joined = " ".join(t.strip() for _n, t in parts)
    if m is None or "=" in joined.partition("(")[0] or not _HEAD_END.search(joined):
        return None
    return first_line, m.group(1)


@dataclass(frozen=True)
class Macro:
    """A ``#define``: the names its body uses, and the names it can paste (``##``): a
    function name counts as used when it begins with a ``prefixes`` word or ends with a
    ``suffixes`` one (``CL_StubDOTSLoad_##type`` names ``CL_StubDOTSLoad_float``), and every
    name when both sides of a paste are parameters (``any_name``)."""

    name: str
    names: frozenset[str]
    prefixes: frozenset[str] = frozenset()
    suffixes: frozenset[str] = frozenset()
    any_name: bool = False


_PASTE = re.compile(r"(\w*)\s*##\s*(\w*)")
_PARAMS = re.compile(r"^\(([^)]*)\)")


def macro(name: str, rest: str) -> Macro:
    """The :class:`Macro` of ``#define name rest`` (``rest``: its parameter list, if any, and body)."""
    params: set[str] = set()
    m = _PARAMS.match(rest)  # a function-like macro's '(' follows its name at once
    if m is not None:
        params = {p.strip() for p in m.group(1).split(",")}
        rest = rest[m.end():]
    prefixes, suffixes, any_name = set(), set(), False
    for left, right in _PASTE.findall(rest):
        if left and left not in params:
            prefixes.add(left)
        elif right and right not in params:
            suffixes.add(right)
        else:
            any_name = True
    return Macro(name, frozenset(IDENT.findall(rest)) - params, frozenset(prefixes), frozenset(suffixes), any_name)


@dataclass(frozen=True)
class StubFile:
    """One file of the tree: its text, its blankable functions, the macros it defines and the
    names its other code uses (struct fields, globals, initializers, the functions it keeps)."""

    path: str  # relative to the tree's root, '/'-separated
    text: str
    spans: tuple[Span, ...]
    macros: tuple[Macro, ...]
    outside: frozenset[str]


def _macros_and_code(lines: list[str], skip: set[int]) -> tuple[list[Macro], set[str]]:
    """The ``#define``s among ``lines``, and the names used by the lines that are neither
    directives nor in ``skip``. Other directives (``#if``, ``#include``, ``#error``) name no
    function, so they add nothing."""
    directive = _directive_lines(lines)
    macros: list[Macro] = []
    code: set[str] = set()
    n = 0
    while n < len(lines):
        if not directive[n]:
            if n not in skip:
                code.update(IDENT.findall(lines[n]))
            n += 1
            continue
        end = n
        while end + 1 < len(lines) and directive[end + 1] and lines[end].rstrip().endswith("\\"):
            end += 1
        m = _DEFINE.match("\n".join(lines[n:end + 1]))
        if m is not None:
            macros.append(macro(m.group(1), m.group(2)))
        n = end + 1
    return macros, code


@functools.lru_cache(maxsize=4)
def stub_files(root: str) -> tuple[StubFile, ...]:
    """The tree under ``root`` (its .hlsl files), analysed once per process."""
    out = []
    for folder, dirs, names in sorted(os.walk(root)):
        dirs.sort()
        for name in sorted(names):
            if not name.endswith(".hlsl"):
                continue
            path = os.path.join(folder, name)
            with open(path, encoding="utf-8") as f:
                text = f.read()
            spans = tuple(function_spans(text))
            inside = {n for s in spans for n in range(s.first, s.last + 1)}
            macros, code = _macros_and_code(code_lines(text), inside)
            out.append(StubFile(os.path.relpath(path, root).replace(os.sep, "/"), text, spans, tuple(macros),
                                frozenset(code)))
    return tuple(out)


@functools.lru_cache(maxsize=4)
def _uses(files: tuple[StubFile, ...]) -> tuple[dict[str, frozenset[str]], frozenset[str], frozenset[str]]:
    """The tree's name graph (each function and macro name -> the names its definitions use,
    a pasting macro's pasted function names included), its blankable functions' names, and
    the names its always-kept code uses: the same for every graph, so worked out once."""
    functions = frozenset(s.name for f in files for s in f.spans)
    uses: dict[str, set[str]] = {}
    for f in files:
        for s in f.spans:
            uses.setdefault(s.name, set()).update(s.names)
        for mac in f.macros:
            if mac.any_name:
                pasted: frozenset[str] = functions
            elif mac.prefixes or mac.suffixes:
                prefixes, suffixes = tuple(mac.prefixes), tuple(mac.suffixes)
                pasted = frozenset(fn for fn in functions if fn.startswith(prefixes) or fn.endswith(suffixes))
            else:
                pasted = frozenset()
            uses.setdefault(mac.name, set()).update(mac.names | pasted)
    always = frozenset().union(*(f.outside for f in files))
    return {k: frozenset(v) for k, v in uses.items()}, functions, always


def reachable(files: tuple[StubFile, ...], sources: Iterable[str]) -> frozenset[str]:
    """The names of the tree's blankable functions that ``sources`` (a pass's generated files)
    can reach: through the names they use, the stub code that is always kept, the macros those
    name (and the names they paste), and the bodies of the functions reached, every
    definition of a name counted."""
    uses, functions, always = _uses(files)
    named = set(always)
    for text in sources:
        named.update(IDENT.findall(text))
    todo = [n for n in named if n in uses]
    seen = set(todo)
    while todo:
        for n in uses[todo.pop()]:
            if n in uses and n not in seen:
                seen.add(n)
                todo.append(n)
    return frozenset(seen & functions)


def cut_tree(root: str, sources: Iterable[str]) -> dict[str, str]:
    """The tree under ``root`` with every function ``sources`` cannot reach blanked: relative
    path -> text, each file with as many lines as the original."""
    files = stub_files(root)
    kept = reachable(files, sources)
    out = {}
    for f in files:
        drop = [s for s in f.spans if s.name not in kept]
        if not drop:
            out[f.path] = f.text
            continue
        lines = f.text.split("\n")
        for s in drop:
            for n in range(s.first, s.last + 1):
                lines[n] = ""
        out[f.path] = "\n".join(lines)
    return out
