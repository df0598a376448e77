"""The cost of a graph's probe program: the one light's direct term as the GL driver compiles it,
in SPIR-V instructions after ``spirv-opt -O`` (what bench/reference_shaders/ is measured against)."""

from __future__ import annotations

from customlit.measure.spirv import SpirvCounts, glsl_fragment_counts
from customlit.render.probe import probe_program_source


def probe_counts(graph, indirect: bool = False) -> SpirvCounts:
    """Counts of the program :func:`customlit.probe` draws for ``graph`` (a path, Graph or CompiledGraph)."""
    return glsl_fragment_counts(probe_program_source(graph, indirect))
