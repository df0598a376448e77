"""Instanced properties (``instanced: true``): which property types may vary per instance.

Unity gives a per-instance value only to numbers, colours and vectors: through the classic
GPU-instancing buffer (``UNITY_INSTANCING_BUFFER_START`` .. ``UNITY_DEFINE_INSTANCED_PROP``, read
with ``UNITY_ACCESS_INSTANCED_PROP``) under ``INSTANCING_ON``, and through the DOTS instancing
block (``UNITY_DOTS_INSTANCING_START(MaterialPropertyMetadata)`` .. ``UNITY_DOTS_INSTANCED_PROP``,
read with ``UNITY_ACCESS_DOTS_INSTANCED_PROP_WITH_DEFAULT``) under ``DOTS_INSTANCING_ON``, as
Shader Graph's "Hybrid Per Instance" properties are. A texture, a gradient or a toggle that
switches a keyword cannot (a keyword is per material, never per instance). ``targets/instancing.py``
writes the blocks.
"""

from __future__ import annotations

INSTANCEABLE_TYPES = ("float", "range", "int", "color", "vector", "toggle")
