"""``results.json`` (the numbers, for scripts and the form test) and ``report.md`` (the tables, for
people; the charts beside it). ``results.json`` has schema ``customlit-bench/1``: ``machine``,
``config``, ``tradeoff`` (``lit_ns_per_light``, ``points``, ``default_notes``), ``codegen``,
``check``, ``preview``, ``probe``, ``scale`` and ``charts`` (file names beside it)."""

from __future__ import annotations

import json
import os

from customlit.bench.tradeoff import Point
from customlit.files import write_file_atomically
from customlit.measure.accuracy import Accuracy

SCHEMA = "customlit-bench/1"


def write_results(out: str, doc: dict) -> str:
    path = os.path.join(out, "results.json")
    write_file_atomically(path, json.dumps(doc, indent=1, sort_keys=False) + "\n")
    return path


def _ms(x: float | None) -> str:
    return "—" if x is None else f"{x * 1000:.2f}"


def tradeoff_table(points: list[Point]) -> list[str]:
    out = ["| model | option set | error | metric | SPIR-V (ALU / transc. / tex) | time / lit (spread) | "
           "front (time / SPIR-V) |", "|---|---|---|---|---|---|---|"]
    for p in points:
        err = "—" if p.accuracy is None else f"{p.accuracy.value:.3g}"
        metric = "cost only" if p.accuracy is None else p.accuracy.metric
        s = p.spirv
        time = "no light" if p.time_ratio is None else (
            f"{p.time_ratio:.2f} ({p.time_spread[0]:.2f}–{p.time_spread[1]:.2f})")
        front = "/".join("●" if f else "·" for f in (p.pareto_time, p.pareto_spirv))
        label = f"**{p.label}**" if p.default else p.label
        out.append(f"| {p.model} | {label} | {err} | {metric} | {s['total']} ({s['alu']} / {s['transcendental']} / "
                   f"{s['texture']}) | {time} | {front} |")
    return out


def markdown(doc: dict) -> str:
    m, t = doc["machine"], doc["tradeoff"]
    lines = [f"# customlit bench{' (quick)' if doc['config']['quick'] else ''}", "",
             f"customlit {m['customlit']} on {m['renderer']}; time per light at {doc['config']['size']}² "
             f"pixels, median of {doc['config']['repeat']} draws (lit: {t['lit_ns_per_light']:.2f} ns per light).",
             "", "## Speed against accuracy", "", *tradeoff_table([Point(**_point(p)) for p in t["points"]]), ""]
    lines += [f"* {model}: {note}" for model, note in t["default_notes"].items()]
    lines += ["", "Bold: the model's defaults. Front: ● on the Pareto front of error against time / SPIR-V.", ""]
    c = doc["codegen"]
    lines += ["## Codegen (warm, CPU ms, min / median)", "", "| graph | ms | × MaterialX |", "|---|---|---|"]
    for model, s in c["models"].items():
        ratio = f"{s['x_materialx']:.2f}" if "x_materialx" in s else "—"
        lines.append(f"| {model} default | {_ms(s['min_s'])} / {_ms(s['median_s'])} | {ratio} |")
    if c["materialx"]:
        lines.append(f"| MaterialX standard_surface → GLSL | {_ms(c['materialx']['min_s'])} / "
                     f"{_ms(c['materialx']['median_s'])} | 1 |")
    else:
        lines.append("| MaterialX | not installed (`pip install 'customlit[bench]'`) | |")
    lines += ["", "## Check, preview, probe", "", "| measurement | value |", "|---|---|"]
    for model, s in doc["check"].items():
        lines.append(f"| check {model} (GLSL, {s['mode']}) | {s['variants']} variants, "
                     f"{s['seconds_per_variant'] * 1000:.1f} ms per variant |")
    pv = doc["preview"]
    lines.append(f"| preview {pv['size']}² edit → PNG (warm) | {_ms(pv['min_s'])} / {_ms(pv['median_s'])} ms "
                 f"(first frame {_ms(pv['first_s'])} ms) |")
    for model, s in doc["probe"].items():
        lines.append(f"| probe {model} | {s['samples_per_second'] / 1e6:.2f} M samples/s |")
    sc = doc["scale"]
    lines += ["", "## Scale", "", "| nodes | codegen s | check s |", "|---|---|---|"]
    g = sc["graph_size"]
    lines += [f"| {n} | {a:.3f} | {'—' if b is None else f'{b:.3f}'} |"
              for n, a, b in zip(g["nodes"], g["codegen_s"], g["check_s"], strict=True)]
    lines += ["", f"Fitted slope (log-log): codegen {_slope(g['codegen_slope'])}, check {_slope(g['check_slope'])}.",
              "", "| variants | check s |", "|---|---|"]
    v = sc["variant_count"]
    lines += [f"| {n} | {s:.3f} |" for n, s in zip(v["variants"], v["check_s"], strict=True)]
    lines += ["", f"Fitted slope (log-log): {_slope(v['check_slope'])}.", ""]
    if doc["charts"]:
        lines += ["## Charts", ""] + [f"![{c}]({c})" for c in doc["charts"]] + [""]
    elif doc.get("charts_note"):
        lines += [doc["charts_note"], ""]
    return "\n".join(lines)


def _slope(x: float | None) -> str:
    return "—" if x is None else f"{x:.2f}"


def _point(d: dict) -> dict:
    d = dict(d)
    d["accuracy"] = Accuracy(**d["accuracy"]) if d["accuracy"] else None
    d["time_spread"] = tuple(d["time_spread"]) if d["time_spread"] else None
    return d


def write_markdown(out: str, doc: dict) -> str:
    path = os.path.join(out, "report.md")
    write_file_atomically(path, markdown(doc))
    return path
