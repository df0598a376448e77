"""The headless OpenGL context every renderer, probe and check shares (one per process)."""

from __future__ import annotations

import functools

import moderngl


@functools.lru_cache(maxsize=1)
def gl_context() -> moderngl.Context:
    """An EGL context (no window, no display): llvmpipe here, the GPU where there is one."""
    try:
        return moderngl.create_standalone_context(backend="egl", require=330)
    except Exception as exc:  # moderngl raises plain Exceptions for missing drivers
        raise RuntimeError(f"cannot create a headless OpenGL 3.3 context with EGL: {exc}. "
                           "Install Mesa's EGL (apt-get install libegl1 libgl1-mesa-dri)") from None


_TRIANGLES: dict[int, object] = {}


def fullscreen_triangle(prog):
    """A vertex array drawing one triangle that covers the viewport, for a program whose only
    attribute is ``in vec2 p`` (cached per program)."""
    import numpy as np

    if id(prog) not in _TRIANGLES:
        ctx = gl_context()
        vbo = ctx.buffer(np.array([-1, -1, 3, -1, -1, 3], dtype="f4").tobytes())
        _TRIANGLES[id(prog)] = ctx.vertex_array(prog, [(vbo, "2f", "p")])
    return _TRIANGLES[id(prog)]


def renderer_name() -> str:
    return gl_context().info.get("GL_RENDERER", "unknown")
