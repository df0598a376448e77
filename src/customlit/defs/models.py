"""The lighting models a CustomLit graph can name, declared as data.

A model is a set of shading-subset modules (its BRDF and the shared light loop), the master
ports its surface has, and its options. An option selects code at compile time: each value
defines a symbol that the specialisation pass resolves before printing, so an option never
becomes a runtime branch or a shader variant.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

from customlit.lang.types import FLOAT, Ty

FLOAT3 = Ty("float", 3)


@dataclass(frozen=True)
class PortSpec:
    name: str
    type: Ty
    default: str  # an expression in the shading subset
    doc: str
    #: The documented range of a scalar port; a constant input outside it is warned about
    #: (smoothness 1.2 is a typo more often than a choice).
    range: tuple[float, float] | None = None
    #: (option, values): the port exists only while the model's option has one of these values
    #: (skin's ``Thickness`` with ``thickness: baked | combined``), so a graph that leaves the
    #: option at its default keeps the surface struct, and its output, as it was.
    when: tuple[str, tuple[str, ...]] | None = None


@dataclass(frozen=True)
class OptionSpec:
    name: str
    values: tuple[str, ...]
    default: str | tuple[str, ...]
    doc: str
    multi: bool = False  # a subset of values (e.g. hair lobes) rather than one value
    pattern: str | None = None  # a regular expression for free-form values beside ``values`` (e.g. sizes)
    #: An option added after its model shipped: at its default it is left out of the generated
    #: include's ``// Options:`` line, so graphs that do not name it build byte-identical files.
    quiet_default: bool = False
    #: (value, options) pairs: at that value, those other options are not read (naming them in the
    #: graph is warned about, ir/lint.py), e.g. cloth's ``sheen: zeltner`` has no ``visibility``.
    ignores: tuple[tuple[str, tuple[str, ...]], ...] = ()

    def symbols(self, model: str, value) -> set[str]:
        """Preprocessor symbols defined for ``value`` (CL_<MODEL>_<OPTION>_<VALUE>)."""
        chosen = value if self.multi else (value,)
        return {f"CL_{model.upper()}_{self.name.upper()}_{v.upper()}" for v in chosen}

    def all_symbols(self, model: str) -> set[str]:
        return {f"CL_{model.upper()}_{self.name.upper()}_{v.upper()}" for v in self.values}


@dataclass(frozen=True)
class TextureData:
    """A model data texture as shipped: the file ``build`` writes under ``Textures/`` and the
    sampling it must get (Unity's importer settings, the preview's GL state).

    ``png`` is a linear 16-bit PNG (``models/png16.py``), row 0 the top of the image, so
    Unity's v = 0 is the bottom row."""

    file: str  # file name only, e.g. "SkinLUT_256x32.png"
    png: bytes
    width: int
    height: int
    filter: str = "linear"  # bilinear, no mipmaps: a LUT is read at exact coordinates
    wrap: str = "clamp"
    mipmaps: bool = False
    srgb: bool = False  # the data is linear; an sRGB import would bend the table


@dataclass(frozen=True)
class ModelTexture:
    """A texture the lighting model itself owns (a LUT, a table), not a graph property.

    ``when``: ``None`` (always), an option symbol (``CL_SKIN_LUT_FIT``) or its negation
    (``!CL_SKIN_LUT_FIT``): whether the resolved options use the texture, so a model whose
    options compute the term analytically ships nothing. ``make``: ``module:function``, called
    with the resolved options dict, returning a :class:`TextureData`; it must be deterministic
    (``models/textures.py`` caches it per options)."""

    name: str  # the shader property / global, e.g. "_SkinLUT"; sampler is "sampler" + name
    label: str  # the material inspector's label
    when: str | None
    make: str
    doc: str


@dataclass(frozen=True)
class ModelSpec:
    name: str
    title: str
    doc: str
    ports: tuple[PortSpec, ...]
    modules: tuple[str, ...]
    options: tuple[OptionSpec, ...] = ()
    lit: bool = True  # takes lights: gets URP's light, shadow and GI keywords
    feature_keywords: tuple[str, ...] = field(default=("_MICRO_SHADOW",))
    textures: tuple[ModelTexture, ...] = ()  # data textures the model samples (see ModelTexture)
    # The model adds a main-light-only term (CL_ModelMainLightTerm, e.g. skin's transmittance):
    # the light loop calls it after the main light's direct term (symbol CL_MODEL_MAIN_LIGHT_TERM).
    main_light_term: bool = False
    #: (option, value): with that option value the model also adds a term per additional light
    #: (CL_ModelAdditionalLightTerm, e.g. skin's spot-light transmittance), called in the
    #: additional-light loop (symbol CL_MODEL_ADDITIONAL_LIGHT_TERM).
    additional_light_term: tuple[str, str] | None = None
    #: The package the model's own modules are read from (``modules`` other than the shared
    #: ``common.hlsl`` and ``lightloop.hlsl``): a model is this record plus that one folder, which
    #: holds its HLSL and, named by its ``textures``' ``make``, its table generators.
    package: str = "customlit.models"
    #: ``module:function`` measuring an option set against the model's ground truth
    #: (customlit.measure.accuracy): what ``customlit bench`` charts cost against; None: cost only.
    accuracy: str | None = None

    @property
    def include_name(self) -> str:
        return f"{self.title}Lighting.hlsl"

    def port(self, name: str) -> PortSpec | None:
        return next((p for p in self.ports if p.name == name), None)

    @property
    def vertex_ports(self) -> tuple[PortSpec, ...]:
        """The vertex-stage ports every model takes (:data:`VERTEX_PORTS`). They are not fields of
        ``CustomLitSurface``: the vertex stage computes them (``ir/stages.py``), so a model never
        declares them and a graph that leaves them unconnected compiles exactly as without them."""
        return VERTEX_PORTS

    def vertex_port(self, name: str) -> PortSpec | None:
        return next((p for p in self.vertex_ports if p.name == name), None)


COMMON_PORTS = (
    PortSpec("BaseColor", FLOAT3, "float3(0.5, 0.5, 0.5)", "albedo, linear RGB"),
    PortSpec("Alpha", FLOAT, "1.0", "coverage; used for alpha clipping and transparency", (0.0, 1.0)),
    PortSpec("AlphaClip", FLOAT, "0.5", "threshold when the graph enables alpha_clip", (0.0, 1.0)),
)
SURFACE_PORTS = (
    PortSpec("NormalTS", FLOAT3, "float3(0.0, 0.0, 1.0)", "tangent-space normal"),
    PortSpec("Occlusion", FLOAT, "1.0", "ambient occlusion; also drives the micro shadow", (0.0, 1.0)),
    PortSpec("Emission", FLOAT3, "float3(0.0, 0.0, 0.0)", "emitted radiance, added after lighting"),
)

# Evaluated in the vertex stage of every pass (ir/stages.py), before the pass's own vertex work.
# VertexNormal's default is the mesh normal itself: an unconnected port emits nothing.
VERTEX_PORTS = (
    PortSpec("VertexOffset", FLOAT3, "float3(0.0, 0.0, 0.0)",
             "object-space offset added to the vertex position in every pass (shadows and depth follow it)"),
    PortSpec("VertexNormal", FLOAT3, "normalOS", "object-space vertex normal; by default the mesh normal"),
)

# What mobile authors do for speed: the model's own code declared half throughout (the shared
# light loop and URP's inputs keep their own declarations). ir/library.py rewrites the model module's
# float types to half; the half guards in the model sources sit under CL_<MODEL>_PRECISION_HALF.
PRECISION = OptionSpec("precision", ("float", "half"), "float",
                       "float: the model computes in float where its source says float; half: every float the model "
                       "declares is half (min16float on mobile: faster, and guarded against fp16 overflow)",
                       quiet_default=True)

MODELS: dict[str, ModelSpec] = {
    "lit": ModelSpec(
        name="lit",
        title="Lit",
        doc="URP's metallic GGX workflow, exactly as URP Lit computes it.",
        ports=COMMON_PORTS + SURFACE_PORTS + (
            PortSpec("Metallic", FLOAT, "0.0", "0 dielectric, 1 metal", (0.0, 1.0)),
            PortSpec("Smoothness", FLOAT, "0.5", "1 - perceptual roughness", (0.0, 1.0)),
        ),
        package="customlit.models.lit",
        modules=("common.hlsl", "lit.hlsl", "lightloop.hlsl"),
        options=(PRECISION,),
        accuracy="customlit.measure.lit:accuracy",
    ),
    "hair": ModelSpec(
        name="hair",
        title="Hair",
        doc="Karis 2016 hair (Unreal's R/TT/TRT approximation) with a Lambert or Kajiya-Kay diffuse.",
        ports=COMMON_PORTS + SURFACE_PORTS + (
            PortSpec("Smoothness", FLOAT, "0.5", "1 - roughness; lobe widths are (1 - smoothness)^2 based",
                     (0.0, 1.0)),
            PortSpec("TangentTS", FLOAT3, "float3(1.0, 0.0, 0.0)",
                     "strand direction in tangent space (x = +U, y = bitangent, z = normal); read by tangent: map"),
        ),
        package="customlit.models.hair",
        modules=("common.hlsl", "hair.hlsl", "lightloop.hlsl"),
        options=(
            OptionSpec("angles", ("fast", "reference", "normal"), "fast",
                       "fast: cos(theta_d) and cos(phi/2) from dot-product identities (no trigonometry); "
                       "reference: from asin/acos; normal: cos(theta) = |N.L|, |N.V| (the design's shortcut, "
                       "exact only in the plane of N and the strand)"),
            OptionSpec("fit", ("karis", "tabulated"), "karis",
                       "karis: Karis' fitted lobes plus the diffuse term; tabulated: Chiang's h-averaged lobes "
                       "(closed-form longitudinal terms, the _HairChiang azimuthal table), no diffuse term",
                       quiet_default=True, ignores=(("tabulated", ("diffuse",)),)),
            OptionSpec("diffuse", ("lambert", "kajiya"), "lambert",
                       "lambert: BaseColor * NoL; kajiya: Unreal's Kajiya-Kay multiple-scattering hack"),
            OptionSpec("lobes", ("R", "TT", "TRT"), ("R", "TT", "TRT"),
                       "the lobes S sums: any non-empty subset of R, TT, TRT", multi=True),
            OptionSpec("tangent", ("uv", "map"), "uv",
                       "uv: the strand runs along the mesh tangent (+U); map: along the TangentTS port"),
            OptionSpec("strand", ("root_to_tip", "tip_to_root"), "root_to_tip",
                       "which way U (or TangentTS) points along a strand; Karis' t points to the root"),
            PRECISION,
        ),
        textures=(
            ModelTexture("_HairChiang", "Hair Chiang table", "CL_HAIR_FIT_TABULATED",
                         "customlit.models.hair.table:make_texture",
                         "Chiang's h-averaged azimuthal terms: x = sin(phi / 2), y = |sin(theta_o)| "
                         "(customlit.models.hair.table); linear 16-bit RGBA, bilinear, clamp, no mipmaps"),
        ),
        accuracy="customlit.measure.hair:accuracy",
    ),
    "skin": ModelSpec(
        name="skin",
        title="Skin",
        doc="Pre-integrated skin (Penner 2011): a scattering LUT over N.L and curvature, URP's GGX specular, "
            "and deep scattering through the main-light shadow map (Jimenez et al. 2010).",
        ports=COMMON_PORTS + SURFACE_PORTS + (
            PortSpec("Smoothness", FLOAT, "0.5", "1 - perceptual roughness of the specular (URP GGX)"),
            PortSpec("Curvature", FLOAT, "0.0",
                     "v in [0, 1], used as is: 1/r = v per mm (v = 1: a 1 mm sphere, 0: flat); "
                     "a graph multiplies its curvature map by a _CurvatureScale property"),
            PortSpec("F0", FLOAT, "0.028", "specular reflectance at normal incidence (skin: 0.028)"),
            PortSpec("Thickness", FLOAT, "16.0",
                     "deep scattering's baked thickness in mm of tissue (thickness: baked or combined); a graph "
                     "multiplies its baked map (0 thin .. 1 thick) by a _ThicknessRange property (mm at 1); "
                     "the default, 16 mm, transmits nothing", when=("thickness", ("baked", "combined"))),
        ),
        package="customlit.models.skin",
        modules=("common.hlsl", "skin.hlsl", "lightloop.hlsl"),
        options=(
            OptionSpec("lut", ("fit",), "65x32",
                       "the pre-integrated table's size, WxH (or N for NxN), written into Textures/; "
                       "fit: Simon Yeung's analytic fit, no texture",
                       pattern=r"[1-9][0-9]{0,3}(x[1-9][0-9]{0,3})?"),
            OptionSpec("thickness", ("shadow", "baked", "combined"), "shadow",
                       "where deep scattering's thickness comes from: shadow: the main light's shadow map; "
                       "baked: the Thickness port (mm); combined: the shadow map where its read is valid, "
                       "Thickness where it is not (outside the map, beyond the shadow distance, no caster, "
                       "GL-family targets)", quiet_default=True),
            OptionSpec("deep_lights", ("main", "additional"), "main",
                       "which lights deep scattering transmits: main: the main light; additional: also every "
                       "additional spot or point light that casts shadows, through its slice (a point light's "
                       "cube face) of URP's additional-light shadow atlas", quiet_default=True),
            PRECISION,
            OptionSpec("filter", ("point", "bilinear", "tent2", "tent", "poisson"), "tent2",
                       "deep scattering's shadow-map thickness read: point (one raw texel), bilinear (the 4 texels "
                       "of a bilinear fetch), tent2 (the bilinear hat weighted by its area, over 3x3 texels), "
                       "tent (URP's 5-texel soft-shadow tent, over 36 texels) or poisson "
                       "(8 rotated taps within 1.5 texels); the thickness of the texels with a caster is averaged "
                       "and the term fades with the share that found one",
                       quiet_default=True),
        ),
        feature_keywords=("_MICRO_SHADOW", "_DEEP_SCATTERING"),
        textures=(
            ModelTexture("_SkinLUT", "Skin LUT", "!CL_SKIN_LUT_FIT", "customlit.models.skin.lut:make_texture",
                         "pre-integrated scattering: x = N.L*0.5+0.5, y = curvature (top row v = 1); "
                         "linear 16-bit RGB, bilinear, clamp, no mipmaps"),
        ),
        main_light_term=True,
        additional_light_term=("deep_lights", "additional"),
        accuracy="customlit.measure.skin:accuracy",
    ),
    "cloth": ModelSpec(
        name="cloth",
        title="Cloth",
        doc="Charlie sheen with Ashikhmin (or Estevez-Kulla) visibility, wrapped diffuse and a subsurface colour.",
        ports=COMMON_PORTS + SURFACE_PORTS + (
            PortSpec("Smoothness", FLOAT, "0.5",
                     "1 - perceptual roughness: how closely the fibres follow the normal; alpha = max(1 - s, 0.045)^2"),
            PortSpec("SheenColor", FLOAT3, "sqrt(max(BaseColor, float3(0.0, 0.0, 0.0)))",
                     "specular colour of the sheen (no Fresnel); by default sqrt(BaseColor)"),
            PortSpec("SubsurfaceColor", FLOAT3, "float3(0.0, 0.0, 0.0)",
                     "colour the side turned away from the light takes on (diffuse: wrapped); black for none"),
        ),
        package="customlit.models.cloth",
        modules=("common.hlsl", "cloth.hlsl", "lightloop.hlsl"),
        options=(
            OptionSpec("visibility", ("ashikhmin", "charlie"), "ashikhmin",
                       "ashikhmin: 1 / (4 (NoL + NoV - NoL NoV)); charlie: Estevez-Kulla G / (4 NoL NoV) with their "
                       "Lambda fit"),
            OptionSpec("diffuse", ("wrapped", "lambert"), "wrapped",
                       "wrapped: energy-conserving wrap (w = 0.5) times saturate(SubsurfaceColor + NoL); "
                       "lambert: BaseColor * NoL (SubsurfaceColor unused)"),
            OptionSpec("env", ("table", "fit"), "table",
                       "environment albedo E(NoV, alpha): table: the shipped _ClothDFG texture; fit: an analytic fit"),
            OptionSpec("sheen", ("charlie", "zeltner"), "charlie",
                       "charlie: the Charlie sheen with the visibility above; zeltner: Zeltner, Burley and Chiang's "
                       "multiple-scattering LTC sheen (MaterialX's fits), its albedo E scaling the diffuse by 1 - E "
                       "(visibility and env do not apply)", quiet_default=True,
                       ignores=(("zeltner", ("visibility", "env")),)),
            PRECISION,
        ),
        textures=(
            ModelTexture("_ClothDFG", "Cloth DFG", "CL_CLOTH_ENV_TABLE & !CL_CLOTH_SHEEN_ZELTNER",
                         "customlit.models.cloth.dfg:make_dfg",
                         "directional albedo of the sheen, R Ashikhmin, G Charlie, x sqrt(NoV), y perceptual "
                         "roughness (customlit.models.cloth.dfg)"),
        ),
        accuracy="customlit.measure.cloth:accuracy",
    ),
    # The graph supplies the lighting (models/resolve.py builds each graph's spec from this one:
    # the shared ports plus those the graph declares; ir/custom_model.py the model module from its functions).
    "custom": ModelSpec(
        name="custom",
        title="Custom",
        doc="Lighting written in the graph: a per-light function, an indirect function and an optional "
            "per-pixel setup, in the shading subset, wrapped in the shared light loop (the variants of lit).",
        ports=COMMON_PORTS + SURFACE_PORTS,
        modules=("common.hlsl",),  # + the graph's model module and lightloop.hlsl, once its properties are known
    ),
    "unlit": ModelSpec(
        name="unlit",
        title="Unlit",
        doc="The base colour with fog; casts shadows and writes depth like any CustomLit surface.",
        ports=COMMON_PORTS,
        package="customlit.models.unlit",
        modules=("common.hlsl", "unlit.hlsl"),
        lit=False,
        feature_keywords=(),
    ),
}


def model_names() -> list[str]:
    return sorted(MODELS)


def option_ports(spec: ModelSpec, options: dict[str, object]) -> ModelSpec:
    """The model as these options see it: without the ports whose ``when`` the options do not
    meet (every port is kept when none has a ``when``, and the spec is then the same object)."""
    ports = tuple(p for p in spec.ports if p.when is None or options.get(p.when[0]) in p.when[1])
    return spec if len(ports) == len(spec.ports) else dataclasses.replace(spec, ports=ports)
