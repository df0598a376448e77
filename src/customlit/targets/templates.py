"""The jinja2 environment over templates/ (shipped inside the package as customlit.templates).

Templates hold file structure only; every expression and statement in them comes from the
emitters. ``StrictUndefined`` turns a misspelt template variable into an error, not a blank.
"""

from __future__ import annotations

import functools
import os
from importlib import resources

import jinja2

from customlit.lang.diskcache import cache_dir


class _BytecodeCache(jinja2.FileSystemBytecodeCache):
    """jinja's compiled templates on disk (compiling them was a tenth of a cold build). Entries
    are checked against the template source's checksum, so an edited template is recompiled; an
    unreadable or unwritable cache only costs the compile."""

    def load_bytecode(self, bucket) -> None:
        try:
            super().load_bytecode(bucket)
        except OSError:
            pass

    def dump_bytecode(self, bucket) -> None:
        try:
            super().dump_bytecode(bucket)
        except OSError:
            pass


def _bytecode_cache() -> jinja2.BytecodeCache | None:
    folder = cache_dir()
    if folder is None:
        return None
    folder = os.path.join(folder, "jinja")
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError:
        return None
    return _BytecodeCache(folder)


@functools.lru_cache(maxsize=1)
def environment() -> jinja2.Environment:
    root = resources.files("customlit.templates")
    return jinja2.Environment(
        loader=jinja2.FunctionLoader(lambda name: _load(root, name)),
        bytecode_cache=_bytecode_cache(),
        undefined=jinja2.StrictUndefined,
        keep_trailing_newline=True,
        trim_blocks=False,
        autoescape=False,
    )


def _load(root, name: str):
    path = root.joinpath(*name.split("/"))
    if not path.is_file():
        return None
    return path.read_text(encoding="utf-8"), name, lambda: True


def template_text(name: str) -> str:
    return resources.files("customlit.templates").joinpath(*name.split("/")).read_text(encoding="utf-8")
