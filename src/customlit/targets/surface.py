"""What a graph's surface type defines in its passes, as Unity's URP Shader Graph targets do.

A blended (not opaque) surface is URP's Transparent surface type. Shader Graph's URP target writes
``#define _SURFACE_TYPE_TRANSPARENT 1`` among the forward pass's defines, ahead of the includes
(URP Lit takes it from the material's ``shader_feature_local_fragment`` instead). URP's own code
keys three things on it: under ``_MAIN_LIGHT_SHADOWS_SCREEN`` a transparent surface samples the
shadow map itself (the screen-space shadow texture holds the opaque surface behind it), and SSAO
and DBuffer decals are not applied to it. ``Shadows.hlsl`` reads the define when it is included,
so it must come before the includes -- which is why both targets print it with the pass's
keywords.
"""

from __future__ import annotations

from customlit.compile.pipeline import CompiledGraph

#: URP's name for the transparent surface type's define.
SURFACE_TYPE_TRANSPARENT = "_SURFACE_TYPE_TRANSPARENT"
#: The passes Shader Graph gives the surface-type define (``AddTargetSurfaceControlsToPass``).
SURFACE_TYPE_PASSES = ("ForwardLit",)


def surface_defines(cg: CompiledGraph, pass_name: str) -> list[str]:
    """The surface-type defines of pass ``pass_name`` (names only; the .shader gives them 1)."""
    if cg.graph.surface.transparent and pass_name in SURFACE_TYPE_PASSES:
        return [SURFACE_TYPE_TRANSPARENT]
    return []
