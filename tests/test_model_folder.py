"""A lighting model is one record plus one folder: a ``ModelSpec`` registered in ``MODELS`` whose
``package`` holds its HLSL and its table generator builds, ships its table and probes, with no
other file edited (as ``tests/test_profiles.py`` shows for a URP profile)."""

from __future__ import annotations

import dataclasses
import textwrap

import numpy as np
import pytest

import customlit
from customlit.defs.models import COMMON_PORTS, MODELS, SURFACE_PORTS, ModelSpec, ModelTexture

RAMP_WIDTH = 16

MODEL_HLSL = """\
// A throwaway model: the light's N.L looked up in the model's own ramp table.
struct CL_ModelData
{
    half unused;
};

CL_ModelData CL_ModelSetup(CustomLitSurface s, InputData inputData)
{
    CL_ModelData m;
    m.unused = 0.0;
    return m;
}

half3 CL_ModelDirect(CL_ModelData m, CustomLitSurface s, Light light, InputData inputData)
{
    half NdotL = saturate(dot(inputData.normalWS, light.direction));
    float2 uv = float2(NdotL * (1.0 - _ToyRamp_TexelSize.x) + 0.5 * _ToyRamp_TexelSize.x, 0.5);
    half ramp = SAMPLE_TEXTURE2D_LOD(_ToyRamp, sampler_ToyRamp, uv, 0.0).r;
    return s.BaseColor * ramp * light.color * (light.distanceAttenuation * light.shadowAttenuation);
}

half3 CL_ModelIndirect(CL_ModelData m, CustomLitSurface s, InputData inputData, half occlusion)
{
    return inputData.bakedGI * s.BaseColor * occlusion;
}
"""

TABLE_PY = f"""\
import numpy as np

from customlit.defs.models import TextureData
from customlit.models.png16 import encode_png16


def make(options):
    # A step ramp: dark below N.L = 0.5, lit above (a toon band), one row.
    x = np.linspace(0.0, 1.0, {RAMP_WIDTH})
    value = np.where(x < 0.5, 0.25, 1.0)
    pixels = np.round(np.repeat(value[None, :, None], 3, axis=2) * 65535).astype(np.uint16)
    return TextureData("ToyRamp_{RAMP_WIDTH}x1.png", encode_png16(pixels), {RAMP_WIDTH}, 1)
"""

GRAPH = """\
customlit: 1
shader: Test/Toy
name: Toy
lighting: {model: toy}
inputs:
  BaseColor: float3(0.8, 0.6, 0.4)
"""


@pytest.fixture
def toy_model(tmp_path, monkeypatch):
    folder = tmp_path / "toy_model_pkg"
    folder.mkdir()
    (folder / "__init__.py").write_text("", encoding="utf-8")
    (folder / "model.hlsl").write_text(MODEL_HLSL, encoding="utf-8")
    (folder / "table.py").write_text(textwrap.dedent(TABLE_PY), encoding="utf-8")
    monkeypatch.syspath_prepend(str(tmp_path))
    spec = ModelSpec(
        name="toy", title="Toy", doc="a step ramp over N.L (a test's model)",
        ports=COMMON_PORTS + SURFACE_PORTS,
        modules=("common.hlsl", "model.hlsl", "lightloop.hlsl"),
        textures=(ModelTexture("_ToyRamp", "Toy ramp", None, "toy_model_pkg.table:make",
                               "the ramp over N.L; linear 16-bit, bilinear, clamp"),),
        package="toy_model_pkg",
    )
    monkeypatch.setitem(MODELS, "toy", spec)
    return spec


def test_a_registered_model_folder_builds_ships_its_table_and_probes(toy_model, tmp_path):
    graph = tmp_path / "toy.yaml"
    graph.write_text(GRAPH, encoding="utf-8")
    out = tmp_path / "out"
    result = customlit.build(graph, out)
    include = (out / "ToyLighting.hlsl").read_text(encoding="utf-8")
    shader = (out / "Toy.shader").read_text(encoding="utf-8")
    assert "_ToyRamp" in include and "_ToyRamp" in shader
    assert (out / "Textures" / f"ToyRamp_{RAMP_WIDTH}x1.png").is_file()
    assert not result.warnings

    # The GPU runs the model's own code and reads its table: a light at N.L = 0.8 falls on the lit
    # step, one at N.L = 0.2 on the dark one.
    n_dot_l = np.array([0.8, 0.2])
    light = np.stack([np.sqrt(1.0 - n_dot_l ** 2), np.zeros(2), n_dot_l], axis=1)
    z = np.tile([0.0, 0.0, 1.0], (2, 1))
    color = np.tile([0.8, 0.6, 0.4], (2, 1))
    got = customlit.probe(str(graph), {"N": z, "V": z, "L": light, "light_color": np.ones((2, 3)),
                                       "attenuation": np.ones(2), "BaseColor": color})
    np.testing.assert_allclose(got, color * np.array([[1.0], [0.25]]), rtol=1e-3, atol=1e-4)


def test_the_folder_is_where_the_models_own_modules_come_from(toy_model):
    from customlit.ir.library import module_package

    assert module_package(toy_model, "model.hlsl") == "toy_model_pkg"
    assert module_package(toy_model, "lightloop.hlsl") == "customlit.models"
    shipped = dataclasses.replace(MODELS["lit"])
    assert module_package(shipped, "lit.hlsl") == "customlit.models.lit"
