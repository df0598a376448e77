"""Everything about a lighting model is its record and its folder (issue 10 item 3, issue 18
item 3): its spec (defs/models.py), option resolution and symbols (models/resolve.py) and its
feature keywords (defs/features.py)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from conftest import ROOT
from customlit.defs.features import FEATURES, FeatureSpec, feature_properties, toggle_property_name
from customlit.defs.models import MODELS
from customlit.defs.urp import PROFILES, profile_symbols
from customlit.errors import CustomLitError
from customlit.graph.loader import load_graph_text
from customlit.models.resolve import ResolvedModel, resolve_model

HAIR = """customlit: 1
shader: Test/Hair
lighting: {{model: hair, options: {{{options}}}}}
"""


def _resolve(options: str) -> ResolvedModel:
    return resolve_model(load_graph_text(HAIR.format(options=options), "hair-test.yaml"))


def test_options_resolve_in_spec_order_with_defaults():
    m = _resolve("lobes: [TRT, R], diffuse: kajiya")
    assert list(m.options) == [o.name for o in MODELS["hair"].options]
    assert m.options["lobes"] == ("R", "TRT") and m.options["diffuse"] == "kajiya" and m.options["angles"] == "fast"
    assert m.option_tag == "_diffuse-kajiya_lobes-R+TRT"


def test_option_symbols_decide_every_option_if():
    sym = _resolve("lobes: [R, TT]").symbols()
    assert sym["CL_HAIR_LOBES_R"] and sym["CL_HAIR_LOBES_TT"] and sym["CL_HAIR_LOBES_TRT"] is False
    assert sym["CL_HAIR_ANGLES_FAST"] and sym["CL_HAIR_ANGLES_REFERENCE"] is False
    assert sym["CL_MODEL_MAIN_LIGHT_TERM"] is False
    every = {s for o in MODELS["hair"].options for s in o.all_symbols("hair")}
    assert every <= set(sym)


def test_fixed_symbols_are_the_profiles_and_the_models():
    m = _resolve("")
    for profile in PROFILES.values():
        assert m.fixed_symbols(profile) == {**profile_symbols(profile), **m.symbols()}


def test_bad_option_is_an_error_at_its_position():
    with pytest.raises(CustomLitError, match="option 'diffuse' must be one of lambert, kajiya") as exc:
        _resolve("diffuse: kajia")
    assert exc.value.pos.file == "hair-test.yaml" and exc.value.pos.line == 3
    assert "kajiya" in str(exc.value.hint)


def test_every_models_feature_keywords_are_feature_specs():
    for spec in MODELS.values():
        for kw in spec.feature_keywords:
            assert isinstance(FEATURES[kw], FeatureSpec), (spec.name, kw)
    assert toggle_property_name("_MICRO_SHADOW") == FEATURES["_MICRO_SHADOW"].property == "_MicroShadow"
    assert [p.name for p in feature_properties()] == [p.name for f in FEATURES.values() for p in f.properties]


def test_a_new_model_is_one_spec_in_the_registry(monkeypatch, run_cli, write, tmp_path):
    """docs/extending.md's claim: a model is its subset modules plus one ModelSpec; nothing in ir/,
    targets/, render/ or the CLI names models. A copy of lit under another name (monkeypatched
    into MODELS) builds, probes and is listed with no other edit."""
    import customlit

    spec = dataclasses.replace(MODELS["lit"], name="lit_copy", title="LitCopy", doc="URP Lit, registered twice.")
    monkeypatch.setitem(MODELS, spec.name, spec)
    text = (ROOT / "graphs" / "lit.yaml").read_text().replace("lighting: {model: lit}", "lighting: {model: lit_copy}")
    assert "model: lit_copy" in text
    copy, orig = write("copy/Lit.yaml", text), write("orig/Lit.yaml", (ROOT / "graphs" / "lit.yaml").read_text())
    for graph, out in ((copy, tmp_path / "out_copy"), (orig, tmp_path / "out_orig")):
        code, _, err = run_cli("build", graph, "--out", out)
        assert code == 0, err
    include = (tmp_path / "out_copy" / "LitCopyLighting.hlsl").read_text()
    assert include.splitlines()[0].startswith("// LitCopyLighting.hlsl: the 'lit_copy' lighting model")
    body = include.split("#define CUSTOMLIT_LITCOPYLIGHTING_HLSL\n", 1)[1]
    assert body.replace("CUSTOMLIT_LITCOPYLIGHTING_HLSL", "CUSTOMLIT_LITLIGHTING_HLSL") == \
        (tmp_path / "out_orig" / "LitLighting.hlsl").read_text().split("#define CUSTOMLIT_LITLIGHTING_HLSL\n", 1)[1]
    assert '#include "LitCopyLighting.hlsl"' in (tmp_path / "out_copy" / "Lit.shader").read_text()
    code, out, _ = run_cli("schema")
    assert code == 0 and "  lit_copy: URP Lit, registered twice." in out
    rng = np.random.default_rng(5)
    n = 256
    samples = {k: v / np.linalg.norm(v, axis=1, keepdims=True) for k, v in
               (("N", rng.normal(size=(n, 3))), ("V", rng.normal(size=(n, 3))), ("L", rng.normal(size=(n, 3))))}
    samples.update(light_color=np.ones((n, 3)), Smoothness=rng.uniform(0, 1, n))
    np.testing.assert_array_equal(customlit.probe(str(copy), samples), customlit.probe(str(orig), samples))
