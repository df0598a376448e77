"""Issue 21 item 1: the shipped HLSL executed. The probe of every sample graph runs the HLSL
emitter's code (glslang's HLSL front end -> SPIR-V -> SPIRV-Cross -> GLSL on the same GL
context) and must agree with the GLSL emitter's within 1e-5 relative, bit for bit where it does;
a deliberately broken HLSL table entry must make the comparison fail."""

from __future__ import annotations

import numpy as np
import pytest
import test_cloth
import test_custom_lighting
import test_hair
import test_probe_lit
import test_probe_unlit
import test_skin

import customlit
from conftest import ROOT
from customlit.render import probe as probe_module
from customlit.render.hlsl_exec import spirv_cross

pytestmark = pytest.mark.skipif(spirv_cross() is None, reason="spirv-cross is not installed "
                                "(apt-get install spirv-cross; .ci/run installs it)")

REL = 1e-5
# Below this magnitude a result is cancellation residue near black: HLSL's mad() is fused by
# glslang (SPIR-V Fma) where the GLSL emitter's a * b + c rounds twice, one ulp that a difference
# of nearly equal terms magnifies. 1e-6 is far below what 8-bit or half-float output resolves.
FLOOR = 1e-6
GRAPHS = sorted(p.name for p in (ROOT / "graphs").glob("*.yaml"))
# The sample sets the model's own probe tests use (their ranges and adversarial cases).
MODEL_TESTS = {"lit": test_probe_lit, "hair": test_hair, "cloth": test_cloth, "skin": test_skin,
               "custom": test_custom_lighting}


def _unit(a: np.ndarray) -> np.ndarray:
    return a / np.linalg.norm(a, axis=-1, keepdims=True)


def _compiled(graph: str):
    return probe_module._compiled(str(ROOT / "graphs" / graph))[1]


def _known(cg) -> set[str]:
    return set(probe_module.GEOMETRY) | {"light_color", "attenuation"} | {p.name for p in cg.spec.ports}


def random_samples(cg, n: int = 100_000, seed: int = 21) -> dict[str, np.ndarray]:
    """Every geometry input and every master port random (ports in [0, 1]), then the model's own
    test ranges on top (toon's Glossiness in [1, 128] ...)."""
    rng = np.random.default_rng(seed)
    s = {k: _unit(rng.normal(size=(n, 3))) for k in probe_module.GEOMETRY}
    s["light_color"] = rng.uniform(0.2, 3.0, (n, 3))
    s["attenuation"] = rng.uniform(0.0, 1.0, n)
    for p in cg.spec.ports:
        s[p.name] = rng.uniform(0.0, 1.0, (n, p.type.dim) if p.type.dim > 1 else n)
    s.pop("NormalTS", None), s.pop("TangentTS", None)  # the probe does not read tangent-space ports
    own = MODEL_TESTS.get(cg.spec.name)
    if own is not None:
        s.update(own.random_samples(n))
    elif cg.spec.name == "unlit":
        s.update(test_probe_unlit.samples(n))
    known = _known(cg)
    return {k: np.asarray(v, dtype=np.float32) for k, v in s.items() if k in known}


def adversarial_samples(cg) -> dict[str, np.ndarray]:
    own = MODEL_TESTS.get(cg.spec.name)
    s = own.adversarial_samples() if own is not None else test_probe_unlit.samples(4096)
    known = _known(cg)
    return {k: np.asarray(v, dtype=np.float32) for k, v in s.items() if k in known}


def disagreement(glsl: np.ndarray, hlsl: np.ndarray) -> float:
    """The largest relative difference (0 where bit for bit; inf where only one is NaN), relative
    to the larger magnitude and at least FLOOR."""
    same = (glsl == hlsl) | (np.isnan(glsl) & np.isnan(hlsl))
    if same.all():
        return 0.0
    scale = np.maximum(np.maximum(np.abs(glsl), np.abs(hlsl)), FLOOR)
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = np.where(same, 0.0, np.abs(glsl - hlsl) / scale)
    return float(np.nan_to_num(rel, nan=np.inf).max())


@pytest.mark.parametrize("graph", GRAPHS)
@pytest.mark.parametrize("kind", ["random", "adversarial"])
def test_hlsl_probe_agrees_with_glsl(graph, kind):
    cg = _compiled(graph)
    s = random_samples(cg) if kind == "random" else adversarial_samples(cg)
    glsl = customlit.probe(cg, s)
    hlsl = customlit.probe(cg, s, language="hlsl")
    assert hlsl.shape == glsl.shape
    assert disagreement(glsl, hlsl) <= REL, f"{graph} {kind}: max relative difference {disagreement(glsl, hlsl)}"


@pytest.mark.parametrize("graph", [g for g in GRAPHS if g != "unlit.yaml"])
def test_hlsl_indirect_agrees_with_glsl(graph):
    cg = _compiled(graph)
    s = random_samples(cg, n=20_000)
    s.pop("L"), s.pop("light_color"), s.pop("attenuation")
    sh = np.random.default_rng(3).uniform(0.0, 0.5, (9, 3))
    glsl = customlit.probe(cg, s, indirect=True, sh=sh, env_color=(0.3, 0.5, 0.7))
    hlsl = customlit.probe(cg, s, indirect=True, sh=sh, env_color=(0.3, 0.5, 0.7), language="hlsl")
    assert disagreement(glsl, hlsl) <= REL


def test_hlsl_probe_is_not_the_glsl_program():
    """The HLSL path links SPIRV-Cross's output, not the GLSL emitter's text."""
    from customlit.render.hlsl_exec import MappedProgram

    cg = _compiled("lit.yaml")
    src, _t, _l = probe_module._program_source(probe_module._compiled(cg)[0], False, frozenset(), frozenset(),
                                                   language="hlsl")
    assert "float4 main(" in src and "#version" not in src
    prog = probe_module._program(customlit_ctx(), src, "hlsl")
    assert isinstance(prog, MappedProgram)
    assert prog.gl_names("probeGeom0") == ["SPIRV_Cross_CombinedprobeGeom0SPIRV_Cross_DummySampler"]


def customlit_ctx():
    from customlit.render.context import gl_context

    return gl_context()


def test_a_broken_hlsl_table_entry_makes_the_comparison_fail(monkeypatch):
    """Swap one intrinsic in the HLSL emitter's table (saturate printed as a plain copy): the
    executed HLSL must then disagree with the GLSL, so agreement is not vacuous."""
    from customlit.emit import hlsl

    cg = _compiled("lit.yaml")
    for m in cg.library.values():  # frozen library modules memoise their printed text per dialect
        monkeypatch.setitem(m.__dict__, "_printed", {})
    original = hlsl.HLSL.__init__

    def broken(self):
        original(self)
        self.intrinsics = {**self.intrinsics, "saturate": "({0})"}

    monkeypatch.setattr(hlsl.HLSL, "__init__", broken)
    probe_module._program_source.cache_clear()
    try:
        s = random_samples(cg, n=4096)
        s["light_color"] = s["light_color"] * 4.0
        glsl = customlit.probe(cg, s)
        bad = customlit.probe(cg, s, language="hlsl")
    finally:
        probe_module._program_source.cache_clear()
    assert disagreement(glsl, bad) > REL


def test_probe_cli_language_hlsl(run_cli, tmp_path):
    cg = _compiled("toon.yaml")
    s = random_samples(cg, n=2048)
    np.savez(tmp_path / "in.npz", **s)
    for lang in ("glsl", "hlsl"):
        code, _out, err = run_cli("probe", str(ROOT / "graphs" / "toon.yaml"), "--inputs", tmp_path / "in.npz",
                                  "--out", tmp_path / f"{lang}.npy", "--language", lang)
        assert code == 0, err
    assert disagreement(np.load(tmp_path / "glsl.npy"), np.load(tmp_path / "hlsl.npy")) <= REL


# ---- whole passes: the preview's ForwardLit, ShadowCaster and DepthOnly as shipped HLSL -------

SIZE = (64, 64)
# Each sample graph under the scene it is meant for; lit also under the light-loop, lightmap
# and shadow scenes.
SCENE_OF = {"cloth.yaml": "cloth", "foliage.yaml": "foliage", "hair.yaml": "hair", "skin.yaml": "skin",
            "water.yaml": "water"}
PREVIEWS = [(g, SCENE_OF.get(g, "sphere")) for g in GRAPHS] + [("lit.yaml", s) for s in
                                                               ("lights", "lightmap", "shadow_test")]
SHADOW_KEYWORDS = {"_MAIN_LIGHT_SHADOWS", "_MAIN_LIGHT_SHADOWS_CASCADE", "_MAIN_LIGHT_SHADOWS_SCREEN",
                   "_ADDITIONAL_LIGHT_SHADOWS", "_SHADOWS_SOFT", "_SHADOWS_SOFT_LOW", "_SHADOWS_SOFT_MEDIUM",
                   "_SHADOWS_SOFT_HIGH"}


@pytest.fixture(scope="module")
def renderers():
    """(GLSL, HLSL) renderers per scene, shared by the graphs drawn under it."""
    from customlit.render.preview import Renderer
    from customlit.render.scene_yaml import load_scene

    cache = {}

    def get(scene: str):
        if scene not in cache:
            s = load_scene(str(ROOT / "scenes" / f"{scene}.yaml"))
            cache[scene] = (s, Renderer(s, SIZE, "glsl"), Renderer(s, SIZE, "hlsl"))
        return cache[scene]
    return get


def _render_both(renderers, graph: str, scene: str, drop=frozenset()):
    from customlit.render.material import material_settings
    from customlit.render.preview import scene_keywords

    s, glsl, hlsl = renderers(scene)
    cg = _compiled(graph)
    frames = []
    for r in (glsl, hlsl):
        settings = material_settings(cg)
        r.set_material(cg, settings)
        frames.append(r.render(cg, scene_keywords(s, settings.keywords) - drop, settings.keywords))
    assert frames[0].keywords == frames[1].keywords
    return frames[0].hdr, frames[1].hdr, frames[0].keywords


@pytest.mark.parametrize(("graph", "scene"), PREVIEWS)
def test_hlsl_preview_agrees_with_glsl(renderers, graph, scene):
    """Every pixel of the scene's variant, shadows included, within 1e-5 relative (the GLSL
    prints mul as the dot products SPIR-V makes of HLSL's, so shadow coordinates are the same
    bits; measured: at most 2e-7), most of them bit for bit."""
    from customlit.render.hlsl_exec import compare_frames

    glsl, hlsl, kws = _render_both(renderers, graph, scene)
    max_rel, identical, differing = compare_frames(glsl, hlsl)
    assert max_rel <= REL and differing == 0 and identical > 0.5, (kws, max_rel, identical)


@pytest.mark.parametrize(("graph", "scene"), PREVIEWS)
def test_hlsl_preview_without_shadows_agrees(renderers, graph, scene):
    """With the shadow keywords off: textures sampled at a computed coordinate (lightmaps, LUTs,
    detail maps, ramps) read the same texels with the same weights, every pixel within 1e-5."""
    from customlit.render.hlsl_exec import compare_frames

    glsl, hlsl, kws = _render_both(renderers, graph, scene, drop=frozenset(SHADOW_KEYWORDS))
    max_rel, _identical, differing = compare_frames(glsl, hlsl)
    assert max_rel <= REL and differing == 0, (sorted(kws), max_rel, differing)


def test_a_broken_hlsl_table_entry_makes_the_preview_differ(monkeypatch):
    """The same swapped intrinsic in the shipped passes: most pixels move, the verdict is DIFFER."""
    from customlit.emit import hlsl
    from customlit.render.execute import execute_variants
    from customlit.render.hlsl_exec import compare_frames
    from customlit.targets import urp

    cg = _compiled("lit.yaml")
    for m in cg.library.values():
        monkeypatch.setitem(m.__dict__, "_printed", {})
    original = hlsl.HLSL.__init__

    def broken(self):
        original(self)
        self.intrinsics = {**self.intrinsics, "saturate": "({0})"}

    monkeypatch.setattr(hlsl.HLSL, "__init__", broken)
    urp._include_library.cache_clear()
    try:
        (e,) = execute_variants(cg, str(ROOT / "scenes" / "sphere.yaml"), "default", SIZE)
    finally:
        urp._include_library.cache_clear()
    assert e.verdict == "DIFFER" and e.max_rel > 1e-3, e
    assert compare_frames(np.zeros((2, 2, 3)), np.ones((2, 2, 3)))[2] == 4


def test_check_execute_reports_each_forward_variant(run_cli):
    code, out, err = run_cli("check", str(ROOT / "graphs" / "unlit.yaml"), "--variants", "default", "--execute",
                             "--scene", str(ROOT / "scenes" / "sphere.yaml"), "--size", "32", "32")
    assert code == 0, out + err
    line = next(ln for ln in out.splitlines() if "execute ForwardLit" in ln)
    assert "max relative difference" in line and line.endswith("agree")
    assert "0 executed variants differ" in out


def test_check_execute_scene_renders_exactly_the_kept_forward_variants(run_cli):
    """``check --variants scene --execute --scene S``: the ForwardLit variants the scene keeps."""
    scene = str(ROOT / "scenes" / "sphere.yaml")
    kept = next(v for v in customlit.variants(ROOT / "graphs" / "unlit.yaml", scene=scene)
                if v.pass_name == "ForwardLit").kept_variants
    code, out, err = run_cli("check", str(ROOT / "graphs" / "unlit.yaml"), "--variants", "scene", "--execute",
                             "--scene", scene, "--size", "16", "16", "--language", "glsl")
    assert code == 0, out + err
    executed = {ln.split("[", 1)[1].split("]", 1)[0] for ln in out.splitlines() if "execute ForwardLit" in ln}
    assert executed == {" ".join(k) or "default" for k in kept} and len(kept) == 2


def test_check_execute_needs_a_scene(run_cli):
    code, out, err = run_cli("check", str(ROOT / "graphs" / "unlit.yaml"), "--variants", "default", "--execute")
    assert code == 2 and "needs a scene" in err and "Traceback" not in err


# ---- the models' option sets and keywords, each with its data tables bound --------------------

def _option_graphs():
    out = [(f"cloth {o}", lambda o=o: test_cloth.variant(**o), None) for o in test_cloth.OPTION_SETS]
    out.append(("cloth sheen: zeltner", lambda: test_cloth.variant(sheen="zeltner"), None))
    out.append(("hair _MICRO_SHADOW off", lambda: test_hair.variant(), {"_MICRO_SHADOW": False}))
    out.append(("skin _DEEP_SCATTERING on", lambda: test_skin.variant(), {"_DEEP_SCATTERING": True}))
    return out


@pytest.mark.parametrize(("label", "make", "overrides"), _option_graphs(), ids=[o[0] for o in _option_graphs()])
def test_hlsl_probe_agrees_for_every_option_set(label, make, overrides):
    cg = make()
    for s, indirect in ((random_samples(cg, n=20_000), False), (adversarial_samples(cg), False),
                        (random_samples(cg, n=20_000), True)):
        if indirect:
            s = {k: v for k, v in s.items() if k not in ("L", "light_color", "attenuation")}
        kw = {"indirect": True, "sh": np.full((9, 3), 0.2), "env_color": (0.3, 0.5, 0.7)} if indirect else {}
        glsl = customlit.probe(cg, s, variant=overrides, **kw)
        hlsl = customlit.probe(cg, s, variant=overrides, language="hlsl", **kw)
        assert disagreement(glsl, hlsl) <= REL, (label, indirect, disagreement(glsl, hlsl))


def test_preview_cli_language_hlsl(run_cli, tmp_path):
    out = tmp_path / "hlsl.png"
    code, stdout, err = run_cli("preview", str(ROOT / "graphs" / "lit.yaml"), "--scene",
                                str(ROOT / "scenes" / "sphere.yaml"), "--out", out, "--size", "32", "32",
                                "--language", "hlsl")
    assert code == 0, stdout + err
    assert out.stat().st_size > 0
