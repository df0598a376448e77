"""The option sets the bench measures for a model: its defaults, then each option moved to each of
its other values with the rest at their defaults (one at a time, so the count grows with the
number of values, not their product). Read from the model spec alone: a model or option added to
the table is measured with no edit here."""

from __future__ import annotations

from customlit.defs.models import ModelSpec, OptionSpec


def option_values(opt: OptionSpec) -> list:
    """The option's default first, then its other values (a multi option: each single value)."""
    default = list(opt.default) if opt.multi else opt.default
    others = [[v] for v in opt.values] if opt.multi else list(opt.values)
    return [default] + [v for v in others if v != default]


def value_text(value) -> str:
    return "+".join(value) if isinstance(value, (list, tuple)) else str(value)


def option_sets(spec: ModelSpec, quick: bool = False) -> list[tuple[str, dict]]:
    """(label, options) pairs: ``("default", {})`` first; ``quick`` keeps the default and the
    first alternative only."""
    sets: list[tuple[str, dict]] = [("default", {})]
    for opt in spec.options:
        for value in option_values(opt)[1:]:
            sets.append((f"{opt.name}: {value_text(value)}", {opt.name: value}))
    return sets[:2] if quick else sets
