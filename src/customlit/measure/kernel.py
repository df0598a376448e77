"""llvmpipe (or GPU) time of a lighting model per light evaluation, and of the probe per sample:
the bench's speed axis, always reported as a ratio to ``lit`` timed in the same run at the same
size (absolute nanoseconds move with the machine's load; the ratio much less)."""

from __future__ import annotations

import statistics
import time

import numpy as np

from customlit.compile.pipeline import CompiledGraph
from customlit.emit.glsl import GLSL
from customlit.render.context import bind_model_textures, gl_context
from customlit.render.probe import probe
from customlit.targets.library import glsl_uniforms, print_library, target_modules
from customlit.targets.templates import template_text

#: Lights evaluated per pixel by the timing kernel: enough that the model, not the draw, dominates.
KERNEL_LIGHTS = 16
KERNEL_SIZE = 1024

_KERNEL_MAIN = """
uniform vec3 kLights[{lights}];
uniform vec2 kInvSize;
out vec4 outValue;

void main()
{{
    vec2 uv = gl_FragCoord.xy * kInvSize;
    vec3 N = normalize(vec3(uv.x - 0.5, uv.y - 0.5, 1.0));
    vec3 T = normalize(cross(vec3(0.3, 1.0, 0.1), N));
    vec3 V = normalize(vec3(0.4 * uv.y - 0.2, 0.3, 1.0));
    CustomLitSurface s;
{assigns}
    InputData inputData;
    inputData.positionWS = {position};
    inputData.positionCS = gl_FragCoord;
    inputData.normalWS = N;
    inputData.viewDirectionWS = V;
    inputData.shadowCoord = vec4(0.0);
    inputData.fogCoord = 0.0;
    inputData.vertexLighting = vec3(0.0);
    inputData.normalizedScreenSpaceUV = vec2(0.0);
    inputData.shadowMask = vec4(1.0);
    inputData.bakedGI = vec3(0.0);
    inputData.tangentToWorld = transpose(mat3(T, cross(N, T), N));
    CL_ModelData m = CL_ModelSetup(s, inputData);
    vec3 c = vec3(0.0);
    for (int i = 0; i < {lights}; ++i)
    {{
        Light light;
        light.direction = kLights[i];
        light.color = vec3(1.0);
        light.distanceAttenuation = 1.0;
        light.shadowAttenuation = 1.0;
        light.layerMask = 0xFFFFFFFFu;
        c += CL_DirectLight(m, s, light, inputData, 1.0);
{light_extra}
    }}
    outValue = vec4(c, 1.0);
}}
"""


def kernel_source(cg: CompiledGraph, roots: tuple[str, ...] = (), defines: tuple[str, ...] = (),
                   fixed_ports: dict[str, str] | None = None, position: str = "vec3(0.0)",
                   light_extra: str = "") -> str:
    """The timing kernel for ``cg``. Models with more to time pass hooks (skin's transmittance):
    extra library ``roots``, ``#define``s, ports given a per-pixel GLSL expression instead of a
    uniform (``fixed_ports``), the world position and a statement run after each light."""
    library = print_library(target_modules(cg.library, "glsl"), {"CL_ModelSetup", "CL_DirectLight", *roots}, GLSL())
    glsl = GLSL()
    uniforms = glsl_uniforms(cg.uniforms())
    fixed = fixed_ports or {}
    ports = [port for port in cg.spec.ports if port.name not in fixed]
    uniforms += [f"uniform {glsl.type_name(port.type)} kPort{port.name};" for port in ports]
    uniforms += [f"uniform sampler2D {t};" for t in cg.textures()]  # a custom model's code samples them
    assigns = "\n".join([f"    s.{port.name} = kPort{port.name};" for port in ports] +
                        [f"    s.{name} = {expr};" for name, expr in fixed.items()])
    main = _KERNEL_MAIN.format(lights=KERNEL_LIGHTS, assigns=assigns, position=position, light_extra=light_extra)
    return "\n".join(["#version 330 core", *defines, template_text("glsl/urp_defines.glsl"), *uniforms,
                      *library.lines(), main])


def kernel_seconds_per_light(cg: CompiledGraph, repeat: int = 5, *, size: int = KERNEL_SIZE,
                             source: str | None = None, bind=None) -> float:
    """llvmpipe (or GPU) seconds per light evaluation: the median of :func:`kernel_light_times`."""
    return statistics.median(kernel_light_times(cg, repeat, size=size, source=source, bind=bind))


def kernel_light_times(cg: CompiledGraph, repeat: int = 5, *, size: int = KERNEL_SIZE,
                       source: str | None = None, bind=None) -> list[float]:
    """Seconds per light evaluation of each of ``repeat`` timed draws (after a warm-up) of a
    ``size``^2 full-screen pass evaluating setup + KERNEL_LIGHTS lights per pixel with per-pixel
    N, V, T and uniform ports (nothing folds), each divided by pixels * lights. ``source``: a
    kernel from :func:`kernel_source` with hooks; ``bind(ctx, prog, unit, rng)``: binds what those
    hooks read and returns the GL objects to release. The model's data textures are bound."""
    ctx = gl_context()
    vs = "#version 330 core\nin vec2 p;\nvoid main() { gl_Position = vec4(p, 0.0, 1.0); }\n"
    prog = ctx.program(vertex_shader=vs, fragment_shader=source or kernel_source(cg))
    rng = np.random.default_rng(3)
    lights = rng.normal(size=(KERNEL_LIGHTS, 3))
    lights /= np.linalg.norm(lights, axis=1, keepdims=True)
    prog["kLights"].write(lights.astype("f4").tobytes())
    prog["kInvSize"].value = (1.0 / size, 1.0 / size)
    for port in cg.spec.ports:
        name = f"kPort{port.name}"
        if name in prog:
            prog[name].value = (0.6, 0.4, 0.3) if port.type.dim == 3 else 0.7
    unit = bind_model_textures(ctx, prog, cg, 0)
    extra = bind(ctx, prog, unit, rng) if bind is not None else []
    vbo = ctx.buffer(np.array([-1, -1, 3, -1, -1, 3], dtype="f4").tobytes())
    vao = ctx.vertex_array(prog, [(vbo, "2f", "p")])
    tex = ctx.texture((size, size), 4, dtype="f4")
    fbo = ctx.framebuffer(color_attachments=[tex])
    try:
        fbo.use()
        ctx.viewport = (0, 0, size, size)
        times = []
        for i in range(repeat + 1):
            ctx.finish()
            t = time.perf_counter()
            vao.render()
            ctx.finish()
            if i:
                times.append(time.perf_counter() - t)
    finally:
        for obj in (fbo, tex, vao, vbo, prog, *extra):
            obj.release()
    return [t / (size * size * KERNEL_LIGHTS) for t in times]


def timing_samples(n: int, seed: int = 11) -> dict[str, np.ndarray]:
    """Random unit vectors and ports for probe timing; every model gets the same geometry (T included,
    so the probe never derives a default tangent for one model and not the other)."""
    rng = np.random.default_rng(seed)
    out = {}
    for k in ("N", "V", "L", "T"):
        v = rng.normal(size=(n, 3))
        out[k] = (v / np.linalg.norm(v, axis=1, keepdims=True)).astype(np.float32)
    out.update({"light_color": np.ones((n, 3), np.float32), "attenuation": np.ones(n, np.float32),
                "BaseColor": rng.uniform(0, 1, (n, 3)).astype(np.float32),
                "Smoothness": rng.uniform(0, 1, n).astype(np.float32)})
    return out


def probe_seconds_per_sample(cg: CompiledGraph, samples: dict[str, np.ndarray], repeat: int = 3) -> float:
    """Wall time of ``customlit.probe`` per sample (upload, one light per texel, read back), warm."""
    ports = {p.name for p in cg.spec.ports}
    s = {k: v for k, v in samples.items() if k in ports or k in ("N", "V", "L", "T", "light_color", "attenuation")}
    probe(cg, s)
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        probe(cg, s)
        times.append(time.perf_counter() - t)
    return statistics.median(times) / len(s["N"])
