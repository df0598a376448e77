"""Deep scattering from a shadowed spot light (skin's ``deep_lights: additional``) on the sample
skin scene: scenes/skin.yaml with its key spot moved behind the ear shell, casting hard shadows
into the preview's additional-light atlas. The ear's transmitted energy (the spot's term, rgb and
pixel mean) at two tile sizes of that atlas, against the exact chords of a ray cast from every ear
pixel toward the spot's position through the scene's own meshes (``reference.skin``). The tile is
what URP gives the light (here the light's resolution halved, as the preview lays its atlas out),
so a bias counted in the tile's texels would move the recovered thickness with it; docs/skin.md
(*Spot and point lights*, *Biases*) reports the table, tests/test_skin_spot_energy.py holds it.
"""

from __future__ import annotations

import dataclasses
import functools
import os

import numpy as np

from bench.harness import ROOT
from bench.skin_flicker import SKIN_GRAPH, SKIN_SCENE, object_masks, ray_chords
from customlit.compile.pipeline import CompiledGraph, compile_graph
from customlit.graph.loader import load_graph_text
from customlit.reference import skin as ref
from customlit.render.preview import Renderer, scene_keywords
from customlit.render.scene import Scene
from customlit.render.scene_yaml import load_scene

#: The spot behind the ear (world units; scenes/skin.yaml's ear shell is centred on x = 0.25).
SPOT_POSITION = (0.33, 0.05, -0.6)
SPOT_TARGET = (0.25, 0.0, 0.0)
SPOT_ANGLE = 30.0
#: The point light on the same line, nearer: a 90° cube face's texel is 2 d / tile at distance d
#: (3.7x a 30° spot's), so at the spot's 0.6 it would be 1.2-2.3 mm, the ear's own thickness.
_BEHIND = np.subtract(SPOT_POSITION, SPOT_TARGET)
POINT_POSITION = tuple(float(x) for x in np.add(SPOT_TARGET, 0.2 * _BEHIND / np.linalg.norm(_BEHIND)))
#: The spot's URP Depth and Normal Bias: the scene's main light's, so that the one pair the
#: material repeats (_DSCasterBias, _DSCasterNormalBias) is every shadowed light's.
CASTER_BIAS = (0.5, 0.5)
#: The spot's shadow resolutions measured: the preview's tile is half of it (512 and 1024 texels).
RESOLUTIONS = (1024, 2048)
ENERGY_SIZE = (112, 112)


def _unit(v) -> np.ndarray:
    v = np.asarray(v, np.float64)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def spot_scene(resolution: int, caster_bias: tuple[float, float] = CASTER_BIAS,
               kind: str = "spot") -> tuple[Scene, int]:
    """scenes/skin.yaml with the spot behind the ear at ``resolution`` (its tile: half that), and
    the spot's index among the additional lights; ``kind`` point: a point light there instead
    (the ear lies in its +Z cube face). The main light keeps its shadows (the skin graph's
    keyword reads them) at a small map: its term is not measured here."""
    scene = load_scene(SKIN_SCENE)
    spot = next(lt for lt in scene.lights if lt.type == "spot")
    shadow = dataclasses.replace(spot.shadow, resolution=resolution, bias=tuple(caster_bias))
    position = SPOT_POSITION if kind == "spot" else POINT_POSITION
    moved = dataclasses.replace(spot, type=kind, position=position, shadows="hard", spot_angle=SPOT_ANGLE,
                                shadow=shadow,
                                direction=tuple(float(x) for x in _unit(np.subtract(SPOT_TARGET, SPOT_POSITION))))
    scene.lights[scene.lights.index(spot)] = moved
    main = scene.main_light
    scene.lights[scene.lights.index(main)] = dataclasses.replace(
        main, shadow=dataclasses.replace(main.shadow, resolution=512))
    return scene, scene.additional_lights.index(moved)


def spot_graph(filter: str, bias: float | None = None, normal_bias: float | None = None,
               caster: tuple[float, float] = CASTER_BIAS) -> CompiledGraph:
    """graphs/skin.yaml with ``deep_lights: additional`` under ``filter``, the receiver biases set
    (None: the feature's defaults) and the lights' URP bias repeated in the material."""
    return _spot_graph(filter, bias, normal_bias, tuple(float(x) for x in caster))


@functools.cache
def _spot_graph(filter: str, bias: float | None, normal_bias: float | None,
                caster: tuple[float, float]) -> CompiledGraph:
    with open(SKIN_GRAPH, encoding="utf-8") as f:
        text = f.read()
    props = f"  _DSCasterBias: {{type: float, default: {caster[0]!r}}}\n"
    props += f"  _DSCasterNormalBias: {{type: float, default: {caster[1]!r}}}\n"
    if bias is not None:
        props += f"  _DSBias: {{type: float, default: {float(bias)!r}}}\n"
    if normal_bias is not None:
        props += f"  _DSNormalBias: {{type: float, default: {float(normal_bias)!r}}}\n"
    text = text.replace("properties:\n", "properties:\n" + props, 1)
    text = text.replace("lighting: {model: skin}",
                        f"lighting: {{model: skin, options: {{deep_lights: additional, filter: {filter}}}}}", 1)
    return compile_graph(load_graph_text(text, os.path.join(ROOT, "graphs", "skin-spot.yaml")), "urp17")


def _keywords(scene: Scene) -> frozenset[str]:
    return frozenset(scene_keywords(scene) | {"_DEEP_SCATTERING"})


@dataclasses.dataclass(frozen=True)
class EarCase:
    """The ear's pixels in the view (``mask``), the exact chord toward the light of each (world
    units) and the term those chords transmit (``reference.skin``)."""

    mask: np.ndarray
    chord: np.ndarray
    term: np.ndarray

    @property
    def analytic(self) -> float:
        return float(self.term.mean())


def ear_terms(resolution: int, filter: str, size=ENERGY_SIZE, bias: float | None = None,
              normal_bias: float | None = None, caster_bias: tuple[float, float] = CASTER_BIAS,
              kind: str = "spot") -> tuple[np.ndarray, np.ndarray]:
    """The spot's (or point light's: ``kind``) transmitted term on each ear pixel (rgb mean) and
    the thickness its read recovered (world units, -1: none), in :func:`ear_case`'s order, at
    ``resolution``."""
    scene, index = spot_scene(resolution, caster_bias, kind)
    cg = spot_graph(filter, bias, normal_bias, caster_bias)
    val, _pos = Renderer(scene, size).render_debug(cg, _keywords(scene), "additional_deep_scattering", index=index)
    ear = val[ear_case(size, kind).mask].astype(np.float64)
    return ear[:, :3].mean(axis=-1), ear[:, 3]


def ear_energy(resolution: int, filter: str, size=ENERGY_SIZE, bias: float | None = None,
               normal_bias: float | None = None, caster_bias: tuple[float, float] = CASTER_BIAS,
               kind: str = "spot") -> float:
    """The ear's mean transmitted term (rgb and pixel mean) at ``resolution``."""
    return float(ear_terms(resolution, filter, size, bias, normal_bias, caster_bias, kind)[0].mean())


@functools.cache
def ear_case(size=ENERGY_SIZE, kind: str = "spot") -> EarCase:
    """The ear's pixels and their exact chords: a ray cast from each toward the light's position
    (``ray_chords``) through the scene's own meshes, and the term through ``reference.skin``,
    with the light's distance and cone attenuation as the preview evaluates it."""
    scene, index = spot_scene(RESOLUTIONS[0], kind=kind)
    cg = spot_graph("point")
    r = Renderer(scene, size)
    kws = _keywords(scene)
    normal, pos = r.render_debug(cg, kws, "normal")
    atten, _pos = r.render_debug(cg, kws, "additional_attenuation", index=index)
    ear = object_masks(pos[..., :3].astype(np.float64), pos[..., 3] > 0)["ear"]
    P = pos[..., :3][ear].astype(np.float64)
    Ng = _unit(normal[..., :3][ear])
    light = scene.additional_lights[index]
    L = _unit(np.asarray(light.position) - P)
    tris = np.concatenate([m.positions[m.indices].astype(np.float64) for m in scene.meshes()])
    chord = np.array([ray_chords(P[k:k + 1], L[k], tris)[0] for k in range(len(P))])
    n = len(P)
    base = np.asarray(cg.graph.properties["_BaseColor"].default[:3], np.float64)
    strength = float(cg.graph.properties["_DSStrength"].default)
    term = ref.deep_scattering(base, chord * 1000.0, L, Ng, light.radiance, atten[..., 0][ear].astype(np.float64),
                               np.full(n, strength))
    return EarCase(ear, chord, term.mean(axis=-1))


#: The lights' URP (Depth Bias, Normal Bias) pairs the table measures; the receiver's biases are
#: the feature's defaults, except for the ``none`` rows (every bias 0).
CASTER_BIASES = ((0.5, 0.0), (0.5, 0.5))


def energy_table(filters=("point", "bilinear", "tent"), kinds=("spot", "point"), size=(160, 160),
                 log=print) -> list[tuple[str, str, str, float, float, float]]:
    """Rows (light, filter, biases, ray cast, energy at tile 512, at tile 1024) for docs/skin.md."""
    rows = []
    for kind in kinds:
        case = ear_case(size, kind)
        log(f"{kind} behind the ear, {size[0]}x{size[1]}: ray cast {case.analytic:.4f} over {len(case.chord)} pixels")
        for f in filters:
            settings = [("none", (0.0, 0.0), 0.0)] + [(f"defaults, URP {c[0]:g}/{c[1]:g}", c, None)
                                                       for c in CASTER_BIASES]
            for label, caster, receiver in settings:
                e = [ear_energy(res, f, size, receiver, receiver, caster, kind) for res in RESOLUTIONS]
                rows.append((kind, f, label, case.analytic, e[0], e[1]))
                log(f"| {kind} | {f} | {label} | {e[0]:.4f} ({e[0] / case.analytic:.2f}x) | "
                    f"{e[1]:.4f} ({e[1] / case.analytic:.2f}x) | {max(e) / min(e):.2f} |", flush=True)
    return rows


if __name__ == "__main__":
    energy_table()
