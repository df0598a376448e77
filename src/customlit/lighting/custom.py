"""``lighting: {model: custom}``: a lighting model whose per-pixel setup, per-light and indirect
functions are written in the graph, in the shading subset, and wrapped in the shared light loop.

A built-in model is a library module defining ``CL_ModelData``, ``CL_ModelSetup``,
``CL_ModelDirect`` and ``CL_ModelIndirect`` (``lightloop.hlsl``'s header). A custom model gets
the same four, generated: each calls the graph's function with the ports and inputs its body
reads. ``lightloop.hlsl`` is used unchanged, so a custom model has every shadow, light-layer,
Forward+, SSAO and micro-shadow path, and exactly the keyword lines of ``lit``.

The graph sees its functions as plain functions with named parameters:

* the surface: every master port by name, the shared ones (``BaseColor``, ``Alpha``, ...,
  :func:`shared_ports`) and those ``ports:`` declares; ``BaseColor`` arrives premultiplied by
  ``Alpha`` under ``blend: premultiply``, as every built-in model scales its diffuse albedo;
* the setup function's outputs (in ``light`` and ``indirect``);
* the inputs of :data:`INPUTS` for that function (``light``, ``N``, ``V``, ...).

Only the names a body reads become parameters, so the generated include stays readable and
the signature never depends on YAML key order.
"""

from __future__ import annotations

import copy
import dataclasses
from dataclasses import dataclass

from customlit.errors import CustomLitError, SourcePos
from customlit.graph.schema import Graph
from customlit.lang import ast as A
from customlit.lang.types import Ty
from customlit.lighting.models import MODELS, PortSpec


def shared_ports() -> tuple[PortSpec, ...]:
    """The ports every custom model has: the registry's ``custom`` entry's (the shared ones of every
    lit model), so a port added to every model there reaches custom models too."""
    return MODELS["custom"].ports


#: What each function may read beside the ports (and, for light and indirect, the setup outputs):
#: name -> (type, the expression the generated wrapper passes, what it is).
INPUTS: dict[str, dict[str, tuple[str, str, str]]] = {
    "setup": {
        "N": ("half3", "inputData.normalWS", "world-space unit normal (normal map applied)"),
        "V": ("half3", "inputData.viewDirectionWS", "world-space unit vector towards the camera"),
        "positionWS": ("float3", "inputData.positionWS", "world-space position"),
        "screenUV": ("float2", "inputData.normalizedScreenSpaceUV", "normalised screen-space UV"),
        "tangentToWorld": ("half3x3", "inputData.tangentToWorld", "rows: tangent, bitangent, normal"),
    },
    "light": {
        "light": ("Light", "light", "URP's Light: direction (to the light), color, distanceAttenuation, "
                                     "shadowAttenuation; SSAO and the micro shadow are already in color "
                                     "and shadowAttenuation"),
        "N": ("half3", "inputData.normalWS", "world-space unit normal"),
        "V": ("half3", "inputData.viewDirectionWS", "world-space unit vector towards the camera"),
        "positionWS": ("float3", "inputData.positionWS", "world-space position"),
        "tangentToWorld": ("half3x3", "inputData.tangentToWorld", "rows: tangent, bitangent, normal"),
    },
    "indirect": {
        "bakedGI": ("half3", "inputData.bakedGI", "baked diffuse irradiance: lightmap, probes or SH at N"),
        "occlusion": ("half", "occlusion",
                      "ambient occlusion for indirect light: Occlusion, or min(Occlusion, SSAO) under SSAO"),
        "N": ("half3", "inputData.normalWS", "world-space unit normal"),
        "V": ("half3", "inputData.viewDirectionWS", "world-space unit vector towards the camera"),
        "positionWS": ("float3", "inputData.positionWS", "world-space position"),
        "screenUV": ("float2", "inputData.normalizedScreenSpaceUV",
                     "normalised screen-space UV (GlossyEnvironmentReflection's last argument)"),
        "tangentToWorld": ("half3x3", "inputData.tangentToWorld", "rows: tangent, bitangent, normal"),
    },
}
#: What each function returns; the generated wrapper's name.
RETURNS = {"setup": "void", "light": "half3", "indirect": "half3"}
FUNCTION_NAMES = {"setup": "CL_CustomSetup", "light": "CL_CustomLight", "indirect": "CL_CustomIndirect"}


@dataclass(frozen=True)
class CustomBody:
    """One of the graph's functions: its body text where it sits in the YAML."""

    kind: str  # setup | light | indirect
    text: str
    pos: SourcePos  # where the text starts
    block: bool  # a YAML block scalar (positions inside it keep their columns)
    key_pos: SourcePos  # the section's key, for errors about the whole function
    outputs: tuple[tuple[str, Ty, SourcePos], ...] = ()  # setup only


@dataclass(frozen=True)
class CustomLighting:
    """The lighting functions a ``model: custom`` graph supplies, with the ports it declares."""

    ports: tuple[PortSpec, ...]  # declared by the graph, after the shared ones
    port_pos: tuple[tuple[str, SourcePos], ...]
    setup: CustomBody | None
    light: CustomBody
    indirect: CustomBody
    pos: SourcePos

    def bodies(self) -> list[CustomBody]:
        return [b for b in (self.setup, self.light, self.indirect) if b is not None]

    @property
    def outputs(self) -> tuple[tuple[str, Ty, SourcePos], ...]:
        return self.setup.outputs if self.setup is not None else ()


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


# ---- The model module --------------------------------------------------------------------


def _params(kind: str, custom: CustomLighting, spec) -> list[tuple[str, str, str]]:
    """Every name the function may read: (type, name, the wrapper's argument), in signature order."""
    out = [(str(p.type), p.name, "s.BaseColor * CL_PremultiplyDiffuse(s.Alpha)" if p.name == "BaseColor"
            else f"s.{p.name}") for p in spec.ports]
    if kind != "setup":
        out += [(str(ty), name, f"m.{name}") for name, ty, _pos in custom.outputs]
    out += [(ty, name, arg) for name, (ty, arg, _doc) in INPUTS[kind].items()]
    return out


def _signature(kind: str, params: list[tuple[str, str, str]], outputs) -> str:
    parts = [f"{ty} {name}" for ty, name, _arg in params]
    parts += [f"out {ty} {name}" for name, ty, _pos in outputs]
    return f"{RETURNS[kind]} {FUNCTION_NAMES[kind]}({', '.join(parts)})"


def _stub(kind: str) -> str:
    return "{ }" if kind == "setup" else "{ return half3(0.0, 0.0, 0.0); }"


def _parse_body(body: CustomBody) -> list[A.Stmt]:
    from customlit.lang.parser import parse_body, string_origin

    return parse_body(body.text, string_origin(body.pos, body.block))


def _function(body: CustomBody, params, outputs, stmts: list[A.Stmt]) -> A.FuncDef:
    """The graph's function: a signature parsed from generated text, with the graph's statements
    (which keep their YAML positions) as its body."""
    from customlit.lang.parser import parse_module

    mod = parse_module(_signature(body.kind, params, outputs) + " " + _stub(body.kind) + "\n", "<custom lighting>")
    f = mod.items[0]
    for p in f.params:
        p.pos = body.key_pos
    f.pos = body.key_pos
    f.body = A.Block(body.pos, stmts)
    return f


def _names_read(stmts: list[A.Stmt]) -> set[str]:
    from customlit.ir.specialize import _stmt_exprs
    from customlit.ir.values import walk

    names: set[str] = set()
    for s in stmts:
        for e in _stmt_exprs(s):
            names |= {n.name for n in walk(e) if isinstance(n, A.Var)}
    return names


def _check_body(body: CustomBody, params, outputs, program) -> list[A.Stmt]:
    """Type-check a body against every name it could read; returns its statements, unchecked, for
    the function that keeps only the names it does read."""
    from customlit.lang.checker import Checker, _returns
    from customlit.nodes.custom_function import _assigns

    stmts = _parse_body(body)
    names = {name for _ty, name, _arg in params} | {name for name, _ty, _pos in outputs}
    for s in stmts:  # GLSL refuses a local that redeclares a parameter in the function's own scope
        if isinstance(s, A.Decl):
            for n in s.names:
                if n in names:
                    raise CustomLitError(f"'{n}' is an input of the {body.kind} function", s.pos,
                                         "give the local another name")
    if RETURNS[body.kind] != "void" and not _returns(stmts):
        raise CustomLitError(f"the {body.kind} function must return a half3 on every path", body.pos,
                             "end its body with 'return ...;'")
    full = _function(body, params, outputs, copy.deepcopy(stmts))
    checker = Checker(program.overlay())  # a scratch overlay: this signature is not the one kept
    fns = checker.program.functions
    fns[full.name] = [*fns.get(full.name, ()), full]
    try:
        checker.check_function(full)
    except CustomLitError as exc:
        raise _with_hint(exc, body.kind) from None
    for name, _ty, _pos in outputs:
        if not _assigns(stmts, name):
            raise CustomLitError(f"the setup body never assigns output '{name}'", body.pos, f"add '{name} = ...;'")
    return stmts


def _with_hint(exc: CustomLitError, kind: str) -> CustomLitError:
    """Say why a graph builtin (uv0, time...) is unknown in a lighting function: the functions run
    in the light loop, after the surface, and see only what their ports pass them."""
    from customlit.nodes.library import BUILTINS

    name = exc.message[len("undefined name '"):-1] if exc.message.startswith("undefined name '") else None
    if name in BUILTINS and exc.hint is None:
        return CustomLitError(exc.message, exc.pos, f"the {kind} function sees the ports, not the graph's builtins: "
                              f"declare a port under ports:, connect {name} to it under inputs:, read the port")
    others = [k for k, inputs in INPUTS.items() if k != kind and name in inputs]
    if others and name not in INPUTS[kind] and exc.hint is None:
        return CustomLitError(exc.message, exc.pos, f"'{name}' is an input of the {' and '.join(others)} function; "
                              f"the {kind} function's inputs are {', '.join(INPUTS[kind])}")
    return exc


def custom_module(custom: CustomLighting, spec, program) -> A.Module:
    """``CL_ModelData`` and the model interface the light loop calls, wrapping the graph's
    functions; checked against ``program`` (the library and the graph's properties)."""
    from customlit.lang.checker import Checker
    from customlit.lang.parser import parse_module

    for name, pos in custom.port_pos + tuple((n, p) for n, _t, p in custom.outputs):
        if name in program.globals or name in program.functions or name in program.structs:
            raise CustomLitError(f"'{name}' is already a name of the URP library", pos, "give it another name")
    fields = [f"    {ty} {name};" for name, ty, _pos in custom.outputs] or \
        ["    half unused;  // GLSL has no empty structs"]
    setup_call = ["    m.unused = 0.0;"]
    functions: list[A.FuncDef] = []
    calls: dict[str, str] = {}
    for body in custom.bodies():
        params = _params(body.kind, custom, spec)
        outputs = custom.outputs if body.kind == "setup" else ()
        stmts = _check_body(body, params, outputs, program)
        read = _names_read(stmts)
        kept = [p for p in params if p[1] in read]
        functions.append(_function(body, kept, outputs, stmts))
        args = [arg for _ty, _name, arg in kept] + [f"m.{name}" for name, _ty, _pos in outputs]
        calls[body.kind] = f"{FUNCTION_NAMES[body.kind]}({', '.join(args)})"
    if custom.setup is not None:
        setup_call = [f"    {calls['setup']};"]
    text = "\n".join([
        "struct CL_ModelData", "{", *fields, "};", "",
        "CL_ModelData CL_ModelSetup(CustomLitSurface s, InputData inputData)", "{", "    CL_ModelData m;",
        *setup_call, "    return m;", "}", "",
        "half3 CL_ModelDirect(CL_ModelData m, CustomLitSurface s, Light light, InputData inputData)", "{",
        f"    return {calls['light']};", "}", "",
        "half3 CL_ModelIndirect(CL_ModelData m, CustomLitSurface s, InputData inputData, half occlusion)", "{",
        f"    return {calls['indirect']};", "}", ""])
    wrappers = parse_module(text, "<custom lighting>")
    # The struct first, then the graph's functions, then the interface that calls them.
    module = A.Module("custom lighting (graph)", [wrappers.items[0], *functions, *wrappers.items[1:]])
    Checker(program).add_module(module)
    return module


def add_custom_modules(model, program, library: dict[str, A.Module], fixed: dict[str, bool]) -> None:
    """Append the graph's model module and the light loop to a library checked up to common.hlsl."""
    from customlit.ir.specialize import specialize_module
    from customlit.lang.checker import Checker
    from customlit.lang.parser import load_library_module

    library["custom"] = custom_module(model.custom, model.spec, program)
    loop = specialize_module(load_library_module("customlit.lighting", "lightloop.hlsl"), fixed)
    Checker(program).add_module(loop)
    library["lightloop.hlsl"] = loop


def custom_names(library: dict[str, A.Module]) -> set[str]:
    """Every name the custom model's functions read (its properties and their _TexelSize)."""
    from customlit.lang.tree import var_refs

    mod = library.get("custom")
    if mod is None:
        return set()
    return {name for item in mod.items if isinstance(item, A.FuncDef) for name, _kind in var_refs(item)}


def graph_functions(library: dict[str, A.Module]) -> list[A.FuncDef]:
    """The functions a custom model's graph wrote (their statements keep YAML positions), for
    ``check`` to point a compiler error at the body line it came from."""
    mod = library.get("custom")
    return [f for f in (mod.items if mod is not None else ()) if isinstance(f, A.FuncDef)
            and f.name in FUNCTION_NAMES.values()]


def describe() -> str:
    """The functions' documented inputs, for ``customlit schema``."""
    lines = []
    for kind, inputs in INPUTS.items():
        ret = RETURNS[kind]
        lines.append(f"    {kind}: {ret} {FUNCTION_NAMES[kind]}(ports..., "
                     + ("" if kind == "setup" else "setup outputs..., ")
                     + ", ".join(f"{ty} {name}" for name, (ty, _a, _d) in inputs.items())
                     + (", out outputs..." if kind == "setup" else "") + ")")
    return "\n".join(lines)


__all__ = ["CustomLighting", "CustomBody", "custom_spec", "custom_module", "add_custom_modules", "custom_names",
           "shared_ports", "INPUTS"]
