"""The optimiser's named passes (``ir/optimizer.py``), each against a fixture: a graph in
``tests/fixtures/passes/<pass>.yaml`` and the IR after that pass (and the ones before it) in
``<pass>.txt``, written as the values in order, then the ports and the builtins in use."""

from __future__ import annotations

from pathlib import Path

import pytest

from customlit.emit.hlsl import HLSL
from customlit.emit.printer import Printer
from customlit.graph.loader import load_graph
from customlit.ir.build import build_ir
from customlit.ir.optimizer import PASSES, optimize
from customlit.ir.values import SurfaceIR
from customlit.nodes import builders  # noqa: F401  (registers the node implementations, as the driver does)

FIXTURES = Path(__file__).resolve().parent / "fixtures" / "passes"
NAMES = [p.name for p in PASSES]


def ir_text(ir: SurfaceIR) -> str:
    p = Printer(HLSL())
    lines = []
    for name, v in ir.values.items():
        if v.select is not None:
            lines.append(f"{name} = select({', '.join(p.expr(e) for _c, e in v.select)})")
        elif v.call is not None:
            lines.append(f"{name} = {p.expr(v.call)}")
        elif v.expr is not None:
            lines.append(f"{name} = {p.expr(v.expr)}")
    lines += [f"{port} <- {p.expr(e)}" for port, e in ir.ports.items()]
    lines.append(f"builtins: {', '.join(ir.builtins) or '-'}")
    return "\n".join(lines) + "\n"


def _ir(name: str) -> SurfaceIR:
    return build_ir(load_graph(str(FIXTURES / f"{name}.yaml")))[1]


def _through(ir: SurfaceIR, last: str) -> SurfaceIR:
    for step in PASSES[:NAMES.index(last) + 1]:
        ir = step.run(ir)
    return ir


def test_every_pass_has_a_fixture_and_a_docstring_example():
    assert sorted(NAMES) == sorted(p.stem for p in FIXTURES.glob("*.yaml"))
    for step in PASSES:
        assert "=>" in (step.run.__doc__ or ""), f"{step.name} has no docstring example"


@pytest.mark.parametrize("name", NAMES)
def test_pass_turns_its_fixture_into_the_expected_ir(name):
    got = ir_text(_through(_ir(name), name))
    assert got == (FIXTURES / f"{name}.txt").read_text(encoding="utf-8")


@pytest.mark.parametrize("name", NAMES)
def test_a_pass_run_twice_changes_nothing_more(name):
    once = _through(_ir(name), name)
    assert ir_text(dict(zip(NAMES, PASSES, strict=True))[name].run(once)) == ir_text(once)


@pytest.mark.parametrize("name", NAMES)
def test_optimize_is_the_passes_in_order(name):
    ir = _ir(name)
    assert ir_text(optimize(ir)) == ir_text(_through(ir, NAMES[-1]))
