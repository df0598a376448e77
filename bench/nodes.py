"""The SPIR-V cost of the heavier Shader Graph nodes (issue 23): each node's surface function,
as the HLSL emitter prints it, compiled by glslang's HLSL front end, optimised with
``spirv-opt -O`` and counted as the other cost tables count (``customlit.measure.spirv``'s
``count_spirv``: instructions inside functions, labels excluded), less the same program with a
constant colour. Run: ``python bench/nodes.py`` (needs glslangValidator, spirv-opt, spirv-dis)."""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile

from customlit.measure.spirv import count_spirv
from customlit.render.surface_probe import surface_program
from customlit.tools import tool

HEAD = """customlit: 1
shader: CustomLit/NodeCost
lighting: {model: unlit}
properties:
  _Tex: {type: texture2d, default: grey}
"""

#: label -> (node line, BaseColor expression)
NODES = {
    "constant (baseline)": ("", "float3(uv0, 0.0)"),
    "ParallaxOcclusionMapping (Steps 8)": ("pom: {type: ParallaxOcclusionMapping, heightmap: _Tex, Steps: 8}",
                                           "float3(pom.ParallaxUVs, pom.PixelDepthOffset)"),
    "ParallaxMapping": ("p: {type: ParallaxMapping, heightmap: _Tex}", "float3(p, 0.0)"),
    "Voronoi": ("v: {type: Voronoi}", "float3(v.Out, v.Cells, 0.0)"),
    "Triplanar (default)": ("t: {type: Triplanar, texture: _Tex}", "t.rgb"),
    "Triplanar (normal)": ("t: {type: Triplanar, texture: _Tex, texture_type: normal}", "t.xyz"),
    "SimpleNoise": ("n: {type: SimpleNoise}", "float3(n, 0.0, 0.0)"),
    "GradientNoise": ("n: {type: GradientNoise}", "float3(n, 0.0, 0.0)"),
}


def count(graph_path: str) -> int:
    source = surface_program(graph_path, language="hlsl")
    with tempfile.TemporaryDirectory(prefix="customlit-nodecost-") as tmp:
        src, spv, opt = (os.path.join(tmp, n) for n in ("node.frag.hlsl", "node.spv", "opt.spv"))
        with open(src, "w", encoding="utf-8") as f:
            f.write(source)
        subprocess.run([tool("glslangValidator"), "-D", "-V", "-S", "frag", "-e", "main", src, "-o", spv],
                       check=True, capture_output=True)
        subprocess.run([tool("spirv-opt"), "-O", spv, "-o", opt], check=True, capture_output=True)
        dis = subprocess.run([tool("spirv-dis"), opt], check=True, capture_output=True, text=True).stdout
    return count_spirv(dis).total


def main() -> int:
    with tempfile.TemporaryDirectory(prefix="customlit-nodecost-graphs-") as tmp:
        counts = {}
        for i, (label, (node, expr)) in enumerate(NODES.items()):
            path = os.path.join(tmp, f"node{i}.yaml")
            with open(path, "w", encoding="utf-8") as f:
                nodes = f"nodes:\n  {node}\n" if node else ""
                f.write(HEAD + nodes + f"inputs:\n  BaseColor: \"{expr}\"\n")
            counts[label] = count(path)
    base = counts.pop("constant (baseline)")
    print(f"| node | SPIR-V instructions after spirv-opt -O (baseline {base} subtracted) |")
    print("|---|---|")
    for label, n in counts.items():
        print(f"| {label} | {n - base} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
