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

from customlit.defs.custom_model import FUNCTION_NAMES, INPUTS, RETURNS, CustomBody, CustomLighting
from customlit.defs.nodes import BUILTINS
from customlit.errors import CustomLitError
from customlit.ir.specialize import specialize_module
from customlit.ir.values import walk
from customlit.lang import ast as A
from customlit.lang.checker import Checker
from customlit.lang.parser import load_library_module, parse_body, parse_module, string_origin
from customlit.lang.tree import always_returns, assigns, clone, stmt_exprs, var_refs
from customlit.models import PACKAGE as MODELS_PACKAGE
from customlit.models import shown_path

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
    return parse_body(body.text, string_origin(body.pos, body.block))


def _function(body: CustomBody, params, outputs, stmts: list[A.Stmt]) -> A.FuncDef:
    """The graph's function: a signature parsed from generated text, with the graph's statements
    (which keep their YAML positions) as its body."""

    mod = parse_module(_signature(body.kind, params, outputs) + " " + _stub(body.kind) + "\n", "<custom lighting>")
    f = mod.items[0]
    for p in f.params:
        p.pos = body.key_pos
    f.pos = body.key_pos
    f.body = A.Block(body.pos, stmts)
    return f


def _names_read(stmts: list[A.Stmt]) -> set[str]:
    names: set[str] = set()
    for s in stmts:
        for e in stmt_exprs(s):
            names |= {n.name for n in walk(e) if isinstance(n, A.Var)}
    return names


def _check_body(body: CustomBody, params, outputs, program) -> list[A.Stmt]:
    """Type-check a body against every name it could read; returns its statements, unchecked, for
    the function that keeps only the names it does read."""

    stmts = _parse_body(body)
    names = {name for _ty, name, _arg in params} | {name for name, _ty, _pos in outputs}
    for s in stmts:  # GLSL refuses a local that redeclares a parameter in the function's own scope
        if isinstance(s, A.Decl):
            for n in s.names:
                if n in names:
                    raise CustomLitError(f"'{n}' is an input of the {body.kind} function", s.pos,
                                         "give the local another name")
    if RETURNS[body.kind] != "void" and not always_returns(stmts):
        raise CustomLitError(f"the {body.kind} function must return a half3 on every path", body.pos,
                             "end its body with 'return ...;'")
    full = _function(body, params, outputs, clone(stmts))
    checker = Checker(program.overlay())  # a scratch overlay: this signature is not the one kept
    fns = checker.program.functions
    fns[full.name] = [*fns.get(full.name, ()), full]
    try:
        checker.check_function(full)
    except CustomLitError as exc:
        raise _with_hint(exc, body.kind) from None
    for name, _ty, _pos in outputs:
        if not assigns(stmts, name):
            raise CustomLitError(f"the setup body never assigns output '{name}'", body.pos, f"add '{name} = ...;'")
    return stmts


def _with_hint(exc: CustomLitError, kind: str) -> CustomLitError:
    """Say why a graph builtin (uv0, time...) is unknown in a lighting function: the functions run
    in the light loop, after the surface, and see only what their ports pass them."""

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

    library["custom"] = custom_module(model.custom, model.spec, program)
    shown = shown_path(MODELS_PACKAGE, "lightloop.hlsl")
    loop = specialize_module(load_library_module(MODELS_PACKAGE, "lightloop.hlsl", shown), fixed)
    Checker(program).add_module(loop)
    library["lightloop.hlsl"] = loop


def custom_names(library: dict[str, A.Module]) -> set[str]:
    """Every name the custom model's functions read (its properties and their _TexelSize)."""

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


__all__ = ["custom_module", "add_custom_modules", "custom_names", "graph_functions", "describe"]
