"""SampleTextureCube, SampleTexture2DArray, SampleTexture3D and SampleGradient: the samples of
the texture kinds beside 2D (``graph/texture_kinds.py``) and of gradient properties
(``graph/gradient.py``).

Each sample is one of core RP's macros (``SAMPLE_TEXTURECUBE``, ``SAMPLE_TEXTURE2D_ARRAY``,
``SAMPLE_TEXTURE3D``) or its ``_LOD``/``_BIAS``/``_GRAD`` form, chosen by which of ``lod:``,
``bias:`` or ``ddx:`` + ``ddy:`` the node sets; a texture kind has only the forms URP's API
headers define for it (a volume has no bias or gradient form), which the node's spec lists.
"""

from __future__ import annotations

from customlit.defs.nodes import NodeSpec
from customlit.errors import CustomLitError, did_you_mean
from customlit.graph.gradient import gradient_expression
from customlit.graph.schema import Edge, Node
from customlit.ir.values import value_var
from customlit.lang import ast as A
from customlit.lang.types import FLOAT, Ty
from customlit.nodes.registry import BuildContext, node_builder
from customlit.nodes.texture import _texture, sampler_binding

#: node -> (texture kind, macro, the macro's coordinate arguments over the node's ports)
_SAMPLES = {
    "SampleTextureCube": ("texturecube", "SAMPLE_TEXTURECUBE", "dir"),
    "SampleTexture2DArray": ("texture2darray", "SAMPLE_TEXTURE2D_ARRAY", "uv, index"),
    "SampleTexture3D": ("texture3d", "SAMPLE_TEXTURE3D", "uv"),
}
#: form -> (macro suffix, its extra arguments: parameter, type)
_FORMS = {
    "lod": ("_LOD", (("lod", FLOAT),)),
    "bias": ("_BIAS", (("bias", FLOAT),)),
    "grad": ("_GRAD", (("ddx", Ty("float", 2)), ("ddy", Ty("float", 2)))),
}


def _form(node: Node) -> str | None:
    """Which mip form the node's parameters ask for (None: the plain sample); two is an error."""
    given = [f for f in ("lod", "bias", "ddx", "ddy") if f in node.params]
    forms = list(dict.fromkeys("grad" if f in ("ddx", "ddy") else f for f in given))
    if len(forms) > 1:
        second: Edge = node.params[given[-1]]
        raise CustomLitError(f"{node.type} node '{node.id}' sets {' and '.join(given)}: a sample picks its mip one "
                             "way", second.pos, "keep one of lod:, bias: or ddx: + ddy:")
    if forms == ["grad"] and len(given) != 2:
        missing = "ddy" if "ddx" in given else "ddx"
        raise CustomLitError(f"{node.type} node '{node.id}' sets {given[0]} but not {missing}: a gradient sample "
                             "needs both", node.params[given[0]].pos, f"add '{missing}: <float2>'")
    return forms[0] if forms else None


def _outputs(ctx: BuildContext, node: Node, rgba: A.Expr) -> None:
    """RGBA is the sample; RGB, R, G, B, A its components (as SampleTexture2D's)."""
    v = ctx.new_value(f"{node.id}", rgba, rgba.ty, node.pos)
    ctx.set_output(node, "RGBA", v)
    for port, comp in (("RGB", "xyz"), ("R", "x"), ("G", "y"), ("B", "z"), ("A", "w")):
        e = A.Member(node.pos, value_var(v), comp)
        e.swizzle = True
        e.ty = Ty("float", 3) if len(comp) == 3 else FLOAT
        ctx.set_output(node, port, ctx.new_value(f"{node.id}_{port}", e, e.ty, node.pos))


def _build_sample(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
    kind, macro, coords = _SAMPLES[spec.name]
    inputs = ctx.node_inputs(node, spec)
    tex = _texture(ctx, node, kind)
    samp = sampler_binding(ctx, node, tex)
    form = _form(node)
    args = [tex, samp, coords]
    if form is not None:
        suffix, extra = _FORMS[form]
        macro += suffix
        for param, ty in extra:
            inputs = dict(inputs, **{"cl_" + param: ctx.edge(node.params[param], ty, param)})
            args.append("cl_" + param)
    rgba = ctx.template(f"{macro}({', '.join(args)})", inputs, node)
    _outputs(ctx, node, rgba)


for _name in _SAMPLES:
    node_builder(_name)(_build_sample)


def _float(v: float) -> str:
    """A key's number as a literal of the subset (repr: the float's exact shortest digits)."""
    text = repr(float(v))
    return text if "e" in text or "." in text or "inf" in text or "nan" in text else text + ".0"


@node_builder("SampleGradient")
def build_sample_gradient(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
    """Out is Shader Graph's Unity_SampleGradient over the property's keys, unrolled at compile
    time (the keys are constants), so no struct or loop reaches the target."""
    p = node.params["gradient"]
    prop = ctx.graph.properties.get(p.value)
    if prop is None:
        grads = [k for k, v in ctx.graph.properties.items() if v.type == "gradient"]
        raise CustomLitError(f"undefined property '{p.value}'", p.pos,
                             did_you_mean(str(p.value), grads) or "declare it with type: gradient")
    if prop.type != "gradient":
        raise CustomLitError(f"'{p.value}' is a {prop.type} property, not a gradient", p.pos,
                             "declare a property with type: gradient")
    inputs = ctx.node_inputs(node, spec)
    out = ctx.template(gradient_expression(prop.gradient, "time", _float), inputs, node)
    ctx.set_output(node, "Out", ctx.new_value(node.id, out, out.ty, node.pos))
