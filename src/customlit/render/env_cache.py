"""The preview's prefiltered environment, kept in the compiler cache between processes.

Prefiltering the scene's environment into URP's reflection-probe mips (environment.py) is a
numpy GGX convolution of every mip: most of a new ``watch``'s or ``preview``'s first frame, and
the same every time for the same sky. It is a pure function of the environment model (a
dataclass: the sky's parameters, or an equirect image and its intensity and rotation), the
sizes, the code that computes it and numpy, so the entry is named by a hash of all of them
(lang/diskcache.py: a changed input is a new name, never a stale one). An environment that
cannot be pickled (a caller's own radiance function) is simply computed.
"""

from __future__ import annotations

import functools
import hashlib
import pickle
from importlib import resources

import numpy as np

from customlit.lang.diskcache import cached
from customlit.render import environment as envmod


@functools.lru_cache(maxsize=1)
def _code_key() -> str:
    """What the result also depends on: environment.py's text and numpy's version."""
    h = hashlib.sha256(np.__version__.encode())
    h.update(resources.files("customlit.render").joinpath("environment.py").read_bytes())
    return h.hexdigest()


def prefiltered_mips(env: object, size: int, levels: int) -> list[np.ndarray]:
    """:func:`environment.prefiltered_mips` of ``env``, from the cache when an earlier process made it."""
    try:
        model = pickle.dumps(env, protocol=4)
    except Exception:  # noqa: BLE001 - a lambda or local class: not cacheable, only slower
        return envmod.prefiltered_mips(env, size, levels)
    key = f"{_code_key()}:{size}:{levels}:{hashlib.sha256(model).hexdigest()}"
    return cached("envmips", key, lambda: envmod.prefiltered_mips(env, size, levels))
