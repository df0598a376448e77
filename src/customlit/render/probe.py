"""The numeric probe: evaluate a graph's lighting model on the GPU for arbitrary samples.

This is the contract every numeric test and accuracy chart uses::

    customlit.probe(graph, samples, **options) -> np.ndarray (n, 3) float32

``samples`` maps names to arrays with one row per sample:

* ``N``, ``V``, ``L`` (n, 3): world-space unit vectors (normal, to the viewer, to the light);
* ``T`` (n, 3): the strand/tangent direction (models that read one; default: any unit vector
  perpendicular to N);
* ``light_color`` (n, 3) and ``attenuation`` (n,) (default 1);
* any master port of the model by name (``BaseColor`` (n, 3), ``Smoothness`` (n,), ...);
  ports not given take the model's defaults.

The result is the direct radiance from one light (``CL_DirectLight``: the model's direct term,
with the micro shadow when ``keywords`` has ``_MICRO_SHADOW``), or with ``indirect=True`` the model's
indirect term for the SH coefficients given as ``sh`` (a dict of URP's packed ``unity_SH*``
float4s, or (9, 3) radiance coefficients) and a uniform reflection colour ``env_color``. An unlit
model (``spec.lit`` false) takes no light: the result is its colour (``CalculateLighting``, before
fog) whatever the light samples say, and ``indirect=True`` is refused.

Samples are laid out one per texel of RGBA32F data textures, tiled ``width`` texels wide, so
one call handles millions of samples.
"""

from __future__ import annotations

import functools
import io
import os
import zipfile
from dataclasses import dataclass

import numpy as np

from customlit.compile.pipeline import CompiledGraph, compile_graph
from customlit.defs.features import feature_properties
from customlit.defs.urp import PREVIEW_PROFILE
from customlit.emit.glsl import GLSL
from customlit.emit.glsl_half import ROUND, GLSLHalf, round_helper
from customlit.emit.hlsl import HLSL
from customlit.emit.printer import Printer
from customlit.errors import CustomLitError, SourcePos, did_you_mean
from customlit.files import write_file_atomically
from customlit.graph.loader import load_graph
from customlit.graph.schema import Graph
from customlit.ir.passes import const_value
from customlit.ir.values import map_children, walk
from customlit.lang import ast as A
from customlit.lang.checker import Symbol
from customlit.lang.parser import parse_expression
from customlit.lang.types import Ty
from customlit.reference.sh import pack_unity_sh
from customlit.render.context import bind_model_textures, fullscreen_triangle, gl_context
from customlit.render.half_upload import stored_value
from customlit.render.hlsl_exec import check_language, hlsl_program, hlsl_source
from customlit.render.material import material_settings
from customlit.render.preview import UNITY_TEXTURE_DEFAULTS, load_texture, texel_size
from customlit.render.texture_kinds import kind_texture
from customlit.targets.library import glsl_uniforms, print_library, target_modules
from customlit.targets.templates import environment, template_text
from customlit.targets.variants import material_keywords_on, pass_variant

GEOMETRY = ("N", "V", "L", "T")
PRECISIONS = ("float", "half")
WIDTH = 1024
_VS = "#version 330 core\nin vec2 p;\nvoid main() { gl_Position = vec4(p, 0.0, 1.0); }\n"


@dataclass(frozen=True)
class _Layout:
    """Where each master port sits in the data textures (texture index, first channel)."""

    slots: dict[str, tuple[int, int, int]]  # port -> (texture, channel, components)
    textures: int


def _layout(ports: list[tuple[str, Ty]]) -> _Layout:
    slots: dict[str, tuple[int, int, int]] = {}
    tex, ch = 0, 0
    for name, ty in ports:
        n = ty.dim
        if ch + n > 4:
            tex, ch = tex + 1, 0
        slots[name] = (tex, ch, n)
        ch += n
    return _Layout(slots, tex + 1 if ports else 0)


def _port_types(cg: CompiledGraph) -> list[tuple[str, Ty]]:
    return [(p.name, p.type) for p in cg.spec.ports]


def _dialect(precision: str) -> GLSL:
    """The GLSL dialect of a precision: ``half`` rounds every half value to binary16."""
    return GLSLHalf() if precision == "half" else GLSL()


def _derived_default(cg: CompiledGraph, name: str, precision: str = "float", language: str = "glsl") -> str | None:
    """GLSL for a port default that names earlier ports (cloth's SheenColor = sqrt(BaseColor)),
    reading them from the probe's surface ``s``; None when the default is self-contained."""
    spec = cg.spec
    i = next(k for k, p in enumerate(spec.ports) if p.name == name)
    earlier = {p.name: Symbol(p.type, A.NameKind.PORT, writable=False) for p in spec.ports[:i]}
    expr = parse_expression(spec.ports[i].default, lambda line, col: None)
    if not any(isinstance(n, A.Var) and n.name in earlier for n in walk(expr)):
        return None
    e = cg.builder.resolve(expr, extra=earlier)

    def sub(x):
        if isinstance(x, A.Var) and x.name in earlier:
            m = A.Member(None, A.Var(None, "s"), x.name)
            m.ty = x.ty
            return m
        return map_children(x, sub)


    return Printer(HLSL() if language == "hlsl" else _dialect(precision)).expr(sub(e))


def _derived_ports(cg: CompiledGraph) -> set[str]:
    """Ports whose default names other ports, where the probe falls back to the default (the graph
    leaves them unconnected, or connects them to something other than a constant, which the probe
    does not evaluate for any port): it computes them from the sampled ports, as the default would."""
    out = set()
    for p in cg.spec.ports:
        e = cg.passes["ForwardLit"].ir.ports.get(p.name)
        connected_constant = p.name in cg.graph.inputs and e is not None and const_value(e) is not None
        if not connected_constant and _derived_default(cg, p.name) is not None:
            out.add(p.name)
    return out


@functools.lru_cache(maxsize=32)
def _program_source(graph_key: str, indirect: bool, keywords: frozenset[str],
                    derived: frozenset[str] = frozenset(),
                    precision: str = "float", language: str = "glsl") -> tuple[str, tuple[str, ...], _Layout]:
    cg = _GRAPHS[graph_key]
    half = precision == "half"

    def h(text: str) -> str:
        return f"{ROUND}({text})" if half else text

    layout = _layout(_port_types(cg))
    textures = [f"probeGeom{i}" for i in range(5)] + [f"probePort{i}" for i in range(layout.textures)]
    ports = []
    for name, pty in _port_types(cg):
        tex, ch, n = layout.slots[name]
        comps = "xyzw"[ch: ch + n]
        value = f"d_probePort{tex}.{comps}"
        if half and pty.base == "half":
            value = h(value)
        ports.append((name, _derived_default(cg, name, precision, language) if name in derived else value))
    unlit = not cg.spec.lit
    if unlit:  # no CL_ModelSetup / CL_DirectLight: the model's whole output is CalculateLighting
        roots = {"CalculateLighting"}
    else:
        roots = {"CL_ModelSetup", "CL_ModelIndirect" if indirect else "CL_DirectLight", "SampleSH"}
    template_vars = {"textures": textures, "ports": ports, "indirect": indirect, "unlit": unlit}
    if language == "hlsl":
        body = environment().get_template("hlsl/probe.frag.j2").render(**template_vars)
        return hlsl_source(cg, roots, keywords, body), tuple(textures), layout
    body = environment().get_template("glsl/probe.frag.j2").render(**template_vars, h=h)
    library = print_library(target_modules(cg.library, "glsl"), roots, _dialect(precision))
    # The template rounds URP's half inputs even where the model's code never rounds a value.
    rounding = [round_helper()] if half and not any(line.startswith("float cl_h(") for line in library.helpers) else []
    textures_decl = [f"uniform sampler2D {t};" for t in cg.textures()]  # a custom model's code samples them
    defines = [f"#define {k}" for k in sorted(keywords)]
    if half:  # URP's Common.hlsl on a platform that prefers half: its fp16 guards are on
        defines.append("#define CL_REAL_IS_HALF")
    src = "\n".join(["#version 330 core", *defines, template_text("glsl/urp_defines.glsl"),
                     *glsl_uniforms(cg.uniforms()), *textures_decl, *rounding, *library.lines(), body])
    return src, tuple(textures), layout


def probe_program_source(graph, indirect: bool = False, keywords=()) -> str:
    """The fragment program :func:`probe` draws for ``graph`` with its ports at their defaults (the
    program the bench counts and tests compare with hand-written code)."""
    key, cg = _compiled(graph)
    return _program_source(key, indirect, frozenset(keywords), frozenset(_derived_ports(cg)))[0]


_GRAPHS: dict[str, CompiledGraph] = {}


def _compiled(graph: str | Graph | CompiledGraph) -> tuple[str, CompiledGraph]:
    if isinstance(graph, CompiledGraph):
        cg = graph
    elif isinstance(graph, Graph):
        cg = compile_graph(graph, PREVIEW_PROFILE)
    else:
        key = f"path:{graph}"
        if key not in _GRAPHS:
            _GRAPHS[key] = compile_graph(load_graph(str(graph)), PREVIEW_PROFILE)
        return key, _GRAPHS[key]
    key = f"id:{id(cg)}"
    _GRAPHS[key] = cg
    return key, cg


def _column(samples: dict, key: str, n: int, dim: int, default=None) -> np.ndarray:
    if key not in samples:
        if default is None:
            shape = f"({n}, {dim})" if dim > 1 else f"({n},)"
            raise CustomLitError(f"probe: missing sample key '{key}' (expected shape {shape})")
        return np.broadcast_to(np.asarray(default, dtype=np.float32), (n, dim) if dim > 1 else (n,))
    a = np.asarray(samples[key], dtype=np.float32)
    want = (n, dim) if dim > 1 else (n,)
    if dim == 1 and a.shape == (n, 1):
        a = a[:, 0]
    if a.shape != want:
        raise CustomLitError(f"probe: sample '{key}' has shape {a.shape}, expected {want}")
    bad = ~np.isfinite(a)
    if bad.any():
        row = int(np.argwhere(bad)[0][0])
        raise CustomLitError(f"probe: sample '{key}' is not finite at row {row} ({a[row]})",
                             hint="every sample must be a finite number")
    return a


def _default_tangent(N: np.ndarray) -> np.ndarray:
    helper = np.where(np.abs(N[:, 1:2]) < 0.99, np.array([[0.0, 1.0, 0.0]]), np.array([[1.0, 0.0, 0.0]]))
    t = np.cross(helper, N)
    return (t / np.maximum(np.linalg.norm(t, axis=1, keepdims=True), 1e-20)).astype(np.float32)


def probe(graph, samples: dict[str, np.ndarray], *, indirect: bool = False, sh=None,
          env_color=(0.0, 0.0, 0.0), uniforms: dict | None = None, keywords=(), variant=None,
          material=None, precision: str = "float", language: str = "glsl") -> np.ndarray:
    """Evaluate the graph's lighting model for each sample; returns (n, 3) float32 radiance.

    The material is the one Unity creates from the ``.shader``, as the preview draws it: its
    keyword defaults are on (a graph whose ``_MICRO_SHADOW`` defaults to on is probed with it) and
    its properties at their defaults. ``variant``: keyword overrides (``{"_MICRO_SHADOW": False}``
    or ``["_MICRO_SHADOW=off"]``, as ``--variant``); ``material``: property values (as ``--set``:
    ``{"_MicroShadowStrength": 0.5}``, a texture's image path), see :mod:`customlit.render.material`.
    ``keywords``: keywords defined on top (e.g. ``{"_MICRO_SHADOW"}``, which then reads ``Occlusion``
    and the ``_MicroShadowStrength`` uniform); ``uniforms``: raw uniform values, set last.
    ``graph`` is a path, a loaded Graph or a CompiledGraph. ``precision="half"`` rounds every value
    the HLSL declares ``half`` to binary16 after each operation (:mod:`customlit.emit.glsl_half`),
    URP's half inputs included, so the result is what a mobile GPU computes. ``language="hlsl"``
    runs the HLSL emitter's code instead of the GLSL emitter's (see :mod:`customlit.render.hlsl_exec`);
    the half emulation is a GLSL dialect, so it runs with ``language="glsl"`` only."""
    if precision not in PRECISIONS:
        raise CustomLitError(f"probe: unknown precision '{precision}' (expected one of {', '.join(PRECISIONS)})")
    check_language(language)
    if precision == "half" and language == "hlsl":
        raise CustomLitError("probe: --precision half emulates half in the GLSL emitter's code; it cannot run "
                             "with --language hlsl", hint="drop one of the two")
    if "N" not in samples:
        raise CustomLitError("probe: missing sample key 'N' (expected shape (n, 3))")
    if np.ndim(samples["N"]) != 2:
        raise CustomLitError(f"probe: sample 'N' has shape {np.shape(samples['N'])}, expected (n, 3)")
    n = int(np.asarray(samples["N"]).shape[0])
    if n == 0:
        return np.zeros((0, 3), dtype=np.float32)
    key, cg = _compiled(graph)
    if indirect and not cg.spec.lit:
        raise CustomLitError(f"probe: the {cg.spec.name} model takes no light, so it has no indirect term "
                             "(probe it without indirect to get its colour)")
    known = set(GEOMETRY) | {"light_color", "attenuation"} | {p for p, _ in _port_types(cg)}
    for k in samples:
        if k not in known:
            hint = did_you_mean(k, known)
            raise CustomLitError(f"probe: unknown sample key '{k}'" + (f" ({hint})" if hint else ""))
    N = _column(samples, "N", n, 3)
    lit = cg.spec.lit and not indirect  # the samples describe a light
    geom = [N, _column(samples, "V", n, 3, default=None if cg.spec.lit else (0.0, 0.0, 1.0)),
            _column(samples, "L", n, 3, default=None if lit else (0.0, 1.0, 0.0))]
    geom.append(_column(samples, "T", n, 3) if "T" in samples else _default_tangent(N))
    color = _column(samples, "light_color", n, 3, default=None if lit else (0.0, 0.0, 0.0))
    atten = _column(samples, "attenuation", n, 1, default=1.0)

    settings = material_settings(cg, variant, material, tool="probe", emulated=frozenset())
    defines = set(keywords) | material_keywords(cg, settings)
    if cg.graph.surface.blend == "premultiply":  # what the shipped forward pass computes (see common.hlsl)
        defines.add("CL_ALPHA_PREMULTIPLY")
    # Ports the samples leave out whose default names other ports (SheenColor = sqrt(BaseColor))
    # are computed from those ports in the shader, as the graph's own default would be.
    derived = frozenset(p for p in _derived_ports(cg) if p not in samples)
    src, textures, layout = _program_source(key, indirect, frozenset(defines), derived, precision, language)
    ctx = gl_context()
    prog = _program(ctx, src, language)
    height = (n + WIDTH - 1) // WIDTH
    size = (WIDTH, height)

    def upload(arr4: np.ndarray):
        full = np.zeros((WIDTH * height, 4), dtype=np.float32)
        full[:n] = arr4
        return ctx.texture(size, 4, full.tobytes(), dtype="f4")

    data = [np.concatenate([g, np.zeros((n, 1), np.float32)], axis=1) for g in geom]
    data.append(np.concatenate([color, atten[:, None]], axis=1))
    ports = [np.zeros((n, 4), dtype=np.float32) for _ in range(layout.textures)]
    defaults = _port_defaults(cg)
    for name, _pty in _port_types(cg):
        tex, ch, dim = layout.slots[name]
        ports[tex][:, ch: ch + dim] = _column(samples, name, n, dim, default=defaults[name]).reshape(n, dim)
    texs = [upload(a) for a in data + ports]
    try:
        for unit, (name, tex) in enumerate(zip(textures, texs, strict=True)):
            tex.filter = (ctx.NEAREST, ctx.NEAREST)
            tex.use(unit)
            if name in prog:
                prog[name].value = unit
        # Units: the data textures, then the model's own textures, then the indirect cubemap.
        next_unit = bind_model_textures(ctx, prog, cg, len(textures))
        next_unit = _bind_graph_textures(ctx, prog, cg, next_unit, settings.textures)
        values = {**_material_values(cg, settings, precision), **(uniforms or {})}
        _set_uniforms(ctx, prog, cg, indirect, sh, env_color, values, next_unit)
        fbo = ctx.framebuffer(color_attachments=[ctx.texture(size, 4, dtype="f4")])
        fbo.use()
        ctx.viewport = (0, 0, WIDTH, height)
        # One context serves renders and probes: set every state the draw depends on.
        ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE | ctx.BLEND)
        fullscreen_triangle(getattr(prog, "program", prog)).render()
        out = np.frombuffer(fbo.color_attachments[0].read(), dtype=np.float32).reshape(-1, 4)[:n, :3].copy()
        fbo.color_attachments[0].release()
        fbo.release()
    finally:
        for t in texs:
            t.release()
    return out


def material_keywords(cg: CompiledGraph, settings) -> set[str]:
    """The material keywords the ForwardLit variant of this material defines (its defaults and
    ``settings``' overrides, where the pass declares them), as the preview compiles them; no
    pipeline keyword: the probe draws no scene."""
    own = material_keywords_on(cg, settings.keywords)
    return set(pass_variant(cg, "ForwardLit", frozenset(), settings.keywords) & own)


def _material_values(cg: CompiledGraph, settings, precision: str = "float") -> dict[str, object]:
    """Uniform values of the material's properties: the graph's defaults, then ``--set``'s (a
    ``precision: half`` property's rounded to binary16 in a half run)."""
    out: dict[str, object] = {}
    for p in cg.graph.properties.values():
        if p.is_texture or p.default is None:
            continue
        out[p.name] = tuple(float(x) for x in p.default) if isinstance(p.default, list) else \
            int(p.default) if p.type == "int" else float(p.default)
    for name, v in settings.values.items():
        prop = cg.graph.properties.get(name)
        out[name] = v if isinstance(v, tuple) else int(v) if prop is not None and prop.type == "int" else float(v)
    return {name: stored_value(cg.graph.properties.get(name), v, precision) for name, v in out.items()}


def _port_defaults(cg: CompiledGraph) -> dict[str, list[float]]:
    out = {}
    for p in cg.spec.ports:
        e = cg.passes["ForwardLit"].ir.ports.get(p.name)
        v = None
        if e is not None:
            v = const_value(e)
        if v is None and p.name in _derived_ports(cg):
            out[p.name] = [0.0] * p.type.dim  # computed in the shader (see _derived_default)
            continue
        if v is None:
            v = const_value(cg.builder.resolve(parse_expression(p.default, lambda line, col: None)))
        out[p.name] = list(np.broadcast_to(v, (p.type.dim,))) if v is not None else [0.0] * p.type.dim
    return out


_PROGRAMS: dict[tuple[int, str], object] = {}
_GRAPH_TEXTURES: dict[tuple, object] = {}


def _bind_graph_textures(ctx, prog, cg: CompiledGraph, first_unit: int, files: dict[str, str] | None = None) -> int:
    """Bind the graph's texture properties that the model's own code samples (a custom model's
    ramp), from ``files`` (``--set``'s images), the file the graph names or Unity's default
    colour, with the graph's filter and wrap but no mipmaps: neighbouring probe texels are
    unrelated samples, so the derivatives that would pick a mip level mean nothing. Returns the
    next unit."""
    unit = first_unit
    ctx.clear_samplers()  # a preview's inline sampler states (render/samplers.py) must not apply here
    for name in cg.textures():
        if name not in prog and name + "_TexelSize" not in prog:
            continue
        prop = cg.graph.properties[name]
        state = cg.builder.samplers.get(name, {"filter": "linear", "wrap": "repeat"})
        path = os.path.join(os.path.dirname(cg.graph.path), prop.file) if prop.file else None
        path = (files or {}).get(name, path)
        key = (id(ctx), path, prop.default, tuple(prop.attributes), state["filter"], state["wrap"], prop.type,
               prop.flipbook)
        if key not in _GRAPH_TEXTURES and prop.type != "texture2d":
            _GRAPH_TEXTURES[key] = kind_texture(ctx, prop, path, UNITY_TEXTURE_DEFAULTS[prop.default], state)
        if key not in _GRAPH_TEXTURES:
            if path is not None:
                tex = load_texture(ctx, path, prop)
            else:
                tex = ctx.texture((1, 1), 4, np.asarray(UNITY_TEXTURE_DEFAULTS[prop.default], dtype="f4").tobytes(),
                                  dtype="f4")
            mode = ctx.NEAREST if state["filter"] == "point" else ctx.LINEAR
            tex.filter = (mode, mode)
            tex.repeat_x = tex.repeat_y = state["wrap"] != "clamp"
            _GRAPH_TEXTURES[key] = tex
        tex = _GRAPH_TEXTURES[key]
        if name in prog:
            tex.use(unit)
            prog[name].value = unit
            unit += 1
        if name + "_TexelSize" in prog:
            prog[name + "_TexelSize"].value = texel_size(tex)
    return unit


def _program(ctx, src: str, language: str = "glsl"):
    if language == "hlsl":
        return hlsl_program(ctx, _VS, src)
    key = (id(ctx), src)
    if key not in _PROGRAMS:
        _PROGRAMS[key] = ctx.program(vertex_shader=_VS, fragment_shader=src)
    return _PROGRAMS[key]


def _set_uniforms(ctx, prog, cg, indirect, sh, env_color, extra, first_unit: int) -> None:
    values: dict[str, object] = {"unity_SpecCube0_HDR": (1.0, 1.0, 1.0, 1.0), "_ScreenParams": (1.0, 1.0, 2.0, 2.0)}
    values.update({fp.name: float(fp.default) for fp in feature_properties()})
    if indirect:
        if sh is None:
            sh = np.zeros((9, 3))
        packed = sh if isinstance(sh, dict) else pack_unity_sh(np.asarray(sh, dtype=np.float64))
        values.update({k: tuple(float(x) for x in v) for k, v in packed.items()})
        cube = _uniform_cube(ctx, tuple(float(c) for c in env_color))
        cube.use(first_unit)
        values["unity_SpecCube0"] = first_unit
    values.update(extra)
    for name, value in values.items():
        if name in prog:
            prog[name].value = value


@functools.lru_cache(maxsize=8)
def _cube_cache(ctx_id: int, color: tuple[float, float, float]):
    ctx = gl_context()
    data = np.tile(np.array([*color, 1.0], dtype=np.float32), (6, 1))
    cube = ctx.texture_cube((1, 1), 4, data.tobytes(), dtype="f4")
    return cube


def _uniform_cube(ctx, color):
    return _cube_cache(id(ctx), color)


def probe_command(args) -> int:
    """``customlit probe GRAPH --inputs in.npz --out out.npy``."""
    if not os.path.isfile(args.inputs):
        raise CustomLitError("no such input file", SourcePos(args.inputs, 1, 1), "write one with numpy.savez")

    where = SourcePos(args.inputs, 1, 1)
    try:
        z = np.load(args.inputs, allow_pickle=False)
    except (ValueError, OSError, EOFError, zipfile.BadZipFile) as exc:
        raise CustomLitError(f"the inputs file is not an .npz of arrays ({exc.__class__.__name__})", where,
                             "write it with numpy.savez(path, N=..., V=..., L=..., ...)") from None
    if not isinstance(z, np.lib.npyio.NpzFile):
        raise CustomLitError("the inputs file holds one array, not named samples", where,
                             "write it with numpy.savez(path, N=..., V=..., L=..., ...)")
    try:
        with z:
            samples = {k: z[k] for k in z.files}
    except (ValueError, OSError, zipfile.BadZipFile) as exc:  # an object array needs pickle: refused
        raise CustomLitError(f"the inputs file is not an .npz of arrays ({exc.__class__.__name__})", where,
                             "write it with numpy.savez(path, N=..., V=..., L=..., ...)") from None
    if not samples:
        raise CustomLitError("the inputs file holds no arrays", where, "write N, V, L and light_color at least")
    try:
        out = probe(args.graph, samples, indirect=args.indirect, variant=list(args.variant), material=list(args.set),
                    precision=getattr(args, "precision", "float"), language=getattr(args, "language", "glsl"))
    except CustomLitError as exc:
        if exc.pos is not None:
            raise
        raise CustomLitError(exc.message, where, exc.hint) from None


    buf = io.BytesIO()
    np.save(buf, out)
    write_file_atomically(args.out, buf.getvalue())
    print(f"probed {out.shape[0]} samples -> {args.out}")
    return 0
