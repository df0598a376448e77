"""Issue 21 item 2, the rest: ``precision: half`` properties (a half cbuffer member, rounded to
binary16 on upload in a half run), ``watch --precision half`` and ``check --execute --precision
half``."""

from __future__ import annotations

import numpy as np
import pytest

from conftest import ROOT

SPHERE = str(ROOT / "scenes" / "sphere.yaml")
TINT, GAIN = (0.1234, 0.2345, 0.3456, 1.0), 0.7
GRAPH = f"""customlit: 1
shader: CustomLit/HalfTint
lighting: {{model: unlit}}
properties:
  _Tint: {{type: color, precision: half, default: [{", ".join(map(str, TINT))}]}}
  _Gain: {{type: float, precision: half, default: {GAIN}}}
  _Scale: {{type: float, default: 1.0}}
inputs:
  BaseColor: "_Tint.rgb * _Gain * _Scale"
"""


def _f16(x) -> np.ndarray:
    return np.asarray(x, np.float32).astype(np.float16).astype(np.float32)


def test_half_property_declares_a_half_cbuffer_member(write, tmp_path, run_cli):
    graph = write("h.yaml", GRAPH)
    code, out, err = run_cli("build", graph, "--out", tmp_path / "out")
    assert code == 0, out + err
    shader = (tmp_path / "out" / "HalfTint.shader").read_text()
    assert "half4 _Tint;" in shader and "half _Gain;" in shader and "float _Scale;" in shader


@pytest.mark.parametrize("ptype", ["int", "toggle", "texture2d"])
def test_half_is_refused_on_properties_that_cannot_be_half(write, run_cli, ptype):
    graph = write("h.yaml", GRAPH.replace("_Scale: {type: float, default: 1.0}",
                                          f"_Bad: {{type: {ptype}, precision: half}}"))
    code, out, err = run_cli("check", graph, "--variants", "default", "--language", "glsl")
    row, line = next((i + 1, ln) for i, ln in enumerate(graph.read_text().splitlines()) if "_Bad" in ln)
    col = line.index("half") + 1
    assert code == 2 and "Traceback" not in err
    assert f"h.yaml:{row}:{col}: error: precision: half on {ptype} property '_Bad'" in err, err


def test_unknown_precision_is_a_positioned_error(write, run_cli):
    graph = write("h.yaml", GRAPH.replace("precision: half, default: 0.7", "precision: double, default: 0.7"))
    code, out, err = run_cli("check", graph, "--variants", "default", "--language", "glsl")
    assert code == 2 and "h.yaml:6:35: error" in err and "double" in err and "half" in err, err


def _render(graph, precision: str):
    from customlit.render.preview import Renderer, render_graph
    from customlit.render.scene_yaml import load_scene

    renderer = Renderer(load_scene(SPHERE), (16, 16))
    renderer.precision = precision
    frame = render_graph(str(graph), SPHERE, (16, 16), renderer=renderer)
    progs = [p for k, p in renderer._programs.items() if k[1] == "ForwardLit" and "_Tint" in p]
    values = [{n: prog[n].value for n in ("_Tint", "_Gain", "_Scale")} for prog in progs]
    assert values and all(v == values[0] for v in values)
    return frame.hdr, values[0]


def test_half_properties_are_rounded_to_binary16_on_upload_in_a_half_run(write):
    graph = write("h.yaml", GRAPH)
    _, single = _render(graph, "float")
    hdr, half = _render(graph, "half")
    np.testing.assert_array_equal(np.float32(single["_Tint"]), np.float32(TINT))
    assert np.float32(single["_Gain"]) == np.float32(GAIN)
    np.testing.assert_array_equal(np.float32(half["_Tint"]), _f16(TINT))  # bit for bit binary16
    assert np.float32(half["_Gain"]) == _f16(GAIN)
    assert np.float32(half["_Scale"]) == np.float32(1.0)  # a float property is uploaded as given
    assert not np.array_equal(_f16(TINT), np.float32(TINT))
    # What the GPU computes from the rounded members: half(Tint * Gain), then the float _Scale.
    centre = hdr[8, 8]
    want = _f16(_f16(TINT[:3]) * _f16(GAIN))
    np.testing.assert_allclose(centre, want, rtol=0, atol=0)


def test_watch_takes_precision_half(run_cli, tmp_path):
    from PIL import Image

    lit = str(ROOT / "graphs" / "lit.yaml")
    for precision in ("float", "half"):
        code, out, err = run_cli("watch", lit, "--scene", SPHERE, "--out", tmp_path / f"w_{precision}.png",
                                 "--size", 32, 32, "--renders", 1, "--precision", precision)
        assert code == 0 and "rendered" in out, out + err
    code, out, err = run_cli("preview", lit, "--scene", SPHERE, "--out", tmp_path / "p_half.png",
                             "--size", 32, 32, "--precision", "half")
    assert code == 0, out + err
    images = {k: np.asarray(Image.open(tmp_path / f"{k}.png")) for k in ("w_float", "w_half", "p_half")}
    np.testing.assert_array_equal(images["w_half"], images["p_half"])
    assert not np.array_equal(images["w_half"], images["w_float"])


def test_check_execute_in_half_reports_the_error_against_float(run_cli):
    code, out, err = run_cli("check", str(ROOT / "graphs" / "lit.yaml"), "--variants", "default", "--execute",
                             "--scene", SPHERE, "--size", 24, 24, "--precision", "half", "--language", "glsl")
    assert code == 0, out + err
    line = next(ln for ln in out.splitlines() if "execute ForwardLit [default] in half" in ln)
    rel = float(line.split("max relative difference to float ")[1].split(",")[0])
    assert 1e-4 < rel < 2e-2 and line.endswith("finite"), line  # half's error, not float's agreement
    assert "0 variants turn NaN or Inf in half" in out


def test_check_execute_in_half_fails_on_a_pixel_only_half_makes_infinite():
    from customlit.render.half_execute import HalfExecution, compare_half

    single = np.ones((2, 2, 3), np.float32)
    half = single.copy()
    half[0, 1, 2] = np.inf
    max_rel, _p999, broken = compare_half(single, half)
    assert broken == 1 and max_rel == 0.0
    assert HalfExecution(frozenset(), max_rel, 0.0, broken, 4).verdict == "NON-FINITE"
