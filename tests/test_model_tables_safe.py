"""Model data textures are shader defaults no material can replace, and each model's code is safe
when the table is missing or wrong anyway.

Unity binds its white default to a cleared or script-created material's texture slot, and a
white cloth DFG decodes to E = 1e6. So the ``.shader`` declares each table
``[NonModifiableTextureData]`` (hidden), the ``.meta`` lists it under ``nonModifiableTextures`` with
its GUID, and every table bound white or black gives finite, bounded probe output. The tables come
from the model registry, so a model that adds one is covered without editing this file."""

from __future__ import annotations

import numpy as np
import pytest

from customlit.defs.models import MODELS, TextureData
from customlit.models.png16 import encode_png16

#: A unit white light on albedo <= 1: what any model returns stays far below this. A table read
#: raw where it should have been bounded (E = t / (1 - t) of a white texel) exceeds it by 10^4.
BOUND = 100.0
VS = "#version 330 core\nin vec2 p;\nvoid main() { gl_Position = vec4(p, 0.0, 1.0); }\n"
TABLES = [(model, tex) for model, spec in sorted(MODELS.items()) for tex in spec.textures]


def _graph_text(model: str, options: str = "") -> str:
    opts = f", options: {{{options}}}" if options else ""
    return f"customlit: 1\nshader: CustomLit/T{model}\nlighting: {{model: {model}{opts}}}\n"


def _options_using(model: str, name: str) -> str:
    """The model's options (YAML flow text) under which its table ``name`` is shipped and read: the
    defaults, else the first single option value that turns it on (hair's ``fit: tabulated``)."""
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph_text

    candidates = [""] + [f"{o.name}: {v}" for o in MODELS[model].options if not o.multi
                         for v in o.values if v != o.default]
    for options in candidates:
        cg = compile_graph(load_graph_text(_graph_text(model, options)))
        if name in [t.name for t in cg.model.textures()]:
            return options
    raise AssertionError(f"no option of {model} ships its table {name}")


def _plain(value: int, like: TextureData) -> TextureData:
    """Unity's 4x4 default texture in this table's file format: every channel ``value``."""
    channels = 3
    return TextureData(like.file, encode_png16(np.full((4, 4, channels), value, np.uint16)), 4, 4)


def _graph(write, model: str, name: str) -> str:
    return str(write(f"{model}.yaml", _graph_text(model, _options_using(model, name))))


def _samples(cg, n: int = 4096) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(16)

    def unit(k):
        v = rng.normal(size=(k, 3))
        return v / np.linalg.norm(v, axis=1, keepdims=True)

    N = np.tile([[0.0, 0.0, 1.0]], (n, 1))
    V, L = unit(n), unit(n)
    V[:, 2] = np.abs(V[:, 2])  # the viewer in front; the light anywhere
    out = {"N": N, "V": V, "L": L, "light_color": np.ones((n, 3))}
    for p in cg.spec.ports:
        if p.range is not None or p.name in ("Curvature", "Smoothness"):
            out[p.name] = rng.uniform(0.0, 1.0, size=n) if p.type.dim == 1 else rng.uniform(0, 1, (n, p.type.dim))
        elif p.type.dim == 3 and p.name in ("BaseColor", "SheenColor", "SubsurfaceColor"):
            out[p.name] = rng.uniform(0.0, 1.0, size=(n, 3))
    return out


def _probe_both(cg) -> np.ndarray:
    from customlit import probe

    s = _samples(cg)
    direct = probe(cg, s)
    sh = np.zeros((9, 3))
    sh[0] = 1.0
    indirect = probe(cg, {k: v for k, v in s.items() if k not in ("L", "light_color")}, indirect=True, sh=sh,
                     env_color=(1.0, 1.0, 1.0))
    return np.concatenate([direct, indirect])


def test_the_registry_has_tables_and_an_option_set_uses_each():
    """Every table is used by its model's default options or by one option value, so the tests
    below bind it."""
    assert TABLES, "no model declares a data texture"
    for model, tex in TABLES:
        _options_using(model, tex.name)


@pytest.mark.parametrize("value", [65535, 0], ids=["white", "black"])
@pytest.mark.parametrize("model, tex", TABLES, ids=[f"{m}-{t.name}" for m, t in TABLES])
def test_a_white_or_black_table_gives_bounded_finite_output(write, monkeypatch, model, tex, value):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph

    cg = compile_graph(load_graph(_graph(write, model, tex.name)), "urp17")
    real = cg.model_textures()
    swapped = [(t, _plain(value, d) if t.name == tex.name else d) for t, d in real]
    shipped = float(_probe_both(cg).max())
    monkeypatch.setattr(cg, "model_textures", lambda: swapped)
    out = _probe_both(cg)
    assert np.isfinite(out).all()
    assert out.min() >= 0.0
    # Hair's narrow longitudinal lobes peak far above 1 with the shipped table too (about 60 here).
    # Its reads are clamped to the table's per-lobe maxima, which a white table reaches at every
    # angle at once (about 3.4x the shipped peak); an unbounded decode gives 10^4 times more.
    assert out.max() < max(BOUND, 4.0 * shipped), (model, tex.name, float(out.max()), shipped)


def _table_readers(cg, name: str):
    """The library functions (as compiled for this graph's options) whose body samples the table
    ``name`` and whose parameters are all scalar floats: the decoders, evaluated directly below."""
    from customlit.lang import ast as A
    from customlit.lang.tree import find_all
    from customlit.targets.library import target_modules

    found = []
    for module in target_modules(cg.library, "glsl"):
        for f in find_all(module, A.FuncDef):
            if f.body is None or not any(v.name == name for v in find_all(f.body, A.Var)):
                continue
            if f.params and all(p.type_.base in ("float", "half") and p.type_.dim == 1 and p.qual == "in"
                                for p in f.params):
                found.append(f)
    return found


def _evaluate(cg, func, data: TextureData) -> np.ndarray:
    """``func`` over a grid of its arguments in [-1, 1] (each an argument its caller clamps or
    not), with ``data`` bound as the table: (samples, components) float32."""
    from customlit.emit.glsl import GLSL
    from customlit.render.context import fullscreen_triangle, gl_context, model_data_texture
    from customlit.targets.library import glsl_uniforms, print_library, target_modules
    from customlit.targets.templates import template_text

    side = 33
    lib = print_library(target_modules(cg.library, "glsl"), {func.name}, GLSL())
    args = ", ".join(f"a[{i % 2}]" for i in range(len(func.params)))
    call = f"{func.name}({args})"
    rgb = {1: f"vec3({call})", 2: f"vec3({call}, 0.0)", 3: call, 4: f"({call}).xyz"}[func.ret.dim]
    body = f"""out vec4 outValue;
void main() {{
    vec2 a = (gl_FragCoord.xy - 0.5) / {side - 1}.0 * 2.0 - 1.0;
    outValue = vec4({rgb}, 1.0);
}}"""
    src = "\n".join(["#version 330 core", template_text("glsl/urp_defines.glsl"), *glsl_uniforms(cg.uniforms()),
                     *lib.lines(), body])
    ctx = gl_context()
    prog = ctx.program(vertex_shader=VS, fragment_shader=src)
    for tex, _d in cg.model_textures():
        if tex.name in prog:
            model_data_texture(ctx, data).use(0)
            prog[tex.name].value = 0
        if tex.name + "_TexelSize" in prog:
            prog[tex.name + "_TexelSize"].value = (1 / data.width, 1 / data.height, data.width, data.height)
    fbo = ctx.framebuffer(color_attachments=[ctx.texture((side, side), 4, dtype="f4")])
    try:
        fbo.use()
        ctx.viewport = (0, 0, side, side)
        ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE | ctx.BLEND)
        fullscreen_triangle(prog).render()
        return np.frombuffer(fbo.color_attachments[0].read(), dtype=np.float32).reshape(-1, 4)[:, :3].copy()
    finally:
        fbo.color_attachments[0].release()
        fbo.release()
        prog.release()


@pytest.mark.parametrize("value", [65535, 0], ids=["white", "black"])
@pytest.mark.parametrize("model, tex", TABLES, ids=[f"{m}-{t.name}" for m, t in TABLES])
def test_each_table_decoder_is_bounded_over_a_white_or_black_table(write, model, tex, value):
    """The functions that read the table give a value in its physical range whatever texture is
    bound (cloth's E in [0, 1], skin's scattering in [0, 1]), not only after their callers clamp:
    a white DFG decoded to E = 1e6 before its clamp."""
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph

    cg = compile_graph(load_graph(_graph(write, model, tex.name)), "urp17")
    readers = _table_readers(cg, tex.name)
    assert readers, f"no function of {model} with float parameters reads {tex.name}"
    data = dict((t.name, d) for t, d in cg.model_textures())[tex.name]
    for func in readers:
        for bound in (data, _plain(value, data)):
            out = _evaluate(cg, func, bound)
            assert np.isfinite(out).all(), func.name
            assert out.min() >= 0.0 and out.max() <= 1.0 + 1e-6, (func.name, float(out.min()), float(out.max()))


RAW_HLSL = """
struct CL_ModelData { half3 albedo; };
CL_ModelData CL_ModelSetup(CustomLitSurface s, InputData inputData)
{ CL_ModelData m; m.albedo = s.BaseColor; return m; }
half3 CL_ModelDirect(CL_ModelData m, CustomLitSurface s, Light light, InputData inputData)
{
    float t = SAMPLE_TEXTURE2D_LOD(_RawLUT, sampler_RawLUT, float2(0.5, 0.5), 0.0).r;
    return m.albedo * (t / max(1.0 - t, 1.0e-6));
}
half3 CL_ModelIndirect(CL_ModelData m, CustomLitSurface s, InputData inputData, half occlusion)
{ return m.albedo * 0.0; }
"""


def make_raw(options: dict) -> TextureData:
    return _plain(16384, TextureData("RawLUT_4x4.png", b"", 4, 4))


def test_the_check_catches_a_table_decoded_without_a_bound(write, monkeypatch):
    """What the guard is for: a model that decodes t / (1 - t) unclamped, as cloth did, gives a
    sane value over its own table and 1e6 over white, which the test above refuses."""
    from customlit.compile.pipeline import compile_graph
    from customlit.defs import models
    from customlit.defs.models import ModelSpec, ModelTexture
    from customlit.graph.loader import load_graph
    from customlit.ir import library

    spec = ModelSpec(name="raw", title="Raw", doc="test model: an unbounded table decode",
                     ports=models.COMMON_PORTS + models.SURFACE_PORTS,
                     modules=("common.hlsl", "raw.hlsl", "lightloop.hlsl"),
                     textures=(ModelTexture("_RawLUT", "Raw LUT", None, f"{__name__}:make_raw", "a table"),))
    monkeypatch.setitem(models.MODELS, "raw", spec)
    real = library.load_library_module

    def load(package, name, shown=None):
        if name == "raw.hlsl":
            from customlit.lang.parser import parse_module

            return parse_module(RAW_HLSL, "raw.hlsl")
        return real(package, name, shown)

    monkeypatch.setattr(library, "load_library_module", load)
    library._checked_library.cache_clear()
    try:
        cg = compile_graph(load_graph(_graph(write, "raw", "_RawLUT")), "urp17")
        assert _probe_both(cg).max() < 1.0  # its own table: t = 1/4, E = 1/3
        white = [(t, _plain(65535, d)) for t, d in cg.model_textures()]
        monkeypatch.setattr(cg, "model_textures", lambda: white)
        assert _probe_both(cg).max() > BOUND
    finally:
        library._checked_library.cache_clear()


@pytest.mark.parametrize("model, tex", TABLES, ids=[f"{m}-{t.name}" for m, t in TABLES])
def test_tables_are_non_modifiable_shader_defaults(run_cli, write, tmp_path, model, tex):
    """Hidden and non-modifiable in the .shader; in the .meta's nonModifiableTextures (not
    defaultTextures) by the GUID of the shipped file's own .meta."""
    import re

    options = _options_using(model, tex.name)
    head = _graph_text(model, options).replace("\nlighting:", f"\nname: T{model}\nlighting:")
    g = write(f"{model}.yaml", head +
              "properties:\n  _Art: {type: texture2d, file: art.png}\ninputs:\n  BaseColor: \"SAMPLE_TEXTURE2D(_Art, "
              "sampler_Art, uv0).rgb\"\n")
    from PIL import Image

    Image.new("RGB", (2, 2), (200, 100, 50)).save(tmp_path / "art.png")
    code, _o, err = run_cli("build", g, "--out", tmp_path / "out")
    assert code == 0, err
    out = tmp_path / "out"
    shader = (out / f"T{model}.shader").read_text()
    line = next(ln.strip() for ln in shader.splitlines() if f" {tex.name}(" in ln)
    assert line == ('[HideInInspector][NonModifiableTextureData][NoScaleOffset] '
                    f'{tex.name}("{tex.label}", 2D) = "white" {{}}')
    meta = (out / f"T{model}.shader.meta").read_text()
    png = next(p for p in (out / "Textures").glob("*.png") if p.name != "art.png")
    table_guid = re.search(r"^guid: (\w+)$", (png.parent / (png.name + ".meta")).read_text(), re.M).group(1)
    art_guid = re.search(r"^guid: (\w+)$", (out / "Textures" / "art.png.meta").read_text(), re.M).group(1)
    assert (f"  defaultTextures:\n  - _Art: {{fileID: 2800000, guid: {art_guid}, type: 3}}\n"
            f"  nonModifiableTextures:\n  - {tex.name}: {{fileID: 2800000, guid: {table_guid}, type: 3}}\n") in meta
