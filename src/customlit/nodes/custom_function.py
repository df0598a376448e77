"""CustomFunction: a function written in HLSL syntax (the shading subset) whose outputs are the
out parameters its body assigns. Its signature was read by ``graph/params.py``; here the body is
parsed and checked, and the node becomes one call statement plus one value per output."""

from __future__ import annotations

from customlit.defs.nodes import NodeSpec
from customlit.errors import CustomLitError, did_you_mean
from customlit.graph.schema import Node
from customlit.ir.values import Value, value_var
from customlit.lang import ast as A
from customlit.lang.checker import Checker
from customlit.lang.parser import parse_body, string_origin
from customlit.lang.tree import assigns
from customlit.lang.truncation import body_truncations
from customlit.lang.types import Ty
from customlit.nodes.hlsl_file import file_function
from customlit.nodes.registry import BuildContext, node_builder


@node_builder("CustomFunction")
def build_custom_function(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
    if "file" in node.params or "function" in node.params:
        build_file_function(ctx, node)
        return
    if "body" not in node.params:
        raise CustomLitError(f"CustomFunction node '{node.id}' is missing 'body'", node.pos,
                             "e.g. body: 'Out = X;' (or file: lib/name.hlsl and function: Name)")
    fname = node.params["name"].value if "name" in node.params else node.id
    params: list[A.Param] = []
    args: list[A.Expr] = []
    # graph/params.py sorted inputs and outputs by name: generated code never depends on YAML key order.
    for fp in node.params.get("inputs", ()):
        expr = ctx.edge(fp.value, None, f"input '{fp.name}'")
        ty = fp.type or expr.ty
        args.append(ctx.coerce(expr, ty, fp.value.pos, f"input '{fp.name}' of '{fname}'"))
        params.append(A.Param("in", ty, fp.name, fp.pos))
    outputs = node.params["outputs"]
    out_vals: list[Value] = []
    for fp in outputs:
        params.append(A.Param("out", fp.type, fp.name, fp.pos))
        ov = ctx.new_value(f"{node.id}_{fp.name}" if len(outputs) > 1 else node.id, None, fp.type, node.pos)
        out_vals.append(ov)
        ctx.set_output(node, fp.name, ov)
    body = node.params["body"]
    stmts = parse_body(body.text, string_origin(body.pos, body.block))
    func = A.FuncDef(node.pos, Ty("void"), "CF_" + fname, params, A.Block(body.pos, stmts))
    signature = (tuple((p.qual, str(p.type_)) for p in params), body.text)
    if func.name in ctx.functions:
        prev, prev_sig = ctx.functions[func.name]
        if prev_sig != signature:
            raise CustomLitError(f"two CustomFunction nodes define '{fname}' differently", node.pos,
                                 "give one of them another name")
    else:
        fc = Checker(ctx.program)
        fns = fc.program.functions  # the graph's overlay: the shared library is never edited
        fns[func.name] = [*fns.get(func.name, ()), func]
        fc.check_function(func)
        ctx.warnings.extend(body_truncations(func, f"CustomFunction '{fname}'"))
        for p in params:
            if p.qual == "out" and not assigns(stmts, p.name):
                raise CustomLitError(f"the body of '{fname}' never assigns output '{p.name}'", body.pos,
                                     f"add '{p.name} = ...;'")
        ctx.functions[func.name] = (func, signature)
    _call(ctx, node, func.name, args, out_vals)


def _call(ctx: BuildContext, node: Node, name: str, args: list[A.Expr], out_vals: list[Value]) -> None:
    """The node's call statement: ``name(args..., out values...)``, after the out locals."""
    call = A.Call(node.pos, name, args + [value_var(v) for v in out_vals])
    call.target = "function"
    call.ty = Ty("void")
    cv = ctx.new_value(f"{node.id}_call", None, Ty("void"), node.pos)
    cv.call = call
    cv.outputs = [v.name for v in out_vals]
    for v in out_vals:
        v.owner = cv.name
    # Out locals must come before the call in evaluation order.
    ctx.move_to_end([*out_vals, cv])


def build_file_function(ctx: BuildContext, node: Node) -> None:
    """``file:`` + ``function:``: the file's function called with the node's inputs for its in
    parameters and its outputs for its out parameters, matched by name (nodes/hlsl_file.py)."""
    for need, other in (("file", "function"), ("function", "file")):
        if need not in node.params:
            raise CustomLitError(f"CustomFunction node '{node.id}' has {other}: but no {need}:", node.params[other].pos,
                                 "give both: file: lib/name.hlsl and function: Name")
    if "body" in node.params:
        raise CustomLitError(f"CustomFunction node '{node.id}' has both body: and file:", node.params["body"].pos,
                             "keep one: the body, or the file's function")
    func = file_function(ctx, node.params["file"], node.params["function"])
    inputs = {fp.name: fp for fp in node.params.get("inputs", ())}
    outputs = {fp.name: fp for fp in node.params["outputs"]}
    args: list[A.Expr] = []
    out_vals: list[Value] = []
    where = f"function '{func.name}' ({func.pos})" if func.pos else f"function '{func.name}'"
    outs = [p.qual == "out" for p in func.params]
    if outs != sorted(outs):
        raise CustomLitError(f"{where} takes an in parameter after an out parameter", func.pos,
                             "put its out parameters last, as a CustomFunction's are")
    for p in func.params:
        if p.qual == "inout":
            raise CustomLitError(f"parameter '{p.name}' of {where} is inout", p.pos,
                                 "a CustomFunction's parameters are in (inputs) or out (outputs)")
        table, kind = (outputs, "output") if p.qual == "out" else (inputs, "input")
        fp = table.pop(p.name, None)
        if fp is None:
            raise CustomLitError(f"{where} takes {kind} '{p.name}' ({p.type_}), which node '{node.id}' lacks",
                                 node.params["function"].pos, f"add it under {kind}s: ({p.name}: ...)")
        if p.qual == "out":
            if fp.type != p.type_:
                raise CustomLitError(f"output '{p.name}' is declared {fp.type}, but {where} writes a {p.type_}",
                                     fp.pos, f"declare it {p.name}: {p.type_}")
            ov = ctx.new_value(f"{node.id}_{p.name}" if len(node.params["outputs"]) > 1 else node.id, None,
                               p.type_, node.pos)
            out_vals.append(ov)
            ctx.set_output(node, p.name, ov)
        else:
            expr = ctx.edge(fp.value, None, f"input '{p.name}'")
            args.append(ctx.coerce(expr, p.type_, fp.value.pos, f"input '{p.name}' of '{func.name}'"))
    for left in (inputs, outputs):
        for fp in left.values():
            raise CustomLitError(f"{where} has no parameter '{fp.name}'", fp.pos,
                                 did_you_mean(fp.name, [p.name for p in func.params]) or
                                 f"its parameters: {', '.join(p.name for p in func.params)}")
    _call(ctx, node, func.name, args, out_vals)
