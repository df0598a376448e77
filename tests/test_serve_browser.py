"""``customlit serve`` in a real browser: Playwright drives the system's Chromium (Debian's
``chromium``; never a downloaded one) with SwiftShader's software WebGL2, and the canvas is held
to the moderngl ``preview`` of the same graph, scene, camera and material.

Pixel budget: at most 0.5 % of the pixels may differ by more than 2/255 in a channel. What
differs at all is rasterisation at silhouettes (the two rasterisers cover edge pixels
differently) and float32 rounding in the tone map; both leave interiors within 2/255.

Graphs that minify a texture file read with Unity's Bilinear filter (GL's
LINEAR_MIPMAP_NEAREST: one mip level per pixel) get 1.5 %: which level a pixel reads is the
rasteriser's own rounding of its level of detail (GL leaves the formula to the implementation),
and llvmpipe and SwiftShader round pixels near a level boundary differently. The page uploads
the preview's own mip chain (serve/plan.py), so the levels' contents agree; turning mipmaps off
in the page raises the difference to 28 % on hair.yaml, which is how the cause was found.

Skipped, saying why, only when Playwright or a Chromium executable is missing. One browser for the
module and one server per scene, at 128^2, to stay affordable on a shared machine.
"""

from __future__ import annotations

import base64
import io
import os
import shutil
import time
from contextlib import ExitStack

import numpy as np
import pytest

pytest.importorskip("starlette", reason="the [serve] extra is not installed")
sync_api = pytest.importorskip("playwright.sync_api", reason="Playwright is not installed (pip install playwright)")

from PIL import Image  # noqa: E402
from serve_helpers import ROOT, running_server  # noqa: E402

from customlit.render.preview import render_graph  # noqa: E402
from customlit.render.scene_yaml import load_scene  # noqa: E402
from customlit.render.tonemap import apply_tonemap  # noqa: E402

SIZE = 128
BUDGET = 0.005  # fraction of pixels allowed to differ by more than 2/255
MIP_BUDGET = 0.015  # graphs minifying a texture file through nearest-mip filtering (module docstring)
CHROMIUM_FLAGS = ["--use-angle=swiftshader", "--enable-unsafe-swiftshader", "--use-gl=angle",
                  "--ignore-gpu-blocklist", "--disable-gpu-sandbox"]
#: Each sample graph under the scene made for it (the plain ones under the shadow test).
SCENES = {"shadow_test.yaml": ["lit", "rim", "detail_rim", "toon", "unlit", "keyword"], "cloth.yaml": ["cloth"],
          "hair.yaml": ["hair"], "skin.yaml": ["skin"], "foliage.yaml": ["foliage"],
          # the environment background; lightmap and shadowmask under it
          "sphere.yaml": ["lit", "toon"], "lightmap.yaml": ["lit"],
          "water.yaml": ["water"]}  # the scene colour and depth copied before the transparent water
GRAPHS = [(g, scene, i) for scene, gs in SCENES.items() for i, g in enumerate(gs)]
#: A graph's name, with its scene's for a graph under a second scene (lit-sphere).
GRAPH_IDS = [g if [x for x, _s, _i in GRAPHS[:k]].count(g) == 0 else f"{g}-{scene.removesuffix('.yaml')}"
             for k, (g, scene, _i) in enumerate(GRAPHS)]


def chromium() -> str:
    for name in (os.environ.get("CUSTOMLIT_CHROMIUM"), "chromium", "chromium-browser", "google-chrome"):
        if name and (path := shutil.which(name)):
            return path
    pytest.skip("no Chromium executable (apt-get install chromium, or set CUSTOMLIT_CHROMIUM)")


@pytest.fixture(scope="module")
def browser():
    exe = chromium()
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=exe, args=CHROMIUM_FLAGS)
        yield b
        b.close()


@pytest.fixture(scope="module")
def pages(browser):
    """scene -> (page, url), opened on first use; closed with the module."""
    stack = ExitStack()
    opened: dict[str, object] = {}

    def page_for(scene: str):
        if scene not in opened:
            graphs = [os.path.join(ROOT, "graphs", f"{g}.yaml") for g in SCENES[scene]]
            url = stack.enter_context(running_server(graphs, os.path.join(ROOT, "scenes", scene)))
            opened[scene] = open_page(browser, url)
        return opened[scene]

    yield page_for
    stack.close()


def open_page(browser, url: str, size: int = SIZE):
    page = browser.new_page(viewport={"width": 1000, "height": 800})
    page.goto(f"{url}?size={size}")
    page.wait_for_function("window.__customlit && (window.__customlit.ready || window.__customlit.errors.length > 0"
                           " || window.__customlit.lastError !== null)", timeout=120_000)
    assert page.evaluate("window.__customlit.errors") == []
    return page


def wait_plan(page, after: int) -> None:
    page.wait_for_function(f"window.__customlit.plans > {after} || window.__customlit.errors.length > 0",
                           timeout=120_000)


def show(page, changes: dict) -> None:
    before = page.evaluate("window.__customlit.plans")
    page.evaluate(f"window.__customlit.setView({_js(changes)})")
    wait_plan(page, before)


def _js(value) -> str:
    import json

    return json.dumps(value)


def canvas(page) -> np.ndarray:
    data = page.evaluate("document.getElementById('canvas').toDataURL('image/png')")
    with Image.open(io.BytesIO(base64.b64decode(data.split(",", 1)[1]))) as im:
        return np.asarray(im.convert("RGB")).astype(np.int16)


def preview(graph: str, scene: str, material: dict | None = None) -> np.ndarray:
    s = load_scene(scene)
    frame = render_graph(graph, scene, (SIZE, SIZE), material=material)
    return apply_tonemap(frame.hdr, s.tonemap, s.exposure).astype(np.int16)


def preview_without(graph: str, scene: str, keyword: str) -> np.ndarray:
    """The preview with one pipeline keyword of the scene turned off (``--variant KEYWORD=off``)."""
    s = load_scene(scene)
    frame = render_graph(graph, scene, (SIZE, SIZE), overrides={keyword: False})
    return apply_tonemap(frame.hdr, s.tonemap, s.exposure).astype(np.int16)


def differing(a: np.ndarray, b: np.ndarray) -> float:
    return float((np.abs(a - b).max(axis=2) > 2).mean())


@pytest.mark.parametrize(("graph", "scene", "index"), GRAPHS, ids=GRAPH_IDS)
def test_page_draws_what_preview_renders(pages, graph, scene, index):
    page = pages(scene)
    show(page, {"graph": index, "values": {}})
    assert page.evaluate("window.__customlit.errors") == []
    assert page.evaluate("window.__customlit.lastError") is None
    assert page.evaluate("window.__customlit.plan.not_drawn") == []  # every feature the scene uses
    got = canvas(page)
    ref = preview(os.path.join(ROOT, "graphs", f"{graph}.yaml"), os.path.join(ROOT, "scenes", scene))
    frac = differing(got, ref)
    print(f"\n{graph} under {scene}: {frac * 100:.3f} % of pixels differ by > 2/255, "
          f"max {int(np.abs(got - ref).max())}/255")
    assert frac <= (MIP_BUDGET if minifies_texture_files(graph) else BUDGET)


def minifies_texture_files(graph: str) -> bool:
    """Whether the graph samples a texture file with the default (Bilinear) filter."""
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph

    cg = compile_graph(load_graph(os.path.join(ROOT, "graphs", f"{graph}.yaml")), "urp17")
    return any(p.file and cg.builder.samplers.get(p.name, {"filter": "linear"})["filter"] == "linear"
               for p in cg.graph.properties.values() if p.is_texture)


def test_slider_changes_pixels_as_preview_predicts(pages):
    page = pages("shadow_test.yaml")
    show(page, {"graph": 0, "values": {}})
    before = canvas(page)
    n = page.evaluate("window.__customlit.plans")
    page.locator("input[type=range][data-property=_Smoothness]").fill("0.2")
    wait_plan(page, n)
    after = canvas(page)
    ref = preview(os.path.join(ROOT, "graphs", "lit.yaml"), os.path.join(ROOT, "scenes", "shadow_test.yaml"),
                  {"_Smoothness": "0.2"})
    assert differing(after, before) > 0.01  # the highlight moved
    assert differing(after, ref) <= BUDGET


def test_keyword_toggle_swaps_the_variant(pages):
    page = pages("shadow_test.yaml")
    index = SCENES["shadow_test.yaml"].index("keyword")
    show(page, {"graph": index, "values": {}})
    before = canvas(page)
    on = page.evaluate("window.__customlit.plan.keywords")
    n = page.evaluate("window.__customlit.plans")
    page.locator("input[type=checkbox][data-property=_Detail]").uncheck()
    wait_plan(page, n)
    off = page.evaluate("window.__customlit.plan.keywords")
    assert "_DETAIL" in on and "_DETAIL" not in off
    after = canvas(page)
    ref = preview(os.path.join(ROOT, "graphs", "keyword.yaml"), os.path.join(ROOT, "scenes", "shadow_test.yaml"),
                  {"_Detail": "off"})
    assert differing(after, before) > 0.01
    assert differing(after, ref) <= BUDGET


@pytest.fixture()
def edited(browser, tmp_path):
    """A copy of lit.yaml served from a folder of its own, with a page on it."""
    graph = tmp_path / "lit.yaml"
    shutil.copy(os.path.join(ROOT, "graphs", "lit.yaml"), graph)
    with running_server([str(graph)], os.path.join(ROOT, "scenes", "shadow_test.yaml")) as url:
        page = open_page(browser, url)
        yield page, graph
        page.close()


def _save(path, text: str) -> None:
    tmp = str(path) + ".tmp"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)  # as editors save: the watcher never sees half a file


def test_saving_the_yaml_reloads_and_a_broken_edit_keeps_the_last_frame(edited):
    page, graph = edited
    text = graph.read_text()
    n = page.evaluate("window.__customlit.plans")
    page.evaluate("window.__customlit.markSave()")
    t = time.perf_counter()
    _save(graph, text.replace("default: [0.8, 0.3, 0.2, 1]", "default: [0.2, 0.5, 0.8, 1]"))
    wait_plan(page, n)
    latency = page.evaluate("window.__customlit.saveToFrameMs")
    print(f"\nsave-to-frame: {latency:.0f} ms in the page ({(time.perf_counter() - t) * 1000:.0f} ms seen by the test)")
    blue = canvas(page)
    assert differing(blue, preview(str(graph), os.path.join(ROOT, "scenes", "shadow_test.yaml"))) <= BUDGET
    broken = text.replace("Metallic:   _Metallic", "Metallic:   _Metalic")
    line = broken.splitlines().index("  Metallic:   _Metalic") + 1
    _save(graph, broken)
    page.wait_for_function("window.__customlit.lastError !== null", timeout=120_000)
    err = page.evaluate("window.__customlit.lastError")
    assert err["line"] == line and err["file"].endswith("lit.yaml") and "_Metalic" in err["message"]
    shown = page.locator("#error").inner_text()
    assert f"lit.yaml:{line}:" in shown and "error:" in shown
    assert np.array_equal(canvas(page), blue)  # the last good material stays drawn


def test_copy_values_to_yaml_writes_the_panel_values(edited):
    page, graph = edited
    n = page.evaluate("window.__customlit.plans")
    page.locator("input[type=range][data-property=_Metallic]").fill("0.75")
    wait_plan(page, n)
    page.get_by_role("button", name="Copy values to YAML").click()
    deadline = time.monotonic() + 30
    while "default: 0.75}" not in graph.read_text() and time.monotonic() < deadline:
        time.sleep(0.1)
    text = graph.read_text()
    assert "_Metallic:   {order: 2, type: range, range: [0, 1], default: 0.75}" in text
    assert text.replace("default: 0.75}", "default: 0.0}") == open(os.path.join(ROOT, "graphs", "lit.yaml")).read()


def test_frame_time_and_first_load_at_512(browser, pages):
    page = pages("shadow_test.yaml")  # the server of that scene, a second page at 512^2
    url = page.url.split("?")[0]
    t = time.perf_counter()
    big = open_page(browser, url, 512)
    load = time.perf_counter() - t
    ms = big.evaluate("window.__customlit.benchmark(5)")
    first = big.evaluate("window.__customlit.firstFrameMs")
    print(f"\nfirst load at 512^2: {load * 1000:.0f} ms (first frame {first:.0f} ms after the script started); "
          f"frame time on SwiftShader at 512^2: {ms:.1f} ms")
    big.close()
    assert ms > 0


def test_the_other_scenes_meshes_and_lights(pages):
    """The page offers the scenes beside --scene (their meshes, lights, cameras)."""
    page = pages("shadow_test.yaml")
    scenes = page.evaluate("Array.from(document.querySelectorAll('#scene option')).map(o => o.textContent)")
    assert scenes[0] == "shadow_test.yaml" and "cloth.yaml" in scenes and "lights.yaml" in scenes
    show(page, {"graph": 0, "values": {}})
    n = page.evaluate("window.__customlit.plans")
    page.select_option("#scene", label="lights.yaml")
    wait_plan(page, n)
    got = canvas(page)
    ref = preview(os.path.join(ROOT, "graphs", "lit.yaml"), os.path.join(ROOT, "scenes", "lights.yaml"))
    assert page.evaluate("document.querySelectorAll('#lights [data-light]').length") == 2  # point and spot
    assert differing(got, ref) <= BUDGET
    n = page.evaluate("window.__customlit.plans")
    page.select_option("#scene", label="shadow_test.yaml")
    wait_plan(page, n)


def test_texture_slot_takes_another_of_the_graphs_textures(pages):
    page = pages("shadow_test.yaml")
    index = SCENES["shadow_test.yaml"].index("detail_rim")
    show(page, {"graph": index, "values": {}, "scene": 0})
    before = canvas(page)
    choice = "../textures/cloth_albedo.png"
    n = page.evaluate("window.__customlit.plans")
    page.select_option("select[data-property=_BaseMap]", value=choice)
    wait_plan(page, n)
    after = canvas(page)
    graph = os.path.join(ROOT, "graphs", "detail_rim.yaml")
    ref = preview(graph, os.path.join(ROOT, "scenes", "shadow_test.yaml"),
                  {"_BaseMap": os.path.join(ROOT, "textures", "cloth_albedo.png")})
    assert differing(after, before) > 0.01
    assert differing(after, ref) <= MIP_BUDGET


def test_orbit_and_light_direction_match_a_scene_with_that_camera_and_light(pages, tmp_path):
    """The page's camera and main-light controls reach the renderer as a scene with that camera
    and light would: compared with the preview of such a scene file."""
    page = pages("shadow_test.yaml")
    camera = {"position": [1.6, 2.4, 2.9], "target": [0.1, 0.4, 0.0], "fov": 36}
    light = [0.45, -0.8, 0.3]
    show(page, {"graph": 0, "scene": 0, "values": {}, "camera": camera, "light_direction": light})
    got = canvas(page)
    show(page, {"camera": None, "light_direction": None})
    text = open(os.path.join(ROOT, "scenes", "shadow_test.yaml")).read()
    scene = tmp_path / "orbit.yaml"
    scene.write_text(text.replace("camera: {position: [0, 3.2, 3.2], target: [0, 0.3, 0], fov: 40}",
                                  "camera: {position: [1.6, 2.4, 2.9], target: [0.1, 0.4, 0.0], fov: 36}")
                     .replace("direction: [0.1, -1.0, 0.05]", "direction: [0.45, -0.8, 0.3]"))
    ref = preview(os.path.join(ROOT, "graphs", "lit.yaml"), str(scene))
    assert "[1.6, 2.4, 2.9]" in scene.read_text() and "[0.45, -0.8, 0.3]" in scene.read_text()
    assert differing(got, ref) <= BUDGET
    default = preview(os.path.join(ROOT, "graphs", "lit.yaml"), os.path.join(ROOT, "scenes", "shadow_test.yaml"))
    assert differing(got, default) > 0.05  # the view did move


def test_a_model_option_recompiles_and_copies_to_yaml(browser, tmp_path):
    """Cloth's ``sheen`` chosen on the page draws what the preview of the graph with that option
    draws; Copy values to YAML then writes it as ``lighting: {options: ...}``."""
    folder = tmp_path / "graphs"
    folder.mkdir()
    os.symlink(os.path.join(ROOT, "textures"), tmp_path / "textures")  # the graph's ../textures/ files
    graph = folder / "cloth.yaml"
    original = open(os.path.join(ROOT, "graphs", "cloth.yaml")).read()
    graph.write_text(original)
    zeltner = folder / "zeltner.yaml"  # the reference: the option written by hand
    zeltner.write_text(original.replace("lighting: {model: cloth}",
                                        "lighting: {model: cloth, options: {sheen: zeltner}}"))
    scene = os.path.join(ROOT, "scenes", "cloth.yaml")
    with running_server([str(graph)], scene) as url:
        page = open_page(browser, url)
        before = canvas(page)
        assert page.locator("select[data-option=sheen]").input_value() == "charlie"
        n = page.evaluate("window.__customlit.plans")
        page.select_option("select[data-option=sheen]", "zeltner")
        wait_plan(page, n)
        assert page.evaluate("window.__customlit.plan.model.sheen") == "zeltner"
        assert page.evaluate("window.__customlit.errors") == []
        after = canvas(page)
        assert graph.read_text() == original  # only Copy values to YAML writes the file
        page.get_by_role("button", name="Copy values to YAML").click()
        deadline = time.monotonic() + 30
        while "sheen: zeltner" not in graph.read_text() and time.monotonic() < deadline:
            time.sleep(0.1)
        page.close()
    ref = preview(str(zeltner), scene)
    frac = differing(after, ref)
    print(f"\ncloth sheen: zeltner: {frac * 100:.3f} % of pixels differ by > 2/255 from the preview, "
          f"{differing(after, before) * 100:.1f} % changed from charlie")
    assert differing(after, before) > 0.01  # the sheen changed
    assert frac <= MIP_BUDGET  # cloth minifies its albedo file (module docstring)
    assert graph.read_text() == zeltner.read_text()


def cookie(path, dark: int) -> None:
    """A smooth cookie, from ``dark`` to white and back once per tile across each axis. Smooth
    as a cookie usually is: a hard-edged one (a quadrant at 40/255 beside white) puts 0.63 % of
    the pixels over 2/255, from the two rasterisers' bilinear weights (GL lets each choose their
    precision) where the far ground minifies its edges."""
    y, x = np.mgrid[0:16, 0:16] + 0.5
    v = 0.5 + 0.5 * np.cos(2 * np.pi * x / 16) * np.cos(2 * np.pi * y / 16)
    img = np.full((16, 16, 4), 255, dtype=np.uint8)
    img[..., :3] = (dark + (255 - dark) * v)[..., None].round().astype(np.uint8)
    Image.fromarray(img, "RGBA").save(path)


def test_cookies_and_probe_blending_are_drawn(browser, tmp_path):
    """A scene with a main-light cookie, a spot light's cookie (the atlas) and two blended,
    box-projected reflection probes (one tinted): the page draws all of them (nothing listed
    as not drawn) and matches the preview; each feature changes the preview's pixels, so the
    comparison would see one the page left out."""
    cookie(tmp_path / "sun.png", 40)
    cookie(tmp_path / "spot.png", 90)
    text = open(os.path.join(ROOT, "scenes", "sphere.yaml")).read()
    text = text.replace("    shadows: soft\n", "    shadows: soft\n    cookie: {path: sun.png, size: [1.5, 1.5]}\n", 1)
    spot = ("  - {type: spot, color: [0.5, 0.7, 1.0], intensity: 10, position: [1.5, 1.8, 1.5],"
            " direction: [-1.5, -2.8, -1.5], range: 8, spot_angle: 50, cookie: {path: spot.png}}\n")
    text = text.replace("lights:\n", "lights:\n" + spot, 1)
    text += ("reflection_probes:\n  blending: true\n  box_projection: true\n  probes:\n"
             "    - {position: [0, 0.5, 0], box_size: [4, 3, 4], blend_distance: 1.0, box_projection: true}\n"
             "    - {position: [2.5, 0.5, 0], box_size: [3, 3, 3], blend_distance: 0.6, tint: [0.2, 0.9, 0.4]}\n")
    scene = tmp_path / "features.yaml"
    scene.write_text(text)
    graph = os.path.join(ROOT, "graphs", "lit.yaml")
    with running_server([graph], str(scene)) as url:
        page = open_page(browser, url)
        plan = page.evaluate("window.__customlit.plan")
        got = canvas(page)
        page.close()
    assert plan["not_drawn"] == []
    assert {"_LIGHT_COOKIES", "_REFLECTION_PROBE_BLENDING", "_REFLECTION_PROBE_BOX_PROJECTION"} <= set(plan["keywords"])
    ref = preview(graph, str(scene))
    frac = differing(got, ref)
    print(f"\nlit under cookies and probes: {frac * 100:.3f} % of pixels differ by > 2/255")
    # Each feature moves more pixels than the budget: a page leaving one out would fail.
    for off in ("_LIGHT_COOKIES", "_REFLECTION_PROBE_BLENDING"):
        assert differing(ref, preview_without(graph, str(scene), off)) > 2 * BUDGET, off
    assert frac <= BUDGET


#: Edits of sphere.yaml for the textures the preview computes per frame, and the keyword each sets.
COMPUTED = {"screen_space_shadows": (("distance: 10}", "distance: 10, screen_space: true}"),
                                     "_MAIN_LIGHT_SHADOWS_SCREEN"),
            "ssao": (("background: environment\n", "background: environment\nssao: {intensity: 3.0, radius: 0.4}\n"),
                     "_SCREEN_SPACE_OCCLUSION")}


@pytest.mark.parametrize("feature", list(COMPUTED))
def test_textures_the_preview_computes_are_drawn(browser, tmp_path, feature):
    """Screen-space shadows and SSAO: the plan carries the preview's resolved texture, the page
    draws the variant with it (nothing listed as not drawn) and matches the preview, and the
    feature moves more pixels than the budget (a page leaving it out would fail)."""
    (old, new), keyword = COMPUTED[feature]
    text = open(os.path.join(ROOT, "scenes", "sphere.yaml")).read()
    assert old in text
    scene = tmp_path / f"{feature}.yaml"
    scene.write_text(text.replace(old, new, 1))
    graph = os.path.join(ROOT, "graphs", "lit.yaml")
    with running_server([graph], str(scene)) as url:
        page = open_page(browser, url)
        plan = page.evaluate("window.__customlit.plan")
        got = canvas(page)
        page.close()
    assert plan["not_drawn"] == [] and keyword in plan["keywords"]
    ref = preview(graph, str(scene))
    frac = differing(got, ref)
    print(f"\nlit under sphere.yaml with {feature}: {frac * 100:.3f} % of pixels differ by > 2/255")
    assert differing(ref, preview_without(graph, str(scene), keyword)) > 2 * BUDGET
    assert frac <= BUDGET
