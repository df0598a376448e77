"""SampleTexture2D: a texture property sampled with its own or an inline sampler state."""

from __future__ import annotations

from customlit.errors import CustomLitError, did_you_mean
from customlit.graph.params import SamplerState
from customlit.graph.schema import Node
from customlit.ir.values import value_var
from customlit.lang import ast as A
from customlit.lang.checker import Symbol
from customlit.lang.types import FLOAT, Ty
from customlit.nodes.library import NodeSpec
from customlit.nodes.registry import BuildContext, node_builder


def _texture(ctx: BuildContext, node: Node) -> str:
    p = node.params["texture"]
    name = p.value
    prop = ctx.graph.properties.get(name)
    if prop is None:
        textures = [k for k, v in ctx.graph.properties.items() if v.is_texture]
        raise CustomLitError(f"undefined property '{name}'", p.pos, did_you_mean(str(name), textures))
    if not prop.is_texture:
        raise CustomLitError(f"'{name}' is a {prop.type} property, not a texture2d", p.pos)
    return name


@node_builder("SampleTexture2D")
def build_sample_texture(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
    """RGBA is the sample; RGB is its unpacked normal with ``texture_type: normal``, else .xyz;
    R, G, B, A are its components. A texture keeps one sampler state across the graph (Unity
    binds one per texture property)."""
    inputs = ctx.node_inputs(node, spec)
    tex = _texture(ctx, node)
    state: SamplerState = node.params["sampler"]
    sampler = state.as_dict()
    prev = ctx.samplers.setdefault(tex, sampler)
    if prev != sampler:
        raise CustomLitError(f"texture '{tex}' is sampled with two sampler states ({prev} and {sampler})",
                             state.pos if state.explicit else node.pos, "use one sampler state per texture")
    # An explicit state uses one of Unity's inline sampler names (sampler_linear_clamp, ...).
    samp = f"sampler_{state.filter}_{state.wrap}" if state.explicit else "sampler" + tex
    ctx.program.globals.setdefault(samp, Symbol(Ty("SamplerState"), "texture", writable=False))
    if state.explicit:
        ctx.inline_samplers.add(samp)
    if "lod" in node.params:
        lod = ctx.edge(node.params["lod"], FLOAT, "lod")
        text = f"SAMPLE_TEXTURE2D_LOD({tex}, {samp}, uv, lod)"
        inputs = dict(inputs, lod=lod)
    else:
        text = f"SAMPLE_TEXTURE2D({tex}, {samp}, uv)"
    rgba = ctx.template(text, inputs, node)
    v = ctx.new_value(f"{node.id}", rgba, rgba.ty, node.pos)
    ctx.set_output(node, "RGBA", v)
    done = {"RGBA"}
    if node.params["texture_type"].value == "normal":
        n = ctx.template("UnpackNormal(t)", {"t": value_var(v)}, node)
        ctx.set_output(node, "RGB", ctx.new_value(f"{node.id}_normal", n, n.ty, node.pos))
        done.add("RGB")
    for port, comp in (("RGB", "xyz"), ("R", "x"), ("G", "y"), ("B", "z"), ("A", "w")):
        if port in done:
            continue
        e = A.Member(node.pos, value_var(v), comp)
        e.swizzle = True
        e.ty = Ty("float", 3) if len(comp) == 3 else FLOAT
        ctx.set_output(node, port, ctx.new_value(f"{node.id}_{port}", e, e.ty, node.pos))
