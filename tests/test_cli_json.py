"""``build --json``, ``check --json`` and ``check --junit``: validated against the documented
schemas (docs/schemas/) and parsed, for a passing, a failing and a refused run."""

from __future__ import annotations

import hashlib
import json
import xml.etree.ElementTree as ET

import jsonschema
import pytest

from conftest import ROOT
from customlit.compile.pipeline import profile_passes
from customlit.defs.urp import URP17

LIT = ROOT / "graphs" / "lit.yaml"
BAD = "customlit: 1\nname: B\nshader: T/B\nlighting: nonsense\n"


def _schema(kind: str) -> dict:
    schema = json.loads((ROOT / "docs" / "schemas" / f"{kind}.schema.json").read_text(encoding="utf-8"))
    jsonschema.Draft202012Validator.check_schema(schema)
    return schema


def _valid(doc: dict, kind: str) -> dict:
    jsonschema.Draft202012Validator(_schema(kind)).validate(doc)
    return doc


@pytest.fixture
def sabotaged(monkeypatch):
    """Every HLSL variant fails to compile (an #error in the lighting include), GLSL passes."""
    import customlit.targets.urp as urp

    real = urp.lighting_include
    monkeypatch.setattr(urp, "lighting_include", lambda cg: real(cg) + "#error sabotaged\n")


def test_build_json_is_a_manifest_of_every_file_and_warning(run_cli, write, tmp_path):
    warned = write("w.yaml", "customlit: 1\nshader: CustomLit/Warned\nlighting: {model: lit}\n"
                   "properties:\n  _C: {type: color, default: [1, 1, 1, 1]}\ninputs:\n  BaseColor: _C.rgb\n"
                   "  Smoothness: _C.rgb\n")
    code, out, err = run_cli("build", LIT, warned, "--out", tmp_path / "out", "--json")
    assert code == 0, err
    doc = _valid(json.loads(out), "build")
    assert doc["ok"] and doc["out"] == str(tmp_path / "out") and doc["profile"] == "urp17"
    on_disk = sorted(p.relative_to(tmp_path / "out").as_posix() for p in (tmp_path / "out").rglob("*") if p.is_file())
    # Every output but the folder's build manifest, which records every build into the folder.
    assert [f["name"] for f in doc["files"]] == [n for n in on_disk if n != ".customlit.manifest.json"] != on_disk
    for f in doc["files"]:
        assert f["sha256"] == hashlib.sha256((tmp_path / "out" / f["name"]).read_bytes()).hexdigest()
    assert doc["warnings"], err
    w = doc["warnings"][0]
    assert w["file"] == str(warned) and w["line"] > 1 and w["col"] >= 1 and "truncated" in w["message"]
    assert f"{w['file']}:{w['line']}:{w['col']}: warning:" in err  # the text form still goes to stderr
    assert {v["pass"] for v in doc["variants"]} >= {"ForwardLit", "ShadowCaster", "Meta"}


def test_build_json_lists_the_stripping_files_and_the_files_a_rebuild_removes(run_cli, tmp_path):
    scene = ROOT / "scenes" / "sphere.yaml"
    out = tmp_path / "out"
    code, text, err = run_cli("build", LIT, "--out", out, "--scene", scene, "--guid-namespace", "Assets/X", "--json")
    assert code == 0, err
    doc = _valid(json.loads(text), "build")
    assert doc["scenes"] == [str(scene)] and doc["guid_namespace"] == "Assets/X"
    names = {f["name"] for f in doc["files"]}
    stripping = {"Lit.variants.json", "Lit.variants.json.meta", "Editor/CustomLitStripping.cs",
                 "Editor/CustomLitStripping.cs.meta", "Editor.meta"}
    assert stripping <= names
    listed = json.loads((out / "Lit.variants.json").read_text())["scenes"][0]["passes"]
    for v in doc["variants"]:  # the counts the variant list holds, named by the scene's file
        assert v["scene"] == "sphere.yaml" and v["scene_kept"] == listed[v["pass"]]["variants"] < v["variants"]
    code, text, err = run_cli("build", LIT, "--out", out, "--guid-namespace", "Assets/X", "--json")
    assert code == 0, err
    doc = _valid(json.loads(text), "build")
    assert doc["scenes"] == [] and all(v["scene"] is None and v["scene_kept"] is None for v in doc["variants"])
    removed = sorted(n["file"] for n in doc["notes"] if n["message"].startswith("removed:"))
    assert removed == sorted(str(out / name) for name in stripping) and not (out / "Editor").exists()
    assert all(f"{path}: note: removed:" in err for path in removed)


def test_build_json_of_refused_input_lists_every_error(run_cli, write, tmp_path):
    a, b = write("a.yaml", BAD), write("b.yaml", BAD.replace("name: B", "name: C"))
    code, out, err = run_cli("build", a, b, "--out", tmp_path / "out", "--json")
    assert code == 2
    doc = _valid(json.loads(out), "build")
    assert not doc["ok"] and [e["file"] for e in doc["errors"]] == [str(a), str(b)]
    assert all(e["line"] == 4 for e in doc["errors"])
    assert err.count(": error: ") == 2
    assert not (tmp_path / "out").exists()


#: The passes of a default-profile (URP 17) shader: the five of every profile and MotionVectors.
PASS_NAMES = [spec.name for spec in profile_passes(URP17)]


def test_check_json_and_junit_of_a_passing_check(run_cli, tmp_path):
    junit = tmp_path / "reports" / "check.xml"
    (tmp_path / "reports").mkdir()
    code, out, err = run_cli("check", LIT, "--variants", "default", "--language", "glsl", "--json", "--junit", junit)
    assert code == 0, err
    doc = _valid(json.loads(out), "check")
    assert doc["ok"] and doc["total"] == len(PASS_NAMES) and doc["failed"] == 0
    assert {r["pass"] for r in doc["results"]} == set(PASS_NAMES)
    assert all(r["result"] == "pass" and r["keywords"] == [] and r["language"] == "glsl" for r in doc["results"])
    root = ET.parse(junit).getroot()
    assert root.tag == "testsuites" and root.get("tests") == str(len(PASS_NAMES)) and root.get("failures") == "0"
    (suite,) = root.findall("testsuite")
    assert suite.get("name") == str(LIT) and len(suite.findall("testcase")) == len(PASS_NAMES)
    assert not list(root.iter("failure"))


def test_check_json_and_junit_of_a_failing_check(run_cli, tmp_path, sabotaged):
    junit = tmp_path / "check.xml"
    code, out, err = run_cli("check", LIT, "--variants", "default", "--json", "--junit", junit)
    assert code == 1, err
    doc = _valid(json.loads(out), "check")
    failed = [r for r in doc["results"] if not r["ok"]]
    assert not doc["ok"] and doc["failed"] == len(failed) == len(PASS_NAMES)
    assert all(r["language"] == "hlsl" and "sabotaged" in r["message"] and r["stage"] for r in failed)
    assert all(r["result"] == "pass" for r in doc["results"] if r["language"] == "glsl")
    root = ET.parse(junit).getroot()
    assert root.get("tests") == str(2 * len(PASS_NAMES)) and root.get("failures") == str(len(PASS_NAMES))
    failures = list(root.iter("failure"))
    assert len(failures) == len(PASS_NAMES) and all("sabotaged" in f.get("message") for f in failures)
    cases = {c.get("name"): c for c in root.iter("testcase")}
    assert "hlsl ForwardLit [default]" in cases and cases["hlsl ForwardLit [default]"].find("failure") is not None
    assert cases["glsl ForwardLit [default]"].find("failure") is None
    assert cases["hlsl ForwardLit [default]"].get("classname") == "lit.ForwardLit"


def test_check_junit_of_refused_input_has_an_error_per_graph(run_cli, write, tmp_path):
    a, b = write("a.yaml", BAD), write("b.yaml", BAD.replace("name: B", "name: C"))
    junit = tmp_path / "check.xml"
    code, out, _err = run_cli("check", a, b, "--json", "--junit", junit)
    assert code == 2
    doc = _valid(json.loads(out), "check")
    assert not doc["ok"] and len(doc["errors"]) == 2
    root = ET.parse(junit).getroot()
    errors = list(root.iter("error"))
    assert root.get("errors") == "2" and [e.get("type") for e in errors] == ["bad input"] * 2
    assert [c.get("file") for c in root.iter("testcase")] == [str(a), str(b)]


def test_junit_is_byte_identical_for_the_same_results(run_cli, tmp_path):
    texts = []
    for name in ("one.xml", "two.xml"):
        code, _out, err = run_cli("check", LIT, "--variants", "default", "--language", "glsl", "--junit",
                                  tmp_path / name, "-q")
        assert code == 0, err
        texts.append((tmp_path / name).read_bytes())
    assert texts[0] == texts[1]
