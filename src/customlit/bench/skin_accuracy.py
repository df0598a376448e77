"""Skin measurements: the LUT's error against the direct integral by size (and Yeung's fit), the
cost of each option against ``lit`` (texture bytes, SPIR-V instructions, llvmpipe time per light,
deep scattering on and off), and deep-scattering flicker against shadow-map resolution and depth
bits with the bias controls at 0 and at their defaults.

    python bench/skin.py [--quick]
    python bench/skin.py --filters   # deep scattering's thickness filters only
    python bench/skin.py --shapes    # thickness against the analytic shapes only

Writes ``docs/skin_lut_error.png`` and the tables between the markers in ``docs/skin.md``
(``--filters``: ``docs/skin_filter_flicker.png`` and the FILTERS table; ``--shapes``: SHAPES).

* **LUT error**: each table, bilinear-sampled as the shader samples it (texel centres on the
  coordinate ends, ``reference.skin.bilinear``), against the direct integral (the generator's
  float64 quadrature, which ``tests/test_skin.py`` holds to 1e-9 of ``reference.skin``) on a
  fixed dense grid: 1025 N·L columns (and N·L = 0) by 513 curvature rows.
* **Flicker**: ``FRAMES`` frames of the skin scene in which the main light's direction moves by
  sub-texel amounts (a fixed sequence of offsets, at most half a shadow texel at the scene's
  bounding radius); flicker is the mean over covered pixels of ``|term_k+1 - term_k|``, the
  transmitted term (rgb mean) from the ``deep_scattering`` debug channel.
* **Per-object flicker** (``--filters``): the same, split into the ear shell and the head and
  divided by each object's mean term, under the scene's own caster bias, for every thickness
  filter, over the jitter sequence and a sweep that moves the ear about half a texel per frame.
"""

from __future__ import annotations

import dataclasses
import os
import re
import statistics
import subprocess
import tempfile
import time

import numpy as np

from customlit.bench.hair_accuracy import ROOT, SpirvCounts, _tool, count_spirv
from customlit.bench.images import save_figure
from customlit.lighting import skin_lut
from customlit.reference import skin as ref
from customlit.targets.compile import CompiledGraph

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
#: Flicker: frames per sequence, and the largest light jitter in shadow texels.
FRAMES = 32
JITTER_TEXELS = 0.5
FLICKER_SEED = 9
FLICKER_SIZE = (160, 160)
#: The URP asset's caster-side shadow bias (depth, normal) during the flicker sequence: 0, so that
#: only the material's controls act (URP's bias is a project-wide constant the material cannot
#: change). None keeps the scene's own (0.5, 0.5); docs/skin.md reports both.
CASTER_BIAS: tuple[float, float] | None = (0.0, 0.0)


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
    from customlit.lighting.textures import texels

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

_GRAPH = """\
customlit: 1
shader: CustomLit/SkinBench
lighting: {{model: skin, options: {{lut: {lut}, filter: {filter}}}}}
keywords:
  _DEEP_SCATTERING: {{kind: shader_feature, scope: local, stage: fragment, default: off}}
inputs:
  BaseColor: [0.8, 0.6, 0.5]
"""

#: One light (and, with COST_DEEP, the main light's transmitted term) from a cbuffer, as
#: hair_accuracy's cost shader, so nothing folds.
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
    from customlit.graph.loader import load_graph_text
    from customlit.targets.compile import compile_graph

    return compile_graph(load_graph_text(_GRAPH.format(lut=lut, filter=filter), "<skin-bench>"), "urp17")


def spirv_counts(cg: CompiledGraph, deep: bool, spot: bool = False) -> SpirvCounts:
    """SPIR-V instructions of setup + one light (+ the transmitted term with ``deep``; + a spot
    light's transmitted term with ``spot``, a ``deep_lights: additional`` graph, additional-light
    shadows on), through glslang's HLSL front end against the URP stub (main-light shadows on),
    ``spirv-opt -O``."""
    from customlit.check import stub_root
    from customlit.defs.urp import get_profile
    from customlit.targets.urp import include_name, lighting_include

    fields = [f"    {p.type} cost{p.name};" for p in cg.spec.ports]
    assigns = [f"    s.{p.name} = cost{p.name};" for p in cg.spec.ports]
    with tempfile.TemporaryDirectory(prefix="customlit-cost-") as tmp:
        inc = include_name(cg)
        with open(os.path.join(tmp, inc), "w", encoding="utf-8") as f:
            f.write(lighting_include(cg))
        src = os.path.join(tmp, "cost.hlsl")
        with open(src, "w", encoding="utf-8") as f:
            f.write(_ENTRY.format(include=inc, port_fields="\n".join(fields), port_assigns="\n".join(assigns)))
        spv, opt = os.path.join(tmp, "out.spv"), os.path.join(tmp, "opt.spv")
        version = get_profile(cg.profile).stub_version
        defines = ["-D_MAIN_LIGHT_SHADOWS=1"] + (["-D_DEEP_SCATTERING=1", "-DCOST_DEEP=1"] if deep else [])
        if spot:
            defines += ["-D_DEEP_SCATTERING=1", "-D_ADDITIONAL_LIGHTS=1", "-D_ADDITIONAL_LIGHT_SHADOWS=1",
                        "-DCOST_SPOT=1"]
        cmd = [_tool("glslangValidator"), "-D", "-V", "-S", "frag", "-e", "main", f"-I{stub_root()}", f"-I{tmp}",
               f"-DCUSTOMLIT_URP_VERSION={version}", *defines, src, "-o", spv]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError(f"glslang failed on the skin cost shader:\n{r.stdout}{r.stderr}")
        subprocess.run([_tool("spirv-opt"), "-O", spv, "-o", opt], check=True, capture_output=True)
        dis = subprocess.run([_tool("spirv-dis"), opt], check=True, capture_output=True, text=True).stdout
    return count_spirv(dis)


KERNEL_SIZE = 256

def _kernel_source(cg: CompiledGraph, deep: bool) -> str:
    """hair_accuracy's timing kernel with skin's hooks: curvature varies per pixel, the position
    moves so the shadow-map lookups spread, and with ``deep`` each light adds the transmitted term."""
    from customlit.bench.hair_accuracy import _kernel_source as kernel

    return kernel(cg, roots=("CL_ModelMainLightTerm",) if deep else (),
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
    """llvmpipe seconds per light: a KERNEL_SIZE² pass of setup + hair_accuracy.KERNEL_LIGHTS lights per pixel
    (with ``deep``, each light also reads a 512² raw shadow map for the transmitted term), through
    hair_accuracy's harness. Every texture the program reads is bound (the LUT, the shadow map)."""
    from customlit.bench.hair_accuracy import kernel_seconds_per_light as timed

    return timed(cg, repeat, size=KERNEL_SIZE, source=_kernel_source(cg, deep),
                 bind=_bind_shadow_map if deep else None)


# ---- Deep-scattering flicker ---------------------------------------------------------------------

#: Deep scattering's thickness filters (the skin model's ``filter`` option), cheapest first.
FILTERS = ("point", "bilinear", "tent", "poisson")


def flicker_graph(bias: float | None, normal_bias: float | None, filter: str = "point",
                  caster: tuple[float, float] | None = None):
    """graphs/skin.yaml with deep scattering's biases set (None: the feature defaults), its
    thickness filter and ``caster``, the light's URP bias the material repeats (None: the
    feature's defaults, URP's 1, 1)."""
    from customlit.graph.loader import load_graph_text
    from customlit.targets.compile import compile_graph

    path = os.path.join(ROOT, "graphs", "skin.yaml")
    with open(path, encoding="utf-8") as f:
        text = f.read()
    props = ""
    if bias is not None:
        props += f"  _DSBias: {{type: float, default: {bias!r}}}\n"
    if normal_bias is not None:
        props += f"  _DSNormalBias: {{type: float, default: {normal_bias!r}}}\n"
    if caster is not None:
        props += f"  _DSCasterBias: {{type: float, default: {float(caster[0])!r}}}\n"
        props += f"  _DSCasterNormalBias: {{type: float, default: {float(caster[1])!r}}}\n"
    text = text.replace("properties:\n", "properties:\n" + props, 1)
    text = text.replace("lighting: {model: skin}", f"lighting: {{model: skin, options: {{filter: {filter}}}}}", 1)
    return compile_graph(load_graph_text(text, os.path.join(ROOT, "graphs", "skin-flicker.yaml")), "urp17")


def jitter_offsets(frames: int = FRAMES, seed: int = FLICKER_SEED) -> np.ndarray:
    """(frames, 2) light offsets in shadow texels, in [-JITTER_TEXELS, JITTER_TEXELS]: fixed."""
    return np.random.default_rng(seed).uniform(-JITTER_TEXELS, JITTER_TEXELS, (frames, 2))


def _rotated(direction: np.ndarray, offset: np.ndarray, radians_per_texel: float) -> np.ndarray:
    d = direction / np.linalg.norm(direction)
    a = np.cross(d, [0.0, 1.0, 0.0])
    a /= np.linalg.norm(a)
    b = np.cross(d, a)
    out = d + radians_per_texel * (offset[0] * a + offset[1] * b)
    return out / np.linalg.norm(out)


def sweep_offsets(frames: int = FRAMES, step: float = 0.5) -> np.ndarray:
    """(frames, 2) light offsets in shadow texels at the bounding radius: a steady drift of
    ``step`` texels per frame along one axis (the second flicker sequence)."""
    k = np.arange(frames, dtype=np.float64)
    return np.stack([step * k, 0.25 * step * k], axis=1)


def transmitted_frames(resolution: int, depth_bits: int, bias: float | None, normal_bias: float | None,
                       frames: int = FRAMES, size=FLICKER_SIZE, scene_path: str | None = None,
                       caster_bias: tuple[float, float] | None = CASTER_BIAS, filter: str = "point",
                       offsets: np.ndarray | None = None):
    """The transmitted term (h, w, 3) and thickness (h, w) of each frame of the jitter sequence
    (or of the given light ``offsets``, in texels at the bounding radius), and the covered-pixel
    mask."""
    from customlit.render.preview import Renderer, scene_keywords
    from customlit.render.scene import load_scene

    scene = load_scene(scene_path or os.path.join(ROOT, "scenes", "skin.yaml"))
    main = scene.main_light
    idx = scene.lights.index(main)
    shadow = dataclasses.replace(main.shadow, resolution=resolution, depth_bits=depth_bits,
                                 **({"bias": tuple(caster_bias)} if caster_bias is not None else {}))
    base = np.asarray(main.direction, dtype=np.float64)
    r = Renderer(scene, size)
    _center, radius = r.scene_bounds()
    per_texel = 2.0 / resolution  # one texel of the 2-radius-wide map, seen from the bounding radius
    cg = flicker_graph(bias, normal_bias, filter, shadow.bias)  # the material repeats the light's bias
    kws = frozenset(scene_keywords(scene) | {"_DEEP_SCATTERING"})
    terms, thick, mask = [], [], None
    for off in (jitter_offsets(frames) if offsets is None else offsets):
        d = _rotated(base, off, per_texel)
        scene.lights[idx] = dataclasses.replace(main, direction=tuple(float(x) for x in d), shadow=shadow)
        val, pos = r.render_debug(cg, kws, "deep_scattering")
        terms.append(val[..., :3].astype(np.float64))
        thick.append(val[..., 3].astype(np.float64))
        mask = pos[..., 3] > 0
    _ = radius
    return np.stack(terms), np.stack(thick), mask


def flicker(resolution: int, depth_bits: int, bias: float | None, normal_bias: float | None,
            frames: int = FRAMES, size=FLICKER_SIZE, caster_bias: tuple[float, float] | None = CASTER_BIAS) -> float:
    terms, _thick, mask = transmitted_frames(resolution, depth_bits, bias, normal_bias, frames, size,
                                             caster_bias=caster_bias)
    change = np.abs(np.diff(terms.mean(axis=-1), axis=0))  # (frames - 1, h, w)
    return float(change[:, mask].mean())


@dataclasses.dataclass(frozen=True)
class FlickerRow:
    resolution: int
    depth_bits: int
    at_zero: float
    at_default: float

    @property
    def ratio(self) -> float:
        return self.at_zero / max(self.at_default, 1e-30)


def flicker_table(resolutions=(512, 1024, 2048), bits=(16, 24, 32), log=print) -> list[FlickerRow]:
    rows = []
    for res in resolutions:
        for b in bits:
            row = FlickerRow(res, b, flicker(res, b, 0.0, 0.0), flicker(res, b, None, None))
            log(f"flicker {res} {b}-bit: bias 0 {row.at_zero:.3g}, defaults {row.at_default:.3g} ({row.ratio:.1f}x)")
            rows.append(row)
    return rows


# ---- Per-object flicker ----------------------------------------------------------------------

#: The skin scene's objects, by world x of the covered pixel: the ear shell (the thin part deep
#: scattering exists for) and the head (thick: any transmission there is false).
EAR_MIN_X = 0.17
HEAD_MAX_X = 0.12


@dataclasses.dataclass(frozen=True)
class ObjectFlicker:
    """One object's flicker over a sequence: the mean |frame-to-frame change| of the transmitted
    term (rgb mean), its mean, and their ratio (the relative flicker, what a viewer sees)."""

    flicker: float
    mean: float

    @property
    def relative(self) -> float:
        return self.flicker / max(self.mean, 1e-30)


def object_masks(positions: np.ndarray, covered: np.ndarray) -> dict[str, np.ndarray]:
    """The ear and the head of scenes/skin.yaml, from the world position of each pixel."""
    return {"ear": covered & (positions[..., 0] > EAR_MIN_X), "head": covered & (positions[..., 0] < HEAD_MAX_X)}


def object_flicker(terms: np.ndarray, mask: np.ndarray) -> ObjectFlicker:
    t = terms.mean(axis=-1)  # (frames, h, w)
    change = np.abs(np.diff(t, axis=0))[:, mask]
    return ObjectFlicker(float(change.mean()), float(t[:, mask].mean()))


def per_object_flicker(resolution: int, depth_bits: int, filter: str, sequence: str = "jitter",
                       frames: int = FRAMES, size=FLICKER_SIZE,
                       caster_bias: tuple[float, float] | None = None) -> dict[str, ObjectFlicker]:
    """Flicker of the ear and of the head under the feature's default biases and (by default)
    the scene's own URP caster bias, as users run it; ``sequence``: ``jitter`` (sub-texel random
    light offsets) or ``sweep`` (the lit ear drifts by about half a texel per frame)."""
    from customlit.render.preview import Renderer
    from customlit.render.scene import load_scene

    offsets = None
    if sequence == "sweep":
        scene = load_scene(os.path.join(ROOT, "scenes", "skin.yaml"))
        center, radius = Renderer(scene, (8, 8)).scene_bounds()
        ear_r = max(float(np.linalg.norm(np.asarray(EAR_CENTER) - np.asarray(center))), 1e-3)
        offsets = sweep_offsets(frames, 0.5 * radius / ear_r)
    terms, _thick, covered = transmitted_frames(resolution, depth_bits, None, None, frames, size,
                                                caster_bias=caster_bias, filter=filter, offsets=offsets)
    positions = _positions(size)
    return {name: object_flicker(terms, m) for name, m in object_masks(positions, covered).items()}


#: The ear shell's centre in scenes/skin.yaml (world units), for the sweep's step.
EAR_CENTER = (0.25, 0.0, 0.0)


def _positions(size) -> np.ndarray:
    """World positions of the skin scene's pixels (the debug pass's second target)."""
    from customlit.render.preview import Renderer, scene_keywords
    from customlit.render.scene import load_scene

    scene = load_scene(os.path.join(ROOT, "scenes", "skin.yaml"))
    cg = flicker_graph(None, None)
    _val, pos = Renderer(scene, size).render_debug(cg, frozenset(scene_keywords(scene)), "normal")
    return pos[..., :3].astype(np.float64)


def ray_chords(points: np.ndarray, to_light: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """The distance from each point toward the light to the last surface it crosses (the one the
    shadow map holds), by Moller-Trumbore against (m, 3, 3) world triangles; 0 where none."""
    v0, e1, e2 = triangles[:, 0], triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0]
    h = np.cross(to_light, e2)
    a = np.einsum("ij,ij->i", e1, h)
    ok = np.abs(a) > 1e-14
    inv = np.where(ok, 1.0 / np.where(ok, a, 1.0), 0.0)
    out = np.zeros(len(points))
    for k, p in enumerate(points):
        s = p - v0
        u = inv * np.einsum("ij,ij->i", s, h)
        q = np.cross(s, e1)
        v = inv * (q @ to_light)
        t = inv * np.einsum("ij,ij->i", e2, q)
        hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 1e-6)
        out[k] = t[hit].max() if hit.any() else 0.0
    return out


def ear_energy_analytic(size=FLICKER_SIZE) -> tuple[float, np.ndarray]:
    """The ear's mean transmitted term (rgb and pixel mean) from the exact chord of the scene's
    own meshes along the light (``ray_chords``) through ``reference.skin``, and the ear mask."""
    from customlit.reference import skin as ref
    from customlit.render.preview import Renderer, scene_keywords
    from customlit.render.scene import load_scene

    scene = load_scene(os.path.join(ROOT, "scenes", "skin.yaml"))
    cg = flicker_graph(None, None)
    normal, pos = Renderer(scene, size).render_debug(cg, frozenset(scene_keywords(scene)), "normal")
    ear = object_masks(pos[..., :3].astype(np.float64), pos[..., 3] > 0)["ear"]
    P = pos[..., :3][ear].astype(np.float64)
    Ng = normal[..., :3][ear].astype(np.float64)
    Ng /= np.linalg.norm(Ng, axis=1, keepdims=True)
    main = scene.main_light
    L = np.asarray(main.to_light, np.float64)
    L /= np.linalg.norm(L)
    tris = np.concatenate([m.positions[m.indices].astype(np.float64) for m in scene.meshes()])
    chord = ray_chords(P, L, tris)
    n = len(P)
    base = np.asarray(cg.graph.properties["_BaseColor"].default[:3], np.float64)
    strength = float(cg.graph.properties["_DSStrength"].default)
    term = ref.deep_scattering(base, chord * 1000.0, np.broadcast_to(L, (n, 3)), Ng, main.radiance, np.ones(n),
                               np.full(n, strength))
    return float(term.mean()), ear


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
    from customlit.emit.glsl import GLSL
    from customlit.render.context import fullscreen_triangle, gl_context
    from customlit.targets.library import glsl_uniforms, print_library, target_modules
    from customlit.targets.templates import template_text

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
    if reversed_z:  # the preview's one definition of the far value, as a reversed-Z platform has it
        far = re.compile(r"(UNITY_RAW_FAR_CLIP_VALUE\s*=\s*)1\.0")
        if not far.search(src):
            raise RuntimeError("the printed library has no UNITY_RAW_FAR_CLIP_VALUE = 1.0 to reverse")
        src = far.sub(r"\g<1>0.0", src, count=1)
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
    vec4 params = _AdditionalShadowParams[0];
    int slice = int(params.w) + (params.z > 0.5 ? int(CubeMapFaceID(-Lc.xyz)) : 0);
    outValue = vec4(CL_SkinAdditionalDeepScattering(s, light, 0u, inputData),
                    slice >= 0 ? CL_SkinPerspectiveShadowThickness(_AdditionalLightsWorldToShadow[max(slice, 0)], P,
                                                                   Ngn, Lc.xyz) : -1.0);
}
"""


def evaluate_additional_deep_scattering(cg: CompiledGraph, position: np.ndarray, normal: np.ndarray, light: np.ndarray,
                                  distance_attenuation: np.ndarray, atlas: np.ndarray, world_to_shadow: np.ndarray,
                                  shadow_params=(1.0, 0.0, 0.0, 0.0), uniforms: dict | None = None,
                                  defines: tuple[str, ...] = ()) -> tuple[np.ndarray, np.ndarray]:
    """The model's CL_SkinAdditionalDeepScattering (a ``deep_lights: additional`` graph) for
    additional light 0, on the GPU, against a raw additional-light atlas (h, w) float32 (row 0 = v
    of 0) and the slices' world-to-atlas matrices (one (4, 4), or a list: a point light's six cube
    faces): -> (transmitted (n, 3), thickness (n,) world units or -1). ``shadow_params``: URP's
    _AdditionalShadowParams[0] (strength, soft, is point, first slice or -1)."""
    from customlit.emit.glsl import GLSL
    from customlit.render.context import fullscreen_triangle, gl_context
    from customlit.targets.library import glsl_uniforms, print_library, target_modules
    from customlit.targets.templates import template_text

    library = print_library(target_modules(cg.library, "glsl"),
                            {"CL_SkinAdditionalDeepScattering", "CL_SkinPerspectiveShadowThickness", "SafeNormalize",
                             "CubeMapFaceID"}, GLSL())
    src = "\n".join(["#version 330 core", "#define _ADDITIONAL_LIGHTS", "#define _ADDITIONAL_LIGHT_SHADOWS",
                     "#define _DEEP_SCATTERING", *(f"#define {d}" for d in defines),
                     template_text("glsl/urp_defines.glsl"), *glsl_uniforms(cg.uniforms()), *library.lines(),
                     _DS_ADDITIONAL_MAIN])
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


# ---- The benchmark -------------------------------------------------------------------------------

@dataclasses.dataclass
class Report:
    renderer: str
    lut_rows: list[LutRow]
    default: LutRow
    fit: tuple[float, float]
    generation_s: float
    spirv: dict[str, SpirvCounts]
    kernel_s: dict[str, float]
    flicker: list[FlickerRow]
    flicker_scene_bias: FlickerRow | None


def run(quick: bool = False, log=print) -> Report:
    from customlit.bench.hair_accuracy import kernel_seconds_per_light as lit_kernel
    from customlit.bench.hair_accuracy import lit_graph
    from customlit.bench.hair_accuracy import spirv_counts as lit_spirv
    from customlit.render.context import renderer_name

    truth = truth_grid(512, 256) if quick else truth_grid()
    rows = lut_errors(SIZES, truth)
    default = pick_default(rows)
    fit = fit_error(truth)
    for r in rows:
        log(f"LUT {r.label}: max {r.max_error * 255:.3f}/255, mean {r.mean_error * 255:.4f}/255, {r.texture_bytes} B")
    log(f"fit: max {fit[0] * 255:.2f}/255, mean {fit[1] * 255:.3f}/255; default {default.label}")
    gen = generation_seconds()
    log(f"256x256 LUT generation: {gen:.2f} s")
    lit = lit_graph()
    lut_cg, fit_cg = skin_variant(f"{default.width}x{default.height}"), skin_variant("fit")
    spirv = {"lit": lit_spirv(lit), "skin": spirv_counts(lut_cg, False), "skin+ds": spirv_counts(lut_cg, True),
             "fit": spirv_counts(fit_cg, False), "fit+ds": spirv_counts(fit_cg, True)}
    kernel = {"lit": lit_kernel(lit), "skin": kernel_seconds_per_light(lut_cg, False),
              "skin+ds": kernel_seconds_per_light(lut_cg, True), "fit": kernel_seconds_per_light(fit_cg, False),
              "fit+ds": kernel_seconds_per_light(fit_cg, True)}
    for k in spirv:
        log(f"{k}: {spirv[k].total} SPIR-V instructions, {kernel[k] * 1e9:.2f} ns per light")
    res = (512, 1024) if quick else (1024, 2048)
    frows = flicker_table(res, (16, 24, 32), log=log)
    scene_bias = None
    if not quick:
        scene_bias = FlickerRow(2048, 16, flicker(2048, 16, 0.0, 0.0, caster_bias=None),
                                flicker(2048, 16, None, None, caster_bias=None))
        log(f"flicker 2048 16-bit, scene caster bias: {scene_bias.at_zero:.3g} / {scene_bias.at_default:.3g}")
    return Report(renderer_name(), rows, default, fit, gen, spirv, kernel, frows, scene_bias)


def chart(r: Report, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.2))
    for family, marker in (("square", "o"), ("width+1", "s"), ("other", "^")):
        pts = [x for x in r.lut_rows if (family == "square" and x.width == x.height)
               or (family == "width+1" and x.width == x.height + 1)
               or (family == "other" and abs(x.width - x.height) > 1)]
        ax.scatter([x.texture_bytes for x in pts], [x.max_error * 255 for x in pts], marker=marker, label=family)
        for x in pts:
            ax.annotate(x.label, (x.texture_bytes, x.max_error * 255), fontsize=6, xytext=(3, 2),
                        textcoords="offset points")
    ax.axhline(0.5, color="k", lw=0.8, ls="--", label="0.5/255")
    ax.axhline(r.fit[0] * 255, color="r", lw=0.8, ls=":", label=f"fit (0 B): {r.fit[0] * 255:.1f}/255")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("texture bytes (RGB16, no mipmaps)")
    ax.set_ylabel("max |bilinear LUT - integral| (x 1/255)")
    ax.set_title(f"skin LUT error against size (default {r.default.label})")
    ax.legend(fontsize=7)
    for bits, marker in ((16, "o"), (24, "s"), (32, "^")):
        pts = [x for x in r.flicker if x.depth_bits == bits]
        bx.plot([x.resolution for x in pts], [x.at_zero for x in pts], marker=marker, ls="-",
                label=f"{bits}-bit, bias 0")
        bx.plot([x.resolution for x in pts], [x.at_default for x in pts], marker=marker, ls="--",
                label=f"{bits}-bit, defaults")
    bx.set_xscale("log", base=2)
    bx.set_xlabel("shadow map resolution")
    bx.set_ylabel("flicker (mean |frame-to-frame change|)")
    bx.set_title("deep-scattering flicker, 32 jittered frames")
    bx.legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, path, dpi=120)


def markdown(r: Report) -> dict[str, str]:
    lut = ["| table | max error (x 1/255) | mean error (x 1/255) | texture bytes |", "|---|---|---|---|"]
    for x in sorted(r.lut_rows, key=lambda x: (x.texture_bytes, x.width)):
        star = " **(default)**" if x is r.default else ""
        lut.append(f"| {x.label}{star} | {x.max_error * 255:.3f} | {x.mean_error * 255:.4f} | {x.texture_bytes:,} |")
    lut.append(f"| fit (Yeung) | {r.fit[0] * 255:.2f} | {r.fit[1] * 255:.3f} | 0 |")
    lit_i, lit_t = r.spirv["lit"].total, r.kernel_s["lit"]
    labels = {"lit": "`lit`", "skin": f"skin, lut {r.default.label}", "skin+ds": f"skin, lut {r.default.label}, "
              "deep scattering", "fit": "skin, lut: fit", "fit+ds": "skin, lut: fit, deep scattering"}
    cost = ["| variant | SPIR-V instructions (x lit) | llvmpipe ns per light (x lit) |", "|---|---|---|"]
    for k in ("skin", "skin+ds", "fit", "fit+ds", "lit"):
        cost.append(f"| {labels[k]} | {r.spirv[k].total} ({r.spirv[k].total / lit_i:.2f}) | "
                    f"{r.kernel_s[k] * 1e9:.2f} ({r.kernel_s[k] / lit_t:.2f}) |")
    fl = ["| shadow map | depth | flicker, biases 0 | flicker, defaults | ratio |", "|---|---|---|---|---|"]
    for x in r.flicker:
        fl.append(f"| {x.resolution}² | {x.depth_bits}-bit | {x.at_zero:.3g} | {x.at_default:.3g} | {x.ratio:.2f} |")
    if r.flicker_scene_bias is not None:
        x = r.flicker_scene_bias
        fl.append(f"| {x.resolution}² (scene caster bias 0.5, 0.5) | {x.depth_bits}-bit | {x.at_zero:.3g} | "
                  f"{x.at_default:.3g} | {x.ratio:.2f} |")
    head = (f"Measured on {r.renderer}; 256x256 table generated in {r.generation_s:.2f} s (median of 3); "
            f"default table {r.default.label}: max error {r.default.max_error * 255:.3f}/255.")
    return {"LUT": "\n".join(lut), "COST": head + "\n\n" + "\n".join(cost), "FLICKER": "\n".join(fl)}


def write_docs(r: Report, md_path: str) -> None:
    with open(md_path, encoding="utf-8") as f:
        text = f.read()
    for name, table in markdown(r).items():
        start, end = f"<!-- {name} -->", f"<!-- /{name} -->"
        i, j = text.index(start) + len(start), text.index(end)
        text = text[:i] + "\n" + table + "\n" + text[j:]
    with open(md_path, "w", encoding="utf-8") as f:
        f.write(text)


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
FILTER_REACH = {"point": 0.5 * np.sqrt(2.0), "bilinear": np.sqrt(2.0), "tent": 2.5 * np.sqrt(2.0),
                "poisson": 1.5}


def shape_thickness(case: ShapeCase, filter: str, bias: float, normal_bias: float) -> np.ndarray:
    n = len(case.chord)
    L = np.tile([0.0, 0.0, -1.0], (n, 1))
    _got, thick = evaluate_deep_scattering(flicker_graph(None, None, filter), case.position, case.normal, L,
                                           np.ones(n), case.depth_map, case.world_to_shadow,
                                           {"_DSBias": bias, "_DSNormalBias": normal_bias})
    return thick


def shape_error_bound(case: ShapeCase, filter: str, bias: float, normal_bias: float) -> np.ndarray:
    """One texel's depth over the filter's reach (grown by the normal bias's sideways move), plus
    the biases' own move along the light, in world units. The point read's biases are in the
    map's texels; a filter's in texels of a BIAS_REFERENCE_TEXELS-wide map (lighting/skin.hlsl)."""
    texel = SHAPE_EXTENT / SHAPE_TEXELS
    bias_texel = texel if filter == "point" else SHAPE_EXTENT / BIAS_REFERENCE_TEXELS
    reach = FILTER_REACH[filter] * texel + normal_bias * bias_texel
    return case.front_change(np.full(len(case.chord), reach)) + (bias + normal_bias) * bias_texel


#: lighting/skin.hlsl's CL_SKIN_BIAS_REFERENCE_TEXELS: a filter's biases are in texels of a map
#: this wide (of the same cascade), whatever the map's own resolution.
BIAS_REFERENCE_TEXELS = 1024


def shape_markdown(biases=((0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0))) -> str:
    """The analytic shapes' thickness errors, every filter and bias pair, in mm (x 1000 units)."""
    out = [f"Map {SHAPE_TEXELS}² over {SHAPE_EXTENT * 1000:.0f} mm (a texel is "
           f"{SHAPE_EXTENT / SHAPE_TEXELS * 1000:.3f} mm); sphere of radius {SPHERE_RADIUS * 1000:.0f} mm "
           f"(receivers out to 0.95 R), slab {SLAB_WIDTH * 1000:.0f} mm thick tilted "
           f"{np.degrees(SLAB_TILT):.0f}°; bound = one texel's depth over the filter's reach + the bias.", "",
           "| shape | filter | bias, normal bias | max error (mm) | mean error (mm) | max error / bound |",
           "|---|---|---|---|---|---|"]
    for name, case in (("sphere", sphere_case()), ("slab", slab_case())):
        for f in FILTERS:
            for b, nb in biases:
                err = np.abs(shape_thickness(case, f, b, nb) - case.chord)
                bound = shape_error_bound(case, f, b, nb)
                out.append(f"| {name} | {f} | {b:g}, {nb:g} | {err.max() * 1000:.4f} | {err.mean() * 1000:.4f} | "
                           f"{(err / bound).max():.2f} |")
    return "\n".join(out)


# ---- Thickness filters: per-object flicker against cost -------------------------------------------

@dataclasses.dataclass(frozen=True)
class FilterRow:
    filter: str
    resolution: int
    depth_bits: int
    sequence: str
    ear: ObjectFlicker
    head: ObjectFlicker


@dataclasses.dataclass(frozen=True)
class FilterCost:
    filter: str
    spirv: int  # setup + one light + the transmitted term, spirv-opt -O
    seconds_per_light: float


def filter_table(resolutions=(1024, 2048), bits=(16, 24), frames: int = FRAMES,
                 log=print) -> tuple[list[FilterRow], list[FilterCost]]:
    """Every filter at every map size, depth format and sequence, as users run it (the scene's
    own caster bias, the feature's default biases), and each filter's cost."""
    costs = []
    for f in FILTERS:
        cg = skin_variant("65x32", f)
        costs.append(FilterCost(f, spirv_counts(cg, True).total, kernel_seconds_per_light(cg, True)))
        log(f"filter {f}: {costs[-1].spirv} SPIR-V instructions, {costs[-1].seconds_per_light * 1e9:.1f} ns per light")
    rows = []
    for res in resolutions:
        for b in bits:
            for seq in ("jitter", "sweep"):
                for f in FILTERS:
                    o = per_object_flicker(res, b, f, seq, frames=frames)
                    rows.append(FilterRow(f, res, b, seq, o["ear"], o["head"]))
                    log(f"filter {f} {res} {b}-bit {seq}: ear {o['ear'].flicker:.3g} / {o['ear'].mean:.3g} "
                        f"= {o['ear'].relative:.4f}; head {o['head'].flicker:.3g} / {o['head'].mean:.3g}", flush=True)
    return rows, costs


def filter_markdown(rows: list[FilterRow], costs: list[FilterCost], renderer: str) -> str:
    point = {(r.resolution, r.depth_bits, r.sequence): r for r in rows if r.filter == "point"}
    cost = {c.filter: c for c in costs}
    out = [f"Measured on {renderer}; {FRAMES} frames of {FLICKER_SIZE[0]}² pixels, the scene's own caster bias, "
           "the feature's default biases. Relative flicker: mean |frame-to-frame change| of the ear's term over its "
           "mean; the ratio is the point read's over the filter's.", "",
           "| map | depth | sequence | filter | ear flicker | ear mean | ear relative | ratio | head mean | "
           "head flicker | SPIR-V | ns per light |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        p = point[(r.resolution, r.depth_bits, r.sequence)]
        c = cost[r.filter]
        out.append(f"| {r.resolution}² | {r.depth_bits}-bit | {r.sequence} | {r.filter} | {r.ear.flicker:.3g} | "
                   f"{r.ear.mean:.3g} | {r.ear.relative:.4f} | {p.ear.relative / max(r.ear.relative, 1e-30):.2f} | "
                   f"{r.head.mean:.2g} | {r.head.flicker:.2g} | {c.spirv} | {c.seconds_per_light * 1e9:.1f} |")
    return "\n".join(out)


def filter_chart(rows: list[FilterRow], costs: list[FilterCost], path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cost = {c.filter: c for c in costs}
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2))
    for ax, key, label in ((axes[0], "spirv", "SPIR-V instructions (setup + light + transmitted term)"),
                           (axes[1], "seconds_per_light", "llvmpipe ns per light")):
        for res, marker in ((1024, "o"), (2048, "s")):
            for seq, ls in (("jitter", "-"), ("sweep", "--")):
                pts = [r for r in rows if r.resolution == res and r.sequence == seq and r.depth_bits == 16]
                xs = [getattr(cost[r.filter], key) * (1e9 if key != "spirv" else 1) for r in pts]
                ax.plot(xs, [r.ear.relative for r in pts], marker=marker, ls=ls, label=f"{res}², {seq}")
                if res == 1024 and seq == "jitter":
                    for x, r in zip(xs, pts, strict=True):
                        ax.annotate(r.filter, (x, r.ear.relative), fontsize=7, xytext=(3, 3),
                                    textcoords="offset points")
        ax.set_xlabel(label)
        ax.set_ylabel("ear: relative flicker (16-bit)")
        ax.set_yscale("log")
        ax.legend(fontsize=7)
    fig.suptitle("deep scattering: relative flicker on the ear against the cost of each thickness filter")
    fig.tight_layout()
    save_figure(fig, path, dpi=120)


def write_marker(md_path: str, name: str, table: str) -> None:
    with open(md_path, encoding="utf-8") as f:
        text = f.read()
    start, end = f"<!-- {name} -->", f"<!-- /{name} -->"
    i, j = text.index(start) + len(start), text.index(end)
    with open(md_path, "w", encoding="utf-8") as f:
        f.write(text[:i] + "\n" + table + "\n" + text[j:])


def main(argv: list[str] | None = None) -> None:
    import argparse

    ap = argparse.ArgumentParser(description="skin LUT error, cost and deep-scattering flicker")
    ap.add_argument("--quick", action="store_true", help="coarser truth grid, smaller flicker table")
    ap.add_argument("--filters", action="store_true",
                    help="only the thickness filters' per-object flicker against cost (docs/skin.md, FILTERS)")
    ap.add_argument("--shapes", action="store_true",
                    help="only the thickness errors against the analytic shapes (docs/skin.md, SHAPES)")
    args = ap.parse_args(argv)
    if args.shapes:
        write_marker(os.path.join(ROOT, "docs", "skin.md"), "SHAPES", shape_markdown())
        print("wrote the SHAPES table in docs/skin.md")
        return
    if args.filters:
        from customlit.render.context import renderer_name

        rows, costs = filter_table(log=print)
        filter_chart(rows, costs, os.path.join(ROOT, "docs", "skin_filter_flicker.png"))
        write_marker(os.path.join(ROOT, "docs", "skin.md"), "FILTERS", filter_markdown(rows, costs, renderer_name()))
        print("wrote docs/skin_filter_flicker.png and the FILTERS table in docs/skin.md")
        return
    r = run(args.quick)
    chart(r, os.path.join(ROOT, "docs", "skin_lut_error.png"))
    write_docs(r, os.path.join(ROOT, "docs", "skin.md"))
    print("wrote docs/skin_lut_error.png and the tables in docs/skin.md")
