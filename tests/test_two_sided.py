"""cull: off lights the back of a card from its own side, in the preview and in the .shader
(issue 7 item 1): a single-sided plane seen from above and from below, each time lit from the
camera's side, shows the same centre colour within 1/255."""

from __future__ import annotations

import numpy as np

CARD = """\
customlit: 1
shader: CustomLit/Card
lighting: {{model: lit}}
surface: {{cull: {cull}}}
inputs:
  BaseColor: [0.6, 0.6, 0.6]
  Smoothness: 0.3
"""

# A single-sided plane (normal +Y) under a grey, direction-free environment, so that the only
# difference between the two views is which side of the triangles the camera sees.
SCENE = """\
customlit_scene: 1
mesh: {{type: plane, size: 2}}
camera: {{position: [0, {y}, 0], target: [0, 0, 0], up: [0, 0, -1], fov: 30}}
lights:
  - {{type: directional, direction: [0, {d}, 0], intensity: 0.8, shadows: off}}
ambient: {{color: [0.1, 0.1, 0.1]}}
environment: {{type: procedural, sky_top: [0.2, 0.2, 0.2], sky_horizon: [0.2, 0.2, 0.2], ground: [0.2, 0.2, 0.2],
              sun_intensity: 0}}
background: [0, 0, 0]
tonemap: none
"""


def _centre(write, cull: str, side: str) -> np.ndarray:
    from customlit.render.preview import render_graph
    from customlit.render.tonemap import apply_tonemap

    graph = write(f"card_{cull}.yaml", CARD.format(cull=cull))
    y, d = (3, -1) if side == "front" else (-3, 1)
    scene = write(f"{side}.yaml", SCENE.format(y=y, d=d))
    frame = render_graph(str(graph), str(scene), size=(32, 32))
    img = apply_tonemap(frame.hdr, "none")
    return img[14:18, 14:18].reshape(-1, 3).astype(int)


def test_back_of_a_two_sided_card_lit_from_the_camera_side_matches_the_front(write):
    front = _centre(write, "off", "front")
    back = _centre(write, "off", "back")
    assert front.min() > 100  # lit, not black or background
    assert np.abs(front - back).max() <= 1, (front[0], back[0])


def test_cull_off_graph_checks_in_both_languages(run_cli, write):
    for cull in ("off", "front"):
        g = write(f"card_{cull}.yaml", CARD.format(cull=cull))
        code, out, err = run_cli("check", g, "--variants", "default", "--language", "both")
        assert code == 0, out + err
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph_text
    from customlit.targets.glsl import glsl_programs
    from customlit.targets.urp import urp_output

    for cull, flips in (("off", True), ("front", True), ("back", False)):
        cg = compile_graph(load_graph_text(CARD.format(cull=cull), "card.yaml"))
        shader = urp_output(cg).shader
        assert shader.count("IS_FRONT_VFACE(cullFace") == (2 if flips else 0)  # ForwardLit, DepthNormals
        glsl = glsl_programs(cg)
        assert ("gl_FrontFacing" in glsl["ForwardLit"].fragment) == flips
        assert ("gl_FrontFacing" in glsl["DepthNormals"].fragment) == flips
