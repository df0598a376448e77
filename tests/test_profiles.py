"""A URP profile is one record (issue 10 item 3): the CLI, the variants, the templates and the
library's specialisation all read it from ``defs/urp.PROFILES``, so a profile added
there (here a throwaway one, monkeypatched in) works everywhere without other edits."""

from __future__ import annotations

import dataclasses
import re

import pytest

from conftest import ROOT
from customlit.compile.pipeline import compile_graph, profile_passes
from customlit.defs import urp as up
from customlit.defs.urp import pipeline_keywords
from customlit.graph.loader import load_graph
from customlit.targets.urp import urp_output
from customlit.targets.variants import pass_keyword_lines, profile_keywords

LIT = ROOT / "graphs" / "lit.yaml"


def _without(pp: up.PassProfile, keyword: str) -> up.PassProfile:
    return dataclasses.replace(pp, keywords=tuple(k for k in pp.keywords if keyword not in k.values))


@pytest.fixture
def urp99(monkeypatch):
    """A future URP: 17.1's API (so the stub's version 171 compiles it) with light cookies gone
    from the forward pass and one more compile-time symbol."""
    base = up.URP17_1
    prof = dataclasses.replace(base, name="urp99", urp_version="99.0.0", unity_version="6000.9",
                               forward=_without(base.forward, "_LIGHT_COOKIES"),
                               symbols=("CL_URP99", *base.symbols))
    monkeypatch.setitem(up.PROFILES, prof.name, prof)
    return prof


def test_every_profile_maps_every_pass():
    for prof in up.PROFILES.values():
        assert [p.pass_name for p in prof.passes] == [s.name for s in profile_passes(prof)], prof.name
        for spec in profile_passes(prof):
            assert prof.pass_profile(spec.name).pass_name == spec.name
    with pytest.raises(KeyError, match="no pass 'GBuffer'"):
        up.URP17.pass_profile("GBuffer")


def test_profile_symbols_fix_every_profiles_symbol():
    every = {s for p in up.PROFILES.values() for s in p.symbols}
    for prof in up.PROFILES.values():
        fixed = up.profile_symbols(prof)
        assert set(fixed) == every
        assert {s for s, on in fixed.items() if on} == set(prof.symbols)
    assert up.profile_symbols(up.URP17_1)["CL_URP17"] is True  # 17.1 keeps 17.0's call forms


def test_cli_build_takes_a_new_profile(urp99, run_cli, tmp_path):
    code, _, err = run_cli("build", LIT, "--profile", "urp99", "--out", tmp_path / "new")
    assert code == 0, err
    code, _, err = run_cli("build", LIT, "--profile", "urp17.1", "--out", tmp_path / "old")
    assert code == 0, err
    new = (tmp_path / "new" / "Lit.shader").read_text()
    old = (tmp_path / "old" / "Lit.shader").read_text()
    assert new.splitlines()[0].endswith("(profile urp99). Edit the graph, not this file.")
    assert new.splitlines()[1].endswith("for profile urp99.")  # the build stamp (api.header_stamp)
    # Everything else is 17.1's output but for the forward line the record dropped.
    assert [ln for ln in new.splitlines()[2:]] == \
        [ln for ln in old.splitlines()[2:] if ln.strip() != "#pragma multi_compile_fragment _ _LIGHT_COOKIES"]
    assert "_LIGHT_COOKIES" in old and "_LIGHT_COOKIES" not in new
    new_include = (tmp_path / "new" / "LitLighting.hlsl").read_text().splitlines()
    old_include = (tmp_path / "old" / "LitLighting.hlsl").read_text().splitlines()
    assert new_include[0] == old_include[0] and new_include[2:] == old_include[2:]


def test_cli_variants_count_the_new_profile(urp99, run_cli):
    code, out, err = run_cli("variants", LIT, "--profile", "urp99")
    assert code == 0, err
    assert "profile urp99" in out
    cg = compile_graph(load_graph(str(LIT)), "urp99")
    old = compile_graph(load_graph(str(LIT)), "urp17.1")
    new_lines, old_lines = pass_keyword_lines(cg, "ForwardLit"), pass_keyword_lines(old, "ForwardLit")
    assert up.variant_count(new_lines) * 2 == up.variant_count(old_lines)
    forward = next(ln for ln in out.splitlines() if "ForwardLit" in ln)
    assert f"{up.variant_count(new_lines):,} variants" in forward
    assert "_LIGHT_COOKIES" not in profile_keywords(up.PROFILES["urp99"])
    assert "urp99" in pipeline_keywords()["_MAIN_LIGHT_SHADOWS"]


def test_unknown_profile_is_refused_by_the_cli(run_cli, tmp_path, capsys):
    code, _out, err = run_cli("build", LIT, "--profile", "urp99", "--out", tmp_path)
    assert code == 64  # a usage error (README's exit codes)
    assert "invalid choice: 'urp99'" in err


def test_the_library_is_specialised_by_the_records_symbols(monkeypatch):
    """The URP 17 SAMPLE_GI probe-volume form is selected by CL_URP17 alone: a record without
    the symbol gets the include without it, whatever its name."""
    plain = dataclasses.replace(up.URP17, name="urp17-no-apv", symbols=("CL_URP14",))
    monkeypatch.setitem(up.PROFILES, plain.name, plain)
    apv = urp_output(compile_graph(load_graph(str(LIT)), "urp17")).include
    no_apv = urp_output(compile_graph(load_graph(str(LIT)), plain.name)).include
    assert "GetAbsolutePositionWS" in apv and "GetAbsolutePositionWS" not in no_apv
    assert no_apv == urp_output(compile_graph(load_graph(str(LIT)), "urp14")).include


def test_sh_form_and_probe_occlusion_come_from_the_record(monkeypatch):
    """A record with URP 14's vertex SH macro gets URP 14's glue (no probeOcclusion field)."""
    old_sh = dataclasses.replace(up.URP17, name="urp17-old-sh", output_sh=up.URP14.output_sh)
    monkeypatch.setitem(up.PROFILES, old_sh.name, old_sh)
    shader = urp_output(compile_graph(load_graph(str(LIT)), old_sh.name)).shader
    assert "OUTPUT_SH(output.normalWS.xyz, output.vertexSH);" in shader
    assert "OUTPUT_SH4" not in shader and "probeOcclusion" not in shader.split("CL_FragmentInput")[0]
    new_sh = urp_output(compile_graph(load_graph(str(LIT)), "urp17")).shader
    assert "OUTPUT_SH4(vertexInput.positionWS, output.normalWS.xyz" in new_sh and "probeOcclusion" in new_sh


def test_check_compiles_a_new_profile_against_its_stub_version(urp99, run_cli):
    code, out, err = run_cli("check", LIT, "--profile", "urp99", "--variants", "default", "--language", "hlsl")
    assert code == 0, out + err
    assert out.strip().endswith("6 variants compiled, 0 failed")  # five passes and MotionVectors


def test_the_stub_version_header_accepts_exactly_the_profiles_versions():
    """The one file besides the record a new profile needs: the stub's Version.hlsl must accept its
    ``stub_version`` (and refuse what no profile has), or ``check`` fails for it with #error."""
    header = (ROOT / "templates" / "urp_stub" / "CustomLitStub" / "Version.hlsl").read_text()
    guard = next(ln for ln in header.splitlines() if ln.startswith("#if CUSTOMLIT_URP_VERSION !="))
    accepted = {int(v) for v in re.findall(r"CUSTOMLIT_URP_VERSION != (\d+)", guard)}
    assert accepted == {p.stub_version for p in up.PROFILES.values()}
