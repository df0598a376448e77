"""The web side of ``customlit serve``: one page, its programs and resources, one WebSocket.

Routes (nothing else is served; none takes a file path, so there is no path to traverse):

* ``/`` and ``/viewer.js``: the page, package data of this module;
* ``/api/session``: the graphs, the scene's camera and lights, the tone map's constants;
* ``/program/<id>``, ``/resource/<id>``, ``/mesh/<id>``: what a plan names, by content hash
  (only ids a plan of this session produced);
* ``/ws``: the page sends ``view`` (camera, lights, panel values, the model's options, size) and
  ``write_defaults`` (values and options);
  the server answers with ``plan`` or a positioned ``error``, and pushes a new plan (or the error)
  whenever a watched file (graphs, their sub-graphs and textures, the scene) changes.

Requests whose Host header is not this machine's loopback name are refused (400) unless
``--host`` named the host; a WebSocket message that is not what the page sends is answered with an
``error`` and the connection stays up.
"""

from __future__ import annotations

import asyncio
import json
import math
import os
import time
from dataclasses import dataclass, field
from importlib import resources
from typing import TYPE_CHECKING

from customlit.compile.pipeline import CompiledGraph, compile_graph
from customlit.defs.urp import PREVIEW_PROFILE
from customlit.errors import CustomLitError
from customlit.graph.loader import load_graph
from customlit.ir.subgraph import subgraph_files
from customlit.render.material import material_settings
from customlit.render.scene_yaml import bundled_scenes, load_scene
from customlit.render.tonemap import aces_constants
from customlit.serve.options import OptionValue, compile_with_options, model_spec, option_panel, page_options
from customlit.serve.plan import PlanBuilder, ViewState, camera_json, panel
from customlit.serve.yaml_defaults import write_defaults

if TYPE_CHECKING:
    from starlette.applications import Starlette
    from starlette.requests import Request
    from starlette.responses import Response
    from starlette.websockets import WebSocket

IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".tga", ".bmp")
LOCAL_HOSTS = ("127.0.0.1", "localhost", "[::1]", "::1")
_STATIC = {"/": ("index.html", "text/html; charset=utf-8"),
           "/viewer.js": ("viewer.js", "text/javascript; charset=utf-8")}
#: The largest view the page may ask for (a plan's shadow maps and targets scale with it).
MAX_SIZE = 2048


@dataclass
class GraphState:
    """One served graph: its file, the last good compile and the last error."""

    path: str
    compiled: CompiledGraph | None = None
    error: dict | None = None
    #: The graph compiled under option sets the page chose (serve/options.py), until it reloads.
    with_options: dict[tuple, CompiledGraph] = field(default_factory=dict)

    def load(self) -> None:
        self.with_options.clear()
        try:
            self.compiled = compile_graph(load_graph(self.path), PREVIEW_PROFILE)
            self.error = None
        except CustomLitError as exc:
            self.error = error_json(exc)

    def compiled_for(self, options: dict[str, OptionValue]) -> CompiledGraph:
        """The graph as drawn with the page's option choices (the file's compile without any)."""
        if not options:
            return self.compiled
        key = tuple(options.items())
        if key not in self.with_options:
            self.with_options[key] = compile_with_options(self.path, options)
        return self.with_options[key]

    def texture_choices(self) -> list[str]:
        """The image files a texture slot may take: those in the graph's folder and in the folders
        of its texture files, relative to the graph's folder (the page never names another file)."""
        if self.compiled is None:
            return []
        base = os.path.dirname(os.path.abspath(self.path))
        folders = {base} | {os.path.dirname(os.path.normpath(os.path.join(base, p.file)))
                            for p in self.compiled.graph.properties.values() if getattr(p, "file", None)}
        out = set()
        for folder in folders:
            if os.path.isdir(folder):
                out |= {os.path.relpath(os.path.join(folder, f), base) for f in os.listdir(folder)
                        if f.lower().endswith(IMAGE_SUFFIXES)}
        return sorted(out)

    def resolved_values(self, values: dict[str, str]) -> dict[str, str]:
        """The page's values with texture slots turned into files, refusing any other file."""
        out = dict(values)
        props = self.compiled.graph.properties
        for name, v in values.items():
            if name in props and props[name].is_texture:
                if v not in self.texture_choices():
                    raise ValueError(f"'{v}' is not one of the graph's textures ({', '.join(self.texture_choices())})")
                out[name] = os.path.join(os.path.dirname(os.path.abspath(self.path)), v)
        return out

    def watched(self) -> set[str]:
        files = {os.path.abspath(self.path)}
        if self.compiled is not None:
            files |= {os.path.abspath(f) for f in subgraph_files(self.compiled.builder)}
            base = os.path.dirname(os.path.abspath(self.path))
            for p in self.compiled.graph.properties.values():
                if getattr(p, "file", None):
                    files.add(os.path.normpath(os.path.join(base, p.file)))
        return files


def error_json(exc: CustomLitError) -> dict:
    pos = exc.pos
    return {"type": "error", "message": exc.message, "hint": exc.hint, "text": exc.format(),
            "file": pos.file if pos else None, "line": pos.line if pos else None, "col": pos.col if pos else None}


@dataclass
class Session:
    """Everything one ``serve`` process serves. ``scenes``: the ``--scene`` file first, then the
    other scenes of its folder (the page offers their meshes and lights); each has its own plan
    builder, made when the page first asks for it."""

    graphs: list[GraphState]
    scenes: list[str]
    builders: dict[str, PlanBuilder] = field(default_factory=dict)
    sockets: dict[WebSocket, dict] = field(default_factory=dict)  # socket -> its last view message

    @classmethod
    def open(cls, graph_paths: list[str], scene_path: str) -> Session:
        first = os.path.abspath(scene_path)
        others = [str(p) for p in bundled_scenes(os.path.dirname(first)) if os.path.abspath(p) != first]
        session = cls([GraphState(p) for p in graph_paths], [scene_path, *others])
        session.builder(0)  # the --scene file must load: its errors stop serve before it listens
        for g in session.graphs:
            g.load()
        return session

    def builder(self, index: int) -> PlanBuilder:
        path = self.scenes[index]
        if path not in self.builders:
            self.builders[path] = PlanBuilder(load_scene(path))
        return self.builders[path]

    def find(self, kind: str, key: str):
        """A program, resource or mesh some plan of this session named, or None."""
        for b in self.builders.values():
            found = getattr(b, kind).get(key)
            if found is not None:
                return found
        return None

    def scene_info(self, index: int) -> dict:
        scene = self.builder(index).scene
        return {"index": index, "name": os.path.basename(self.scenes[index]), "camera": camera_json(scene.camera),
                "lights": [{"type": lt.type, "intensity": lt.intensity, "direction": list(lt.direction or ()),
                            "main": lt is scene.main_light} for lt in scene.lights]}

    def info(self) -> dict:
        return {"graphs": [os.path.basename(g.path) for g in self.graphs],
                "scenes": [os.path.basename(p) for p in self.scenes], **self.scene_info(0),
                "scene": os.path.basename(self.scenes[0]), "tonemap_constants": aces_constants()}

    def plan_message(self, msg: dict) -> dict:
        """The answer to a ``view`` message: a plan, or the graph's error with the last good plan kept
        on the page."""
        index = msg.get("graph", 0)
        if not isinstance(index, int) or not 0 <= index < len(self.graphs):
            raise ValueError(f"'graph' must be an index below {len(self.graphs)}")
        g = self.graphs[index]
        if g.error is not None or g.compiled is None:
            return {**(g.error or {"type": "error", "message": "not compiled"}), "graph": index}
        scene = msg.get("scene", 0)
        if not isinstance(scene, int) or not 0 <= scene < len(self.scenes):
            raise ValueError(f"'scene' must be an index below {len(self.scenes)}")
        view = view_state(msg)
        view.values = g.resolved_values(view.values)
        options = page_options(model_spec(g.compiled), msg.get("options"))
        t0 = time.perf_counter()
        try:
            cg = g.compiled_for(options)
            builder = self.builder(scene)
            plan = builder.plan(cg, view)
            settings = material_settings(cg, {}, dict(view.values))
        except CustomLitError as exc:
            return {**error_json(exc), "graph": index, "options": options}
        plan["model"] = {"model": cg.graph.lighting.model,
                         **{k: list(v) if isinstance(v, tuple) else v for k, v in cg.model.options.items()}}
        plan["resources"] = {rid: builder.resources[rid].meta for d in plan["draws"]
                             for rid in d["textures"].values() if rid in builder.resources}
        return {"type": "plan", "graph": index, "seq": msg.get("seq"), "plan": plan, "scene": self.scene_info(scene),
                "panel": panel(cg, frozenset(plan["keywords"])), "keyword_overrides": settings.keywords,
                "options": option_panel(g.compiled, cg),
                "textures": g.texture_choices(),
                "plan_ms": round((time.perf_counter() - t0) * 1000.0, 1)}

    def write_message(self, msg: dict) -> dict:
        index = msg.get("graph", 0)
        values = msg.get("values")
        if not isinstance(index, int) or not 0 <= index < len(self.graphs) or not isinstance(values, dict):
            raise ValueError("write_defaults takes 'graph' (an index) and 'values' (property -> value)")
        g = self.graphs[index]
        if g.compiled is None:
            raise ValueError("the graph does not compile: fix it before writing defaults")
        options = page_options(model_spec(g.compiled), msg.get("options"))
        settings = material_settings(g.compiled, {}, {k: str(v) for k, v in values.items()})
        props = g.compiled.graph.properties
        out: dict = {}
        for name, v in settings.values.items():
            p = props.get(name)
            if p is None or p.is_texture:
                continue  # features and toggles the graph does not declare have no default to edit
            out[name] = [float(x) for x in v][: len(p.default)] if isinstance(v, (list, tuple)) else \
                bool(v) if p.type == "toggle" else int(v) if p.type == "int" else float(v)
        write_defaults(g.path, out, options)
        return {"type": "written", "graph": index, "file": os.path.basename(g.path), "properties": sorted(out),
                "options": list(options)}


def view_state(msg: dict) -> ViewState:
    """A ``view`` message's fields, checked: a malformed one raises ValueError."""
    size = msg.get("size", [256, 256])
    if not (isinstance(size, list) and len(size) == 2 and all(isinstance(s, int) and 1 <= s <= MAX_SIZE for s in size)):
        raise ValueError(f"'size' must be [w, h] with 1 <= w, h <= {MAX_SIZE}")
    camera = msg.get("camera")
    if camera is not None:
        ok = isinstance(camera, dict) and all(_vec3(camera.get(k)) for k in ("position", "target")) and \
            isinstance(camera.get("fov", 35.0), (int, float)) and 1.0 <= float(camera.get("fov", 35.0)) <= 170.0
        if not ok:
            raise ValueError("'camera' must be {position: [x, y, z], target: [x, y, z], fov: degrees}")
    light = msg.get("light_direction")
    if light is not None and not (_vec3(light) and any(abs(float(x)) > 1e-6 for x in light)):
        raise ValueError("'light_direction' must be a non-zero [x, y, z]")
    scale = msg.get("light_scale", [])
    if not (isinstance(scale, list) and all(isinstance(s, (int, float)) and 0.0 <= s <= 100.0 for s in scale)):
        raise ValueError("'light_scale' must be a list of factors in [0, 100]")
    values = msg.get("values", {})
    if not (isinstance(values, dict) and all(isinstance(k, str) and isinstance(v, (str, int, float))
                                             for k, v in values.items())):
        raise ValueError("'values' must map property names to values")
    return ViewState(camera, tuple(light) if light else None, [float(s) for s in scale],
                     {k: str(v) for k, v in values.items()}, (size[0], size[1]))


def _vec3(v) -> bool:

    return isinstance(v, list) and len(v) == 3 and all(isinstance(x, (int, float)) and math.isfinite(x) for x in v)


def create_app(session: Session, hosts: tuple[str, ...] = ()) -> Starlette:
    """The ASGI app. ``hosts``: Host names allowed besides the loopback ones (``--host``)."""
    # The [serve] extra, imported here so that customlit (and this module's session logic)
    # imports without it.
    from starlette.applications import Starlette
    from starlette.middleware import Middleware
    from starlette.middleware.trustedhost import TrustedHostMiddleware
    from starlette.responses import JSONResponse, PlainTextResponse, Response
    from starlette.routing import Route, WebSocketRoute
    from starlette.websockets import WebSocketDisconnect

    async def static(request: Request) -> Response:
        name, media = _STATIC[request.url.path]
        return Response(resources.files("customlit.serve").joinpath("static", name).read_bytes(), media_type=media)

    async def info(request: Request) -> Response:
        return JSONResponse(session.info())

    async def program(request: Request) -> Response:
        p = session.find("programs", request.path_params["pid"])
        return JSONResponse(p) if p is not None else PlainTextResponse("no such program", 404)

    async def resource(request: Request) -> Response:
        r = session.find("resources", request.path_params["rid"])
        if r is None:
            return PlainTextResponse("no such resource", 404)
        return Response(r.data, media_type="application/octet-stream", headers={"Cache-Control": "max-age=3600"})

    async def mesh(request: Request) -> Response:
        m = session.find("meshes", request.path_params["mid"])
        if m is None:
            return PlainTextResponse("no such mesh", 404)
        return Response(m, media_type="application/octet-stream", headers={"Cache-Control": "max-age=3600"})

    async def socket(ws: WebSocket) -> None:
        await ws.accept()
        session.sockets[ws] = {}
        try:
            while True:
                text = await ws.receive_text()
                await ws.send_text(json.dumps(_answer(session, ws, text)))
        except WebSocketDisconnect:
            pass
        finally:
            session.sockets.pop(ws, None)

    routes = [Route(path, static) for path in _STATIC] + [
        Route("/api/session", info), Route("/program/{pid:str}", program), Route("/resource/{rid:str}", resource),
        Route("/mesh/{mid:str}", mesh), WebSocketRoute("/ws", socket)]
    allowed = [*LOCAL_HOSTS, *hosts]
    return Starlette(routes=routes, middleware=[Middleware(TrustedHostMiddleware, allowed_hosts=allowed)])


def _answer(session: Session, ws: WebSocket, text: str) -> dict:
    """One message from the page, answered; never raises (a bad message gets an ``error``)."""
    try:
        msg = json.loads(text)
        if not isinstance(msg, dict):
            raise ValueError("a message is a JSON object")
        kind = msg.get("type")
        if kind == "view":
            answer = session.plan_message(msg)
            session.sockets[ws] = msg  # a valid view: what a reload redraws
            return answer
        if kind == "write_defaults":
            try:
                return session.write_message(msg)
            except (CustomLitError, ValueError, TypeError, KeyError) as exc:
                bad = error_json(exc) if isinstance(exc, CustomLitError) else \
                    {"type": "error", "message": f"bad message: {exc}", "file": None, "line": None, "col": None}
                return {**bad, "for": "write_defaults"}
        raise ValueError(f"unknown message type {kind!r} (view, write_defaults)")
    except CustomLitError as exc:
        return error_json(exc)
    except (ValueError, TypeError, KeyError, json.JSONDecodeError) as exc:
        return {"type": "error", "message": f"bad message: {exc}", "file": None, "line": None, "col": None}


async def watch(session: Session, stop: asyncio.Event) -> None:
    """Recompile on save and push each socket its new plan (or the error)."""
    from watchfiles import awatch

    while not stop.is_set():
        scenes = {os.path.abspath(p): p for p in session.scenes}
        files = set().union(*(g.watched() for g in session.graphs)) | set(scenes)
        folders = {os.path.dirname(f) for f in files}
        async for changes in awatch(*folders, stop_event=stop, debounce=50, step=20):
            changed = {os.path.abspath(p) for _kind, p in changes}
            if not changed & files:
                continue
            for path in changed & set(scenes):
                if scenes[path] not in session.builders:
                    continue  # not shown yet: read when the page first asks for it
                try:
                    session.builders[scenes[path]] = PlanBuilder(load_scene(scenes[path]))
                except CustomLitError as exc:
                    await _broadcast(session, error_json(exc))
            for g in session.graphs:
                if changed & g.watched():
                    g.load()
            for ws, last in list(session.sockets.items()):
                if last:
                    msg = {**last, "seq": None, "reason": "reload"}
                    answer = _answer(session, ws, json.dumps(msg))
                    answer["reload"] = True
                    try:
                        await ws.send_text(json.dumps(answer))
                    except Exception:  # noqa: BLE001 - a page that went away is dropped
                        session.sockets.pop(ws, None)
            break  # the watched set may have changed (a new sub-graph): watch again


async def _broadcast(session: Session, message: dict) -> None:
    for ws in list(session.sockets):
        try:
            await ws.send_text(json.dumps(message))
        except Exception:  # noqa: BLE001
            session.sockets.pop(ws, None)
