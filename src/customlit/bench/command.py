"""``customlit bench [GRAPH...] [--quick] [--out DIR] [--models M,...] [--scene SCENE]``.

Graphs are loaded and compiled before anything is measured, so bad input is refused (exit 2,
positioned) with nothing written; the outputs are written when every measurement is done."""

from __future__ import annotations

import argparse
import os

from customlit.api import graph_files
from customlit.bench import charts, report, scale, throughput, tradeoff
from customlit.bench.arguments import DEFAULT_OUT, add_arguments  # noqa: F401 (the command's home)
from customlit.compile.pipeline import compile_graph
from customlit.defs.models import MODELS
from customlit.errors import CustomLitError, SourcePos, did_you_mean
from customlit.graph.loader import load_graph
from customlit.measure.variants import PROFILE
from customlit.release import __version__
from customlit.render.context import renderer_name


def default_models() -> list[str]:
    """Every model with a fixed spec that takes light (custom models come as the user's graphs)."""
    return [m for m, spec in MODELS.items() if spec.lit and m != "custom"]


def chosen_models(text: str | None) -> list[str]:
    if text is None:
        return default_models()
    names = [t.strip() for t in text.split(",") if t.strip()]
    for name in names:
        if name not in default_models():
            hint = did_you_mean(name, default_models())
            raise CustomLitError(f"--models: unknown lighting model '{name}'", SourcePos("<command line>", 1, 1),
                                 hint or f"one of {', '.join(default_models())}")
    if "lit" not in names:
        names.insert(0, "lit")  # every time is a ratio to lit's
    return names


def config(args: argparse.Namespace) -> dict:
    quick = args.quick
    return {"quick": quick, "size": 64 if quick else 256, "repeat": 3 if quick else 7,
            "codegen_repeat": 3 if quick else 20, "preview_size": 64 if quick else 512,
            "preview_repeat": 2 if quick else 5, "probe_samples": 1 << 12 if quick else 1 << 20,
            "probe_repeat": 2 if quick else 3}


def run(args: argparse.Namespace) -> dict:
    models = chosen_models(args.models)
    graphs = graph_files(args.graphs) if args.graphs else []
    for path in graphs:  # refuse bad input before measuring anything
        compile_graph(load_graph(path), PROFILE)
    cfg = config(args)
    quiet = getattr(args, "quiet", False)
    sizing = tradeoff.Sizing(cfg["size"], cfg["repeat"])
    points, lit_ns = tradeoff.measure_all(models, graphs, args.quick, sizing, quiet)
    notes = {m: n for m in models if (n := tradeoff.default_note(points, m))}
    return {
        "schema": report.SCHEMA,
        "machine": {"customlit": __version__, "renderer": renderer_name()},
        "config": {**cfg, "models": models, "graphs": graphs},
        "tradeoff": {"lit_ns_per_light": lit_ns, "points": [p.as_json() for p in points], "default_notes": notes},
        "codegen": throughput.codegen(models, cfg["codegen_repeat"]),
        "check": throughput.check_throughput(models[:1], "default") if args.quick else
        throughput.check_throughput(models),
        "preview": throughput.preview_latency(cfg["preview_size"], cfg["preview_repeat"], args.scene),
        "probe": throughput.probe_throughput(models, cfg["probe_samples"], cfg["probe_repeat"]),
        "scale": {"graph_size": scale.graph_size(args.quick, quiet), "variant_count": scale.variant_count(args.quick,
                                                                                                           quiet)},
        "charts": [],
    }


def bench_command(args: argparse.Namespace) -> int:
    doc = run(args)
    os.makedirs(args.out, exist_ok=True)
    if charts.available():
        doc["charts"] = charts.write_charts(doc, args.out)
    else:
        doc["charts_note"] = "Charts: matplotlib is not installed (`pip install 'customlit[bench]'`)."
    report.write_results(args.out, doc)
    path = report.write_markdown(args.out, doc)
    print(f"wrote {path}, results.json and {len(doc['charts'])} charts in {args.out}")
    return 0
