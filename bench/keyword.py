"""What each Keyword-node variant costs: SPIR-V instructions of graphs/keyword.yaml's ForwardLit and
DepthNormals fragment programs (the .shader's HLSL through glslang's HLSL front end against the URP
stub, ``spirv-opt -O``), one row per graph-keyword variant with URP's lines off, beside lit.yaml's.

A Keyword branch is compiled only into its own variants: with _DETAIL off the bump pattern's
sines and the normal's normalisation are not in the program at all.

    python -m bench.keyword
"""

from __future__ import annotations

import os
import pathlib
import subprocess
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent


def fragment_instructions(cg, pass_name: str, keywords: frozenset[str]) -> int:
    from customlit.check import hlsl_pass_sources, stub_root
    from customlit.measure.spirv import optimized_counts
    from customlit.targets.urp import urp_output
    from customlit.tools import tool as _tool

    out = urp_output(cg)
    with tempfile.TemporaryDirectory(prefix="customlit-kwcost-") as tmp:
        with open(os.path.join(tmp, out.include_name), "w", encoding="utf-8") as f:
            f.write(out.include)
        src = os.path.join(tmp, f"{pass_name}.hlsl")
        with open(src, "w", encoding="utf-8") as f:
            f.write(hlsl_pass_sources(out.shader)[pass_name])
        spv = os.path.join(tmp, "out.spv")
        version = cg.profile.stub_version
        defines = [f"-D{k}=1" for k in sorted(keywords)] + [f"-DCUSTOMLIT_URP_VERSION={version}"]
        subprocess.run([_tool("glslangValidator"), "-D", "-V", "-S", "frag", "-e", "frag", f"-I{stub_root()}",
                        f"-I{tmp}", *defines, src, "-o", spv], check=True, capture_output=True)
        return optimized_counts(spv, tmp).total


def main() -> int:
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.targets.variants import graph_keyword_product

    kw = compile_graph(load_graph(str(ROOT / "graphs" / "keyword.yaml")))
    lit = compile_graph(load_graph(str(ROOT / "graphs" / "lit.yaml")))
    print("| pass | variant | SPIR-V instructions | lit.yaml |")
    print("|---|---|---|---|")
    for pass_name in ("ForwardLit", "DepthNormals"):
        base = fragment_instructions(lit, pass_name, frozenset())
        for variant in sorted(graph_keyword_product(kw, pass_name), key=lambda v: sorted(v)):
            n = fragment_instructions(kw, pass_name, variant)
            print(f"| {pass_name} | {' '.join(sorted(variant)) or '(none)'} | {n} | {base} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
