"""The project's benchmark charts and table, made by ``customlit bench`` and nothing else.

    python -m tools.bench_docs --run        (runs ``customlit bench graphs/toon.yaml`` first: long)
    python -m tools.bench_docs [--results DIR]

``--run`` measures with ``customlit bench graphs/toon.yaml --out bench/results``. Either way the
script then redraws the charts beside ``results.json`` with the bench's own drawing code
(``customlit.bench.charts``: the overall charts and one ``tradeoff_<model>.png`` per model, which
docs/hair.md, docs/cloth.md and docs/skin.md embed from ``bench/results/``), rewrites
``report.md``, and puts the report's tables between the ``BENCH:RESULTS`` markers of README.md.
Redrawing from a saved ``results.json`` lets a change to a chart reach the docs without a new
measurement; no chart of speed, accuracy or scale is drawn anywhere else.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys

from bench.harness import ROOT, replace_between
from customlit.bench import charts, report

RESULTS = os.path.join(ROOT, "bench", "results")
README_BEGIN, README_END = "<!-- BENCH:RESULTS -->", "<!-- /BENCH:RESULTS -->"
#: The graphs the project's run measures beside the models' option sets.
GRAPHS = ("graphs/toon.yaml",)


def run_bench(out: str) -> None:
    """``customlit bench`` as a user runs it (a child process: its own GL context and caches)."""
    cmd = [sys.executable, "-m", "customlit", "bench", *GRAPHS, "--out", out]
    subprocess.run(cmd, check=True, cwd=ROOT)


def readme_tables(doc: dict) -> str:
    """The report's tables, from its first table to before its charts, with its section
    headings one level under the README's benchmark heading."""
    lines = report.markdown(doc).splitlines()
    start = lines.index("## Speed against accuracy") + 2
    stop = lines.index("## Charts") if "## Charts" in lines else len(lines)
    body = [("####" + line[2:]) if line.startswith("## ") else line for line in lines[start:stop]]
    while body and not body[-1]:
        body.pop()
    return "\n".join(body)


def redraw(results: str) -> list[str]:
    """Charts, report.md and results.json's chart list from the saved measurements."""
    path = os.path.join(results, "results.json")
    with open(path, encoding="utf-8") as f:
        doc = json.load(f)
    doc["charts"] = charts.write_charts(doc, results)
    doc.pop("charts_note", None)
    report.write_results(results, doc)
    report.write_markdown(results, doc)
    replace_between(os.path.join(ROOT, "README.md"), README_BEGIN, README_END, readme_tables(doc))
    return doc["charts"]


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--run", action="store_true", help="measure first (customlit bench; long)")
    ap.add_argument("--results", default=RESULTS, metavar="DIR", help="the bench's output folder")
    args = ap.parse_args(argv)
    if not charts.available():
        raise SystemExit("matplotlib is not installed: pip install -e '.[bench]'")
    if args.run:
        run_bench(args.results)
    made = redraw(args.results)
    print(f"redrew {len(made)} charts in {args.results} and the README's BENCH:RESULTS tables")


if __name__ == "__main__":
    main()
