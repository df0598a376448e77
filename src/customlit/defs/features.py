"""Feature keywords the lighting library knows, and the material properties each one needs.

A lighting model names the features its code tests (``ModelSpec.feature_keywords``); each is a
:class:`FeatureSpec` here: the keyword, the toggle property that switches it, its inspector
label, and the float properties its code reads with their defaults. Everything that needs one —
the library's declarations (``ir/library.py``), the URP properties and cbuffer (``targets/``), the
preview's and the probe's uniform defaults, the lint — reads this table.

A feature keyword (``_MICRO_SHADOW``) selects library code with ``#if defined(KW)`` and is a
*material* keyword in Unity: only a material property can switch it. Without one, a
``shader_feature`` keyword is off on every new material whatever the graph's default says, and
the preview (which follows the default) shows something Unity does not. So every feature has a
``[Toggle(KW)]`` property whose default is the graph's keyword default, plus the properties its
code reads. The same toggle rule covers the graph's own local keywords (see
:func:`toggle_property_name`).
"""

from __future__ import annotations

from dataclasses import dataclass

from customlit.errors import CustomLitError


@dataclass(frozen=True)
class FeatureProperty:
    """A float property the feature's code reads (declared for every branch so all type-check)."""

    name: str
    label: str
    default: float
    range: tuple[float, float] = (0.0, 1.0)


@dataclass(frozen=True)
class FeatureSpec:
    keyword: str
    property: str  # the [Toggle(keyword)] material property that switches it
    label: str
    properties: tuple[FeatureProperty, ...]  # what its code reads, each with its default


FEATURES: dict[str, FeatureSpec] = {f.keyword: f for f in (
    # Uncharted 4's micro shadow (common.hlsl CL_MicroShadow); strength 0 disables it.
    FeatureSpec("_MICRO_SHADOW", "_MicroShadow", "Micro Shadow",
                (FeatureProperty("_MicroShadowStrength", "Micro Shadow Strength", 1.0),)),
    # Skin transmittance through the main-light shadow map (models/skin/skin.hlsl): strength, mm of
    # thickness per world unit, and the receiver-side biases (shadow texels, as URP's caster bias).
    FeatureSpec("_DEEP_SCATTERING", "_DeepScattering", "Deep Scattering",
                (FeatureProperty("_DSStrength", "Deep Scattering Strength", 1.0, (0.0, 4.0)),
                 FeatureProperty("_DSThicknessScale", "Deep Scattering Thickness Scale (mm per unit)", 1000.0,
                                 (0.0, 5000.0)),
                 FeatureProperty("_DSBias", "Deep Scattering Bias (shadow texels)", 1.0, (0.0, 10.0)),
                 FeatureProperty("_DSNormalBias", "Deep Scattering Normal Bias (shadow texels)", 1.0, (0.0, 10.0)),
                 # The main light's own URP Depth / Normal Bias, which a filtered read adds back
                 # (URP does not pass them to the forward pass); 1, 1 are URP's defaults.
                 FeatureProperty("_DSCasterBias", "Deep Scattering Light's Depth Bias", 1.0, (0.0, 10.0)),
                 FeatureProperty("_DSCasterNormalBias", "Deep Scattering Light's Normal Bias", 1.0, (0.0, 10.0)))),
)}


def feature_properties() -> list[FeatureProperty]:
    """Every property any feature reads, in declaration order."""
    return [p for f in FEATURES.values() for p in f.properties]


def toggle_property_name(keyword: str) -> str:
    """The switch of a keyword without one: a library feature's own name, else the keyword in
    Unity's property style (``_RIM_LIGHT`` -> ``_RimLight``)."""
    if keyword in FEATURES:
        return FEATURES[keyword].property
    parts = [p for p in keyword.split("_") if p]
    return "_" + "".join(p[:1].upper() + p[1:].lower() for p in parts)


def toggle_label(keyword: str) -> str:
    if keyword in FEATURES:
        return FEATURES[keyword].label
    return " ".join(p[:1].upper() + p[1:].lower() for p in keyword.split("_") if p)


@dataclass(frozen=True)
class Toggle:
    keyword: str
    property: str
    label: str
    default: bool


def material_toggles(graph) -> list[Toggle]:
    """The ``[Toggle(KW)]`` properties the shader must add: one per keyword a material switches
    (every ``shader_feature``, and local ``multi_compile``s; a global ``multi_compile`` is a
    script's to set) that no graph toggle property already switches. The default is the
    keyword's, so a new material starts as the preview shows it. Enum keywords get a
    ``[KeywordEnum]`` instead (graph/keywords.py)."""
    switched = {p.keyword for p in graph.properties.values() if p.type == "toggle" and p.keyword}
    out = []
    for kw in sorted(graph.keywords.values(), key=lambda k: k.name):
        if kw.is_enum or kw.name in switched or (kw.kind == "multi_compile" and kw.scope == "global"):
            continue
        name = toggle_property_name(kw.name)
        if name in graph.properties:
            raise CustomLitError(f"keyword '{kw.name}' needs a material toggle, but its name '{name}' is taken by "
                                 f"the property at {graph.properties[name].pos}", kw.pos,
                                 f"declare the switch yourself: {{type: toggle, keyword: {kw.name}}}")
        out.append(Toggle(kw.name, name, toggle_label(kw.name), kw.default))
    return out
