"""The check's result cache: which distinct programs a compiler already accepted.

A check compiles each distinct preprocessed program once (check_distinct.py); this folder keeps
the verdict across runs so a CI job that checks the same materials again compiles only what
changed. Entries are content-addressed: the name is a hash of everything that decides the
result (the preprocessed text, language, stage, entry point, the compiler's flags and identity,
the GL driver for links), so an entry is never stale and a changed source is simply a new name.
Besides the verdicts, it maps each variant's exact input (its text, defines, the stub tree, the
compiler) to its preprocessed key, so an unchanged variant is not even preprocessed again.
Only acceptances are kept: a failing program is compiled again, per variant, every run, so its
diagnostics are always the compiler's own words for that variant.

The entries live in ``check/`` under the compiler cache (lang/diskcache.py: ``CUSTOMLIT_CACHE_DIR``,
``XDG_CACHE_HOME``, ``~/.cache/customlit``), so ``customlit cache info|clear`` cover them. When a
check writes, entries not read for :data:`MAX_AGE_DAYS` days (``CUSTOMLIT_CHECK_CACHE_DAYS``) are
deleted, and the folder is held to the cache's size cap counting each entry as the disk block it
occupies (a few bytes each, but thousands of them). A cache that cannot be read or written only costs compiles.
"""

from __future__ import annotations

import os
import time

from customlit.files import stage_file
from customlit.lang import diskcache

#: The sub-folder of the compiler cache and the suffix of its entries.
SUBFOLDER = "check"
SUFFIX = ".ok"
#: Entries unread for this many days are pruned (``CUSTOMLIT_CHECK_CACHE_DAYS`` overrides).
MAX_AGE_DAYS = 30.0
#: A read entry's mtime (its age for pruning) is moved forward at most this often.
_TOUCH_AFTER_S = 3600.0
_ENTRY = b"ok\n"
_pruned = False  # this process has pruned the folder (at its first write)


def result_dir() -> str | None:
    """The folder of check results, or None when the compiler cache is off."""
    folder = diskcache.cache_dir()
    return None if folder is None else os.path.join(folder, SUBFOLDER)


def max_age_s() -> float:
    """How long an unread entry is kept: ``CUSTOMLIT_CHECK_CACHE_DAYS`` (a number >= 0) or the default."""
    text = os.environ.get("CUSTOMLIT_CHECK_CACHE_DAYS", "").strip()
    days = float(text) if text and diskcache.valid_cap(text) else MAX_AGE_DAYS
    return days * 86400.0


def read(keys: list[str], folder: str | None = None) -> dict[str, bytes]:
    """The entries an earlier check stored under ``keys`` (each read marks it used), in
    ``folder`` or this process's :func:`result_dir`."""
    folder = result_dir() if folder is None else folder
    if folder is None:
        return {}
    found = {}
    now = time.time()
    for key in keys:
        path = os.path.join(folder, key + SUFFIX)
        try:
            with open(path, "rb") as f:
                found[key] = f.read()
                mtime = os.fstat(f.fileno()).st_mtime
        except OSError:
            continue
        if now - mtime > _TOUCH_AFTER_S:
            try:
                os.utime(path, (now, now))
            except OSError:  # a read-only cache is still a cache
                pass
    return found


def accepted(keys: list[str], folder: str | None = None) -> set[str]:
    """Which of ``keys`` an earlier check recorded as accepted (a glslang worker names the
    folder its check uses, check_worker.py)."""
    return {k for k, v in read(keys, folder).items() if v == _ENTRY}


def record(keys: list[str]) -> None:
    """Remember ``keys`` as accepted."""
    write(dict.fromkeys(keys, _ENTRY))


def write(entries: dict[str, bytes]) -> None:
    """Store ``entries`` (key -> content), then prune old entries (only when writing)."""
    folder = result_dir()
    if folder is None or not entries:
        return

    try:
        os.makedirs(folder, exist_ok=True)
        for key, value in entries.items():
            # Staged and renamed, one entry at a time (a reader sees an entry whole or not at all).
            target = os.path.join(folder, key + SUFFIX)
            fd, tmp = stage_file(target)
            try:
                with os.fdopen(fd, "wb") as f:
                    f.write(value)
                os.replace(tmp, target)
            finally:
                if os.path.exists(tmp):
                    os.unlink(tmp)
    except OSError:  # a read-only home or a full disk costs the next run its compiles, nothing else
        return
    global _pruned
    if not _pruned:  # a scan of the folder: once per process (a check of many graphs writes per graph)
        _pruned = True
        prune_old(folder, max_age_s())
        base = diskcache.cache_dir()
        if base is not None:
            diskcache.prune(base, diskcache.cap_bytes())


#: What an entry costs on disk, whatever its few bytes: one file-system block. The folder is
#: held to the compiler cache's cap counted this way (``cap / ENTRY_DISK_BYTES`` entries).
ENTRY_DISK_BYTES = 4096


def prune_old(folder: str, age_s: float, cap: int | None = None) -> int:
    """Delete entries not read for ``age_s`` seconds, then, while more than ``cap`` bytes' worth
    of entries (at :data:`ENTRY_DISK_BYTES` each) remain, the least recently used down to 3/4
    of that. Returns how many were deleted."""
    cutoff = time.time() - age_s
    limit = (diskcache.cap_bytes() if cap is None else cap) // ENTRY_DISK_BYTES
    found: list[tuple[float, str]] = []
    try:
        it = os.scandir(folder)
    except OSError:
        return 0
    with it:
        for e in it:
            if e.name.endswith(SUFFIX):
                try:
                    found.append((e.stat(follow_symlinks=False).st_mtime, e.path))
                except OSError:  # pruned by another process meanwhile
                    continue
    found.sort()
    old = [p for m, p in found if m < cutoff]
    keep = len(found) - len(old)
    doomed = old + ([p for m, p in found if m >= cutoff][:keep - limit * 3 // 4] if keep > limit else [])
    removed = 0
    for path in doomed:
        try:
            os.unlink(path)
            removed += 1
        except OSError:
            continue
    return removed
