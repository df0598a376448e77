"""One material per run, shared by ``probe``, ``preview``, ``watch`` and the Python API
(``render/material.py``): the probe starts from the material's keyword defaults, as the preview
does, and ``--variant KW=on|off`` / ``--set NAME=VALUE`` change it the same way everywhere,
checked numerically against the numpy references; bad names and values are positioned errors
with exit code 2."""

from __future__ import annotations

import numpy as np
import pytest
from probe_tolerance import LIT_TOLERANCE, assert_probe_matches

import customlit
from conftest import ROOT
from customlit.reference.hair_karis import micro_shadow
from customlit.reference.lit import lit_direct

# Lit with the micro shadow on by default (as graphs/hair.yaml has it).
MICRO = """customlit: 1
shader: CustomLit/Micro
lighting: {model: lit}
keywords:
  _MICRO_SHADOW: {kind: shader_feature, scope: local, stage: fragment, default: on}
"""

# A custom model whose light function reads properties and tests keywords: a gain, a toggle's
# keyword, an enum and a texture, each visible in the probe's number.
CUSTOM = """customlit: 1
shader: CustomLit/Knobs
lighting:
  model: custom
  light:
    body: |
      half NoL = saturate(dot(N, light.direction));
      half3 c = BaseColor * NoL * _Gain;
      #if defined(_DOUBLE)
      c = c * 2.0;
      #endif
      #if defined(_MODE_HALF)
      c = c * 0.5;
      #endif
      c = c * SAMPLE_TEXTURE2D_LOD(_Ramp, sampler_Ramp, float2(0.5, 0.5), 0.0).rgb;
      return c * light.color * light.distanceAttenuation;
  indirect:
    body: |
      return BaseColor * bakedGI * occlusion;
properties:
  _Gain:   {type: range, range: [0, 4], default: 1.5}
  _Double: {type: toggle, keyword: _DOUBLE, default: true}
  _Ramp:   {type: texture2d, default: white, attributes: [Linear]}
keywords:
  _MODE: {kind: shader_feature, entries: [FULL, HALF], default: FULL}
"""


def _unit(a):
    return a / np.linalg.norm(a, axis=-1, keepdims=True)


def _samples(n: int = 4000, seed: int = 16) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    N = _unit(rng.normal(size=(n, 3)))
    V = _unit(rng.normal(size=(n, 3)))
    V = np.where((V * N).sum(1, keepdims=True) < 0, -V, V)
    return {"N": N, "V": V, "L": _unit(rng.normal(size=(n, 3))), "light_color": rng.uniform(0.2, 3.0, (n, 3)),
            "BaseColor": rng.uniform(0, 1, (n, 3)), "Metallic": rng.uniform(0, 1, n),
            "Smoothness": rng.uniform(0, 1, n), "Occlusion": rng.uniform(0, 1, n)}


def _lit(s, strength: float | None):
    want = lit_direct(s["N"], s["V"], s["L"], s["light_color"], np.ones(len(s["N"])), s["BaseColor"],
                      s["Metallic"], s["Smoothness"])
    if strength is None:
        return want
    nol = np.clip((s["N"] * s["L"]).sum(1), 0.0, 1.0)
    return want * micro_shadow(nol, s["Occlusion"], strength)[:, None]


def _custom(s, gain=1.5, double=True, half=False, ramp=1.0):
    nol = np.clip((s["N"] * s["L"]).sum(1), 0.0, 1.0)[:, None]
    return s["BaseColor"] * nol * gain * (2.0 if double else 1.0) * (0.5 if half else 1.0) * ramp * s["light_color"]


# ---- The probe's material: defaults, --variant, --set ---------------------------------------


def test_the_probe_runs_the_material_keyword_defaults(write):
    g = str(write("micro.yaml", MICRO))
    s = _samples()
    assert_probe_matches(customlit.probe(g, s), _lit(s, 1.0), LIT_TOLERANCE)  # on by default, as the preview draws it
    assert_probe_matches(customlit.probe(g, s, variant={"_MICRO_SHADOW": False}), _lit(s, None), LIT_TOLERANCE)
    assert_probe_matches(customlit.probe(g, s, variant=["_MICRO_SHADOW=off"]), _lit(s, None), LIT_TOLERANCE)
    assert_probe_matches(customlit.probe(g, s, material={"_MicroShadowStrength": 0.5}), _lit(s, 0.5), LIT_TOLERANCE)
    assert_probe_matches(customlit.probe(g, s, material={"_MicroShadow": "off"}), _lit(s, None),  # its toggle
                         LIT_TOLERANCE)
    # A graph without the keyword keeps the old default (off) unless asked.
    plain = str(write("plain.yaml", MICRO.split("keywords:")[0]))
    assert_probe_matches(customlit.probe(plain, s), _lit(s, None), LIT_TOLERANCE)


def test_the_probe_sets_graph_properties_keywords_enums_and_textures(write, tmp_path):
    from PIL import Image

    g = str(write("knobs.yaml", CUSTOM))
    s = {k: v for k, v in _samples().items() if k in ("N", "V", "L", "light_color", "BaseColor")}
    # The material's defaults: _Gain 1.5, _DOUBLE on, _MODE_FULL, a white ramp.
    assert_probe_matches(customlit.probe(g, s), _custom(s), LIT_TOLERANCE)
    assert_probe_matches(customlit.probe(g, s, material={"_Gain": 0.25}), _custom(s, gain=0.25), LIT_TOLERANCE)
    assert_probe_matches(customlit.probe(g, s, material=["_Gain=0.25", "_Double=off"]),
                         _custom(s, gain=0.25, double=False), LIT_TOLERANCE)
    assert_probe_matches(customlit.probe(g, s, variant={"_DOUBLE": False}), _custom(s, double=False), LIT_TOLERANCE)
    assert_probe_matches(customlit.probe(g, s, material={"_Mode": "HALF"}), _custom(s, half=True), LIT_TOLERANCE)
    assert_probe_matches(customlit.probe(g, s, variant=["_MODE_HALF=on"]), _custom(s, half=True), LIT_TOLERANCE)
    Image.new("RGB", (4, 4), (51, 51, 51)).save(tmp_path / "grey.png")
    assert_probe_matches(customlit.probe(g, s, material={"_Ramp": str(tmp_path / "grey.png")}), _custom(s, ramp=0.2),
                         LIT_TOLERANCE)


def test_the_probe_command_takes_variant_and_set(run_cli, write, tmp_path):
    g = write("micro.yaml", MICRO)
    s = _samples(1000)
    np.savez(tmp_path / "in.npz", **{k: s[k] for k in ("N", "V", "L", "light_color", "BaseColor", "Metallic",
                                                       "Smoothness", "Occlusion")})
    runs = [((), 1.0), (("--variant", "_MICRO_SHADOW=off"), None), (("--set", "_MicroShadowStrength=0.25"), 0.25)]
    for i, (extra, strength) in enumerate(runs):
        code, out, err = run_cli("probe", g, "--inputs", tmp_path / "in.npz", "--out", tmp_path / f"{i}.npy", *extra)
        assert code == 0, err
        assert_probe_matches(np.load(tmp_path / f"{i}.npy"), _lit(s, strength), LIT_TOLERANCE)


# ---- The preview: --set is the material a graph with that default draws ----------------------


def _frame(graph, scene, material=None, variant=None):
    from customlit.render.preview import render_graph

    return render_graph(str(graph), str(scene), (48, 48), overrides=variant, material=material).hdr


def test_preview_set_draws_what_a_graph_with_that_default_draws(write, tmp_path):
    from PIL import Image

    scene = ROOT / "scenes" / "sphere.yaml"
    g = write("knobs.yaml", CUSTOM)
    Image.new("RGB", (4, 4), (51, 102, 204)).save(tmp_path / "ramp.png")
    changed = CUSTOM.replace("default: 1.5", "default: 0.5").replace("default: true", "default: false") \
        .replace("default: FULL", "default: HALF").replace("default: white, attributes: [Linear]",
                                                           "file: ramp.png, attributes: [Linear]")
    want = _frame(write("changed.yaml", changed), scene)
    got = _frame(g, scene, material={"_Gain": 0.5, "_Double": False, "_Mode": "HALF", "_Ramp": tmp_path / "ramp.png"})
    assert np.array_equal(got, want)
    assert not np.array_equal(_frame(g, scene), want)  # the defaults really differ
    lit = ROOT / "graphs" / "lit.yaml"
    red = _frame(lit, scene, material={"_BaseColor": "0.8,0.1,0.1,1"})
    text = lit.read_text()
    assert "_BaseColor" in text
    import re

    recoloured = re.sub(r"(_BaseColor:\s*\{[^}]*default:\s*)\[[^\]]*\]", r"\g<1>[0.8, 0.1, 0.1, 1]", text)
    assert recoloured != text
    assert np.array_equal(red, _frame(write("red.yaml", recoloured), scene))


def test_preview_and_watch_commands_take_set(run_cli, write, tmp_path):
    g = write("knobs.yaml", CUSTOM)
    scene = ROOT / "scenes" / "sphere.yaml"
    for cmd in ("preview", "watch"):
        extra = ("--renders", 1) if cmd == "watch" else ()
        code, out, err = run_cli(cmd, g, "--scene", scene, "--out", tmp_path / f"{cmd}.png", "--size", 24, 24,
                                 "--set", "_Gain=0.5", "--set", "_Mode=HALF", "--variant", "_DOUBLE=off", *extra)
        assert code == 0, out + err
        assert (tmp_path / f"{cmd}.png").exists()


# ---- Errors: positioned, exit code 2, naming the property and the form -----------------------

BAD = [
    (("--set", "_Gian=1"), ["no property '_Gian'", "did you mean '_Gain'", "possible: ", "_Mode"]),
    (("--set", "_Gain=5"), ["outside the property's range [0, 4]"]),
    (("--set", "_Gain=fast"), ["_Gain is a range property", "a number in [0, 4]"]),
    (("--set", "_Double=maybe"), ["_Double is a toggle property", "on or off"]),
    (("--set", "_Mode=THIRD"), ["_Mode is an enum property", "one of its entries: FULL, HALF"]),
    (("--set", "_Ramp=missing.png"), ["no such image file", "texture"]),
    (("--set", "_Gain"), ["--set takes NAME=VALUE"]),
    (("--variant", "_DUBLE=on"), ["unknown keyword '_DUBLE'", "possible: ", "_DOUBLE"]),
    (("--variant", "_DOUBLE=off", "--set", "_Double=on"), ["switch _DOUBLE the other way"]),
]


@pytest.mark.parametrize("cmd", ["probe", "preview", "watch"])
@pytest.mark.parametrize("args, words", BAD, ids=[a[1] for a, _w in BAD])
def test_bad_variant_and_set_are_command_line_errors(run_cli, write, tmp_path, cmd, args, words):
    g = write("knobs.yaml", CUSTOM)
    if cmd == "probe":
        s = _samples(4)
        np.savez(tmp_path / "in.npz", **{k: s[k] for k in ("N", "V", "L", "light_color")})
        head = ("probe", g, "--inputs", tmp_path / "in.npz", "--out", tmp_path / "o.npy")
    else:
        head = (cmd, g, "--scene", ROOT / "scenes" / "sphere.yaml", "--out", tmp_path / "o.png", "--size", 8, 8)
        head += ("--renders", 1) if cmd == "watch" else ()
    code, out, err = run_cli(*head, *args)
    text = out + err
    if cmd == "watch":  # watch prints the error and waits for the next save
        assert code == 0 and "Traceback" not in text
    else:
        assert code == 2 and "Traceback" not in text
    assert "<command line>:1:1: error: " in text, text
    for w in words:
        assert w in text, (w, text)
    assert not (tmp_path / "o.png").exists() and not (tmp_path / "o.npy").exists()


def test_the_probe_refuses_pipeline_keywords_it_does_not_draw(write):
    from customlit.errors import CustomLitError

    with pytest.raises(CustomLitError, match="the probe does not emulate URP's keyword _MAIN_LIGHT_SHADOWS"):
        customlit.probe(str(write("micro.yaml", MICRO)), _samples(4), variant={"_MAIN_LIGHT_SHADOWS": True})


def test_a_contact_sheet_sets_each_graph_what_it_declares(run_cli, tmp_path):
    """--set on a sheet reaches the graphs that declare the property; a name none declares is an
    error listing every graph's properties."""
    graphs = (ROOT / "graphs" / "lit.yaml", ROOT / "graphs" / "hair.yaml")
    head = ("preview", "--sheet", *graphs, "--scene", ROOT / "scenes" / "sphere.yaml", "--size", 16, 16)
    code, out, err = run_cli(*head, "--out", tmp_path / "a.png", "--set", "_NormalScale=0.5")  # hair's only
    assert code == 0, out + err
    code, out, err = run_cli(*head, "--out", tmp_path / "b.png", "--set", "_Nope=1")
    assert code == 2 and "no property '_Nope'" in err and "_Metallic" in err and "_NormalScale" in err
