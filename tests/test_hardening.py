"""Regression tests for the crashes and hangs a new user found (issue 12), one per case.

Each case ends in a positioned error (exit 2, no traceback, nothing written) or, for inputs
that are legitimate, in a build. Their timings are measured in bench/limits.py, not here.
"""

from __future__ import annotations

import signal
import subprocess
import sys
import time

import numpy as np
import pytest

from conftest import ROOT
from customlit.errors import CustomLitError
from customlit.limits import MAX_NODES

LIT = str(ROOT / "graphs" / "lit.yaml")
SPHERE = str(ROOT / "scenes" / "sphere.yaml")
HEAD = "customlit: 1\nshader: CustomLit/Hard\nlighting: {model: lit}\n"


def _fails_cleanly(code: int, err: str, *words: str) -> str:
    assert code == 2, err
    assert "Traceback" not in err
    last = err.strip().splitlines()[-1]
    for w in words:
        assert w in last, (w, last)
    return last


def test_alias_bomb_is_refused_at_once(run_cli, write, tmp_path):
    lines = [HEAD + "a: &a [x, x, x, x, x, x, x, x, x]"]
    for prev, name in zip("abcdef", "bcdefg", strict=True):
        lines.append(f"{name}: &{name} [" + ", ".join([f"*{prev}"] * 9) + "]")
    path = write("bomb.yaml", "\n".join(lines) + "\n")
    assert path.stat().st_size < 600
    t0 = time.perf_counter()
    code, _, err = run_cli("build", path, "--out", tmp_path / "out")
    assert time.perf_counter() - t0 < 10  # it used to run without end
    _fails_cleanly(code, err, ":5:", "alias '*a'")


def test_long_chain_of_nodes_builds_without_recursion(tmp_path):
    """A 2,000-node chain: deeper than Python's default recursion limit, built iteratively."""
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph_text
    from customlit.targets.urp import urp_output

    n = 2000
    lines = [HEAD + "nodes:", '  n0: {type: Expression, expr: "uv0.x"}']
    lines += [f'  n{i}: {{type: Expression, expr: "n{i - 1} * 0.5 + uv0.y"}}' for i in range(1, n)]
    lines += ["inputs:", f"  Smoothness: n{n - 1}"]
    out = urp_output(compile_graph(load_graph_text("\n".join(lines) + "\n", "chain.yaml")))
    assert f"n{n - 1}" in out.shader


def test_too_many_nodes_is_refused_at_the_nodes_key(run_cli, write, tmp_path):
    lines = [HEAD + "nodes:"] + [f'  u{i}: {{type: Expression, expr: "uv0.x"}}' for i in range(MAX_NODES + 1)]
    path = write("huge.yaml", "\n".join(lines) + "\n")
    code, _, err = run_cli("build", path, "--out", tmp_path / "out")
    _fails_cleanly(code, err, f"{path}:4:1:", f"at most {MAX_NODES:,}")


def test_a_sum_of_250_terms_builds(run_cli, write, tmp_path):
    terms = " + ".join(f"uv0.x * {i}.0" for i in range(250))
    path = write("sum.yaml", HEAD + f'inputs:\n  Smoothness: "saturate({terms})"\n')
    code, _, err = run_cli("build", path, "--out", tmp_path / "out")
    assert code == 0, err


def test_utf16_file(run_cli, tmp_path):
    path = tmp_path / "utf16.yaml"
    path.write_bytes(b"\xff\xfe" + HEAD.encode("utf-16-le"))
    code, _, err = run_cli("build", path, "--out", tmp_path / "out")
    _fails_cleanly(code, err, f"{path}:1:1:", "UTF-16", "save it as UTF-8")


def test_invalid_utf8_byte_is_located(run_cli, tmp_path):
    path = tmp_path / "latin1.yaml"
    path.write_bytes(HEAD.encode() + "# caf\xe9\n".encode("latin-1"))
    code, _, err = run_cli("build", path, "--out", tmp_path / "out")
    _fails_cleanly(code, err, f"{path}:4:6:", "not UTF-8", "0xe9")


def test_out_naming_a_file(run_cli, tmp_path):
    target = tmp_path / "afile"
    target.write_text("keep me", encoding="utf-8")
    code, _, err = run_cli("build", LIT, "--out", target)
    _fails_cleanly(code, err, "is a file, not a folder")
    assert target.read_text(encoding="utf-8") == "keep me"


@pytest.mark.parametrize("size", [("0", "0"), ("-4", "64"), ("64", "x"), ("99999", "64")])
def test_preview_size_is_checked(run_cli, tmp_path, size, capsys):
    code, _out, err = run_cli("preview", LIT, "--scene", SPHERE, "--out", tmp_path / "x.png", "--size", *size)
    assert code == 64  # a usage error (README's exit codes)
    assert "argument --size" in err
    assert not (tmp_path / "x.png").exists()


def test_sheet_without_graphs_folder(run_cli, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code, _, err = run_cli("preview", "--sheet", "--scene", SPHERE, "--out", tmp_path / "s.png", "--size", 32, 32)
    _fails_cleanly(code, err, "--sheet found no graphs")


def test_check_all_variants_over_the_limit(run_cli):
    code, _, err = run_cli("check", LIT, "--variants", "all")
    _fails_cleanly(code, err, "full product", "pairwise")


def test_scene_environment_that_is_not_an_image(run_cli, tmp_path):
    (tmp_path / "sky.png").write_text("not a png", encoding="utf-8")
    scene = tmp_path / "scene.yaml"
    text = (ROOT / "scenes" / "sphere.yaml").read_text(encoding="utf-8")
    start = text.index("environment:")
    end = text.index("\n", text.index("\n", start) + 1)  # 'environment:' and its first line
    rest = text[end + 1:]
    while rest.startswith("  "):  # drop the rest of the block
        rest = rest[rest.index("\n") + 1:]
    scene.write_text(text[:start] + "environment: {type: equirect, path: sky.png}\n" + rest, encoding="utf-8")
    code, _, err = run_cli("preview", LIT, "--scene", scene, "--out", tmp_path / "x.png", "--size", 32, 32)
    _fails_cleanly(code, err, f"{scene}:", "not an image")


def test_texture_file_that_is_not_an_image_is_not_copied(run_cli, write, tmp_path):
    (tmp_path / "t.png").write_text("not a png", encoding="utf-8")
    path = write("g.yaml", HEAD + "properties:\n  _T: {type: texture2d, file: t.png}\n")
    code, _, err = run_cli("build", path, "--out", tmp_path / "out")
    _fails_cleanly(code, err, f"{path}:5:31:", "not an image")
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("kind", ["not_npz", "pickle", "empty", "nan", "misshaped", "single_array"])
def test_probe_command_bad_inputs(run_cli, tmp_path, kind):
    path = tmp_path / "in.npz"
    good = {"N": np.tile([[0.0, 0.0, 1.0]], (4, 1)), "V": np.tile([[0.0, 0.0, 1.0]], (4, 1)),
            "L": np.tile([[0.0, 0.0, 1.0]], (4, 1)), "light_color": np.ones((4, 3))}
    if kind == "not_npz":
        path.write_text("hello", encoding="utf-8")
    elif kind == "pickle":
        np.savez(path, N=np.array([object()], dtype=object))
    elif kind == "empty":
        np.savez(path)
    elif kind == "nan":
        np.savez(path, **dict(good, V=np.full((4, 3), np.nan)))
    elif kind == "misshaped":
        np.savez(path, **dict(good, L=np.ones((4, 2))))
    else:
        path = tmp_path / "in.npy"
        np.save(path, np.ones((4, 3)))
    code, _, err = run_cli("probe", LIT, "--inputs", path, "--out", tmp_path / "o.npy")
    words = {"not_npz": "not an .npz", "pickle": "not an .npz", "empty": "holds no arrays", "nan": "not finite",
             "misshaped": "shape (4, 2)", "single_array": "one array"}[kind]
    _fails_cleanly(code, err, f"{path}:1:1:", words)
    assert not (tmp_path / "o.npy").exists()


def test_probe_api_raises_the_documented_type():
    from customlit.render.probe import probe

    with pytest.raises(CustomLitError, match="not finite at row 1"):
        probe(LIT, {"N": np.array([[0, 0, 1.0], [0, 0, np.inf]]), "V": np.ones((2, 3)), "L": np.ones((2, 3)),
                    "light_color": np.ones((2, 3))})
    assert issubclass(CustomLitError, ValueError)  # callers that caught ValueError keep working


def test_truncated_vector_warns_and_werror_fails(run_cli, write, tmp_path):
    path = write("g.yaml", HEAD + "properties:\n  _C: {type: color, default: [1, 1, 1, 1]}\n"
                 "inputs:\n  BaseColor: _C.rgb\n  Smoothness: _C.rgb\n")
    code, _, err = run_cli("build", path, "--out", tmp_path / "out")
    assert code == 0
    assert f"{path}:8:15: warning: input 'Smoothness' takes a float; the float3 value is truncated to .x" in err
    code, _, err = run_cli("build", path, "--out", tmp_path / "out2", "--werror")
    _fails_cleanly(code, err, "--werror")
    assert not (tmp_path / "out2").exists()


def test_warnings_name_what_is_unused_and_out_of_range(write):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph

    path = write("g.yaml", HEAD + "properties:\n  _Unused: {type: float}\nkeywords:\n  _NOPE: {}\n"
                 "nodes:\n  orphan: {type: Saturate, In: uv0.x}\ninputs:\n  Smoothness: 1.2\n")
    text = [w.format() for w in compile_graph(load_graph(str(path))).warnings]
    assert any(":5:3: warning: property '_Unused'" in t for t in text), text
    assert any(":7:3: warning: keyword '_NOPE' has no effect" in t for t in text), text
    assert any(":9:3: warning: node 'orphan' is not used" in t for t in text), text
    assert any(":11:15: warning: input 'Smoothness' is the constant 1.2, outside its range [0, 1]" in t
               for t in text), text


def test_bundled_graphs_have_no_warnings():
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph

    for g in sorted((ROOT / "graphs").glob("*.yaml")):
        assert [w.format() for w in compile_graph(load_graph(str(g))).warnings] == [], g


# ---- Output safety ---------------------------------------------------------------------------


@pytest.mark.parametrize("name,words", [
    ("../escape.shader", "would leave the --out folder"),
    ("/abs/x.shader", "would leave the --out folder"),
    ("Textures/../../x.png", "would leave the --out folder"),
    ("CON.shader", "Windows reserves"),
    ("Textures/nul.png", "Windows reserves"),
    ("a:b.shader", "character Windows cannot store"),
])
def test_output_names_cannot_escape_or_be_reserved(name, words):
    from customlit.cli import check_output_names

    with pytest.raises(CustomLitError, match=words.replace(".", r"\.")):
        check_output_names({name: ""})


def test_reserved_shader_name_is_refused_at_its_line(run_cli, write, tmp_path):
    path = write("g.yaml", HEAD.replace("CustomLit/Hard", "CustomLit/Aux"))
    code, _, err = run_cli("build", path, "--out", tmp_path / "out")
    _fails_cleanly(code, err, f"{path}:2:9:", "Windows reserves")


def test_outputs_differing_only_in_case(run_cli, write, tmp_path):
    a = write("a.yaml", HEAD.replace("CustomLit/Hard", "CustomLit/lit"))
    code, _, err = run_cli("build", a, LIT, "--out", tmp_path / "out")
    _fails_cleanly(code, err, "differ only in case")
    assert not (tmp_path / "out").exists()


def test_killed_build_leaves_the_previous_output_intact(tmp_path):
    """Kill builds at many points (SIGTERM while compiling or writing, and SIGKILL): every file of
    the earlier build is byte-identical afterwards and no staging file is left behind."""
    out = tmp_path / "out"
    graphs = sorted(str(g) for g in (ROOT / "graphs").glob("*.yaml"))
    cmd = [sys.executable, "-m", "customlit.cli", "build", *graphs, "--guid-namespace", "same", "--out", str(out)]
    subprocess.run(cmd, check=True, capture_output=True)
    before = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    first = dict(before)
    # A different profile writes different bytes, so a partial write would show.
    other = cmd + ["--profile", "urp14"]
    ref = tmp_path / "ref"
    subprocess.run([*cmd[:-1], str(ref), "--profile", "urp14"], check=True, capture_output=True)
    complete = {p.relative_to(ref): p.read_bytes() for p in ref.rglob("*") if p.is_file()}
    for delay, sig in ((0.3, signal.SIGTERM), (0.8, signal.SIGTERM), (1.5, signal.SIGKILL), (0.5, signal.SIGKILL)):
        proc = subprocess.Popen(other, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        time.sleep(delay)
        proc.send_signal(sig)
        proc.wait()
        after = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
        staged = [p for p in after if p.name.startswith(".customlit-")]
        after = {p: b for p, b in after.items() if not p.name.startswith(".customlit-")}
        if proc.returncode == 0 or after == complete:
            # It finished first, or was killed after its last rename (on its way out): the output
            # is now the new build, whole.
            before = after
            continue
        assert after == before, (delay, sig)
        if sig == signal.SIGTERM:
            assert not staged, staged
    # A later build cleans whatever a SIGKILL left.
    subprocess.run(cmd, check=True, capture_output=True)
    assert not list(out.rglob(".customlit-*"))
    assert {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()} == first


# ---- Found by the fuzzer (tests/test_fuzz.py) ---------------------------------------------


def test_fuzz_finding_ternary_over_a_texture_is_a_positioned_error(run_cli, write, tmp_path):
    """``(0 ? _Tex : _BaseColor)`` crashed in type promotion (KeyError 'Texture2D')."""
    path = write("g.yaml", HEAD + "properties:\n  _Tex: {type: texture2d}\n  _C: {type: color}\n"
                 'inputs:\n  BaseColor: "(0 ? _Tex : _C).rgb"\n')
    code, _, err = run_cli("build", path, "--out", tmp_path / "out")
    _fails_cleanly(code, err, f"{path}:8:20:", "'?:' chooses between values, not a Texture2D")


def test_fuzz_finding_negative_literal_as_a_condition_compiles():
    """``if (-5.4e16)`` printed ``-true``, which neither glslang front end accepts."""
    from customlit.check import check_graph
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph_text

    text = HEAD + ("nodes:\n  cf:\n    type: CustomFunction\n    inputs: {X: 1.0}\n    outputs: {Out: float}\n"
                   "    body: |\n      float a = X;\n      if (-5.4e16) { a = 0.0; }\n      Out = a;\n"
                   "inputs:\n  Smoothness: cf\n")
    n, failures = check_graph(compile_graph(load_graph_text(text, "neg.yaml")), "default")
    assert n > 0 and not failures, [f.message for f in failures]
