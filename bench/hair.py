"""Benchmark: hair (Karis) accuracy against the Chiang ground truth and its cost against lit.

    python -m bench.hair [--quick]          (about 65 s on 2 cores; --quick: 15 s, writes nothing)

For each option set of the ``hair`` model in ``VARIANTS`` (angles fast/reference, diffuse
lambert/kajiya, lobe subsets): the error of the shipped shader (through the probe) against the
h-averaged Chiang model, the lobes' peak, width and energy, and the cost as ratios to ``lit``
measured in the same run (SPIR-V instructions after ``spirv-opt -O``, llvmpipe time per light,
the probe's time per sample); the instruments are ``customlit.measure``'s.

Writes ``docs/hair_lobes.png`` (lobe profiles) and the tables between the markers in
``docs/hair.md``. The error-against-cost chart the page embeds is ``customlit bench``'s
(``bench/results/tradeoff_hair.png``, made by ``python tools/bench_docs.py``), not drawn here.
"""

from __future__ import annotations

import dataclasses
import time

import numpy as np

from bench.harness import doc_path, replace_between, save_figure
from customlit.measure.hair import (
    ALPHA_DEG,
    BASE_COLOR,
    BETA_N,
    EXACT_ANGLES,
    FITTED_BETA_M,
    LOBE_SIN_THETA_V,
    SMOOTHNESS,
    TABLE_SIZES,
    VARIANTS,
    Grid,
    LobeShape,
    approach_errors,
    chiang_direct,
    driver_inverse_trig_error,
    error_grid,
    fit_beta_m,
    hair_variant,
    karis_direct_numpy,
    lit_graph,
    lobe_shapes,
    residual_energy,
    table_size_errors,
    weighted_rel_l2,
)
from customlit.measure.kernel import kernel_seconds_per_light, probe_seconds_per_sample, timing_samples
from customlit.measure.model_cost import spirv_counts
from customlit.measure.spirv import SpirvCounts
from customlit.render.context import renderer_name
from customlit.render.probe import probe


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
            k = probe(cg, grid.samples(s)).astype(np.float64)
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
        residual[s] = residual_energy(b)
    sizes = table_size_errors(grid, chiang, TABLE_SIZES[:2] if quick else TABLE_SIZES)
    log(f"table sizes ({time.perf_counter() - t0:.0f} s)")
    approaches = approach_errors(grid, chiang)
    report = Report(renderer_name(), betas, variants, lit_spirv, lit_kernel, lit_probe, lobes, residual,
                    driver_inverse_trig_error(), sizes, approaches)
    report.seconds = time.perf_counter() - t0
    return report


# ---- Output ---------------------------------------------------------------------------------------

BEGIN, END = "<!-- hair_accuracy:begin -->", "<!-- hair_accuracy:end -->"


def markdown(r: Report) -> str:
    """The tables docs/hair.md carries between its markers."""
    smooth = list(r.betas)
    out = [f"Measured by `python -m bench.hair` on {r.renderer} in {r.seconds:.0f} s.", ""]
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
    replace_between(path, BEGIN, END, markdown(r))


def main(argv: list[str] | None = None) -> None:
    import argparse

    ap = argparse.ArgumentParser(description="hair accuracy vs cost (docs/hair.md, docs/hair_lobes.png)")
    ap.add_argument("--quick", action="store_true", help="coarse grid, two smoothness values, no files written")
    args = ap.parse_args(argv)
    r = run(quick=args.quick)
    print(markdown(r))
    if not args.quick:
        write_lobe_chart(r, doc_path("hair_lobes.png"))
        update_doc(r, doc_path("hair.md"))
        drift = {s: (b, FITTED_BETA_M.get(s)) for s, b in r.betas.items()
                 if FITTED_BETA_M.get(s) is None or abs(b - FITTED_BETA_M[s]) > 1e-3 * b}
        if drift:
            print(f"note: the fitted beta_m moved from FITTED_BETA_M: {drift}")


if __name__ == "__main__":
    main()
