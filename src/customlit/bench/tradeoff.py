"""Speed against accuracy for every model and option set, and for the user's graphs.

Cost is measured two ways, both on the probe's direct-light program so every model (custom
ones too) is measured alike: SPIR-V instructions after ``spirv-opt -O`` split into ALU,
transcendental and texture (:mod:`customlit.measure.spirv`), and llvmpipe (or GPU) time per
light as a ratio to ``lit`` at the same size (:mod:`customlit.measure.kernel`; the median of the
repeats, with their spread). Accuracy is each model's own evaluator against its ground truth
(:mod:`customlit.measure.accuracy`)."""

from __future__ import annotations

import dataclasses
import statistics

from customlit.bench.options import option_sets
from customlit.bench.progress import steps
from customlit.compile.pipeline import CompiledGraph, compile_graph
from customlit.defs.models import MODELS
from customlit.graph.loader import load_graph
from customlit.measure.accuracy import Accuracy, model_accuracy
from customlit.measure.kernel import kernel_light_times
from customlit.measure.pareto import pareto_front
from customlit.measure.probe_cost import probe_counts
from customlit.measure.variants import PROFILE, model_graph


@dataclasses.dataclass
class Point:
    """One option set (or graph) measured."""

    model: str
    label: str
    options: dict
    spirv: dict[str, int]  # total, alu, transcendental, texture
    time_ratio: float | None  # median seconds per light / lit's, same size; None: the model takes no light
    time_spread: tuple[float, float] | None  # (min, max) of the repeats, as ratios to lit's median
    ns_per_light: float | None
    accuracy: Accuracy | None
    default: bool = False
    graph: str | None = None  # the user's graph file, for graph points
    pareto_time: bool = False
    pareto_spirv: bool = False

    def as_json(self) -> dict:
        d = dataclasses.asdict(self)
        d["accuracy"] = dataclasses.asdict(self.accuracy) if self.accuracy else None
        d["time_spread"] = list(self.time_spread) if self.time_spread else None
        return d


@dataclasses.dataclass(frozen=True)
class Sizing:
    """How hard the timing works: ``size``^2 pixels, ``repeat`` timed draws per program."""

    size: int
    repeat: int


def measure_point(model: str, label: str, options: dict, cg: CompiledGraph, quick: bool,
                  graph: str | None = None) -> Point:
    """The point's SPIR-V counts and accuracy; its time is filled in by :func:`time_points`."""
    accuracy = model_accuracy(MODELS[model], options, quick) if model in MODELS else None
    return Point(model, label, options, probe_counts(cg).split(), None, None, None, accuracy,
                 default=not options and graph is None, graph=graph)


def time_points(lit: CompiledGraph, kernels: list[tuple[Point, CompiledGraph]], sizing: Sizing,
                quiet: bool = False) -> float:
    """Time lit and every light-taking point in ``sizing.repeat`` interleaved rounds (each round
    draws every program once, starting at a different one), so a shared machine's drift reaches
    every program alike; fills each point's median ratio to lit and its spread. Returns lit's
    median seconds per light."""
    programs: list[tuple[Point | None, CompiledGraph]] = [(None, lit)] + [k for k in kernels if k[1].spec.lit]
    times: list[list[float]] = [[] for _ in programs]
    for r in steps(range(sizing.repeat), "timing rounds", quiet=quiet):
        order = list(range(len(programs)))
        order = order[r % len(order):] + order[: r % len(order)]
        for i in order:
            times[i] += kernel_light_times(programs[i][1], 1, size=sizing.size)
    lit_s = statistics.median(times[0])
    for (point, _cg), t in zip(programs[1:], times[1:], strict=True):
        median = statistics.median(t)
        point.time_ratio, point.time_spread = median / lit_s, (min(t) / lit_s, max(t) / lit_s)
        point.ns_per_light = median * 1e9
    return lit_s


def mark_pareto(points: list[Point]) -> None:
    """Per model, the option sets no other beats on both cost and error, for each cost axis."""
    for model in {p.model for p in points}:
        mine = [p for p in points if p.model == model and p.accuracy is not None]
        for axis in ("time", "spirv"):
            usable = [p for p in mine if axis == "spirv" or p.time_ratio is not None]
            xy = [((p.time_ratio if axis == "time" else p.spirv["total"]), p.accuracy.value) for p in usable]
            for i in pareto_front(xy):
                setattr(usable[i], f"pareto_{axis}", True)


def default_note(points: list[Point], model: str) -> str | None:
    """Why the model's default is not on its time Pareto front (None when it is, or unmeasured)."""
    mine = [p for p in points if p.model == model and p.accuracy is not None and p.time_ratio is not None]
    default = next((p for p in mine if p.default), None)
    if default is None or default.pareto_time:
        return None
    better = [p for p in mine if p.time_ratio <= default.time_ratio and p.accuracy.value <= default.accuracy.value
              and p is not default]
    if not better:
        return None
    b = min(better, key=lambda p: (p.accuracy.value, p.time_ratio))
    return (f"default off the front: '{b.label}' is as fast ({b.time_ratio:.2f} vs {default.time_ratio:.2f} x lit) "
            f"and as accurate ({b.accuracy.value:.3g} vs {default.accuracy.value:.3g}) on this machine")


def graph_options(cg: CompiledGraph) -> dict:
    return dict(cg.graph.lighting.options) if getattr(cg.graph, "lighting", None) else {}


def measure_all(models: list[str], graphs: list[str], quick: bool, sizing: Sizing,
                quiet: bool = False) -> tuple[list[Point], float]:
    """Every option set of ``models`` and every graph in ``graphs``; returns the points and lit's
    median ns per light (the ratios' denominator)."""
    jobs: list[tuple[str, str, dict, str | None, CompiledGraph]] = []
    for model in models:
        for label, options in option_sets(MODELS[model], quick):
            jobs.append((model, label, options, None, model_graph(model, options)))
    for path in graphs:
        cg = compile_graph(load_graph(path), PROFILE)
        jobs.append((cg.spec.name, path, graph_options(cg), path, cg))
    kernels = []
    for model, label, options, path, cg in steps(jobs, "cost and accuracy", quiet=quiet):
        kernels.append((measure_point(model, label, options, cg, quick, graph=path), cg))
    lit_s = time_points(model_graph("lit"), kernels, sizing, quiet)
    points = [p for p, _cg in kernels]
    mark_pareto(points)
    return points, lit_s * 1e9
