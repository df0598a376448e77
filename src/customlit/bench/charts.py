"""The bench's PNG charts (matplotlib, the ``[bench]`` extra, imported only here and only when
drawing): speed against accuracy per model with its Pareto front and default (all models in one
chart, and one chart per model, ``tradeoff_<model>.png``, which the model's page embeds), the cost
split, codegen against MaterialX, and scale with the fitted slopes. Small figures: the README and
docs embed them, and ``tools/bench_docs.py`` is the one way the project's copies are made."""

from __future__ import annotations

import os
import textwrap

from customlit.measure.figures import save_figure

DPI = 80


def _pyplot():
    import matplotlib  # lazy: the [bench] extra; the report and results.json are written without it

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def available() -> bool:
    try:
        import matplotlib  # noqa: F401  (lazy probe of the [bench] extra)
    except ImportError:
        return False
    return True


def _accuracy_points(doc: dict, axis: str) -> list[dict]:
    return [p for p in doc["tradeoff"]["points"] if p["accuracy"] is not None
            and (axis == "spirv" or p["time_ratio"] is not None)]


def _tradeoff_panel(ax, doc: dict, model: str, axis: str, whole_note: bool = False) -> None:
    """One model's error against one cost axis: its option sets, the Pareto front dotted, the
    default ringed, and (time axis) why the default is off the front when it is."""
    mine = [p for p in _accuracy_points(doc, axis) if p["model"] == model]
    xs = [p["time_ratio"] if axis == "time" else p["spirv"]["total"] for p in mine]
    ys = [p["accuracy"]["value"] for p in mine]
    for p, x, y in zip(mine, xs, ys, strict=True):
        if axis == "time" and p["time_spread"]:
            ax.plot(p["time_spread"], [y, y], color="0.6", lw=1)
        ax.scatter([x], [y], s=40 if p["default"] else 18, zorder=3,
                   facecolors="none" if p["default"] else "C0", edgecolors="C3" if p["default"] else "C0")
        ax.annotate(p["label"], (x, y), fontsize=5, xytext=(3, 2), textcoords="offset points")
    front = sorted((x, y) for p, x, y in zip(mine, xs, ys, strict=True) if p[f"pareto_{axis}"])
    if front:
        ax.plot([f[0] for f in front], [f[1] for f in front], ls=":", color="0.3", lw=1)
    note = doc["tradeoff"]["default_notes"].get(model) if axis == "time" else None
    if note:
        note = textwrap.fill(note, 58) if whole_note else note[:60] + "…"
    ax.set_title(model + ("\n" + note if note else ""), fontsize=7)
    ax.set_xlabel("time per light / lit" if axis == "time" else "SPIR-V instructions (spirv-opt -O)", fontsize=7)
    ax.set_ylabel(mine[0]["accuracy"]["metric"], fontsize=6)
    if min(ys) > 0:
        ax.set_yscale("log")
    ax.tick_params(labelsize=6)
    ax.grid(alpha=0.3)


def tradeoff_chart(doc: dict, path: str, axis: str) -> None:
    """Error against cost, one panel per model with an accuracy evaluator; ``axis`` "time" (per
    light / lit, the repeats' spread as a bar) or "spirv" (instructions). The Pareto front is the
    dotted line, the default a ringed point; a default off the front says why in the panel."""
    plt = _pyplot()
    models = chart_models(doc, axis)
    fig, axes = plt.subplots(1, max(len(models), 1), figsize=(3.2 * max(len(models), 1), 3.0), squeeze=False)
    for ax, model in zip(axes[0], models, strict=False):
        _tradeoff_panel(ax, doc, model, axis)
    fig.suptitle("error against cost per option set (ringed: default; dotted: Pareto front)", fontsize=8)
    fig.tight_layout()
    save_figure(fig, path, dpi=DPI)


def chart_models(doc: dict, axis: str = "spirv") -> list[str]:
    """The models with option sets measured against a ground truth (each gets its own chart)."""
    return sorted({p["model"] for p in _accuracy_points(doc, axis)})


def model_chart(doc: dict, model: str, path: str) -> None:
    """One model's page chart (docs/<model>.md embeds it): error against time per light and
    against SPIR-V instructions side by side, each with its Pareto front and the default."""
    plt = _pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(7.2, 3.6), squeeze=False)
    timed = model in chart_models(doc, "time")
    _tradeoff_panel(axes[0][0], doc, model, "time" if timed else "spirv", whole_note=True)
    _tradeoff_panel(axes[0][1], doc, model, "spirv")
    fig.suptitle(f"{model}: error against cost per option set (ringed: default; dotted: Pareto front)", fontsize=8)
    fig.tight_layout()
    save_figure(fig, path, dpi=DPI)


def cost_split_chart(doc: dict, path: str) -> None:
    """Stacked SPIR-V instructions per option set: ALU, transcendental, texture."""
    plt = _pyplot()
    points = doc["tradeoff"]["points"]
    labels = [f"{p['model']}: {p['label']}" for p in points]
    fig, ax = plt.subplots(figsize=(6.4, 0.16 * len(points) + 1.0))
    left = [0] * len(points)
    for key, color in (("alu", "C0"), ("transcendental", "C1"), ("texture", "C2")):
        vals = [p["spirv"][key] for p in points]
        ax.barh(range(len(points)), vals, left=left, color=color, label=key)
        left = [a + b for a, b in zip(left, vals, strict=True)]
    ax.set_yticks(range(len(points)), labels, fontsize=5)
    ax.invert_yaxis()
    ax.tick_params(labelsize=6)
    ax.legend(fontsize=6)
    ax.set_xlabel("SPIR-V instructions of the probe's direct-light program", fontsize=7)
    fig.tight_layout()
    save_figure(fig, path, dpi=DPI)


def scale_chart(doc: dict, path: str) -> None:
    plt = _pyplot()
    g, v = doc["scale"]["graph_size"], doc["scale"]["variant_count"]
    fig, axes = plt.subplots(1, 2, figsize=(6.4, 2.6))
    axes[0].loglog(g["nodes"], g["codegen_s"], "o-", label=f"codegen (slope {_s(g['codegen_slope'])})")
    checked = [(n, c) for n, c in zip(g["nodes"], g["check_s"], strict=True) if c is not None]
    axes[0].loglog([n for n, _ in checked], [c for _, c in checked], "s-",
                   label=f"check (slope {_s(g['check_slope'])})")
    axes[0].set_xlabel("graph nodes", fontsize=7)
    axes[0].set_ylabel("seconds", fontsize=7)
    axes[1].loglog(v["variants"], v["check_s"], "s-", label=f"check (slope {_s(v['check_slope'])})")
    axes[1].set_xlabel("variants", fontsize=7)
    for ax in axes:
        ax.legend(fontsize=6)
        ax.tick_params(labelsize=6)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, path, dpi=DPI)


def codegen_chart(doc: dict, path: str) -> None:
    plt = _pyplot()
    c = doc["codegen"]
    names = list(c["models"]) + (["MaterialX"] if c["materialx"] else [])
    vals = [s["min_s"] * 1000 for s in c["models"].values()] + ([c["materialx"]["min_s"] * 1000]
                                                                 if c["materialx"] else [])
    fig, ax = plt.subplots(figsize=(4.8, 2.4))
    ax.bar(names, vals, color=["C0"] * len(c["models"]) + ["C1"] * bool(c["materialx"]))
    ax.set_ylabel("warm codegen, CPU ms (min)", fontsize=7)
    ax.tick_params(labelsize=6)
    fig.tight_layout()
    save_figure(fig, path, dpi=DPI)


def _s(x: float | None) -> str:
    return "—" if x is None else f"{x:.2f}"


def write_charts(doc: dict, out: str) -> list[str]:
    """Draw every chart into ``out``; the file names written."""
    made = []
    for name, draw in (("tradeoff_time.png", lambda p: tradeoff_chart(doc, p, "time")),
                       ("tradeoff_spirv.png", lambda p: tradeoff_chart(doc, p, "spirv")),
                       ("cost_split.png", lambda p: cost_split_chart(doc, p)),
                       ("codegen.png", lambda p: codegen_chart(doc, p)),
                       ("scale.png", lambda p: scale_chart(doc, p)),
                       *((f"tradeoff_{m}.png", lambda p, m=m: model_chart(doc, m, p)) for m in chart_models(doc))):
        draw(os.path.join(out, name))
        made.append(name)
    return made
