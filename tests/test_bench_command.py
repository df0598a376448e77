"""``customlit bench``: the --quick path's results.json has the documented form (never a timing
asserted), the option sets come from the model specs alone, and bad input is refused before
anything is measured or written."""

from __future__ import annotations

import dataclasses
import importlib.util
import json

import pytest

from conftest import ROOT
from customlit.bench.options import option_sets
from customlit.cli import EXIT_BAD_INPUT, main
from customlit.defs.models import MODELS, OptionSpec


def test_option_sets_follow_the_model_spec_alone():
    """A new option (or model) joins the bench with no edit to it: defaults first, then each other
    value one at a time; a multi option (hair's lobes) is swept one value at a time."""
    spec = dataclasses.replace(MODELS["lit"], options=MODELS["lit"].options + (
        OptionSpec("grain", ("coarse", "fine", "none"), "none", "a throwaway option"),))
    labels = [label for label, _ in option_sets(spec)]
    assert labels == ["default", "precision: half", "grain: coarse", "grain: fine"]
    hair = dict(option_sets(MODELS["hair"]))
    assert hair["lobes: R"] == {"lobes": ["R"]} and "lobes: R+TT+TRT" not in hair
    assert len(option_sets(MODELS["hair"], quick=True)) == 2


@pytest.fixture(scope="module")
def quick_results(tmp_path_factory) -> tuple[dict, object]:
    out = tmp_path_factory.mktemp("bench")
    assert main(["bench", "--quick", "--models", "lit", "--out", str(out), str(ROOT / "graphs" / "unlit.yaml")]) == 0
    return json.loads((out / "results.json").read_text(encoding="utf-8")), out


def test_quick_results_have_the_documented_form(quick_results):
    doc, out = quick_results
    assert doc["schema"] == "customlit-bench/1"
    assert set(doc) >= {"machine", "config", "tradeoff", "codegen", "check", "preview", "probe", "scale", "charts"}
    assert doc["config"]["quick"] is True and doc["config"]["models"] == ["lit"]
    points = doc["tradeoff"]["points"]
    assert [(p["model"], p["label"]) for p in points] == [
        ("lit", "default"), ("lit", "precision: half"), ("unlit", str(ROOT / "graphs" / "unlit.yaml"))]
    for p in points:
        s = p["spirv"]
        assert s["alu"] + s["transcendental"] + s["texture"] == s["total"] > 0
        assert isinstance(p["pareto_time"], bool) and isinstance(p["pareto_spirv"], bool)
    lit, half, unlit = points
    assert lit["default"] and not half["default"] and not unlit["default"]
    assert lit["accuracy"]["truth"] and lit["accuracy"]["value"] >= 0.0
    assert lit["time_ratio"] > 0 and lit["time_spread"][0] <= lit["time_ratio"] <= lit["time_spread"][1]
    assert unlit["time_ratio"] is None and unlit["accuracy"] is None  # takes no light; no ground truth
    assert lit["pareto_time"] or "lit" in doc["tradeoff"]["default_notes"]  # the default is on it or says why
    assert set(doc["codegen"]["models"]) == {"lit"}
    assert doc["check"]["lit"]["variants"] > 0 and doc["check"]["lit"]["ok"]
    assert doc["preview"]["size"] == 64 and doc["preview"]["repeats"] == 2
    assert doc["probe"]["lit"]["samples_per_second"] > 0
    g, v = doc["scale"]["graph_size"], doc["scale"]["variant_count"]
    assert len(g["nodes"]) == len(g["codegen_s"]) == len(g["check_s"]) >= 2
    assert all(c is not None for c in g["check_s"]) and isinstance(g["check_slope"], float)  # checked at every size
    assert v["variants"][0] < v["variants"][-1]  # a keyword read on the chain doubles its passes' variants
    assert isinstance(g["codegen_slope"], float)
    report = (out / "report.md").read_text(encoding="utf-8")
    assert "## Speed against accuracy" in report and "| lit | **default** |" in report
    if importlib.util.find_spec("matplotlib") is not None:
        assert doc["charts"] and all((out / c).read_bytes()[:4] == b"\x89PNG" for c in doc["charts"])
        assert "tradeoff_lit.png" in doc["charts"]  # one chart per model, for its page


def test_unknown_model_is_refused_before_anything_is_written(tmp_path, capsys):
    out = tmp_path / "results"
    assert main(["bench", "--quick", "--models", "lit,hiar", "--out", str(out)]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert "<command line>:1:1: error: --models: unknown lighting model 'hiar'" in err and "hair" in err
    assert "Traceback" not in err and not out.exists()


def test_a_bad_graph_is_refused_before_anything_is_measured(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("customlit: 1\nshader: X\nlighting: {model: lit, options: {precision: quad}}\n", encoding="utf-8")
    out = tmp_path / "results"
    assert main(["bench", "--quick", "--out", str(out), str(bad)]) == EXIT_BAD_INPUT
    err = capsys.readouterr().err
    assert f"{bad}:3:" in err and "error:" in err and not out.exists()
