"""GLSL ES 3.00 (WebGL2) programs: every sample graph's passes in the default variant, and its
ForwardLit and ShadowCaster in the scene variants the page turns on, pass glslang's ES front end
(``#version 300 es`` selects the ES profile); the dialect states the precisions ES requires."""

from __future__ import annotations

import glob
import os
import subprocess

import pytest

from customlit.compile.pipeline import compile_graph
from customlit.emit.glsles import PRECISION_HEADER
from customlit.graph.loader import load_graph
from customlit.targets.glsl import glsl_programs
from customlit.tools import locate, tool_env

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
GRAPHS = sorted(glob.glob(os.path.join(ROOT, "graphs", "*.yaml")))
#: The variants a scene with shadows, extra lights, fog and cookies draws (Forward and Forward+).
SCENE_KEYWORDS = (
    frozenset(),
    frozenset({"_MAIN_LIGHT_SHADOWS", "_ADDITIONAL_LIGHTS", "_ADDITIONAL_LIGHT_SHADOWS", "_SHADOWS_SOFT",
               "FOG_EXP2", "_LIGHT_COOKIES", "_SCREEN_SPACE_OCCLUSION", "_REFLECTION_PROBE_BLENDING"}),
    frozenset({"_MAIN_LIGHT_SHADOWS_CASCADE", "_FORWARD_PLUS", "_ADDITIONAL_LIGHT_SHADOWS", "_SHADOWS_SOFT_HIGH",
               "LIGHTMAP_ON", "SHADOWS_SHADOWMASK", "DIRLIGHTMAP_COMBINED", "_LIGHT_LAYERS"}),
)


def _glslang() -> str:
    try:
        return locate("glslangValidator")[0]
    except Exception as exc:  # noqa: BLE001 - any lookup failure means the tool is absent
        pytest.skip(f"glslangValidator not found: {exc}")


@pytest.mark.parametrize("graph", GRAPHS, ids=lambda p: os.path.basename(p)[:-5])
def test_every_pass_validates_as_glsl_es(graph: str, tmp_path) -> None:
    tool = _glslang()
    cg = compile_graph(load_graph(graph), "urp17")
    failures = []
    for i, kws in enumerate(SCENE_KEYWORDS):
        keywords = {"ForwardLit": set(kws), "ShadowCaster": set(kws)}
        programs = glsl_programs(cg, keywords, language="glsles")
        if kws:  # the scene variants: the two passes a scene's keywords reach
            programs = {k: v for k, v in programs.items() if k in ("ForwardLit", "ShadowCaster")}
        for name, prog in programs.items():
            for stage, text in (("vert", prog.vertex), ("frag", prog.fragment)):
                assert text.startswith("#version 300 es\n")
                path = tmp_path / f"{i}.{name}.{stage}"
                path.write_text(text)
                r = subprocess.run([tool, str(path)], capture_output=True, text=True, env=tool_env("glslangValidator"))
                if r.returncode:
                    failures.append(f"{path.name}: {r.stdout.strip()[:400]}")
    assert not failures, "\n".join(failures)


def test_es_header_states_every_precision_es_leaves_undefined() -> None:
    cg = compile_graph(load_graph(os.path.join(ROOT, "graphs", "lit.yaml")), "urp17")
    frag = glsl_programs(cg, only="ForwardLit", language="glsles")["ForwardLit"].fragment
    head = frag.splitlines()[:12]
    for line in ("precision highp float;", "precision highp sampler2DShadow;"):
        assert line in head and line in PRECISION_HEADER
    # The desktop dialect is untouched by the ES one.
    desktop = glsl_programs(cg, only="ForwardLit")["ForwardLit"].fragment
    assert desktop.startswith("#version 330 core\n") and "precision highp" not in desktop
