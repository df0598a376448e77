"""Benchmark: the skin LUT's error against size, the skin model's cost against lit (deep
scattering on and off) and deep-scattering flicker against shadow-map resolution and depth bits.

    python -m bench.skin [--quick]
    python -m bench.skin --filters   # deep scattering's thickness filters only
    python -m bench.skin --shapes    # thickness against the analytic shapes only

Writes ``docs/skin_lut_error.png`` and the tables between the markers in ``docs/skin.md``
(``--filters``: ``docs/skin_filter_flicker.png`` and the FILTERS table; ``--shapes``: SHAPES),
measured with ``customlit.measure.skin`` and bench/skin_flicker.py.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from bench.harness import doc_path, replace_between, save_figure
from bench.skin_flicker import (
    FLICKER_SIZE,
    FRAMES,
    FilterCost,
    FilterRow,
    FlickerRow,
    filter_table,
    flicker,
    flicker_table,
)
from customlit.measure import kernel as lit_kernel
from customlit.measure import model_cost
from customlit.measure.hair import lit_graph
from customlit.measure.skin import (
    FILTERS,
    SHAPE_EXTENT,
    SHAPE_TEXELS,
    SIZES,
    SLAB_TILT,
    SLAB_WIDTH,
    SPHERE_RADIUS,
    LutRow,
    fit_error,
    generation_seconds,
    kernel_seconds_per_light,
    lut_errors,
    pick_default,
    shape_error_bound,
    shape_thickness,
    skin_variant,
    slab_case,
    sphere_case,
    spirv_counts,
    truth_grid,
)
from customlit.measure.spirv import SpirvCounts
from customlit.render.context import renderer_name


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
    spirv = {"lit": model_cost.spirv_counts(lit), "skin": spirv_counts(lut_cg, False),
             "skin+ds": spirv_counts(lut_cg, True),
             "fit": spirv_counts(fit_cg, False), "fit+ds": spirv_counts(fit_cg, True)}
    kernel = {"lit": lit_kernel.kernel_seconds_per_light(lit), "skin": kernel_seconds_per_light(lut_cg, False),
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
    for name, table in markdown(r).items():
        write_marker(md_path, name, table)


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
    replace_between(md_path, f"<!-- {name} -->", f"<!-- /{name} -->", table)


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
        write_marker(doc_path("skin.md"), "SHAPES", shape_markdown())
        print("wrote the SHAPES table in docs/skin.md")
        return
    if args.filters:

        rows, costs = filter_table(log=print)
        filter_chart(rows, costs, doc_path("skin_filter_flicker.png"))
        write_marker(doc_path("skin.md"), "FILTERS", filter_markdown(rows, costs, renderer_name()))
        print("wrote docs/skin_filter_flicker.png and the FILTERS table in docs/skin.md")
        return
    r = run(args.quick)
    chart(r, doc_path("skin_lut_error.png"))
    write_docs(r, doc_path("skin.md"))
    print("wrote docs/skin_lut_error.png and the tables in docs/skin.md")


if __name__ == "__main__":
    main()
