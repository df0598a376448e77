"""``customlit preview`` and ``customlit watch``: the command lines around the renderer
(``render/preview.py``), from the arguments to the image files, and the watch loop.
"""

from __future__ import annotations

import glob
import os
import time

from customlit.compile.pipeline import CompiledGraph, compile_graph
from customlit.defs.urp import PREVIEW_PROFILE
from customlit.errors import CustomLitError, SourcePos
from customlit.graph.loader import load_graph
from customlit.ir.subgraph import subgraph_files
from customlit.nodes.hlsl_file import hlsl_files
from customlit.render import gl_state
from customlit.render.changed_pixels import ChangedPixelToneMap
from customlit.render.material import MaterialSettings, material_settings
from customlit.render.mesh_override import with_mesh
from customlit.render.preview import Renderer, _render_material
from customlit.render.scene_yaml import load_scene
from customlit.render.tonemap import contact_sheet, image_format, save_rgb8, to_png
from customlit.render.variant_args import check_variant_names, parse_variant_args


def check_output_image(path: str) -> None:
    """Refuse an ``--out`` extension no image format matches before anything renders."""
    try:
        image_format(path)
    except ValueError as exc:
        raise CustomLitError(f"--out {path}: {exc}", SourcePos("<command line>", 1, 1)) from None


def _run_settings(args, cg: CompiledGraph, others=()) -> MaterialSettings:
    """The material of one ``preview``/``watch`` run: ``--variant`` and ``--set``."""
    return material_settings(cg, list(args.variant), list(getattr(args, "set", None) or []), others=others)


def _set_time(renderer: Renderer, args) -> None:
    """``--time SECONDS`` replaces the scene's ``time:``."""
    if getattr(args, "time", None) is not None:
        renderer.time = float(args.time)


def preview_command(args) -> int:
    t0 = time.perf_counter()
    parse_variant_args(args.variant)
    check_output_image(args.out)
    scene = with_mesh(load_scene(args.scene), getattr(args, "mesh", None))
    if args.sheet is not None:
        graphs = args.sheet or ([args.graph] if args.graph else sorted(glob.glob("graphs/*.yaml")))
        if not graphs:
            raise CustomLitError(f"--sheet found no graphs: there is no graphs/*.yaml under {os.getcwd()}",
                                 SourcePos("<command line>", 1, 1), "name the graphs: --sheet a.yaml b.yaml")
        compiled = [compile_graph(load_graph(g), PREVIEW_PROFILE) for g in graphs]
        check_variant_names(parse_variant_args(args.variant), compiled)
        settings = [_run_settings(args, cg, [o for o in compiled if o is not cg]) for cg in compiled]
        renderer = Renderer(scene, tuple(args.size))
        renderer.precision = getattr(args, "precision", "float")
        _set_time(renderer, args)
        images, labels = [], []
        for g, cg, material in zip(graphs, compiled, settings, strict=True):
            frame = _render_material(renderer, cg, material)
            images.append(frame.hdr * scene.exposure)
            labels.append(f"{os.path.basename(g)}  ({cg.spec.name})")
        contact_sheet(images, labels, min(3, len(images)), args.out, tonemap=scene.tonemap)
        print(f"wrote {args.out}: {len(images)} graphs under {args.scene} in {time.perf_counter() - t0:.2f} s")
        return 0
    if not args.graph:
        raise CustomLitError("preview needs a GRAPH (or --sheet)", SourcePos("<command line>", 1, 1))
    cg = compile_graph(load_graph(args.graph), PREVIEW_PROFILE)
    settings = _run_settings(args, cg)
    renderer = Renderer(scene, tuple(args.size), getattr(args, "language", "glsl"))
    renderer.precision = getattr(args, "precision", "float")
    if renderer.precision == "half" and renderer.language == "hlsl":
        raise CustomLitError("--precision half emulates half in the GLSL emitter's programs; it cannot run with "
                             "--language hlsl", SourcePos("<command line>", 1, 1), "drop one of the two")
    _set_time(renderer, args)
    frame = _render_material(renderer, cg, settings)
    note = gl_state.ignored_note(cg)
    if note is not None:
        print(note)
    to_png(frame.hdr, args.out, tonemap=scene.tonemap, exposure=scene.exposure)
    kws = " ".join(sorted(frame.keywords)) or "no keywords"
    print(f"wrote {args.out} ({args.size[0]}x{args.size[1]}, {kws}) in {time.perf_counter() - t0:.2f} s")
    return 0


def watch_command(args) -> int:
    """``customlit watch GRAPH --scene SCENE --out FILE.png``: re-render whenever the graph or the
    scene changes. Scene resources stay on the GPU between edits (the warm loop), and a bad edit
    prints its error and waits for the next save instead of exiting."""
    # The sub-graph files the graph uses are watched too: those of the last good build, plus the
    # files a failed build's error and notes name (so fixing a broken sub-graph re-renders).
    watched: list[str] = []

    def stamp() -> tuple[float, ...]:
        return tuple(os.stat(p).st_mtime_ns if os.path.exists(p) else 0
                     for p in (args.graph, args.scene, *watched))

    parse_variant_args(args.variant)
    check_output_image(args.out)
    renderer, scene_stamp, last, renders = None, None, None, 0
    tone_map = ChangedPixelToneMap()  # a save's unchanged pixels keep their bytes
    try:
        while args.renders is None or renders < args.renders:
            now = stamp()
            if now != last:
                last, before = now, list(watched)
                t0 = time.perf_counter()
                try:
                    if renderer is None or now[1] != scene_stamp:
                        renderer = Renderer(with_mesh(load_scene(args.scene), getattr(args, "mesh", None)),
                                            tuple(args.size))
                        renderer.precision = getattr(args, "precision", "float")
                        renderer.reuse_shadow_map = True  # a save that leaves the casters alone
                        renderer.lift_constants = True  # a save that changes only numbers: no relink
                        _set_time(renderer, args)
                        scene_stamp = now[1]
                    cg = compile_graph(load_graph(args.graph), PREVIEW_PROFILE)
                    watched[:] = subgraph_files(cg.builder) + hlsl_files(cg.builder.functions)
                    frame = _render_material(renderer, cg, _run_settings(args, cg))
                    save_rgb8(tone_map.rgb8(frame.hdr, renderer.scene.tonemap, renderer.scene.exposure), args.out,
                              fast=True)  # zlib level 1: the same pixels, sooner
                    print(f"rendered {args.out} in {(time.perf_counter() - t0) * 1000:.0f} ms", flush=True)
                except CustomLitError as exc:
                    print(exc.format(), flush=True)
                    named = [pos.file for pos in [exc.pos, *(p for _n, p in exc.notes)] if pos is not None]
                    watched[:] = sorted(set(watched) | {f for f in named if f not in (args.graph, args.scene)})
                if watched != before:  # the build named other files:
                    last = now[:2] + stamp()[2:]  # their present state is the state rendered
                renders += 1
            else:
                time.sleep(args.interval)
    except KeyboardInterrupt:
        pass
    return 0
