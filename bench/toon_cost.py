"""What ``graphs/toon.yaml`` (a custom model) costs over ``lit``: SPIR-V instructions after
``spirv-opt -O`` of the setup and one light, and with the indirect term
(``customlit.measure.model_cost.spirv_counts``: HLSL through glslang against the URP stub, the include as Unity
gets it), per URP profile, with the variant counts ``customlit variants`` reports.

    python -m bench.toon
"""

from __future__ import annotations

import os

from bench.harness import ROOT
from customlit.defs.urp import PROFILES
from customlit.measure.model_cost import spirv_counts


def measure(profile: str = "urp17") -> dict[str, dict[str, int]]:
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph

    out: dict[str, dict[str, int]] = {}
    for name in ("toon", "lit"):
        cg = compile_graph(load_graph(os.path.join(ROOT, "graphs", f"{name}.yaml")), profile)
        direct, full = spirv_counts(cg), spirv_counts(cg, indirect=True)
        out[name] = {"direct": direct.total, "indirect": full.total, "sqrt": full.sqrt, "trig": full.trig,
                     "pow": full.ext.get("Pow", 0)}
    return out


def variant_counts(profile: str) -> dict[str, int]:
    from customlit.compile.pipeline import compile_graph, emitted_passes
    from customlit.defs.urp import variant_count
    from customlit.graph.loader import load_graph
    from customlit.targets.variants import pass_keyword_lines

    cg = compile_graph(load_graph(os.path.join(ROOT, "graphs", "toon.yaml")), profile)
    return {spec.name: variant_count(pass_keyword_lines(cg, spec.name)) for spec in emitted_passes(cg)}


def main() -> None:
    print("| profile | setup + light: toon / lit (x lit) | with indirect: toon / lit (x lit) | pow (toon) |")
    print("|---|---|---|---|")
    for profile in PROFILES:
        m = measure(profile)
        t, lit = m["toon"], m["lit"]
        print(f"| {profile} | {t['direct']} / {lit['direct']} ({t['direct'] / lit['direct']:.2f}) | "
              f"{t['indirect']} / {lit['indirect']} ({t['indirect'] / lit['indirect']:.2f}) | {t['pow']} |")
    print()
    for profile in PROFILES:
        counts = variant_counts(profile)
        print(f"{profile}: " + ", ".join(f"{k} {v:,}" for k, v in counts.items()))


if __name__ == "__main__":
    main()
