"""An on-disk cache of what a fresh process would otherwise rebuild on every run: lark's LALR
tables for the grammar, the parsed (frozen) library modules and short texts, the compiled
templates and the checked libraries (``ir/library.py``).

Building the LALR tables and parsing the lighting library with lark were nearly all of a cold
``customlit build`` (seconds; a warm compile is milliseconds). Both are pure functions of text we
ship, so each entry is named by a hash of everything it depends on (the text, the sources of the
modules that define the AST and the parse, the lark and Python versions) and is never stale: a
changed input is a new name. A cache that cannot be read or written is simply not used; a build
never fails because of it (one note on stderr per run says so). ``CUSTOMLIT_CACHE_DIR`` moves it,
and ``CUSTOMLIT_CACHE_DIR=`` (empty) turns it off; else it is ``$XDG_CACHE_HOME/customlit`` or
``~/.cache/customlit``.

Names never go stale, so old entries (other versions, edited graphs' checked libraries) would pile
up for ever: the folder is capped (:data:`DEFAULT_CAP_MB`, ``CUSTOMLIT_CACHE_MAX_MB`` overrides)
and pruned least recently used first. A read marks its entry used by moving its mtime forward,
but at most once per :data:`_TOUCH_AFTER_S` (a warm build reads dozens of entries; one ``fstat``
each is free, a write to the inode is not). Pruning scans the folder, so it runs only when this
process writes: at its first write, and again after every quarter of the cap it wrote; it
deletes the oldest entries until the folder holds :data:`_PRUNE_TO` of the cap. A warm build
never writes, so it never scans.
"""

from __future__ import annotations

import functools
import hashlib
import importlib.util
import os
import pickle
import sys
import time
from collections.abc import Callable
from importlib import resources
from typing import TypeVar

from customlit.files import remove_stale_stages, write_file_atomically

T = TypeVar("T")

#: Files whose text decides what a cached entry holds (the AST classes, the parse, the grammar).
_DEPENDENCIES = (("customlit.lang", "ast.py"), ("customlit.lang", "parser.py"), ("customlit.lang", "lark_ast.py"),
                 ("customlit.lang", "grammar.lark"),
                 ("customlit.lang", "types.py"), ("customlit.lang", "tree.py"), ("customlit", "errors.py"),
                 ("customlit", "limits.py"))


#: The folder's size cap without ``CUSTOMLIT_CACHE_MAX_MB``. Every sample graph in every profile
#: takes about 4.5 MB (170 entries); the cap leaves room for many versions and edited graphs.
DEFAULT_CAP_MB = 64
#: What pruning leaves, as a fraction of the cap (the headroom makes prunes rare).
_PRUNE_TO = 0.75
#: An entry read again within this many seconds of its mtime is not touched again.
_TOUCH_AFTER_S = 3600.0
ENTRY_SUFFIX = ".pickle"

_written_since_prune: int | None = None  # bytes this process wrote since it last pruned; None: never
_noticed = False  # the "cannot be used" note was printed in this process


def cache_dir() -> str | None:
    """Where entries live, or None when caching is off."""
    explicit = os.environ.get("CUSTOMLIT_CACHE_DIR")
    if explicit is not None:
        return explicit or None
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return os.path.join(base, "customlit")


@functools.lru_cache(maxsize=1)
def _code_version() -> str:
    # lark's version from its package file, not by importing it: a build served from the cache
    # never imports lark at all.

    spec = importlib.util.find_spec("lark")
    h = hashlib.sha256(f"{sys.version_info[:3]} lark".encode())
    if spec is not None and spec.origin:
        with open(spec.origin, "rb") as f:
            h.update(f.read())
    for package, name in _DEPENDENCIES:
        try:
            h.update(resources.files(package).joinpath(name).read_bytes())
        except OSError:  # pragma: no cover - a source-less install: fall back to the package version
            from importlib.metadata import version  # lazy: pulls in email and socket

            h.update(version("customlit").encode())
    return h.hexdigest()


def entry_name(kind: str, text: str) -> str:
    return f"{kind}-{hashlib.sha256((_code_version() + kind + text).encode()).hexdigest()[:32]}.pickle"


def cached(kind: str, text: str, build: Callable[[], T], dump: Callable[[T], bytes] = pickle.dumps,
           load: Callable[[bytes], T] = pickle.loads) -> T:
    """``build()``, or the entry a previous process stored for the same ``kind`` and ``text``."""
    folder = cache_dir()
    if folder is None:
        return build()
    path = os.path.join(folder, entry_name(kind, text))
    try:
        with open(path, "rb") as f:
            value = load(f.read())
            _mark_used(path, os.fstat(f.fileno()).st_mtime)
            return value
    except FileNotFoundError:
        pass
    except Exception:  # noqa: BLE001 - a damaged entry is rebuilt, never trusted or fatal
        pass
    value = build()
    try:
        data = dump(value)
        os.makedirs(folder, exist_ok=True)
        write_file_atomically(path, data)
    except Exception as exc:  # noqa: BLE001 - a read-only home or full disk costs speed, not the build
        _notice(folder, exc)
        return value
    _after_write(folder, len(data))
    return value


def _mark_used(path: str, mtime: float) -> None:
    """Move a read entry's mtime to now (its LRU age), unless it was moved recently."""
    now = time.time()
    if now - mtime > _TOUCH_AFTER_S:
        try:
            os.utime(path, (now, now))
        except OSError:  # a read-only cache is still a cache
            pass


def _notice(folder: str, exc: Exception) -> None:
    """One line per process: the build goes on, only slower, and the user learns why."""
    global _noticed
    if not _noticed:
        _noticed = True
        print(f"customlit: note: the compiler cache {folder} cannot be used ({exc.__class__.__name__}: "
              f"{getattr(exc, 'strerror', None) or exc}); building without it (set CUSTOMLIT_CACHE_DIR to move it, "
              "or to nothing to turn it off)", file=sys.stderr)


def valid_cap(text: str) -> bool:
    """Whether a ``CUSTOMLIT_CACHE_MAX_MB`` value is a finite number of megabytes >= 0."""
    try:
        mb = float(text)
    except ValueError:
        return False
    return mb >= 0 and mb != float("inf")


def cap_bytes() -> int:
    """The size cap: ``CUSTOMLIT_CACHE_MAX_MB`` (megabytes, 10**6 bytes) or :data:`DEFAULT_CAP_MB`
    (also for a value that is not a number >= 0: a cache setting never fails a build;
    ``customlit cache info`` says so)."""
    text = os.environ.get("CUSTOMLIT_CACHE_MAX_MB", "").strip()
    mb = float(text) if text and valid_cap(text) else DEFAULT_CAP_MB
    return int(mb * 1_000_000)


def _after_write(folder: str, size: int) -> None:
    global _written_since_prune
    cap = cap_bytes()
    if _written_since_prune is not None and _written_since_prune + size < cap // 4:
        _written_since_prune += size
        return
    _written_since_prune = 0
    try:
        prune(folder, cap)
    except OSError:
        pass


#: Sub-folders of the cache and the suffix of their entries: jinja's template bytecode
#: (targets/templates.py) lives in ``jinja/``, the check's accepted programs (check_cache.py) in ``check/``.
_SUBFOLDERS = (("", ENTRY_SUFFIX), ("jinja", ".cache"), ("check", ".ok"))


def entries(folder: str) -> list[tuple[float, int, str]]:
    """(mtime, size, path) of every entry in ``folder``, least recently used first."""
    out = []
    for sub, suffix in _SUBFOLDERS:
        try:
            it = os.scandir(os.path.join(folder, sub) if sub else folder)
        except FileNotFoundError:
            continue
        with it:
            for e in it:
                if e.name.endswith(suffix) and e.is_file(follow_symlinks=False):
                    try:
                        st = e.stat(follow_symlinks=False)
                    except FileNotFoundError:  # pruned by another process meanwhile
                        continue
                    out.append((st.st_mtime, st.st_size, e.path))
    return sorted(out)


def prune(folder: str, cap: int) -> int:
    """If the entries hold more than ``cap`` bytes, delete the least recently used until they
    hold :data:`_PRUNE_TO` of it. Returns how many were deleted. Another process deleting the
    same entry, or reading one being deleted, only costs that process a rebuild."""
    found = entries(folder)
    total = sum(size for _m, size, _p in found)
    if total <= cap:
        return 0
    removed = 0
    for _mtime, size, path in found:
        if total <= cap * _PRUNE_TO:
            break
        try:
            os.unlink(path)
        except FileNotFoundError:
            pass
        total -= size
        removed += 1
    return removed


def clear(folder: str) -> tuple[int, int]:
    """Delete every entry (and staging file a killed write left); returns (entries, bytes)."""
    remove_stale_stages(folder)
    n = size = 0
    for _mtime, entry_size, path in entries(folder):
        try:
            os.unlink(path)
        except FileNotFoundError:
            continue
        n, size = n + 1, size + entry_size
    return n, size


__all__ = ["DEFAULT_CAP_MB", "cache_dir", "cached", "cap_bytes", "clear", "entries", "entry_name", "prune",
           "valid_cap"]
