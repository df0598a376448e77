"""SubGraph nodes: building, determinism, and errors that point into the sub-graph's own file
and name the node that uses it (one note per level), cycles between files, missing files,
unknown ports and type mismatches. Every error case runs through the CLI: exit 2, no
traceback, nothing written."""

from __future__ import annotations

import pathlib
import re

import pytest
import yaml
from golden import assert_golden
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from conftest import ROOT, reverse_keys

SAMPLE = ROOT / "graphs" / "detail_rim.yaml"
ERROR = re.compile(r"^(.*):(\d+):(\d+): error: (.*)$")
NOTE = re.compile(r"^(.*):(\d+):(\d+): note: (.*)$")

RIM = """\
customlit: 1
subgraph: Rim
inputs:
  Color: {type: float3}
  Power: {type: float, default: 4.0}
nodes:
  fresnel: {type: Fresnel, Power: Power}
outputs:
  Out:  {type: float3, value: "Color * fresnel"}
  Mask: {type: float, value: fresnel}
"""
USER = """\
customlit: 1
shader: CustomLit/User
lighting: {model: lit}
properties:
  _RimColor: {type: color, default: [1, 0.5, 0.2, 1]}
nodes:
  rim: {type: SubGraph, graph: sub/rim.yaml, Color: _RimColor.rgb}
inputs:
  Emission: rim.Out
  Smoothness: rim.Mask
"""


def _build(run_cli, graph, out, *extra):
    # One GUID namespace: the default one derives from --out, and these builds compare folders.
    code, _, err = run_cli("build", graph, "--out", out, "--guid-namespace", "same", *extra)
    assert code == 0, err
    # The build manifest names the graph's path (which differs here); tests/test_manifest.py tests it.
    return {str(p.relative_to(out)): p.read_bytes() for p in sorted(out.rglob("*"))
            if p.is_file() and p.name != ".customlit.manifest.json"}


def _error_text(run_cli, graph, tmp_path) -> str:
    """Build ``graph``, which must fail cleanly (exit 2, no traceback, nothing written); its stderr."""
    out = tmp_path / "out"
    code, _, err = run_cli("build", graph, "--out", out)
    assert code == 2, err
    assert "Traceback" not in err
    assert not out.exists()
    return err


def _fails(run_cli, graph, tmp_path):
    """Build ``graph``; returns the (file, line, col, message) of the error and its notes."""
    err = _error_text(run_cli, graph, tmp_path)
    lines = err.strip().splitlines()
    m = ERROR.match(lines[0])
    assert m, err
    notes = [NOTE.match(ln) for ln in lines[1:]]
    assert all(notes), err
    error = (m.group(1), int(m.group(2)), int(m.group(3)), m.group(4))
    return error, [(n.group(1), int(n.group(2)), int(n.group(3)), n.group(4)) for n in notes]


@pytest.fixture
def pair(write):
    """Write the using graph and its sub-graph (each possibly edited); return the graph's path."""

    def _pair(user: str = USER, rim: str = RIM):
        write("sub/rim.yaml", rim)
        return write("user.yaml", user)

    return _pair


# ---- Building ---------------------------------------------------------------------------------


def test_sample_builds_both_targets_and_uses_every_subgraph(run_cli, tmp_path):
    files = _build(run_cli, SAMPLE, tmp_path / "urp")
    shader = files["DetailRim.shader"].decode()
    # Values of each use are named <node>_<id>; the nested BlendNormals use <node>_<use>_<id>.
    for name in ("detail_texel", "detail_blend_unit", "rim_fresnel", "rim_Out"):
        assert re.search(rf"\b{name}\b", shader), name
    glsl = _build(run_cli, SAMPLE, tmp_path / "glsl", "--target", "glsl")
    frag = glsl["DetailRim.ForwardLit.frag"].decode()
    assert "detail_blend_unit" in frag and "rim_fresnel" in frag


def test_subgraph_computes_what_the_inlined_nodes_compute(run_cli, pair, write, tmp_path):
    """The same nodes written in the graph itself give the same shader, but for value names."""
    inline = write("inline.yaml", USER.replace(
        "  rim: {type: SubGraph, graph: sub/rim.yaml, Color: _RimColor.rgb}\n",
        "  rim_Color: {type: Expression, expr: _RimColor.rgb}\n"
        "  rim_fresnel: {type: Fresnel, Power: 4.0}\n"
        "  rim_Out: {type: Expression, expr: rim_Color * rim_fresnel}\n").replace("rim.Out", "rim_Out")
        .replace("rim.Mask", "rim_fresnel").replace("CustomLit/User", "CustomLit/Inline"))
    a = _build(run_cli, pair(), tmp_path / "a")["User.shader"].decode()
    b = _build(run_cli, inline, tmp_path / "b")["Inline.shader"].decode()
    strip = lambda s: re.sub(r"\brim_Power\b|\brim_Mask\b", "X", s.replace("User", "N").replace("Inline", "N"))  # noqa: E731
    body = lambda s: s[s.index("CustomLitSurface surface"):s.index("return surface")]  # noqa: E731
    assert re.sub(r"\s+", " ", body(strip(a))).replace("user.yaml", "") == \
        re.sub(r"\s+", " ", body(strip(b))).replace("inline.yaml", "")


def test_output_does_not_depend_on_key_order_in_graph_or_subgraphs(run_cli, tmp_path):
    """The sample and all three of its sub-graph files, every mapping reversed: the same bytes."""
    shuffled = tmp_path / "shuffled"
    for src in [SAMPLE, *sorted((ROOT / "graphs" / "subgraphs").glob("*.yaml"))]:
        data = yaml.safe_load(src.read_text())
        rest = reverse_keys({k: v for k, v in data.items() if k != "customlit"})
        for prop in rest.get("properties", {}).values():  # shipped files stay where they are
            if "file" in prop:
                prop["file"] = str((src.parent / prop["file"]).resolve())
        dst = shuffled / src.relative_to(ROOT / "graphs")
        dst.parent.mkdir(parents=True, exist_ok=True)
        dst.write_text(yaml.safe_dump({"customlit": 1, **rest}, sort_keys=False))
    for target in ("urp", "glsl"):
        a = _build(run_cli, SAMPLE, tmp_path / f"a_{target}", "--target", target)
        again = _build(run_cli, SAMPLE, tmp_path / f"again_{target}", "--target", target)
        b = _build(run_cli, shuffled / SAMPLE.name, tmp_path / f"b_{target}", "--target", target)
        assert a == again == b


def test_two_uses_of_one_subgraph_get_their_own_values(run_cli, pair, tmp_path):
    graph = pair(USER.replace("  rim: {", "  rim2: {type: SubGraph, graph: sub/rim.yaml, Color: [0, 0, 1], "
                                         "Power: 2.0}\n  rim: {")
                 .replace("Emission: rim.Out", "Emission: rim.Out + rim2.Out"))
    shader = _build(run_cli, graph, tmp_path / "o")["User.shader"].decode()
    assert "rim_fresnel" in shader and "rim2_fresnel" in shader


def test_bare_reference_means_out_or_the_only_output(run_cli, pair, tmp_path):
    _build(run_cli, pair(USER.replace("Emission: rim.Out", "Emission: rim")), tmp_path / "a")
    only = RIM.replace("  Out:  {type: float3, value: \"Color * fresnel\"}\n", "")
    _build(run_cli, pair(USER.replace("Emission: rim.Out", "Occlusion: rim"), only), tmp_path / "b")


def test_custom_function_without_out_is_referenced_by_its_only_output(run_cli, write, tmp_path):
    """Was a KeyError traceback: a bare reference to a node whose one output is not 'Out'."""
    graph = write("cf.yaml", "customlit: 1\nshader: CustomLit/Cf\nlighting: {model: lit}\nnodes:\n"
                  "  cf: {type: CustomFunction, inputs: {X: 0.5}, outputs: {Mask: float}, body: 'Mask = X;'}\n"
                  "inputs:\n  Smoothness: cf\n")
    _build(run_cli, graph, tmp_path / "o")


# ---- Errors -----------------------------------------------------------------------------------


def test_error_inside_subgraph_points_at_its_file_and_names_the_user(run_cli, pair, tmp_path):
    graph = pair(rim=RIM.replace("value: fresnel}", "value: fresnell}"))
    (file, line, col, msg), notes = _fails(run_cli, graph, tmp_path)
    assert (file, line, col) == (str(tmp_path / "sub" / "rim.yaml"), 10, 30)
    assert msg == "undefined name 'fresnell' (did you mean 'fresnel'?)"  # its id, not its value's name
    assert notes == [(str(graph), 7, 3, "in sub-graph 'Rim' used by node 'rim'")]


def test_error_in_nested_subgraph_names_every_use(run_cli, pair, write, tmp_path):
    write("sub/outer.yaml", "customlit: 1\nsubgraph: Outer\ninputs:\n  C: {type: float3}\nnodes:\n"
          "  inner: {type: SubGraph, graph: rim.yaml, Color: C}\noutputs:\n  Out: {type: float3, value: inner}\n")
    graph = pair(USER.replace("graph: sub/rim.yaml, Color:", "graph: sub/outer.yaml, C:")
                 .replace("  Smoothness: rim.Mask\n", ""),
                 RIM.replace("{type: Fresnel, Power: Power}", "{type: Fresnel, Power: Power, Sharpness: 2}"))
    # The error at the port in the innermost file, then one note per level out to the graph built.
    # The bad port is refused as the file is read, so that note names the file as the user wrote it.
    err = _error_text(run_cli, graph, tmp_path)
    assert_golden("errors/nested_subgraph_port.txt", err.replace(str(tmp_path), "TMP"))


def test_cycle_between_subgraph_files_names_the_chain(run_cli, pair, write, tmp_path):
    write("sub/other.yaml", "customlit: 1\nsubgraph: Other\nnodes:\n  back: {type: SubGraph, graph: rim.yaml, "
          "Color: [1, 1, 1]}\noutputs:\n  Out: {type: float, value: back.Mask}\n")
    graph = pair(rim=RIM.replace("nodes:\n", "nodes:\n  loop: {type: SubGraph, graph: other.yaml}\n")
                 .replace("\"Color * fresnel\"", "\"Color * fresnel * loop\""))
    (file, line, col, msg), notes = _fails(run_cli, graph, tmp_path)
    assert (file, line, col) == (str(tmp_path / "sub" / "other.yaml"), 4, 33)
    sub = tmp_path / "sub"
    assert msg.startswith(f"sub-graph cycle: {sub / 'rim.yaml'} -> {sub / 'other.yaml'} -> {sub / 'rim.yaml'}")
    assert [n[:3] for n in notes] == [(str(sub / "rim.yaml"), 7, 3), (str(graph), 7, 3)]


def test_subgraph_using_itself_is_a_cycle(run_cli, pair, tmp_path):
    graph = pair(rim=RIM.replace("nodes:\n", "nodes:\n  me: {type: SubGraph, graph: ./rim.yaml, Color: Color}\n")
                 .replace("\"Color * fresnel\"", "\"me.Out\""))
    (file, line, col, msg), _ = _fails(run_cli, graph, tmp_path)
    assert (file, line, col) == (str(tmp_path / "sub" / "rim.yaml"), 7, 31)
    assert "sub-graph cycle" in msg and msg.count("rim.yaml") == 2


def test_graph_using_its_own_file_as_a_subgraph_is_a_cycle(run_cli, write, tmp_path):
    graph = write("self.yaml", USER.replace("graph: sub/rim.yaml", "graph: self.yaml"))
    (file, line, col, msg), _ = _fails(run_cli, graph, tmp_path)
    assert (file, line, col) == (str(graph), 7, 32)
    assert "sub-graph cycle" in msg


def test_missing_subgraph_file_is_an_error_at_the_graph_value(run_cli, pair, tmp_path):
    graph = pair(USER.replace("sub/rim.yaml", "sub/rims.yaml"))
    (file, line, col, msg), notes = _fails(run_cli, graph, tmp_path)
    assert (file, line, col) == (str(graph), 7, 32)
    assert "sub-graph file 'sub/rims.yaml' does not exist" in msg and not notes


@pytest.mark.parametrize(("user", "rim", "where", "words"), [
    # (edit of the using graph, edit of the sub-graph, (file, line, col) of the error, message words)
    (("Color: _RimColor.rgb}", "Colour: _RimColor.rgb}"), None, ("user", 7, 46),
     ["sub-graph 'Rim'", "has no input 'Colour'", "did you mean 'Color'?"]),
    (("rim.Mask", "rim.Mask2"), None, ("user", 10, 19), ["no output 'Mask2'", "did you mean 'Mask'?"]),
    (("rim.Out", "rim.Glow"), None, ("user", 9, 17), ["no output 'Glow'", "its outputs: Mask, Out"]),
    ((", Color: _RimColor.rgb}", "}"), None, ("user", 7, 3), ["missing input 'Color'", "no default"]),
    (("Color: _RimColor.rgb}", "Color: tangentToWorld}"), None, ("user", 7, 53),
     ["input 'Color' of node 'rim'", "float3x3"]),
    ((", graph: sub/rim.yaml", ""), None, ("user", 7, 3), ["missing 'graph'"]),
    (("graph: sub/rim.yaml", "graph: 3"), None, ("user", 7, 32), ["graph must be a file path"]),
    (("graph: sub/rim.yaml", "graph: sub"), None, ("user", 7, 32), ["is a folder"]),
    (("graph: sub/rim.yaml", "graph: user.yaml"), None, ("user", 7, 32), ["sub-graph cycle"]),
    (None, ("value: fresnel}", "value: tangentToWorld}"), ("rim", 10, 30), ["output 'Mask'", "float3x3"]),
    (None, ("{type: float, default: 4.0}", "{type: float, default: _Missing}"), ("rim", 5, 33),
     ["undefined name '_Missing'"]),
    (None, ("{type: float, default: 4.0}", "{type: float, default: Color.x}"), ("rim", 5, 33),
     ["undefined name 'Color'"]),
    (None, ("{type: float, default: 4.0}", "{type: flaot}"), ("rim", 5, 17),
     ["type of input 'Power'", "did you mean 'float'?"]),
    (None, ("{type: float, default: 4.0}", "{type: float, defualt: 4.0}"), ("rim", 5, 24),
     ["unknown key 'defualt'", "did you mean 'default'?"]),
    (None, ("  Power:", "  uv0:"), ("rim", 5, 3), ["'uv0' is a builtin name"]),
    (None, ("  fresnel:", "  Color:"), ("rim", 7, 3), ["node id 'Color' is already an input"]),
    (None, ("subgraph: Rim\n", ""), ("rim", 1, 1), ["not a sub-graph file"]),
    (None, ("Mask: {type: float, value: fresnel}", "Mask: {type: float}"), ("rim", 10, 9), ["needs a value"]),
    (None, ("Power: Power}", "Power: _RimColr.x}"), ("rim", 7, 35), ["undefined name '_RimColr'"]),
    (None, ("{type: Fresnel, Power: Power}", "{type: Fresnell}"), ("rim", 7, 19), ["unknown node type 'Fresnell'"]),
])
def test_bad_use_or_bad_subgraph(run_cli, pair, tmp_path, user, rim, where, words):
    graph = pair(USER.replace(*user) if user else USER, RIM.replace(*rim) if rim else RIM)
    (file, line, col, msg), notes = _fails(run_cli, graph, tmp_path)
    want = str(graph) if where[0] == "user" else str(tmp_path / "sub" / "rim.yaml")
    assert (file, line, col) == (want, *where[1:]), msg
    text = msg + " ".join(n[3] for n in notes)
    for w in words:
        assert w in text, msg
    # Errors in the sub-graph's text name the use; errors in the using graph need no note.
    assert bool(notes) == (where[0] == "rim"), notes


def test_subgraph_reads_the_using_graphs_properties(run_cli, pair, tmp_path):
    rim = RIM.replace("Power: {type: float, default: 4.0}", "Power: {type: float, default: _RimPower}")
    graph = pair(USER.replace("properties:\n", "properties:\n  _RimPower: {type: float, default: 3.0}\n"), rim)
    shader = _build(run_cli, graph, tmp_path / "o")["User.shader"].decode()
    assert re.search(r"pow\(.*_RimPower\)", shader)
    # The same sub-graph in a graph without the property: an error in the sub-graph, naming the use.
    (file, line, col, msg), notes = _fails(run_cli, pair(USER, rim), tmp_path / "again")
    assert (file, line, col) == (str(tmp_path / "sub" / "rim.yaml"), 5, 33)
    assert msg.startswith("undefined name '_RimPower'")
    assert notes[0][3] == "in sub-graph 'Rim' used by node 'rim'"


def test_warning_inside_subgraph_names_the_use(run_cli, pair, tmp_path):
    graph = pair(rim=RIM.replace("value: fresnel}", "value: \"Color * fresnel\"}"))
    code, _, err = run_cli("build", graph, "--out", tmp_path / "o")
    assert code == 0, err
    warning = next(ln for ln in err.splitlines() if "warning" in ln)
    assert warning.startswith(f"{tmp_path / 'sub' / 'rim.yaml'}:10:31: warning: output 'Mask' of sub-graph 'Rim' "
                              "takes a float; the float3 value is truncated to .x")
    assert f"used by node 'rim' at {graph}:7:3" in warning


def test_building_a_subgraph_file_directly_says_what_it_is(run_cli, tmp_path, write):
    sub = write("rim.yaml", RIM)
    (file, line, col, msg), _ = _fails(run_cli, sub, tmp_path)
    assert (line, col) == (2, 1) and "sub-graph file, not a material graph" in msg


def test_expansion_is_bounded_before_it_is_built(run_cli, write, tmp_path):
    """Four files each using the next ten times expand to 11,110 nodes: refused up front."""
    write("d3.yaml", "customlit: 1\nsubgraph: D3\nnodes:\n" + "".join(
        f"  n{i}: {{type: Constant, value: {i}.0}}\n" for i in range(10))
        + "outputs:\n  Out: {type: float, value: n0}\n")
    for level in (2, 1, 0):
        write(f"d{level}.yaml", f"customlit: 1\nsubgraph: D{level}\nnodes:\n" + "".join(
            f"  u{i}: {{type: SubGraph, graph: d{level + 1}.yaml}}\n" for i in range(10))
            + "outputs:\n  Out: {type: float, value: u0}\n")
    graph = write("g.yaml", USER.replace("graph: sub/rim.yaml, Color: _RimColor.rgb", "graph: d0.yaml")
                  .replace("  Emission: rim.Out\n", "").replace("rim.Mask", "rim"))
    (file, line, col, msg), _ = _fails(run_cli, graph, tmp_path)
    assert (file, line, col) == (str(graph), 7, 32)
    assert "more than 10,000 nodes" in msg


def test_check_compiles_the_sample_in_both_languages(run_cli):
    """One profile here (the default, pairwise); tests/test_check.py runs every bundled graph."""
    code, out, err = run_cli("check", SAMPLE, "--variants", "default")
    assert code == 0, out + err
    m = re.search(r"(\d+) variants compiled, 0 failed", out)
    assert m and int(m.group(1)) >= 10, out


def test_watch_rerenders_when_a_subgraph_file_is_saved(run_cli, pair, tmp_path, monkeypatch):
    import threading
    import time

    import customlit.render.preview as preview
    from customlit.errors import CustomLitError

    graph = pair()
    sub = tmp_path / "sub" / "rim.yaml"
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
        # After the first render: break the sub-graph, and once that build has failed, fix it; the
        # graph itself never changes.
        deadline = time.time() + 60
        while not out.exists() and time.time() < deadline:
            time.sleep(0.05)
        time.sleep(0.3)
        sub.write_text(RIM.replace("value: fresnel}", "value: fresnell}"))
        failed.wait(60)
        time.sleep(0.3)
        sub.write_text(RIM.replace("default: 4.0", "default: 2.0"))

    t = threading.Thread(target=edit)
    t.start()
    code, stdout, _ = run_cli("watch", graph, "--scene", ROOT / "scenes" / "sphere.yaml", "--out", out,
                              "--size", 32, 32, "--interval", "0.05", "--renders", 3)
    t.join()
    assert code == 0
    lines = stdout.strip().splitlines()
    assert lines[0].startswith(f"rendered {out}")
    assert lines[1].startswith(f"{sub}:10:30: error: undefined name 'fresnell'"), stdout
    assert lines[2] == f"{graph}:7:3: note: in sub-graph 'Rim' used by node 'rim'"
    assert lines[3].startswith(f"rendered {out}")


def test_unused_input_and_node_of_a_subgraph_warn_once_however_often_it_is_used(run_cli, pair, tmp_path):
    rim = RIM.replace("  Power: {type: float, default: 4.0}\n", "  Power: {type: float, default: 4.0}\n"
                      "  Spare: {type: float, default: 0.0}\n").replace(
        "nodes:\n", "nodes:\n  idle: {type: OneMinus, In: Power}\n")
    graph = pair(USER.replace("  rim: {", "  rim2: {type: SubGraph, graph: sub/rim.yaml, Color: [0, 0, 1]}\n  rim: {")
                 .replace("Emission: rim.Out", "Emission: rim.Out + rim2.Out"), rim)
    code, _, err = run_cli("build", graph, "--out", tmp_path / "o")
    assert code == 0, err
    warnings = [ln for ln in err.splitlines() if "warning:" in ln]
    sub = tmp_path / "sub" / "rim.yaml"
    assert len(warnings) == 2, warnings
    assert warnings[0].startswith(f"{sub}:6:3: warning: input 'Spare' of sub-graph 'Rim' is not read")
    assert warnings[1].startswith(f"{sub}:8:3: warning: node 'idle' of sub-graph 'Rim' is not used")
    assert "used by node 'rim' at" in warnings[0]


MUTANTS = ["1e308", ".nan", "~", "[1, 2, 3, 4, 5]", "{a: 1}", "'Color.xyzw'", "rim.yaml", "../sub", "'\"'",
           "float3x3", "SubGraph", "{type: SubGraph, graph: rim.yaml}", "Out", "-", "\"fresnel +\""]


@settings(max_examples=40, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])
@given(st.data())
def test_mutated_subgraph_file_builds_or_gives_a_positioned_error(data):
    """Lines of the sub-graph deleted, duplicated, or given odd values: a build or a CustomLitError
    with a position, never another exception."""
    import tempfile

    from customlit.compile.pipeline import compile_graph
    from customlit.errors import CustomLitError
    from customlit.graph.loader import load_graph

    lines = RIM.splitlines()
    for _ in range(data.draw(st.integers(1, 3))):
        i = data.draw(st.integers(0, len(lines) - 1))
        kind = data.draw(st.sampled_from(["delete", "duplicate", "value", "indent"]))
        if kind == "delete" and len(lines) > 1:
            del lines[i]
        elif kind == "duplicate":
            lines.insert(i, lines[i])
        elif kind == "value" and ":" in lines[i]:
            lines[i] = lines[i][: lines[i].index(":") + 1] + " " + data.draw(st.sampled_from(MUTANTS))
        elif kind == "indent":
            lines[i] = "  " + lines[i]
    with tempfile.TemporaryDirectory() as tmp:
        (pathlib.Path(tmp) / "sub").mkdir()
        (pathlib.Path(tmp) / "sub" / "rim.yaml").write_text("\n".join(lines) + "\n")
        (pathlib.Path(tmp) / "user.yaml").write_text(USER)
        try:
            compile_graph(load_graph(str(pathlib.Path(tmp) / "user.yaml")))
        except CustomLitError as exc:
            assert exc.pos is not None, exc


TILE = """\
customlit: 1
subgraph: Tile
inputs:
  Map: {type: texture2d}
  Scale: {type: float, default: 2.0}
nodes:
  texel: {type: SampleTexture2D, texture: Map, uv: "uv0 * Scale"}
outputs:
  Out: {type: float3, value: texel.rgb}
"""
TEXTURED = """\
customlit: 1
shader: CustomLit/Textured
lighting: {model: lit}
properties:
  _Albedo: {type: texture2d, default: white}
  _Gain: {type: float, default: 1.0}
nodes:
  tile: {type: SubGraph, graph: sub/tile.yaml, Map: _Albedo}
inputs:
  BaseColor: tile
"""


def test_texture_input_samples_the_property_the_use_names(run_cli, write, tmp_path):
    write("sub/tile.yaml", TILE)
    shader = _build(run_cli, write("t.yaml", TEXTURED), tmp_path / "o")["Textured.shader"].decode()
    assert "tile_texel = SAMPLE_TEXTURE2D(_Albedo, sampler_Albedo, uv0 * float2(2.0, 2.0));" in shader


def test_texture_input_passes_through_a_nested_subgraph(run_cli, write, tmp_path):
    write("sub/tile.yaml", TILE)
    write("sub/outer.yaml", "customlit: 1\nsubgraph: Outer\ninputs:\n  Tex: {type: texture2d}\nnodes:\n"
          "  inner: {type: SubGraph, graph: tile.yaml, Map: Tex}\noutputs:\n  Out: {type: float3, value: inner}\n")
    graph = write("t.yaml", TEXTURED.replace("graph: sub/tile.yaml, Map:", "graph: sub/outer.yaml, Tex:"))
    shader = _build(run_cli, graph, tmp_path / "o")["Textured.shader"].decode()
    assert re.search(r"SAMPLE_TEXTURE2D\(_Albedo, sampler_Albedo, ", shader)


@pytest.mark.parametrize(("user", "tile", "where", "words"), [
    (("Map: _Albedo", "Map: _Gain"), None, ("user", 8, 53), ["input 'Map' of sub-graph 'Tile' is a texture",
                                                          "'_Gain' is a float property", "_Albedo"]),
    (("Map: _Albedo", "Map: \"_Albedo.rgb\""), None, ("user", 8, 54), ["'_Albedo.rgb' is not a texture property"]),
    (("Map: _Albedo", "Map: _Albdo"), None, ("user", 8, 53), ["did you mean '_Albedo'?"]),
    ((", Map: _Albedo", ""), None, ("user", 8, 3), ["missing input 'Map'"]),
    (None, ("Map: {type: texture2d}", "Map: {type: texture2d, default: white}"), ("tile", 4, 26),
     ["texture input 'Map' takes no default"]),
    (None, ("Out: {type: float3", "Out: {type: texture2d"), ("tile", 9, 15),
     ["type of output 'Out' must be one of float, float2, float3, float4"]),
    (None, ("texture: Map,", "texture: Mapp,"), ("tile", 7, 43), ["undefined property 'Mapp'"]),
])
def test_bad_texture_input(run_cli, write, tmp_path, user, tile, where, words):
    write("sub/tile.yaml", TILE.replace(*tile) if tile else TILE)
    graph = write("t.yaml", TEXTURED.replace(*user) if user else TEXTURED)
    (file, line, col, msg), notes = _fails(run_cli, graph, tmp_path)
    want = str(graph) if where[0] == "user" else str(tmp_path / "sub" / "tile.yaml")
    assert (file, line, col) == (want, *where[1:]), msg
    for w in words:
        assert w in msg, msg


SWAY = """\
customlit: 1
subgraph: Sway
inputs:
  Amount: {type: float, default: 0.1}
nodes:
  wave: {type: Expression, expr: "sin(time * 2.0 + positionOS.x * 3.0) * Amount"}
  tint:
    type: Keyword
    keyword: _WARM
    On: [1.0, 0.8, 0.6]
    Off: [0.6, 0.8, 1.0]
outputs:
  Offset: {type: float3, value: "float3(wave, 0.0, 0.0)"}
  Tint: {type: float3, value: tint}
"""


def test_keyword_node_and_vertex_offset_inside_a_subgraph(run_cli, write, tmp_path):
    """A sub-graph's Keyword node branches the graph (and counts as testing the keyword: no
    'has no effect' warning), and a sub-graph output can drive the vertex stage."""
    write("sub/sway.yaml", SWAY)
    graph = write("g.yaml", "customlit: 1\nshader: CustomLit/Sway\nlighting: {model: lit}\nkeywords:\n"
                  "  _WARM: {kind: shader_feature, default: on}\nnodes:\n"
                  "  sway: {type: SubGraph, graph: sub/sway.yaml, Amount: 0.2}\n"
                  "inputs:\n  BaseColor: sway.Tint\n  VertexOffset: sway.Offset\n")
    code, _, err = run_cli("build", graph, "--out", tmp_path / "o")
    assert code == 0, err
    assert "warning" not in err, err
    shader = (tmp_path / "o" / "Sway.shader").read_text()
    assert re.search(r"#if defined\(_WARM\)\s+sway_tint = float3\(1\.0, ", shader)
    # every pass, and MotionVectors twice (this frame's and the previous frame's vertex stage)
    assert shader.count("float sway_wave = sin(time * 2.0 + positionOS.x * 3.0) * 0.2;") == 7
