"""SceneColor and SceneDepth: URP's scene colour and depth behind a transparent surface
(``compile/scene_textures.py`` says where they may be read and what each target declares)."""

from __future__ import annotations

from customlit.defs.nodes import NodeSpec
from customlit.graph.schema import Node
from customlit.lang.checker import Symbol
from customlit.lang.types import Ty
from customlit.nodes.registry import BuildContext, node_builder

#: Shader Graph's Scene Depth sampling modes, as URP's functions compute them.
_DEPTH = {"raw": "SampleSceneDepth(uv)", "linear01": "Linear01Depth(SampleSceneDepth(uv), _ZBufferParams)",
          "eye": "LinearEyeDepth(SampleSceneDepth(uv), _ZBufferParams)"}


@node_builder("SceneColor")
def build_scene_color(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
    out = ctx.template("SampleSceneColor(uv)", ctx.node_inputs(node, spec), node)
    ctx.set_output(node, "Out", ctx.new_value(node.id, out, out.ty, node.pos))


@node_builder("SceneDepth")
def build_scene_depth(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
    """``_ZBufferParams`` is URP's (UnityInput.hlsl): the linear forms read it."""
    ctx.program.globals.setdefault("_ZBufferParams", Symbol(Ty("float", 4), "global", writable=False))
    out = ctx.template(_DEPTH[node.params["mode"].value], ctx.node_inputs(node, spec), node)
    ctx.set_output(node, "Out", ctx.new_value(node.id, out, out.ty, node.pos))
