"""SPIR-V cost of a lighting model's setup and one light as Unity compiles it: the graph's lighting
include through glslang's HLSL front end against the URP stub, ``spirv-opt -O``, counted by
:mod:`customlit.measure.spirv`. The bench's cost axis and the models' cost tests use it."""

from __future__ import annotations

import os
import subprocess
import tempfile

from customlit.check import stub_root
from customlit.compile.pipeline import CompiledGraph
from customlit.measure.spirv import SpirvCounts, optimized_counts
from customlit.targets.urp import include_name, lighting_include
from customlit.tools import tool

#: A pixel shader that evaluates the model's setup and one light (optionally the indirect term) from a
#: cbuffer, so the optimiser cannot fold anything and nothing but the model is counted.
_ENTRY = """\
#include "Packages/com.unity.render-pipelines.universal/ShaderLibrary/Core.hlsl"
#include "Packages/com.unity.render-pipelines.universal/ShaderLibrary/Lighting.hlsl"
{textures}
#include "{include}"

cbuffer CLCostInputs
{{
    float3 costN;
    float3 costV;
    float3 costL;
    float3 costT;
    float3 costLightColor;
    float costAttenuation;
{port_fields}
}};

float4 main() : SV_Target
{{
    CustomLitSurface s;
{port_assigns}
    InputData inputData = (InputData)0;
    inputData.normalWS = costN;
    inputData.viewDirectionWS = costV;
    inputData.tangentToWorld = half3x3(costT, cross(costN, costT), costN);
    Light light = (Light)0;
    light.direction = costL;
    light.color = costLightColor;
    light.distanceAttenuation = costAttenuation;
    light.shadowAttenuation = 1.0;
    CL_ModelData m = CL_ModelSetup(s, inputData);
    half3 c = CL_ModelDirect(m, s, light, inputData);
#if defined(COST_INDIRECT)
    c += CL_ModelIndirect(m, s, inputData, 1.0);
#endif
    return float4(c, 1.0);
}}
"""



def spirv_counts(cg: CompiledGraph, indirect: bool = False) -> SpirvCounts:
    """Compile the graph's lighting include (HLSL, as Unity gets it) with a one-light pixel shader
    through glslang's HLSL front end against the URP stub, optimise with ``spirv-opt -O`` and count.

    The stub's platform functions are simplified stand-ins, so ``indirect=True`` counts are only
    comparable between models, not absolute."""
    fields, assigns = [], []
    for p in cg.spec.ports:
        fields.append(f"    {p.type} cost{p.name};")
        assigns.append(f"    s.{p.name} = cost{p.name};")
    with tempfile.TemporaryDirectory(prefix="customlit-cost-") as tmp:
        inc = include_name(cg)
        with open(os.path.join(tmp, inc), "w", encoding="utf-8") as f:
            f.write(lighting_include(cg))
        src = os.path.join(tmp, "cost.hlsl")
        with open(src, "w", encoding="utf-8") as f:
            # The model's data textures, as the .shader declares them before the include.
            textures = "".join(f"TEXTURE2D({t.name});\nSAMPLER(sampler{t.name});\n" for t, _d in cg.model_textures())
            # A custom model's functions read the graph's own textures and material properties.
            textures += "".join(f"TEXTURE2D({t});\nSAMPLER(sampler{t});\n" for t in cg.textures())
            uniforms = "".join(f"    {ty} {name};\n" for ty, name in cg.uniforms())
            textures += f"CBUFFER_START(UnityPerMaterial)\n{uniforms}CBUFFER_END\n" if uniforms else ""
            f.write(_ENTRY.format(include=inc, textures=textures, port_fields="\n".join(fields),
                                  port_assigns="\n".join(assigns)))
        spv = os.path.join(tmp, "out.spv")
        version = cg.profile.stub_version
        cmd = [tool("glslangValidator"), "-D", "-V", "-S", "frag", "-e", "main", f"-I{stub_root()}", f"-I{tmp}",
               f"-DCUSTOMLIT_URP_VERSION={version}", *(["-DCOST_INDIRECT=1"] if indirect else []), src, "-o", spv]
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError(f"glslang failed on the {cg.spec.name} cost shader:\n{r.stdout}{r.stderr}")
        return optimized_counts(spv, tmp)
