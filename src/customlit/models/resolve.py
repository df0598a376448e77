"""A graph's ``lighting:`` block resolved against the model registry: the model, its option values,
and the compile-time symbols those values define.

Options never become runtime branches: each value defines ``CL_<MODEL>_<OPTION>_<VALUE>`` and the
specialisation pass decides every ``#if`` on them before printing. Resolution lives beside the
model registry so that a model, its options and what they mean to the library are read in one
folder; the URP profile's own symbols (``CL_URP17`` ...) come from the profile record in
``defs/urp.py``.
"""

from __future__ import annotations

import dataclasses
import re
from dataclasses import dataclass, field

from customlit.defs.custom_model import CustomLighting, shared_ports
from customlit.defs.models import MODELS, ModelSpec, OptionSpec, option_ports
from customlit.defs.urp import URPProfile, profile_symbols
from customlit.errors import CustomLitError, SourcePos, did_you_mean
from customlit.graph.schema import Graph
from customlit.models.textures import used_textures


def custom_of(graph: Graph) -> CustomLighting:
    """The graph's custom lighting, as the loader read it."""
    if graph.lighting.custom is None:  # a Graph made in code rather than loaded
        raise CustomLitError("lighting: {model: custom} has no functions", graph.lighting.pos,
                             "load the graph with customlit.graph.loader, which reads them")
    return graph.lighting.custom


def custom_spec(graph: Graph, custom: CustomLighting):
    """The graph's own :class:`ModelSpec`: the shared ports and the declared ones. Its title names
    the include after the graph (``CustomToonLighting.hlsl``), since each custom graph has its own."""
    return dataclasses.replace(MODELS["custom"], title=f"Custom{graph.name}", ports=shared_ports() + custom.ports)


@dataclass(frozen=True)
class ResolvedModel:
    spec: ModelSpec
    options: dict[str, object]
    #: model: custom: the graph's lighting functions (defs/custom_model.py); None for built-in models.
    custom: CustomLighting | None = field(default=None, compare=False)

    def symbols(self) -> dict[str, bool]:
        """The model's own compile-time symbols: its main-light term, and every option symbol,
        true for the chosen values and false for the others (so no option ``#if`` survives)."""
        fixed = {"CL_MODEL_MAIN_LIGHT_TERM": self.spec.main_light_term}
        extra = self.spec.additional_light_term
        fixed["CL_MODEL_ADDITIONAL_LIGHT_TERM"] = extra is not None and self.options.get(extra[0]) == extra[1]
        for opt in self.spec.options:
            for sym in opt.all_symbols(self.spec.name):
                fixed[sym] = False
            for sym in opt.symbols(self.spec.name, self.options[opt.name]):
                fixed[sym] = True
        return fixed

    def fixed_symbols(self, profile: URPProfile) -> dict[str, bool]:
        """Everything the specialisation pass decides for this model under a URP profile."""
        return {**profile_symbols(profile), **self.symbols()}

    def textures(self) -> list:
        """The model's data textures these options use (``ModelSpec.textures`` whose ``when`` holds)."""
        return used_textures(self.spec, self.options, self.symbols())

    @property
    def option_tag(self) -> str:
        """A file-name suffix naming the non-default options ('' for the defaults)."""
        parts = []
        for opt in self.spec.options:
            value = self.options[opt.name]
            if value != opt.default:
                text = "+".join(value) if isinstance(value, tuple) else str(value)
                parts.append(f"{opt.name}-{text}")
        return ("_" + "_".join(parts)) if parts else ""


def _option_value(opt: OptionSpec, raw, pos: SourcePos):
    if opt.multi:
        items = raw if isinstance(raw, list) else [raw]
        for it in items:
            if it not in opt.values:
                raise CustomLitError(f"option '{opt.name}' has no value {it!r}", pos,
                                     did_you_mean(str(it), opt.values) or f"choose from {', '.join(opt.values)}")
        if not items:
            raise CustomLitError(f"option '{opt.name}' needs at least one of {', '.join(opt.values)}", pos)
        return tuple(v for v in opt.values if v in items)
    if isinstance(raw, int) and not isinstance(raw, bool):
        raw = str(raw)  # YAML reads `lut: 64` as a number
    if raw not in opt.values and opt.pattern and isinstance(raw, str):
        if re.fullmatch(opt.pattern, raw):
            return raw
        raise CustomLitError(f"option '{opt.name}' must be one of {', '.join(opt.values)} or match "
                             f"{opt.pattern}, not {raw!r}", pos, did_you_mean(raw, opt.values))
    if raw not in opt.values:
        raise CustomLitError(f"option '{opt.name}' must be one of {', '.join(opt.values)}, not {raw!r}", pos,
                             did_you_mean(str(raw), opt.values))
    return raw


def resolve_model(graph: Graph) -> ResolvedModel:
    lit = graph.lighting
    spec = MODELS.get(lit.model)
    if spec is None:
        raise CustomLitError(f"unknown lighting model '{lit.model}'", lit.pos,
                             did_you_mean(lit.model, MODELS) or f"models: {', '.join(sorted(MODELS))}")
    if spec.name == "custom":  # its own ports and functions, from the graph (it has no options)
        custom = custom_of(graph)
        return ResolvedModel(custom_spec(graph, custom), {}, custom)
    options: dict[str, object] = {}
    known = {o.name: o for o in spec.options}
    for name, raw in lit.options.items():
        if name not in known:
            hint = did_you_mean(name, known) or (
                f"'{spec.name}' options: {', '.join(known)}" if known else f"'{spec.name}' has no options")
            raise CustomLitError(f"unknown option '{name}' for lighting model '{spec.name}'",
                                 lit.option_pos.get(name, lit.pos), hint)
        options[name] = _option_value(known[name], raw, lit.option_pos.get(name + ".value", lit.pos))
    for o in spec.options:
        options.setdefault(o.name, o.default)
    ordered = {o.name: options[o.name] for o in spec.options}  # spec order, not YAML's
    return ResolvedModel(option_ports(spec, ordered), ordered)
