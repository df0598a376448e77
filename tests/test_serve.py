"""``customlit serve`` without a browser: what it serves and refuses (paths, hosts), that a
malformed WebSocket message is answered and never ends the server, that a plan carries what the
page needs, and the positioned YAML write-back of property defaults."""

from __future__ import annotations

import json
import os
import shutil

import pytest

pytest.importorskip("starlette", reason="the [serve] extra is not installed")
pytest.importorskip("websockets", reason="the [serve] extra is not installed")
pytest.importorskip("httpx", reason="starlette's TestClient needs httpx")

from serve_helpers import ROOT, running_server  # noqa: E402
from starlette.testclient import TestClient  # noqa: E402
from websockets.sync.client import connect  # noqa: E402

from customlit.errors import CustomLitError  # noqa: E402
from customlit.serve.app import Session, create_app  # noqa: E402
from customlit.serve.options import page_options  # noqa: E402
from customlit.serve.yaml_defaults import format_option, format_value, write_defaults  # noqa: E402

LIT = os.path.join(ROOT, "graphs", "lit.yaml")
SCENE = os.path.join(ROOT, "scenes", "shadow_test.yaml")


@pytest.fixture(scope="module")
def client():
    """The app in-process, for HTTP routes only (no plan: plans need the server's GL thread)."""
    return TestClient(create_app(Session.open([LIT], SCENE)), base_url="http://127.0.0.1:8765")


@pytest.mark.parametrize("path", ["/../pyproject.toml", "/%2e%2e/%2e%2e/etc/passwd", "/static/../app.py",
                                  "/viewer.js/../../plan.py", "/resource/..%2f..%2fetc%2fpasswd",
                                  "/program/../../README.md", "/mesh/%2e%2e", "/graphs/lit.yaml", "/index.html",
                                  "/resource/", "/textures/skin_curvature.png"])
def test_serves_nothing_outside_its_routes(client, path):
    r = client.get(path)
    assert r.status_code == 404, (path, r.status_code, r.text[:200])


def test_serves_its_page_and_session(client):
    assert client.get("/").text.startswith("<!doctype html>")
    assert "webgl2" in client.get("/viewer.js").text
    info = client.get("/api/session").json()
    assert info["graphs"] == ["lit.yaml"] and info["lights"][0]["main"]
    assert len(info["tonemap_constants"]["srgb_to_ap0"]) == 3


@pytest.mark.parametrize("host", ["evil.example", "192.168.1.10:8765", "127.0.0.1.evil.example", "localhost.evil"])
def test_refuses_non_local_hosts(client, host):
    assert client.get("/api/session", headers={"Host": host}).status_code == 400


def test_allows_the_host_serve_was_given():
    app = create_app(Session.open([LIT], SCENE), ("viewer.lan",))
    c = TestClient(app, base_url="http://viewer.lan")
    assert c.get("/api/session").status_code == 200
    assert c.get("/api/session", headers={"Host": "other.lan"}).status_code == 400


MALFORMED = ["not json", "[1, 2]", "null", '{"type": "launch_missiles"}', '{"no_type": 1}',
             '{"type": "view", "size": "big"}', '{"type": "view", "size": [100000, 2]}',
             '{"type": "view", "graph": 7}', '{"type": "view", "graph": "0"}',
             '{"type": "view", "camera": {"position": [0, 0], "target": [0, 0, 0]}}',
             '{"type": "view", "camera": {"position": [0, 0, NaN], "target": [0, 0, 0]}}',
             '{"type": "view", "light_direction": [0, 0, 0]}', '{"type": "view", "light_scale": [-1]}',
             '{"type": "view", "values": {"_Metallic": [1, 2]}}', '{"type": "view", "values": {"_Nope": "1"}}',
             '{"type": "view", "values": {"_Metallic": "abc"}}', '{"type": "write_defaults", "values": 3}',
             '{"type": "write_defaults", "graph": 0, "values": {"_BaseColor": "red"}}', "{" * 5000,
             # the lighting model's options: lit has only precision (float, half)
             '{"type": "view", "options": "half"}', '{"type": "view", "options": {"fit": "karis"}}',
             '{"type": "view", "options": {"precision": "double"}}', '{"type": "view", "options": {"precision": 1}}',
             '{"type": "view", "options": {"precision": ["half"]}}',
             '{"type": "write_defaults", "graph": 0, "values": {}, "options": {"precision": "double"}}',
             '{"type": "write_defaults", "graph": 0, "values": {}, "options": {"nope": "half"}}']


@pytest.fixture(scope="module")
def server(tmp_path_factory):
    folder = tmp_path_factory.mktemp("serve")
    graph = folder / "lit.yaml"
    shutil.copy(LIT, graph)
    with running_server([str(graph)], SCENE) as url:
        yield url, graph


def test_malformed_messages_are_answered_and_the_server_stays_up(server):
    url, graph = server
    before = graph.read_text()
    with connect(url.replace("http", "ws") + "ws", max_size=None) as ws:
        for text in MALFORMED:
            ws.send(text)
            answer = json.loads(ws.recv(timeout=60))
            assert answer["type"] == "error", (text, answer)
        ws.send(json.dumps({"type": "view", "size": [32, 32]}))
        answer = json.loads(ws.recv(timeout=120))
    assert answer["type"] == "plan", answer
    assert graph.read_text() == before  # no malformed write_defaults touched the file


def test_a_plan_names_what_the_page_draws(server):
    url, _graph = server
    with connect(url.replace("http", "ws") + "ws", max_size=None) as ws:
        ws.send(json.dumps({"type": "view", "size": [48, 32], "values": {"_Smoothness": "0.25"}}))
        msg = json.loads(ws.recv(timeout=120))
    plan = msg["plan"]
    assert plan["size"] == [48, 32] and plan["tonemap"] == "neutral" and plan["main_shadow"]["size"] == [1024, 1024]
    targets = [d["target"] for d in plan["draws"]]
    assert targets == ["main_shadow", "main_shadow", "forward", "forward"]  # sphere and ground, each pass
    forward = plan["draws"][2]
    assert forward["uniforms"]["_Smoothness"] == [0.25]
    assert len(forward["uniforms"]["unity_MatrixVP"]) == 16 and forward["viewport"] == [0, 0, 48, 32]
    assert forward["textures"]["_MainLightShadowmapTexture"] == "shadow:main"
    panel = {p["name"]: p for p in msg["panel"]}
    assert panel["_Metallic"]["range"] == [0.0, 1.0] and panel["_BaseColor"]["type"] == "color"
    import urllib.request

    with urllib.request.urlopen(url + f"program/{forward['program']}") as r:
        program = json.loads(r.read())
    assert program["vertex"].startswith("#version 300 es") and program["pass"] == "ForwardLit"


# ---- the YAML write-back ------------------------------------------------------------------------
COMMENTED = """\
# A graph with comments everywhere.
customlit: 1
shader: Test/Commented
lighting: {model: lit}   # the model
properties:
  # colours first
  _BaseColor:  {type: color, default: [0.8, 0.3, 0.2, 1], label: "Base"}  # trailing
  _Smoothness:
    type: range
    range: [0, 1]
    default: 0.5     # block mapping
  _Metallic: {type: range, range: [0, 1]}
  _Rough:
    type: float
inputs:
  BaseColor: _BaseColor.rgb
  Smoothness: _Smoothness
  Metallic: _Metallic
"""


def test_write_back_changes_only_the_default_values(tmp_path):
    path = tmp_path / "g.yaml"
    path.write_text(COMMENTED)
    text = write_defaults(str(path), {"_BaseColor": [0.1, 0.2, 0.30000001, 1.0], "_Smoothness": 0.75,
                                      "_Metallic": 0.25, "_Rough": 2.0})
    assert path.read_text() == text
    expected = (COMMENTED.replace("default: [0.8, 0.3, 0.2, 1]", "default: [0.1, 0.2, 0.3, 1.0]")
                .replace("default: 0.5     # block", "default: 0.75     # block")
                .replace("_Metallic: {type: range, range: [0, 1]}",
                         "_Metallic: {type: range, range: [0, 1], default: 0.25}")
                .replace("  _Rough:\n    type: float\n", "  _Rough:\n    type: float\n    default: 2.0\n"))
    assert text == expected
    assert [f for f in os.listdir(tmp_path) if f != "g.yaml"] == []  # the staged file was renamed


def test_write_back_result_loads_with_the_new_defaults(tmp_path):
    from customlit.graph.loader import load_graph

    path = tmp_path / "lit.yaml"
    shutil.copy(LIT, path)
    write_defaults(str(path), {"_Smoothness": 0.125, "_BaseColor": [0.5, 0.25, 0.125, 1.0]})
    g = load_graph(str(path))
    assert g.properties["_Smoothness"].default == 0.125
    assert tuple(g.properties["_BaseColor"].default) == (0.5, 0.25, 0.125, 1.0)


def test_write_back_refuses_an_unknown_property(tmp_path):
    path = tmp_path / "g.yaml"
    path.write_text(COMMENTED)
    with pytest.raises(CustomLitError, match="no property '_Nope'"):
        write_defaults(str(path), {"_Nope": 1.0})
    assert path.read_text() == COMMENTED


def test_values_are_written_as_the_graphs_write_them():
    assert format_value(0.6000000001) == "0.6" and format_value(1.0) == "1.0" and format_value(3) == "3"
    assert format_value([1, 0.5]) == "[1, 0.5]" and format_value(True) == "true"
    assert format_value(1e-7) == "1e-07"


def test_serve_refuses_missing_files_and_a_broken_scene_before_listening(tmp_path, capsys):
    from customlit.cli import main

    assert main(["serve", str(tmp_path / "nope.yaml"), "--scene", SCENE, "--port", "0"]) == 2
    assert "nope.yaml' does not exist" in capsys.readouterr().err
    broken = tmp_path / "broken.yaml"
    broken.write_text("customlit_scene: 1\nmesh: {type: sphere}\ncamera: {fov: many}\n")
    assert main(["serve", LIT, "--scene", str(broken), "--port", "0"]) == 2
    err = capsys.readouterr().err
    assert f"{broken}:3:" in err and "error:" in err and "Traceback" not in err


def test_texture_slots_take_only_the_graphs_textures(server):
    url, _graph = server
    with connect(url.replace("http", "ws") + "ws", max_size=None) as ws:
        ws.send(json.dumps({"type": "view", "size": [32, 32]}))
        choices = json.loads(ws.recv(timeout=120))["textures"]
        for bad in ("/etc/passwd", "../../../etc/hostname", os.path.join(ROOT, "textures", "skin_curvature.png")):
            ws.send(json.dumps({"type": "view", "size": [32, 32], "values": {"_BaseMap": bad}}))
            answer = json.loads(ws.recv(timeout=60))
            assert answer["type"] == "error" and "not one of the graph's textures" in answer["message"]
    assert all(not c.startswith("/") for c in choices)


# ---- the lighting model's options ---------------------------------------------------------------
def _plan(ws, msg: dict) -> dict:
    ws.send(json.dumps({"type": "view", "size": [32, 32], **msg}))
    return json.loads(ws.recv(timeout=120))


def test_an_option_from_the_page_compiles_the_graph_with_it(server):
    url, graph = server
    before = graph.read_text()
    with connect(url.replace("http", "ws") + "ws", max_size=None) as ws:
        plain = _plan(ws, {})
        half = _plan(ws, {"options": {"precision": "half"}})
        again = _plan(ws, {"options": {"precision": "float"}})
    assert plain["type"] == half["type"] == again["type"] == "plan", (half, again)
    assert plain["plan"]["model"] == {"model": "lit", "precision": "float"}
    assert half["plan"]["model"] == {"model": "lit", "precision": "half"}
    option = {o["name"]: o for o in half["options"]}["precision"]
    assert option["value"] == "half" and option["graph"] == "float" and option["choices"] == ["float", "half"]
    # GLSL has no half: lit's half compile draws the same GLSL ES programs (skin's options do not, below)
    assert [d["program"] for d in again["plan"]["draws"]] == [d["program"] for d in plain["plan"]["draws"]]
    assert graph.read_text() == before  # the page's choice is not written until Copy values to YAML


SKIN_BAKED = """\
customlit: 1
shader: Test/SkinBaked
lighting: {model: skin, options: {thickness: baked}}  # deep scattering from the Thickness port
properties:
  _BaseColor: {order: 0, type: color, default: [0.8, 0.57, 0.47, 1]}
inputs:
  BaseColor: _BaseColor.rgb
  Thickness: 4.0
"""


def test_an_option_set_that_does_not_compile_is_a_positioned_error_and_writes_back(tmp_path):
    graph = tmp_path / "skin_baked.yaml"
    graph.write_text(SKIN_BAKED)
    with running_server([str(graph)], SCENE) as url, connect(url.replace("http", "ws") + "ws", max_size=None) as ws:
        # thickness: shadow has no Thickness port, which the graph connects (line 8)
        err = _plan(ws, {"options": {"thickness": "shadow"}})
        assert err["type"] == "error" and (err["line"], err["col"]) == (8, 3), err
        assert err["file"].endswith("skin_baked.yaml") and "thickness: baked or combined" in err["message"]
        plain = _plan(ws, {})
        ok = _plan(ws, {"options": {"thickness": "combined", "filter": "tent"}})
        assert ok["type"] == "plan" and ok["plan"]["model"]["thickness"] == "combined", ok
        forward = [d["program"] for d in ok["plan"]["draws"] if d["pass"] == "ForwardLit"]
        assert forward[0] not in {d["program"] for d in plain["plan"]["draws"]}  # the combined read's code
        ws.send(json.dumps({"type": "write_defaults", "graph": 0, "values": {"_BaseColor": "0.5,0.5,0.5,1"},
                            "options": {"thickness": "combined", "filter": "tent"}}))
        written = json.loads(ws.recv(timeout=60))
    assert written["type"] == "written" and written["options"] == ["thickness", "filter"], written
    assert graph.read_text() == SKIN_BAKED.replace(
        "options: {thickness: baked}}", "options: {thickness: combined, filter: tent}}").replace(
        "default: [0.8, 0.57, 0.47, 1]", "default: [0.5, 0.5, 0.5, 1.0]")


OPTIONED = """\
customlit: 1
shader: Test/Hair
lighting:
  model: hair   # Karis
  options:
    # the lobes S sums
    lobes: [R, TRT]
    angles: reference   # exact angles
properties:
  _BaseColor: {type: color, default: [0.3, 0.17, 0.08, 1]}
inputs:
  BaseColor: _BaseColor.rgb
"""


def test_write_back_of_options_keeps_comments_and_order(tmp_path):
    from customlit.graph.loader import load_graph

    path = tmp_path / "hair.yaml"
    path.write_text(OPTIONED)
    text = write_defaults(str(path), {}, {"angles": "fast", "lobes": ("R", "TT", "TRT"), "fit": "tabulated"})
    assert text == OPTIONED.replace("lobes: [R, TRT]", "lobes: [R, TT, TRT]").replace(
        "angles: reference", "angles: fast").replace("  options:\n", "  options:\n    fit: tabulated\n")
    options = load_graph(str(path)).lighting.options
    assert options == {"fit": "tabulated", "lobes": ["R", "TT", "TRT"], "angles": "fast"}
    # a graph with no options: gets the mapping (flow style in a flow mapping, a line in a block one)
    flow = tmp_path / "cloth.yaml"
    shutil.copy(os.path.join(ROOT, "graphs", "cloth.yaml"), flow)
    original = flow.read_text()
    assert write_defaults(str(flow), {}, {"sheen": "zeltner"}) == original.replace(
        "lighting: {model: cloth}", "lighting: {model: cloth, options: {sheen: zeltner}}")
    block = tmp_path / "block.yaml"
    block.write_text(OPTIONED.replace("  options:\n    # the lobes S sums\n    lobes: [R, TRT]\n"
                                      "    angles: reference   # exact angles\n", ""))
    assert write_defaults(str(block), {}, {"fit": "tabulated"}) == OPTIONED.replace(
        "  model: hair   # Karis\n  options:\n    # the lobes S sums\n    lobes: [R, TRT]\n"
        "    angles: reference   # exact angles\n", "  options: {fit: tabulated}\n  model: hair   # Karis\n")
    assert load_graph(str(block)).lighting.options == {"fit": "tabulated"}


def test_page_options_are_checked_against_the_model():
    from customlit.defs.models import MODELS

    hair = MODELS["hair"]
    assert page_options(hair, {"lobes": ["TRT", "R"], "fit": "tabulated"}) == {"fit": "tabulated",
                                                                             "lobes": ("R", "TRT")}
    assert page_options(MODELS["skin"], {"lut": "33x16"}) == {"lut": "33x16"}  # the option's size pattern
    for bad, match in (({"lobes": []}, "non-empty list"), ({"lobes": ["XX"]}, "non-empty list"),
                       ({"fit": "chiang"}, "one of karis, tabulated"), ({"sheen": "zeltner"}, "unknown option"),
                       ([1], "must map")):
        with pytest.raises(ValueError, match=match):
            page_options(hair, bad)
    with pytest.raises(ValueError, match="its options: none"):
        page_options(MODELS["custom"], {"precision": "half"})
    assert format_option("zeltner") == "zeltner" and format_option(["R", "TT"]) == "[R, TT]"
    assert format_option("on") == '"on"'  # YAML would read a plain on as true


# ---- what the plan carries for the scene's own features -------------------------------------------
def _plan_builder(scene_text: str, tmp_path):
    from customlit.render.scene_yaml import load_scene
    from customlit.serve.plan import PlanBuilder

    path = tmp_path / "scene.yaml"
    path.write_text(scene_text)
    return PlanBuilder(load_scene(str(path)))


def _lit():
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph

    return compile_graph(load_graph(LIT), "urp17")


def test_a_plan_draws_the_sky_first_and_binds_the_lightmaps(tmp_path):
    from customlit.serve.plan import ViewState

    builder = _plan_builder(open(os.path.join(ROOT, "scenes", "lightmap.yaml")).read(), tmp_path)
    plan = builder.plan(_lit(), ViewState(size=(32, 32)))
    sky = plan["draws"][0]
    assert sky["pass"] == "Sky" and sky["fullscreen"] and sky["depth_test"] is False
    assert builder.programs[sky["program"]]["fragment"].startswith("#version 300 es")
    assert builder.resources[sky["textures"]["sky"]].meta["kind"] == "cube"
    assert len(sky["uniforms"]["invViewProj"]) == 16
    forward = [d for d in plan["draws"] if d["pass"] == "ForwardLit"]
    assert {"LIGHTMAP_ON", "SHADOWS_SHADOWMASK"} <= set(plan["keywords"]) and plan["not_drawn"] == []
    for d in forward:
        assert {"unity_Lightmap", "unity_ShadowMask"} <= set(d["textures"])
        assert builder.resources[d["textures"]["unity_Lightmap"]].meta["width"] == 256


def test_computed_textures_are_kept_for_the_last_two_plans_only(tmp_path):
    """SSAO's texture is the preview's, per view: a long orbit must not keep every one."""
    from customlit.serve.plan import ViewState

    text = open(os.path.join(ROOT, "scenes", "sphere.yaml")).read() + "ssao: {radius: 0.4}\n"
    builder = _plan_builder(text, tmp_path)
    cg = _lit()
    ids = []
    for k in range(4):
        camera = {"position": [0.3 * k, 0.9, 4.4], "target": [0, -0.15, 0], "fov": 35}
        plan = builder.plan(cg, ViewState(camera=camera, size=(32, 32)))
        (rid,) = {d["textures"]["_ScreenSpaceOcclusionTexture"] for d in plan["draws"] if d["pass"] == "ForwardLit"}
        ids.append(rid)
        assert builder.resources[rid].meta["components"] == 1 and plan["not_drawn"] == []
    assert len(set(ids)) == 4  # each view has its own occlusion
    assert [rid in builder.resources for rid in ids] == [False, False, True, True]


def test_a_plan_copies_the_scene_before_the_water(tmp_path):
    """graphs/water.yaml reads SceneColor and SceneDepth: the plan marks the draw the page copies
    its colour and depth before (the first transparent one), and names the copies for it."""
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.serve.plan import ViewState

    builder = _plan_builder(open(os.path.join(ROOT, "scenes", "water.yaml")).read(), tmp_path)
    cg = compile_graph(load_graph(os.path.join(ROOT, "graphs", "water.yaml")), "urp17")
    plan = builder.plan(cg, ViewState(size=(32, 32)))
    marked = [d for d in plan["draws"] if d.get("copy_scene_before")]
    assert len(marked) == 1 and marked[0]["blend"] is not None  # the transparent water
    assert marked[0]["textures"]["_CameraOpaqueTexture"] == "scene:color"
    assert marked[0]["textures"]["_CameraDepthTexture"] == "scene:depth"
    opaque = [d for d in plan["draws"] if d["pass"] == "ForwardLit" and d["blend"] is None]
    assert opaque and plan["draws"].index(marked[0]) > plan["draws"].index(opaque[-1])
