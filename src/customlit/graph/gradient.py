"""Gradient properties: Shader Graph's Gradient, read from the graph and evaluated as its
``Unity_SampleGradient`` does.

A Shader Graph gradient is not a material property Unity can set per material: its keys are
compiled into the shader (``NewGradient(...)`` in the generated code). A ``gradient`` property
here is the same, a named set of compile-time keys the ``SampleGradient`` node reads, so it
adds no uniform, no ShaderLab property and no cbuffer member. Up to 8 colour keys
``[r, g, b, time]`` and 8 alpha keys ``[alpha, time]`` (Unity's ``Gradient`` limit), times in
[0, 1] strictly increasing (two keys at one time would make Shader Graph's division by their
distance infinite), ``mode: blend`` (linear between keys) or ``fixed`` (each key holds until the
next one is 1% of the way in: Shader Graph's ``step(0.01, t)``).
"""

from __future__ import annotations

from dataclasses import dataclass

from customlit.errors import CustomLitError, SourcePos
from customlit.graph.yamlpos import YNode, read_choice, read_vector

MAX_KEYS = 8  # Unity's Gradient holds at most 8 colour and 8 alpha keys
GRADIENT_MODES = ("blend", "fixed")


@dataclass(frozen=True)
class Gradient:
    mode: str  # blend | fixed
    colors: tuple[tuple[float, float, float, float], ...]  # (r, g, b, time), linear colour
    alphas: tuple[tuple[float, float], ...]  # (alpha, time)
    pos: SourcePos


def _keys(node: YNode | None, what: str, width: int, default: tuple) -> tuple[tuple[float, ...], ...]:
    if node is None:
        return default
    if not node.is_list() or not node.value:
        raise CustomLitError(f"{what} must be a list of 1 to {MAX_KEYS} keys", node.pos,
                             "e.g. [[0, 0, 0, 0], [1, 1, 1, 1]]" if width == 4 else "e.g. [[1, 0], [1, 1]]")
    if len(node.value) > MAX_KEYS:
        raise CustomLitError(f"{what} has {len(node.value)} keys; a gradient holds at most {MAX_KEYS}",
                             node.value[MAX_KEYS].pos, "merge or drop keys (Unity's Gradient limit)")
    keys = tuple(read_vector(k, f"{what}[{i}]", width) for i, k in enumerate(node.value))
    for i, k in enumerate(keys):
        if not 0.0 <= k[-1] <= 1.0:
            raise CustomLitError(f"{what}[{i}] has time {k[-1]:g}, outside [0, 1]", node.value[i].pos,
                                 "the last number of a key is its time, from 0 to 1")
        if i and k[-1] <= keys[i - 1][-1]:
            raise CustomLitError(f"{what}[{i}] has time {k[-1]:g}, not after the key before it "
                                 f"({keys[i - 1][-1]:g})", node.value[i].pos,
                                 "give the keys in increasing time, each at its own time")
    return keys


def read_gradient(m: dict[str, YNode], pos: SourcePos, name: str) -> Gradient:
    """The keys of gradient property ``name`` (defaults: black to white, opaque, as a new Shader
    Graph Gradient)."""
    mode = read_choice(m["mode"], "mode", GRADIENT_MODES) if "mode" in m else "blend"
    colors = _keys(m.get("colors"), f"colors of '{name}'", 4, ((0.0, 0.0, 0.0, 0.0), (1.0, 1.0, 1.0, 1.0)))
    alphas = _keys(m.get("alphas"), f"alphas of '{name}'", 2, ((1.0, 0.0), (1.0, 1.0)))
    return Gradient(mode, colors, alphas, pos)  # type: ignore[arg-type]


def _blend_steps(keys, value_of, t: str, fixed: bool, fmt) -> str:
    """Shader Graph's loop unrolled over constant keys: start at the first key's value, then for
    each next key lerp towards it by the saturated position between the two keys' times."""
    expr = value_of(keys[0])
    for prev, key in zip(keys, keys[1:], strict=False):
        t0, t1 = prev[-1], key[-1]
        pos = f"saturate(({t} - {fmt(t0)}) / {fmt(t1 - t0)})"
        if fixed:
            pos = f"step(0.01, {pos})"
        expr = f"lerp({expr}, {value_of(key)}, {pos})"
    return expr


def gradient_expression(g: Gradient, t: str, fmt) -> str:
    """``Unity_SampleGradient(g, t)`` as one expression of the shading subset over ``t`` (a name),
    the keys spelled with ``fmt`` (a float's literal)."""
    fixed = g.mode == "fixed"
    color = _blend_steps(g.colors, lambda k: f"float3({fmt(k[0])}, {fmt(k[1])}, {fmt(k[2])})", t, fixed, fmt)
    alpha = _blend_steps(g.alphas, lambda k: fmt(k[0]), t, fixed, fmt)
    return f"float4({color}, {alpha})"
