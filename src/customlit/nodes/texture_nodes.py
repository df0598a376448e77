"""Shader Graph's nodes that sample a texture property: Triplanar, Parallax Mapping and Parallax
Occlusion Mapping. Their code is ``nodes/shadergraph_textures.hlsl``, where ``SG_Texture`` stands
for the texture: each texture a graph's nodes sample gets its own copy of the functions (named
``SG_Triplanar__MainTex`` for ``_MainTex``), defined once however many nodes sample it."""

from __future__ import annotations

import functools
import re

from customlit.defs.nodes import NodeSpec
from customlit.errors import CustomLitError, did_you_mean
from customlit.graph.schema import Node
from customlit.ir.values import value_var
from customlit.lang import ast as A
from customlit.lang.checker import Symbol
from customlit.lang.parser import library_source
from customlit.lang.types import Ty
from customlit.nodes.functions import define_functions, define_node_functions, parsed_module
from customlit.nodes.registry import BuildContext, node_builder

TEXTURE_FILE = ("customlit.nodes", "shadergraph_textures.hlsl")
_PLACEHOLDER = re.compile(r"SG_Texture\b")
#: Shader Graph's Channel dropdown as the mask the height functions dot the sample with.
CHANNELS = {"r": "float4(1.0, 0.0, 0.0, 0.0)", "g": "float4(0.0, 1.0, 0.0, 0.0)",
            "b": "float4(0.0, 0.0, 1.0, 0.0)", "a": "float4(0.0, 0.0, 0.0, 1.0)"}


def texture_param(ctx: BuildContext, node: Node, name: str) -> str:
    """The texture property the node's parameter ``name`` names (checked), with its own sampler
    made known to the checker."""
    p = node.params[name]
    prop = ctx.graph.properties.get(p.value)
    if prop is None or not prop.is_texture:
        textures = [k for k, v in ctx.graph.properties.items() if v.is_texture]
        what = f"'{p.value}' is a {prop.type} property, not a texture2d" if prop else f"undefined property '{p.value}'"
        raise CustomLitError(what, p.pos, did_you_mean(str(p.value), textures))
    ctx.program.globals.setdefault("sampler" + p.value, Symbol(Ty("SamplerState"), "texture", writable=False))
    return p.value


@functools.lru_cache(maxsize=32)
def _texture_text(texture: str) -> tuple[str, str]:
    path, text = library_source(*TEXTURE_FILE)
    return path, _PLACEHOLDER.sub(texture, text)


def define_texture_functions(ctx: BuildContext, texture: str, names: list[str], node: Node) -> list[str]:
    """The named functions of the texture file, for ``texture``; returns their names in the graph."""
    path, text = _texture_text(texture)
    wanted = [_PLACEHOLDER.sub(texture, n) for n in names]
    define_functions(ctx, parsed_module(text, path), wanted, path + "\0" + text, node.pos)
    return wanted


def _value(ctx: BuildContext, node: Node, suffix: str, text: str, inputs: dict[str, A.Expr]) -> A.Expr:
    e = ctx.template(text, inputs, node)
    return value_var(ctx.new_value(f"{node.id}_{suffix}", e, e.ty, node.pos))


def _output(ctx: BuildContext, node: Node, port: str, text: str, inputs: dict[str, A.Expr], single: bool) -> None:
    e = ctx.template(text, inputs, node)
    ctx.set_output(node, port, ctx.new_value(node.id if single else f"{node.id}_{port}", e, e.ty, node.pos))


@node_builder("Triplanar")
def build_triplanar(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
    inputs = ctx.node_inputs(node, spec)
    tex = texture_param(ctx, node, "texture")
    if node.params["texture_type"].value == "normal":
        (fn,) = define_texture_functions(ctx, tex, ["SG_TriplanarNormal_SG_Texture"], node)
        text = f"float4({fn}(Position, Normal, Tile, Blend, tangentToWorld), 1.0)"
    else:
        (fn,) = define_texture_functions(ctx, tex, ["SG_Triplanar_SG_Texture"], node)
        text = f"{fn}(Position, Normal, Tile, Blend)"
    _output(ctx, node, "Out", text, inputs, True)


@node_builder("ParallaxMapping")
def build_parallax_mapping(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
    inputs = ctx.node_inputs(node, spec)
    tex = texture_param(ctx, node, "heightmap")
    (fn,) = define_texture_functions(ctx, tex, ["SG_ParallaxOffset_SG_Texture"], node)
    mask = CHANNELS[node.params["channel"].value]
    _output(ctx, node, "ParallaxUVs", f"UVs + {fn}(UVs, Amplitude * 0.01, viewDirTS, {mask})", inputs, True)


@node_builder("ParallaxOcclusionMapping")
def build_parallax_occlusion_mapping(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
    """Shader Graph's node code around core's ParallaxOcclusionMapping: the view vector scaled by
    the object's scale and into UV space by the amplitude (cm), tiling and primitive size."""
    inputs = ctx.node_inputs(node, spec)
    tex = texture_param(ctx, node, "heightmap")
    (fn,) = define_texture_functions(ctx, tex, ["SG_ParallaxOcclusion_SG_Texture"], node)
    define_node_functions(ctx, ("SG_DisplacementObjectScale",), node.pos)
    view = _value(ctx, node, "ViewDir", "viewDirTS * SG_DisplacementObjectScale().xzy", inputs)
    height = _value(ctx, node, "MaxHeight", "Amplitude * 0.01 * (2.0 / (abs(Tiling.x) + abs(Tiling.y)))", inputs)
    scope = dict(inputs, ViewDir=view, MaxHeight=height)
    view_uv = _value(ctx, node, "ViewDirUV", "normalize(float3(ViewDir.xy * (MaxHeight * Tiling / PrimitiveSize), "
                     "ViewDir.z))", scope)
    uvs = _value(ctx, node, "UVs", "UVs * Tiling + Offset", scope)
    mask = CHANNELS[node.params["channel"].value]
    pom = _value(ctx, node, "POM", f"{fn}(LOD, LODThreshold, int(max(min(Steps, 256.0), 1.0)), ViewDirUV, TiledUVs, "
                 f"{mask})", dict(scope, ViewDirUV=view_uv, TiledUVs=uvs))
    scope = dict(scope, TiledUVs=uvs, POM=pom)
    _output(ctx, node, "ParallaxUVs", "TiledUVs + POM.xy", scope, False)
    _output(ctx, node, "PixelDepthOffset", "(MaxHeight - POM.z * MaxHeight) / max(ViewDir.z, 0.0001)", scope, False)
