"""A blended graph is URP's Transparent surface type: its forward pass defines
``_SURFACE_TYPE_TRANSPARENT`` as Shader Graph's URP target does (before the includes, which read
it), in the .shader and in the preview's GLSL; the preview follows URP's main-light shadow rule
for it under screen-space shadows."""

from __future__ import annotations

import pytest

from conftest import ROOT
from customlit.compile.pipeline import compile_graph
from customlit.graph.loader import load_graph_text
from customlit.targets.glsl import glsl_programs
from customlit.targets.urp import urp_output

LIT_TEXT = (ROOT / "graphs" / "lit.yaml").read_text()


def graph_with_blend(blend: str, profile: str = "urp17"):
    text = LIT_TEXT.replace("lighting: {model: lit}\n", f"lighting: {{model: lit}}\nsurface: {{blend: {blend}}}\n")
    return compile_graph(load_graph_text(text, str(ROOT / "graphs" / f"lit_{blend}.yaml")), profile)


def passes_of(shader: str) -> dict[str, str]:
    out = {}
    for chunk in shader.split("Pass\n")[1:]:
        name = chunk.split('Name "', 1)[1].split('"', 1)[0]
        out[name] = chunk
    return out


@pytest.mark.parametrize("profile", ["urp14", "urp17", "urp17.1"])
@pytest.mark.parametrize("blend", ["alpha", "additive", "premultiply"])
def test_transparent_forward_pass_defines_the_surface_type_before_the_includes(blend, profile):
    passes = passes_of(urp_output(graph_with_blend(blend, profile)).shader)
    forward = passes["ForwardLit"]
    line = "#define _SURFACE_TYPE_TRANSPARENT 1"
    assert forward.count(line) == 1
    assert forward.index(line) < forward.index('#include "Packages/com.unity.render-pipelines.universal/'
                                               'ShaderLibrary/Core.hlsl"')
    # Shader Graph gives the define to the forward pass only.
    for name, body in passes.items():
        if name != "ForwardLit":
            assert "_SURFACE_TYPE_TRANSPARENT" not in body, name


def test_opaque_graph_has_no_surface_type_define():
    cg = graph_with_blend("opaque")
    assert "_SURFACE_TYPE_TRANSPARENT" not in urp_output(cg).shader
    assert "#define _SURFACE_TYPE_TRANSPARENT" not in glsl_programs(cg)["ForwardLit"].fragment


def test_transparent_glsl_defines_it_before_urp_derives_the_shadow_coord():
    progs = glsl_programs(graph_with_blend("alpha"))
    for stage in (progs["ForwardLit"].vertex, progs["ForwardLit"].fragment):
        assert stage.index("#define _SURFACE_TYPE_TRANSPARENT") < stage.index("#define MAIN_LIGHT_CALCULATE_SHADOWS")
    assert "_SURFACE_TYPE_TRANSPARENT" in progs["ForwardLit"].defines
    assert "#define _SURFACE_TYPE_TRANSPARENT" not in progs["ShadowCaster"].fragment


# ---- screen-space shadows: the water's own shadow, not the floor's ---------------------------

WATER_SCENE = """\
customlit_scene: 1
mesh:
  - {type: plane, size: 1.5, translate: [0, 1.2, 0]}
  - {type: sphere, radius: 0.3, translate: [-1.5, 1.7, 0]}
ground: {type: plane, size: 8, subdivisions: 4, albedo: [0.6, 0.6, 0.6]}
camera: {position: [0, 3.5, 3.0], target: [0, 0.4, 0], fov: 45}
lights:
  - type: directional
    intensity: 2.5
    direction: [1.0, -0.6, 0.0]
    shadows: hard
    shadow: {resolution: 1024, distance: 20, screen_space: true}
ambient: {color: [0.1, 0.1, 0.1]}
tonemap: none
background: [0.05, 0.05, 0.06]
"""


def water_setup(write):
    from customlit.render.scene_yaml import load_scene

    scene = load_scene(str(write("water.yaml", WATER_SCENE)))
    water = graph_with_blend("alpha")
    return scene, water


def test_screen_space_shadows_are_a_scene_setting(write):
    from customlit.render.preview import scene_keywords

    scene, _water = water_setup(write)
    assert "_MAIN_LIGHT_SHADOWS_SCREEN" in scene_keywords(scene)
    assert not {"_MAIN_LIGHT_SHADOWS", "_MAIN_LIGHT_SHADOWS_CASCADE"} & scene_keywords(scene)


def test_transparent_water_gets_its_own_shadow_not_the_floors(write):
    """Under _MAIN_LIGHT_SHADOWS_SCREEN the water plane (transparent) samples the shadow map at
    its own height, while the resolved screen texture holds the floor behind it, which the light,
    coming low from the side, finds unshadowed there (the sphere's and the water's own shadows
    fall on the floor to the right of what the camera sees through the water)."""
    import numpy as np

    from customlit.render.preview import Renderer, scene_keywords

    scene, water = water_setup(write)
    kws = scene_keywords(scene)
    r = Renderer(scene, (96, 96))
    own, pos = r.render_debug(water, kws, "main_shadow")  # the water's program for every mesh
    frame = r.render(water, kws)
    floor = frame.screen_shadow
    on_water = (pos[..., 3] > 0.5) & (np.abs(pos[..., 1] - 1.2) < 1e-3)
    # The water's shadow is where its own world position is occluded from the light ...
    p = pos[on_water][:, :3]
    to_light = -np.array([1.0, -0.6, 0.0]) / np.linalg.norm([1.0, -0.6, 0.0])
    rel = np.array([-1.5, 1.7, 0.0]) - p
    hit = (np.linalg.norm(np.cross(rel, to_light), axis=1) < 0.25) & (rel @ to_light > 0)
    assert hit.sum() > 10 and (own[on_water][:, 0][hit] < 0.05).all()
    # ... while the screen texture there, the floor behind the water, is lit; the texture does
    # hold the floor's shadows elsewhere.
    assert (floor[on_water][hit] > 0.95).all()
    ground = (pos[..., 3] > 0.5) & (np.abs(pos[..., 1]) < 1e-3)
    assert (floor[ground] < 0.05).sum() > 20


def test_screen_space_render_matches_the_shadow_map_render(write):
    """Opaque surfaces read at their pixel what they would have sampled themselves, and the water
    samples the map either way: the image equals the one rendered without screen-space shadows."""
    import numpy as np

    from customlit.render.preview import Renderer, scene_keywords
    from customlit.render.scene_yaml import load_scene

    scene, water = water_setup(write)
    plain = load_scene(str(write("plain.yaml", WATER_SCENE.replace(", screen_space: true", ""))))
    a = Renderer(scene, (96, 96)).render(water, scene_keywords(scene)).hdr
    b = Renderer(plain, (96, 96)).render(water, scene_keywords(plain)).hdr
    assert np.abs(a - b).max() < 2e-3, np.abs(a - b).max()
