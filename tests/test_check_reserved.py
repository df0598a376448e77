"""CustomFunction names that are reserved words, and `check`'s report: errors point into the
YAML and the 'M failed' count is the number of lines printed (issue 7 item 4)."""

from __future__ import annotations

import re

from customlit.errors import SourcePos
from customlit.lang import ast as A
from customlit.lang.tree import replace

RESERVED = """\
customlit: 1
shader: CustomLit/Reserved
lighting: {model: lit}
properties:
  _RimPower: {type: range, range: [0.5, 8], default: 3.0}
nodes:
  sample:
    type: CustomFunction
    name: Rim
    inputs:
      in: _RimPower
      sample: normalWS
      point: viewDirWS
    outputs: {Out: float3, linear: float}
    body: |
      float texture = saturate(dot(normalize(sample), normalize(point)));
      linear = pow(1.0 - texture, in);
      Out = float3(linear, linear, linear);
inputs:
  BaseColor: "sample.Out * sample.linear"
"""


def test_reserved_word_names_compile_in_both_languages(run_cli, write):
    g = write("reserved.yaml", RESERVED)
    code, out, err = run_cli("check", g, "--variants", "default")
    assert code == 0, out + err
    assert out.strip().endswith("12 variants compiled, 0 failed")


def test_reserved_property_name_is_an_error(run_cli, write, tmp_path):
    g = write("p.yaml", RESERVED.replace("  _RimPower: {", "  sample: {type: float}\n  _RimPower: {"))
    code, _, err = run_cli("build", g, "--out", tmp_path / "o")
    assert code == 2 and not (tmp_path / "o").exists()
    assert f"{g}:5:3: error: property name 'sample' is a reserved word in HLSL and GLSL" in err


def _sabotaged(monkeypatch, write):
    """The graph compiled, then one line the compilers reject put into the CustomFunction body,
    at the position of the body's second line (as a printer bug would)."""
    import customlit.compile.pipeline as compile_mod

    g = write("reserved.yaml", RESERVED)
    real = compile_mod.compile_graph
    where = SourcePos(str(g), 17, 7)

    def broken(graph, profile="urp17"):
        cg = real(graph, profile)
        for ps in cg.passes.values():  # the compiled trees are frozen: put in rebuilt copies
            ps.custom_functions[:] = [
                replace(f, body=replace(f.body, stmts=(f.body.stmts[0], A.Raw(where, "this is not code;"),
                                                       *f.body.stmts[1:])))
                for f in ps.custom_functions]
        return cg

    monkeypatch.setattr(compile_mod, "compile_graph", broken)
    return g, where


def test_check_reports_yaml_positions_and_counts_what_it_prints(run_cli, write, monkeypatch):
    g, where = _sabotaged(monkeypatch, write)
    code, out, _ = run_cli("check", g, "--variants", "default")
    assert code == 1
    lines = out.strip().splitlines()
    failures, summary = [ln for ln in lines[:-1] if " distinct programs for " not in ln], lines[-1]
    m = re.fullmatch(r"(\d+) variants compiled, (\d+) failed", summary)
    # ForwardLit and Meta (which reads BaseColor) in GLSL and in HLSL: one line each, and each
    # HLSL line covers both stages that failed.
    assert m and int(m.group(2)) == len(failures) == 4, out
    for line in failures:
        assert line.startswith(f"{where}: error: "), line
        assert "customlit-check-" not in line  # no temporary file names
    units = sorted(tuple(line.split(": ")[2].split()[:3]) for line in failures)
    assert units == [("glsl", "ForwardLit", "frag"), ("glsl", "Meta", "frag"), ("hlsl", "ForwardLit", "vert+frag"),
                     ("hlsl", "Meta", "vert+frag")]
