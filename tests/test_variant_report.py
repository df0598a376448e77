"""``customlit variants`` (text and --json), ``check --variants scene``, ``--max-variants``, the
ShaderVariantCollection and the scenes that contradict a graph: each checked against what the test
derives itself, from the built shader's pragma lines and from the scene's own lights."""

from __future__ import annotations

import itertools
import json
import re
from math import prod

import jsonschema
import pytest
import yaml

import customlit
from conftest import GRAPHS, ROOT, SCENES
from customlit.compile.pipeline import compile_graph, emitted_passes
from customlit.defs.urp import get_profile
from customlit.errors import CustomLitError
from customlit.graph.loader import load_graph
from customlit.render.scene_yaml import load_scene
from customlit.targets.variants import pass_variant

SCHEMA = json.loads((ROOT / "docs" / "schemas" / "variants.schema.json").read_text(encoding="utf-8"))
STUB = ROOT / "templates" / "urp_stub"
PROFILE = "urp17"
PAIRS = [("skin", "skin"), ("hair", "hair"), ("cloth", "cloth"), ("lit", "lights"), ("lit", "lightmap"),
         ("unlit", "sphere"), ("keyword", "sphere"), ("foliage", "foliage")]
#: Every sample graph under every sample scene, but the pair that is refused (a test below).
ALL_PAIRS = [(g.stem, s.stem) for g in GRAPHS for s in SCENES if (g.stem, s.stem) != ("skin", "lights")]
_PASS = re.compile(r'Name "([^"]+)".*?HLSLPROGRAM\n(.*?)\n\s*ENDHLSL', re.S)
_FOG = ("_", "FOG_LINEAR", "FOG_EXP", "FOG_EXP2")


def _graph(name: str):
    return compile_graph(load_graph(str(ROOT / "graphs" / f"{name}.yaml")), PROFILE)


def _declared_lines(shader: str) -> dict[str, list[tuple[str, tuple[str, ...]]]]:
    """Per pass, (directive, values with '_' for off) of every keyword pragma the .shader writes,
    with the stub's included files' pragmas and Unity's two shortcuts expanded by hand."""
    out: dict[str, list[tuple[str, tuple[str, ...]]]] = {}
    for name, body in _PASS.findall(shader):
        lines = []
        for raw in body.splitlines():
            text = raw.strip()
            inc = re.match(r'#include_with_pragmas "(.+)"', text)
            if inc:
                included = (STUB / inc.group(1)).read_text(encoding="utf-8").splitlines()
                lines += [_pragma(t.strip()) for t in included if t.strip().startswith("#pragma")]
            elif text.startswith("#pragma"):
                lines.append(_pragma(text))
        out[name] = [ln for ln in lines if ln is not None]
    return out


def _pragma(text: str) -> tuple[str, tuple[str, ...]] | None:
    words = text.split()[1:]
    directive, values = words[0], tuple(words[1:])
    if directive == "multi_compile_fog":
        return directive, _FOG
    if directive == "multi_compile_instancing":
        return directive, ("_", "INSTANCING_ON")
    if directive.startswith("shader_feature") and len(values) == 1:
        return directive, ("_", *values)  # Unity's implicit off value (one keyword only)
    if directive.startswith(("multi_compile", "shader_feature")):
        return directive, values
    return None


@pytest.fixture(scope="module")
def report(tmp_path_factory):
    """``variants --json`` per (graph, scene) pair, and the shader each build writes."""
    from customlit.cli import main

    out = {}
    for graph, scene in PAIRS:
        folder = tmp_path_factory.mktemp(f"{graph}-{scene}")
        path = folder / "report.json"
        import contextlib
        import io

        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):
            assert main(["variants", str(ROOT / "graphs" / f"{graph}.yaml"), "--scene",
                         str(ROOT / "scenes" / f"{scene}.yaml"), "--json", "--profile", PROFILE]) == 0
        path.write_text(buf.getvalue())
        with contextlib.redirect_stdout(io.StringIO()):
            assert main(["build", str(ROOT / "graphs" / f"{graph}.yaml"), "--out", str(folder / "build"),
                         "--profile", PROFILE]) == 0
        shader = next((folder / "build").glob("*.shader")).read_text(encoding="utf-8")
        out[graph, scene] = (json.loads(buf.getvalue()), shader)
    return out


def test_json_matches_its_documented_schema(report):
    jsonschema.Draft7Validator.check_schema(SCHEMA)
    for doc, _shader in report.values():
        jsonschema.validate(doc, SCHEMA)


def test_counts_follow_from_the_shaders_pragma_lines(report):
    for (graph, scene), (doc, shader) in report.items():
        declared = _declared_lines(shader)
        on, caster = _scene_selects(load_scene(str(ROOT / "scenes" / f"{scene}.yaml")))
        keep = on | caster
        mine = {kw for kw in load_graph(str(ROOT / "graphs" / f"{graph}.yaml")).keywords.values()
                for kw in kw.unity_keywords}
        for p in doc["graphs"][0]["passes"]:
            lines = declared[p["pass"]]
            assert [tuple(ln["values"]) for ln in p["lines"]] == [v for _d, v in lines], (graph, p["pass"])
            assert p["variants"] == prod(len(v) for _d, v in lines)
            for stage in ("vertex", "fragment"):
                other = "fragment" if stage == "vertex" else "vertex"
                want = prod(len(v) for d, v in lines if not d.endswith("_" + other))
                assert p[f"{stage}_variants"] == want
            kept = [v if set(v) & mine else tuple(x for x in v if x == "_" or x in keep) or v[:1] for _d, v in lines]
            assert p["kept"] == prod(len(v) for v in kept), (graph, scene, p["pass"])
            want_sets = sorted({tuple(sorted(x for x in c if x != "_")) for c in itertools.product(*kept)})
            assert [tuple(v) for v in p["kept_variants"]] == want_sets
            for ln, (directive, _v) in zip(p["lines"], lines, strict=True):
                assert ln["kind"] == ("shader_feature" if directive.startswith("shader_feature") else "multi_compile")
                assert ln["scope"] == ("local" if "_local" in directive else "global")
                assert ln["stage"] == next((s for s in ("vertex", "fragment") if directive.endswith(s)), "all")


def _scene_selects(scene) -> tuple[set[str], set[str]]:
    """What a scene can turn on, read from its lights, lightmap, fog and player section (not from
    Scene.features): (global keywords, keywords only the shadow-casting pass sees)."""
    on: set[str] = set()
    caster: set[str] = set()
    main = scene.main_light
    if main is not None and main.shadows != "off":
        on.add("_MAIN_LIGHT_SHADOWS_SCREEN" if main.shadow.screen_space else
               "_MAIN_LIGHT_SHADOWS_CASCADE" if main.shadow.cascades > 1 else "_MAIN_LIGHT_SHADOWS")
    extra = [lt for lt in scene.lights if lt is not main]
    if extra and scene.rendering_path == "forward_plus":
        on |= {"_FORWARD_PLUS", "_CLUSTER_LIGHT_LOOP"}  # each profile declares one of the two
    elif extra:
        on.add("_ADDITIONAL_LIGHTS")
    if any(lt.shadows != "off" for lt in extra):
        on.add("_ADDITIONAL_LIGHT_SHADOWS")
        caster.add("_CASTING_PUNCTUAL_LIGHT_SHADOW")  # URP sets it while it renders those maps
    if any(lt.shadows == "soft" for lt in scene.lights):
        on.add("_SHADOWS_SOFT")
    if scene.lightmap is not None:
        on.add("LIGHTMAP_ON")
        on |= {k for k, flag in (("SHADOWS_SHADOWMASK", scene.lightmap.shadowmask),
                                 ("LIGHTMAP_SHADOW_MIXING", scene.lightmap.shadow_mixing),
                                 ("DIRLIGHTMAP_COMBINED", scene.lightmap.directional)) if flag}
    if scene.fog is not None:
        on.add("FOG_" + scene.fog.mode.upper())
    if scene.ssao is not None:
        on.add("_SCREEN_SPACE_OCCLUSION")
    if any(lt.cookie is not None for lt in scene.lights):
        on.add("_LIGHT_COOKIES")
    probes = scene.reflection_probes
    on |= {k for k, flag in (("_REFLECTION_PROBE_BLENDING", probes is not None and probes.blending),
                             ("_REFLECTION_PROBE_BOX_PROJECTION", probes is not None and probes.box_projection))
           if flag}
    p = scene.player
    on |= {"FOG_" + m.upper() for m in p.fog} | set(p.keywords)
    if p.forward_plus:
        on |= {"_FORWARD_PLUS", "_CLUSTER_LIGHT_LOOP"}
    if p.instancing:
        on.add("INSTANCING_ON")
    if p.dots:
        on.add("DOTS_INSTANCING_ON")
    return on, caster


def _material_states(cg) -> list[dict[str, bool]]:
    """Every setting of the graph's keywords a material can make (booleans on/off, one entry of
    each enum on)."""
    choices = []
    for kw in sorted(cg.graph.keywords.values(), key=lambda k: k.name):
        names = kw.unity_keywords if kw.is_enum else (kw.name,)
        choices.append([{n: n == pick for n in names} for pick in names] +
                       ([] if kw.is_enum else [{kw.name: False}]))
    return [{k: v for d in combo for k, v in d.items()} for combo in itertools.product(*choices)]


@pytest.mark.parametrize("graph,scene", ALL_PAIRS)
def test_every_state_the_scene_selects_is_kept(graph, scene):
    """Stripping safety: any subset of what the scene turns on (a renderer outside the lightmap, an
    instanced one, a camera without fog), with any material setting, draws a kept variant."""
    from customlit.targets.player import scene_keywords
    from customlit.targets.variant_report import graph_report

    cg = _graph(graph)
    sc = load_scene(str(ROOT / "scenes" / f"{scene}.yaml"))
    reports = {r.pass_name: r for r in graph_report(cg, frozenset(scene_keywords(sc, get_profile(PROFILE))))}
    on, caster = _scene_selects(sc)
    for spec in emitted_passes(cg):
        kept = set(reports[spec.name].variants)
        pool = sorted(on | (caster if spec.name == "ShadowCaster" else set()))
        for n in range(len(pool) + 1):
            for subset in itertools.combinations(pool, n):
                for state in _material_states(cg):
                    drawn = tuple(sorted(pass_variant(cg, spec.name, set(subset), state)))
                    assert drawn in kept, (spec.name, subset, state)


RICH_SCENE = """customlit_scene: 1
mesh: {type: sphere}
lights:
  - {type: directional, direction: [0, -1, 0.3], shadows: soft, shadow: {screen_space: true}}
  - {type: point, position: [1, 1, 1], range: 5, shadows: soft}
rendering_path: forward_plus
ssao: {}
fog: {mode: exp2}
reflection_probes:
  blending: true
  box_projection: true
  probes:
    - {position: [0, 0.5, 0]}
player: {dots: true, fog: [linear]}
"""


@pytest.mark.parametrize("graph", ["lit", "skin", "hair"])
@pytest.mark.parametrize("profile", ["urp14", "urp17.1"])
def test_every_state_a_forward_plus_scene_selects_is_kept(graph, profile, write):
    """Screen-space and additional soft shadows, Forward+, SSAO, fog, probes, DOTS."""
    from customlit.targets.player import scene_keywords
    from customlit.targets.variant_report import graph_report

    cg = compile_graph(load_graph(str(ROOT / "graphs" / f"{graph}.yaml")), profile)
    sc = load_scene(str(write("rich.yaml", RICH_SCENE)))
    reports = {r.pass_name: r for r in graph_report(cg, frozenset(scene_keywords(sc, get_profile(profile))))}
    on, caster = _scene_selects(sc)
    assert "_FORWARD_PLUS" in on and "_SCREEN_SPACE_OCCLUSION" in on and "_MAIN_LIGHT_SHADOWS_SCREEN" in on
    states = _material_states(cg)
    for spec in emitted_passes(cg):
        kept = set(reports[spec.name].variants)
        pool = sorted(on | (caster if spec.name == "ShadowCaster" else set()))
        for n in range(len(pool) + 1):
            for subset in itertools.combinations(pool, n):
                for state in states:
                    drawn = tuple(sorted(pass_variant(cg, spec.name, set(subset), state)))
                    assert drawn in kept, (spec.name, subset, state)


def test_a_stripped_keyword_leaves_the_kept_set():
    from customlit.targets.player import scene_keywords
    from customlit.targets.variant_report import graph_report

    cg = _graph("lit")
    sc = load_scene(str(ROOT / "scenes" / "sphere.yaml"))
    forward = graph_report(cg, frozenset(scene_keywords(sc, get_profile(PROFILE))))[0]
    drawn = tuple(sorted(pass_variant(cg, "ForwardLit", {"_MAIN_LIGHT_SHADOWS", "LIGHTMAP_ON"})))
    assert drawn not in forward.variants


def test_check_scene_compiles_exactly_the_kept_set(run_cli):
    from customlit.check import plan
    from customlit.targets.player import scene_keywords
    from customlit.targets.variant_report import graph_report

    cg = _graph("unlit")
    kws = frozenset(scene_keywords(load_scene(str(ROOT / "scenes" / "sphere.yaml")), get_profile(PROFILE)))
    units = plan(cg, "scene", kws)
    want = {(lang, r.pass_name, frozenset(v)) for r in graph_report(cg, kws) for v in r.variants
            for lang in ("glsl", "hlsl")}
    assert {(u.language, u.pass_name, u.keywords) for u in units} == want and len(units) == len(want)
    code, out, err = run_cli("check", ROOT / "graphs" / "unlit.yaml", "--variants", "scene", "--scene",
                             ROOT / "scenes" / "sphere.yaml", "--profile", PROFILE)
    assert code == 0, err
    assert f"{len(want)} variants compiled, 0 failed" in out


def test_check_scene_needs_a_scene(run_cli):
    code, _out, err = run_cli("check", ROOT / "graphs" / "unlit.yaml", "--variants", "scene")
    assert code == 2 and "<command line>:1:1: error: --variants scene needs --scene" in err


def test_deep_scattering_without_main_light_shadows_names_both_files(run_cli, tmp_path):
    code, _out, err = run_cli("build", ROOT / "graphs" / "skin.yaml", "--scene", ROOT / "scenes" / "lights.yaml",
                              "--out", tmp_path / "out")
    lines = err.strip().splitlines()
    assert code == 2 and not (tmp_path / "out").exists()
    assert re.match(r".*scenes/lights\.yaml:\d+:\d+: error: graph .*skin\.yaml declares _DEEP_SCATTERING", lines[0])
    assert re.match(r".*graphs/skin\.yaml:26:3: note: _DEEP_SCATTERING is declared here", lines[1])
    # The same scene with the main light shadowed is fine.
    code, _out, err = run_cli("variants", ROOT / "graphs" / "skin.yaml", "--scene", ROOT / "scenes" / "skin.yaml")
    assert code == 0, err


@pytest.mark.parametrize("keyword,needs", [("_ADDITIONAL_LIGHT_SHADOWS", "_ADDITIONAL_LIGHTS"),
                                           ("DIRLIGHTMAP_COMBINED", "LIGHTMAP_ON")])
def test_a_kept_keyword_without_what_it_needs_names_both_files(run_cli, write, keyword, needs):
    scene = write("noextra.yaml", "customlit_scene: 1\nmesh: {type: sphere}\n"
                                  "lights:\n  - {type: directional, direction: [0, -1, 0], shadows: hard}\n"
                                  f"player:\n  keywords: [{keyword}]\n")
    code, _out, err = run_cli("check", ROOT / "graphs" / "lit.yaml", "--variants", "scene", "--scene", scene)
    lines = err.strip().splitlines()
    assert code == 2
    assert re.match(rf".*noextra\.yaml:5:1: error: this scene keeps {keyword} but none of {needs}", lines[0]), lines
    assert re.match(rf".*graphs/lit\.yaml:\d+:\d+: note: graph .* declares {keyword}", lines[1])
    # Unlit declares no lighting lines: nothing to contradict.
    code, _out, err = run_cli("variants", ROOT / "graphs" / "unlit.yaml", "--scene", scene)
    assert code == 0, err


@pytest.mark.parametrize("graph,scene", PAIRS)
def test_the_report_agrees_with_the_variant_list_build_writes(graph, scene):
    """``variants --scene`` and ``<Graph>.variants.json`` (targets/stripping.py) count alike."""
    from customlit.render.scene_profiles import scene_profiles
    from customlit.targets.stripping import pass_rules
    from customlit.targets.variant_report import graph_report

    cg = _graph(graph)
    prof = scene_profiles([str(ROOT / "scenes" / f"{scene}.yaml")], get_profile(PROFILE))[0]
    got = [(r.pass_name, r.total, r.kept) for r in graph_report(cg, prof.keywords)]
    assert got == [(r.pass_name, r.total, r.kept_total) for r in pass_rules(cg, prof)]


def test_variant_collection_parses_back_to_the_kept_set(run_cli, tmp_path):
    from customlit.targets.player import scene_keywords
    from customlit.targets.unity_meta import shader_guid
    from customlit.targets.variant_report import graph_report, pass_type

    out = tmp_path / "out"
    code, _o, err = run_cli("build", ROOT / "graphs" / "skin.yaml", ROOT / "graphs" / "hair.yaml", "--scene",
                            ROOT / "scenes" / "skin.yaml", "--variant-collection", "--out", out,
                            "--guid-namespace", "t", "--profile", PROFILE)
    assert code == 0, err
    text = (out / "CustomLit_skin.shadervariants").read_text()
    head = text.splitlines()[:4]
    assert head == ["%YAML 1.1", "%TAG !u! tag:unity3d.com,2011:", "--- !u!200 &20000000", "ShaderVariantCollection:"]
    doc = yaml.safe_load(text.replace("--- !u!200 &20000000", "---"))["ShaderVariantCollection"]
    meta = yaml.safe_load((out / "CustomLit_skin.shadervariants.meta").read_text())
    assert meta["NativeFormatImporter"]["mainObjectFileID"] == 20000000
    got = {e["first"]["guid"]: {(v["passType"], v["keywords"] or "") for v in e["second"]["variants"]}
           for e in doc["m_Shaders"]}
    assert all(e["first"]["fileID"] == 4800000 and e["first"]["type"] == 3 for e in doc["m_Shaders"])
    kws = frozenset(scene_keywords(load_scene(str(ROOT / "scenes" / "skin.yaml")), get_profile(PROFILE)))
    for name in ("skin", "hair"):
        cg = _graph(name)
        want = {(pass_type(spec.light_mode), " ".join(v))
                for spec, r in zip(emitted_passes(cg), graph_report(cg, kws), strict=True) for v in r.variants}
        assert got[shader_guid(cg.graph.shader, "t")] == want
    # ShadowCaster 8, Meta 11, MotionVectors 12 (URP 17's pass), the SRP passes 13
    assert {t for e in got.values() for t, _k in e} == {8, 11, 12, 13}


def test_variant_collection_is_opt_in_and_needs_a_scene(run_cli, tmp_path):
    code, _o, _e = run_cli("build", ROOT / "graphs" / "unlit.yaml", "--scene", ROOT / "scenes" / "sphere.yaml",
                           "--out", tmp_path / "a")
    assert code == 0 and not list((tmp_path / "a").glob("*.shadervariants"))
    code, _o, err = run_cli("build", ROOT / "graphs" / "unlit.yaml", "--variant-collection", "--out", tmp_path / "b")
    assert code == 2 and "--variant-collection needs --scene" in err and not (tmp_path / "b").exists()


def test_budget_fails_with_the_count_and_the_costliest_lines(run_cli, tmp_path):
    from customlit.targets.player import scene_keywords
    from customlit.targets.variant_report import graph_report

    cg = _graph("skin")
    kws = frozenset(scene_keywords(load_scene(str(ROOT / "scenes" / "skin.yaml")), get_profile(PROFILE)))
    forward = graph_report(cg, kws)[0].kept
    args = ("build", ROOT / "graphs" / "skin.yaml", "--scene", ROOT / "scenes" / "skin.yaml", "--profile", PROFILE,
            "--out", tmp_path / "o")
    code, _o, err = run_cli(*args, "--max-variants", forward - 1)
    assert code == 2 and not (tmp_path / "o").exists()
    assert f"ForwardLit keeps {forward} variants under the scene, over --max-variants {forward - 1}" in err
    assert "_DEEP_SCATTERING (x2)" in err and "scenes/skin.yaml" in err
    assert run_cli(*args, "--max-variants", forward)[0] == 0
    code, _o, err = run_cli("variants", ROOT / "graphs" / "unlit.yaml", "--max-variants", "0")
    assert code == 64 and "must be at least 1" in err  # a usage error (EX_USAGE)
    with pytest.raises(CustomLitError, match="max_variants 0"):
        customlit.variants(ROOT / "graphs" / "unlit.yaml", max_variants=0)


def test_a_quest_like_scene_fits_a_quest_budget(run_cli, write, tmp_path):
    """One shadowed directional light, no instancing: within the 5 forward variants a shipped Quest
    title keeps for skin and cloth; hair's one keyword doubles its 2."""
    scene = write("quest.yaml", "customlit_scene: 1\nmesh: {type: sphere}\n"
                                "lights:\n  - {type: directional, direction: [0, -1, 0.3], shadows: hard}\n"
                                "player: {platforms: [Android], instancing: false}\n")
    for graph in ("hair", "skin", "cloth", "lit"):
        code, _o, err = run_cli("variants", ROOT / "graphs" / f"{graph}.yaml", "--scene", scene, "--max-variants", 5)
        assert code == 0, err
    code, _o, err = run_cli("build", ROOT / "graphs" / "hair.yaml", "--scene", scene, "--max-variants", 2,
                            "--out", tmp_path / "o")
    assert code == 2 and "ForwardLit keeps 4 variants under the scene, over --max-variants 2" in err


def test_variants_lines_lists_every_line_without_a_scene(run_cli):
    code, out, _e = run_cli("variants", ROOT / "graphs" / "unlit.yaml")
    assert code == 0 and "multi_compile_instancing" not in out
    code, out, _e = run_cli("variants", ROOT / "graphs" / "unlit.yaml", "--lines", "--profile", PROFILE)
    assert code == 0
    assert re.search(r"^\s+multi_compile\s+global\s+all\s+urp\s+x2\s+#pragma multi_compile_instancing$", out, re.M)


def test_check_refuses_a_pass_over_budget_before_compiling(run_cli):
    code, out, err = run_cli("check", ROOT / "graphs" / "unlit.yaml", "--variants", "scene", "--scene",
                             ROOT / "scenes" / "lights.yaml", "--max-variants", 3, "--profile", PROFILE)
    assert code == 2 and "variants compiled" not in out
    assert "ForwardLit keeps 4 variants under the scene, over --max-variants 3" in err
    assert "#pragma multi_compile _ FOG_LINEAR (x2)" in err or "multi_compile_fog (x2)" in err


def test_two_scenes_of_one_name_are_refused_for_the_collection(run_cli, tmp_path):
    for folder, platform in (("a", "Android"), ("b", "StandaloneWindows64")):
        (tmp_path / folder).mkdir()
        (tmp_path / folder / "s.yaml").write_text(
            "customlit_scene: 1\nmesh: {type: sphere}\n"
            "lights:\n  - {type: directional, direction: [0, -1, 0], shadows: hard}\n"
            f"player: {{platforms: [{platform}]}}\n")
    code, _o, err = run_cli("build", ROOT / "graphs" / "unlit.yaml", "--scene", tmp_path / "a" / "s.yaml", "--scene",
                            tmp_path / "b" / "s.yaml", "--variant-collection", "--out", tmp_path / "o")
    assert code == 2 and not (tmp_path / "o").exists()
    assert "b/s.yaml:5:1: error: --variant-collection: two scenes are named 's'" in err
    assert "a/s.yaml:5:1: note: the other 's' scene" in err


# ---- the same features through the Python API ------------------------------------------------------

def test_api_variants_carry_what_the_json_prints(report):
    """``customlit.variants`` returns every number and line ``variants --json`` prints (one
    implementation: the CLI only formats the result)."""
    doc, _shader = report["skin", "skin"]
    got = customlit.variants(ROOT / "graphs" / "skin.yaml", scene=ROOT / "scenes" / "skin.yaml", profile=PROFILE)
    passes = doc["graphs"][0]["passes"]
    assert [v.pass_name for v in got] == [p["pass"] for p in passes]
    for v, p in zip(got, passes, strict=True):
        assert (v.variants, v.vertex, v.fragment, v.scene_kept, v.light_mode, v.pass_type) == \
            (p["variants"], p["vertex_variants"], p["fragment_variants"], p["kept"], p["light_mode"], p["pass_type"])
        mine = [(ln.text, ln.kind, ln.scope, ln.stage, ln.source, list(ln.values), list(ln.kept)) for ln in v.lines]
        assert mine == [(ln["pragma"], ln["kind"], ln["scope"], ln["stage"], ln["source"], ln["values"], ln["kept"])
                        for ln in p["lines"]]
        assert [list(k) for k in v.kept_variants] == p["kept_variants"] and len(v.kept_variants) == v.scene_kept


def test_api_check_scene_compiles_the_kept_set_and_names_the_scene():
    from customlit.targets.variant_report import graph_report

    kws = frozenset(scene_keywords_of("sphere"))
    result = customlit.check(ROOT / "graphs" / "unlit.yaml", variants="scene", scene=ROOT / "scenes" / "sphere.yaml",
                             language="glsl", profile=PROFILE)
    want = {(r.pass_name, tuple(v)) for r in graph_report(_graph("unlit"), kws) for v in r.variants}
    assert result.ok and result.scene == "sphere.yaml" and result.mode == "scene"
    assert {(r.pass_name, r.keywords) for r in result.results} == want and len(result.results) == len(want)
    with pytest.raises(CustomLitError, match="--variants scene needs --scene"):
        customlit.check(ROOT / "graphs" / "unlit.yaml", variants="scene")


def test_api_build_lists_the_collection_and_refuses_a_budget(tmp_path):
    out = tmp_path / "b"
    r = customlit.build(ROOT / "graphs" / "unlit.yaml", out, scene=ROOT / "scenes" / "sphere.yaml",
                        variant_collection=True, max_variants=64, guid_namespace="t", profile=PROFILE)
    names = {f.name for f in r.files}
    assert {"CustomLit_sphere.shadervariants", "CustomLit_sphere.shadervariants.meta"} <= names
    entry = next(f for f in r.files if f.name == "CustomLit_sphere.shadervariants")
    assert entry.size == (out / entry.name).stat().st_size
    with pytest.raises(CustomLitError, match="over --max-variants 1") as err:
        customlit.build(ROOT / "graphs" / "unlit.yaml", tmp_path / "c", scene=ROOT / "scenes" / "sphere.yaml",
                        max_variants=1, profile=PROFILE)
    assert err.value.notes and "sphere.yaml" in str(err.value.notes[0][1]) and not (tmp_path / "c").exists()


def test_scene_errors_are_collected_with_the_runs_other_errors(tmp_path):
    """A contradiction and a budget overrun of two graphs, and a missing graph, in one run."""
    with pytest.raises(CustomLitError) as err:
        customlit.build([ROOT / "graphs" / "skin.yaml", ROOT / "graphs" / "lit.yaml", tmp_path / "missing.yaml"],
                        tmp_path / "o", scene=ROOT / "scenes" / "lights.yaml", max_variants=8, profile=PROFILE)
    messages = [e.message for e in err.value.errors]
    assert len(messages) == 3, messages
    assert messages[0] == "no such graph file"
    assert "declares _DEEP_SCATTERING" in messages[1] and "ForwardLit keeps 16 variants" in messages[2]
    assert not (tmp_path / "o").exists()


def scene_keywords_of(name: str) -> set[str]:
    from customlit.targets.player import scene_keywords

    return scene_keywords(load_scene(str(ROOT / "scenes" / f"{name}.yaml")), get_profile(PROFILE))


def test_variants_json_of_a_refused_run_matches_the_schema(run_cli):
    code, out, err = run_cli("variants", ROOT / "graphs" / "skin.yaml", "--scene", ROOT / "scenes" / "lights.yaml",
                             "--json")
    doc = json.loads(out)
    jsonschema.validate(doc, SCHEMA)
    assert code == 2 and doc["ok"] is False and doc["schema"] == "customlit-variants/1"
    assert "declares _DEEP_SCATTERING" in doc["errors"][0]["message"] and "error:" in err
