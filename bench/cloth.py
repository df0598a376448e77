"""Benchmark: cloth accuracy against the float64 ground truth and cost against ``lit``, for every
option set.

    python -m bench.cloth [--quick]

* **Direct error**: ``customlit.measure.cloth``'s, against each option set's own target and the other.
  ``diffuse`` has no ground truth of its own (both forms are Filament's), so it changes cost only.
* **Env error**: max and RMS of ``saturate(E)`` as the GPU's indirect term reads it (probe with a white
  reflection probe, no SH) against ``saturate(E_Charlie)`` exact, over a (NoV, roughness) grid.
* **Cost**: SPIR-V instructions after ``spirv-opt -O`` of setup + one light + the indirect term
  (``customlit.measure.model_cost``), and llvmpipe time per light (``customlit.measure.kernel``: direct
  light only, so ``env`` does not change it), both also as ratios to ``lit`` measured in the same run.

Writes docs/cloth_albedo.png and the table in docs/cloth.md. The accuracy-against-cost chart the
page embeds is ``customlit bench``'s (``bench/results/tradeoff_cloth.png``, made by
``python tools/bench_docs.py``), not drawn here.
"""

from __future__ import annotations

import dataclasses
import os

import numpy as np

from bench.harness import doc_path, replace_between, save_figure
from customlit.compile.pipeline import CompiledGraph
from customlit.measure.cloth import (
    ALBEDO_SMOOTHNESS,
    OPTION_SETS,
    albedo_curves,
    albedo_maxima,
    cloth_variant,
    direct_samples,
    env_samples,
    ground_truth_direct,
    interleaved_ns_per_light,
    is_zeltner,
    kernel_key,
    label,
    rel_l2,
    zeltner_direct_truth,
)
from customlit.measure.hair import lit_graph
from customlit.measure.model_cost import spirv_counts
from customlit.reference import cloth as rc
from customlit.render.probe import probe


@dataclasses.dataclass
class Row:
    label: str
    options: dict
    direct_error: float  # against the row's own target (Charlie + EK, or Zeltner's model)
    env_max: float
    env_rms: float
    spirv: int
    spirv_direct: int
    ns_per_light: float
    other_error: float = float("nan")  # direct error against the other target

    @property
    def target(self) -> str:
        return "Zeltner (multiple scattering)" if is_zeltner(self.options) else "Charlie + EK"


@dataclasses.dataclass
class Report:
    rows: list[Row]
    lit_spirv: int
    lit_spirv_direct: int
    lit_ns: float
    albedo_max: dict[str, float]
    albedo_curves: dict | None = None  # sheen -> smoothness -> (theta_v degrees, E)


def run(quick: bool = False, log=print) -> Report:
    ds = direct_samples(12, 8) if quick else direct_samples()
    gt = ground_truth_direct(ds)
    gt_z = zeltner_direct_truth(ds)
    es, nov, p = env_samples(16, 10) if quick else env_samples()
    e_gt = np.clip(rc.albedo_quadrature(nov, p * p, "charlie", 96, 48), 0.0, 1.0)
    e_gt_z = rc.zeltner_layer_albedo(nov, p)
    albedo_max = albedo_maxima(quick)
    lit = lit_graph()
    lit_c, lit_d = spirv_counts(lit, indirect=True).total, spirv_counts(lit).total
    kernels: dict[tuple, CompiledGraph] = {("lit",): lit}
    for opts in OPTION_SETS:  # the direct kernel does not read env
        kernels.setdefault(kernel_key(opts), cloth_variant(opts))
    timed = interleaved_ns_per_light(kernels, rounds=3 if quick else 9)
    lit_ns = timed[("lit",)]
    rows = []
    for opts in OPTION_SETS:
        cg = cloth_variant(opts)
        got = probe(cg, ds).astype(np.float64)
        own, other = (gt_z, gt) if is_zeltner(opts) else (gt, gt_z)
        e = probe(cg, es, indirect=True, sh=np.zeros((9, 3)), env_color=(1.0, 1.0, 1.0))[:, 0]
        env_err = np.abs(e.astype(np.float64) - (e_gt_z if is_zeltner(opts) else e_gt))
        key = kernel_key(opts)
        row = Row(label(opts), opts, rel_l2(got, own), float(env_err.max()), float(np.sqrt(np.mean(env_err**2))),
                  spirv_counts(cg, indirect=True).total, spirv_counts(cg).total, timed[key],
                  rel_l2(got, other))
        log(f"{row.label}: direct {row.direct_error:.2e} ({row.other_error:.2e} vs the other target), env max "
            f"{row.env_max:.4f} rms {row.env_rms:.4f}, SPIR-V {row.spirv} ({row.spirv / lit_c:.2f} x lit), "
            f"{row.ns_per_light:.2f} ns/light ({row.ns_per_light / lit_ns:.2f} x lit)")
        rows.append(row)
    log(f"lit: SPIR-V {lit_c} (direct only {lit_d}), {lit_ns:.2f} ns/light")
    return Report(rows, lit_c, lit_d, lit_ns, albedo_max, albedo_curves(quick))


def markdown(r: Report) -> str:
    lines = ["| option set | target | direct error vs target (rel. L2) | vs the other target | env albedo error "
             "(max / RMS) | SPIR-V instructions, direct + indirect (x lit) | direct only (x lit) "
             "| llvmpipe ns per light (x lit) |", "|---|---|---|---|---|---|---|---|"]
    for row in r.rows:
        lines.append(f"| {row.label} | {row.target} | {row.direct_error:.2e} | {row.other_error:.2e} | "
                     f"{row.env_max:.4f} / {row.env_rms:.4f} | {row.spirv} ({row.spirv / r.lit_spirv:.2f}) | "
                     f"{row.spirv_direct} ({row.spirv_direct / r.lit_spirv_direct:.2f}) | {row.ns_per_light:.2f} "
                     f"({row.ns_per_light / r.lit_ns:.2f}) |")
    lines.append(f"| `lit` | | | | | {r.lit_spirv} (1.00) | {r.lit_spirv_direct} (1.00) | {r.lit_ns:.2f} (1.00) |")
    lines.append("")
    lines.append("Largest directional albedo (white sheen, unclamped, NoV >= 1e-4, every smoothness): "
                 + ", ".join(f"{k} {v:.3f}" for k, v in r.albedo_max.items()) + ".")
    return "\n".join(lines)


def write_albedo_chart(r: Report, path: str) -> None:
    """E(theta_v) of the three sheens at several smoothness values, the region above 1 shaded."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    curves = r.albedo_curves or albedo_curves()
    titles = {"ashikhmin": "Charlie D, Ashikhmin V", "charlie": "Charlie D, Estevez-Kulla G (Charlie-Lambda)",
              "zeltner": "Zeltner et al. (multiple scattering)"}
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.9), sharey=True)
    shades = plt.get_cmap("viridis")(np.linspace(0.0, 0.9, len(ALBEDO_SMOOTHNESS)))
    for ax, key in zip(axes, ("ashikhmin", "charlie", "zeltner"), strict=True):
        ax.axhspan(1.0, 20.0, color="tab:red", alpha=0.12, lw=0)
        ax.axhline(1.0, color="tab:red", lw=0.8)
        for shade, smooth in zip(shades, ALBEDO_SMOOTHNESS, strict=True):
            theta, e = curves[key][smooth]
            ax.plot(theta, np.maximum(e, 1e-4), color=shade, label=f"smoothness {smooth:g}")
        ax.set_title(f"{titles[key]}: max {r.albedo_max[key]:.2f}", fontsize=8)
        ax.set_xlabel("view angle from the normal (degrees)")
        ax.set_yscale("log")
        ax.set_ylim(1e-3, 12.0)
    axes[0].set_ylabel("directional albedo E (white, unclamped)")
    axes[0].text(3, 1.3, "E > 1: more out than in", fontsize=7, color="tab:red")
    axes[2].legend(fontsize=7, loc="lower left")
    fig.tight_layout()
    save_figure(fig, path, dpi=110)


def update_doc(r: Report, path: str) -> None:
    """Replace the table between the BENCH markers of docs/cloth.md."""
    replace_between(path, "<!-- BENCH:BEGIN -->", "<!-- BENCH:END -->", markdown(r))


def main(argv: list[str] | None = None) -> None:
    import argparse

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smaller grids (a smoke run)")
    args = ap.parse_args(argv)
    r = run(args.quick)
    print(markdown(r))
    if not args.quick:
        write_albedo_chart(r, doc_path("cloth_albedo.png"))
        doc = doc_path("cloth.md")
        if os.path.isfile(doc):
            update_doc(r, doc)


if __name__ == "__main__":
    main()
