"""The lighting library a graph is built against: the shipped model modules, specialised for
the model's options and the profile, with the generated surface, feature and texture modules,
type-checked once per model, options and profile and shared (in the process and on disk).

The IR builder (``ir/build.py``) overlays each graph's own names on the checked program this
module hands out; nothing here reads a graph.
"""

from __future__ import annotations

import dataclasses
import functools
import pickle
import re
from importlib import resources

from customlit.defs.features import feature_properties
from customlit.defs.models import MODELS, ModelSpec, option_ports
from customlit.defs.urp import URPProfile
from customlit.ir.specialize import specialize_module
from customlit.lang import ast as A
from customlit.lang.checker import Checker, Program
from customlit.lang.diskcache import cached
from customlit.lang.parser import library_source, load_library_module, parse_cached, parse_module
from customlit.lang.tree import clone, freeze
from customlit.lang.types import FLOAT
from customlit.models import PACKAGE as MODELS_PACKAGE
from customlit.models import shown_path
from customlit.models.resolve import ResolvedModel


def surface_module(spec: ModelSpec) -> A.Module:
    """``struct CustomLitSurface`` with the model's ports, and the accessor the light loop uses."""
    fields = [A.Field(p.type, p.name) for p in spec.ports]
    items: list = [A.StructDef(None, "CustomLitSurface", fields)]
    normal = "s.NormalTS" if spec.port("NormalTS") else "float3(0.0, 0.0, 1.0)"
    items += load_text_module(f"half3 CL_SurfaceNormalTS(CustomLitSurface s) {{ return {normal}; }}\n",
                              "<generated>").items
    return A.Module("<surface>", items)


@functools.lru_cache(maxsize=32)
def _text_module(text: str, name: str) -> A.Module:
    """A generated module's frozen parse, kept like the shipped ones (in the process and on disk)."""
    return cached("module", name + "\0" + text, lambda: freeze(parse_module(text, name)))


def load_text_module(text: str, name: str) -> A.Module:
    return clone(_text_module(text, name))


def feature_module() -> A.Module:
    """Declarations of the properties feature keywords read, so every branch type-checks."""
    items = [A.UniformDecl(None, FLOAT, p.name) for p in feature_properties()]
    return A.Module("<features>", items)


def texture_module(model: ResolvedModel) -> A.Module:
    """``TEXTURE2D``/``SAMPLER`` globals for the model's data textures, so the model code that
    samples them type-checks. The URP target declares them in the .shader's material block
    (with the property); GLSL prints this module as the ``uniform sampler2D`` it binds."""
    # NAME_TexelSize (1/w, 1/h, w, h), which Unity sets for every texture property, lets the model
    # put its table's end samples exactly on the ends of the coordinate range.
    text = "".join(f"TEXTURE2D({t.name});\nSAMPLER(sampler{t.name});\nuniform float4 {t.name}_TexelSize;\n"
                   for t in model.textures())
    return load_text_module(text, "<model textures>") if text else A.Module("<model textures>", [])


def library_modules(model: ResolvedModel, profile: URPProfile) -> dict[str, A.Module]:
    """Specialised, unchecked modules in dependency order: runtime, features, textures, surface,
    model..."""
    fixed = model.fixed_symbols(profile)
    mods = {"runtime": specialize_module(load_library_module("customlit.runtime", "preview.hlsl"), fixed),
            "features": feature_module(),
            "textures": texture_module(model),
            "surface": surface_module(model.spec)}
    for name in model.spec.modules:
        mods[name] = specialize_module(_model_module(model, name), fixed)
    return mods


#: Modules every model shares: they keep their own declarations whatever the model's precision.
_SHARED_MODULES = ("common.hlsl", "lightloop.hlsl")
_FLOAT_TYPE = re.compile(r"\bfloat(?=[1-4](?:x[1-4])?\b|\b)")


def module_package(spec: ModelSpec, name: str) -> str:
    """Where a model's module is read from: the shared modules from ``models/``, the model's own
    from its folder (``ModelSpec.package``)."""
    return MODELS_PACKAGE if name in _SHARED_MODULES else spec.package


def _model_module(model: ResolvedModel, name: str) -> A.Module:
    """A lighting module as the model's options declare it: with ``precision: half`` every float
    type the model's own module names becomes half (what a mobile author's half model is), so the
    types, the checker's conversions and the printed HLSL all say half."""
    package = module_package(model.spec, name)
    shown = shown_path(package, name)
    if model.options.get("precision") != "half" or name in _SHARED_MODULES:
        return load_library_module(package, name, shown)

    path, text = library_source(package, name, shown)
    return clone(parse_cached(_FLOAT_TYPE.sub("half", text), path))


@functools.lru_cache(maxsize=16)
def _checked_library(model_name: str, options_key: tuple, profile: URPProfile,
                     extra_ports: tuple = ()) -> tuple[Program, dict[str, A.Module]]:
    """``extra_ports``: the ports a custom model's graph declares (its surface struct has them)."""
    spec = option_ports(MODELS[model_name], dict(options_key))
    if extra_ports:
        spec = dataclasses.replace(spec, ports=spec.ports + extra_ports)
    model = ResolvedModel(spec, dict(options_key))

    def build() -> tuple[Program, dict[str, A.Module]]:
        checker = Checker()
        mods = library_modules(model, profile)
        for m in mods.values():
            checker.add_module(m)
        program = checker.program.freeze()
        # Handed out as the disk cache would hand it out (a round trip through pickle), so the
        # first build on a machine shares exactly what every later one loads.
        return pickle.loads(pickle.dumps((program, {name: m for name, m in zip(mods, program.modules, strict=True)}),
                                         protocol=pickle.HIGHEST_PROTOCOL))


    # Checking the library was a third of a cold build; the checked, frozen program is a pure
    # function of what _library_key names, so the disk cache keeps it like the parses.
    key = _library_key(spec, options_key, profile)
    return build() if key is None else cached("checked", key, build)


#: Sources besides the library texts whose code decides what a checked library holds (the
#: disk cache's own key adds the AST, parser, grammar and types).
_CHECKER_SOURCES = (("customlit.lang", "checker.py"), ("customlit.lang", "builtins.py"),
                    ("customlit.ir", "specialize.py"), ("customlit.ir", "library.py"),
                    ("customlit.defs", "features.py"), ("customlit.models", "resolve.py"),
                    ("customlit.defs", "models.py"), ("customlit.defs", "urp.py"),
                    ("customlit.defs", "nodes.py"))


def _library_key(spec: ModelSpec, options_key: tuple, profile: URPProfile) -> str | None:
    """Everything a checked library depends on, as text: the spec (ports, modules, options,
    textures), the options and profile, the library modules' sources and the checker's code.
    None for a model whose modules are not all shipped files (a test's model): not cached."""
    try:
        parts = [repr(spec), repr(options_key), profile.name, library_source("customlit.runtime", "preview.hlsl")[1]]
        parts += [library_source(module_package(spec, name), name)[1] for name in spec.modules]
        parts += [resources.files(package).joinpath(name).read_text(encoding="utf-8")
                  for package, name in _CHECKER_SOURCES]
    except OSError:
        return None
    return "\0".join(parts)


def checked_library(model: ResolvedModel, profile: URPProfile) -> tuple[Program, dict[str, A.Module]]:
    """The type-checked library for a model, cached and shared: a build checks it once per
    model/profile, and every graph gets an overlay of the frozen program for its own names."""
    key = tuple(sorted(model.options.items()))
    extra = model.custom.ports if model.custom is not None else ()
    program, mods = _checked_library(model.spec.name, key, profile, extra)
    return program.overlay(), dict(mods)
