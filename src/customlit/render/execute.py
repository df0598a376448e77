"""``check --execute``: each checked forward variant rendered with the GLSL programs and with
the shipped HLSL (``render/hlsl_exec.py``'s translation), and the two HDR images compared.

The driver sits above the renderer it draws with; the translation it relies on sits below it, so
the renderer can draw either language without importing this module.
"""

from __future__ import annotations

import time

import numpy as np

from customlit.errors import CustomLitError, SourcePos
from customlit.render.hlsl_exec import LANGUAGES, REL, Execution, compare_frames, require_spirv_cross
from customlit.render.material import material_settings
from customlit.render.preview import Renderer
from customlit.render.scene_yaml import load_scene
from customlit.targets.check_plan import plan
from customlit.targets.player import scene_keywords
from customlit.targets.variants import material_lines


def checked_forward_variants(cg, scene, mode: str, skip: frozenset = frozenset()) -> tuple[list, set[str]]:
    """The ForwardLit keyword sets ``check --variants MODE`` compiles for ``cg`` (under ``scene``
    for ``scene`` mode), less ``skip``, and the material's own keywords among them."""
    # --variants scene: exactly the variants this scene keeps (targets/variant_report.py).
    kept = frozenset(scene_keywords(scene, cg.profile)) if mode == "scene" else None
    variants = list(dict.fromkeys(u.keywords for u in plan(cg, mode, kept)
                                  if u.pass_name == "ForwardLit" and u.language == "glsl"
                                  and frozenset(u.keywords) not in skip))
    own = {v for line in material_lines(cg, "ForwardLit") for v in line.values if v != "_"}
    return variants, own


def render_forward_variant(renderers, cg, kws, own: set[str]) -> list[np.ndarray]:
    """The HDR image of one forward variant from each renderer (the material's own keywords
    set on the material, the scene's through the renderer)."""
    overrides = {k: k in kws for k in sorted(own)}
    frames = []
    for r in renderers:
        r.set_material(cg, material_settings(cg, overrides, {}))
        frames.append(r.render(cg, frozenset(kws - own), overrides).hdr)
        r.release_programs()  # one variant's programs are not drawn again (Renderer.release_programs)
    return frames


def execute_variants(cg, scene_path: str, mode: str, size: tuple[int, int] = (64, 64),
                     progress=None, skip: frozenset = frozenset()) -> list[Execution]:
    """Render every checked ForwardLit variant of ``cg`` (``mode`` as ``check --variants``) under
    the scene with the GLSL programs and with the shipped HLSL, and compare the HDR targets.
    ``skip``: keyword sets already executed (under another scene), left out here."""
    require_spirv_cross()
    scene = load_scene(scene_path)
    variants, own = checked_forward_variants(cg, scene, mode, skip)
    renderers = [Renderer(scene, size, lang) for lang in LANGUAGES]
    out = []
    for i, kws in enumerate(variants):
        try:
            frames = render_forward_variant(renderers, cg, kws, own)
        except CustomLitError as exc:
            out.append(Execution(frozenset(kws), float("inf"), 0.0, size[0] * size[1], size[0] * size[1], exc.message))
            continue
        max_rel, identical, differing = compare_frames(*frames)
        out.append(Execution(frozenset(kws), max_rel, identical, differing, size[0] * size[1]))
        if progress is not None:
            progress(i + 1, len(variants))
    return out


def require_scene(scene: str | None) -> None:
    if not scene:
        raise CustomLitError("check --execute needs a scene to render under", SourcePos("<command line>", 1, 1),
                             "add --scene scenes/sphere.yaml")


def execute_report(compiled, args) -> int:
    """``check --execute --scene S``: one line per forward variant with its largest HLSL-vs-GLSL
    difference; the number of variants that differ beyond rounding."""
    require_scene(getattr(args, "scene", None))
    failed = 0
    for cg in compiled:
        t0 = time.perf_counter()
        results = execute_variants(cg, args.scene, args.variants, tuple(args.size))
        for e in results:
            kws = " ".join(sorted(e.keywords)) or "default"
            print(f"{cg.graph.path}: execute ForwardLit [{kws}]: max relative difference {e.max_rel:.3g}, "
                  f"{100 * e.identical:.1f}% bit for bit, {e.differing_pixels}/{e.pixels} pixels beyond {REL:g}: "
                  f"{e.verdict}")
            failed += e.verdict == "DIFFER" or e.error is not None
        print(f"{cg.graph.path}: {len(results)} forward variants executed under {args.scene} "
              f"in {time.perf_counter() - t0:.1f} s")
    return failed
