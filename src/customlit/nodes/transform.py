"""Shader Graph's Transform node: a position, direction or normal from one space to another, via
world space as Shader Graph's SpaceTransformUtil does. World and absolute world are one space in
URP's forward renderer (no camera-relative rendering). Directions and normals come out unit
length (Shader Graph's normalised transforms); tangent space is the fragment's tangent frame,
and a tangent-space position is an offset from the surface point (Shader Graph's convention)."""

from __future__ import annotations

from customlit.defs.nodes import NodeSpec
from customlit.graph.schema import Node
from customlit.nodes.functions import define_node_functions
from customlit.nodes.registry import BuildContext, node_builder

SPACES = ("object", "world", "view", "tangent", "absolute_world")
_WORLDS = ("world", "absolute_world")

#: conversion -> space -> In written in world space (not normalised: the second half does it).
TO_WORLD = {
    "position": {"object": "TransformObjectToWorld({x})", "view": "SG_ViewToWorldPosition({x})",
                 "tangent": "mul({x}, tangentToWorld) + positionWS"},
    "direction": {"object": "TransformObjectToWorldDir({x})", "view": "SG_ViewToWorldDir({x})",
                  "tangent": "mul({x}, tangentToWorld)"},
    "normal": {"object": "TransformObjectToWorldNormal({x})", "view": "SG_ViewToWorldDir({x})",
               "tangent": "mul({x}, tangentToWorld)"},
}
#: conversion -> space -> a world-space value written in that space.
FROM_WORLD = {
    "position": {"object": "TransformWorldToObject({x})", "view": "TransformWorldToView({x})",
                 "tangent": "mul(tangentToWorld, {x} - positionWS)"},
    "direction": {"object": "TransformWorldToObjectDir({x})", "view": "SG_WorldToViewDir({x})",
                  "tangent": "SafeNormalize(mul(tangentToWorld, {x}))"},
    "normal": {"object": "TransformWorldToObjectNormal({x})", "view": "SG_WorldToViewDir({x})",
               "tangent": "SafeNormalize(mul(tangentToWorld, {x}))"},
}
_FUNCTIONS = ("SG_ViewToWorldPosition", "SG_ViewToWorldDir", "SG_WorldToViewDir")


def transform_text(source: str, target: str, conversion: str) -> str:
    """The expression over ``In`` that takes it from ``source`` to ``target`` space."""
    if source in _WORLDS:
        source = "world"
    if target in _WORLDS:
        target = "world"
    unit = conversion != "position"
    if source == target:
        return "SafeNormalize(In)" if unit else "In"
    world = "In" if source == "world" else TO_WORLD[conversion][source].format(x="In")
    if target == "world":
        return f"SafeNormalize({world})" if unit else world
    return FROM_WORLD[conversion][target].format(x=f"({world})" if "(" in world else world)


@node_builder("Transform")
def build_transform(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
    text = transform_text(node.params["from"].value, node.params["to"].value, node.params["conversion"].value)
    define_node_functions(ctx, tuple(f for f in _FUNCTIONS if f in text), node.pos)
    inputs = ctx.node_inputs(node, spec)
    e = ctx.template(text, inputs, node)
    ctx.set_output(node, "Out", ctx.new_value(node.id, e, e.ty, node.pos))
