"""Writing output files: atomically, and with the permissions a plain ``open()`` would give.

Every file customlit writes (``build`` outputs, preview PNGs, probe arrays, bench charts) goes
through a temporary file in the target folder and an ``os.replace``, so a crash never leaves half
a file. ``tempfile.mkstemp`` creates that file with mode 0600 whatever the umask, and the rename
keeps the mode: a build folder that Unity, CI or a colleague reads as another user would be
unreadable. So every staged file is given ``0666 & ~umask`` here, the mode ``open()`` creates.

Staged files are named ``.customlit-<pid>-...``: a build killed with SIGKILL cannot delete its
own, and the next write into that folder deletes those whose process is gone. Output names are
checked before anything is written (:func:`check_output_names`), and the files a graph or scene
names are checked when they are named (:func:`verify_image`), so a bad texture is an error at its
YAML line, not after it was copied.
"""

from __future__ import annotations

import os
import tempfile
import threading
from pathlib import Path

from customlit.errors import CustomLitError, SourcePos

_UMASK_LOCK = threading.Lock()
STAGE_PREFIX = ".customlit-"
#: Names Windows reserves in every folder, whatever the extension (CON.shader cannot exist there).
WINDOWS_RESERVED = {"CON", "PRN", "AUX", "NUL", *(f"COM{i}" for i in range(1, 10)), *(f"LPT{i}" for i in range(1, 10))}
_BAD_CHARS = set('<>:"|?*\\') | {chr(i) for i in range(32)}


def current_umask() -> int:
    """The process umask. POSIX only lets one read it by setting it, so set it back at once
    (under a lock, so two threads never see the temporary 0)."""
    with _UMASK_LOCK:
        mask = os.umask(0o022)
        os.umask(mask)
    return mask


def new_file_mode() -> int:
    """The mode ``open(path, 'w')`` gives a new file: rw for everyone, less the umask."""
    return 0o666 & ~current_umask()


def stage_file(target: str) -> tuple[int, str]:
    """A temporary file beside ``target`` (same folder, so ``os.replace`` is a rename) with the
    mode of a normally created file. Returns (fd, path) like ``tempfile.mkstemp``."""
    folder = os.path.dirname(os.path.abspath(target))
    fd, tmp = tempfile.mkstemp(prefix=f"{STAGE_PREFIX}{os.getpid()}-", suffix=".tmp", dir=folder)
    try:
        os.fchmod(fd, new_file_mode())
    except BaseException:
        os.close(fd)
        os.unlink(tmp)
        raise
    return fd, tmp


def write_file_atomically(path: str, content: str | bytes) -> None:
    """Replace ``path`` whole with ``content`` (one file; see :func:`write_atomically` for sets)."""
    write_atomically({os.path.basename(path): content}, os.path.dirname(os.path.abspath(path)))


def write_atomically(files: dict[str, str | bytes], out_dir: str) -> None:
    """Write every file or none: all contents exist before the first rename, and each
    rename replaces one file whole, so an interrupted build never leaves half a file."""
    os.makedirs(out_dir, exist_ok=True)
    staged = []
    try:
        for name, content in files.items():
            target = os.path.join(out_dir, name)
            os.makedirs(os.path.dirname(target), exist_ok=True)
            remove_stale_stages(os.path.dirname(target))
            fd, tmp = stage_file(target)
            staged.append((tmp, target))  # before writing: an interrupted write must clean it up too
            with os.fdopen(fd, "wb") as f:
                f.write(content.encode("utf-8") if isinstance(content, str) else content)
        for tmp, target in staged:
            os.replace(tmp, target)
    finally:
        for tmp, _target in staged:
            if os.path.exists(tmp):
                os.unlink(tmp)


def remove_stale_stages(folder: str) -> None:
    """Delete staging files that a killed build left behind (their process is gone)."""
    if not os.path.isdir(folder):
        return
    for entry in os.listdir(folder):
        if not entry.startswith(STAGE_PREFIX):
            continue
        try:
            pid = int(entry[len(STAGE_PREFIX):].split("-")[0])
            os.kill(pid, 0)
        except ProcessLookupError:
            os.unlink(os.path.join(folder, entry))
        except (ValueError, PermissionError, OSError):
            continue


def check_output_names(files: dict[str, object], origin: dict[str, SourcePos] | None = None) -> None:
    """Refuse any output path that would leave ``--out``, that Windows or macOS cannot hold, or that
    two outputs share on a case-insensitive file system; before anything is written."""
    seen: dict[str, str] = {}
    for name in files:
        pos = (origin or {}).get(name, SourcePos("<command line>", 1, 1))
        parts = name.replace("\\", "/").split("/")
        if os.path.isabs(name) or any(p in ("", ".", "..") for p in parts):
            raise CustomLitError(f"output path '{name}' would leave the --out folder", pos,
                                 "names and texture files must be plain file names")
        for p in parts:
            if p.split(".")[0].upper() in WINDOWS_RESERVED:
                raise CustomLitError(f"output file '{name}' uses the name '{p.split('.')[0]}', which Windows reserves",
                                     pos, "rename the graph (name:) or the texture file")
            if set(p) & _BAD_CHARS or p.endswith((" ", ".")):
                raise CustomLitError(f"output file '{name}' has a character Windows cannot store", pos,
                                     "use letters, digits, '_', '-' and '.'")
        folded = name.lower()
        if folded in seen and seen[folded] != name:
            raise CustomLitError(f"outputs '{seen[folded]}' and '{name}' differ only in case", pos,
                                 "they would be one file on Windows and macOS; rename one graph")
        seen[folded] = name


def verify_image(path: str | Path, pos: SourcePos, what: str) -> None:
    """Raise a positioned error unless ``path`` is an image Pillow can decode (or a float ``.npy``)."""
    p = Path(path)
    if p.suffix.lower() == ".npy":
        import numpy as np

        try:
            arr = np.load(p, mmap_mode="r", allow_pickle=False)
        except (ValueError, OSError, EOFError) as exc:
            raise CustomLitError(f"{what} '{p.name}' is not a numpy array file ({exc})", pos,
                                 "write it with numpy.save") from None
        if arr.ndim != 3 or arr.shape[2] < 3 or arr.dtype.kind != "f":
            raise CustomLitError(f"{what} '{p.name}' holds a {arr.dtype} array of shape {arr.shape}", pos,
                                 "an .npy image is float (h, w, 3)")
        return
    from PIL import Image, UnidentifiedImageError

    try:
        with Image.open(p) as im:
            im.verify()
    except (UnidentifiedImageError, OSError, SyntaxError, ValueError) as exc:
        raise CustomLitError(f"{what} '{p.name}' is not an image Pillow can read ({exc.__class__.__name__})", pos,
                             "save it as PNG or JPEG") from None
