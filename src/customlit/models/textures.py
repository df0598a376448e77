"""Model data textures: which of a model's textures the resolved options use, and their data.

Every consumer (the library declarations, the URP properties, ``build``'s ``Textures/`` files,
the preview and the probe bindings) asks here, so they all agree on the same list and bytes.
Generation runs once per process and option set: ``make`` functions must be deterministic.
"""

from __future__ import annotations

import functools
import importlib
import os
from collections.abc import Callable
from typing import TYPE_CHECKING

from customlit.defs.models import ModelTexture, TextureData
from customlit.files import write_file_atomically

if TYPE_CHECKING:  # numpy is imported where texels are decoded, not on every build's path
    import numpy as np


def texture_used(tex: ModelTexture, symbols: dict[str, bool]) -> bool:
    """Evaluate ``tex.when`` against the resolved option symbols (unknown symbols are false): a
    symbol, its negation ``!SYM``, or several of those joined by ``&`` (all must hold)."""
    if tex.when is None:
        return True
    return all(_term_holds(term, symbols) for term in tex.when.split("&"))


def _term_holds(term: str, symbols: dict[str, bool]) -> bool:
    cond = term.strip()
    negate = cond.startswith("!")
    name = cond[1:].strip() if negate else cond
    return symbols.get(name, False) != negate


def used_textures(spec, options: dict[str, object], symbols: dict[str, bool]) -> list[ModelTexture]:
    return [t for t in spec.textures if texture_used(t, symbols)]


@functools.lru_cache(maxsize=32)
def _make_cached(make: str, options_key: tuple) -> TextureData:
    module, _, func = make.partition(":")
    if not module or not func:
        raise ValueError(f"ModelTexture.make must be 'module:function', not {make!r}")
    data = getattr(importlib.import_module(module), func)(dict(options_key))
    if not isinstance(data, TextureData):
        raise TypeError(f"{make} returned {type(data).__name__}, not TextureData")
    return data


def texture_data(tex: ModelTexture, options: dict[str, object]) -> TextureData:
    """The texture for these options, generated once per process."""
    return _make_cached(tex.make, tuple(sorted(options.items())))


@functools.lru_cache(maxsize=32)
def _decoded(png: bytes) -> np.ndarray:
    from customlit.models.png16 import decode_png16  # lazy: PNG decoding loads only when a shipped table is read

    pixels, _text = decode_png16(png)
    return pixels


def texels(data: TextureData) -> np.ndarray:
    """float32 (height, width, channels) in [0, 1], row 0 the *bottom* (v = 0, GL's first row),
    decoded from the PNG bytes themselves so the preview reads what Unity imports."""
    import numpy as np

    pixels = _decoded(data.png)
    return np.ascontiguousarray(pixels[::-1].astype(np.float32) / np.float32(65535.0))


# ---- Shipped table files -----------------------------------------------------------------------
def shipped_path(generator_file: str, file_name: str) -> str:
    """Where a generated table ships: in its model's folder, beside the generator module
    (``generator_file``, its ``__file__``). A build reads the file, so it never waits for a
    generator; the generator's ``main`` writes it."""
    return os.path.join(os.path.dirname(os.path.abspath(generator_file)), file_name)


def shipped_or_generated(path: str, generate: Callable[[], bytes]) -> bytes:
    """The shipped table file's bytes, or ``generate()`` where the file is not there (a size
    nothing ships, or a checkout whose table is being regenerated)."""
    if os.path.isfile(path):
        with open(path, "rb") as f:
            return f.read()
    return generate()


def write_table(out: str, data: bytes) -> None:
    """A generator's ``--out`` (default: the shipped file), replaced whole; prints the path."""
    write_file_atomically(out, data)
    print(out)
