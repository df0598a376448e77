"""Everything about a lighting model lives in ``lighting/`` (issue 10 item 3): its spec
(models.py), option resolution and symbols (resolve.py) and its feature keywords (features.py)."""

from __future__ import annotations

import pytest

from customlit.errors import CustomLitError
from customlit.graph.loader import load_graph_text
from customlit.lighting.features import FEATURES, FeatureSpec, feature_properties, toggle_property_name
from customlit.lighting.models import MODELS
from customlit.lighting.resolve import ResolvedModel, resolve_model
from customlit.targets.urp_profiles import PROFILES, profile_symbols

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
    for name in PROFILES:
        assert m.fixed_symbols(name) == {**profile_symbols(name), **m.symbols()}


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
