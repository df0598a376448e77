"""libOpenGL itself, through ctypes, for the few calls moderngl does not wrap."""

from __future__ import annotations

import ctypes
import ctypes.util
import functools


@functools.lru_cache(maxsize=1)
def libgl():
    """libOpenGL through ctypes, for the calls moderngl lacks (a cube's mip levels: allocated with their
    data, and the level range)."""
    name = ctypes.util.find_library("OpenGL") or ctypes.util.find_library("GL")
    if name is None:
        raise RuntimeError("libOpenGL not found (apt-get install libopengl0)")
    lib = ctypes.CDLL(name)
    lib.glTexSubImage2D.argtypes = [ctypes.c_uint, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_int,
                                    ctypes.c_int, ctypes.c_uint, ctypes.c_uint, ctypes.c_void_p]
    lib.glTexImage2D.argtypes = [ctypes.c_uint, ctypes.c_int, ctypes.c_int, ctypes.c_int, ctypes.c_int,
                                 ctypes.c_int, ctypes.c_uint, ctypes.c_uint, ctypes.c_void_p]
    lib.glTexParameteri.argtypes = [ctypes.c_uint, ctypes.c_uint, ctypes.c_int]
    return lib
