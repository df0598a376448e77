"""The public Python API (docs/api.md): every documented name exists, is exported and typed; it
builds what the CLI builds; every bad input is one exception type; it has no global side effects."""

from __future__ import annotations

import dataclasses
import hashlib
import inspect
import re
import signal
import subprocess
import sys

import pytest

import customlit
from conftest import ROOT

LIT = ROOT / "graphs" / "lit.yaml"
BAD_A = "customlit: 1\nname: A\nshader: T/A\nlighting: lit\nnodes:\n  n: {type: Nope}\n"
BAD_B = "customlit: 1\nname: B\nshader: T/B\nlighting: nonsense\n"


def _documented_names() -> list[str]:
    """The names docs/api.md lists under *Names*."""
    text = (ROOT / "docs" / "api.md").read_text(encoding="utf-8")
    section = text.split("## Names", 1)[1].split("###", 1)[0]
    return re.findall(r"`(\w+)`", section.split("\n\n", 2)[2])


def test_every_documented_name_is_exported_and_every_export_documented():
    names = _documented_names()
    assert len(names) >= 15, names
    assert sorted(names) == sorted(customlit.__all__)
    for name in names:
        assert hasattr(customlit, name), name


def _check_annotated(obj, where: str) -> None:
    sig = inspect.signature(obj)
    for p in sig.parameters.values():
        if p.name == "self":
            continue
        assert p.annotation is not inspect.Parameter.empty, f"{where}: parameter {p.name} has no annotation"
    assert sig.return_annotation is not inspect.Signature.empty, f"{where}: no return annotation"


def test_every_public_callable_is_annotated():
    for name in customlit.__all__:
        obj = getattr(customlit, name)
        if name == "__version__":
            assert isinstance(obj, str)
        elif inspect.isclass(obj):
            if dataclasses.is_dataclass(obj):
                for f in dataclasses.fields(obj):
                    assert f.type not in (None, inspect.Parameter.empty), f"{name}.{f.name}"
            methods = [m for m, v in vars(obj).items() if callable(v) and not m.startswith("_")]
            for m in methods:
                _check_annotated(getattr(obj, m), f"{name}.{m}")
        else:
            _check_annotated(obj, name)
            assert obj.__doc__, f"{name} has no docstring"


def test_result_types_are_frozen():
    for cls in (customlit.BuildResult, customlit.CheckResult, customlit.VariantResult, customlit.OutputFile,
                customlit.PassVariants, customlit.Note):
        assert cls.__dataclass_params__.frozen, cls


def test_py_typed_ships_in_the_package():
    pyproject = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    assert '"py.typed"' in pyproject
    assert (ROOT / "src" / "customlit" / "py.typed").is_file()


def test_importing_customlit_stays_cheap():
    """No compiler, lark, moderngl, numpy or jinja2 at import time: a host pays for them on use."""
    code = ("import sys, customlit; heavy = [m for m in ('lark', 'moderngl', 'numpy', 'jinja2', 'yaml', "
            "'customlit.compile.pipeline', 'customlit.api') if m in sys.modules]; print(heavy)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]", out


def test_build_writes_what_the_cli_writes_and_reports_it(tmp_path, run_cli):
    # One GUID namespace for both folders: the default one derives from --out.
    result = customlit.build([LIT], tmp_path / "api", profile="urp14", guid_namespace="ns")
    code, _out, err = run_cli("build", LIT, "--out", tmp_path / "cli", "--profile", "urp14", "--guid-namespace", "ns")
    assert code == 0, err
    written = sorted(p.relative_to(tmp_path / "cli").as_posix() for p in (tmp_path / "cli").rglob("*") if p.is_file())
    # The folder's build manifest is written but is not an output of the graphs.
    assert [f.name for f in result.files] == [n for n in written if n != ".customlit.manifest.json"] != written
    for f in result.files:
        data = (tmp_path / "api" / f.name).read_bytes()
        assert data == (tmp_path / "cli" / f.name).read_bytes()
        assert f.sha256 == hashlib.sha256(data).hexdigest() and f.size == len(data)
        assert f.path == str(tmp_path / "api" / f.name)
    assert result.profile == "urp14" and result.target == "urp" and result.graphs == (str(LIT),)
    forward = next(v for v in result.variants if v.pass_name == "ForwardLit")
    assert forward.variants > 1000 and forward.scene_kept is None and forward.shader == "CustomLit/Lit"
    assert result.warnings == ()


def test_variants_match_the_cli_counts(run_cli):
    counts = customlit.variants(LIT, scene=ROOT / "scenes" / "sphere.yaml")
    code, out, _err = run_cli("variants", LIT, "--scene", ROOT / "scenes" / "sphere.yaml")
    assert code == 0
    for v in counts:
        line = next(ln for ln in out.splitlines() if ln.split()[0] == v.pass_name)
        assert f"{v.variants:,} variants" in line and f"scene keeps {v.scene_kept:,} of" in line


@pytest.mark.parametrize(("kwargs", "words"), [
    ({"profile": "urp15"}, "unknown URP profile 'urp15'"),
    ({"target": "vulkan"}, "unknown target 'vulkan'"),
    ({"scene": "no/such/scene.yaml"}, "no/such/scene.yaml:1:1: error: no such scene file"),
])
def test_every_bad_input_is_a_customlit_error(tmp_path, kwargs, words):
    with pytest.raises(customlit.CustomLitError) as exc:
        customlit.build([LIT], tmp_path / "out", **kwargs)
    assert words in exc.value.format()
    assert not (tmp_path / "out").exists()


def test_build_with_scenes_and_a_guid_namespace_matches_the_cli(tmp_path, run_cli, write):
    sphere = (ROOT / "scenes" / "sphere.yaml").read_text()
    quest = write("quest.yaml", sphere + "\nplayer: {platforms: [Android]}\n")
    pc = write("pc.yaml", sphere + "\nplayer: {platforms: [StandaloneWindows64], dots: true}\n")
    result = customlit.build(LIT, tmp_path / "api", scene=[quest, pc], guid_namespace="Assets/Shaders")
    code, _out, err = run_cli("build", LIT, "--out", tmp_path / "cli", "--scene", quest, "--scene", pc,
                              "--guid-namespace", "Assets/Shaders")
    assert code == 0, err
    assert result.scenes == (str(quest), str(pc)) and result.guid_namespace == "Assets/Shaders"
    names = [f.name for f in result.files]
    assert {"Editor/CustomLitStripping.cs", "Lit.variants.json", "Editor.meta"} <= set(names)
    for name in names:
        assert (tmp_path / "api" / name).read_bytes() == (tmp_path / "cli" / name).read_bytes()
    forward = [v for v in result.variants if v.pass_name == "ForwardLit"]
    assert [v.scene for v in forward] == ["quest.yaml", "pc.yaml"] and forward[0].scene_kept < forward[1].scene_kept
    # The header stamp: the shader stays that of a build without scenes; the script names them.
    stamp = f"// Built by customlit {customlit.__version__} for profile urp17"
    assert (tmp_path / "api" / "Lit.shader").read_text().splitlines()[1] == stamp + "."
    script = (tmp_path / "api" / "Editor" / "CustomLitStripping.cs").read_text().splitlines()[1]
    assert script == stamp + ", for scenes quest.yaml, pc.yaml."
    assert (tmp_path / "api" / "Lit.variants.json").read_text().startswith("{")  # JSON: no comment line


def test_every_bad_scene_and_an_empty_guid_namespace_are_customlit_errors(tmp_path):
    with pytest.raises(customlit.CustomLitError) as exc:
        customlit.build(LIT, tmp_path / "out", scene=["no/a.yaml", "no/b.yaml"])
    assert [e.file for e in exc.value.errors] == ["no/a.yaml", "no/b.yaml"]
    with pytest.raises(customlit.CustomLitError, match="--guid-namespace is empty"):
        customlit.build(LIT, tmp_path / "out", guid_namespace=" ")
    assert not (tmp_path / "out").exists()


def test_a_bad_check_selection_and_profile_are_customlit_errors():
    with pytest.raises(customlit.CustomLitError, match="did you mean 'pairwise'"):
        customlit.check(LIT, variants="pairwse")
    with pytest.raises(customlit.CustomLitError, match="unknown URP profile"):
        customlit.variants(LIT, profile="urp99")


def test_two_bad_graphs_report_both_and_write_nothing(tmp_path, write):
    a, b = write("a.yaml", BAD_A), write("b.yaml", BAD_B)
    with pytest.raises(customlit.CustomLitError) as exc:
        customlit.build([a, LIT, b], tmp_path / "out")
    errors = exc.value.errors
    assert [e.file for e in errors] == [str(a), str(b)]
    assert all(e.line and e.col for e in errors)
    assert exc.value.position == errors[0].pos and exc.value.message == errors[0].message
    assert not (tmp_path / "out").exists()


def test_errors_stop_at_the_documented_limit(tmp_path, write, monkeypatch):
    import customlit.api as api

    monkeypatch.setattr(api, "MAX_REPORTED_ERRORS", 3)
    bad = [write(f"g{i}.yaml", BAD_B) for i in range(5)]
    with pytest.raises(customlit.CustomLitError) as exc:
        customlit.build(bad, tmp_path / "out")
    assert len(exc.value.errors) == 3 and exc.value.truncated
    assert exc.value.format().splitlines()[-1] == "note: stopped after 3 errors"


def test_the_documented_limit_is_fifty():
    from customlit.limits import MAX_REPORTED_ERRORS

    assert MAX_REPORTED_ERRORS == 50
    assert "up to\n  50)" in (ROOT / "docs" / "api.md").read_text(encoding="utf-8") or \
        "up to 50" in (ROOT / "docs" / "api.md").read_text(encoding="utf-8").replace("\n  ", " ")


def test_a_folder_builds_its_graphs_and_skips_sub_graphs(tmp_path):
    folder = tmp_path / "mats"
    folder.mkdir()
    (folder / "lit.yaml").write_text(LIT.read_text(encoding="utf-8"), encoding="utf-8")
    sub = ROOT / "graphs" / "subgraphs" / "rim_light.yaml"
    (folder / "rim_light.yaml").write_text(sub.read_text(encoding="utf-8"), encoding="utf-8")
    result = customlit.build(folder, tmp_path / "out")
    assert result.graphs == (str(folder / "lit.yaml"),)
    assert [n.pos.file for n in result.notes] == [str(folder / "rim_light.yaml")]
    assert "sub-graph" in result.notes[0].format()
    with pytest.raises(customlit.CustomLitError, match="a sub-graph file, not a material graph; nothing to build"):
        customlit.build([folder / "rim_light.yaml"], tmp_path / "out2")


def test_load_returns_the_graph_and_raises_positioned_errors(tmp_path):
    graph = customlit.load(LIT)
    assert graph.shader == "CustomLit/Lit"
    with pytest.raises(customlit.CustomLitError) as exc:
        customlit.load(tmp_path / "missing.yaml")
    assert exc.value.file == str(tmp_path / "missing.yaml") and (exc.value.line, exc.value.col) == (1, 1)


def test_cli_main_has_no_process_wide_side_effects(tmp_path, capsys):
    from customlit.cli import main

    before = signal.getsignal(signal.SIGTERM)
    assert main(["--version"]) == 0
    assert capsys.readouterr().out.strip() == f"customlit {customlit.__version__}"
    assert main(["build", str(LIT), "--out", str(tmp_path), "-q"]) == 0
    assert main(["build"]) == 64  # a usage error is returned, not raised as SystemExit
    assert main(["--help"]) == 0
    assert signal.getsignal(signal.SIGTERM) is before


def test_check_stays_the_function_after_its_module_is_imported():
    import customlit.check  # noqa: F401  (the compile-check module shares the name)
    from customlit.check import check_units

    assert callable(customlit.check) and customlit.check.__module__ == "customlit.api"
    assert check_units.__module__ == "customlit.check"


def test_check_leaves_the_process_environment_alone():
    """The compilers' library folder goes to each compile, not onto the host's LD_LIBRARY_PATH."""
    import os

    from customlit.check import compile_glsl_stage

    before = dict(os.environ)
    import tempfile

    with tempfile.TemporaryDirectory() as work:
        assert compile_glsl_stage("#version 330 core\nvoid main() {}\n", "frag", work) is None
    assert dict(os.environ) == before


def test_a_missing_graph_is_reported_with_the_other_graphs_errors(tmp_path, write):
    bad = write("b.yaml", BAD_B)
    with pytest.raises(customlit.CustomLitError) as exc:
        customlit.check([tmp_path / "missing.yaml", bad, LIT], variants="default")
    assert [(e.file, e.message) for e in exc.value.errors] == [
        (str(tmp_path / "missing.yaml"), "no such graph file"), (str(bad), exc.value.errors[1].message)]
    assert exc.value.errors[1].line == 4


def test_a_graph_named_and_in_a_named_folder_builds_once(tmp_path):
    folder = tmp_path / "g"
    folder.mkdir()
    (folder / "lit.yaml").write_text(LIT.read_text(encoding="utf-8"), encoding="utf-8")
    result = customlit.build([folder / "lit.yaml", folder], tmp_path / "out")
    assert result.graphs == (str(folder / "lit.yaml"),)
