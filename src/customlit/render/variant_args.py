"""``--variant``: the pipeline keywords the preview runtime emulates, and the parsing and
checking of the names a command line sets.

The preview, the probe and the material settings all read these, so they live below the
renderer rather than in it.
"""

from __future__ import annotations

from customlit.compile.pipeline import CompiledGraph
from customlit.errors import CustomLitError, SourcePos, did_you_mean
from customlit.targets.variants import profile_keywords

# Pipeline (global) keywords the preview runtime implements; anything else a scene asks for is
# left off. A graph's own keywords (graph.keywords) are always available on top of these.
SUPPORTED = frozenset({"_MAIN_LIGHT_SHADOWS", "_MAIN_LIGHT_SHADOWS_CASCADE", "_MAIN_LIGHT_SHADOWS_SCREEN",
                       "_ADDITIONAL_LIGHTS",
                       "_ADDITIONAL_LIGHT_SHADOWS", "_SHADOWS_SOFT", "_SHADOWS_SOFT_LOW", "_SHADOWS_SOFT_MEDIUM",
                       "_SHADOWS_SOFT_HIGH", "LIGHTMAP_ON", "SHADOWS_SHADOWMASK",
                       "LIGHTMAP_SHADOW_MIXING", "DIRLIGHTMAP_COMBINED", "FOG_LINEAR", "FOG_EXP", "FOG_EXP2",
                       "_ADDITIONAL_LIGHTS_VERTEX", "_LIGHT_LAYERS", "_FORWARD_PLUS", "_CLUSTER_LIGHT_LOOP",
                       "_REFLECTION_PROBE_BLENDING", "_REFLECTION_PROBE_BOX_PROJECTION", "_LIGHT_COOKIES",
                       "_SCREEN_SPACE_OCCLUSION"})


def parse_variant_args(items: list[str]) -> dict[str, bool]:
    out = {}
    for item in items:
        name, _, value = item.partition("=")
        if not name or value.lower() not in ("on", "off", "1", "0", "true", "false"):
            raise CustomLitError(f"--variant takes KEYWORD=on|off, not '{item}'", SourcePos("<command line>", 1, 1))
        out[name] = value.lower() in ("on", "1", "true")
    return out


def check_variant_names(overrides: dict[str, bool], graphs: list[CompiledGraph],
                        emulated: frozenset[str] | None = None, tool: str = "preview") -> None:
    """``--variant`` may name a pipeline keyword the runtime emulates (:data:`SUPPORTED`, or
    ``emulated``: none for the probe, which draws no scene) or a keyword the graph declares. Any
    other name used to be ignored (a typo) or compiled into a variant the runtime does not
    implement (``_DBUFFER_MRT1``: decals are not emulated)."""
    emulated = SUPPORTED if emulated is None else emulated
    own = {k for g in graphs for kw in g.graph.keywords.values() for k in kw.unity_keywords}
    enums = {kw.name: kw for g in graphs for kw in g.graph.keywords.values() if kw.is_enum}
    possible = sorted(emulated | own)
    urp = set().union(*(profile_keywords(g.profile) for g in graphs)) if graphs else set()
    for name in overrides:
        if name in emulated or name in own:
            continue
        if name in enums:
            entries = " ".join(f"{k}=on" for k in enums[name].unity_keywords)
            raise CustomLitError(f"--variant {name}: '{name}' is an enum keyword; choose one of its entries",
                                 SourcePos("<command line>", 1, 1), entries)
        if name in urp:
            message = f"the {tool} does not emulate URP's keyword {name}"
        else:
            hint = did_you_mean(name, possible)
            message = f"unknown keyword '{name}'" + (f" ({hint})" if hint else "")
        raise CustomLitError(f"--variant {name}: {message}", SourcePos("<command line>", 1, 1),
                             "possible: " + (" ".join(possible) or "none (the graph declares no keyword)"))
