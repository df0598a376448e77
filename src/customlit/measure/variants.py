"""The smallest graph a model and option set compile from: what every instrument measures, so a
model's numbers depend on its options only (ports come from the probe's samples or the kernels'
uniforms, never from a sample graph's node network)."""

from __future__ import annotations

from customlit.compile.pipeline import CompiledGraph, compile_graph
from customlit.defs.urp import PREVIEW_PROFILE
from customlit.graph.loader import load_graph_text

#: The profile every instrument compiles for (the probe's).
PROFILE = PREVIEW_PROFILE


def option_text(options: dict) -> str:
    """``options`` as a YAML flow mapping (a multi option such as hair's lobes as a list)."""
    return "{" + ", ".join(f"{k}: [{', '.join(v)}]" if isinstance(v, (list, tuple)) else f"{k}: {v}"
                           for k, v in options.items()) + "}"


def model_graph_text(model: str, options: dict | None = None, extra: str = "") -> str:
    """The graph's YAML: ``extra`` adds top-level sections (keywords, inputs)."""
    name = "".join(part.title() for part in model.split("_"))
    lighting = f"{{model: {model}, options: {option_text(options)}}}" if options else f"{{model: {model}}}"
    return f"customlit: 1\nshader: CustomLit/{name}Bench\nlighting: {lighting}\n{extra}"


def model_graph(model: str, options: dict | None = None, extra: str = "") -> CompiledGraph:
    """``model`` with ``options`` (its defaults for the rest), compiled for :data:`PROFILE`."""
    return compile_graph(load_graph_text(model_graph_text(model, options, extra), f"<{model}-bench>"), PROFILE)
