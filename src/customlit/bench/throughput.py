"""How fast the tools a user runs are, in this process: code generation beside MaterialX's
generator, ``check`` per variant, the preview's edit-to-PNG latency and the probe's throughput.
Times are the minimum and median of the repeats (the minimum is the least disturbed by a shared
machine); CPU time is kept beside wall time for the codegen comparison."""

from __future__ import annotations

import contextlib
import os
import statistics
import tempfile
import time
from collections.abc import Callable, Iterator

from customlit.api import check
from customlit.compile.pipeline import compile_graph
from customlit.graph.loader import load_graph_text
from customlit.measure.kernel import probe_seconds_per_sample, timing_samples
from customlit.measure.variants import PROFILE, model_graph, model_graph_text
from customlit.render.preview import Renderer, scene_keywords
from customlit.render.scene_yaml import load_scene
from customlit.render.tonemap import to_png
from customlit.targets.urp import urp_output

#: The look-development scene the preview latency is measured under (a user passes their own
#: with --scene): a sphere on a ground plane under a soft-shadowed sun and a procedural sky.
SPHERE_SCENE = """\
customlit_scene: 1
mesh: {type: sphere, radius: 1.0, segments: 96, rings: 48}
ground: {type: plane, size: 16, translate: [0, -1, 0], albedo: [0.45, 0.45, 0.45]}
camera: {position: [0, 0.9, 4.4], target: [0, -0.15, 0], fov: 35, near: 0.05, far: 50}
lights:
  - type: directional
    color: [1.0, 0.96, 0.9]
    intensity: 2.0
    direction: [-0.4, -0.8, -0.45]
    shadows: soft
    shadow: {resolution: 2048, depth_bits: 24, bias: [1.0, 1.0], distance: 10}
ambient: {sh: environment}
environment: {type: procedural, sky_top: [0.16, 0.30, 0.62], sky_horizon: [0.60, 0.64, 0.70],
              ground: [0.20, 0.18, 0.16], sun_size: 2.0, sun_intensity: 20}
tonemap: aces
exposure: 0.8
background: environment
"""


def stats(samples: list[float]) -> dict[str, float]:
    return {"min_s": min(samples), "median_s": statistics.median(samples), "max_s": max(samples),
            "repeats": len(samples)}


def repeated(fn: Callable[[], object], repeat: int, clock: Callable[[], float] = time.perf_counter) -> list[float]:
    out = []
    for _ in range(repeat):
        t = clock()
        fn()
        out.append(clock() - t)
    return out


def materialx_generator() -> Callable[[], object] | None:
    """A function generating one ``standard_surface`` GLSL variant with MaterialX, or None without it."""
    try:  # lazy: MaterialX is in the [bench] and [test] extras, never needed to run customlit
        import MaterialX as mx
        from MaterialX import PyMaterialXGenGlsl as mx_glsl
        from MaterialX import PyMaterialXGenShader as mx_gen
    except ImportError:
        return None
    search = mx.getDefaultDataSearchPath()
    stdlib = mx.createDocument()
    mx.loadLibraries(mx.getDefaultDataLibraryFolders(), search, stdlib)
    doc = mx.createDocument()
    doc.importLibrary(stdlib)
    shader = doc.addNode("standard_surface", "SR_default", "surfaceshader")
    shader.setInputValue("base_color", mx.Color3(0.8, 0.8, 0.8))
    material = doc.addMaterialNode("M_default", shader)
    valid, message = doc.validate()
    if not valid:
        raise RuntimeError(f"the standard_surface document does not validate: {message}")
    generator = mx_glsl.GlslShaderGenerator.create()
    context = mx_gen.GenContext(generator)
    context.registerSourceCodeSearchPath(search)

    def generate(keep=(stdlib, doc)):  # the elements live only while their documents do
        return generator.generate("M_default", material, context).getSourceCode("pixel")

    return generate


def codegen(models: list[str], repeat: int) -> dict:
    """Warm codegen (graph text -> .shader + include) per model default, interleaved with MaterialX's
    standard_surface -> GLSL, CPU seconds; the ratio is customlit's minimum over MaterialX's."""
    texts = {m: model_graph_text(m) for m in models}

    def build(m: str) -> None:
        urp_output(compile_graph(load_graph_text(texts[m], f"<{m}-bench>"), PROFILE))

    for m in models:  # fill the per-process library caches, as a watch loop or a test run has them
        build(m)
    mx = materialx_generator()
    steps: dict[str, Callable[[], object]] = {m: (lambda m=m: build(m)) for m in models}
    if mx is not None:
        mx()
        steps["materialx"] = mx
    cpu: dict[str, list[float]] = {k: [] for k in steps}
    for _ in range(repeat):
        for k, fn in steps.items():
            cpu[k] += repeated(fn, 1, time.process_time)
    out = {"models": {m: stats(cpu[m]) for m in models}, "materialx": stats(cpu["materialx"]) if mx else None}
    if mx is not None:
        for m in models:
            out["models"][m]["x_materialx"] = min(cpu[m]) / max(min(cpu["materialx"]), 1e-9)
    return out


@contextlib.contextmanager
def without_disk_cache() -> Iterator[None]:
    """The compiler's disk cache (and with it check's result cache) off for the block: a timed
    check compiles everything it is given, as a new material's first check does, instead of
    finding the verdicts an earlier bench run, test or check of the same text left behind. The
    process's own library caches stay warm, alike for every measurement."""
    old = os.environ.get("CUSTOMLIT_CACHE_DIR")
    os.environ["CUSTOMLIT_CACHE_DIR"] = ""
    try:
        yield
    finally:
        if old is None:
            del os.environ["CUSTOMLIT_CACHE_DIR"]
        else:
            os.environ["CUSTOMLIT_CACHE_DIR"] = old


def check_throughput(models: list[str], variants: str = "pairwise", language: str = "glsl") -> dict:
    """``check`` of each model's default graph (``variants``, GLSL), uncached: seconds per variant."""
    out = {}
    with tempfile.TemporaryDirectory(prefix="customlit-bench-") as tmp, without_disk_cache():
        for m in models:
            path = os.path.join(tmp, f"{m}.yaml")
            with open(path, "w", encoding="utf-8") as f:
                f.write(model_graph_text(m))
            t = time.perf_counter()
            result = check(path, variants=variants, language=language)
            seconds = time.perf_counter() - t
            n = len(result.results)
            out[m] = {"mode": variants, "variants": n, "seconds": seconds, "seconds_per_variant": seconds / max(n, 1),
                      "ok": result.ok}
    return out


def preview_latency(size: int, repeat: int, scene_path: str | None = None) -> dict:
    """The edit-to-PNG loop as ``watch`` runs it (compile the graph, render, tone map, write the
    PNG) with the scene's resources kept; the first iteration warms the caches and is reported apart."""
    with tempfile.TemporaryDirectory(prefix="customlit-bench-") as tmp:
        if scene_path is None:
            scene_path = os.path.join(tmp, "sphere.yaml")
            with open(scene_path, "w", encoding="utf-8") as f:
                f.write(SPHERE_SCENE)
        scene = load_scene(scene_path)
        renderer = Renderer(scene, (size, size))
        text = model_graph_text("lit")
        times = []
        for _ in range(repeat + 1):
            t = time.perf_counter()
            cg = compile_graph(load_graph_text(text, "<lit-bench>"), PROFILE)
            frame = renderer.render(cg, scene_keywords(scene))
            to_png(frame.hdr, os.path.join(tmp, "frame.png"), scene.tonemap, scene.exposure)
            times.append(time.perf_counter() - t)
    return {"size": size, "first_s": times[0], **stats(times[1:])}


def probe_throughput(models: list[str], samples: int, repeat: int) -> dict:
    """Samples per second of ``customlit.probe`` for each model's default, warm."""
    s = timing_samples(samples)
    out = {}
    for m in models:
        seconds = probe_seconds_per_sample(model_graph(m), s, repeat)
        out[m] = {"samples": samples, "seconds_per_sample": seconds, "samples_per_second": 1.0 / seconds}
    return out
