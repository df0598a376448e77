"""The headless OpenGL context every renderer, probe and check shares (one per process)."""

from __future__ import annotations

import functools
import gc

import moderngl

from customlit.models.textures import texels


@functools.lru_cache(maxsize=1)
def gl_context() -> moderngl.Context:
    """An EGL context (no window, no display): llvmpipe here, the GPU where there is one."""
    try:
        ctx = moderngl.create_standalone_context(backend="egl", require=330)
    except Exception as exc:  # moderngl raises plain Exceptions for missing drivers
        raise RuntimeError(f"cannot create a headless OpenGL 3.3 context with EGL: {exc}. "
                           "Install Mesa's EGL (apt-get install libegl1 libgl1-mesa-dri)") from None
    # The objects Python has let go of (a finished renderer's shadow maps, textures and
    # programs) are queued and released by release_garbage(), not kept for the process's life:
    # moderngl's default never releases them, and a process that makes many renderers (the test
    # suite, a long watch, check --execute) grew by gigabytes. Queued objects are unreachable, and
    # what a live object needs (a vertex array's buffers, a framebuffer's attachments) it holds.
    ctx.gc_mode = "context_gc"
    return ctx


def release_garbage() -> None:
    """Release the GL objects of everything Python has collected (see ``gl_context``)."""
    if gl_context.cache_info().currsize == 0:
        return  # no context yet, so no GL object (and no full collection on a new watch's path)
    gc.collect()
    queued = gl_context().objects
    while queued:  # Context.gc() would stop at an object released by hand before Python let go of it
        obj = queued.popleft()
        if hasattr(obj, "release"):
            obj.release()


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


def forget_triangle(prog) -> None:
    """Drop (and release) the cached triangle of a program about to be released."""
    vao = _TRIANGLES.pop(id(prog), None)
    if vao is not None:
        vao.release()


def renderer_name() -> str:
    return gl_context().info.get("GL_RENDERER", "unknown")


_DATA_TEXTURES: dict[tuple[int, bytes], object] = {}


def model_data_texture(ctx, data):
    """A GL texture for a model's :class:`TextureData`, sampled as Unity imports it (linear
    data, bilinear, clamp, no mipmaps), from the PNG's own texels; cached per context."""
    key = (id(ctx), data.png)
    if key not in _DATA_TEXTURES:
        img = texels(data)
        tex = ctx.texture((data.width, data.height), img.shape[2], img.tobytes(), dtype="f4")
        nearest = data.filter == "point"
        tex.filter = (ctx.NEAREST, ctx.NEAREST) if nearest else (ctx.LINEAR, ctx.LINEAR)
        tex.repeat_x = tex.repeat_y = data.wrap != "clamp"
        _DATA_TEXTURES[key] = tex
    return _DATA_TEXTURES[key]


def bind_model_textures(ctx, prog, cg, first_unit: int) -> int:
    """Bind the compiled graph's model data textures the program reads; returns the next unit."""
    unit = first_unit
    for tex, data in cg.model_textures():
        if tex.name in prog:
            model_data_texture(ctx, data).use(unit)
            prog[tex.name].value = unit
            unit += 1
        if tex.name + "_TexelSize" in prog:
            prog[tex.name + "_TexelSize"].value = (1.0 / data.width, 1.0 / data.height,
                                                   float(data.width), float(data.height))
    return unit
