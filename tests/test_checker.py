"""The type checker (``lang/checker.py``), rule by rule: every diagnostic it can give, with its
position and its words, and the forms it accepts (implicit conversions, swizzles, intrinsic
overloads, returns on every path, out/inout parameters, loops)."""

from __future__ import annotations

from cli_errors import HEAD, fails_cleanly

# ---- Found by the fuzzer (tests/test_fuzz.py) ---------------------------------------------


def test_fuzz_finding_ternary_over_a_texture_is_a_positioned_error(run_cli, write, tmp_path):
    """``(0 ? _Tex : _BaseColor)`` crashed in type promotion (KeyError 'Texture2D')."""
    path = write("g.yaml", HEAD + "properties:\n  _Tex: {type: texture2d}\n  _C: {type: color}\n"
                 'inputs:\n  BaseColor: "(0 ? _Tex : _C).rgb"\n')
    code, _, err = run_cli("build", path, "--out", tmp_path / "out")
    fails_cleanly(code, err, f"{path}:8:20:", "'?:' chooses between values, not a Texture2D")


def test_fuzz_finding_negative_literal_as_a_condition_compiles():
    """``if (-5.4e16)`` printed ``-true``, which neither glslang front end accepts."""
    from customlit.check import check_graph
    from customlit.graph.loader import load_graph_text
    from customlit.targets.compile import compile_graph

    text = HEAD + ("nodes:\n  cf:\n    type: CustomFunction\n    inputs: {X: 1.0}\n    outputs: {Out: float}\n"
                   "    body: |\n      float a = X;\n      if (-5.4e16) { a = 0.0; }\n      Out = a;\n"
                   "inputs:\n  Smoothness: cf\n")
    n, failures = check_graph(compile_graph(load_graph_text(text, "neg.yaml")), "default")
    assert n > 0 and not failures, [f.message for f in failures]

