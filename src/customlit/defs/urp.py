"""URP version profiles for the CustomLit target: one record per URP version.

A :class:`URPProfile` holds everything that depends on the URP version: each pass's keyword
lines and pragmas (and which CustomLit pass they belong to), the compile-time symbols the
lighting library's ``#if``s read, the ``SAMPLE_GI`` and vertex-SH forms, the Forward+ keyword
and the stub version. Every other place reads it from :data:`PROFILES`: the CLI's
``--profile`` choices, the variant counter and checker (``targets/variants.py``), the URP
templates (``targets/urp.py``), the library's specialisation (``models/resolve.py``) and
the tests. Adding a URP version is one record here plus its number in the compile-check
stub's ``templates/urp_stub/CustomLitStub/Version.hlsl`` (see docs/extending.md).

Why this module exists: a custom-lighting shader only gets URP's shadows, lightmaps,
shadowmask, light layers and Forward+ in a build if its passes declare the same keyword
lines as URP's own Lit shaders, for the URP version the project uses. These lines differ
between URP versions (``_FORWARD_PLUS`` became ``_CLUSTER_LIGHT_LOOP`` in URP 17.1, probe
volumes and ``USE_LEGACY_LIGHTMAPS`` arrived in URP 17, fog moved into ``Fog.hlsl`` in
17.1, ``LOD_FADE_CROSSFADE`` went from fragment-only to both stages in 17). This module is
the single, data-only source of those lines, so the code generator and the variant
counter cannot drift apart.

Each profile copies, in order, the "Universal Pipeline keywords", "Unity defined
keywords" and "GPU Instancing" sections of URP's ``Shaders/ComplexLit.shader`` passes
(ForwardLit = ``UniversalForwardOnly``, ShadowCaster, DepthOnly, DepthNormalsOnly, Meta),
never Lit's material ``shader_feature_local`` lines. Lines that expand into several
keywords (``multi_compile_fog``, ``multi_compile_instancing`` and the
``#include_with_pragmas`` files) carry their expanded values so that
:func:`variant_count` can multiply them.

Sources read (URP package sources, ``ShaderLibrary/*.hlsl`` and ``Shaders/*``). The
``Unity-Technologies/Graphics`` repository itself (5.9 GB) was too large to fetch here,
so the released package contents were read from public repositories that import the
pristine URP package:

* URP 14.0.11 (Unity 2022.3): ``af8a2a/Custom_URP`` commit
  ``de502d0ba624870f247916b2976405f191da94da`` ("init", package.json 14.0.11), cross-checked
  against two independent pristine URP 14.0.10 imports, ``dead-folk/universal-render-pipeline``
  ``5118bf5b1a9a68a6dfa1e8b85a2421613ff0aac5`` and ``Torgo13/CustomRenderPipeline``
  ``79fb4126994892cfc054c1b30823eeb04595093a`` (identical ShaderLibrary/ and Shaders/;
  the keyword lines of 14.0.10 and 14.0.11 are identical). 14.0.12 (the last 2022.3 release)
  was not available unmodified.
* URP 17.0.3 (Unity 6000.0): ``SLiGerr/render-pipelines.universal`` commit
  ``ce6095f6b6dd82b8a4e326bf317ad4efc7061f69`` ("raw 17.0.3"). The ComplexLit forward pass
  was cross-checked against Graphics forks on 6000.0 (``Oculus-VR/Unity-Graphics``
  ``4d93cd1fcfe4f269dfffa60a9cd18aa4ae773229``, ``nukadelic/unity-application-spacewarp``
  ``be87eebba93230c9713df2f8951c97db8a3dcf1a``): same lines.
* URP 17.1.0 (Unity 6000.1): the same repository, commit
  ``fe33433aa81c247f780da47f3cc4f6f099463dd5`` ("upgrade to 17.1.0"; its only local edit is
  DistanceAttenuation in RealtimeLights.hlsl, irrelevant here). Newer Graphics (master via
  ``Mu-L/UnityGraphics`` ``513e413cfe324dc24a0fbd997086778fea1c1d22``) adds more forward
  lines (``REFLECTION_PROBE_ROTATION``, ``_SCREEN_SPACE_REFLECTION``,
  ``_SCREEN_SPACE_IRRADIANCE``, Meta Quest lines): profile ``urp17.1`` follows 17.1.0 exactly.
* The MotionVectors pass (URP 17.0 and 17.1 only): ``Shaders/Lit.shader``'s MotionVectors pass
  and ``ShaderLibrary/ObjectMotionVectors.hlsl`` / ``MotionVectorsCommon.hlsl`` of the two
  SLiGerr commits above; URP 14.0.10 (``dead-folk/universal-render-pipeline``) has neither the
  pass in Lit nor the include (it draws moving objects with ``Shaders/ObjectMotionVectors.shader``).
* ``Unity-Technologies/Graphics`` (index copies) for DOTS.hlsl (``a2cf1a6a``),
  FoveatedRenderingKeywords.hlsl (``0153969f``) and AmbientProbe.hlsl (``3485d4c6``).

All ComplexLit passes used here declare ``#pragma target 2.0`` and no
``#pragma exclude_renderers`` (only ComplexLit's GBuffer pass, which CustomLit does not
emit, has ``#pragma target 4.5`` and ``#pragma exclude_renderers gles3 glcore``). Higher
targets come per-variant from the included files (``#pragma target 4.5 DOTS_INSTANCING_ON``
and the like).
"""

from __future__ import annotations

from dataclasses import dataclass
from math import prod

# Directives whose values are shader keywords (each line multiplies the variant count).
KEYWORD_DIRECTIVES: frozenset[str] = frozenset(
    {
        "multi_compile",
        "multi_compile_fragment",
        "multi_compile_vertex",
        "multi_compile_local",
        "multi_compile_local_fragment",
        "multi_compile_local_vertex",
        "shader_feature",
        "shader_feature_local",
        "shader_feature_local_fragment",
        "shader_feature_local_vertex",
        # Built-in shortcuts Unity expands itself.
        "multi_compile_fog",
        "multi_compile_instancing",
        # A file whose '#pragma' lines declare keywords.
        "include_with_pragmas",
    }
)

# Directives that are rendered but declare no keyword (variant factor 1).
NON_KEYWORD_DIRECTIVES: frozenset[str] = frozenset({"instancing_options"})

STAGES: frozenset[str] = frozenset({"vertex", "fragment"})


@dataclass(frozen=True)
class KeywordLine:
    """One pipeline keyword line of a pass, with the keyword values Unity compiles.

    ``directive`` is the pragma name (``multi_compile``, ``multi_compile_fragment``,
    ``shader_feature`` ...) or one of the special lines ``multi_compile_fog``,
    ``multi_compile_instancing``, ``include_with_pragmas`` and ``instancing_options``.
    ``values`` are the keywords including ``"_"`` (off); for the special lines they are
    the keywords Unity expands them to, so counting stays exact. ``stage`` is ``None``
    for keywords visible to every stage, else ``"vertex"`` or ``"fragment"``.
    ``include`` is the file path of an ``include_with_pragmas`` line and ``expansion``
    the pragma lines that file contributes (used when includes with pragmas cannot be
    used, e.g. by a stand-alone compile check). ``implicit_off`` marks a line written
    without its ``_`` (``#pragma shader_feature EDITOR_VISUALIZATION``).
    """

    directive: str
    values: tuple[str, ...]
    stage: str | None = None
    include: str | None = None
    expansion: tuple[str, ...] = ()
    implicit_off: bool = False

    def __post_init__(self) -> None:
        """Reject lines Unity would not accept, so profile typos fail at import time."""
        if self.directive not in KEYWORD_DIRECTIVES | NON_KEYWORD_DIRECTIVES:
            raise ValueError(f"unknown directive {self.directive!r}")
        if self.stage is not None and self.stage not in STAGES:
            raise ValueError(f"unknown stage {self.stage!r}")
        for suffix in ("_fragment", "_vertex"):
            if self.directive.endswith(suffix) and self.stage != suffix[1:]:
                raise ValueError(f"{self.directive} must have stage {suffix[1:]!r}")
        if (self.directive == "include_with_pragmas") != (self.include is not None):
            raise ValueError("include is required exactly for include_with_pragmas lines")
        if self.implicit_off and (not self.values or self.values[0] != "_"):
            raise ValueError("implicit_off lines must list '_' first")

    @property
    def declares_keywords(self) -> bool:
        """Whether this line adds keywords (and so can multiply variants)."""
        return self.directive in KEYWORD_DIRECTIVES and bool(self.values)

    @property
    def variant_factor(self) -> int:
        """How many variants this line multiplies the pass by (1 if it declares none)."""
        return len(self.values) if self.declares_keywords else 1


@dataclass(frozen=True)
class PassProfile:
    """One ShaderLab pass as URP's ComplexLit declares it for a URP version.

    ``pragmas`` are the pass-level ``#pragma target`` / ``#pragma exclude_renderers``
    lines, ``keywords`` the pipeline keyword lines in source order, ``includes`` the files
    ComplexLit's pass includes, and ``library_includes`` the URP ShaderLibrary files
    those pass files pull in (what a generated pass has to include itself). ``pass_name``
    is the CustomLit pass (``compile/pipeline.py`` ``PASSES``) that gets these lines: the
    profile's pass map.
    """

    pass_name: str
    name: str
    light_mode: str
    pragmas: tuple[str, ...]
    keywords: tuple[KeywordLine, ...]
    includes: tuple[str, ...]
    library_includes: tuple[str, ...]
    vertex: str
    fragment: str


@dataclass(frozen=True)
class URPProfile:
    """Everything version-dependent the CustomLit target emits, for one URP version.

    ``stub_version`` is the value of ``CUSTOMLIT_URP_VERSION`` for the HLSL stub in
    ``templates/urp_stub``. ``cluster_keyword`` / ``cluster_macro`` are the Forward+
    keyword and the 0/1 macro Core.hlsl derives from it. ``sample_gi`` lists the
    ``SAMPLE_GI`` forms as (``#if`` condition, argument names) in URP's branch order, and
    ``output_sh`` the vertex-side SH macro the Lit forward pass uses. ``symbols`` are the
    compile-time symbols defined for this version (the library's ``#if defined(CL_URP17)``
    selects URP 17's call forms); every other profile's symbol is fixed false.
    """

    name: str
    urp_version: str
    unity_version: str
    stub_version: int
    cluster_keyword: str
    cluster_macro: str
    forward: PassProfile
    shadow_caster: PassProfile
    depth_only: PassProfile
    depth_normals: PassProfile
    meta: PassProfile
    sample_gi: tuple[tuple[str, tuple[str, ...]], ...]
    output_sh: tuple[str, tuple[str, ...]]
    symbols: tuple[str, ...]
    # URP Lit's MotionVectors pass (URP 17+), None where the version has none.
    motion_vectors: PassProfile | None = None

    @property
    def forward_keywords(self) -> tuple[KeywordLine, ...]:
        """The forward (UniversalForwardOnly) pass keyword lines."""
        return self.forward.keywords

    @property
    def passes(self) -> tuple[PassProfile, ...]:
        """All passes in emission order."""
        base = (self.forward, self.shadow_caster, self.depth_only, self.depth_normals, self.meta)
        return base if self.motion_vectors is None else (*base, self.motion_vectors)

    def pass_profile(self, pass_name: str) -> PassProfile:
        """URP's lines for the CustomLit pass ``pass_name`` (``ForwardLit``, ``DepthNormals`` ...)."""
        for p in self.passes:
            if p.pass_name == pass_name:
                return p
        raise KeyError(f"profile {self.name!r} has no pass {pass_name!r}; passes: "
                       f"{', '.join(p.pass_name for p in self.passes)}")

    @property
    def probe_occlusion(self) -> bool:
        """Whether the vertex SH macro writes APV probe occlusion, so Varyings carries it to the
        fragment's probe-volume ``SAMPLE_GI`` (URP 17+)."""
        return "OUT_OCCLUSION" in self.output_sh[1]


# ---------------------------------------------------------------------------------------
# Line constructors (keep the tables below readable).

_URP = "Packages/com.unity.render-pipelines.universal"
_CORE = "Packages/com.unity.render-pipelines.core"


def _mc(*values: str) -> KeywordLine:
    return KeywordLine("multi_compile", values, None)


def _mcf(*values: str) -> KeywordLine:
    return KeywordLine("multi_compile_fragment", values, "fragment")


def _mcv(*values: str) -> KeywordLine:
    return KeywordLine("multi_compile_vertex", values, "vertex")


FOG = KeywordLine("multi_compile_fog", ("_", "FOG_LINEAR", "FOG_EXP", "FOG_EXP2"), None)
INSTANCING = KeywordLine("multi_compile_instancing", ("_", "INSTANCING_ON"), None)
INSTANCING_OPTIONS_RENDERING_LAYER = KeywordLine("instancing_options", ("renderinglayer",), None)

DOTS_INCLUDE = KeywordLine(
    "include_with_pragmas",
    ("_", "DOTS_INSTANCING_ON"),
    None,
    include=f"{_URP}/ShaderLibrary/DOTS.hlsl",
    # DOTS.hlsl picks target 3.5 on Android/WebGL/UWP, 4.5 elsewhere; the expansion
    # can only give the desktop form.
    expansion=("multi_compile _ DOTS_INSTANCING_ON", "target 4.5 DOTS_INSTANCING_ON"),
)
RENDERING_LAYERS_INCLUDE = KeywordLine(
    "include_with_pragmas",
    ("_", "_WRITE_RENDERING_LAYERS"),
    "fragment",
    include=f"{_URP}/ShaderLibrary/RenderingLayers.hlsl",
    expansion=("multi_compile_fragment _ _WRITE_RENDERING_LAYERS", "target 4.5 _WRITE_RENDERING_LAYERS"),
)
# Declares only '#pragma dynamic_branch _ _FOVEATED_RENDERING_NON_UNIFORM_RASTER' on
# Metal/PS5: a dynamic branch, so no variants and nothing to expand.
FOVEATED_RENDERING_INCLUDE = KeywordLine(
    "include_with_pragmas",
    (),
    None,
    include=f"{_CORE}/ShaderLibrary/FoveatedRenderingKeywords.hlsl",
)
PROBE_VOLUME_INCLUDE = KeywordLine(
    "include_with_pragmas",
    ("_", "PROBE_VOLUMES_L1", "PROBE_VOLUMES_L2"),
    None,
    include=f"{_URP}/ShaderLibrary/ProbeVolumeVariants.hlsl",
    expansion=(
        "multi_compile _ PROBE_VOLUMES_L1 PROBE_VOLUMES_L2",
        "target 4.5 PROBE_VOLUMES_L1",
        "target 4.5 PROBE_VOLUMES_L2",
    ),
)
# URP 17.1 Fog.hlsl: multi_compile_fog unless the project enables dynamic-branch fog
# (then '#pragma dynamic_branch _ FOG_LINEAR FOG_EXP FOG_EXP2', no variants).
FOG_INCLUDE = KeywordLine(
    "include_with_pragmas",
    ("_", "FOG_LINEAR", "FOG_EXP", "FOG_EXP2"),
    None,
    include=f"{_URP}/ShaderLibrary/Fog.hlsl",
    expansion=("multi_compile_fog",),
)
EDITOR_VISUALIZATION = KeywordLine("shader_feature", ("_", "EDITOR_VISUALIZATION"), None, implicit_off=True)

_MAIN_LIGHT_SHADOWS = _mc(
    "_", "_MAIN_LIGHT_SHADOWS", "_MAIN_LIGHT_SHADOWS_CASCADE", "_MAIN_LIGHT_SHADOWS_SCREEN"
)
_ADDITIONAL_LIGHTS = _mc("_", "_ADDITIONAL_LIGHTS_VERTEX", "_ADDITIONAL_LIGHTS")
_EVALUATE_SH = _mc("_", "EVALUATE_SH_MIXED", "EVALUATE_SH_VERTEX")
_LIGHT_LAYERS = _mc("_", "_LIGHT_LAYERS")
_ADDITIONAL_LIGHT_SHADOWS = _mcf("_", "_ADDITIONAL_LIGHT_SHADOWS")
_REFLECTION_PROBE_BLENDING = _mcf("_", "_REFLECTION_PROBE_BLENDING")
_REFLECTION_PROBE_BOX_PROJECTION = _mcf("_", "_REFLECTION_PROBE_BOX_PROJECTION")
_SHADOWS_SOFT = _mcf("_", "_SHADOWS_SOFT")
_SHADOWS_SOFT_QUALITY = _mcf("_", "_SHADOWS_SOFT_LOW", "_SHADOWS_SOFT_MEDIUM", "_SHADOWS_SOFT_HIGH")
_SCREEN_SPACE_OCCLUSION = _mcf("_", "_SCREEN_SPACE_OCCLUSION")
_DBUFFER = _mcf("_", "_DBUFFER_MRT1", "_DBUFFER_MRT2", "_DBUFFER_MRT3")
_LIGHT_COOKIES = _mcf("_", "_LIGHT_COOKIES")
_LIGHTMAP_SHADOW_MIXING = _mc("_", "LIGHTMAP_SHADOW_MIXING")
_SHADOWS_SHADOWMASK = _mc("_", "SHADOWS_SHADOWMASK")
_DIRLIGHTMAP_COMBINED = _mc("_", "DIRLIGHTMAP_COMBINED")
_LIGHTMAP_ON = _mc("_", "LIGHTMAP_ON")
_DYNAMICLIGHTMAP_ON = _mc("_", "DYNAMICLIGHTMAP_ON")
_USE_LEGACY_LIGHTMAPS = _mc("_", "USE_LEGACY_LIGHTMAPS")
_DEBUG_DISPLAY = _mcf("_", "DEBUG_DISPLAY")
# URP 14: fragment only. URP 17+: both stages (GPU-resident drawer crossfade).
_LOD_FADE_CROSSFADE_FRAGMENT = _mcf("_", "LOD_FADE_CROSSFADE")
_LOD_FADE_CROSSFADE = _mc("_", "LOD_FADE_CROSSFADE")
_CASTING_PUNCTUAL_LIGHT_SHADOW = _mcv("_", "_CASTING_PUNCTUAL_LIGHT_SHADOW")
_GBUFFER_NORMALS_OCT = _mcf("_", "_GBUFFER_NORMALS_OCT")

_GPU_INSTANCING_FORWARD = (INSTANCING, INSTANCING_OPTIONS_RENDERING_LAYER, DOTS_INCLUDE)

_TARGET_2_0 = ("#pragma target 2.0",)

_LIT_INPUT = f"{_URP}/Shaders/LitInput.hlsl"
_LIGHTING = f"{_URP}/ShaderLibrary/Lighting.hlsl"
_CORE_HLSL = f"{_URP}/ShaderLibrary/Core.hlsl"
_SHADOWS = f"{_URP}/ShaderLibrary/Shadows.hlsl"
_LOD_CROSSFADE = f"{_URP}/ShaderLibrary/LODCrossFade.hlsl"
_META_INPUT = f"{_URP}/ShaderLibrary/MetaInput.hlsl"


def _forward_pass(keywords: tuple[KeywordLine, ...]) -> PassProfile:
    return PassProfile(
        pass_name="ForwardLit",
        name="ForwardLit",
        light_mode="UniversalForwardOnly",
        pragmas=_TARGET_2_0,
        keywords=keywords,
        includes=(_LIT_INPUT, f"{_URP}/Shaders/LitForwardPass.hlsl"),
        # LODCrossFade.hlsl only under '#if defined(LOD_FADE_CROSSFADE)'.
        library_includes=(_LIGHTING, _LOD_CROSSFADE),
        vertex="LitPassVertex",
        fragment="LitPassFragment",
    )


def _shadow_caster_pass(lod: KeywordLine) -> PassProfile:
    return PassProfile(
        pass_name="ShadowCaster",
        name="ShadowCaster",
        light_mode="ShadowCaster",
        pragmas=_TARGET_2_0,
        keywords=(INSTANCING, DOTS_INCLUDE, lod, _CASTING_PUNCTUAL_LIGHT_SHADOW),
        includes=(_LIT_INPUT, f"{_URP}/Shaders/ShadowCasterPass.hlsl"),
        library_includes=(_CORE_HLSL, _SHADOWS, _LOD_CROSSFADE),
        vertex="ShadowPassVertex",
        fragment="ShadowPassFragment",
    )


def _depth_only_pass(lod: KeywordLine) -> PassProfile:
    return PassProfile(
        pass_name="DepthOnly",
        name="DepthOnly",
        light_mode="DepthOnly",
        pragmas=_TARGET_2_0,
        keywords=(lod, INSTANCING, DOTS_INCLUDE),
        includes=(_LIT_INPUT, f"{_URP}/Shaders/DepthOnlyPass.hlsl"),
        library_includes=(_CORE_HLSL, _LOD_CROSSFADE),
        vertex="DepthOnlyVertex",
        fragment="DepthOnlyFragment",
    )


def _depth_normals_pass(lod: KeywordLine) -> PassProfile:
    return PassProfile(
        pass_name="DepthNormals",
        name="DepthNormalsOnly",
        light_mode="DepthNormalsOnly",
        pragmas=_TARGET_2_0,
        keywords=(_GBUFFER_NORMALS_OCT, RENDERING_LAYERS_INCLUDE, lod, INSTANCING, DOTS_INCLUDE),
        includes=(_LIT_INPUT, f"{_URP}/Shaders/LitDepthNormalsPass.hlsl"),
        library_includes=(_LIGHTING, _LOD_CROSSFADE),
        vertex="DepthNormalsVertex",
        fragment="DepthNormalsFragment",
    )


_META_PASS = PassProfile(
    pass_name="Meta",
    name="Meta",
    light_mode="Meta",
    pragmas=_TARGET_2_0,
    keywords=(EDITOR_VISUALIZATION,),
    includes=(_LIT_INPUT, f"{_URP}/Shaders/LitMetaPass.hlsl"),
    # LitMetaPass.hlsl -> ShaderLibrary/UniversalMetaPass.hlsl -> MetaInput.hlsl
    library_includes=(_META_INPUT,),
    vertex="UniversalVertexMeta",
    fragment="UniversalFragmentMetaLit",
)


def _motion_vectors_pass() -> PassProfile:
    """Lit's MotionVectors pass (URP 17.0 and 17.1 alike): its own LOD line, then what
    ObjectMotionVectors.hlsl declares through ``#include_with_pragmas`` (target 3.5,
    instancing, DOTS, foveated rendering). Lit's ``shader_feature_local`` lines
    (``_ALPHATEST_ON``, ``_ADD_PRECOMPUTED_VELOCITY``) are material features, left out as in
    every other pass here: a graph's alpha clip is compiled in, and Alembic velocities are not
    supported."""
    return PassProfile(
        pass_name="MotionVectors",
        name="MotionVectors",
        light_mode="MotionVectors",
        pragmas=("#pragma target 3.5",),
        keywords=(_LOD_FADE_CROSSFADE, INSTANCING, DOTS_INCLUDE, FOVEATED_RENDERING_INCLUDE),
        includes=(_LIT_INPUT, f"{_URP}/ShaderLibrary/ObjectMotionVectors.hlsl"),
        library_includes=(_CORE_HLSL, _LOD_CROSSFADE, f"{_URP}/ShaderLibrary/MotionVectorsCommon.hlsl"),
        vertex="vert",
        fragment="frag",
    )


# SAMPLE_GI forms in URP's #if order (GlobalIllumination.hlsl).
_SAMPLE_GI_LIGHTMAPS: tuple[tuple[str, tuple[str, ...]], ...] = (
    (
        "defined(LIGHTMAP_ON) && defined(DYNAMICLIGHTMAP_ON)",
        ("staticLmName", "dynamicLmName", "shName", "normalWSName"),
    ),
    ("defined(DYNAMICLIGHTMAP_ON)", ("staticLmName", "dynamicLmName", "shName", "normalWSName")),
    ("defined(LIGHTMAP_ON)", ("staticLmName", "shName", "normalWSName")),
)
_SAMPLE_GI_SH = ("else", ("staticLmName", "shName", "normalWSName"))
_SAMPLE_GI_PROBE_VOLUMES = (
    "defined(PROBE_VOLUMES_L1) || defined(PROBE_VOLUMES_L2)",
    # Under !USE_APV_PROBE_OCCLUSION the last two arguments are accepted and dropped.
    (
        "shName",
        "absolutePositionWS",
        "normalWS",
        "viewDir",
        "positionSS",
        "vertexProbeOcclusion",
        "probeOcclusion",
    ),
)

_OUTPUT_SH_14 = ("OUTPUT_SH", ("normalWS", "OUT"))
# OUTPUT_SH4 drops OUT_OCCLUSION unless USE_APV_PROBE_OCCLUSION; OUTPUT_SH is kept as the
# legacy form that ignores probe volumes.
_OUTPUT_SH4 = ("OUTPUT_SH4", ("absolutePositionWS", "normalWS", "viewDir", "OUT", "OUT_OCCLUSION"))


URP14 = URPProfile(
    name="urp14",
    urp_version="14.0.11",
    unity_version="2022.3",
    stub_version=14,
    cluster_keyword="_FORWARD_PLUS",
    cluster_macro="USE_FORWARD_PLUS",
    forward=_forward_pass(
        (
            # Universal Pipeline keywords
            _MAIN_LIGHT_SHADOWS,
            _ADDITIONAL_LIGHTS,
            _EVALUATE_SH,
            _LIGHT_LAYERS,
            _mc("_", "_FORWARD_PLUS"),
            _ADDITIONAL_LIGHT_SHADOWS,
            _REFLECTION_PROBE_BLENDING,
            _REFLECTION_PROBE_BOX_PROJECTION,
            _SHADOWS_SOFT,
            _SHADOWS_SOFT_QUALITY,
            _SCREEN_SPACE_OCCLUSION,
            _DBUFFER,
            _LIGHT_COOKIES,
            FOVEATED_RENDERING_INCLUDE,
            RENDERING_LAYERS_INCLUDE,
            # Unity defined keywords
            _LIGHTMAP_SHADOW_MIXING,
            _SHADOWS_SHADOWMASK,
            _DIRLIGHTMAP_COMBINED,
            _LIGHTMAP_ON,
            _DYNAMICLIGHTMAP_ON,
            _LOD_FADE_CROSSFADE_FRAGMENT,
            FOG,
            _DEBUG_DISPLAY,
            # GPU Instancing
            *_GPU_INSTANCING_FORWARD,
        )
    ),
    shadow_caster=_shadow_caster_pass(_LOD_FADE_CROSSFADE_FRAGMENT),
    depth_only=_depth_only_pass(_LOD_FADE_CROSSFADE_FRAGMENT),
    depth_normals=_depth_normals_pass(_LOD_FADE_CROSSFADE_FRAGMENT),
    meta=_META_PASS,
    sample_gi=(*_SAMPLE_GI_LIGHTMAPS, _SAMPLE_GI_SH),
    output_sh=_OUTPUT_SH_14,
    symbols=("CL_URP14",),
)

URP17 = URPProfile(
    name="urp17",
    urp_version="17.0.3",
    unity_version="6000.0",
    stub_version=17,
    cluster_keyword="_FORWARD_PLUS",
    cluster_macro="USE_FORWARD_PLUS",
    forward=_forward_pass(
        (
            # Universal Pipeline keywords
            _MAIN_LIGHT_SHADOWS,
            _ADDITIONAL_LIGHTS,
            _EVALUATE_SH,
            _LIGHT_LAYERS,
            _mc("_", "_FORWARD_PLUS"),
            _ADDITIONAL_LIGHT_SHADOWS,
            _REFLECTION_PROBE_BLENDING,
            _REFLECTION_PROBE_BOX_PROJECTION,
            _SHADOWS_SOFT,
            _SHADOWS_SOFT_QUALITY,
            _SCREEN_SPACE_OCCLUSION,
            _DBUFFER,
            _LIGHT_COOKIES,
            FOVEATED_RENDERING_INCLUDE,
            RENDERING_LAYERS_INCLUDE,
            # Unity defined keywords
            _LIGHTMAP_SHADOW_MIXING,
            _SHADOWS_SHADOWMASK,
            _DIRLIGHTMAP_COMBINED,
            _LIGHTMAP_ON,
            _DYNAMICLIGHTMAP_ON,
            _USE_LEGACY_LIGHTMAPS,
            _LOD_FADE_CROSSFADE,
            FOG,
            _DEBUG_DISPLAY,
            PROBE_VOLUME_INCLUDE,
            # GPU Instancing
            *_GPU_INSTANCING_FORWARD,
        )
    ),
    shadow_caster=_shadow_caster_pass(_LOD_FADE_CROSSFADE),
    depth_only=_depth_only_pass(_LOD_FADE_CROSSFADE),
    depth_normals=_depth_normals_pass(_LOD_FADE_CROSSFADE),
    meta=_META_PASS,
    sample_gi=(*_SAMPLE_GI_LIGHTMAPS, _SAMPLE_GI_PROBE_VOLUMES, _SAMPLE_GI_SH),
    output_sh=_OUTPUT_SH4,
    symbols=("CL_URP17",),
    motion_vectors=_motion_vectors_pass(),
)

URP17_1 = URPProfile(
    name="urp17.1",
    urp_version="17.1.0",
    unity_version="6000.1",
    stub_version=171,
    cluster_keyword="_CLUSTER_LIGHT_LOOP",
    cluster_macro="USE_CLUSTER_LIGHT_LOOP",
    forward=_forward_pass(
        (
            # Universal Pipeline keywords
            _MAIN_LIGHT_SHADOWS,
            _ADDITIONAL_LIGHTS,
            _EVALUATE_SH,
            _LIGHT_LAYERS,
            _mc("_", "_CLUSTER_LIGHT_LOOP"),
            _ADDITIONAL_LIGHT_SHADOWS,
            _REFLECTION_PROBE_BLENDING,
            _REFLECTION_PROBE_BOX_PROJECTION,
            _mcf("_", "_REFLECTION_PROBE_ATLAS"),
            _SHADOWS_SOFT,
            _SHADOWS_SOFT_QUALITY,
            _SCREEN_SPACE_OCCLUSION,
            _DBUFFER,
            _LIGHT_COOKIES,
            FOVEATED_RENDERING_INCLUDE,
            RENDERING_LAYERS_INCLUDE,
            # Unity defined keywords
            _LIGHTMAP_SHADOW_MIXING,
            _SHADOWS_SHADOWMASK,
            _DIRLIGHTMAP_COMBINED,
            _LIGHTMAP_ON,
            _mcf("_", "LIGHTMAP_BICUBIC_SAMPLING"),
            _DYNAMICLIGHTMAP_ON,
            _USE_LEGACY_LIGHTMAPS,
            _LOD_FADE_CROSSFADE,
            _DEBUG_DISPLAY,
            FOG_INCLUDE,
            PROBE_VOLUME_INCLUDE,
            # GPU Instancing
            *_GPU_INSTANCING_FORWARD,
        )
    ),
    shadow_caster=_shadow_caster_pass(_LOD_FADE_CROSSFADE),
    depth_only=_depth_only_pass(_LOD_FADE_CROSSFADE),
    depth_normals=_depth_normals_pass(_LOD_FADE_CROSSFADE),
    meta=_META_PASS,
    sample_gi=(*_SAMPLE_GI_LIGHTMAPS, _SAMPLE_GI_PROBE_VOLUMES, _SAMPLE_GI_SH),
    output_sh=_OUTPUT_SH4,
    # 17.1 keeps every URP 17.0 call form the library selects with CL_URP17.
    symbols=("CL_URP171", "CL_URP17"),
    motion_vectors=_motion_vectors_pass(),
)

PROFILES: dict[str, URPProfile] = {p.name: p for p in (URP14, URP17, URP17_1)}
#: What ``--profile`` defaults to (the preview and the probe compile for urp17, whose API the runtime emulates).
#: Names are parsed into records once, where they come in (the CLI, the API: ``get_profile``);
#: everything past that boundary passes the record.
DEFAULT_PROFILE: URPProfile = URP17
#: The profile whose URP API the preview runtime (runtime/preview.hlsl) emulates: what the probe,
#: the preview, the server and the bench compile a graph for.
PREVIEW_PROFILE: URPProfile = URP17

# Keyword values of lines an unlit model does not declare: everything about lights, shadows and
# baked GI. A profile whose lines bring a new such keyword adds it here.
LIGHTING_KEYWORDS: frozenset[str] = frozenset({
    "_MAIN_LIGHT_SHADOWS", "_MAIN_LIGHT_SHADOWS_CASCADE", "_MAIN_LIGHT_SHADOWS_SCREEN", "_ADDITIONAL_LIGHTS_VERTEX",
    "_ADDITIONAL_LIGHTS", "EVALUATE_SH_MIXED", "EVALUATE_SH_VERTEX", "_LIGHT_LAYERS", "_FORWARD_PLUS",
    "_CLUSTER_LIGHT_LOOP", "_ADDITIONAL_LIGHT_SHADOWS", "_REFLECTION_PROBE_BLENDING",
    "_REFLECTION_PROBE_BOX_PROJECTION", "_REFLECTION_PROBE_ATLAS", "_SHADOWS_SOFT", "_SHADOWS_SOFT_LOW",
    "_SHADOWS_SOFT_MEDIUM", "_SHADOWS_SOFT_HIGH", "_SCREEN_SPACE_OCCLUSION", "_LIGHT_COOKIES",
    "LIGHTMAP_SHADOW_MIXING", "SHADOWS_SHADOWMASK", "DIRLIGHTMAP_COMBINED", "LIGHTMAP_ON", "DYNAMICLIGHTMAP_ON",
    "USE_LEGACY_LIGHTMAPS", "LIGHTMAP_BICUBIC_SAMPLING", "PROBE_VOLUMES_L1", "PROBE_VOLUMES_L2",
})


def get_profile(name: str) -> URPProfile:
    """Return the profile called ``name`` (``urp14``, ``urp17`` or ``urp17.1``)."""
    try:
        return PROFILES[name]
    except KeyError:
        raise KeyError(f"unknown URP profile {name!r}; known: {', '.join(PROFILES)}") from None


def profile_symbols(profile: URPProfile) -> dict[str, bool]:
    """The compile-time symbols of ``profile``: its own true, every other profile's false, so
    the library's version ``#if``s are all decided before printing."""
    fixed = {sym: False for p in PROFILES.values() for sym in p.symbols}
    fixed.update({sym: True for sym in profile.symbols})
    return fixed


def render_line(line: KeywordLine, include_with_pragmas_ok: bool) -> str:
    """Return the exact ShaderLab text of ``line`` (one or more lines, no trailing newline).

    With ``include_with_pragmas_ok`` False an ``include_with_pragmas`` line is replaced by
    the pragma lines its file declares, for tools that cannot follow such includes; a
    file that declares no keywords then renders as a comment.
    """
    if line.directive == "include_with_pragmas":
        if include_with_pragmas_ok:
            return f'#include_with_pragmas "{line.include}"'
        if not line.expansion:
            return f"// {line.include}: declares no shader keywords here"
        return "\n".join(f"#pragma {pragma}" for pragma in line.expansion)
    if line.directive in ("multi_compile_fog", "multi_compile_instancing"):
        return f"#pragma {line.directive}"
    values = line.values[1:] if line.implicit_off else line.values
    return f"#pragma {line.directive} {' '.join(values)}"


def render_lines(lines: tuple[KeywordLine, ...] | list[KeywordLine], include_with_pragmas_ok: bool) -> str:
    """Render several lines, one per row, in order."""
    return "\n".join(render_line(line, include_with_pragmas_ok) for line in lines)


def variant_count(lines: tuple[KeywordLine, ...] | list[KeywordLine], stage: str | None = None) -> int:
    """Product of the keyword value counts of ``lines``.

    With ``stage`` (``"vertex"`` or ``"fragment"``) lines restricted to the other stage
    are left out, which gives the per-stage program count Unity compiles.
    """
    if stage is not None and stage not in STAGES:
        raise ValueError(f"unknown stage {stage!r}")
    return prod(
        line.variant_factor for line in lines if stage is None or line.stage is None or line.stage == stage
    )


def pipeline_keywords() -> dict[str, list[str]]:
    """Every keyword URP itself declares or sets, in any pass of any profile (the values of the
    profiles' lines, including what fog, instancing and include lines expand to), with the
    profiles that declare it. A graph keyword spelled like one would be declared twice (Unity
    counts both lines: the variant count doubles) and switched by URP, not by the material."""
    found: dict[str, list[str]] = {}
    for prof in PROFILES.values():
        for pp in prof.passes:
            for line in pp.keywords:
                for v in line.values:
                    if v != "_" and prof.name not in found.setdefault(v, []):
                        found[v].append(prof.name)
    return found
