"""The per-instance blocks of a graph's ``instanced: true`` properties (``graph/instancing.py``).

The SRP Batcher needs every material property in ``UnityPerMaterial``, so the cbuffer stays
complete; an instanced property is declared a second time, per instance, and its name is then
defined to the per-instance read, so the surface code (which reads the property by name) gets the
instance's value in an instancing variant and the material's in every other:

* under DOTS instancing, a ``UNITY_DOTS_INSTANCED_PROP`` in the ``MaterialPropertyMetadata``
  block, read with ``UNITY_ACCESS_DOTS_INSTANCED_PROP_WITH_DEFAULT`` (the instance's value where
  the BatchRendererGroup overrides it, the material's cbuffer value otherwise);
* under GPU instancing, a ``UNITY_DEFINE_INSTANCED_PROP`` in a ``UNITY_INSTANCING_BUFFER``, read
  with ``UNITY_ACCESS_INSTANCED_PROP`` at the ``unity_InstanceID`` that ``UNITY_SETUP_INSTANCE_ID``
  sets at the top of each stage.

A self-referencing ``#define`` is not expanded again inside its own expansion, so the reads'
own ``var`` arguments name the cbuffer member. The preview draws one instance, whose value is
the material's, so the GLSL target needs none of this.
"""

from __future__ import annotations

from customlit.graph.schema import Graph

BUFFER = "CustomLitPerInstance"  # the GPU-instancing buffer's name (Shader Graph's is SGPerInstanceData)


def instanced_properties(graph: Graph, uniforms: list[tuple[str, str]]) -> list[tuple[str, str]]:
    """(type, name) of the instanced properties, in the cbuffer's order."""
    flagged = {name for name, p in graph.properties.items() if p.instanced}
    return [(ty, name) for ty, name in uniforms if name in flagged]


def instancing_lines(props: list[tuple[str, str]]) -> list[str]:
    """The DOTS and GPU-instancing declarations and reads of ``props`` (nothing without any)."""
    if not props:
        return []
    lines = ["// Instanced properties: per instance under DOTS or GPU instancing, else the cbuffer's.",
             "#if defined(UNITY_DOTS_INSTANCING_ENABLED)", "UNITY_DOTS_INSTANCING_START(MaterialPropertyMetadata)"]
    lines += [f"    UNITY_DOTS_INSTANCED_PROP({ty}, {name})" for ty, name in props]
    lines += ["UNITY_DOTS_INSTANCING_END(MaterialPropertyMetadata)"]
    lines += [f"#define {name} UNITY_ACCESS_DOTS_INSTANCED_PROP_WITH_DEFAULT({ty}, {name})" for ty, name in props]
    lines += ["#elif defined(UNITY_INSTANCING_ENABLED)", f"UNITY_INSTANCING_BUFFER_START({BUFFER})"]
    lines += [f"    UNITY_DEFINE_INSTANCED_PROP({ty}, {name})" for ty, name in props]
    lines += [f"UNITY_INSTANCING_BUFFER_END({BUFFER})"]
    lines += [f"#define {name} UNITY_ACCESS_INSTANCED_PROP({BUFFER}, {name})" for _ty, name in props]
    lines += ["#endif"]
    return lines
