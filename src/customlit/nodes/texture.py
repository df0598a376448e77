"""SampleTexture2D: a texture property sampled with its own or an inline sampler state; the
SamplerState node a sample may name."""

from __future__ import annotations

from customlit.defs.nodes import NodeSpec
from customlit.errors import CustomLitError, did_you_mean
from customlit.graph.params import Setting
from customlit.graph.samplers import SamplerState, state_from_fields
from customlit.graph.schema import Node
from customlit.ir.values import value_var
from customlit.lang import ast as A
from customlit.lang.checker import Symbol
from customlit.lang.types import FLOAT, Ty
from customlit.nodes.registry import BuildContext, node_builder


def _texture(ctx: BuildContext, node: Node, kind: str = "texture2d") -> str:
    p = node.params["texture"]
    name = p.value
    prop = ctx.graph.properties.get(name)
    if prop is None:
        textures = [k for k, v in ctx.graph.properties.items() if v.type == kind]
        raise CustomLitError(f"undefined property '{name}'", p.pos, did_you_mean(str(name), textures))
    if prop.type != kind:
        hint = f"sample it with a {prop.texture_kind.sample_node} node" if prop.is_texture else None
        raise CustomLitError(f"'{name}' is a {prop.type} property, not a {kind}", p.pos, hint)
    return name


def sampler_binding(ctx: BuildContext, node: Node, tex: str) -> str:
    """The sampler a sample of ``tex`` reads: the node's inline state (declared once per
    graph), else the texture's own ``sampler<tex>``."""
    state = _sample_state(ctx, node)
    samp = state.inline_name if state.explicit else "sampler" + tex
    ctx.program.globals.setdefault(samp, Symbol(Ty("SamplerState"), A.NameKind.TEXTURE, writable=False))
    if state.explicit:
        ctx.inline_samplers.add(samp)
        ctx.sampler_states[samp] = state
    return samp


def _sample_state(ctx: BuildContext, node: Node) -> SamplerState:
    """The node's ``sampler:``, a ``SamplerState`` node's state where it names one."""
    state: SamplerState = node.params["sampler"]
    if state.ref is None:
        return state
    other = ctx.graph.nodes.get(state.ref)
    if other is None or other.type != "SamplerState":
        states = [k for k, v in ctx.graph.nodes.items() if v.type == "SamplerState"]
        what = "no node" if other is None else f"a {other.type} node"
        raise CustomLitError(f"sampler '{state.ref}' is {what}, not a SamplerState node or a sampler state",
                             state.pos, did_you_mean(state.ref, states) or "write e.g. linear_clamp, or the id of a "
                             "SamplerState node")
    return sampler_node_state(other)


def sampler_node_state(node: Node) -> SamplerState:
    """A ``SamplerState`` node's state, checked as a ``sampler:`` mapping is."""
    fields = {k: (v.value, v.pos) for k, v in node.params.items() if isinstance(v, Setting)}
    return state_from_fields(fields, node.pos)


@node_builder("SamplerState")
def build_sampler_state(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
    """No value: the samples that name the node read its state (checked here even if none does)."""
    sampler_node_state(node)


@node_builder("SampleTexture2D")
def build_sample_texture(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
    """RGBA is the sample; RGB is its unpacked normal with ``texture_type: normal``, else .xyz;
    R, G, B, A are its components. With ``sampler:`` the sample uses Unity's inline sampler state
    of that name (``graph/samplers.py``), so one texture may be read with several states; without
    it, the texture's own sampler."""
    inputs = ctx.node_inputs(node, spec)
    tex = _texture(ctx, node)
    samp = sampler_binding(ctx, node, tex)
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
