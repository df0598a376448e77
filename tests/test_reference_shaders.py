"""Generated code against hand-written code (issue 22 item 5): the probe program customlit emits
for each shipped model costs at most 1.05x the SPIR-V instructions (after ``spirv-opt -O``) of
the model's direct-light term written by hand in bench/reference_shaders/. Instruction counts are
deterministic for one glslang and spirv-tools, so this is a cost check, not a timing."""

from __future__ import annotations

import pytest

from conftest import ROOT
from customlit.measure.probe_cost import probe_counts
from customlit.measure.spirv import glsl_fragment_counts

REFERENCES = ROOT / "bench" / "reference_shaders"
LIMIT = 1.05
MODELS = ["lit", "hair", "cloth", "skin", "unlit"]


def test_every_shipped_sample_model_has_a_reference():
    assert sorted(p.stem for p in REFERENCES.glob("*.frag")) == sorted(MODELS)


@pytest.mark.parametrize("model", MODELS)
def test_generated_probe_program_is_as_cheap_as_hand_written(model):
    generated = probe_counts(str(ROOT / "graphs" / f"{model}.yaml"))
    hand = glsl_fragment_counts((REFERENCES / f"{model}.frag").read_text(encoding="utf-8"))
    assert generated.texture >= hand.texture > 0
    assert generated.total <= LIMIT * hand.total, (model, generated.split(), hand.split())
