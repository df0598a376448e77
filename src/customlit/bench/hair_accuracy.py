"""Hair accuracy and cost: Karis (the ``hair`` model) against the h-averaged Chiang ground truth.

    python bench/hair.py [--quick]          (about 65 s on 2 cores; --quick: 15 s, writes nothing)

What it measures, for each option set of the ``hair`` model in ``VARIANTS`` (angles fast/reference,
diffuse lambert/kajiya, lobe subsets):

* **error** of the shipped shader (evaluated with the probe) against ``reference.hair_chiang``
  (pbrt-v3's ``HairBSDF``, averaged over the fibre offset h) on a dense grid of directions uniform
  in solid angle (``error_grid``) at several smoothness values: the relative L2 error of the direct
  light in URP units, ``|K - C| / |C|``;
* per lobe (R, TT, TRT, from the numpy references): the longitudinal **peak position** and
  **width** (standard deviation in sin(theta_L)) and the **energy** ``int S_p dw_i``, Karis against
  Chiang (``lobe_shapes``);
* **cost**, as ratios to ``lit`` measured in the same run: SPIR-V instructions after
  ``spirv-opt -O`` of setup + one light (``spirv_counts``, which the tests reuse), llvmpipe time per
  light evaluation (``kernel_seconds_per_light``) and the probe's time per sample.

Roughness is mapped between the models by a numerical fit (``fit_beta_m``): for each Karis
smoothness, the Chiang beta_m whose R lobe has the same longitudinal width (beta_n fixed at
``BETA_N``, the cuticle tilt at Karis' 0.035 rad). ``fit_beta_m`` says why not the L2 optimum.

Results go to ``docs/hair_accuracy.png`` (error against cost), ``docs/hair_lobes.png`` (lobe
profiles) and the tables between the markers in ``docs/hair.md``.
"""

from __future__ import annotations

import dataclasses
import os
import re
import statistics
import subprocess
import tempfile
import time
from collections import Counter

import numpy as np

from customlit.bench.images import save_figure
from customlit.files import write_file_atomically
from customlit.reference import hair_chiang as hc
from customlit.reference import hair_karis as hk
from customlit.reference import hair_tabulated as ht
from customlit.targets.compile import CompiledGraph

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))

# ---- SPIR-V cost ----------------------------------------------------------------------------------

#: GLSL.std.450 extended instructions counted as trigonometry (docs/hair.md: none in angles: fast).
TRIG_OPS = ("Sin", "Cos", "Tan", "Asin", "Acos", "Atan", "Atan2")
#: Square roots: ``Normalize`` hides one inverse square root but is listed separately.
SQRT_OPS = ("Sqrt", "InverseSqrt")

#: A pixel shader that evaluates the model's setup and one light (optionally the indirect term) from a
#: cbuffer, so the optimiser cannot fold anything and nothing but the model is counted.
_ENTRY = """\
#include "Packages/com.unity.render-pipelines.universal/ShaderLibrary/Core.hlsl"
#include "Packages/com.unity.render-pipelines.universal/ShaderLibrary/Lighting.hlsl"
{textures}
#include "{include}"

cbuffer CLCostInputs
{{
    float3 costN;
    float3 costV;
    float3 costL;
    float3 costT;
    float3 costLightColor;
    float costAttenuation;
{port_fields}
}};

float4 main() : SV_Target
{{
    CustomLitSurface s;
{port_assigns}
    InputData inputData = (InputData)0;
    inputData.normalWS = costN;
    inputData.viewDirectionWS = costV;
    inputData.tangentToWorld = half3x3(costT, cross(costN, costT), costN);
    Light light = (Light)0;
    light.direction = costL;
    light.color = costLightColor;
    light.distanceAttenuation = costAttenuation;
    light.shadowAttenuation = 1.0;
    CL_ModelData m = CL_ModelSetup(s, inputData);
    half3 c = CL_ModelDirect(m, s, light, inputData);
#if defined(COST_INDIRECT)
    c += CL_ModelIndirect(m, s, inputData, 1.0);
#endif
    return float4(c, 1.0);
}}
"""


@dataclasses.dataclass(frozen=True)
class SpirvCounts:
    """Instruction counts of the optimised SPIR-V of one model evaluation."""

    total: int  # instructions inside function bodies (after -O everything is inlined into main)
    ext: dict[str, int]  # GLSL.std.450 instructions by name

    @property
    def trig(self) -> int:
        return sum(self.ext.get(op, 0) for op in TRIG_OPS)

    @property
    def sqrt(self) -> int:
        return sum(self.ext.get(op, 0) for op in SQRT_OPS)


def _tool(name: str) -> str:
    from customlit.tools import tool

    return tool(name)


def count_spirv(disassembly: str) -> SpirvCounts:
    """Count the instructions between ``OpFunction`` and ``OpFunctionEnd`` of a ``spirv-dis`` listing
    (labels excluded: they are block markers, not work)."""
    total = 0
    ext: Counter[str] = Counter()
    inside = False
    for line in disassembly.splitlines():
        ops = re.findall(r"\bOp[A-Za-z0-9]+", line)
        if not ops:
            continue
        op = ops[0]
        if op == "OpFunction":
            inside = True
            continue
        if op == "OpFunctionEnd":
            inside = False
            continue
        if inside and op != "OpLabel":
            total += 1
            if op == "OpExtInst":
                m = re.search(r"OpExtInst %\S+ %\S+ (\w+)", line)
                if m:
                    ext[m.group(1)] += 1
    return SpirvCounts(total, dict(ext))


def spirv_counts(cg: CompiledGraph, indirect: bool = False) -> SpirvCounts:
    """Compile the graph's lighting include (HLSL, as Unity gets it) with a one-light pixel shader
    through glslang's HLSL front end against the URP stub, optimise with ``spirv-opt -O`` and count.

    The stub's platform functions are simplified stand-ins, so ``indirect=True`` counts are only
    comparable between models, not absolute."""
    from customlit.check import stub_root
    from customlit.defs.urp import get_profile
    from customlit.targets.urp import include_name, lighting_include

    fields, assigns = [], []
    for p in cg.spec.ports:
        fields.append(f"    {p.type} cost{p.name};")
        assigns.append(f"    s.{p.name} = cost{p.name};")
    with tempfile.TemporaryDirectory(prefix="customlit-cost-") as tmp:
        inc = include_name(cg)
        with open(os.path.join(tmp, inc), "w", encoding="utf-8") as f:
            f.write(lighting_include(cg))
        src = os.path.join(tmp, "cost.hlsl")
        with open(src, "w", encoding="utf-8") as f:
            # The model's data textures, as the .shader declares them before the include.
            textures = "".join(f"TEXTURE2D({t.name});\nSAMPLER(sampler{t.name});\n" for t, _d in cg.model_textures())
            # A custom model's functions read the graph's own textures and material properties.
            textures += "".join(f"TEXTURE2D({t});\nSAMPLER(sampler{t});\n" for t in cg.textures())
            uniforms = "".join(f"    {ty} {name};\n" for ty, name in cg.uniforms())
            textures += f"CBUFFER_START(UnityPerMaterial)\n{uniforms}CBUFFER_END\n" if uniforms else ""
            f.write(_ENTRY.format(include=inc, textures=textures, port_fields="\n".join(fields),
                                  port_assigns="\n".join(assigns)))
        spv, opt = os.path.join(tmp, "out.spv"), os.path.join(tmp, "opt.spv")
        version = get_profile(cg.profile).stub_version
        cmd = [_tool("glslangValidator"), "-D", "-V", "-S", "frag", "-e", "main", f"-I{stub_root()}", f"-I{tmp}",
               f"-DCUSTOMLIT_URP_VERSION={version}", *(["-DCOST_INDIRECT=1"] if indirect else []), src, "-o", spv]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError(f"glslang failed on the {cg.spec.name} cost shader:\n{r.stdout}{r.stderr}")
        subprocess.run([_tool("spirv-opt"), "-O", spv, "-o", opt], check=True, capture_output=True)
        dis = subprocess.run([_tool("spirv-dis"), opt], check=True, capture_output=True, text=True).stdout
    return count_spirv(dis)


# ---- Option sets ----------------------------------------------------------------------------------

#: The ``hair`` option sets the benchmark charts: (label, options). Lobe subsets are measured with the
#: fast angles and Lambert diffuse; the full model with every angles/diffuse combination.
VARIANTS: tuple[tuple[str, dict], ...] = (
    ("fast, lambert, R+TT+TRT (default)", {"angles": "fast", "diffuse": "lambert", "lobes": ["R", "TT", "TRT"]}),
    ("reference, lambert, R+TT+TRT", {"angles": "reference", "diffuse": "lambert", "lobes": ["R", "TT", "TRT"]}),
    ("fast, kajiya, R+TT+TRT", {"angles": "fast", "diffuse": "kajiya", "lobes": ["R", "TT", "TRT"]}),
    ("reference, kajiya, R+TT+TRT", {"angles": "reference", "diffuse": "kajiya", "lobes": ["R", "TT", "TRT"]}),
    ("fast, lambert, R", {"angles": "fast", "diffuse": "lambert", "lobes": ["R"]}),
    ("fast, lambert, R+TT", {"angles": "fast", "diffuse": "lambert", "lobes": ["R", "TT"]}),
    ("fast, lambert, R+TRT", {"angles": "fast", "diffuse": "lambert", "lobes": ["R", "TRT"]}),
    ("fast, lambert, TT+TRT", {"angles": "fast", "diffuse": "lambert", "lobes": ["TT", "TRT"]}),
    ("normal, lambert, R+TT+TRT", {"angles": "normal", "diffuse": "lambert", "lobes": ["R", "TT", "TRT"]}),
    ("tabulated, fast, R+TT+TRT", {"fit": "tabulated", "angles": "fast", "lobes": ["R", "TT", "TRT"]}),
    ("tabulated, normal, R+TT+TRT", {"fit": "tabulated", "angles": "normal", "lobes": ["R", "TT", "TRT"]}),
)
#: The exact angles of each fit: what "error against exact angles" compares an option set with.
EXACT_ANGLES = {"karis": "reference", "tabulated": "fast"}

_GRAPH = """\
customlit: 1
shader: CustomLit/HairBench
lighting: {{model: hair, options: {options}}}
inputs:
  BaseColor: [0.5, 0.5, 0.5]
"""


def hair_variant(options: dict) -> CompiledGraph:
    """A minimal graph lit by ``hair`` with the given options, compiled for URP 17 (the probe's
    profile). Ports come from the probe's samples."""
    from customlit.graph.loader import load_graph_text
    from customlit.targets.compile import compile_graph

    text = "{" + ", ".join(f"{k}: [{', '.join(v)}]" if isinstance(v, (list, tuple)) else f"{k}: {v}"
                           for k, v in options.items()) + "}"
    return compile_graph(load_graph_text(_GRAPH.format(options=text), "<hair-bench>"), "urp17")


def lit_graph() -> CompiledGraph:
    from customlit.graph.loader import load_graph
    from customlit.targets.compile import compile_graph

    return compile_graph(load_graph(os.path.join(ROOT, "graphs", "lit.yaml")), "urp17")


# ---- Ground truth and the comparison grid ---------------------------------------------------------

#: Chiang's azimuthal roughness (pbrt's default): Karis' azimuthal terms are fixed fits, so only the
#: longitudinal roughness is mapped.
BETA_N = 0.3
#: Chiang's cuticle tilt in degrees: Karis' shift 0.035 rad (2.005 deg, pbrt's default is 2). With it
#: pbrt's TT and TRT peaks sit where Karis' do (sinL + sinV = -alpha and -4 alpha along +T), but pbrt's
#: R peak sits at +2 alpha and Karis' at +4 * 0.035: Karis shifts R twice as far.
ALPHA_DEG = float(np.degrees(hk.SHIFT))
#: The colour both models are compared at (the bundled graph's brown), and Chiang's absorption for it.
BASE_COLOR = np.array([0.30, 0.17, 0.08])
#: Karis smoothness values charted; beta_m is fitted for each.
SMOOTHNESS = (0.3, 0.5, 0.7, 0.9)
#: beta_m fitted by ``fit_beta_m`` (this module's benchmark prints the fit it finds each run; the
#: tests use these values to stay fast). Smoothness -> beta_m.
FITTED_BETA_M = {0.3: 0.5600, 0.5: 0.3700, 0.7: 0.1565, 0.9: 0.01983}
#: Lobe characteristics are measured at this view elevation (sin(theta_V)), at each lobe's azimuth.
LOBE_SIN_THETA_V = 0.342  # theta_V = 20 degrees
LOBE_PHI = {"R": 0.0, "TT": np.pi, "TRT": 0.0}


def error_grid() -> Grid:
    """The error grid: 512 x 16 x 48 directions (393,216; sin(theta_L) steps of 0.004, finer than the
    narrowest lobe charted, Karis' TT at smoothness 0.9 with B = 0.005)."""
    return Grid.make(512, 16, 48)


@dataclasses.dataclass(frozen=True)
class Grid:
    """Directions on a midpoint grid uniform in (sin(theta_L), sin(theta_V), phi), in the frame
    T = +x (root -> tip), V at azimuth 0, N = +y. Uniform in sin(theta) is uniform in solid angle
    (dw = d sin(theta) d phi), so every sample weighs the same, and it resolves the narrow lobes
    of smooth hair where a grid uniform in theta would step over them.

    N matters only to Karis' Lambert term (Chiang has no normal): the hair card is taken to face the
    viewer around the strand (N = V's projection on the strand's normal plane, Unreal's fake normal),
    so N.L = cos(theta_L) cos(phi)."""

    V: np.ndarray
    L: np.ndarray
    T: np.ndarray
    N: np.ndarray
    weight: np.ndarray  # (n,): solid angle of the cell (both directions); constant here

    @staticmethod
    def make(n_sin_l: int, n_sin_v: int, n_phi: int) -> Grid:
        sl = -1.0 + (np.arange(n_sin_l) + 0.5) * 2.0 / n_sin_l
        sv = -1.0 + (np.arange(n_sin_v) + 0.5) * 2.0 / n_sin_v
        ph = -np.pi + (np.arange(n_phi) + 0.5) * 2.0 * np.pi / n_phi
        a, b, c = (x.ravel() for x in np.meshgrid(sl, sv, ph, indexing="ij"))
        ca, cb = np.sqrt(1.0 - a * a), np.sqrt(1.0 - b * b)
        L = np.stack([a, ca * np.cos(c), ca * np.sin(c)], axis=-1)
        V = np.stack([b, cb, np.zeros_like(b)], axis=-1)
        n = a.size
        T = np.broadcast_to(np.array([1.0, 0.0, 0.0]), (n, 3)).copy()
        N = np.broadcast_to(np.array([0.0, 1.0, 0.0]), (n, 3)).copy()
        cell = (2.0 / n_sin_l) * (2.0 / n_sin_v) * (2.0 * np.pi / n_phi)
        return Grid(V, L, T, N, np.full(n, cell))

    def samples(self, smoothness: float, base_color: np.ndarray = BASE_COLOR) -> dict[str, np.ndarray]:
        n = self.V.shape[0]
        return {"N": self.N, "V": self.V, "L": self.L, "T": self.T, "light_color": np.ones((n, 3)),
                "attenuation": np.ones(n), "BaseColor": np.broadcast_to(base_color, (n, 3)).copy(),
                "Smoothness": np.full(n, smoothness)}


def chiang_lobes(grid: Grid, beta_m: float, base_color: np.ndarray = BASE_COLOR, n_h: int = 32,
                 alpha_deg: float = ALPHA_DEG) -> list[np.ndarray]:
    """h-averaged Chiang lobes ``[R, TT, TRT, residual]`` (``S``, no pi) on the grid -> (n, 3) each.
    ``n_h`` Gauss-Legendre nodes: 32 leave 1e-4 of relative L2 against 128 (16: 5e-3, 8: 8e-2)."""
    sigma = hc.sigma_a_from_color(base_color, BETA_N)
    wo = hc.world_to_local(grid.T, grid.N, grid.V)
    wi = hc.world_to_local(grid.T, grid.N, grid.L)
    nodes, weights = hc.h_quadrature(n_h)
    total: list[np.ndarray] | None = None
    for h, w in zip(nodes, weights, strict=True):
        parts = hc.scattering_lobes(wo, wi, h, sigma, beta_m, BETA_N, alpha_deg)
        total = [w * p for p in parts] if total is None else [t + w * p for t, p in zip(total, parts, strict=True)]
    assert total is not None
    return total


def karis_lobes(grid: Grid, smoothness: float, base_color: np.ndarray = BASE_COLOR,
                angles: str = "reference") -> dict[str, np.ndarray]:
    """Karis' lobes ``S_p`` (numpy reference, t = -T) on the grid -> (n, 3) each."""
    return hk.lobes_separately(grid.T, grid.V, grid.L, base_color, smoothness, angles=angles)


def weighted_rel_l2(got: np.ndarray, want: np.ndarray, weight: np.ndarray) -> float:
    """``sqrt(sum w |got - want|^2) / sqrt(sum w |want|^2)`` over samples and channels."""
    w = weight[:, None]
    return float(np.sqrt(np.sum(w * (got - want) ** 2) / np.sum(w * want**2)))


def r_profile(smoothness: float | None, beta_m: float | None, n_sin: int = 4001, n_h: int = 32) -> np.ndarray:
    """The R lobe's longitudinal profile at phi = 0, sin(theta_V) = LOBE_SIN_THETA_V, on ``n_sin``
    midpoints of sin(theta_L) in [-1, 1] along +T: Karis' for ``smoothness``, else Chiang's for
    ``beta_m`` (mean over channels)."""
    sv = LOBE_SIN_THETA_V
    sl = -1.0 + (np.arange(n_sin) + 0.5) * 2.0 / n_sin
    L = np.stack([sl, np.sqrt(1.0 - sl * sl), np.zeros_like(sl)], axis=-1)
    V = np.broadcast_to([sv, np.sqrt(1.0 - sv * sv), 0.0], L.shape).copy()
    T = np.broadcast_to([1.0, 0.0, 0.0], L.shape).copy()
    N = np.broadcast_to([0.0, 1.0, 0.0], L.shape).copy()
    grid = Grid(V, L, T, N, np.ones(n_sin))
    if smoothness is not None:
        return karis_lobes(grid, smoothness)["R"][:, 0]
    assert beta_m is not None
    return chiang_lobes(grid, beta_m, n_h=n_h)[0].mean(axis=1)


def profile_width(y: np.ndarray) -> float:
    """Standard deviation in sin(theta_L) of a profile sampled on ``r_profile``'s grid."""
    x = -1.0 + (np.arange(y.size) + 0.5) * 2.0 / y.size
    m = np.sum(x * y) / np.sum(y)
    return float(np.sqrt(np.sum((x - m) ** 2 * y) / np.sum(y)))


def fit_beta_m(smoothness: float) -> float:
    """The Chiang beta_m whose R lobe is as wide as Karis' at this smoothness: the standard deviation
    of the longitudinal profile in sin(theta_L) (phi = 0, theta_V = 20 deg) matched by bisection on
    log(beta_m) over [0.005, 1] (the width grows monotonically with beta_m).

    Why the width and not the L2 difference of the lobes: Karis shifts R twice as far as pbrt
    (``ALPHA_DEG``) and its shift shrinks with cos(phi/2) while pbrt's does not, so for smooth hair the
    two narrow lobes do not overlap and the L2 minimum is a Chiang lobe several times too wide (beta_m
    0.11 for Karis' 0.014-wide lobe at smoothness 0.9). The L2 error is what the benchmark reports
    after the fit."""
    target = profile_width(r_profile(smoothness, None))
    lo, hi = np.log(0.005), np.log(1.0)
    if profile_width(r_profile(None, 1.0)) <= target:
        return 1.0
    for _ in range(30):  # 30 halvings of a 5.3-wide log bracket: beta_m to 5e-9 relative
        mid = 0.5 * (lo + hi)
        if profile_width(r_profile(None, float(np.exp(mid)))) < target:
            lo = mid
        else:
            hi = mid
    return float(np.exp(0.5 * (lo + hi)))


def karis_direct_numpy(grid: Grid, smoothness: float, options: dict) -> np.ndarray:
    """The numpy reference's direct light for an option set (URP units, unit light): ``reference.hair_karis``,
    or ``reference.hair_tabulated`` for ``fit: tabulated``."""
    s = grid.samples(smoothness)
    if options.get("fit", "karis") == "tabulated":
        return ht.tabulated_direct(s["N"], s["T"], s["V"], s["L"], 1.0, 1.0, s["BaseColor"], smoothness,
                                   tuple(options.get("lobes", hk.LOBES)), angles=options.get("angles", "fast"))
    return hk.hair_karis_direct(s["N"], s["T"], s["V"], s["L"], 1.0, 1.0, s["BaseColor"], smoothness,
                                lobes=tuple(options.get("lobes", hk.LOBES)), diffuse=options.get("diffuse", "lambert"),
                                angles=options.get("angles", "reference"))


def chiang_direct(grid: Grid, beta_m: float, n_h: int = 32) -> np.ndarray:
    """Ground-truth direct light in URP units: pi * (all Chiang lobes, residual included)."""
    return np.pi * np.sum(chiang_lobes(grid, beta_m, n_h=n_h), axis=0)


def karis_chiang_error(smoothness: float, beta_m: float, options: dict | None = None,
                       grid: Grid | None = None, n_h: int = 32) -> float:
    """Relative L2 error of Karis' direct light (the numpy reference, for an option set) against
    Chiang's on the grid (``error_grid`` by default)."""
    grid = grid or error_grid()
    k = karis_direct_numpy(grid, smoothness, options or {})
    return weighted_rel_l2(k, chiang_direct(grid, beta_m, n_h), grid.weight)


# ---- Lobe shapes ----------------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class LobeShape:
    peak: float  # sin(theta_L) + sin(theta_V) at the longitudinal maximum
    width: float  # standard deviation of the profile in sin(theta_L)
    energy: float  # int S_p dw_i (mean over channels), w_i over the sphere
    profile: np.ndarray = dataclasses.field(repr=False, default_factory=lambda: np.zeros(0))  # over sin(theta_L)


def _profile_stats(x: np.ndarray, y: np.ndarray) -> tuple[float, float]:
    i = int(np.argmax(y))
    m = float(np.sum(x * y) / np.sum(y))
    return float(x[i]), float(np.sqrt(np.sum((x - m) ** 2 * y) / np.sum(y)))


def lobe_shapes(smoothness: float, beta_m: float, n_sin: int = 800, n_phi: int = 96,
                n_h: int = 32) -> dict[str, tuple[LobeShape, LobeShape, LobeShape]]:
    """Per lobe (Karis, Chiang, fit: tabulated): peak, width and energy, the energy integrated over a
    uniform (sin(theta_L), phi) grid (dw = d sin(theta) d phi)."""
    sv = LOBE_SIN_THETA_V
    V = np.array([sv, np.sqrt(1.0 - sv * sv), 0.0])
    s = -1.0 + (np.arange(n_sin) + 0.5) * 2.0 / n_sin
    ph = -np.pi + (np.arange(n_phi) + 0.5) * 2.0 * np.pi / n_phi
    a, c = (x.ravel() for x in np.meshgrid(s, ph, indexing="ij"))
    ca = np.sqrt(1.0 - a * a)
    L = np.stack([a, ca * np.cos(c), ca * np.sin(c)], axis=-1)
    n = a.size
    grid = Grid(np.broadcast_to(V, (n, 3)).copy(), L, np.broadcast_to([1.0, 0.0, 0.0], (n, 3)).copy(),
                np.broadcast_to([0.0, 1.0, 0.0], (n, 3)).copy(), np.ones(n))
    cell = (2.0 / n_sin) * (2.0 * np.pi / n_phi)
    karis = karis_lobes(grid, smoothness)
    chiang = chiang_lobes(grid, beta_m, n_h=n_h)
    out = {}
    for p, name in enumerate(("R", "TT", "TRT")):
        shapes = []
        tab = ht.tabulated_s(grid.N, grid.T, grid.V, grid.L, BASE_COLOR, smoothness, (name,))
        for S in (karis[name], chiang[p], tab):
            energy = float(np.sum(S.mean(axis=1)) * cell)
            # The longitudinal profile at the lobe's azimuth (the nearest phi column).
            j = int(np.argmin(np.abs(np.angle(np.exp(1j * (ph - LOBE_PHI[name]))))))
            prof = S.mean(axis=1).reshape(n_sin, n_phi)[:, j]
            peak, width = _profile_stats(s + sv, prof)
            shapes.append(LobeShape(peak, width, energy, prof))
        out[name] = (shapes[0], shapes[1], shapes[2])
    return out


# ---- llvmpipe time --------------------------------------------------------------------------------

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


def _kernel_source(cg: CompiledGraph, roots: tuple[str, ...] = (), defines: tuple[str, ...] = (),
                   fixed_ports: dict[str, str] | None = None, position: str = "vec3(0.0)",
                   light_extra: str = "") -> str:
    """The timing kernel for ``cg``. Models with more to time pass hooks (skin's transmittance):
    extra library ``roots``, ``#define``s, ports given a per-pixel GLSL expression instead of a
    uniform (``fixed_ports``), the world position and a statement run after each light."""
    from customlit.emit.glsl import GLSL
    from customlit.targets.library import glsl_uniforms, print_library, target_modules
    from customlit.targets.templates import template_text

    library = print_library(target_modules(cg.library, "glsl"), {"CL_ModelSetup", "CL_DirectLight", *roots}, GLSL())
    glsl = GLSL()
    uniforms = glsl_uniforms(cg.uniforms())
    fixed = fixed_ports or {}
    ports = [port for port in cg.spec.ports if port.name not in fixed]
    uniforms += [f"uniform {glsl.type_name(port.type)} kPort{port.name};" for port in ports]
    assigns = "\n".join([f"    s.{port.name} = kPort{port.name};" for port in ports] +
                        [f"    s.{name} = {expr};" for name, expr in fixed.items()])
    main = _KERNEL_MAIN.format(lights=KERNEL_LIGHTS, assigns=assigns, position=position, light_extra=light_extra)
    return "\n".join(["#version 330 core", *defines, template_text("glsl/urp_defines.glsl"), *uniforms,
                      *library.lines(), main])


def kernel_seconds_per_light(cg: CompiledGraph, repeat: int = 5, *, size: int = KERNEL_SIZE,
                             source: str | None = None, bind=None) -> float:
    """llvmpipe (or GPU) seconds per light evaluation: a ``size``^2 full-screen pass evaluating
    setup + KERNEL_LIGHTS lights per pixel with per-pixel N, V, T and uniform ports (nothing folds);
    the median of ``repeat`` timed draws after a warm-up, divided by pixels * lights. ``source``:
    a kernel from :func:`_kernel_source` with hooks; ``bind(ctx, prog, unit, rng)``: binds what
    those hooks read and returns the GL objects to release. The model's data textures are bound."""
    from customlit.render.context import bind_model_textures, gl_context

    ctx = gl_context()
    vs = "#version 330 core\nin vec2 p;\nvoid main() { gl_Position = vec4(p, 0.0, 1.0); }\n"
    prog = ctx.program(vertex_shader=vs, fragment_shader=source or _kernel_source(cg))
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
    return statistics.median(times) / (size * size * KERNEL_LIGHTS)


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
    import customlit

    ports = {p.name for p in cg.spec.ports}
    s = {k: v for k, v in samples.items() if k in ports or k in ("N", "V", "L", "T", "light_color", "attenuation")}
    customlit.probe(cg, s)
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        customlit.probe(cg, s)
        times.append(time.perf_counter() - t)
    return statistics.median(times) / len(s["N"])


def driver_inverse_trig_error(n: int = 65536) -> dict[str, float]:
    """Worst absolute error (radians) of this GL driver's asin and acos over [-1, 1], raw and after
    the one Newton step ``angles: reference`` applies (``CL_HairAsin`` / ``CL_HairAcos``)."""
    from customlit.render.context import gl_context

    ctx = gl_context()
    fs = """#version 330 core
uniform sampler2D d;
out vec4 o;
void main() {
    float x = texelFetch(d, ivec2(gl_FragCoord.xy), 0).x;
    float a = asin(x);
    float b = acos(x);
    o = vec4(a, a - (sin(a) - x) / max(cos(a), 1.0e-4), b, b + (cos(b) - x) / max(sin(b), 1.0e-4));
}"""
    vs = "#version 330 core\nin vec2 p;\nvoid main() { gl_Position = vec4(p, 0.0, 1.0); }\n"
    width = 1024
    height = n // width
    x = np.linspace(-1.0, 1.0, width * height).astype(np.float32)
    prog = ctx.program(vertex_shader=vs, fragment_shader=fs)
    data = ctx.texture((width, height), 4, np.repeat(x[:, None], 4, axis=1).tobytes(), dtype="f4")
    out = ctx.texture((width, height), 4, dtype="f4")
    fbo = ctx.framebuffer(color_attachments=[out])
    vbo = ctx.buffer(np.array([-1, -1, 3, -1, -1, 3], dtype="f4").tobytes())
    vao = ctx.vertex_array(prog, [(vbo, "2f", "p")])
    try:
        data.use(0)
        data.filter = (ctx.NEAREST, ctx.NEAREST)
        fbo.use()
        ctx.viewport = (0, 0, width, height)
        vao.render()
        got = np.frombuffer(out.read(), dtype=np.float32).reshape(-1, 4).astype(np.float64)
    finally:
        for obj in (vao, vbo, fbo, out, data, prog):
            obj.release()
    x64 = x.astype(np.float64)
    asin, acos = np.arcsin(x64), np.arccos(x64)
    return {"asin": float(np.abs(got[:, 0] - asin).max()), "asin_newton": float(np.abs(got[:, 1] - asin).max()),
            "acos": float(np.abs(got[:, 2] - acos).max()), "acos_newton": float(np.abs(got[:, 3] - acos).max())}


# ---- The benchmark --------------------------------------------------------------------------------


@dataclasses.dataclass
class VariantResult:
    label: str
    options: dict
    errors: dict[float, float]  # smoothness -> relative L2 error of the probe against Chiang
    numpy_errors: dict[float, float]  # the same from the numpy reference (a cross-check of the probe)
    exact_errors: dict[float, float]  # numpy: against the same option set with its fit's exact angles
    spirv: SpirvCounts
    kernel_s: float  # llvmpipe seconds per light
    probe_s: float  # probe seconds per sample

    @property
    def mean_error(self) -> float:
        return float(np.mean(list(self.errors.values())))


@dataclasses.dataclass
class Report:
    renderer: str
    betas: dict[float, float]
    variants: list[VariantResult]
    lit_spirv: SpirvCounts
    lit_kernel_s: float
    lit_probe_s: float
    lobes: dict[float, dict[str, tuple[LobeShape, LobeShape, LobeShape]]]
    residual_energy: dict[float, float]
    trig: dict[str, float]
    table_sizes: list[tuple[int, int, int, dict[float, float]]]  # (phi, sin, PNG bytes, smoothness -> error)
    approaches: list[tuple[str, dict[float, float]]]  # fit: tabulated variants tried, numpy errors
    seconds: float = 0.0


def run(quick: bool = False, log=print) -> Report:
    """Measure everything (about 1.5 minutes on 2 cores; ``quick``: a coarser grid, for smoke tests)."""
    import customlit
    from customlit.render.context import renderer_name

    t0 = time.perf_counter()
    grid = Grid.make(128, 8, 24) if quick else error_grid()
    smooth = SMOOTHNESS[1:3] if quick else SMOOTHNESS
    betas = {s: fit_beta_m(s) for s in smooth}
    log(f"fitted beta_m: {', '.join(f'{s}: {b:.4f}' for s, b in betas.items())}  ({time.perf_counter() - t0:.0f} s)")
    chiang = {s: chiang_direct(grid, b) for s, b in betas.items()}
    log(f"Chiang on {grid.V.shape[0]} directions x {len(smooth)} smoothness ({time.perf_counter() - t0:.0f} s)")
    lit = lit_graph()
    timing = timing_samples(1 << 18 if quick else 1 << 20)
    lit_spirv = spirv_counts(lit)
    lit_kernel = kernel_seconds_per_light(lit)
    lit_probe = probe_seconds_per_sample(lit, timing)
    variants = []
    for label, options in VARIANTS:
        cg = hair_variant(options)
        errors, numpy_errors, exact_errors = {}, {}, {}
        exact = dict(options, angles=EXACT_ANGLES[options.get("fit", "karis")])
        for s in smooth:
            k = customlit.probe(cg, grid.samples(s)).astype(np.float64)
            errors[s] = weighted_rel_l2(k, chiang[s], grid.weight)
            mine = karis_direct_numpy(grid, s, options)
            numpy_errors[s] = weighted_rel_l2(mine, chiang[s], grid.weight)
            exact_errors[s] = weighted_rel_l2(mine, karis_direct_numpy(grid, s, exact), grid.weight)
        variants.append(VariantResult(label, options, errors, numpy_errors, exact_errors, spirv_counts(cg),
                                      kernel_seconds_per_light(cg), probe_seconds_per_sample(cg, timing)))
        v = variants[-1]
        log(f"{label}: error {v.mean_error:.3f}, {v.spirv.total} instr ({v.spirv.trig} trig, {v.spirv.sqrt} sqrt), "
            f"{v.kernel_s * 1e9:.2f} ns/light ({time.perf_counter() - t0:.0f} s)")
    lobes, residual = {}, {}
    for s, b in betas.items():
        lobes[s] = lobe_shapes(s, b, n_sin=400 if quick else 800, n_phi=48 if quick else 96)
    for s, b in betas.items():
        residual[s] = _residual_energy(b)
    sizes = table_size_errors(grid, chiang, TABLE_SIZES[:2] if quick else TABLE_SIZES)
    log(f"table sizes ({time.perf_counter() - t0:.0f} s)")
    approaches = approach_errors(grid, chiang)
    report = Report(renderer_name(), betas, variants, lit_spirv, lit_kernel, lit_probe, lobes, residual,
                    driver_inverse_trig_error(), sizes, approaches)
    report.seconds = time.perf_counter() - t0
    return report


#: Table sizes charted (texels along sin(phi / 2) and |sin(theta_o)|); the shipped one is 64 x 32.
TABLE_SIZES = ((16, 8), (32, 16), (64, 32), (128, 64))


def table_size_errors(grid: Grid, chiang: dict[float, np.ndarray],
                      sizes=TABLE_SIZES) -> list[tuple[int, int, int, dict[float, float]]]:
    """The error ``fit: tabulated`` (numpy reference, fast angles) leaves with each table size, the table
    generated and quantised to 16 bits as ``lighting.hair_table`` ships it."""
    from customlit.lighting import hair_table
    from customlit.lighting.png16 import decode_png16

    out = []
    for n_phi, n_sin in sizes:
        png = hair_table.table_png(n_phi, n_sin)
        texels = decode_png16(png)[0][::-1].astype(np.float64) / 65535.0
        errs = {}
        for s, c in chiang.items():
            g = grid.samples(s)
            k = ht.tabulated_direct(g["N"], g["T"], g["V"], g["L"], 1.0, 1.0, g["BaseColor"], s, texels=texels)
            errs[s] = weighted_rel_l2(k, c, grid.weight)
        out.append((n_phi, n_sin, len(png), errs))
    return out


def _i0_scaled_simple(a: np.ndarray) -> np.ndarray:
    """The first I0 e^-a approximation tried: (1 + 4 a + 4 pi^2 a^2)^(-1/4), exact slope at 0 and the right
    asymptote, 18 % off in between."""
    return (1.0 + 4.0 * a + 4.0 * np.pi**2 * a * a) ** -0.25


def _i0_scaled_second(a: np.ndarray) -> np.ndarray:
    """The second: (1 + 7.799 a + 4 pi^2 a^2)^(-1/4) (1 + 0.6928 a / (1 + 1.8386 a^2)), 4.3 % at worst."""
    return (1.0 + a * (7.79892657 + 4.0 * np.pi**2 * a)) ** -0.25 * (1.0 + 0.69276819 * a / (1.0 + 1.83855823 * a * a))


#: The longitudinal term's Bessel factor, as tried for fit: tabulated (the shipped one is the minimax fit).
APPROACHES = (("I0 e^-a exact (float64 series)", ht.bessel_i0_scaled),
              ("I0 e^-a minimax fit, 1.4 % (shipped)", ht.bessel_i0_scaled_fit),
              ("I0 e^-a two-term fit, 4.3 %", _i0_scaled_second),
              ("I0 e^-a one-term fit, 18 %", _i0_scaled_simple))


def approach_errors(grid: Grid, chiang: dict[float, np.ndarray]) -> list[tuple[str, dict[float, float]]]:
    out = []
    for label, i0 in APPROACHES:
        errs = {}
        for s, c in chiang.items():
            g = grid.samples(s)
            k = ht.tabulated_direct(g["N"], g["T"], g["V"], g["L"], 1.0, 1.0, g["BaseColor"], s, i0=i0)
            errs[s] = weighted_rel_l2(k, c, grid.weight)
        out.append((label, errs))
    return out


def _residual_energy(beta_m: float, n_sin: int = 200, n_phi: int = 16) -> float:
    """Chiang's p >= 3 energy (the multiple-scattering residual Karis has no lobe for) at theta_V = 20
    deg; it is nearly isotropic, so a coarse grid suffices."""
    sv = LOBE_SIN_THETA_V
    s = -1.0 + (np.arange(n_sin) + 0.5) * 2.0 / n_sin
    ph = -np.pi + (np.arange(n_phi) + 0.5) * 2.0 * np.pi / n_phi
    a, c = (x.ravel() for x in np.meshgrid(s, ph, indexing="ij"))
    ca = np.sqrt(1.0 - a * a)
    n = a.size
    grid = Grid(np.broadcast_to([sv, np.sqrt(1 - sv * sv), 0.0], (n, 3)).copy(),
                np.stack([a, ca * np.cos(c), ca * np.sin(c)], axis=-1),
                np.broadcast_to([1.0, 0.0, 0.0], (n, 3)).copy(), np.broadcast_to([0.0, 1.0, 0.0], (n, 3)).copy(),
                np.ones(n))
    res = chiang_lobes(grid, beta_m)[3]
    return float(np.sum(res.mean(axis=1)) * (2.0 / n_sin) * (2.0 * np.pi / n_phi))


# ---- Output ---------------------------------------------------------------------------------------

BEGIN, END = "<!-- hair_accuracy:begin -->", "<!-- hair_accuracy:end -->"


def markdown(r: Report) -> str:
    """The tables docs/hair.md carries between its markers."""
    smooth = list(r.betas)
    out = [f"Measured by `python bench/hair.py` on {r.renderer} in {r.seconds:.0f} s.", ""]
    out.append("Roughness mapping (Karis smoothness -> Chiang beta_m, R-lobe width matched; beta_n = "
               f"{BETA_N}, alpha = {ALPHA_DEG:.3f} deg, colour {tuple(BASE_COLOR.tolist())}):")
    out.append("")
    out.append("| smoothness | " + " | ".join(f"{s}" for s in smooth) + " |")
    out.append("|---|" + "---|" * len(smooth))
    out.append("| beta_m | " + " | ".join(f"{r.betas[s]:.4f}" for s in smooth) + " |")
    out.append("")
    out.append("Error (relative L2 of the direct light against h-averaged Chiang, probe of the shipped shader) "
               "and cost (ratios to `lit` in the same run):")
    out.append("")
    head = "| option set | " + " | ".join(f"err s={s}" for s in smooth) + (
        " | mean err | vs exact angles | SPIR-V instr | x lit | trig | sqrt | llvmpipe ns/light | x lit"
        " | probe x lit |")
    out.append(head)
    out.append("|---" * (head.count("|") - 1) + "|")
    for v in r.variants:
        exact = float(np.mean(list(v.exact_errors.values())))
        out.append(f"| {v.label} | " + " | ".join(f"{v.errors[s]:.3f}" for s in smooth)
                   + f" | {v.mean_error:.3f} | {exact:.2g} | {v.spirv.total} | {v.spirv.total / r.lit_spirv.total:.2f}"
                   + f" | {v.spirv.trig} | {v.spirv.sqrt} | {v.kernel_s * 1e9:.2f}"
                   + f" | {v.kernel_s / r.lit_kernel_s:.2f} | {v.probe_s / r.lit_probe_s:.2f} |")
    out.append("| `lit` (baseline) | " + " | ".join("" for _ in smooth) + f" | | | {r.lit_spirv.total} | 1.00 | "
               f"{r.lit_spirv.trig} | {r.lit_spirv.sqrt} | {r.lit_kernel_s * 1e9:.2f} | 1.00 | 1.00 |")
    out.append("")
    worst = max(abs(v.errors[s] - v.numpy_errors[s]) for v in r.variants for s in smooth)
    out.append(f"The probe's errors and the numpy reference's agree to {worst:.1e}. \"vs exact angles\": the "
               "relative L2 difference (numpy, mean over smoothness) from the same option set with its fit's exact "
               "angles (`reference` for Karis, `fast` for tabulated, whose identities are exact).")
    out.append("")
    default = next(v for v in r.variants if not v.options.get("fit") and v.options.get("angles") == "fast"
                   and v.options.get("diffuse") == "lambert" and len(v.options.get("lobes", ())) == 3)
    for v in r.variants:
        if v.options.get("fit") == "tabulated":
            out.append(f"`{v.label}` against the default: {v.spirv.total / default.spirv.total:.2f}x its SPIR-V "
                       f"instructions, {v.kernel_s / default.kernel_s:.2f}x its llvmpipe time per light (this run).")
    out.append("")
    out.append("`fit: tabulated`: the error each table size leaves (numpy reference, fast angles, 16-bit texels):")
    out.append("")
    out.append("| table (phi x sin) | texture | PNG bytes | " + " | ".join(f"err s={s}" for s in smooth) + " |")
    out.append("|---|---|---|" + "---|" * len(smooth))
    for n_phi, n_sin, size, errs in r.table_sizes:
        out.append(f"| {n_phi} x {n_sin} | {2 * n_phi + 2} x {n_sin} | {size} | "
                   + " | ".join(f"{errs[s]:.4f}" for s in smooth) + " |")
    out.append("")
    out.append("`fit: tabulated`: the longitudinal term's Bessel factor, as tried (numpy reference, shipped table):")
    out.append("")
    out.append("| approach | " + " | ".join(f"err s={s}" for s in smooth) + " |")
    out.append("|---|" + "---|" * len(smooth))
    for label, errs in r.approaches:
        out.append(f"| {label} | " + " | ".join(f"{errs[s]:.4f}" for s in smooth) + " |")
    out.append("")
    out.append("Lobes at theta_V = 20 deg (Karis / Chiang / tabulated): peak = sin(theta_L) + sin(theta_V) along +T "
               "at the longitudinal maximum (R, TRT at phi = 0, TT at phi = pi); width = standard deviation in "
               "sin(theta_L); energy = int S_p dw_i.")
    out.append("")
    out.append("| smoothness | lobe | peak | width | energy |")
    out.append("|---|---|---|---|---|")
    for s in smooth:
        tot_k = tot_c = tot_t = 0.0
        for name, (k, c, t) in r.lobes[s].items():
            tot_k += k.energy
            tot_c += c.energy
            tot_t += t.energy
            out.append(f"| {s} | {name} | {k.peak:+.3f} / {c.peak:+.3f} / {t.peak:+.3f} | {k.width:.4f} / "
                       f"{c.width:.4f} / {t.width:.4f} | {k.energy:.4f} / {c.energy:.4f} / {t.energy:.4f} |")
        out.append(f"| {s} | total | | | {tot_k:.4f} / {tot_c + r.residual_energy[s]:.4f} / {tot_t:.4f} "
                   f"(Chiang p >= 3: {r.residual_energy[s]:.4f}) |")
    out.append("")
    out.append(f"Driver inverse trigonometry ({r.renderer}): asin worst error {r.trig['asin']:.2e} rad, acos "
               f"{r.trig['acos']:.2e} rad; after the Newton step of `angles: reference` "
               f"{r.trig['asin_newton']:.1e} and {r.trig['acos_newton']:.1e}.")
    return "\n".join(out)


def pareto_front(points: list[tuple[float, float]]) -> list[int]:
    """Indices of the points no other point beats on both cost (x) and error (y), by increasing cost."""
    order = sorted(range(len(points)), key=lambda i: (points[i][0], points[i][1]))
    front, best = [], float("inf")
    for i in order:
        if points[i][1] < best:
            front.append(i)
            best = points[i][1]
    return front


_MARKERS = {"fast": "o", "reference": "s", "normal": "^"}


def write_chart(r: Report, path: str) -> None:
    """Error against cost (llvmpipe time and SPIR-V size relative to lit), one numbered point per
    option set (o fast angles, s reference, ^ normal; blue Lambert, red Kajiya-Kay, green tabulated),
    the Pareto front of each axis drawn through its points."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(12, 4.8), sharey=True)
    for ax, key, xlabel in ((axes[0], "kernel", "llvmpipe time per light / lit"),
                            (axes[1], "spirv", "SPIR-V instructions (setup + 1 light) / lit")):
        points = []
        for i, v in enumerate(r.variants):
            x = v.kernel_s / r.lit_kernel_s if key == "kernel" else v.spirv.total / r.lit_spirv.total
            points.append((x, v.mean_error))
            marker = _MARKERS[v.options["angles"]]
            tabulated = v.options.get("fit") == "tabulated"
            color = "C2" if tabulated else ("C0" if v.options["diffuse"] == "lambert" else "C3")
            ax.scatter([x], [v.mean_error], marker=marker, color=color, s=40, zorder=3,
                       label=f"{i + 1}: {v.label}" if key == "kernel" else None)
            ax.annotate(str(i + 1), (x, v.mean_error), fontsize=8, xytext=(4, 4 if i % 2 else -10),
                        textcoords="offset points")
        front = pareto_front(points)
        ax.plot([points[i][0] for i in front], [points[i][1] for i in front], color="0.4", lw=1, ls=":",
                zorder=2, label="Pareto front" if key == "kernel" else None)
        ax.axhline(0.15, color="C2", lw=0.8, alpha=0.5)
        ax.set_xlabel(xlabel)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("relative L2 error vs Chiang\n(mean over smoothness " + ", ".join(map(str, r.betas)) + ")")
    fig.legend(loc="center right", fontsize=8, frameon=False)
    fig.suptitle("hair: error against the h-averaged Chiang model vs cost, per option set (o fast, s reference, "
                 "^ normal angles; blue lambert, red kajiya, green tabulated; line: 0.15)", fontsize=9)
    fig.tight_layout(rect=(0.0, 0.0, 0.78, 1.0))
    save_figure(fig, path, dpi=110)


def write_lobe_chart(r: Report, path: str) -> None:
    """Longitudinal profiles of R, TT and TRT at each lobe's azimuth, Karis against Chiang."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    smooth = list(r.lobes)
    fig, axes = plt.subplots(len(smooth), 3, figsize=(11, 2.3 * len(smooth)), squeeze=False)
    for i, s in enumerate(smooth):
        for j, name in enumerate(("R", "TT", "TRT")):
            k, c, t = r.lobes[s][name]
            x = -1.0 + (np.arange(k.profile.size) + 0.5) * 2.0 / k.profile.size + LOBE_SIN_THETA_V
            ax = axes[i][j]
            ax.plot(x, k.profile, label="Karis", color="C0")
            ax.plot(x, c.profile, label="Chiang (h-avg)", color="C1", ls="--")
            ax.plot(x, t.profile, label="fit: tabulated", color="C2", ls=":")
            ax.set_title(f"{name}, smoothness {s} (beta_m {r.betas[s]:.3f})", fontsize=8)
            ax.tick_params(labelsize=7)
            ax.set_xlim(-0.8, 0.8)
            if i == len(smooth) - 1:
                ax.set_xlabel("sin(theta_L) + sin(theta_V) along +T", fontsize=8)
    axes[0][0].legend(fontsize=7)
    fig.suptitle("hair lobes at theta_V = 20 deg (R, TRT at phi = 0; TT at phi = pi): S_p, no pi", fontsize=9)
    fig.tight_layout()
    save_figure(fig, path, dpi=100)


def update_doc(r: Report, path: str) -> None:
    """Replace the text between the markers of docs/hair.md with the tables (the rest is prose)."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    if BEGIN not in text or END not in text:
        raise RuntimeError(f"{path} has no {BEGIN} ... {END} section")
    head, rest = text.split(BEGIN, 1)
    _, tail = rest.split(END, 1)
    write_file_atomically(path, head + BEGIN + "\n" + markdown(r) + "\n" + END + tail)


def main(argv: list[str] | None = None) -> None:
    import argparse

    ap = argparse.ArgumentParser(description="hair accuracy vs cost (docs/hair.md, docs/hair_accuracy.png)")
    ap.add_argument("--quick", action="store_true", help="coarse grid, two smoothness values, no files written")
    args = ap.parse_args(argv)
    r = run(quick=args.quick)
    print(markdown(r))
    if not args.quick:
        write_chart(r, os.path.join(ROOT, "docs", "hair_accuracy.png"))
        write_lobe_chart(r, os.path.join(ROOT, "docs", "hair_lobes.png"))
        update_doc(r, os.path.join(ROOT, "docs", "hair.md"))
        drift = {s: (b, FITTED_BETA_M.get(s)) for s, b in r.betas.items()
                 if FITTED_BETA_M.get(s) is None or abs(b - FITTED_BETA_M[s]) > 1e-3 * b}
        if drift:
            print(f"note: the fitted beta_m moved from FITTED_BETA_M: {drift}")
