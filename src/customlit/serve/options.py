"""The lighting model's options on the page: its choice controls, the page's choices checked, and
the graph compiled with them.

An option is not a material value: it changes the generated lighting code (``CL_<MODEL>_<OPTION>_
<VALUE>`` symbols, model textures), so the page's choice is a compile of the graph with that
``lighting: {options: ...}``, made on demand as a keyword's variant is, and kept per option set
until the graph's file changes. The file itself is only written by "Copy values to YAML".
"""

from __future__ import annotations

import dataclasses
import re
from collections.abc import Mapping

from customlit.compile.pipeline import CompiledGraph, compile_graph
from customlit.defs.models import MODELS, ModelSpec, OptionSpec
from customlit.defs.urp import PREVIEW_PROFILE
from customlit.graph.loader import load_graph

#: An option's value as the page sends it: one of the option's values, or (``multi`` options such as
#: hair ``lobes``) a list of them.
OptionValue = str | tuple[str, ...]


def model_spec(cg: CompiledGraph) -> ModelSpec:
    """The model the graph names (``custom`` included: it has no options)."""
    return MODELS[cg.graph.lighting.model]


def page_options(spec: ModelSpec, raw: object) -> dict[str, OptionValue]:
    """The ``options`` of a page message, checked against the model's options; a malformed one
    raises ValueError (the page gets an ``error`` answer, the server carries on)."""
    if raw is None:
        return {}
    if not isinstance(raw, dict):
        raise ValueError("'options' must map the lighting model's option names to values")
    known = {o.name: o for o in spec.options}
    out: dict[str, OptionValue] = {}
    for name, value in raw.items():
        opt = known.get(name)
        if opt is None:
            listed = ", ".join(known) if known else "none"
            raise ValueError(f"unknown option {name!r} for lighting model '{spec.name}' (its options: {listed})")
        out[name] = _checked_value(opt, value)
    return {o.name: out[o.name] for o in spec.options if o.name in out}  # spec order: one cache key per set


def _checked_value(opt: OptionSpec, value: object) -> OptionValue:
    if opt.multi:
        if not (isinstance(value, list) and value and all(isinstance(v, str) and v in opt.values for v in value)):
            raise ValueError(f"option '{opt.name}' takes a non-empty list of {', '.join(opt.values)}, not {value!r}")
        return tuple(v for v in opt.values if v in value)
    if isinstance(value, str) and (value in opt.values or (opt.pattern and re.fullmatch(opt.pattern, value))):
        return value
    pattern = f" or match {opt.pattern}" if opt.pattern else ""
    raise ValueError(f"option '{opt.name}' must be one of {', '.join(opt.values)}{pattern}, not {value!r}")


def compile_with_options(path: str, options: Mapping[str, OptionValue]) -> CompiledGraph:
    """The graph file at ``path`` compiled as if its ``lighting: {options:}`` also set ``options``;
    errors (a CustomLitError) are positioned in the file as a build's are."""
    graph = load_graph(path)
    chosen = {**graph.lighting.options, **{k: list(v) if isinstance(v, tuple) else v for k, v in options.items()}}
    lighting = dataclasses.replace(graph.lighting, options=chosen)
    return compile_graph(dataclasses.replace(graph, lighting=lighting), PREVIEW_PROFILE)


def option_panel(cg: CompiledGraph, drawn: CompiledGraph) -> list[dict]:
    """One choice control per option of the graph's model: ``choices`` to pick from, ``value`` the
    drawn compile's, ``graph`` what the file says (or the model's default). A free-form value
    (skin ``lut: 65x32``) is offered beside the option's named values."""
    items = []
    for opt in model_spec(cg).options:
        value, written = drawn.model.options[opt.name], cg.model.options[opt.name]
        choices = list(opt.values)
        for v in (written, value):
            if not opt.multi and v not in choices:
                choices.insert(0, v)
        items.append({"name": opt.name, "multi": opt.multi, "choices": choices, "doc": opt.doc,
                      "value": list(value) if opt.multi else value,
                      "graph": list(written) if opt.multi else written})
    return items
