"""What a pass's vertex program makes of each vertex, read back with transform feedback.

A preview image shows a vertex offset only through rasterisation; here the GPU's own
per-vertex world position and normal come back as arrays, one row per mesh vertex, so a test
can hold the vertex stage (``VertexOffset`` / ``VertexNormal``, ir/stages.py) to a formula
evaluated in numpy at the same vertices, for any pass.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from customlit.compile.pipeline import CompiledGraph
from customlit.render.meshes import Mesh
from customlit.render.preview import ATTRIBUTES, Renderer
from customlit.targets.glsl import glsl_programs

#: The varyings every pass's vertex program writes (templates/glsl/_varyings.j2).
CAPTURED = ("vPositionWS", "vNormalWS")


@dataclass(frozen=True)
class VertexOutput:
    """Per mesh vertex, in mesh order: the world position and (unnormalised) world normal the
    vertex program passes to the rasteriser."""

    positions: np.ndarray  # (n, 3) float32
    normals: np.ndarray  # (n, 3) float32


#: What the MotionVectors pass's vertex program adds (templates/glsl/motionvectors.vert.j2).
MOTION_CAPTURED = ("vPositionWS", "vPreviousPositionWS", "vPositionCSNoJitter", "vPreviousPositionCSNoJitter")


@dataclass(frozen=True)
class MotionOutput:
    """Per mesh vertex: this frame's and the previous frame's world position and non-jittered
    clip position, as the MotionVectors pass computes them."""

    positions: np.ndarray  # (n, 3)
    previous_positions: np.ndarray  # (n, 3)
    clip: np.ndarray  # (n, 4)
    previous_clip: np.ndarray  # (n, 4)


def vertex_outputs(renderer: Renderer, cg: CompiledGraph, mesh: Mesh, pass_name: str = "ForwardLit",
                   keywords: frozenset[str] = frozenset()) -> VertexOutput:
    """Run ``pass_name``'s vertex program for ``keywords`` over ``mesh`` with the renderer's
    frame, material defaults and ``time``, capturing :data:`CAPTURED` per vertex."""
    data = _capture(renderer, cg, mesh, pass_name, keywords, CAPTURED, (3, 3))
    return VertexOutput(data[0], data[1])


def motion_vector_outputs(renderer: Renderer, cg: CompiledGraph, mesh: Mesh,
                          keywords: frozenset[str] = frozenset()) -> MotionOutput:
    """The MotionVectors pass's vertex program over ``mesh`` at the renderer's ``time`` and
    ``previous_time`` (a URP 17+ profile's graph: URP 14 has no such pass)."""
    data = _capture(renderer, cg, mesh, "MotionVectors", keywords, MOTION_CAPTURED, (3, 3, 4, 4))
    return MotionOutput(*data)


def _capture(renderer: Renderer, cg: CompiledGraph, mesh: Mesh, pass_name: str, keywords: frozenset[str],
             names_out: tuple[str, ...], widths: tuple[int, ...]) -> list[np.ndarray]:
    """Transform feedback of ``names_out`` (float vectors of ``widths``), one row per vertex."""
    ctx = renderer.ctx
    src = glsl_programs(cg, {pass_name: set(keywords)}, only=pass_name)[pass_name]
    prog = ctx.program(vertex_shader=src.vertex, varyings=list(names_out))
    cam = renderer.scene.camera
    w, h = renderer.size
    renderer.frame_uniforms(prog, cam.view_matrix(), cam.projection_matrix(w / h),
                            np.asarray(cam.position, dtype=np.float64))
    renderer.material_uniforms(prog, cg, 0)
    if "_ShadowBias" in prog:  # the caster's bias moves gl_Position only; vPositionWS is unbiased
        prog["_ShadowBias"].value = (0.0, 0.0, 0.0, 0.0)
    vbo = ctx.buffer(np.ascontiguousarray(mesh.interleaved(), dtype="f4").tobytes())
    fmt, names = [], []
    for name, f in ATTRIBUTES:
        if name in prog:
            fmt.append(f)
            names.append(name)
        else:
            fmt.append(f"{int(f[0]) * 4}x")
    vao = ctx.vertex_array(prog, [(vbo, " ".join(fmt), *names)])
    n = mesh.vertex_count
    stride = sum(widths)
    out = ctx.buffer(reserve=n * stride * 4)
    # The headless context has no default framebuffer, and a draw (even with the rasteriser
    # discarding everything, as transform feedback does) needs a complete one bound.
    target = ctx.renderbuffer((1, 1))
    fbo = ctx.framebuffer(color_attachments=[target])
    fbo.use()
    vao.transform(out, mode=ctx.POINTS, vertices=n)
    data = np.frombuffer(out.read(), dtype=np.float32).reshape(n, stride).copy()
    for obj in (out, vao, vbo, prog, fbo, target):
        obj.release()
    starts = np.cumsum((0, *widths))
    return [data[:, a:b] for a, b in zip(starts[:-1], starts[1:], strict=True)]
