"""Benchmark: what half precision costs in accuracy and buys in speed, per model and option set.

    python -m bench.half [--quick]

Accuracy: each model's probe in emulated half (``precision="half"``: every value the HLSL declares
half rounded to binary16 after each operation) against its float probe, on the random (10^5) and
adversarial sample sets of the model's tests, under a light of 1 and of 8: NaN/Inf count, collapses
(half exactly 0 where float is above 1e-3), and the relative error |half - float| / max(|float|, 1e-3)
(largest channel) at p50 / p99 / p99.9 / max. "as shipped" is the model as it ships (URP's half
inputs and return value, the model's own declarations); "precision: half" declares the model's
internals half too.

Speed: the lighting include compiled as Unity gets it (glslang's HLSL front end, the URP stub,
``spirv-opt -O``; customlit.measure.model_cost.spirv_counts), with URP's half spelled min16float as
a mobile compile treats it, so glslang marks every half value RelaxedPrecision: the instruction count
and the share of them that are RelaxedPrecision (what a mobile GPU may run at fp16 rate).

Prints the tables docs/*.md and the README quote.
"""

from __future__ import annotations

import importlib
import os
import re
import subprocess
import sys
import tempfile

import numpy as np

from customlit.measure import model_cost
from customlit.measure.skin import spirv_counts as skin_cost

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "tests"))

#: (model, test module holding its sample sets, option sets charted).
MODELS = (
    ("lit", "test_probe_lit", ({},)),
    ("hair", "test_hair", ({}, {"angles": "reference"}, {"diffuse": "kajiya"})),
    ("cloth", "test_cloth", ({}, {"visibility": "charlie"}, {"sheen": "zeltner"})),
    ("skin", "test_skin", ({}, {"lut": "fit"})),
    ("toon", "test_custom_lighting", ({},)),
)


def graph(model: str, precision: str, options: dict):
    """The sample graph of ``model`` with these options (a custom model has none to set)."""
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph_text

    path = os.path.join(ROOT, "graphs", f"{model}.yaml")
    with open(path, encoding="utf-8") as f:
        text = f.read()
    opts = {**options, "precision": precision} if model != "toon" else {}
    if opts:
        block = ", ".join(f"{k}: {v}" for k, v in opts.items())
        text = text.replace(f"lighting: {{model: {model}}}", f"lighting: {{model: {model}, options: {{{block}}}}}")
    return compile_graph(load_graph_text(text, path), "urp17")


def error_row(f: np.ndarray, h: np.ndarray) -> dict:
    bad = ~np.isfinite(h).all(axis=1)
    ok = ~bad
    rel = np.abs(h - f)[ok].max(axis=1) / np.maximum(np.abs(f[ok]).max(axis=1), 1e-3)
    collapsed = int(((np.abs(h).max(axis=1) == 0) & (np.abs(f).max(axis=1) > 1e-3)).sum())
    p = np.percentile(rel, [50, 99, 99.9, 100]) if rel.size else [np.nan] * 4
    return {"nonfinite": int(bad.sum()), "collapsed": collapsed, "p50": p[0], "p99": p[1], "p999": p[2], "max": p[3]}


def accuracy(quick: bool) -> list[tuple]:
    import customlit

    rows = []
    for model, module, option_sets in MODELS:
        tests = importlib.import_module(module)
        for options in option_sets[:1] if quick else option_sets:
            ref = graph(model, "float", options)
            variants = [("as shipped", ref)]
            if model != "toon":
                variants.append(("precision: half", graph(model, "half", options)))
            for kind in ("random", "adversarial"):
                base = tests.random_samples(10_000 if quick else 100_000) if kind == "random" \
                    else tests.adversarial_samples()
                for light in (1.0, 8.0):
                    s = {k: np.asarray(v) for k, v in base.items()}
                    s["light_color"] = s["light_color"] * light
                    f = customlit.probe(ref, s)
                    for label, g in variants:
                        h = customlit.probe(g, s, precision="half")
                        rows.append((model, options, label, kind, light, error_row(f, h)))
    return rows


#: Each sample graph's scene (scenes/<name>.yaml where the graph has one).
SCENES = {"lit": "sphere", "hair": "hair", "cloth": "cloth", "skin": "skin", "toon": "sphere"}


def scene_errors(size: int = 128) -> list[tuple]:
    """Per graph: the preview of its scene in half (as shipped and with ``precision: half``)
    against float: NaN/Inf pixels and the relative error over pixels brighter than 1e-3."""
    from customlit.render.material import material_settings
    from customlit.render.preview import Renderer, _render_material
    from customlit.render.scene_yaml import load_scene

    rows = []
    for model, scene_name in SCENES.items():
        scene = load_scene(os.path.join(ROOT, "scenes", f"{scene_name}.yaml"))
        renderer = Renderer(scene, (size, size))
        ref = graph(model, "float", {})
        f = _render_material(renderer, ref, material_settings(ref, {}, {})).hdr[..., :3].reshape(-1, 3)
        renderer.precision = "half"
        variants = [("as shipped", ref)] + ([("precision: half", graph(model, "half", {}))] if model != "toon" else [])
        for label, g in variants:
            h = _render_material(renderer, g, material_settings(g, {}, {})).hdr[..., :3].reshape(-1, 3)
            lit = np.abs(f).max(axis=1) > 1e-3
            rows.append((model, scene_name, label, error_row(f[lit], h[lit])))
        renderer.precision = "float"
    return rows


_MIN16 = ("half", "half2", "half3", "half4", "half2x2", "half3x3", "half4x4")


def spirv(model: str, precision: str, options: dict) -> tuple[int, int]:
    """(instructions after -O, of them RelaxedPrecision) of the model's one-light cost shader."""
    cg = graph(model, precision, options)
    # Skin's cost shader is its own (the model's main-light term needs the shadow keywords).
    count = (lambda g: skin_cost(g, False)) if model == "skin" else model_cost.spirv_counts
    # model_cost.spirv_counts runs glslang; spell half min16float through its defines by
    # wrapping the tool, and keep the disassembly to count the decorations.
    seen: dict[str, str] = {}
    real_run = subprocess.run

    def run(cmd, *args, **kwargs):
        if cmd and os.path.basename(str(cmd[0])).startswith("glslangValidator"):
            cmd = [cmd[0], *[f"-D{t}=min16float{t[4:]}" for t in _MIN16], *cmd[1:]]
        if cmd and os.path.basename(str(cmd[0])).startswith("spirv-opt"):
            # glslang decorates a shared min16 constant RelaxedPrecision twice, which the validator refuses.
            cmd = [cmd[0], "--skip-validation", *cmd[1:]]
        r = real_run(cmd, *args, **kwargs)
        if cmd and os.path.basename(str(cmd[0])).startswith("spirv-dis"):
            seen["dis"] = r.stdout
        return r

    subprocess.run = run
    try:
        counts = count(cg)
    finally:
        subprocess.run = real_run
    relaxed_ids = set(re.findall(r"OpDecorate (%\S+) RelaxedPrecision", seen.get("dis", "")))
    relaxed = sum(1 for line in seen.get("dis", "").splitlines()
                  if (m := re.match(r"\s*(%\S+) = Op", line)) and m.group(1) in relaxed_ids)
    return counts.total, relaxed


def main() -> None:
    quick = "--quick" in sys.argv
    tempfile.tempdir = tempfile.gettempdir()
    print("| model | options | declared | samples | light | NaN/Inf | collapsed | p50 | p99 | p99.9 | max |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for model, options, label, kind, light, r in accuracy(quick):
        opts = ", ".join(f"{k}: {v}" for k, v in options.items()) or "defaults"
        print(f"| {model} | {opts} | {label} | {kind} | {light:g} | {r['nonfinite']} | {r['collapsed']} | "
              f"{r['p50']:.1e} | {r['p99']:.1e} | {r['p999']:.1e} | {r['max']:.1e} |")
    print()
    print("| graph | scene | declared | NaN/Inf pixels | p50 | p99 | p99.9 | max |")
    print("|---|---|---|---|---|---|---|---|")
    for model, scene_name, label, r in scene_errors():
        print(f"| {model} | {scene_name} | {label} | {r['nonfinite']} | {r['p50']:.1e} | {r['p99']:.1e} | "
              f"{r['p999']:.1e} | {r['max']:.1e} |")
    print()
    print("| model | float: instructions (relaxed) | precision: half: instructions (relaxed) |")
    print("|---|---|---|")
    for model, _module, _opts in MODELS:
        if model == "toon":  # a custom model has no precision option
            continue
        f_total, f_relaxed = spirv(model, "float", {})
        h_total, h_relaxed = spirv(model, "half", {})
        print(f"| {model} | {f_total} ({f_relaxed / f_total:.0%}) | {h_total} ({h_relaxed / h_total:.0%}) |")


if __name__ == "__main__":
    main()
