"""Model data textures end to end, with a small test model whose direct term is a texture read:
the library declares the texture, the URP target declares the property, ``build`` ships the
file, and the probe reads the texels the PNG holds (bilinear, clamped, no mipmaps)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from customlit.defs import models
from customlit.defs.models import ModelSpec, ModelTexture, TextureData
from customlit.models.png16 import decode_png16, encode_png16

W, H = 8, 4


def demo_pixels() -> np.ndarray:
    """A table whose texels are all different: red grows along x, green along y (top row high)."""
    x = np.arange(W)[None, :]
    y = np.arange(H)[:, None]
    red = (x * 8000 + 1000) * np.ones((H, 1), int)
    green = ((H - 1 - y) * 15000 + 500) * np.ones((1, W), int)
    blue = (x * 97 + y * 1301) % 65536
    return np.stack([red, green, blue], axis=-1).astype(np.uint16)


def make_demo(options: dict) -> TextureData:
    return TextureData("DemoLUT_8x4.png", encode_png16(demo_pixels(), {"what": "test table"}), W, H)


DEMO_HLSL = """
struct CL_ModelData { half3 albedo; };
CL_ModelData CL_ModelSetup(CustomLitSurface s, InputData inputData)
{ CL_ModelData m; m.albedo = s.BaseColor; return m; }
half3 CL_ModelDirect(CL_ModelData m, CustomLitSurface s, Light light, InputData inputData)
{
#if defined(CL_DEMO_TABLE_LUT)
    return SAMPLE_TEXTURE2D(_DemoLUT, sampler_DemoLUT, m.albedo.xy).rgb;
#else
    return m.albedo;
#endif
}
half3 CL_ModelIndirect(CL_ModelData m, CustomLitSurface s, InputData inputData, half occlusion)
{ return m.albedo * 0.0; }
"""

GRAPH = """customlit: 1
shader: Test/Demo
lighting: {{model: demo, options: {{table: {table}}}}}
inputs:
  BaseColor: "float3(0.5, 0.5, 0.5)"
"""


@pytest.fixture
def demo_model(monkeypatch):
    from customlit.ir import library

    spec = ModelSpec(
        name="demo", title="Demo", doc="test model: the direct term is a table read",
        ports=models.COMMON_PORTS + models.SURFACE_PORTS, modules=("common.hlsl", "demo.hlsl", "lightloop.hlsl"),
        options=(models.OptionSpec("table", ("lut", "none"), "lut", "read the table or not"),),
        textures=(ModelTexture("_DemoLUT", "Demo LUT", "CL_DEMO_TABLE_LUT", f"{__name__}:make_demo",
                               "an 8x4 table of distinct texels"),))
    monkeypatch.setitem(models.MODELS, "demo", spec)
    real = library.load_library_module

    def load(package, name, shown=None):
        if name == "demo.hlsl":
            from customlit.lang.parser import parse_module

            return parse_module(DEMO_HLSL, "demo.hlsl")
        return real(package, name, shown)

    monkeypatch.setattr(library, "load_library_module", load)
    library._checked_library.cache_clear()
    yield spec
    library._checked_library.cache_clear()


def _compiled(write, table="lut"):
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph

    return compile_graph(load_graph(str(write(f"demo_{table}.yaml", GRAPH.format(table=table)))), "urp17")


def test_png16_round_trip_is_exact_and_deterministic():
    px = demo_pixels()
    data = encode_png16(px, {"a": "b"})
    back, text = decode_png16(data)
    assert np.array_equal(back, px) and text == {"a": "b"}
    assert encode_png16(px, {"a": "b"}) == data
    # A real PNG: Pillow opens it with the right size.
    import io

    from PIL import Image

    with Image.open(io.BytesIO(data)) as im:
        assert im.size == (W, H)


def test_texture_declared_and_shipped(demo_model, write, tmp_path, run_cli):
    from customlit.targets.urp import urp_output

    cg = _compiled(write)
    assert [t.name for t in cg.model.textures()] == ["_DemoLUT"]
    assert cg.shipped_textures() == [("_DemoLUT", "Textures/DemoLUT_8x4.png")]
    out = urp_output(cg)
    assert '[NoScaleOffset] _DemoLUT("Demo LUT", 2D) = "white" {}' in out.shader
    assert "TEXTURE2D(_DemoLUT);" in out.shader and "SAMPLER(sampler_DemoLUT);" in out.shader
    assert "TEXTURE2D(_DemoLUT)" not in out.include  # declared once, by the .shader
    assert "SAMPLE_TEXTURE2D(_DemoLUT, sampler_DemoLUT" in out.include
    code, stdout, _err = run_cli("build", str(tmp_path / "demo_lut.yaml"), "--out", str(tmp_path / "out"))
    assert code == 0, stdout
    shipped = (tmp_path / "out" / "Textures" / "DemoLUT_8x4.png").read_bytes()
    assert shipped == make_demo({}).png


def test_texture_not_used_when_option_says_so(demo_model, write):
    from customlit.targets.urp import urp_output

    cg = _compiled(write, "none")
    assert cg.model.textures() == [] and cg.shipped_textures() == []
    assert "_DemoLUT" not in urp_output(cg).shader


def test_probe_reads_the_png_texels_bilinear_and_clamped(demo_model, write):
    from customlit import probe

    cg = _compiled(write)
    px = demo_pixels()[::-1].astype(np.float64) / 65535.0  # row 0 = v of 0 (bottom), as GL and Unity
    # Texel centres, midpoints between them, and coordinates outside [0, 1] (clamped).
    us = np.concatenate([(np.arange(W) + 0.5) / W, np.arange(1, W) / W, [-0.3, 1.7]])
    vs = np.concatenate([(np.arange(H) + 0.5) / H, np.arange(1, H) / H, [-0.2, 1.4]])
    uu, vv = np.meshgrid(us, vs)
    uu, vv = uu.ravel(), vv.ravel()
    n = uu.size
    z = np.tile([[0.0, 0.0, 1.0]], (n, 1))
    out = probe(cg, {"N": z, "V": z, "L": z, "light_color": np.ones((n, 3)),
                     "BaseColor": np.stack([uu, vv, np.zeros(n)], axis=1)})

    def bilinear(u, v):
        x = np.clip(u * W - 0.5, 0, W - 1)
        y = np.clip(v * H - 0.5, 0, H - 1)
        x0, y0 = np.floor(x).astype(int), np.floor(y).astype(int)
        x1, y1 = np.minimum(x0 + 1, W - 1), np.minimum(y0 + 1, H - 1)
        fx, fy = (x - x0)[:, None], (y - y0)[:, None]
        return (px[y0, x0] * (1 - fx) * (1 - fy) + px[y0, x1] * fx * (1 - fy)
                + px[y1, x0] * (1 - fx) * fy + px[y1, x1] * fx * fy)

    want = bilinear(uu, vv)
    # llvmpipe filters with 8 bits of sub-texel weight: 1/256 of the largest neighbour step.
    step = np.abs(np.diff(px, axis=0)).max() + np.abs(np.diff(px, axis=1)).max()
    assert np.abs(out - want).max() < step / 256 + 1e-6
    centres = (np.isin(uu, (np.arange(W) + 0.5) / W)) & (np.isin(vv, (np.arange(H) + 0.5) / H))
    assert np.abs(out[centres] - want[centres]).max() < 1e-6  # texel centres: the stored values exactly


def test_spec_is_frozen_data():
    tex = ModelTexture("_X", "X", None, "m:f", "doc")
    with pytest.raises(dataclasses.FrozenInstanceError):
        tex.name = "_Y"  # type: ignore[misc]


def test_when_takes_a_symbol_its_negation_or_a_conjunction():
    """``ModelTexture.when``: ``SYM``, ``!SYM`` or terms joined by ``&`` (all must hold); unknown
    symbols are false (cloth's table: ``CL_CLOTH_ENV_TABLE & !CL_CLOTH_SHEEN_ZELTNER``)."""
    from customlit.models.textures import texture_used

    def used(when: str | None, **symbols: bool) -> bool:
        return texture_used(ModelTexture("_T", "T", when, "m:f", ""), symbols)

    assert used(None) and used("A", A=True) and not used("A") and used("!A") and not used("!A", A=True)
    assert used("A & !B", A=True) and not used("A & !B", A=True, B=True) and not used("A & !B", B=False)
    assert used("A&B", A=True, B=True) and not used(" A & B ", A=True)
