"""``build --scene`` (issue 17 item 5): the shader stays whole (GPU instancing included), and a
variant list plus an IPreprocessShaders script, generated from variants.py's keyword lines, strip
at player build time exactly what the scene for the build's platform does not keep. The script is
compiled with mcs against tests/csharp_stub/UnityStub.cs and run with mono."""

from __future__ import annotations

import json
import shutil
import subprocess
from itertools import product

import pytest

from conftest import ROOT

LIT = ROOT / "graphs" / "lit.yaml"
HAIR = ROOT / "graphs" / "hair.yaml"
SPHERE = ROOT / "scenes" / "sphere.yaml"
STUB = sorted((ROOT / "tests" / "csharp_stub").glob("*.cs"))
needs_mono = pytest.mark.skipif(shutil.which("mcs") is None or shutil.which("mono") is None,
                                reason="no C# compiler: apt-get install mono-mcs (.ci/run installs it)")


def _scene(write, name: str, player: str) -> str:
    text = SPHERE.read_text() + ("\nplayer: " + player + "\n" if player else "")
    return str(write(name, text))


def _build(run_cli, out, *args):
    code, _stdout, err = run_cli("build", *args, "--out", out)
    assert code == 0, err
    return out


def _run_script(tmp_path, folders, cases: list[tuple[str, str, str, frozenset[str]]]) -> list[str]:
    """Compile the folders' stripping scripts with the stub and harness; run one variant per case."""
    exe = tmp_path / "harness.exe"
    scripts = [str(f / "Editor" / "CustomLitStripping.cs") for f in folders]
    subprocess.run(["mcs", "-nologo", "-warnaserror+", f"-out:{exe}", *map(str, STUB), *scripts], check=True,
                   capture_output=True, text=True, timeout=120)
    stdin = "".join(f"{p}\t{s}\t{pa}\t{' '.join(sorted(kw))}\n" for p, s, pa, kw in cases)
    run = subprocess.run(["mono", str(exe)], input=stdin, capture_output=True, text=True, timeout=120, check=True)
    return run.stdout.split()


def _expected_cases(graph: str, profile: str, keywords: set[str], platform: str):
    """(case, 'keep'|'strip') from variants.py alone: every variant of the scene's narrowed URP
    lines is kept, each with one dropped URP keyword added is stripped, and so is none of a
    pairwise sample of the full pass unless all its URP keywords are kept."""
    from customlit.compile.pipeline import PASSES, compile_graph
    from customlit.graph.loader import load_graph
    from customlit.targets.variants import material_lines, pairwise, pass_keyword_lines

    cg = compile_graph(load_graph(graph), profile)
    out = []
    for spec in PASSES:
        n_mat = len(material_lines(cg, spec.name))
        full = pass_keyword_lines(cg, spec.name)
        urp = full[:len(full) - n_mat]
        narrowed = pass_keyword_lines(cg, spec.name, keywords)
        narrowed = narrowed[:len(narrowed) - n_mat]
        declared = {v for ln in urp if ln.declares_keywords for v in ln.values if v != "_"}
        kept = {v for ln in narrowed if ln.declares_keywords for v in ln.values if v != "_"}
        assert kept <= keywords
        sets = [frozenset(v for v in combo if v != "_")
                for combo in product(*(ln.values for ln in narrowed if ln.declares_keywords))]
        for s in sets:
            out.append(((platform, cg.graph.shader, spec.name, s), "keep"))
        for k in sorted(declared - kept):
            out.append(((platform, cg.graph.shader, spec.name, sets[0] | {k}), "strip"))
        for v in pairwise(full):
            out.append(((platform, cg.graph.shader, spec.name, v), "keep" if v & declared <= kept else "strip"))
    return out


def test_a_scene_build_keeps_the_whole_shader_with_instancing(run_cli, tmp_path):
    full = _build(run_cli, tmp_path / "full", LIT, "--guid-namespace", "n")
    scene = _build(run_cli, tmp_path / "scene", LIT, "--scene", SPHERE, "--guid-namespace", "n")
    shader = (scene / "Lit.shader").read_text()
    passes = shader.count("\n        Pass\n")
    assert shader.count("#pragma multi_compile_instancing") == passes - 1  # every pass but Meta, as URP's
    assert "DOTS.hlsl" in shader and "multi_compile_fog" in shader
    assert shader == (full / "Lit.shader").read_text()
    assert (scene / "Lit.shader.meta").read_bytes() == (full / "Lit.shader.meta").read_bytes()
    doc = json.loads((scene / "Lit.variants.json").read_text())
    (sphere,) = doc["scenes"]
    assert sphere["scene"] == "sphere.yaml" and sphere["platforms"] == []
    assert "INSTANCING_ON" in sphere["keywords"]  # player.instancing defaults to true
    for name, p in sphere["passes"].items():
        assert ("INSTANCING_ON" in p["kept"]) == (name != "Meta"), name
        assert sorted(p["kept"] + p["stripped"]) == p["declared"]
        assert len(p["kept_pipeline_sets"]) <= p["variants"] <= p["of"]
    for name in ("Editor.meta", "Editor/CustomLitStripping.cs.meta", "Lit.variants.json.meta"):
        assert (scene / name).read_text().startswith("fileFormatVersion: 2\nguid: ")


def test_variants_scene_counts_what_the_variant_list_keeps(run_cli, tmp_path):
    scene = _build(run_cli, tmp_path / "s", LIT, "--scene", SPHERE)
    doc = json.loads((scene / "Lit.variants.json").read_text())
    code, out, err = run_cli("variants", LIT, "--scene", SPHERE)
    assert code == 0, err
    for name, p in doc["scenes"][0]["passes"].items():
        assert f"scene keeps {p['variants']:,} of {p['of']:,}" in next(ln for ln in out.splitlines()
                                                                          if ln.split()[0] == name)


@needs_mono
def test_the_compiled_script_keeps_exactly_the_scenes_set(run_cli, tmp_path):
    from customlit.defs.urp import URP17
    from customlit.render.scene_yaml import load_scene
    from customlit.targets.player import scene_keywords

    out = _build(run_cli, tmp_path / "s", LIT, HAIR, "--scene", SPHERE)
    keywords = scene_keywords(load_scene(str(SPHERE)), URP17)
    cases = _expected_cases(str(LIT), "urp17", keywords, "Android") + \
        _expected_cases(str(HAIR), "urp17", keywords, "StandaloneWindows64")
    # A shader this build did not write is left alone, whatever it enables.
    cases.append((("Android", "Universal Render Pipeline/Lit", "ForwardLit", frozenset({"LIGHTMAP_ON"})), "keep"))
    # The graph's own material keywords are never stripped (hair declares some in ForwardLit).
    assert _run_script(tmp_path, [out], [c for c, _ in cases]) == [want for _, want in cases]
    assert any(want == "strip" for _, want in cases) and len(cases) > 100


@needs_mono
def test_a_mobile_and_a_desktop_scene_strip_one_shader_per_platform(run_cli, write, tmp_path):
    mobile = _scene(write, "quest.yaml", "{platforms: [Android], instancing: true, fog: [linear]}")
    desktop = _scene(write, "pc.yaml", "{platforms: [StandaloneWindows64, StandaloneLinux64], dots: true, "
                                       "forward_plus: true, keywords: [_SCREEN_SPACE_OCCLUSION]}")
    out = _build(run_cli, tmp_path / "Assets" / "Shaders", LIT, "--scene", mobile, "--scene", desktop)
    doc = json.loads((out / "Lit.variants.json").read_text())
    assert [s["platforms"] for s in doc["scenes"]] == [["Android"], ["StandaloneWindows64", "StandaloneLinux64"]]
    quest, pc = (set(s["passes"]["ForwardLit"]["kept"]) for s in doc["scenes"])
    assert {"INSTANCING_ON", "FOG_LINEAR"} <= quest and not quest & {"DOTS_INSTANCING_ON", "_FORWARD_PLUS"}
    assert {"INSTANCING_ON", "DOTS_INSTANCING_ON", "_FORWARD_PLUS", "_SCREEN_SPACE_OCCLUSION"} <= pc
    assert "FOG_LINEAR" not in pc
    dots = frozenset({"DOTS_INSTANCING_ON"})
    cases = [("Android", dots), ("StandaloneWindows64", dots), ("StandaloneLinux64", dots), ("iOS", dots),
             ("Android", frozenset({"FOG_LINEAR", "INSTANCING_ON"})),
             ("StandaloneWindows64", frozenset({"FOG_LINEAR"}))]
    # A second folder of the same project (its own class) compiles beside this one.
    other = _build(run_cli, tmp_path / "Assets" / "Other", HAIR, "--scene", mobile)
    got = _run_script(tmp_path, [out, other], [(p, "CustomLit/Lit", "ForwardLit", kw) for p, kw in cases])
    # iOS: no scene names it, so nothing is stripped there.
    assert got == ["strip", "keep", "keep", "keep", "keep", "strip"]


def test_two_scenes_for_one_platform_are_refused_with_both_positions(run_cli, write, tmp_path):
    a = _scene(write, "a.yaml", "{platforms: [Android, iOS]}")
    b = _scene(write, "b.yaml", "{platforms: [iOS]}")
    code, _out, err = run_cli("build", LIT, "--scene", a, "--scene", b, "--out", tmp_path / "o")
    assert code == 2 and "Traceback" not in err
    first, note = err.strip().splitlines()
    assert first.startswith(f"{b}:") and "scenes 'a.yaml' and 'b.yaml' both strip for platform iOS" in first
    assert note.startswith(f"{a}:") and ": note: 'a.yaml' claims it here" in note
    assert not (tmp_path / "o").exists()
    code, _out, err = run_cli("build", LIT, "--scene", SPHERE, "--scene", SPHERE, "--out", tmp_path / "o")
    assert code == 2 and "both strip for every platform" in err


@pytest.mark.parametrize(("player", "message"), [
    ("{platforms: [Andriod]}", "player.platforms[0] must be one of"),
    ("{platforms: []}", "player.platforms is an empty list"),
    ("{platforms: [iOS, iOS]}", "player.platforms names 'iOS' twice"),
    ("{fog: [dense]}", "player.fog[0] must be one of linear, exp, exp2"),
    ("{keywords: [_SCREEN_SPACE_OCLUSION]}", "did you mean '_SCREEN_SPACE_OCCLUSION'?"),
    ("{instancing: maybe}", "player.instancing"),
    ("{lods: true}", "lods"),
])
def test_bad_player_sections_are_positioned_errors(run_cli, write, tmp_path, player, message):
    scene = _scene(write, "bad.yaml", player)
    code, _out, err = run_cli("build", LIT, "--scene", scene, "--out", tmp_path / "o")
    assert code == 2 and message in err and "Traceback" not in err, err
    line = len(SPHERE.read_text().splitlines()) + 2
    assert err.startswith(f"{scene}:{line}:"), err
