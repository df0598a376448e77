"""The GLSL target: GLSL 330 core vertex/fragment programs for each pass, for the preview
renderer, the probe and validation. The library (runtime, model, light loop) and the graph's
surface function are printed by the GLSL dialect; templates/glsl holds only the stage glue."""

from __future__ import annotations

import os
import re
from dataclasses import dataclass

from customlit.compile.pipeline import CompiledGraph, emitted_passes, flips_back_faces, vertex_functions
from customlit.compile.scene_textures import glsl_declarations as scene_glsl_declarations
from customlit.emit.glsl import GLSL, sampled_uniform
from customlit.emit.glsl_half import GLSLHalf
from customlit.emit.glsles import GLSLES, PRECISION_HEADER
from customlit.emit.graft_depth import bounded
from customlit.lang import ast as A
from customlit.limits import deep_recursion
from customlit.nodes.runtime_globals import glsl_declarations as runtime_glsl_declarations
from customlit.targets.library import glsl_uniforms, graph_target_modules, print_library
from customlit.targets.surface import surface_defines
from customlit.targets.templates import environment, template_text

_IDENT = re.compile(r"\b([A-Za-z_][A-Za-z0-9_]*)\s*\(")


@dataclass(frozen=True)
class GLSLProgram:
    pass_name: str
    vertex: str
    fragment: str
    defines: tuple[str, ...]


def print_stage(cg: CompiledGraph, pass_name: str, stage: str, defines: list[str], body: str,
                source: str, precision: str = "float", language: str = "glsl") -> str:
    """The whole stage. The library text does not depend on the defines, so it is printed once
    per pass and stage and cached on the compiled graph (a check prints dozens of variants).
    ``language``: ``glsl`` (3.30 core, the preview's) or ``glsles`` (ES 3.00, WebGL2's); each has
    its program template, ``templates/<language>/program.j2``."""
    key = (pass_name, stage, body) if precision == "float" else (pass_name, stage, body, precision)
    if language != "glsl":
        key = (*key, language)
    cache = cg.__dict__.setdefault("_glsl_cache", {})
    if key not in cache:
        cache[key] = _library_text(cg, pass_name, body, precision, language)
    env = environment()
    return env.get_template(f"{language}/program.j2").render(
        pass_name=pass_name, stage=stage, source=source, defines=defines, precision_header=PRECISION_HEADER,
        urp_defines=template_text("glsl/urp_defines.glsl"), library=cache[key], body=body).rstrip() + "\n"


def _library_text(cg: CompiledGraph, pass_name: str, body: str, precision: str = "float",
                  language: str = "glsl") -> str:
    ps = cg.passes[pass_name]
    # The graph's own functions with their long chains of temporaries cut (emit/graft_depth.py).
    functions = [*ps.custom_functions, ps.function, *vertex_functions(cg, pass_name)]
    surface_mod = A.Module("<graph>", [bounded(f) for f in functions])
    dialect_class = GLSLES if language == "glsles" else GLSLHalf if precision == "half" else GLSL
    dialect = dialect_class(frozenset(cg.builder.inline_samplers))
    library = print_library(graph_target_modules(cg, "glsl") + [surface_mod], set(_IDENT.findall(body)), dialect)
    kinds = {t: cg.graph.properties[t].texture_kind.glsl for t in cg.textures()}
    uniforms = glsl_uniforms(cg.uniforms()) + [f"uniform {kinds[t]} {t};" for t in cg.textures()]
    # A binding per texture and inline sampler state the printed code reads (nodes' or bodies').
    uniforms += [f"uniform {kinds.get(t, 'sampler2D')} {sampled_uniform(t, s)};" for t, s in sorted(dialect.sampled)]
    uniforms += scene_glsl_declarations(ps)
    uniforms += runtime_glsl_declarations(cg.referenced_names())
    # The fragment's reads of custom interpolators: globals the fragment input fills from the varyings.
    uniforms += [f"{ty} {name};" for _s, _m, name, _t, ty, _l in cg.interpolator_context(pass_name)["interp_packed"]]
    # Material uniforms go before the library: the light loop reads feature properties.
    return "\n".join(["// ---- material properties (UnityPerMaterial) ----", *uniforms, "",
                      *library.lines(lambda name: f"// ---- {name} ----")])


def vertex_context(cg: CompiledGraph, pass_name: str = "ForwardLit") -> dict[str, object]:
    """The vertex-stage template variables (``templates/glsl/_vertex_common.j2``): whether the
    graph has one, the attributes ``CL_VertexSurface`` takes after position, normal, tangent, and
    the custom interpolators the pass carries (compile/interpolators.py)."""
    return {"vertex_stage": cg.vertex is not None, "vertex_args": cg.vertex.glsl_args() if cg.vertex else [],
            "previous_vertex_function": cg.vertex.previous_name if cg.vertex else "",
            **cg.interpolator_context(pass_name)}


#: The keywords from which URP's Shadows.hlsl derives shadow sampling, which it ignores under
#: _RECEIVE_SHADOWS_OFF (the runtime and urp_defines.glsl test the keywords themselves).
SHADOW_RECEIVER_KEYWORDS = frozenset({"_MAIN_LIGHT_SHADOWS", "_MAIN_LIGHT_SHADOWS_CASCADE",
                                      "_MAIN_LIGHT_SHADOWS_SCREEN", "_ADDITIONAL_LIGHT_SHADOWS"})


def receive_shadows_off(defines: list[str]) -> list[str]:
    """A ForwardLit variant's defines under ``receive_shadows: false``: Shadows.hlsl defines
    no MAIN_LIGHT/ADDITIONAL_LIGHT_CALCULATE_SHADOWS then, as if the shadow keywords were off (the
    baked shadowmask still applies), so the preview leaves them out and says why."""
    return sorted({d for d in defines if d not in SHADOW_RECEIVER_KEYWORDS} | {"_RECEIVE_SHADOWS_OFF"})


@deep_recursion
def glsl_programs(cg: CompiledGraph, keywords: dict[str, set[str]] | None = None,
                  only: str | None = None, precision: str = "float",
                  language: str = "glsl") -> dict[str, GLSLProgram]:
    """One program per pass. ``keywords``: pass name -> keywords defined in that variant.
    ``precision="half"``: every half value rounded to binary16 (emit/glsl_half.py) and the
    models' fp16 guards on (``CL_REAL_IS_HALF``), as a mobile GPU runs the pass.
    ``language="glsles"``: GLSL ES 3.00 for WebGL2 (emit/glsles.py), float precision only."""
    env = environment()
    out: dict[str, GLSLProgram] = {}
    for spec in emitted_passes(cg):
        if only is not None and spec.name != only:
            continue
        ps = cg.passes[spec.name]
        defines = sorted((keywords or {}).get(spec.name, set()) | set(surface_defines(cg, spec.name)))
        if spec.name == "ForwardLit" and not cg.graph.surface.receive_shadows:
            defines = receive_shadows_off(defines)
        if ps.uses_normal_ts:
            defines.append("CL_NORMAL_TS")
        if spec.name == "ForwardLit" and cg.graph.surface.blend == "premultiply":
            defines.append("CL_ALPHA_PREMULTIPLY")  # as the URP pass: colour x alpha for Blend One OneMinusSrcAlpha
        if precision == "half":
            defines.append("CL_REAL_IS_HALF")
        ctx = {"alpha_clip": cg.graph.surface.alpha_clip, "normal_ts": ps.uses_normal_ts,
               "has_emission": cg.spec.port("Emission") is not None, "two_sided": flips_back_faces(cg, spec),
               **vertex_context(cg, spec.name)}
        vbody = env.get_template(f"glsl/{spec.template}.vert.j2").render(**ctx)
        fbody = env.get_template(f"glsl/{spec.template}.frag.j2").render(**ctx)
        src = os.path.basename(cg.graph.path)
        stage_args = (src, precision, language)
        out[spec.name] = GLSLProgram(spec.name, print_stage(cg, spec.name, "vertex", defines, vbody, *stage_args),
                                     print_stage(cg, spec.name, "fragment", defines, fbody, *stage_args),
                                     tuple(defines))
    return out
