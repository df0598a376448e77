"""The graph's render state (graph/render_state.py) as GL state for the preview's forward draw.

The preview draws each graph's ForwardLit pass into the camera target, so that pass's depth
test, depth write, colour mask, depth offset and stencil are honoured here, from the same values
the ``.shader``'s lines are printed from. moderngl has no stencil API: the stencil test and the
depth-stencil attachment go through libOpenGL (``render/libgl.py``), only for a draw list that uses
a stencil, so every other render is unchanged. What the preview cannot draw (alpha-to-coverage
without MSAA; the state of passes it does not draw) is named by :func:`ignored_note`.
"""

from __future__ import annotations

import ctypes

from customlit.graph.render_state import Stencil
from customlit.render.libgl import libgl

#: ``ztest:`` words -> moderngl's depth_func strings.
DEPTH_FUNCS = {"less": "<", "less_equal": "<=", "greater": ">", "greater_equal": ">=", "equal": "==",
               "not_equal": "!=", "always": "1"}
_GL_COMPARE = {"never": 0x0200, "less": 0x0201, "equal": 0x0202, "less_equal": 0x0203, "greater": 0x0204,
               "not_equal": 0x0205, "greater_equal": 0x0206, "always": 0x0207}
_GL_OPS = {"keep": 0x1E00, "zero": 0x0000, "replace": 0x1E01, "incr_sat": 0x1E02, "decr_sat": 0x1E03,
           "invert": 0x150A, "incr_wrap": 0x8507, "decr_wrap": 0x8508}
_GL_STENCIL_TEST = 0x0B90
_GL_FRONT, _GL_BACK = 0x0404, 0x0405
_GL_RENDERBUFFER, _GL_FRAMEBUFFER = 0x8D41, 0x8D40
_GL_DEPTH24_STENCIL8, _GL_DEPTH_STENCIL_ATTACHMENT = 0x88F0, 0x821A
_GL_DEPTH_BUFFER_BIT, _GL_STENCIL_BUFFER_BIT = 0x0100, 0x0400


def uses_stencil(graphs) -> bool:
    return any(g.graph.surface.pass_state("ForwardLit").stencil is not None for g in graphs)


def attach_depth_stencil(fbo, size: tuple[int, int]) -> int:
    """Give the bound camera target a cleared 24-bit depth + 8-bit stencil buffer (Unity's
    camera target has one; moderngl's depth renderbuffer has no stencil). Returns its name."""
    gl = libgl()
    fbo.use()
    rb = ctypes.c_uint(0)
    gl.glGenRenderbuffers(1, ctypes.byref(rb))
    gl.glBindRenderbuffer(_GL_RENDERBUFFER, rb.value)
    gl.glRenderbufferStorage(_GL_RENDERBUFFER, _GL_DEPTH24_STENCIL8, int(size[0]), int(size[1]))
    gl.glFramebufferRenderbuffer(_GL_FRAMEBUFFER, _GL_DEPTH_STENCIL_ATTACHMENT, _GL_RENDERBUFFER, rb.value)
    gl.glClearDepth(ctypes.c_double(1.0))
    gl.glClearStencil(0)
    gl.glClear(_GL_DEPTH_BUFFER_BIT | _GL_STENCIL_BUFFER_BIT)
    return rb.value


def release_renderbuffer(name: int) -> None:
    libgl().glDeleteRenderbuffers(1, ctypes.byref(ctypes.c_uint(name)))


def apply_forward_state(ctx, fbo, surface) -> None:
    """Set what the graph's ForwardLit state says (after ``preview._blend``, whose ZWrite a
    ``passes: ForwardLit: zwrite`` overrides); :func:`reset` undoes it."""
    st = surface.pass_state("ForwardLit")
    if st.zwrite is not None:
        fbo.depth_mask = bool(st.zwrite)
    if st.ztest is not None:
        ctx.depth_func = DEPTH_FUNCS[st.ztest]
    if st.color_mask is not None:
        fbo.color_mask = tuple(c in st.color_mask for c in "RGBA")
        fbo.use()  # moderngl applies a framebuffer's colour mask when it is bound
    if st.offset is not None:
        ctx.polygon_offset = (float(st.offset[0]), float(st.offset[1]))
    if st.stencil is not None:
        _stencil(st.stencil)


def _stencil(s: Stencil) -> None:
    gl = libgl()
    gl.glEnable(_GL_STENCIL_TEST)
    for face, back in ((_GL_FRONT, False), (_GL_BACK, True)):
        f = s.face(back)
        gl.glStencilFuncSeparate(face, _GL_COMPARE[f.comp], s.ref, s.read_mask)
        gl.glStencilOpSeparate(face, _GL_OPS[f.fail], _GL_OPS[f.zfail], _GL_OPS[f.pass_op])
        gl.glStencilMaskSeparate(face, s.write_mask)


def reset(ctx, fbo) -> None:
    """Back to the preview's defaults (moderngl's, which every other draw assumes)."""
    ctx.depth_func = "<"
    if tuple(fbo.color_mask) != (True, True, True, True):
        fbo.color_mask = (True, True, True, True)
        fbo.use()
    ctx.polygon_offset = (0.0, 0.0)
    libgl().glDisable(_GL_STENCIL_TEST)


def ignored_note(cg) -> str | None:
    """One line naming the render state the preview does not draw, or None."""
    s = cg.graph.surface
    what = []
    if s.alpha_to_mask:
        what.append("alpha_to_mask (the preview renders without MSAA)")
    others = sorted(name for name in s.passes if name != "ForwardLit")
    if others:
        what.append(f"the state of surface.passes {', '.join(others)} (it draws ForwardLit, and shadow maps "
                    "with the casters' own depth state)")
    if not what:
        return None
    return f"{cg.graph.path}: note: the preview ignores " + "; ".join(what)
