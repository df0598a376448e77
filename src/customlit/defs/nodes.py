"""The node library, declared as data.

Most nodes are a list of typed input ports and outputs whose values are expressions in the
shading subset over the port names; the IR builder parses, type-checks and inlines them.
Ports typed ``T`` are dynamic vectors as in Shader Graph: they take the smallest vector size
among their connected inputs, and scalars splat. A handful of nodes need parameters that are
not values (a texture name, a space, a swizzle mask): ``graph/params.py`` reads those from the
YAML by their ``Param.kind``, and their outputs are built by a function registered for the node
type in ``nodes/`` (see ``nodes/registry.py``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

# Built-in values a graph can name directly in any expression. Each is computed once at the top
# of the surface function from the pass's CustomLitFragment ``IN`` (see ir/build.py).
BUILTINS: dict[str, tuple[str, str, str]] = {
    # name: (type, expression over IN and earlier builtins, description)
    "uv0": ("float2", "IN.uv0.xy", "mesh UV channel 0"),
    "uv1": ("float2", "IN.uv1.xy", "mesh UV channel 1 (the lightmap layout)"),
    "uv2": ("float2", "IN.uv2.xy", "mesh UV channel 2"),
    "uv3": ("float2", "IN.uv3.xy", "mesh UV channel 3"),
    "positionWS": ("float3", "IN.positionWS", "world-space position"),
    "positionOS": ("float3", "TransformWorldToObject(IN.positionWS)", "object-space position"),
    "positionVS": ("float3", "TransformWorldToView(IN.positionWS)", "view-space position"),
    "normalWS": ("float3", "normalize(IN.normalWS)", "world-space vertex normal"),
    "normalOS": ("float3", "TransformWorldToObjectNormal(normalize(IN.normalWS))", "object-space normal"),
    "normalTS": ("float3", "float3(0.0, 0.0, 1.0)", "tangent-space normal (always +Z)"),
    "tangentWS": ("float3", "normalize(IN.tangentWS.xyz)", "world-space tangent (direction of +U)"),
    "tangentOS": ("float3", "TransformWorldToObjectDir(normalize(IN.tangentWS.xyz))", "object-space tangent"),
    "tangentTS": ("float3", "float3(1.0, 0.0, 0.0)", "tangent-space tangent"),
    "bitangentWS": ("float3", "normalize(cross(IN.normalWS, IN.tangentWS.xyz) * IN.tangentWS.w)",
                    "world-space bitangent (direction of +V)"),
    "tangentToWorld": ("float3x3", "CL_TangentToWorld(IN)", "rows: tangent, bitangent, normal"),
    "viewDirWS": ("float3", "GetWorldSpaceNormalizeViewDir(IN.positionWS)", "unit vector towards the camera"),
    "viewDirOS": ("float3", "TransformWorldToObjectDir(GetWorldSpaceNormalizeViewDir(IN.positionWS))",
                  "object-space view direction"),
    "viewDirTS": ("float3", "normalize(mul(CL_TangentToWorld(IN), GetWorldSpaceNormalizeViewDir(IN.positionWS)))",
                  "tangent-space view direction"),
    "screenPosition": ("float2", "GetNormalizedScreenSpaceUV(IN.positionCS)",
                       "normalized screen position, (0, 0) bottom left to (1, 1) (fragment stage only)"),
    "vertexColor": ("float4", "IN.color", "vertex colour"),
    "time": ("float", "_Time.y", "seconds since start"),
}


@dataclass(frozen=True)
class Port:
    name: str
    type: str  # a subset type name, or 'T' for a dynamic vector
    default: str | None = None  # expression used when unconnected; None = required
    doc: str = ""


@dataclass(frozen=True)
class Output:
    name: str
    type: str
    expr: str  # over the input port names (and params bound as names)


@dataclass(frozen=True)
class Param:
    """A setting that is not a value flowing in: a texture name, a space, a mask.

    ``kind`` says how ``graph/params.py`` reads it, and so what the node's builder receives:

    * ``property:value`` / ``property:texture2d``: a property name (``Setting[str]``; whether the
      property exists and has that type is checked when the IR is built);
    * ``choice:a|b|c``: one of the words (``Setting[str]``); ``int:0..3``: a whole number in the
      range (``Setting[int]``); ``identifier``: a name usable in code (``Setting[str]``);
      ``swizzle``: a component mask (``Setting[str]``, checked by the type checker);
    * ``value``: an expression, number or number list (an ``Edge``, like a port's);
    * ``sampler``: filter, wrap and anisotropy, or a ``SamplerState`` node's id (``SamplerState``,
      ``graph/samplers.py``); ``sampler_field``: one word or number of a sampler state, checked
      with the others by the ``SamplerState`` node (``Setting``); ``code``: shading-subset source (``Code``);
    * ``function_inputs`` / ``function_outputs``: a CustomFunction's signature (``FunctionPort``s);
    * ``path``: a file path relative to the file it is written in (``Setting[str]``; SubGraph's
      ``graph``, whose node takes the file's declared inputs as ports: ``extra["declared_ports"]``).

    A node whose input ports are not fixed by its spec (SubGraph: the file it names; Keyword: On/Off
    or the enum's entries) sets ``extra={"declared_ports": True}``: every key that is no parameter
    is read as an edge into ``Node.inputs``, and its builder checks the names.

    ``missing``: the words of the error when the parameter is absent ("'value'", "input
    'texture'"), None where it is optional; ``hint`` goes with that error. An optional parameter
    with a ``default`` is given the default (at the node's position).
    """

    name: str
    kind: str
    default: object = None
    doc: str = ""
    missing: str | None = None
    hint: str | None = None


@dataclass(frozen=True)
class NodeSpec:
    name: str
    doc: str
    inputs: tuple[Port, ...] = ()
    outputs: tuple[Output, ...] = ()
    params: tuple[Param, ...] = ()
    category: str = "math"
    extra: dict = field(default_factory=dict)

    @property
    def default_output(self) -> str:
        return self.outputs[0].name if self.outputs else "Out"


def _unary(name: str, expr: str, doc: str) -> NodeSpec:
    return NodeSpec(name, doc, (Port("In", "T"),), (Output("Out", "T", expr),))


def _binary(name: str, expr: str, doc: str) -> NodeSpec:
    return NodeSpec(name, doc, (Port("A", "T"), Port("B", "T")), (Output("Out", "T", expr),))


SPACES = "object|world|view|tangent"

_SAMPLE_OUTPUTS = (Output("RGBA", "float4", ""), Output("RGB", "float3", ""), Output("R", "float", ""),
                   Output("G", "float", ""), Output("B", "float", ""), Output("A", "float", ""))
_SAMPLER_DOC = ("an inline sampler state (linear_clamp, point_repeat, ...) or a SamplerState node's id; without "
                "it the texture's own sampler")


def texture_kind_specs() -> tuple[NodeSpec, ...]:
    """The cube, array and volume samples (``nodes/texture_kinds.py`` builds them) and
    SampleGradient: each with the mip forms URP's macros have for it (``lod``, ``bias``, ``ddx`` and
    ``ddy``; at most one form per node). Shader Graph's names: Sample Cubemap, Sample Texture 2D
    Array, Sample Texture 3D, Sample Gradient."""

    def sample(name: str, kind: str, coord: Port, forms: tuple[str, ...], doc: str,
               extra: tuple[Port, ...] = ()) -> NodeSpec:
        return NodeSpec(name, doc, inputs=(coord, *extra), outputs=_SAMPLE_OUTPUTS,
                        params=(Param("texture", f"property:{kind}", missing="input 'texture'",
                                      hint=f"add 'texture: <a {kind} property>'"),
                                Param("sampler", "sampler", None, doc=_SAMPLER_DOC),
                                *(Param(f, "value", None) for f in forms)), category="texture")

    return (
        sample("SampleTextureCube", "texturecube", Port("dir", "float3", "normalWS"), ("lod", "bias"),
               "Samples a cube texture in a direction (Shader Graph's Sample Cubemap); lod: or bias: pick the "
               "mip (SAMPLE_TEXTURECUBE_LOD / _BIAS)."),
        sample("SampleTexture2DArray", "texture2darray", Port("uv", "float2", "uv0"), ("lod", "bias", "ddx", "ddy"),
               "Samples one slice of a 2D array texture (Shader Graph's Sample Texture 2D Array); lod:, bias: or "
               "ddx: and ddy: pick the mip (SAMPLE_TEXTURE2D_ARRAY_LOD / _BIAS / _GRAD).",
               (Port("index", "float", "0.0"),)),
        sample("SampleTexture3D", "texture3d", Port("uv", "float3", "float3(uv0, 0.0)"), ("lod",),
               "Samples a volume texture (Shader Graph's Sample Texture 3D); lod: picks the mip "
               "(SAMPLE_TEXTURE3D_LOD)."),
        NodeSpec("SampleGradient", "Evaluates a gradient property at time (Shader Graph's Sample Gradient, "
                 "Unity_SampleGradient): its keys are compiled in.",
                 inputs=(Port("time", "float"),), outputs=(Output("Out", "float4", ""),),
                 params=(Param("gradient", "property:gradient", missing="input 'gradient'",
                               hint="add 'gradient: <a gradient property>'"),), category="texture"),
    )


NODES: dict[str, NodeSpec] = {spec.name: spec for spec in (
    # ---- Values ---------------------------------------------------------------------------
    NodeSpec("Property", "The value of a material property.",
             params=(Param("property", "property:value", missing="'property'"),), category="input"),
    NodeSpec("Constant", "A constant number or vector.", params=(Param("value", "value", missing="'value'"),),
             category="input"),
    NodeSpec("Expression", "Any expression of the shading subset over properties, builtins and nodes.",
             params=(Param("expr", "value", missing="'expr'"),), category="input"),
    NodeSpec("CustomFunction", "A function written in HLSL syntax (the shading subset); outputs are out "
             "parameters the body assigns. With file: and function: instead of body:, a function of a shared "
             ".hlsl file (relative to this file), called with its parameters matched to inputs and outputs by name.",
             params=(Param("name", "identifier"), Param("inputs", "function_inputs"),
                     Param("outputs", "function_outputs", missing="'outputs'", hint="e.g. outputs: {Out: float3}"),
                     Param("body", "code"),
                     Param("file", "path", doc="a .hlsl file of functions, relative to the file the node is in"),
                     Param("function", "identifier", doc="the function of file: the node calls")),
             category="utility"),
    NodeSpec("SubGraph", "A piece of node graph kept in its own file: the sub-graph's declared inputs are this "
             "node's input ports, its outputs this node's outputs.",
             params=(Param("graph", "path", doc="the sub-graph file, relative to the file that uses it",
                           missing="'graph'", hint="add 'graph: path/to/subgraph.yaml' (relative to this file)"),),
             category="utility", extra={"declared_ports": True}),
    NodeSpec("Keyword", "Selects one input per material keyword value, compiled to #if blocks: On and Off "
             "for a boolean keyword, one input per entry (named as in its entries:) for an enum. Inputs are "
             "dynamic vectors. The keyword needs an entry under keywords:.",
             outputs=(Output("Out", "T", ""),),
             params=(Param("keyword", "identifier", missing="'keyword'", hint="e.g. keyword: _DETAIL, declared "
                           "under keywords:"),), category="utility", extra={"declared_ports": True}),
    # ---- Textures -------------------------------------------------------------------------
    # The unpack setting is 'texture_type', not Shader Graph's 'Type': a node's own 'type:' key
    # names its node type, so a parameter spelled 'type' could never be given.
    NodeSpec("SampleTexture2D", "Samples a texture property; texture_type: normal unpacks a normal map "
             "(UnpackNormal; RGB is the tangent-space normal).",
             inputs=(Port("uv", "float2", "uv0"),),
             outputs=(Output("RGBA", "float4", ""), Output("RGB", "float3", ""), Output("R", "float", ""),
                      Output("G", "float", ""), Output("B", "float", ""), Output("A", "float", "")),
             params=(Param("texture", "property:texture2d", missing="input 'texture'",
                           hint="add 'texture: <a texture2d property>'"),
                     Param("texture_type", "choice:default|normal", "default"),
                     Param("sampler", "sampler", None, doc="an inline sampler state (linear_clamp, "
                           "point_clampU_repeatV, trilinear_repeat_aniso8, {filter, wrap, wrap_u, wrap_v, aniso}) or "
                           "a SamplerState node's id; without it the texture's own sampler"),
                     Param("lod", "value", None)),
             category="texture"),
    *texture_kind_specs(),
    NodeSpec("SceneColor", "The colour of what is behind a transparent surface (Shader Graph's Scene Color, URP's "
             "SampleSceneColor of _CameraOpaqueTexture): only in a transparent surface's colour pass.",
             inputs=(Port("uv", "float2", "screenPosition"),), outputs=(Output("Out", "float3", ""),),
             category="texture"),
    NodeSpec("SceneDepth", "The depth of what is behind a transparent surface (Shader Graph's Scene Depth, URP's "
             "SampleSceneDepth of _CameraDepthTexture): raw, linear01 (0 at the camera, 1 at the far plane) or eye "
             "(view-space units); only in a transparent surface's colour pass.",
             inputs=(Port("uv", "float2", "screenPosition"),), outputs=(Output("Out", "float", ""),),
             params=(Param("mode", "choice:linear01|raw|eye", "linear01"),), category="texture"),
    NodeSpec("SamplerState", "A sampler state (Shader Graph's Sampler State node) that SampleTexture2D nodes name "
             "with sampler: <id>: filter point|linear|trilinear, wrap (or wrap_u/wrap_v) "
             "repeat|clamp|mirror|mirror_once, aniso 2|4|8|16. Emitted as Unity's inline sampler state.",
             outputs=(Output("Out", "SamplerState", ""),),
             params=(Param("filter", "sampler_field", None), Param("wrap", "sampler_field", None),
                     Param("wrap_u", "sampler_field", None), Param("wrap_v", "sampler_field", None),
                     Param("aniso", "sampler_field", None)),
             category="texture"),
    NodeSpec("UnpackNormal", "A normal map texel (RGB or DXT5nm AG) to a tangent-space normal.",
             (Port("In", "float4"),), (Output("Out", "float3", "UnpackNormal(In)"),), category="normal"),
    NodeSpec("UnpackNormalScale", "UnpackNormal with the XY strength scaled.",
             (Port("In", "float4"), Port("Scale", "float", "1.0")),
             (Output("Out", "float3", "UnpackNormalScale(In, Scale)"),), category="normal"),
    NodeSpec("UnpackNormalRG", "A tangent-space normal from two channels of a packed map.",
             (Port("In", "float2"), Port("Scale", "float", "1.0")),
             (Output("Out", "float3", "CL_UnpackNormalRG(In, Scale)"),), category="normal"),
    NodeSpec("TransformNormalTangentToWorld", "A tangent-space normal to world space.",
             (Port("In", "float3"),), (Output("Out", "float3", "normalize(mul(In, tangentToWorld))"),),
             category="normal"),
    # ---- Geometry -------------------------------------------------------------------------
    NodeSpec("UV", "A mesh UV channel.", outputs=(Output("Out", "float2", ""),),
             params=(Param("channel", "int:0..3", 0),), category="geometry"),
    NodeSpec("Position", "The surface position.", outputs=(Output("Out", "float3", ""),),
             params=(Param("space", "choice:object|world|view", "world"),), category="geometry"),
    NodeSpec("Normal", "The vertex normal.", outputs=(Output("Out", "float3", ""),),
             params=(Param("space", f"choice:{SPACES}", "world"),), category="geometry"),
    NodeSpec("Tangent", "The vertex tangent (direction of increasing U).", outputs=(Output("Out", "float3", ""),),
             params=(Param("space", f"choice:{SPACES}", "world"),), category="geometry"),
    NodeSpec("ViewDirection", "The unit vector towards the camera.", outputs=(Output("Out", "float3", ""),),
             params=(Param("space", f"choice:{SPACES}", "world"),), category="geometry"),
    NodeSpec("CustomInterpolator", "A custom interpolator's value in the fragment stage (Shader Graph's Custom "
             "Interpolator node): what the graph's interpolators: entry of that name computed per vertex, "
             "interpolated across the triangle; its type is the entry's.",
             outputs=(Output("Out", "T", ""),),
             params=(Param("name", "identifier", missing="'name'", hint="e.g. name: sway, declared under "
                           "interpolators:"),), category="geometry"),
    NodeSpec("VertexColor", "The vertex colour.", outputs=(Output("Out", "float4", "vertexColor"),),
             category="geometry"),
    NodeSpec("Time", "Time in seconds and its sine and cosine.",
             outputs=(Output("Time", "float", "time"), Output("SineTime", "float", "sin(time)"),
                      Output("CosineTime", "float", "cos(time)")), category="input"),
    # ---- Math -----------------------------------------------------------------------------
    _binary("Add", "A + B", "A + B"),
    _binary("Subtract", "A - B", "A - B"),
    _binary("Multiply", "A * B", "Component-wise A * B"),
    _binary("Divide", "A / B", "A / B"),
    _binary("Power", "pow(A, B)", "A to the power B (undefined for A < 0, as in HLSL)"),
    _binary("Minimum", "min(A, B)", "min(A, B)"),
    _binary("Maximum", "max(A, B)", "max(A, B)"),
    _unary("Saturate", "saturate(In)", "Clamp to [0, 1] (NaN becomes 0)"),
    _unary("OneMinus", "1.0 - In", "1 - In"),
    _unary("Negate", "-In", "-In"),
    _unary("Absolute", "abs(In)", "|In|"),
    _unary("Normalize", "normalize(In)", "In / length(In)"),
    _unary("Fraction", "frac(In)", "In - floor(In)"),
    NodeSpec("Lerp", "Linear blend: A + (B - A) * T.", (Port("A", "T"), Port("B", "T"), Port("T", "T")),
             (Output("Out", "T", "lerp(A, B, T)"),)),
    NodeSpec("Clamp", "Clamp In to [Min, Max].", (Port("In", "T"), Port("Min", "T", "0.0"), Port("Max", "T", "1.0")),
             (Output("Out", "T", "clamp(In, Min, Max)"),)),
    NodeSpec("Step", "1 where In >= Edge, else 0.", (Port("Edge", "T"), Port("In", "T")),
             (Output("Out", "T", "step(Edge, In)"),)),
    NodeSpec("Smoothstep", "Hermite step between Edge1 and Edge2.",
             (Port("Edge1", "T"), Port("Edge2", "T"), Port("In", "T")),
             (Output("Out", "T", "smoothstep(Edge1, Edge2, In)"),)),
    NodeSpec("Dot", "Dot product.", (Port("A", "T"), Port("B", "T")), (Output("Out", "float", "dot(A, B)"),)),
    NodeSpec("Cross", "Cross product.", (Port("A", "float3"), Port("B", "float3")),
             (Output("Out", "float3", "cross(A, B)"),)),
    NodeSpec("Length", "Vector length.", (Port("In", "T"),), (Output("Out", "float", "length(In)"),)),
    NodeSpec("Remap", "Remap In from InMinMax to OutMinMax.",
             (Port("In", "T"), Port("InMinMax", "float2", "float2(0.0, 1.0)"),
              Port("OutMinMax", "float2", "float2(0.0, 1.0)")),
             (Output("Out", "T", "OutMinMax.x + (In - InMinMax.x) * (OutMinMax.y - OutMinMax.x) "
                                 "/ (InMinMax.y - InMinMax.x)"),)),
    NodeSpec("Fresnel", "Schlick-style rim term: (1 - saturate(N.V))^Power.",
             (Port("Normal", "float3", "normalWS"), Port("ViewDir", "float3", "viewDirWS"),
              Port("Power", "float", "1.0")),
             (Output("Out", "float", "pow(1.0 - saturate(dot(normalize(Normal), normalize(ViewDir))), Power)"),)),
    NodeSpec("Split", "The components of a vector.", (Port("In", "float4"),),
             (Output("R", "float", "In.x"), Output("G", "float", "In.y"), Output("B", "float", "In.z"),
              Output("A", "float", "In.w"))),
    NodeSpec("Combine", "A vector from components.",
             (Port("R", "float", "0.0"), Port("G", "float", "0.0"), Port("B", "float", "0.0"),
              Port("A", "float", "0.0")),
             (Output("RGBA", "float4", "float4(R, G, B, A)"), Output("RGB", "float3", "float3(R, G, B)"),
              Output("RG", "float2", "float2(R, G)"))),
    NodeSpec("Swizzle", "Reorders components with a mask such as 'zyx' or 'rrr'.", (Port("In", "float4"),),
             outputs=(Output("Out", "float4", ""),), params=(Param("mask", "swizzle", "xyzw"),)),
    # ---- Shader Graph's node library (names, ports, defaults and code as Unity's node docs) ----
    # Functions an output calls are the package's (nodes/shadergraph.hlsl), named in
    # extra["functions"]; choices enter the expressions as nodes/forms.py describes.
    NodeSpec("TilingAndOffset", "Shader Graph's Tiling And Offset: UV * Tiling + Offset.",
             (Port("UV", "float2", "uv0"), Port("Tiling", "float2", "float2(1.0, 1.0)"),
              Port("Offset", "float2", "float2(0.0, 0.0)")), (Output("Out", "float2", "UV * Tiling + Offset"),),
             category="uv"),
    NodeSpec("Rotate", "Shader Graph's Rotate: UV rotated about Center by Rotation (unit: radians|degrees).",
             (Port("UV", "float2", "uv0"), Port("Center", "float2", "float2(0.5, 0.5)"),
              Port("Rotation", "float", "0.0")),
             (Output("Out", "float2", "SG_Rotate(UV, Center, Rotation{unit})"),),
             params=(Param("unit", "choice:radians|degrees", "radians"),), category="uv",
             extra={"functions": ("SG_Rotate",),
                    "forms": {"unit": {"radians": "", "degrees": " * (3.1415926 / 180.0)"}}}),
    NodeSpec("PolarCoordinates", "Shader Graph's Polar Coordinates: (radius, angle) of UV about Center.",
             (Port("UV", "float2", "uv0"), Port("Center", "float2", "float2(0.5, 0.5)"),
              Port("RadialScale", "float", "1.0"), Port("LengthScale", "float", "1.0")),
             (Output("Out", "float2", "SG_PolarCoordinates(UV, Center, RadialScale, LengthScale)"),),
             category="uv", extra={"functions": ("SG_PolarCoordinates",)}),
    NodeSpec("Flipbook", "Shader Graph's Flipbook: UV of tile Tile in a Width x Height sheet (invert: which axes "
             "count tiles from the far side, none|x|y|xy; Shader Graph's default: y, tiles from the top).",
             (Port("UV", "float2", "uv0"), Port("Width", "float", "1.0"), Port("Height", "float", "1.0"),
              Port("Tile", "float", "0.0")),
             (Output("Out", "float2", "SG_Flipbook(UV, Width, Height, Tile, {invert})"),),
             params=(Param("invert", "choice:none|x|y|xy", "y"),),
             category="uv", extra={"functions": ("SG_Flipbook",),
                                   "forms": {"invert": {"none": "float2(0.0, 0.0)", "x": "float2(1.0, 0.0)",
                                                        "y": "float2(0.0, 1.0)", "xy": "float2(1.0, 1.0)"}}}),
    NodeSpec("NormalBlend", "Shader Graph's Normal Blend of tangent-space normals A and B (mode: default, "
             "the whiteout blend; reoriented, Reoriented Normal Mapping).",
             (Port("A", "float3", "float3(0.0, 0.0, 1.0)"), Port("B", "float3", "float3(0.0, 0.0, 1.0)")),
             (Output("Out", "float3", ""),), params=(Param("mode", "choice:default|reoriented", "default"),),
             category="normal", extra={"functions": ("SG_NormalBlendReoriented",), "modes": ("mode", {
                 "default": {"Out": "normalize(float3(A.rg + B.rg, A.b * B.b))"},
                 "reoriented": {"Out": "SG_NormalBlendReoriented(A, B)"}})}),
    NodeSpec("NormalStrength", "Shader Graph's Normal Strength: XY scaled, Z towards 1 as Strength goes to 0.",
             (Port("In", "float3", "float3(0.0, 0.0, 1.0)"), Port("Strength", "float", "1.0")),
             (Output("Out", "float3", "float3(In.rg * Strength, lerp(1.0, In.b, saturate(Strength)))"),),
             category="normal"),
    NodeSpec("NormalFromHeight", "Shader Graph's Normal From Height: a normal from the screen-space slope of the "
             "height In (fragment stage), in tangent or world space (output_space).",
             (Port("In", "float", "0.0"), Port("Strength", "float", "0.01")),
             (Output("Out", "float3",
                     "SG_NormalFromHeight(In, Strength, positionWS, tangentToWorld, {output_space})"),),
             params=(Param("output_space", "choice:tangent|world", "tangent"),), category="normal",
             extra={"functions": ("SG_NormalFromHeight",),
                    "forms": {"output_space": {"tangent": "1.0", "world": "0.0"}}}),
    NodeSpec("SimpleNoise", "Shader Graph's Simple Noise (value noise, three octaves; the LegacySine hash).",
             (Port("UV", "float2", "uv0"), Port("Scale", "float", "500.0")),
             (Output("Out", "float", "SG_SimpleNoise(UV, Scale)"),), category="procedural",
             extra={"functions": ("SG_SimpleNoise",)}),
    NodeSpec("GradientNoise", "Shader Graph's Gradient Noise (Perlin noise in [0, 1] about 0.5).",
             (Port("UV", "float2", "uv0"), Port("Scale", "float", "10.0")),
             (Output("Out", "float", "SG_GradientNoise(UV, Scale)"),), category="procedural",
             extra={"functions": ("SG_GradientNoise",)}),
    NodeSpec("Voronoi", "Shader Graph's Voronoi (Worley) noise: Out the distance to the nearest cell point, "
             "Cells that cell's random value (the LegacySine hash).",
             (Port("UV", "float2", "uv0"), Port("AngleOffset", "float", "2.0"), Port("CellDensity", "float", "5.0")),
             (Output("Out", "float", "SG_Voronoi(UV, AngleOffset, CellDensity).x"),
              Output("Cells", "float", "SG_Voronoi(UV, AngleOffset, CellDensity).y")), category="procedural",
             extra={"functions": ("SG_Voronoi",)}),
    NodeSpec("Triplanar", "Shader Graph's Triplanar: the texture projected along the three world axes, blended "
             "by the normal (texture_type: normal unpacks and blends normals, output in tangent space).",
             (Port("Position", "float3", "positionWS"), Port("Normal", "float3", "normalWS"),
              Port("Tile", "float", "1.0"), Port("Blend", "float", "1.0")), (Output("Out", "float4", ""),),
             params=(Param("texture", "property:texture2d", missing="input 'texture'",
                           hint="add 'texture: <a texture2d property>'"),
                     Param("texture_type", "choice:default|normal", "default")), category="texture"),
    NodeSpec("ParallaxMapping", "Shader Graph's Parallax Mapping: UVs offset by one step along the tangent-space "
             "view direction, by the height (channel) at UVs times Amplitude (cm).",
             (Port("Amplitude", "float", "1.0"), Port("UVs", "float2", "uv0")),
             (Output("ParallaxUVs", "float2", ""),),
             params=(Param("heightmap", "property:texture2d", missing="input 'heightmap'",
                           hint="add 'heightmap: <a texture2d property>'"),
                     Param("channel", "choice:r|g|b|a", "g")), category="texture"),
    NodeSpec("ParallaxOcclusionMapping", "Shader Graph's Parallax Occlusion Mapping: a ray march of Steps through "
             "the height field (channel) with a secant refinement; ParallaxUVs and the PixelDepthOffset.",
             (Port("Amplitude", "float", "1.0"), Port("Steps", "float", "5.0"), Port("UVs", "float2", "uv0"),
              Port("Tiling", "float2", "float2(1.0, 1.0)"), Port("Offset", "float2", "float2(0.0, 0.0)"),
              Port("PrimitiveSize", "float2", "float2(1.0, 1.0)"), Port("LOD", "float", "0.0"),
              Port("LODThreshold", "float", "0.0")),
             (Output("ParallaxUVs", "float2", ""), Output("PixelDepthOffset", "float", "")),
             params=(Param("heightmap", "property:texture2d", missing="input 'heightmap'",
                           hint="add 'heightmap: <a texture2d property>'"),
                     Param("channel", "choice:r|g|b|a", "r")), category="texture"),
    NodeSpec("Transform", "Shader Graph's Transform: In from one space to another (from, to: object, world, view, "
             "tangent, absolute_world; conversion: position, direction or normal, Shader Graph's Type; directions "
             "and normals come out unit length).",
             (Port("In", "float3", "float3(0.0, 0.0, 0.0)"),), (Output("Out", "float3", ""),),
             params=(Param("from", "choice:object|world|view|tangent|absolute_world", "object"),
                     Param("to", "choice:object|world|view|tangent|absolute_world", "world"),
                     Param("conversion", "choice:position|direction|normal", "position")), category="geometry"),
    NodeSpec("MainLightDirection", "Shader Graph's Main Light Direction: the direction the main light shines "
             "in (from the light, world space).", outputs=(Output("Direction", "float3", "-_MainLightPosition.xyz"),),
             category="input"),
    NodeSpec("Camera", "Shader Graph's Camera: world position, forward direction, clip planes, the z-buffer "
             "sign (_ProjectionParams.x), and unity_OrthoParams: Orthographic (1 for an orthographic camera, "
             "else 0), Width and Height (the orthographic half-extents, orthographic size x aspect and size).",
             outputs=(Output("Position", "float3", "_WorldSpaceCameraPos"),
                      Output("Direction", "float3", "-unity_MatrixV[2].xyz"),
                      Output("NearPlane", "float", "_ProjectionParams.y"),
                      Output("FarPlane", "float", "_ProjectionParams.z"),
                      Output("ZBufferSign", "float", "_ProjectionParams.x"),
                      Output("Orthographic", "float", "unity_OrthoParams.w"),
                      Output("Width", "float", "unity_OrthoParams.x"),
                      Output("Height", "float", "unity_OrthoParams.y")), category="input"),
    NodeSpec("Object", "Shader Graph's Object: the object's world position and scale (the lengths of the "
             "object-to-world matrix's columns), and the renderer's world-space bounding box "
             "(unity_RendererBounds_Min/Max): WorldBoundsMin, WorldBoundsMax, BoundsSize.",
             outputs=(Output("Position", "float3", "SG_ObjectPosition()"),
                      Output("Scale", "float3", "SG_ObjectScale()"),
                      Output("WorldBoundsMin", "float3", "unity_RendererBounds_Min.xyz"),
                      Output("WorldBoundsMax", "float3", "unity_RendererBounds_Max.xyz"),
                      Output("BoundsSize", "float3", "unity_RendererBounds_Max.xyz - unity_RendererBounds_Min.xyz")),
             category="input", extra={"functions": ("SG_ObjectPosition", "SG_ObjectScale")}),
    NodeSpec("ScreenPosition", "Shader Graph's Screen Position (mode: default, raw, center, tiled, pixel).",
             outputs=(Output("Out", "float4", ""),),
             params=(Param("mode", "choice:default|raw|center|tiled|pixel", "default"),), category="input",
             extra={"functions": ("SG_ScreenPositionRaw",), "modes": ("mode", {
                 "default": {"Out": "float4(SG_ScreenPositionRaw(positionWS).xy / SG_ScreenPositionRaw(positionWS).w, "
                             "0.0, 0.0)"},
                 "raw": {"Out": "SG_ScreenPositionRaw(positionWS)"},
                 "center": {"Out": "float4(SG_ScreenPositionRaw(positionWS).xy / SG_ScreenPositionRaw(positionWS).w "
                            "* 2.0 - 1.0, 0.0, 0.0)"},
                 "tiled": {"Out": "frac(float4((SG_ScreenPositionRaw(positionWS).x "
                           "/ SG_ScreenPositionRaw(positionWS).w "
                           "* 2.0 - 1.0) * _ScreenParams.x / _ScreenParams.y, SG_ScreenPositionRaw(positionWS).y "
                           "/ SG_ScreenPositionRaw(positionWS).w * 2.0 - 1.0, 0.0, 0.0))"},
                 "pixel": {"Out": "float4(SG_ScreenPositionRaw(positionWS).xy / SG_ScreenPositionRaw(positionWS).w "
                           "* _ScreenParams.xy, 0.0, 0.0)"}})}),
)}


def node_names() -> list[str]:
    return sorted(NODES)
