"""Deep-scattering flicker on the project's sample skin scene (scenes/skin.yaml, graphs/skin.yaml):
frames in which the main light's direction moves by sub-texel amounts (a fixed sequence of
offsets, at most half a shadow texel at the scene's bounding radius); flicker is the mean over
covered pixels of ``|term_k+1 - term_k|``, the transmitted term (rgb mean) from the
``deep_scattering`` debug channel. Per-object flicker splits it into the ear shell and the head,
divided by each object's mean term, under the scene's own caster bias, for every thickness
filter, over the jitter sequence and a sweep that moves the ear about half a texel per frame.
bench/skin.py prints and charts it; the skin tests check its claims on small frames.
"""

from __future__ import annotations

import dataclasses
import os

import numpy as np

from bench.harness import ROOT
from customlit.compile.pipeline import compile_graph
from customlit.graph.loader import load_graph_text
from customlit.measure.skin import FILTERS, kernel_seconds_per_light, skin_variant, spirv_counts
from customlit.reference import skin as ref
from customlit.render.preview import Renderer, scene_keywords
from customlit.render.scene_yaml import load_scene

SKIN_GRAPH = os.path.join(ROOT, "graphs", "skin.yaml")
SKIN_SCENE = os.path.join(ROOT, "scenes", "skin.yaml")
#: Flicker: frames per sequence, and the largest light jitter in shadow texels.
FRAMES = 32
JITTER_TEXELS = 0.5
FLICKER_SEED = 9
FLICKER_SIZE = (160, 160)
#: The view the ear's transmitted energy is compared with the exact chords' at: the camera's
#: pixels are 1 mm wide on the ear there (2.8 mm at 160²). The rounded rim, whose chord nears 0 and
#: whose T nears 1, is a band narrower than a 160² pixel, so at 112²-160² how many pixel centres
#: happen to fall on it set 28-59 % of the analytic mean (and moved it 0.076-0.100); from 320² on
#: that share holds at 0.43-0.44.
EAR_ENERGY_SIZE = (448, 448)
#: The URP asset's caster-side shadow bias (depth, normal) during the flicker sequence: 0, so that
#: only the material's controls act (URP's bias is a project-wide constant the material cannot
#: change). None keeps the scene's own (0.5, 0.5); docs/skin.md reports both.
CASTER_BIAS: tuple[float, float] | None = (0.0, 0.0)



def flicker_graph(bias: float | None, normal_bias: float | None, filter: str = "point",
                  caster: tuple[float, float] | None = None):
    """graphs/skin.yaml with deep scattering's biases set (None: the feature defaults), its
    thickness filter and ``caster``, the light's URP bias the material repeats (None: the
    feature's defaults, URP's 1, 1)."""
    path = SKIN_GRAPH
    with open(path, encoding="utf-8") as f:
        text = f.read()
    props = ""
    if bias is not None:
        props += f"  _DSBias: {{type: float, default: {bias!r}}}\n"
    if normal_bias is not None:
        props += f"  _DSNormalBias: {{type: float, default: {normal_bias!r}}}\n"
    if caster is not None:
        props += f"  _DSCasterBias: {{type: float, default: {float(caster[0])!r}}}\n"
        props += f"  _DSCasterNormalBias: {{type: float, default: {float(caster[1])!r}}}\n"
    text = text.replace("properties:\n", "properties:\n" + props, 1)
    text = text.replace("lighting: {model: skin}", f"lighting: {{model: skin, options: {{filter: {filter}}}}}", 1)
    return compile_graph(load_graph_text(text, os.path.join(ROOT, "graphs", "skin-flicker.yaml")), "urp17")


def jitter_offsets(frames: int = FRAMES, seed: int = FLICKER_SEED) -> np.ndarray:
    """(frames, 2) light offsets in shadow texels, in [-JITTER_TEXELS, JITTER_TEXELS]: fixed."""
    return np.random.default_rng(seed).uniform(-JITTER_TEXELS, JITTER_TEXELS, (frames, 2))


def _rotated(direction: np.ndarray, offset: np.ndarray, radians_per_texel: float) -> np.ndarray:
    d = direction / np.linalg.norm(direction)
    a = np.cross(d, [0.0, 1.0, 0.0])
    a /= np.linalg.norm(a)
    b = np.cross(d, a)
    out = d + radians_per_texel * (offset[0] * a + offset[1] * b)
    return out / np.linalg.norm(out)


def sweep_offsets(frames: int = FRAMES, step: float = 0.5) -> np.ndarray:
    """(frames, 2) light offsets in shadow texels at the bounding radius: a steady drift of
    ``step`` texels per frame along one axis (the second flicker sequence)."""
    k = np.arange(frames, dtype=np.float64)
    return np.stack([step * k, 0.25 * step * k], axis=1)


def transmitted_frames(resolution: int, depth_bits: int, bias: float | None, normal_bias: float | None,
                       frames: int = FRAMES, size=FLICKER_SIZE, scene_path: str | None = None,
                       caster_bias: tuple[float, float] | None = CASTER_BIAS, filter: str = "point",
                       offsets: np.ndarray | None = None):
    """The transmitted term (h, w, 3) and thickness (h, w) of each frame of the jitter sequence
    (or of the given light ``offsets``, in texels at the bounding radius), and the covered-pixel
    mask."""
    scene = load_scene(scene_path or SKIN_SCENE)
    main = scene.main_light
    idx = scene.lights.index(main)
    shadow = dataclasses.replace(main.shadow, resolution=resolution, depth_bits=depth_bits,
                                 **({"bias": tuple(caster_bias)} if caster_bias is not None else {}))
    base = np.asarray(main.direction, dtype=np.float64)
    r = Renderer(scene, size)
    _center, radius = r.scene_bounds()
    per_texel = 2.0 / resolution  # one texel of the 2-radius-wide map, seen from the bounding radius
    cg = flicker_graph(bias, normal_bias, filter, shadow.bias)  # the material repeats the light's bias
    kws = frozenset(scene_keywords(scene) | {"_DEEP_SCATTERING"})
    terms, thick, mask = [], [], None
    for off in (jitter_offsets(frames) if offsets is None else offsets):
        d = _rotated(base, off, per_texel)
        scene.lights[idx] = dataclasses.replace(main, direction=tuple(float(x) for x in d), shadow=shadow)
        val, pos = r.render_debug(cg, kws, "deep_scattering")
        terms.append(val[..., :3].astype(np.float64))
        thick.append(val[..., 3].astype(np.float64))
        mask = pos[..., 3] > 0
    _ = radius
    return np.stack(terms), np.stack(thick), mask


def flicker(resolution: int, depth_bits: int, bias: float | None, normal_bias: float | None,
            frames: int = FRAMES, size=FLICKER_SIZE, caster_bias: tuple[float, float] | None = CASTER_BIAS) -> float:
    terms, _thick, mask = transmitted_frames(resolution, depth_bits, bias, normal_bias, frames, size,
                                             caster_bias=caster_bias)
    change = np.abs(np.diff(terms.mean(axis=-1), axis=0))  # (frames - 1, h, w)
    return float(change[:, mask].mean())


@dataclasses.dataclass(frozen=True)
class FlickerRow:
    resolution: int
    depth_bits: int
    at_zero: float
    at_default: float

    @property
    def ratio(self) -> float:
        return self.at_zero / max(self.at_default, 1e-30)


def flicker_table(resolutions=(512, 1024, 2048), bits=(16, 24, 32), log=print) -> list[FlickerRow]:
    rows = []
    for res in resolutions:
        for b in bits:
            row = FlickerRow(res, b, flicker(res, b, 0.0, 0.0), flicker(res, b, None, None))
            log(f"flicker {res} {b}-bit: bias 0 {row.at_zero:.3g}, defaults {row.at_default:.3g} ({row.ratio:.1f}x)")
            rows.append(row)
    return rows


# ---- Per-object flicker ----------------------------------------------------------------------

#: The skin scene's objects, by world x of the covered pixel: the ear shell (the thin part deep
#: scattering exists for) and the head (thick: any transmission there is false).
EAR_MIN_X = 0.17
HEAD_MAX_X = 0.12


@dataclasses.dataclass(frozen=True)
class ObjectFlicker:
    """One object's flicker over a sequence: the mean |frame-to-frame change| of the transmitted
    term (rgb mean), its mean, and their ratio (the relative flicker, what a viewer sees)."""
    flicker: float
    mean: float

    @property
    def relative(self) -> float:
        return self.flicker / max(self.mean, 1e-30)


def object_masks(positions: np.ndarray, covered: np.ndarray) -> dict[str, np.ndarray]:
    """The ear and the head of scenes/skin.yaml, from the world position of each pixel."""
    return {"ear": covered & (positions[..., 0] > EAR_MIN_X), "head": covered & (positions[..., 0] < HEAD_MAX_X)}


def object_flicker(terms: np.ndarray, mask: np.ndarray) -> ObjectFlicker:
    t = terms.mean(axis=-1)  # (frames, h, w)
    change = np.abs(np.diff(t, axis=0))[:, mask]
    return ObjectFlicker(float(change.mean()), float(t[:, mask].mean()))


def per_object_flicker(resolution: int, depth_bits: int, filter: str, sequence: str = "jitter",
                       frames: int = FRAMES, size=FLICKER_SIZE,
                       caster_bias: tuple[float, float] | None = None) -> dict[str, ObjectFlicker]:
    """Flicker of the ear and of the head under the feature's default biases and (by default)
    the scene's own URP caster bias, as users run it; ``sequence``: ``jitter`` (sub-texel random
    light offsets) or ``sweep`` (the lit ear drifts by about half a texel per frame)."""
    offsets = None
    if sequence == "sweep":
        scene = load_scene(SKIN_SCENE)
        center, radius = Renderer(scene, (8, 8)).scene_bounds()
        ear_r = max(float(np.linalg.norm(np.asarray(EAR_CENTER) - np.asarray(center))), 1e-3)
        offsets = sweep_offsets(frames, 0.5 * radius / ear_r)
    terms, _thick, covered = transmitted_frames(resolution, depth_bits, None, None, frames, size,
                                                caster_bias=caster_bias, filter=filter, offsets=offsets)
    positions = _positions(size)
    return {name: object_flicker(terms, m) for name, m in object_masks(positions, covered).items()}


#: The ear shell's centre in scenes/skin.yaml (world units), for the sweep's step.
EAR_CENTER = (0.25, 0.0, 0.0)


def _positions(size) -> np.ndarray:
    """World positions of the skin scene's pixels (the debug pass's second target)."""
    scene = load_scene(SKIN_SCENE)
    cg = flicker_graph(None, None)
    _val, pos = Renderer(scene, size).render_debug(cg, frozenset(scene_keywords(scene)), "normal")
    return pos[..., :3].astype(np.float64)


def ray_chords(points: np.ndarray, to_light: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """The distance from each point toward the light to the last surface it crosses (the one the
    shadow map holds), by Moller-Trumbore against (m, 3, 3) world triangles; 0 where none."""
    v0, e1, e2 = triangles[:, 0], triangles[:, 1] - triangles[:, 0], triangles[:, 2] - triangles[:, 0]
    h = np.cross(to_light, e2)
    a = np.einsum("ij,ij->i", e1, h)
    ok = np.abs(a) > 1e-14
    inv = np.where(ok, 1.0 / np.where(ok, a, 1.0), 0.0)
    out = np.zeros(len(points))
    for k, p in enumerate(points):
        s = p - v0
        u = inv * np.einsum("ij,ij->i", s, h)
        q = np.cross(s, e1)
        v = inv * (q @ to_light)
        t = inv * np.einsum("ij,ij->i", e2, q)
        hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 1e-6)
        out[k] = t[hit].max() if hit.any() else 0.0
    return out


def ear_energy_analytic(size=FLICKER_SIZE) -> tuple[float, np.ndarray]:
    """The ear's mean transmitted term (rgb and pixel mean) from the exact chord of the scene's
    own meshes along the light (``ray_chords``) through ``reference.skin``, and the ear mask."""
    scene = load_scene(SKIN_SCENE)
    cg = flicker_graph(None, None)
    normal, pos = Renderer(scene, size).render_debug(cg, frozenset(scene_keywords(scene)), "normal")
    ear = object_masks(pos[..., :3].astype(np.float64), pos[..., 3] > 0)["ear"]
    P = pos[..., :3][ear].astype(np.float64)
    Ng = normal[..., :3][ear].astype(np.float64)
    Ng /= np.linalg.norm(Ng, axis=1, keepdims=True)
    main = scene.main_light
    L = np.asarray(main.to_light, np.float64)
    L /= np.linalg.norm(L)
    tris = np.concatenate([m.positions[m.indices].astype(np.float64) for m in scene.meshes()])
    chord = ray_chords(P, L, tris)
    n = len(P)
    base = np.asarray(cg.graph.properties["_BaseColor"].default[:3], np.float64)
    strength = float(cg.graph.properties["_DSStrength"].default)
    term = ref.deep_scattering(base, chord * 1000.0, np.broadcast_to(L, (n, 3)), Ng, main.radiance, np.ones(n),
                               np.full(n, strength))
    return float(term.mean()), ear


# ---- Thickness filters: per-object flicker against cost -------------------------------------------

@dataclasses.dataclass(frozen=True)
class FilterRow:
    filter: str
    resolution: int
    depth_bits: int
    sequence: str
    ear: ObjectFlicker
    head: ObjectFlicker


@dataclasses.dataclass(frozen=True)
class FilterCost:
    filter: str
    spirv: int  # setup + one light + the transmitted term, spirv-opt -O
    seconds_per_light: float


def filter_table(resolutions=(1024, 2048), bits=(16, 24), frames: int = FRAMES,
                 log=print) -> tuple[list[FilterRow], list[FilterCost]]:
    """Every filter at every map size, depth format and sequence, as users run it (the scene's
    own caster bias, the feature's default biases), and each filter's cost."""
    costs = []
    for f in FILTERS:
        cg = skin_variant("65x32", f)
        costs.append(FilterCost(f, spirv_counts(cg, True).total, kernel_seconds_per_light(cg, True)))
        log(f"filter {f}: {costs[-1].spirv} SPIR-V instructions, {costs[-1].seconds_per_light * 1e9:.1f} ns per light")
    rows = []
    for res in resolutions:
        for b in bits:
            for seq in ("jitter", "sweep"):
                for f in FILTERS:
                    o = per_object_flicker(res, b, f, seq, frames=frames)
                    rows.append(FilterRow(f, res, b, seq, o["ear"], o["head"]))
                    log(f"filter {f} {res} {b}-bit {seq}: ear {o['ear'].flicker:.3g} / {o['ear'].mean:.3g} "
                        f"= {o['ear'].relative:.4f}; head {o['head'].flicker:.3g} / {o['head'].mean:.3g}", flush=True)
    return rows, costs
