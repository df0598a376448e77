"""Hair accuracy instruments: Karis (the ``hair`` model) against the h-averaged Chiang ground truth.

* **error** of the shipped shader (evaluated with the probe) against ``reference.hair_chiang``
  (pbrt-v3's ``HairBSDF``, averaged over the fibre offset h) on a dense grid of directions uniform
  in solid angle (``error_grid``) at several smoothness values: the relative L2 error of the direct
  light in URP units, ``|K - C| / |C|`` (:func:`karis_chiang_error`, :func:`probe_error`);
* per lobe (R, TT, TRT, from the numpy references): the longitudinal **peak position** and
  **width** (standard deviation in sin(theta_L)) and the **energy** ``int S_p dw_i``, Karis against
  Chiang (``lobe_shapes``).

Roughness is mapped between the models by a numerical fit (``fit_beta_m``): for each Karis
smoothness, the Chiang beta_m whose R lobe has the same longitudinal width (beta_n fixed at
``BETA_N``, the cuticle tilt at Karis' 0.035 rad). ``fit_beta_m`` says why not the L2 optimum.
The project's chart and tables (docs/hair.md) are drawn by the repository's bench/hair.py.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from customlit.compile.pipeline import CompiledGraph
from customlit.measure.accuracy import Accuracy
from customlit.measure.variants import model_graph
from customlit.models.hair import table as hair_table
from customlit.models.png16 import decode_png16
from customlit.reference import hair_chiang as hc
from customlit.reference import hair_karis as hk
from customlit.reference import hair_tabulated as ht
from customlit.render.context import gl_context
from customlit.render.probe import probe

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

def hair_variant(options: dict) -> CompiledGraph:
    """A minimal graph lit by ``hair`` with the given options, compiled for URP 17 (the probe's
    profile). Ports come from the probe's samples."""
    return model_graph("hair", options, "inputs:\n  BaseColor: [0.5, 0.5, 0.5]\n")


def lit_graph() -> CompiledGraph:
    """``lit`` at its defaults: what every cost is a ratio to."""
    return model_graph("lit")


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
                                   tuple(options.get("lobes", hk.LOBES)), angles=options.get("angles", "fast"),
                                   texels=hair_table.shipped_texels())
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
    texels = hair_table.shipped_texels()
    out = {}
    for p, name in enumerate(("R", "TT", "TRT")):
        shapes = []
        tab = ht.tabulated_s(grid.N, grid.T, grid.V, grid.L, BASE_COLOR, smoothness, (name,), texels=texels)
        for S in (karis[name], chiang[p], tab):
            energy = float(np.sum(S.mean(axis=1)) * cell)
            # The longitudinal profile at the lobe's azimuth (the nearest phi column).
            j = int(np.argmin(np.abs(np.angle(np.exp(1j * (ph - LOBE_PHI[name]))))))
            prof = S.mean(axis=1).reshape(n_sin, n_phi)[:, j]
            peak, width = _profile_stats(s + sv, prof)
            shapes.append(LobeShape(peak, width, energy, prof))
        out[name] = (shapes[0], shapes[1], shapes[2])
    return out


def driver_inverse_trig_error(n: int = 65536) -> dict[str, float]:
    """Worst absolute error (radians) of this GL driver's asin and acos over [-1, 1], raw and after
    the one Newton step ``angles: reference`` applies (``CL_HairAsin`` / ``CL_HairAcos``)."""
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


#: Table sizes charted (texels along sin(phi / 2) and |sin(theta_o)|); the shipped one is 64 x 32.
TABLE_SIZES = ((16, 8), (32, 16), (64, 32), (128, 64))


def table_size_errors(grid: Grid, chiang: dict[float, np.ndarray],
                      sizes=TABLE_SIZES) -> list[tuple[int, int, int, dict[float, float]]]:
    """The error ``fit: tabulated`` (numpy reference, fast angles) leaves with each table size, the table
    generated and quantised to 16 bits as ``models.hair.table`` ships it."""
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
    texels = hair_table.shipped_texels()
    out = []
    for label, i0 in APPROACHES:
        errs = {}
        for s, c in chiang.items():
            g = grid.samples(s)
            k = ht.tabulated_direct(g["N"], g["T"], g["V"], g["L"], 1.0, 1.0, g["BaseColor"], s, i0=i0,
                                   texels=texels)
            errs[s] = weighted_rel_l2(k, c, grid.weight)
        out.append((label, errs))
    return out


def residual_energy(beta_m: float, n_sin: int = 200, n_phi: int = 16) -> float:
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



def accuracy(options: dict, quick: bool = False) -> Accuracy:
    """The shader's direct light (probe) against the h-averaged Chiang model, relative L2 on the
    solid-angle grid, the mean over smoothness values (beta_m from FITTED_BETA_M)."""
    grid = Grid.make(64, 8, 16) if quick else Grid.make(128, 8, 24)
    smooth = (0.5,) if quick else SMOOTHNESS
    cg = hair_variant(options)
    precision = options.get("precision", "float")
    errors = []
    for s in smooth:
        got = probe(cg, grid.samples(s), precision=precision).astype(np.float64)
        errors.append(weighted_rel_l2(got, _chiang(grid, s, 8 if quick else 16), grid.weight))
    return Accuracy(float(np.mean(errors)), "relative L2 error", "Chiang, h-averaged (reference.hair_chiang)")


_CHIANG: dict[tuple, np.ndarray] = {}


def _chiang(grid: Grid, smoothness: float, n_h: int) -> np.ndarray:
    """Chiang on the grid, once per grid and smoothness in a process (the option sets share it)."""
    key = (grid.V.shape, smoothness, n_h)
    if key not in _CHIANG:
        _CHIANG[key] = chiang_direct(grid, FITTED_BETA_M[smoothness], n_h=n_h)
    return _CHIANG[key]
