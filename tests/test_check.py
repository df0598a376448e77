"""`customlit check` compiles every sample graph with real compilers: the default variant and
a pairwise covering set of the forward keywords, in GLSL (glslang + GL driver) and HLSL
(glslang's HLSL front end against the URP stub)."""

from __future__ import annotations

import re

import pytest

from conftest import GRAPHS


@pytest.mark.parametrize("mode", ["default", "pairwise"])
def test_check_passes_on_every_sample_graph(run_cli, mode):
    code, out, err = run_cli("check", *GRAPHS, "--variants", mode)
    last = out.strip().splitlines()[-1]
    m = re.match(r"^(\d+) variants compiled, (\d+) failed$", last)
    assert m, out + err
    assert int(m.group(2)) == 0, out
    assert code == 0
    assert int(m.group(1)) >= len(GRAPHS) * 5 * 2  # every pass, both languages


def test_check_reports_a_broken_variant(run_cli, write, monkeypatch):
    # Sabotage the lighting include under one keyword: check must name that variant and fail.
    import customlit.targets.urp as urp

    real = urp.lighting_include

    def broken(cg):
        return real(cg).replace("half3 CalculateLighting(", "#if defined(LIGHTMAP_ON)\n#error sabotaged\n#endif\n"
                                "half3 CalculateLighting(", 1)

    monkeypatch.setattr(urp, "lighting_include", broken)
    lit = next(g for g in GRAPHS if g.name == "lit.yaml")
    code, out, _ = run_cli("check", lit, "--variants", "pairwise", "--language", "hlsl")
    assert code == 1
    assert "LIGHTMAP_ON" in out and "sabotaged" in out
    assert re.search(r"\d+ variants compiled, [1-9]\d* failed$", out.strip())


@pytest.mark.parametrize("profile", ["urp14", "urp17.1"])
def test_hlsl_compiles_for_every_profile(run_cli, profile):
    code, out, _ = run_cli("check", *GRAPHS, "--variants", "each", "--profile", profile, "--language", "hlsl")
    assert code == 0, out
    assert out.strip().endswith(" 0 failed")
