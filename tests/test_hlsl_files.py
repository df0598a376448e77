"""Shared HLSL files (issue 23, item 3): CustomFunction's file: and function:."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import ROOT
from customlit.compile.pipeline import compile_graph
from customlit.errors import CustomLitError
from customlit.graph.loader import load_graph
from customlit.nodes.hlsl_file import ALLOW_ENV, hlsl_files
from customlit.render.hlsl_exec import spirv_cross
from customlit.render.surface_probe import surface_probe

NOISE = """\
// A studio's shared helpers: Stripes calls helper, defined below it; unused is never emitted.
float unused(float2 p)
{
    return frac(sin(dot(p, float2(12.9898, 78.233))) * 43758.5453);
}

void Stripes(float2 uv, float count, out float Out, out float2 Cell)
{
    Out = frac(uv.x * count) * helper(count);
    Cell = floor(uv * count);
}

float helper(float x)
{
    return saturate(x * 0.1);
}
"""

HEAD = "customlit: 1\nshader: CustomLit/FileFn\nlighting: {model: unlit}\n"
NODE = ("{type: CustomFunction, file: lib/noise.hlsl, function: Stripes, inputs: {uv: %s, count: %s}, "
        "outputs: {Out: float, Cell: float2}}")


def two_nodes(write, noise: str = NOISE, name: str = "g.yaml"):
    write("lib/noise.hlsl", noise)
    return write(name, HEAD + "nodes:\n  a: " + NODE % ("uv0", "4.0") + "\n  b: " + NODE % ("uv1", "8.0")
                 + "\ninputs:\n  BaseColor: \"float3(a.Out, b.Out, a.Cell.y + b.Cell.x)\"\n")


def test_one_copy_of_each_function_however_many_nodes_call_it(write, tmp_path, run_cli):
    g = two_nodes(write)
    cg = compile_graph(load_graph(str(g)), "urp17")
    assert [f.name for f in cg.passes["ForwardLit"].custom_functions] == ["helper", "Stripes"]
    code, _, err = run_cli("build", g, "--out", tmp_path / "out")
    assert code == 0, err
    shader = next((tmp_path / "out").glob("*.shader")).read_text()
    forward = shader[shader.index('"LightMode" = "UniversalForward'):]
    forward = forward[:forward.index("ENDHLSL")]
    assert forward.count("void Stripes(") == 1 and forward.count("float helper(") == 1
    assert "unused" not in shader
    # The callee is printed before its caller, whatever the file's order.
    assert forward.index("float helper(") < forward.index("void Stripes(")


@pytest.mark.parametrize("language", ["glsl", pytest.param("hlsl", marks=pytest.mark.skipif(
    spirv_cross() is None, reason="no spirv-cross"))])
def test_a_file_function_computes_what_its_code_says_in_both_languages(write, language):
    g = two_nodes(write, name=f"g_{language}.yaml")
    rng = np.random.default_rng(5)
    s = {k: rng.uniform(-3, 3, (1024, 2)).astype(np.float32) for k in ("uv0", "uv1")}
    got = surface_probe(str(g), s, language=language)
    u0, u1 = s["uv0"].astype(np.float64), s["uv1"].astype(np.float64)
    want = np.stack([(u0[:, 0] * 4) % 1.0 * 0.4, (u1[:, 0] * 8) % 1.0 * 0.8,
                     np.floor(u0[:, 1] * 4) + np.floor(u1[:, 0] * 8)], 1)
    np.testing.assert_allclose(got, want, rtol=1e-5, atol=2e-6)


def test_an_error_inside_the_file_is_positioned_in_the_file(write, tmp_path, run_cli):
    g = two_nodes(write, NOISE.replace("saturate(x * 0.1)", "saturate(x * undefinedThing)"))
    code, out, err = run_cli("build", g, "--out", tmp_path / "out")
    assert code == 2 and "Traceback" not in err
    line = NOISE.splitlines().index("    return saturate(x * 0.1);") + 1
    assert f"lib/noise.hlsl:{line}:25: error: undefined name 'undefinedThing'" in err
    assert "g.yaml:5:" in err and "note: in HLSL file 'lib/noise.hlsl' used by function: Stripes" in err
    assert not (tmp_path / "out").exists() or not any((tmp_path / "out").glob("*.shader"))


def test_a_syntax_error_inside_the_file_is_positioned_at_its_own_line_and_column(write, tmp_path, run_cli):
    g = two_nodes(write, NOISE.replace("Cell = floor(uv * count);", "Cell = floor(uv * );"))
    code, _, err = run_cli("build", g, "--out", tmp_path / "out")
    line = NOISE.splitlines().index("    Cell = floor(uv * count);") + 1
    assert code == 2 and f"lib/noise.hlsl:{line}:23: error: syntax error" in err, err


@pytest.mark.parametrize("change,message", [
    ("function: Stripes", "function: Stripe"),
    ("count: 4.0}", "cont: 4.0}"),
    ("outputs: {Out: float, Cell: float2}", "outputs: {Out: float3, Cell: float2}"),
    ("file: lib/noise.hlsl", "file: lib/nois.hlsl"),
])
def test_a_node_that_does_not_fit_the_function_is_a_positioned_error(write, change, message):
    g = two_nodes(write)
    text = g.read_text()
    i = text.index(change)
    g.write_text(text[:i] + message + text[i + len(change):])
    with pytest.raises(CustomLitError) as info:
        compile_graph(load_graph(str(g)), "urp17")
    exc = info.value
    assert exc.pos is not None and exc.pos.file == str(g) and exc.pos.line == 5
    assert {"function: Stripe": "defines no function 'Stripe' (did you mean 'Stripes'?)",
            "cont: 4.0}": "takes input 'count'",
            "outputs: {Out: float3, Cell: float2}": "output 'Out' is declared float3",
            "file: lib/nois.hlsl": "HLSL file 'lib/nois.hlsl' does not exist"}[message] in exc.format()


def test_a_file_outside_the_graphs_folder_is_refused_unless_allowed(write, tmp_path, monkeypatch):
    write("shared/noise.hlsl", NOISE)
    g = write("project/g.yaml", HEAD + "nodes:\n  a: " + NODE.replace("lib/noise.hlsl", "../shared/noise.hlsl")
              % ("uv0", "4.0") + "\ninputs:\n  BaseColor: a.Out\n")
    monkeypatch.delenv(ALLOW_ENV, raising=False)
    with pytest.raises(CustomLitError, match="is outside the graph's folder") as info:
        compile_graph(load_graph(str(g)), "urp17")
    assert (info.value.pos.line, info.value.pos.col) == (5, 35) and ALLOW_ENV in info.value.hint
    monkeypatch.setenv(ALLOW_ENV, str(tmp_path / "shared"))
    cg = compile_graph(load_graph(str(g)), "urp17")
    assert hlsl_files(cg.builder.functions) == [str(tmp_path / "shared" / "noise.hlsl")]


def test_a_graph_and_its_sub_graph_using_one_file_define_it_once(write):
    write("lib/noise.hlsl", NOISE)
    write("stripes.yaml", "customlit: 1\nsubgraph: Stripes\ninputs:\n  UV: {type: float2}\nnodes:\n  s: "
          + NODE % ("UV", "2.0") + "\noutputs:\n  Out: {type: float, value: s.Out}\n")
    g = write("g.yaml", HEAD + "nodes:\n  a: " + NODE % ("uv0", "4.0")
              + "\n  sub: {type: SubGraph, graph: stripes.yaml, UV: uv1}\n"
              "inputs:\n  BaseColor: \"float3(a.Out, sub, 0.0)\"\n")
    cg = compile_graph(load_graph(str(g)), "urp17")
    assert [f.name for f in cg.passes["ForwardLit"].custom_functions] == ["helper", "Stripes"]


def test_the_file_is_a_build_input_watch_follows_and_a_change_rebuilds(write, tmp_path, run_cli):
    g = two_nodes(write)
    cg = compile_graph(load_graph(str(g)), "urp17")
    assert hlsl_files(cg.builder.functions) == [str(tmp_path / "lib" / "noise.hlsl")]
    assert run_cli("build", g, "--out", tmp_path / "o1")[0] == 0
    write("lib/noise.hlsl", NOISE.replace("x * 0.1", "x * 0.2"))
    assert run_cli("build", g, "--out", tmp_path / "o2")[0] == 0
    first = next((tmp_path / "o1").glob("*.shader")).read_text()
    second = next((tmp_path / "o2").glob("*.shader")).read_text()
    assert "x * 0.1" in first and "x * 0.2" in second


def test_watch_rerenders_when_the_hlsl_file_is_saved(run_cli, write, tmp_path, monkeypatch):
    """The graph never changes: a broken save of the file is reported at the file's line, and the
    fixed save renders again."""
    import threading
    import time

    import customlit.render.preview as preview

    lit = HEAD.replace("{model: unlit}", "{model: lit}")
    write("lib/noise.hlsl", NOISE)
    graph = write("w.yaml", lit + "nodes:\n  a: " + NODE % ("uv0", "4.0") + "\ninputs:\n  BaseColor: a.Out\n")
    out = tmp_path / "w.png"
    failed = threading.Event()
    compile_graph = preview.compile_graph

    def compile_and_tell(*args):
        try:
            return compile_graph(*args)
        except CustomLitError:
            failed.set()
            raise

    monkeypatch.setattr(preview, "compile_graph", compile_and_tell)

    def edit():
        deadline = time.time() + 60
        while not out.exists() and time.time() < deadline:
            time.sleep(0.05)
        time.sleep(0.3)
        write("lib/noise.hlsl", NOISE.replace("x * 0.1", "x * missing"))
        failed.wait(60)
        time.sleep(0.3)
        write("lib/noise.hlsl", NOISE.replace("x * 0.1", "x * 0.3"))

    t = threading.Thread(target=edit)
    t.start()
    code, stdout, _ = run_cli("watch", graph, "--scene", ROOT / "scenes" / "sphere.yaml", "--out", out,
                              "--size", 32, 32, "--interval", "0.05", "--renders", 3)
    t.join()
    assert code == 0
    lines = stdout.strip().splitlines()
    line = NOISE.splitlines().index("    return saturate(x * 0.1);") + 1
    assert lines[0].startswith(f"rendered {out}")
    assert lines[1].startswith(f"{tmp_path / 'lib' / 'noise.hlsl'}:{line}:25: error: undefined name 'missing'"), stdout
    assert lines[-1].startswith(f"rendered {out}")
