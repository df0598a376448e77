"""The surface probe: run a graph's surface function (its nodes) on arbitrary fragment inputs.

:func:`customlit.probe` evaluates the lighting model for master-port values given as samples;
this evaluates what comes before it, the graph's own ``CL_Surface`` as the ForwardLit pass
prints it, so a node's value can be compared with a numpy reference on random inputs, in the
GLSL emitter's code or, with ``language="hlsl"``, the HLSL emitter's (glslang + SPIRV-Cross)::

    surface_probe(graph, {"uv0": uv, "color": c}, port="BaseColor") -> np.ndarray (n, dim)

Sample keys are ``CustomLitFragment`` fields: ``positionWS`` (n, 3), ``normalWS`` (n, 3),
``tangentWS`` (n, 4), ``uv0`` … ``uv3`` (n, 2 or 4), ``color`` (n, 4) and ``positionCS`` (n, 4:
pixel coordinates, depth and w; default: the probe texel's own ``gl_FragCoord``), and the name of
each custom interpolator the surface reads (n, its components; default zero), standing for what
the vertex stage passed (``interpolators:``). A graph wires
its nodes' inputs to the builtins that read them (``uv0``, ``vertexColor``, ``positionWS``), so
each sample row is one set of node inputs. ``uniforms`` sets the runtime's globals (the camera,
the object matrices, ``_ScreenParams``), ``material`` the properties, as ``--set`` does.
"""

from __future__ import annotations

import numpy as np

from customlit.compile.pipeline import CompiledGraph, vertex_functions
from customlit.emit.hlsl import HLSL
from customlit.errors import CustomLitError
from customlit.lang import ast as A
from customlit.nodes.interpolator import interpolator_global
from customlit.render.context import fullscreen_triangle, gl_context
from customlit.render.hlsl_exec import check_language, material_hlsl, prelude
from customlit.render.material import material_settings
from customlit.render.probe import WIDTH, _bind_graph_textures, _compiled, _material_values, _program, material_keywords
from customlit.targets.glsl import print_stage
from customlit.targets.library import graph_target_modules, print_library
from customlit.targets.surface import surface_defines
from customlit.targets.templates import environment, template_text

#: Fragment field -> (components a sample gives at most, the default of a field not given).
FIELDS: dict[str, tuple[int, tuple[float, ...]]] = {
    "positionWS": (3, (0.0, 0.0, 0.0)),
    "normalWS": (3, (0.0, 0.0, 1.0)),
    "tangentWS": (4, (1.0, 0.0, 0.0, 1.0)),
    "uv0": (4, (0.0, 0.0, 0.0, 0.0)),
    "uv1": (4, (0.0, 0.0, 0.0, 0.0)),
    "uv2": (4, (0.0, 0.0, 0.0, 0.0)),
    "uv3": (4, (0.0, 0.0, 0.0, 0.0)),
    "color": (4, (1.0, 1.0, 1.0, 1.0)),
    "positionCS": (4, (0.0, 0.0, 0.0, 1.0)),
}
_PASS = "ForwardLit"

#: The runtime's globals before ``uniforms``: an object at the origin, unscaled, seen from +Z.
IDENTITY = (1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0)
DEFAULT_UNIFORMS: dict[str, object] = {
    "unity_ObjectToWorld": IDENTITY, "unity_WorldToObject": IDENTITY, "unity_MatrixV": IDENTITY,
    "unity_MatrixVP": IDENTITY, "unity_WorldTransformParams": (0.0, 0.0, 0.0, 1.0),
    "_WorldSpaceCameraPos": (0.0, 0.0, 5.0), "_ScreenParams": (1024.0, 1024.0, 1.0 + 1 / 1024, 1.0 + 1 / 1024),
    "_ProjectionParams": (1.0, 0.3, 1000.0, 1.0 / 1000.0), "_Time": (0.0, 0.0, 0.0, 0.0),
}


def _field_texture(name: str) -> str:
    return f"probeField_{name}"


def _out_expr(cg: CompiledGraph, port: str, language: str) -> tuple[str, int]:
    p = cg.spec.port(port)
    if p is None:
        names = ", ".join(q.name for q in cg.spec.ports)
        raise CustomLitError(f"surface probe: the {cg.spec.name} model has no port '{port}' (its ports: {names})")
    dim = p.type.dim
    pad = ", ".join(["0.0"] * (4 - dim))
    vec = "vec" if language == "glsl" else "float"
    return (f"{vec}4(s.{port}, {pad})" if dim < 4 else f"{vec}4(s.{port})"), dim


def _body(textures: list[str], fields: list[tuple[str, str]], out: str, language: str,
          interps: list[tuple[str, str]] = ()) -> str:
    env = environment()
    return env.get_template(f"{language}/surface_probe.frag.j2").render(textures=textures, fields=fields, out=out,
                                                                         interps=list(interps))


def _interp_texture(name: str) -> str:
    return f"probeInterp_{name}"


def _interpolators(cg: CompiledGraph) -> dict[str, int]:
    """The custom interpolators the probed pass's surface reads -> their component counts: sample
    keys, each filling the global a CustomInterpolator node reads (compile/interpolators.py)."""
    _start, packed = cg.interpolator_packing.get(_PASS, (0, []))
    return {p.name: len(p.mask) for p in packed}


def _interp_exprs(cg: CompiledGraph) -> list[tuple[str, str]]:
    return [(interpolator_global(name), f"d_{_interp_texture(name)}.{'xyzw'[:dim]}")
            for name, dim in _interpolators(cg).items()]


def _field_exprs(given: set[str], language: str) -> list[tuple[str, str]]:
    """Each fragment field from its data texture; positionCS is the texel's own where not given."""
    out = []
    for name, (dim, _default) in FIELDS.items():
        if name == "positionCS" and name not in given:
            out.append((name, "gl_FragCoord" if language == "glsl" else "fragCoord"))
            continue
        comps = "xyzw"[:dim]
        out.append((name, f"d_{_field_texture(name)}.{comps}"))
    return out


def _glsl_source(cg: CompiledGraph, body: str, defines: list[str]) -> str:
    return print_stage(cg, _PASS, "fragment", defines, body, "surface probe")


def _hlsl_source(cg: CompiledGraph, body: str, defines: list[str]) -> str:
    """The HLSL emitter's surface function and the library it calls, over the executed-HLSL
    prelude (``render/hlsl_exec.py``), as the probe's HLSL program is made."""
    ps = cg.passes[_PASS]
    surface_mod = A.Module("<graph>", [*ps.custom_functions, ps.function, *vertex_functions(cg, _PASS)])
    library = print_library(graph_target_modules(cg, "glsl") + [surface_mod], {"CL_Surface"}, HLSL())
    lines = [f"#define {d}" for d in defines]
    statics = [f"static {ty} {name};" for _s, _m, name, ty, _g, _l in cg.interpolator_context(_PASS)["interp_packed"]]
    return "\n".join([*lines, template_text("glsl/urp_defines.glsl"), prelude(), *material_hlsl(cg), *statics,
                      *library.lines(), body])


def surface_program(graph, port: str = "BaseColor", language: str = "glsl", samples: frozenset[str] = frozenset(),
                    material: dict | None = None, variant=None) -> str:
    """The fragment program :func:`surface_probe` draws for ``port``: GLSL, or the executed HLSL
    (what a cost count compiles, ``bench/nodes.py``). ``samples``: the fields the samples give."""
    _key, cg = _compiled(graph)
    out_expr, _dim = _out_expr(cg, port, language)
    settings = material_settings(cg, variant, material, tool="probe", emulated=frozenset())
    defines = sorted(material_keywords(cg, settings) | set(surface_defines(cg, _PASS)))
    textures = [_field_texture(name) for name in FIELDS] + [_interp_texture(name) for name in _interpolators(cg)]
    body = _body(textures, _field_exprs(set(samples), language), out_expr, language, _interp_exprs(cg))
    return _hlsl_source(cg, body, defines) if language == "hlsl" else _glsl_source(cg, body, defines)


def _column(samples: dict, name: str, n: int, spec: tuple[int, tuple[float, ...]] | None = None) -> np.ndarray:
    dim, default = spec or FIELDS[name]
    full = np.zeros((n, 4), dtype=np.float32)
    if name not in samples:
        full[:, :dim] = default
        return full
    a = np.asarray(samples[name], dtype=np.float32)
    if a.ndim != 2 or a.shape[0] != n or not 1 <= a.shape[1] <= dim:
        raise CustomLitError(f"surface probe: sample '{name}' has shape {a.shape}, expected ({n}, 1..{dim})")
    if not np.isfinite(a).all():
        row = int(np.argwhere(~np.isfinite(a))[0][0])
        raise CustomLitError(f"surface probe: sample '{name}' is not finite at row {row}")
    full[:, :dim] = default
    full[:, : a.shape[1]] = a
    return full


def surface_probe(graph, samples: dict[str, np.ndarray], *, port: str = "BaseColor", uniforms: dict | None = None,
                  material: dict | None = None, variant=None, language: str = "glsl") -> np.ndarray:
    """The value of master port ``port`` that the graph's surface function computes for each
    sample row: (n, the port's components) float32. See the module docstring for the keys."""
    check_language(language)
    _key, cg = _compiled(graph)
    interps = _interpolators(cg)
    unknown = sorted(set(samples) - set(FIELDS) - set(interps))
    if unknown:
        raise CustomLitError(f"surface probe: unknown sample key '{unknown[0]}' (expected: "
                             f"{', '.join([*FIELDS, *interps])})")
    lengths = {int(np.shape(v)[0]) for v in samples.values()}
    if len(lengths) != 1:
        raise CustomLitError("surface probe: every sample needs the same number of rows")
    n = lengths.pop()
    _out, dim = _out_expr(cg, port, language)
    settings = material_settings(cg, variant, material, tool="probe", emulated=frozenset())
    src = surface_program(graph, port, language, frozenset(samples), material, variant)
    ctx = gl_context()
    prog = _program(ctx, src, language)
    height = (n + WIDTH - 1) // WIDTH
    size = (WIDTH, height)
    texs = []
    try:
        columns = [(_field_texture(name), _column(samples, name, n)) for name in FIELDS]
        columns += [(_interp_texture(name), _column(samples, name, n, (dim, (0.0,) * dim)))
                    for name, dim in interps.items()]
        for unit, (uniform, column) in enumerate(columns):
            data = np.zeros((WIDTH * height, 4), dtype=np.float32)
            data[:n] = column
            tex = ctx.texture(size, 4, data.tobytes(), dtype="f4")
            tex.filter = (ctx.NEAREST, ctx.NEAREST)
            texs.append(tex)
            tex.use(unit)
            if uniform in prog:
                prog[uniform].value = unit
        _bind_graph_textures(ctx, prog, cg, len(columns), settings.textures)
        values = {**DEFAULT_UNIFORMS, **_material_values(cg, settings), **(uniforms or {})}
        for name, value in values.items():
            if name in prog:
                prog[name].value = value
        return _draw(ctx, prog, size, n)[:, :dim]
    finally:
        for t in texs:
            t.release()


def _draw(ctx, prog, size: tuple[int, int], n: int) -> np.ndarray:
    fbo = ctx.framebuffer(color_attachments=[ctx.texture(size, 4, dtype="f4")])
    try:
        fbo.use()
        ctx.viewport = (0, 0, *size)
        ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE | ctx.BLEND)
        fullscreen_triangle(getattr(prog, "program", prog)).render()
        return np.frombuffer(fbo.color_attachments[0].read(), dtype=np.float32).reshape(-1, 4)[:n].copy()
    finally:
        fbo.color_attachments[0].release()
        fbo.release()
