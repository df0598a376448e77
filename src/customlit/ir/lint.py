"""Warnings about graphs that build but are probably not what their author meant.

They never fail a build on their own (``--werror`` makes them): an unused node may be work in
progress. Each one names the place and the likely fix, like an error does.
"""

from __future__ import annotations

from customlit.defs.models import ModelSpec
from customlit.defs.urp import pipeline_keywords
from customlit.errors import CustomLitWarning, SourcePos, did_you_mean
from customlit.graph.schema import Graph
from customlit.ir.custom_model import FUNCTION_NAMES
from customlit.ir.normal_maps import unpacked_textures
from customlit.ir.passes import called_functions, const_value, fold, live_values
from customlit.ir.values import SurfaceIR, walk
from customlit.lang import ast as A
from customlit.lang.tree import children, find_all, var_refs
from customlit.lang.truncation import body_truncations, truncated_cast, truncation_warning


def named_sampler_nodes(nodes: dict, used: set) -> set:
    """Positions of the SamplerState nodes a used sample names (they make no value of their own)."""
    refs = {getattr(n.params.get("sampler"), "ref", None) for n in nodes.values() if n.pos in used}
    return {n.pos for nid, n in nodes.items() if n.type == "SamplerState" and nid in refs}


def lint(graph: Graph, ir: SurfaceIR, spec: ModelSpec, feature_properties: set[str],
         model_functions: tuple[A.FuncDef, ...] = ()) -> list[CustomLitWarning]:
    """``model_functions``: the model's own code that the graph wrote (a custom model's functions
    read properties and test keywords, as CustomFunction bodies do)."""
    out: list[CustomLitWarning] = []
    live = live_values(ir.values, ir.ports)
    used_nodes = {v.pos for v in ir.values.values() if v.name in live}
    used_nodes |= named_sampler_nodes(graph.nodes, used_nodes)
    for nid, node in sorted(graph.nodes.items()):
        if node.pos not in used_nodes:
            out.append(CustomLitWarning(f"node '{nid}' is not used by any input of the lighting model", node.pos,
                                        "connect it or delete it"))
    if not spec.lit:
        for key, pos in sorted(graph.lighting.toggle_pos.items()):
            if key == "fog":  # an unlit pass keeps its fog line
                continue
            out.append(CustomLitWarning(f"lighting toggle '{key}' does nothing for the unlit model '{spec.name}'",
                                        pos, "an unlit pass declares no lighting keywords: delete it"))
    names: set[str] = {name for f in model_functions for name, _kind in var_refs(f)}
    trees = list(ir.ports.values())
    trees += [t for v in ir.values.values() if v.name in live for t in v.trees()]
    for t in trees:
        names |= {n.name for n in walk(t) if isinstance(n, A.Var)}
    # What the graph's functions the live values call read (a file's, a texture node's).
    live_list = [v for v in ir.values.values() if v.name in live]
    names |= {name for f in called_functions(ir.functions, live_list, list(ir.ports.values()))
              for name, _kind in var_refs(f)}
    for name, prop in sorted(graph.properties.items()):
        if name in feature_properties or prop.keyword:
            continue  # read by a keyword's code, or switches a keyword
        if prop.type == "gradient" and any(n.type == "SampleGradient" and n.params["gradient"].value == name
                                           for n in graph.nodes.values()):
            continue  # compiled into the node's code (its own unused-node warning covers a dead one)
        if not ({name, name + "_ST", name + "_TexelSize"} & names):
            out.append(CustomLitWarning(f"property '{name}' is not read by anything the shader computes", prop.pos,
                                        "use it in an input or delete it"))
    # What Keyword nodes test, sub-graphs' included: their values carry the branch conditions.
    keyword_nodes = {name for v in ir.values.values() for cond, _e in (v.select or ()) if cond is not None
                     for name in A.pp_names(cond)}
    for kw_name, kw in sorted(graph.keywords.items()):
        if kw_name in spec.feature_keywords:
            continue
        if not any(set(kw.unity_keywords) & pp_symbols(f.body) for f in (*ir.functions, *model_functions)) and \
                not set(kw.unity_keywords) & keyword_nodes:
            out.append(CustomLitWarning(f"keyword '{kw_name}' has no effect: no code tests it", kw.pos,
                                        f"branch on it with a Keyword node or #if defined({kw.unity_keywords[0]}) "
                                        "in a CustomFunction body or a custom model's function, or delete it"))
    out.extend(_custom_function_keywords(graph, [*ir.functions, *model_functions]))
    out.extend(w for f in model_functions for w in body_truncations(f, _model_function_name(f)))
    out.extend(_port_default_truncations(graph, ir))
    out.extend(_raw_normal_maps(graph, ir))
    out.extend(_integer_divisions([*trees, *ir.functions, *model_functions]))
    out.extend(_alpha_inputs(graph, ir))
    out.extend(_gated_port_defaults(graph, spec))
    out.extend(_ignored_options(graph, spec))
    out.extend(_filter_without_deep_scattering(graph, spec))
    for port in spec.ports:
        if port.range is None or port.name not in graph.inputs:
            continue
        value = const_value(fold(ir.ports[port.name]))  # fold builds new nodes
        lo, hi = port.range
        if value is not None and not all(lo <= float(x) <= hi for x in value):
            out.append(CustomLitWarning(
                f"input '{port.name}' is the constant {float(value[0]):g}, outside its range [{lo:g}, {hi:g}]",
                graph.inputs[port.name].pos, f"the '{spec.name}' model reads {port.name} in [{lo:g}, {hi:g}]"))
    return out


def _ignored_options(graph: Graph, spec: ModelSpec) -> list[CustomLitWarning]:
    """Options the graph names that another option's value makes the model ignore (``OptionSpec.ignores``):
    the author meant the ignored one to do something, and it does nothing."""
    out: list[CustomLitWarning] = []
    named = graph.lighting.options
    for opt in spec.options:
        for value, ignored in opt.ignores:
            if named.get(opt.name) != value:
                continue
            for name in ignored:
                if name in named:
                    out.append(CustomLitWarning(
                        f"option '{name}' has no effect with {opt.name}: {value}",
                        graph.lighting.option_pos.get(name, graph.lighting.pos),
                        f"delete it, or choose another '{opt.name}'"))
    return out


def _filter_without_deep_scattering(graph: Graph, spec: ModelSpec) -> list[CustomLitWarning]:
    """Skin's ``filter`` only shapes the deep-scattering read: a graph that names it but declares no
    ``_DEEP_SCATTERING`` keyword compiles that read out, so the filter does nothing."""
    if spec.name != "skin" or "filter" not in graph.lighting.options or "_DEEP_SCATTERING" in graph.keywords:
        return []
    return [CustomLitWarning("option 'filter' has no effect without the _DEEP_SCATTERING keyword",
                             graph.lighting.option_pos.get("filter", graph.lighting.pos),
                             "declare _DEEP_SCATTERING: {kind: shader_feature, scope: local, stage: fragment}, "
                             "or delete the option")]


def pp_symbols(stmt: A.Stmt) -> set[str]:
    """Symbols an ``#if`` anywhere in ``stmt`` tests."""
    found: set[str] = set()
    for s in find_all(stmt, A.PPIf):
        for cond, _body in s.branches:
            if cond is not None:
                found |= A.pp_names(cond)
    return found


def _custom_function_keywords(graph: Graph, functions: list[A.FuncDef]) -> list[CustomLitWarning]:
    """``#if defined(X)`` in a CustomFunction body where X is never defined by the material: an
    enum keyword's own name (Unity defines only its ``NAME_ENTRY`` keywords), or a near miss of a
    graph keyword that nothing else declares (a typo compiles, and the branch is dead)."""
    own = {k for kw in graph.keywords.values() for k in kw.unity_keywords}
    enums = {kw.name: kw for kw in graph.keywords.values() if kw.is_enum}
    out: list[CustomLitWarning] = []
    urp: dict[str, list[str]] | None = None
    for f in functions:
        for s in find_all(f.body, A.PPIf):
            for cond, _body in s.branches:
                for name in sorted(A.pp_names(cond) if cond is not None else ()):
                    if name in own:
                        continue
                    if name in enums:
                        entries = ", ".join(enums[name].unity_keywords)
                        out.append(CustomLitWarning(
                            f"'{name}' is an enum keyword: Unity never defines it, only its entries' keywords",
                            s.pos or f.pos, f"test one of {entries}"))
                        continue
                    urp = pipeline_keywords() if urp is None else urp
                    hint = did_you_mean(name, sorted(own)) if name not in urp else None
                    if hint:
                        out.append(CustomLitWarning(f"'{name}' is not a keyword this material declares", s.pos or f.pos,
                                                    hint))
    return out


def _model_function_name(f: A.FuncDef) -> str:
    kinds = {name: kind for kind, name in FUNCTION_NAMES.items()}
    return f"the {kinds.get(f.name, f.name)} function"


def _raw_samples(e: A.Expr, values: dict, memo: dict[str, set[str]]) -> set[str]:
    """Textures whose sample reaches ``e`` as it was read: not through an unpack call (UnpackNormal,
    UnpackNormalScale, CL_UnpackNormalRG...), nor through a CustomFunction, whose outputs have no
    expression to follow."""
    if isinstance(e, A.Call) and "Unpack" in e.name:
        return set()
    if isinstance(e, A.Call) and e.name in ("SAMPLE_TEXTURE2D", "SAMPLE_TEXTURE2D_LOD") and e.args \
            and isinstance(e.args[0], A.Var):
        return {e.args[0].name}
    if isinstance(e, A.Var) and e.name in values:
        if e.name not in memo:
            memo[e.name] = set()  # the IR is a DAG; this also stops any cycle
            v = values[e.name]
            memo[e.name] = _raw_samples(v.expr, values, memo) if v.expr is not None else set()
        return memo[e.name]
    found: set[str] = set()
    for c in children(e):
        found |= _raw_samples(c, values, memo)
    return found


def _raw_normal_maps(graph: Graph, ir: SurfaceIR) -> list[CustomLitWarning]:
    """A normal map sampled into NormalTS as stored: its 0..1 (or DXT5nm-swizzled) texels are not a
    tangent-space normal until unpacked. A texture is a normal map where its default is ``bump``
    or where the graph unpacks it somewhere (Unity then imports it as one)."""
    if "NormalTS" not in graph.inputs or "NormalTS" not in ir.ports:
        return []
    normal_maps = {name for name, p in graph.properties.items() if p.is_texture and p.default == "bump"}
    normal_maps |= unpacked_textures(ir.values, ir.ports, ir.functions)
    raw = sorted(_raw_samples(ir.ports["NormalTS"], ir.values, {}) & normal_maps)
    return [CustomLitWarning(f"input 'NormalTS' reads the normal map '{name}' without unpacking it",
                             graph.inputs["NormalTS"].pos,
                             "sample it with texture_type: normal, or pass the sample through an UnpackNormal or "
                             "UnpackNormalScale node (or call)") for name in raw]


def _int_constant(e: A.Expr) -> int | None:
    """The value of an integer expression made of literals only (``7``, ``-1``, ``(1 + 2) * 3``),
    with HLSL's truncating division; None for anything else."""
    if isinstance(e, A.IntLit) and e.ty is not None and e.ty.base in ("int", "uint"):
        return e.value
    if isinstance(e, A.Unary) and e.op in ("-", "+"):
        v = _int_constant(e.operand)
        return None if v is None else (-v if e.op == "-" else v)
    if isinstance(e, A.Binary) and e.op in ("+", "-", "*", "/"):
        a, b = _int_constant(e.left), _int_constant(e.right)
        if a is None or b is None or (e.op == "/" and b == 0):
            return None
        return {"+": a + b, "-": a - b, "*": a * b}[e.op] if e.op != "/" else int(a / b)
    return None


def _integer_divisions(roots: list) -> list[CustomLitWarning]:
    """``1/2`` is 0 in HLSL (and in the preview): both operands are integers. Warned where the
    division has a remainder, so ``4/2`` and anything with a float or a name in it are left be."""
    out: dict[SourcePos | None, CustomLitWarning] = {}
    for root in roots:
        for e in find_all(root.body if isinstance(root, A.FuncDef) else root, A.Binary):
            if e.op != "/" or e.pos in out:
                continue
            a, b = _int_constant(e.left), _int_constant(e.right)
            if a is None or not b or a % b == 0:
                continue
            out[e.pos] = CustomLitWarning(
                f"integer division: {a}/{b} is {int(a / b)} in HLSL, as in the preview", e.pos,
                f"make an operand a float ({a}.0/{b} is {a / b:g}), or write {int(a / b)} if an integer was meant")
    return [out[pos] for pos in sorted(out, key=lambda p: (p.file, p.line, p.col) if p else ("", 0, 0))]


def _alpha_inputs(graph: Graph, ir: SurfaceIR) -> list[CustomLitWarning]:
    """Alpha inputs the surface settings make meaningless: an AlphaClip threshold with clipping
    off (nothing reads it), and a constant Alpha of 0 under ``blend: alpha`` (SrcAlpha blending
    draws nothing). Additive blending ignores Alpha, and premultiplied alpha 0 is the way to draw
    only a specular highlight, so those are left be."""
    out: list[CustomLitWarning] = []
    if "AlphaClip" in graph.inputs and not graph.surface.alpha_clip:
        out.append(CustomLitWarning("input 'AlphaClip' is connected but alpha clipping is off: nothing reads it",
                                    graph.input_pos.get("AlphaClip", graph.inputs["AlphaClip"].pos),
                                    "set surface: {alpha_clip: true} to clip, or remove the input"))
    if "Alpha" in graph.inputs and "Alpha" in ir.ports and graph.surface.blend == "alpha":
        value = const_value(fold(ir.ports["Alpha"]))
        if value is not None and all(float(x) == 0.0 for x in value):
            out.append(CustomLitWarning("input 'Alpha' is the constant 0 under blend: alpha: the surface is invisible",
                                        graph.inputs["Alpha"].pos, "give Alpha a value above 0, or use blend: opaque"))
    return out


def _port_default_truncations(graph: Graph, ir: SurfaceIR) -> list[CustomLitWarning]:
    """A port a custom model declares whose default expression is wider than its type
    (``{type: float3, default: "float4(...)"}``), where the default is what the model reads."""
    custom = graph.lighting.custom
    if custom is None:
        return []
    where = dict(custom.port_pos)
    out: list[CustomLitWarning] = []
    for port in custom.ports:
        cast = truncated_cast(ir.ports.get(port.name)) if port.name not in graph.inputs else None
        if cast is not None:
            out.append(truncation_warning(f"the default of port '{port.name}'", cast.operand.ty, cast.ty,
                                          where.get(port.name)))
    return out


def _gated_port_defaults(graph: Graph, spec: ModelSpec) -> list[CustomLitWarning]:
    """An option that brings a port in (skin's ``thickness: baked`` and its ``Thickness``) with
    that port left unconnected: the port's default then stands for the whole material (for
    ``Thickness``, 16 mm, which transmits nothing), which the author did not mean by choosing it."""
    out = []
    for port in spec.ports:
        if port.when is None or port.name in graph.inputs:
            continue
        option, _values = port.when
        pos = graph.lighting.option_pos.get(option + ".value", graph.lighting.pos)
        value = graph.lighting.options.get(option)
        out.append(CustomLitWarning(f"option {option}: {value} reads input '{port.name}', but the graph does not "
                                    f"connect it: every pixel takes its default ({port.default})", pos,
                                    f"connect {port.name}: {port.doc.split(';')[0]}"))
    return out
