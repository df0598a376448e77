"""CustomFunction: a function written in HLSL syntax (the shading subset) whose outputs are the
out parameters its body assigns. Its signature was read by ``graph/params.py``; here the body is
parsed and checked, and the node becomes one call statement plus one value per output."""

from __future__ import annotations

from customlit.defs.nodes import NodeSpec
from customlit.errors import CustomLitError
from customlit.graph.schema import Node
from customlit.ir.values import Value, value_var
from customlit.lang import ast as A
from customlit.lang.checker import Checker
from customlit.lang.parser import parse_body, string_origin
from customlit.lang.tree import assigns
from customlit.lang.truncation import body_truncations
from customlit.lang.types import Ty
from customlit.nodes.registry import BuildContext, node_builder


@node_builder("CustomFunction")
def build_custom_function(ctx: BuildContext, node: Node, spec: NodeSpec) -> None:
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
    call = A.Call(node.pos, func.name, args + [value_var(v) for v in out_vals])
    call.target = "function"
    call.ty = Ty("void")
    cv = ctx.new_value(f"{node.id}_call", None, Ty("void"), node.pos)
    cv.call = call
    cv.outputs = [v.name for v in out_vals]
    for v in out_vals:
        v.owner = cv.name
    # Out locals must come before the call in evaluation order.
    ctx.move_to_end([*out_vals, cv])


