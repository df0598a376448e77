"""What a ``precision: half`` property holds on a mobile GPU: its cbuffer member is binary16,
so the float Unity's material stores is rounded on upload, before any arithmetic. A half run
(``--precision half``) uploads that rounded value; a float run uploads the value as given."""

from __future__ import annotations

from customlit.emit.glsl_half import half_value


def stored_value(prop, value, precision: str):
    """``value`` (a number or a tuple of them) as the cbuffer member of ``prop`` holds it in a
    run of ``precision``; ``prop`` None (a feature's property) is float."""
    if precision != "half" or prop is None or getattr(prop, "precision", "float") != "half":
        return value
    if isinstance(value, (list, tuple)):
        return tuple(half_value(float(x)) for x in value)
    return half_value(float(value))
