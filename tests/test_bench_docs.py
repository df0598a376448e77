"""The project's benchmark table and charts come from one ``customlit bench`` run
(``tools/bench_docs.py``): the README's table is that run's report, and every speed, accuracy
or scale chart the README and the model pages embed is one of that run's charts."""

from __future__ import annotations

import json
import re

from conftest import ROOT
from tools.bench_docs import README_BEGIN, README_END, RESULTS, readme_tables

EMBEDDED = re.compile(r"!\[[^\]]*\]\((?:\.\./)?bench/results/([\w.-]+\.png)\)")


def results() -> dict:
    with open(f"{RESULTS}/results.json", encoding="utf-8") as f:
        return json.load(f)


def test_the_readme_table_is_the_saved_runs_report():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    block = readme.split(README_BEGIN, 1)[1].split(README_END, 1)[0].strip("\n")
    assert block == readme_tables(results())


def test_every_embedded_bench_chart_is_one_the_run_drew():
    doc = results()
    pages = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
    embedded = {(p.name, name) for p in pages for name in EMBEDDED.findall(p.read_text(encoding="utf-8"))}
    assert {page for page, _ in embedded} >= {"README.md", "hair.md", "cloth.md", "skin.md"}
    assert sorted(name for _, name in embedded if name not in doc["charts"]) == []
    assert all((ROOT / "bench" / "results" / name).read_bytes()[:4] == b"\x89PNG" for _, name in embedded)
    # One chart per model measured against a ground truth, each on its model's page.
    models = {p["model"] for p in doc["tradeoff"]["points"] if p["accuracy"] is not None} - {"lit"}
    assert {(f"{m}.md", f"tradeoff_{m}.png") for m in models} <= embedded


def test_the_retired_chart_scripts_draw_no_cost_chart():
    """bench/hair.py and bench/cloth.py keep their model-specific figures; error against cost is the bench's."""
    for script in ("hair.py", "cloth.py"):
        text = (ROOT / "bench" / script).read_text(encoding="utf-8")
        assert "def write_chart(" not in text and "_accuracy.png" not in text
