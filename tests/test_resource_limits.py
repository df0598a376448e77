"""Resource limits (customlit.limits): inputs built to exhaust the loader or the compiler are
refused at once at their position, and large legitimate graphs still build. Their timings are
measured in bench/limits.py, not here."""

from __future__ import annotations

import time

from cli_errors import HEAD, fails_cleanly

from customlit.limits import MAX_NODES


def test_alias_bomb_is_refused_at_once(run_cli, write, tmp_path):
    lines = [HEAD + "a: &a [x, x, x, x, x, x, x, x, x]"]
    for prev, name in zip("abcdef", "bcdefg", strict=True):
        lines.append(f"{name}: &{name} [" + ", ".join([f"*{prev}"] * 9) + "]")
    path = write("bomb.yaml", "\n".join(lines) + "\n")
    assert path.stat().st_size < 600
    t0 = time.perf_counter()
    code, _, err = run_cli("build", path, "--out", tmp_path / "out")
    assert time.perf_counter() - t0 < 10  # it used to run without end
    fails_cleanly(code, err, ":5:", "alias '*a'")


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
    fails_cleanly(code, err, f"{path}:4:1:", f"at most {MAX_NODES:,}")


def test_a_sum_of_250_terms_builds(run_cli, write, tmp_path):
    terms = " + ".join(f"uv0.x * {i}.0" for i in range(250))
    path = write("sum.yaml", HEAD + f'inputs:\n  Smoothness: "saturate({terms})"\n')
    code, _, err = run_cli("build", path, "--out", tmp_path / "out")
    assert code == 0, err

