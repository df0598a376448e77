"""Skin instruments: the LUT's error against the direct integral by size (and Yeung's fit), the
cost of each option (SPIR-V instructions, llvmpipe time per light, deep scattering on and off),
the deep-scattering probe on synthetic inputs (:func:`evaluate_deep_scattering`, which the skin
tests use) and thickness against analytic shapes. The project's tables and charts (docs/skin.md)
and the flicker measured on the sample skin scene are the repository's bench/skin.py and
bench/skin_flicker.py.

* **LUT error**: each table, bilinear-sampled as the shader samples it (texel centres on the
  coordinate ends, ``reference.skin.bilinear``), against the direct integral (the generator's
  float64 quadrature, which ``tests/test_skin.py`` holds to 1e-9 of ``reference.skin``) on a
  fixed dense grid: 1025 N·L columns (and N·L = 0) by 513 curvature rows.
"""

from __future__ import annotations

import dataclasses
import functools
import os
import re
import statistics
import subprocess
import tempfile
import time

import numpy as np

from customlit.check import stub_root
from customlit.compile.pipeline import CompiledGraph
from customlit.defs.models import MODELS
from customlit.emit.glsl import GLSL
from customlit.measure import kernel as lit_kernel
from customlit.measure.accuracy import Accuracy
from customlit.measure.spirv import SpirvCounts, optimized_counts
from customlit.measure.variants import model_graph
from customlit.models.skin import lut as skin_lut
from customlit.models.textures import texels
from customlit.reference import skin as ref
from customlit.reference.attenuation import light_params
from customlit.render.context import fullscreen_triangle, gl_context
from customlit.targets.library import glsl_uniforms, print_library, target_modules
from customlit.targets.templates import template_text
from customlit.targets.urp import include_name, lighting_include
from customlit.tools import tool

#: The LUT sizes charted: squares, the same widths + 1 (a column on N·L = 0), and the non-square
#: tables with a short curvature axis (the integral is smooth in v, kinked in N·L).
SQUARE = (16, 32, 64, 128, 256, 512)
SIZES: tuple[tuple[int, int], ...] = (
    tuple((n, n) for n in SQUARE) + tuple((n + 1, n) for n in SQUARE)
    + tuple((w, h) for w in (33, 65, 129, 257, 513) for h in (16, 32, 64) if w > h + 1)
    + ((64, 32), (128, 32), (256, 32))
)
#: The criterion for the default size: max error <= half an 8-bit step.
THRESHOLD = 0.5 / 255.0
#: Deep scattering's shadow-map thickness reads, as the model spec lists them.
FILTERS = next(o for o in MODELS["skin"].options if o.name == "filter").values


# ---- LUT error ---------------------------------------------------------------------------------

@dataclasses.dataclass(frozen=True)
class TruthGrid:
    u: np.ndarray
    v: np.ndarray
    values: np.ndarray  # (len(v), len(u), 3)


def truth_grid(nu: int = 1024, nv: int = 512) -> TruthGrid:
    u = np.unique(np.concatenate([np.arange(nu + 1) / nu, [0.5]]))
    v = np.arange(nv + 1) / nv
    return TruthGrid(u, v, skin_lut.preintegrate(u, v))


def table_error(table: np.ndarray, truth: TruthGrid) -> tuple[float, float]:
    """(max, mean) absolute error of ``table`` (H, W, 3, row 0 = v of 0) sampled bilinearly."""
    uu, vv = np.meshgrid(truth.u, truth.v)
    err = np.abs(ref.bilinear(table, uu, vv).reshape(truth.values.shape) - truth.values)
    return float(err.max()), float(err.mean())


def lut_table(w: int, h: int) -> np.ndarray:
    """The shipped table (16-bit) as the GPU reads it."""
    return texels(skin_lut.make_texture({"lut": f"{w}x{h}"})).astype(np.float64)


def fit_error(truth: TruthGrid) -> tuple[float, float]:
    uu, vv = np.meshgrid(truth.u, truth.v)
    fit = ref.yeung_fit(2.0 * uu - 1.0, vv).reshape(truth.values.shape)
    err = np.abs(fit - truth.values)
    return float(err.max()), float(err.mean())


@dataclasses.dataclass(frozen=True)
class LutRow:
    width: int
    height: int
    max_error: float
    mean_error: float

    @property
    def texture_bytes(self) -> int:
        return self.width * self.height * 6  # RGB, 16 bits a channel, no mipmaps

    @property
    def label(self) -> str:
        return f"{self.width}x{self.height}"


def lut_errors(sizes=SIZES, truth: TruthGrid | None = None) -> list[LutRow]:
    truth = truth or truth_grid()
    return [LutRow(w, h, *table_error(lut_table(w, h), truth)) for w, h in sizes]


def pick_default(rows: list[LutRow]) -> LutRow:
    """The smallest table (in texels, then width) within THRESHOLD."""
    ok = [r for r in rows if r.max_error <= THRESHOLD]
    return min(ok, key=lambda r: (r.width * r.height, r.width))


def generation_seconds(w: int = 256, h: int = 256, repeat: int = 3) -> float:
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        skin_lut.lut_values(w, h)
        times.append(time.perf_counter() - t)
    return statistics.median(times)


# ---- Cost ----------------------------------------------------------------------------------------

#: The graph every skin instrument compiles: the deep-scattering keyword declared, off by default.
_EXTRA = """\
keywords:
  _DEEP_SCATTERING: {kind: shader_feature, scope: local, stage: fragment, default: off}
inputs:
  BaseColor: [0.8, 0.6, 0.5]
"""

#: One light (and, with COST_DEEP, the main light's transmitted term) from a cbuffer, as
#: customlit.measure.model_cost's shader, so nothing folds.
_ENTRY = """\
#include "Packages/com.unity.render-pipelines.universal/ShaderLibrary/Core.hlsl"
#include "Packages/com.unity.render-pipelines.universal/ShaderLibrary/Lighting.hlsl"
TEXTURE2D(_SkinLUT);
SAMPLER(sampler_SkinLUT);
cbuffer CLCostInputs
{{
    float3 costN;
    float3 costV;
    float3 costL;
    float3 costP;
    float3 costLightColor;
    float costAttenuation;
    float4 _SkinLUT_TexelSize;
    float _DSStrength;
    float _DSThicknessScale;
    float _DSBias;
    float _DSNormalBias;
    float _DSCasterBias;
    float _DSCasterNormalBias;
    float _MicroShadowStrength;
{port_fields}
}};
#include "{include}"

float4 main() : SV_Target
{{
    CustomLitSurface s;
{port_assigns}
    InputData inputData = (InputData)0;
    inputData.positionWS = costP;
    inputData.normalWS = costN;
    inputData.viewDirectionWS = costV;
    inputData.tangentToWorld = half3x3(cross(costN, costV), costV, costN);
    Light light = (Light)0;
    light.direction = costL;
    light.color = costLightColor;
    light.distanceAttenuation = costAttenuation;
    light.shadowAttenuation = 1.0;
    CL_ModelData m = CL_ModelSetup(s, inputData);
    half3 c = CL_ModelDirect(m, s, light, inputData);
#if defined(COST_DEEP)
    c += CL_ModelMainLightTerm(m, s, light, inputData);
#endif
#if defined(COST_SPOT)
    c += CL_ModelAdditionalLightTerm(m, s, light, 0u, inputData);
#endif
    return float4(c, 1.0);
}}
"""


def skin_variant(lut: str, filter: str = "point") -> CompiledGraph:
    return model_graph("skin", {"lut": lut, "filter": filter}, _EXTRA)


def spirv_counts(cg: CompiledGraph, deep: bool, spot: bool = False) -> SpirvCounts:
    """SPIR-V instructions of setup + one light (+ the transmitted term with ``deep``; + a spot
    light's transmitted term with ``spot``, a ``deep_lights: additional`` graph, additional-light
    shadows on), through glslang's HLSL front end against the URP stub (main-light shadows on),
    ``spirv-opt -O``."""
    fields = [f"    {p.type} cost{p.name};" for p in cg.spec.ports]
    assigns = [f"    s.{p.name} = cost{p.name};" for p in cg.spec.ports]
    with tempfile.TemporaryDirectory(prefix="customlit-cost-") as tmp:
        inc = include_name(cg)
        with open(os.path.join(tmp, inc), "w", encoding="utf-8") as f:
            f.write(lighting_include(cg))
        src = os.path.join(tmp, "cost.hlsl")
        with open(src, "w", encoding="utf-8") as f:
            f.write(_ENTRY.format(include=inc, port_fields="\n".join(fields), port_assigns="\n".join(assigns)))
        spv = os.path.join(tmp, "out.spv")
        version = cg.profile.stub_version
        defines = ["-D_MAIN_LIGHT_SHADOWS=1"] + (["-D_DEEP_SCATTERING=1", "-DCOST_DEEP=1"] if deep else [])
        if spot:
            defines += ["-D_DEEP_SCATTERING=1", "-D_ADDITIONAL_LIGHTS=1", "-D_ADDITIONAL_LIGHT_SHADOWS=1",
                        "-DCOST_SPOT=1"]
        cmd = [tool("glslangValidator"), "-D", "-V", "-S", "frag", "-e", "main", f"-I{stub_root()}", f"-I{tmp}",
               f"-DCUSTOMLIT_URP_VERSION={version}", *defines, src, "-o", spv]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError(f"glslang failed on the skin cost shader:\n{r.stdout}{r.stderr}")
        return optimized_counts(spv, tmp)


def additional_light_costs() -> dict[str, tuple[int, int, int]]:
    """Per filter: SPIR-V instructions of setup + one light, + a spot or point light's transmitted
    term (a ``deep_lights: additional`` graph), and + the main light's, for docs/skin.md's table."""
    out = {}
    for f in FILTERS:
        cg = model_graph("skin", {"lut": "65x32", "filter": f, "deep_lights": "additional"}, _EXTRA)
        out[f] = (spirv_counts(cg, deep=False).total, spirv_counts(cg, deep=False, spot=True).total,
                  spirv_counts(cg, deep=True).total)
    return out


KERNEL_SIZE = 256

def kernel_source(cg: CompiledGraph, deep: bool) -> str:
    """customlit.measure.kernel's timing kernel with skin's hooks: curvature varies per pixel, the position
    moves so the shadow-map lookups spread, and with ``deep`` each light adds the transmitted term."""
    return lit_kernel.kernel_source(cg, roots=("CL_ModelMainLightTerm",) if deep else (),
                  defines=("#define _MAIN_LIGHT_SHADOWS", "#define _DEEP_SCATTERING") if deep else (),
                  fixed_ports={"Curvature": "uv.y"}, position="vec3(uv - 0.5, 0.01 * uv.x)",
                  light_extra="        c += CL_ModelMainLightTerm(m, s, light, inputData);" if deep else "")


def _bind_shadow_map(ctx, prog, unit: int, rng) -> list:
    """A 512² raw shadow map and the uniforms the transmitted term reads."""
    depth = ctx.texture((512, 512), 1, rng.uniform(0.2, 0.8, (512, 512)).astype("f4").tobytes(), dtype="f4")
    depth.filter = (ctx.NEAREST, ctx.NEAREST)
    depth.use(unit)
    prog["_MainLightShadowmapTexture_Raw"].value = unit
    mats = [np.eye(4) * 0.5 + np.array([[0, 0, 0, 0.5], [0, 0, 0, 0.5], [0, 0, 0, 0.5], [0, 0, 0, 0.5]])] * 5
    prog["_MainLightWorldToShadow"].write(np.asarray([m.T for m in mats], "f4")[
        : prog["_MainLightWorldToShadow"].array_length].tobytes())
    for name, value in (("_DSStrength", 1.0), ("_DSThicknessScale", 1000.0), ("_DSBias", 2.0),
                        ("_DSNormalBias", 2.0), ("_MainLightShadowParams", (1.0, 0.0, 0.0, 0.0)),
                        ("_MainLightShadowmapSize", (1 / 512, 1 / 512, 512.0, 512.0))):
        if name in prog:
            prog[name].value = value
    return [depth]


def kernel_seconds_per_light(cg: CompiledGraph, deep: bool = False, repeat: int = 5) -> float:
    """llvmpipe seconds per light: a KERNEL_SIZE² pass of setup + kernel.KERNEL_LIGHTS lights per pixel
    (with ``deep``, each light also reads a 512² raw shadow map for the transmitted term), through
    customlit.measure.kernel. Every texture the program reads is bound (the LUT, the shadow map)."""
    return lit_kernel.kernel_seconds_per_light(cg, repeat, size=KERNEL_SIZE, source=kernel_source(cg, deep),
                 bind=_bind_shadow_map if deep else None)


# ---- Deep scattering on synthetic inputs ------------------------------------------------------

_DS_MAIN = """
uniform sampler2D dsPosition;
uniform sampler2D dsNormal;
uniform sampler2D dsLight;
out vec4 outValue;

void main()
{
    ivec2 texel = ivec2(gl_FragCoord.xy);
    vec3 P = texelFetch(dsPosition, texel, 0).xyz;
    vec3 Ng = texelFetch(dsNormal, texel, 0).xyz;
    vec4 Lc = texelFetch(dsLight, texel, 0);
    CustomLitSurface s;
    s.BaseColor = vec3(1.0);
    DS_BAKED_THICKNESS
    InputData inputData;
    inputData.positionWS = P;
    inputData.normalWS = Ng;
    inputData.tangentToWorld = transpose(mat3(vec3(1.0, 0.0, 0.0), vec3(0.0, 1.0, 0.0), Ng));
    Light light;
    light.direction = Lc.xyz;
    light.color = vec3(1.0);
    light.distanceAttenuation = Lc.w;
    light.shadowAttenuation = 1.0;
    light.layerMask = 0xFFFFFFFFu;
    vec3 Ngn = SafeNormalize(transpose(inputData.tangentToWorld)[2]);
    #if defined(MAIN_LIGHT_CALCULATE_SHADOWS)
    outValue = vec4(CL_SkinDeepScattering(s, light, inputData), DS_THICKNESS(P, Ngn, Lc.xyz));
    #else
    outValue = vec4(CL_SkinDeepScattering(s, light, inputData), -1.0);
    #endif
}
"""


def evaluate_deep_scattering(cg: CompiledGraph, position: np.ndarray, normal: np.ndarray, light: np.ndarray,
                             distance_attenuation: np.ndarray, depth_map: np.ndarray, world_to_shadow: np.ndarray,
                             uniforms: dict[str, float] | None = None, baked: np.ndarray | None = None,
                             shadows: bool = True, defines: tuple[str, ...] = (),
                             reversed_z: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """Run the model's own CL_SkinDeepScattering (BaseColor 1, light colour 1) on the GPU for each
    sample against a given raw shadow map (h, w) float32 (row 0 = v of 0) and world-to-shadow
    matrix: -> (transmitted (n, 3), thickness (n,) world units or -1).

    ``baked``: the Thickness port (mm) per sample, for ``thickness: baked | combined`` graphs;
    ``shadows``: whether main-light shadows are on (off: the shadow thickness reads -1);
    ``defines``: extra symbols, e.g. ``SHADER_API_GLCORE`` for the GL-family raw read;
    ``reversed_z``: the library as a UNITY_REVERSED_Z platform compiles it (the clear value, far,
    is 0); the map and the matrix must then be in that convention too."""
    # The thickness column is the one the term used: the filtered read's where the graph filters.
    filtered = cg.model.options.get("filter", "point") != "point"
    thickness = "CL_SkinShadowThicknessFiltered" if filtered else "CL_SkinShadowThickness"
    library = print_library(target_modules(cg.library, "glsl"),
                            {"CL_SkinDeepScattering", thickness, "SafeNormalize"}, GLSL())
    port = "s.Thickness = texelFetch(dsNormal, texel, 0).w;" if cg.spec.port("Thickness") else ""
    src = "\n".join(["#version 330 core", *(["#define _MAIN_LIGHT_SHADOWS"] if shadows else []),
                     "#define _DEEP_SCATTERING", *(f"#define {d}" for d in defines),
                     f"#define DS_THICKNESS(p, n, l) {thickness}(p, n, l){'.x' if filtered else ''}",
                     template_text("glsl/urp_defines.glsl"), *glsl_uniforms(cg.uniforms()), *library.lines(),
                     _DS_MAIN.replace("DS_BAKED_THICKNESS", port)])
    if reversed_z:
        src = _reversed_z(src)
    ctx = gl_context()
    vs = "#version 330 core\nin vec2 p;\nvoid main() { gl_Position = vec4(p, 0.0, 1.0); }\n"
    if src not in _DS_PROGRAMS:  # kept: fullscreen_triangle caches its vertex array per program
        _DS_PROGRAMS[src] = ctx.program(vertex_shader=vs, fragment_shader=src)
    prog = _DS_PROGRAMS[src]
    n = position.shape[0]
    width = min(n, 1024)
    height = (n + width - 1) // width

    def tex4(a: np.ndarray):
        full = np.zeros((width * height, 4), np.float32)
        full[:n, : a.shape[1]] = a
        t = ctx.texture((width, height), 4, full.tobytes(), dtype="f4")
        t.filter = (ctx.NEAREST, ctx.NEAREST)
        return t

    with_baked = normal if baked is None else np.concatenate([normal[:, :3], np.asarray(baked)[:, None]], axis=1)
    texs = [tex4(position), tex4(with_baked), tex4(np.concatenate([light, distance_attenuation[:, None]], axis=1))]
    dm = np.ascontiguousarray(depth_map, dtype=np.float32)
    raw = ctx.texture((dm.shape[1], dm.shape[0]), 1, dm.tobytes(), dtype="f4")
    raw.filter = (ctx.NEAREST, ctx.NEAREST)
    raw.repeat_x = raw.repeat_y = False
    out_tex = ctx.texture((width, height), 4, dtype="f4")
    fbo = ctx.framebuffer(color_attachments=[out_tex])
    try:
        for unit, (name, t) in enumerate(zip(("dsPosition", "dsNormal", "dsLight", "_MainLightShadowmapTexture_Raw"),
                                             [*texs, raw], strict=True)):
            t.use(unit)
            if name in prog:
                prog[name].value = unit
        values = {"_DSStrength": 1.0, "_DSThicknessScale": 1000.0, "_DSBias": 0.0, "_DSNormalBias": 0.0,
                  "_DSCasterBias": 0.0, "_DSCasterNormalBias": 0.0,
                  "_MainLightShadowParams": (1.0, 0.0, 0.0, 0.0), "_WorldSpaceCameraPos": (0.0, 0.0, 0.0),
                  "_MainLightShadowmapSize": (1.0 / dm.shape[1], 1.0 / dm.shape[0], float(dm.shape[1]),
                                              float(dm.shape[0]))}
        values.update(uniforms or {})
        for name, value in values.items():
            if name in prog:
                prog[name].value = value
        mats = [np.asarray(world_to_shadow, np.float64).T] * 4 + [np.zeros((4, 4))]
        if "_MainLightWorldToShadow" in prog:  # not with shadows off
            u = prog["_MainLightWorldToShadow"]
            u.write(np.asarray(mats, "f4")[: u.array_length].tobytes())
        fbo.use()
        ctx.viewport = (0, 0, width, height)
        ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE | ctx.BLEND)
        fullscreen_triangle(prog).render()
        out = np.frombuffer(out_tex.read(), np.float32).reshape(-1, 4)[:n].astype(np.float64)
    finally:
        for t in (*texs, raw, out_tex, fbo):
            t.release()
    return out[:, :3], out[:, 3]


_DS_PROGRAMS: dict[str, object] = {}
_DS_PROGRAMS: dict[str, object] = {}

_DS_ADDITIONAL_MAIN = """
uniform sampler2D dsPosition;
uniform sampler2D dsNormal;
uniform sampler2D dsLight;
out vec4 outValue;

void main()
{
    ivec2 texel = ivec2(gl_FragCoord.xy);
    vec3 P = texelFetch(dsPosition, texel, 0).xyz;
    vec3 Ng = texelFetch(dsNormal, texel, 0).xyz;
    vec4 Lc = texelFetch(dsLight, texel, 0);
    CustomLitSurface s;
    s.BaseColor = vec3(1.0);
    InputData inputData;
    inputData.positionWS = P;
    inputData.normalWS = Ng;
    inputData.tangentToWorld = transpose(mat3(vec3(1.0, 0.0, 0.0), vec3(0.0, 1.0, 0.0), Ng));
    Light light;
    light.direction = Lc.xyz;
    light.color = vec3(1.0);
    light.distanceAttenuation = Lc.w;
    light.shadowAttenuation = 1.0;
    light.layerMask = 0xFFFFFFFFu;
    vec3 Ngn = SafeNormalize(transpose(inputData.tangentToWorld)[2]);
    outValue = vec4(CL_SkinAdditionalDeepScattering(s, light, 0u, inputData),
                    CL_SkinAdditionalThickness(0, P, Ngn, Lc.xyz).x);
}
"""


def _reversed_z(src: str) -> str:
    """``src`` with the preview's one definition of the far value as a reversed-Z platform has it."""
    far = re.compile(r"(UNITY_RAW_FAR_CLIP_VALUE\s*=\s*)1\.0")
    if not far.search(src):
        raise RuntimeError("the printed library has no UNITY_RAW_FAR_CLIP_VALUE = 1.0 to reverse")
    return far.sub(r"\g<1>0.0", src, count=1)


def evaluate_additional_deep_scattering(cg: CompiledGraph, position: np.ndarray, normal: np.ndarray, light: np.ndarray,
                                  distance_attenuation: np.ndarray, atlas: np.ndarray, world_to_shadow: np.ndarray,
                                  shadow_params=(1.0, 0.0, 0.0, 0.0), uniforms: dict | None = None,
                                  defines: tuple[str, ...] = (),
                                  spot_angle: float | None = None,
                                  reversed_z: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """The model's CL_SkinAdditionalDeepScattering (a ``deep_lights: additional`` graph) for
    additional light 0, on the GPU, against a raw additional-light atlas (h, w) float32 (row 0 = v
    of 0) and the slices' world-to-atlas matrices (one (4, 4), or a list: a point light's six cube
    faces): -> (transmitted (n, 3), thickness (n,) world units or -1). ``shadow_params``: URP's
    _AdditionalShadowParams[0] (strength, soft, is point, first slice or -1). ``spot_angle``: the
    spot's full cone (degrees), the slice's field of view, which a filter's tile clamp reads from
    URP's spot attenuation (_AdditionalLightsAttenuation[0].zw); ``reversed_z``: the far clip
    value 0 (the atlas and matrices then reversed by the caller); the
    thickness column is the read the term used, filtered where the graph filters."""
    library = print_library(target_modules(cg.library, "glsl"),
                            {"CL_SkinAdditionalDeepScattering", "CL_SkinAdditionalThickness", "SafeNormalize"}, GLSL())
    src = "\n".join(["#version 330 core", "#define _ADDITIONAL_LIGHTS", "#define _ADDITIONAL_LIGHT_SHADOWS",
                     "#define _DEEP_SCATTERING", *(f"#define {d}" for d in defines),
                     template_text("glsl/urp_defines.glsl"), *glsl_uniforms(cg.uniforms()), *library.lines(),
                     _DS_ADDITIONAL_MAIN])
    if reversed_z:
        src = _reversed_z(src)
    ctx = gl_context()
    vs = "#version 330 core\nin vec2 p;\nvoid main() { gl_Position = vec4(p, 0.0, 1.0); }\n"
    if src not in _DS_PROGRAMS:
        _DS_PROGRAMS[src] = ctx.program(vertex_shader=vs, fragment_shader=src)
    prog = _DS_PROGRAMS[src]
    n = position.shape[0]
    width = min(n, 1024)
    height = (n + width - 1) // width

    def tex4(a: np.ndarray):
        full = np.zeros((width * height, 4), np.float32)
        full[:n, : a.shape[1]] = a
        t = ctx.texture((width, height), 4, full.tobytes(), dtype="f4")
        t.filter = (ctx.NEAREST, ctx.NEAREST)
        return t

    texs = [tex4(position), tex4(normal), tex4(np.concatenate([light, distance_attenuation[:, None]], axis=1))]
    am = np.ascontiguousarray(atlas, dtype=np.float32)
    raw = ctx.texture((am.shape[1], am.shape[0]), 1, am.tobytes(), dtype="f4")
    raw.filter = (ctx.NEAREST, ctx.NEAREST)
    raw.repeat_x = raw.repeat_y = False
    out_tex = ctx.texture((width, height), 4, dtype="f4")
    fbo = ctx.framebuffer(color_attachments=[out_tex])
    try:
        names = ("dsPosition", "dsNormal", "dsLight", "_AdditionalLightsShadowmapTexture_Raw")
        for unit, (name, t) in enumerate(zip(names, [*texs, raw], strict=True)):
            t.use(unit)
            if name in prog:
                prog[name].value = unit
        values = {"_DSStrength": 1.0, "_DSThicknessScale": 1000.0, "_DSBias": 0.0, "_DSNormalBias": 0.0,
                  "_DSCasterBias": 0.0, "_DSCasterNormalBias": 0.0,
                  "_AdditionalShadowFadeParams": (0.0, 0.0, 0.0, 0.0), "_WorldSpaceCameraPos": (0.0, 0.0, 0.0),
                  "_AdditionalShadowmapSize": (1.0 / am.shape[1], 1.0 / am.shape[0], float(am.shape[1]),
                                               float(am.shape[0]))}
        values.update(uniforms or {})
        for name, value in values.items():
            if name in prog:
                prog[name].value = value
        slices = np.asarray(world_to_shadow, np.float64).reshape(-1, 4, 4)
        for name, rows in (("_AdditionalShadowParams", [shadow_params]),
                           ("_AdditionalLightsAttenuation", [spot_attenuation(spot_angle)]),
                           ("_AdditionalLightsWorldToShadow", [m.T for m in slices])):
            if name not in prog:  # optimised out (the GL-family read has no slice)
                continue
            u = prog[name]
            data = np.zeros((u.array_length, *np.shape(rows[0])), "f4")
            data[: len(rows)] = rows
            u.write(data.tobytes())
        fbo.use()
        ctx.viewport = (0, 0, width, height)
        ctx.disable(ctx.DEPTH_TEST | ctx.CULL_FACE | ctx.BLEND)
        fullscreen_triangle(prog).render()
        out = np.frombuffer(out_tex.read(), np.float32).reshape(-1, 4)[:n].astype(np.float64)
    finally:
        for t in (*texs, raw, out_tex, fbo):
            t.release()
    return out[:, :3], out[:, 3]


def spot_attenuation(spot_angle: float | None) -> tuple[float, ...]:
    """URP's packed _AdditionalLightsAttenuation of the evaluator's light 0 (reference.attenuation's
    light_params): a spot of ``spot_angle`` (its default inner cone), or a point light (None).
    Only the angle terms (zw) are read: the evaluator gives each sample its distance attenuation."""
    if spot_angle is None:
        return tuple(float(x) for x in light_params(light_range=1.0, light_type="point"))
    return tuple(float(x) for x in light_params(light_range=1.0, spot_angle=spot_angle))


# ---- Thickness against analytic shapes ------------------------------------------------------------

#: The analytic scenes: a map of SHAPE_TEXELS² texels over SHAPE_EXTENT world units, depth
#: SHAPE_DEPTH_SCALE per world unit (a 0.1-unit range), the light along +z (toward -z).
SHAPE_TEXELS = 256
SHAPE_EXTENT = 0.05
SHAPE_DEPTH_SCALE = 10.0
SPHERE_RADIUS = 0.005  # 5 mm at the feature's 1000 mm per unit
SLAB_WIDTH = 0.002
SLAB_TILT = np.radians(30.0)


@dataclasses.dataclass(frozen=True)
class ShapeCase:
    """Receivers on the unlit side of a shape, their closed-form chord along the light, and the
    error allowed: one texel's depth (the front surface's depth change across the lookup's
    reach) plus the configured bias in world units."""
    position: np.ndarray
    normal: np.ndarray
    chord: np.ndarray
    #: The front surface's largest depth change (world units) within a given world distance of
    #: each receiver's lookup.
    front_change: object
    depth_map: np.ndarray
    world_to_shadow: np.ndarray


def _shape_matrix() -> np.ndarray:
    m = np.diag([1.0 / SHAPE_EXTENT, 1.0 / SHAPE_EXTENT, SHAPE_DEPTH_SCALE, 1.0])
    m[:3, 3] = [0.5, 0.5, 0.5]
    return m


def _texel_centres() -> tuple[np.ndarray, np.ndarray]:
    c = ((np.arange(SHAPE_TEXELS) + 0.5) / SHAPE_TEXELS - 0.5) * SHAPE_EXTENT
    return np.meshgrid(c, c)  # world x, y of each texel (row = y)


def sphere_case(n: int = 400, seed: int = 1) -> ShapeCase:
    """A sphere at the origin: front depth -sqrt(R^2 - rho^2), back +sqrt(...), chord twice that;
    receivers on the back hemisphere out to 0.95 R (the lit range, short of the grazing rim)."""
    x, y = _texel_centres()
    rho2 = x * x + y * y
    front = -np.sqrt(np.maximum(SPHERE_RADIUS ** 2 - rho2, 0.0))
    dm = np.where(rho2 < SPHERE_RADIUS ** 2, front * SHAPE_DEPTH_SCALE + 0.5, 1.0).astype(np.float32)
    rng = np.random.default_rng(seed)
    rho = SPHERE_RADIUS * np.sqrt(rng.uniform(0.0, 0.95 ** 2, n))
    phi = rng.uniform(0.0, 2.0 * np.pi, n)
    h = np.sqrt(SPHERE_RADIUS ** 2 - rho ** 2)
    P = np.stack([rho * np.cos(phi), rho * np.sin(phi), h], axis=1)

    def front_change(r: np.ndarray) -> np.ndarray:  # the front is steepest outward
        outer = np.minimum(rho + r, SPHERE_RADIUS)
        return np.sqrt(SPHERE_RADIUS ** 2 - rho ** 2) - np.sqrt(SPHERE_RADIUS ** 2 - outer ** 2)

    return ShapeCase(P, P / SPHERE_RADIUS, 2.0 * h, front_change, dm, _shape_matrix())


def slab_case(n: int = 400, seed: int = 2) -> ShapeCase:
    """A slab of width W whose normal is tilted by SLAB_TILT about y from the light: the front
    plane z = tan(a) x, the back W / cos(a) behind it along the light (the chord)."""
    x, _y = _texel_centres()
    t = np.tan(SLAB_TILT)
    dm = (t * x * SHAPE_DEPTH_SCALE + 0.5).astype(np.float32)
    rng = np.random.default_rng(seed)
    px = rng.uniform(-0.4, 0.4, n) * SHAPE_EXTENT
    py = rng.uniform(-0.4, 0.4, n) * SHAPE_EXTENT
    chord = SLAB_WIDTH / np.cos(SLAB_TILT)
    P = np.stack([px, py, t * px + chord], axis=1)
    Ng = np.tile([np.sin(SLAB_TILT) * -1.0, 0.0, np.cos(SLAB_TILT)], (n, 1))  # the back face, away from the light
    return ShapeCase(P, Ng, np.full(n, chord), lambda r: np.full(n, t) * r, dm, _shape_matrix())


#: How far (texels) each filter's taps reach from the lookup, for the error bound.
FILTER_REACH = {"point": 0.5 * np.sqrt(2.0), "bilinear": np.sqrt(2.0), "tent2": 1.5 * np.sqrt(2.0),
                "tent": 2.5 * np.sqrt(2.0), "poisson": 1.5}


def shape_thickness(case: ShapeCase, filter: str, bias: float, normal_bias: float) -> np.ndarray:
    n = len(case.chord)
    L = np.tile([0.0, 0.0, -1.0], (n, 1))
    _got, thick = evaluate_deep_scattering(skin_variant("65x32", filter), case.position, case.normal, L,
                                           np.ones(n), case.depth_map, case.world_to_shadow,
                                           {"_DSBias": bias, "_DSNormalBias": normal_bias})
    return thick


def shape_error_bound(case: ShapeCase, filter: str, bias: float, normal_bias: float) -> np.ndarray:
    """One texel's depth over the filter's reach (grown by the normal bias's sideways move), plus
    the biases' own move along the light, in world units. The point read's biases are in the
    map's texels; a filter's in texels of a BIAS_REFERENCE_TEXELS-wide map (models/skin/skin.hlsl)."""
    texel = SHAPE_EXTENT / SHAPE_TEXELS
    bias_texel = texel if filter == "point" else SHAPE_EXTENT / BIAS_REFERENCE_TEXELS
    reach = FILTER_REACH[filter] * texel + normal_bias * bias_texel
    return case.front_change(np.full(len(case.chord), reach)) + (bias + normal_bias) * bias_texel


#: models/skin/skin.hlsl's CL_SKIN_BIAS_REFERENCE_TEXELS: a filter's biases are in texels of a map
#: this wide (of the same cascade), whatever the map's own resolution.
BIAS_REFERENCE_TEXELS = 1024


def accuracy(options: dict, quick: bool = False) -> Accuracy:
    """The scattering term's worst error against the direct integral (the generator's quadrature)
    on the dense grid: the table the ``lut`` option ships, bilinear as the GPU reads it, or
    Yeung's fit (``lut: fit``)."""
    truth = _truth(quick)
    lut = str(options.get("lut", "65x32"))
    if lut == "fit":
        worst, _mean = fit_error(truth)
    else:
        w, _, h = lut.partition("x")
        worst, _mean = table_error(lut_table(int(w), int(h or w)), truth)
    return Accuracy(worst, "max abs error of the scattering term", "the pre-integration integral (float64)")


@functools.lru_cache(maxsize=2)
def _truth(quick: bool) -> TruthGrid:
    """The integral on the dense grid, once per process (every option set of a bench run shares it)."""
    return truth_grid(256, 128) if quick else truth_grid()
