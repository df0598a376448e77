"""Cloth accuracy against the float64 ground truth and cost against ``lit``, for every option set.

    python bench/cloth.py [--quick]

Ground truth (issue 8): the Charlie distribution with the Estevez-Kulla visibility, evaluated in float64
(``reference.cloth``), and its exact directional albedo (quadrature) for the environment term.

* **Direct error**: relative L2 of the sheen lobe the GPU computes (``customlit.probe`` with BaseColor 0,
  SheenColor 1, so only the specular lobe is left) against ``pi D_Charlie G_EK / (4 NoV)`` over a
  (theta_V, theta_L, phi, smoothness) grid. ``diffuse`` has no ground truth of its own (both forms are
  Filament's), so it changes cost only.
* **Env error**: max and RMS of ``saturate(E)`` as the GPU's indirect term reads it (probe with a white
  reflection probe, no SH) against ``saturate(E_Charlie)`` exact, over a (NoV, roughness) grid.
* **Cost**: SPIR-V instructions after ``spirv-opt -O`` of setup + one light + the indirect term
  (``hair_accuracy.spirv_counts``, HLSL through glslang against the URP stub), and llvmpipe time per
  light (``hair_accuracy.kernel_seconds_per_light``: direct light only, so ``env`` does not change it),
  both also as ratios to ``lit`` measured in the same run.
"""

from __future__ import annotations

import dataclasses
import itertools
import os
import re

import numpy as np

from customlit.bench import hair_accuracy as ha
from customlit.bench.images import save_figure
from customlit.reference import cloth as rc
from customlit.targets.compile import CompiledGraph

ROOT = ha.ROOT
SMOOTHNESS = (0.2, 0.5, 0.8, 0.95)
OPTION_SETS = [dict(visibility=v, diffuse=d, env=e)
               for v, d, e in itertools.product(rc.VISIBILITIES, rc.DIFFUSES, ("table", "fit"))]

_GRAPH = """\
customlit: 1
shader: CustomLit/ClothBench
lighting: {{model: cloth, options: {{{options}}}}}
"""


def cloth_variant(options: dict) -> CompiledGraph:
    from customlit.graph.loader import load_graph_text
    from customlit.targets.compile import compile_graph

    text = ", ".join(f"{k}: {v}" for k, v in options.items())
    return compile_graph(load_graph_text(_GRAPH.format(options=text), "<cloth-bench>"), "urp17")


def label(options: dict) -> str:
    return ", ".join(options[k] for k in ("visibility", "diffuse", "env"))


def direct_samples(n_theta: int = 24, n_phi: int = 16) -> dict[str, np.ndarray]:
    tv = np.radians(np.linspace(2.0, 88.0, n_theta))
    tl = np.radians(np.linspace(2.0, 88.0, n_theta))
    ph = np.linspace(0.0, np.pi, n_phi)
    TV, TL, PH, S = np.meshgrid(tv, tl, ph, np.array(SMOOTHNESS), indexing="ij")
    TV, TL, PH, S = (a.ravel() for a in (TV, TL, PH, S))
    n = TV.size
    V = np.stack([np.sin(TV), np.zeros(n), np.cos(TV)], axis=-1)
    L = np.stack([np.sin(TL) * np.cos(PH), np.sin(TL) * np.sin(PH), np.cos(TL)], axis=-1)
    return {k: np.ascontiguousarray(v, dtype=np.float32) for k, v in {
        "N": np.tile([0.0, 0.0, 1.0], (n, 1)), "V": V, "L": L, "light_color": np.ones((n, 3)),
        "BaseColor": np.zeros((n, 3)), "SheenColor": np.ones((n, 3)), "Smoothness": S}.items()}


def ground_truth_direct(s: dict) -> np.ndarray:
    """pi D_Charlie G_EK / (4 NoV) NoL-cancelled, float64 (URP units, white sheen)."""
    return rc.cloth_direct(s["N"], s["V"], s["L"], s["light_color"], 1.0, s["BaseColor"], s["Smoothness"],
                           s["SheenColor"], visibility="charlie", diffuse="lambert")


def env_samples(n_nov: int = 40, n_p: int = 24) -> tuple[dict[str, np.ndarray], np.ndarray, np.ndarray]:
    nov = np.linspace(0.0, 1.0, n_nov) ** 2
    nov = np.maximum(nov, 2e-4)
    p = rc.MIN_PERCEPTUAL_ROUGHNESS * (1.0 / rc.MIN_PERCEPTUAL_ROUGHNESS) ** np.linspace(0.0, 1.0, n_p)
    NV, P = np.meshgrid(nov, p, indexing="ij")
    NV, P = NV.ravel(), P.ravel()
    n = NV.size
    V = np.stack([np.sqrt(1.0 - NV * NV), np.zeros(n), NV], axis=-1)
    s = {k: np.ascontiguousarray(v, dtype=np.float32) for k, v in {
        "N": np.tile([0.0, 0.0, 1.0], (n, 1)), "V": V, "BaseColor": np.zeros((n, 3)),
        "SheenColor": np.ones((n, 3)), "Smoothness": 1.0 - P, "Occlusion": np.ones(n)}.items()}
    return s, NV, P


@dataclasses.dataclass
class Row:
    label: str
    options: dict
    direct_error: float
    env_max: float
    env_rms: float
    spirv: int
    spirv_direct: int
    ns_per_light: float


@dataclasses.dataclass
class Report:
    rows: list[Row]
    lit_spirv: int
    lit_spirv_direct: int
    lit_ns: float
    albedo_max: dict[str, float]


def run(quick: bool = False, log=print) -> Report:
    import customlit

    ds = direct_samples(12, 8) if quick else direct_samples()
    gt = ground_truth_direct(ds)
    es, nov, p = env_samples(16, 10) if quick else env_samples()
    e_gt = np.clip(rc.albedo_quadrature(nov, p * p, "charlie", 96, 48), 0.0, 1.0)
    albedo_max = {v: float(rc.albedo_quadrature(nov, p * p, v, 96, 48).max()) for v in rc.VISIBILITIES}
    lit = ha.lit_graph()
    lit_ns = ha.kernel_seconds_per_light(lit, repeat=3) * 1e9
    lit_c, lit_d = ha.spirv_counts(lit, indirect=True).total, ha.spirv_counts(lit).total
    rows = []
    timed: dict[tuple, float] = {}
    for opts in OPTION_SETS:
        cg = cloth_variant(opts)
        got = customlit.probe(cg, ds).astype(np.float64)
        direct = float(np.linalg.norm(got - gt) / np.linalg.norm(gt))
        e = customlit.probe(cg, es, indirect=True, sh=np.zeros((9, 3)), env_color=(1.0, 1.0, 1.0))[:, 0]
        env_err = np.abs(e.astype(np.float64) - e_gt)
        key = (opts["visibility"], opts["diffuse"])
        if key not in timed:  # the direct kernel does not read env
            timed[key] = ha.kernel_seconds_per_light(cg, repeat=3) * 1e9
        row = Row(label(opts), opts, direct, float(env_err.max()), float(np.sqrt(np.mean(env_err**2))),
                  ha.spirv_counts(cg, indirect=True).total, ha.spirv_counts(cg).total, timed[key])
        log(f"{row.label}: direct {row.direct_error:.2e}, env max {row.env_max:.4f} rms {row.env_rms:.4f}, "
            f"SPIR-V {row.spirv} ({row.spirv / lit_c:.2f} x lit), {row.ns_per_light:.2f} ns/light "
            f"({row.ns_per_light / lit_ns:.2f} x lit)")
        rows.append(row)
    log(f"lit: SPIR-V {lit_c} (direct only {lit_d}), {lit_ns:.2f} ns/light")
    return Report(rows, lit_c, lit_d, lit_ns, albedo_max)


def markdown(r: Report) -> str:
    lines = ["| option set (visibility, diffuse, env) | direct error vs Charlie + EK (rel. L2) | env albedo error "
             "(max / RMS) | SPIR-V instructions, direct + indirect (x lit) | direct only (x lit) "
             "| llvmpipe ns per light (x lit) |", "|---|---|---|---|---|---|"]
    for row in r.rows:
        lines.append(f"| {row.label} | {row.direct_error:.2e} | {row.env_max:.4f} / {row.env_rms:.4f} | "
                     f"{row.spirv} ({row.spirv / r.lit_spirv:.2f}) | {row.spirv_direct} "
                     f"({row.spirv_direct / r.lit_spirv_direct:.2f}) | {row.ns_per_light:.2f} "
                     f"({row.ns_per_light / r.lit_ns:.2f}) |")
    lines.append(f"| `lit` | | | {r.lit_spirv} (1.00) | {r.lit_spirv_direct} (1.00) | {r.lit_ns:.2f} (1.00) |")
    return "\n".join(lines)


def write_chart(r: Report, path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    for row in r.rows:
        marker = "o" if row.options["visibility"] == "charlie" else "s"
        color = "tab:blue" if row.options["env"] == "table" else "tab:orange"
        fill = color if row.options["diffuse"] == "wrapped" else "none"
        a.scatter(row.ns_per_light / r.lit_ns, max(row.direct_error, 1e-8), marker=marker, edgecolors=color,
                  facecolors=fill, s=60)
        b.scatter(row.spirv / r.lit_spirv, max(row.env_max, 1e-5), marker=marker, edgecolors=color, facecolors=fill,
                  s=60)
        b.annotate(row.label, (row.spirv / r.lit_spirv, max(row.env_max, 1e-5)), fontsize=6, xytext=(4, 2),
                   textcoords="offset points")
    a.set_yscale("log")
    a.set_xlabel("llvmpipe time per light (x lit)")
    a.set_ylabel("direct sheen error vs Charlie + Estevez-Kulla (rel. L2)")
    a.set_title("direct (square: ashikhmin, circle: charlie; hollow: lambert)", fontsize=8)
    b.set_yscale("log")
    b.set_xlabel("SPIR-V instructions, setup + light + indirect (x lit)")
    b.set_ylabel("max |E - E_Charlie| of the env albedo")
    b.set_title("indirect (blue: table, orange: fit)", fontsize=8)
    fig.tight_layout()
    save_figure(fig, path, dpi=110)


def update_doc(r: Report, path: str) -> None:
    """Replace the table between the BENCH markers of docs/cloth.md."""
    with open(path, encoding="utf-8") as f:
        text = f.read()
    table = "<!-- BENCH:BEGIN -->\n" + markdown(r) + "\n<!-- BENCH:END -->"
    text = re.sub(r"<!-- BENCH:BEGIN -->.*?<!-- BENCH:END -->", lambda _m: table, text, flags=re.S)
    with open(path, "w", encoding="utf-8") as f:
        f.write(text)


def main(argv: list[str] | None = None) -> None:
    import argparse

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smaller grids (a smoke run)")
    args = ap.parse_args(argv)
    r = run(args.quick)
    print(markdown(r))
    print("max E on the env grid:", ", ".join(f"{k} {v:.3f}" for k, v in r.albedo_max.items()))
    if not args.quick:
        write_chart(r, os.path.join(ROOT, "docs", "cloth_accuracy.png"))
        doc = os.path.join(ROOT, "docs", "cloth.md")
        if os.path.isfile(doc):
            update_doc(r, doc)
