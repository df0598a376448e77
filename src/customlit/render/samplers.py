"""GL sampler objects for a graph's inline sampler states (``graph/samplers.py``).

Unity reads a texture through ``sampler_point_clamp`` with that state whatever the texture's
importer says; GL gets the same by binding the texture a second time (the GLSL target gives each
texture-and-state pair a ``sampler2D`` of its own) with a sampler object on that unit, which
overrides the texture's own filter and wrap. Filters follow the preview's texture import: textures
from files have mipmaps (point: nearest mip; linear, Unity's Bilinear: nearest mip; trilinear:
between mips), 1x1 defaults have none.

moderngl sets only repeat or clamp-to-edge; mirror (``GL_MIRRORED_REPEAT``) and mirror once
(``GL_MIRROR_CLAMP_TO_EDGE``, D3D's MIRROR_ONCE) are set on the object through libOpenGL.
"""

from __future__ import annotations

import ctypes

from customlit.emit.glsl import sampled_uniform
from customlit.graph.samplers import SamplerState
from customlit.render.libgl import libgl

_GL_TEXTURE_WRAP_S = 0x2802
_GL_TEXTURE_WRAP_T = 0x2803
_GL_WRAP = {"repeat": 0x2901, "clamp": 0x812F, "mirror": 0x8370, "mirror_once": 0x8743}


def _filters(ctx, state: SamplerState, mipmapped: bool) -> tuple[int, int]:
    mag = ctx.NEAREST if state.filter == "point" else ctx.LINEAR
    if not mipmapped:
        return mag, mag
    minify = {"point": ctx.NEAREST_MIPMAP_NEAREST, "linear": ctx.LINEAR_MIPMAP_NEAREST,
              "trilinear": ctx.LINEAR_MIPMAP_LINEAR}[state.filter]
    return minify, mag


def sampler_object(ctx, state: SamplerState, mipmapped: bool):
    """A moderngl Sampler with the state's filter, per-axis wrap and anisotropy."""
    s = ctx.sampler(filter=_filters(ctx, state, mipmapped), anisotropy=float(state.aniso or 1))
    gl = libgl()
    gl.glSamplerParameteri.argtypes = [ctypes.c_uint, ctypes.c_uint, ctypes.c_int]
    glo = getattr(s, "glo", None) or s._glo
    for axis, wrap in ((_GL_TEXTURE_WRAP_S, state.wrap_u), (_GL_TEXTURE_WRAP_T, state.wrap_v)):
        gl.glSamplerParameteri(glo, axis, _GL_WRAP[wrap])
    return s


_SAMPLERS: dict[tuple, object] = {}  # (context id, state, mipmapped) -> Sampler


def bind_inline_samplers(ctx, prog, cg, texture_for, first_unit: int) -> int:
    """Bind each (texture, inline state) pair the program samples (its uniform is in the
    program): the texture from
    ``texture_for(name)`` on a unit of its own, with the state's sampler object. Returns the next
    unit. The caller unbinds sampler objects (``ctx.clear_samplers``) before its next draw's
    textures, so a state never leaks onto a unit another texture uses later."""
    unit = first_unit
    states = cg.builder.sampler_states
    for tex_name, samp in ((t, s) for t in cg.textures() for s in sorted(states)):
        uniform = sampled_uniform(tex_name, samp)
        if uniform not in prog:
            continue
        state = states[samp]
        mipmapped = bool(cg.graph.properties[tex_name].file)
        key = (id(ctx), state.key(), mipmapped)
        if key not in _SAMPLERS:
            _SAMPLERS[key] = sampler_object(ctx, state, mipmapped)
        texture_for(tex_name).use(unit)
        _SAMPLERS[key].use(unit)
        prog[uniform].value = unit
        unit += 1
    return unit
