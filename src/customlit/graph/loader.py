"""Loading a graph file: YAML with positions -> validated :class:`~customlit.graph.schema.Graph`.

This stage checks the structure (known keys, value kinds, property and keyword settings) and
reads each node's ports and parameters into typed values (``graph/params.py``), so nothing after
it sees YAML; expressions and references are checked when the IR is built, where their types
are known. Both raise :class:`CustomLitError` with the position of the offending text.
"""

from __future__ import annotations

import os
import re
from typing import Any

from customlit.defs.nodes import NODES
from customlit.errors import CustomLitError, CustomLitWarning, SourcePos, did_you_mean
from customlit.files import WINDOWS_RESERVED, verify_image
from customlit.graph import render_state as rs
from customlit.graph.gradient import read_gradient
from customlit.graph.instancing import INSTANCEABLE_TYPES
from customlit.graph.interpolators import read_interpolators
from customlit.graph.keywords import enum_entries
from customlit.graph.params import edge_from, read_node
from customlit.graph.render_state import STENCIL_OPS, queue_number
from customlit.graph.schema import (
    BLEND_MODES,
    CULL_MODES,
    CUSTOM_LIGHTING_KEYS,
    FORMAT_VERSION,
    HALF_PROPERTY_TYPES,
    KEYWORD_KEYS,
    KEYWORD_KINDS,
    KEYWORD_SCOPES,
    KEYWORD_STAGES,
    KIND_TEXTURE_DEFAULTS,
    LIGHTING_KEYS,
    LIGHTING_TOGGLE_KEYS,
    PROPERTY_KEYS,
    PROPERTY_TYPES,
    SURFACE_KEYS,
    TEXTURE_DEFAULTS,
    Edge,
    Graph,
    Keyword,
    Lighting,
    Node,
    Property,
    Surface,
)
from customlit.graph.texture_kinds import CUBE_FACES, FLIPBOOK_KINDS, TEXTURE_KINDS
from customlit.graph.toggles import read_toggles
from customlit.graph.yamlpos import (
    MapReader,
    YNode,
    check_keys,
    expect_map,
    load_yaml,
    load_yaml_text,
    read_boolean,
    read_choice,
    read_integer,
    read_number,
    read_string,
    read_vector,
)
from customlit.lang.names import IDENT, reserved_word
from customlit.limits import MAX_NODES

TOP_KEYS = ("customlit", "shader", "name", "lighting", "properties", "keywords", "nodes", "inputs", "interpolators",
            "surface")


def _ident(name: str, pos: SourcePos, what: str) -> str:
    if not IDENT.match(name):
        raise CustomLitError(f"{what} '{name}' is not a valid identifier", pos,
                             "use letters, digits and underscores, not starting with a digit")
    return name


def _property_precision(name: str, ptype: str, node: YNode) -> str:
    """A property's ``precision:``: half declares its cbuffer member half (half4 for colours and
    vectors), which only a float-valued property can be: Unity sets ints, toggles' floats that
    switch keywords, and textures through other calls."""
    precision = read_choice(node, f"precision of '{name}'", ("float", "half"))
    if precision == "half" and ptype not in HALF_PROPERTY_TYPES:
        raise CustomLitError(f"precision: half on {ptype} property '{name}': only a number, colour or vector "
                             "can be half", node.pos, f"half goes on types {', '.join(HALF_PROPERTY_TYPES)}")
    return precision


def _property(name: str, node: YNode, kpos: SourcePos) -> Property:
    _ident(name, kpos, "property name")
    if (langs := reserved_word(name)) is not None:
        # Code names can be escaped by the printers, but Unity binds a property to the cbuffer
        # member of the same name, so a property must be spelled the same in every output.
        raise CustomLitError(f"property name '{name}' is a reserved word in {langs}", kpos,
                             f"Unity properties usually start with '_', e.g. '_{name[:1].upper()}{name[1:]}'")
    m = expect_map(node, f"property '{name}'")
    check_keys(node, PROPERTY_KEYS, f"property '{name}'")
    if "type" not in m:
        raise CustomLitError(f"property '{name}' needs a type", node.pos, f"one of: {', '.join(PROPERTY_TYPES)}")
    ptype = read_choice(m["type"], f"type of property '{name}'", PROPERTY_TYPES)
    label = read_string(m["label"], "label") if "label" in m else name.lstrip("_")
    prop = Property(name, ptype, None, kpos, label=label)
    default = m.get("default")
    if ptype in ("float", "range", "int"):
        prop.default = read_number(default, f"default of '{name}'") if default else 0.0
        if "range" in m:
            lo, hi = read_vector(m["range"], f"range of '{name}'", 2)
            if lo >= hi:
                raise CustomLitError(f"range of '{name}' must have min < max", m["range"].pos)
            prop.range = (lo, hi)
            if not lo <= prop.default <= hi:
                raise CustomLitError(f"default {prop.default} of '{name}' is outside its range [{lo}, {hi}]",
                                     default.pos if default else node.pos)
        elif ptype == "range":
            raise CustomLitError(f"property '{name}' of type range needs range: [min, max]", node.pos)
        if ptype == "int":
            if prop.range is not None:
                raise CustomLitError(f"int property '{name}' takes no range (Unity's Integer has no slider)",
                                     m["range"].pos, "for an integer slider use type: range with "
                                     "attributes: [IntRange]")
            if prop.default != int(prop.default):
                raise CustomLitError(f"default of int property '{name}' must be a whole number, not {prop.default}",
                                     default.pos)
    elif ptype in ("color", "vector"):
        prop.default = list(read_vector(default, f"default of '{name}'", 4)) if default else [0.0, 0.0, 0.0, 0.0]
        if ptype == "color" and default is not None and len(prop.default) != 4:
            raise CustomLitError(f"default of color '{name}' must be [r, g, b, a]", default.pos)
        prop.hdr = read_boolean(m["hdr"], "hdr") if "hdr" in m else False
    elif ptype in TEXTURE_KINDS:
        allowed = TEXTURE_DEFAULTS if ptype == "texture2d" else KIND_TEXTURE_DEFAULTS
        d = read_string(default, f"default of '{name}'") if default else "white"
        if d not in allowed:
            raise CustomLitError(f"texture default '{d}' is not one of Unity's" +
                                 ("" if ptype == "texture2d" else f" for a {ptype}"), default.pos,
                                 did_you_mean(d, allowed) or f"one of: {', '.join(allowed)}")
        prop.default = d
        prop.scale_offset = read_boolean(m["scale_offset"], "scale_offset") if "scale_offset" in m else False
        if "file" in m:
            rel = read_string(m["file"], "file")
            full = os.path.join(os.path.dirname(os.path.abspath(m["file"].pos.file)), rel)
            if not os.path.isfile(full):
                raise CustomLitError(f"texture file '{rel}' does not exist (looked in {os.path.dirname(full)})",
                                     m["file"].pos, "paths are relative to the graph file")
            verify_image(full, m["file"].pos, "texture file")
            prop.file = rel
        if ptype != "texture2d":
            _kind_settings(prop, m)
    elif ptype == "gradient":
        prop.gradient = read_gradient(m, kpos, name)
    elif ptype == "toggle":
        prop.default = 1.0 if (default is not None and read_boolean(default, f"default of '{name}'")) else 0.0
        if "keyword" in m:
            prop.keyword = _ident(read_string(m["keyword"], "keyword"), m["keyword"].pos, "keyword")
    for key, types in (("flipbook", ("texture2darray", "texture3d", "texturecube")),
                       ("mode", ("gradient",)), ("colors", ("gradient",)), ("alphas", ("gradient",))):
        if key in m and ptype not in types:
            raise CustomLitError(f"{key}: on {ptype} property '{name}': it is a setting of "
                                 f"{'texture2darray and texture3d' if key == 'flipbook' else 'gradient'} properties",
                                 node.key_pos[key], f"drop {key}")
    if "instanced" in m:
        prop.instanced = read_boolean(m["instanced"], "instanced")
        if prop.instanced and (ptype not in INSTANCEABLE_TYPES or prop.keyword):
            what = "a toggle that switches a keyword" if prop.keyword else f"a {ptype} property"
            raise CustomLitError(f"instanced: on '{name}': {what} cannot vary per instance", node.key_pos["instanced"],
                                 "Unity instances numbers, colours and vectors (float, range, int, color, vector, "
                                 "toggle without keyword); drop instanced")
    if "keyword" in m and ptype != "toggle":
        # Unity switches a keyword only through [Toggle(KW)]: on any other type the keyword would
        # never be set, so the graph's #if branches could not be what the author meant.
        raise CustomLitError(f"keyword: on {ptype} property '{name}': only a toggle switches a keyword",
                             node.key_pos["keyword"],
                             "only type: toggle takes keyword: ([Toggle(KW)]); for another switch declare the "
                             "keyword under keywords:")
    if "precision" in m:
        prop.precision = _property_precision(name, ptype, m["precision"])
    if "order" in m:
        prop.order = read_integer(m["order"], "order", hint="the inspector position")
    if "attributes" in m:
        attrs = m["attributes"]
        if not attrs.is_list():
            raise CustomLitError("attributes must be a list of inspector attribute names", attrs.pos)
        prop.attributes = tuple(read_string(a, "attribute") for a in attrs.value)
    return prop


def _kind_settings(prop: Property, m: dict[str, YNode]) -> None:
    """A cube, array or volume texture's own settings (graph/texture_kinds.py): no tiling (URP's
    NAME_ST is a 2D texture's), and an array or volume's ``flipbook: [columns, rows]`` grid."""
    if prop.scale_offset:
        raise CustomLitError(f"scale_offset on {prop.type} property '{prop.name}': tiling and offset (NAME_ST) are "
                             "a 2D texture's", m["scale_offset"].pos, "drop scale_offset")
    if "flipbook" in m:
        if prop.type not in FLIPBOOK_KINDS:
            raise CustomLitError(f"flipbook on {prop.type} property '{prop.name}': only an array or 3D texture is "
                                 "cut into slices", m["flipbook"].pos, "a cube's file is a strip of 6 faces")
        cols, rows = read_vector(m["flipbook"], f"flipbook of '{prop.name}'", 2)
        if cols != int(cols) or rows != int(rows) or cols < 1 or rows < 1:
            raise CustomLitError(f"flipbook of '{prop.name}' must be two whole numbers >= 1 [columns, rows]",
                                 m["flipbook"].pos)
        prop.flipbook = (int(cols), int(rows))
        if prop.file is not None:
            _check_grid(prop, m["file"])
    elif prop.type == "texturecube" and prop.file is not None:
        _check_grid(prop, m["file"])
    elif prop.type in FLIPBOOK_KINDS and prop.file is not None:
        raise CustomLitError(f"{prop.type} property '{prop.name}' names a file but no flipbook: [columns, rows]",
                             m["file"].pos, "say how the image is cut into slices, e.g. flipbook: [4, 4]")


def _check_grid(prop: Property, file_node: YNode) -> None:
    """The image divides into the property's cells (a cube: six square faces side by side)."""
    from PIL import Image  # lazy: Pillow is only needed for graphs whose cube/array/3D texture names a file

    with Image.open(os.path.join(os.path.dirname(os.path.abspath(file_node.pos.file)), prop.file)) as im:
        w, h = im.size
    cols, rows = prop.flipbook or (CUBE_FACES, 1)
    if w % cols or h % rows or (prop.type == "texturecube" and w != CUBE_FACES * h):
        want = "a strip of 6 square faces (width = 6 x height)" if prop.type == "texturecube" else \
            f"a width divisible by {cols} and a height by {rows}"
        raise CustomLitError(f"texture file '{prop.file}' is {w} x {h}: {prop.type} property '{prop.name}' needs "
                             f"{want}", file_node.pos)


def _keyword(name: str, node: YNode, kpos: SourcePos) -> Keyword:
    _ident(name, kpos, "keyword")
    m = expect_map(node, f"keyword '{name}'")
    check_keys(node, KEYWORD_KEYS, f"keyword '{name}'")
    kind = read_choice(m["kind"], "kind", KEYWORD_KINDS) if "kind" in m else "shader_feature"
    scope = read_choice(m["scope"], "scope", KEYWORD_SCOPES) if "scope" in m else "local"
    stage = read_choice(m["stage"], "stage", KEYWORD_STAGES) if "stage" in m else "fragment"
    if "entries" in m:
        entries, entry_pos, default_entry = enum_entries(name, m["entries"], m.get("default"))
        return Keyword(name, kind, scope, stage, False, kpos, entries, default_entry, entry_pos)
    default = read_boolean(m["default"], "default") if "default" in m else False
    return Keyword(name, kind, scope, stage, default, kpos)


def _node(node_id: str, node: YNode, kpos: SourcePos) -> Node:
    _ident(node_id, kpos, "node id")
    m = expect_map(node, f"node '{node_id}'")
    if "type" not in m:
        raise CustomLitError(f"node '{node_id}' needs a type", node.pos, "e.g. type: SampleTexture2D")
    t = m["type"]
    type_name = read_string(t, "node type")
    spec = NODES.get(type_name)
    if spec is None:
        raise CustomLitError(f"unknown node type '{type_name}'", t.pos,
                             did_you_mean(type_name, NODES) or "see 'customlit schema' for node types")
    fields = {key: value for key, value in m.items() if key != "type"}
    inputs, params = read_node(spec, node_id, fields, node.key_pos, kpos)
    return Node(node_id, type_name, kpos, t.pos, inputs, params, key_pos=dict(node.key_pos))


def _surface(node: YNode) -> Surface:
    m = expect_map(node, "surface")
    check_keys(node, SURFACE_KEYS, "surface")
    s = Surface()
    if "alpha_clip" in m:
        s.alpha_clip = read_boolean(m["alpha_clip"], "alpha_clip")
    if "cull" in m:
        s.cull = read_choice(m["cull"], "cull", CULL_MODES)
    if "blend" in m:
        s.blend = read_choice(m["blend"], "blend", BLEND_MODES)
    if "zwrite" in m:
        s.zwrite = read_boolean(m["zwrite"], "zwrite")
    _render_state(node, s)
    return s


def _render_state(node: YNode, s: Surface) -> None:
    """The render-state keys of ``surface:`` (graph/render_state.py), and the combinations
    Unity would accept but that cannot do what they say."""
    r = MapReader(node, "surface")
    s.state = rs.pass_state(r, ("ztest", "color_mask", "offset", "stencil"))
    if r.has("passes"):
        s.passes = rs.pass_overrides(r.get("passes"), "surface.passes")
        s.pass_pos = {name: r.get("passes").key_pos.get(name, r.get("passes").pos) for name in s.passes}
    if r.has("queue"):
        s.queue = rs.queue(r.get("queue"), "surface.queue")
    s.alpha_to_mask = r.boolean("alpha_to_mask", False)
    s.cast_shadows = r.boolean("cast_shadows", True)
    s.receive_shadows = r.boolean("receive_shadows", True)
    if s.alpha_to_mask and (not s.alpha_clip or s.transparent):
        raise CustomLitError("alpha_to_mask turns the clipped alpha into MSAA coverage: it needs alpha_clip: true "
                             "and an opaque blend", r.key_pos("alpha_to_mask"),
                             "set alpha_clip: true and leave blend opaque, or drop alpha_to_mask")
    if not s.cast_shadows and "ShadowCaster" in s.passes:
        passes = r.get("passes")
        raise CustomLitError("surface.passes.ShadowCaster sets the state of a pass cast_shadows: false leaves out",
                             passes.key_pos.get("ShadowCaster", passes.pos), "drop one of the two")
    _render_state_warnings(r, s)
    if "ForwardLit" in s.passes and s.passes["ForwardLit"].zwrite is not None and r.has("zwrite"):
        passes = r.get("passes")
        raise CustomLitError("the ForwardLit pass's zwrite is set twice (surface.zwrite and "
                             "surface.passes.ForwardLit.zwrite)", passes.key_pos.get("ForwardLit", passes.pos),
                             "keep one")


def _render_state_warnings(r, s: Surface) -> None:
    """Render state Unity accepts but that cannot draw what it says (``--werror`` refuses it)."""
    if s.transparent and r.has("zwrite") and s.zwrite:
        s.warnings.append(CustomLitWarning(
            f"zwrite: true with blend: {s.blend}: the blended surface hides whatever transparent surface URP draws "
            "after it (it sorts them back to front per object, not per pixel)", r.get("zwrite").pos,
            "zwrite: false, as URP Lit's Transparent surface type"))
    if s.queue is not None and s.transparent and queue_number(s.queue) <= 2500:
        s.warnings.append(CustomLitWarning(
            f"queue {s.queue} is in URP's opaque range (up to 2500) but blend is {s.blend}: URP draws it with the "
            "opaque surfaces, front to back and before the sky, so it blends over what is not drawn yet",
            r.get("queue").pos, "a Transparent queue (Transparent, Transparent+1 ...)"))
    for name, st in [("surface", s.state), *((f"surface.passes.{k}", v) for k, v in s.passes.items())]:
        sten = st.stencil
        if sten is None or sten.write_mask != 0:
            continue
        ops = {f.pass_op for f in (sten.front, sten.back) if f is not None} | \
              {f.fail for f in (sten.front, sten.back) if f is not None} | \
              {f.zfail for f in (sten.front, sten.back) if f is not None}
        if ops - {"keep"}:
            written = sorted(ops - {"keep"}, key=list(STENCIL_OPS).index)
            node = r.get("stencil") if name == "surface" else \
                r.get("passes").value[name.split(".")[-1]].value["stencil"]
            s.warnings.append(CustomLitWarning(
                f"{name}.stencil has write_mask: 0, so its {', '.join(written)} operations write nothing",
                node.pos, "give write_mask the bits the operations should change (255: all)"))


def _lighting(node: YNode) -> tuple[Lighting, dict[str, YNode]]:
    """The lighting block, and model: custom's sections (read once the properties are known)."""
    if isinstance(node.value, str):
        return Lighting(node.value, {}, node.pos), {}
    m = expect_map(node, "lighting")
    custom_keys = CUSTOM_LIGHTING_KEYS  # model: custom's own (graph/custom_lighting.py)
    check_keys(node, LIGHTING_KEYS, "lighting")
    if "model" not in m:
        raise CustomLitError("lighting needs a model", node.pos, "e.g. lighting: {model: lit}")
    custom = {k: m[k] for k in custom_keys if k in m}
    if custom and m["model"].value != "custom":
        first = next(k for k in custom_keys if k in m)
        raise CustomLitError(f"'{first}' belongs to lighting: {{model: custom}}, not to model "
                             f"'{m['model'].value}'", node.key_pos[first],
                             "remove it, or write model: custom to supply the lighting functions")
    options: dict[str, Any] = {}
    option_pos: dict[str, SourcePos] = {}
    if "options" in m:
        om = expect_map(m["options"], "lighting options")
        for k, v in om.items():
            options[k] = v.plain()
            option_pos[k] = m["options"].key_pos[k]
            option_pos[k + ".value"] = v.pos
    lighting = Lighting(read_string(m["model"], "model"), options, m["model"].pos, option_pos)
    lighting.toggles = read_toggles(m)
    lighting.toggle_pos = {k: node.key_pos[k] for k in LIGHTING_TOGGLE_KEYS if k in m}
    return lighting, custom


def _shader_path(node: YNode) -> str:
    """A Unity shader path: '/'-separated, spaces allowed (URP's own is "Universal Render
    Pipeline/Lit"); only what would break the quoted ShaderLab string is refused."""
    shader = read_string(node, "shader")
    parts = shader.split("/")
    if any(c in shader for c in '"\\\n') or any(not part.strip() for part in parts):
        raise CustomLitError(f"shader path {shader!r} is not a Unity shader path", node.pos,
                             "names separated by '/', e.g. \"Studio/Skin Hero\"; no quotes or backslashes")
    return shader


def _file_name(shader: str, pos: SourcePos) -> str:
    """The output file base name from the shader path's last part, without the characters an
    identifier cannot hold ("Skin Hero" -> SkinHero), so a path with spaces needs no ``name:``."""
    name = re.sub(r"[^A-Za-z0-9_]", "", shader.split("/")[-1])
    if not IDENT.match(name):
        raise CustomLitError(f"cannot make a file name from shader path {shader!r}", pos,
                             "add 'name: SomeName' (an identifier) for the output files")
    return name


def is_subgraph_tree(root: YNode) -> bool:
    """Whether a parsed file is a sub-graph (``subgraph:``, no ``lighting:``), which a folder of
    graphs may hold beside the materials that use it."""
    return root.is_map() and "subgraph" in root.value and "lighting" not in root.value


def graph_from_tree(root: YNode, path: str) -> Graph:
    m = expect_map(root, "a graph file")
    if is_subgraph_tree(root):
        raise CustomLitError("this is a sub-graph file, not a material graph", root.key_pos["subgraph"],
                             "use it from a graph's node: {type: SubGraph, graph: path/to/it.yaml}")
    check_keys(root, TOP_KEYS, "the graph")
    if "customlit" not in m:
        raise CustomLitError("not a customlit graph: the first key must be 'customlit: 1'", root.pos)
    if m["customlit"].value != FORMAT_VERSION:
        raise CustomLitError(f"unsupported format version {m['customlit'].value!r}", m["customlit"].pos,
                             f"this customlit reads version {FORMAT_VERSION}")
    base = os.path.splitext(os.path.basename(path))[0]
    shader = _shader_path(m["shader"]) if "shader" in m else f"CustomLit/{base}"
    if "name" in m:
        name = _ident(read_string(m["name"], "name"), m["name"].pos, "name")
    else:
        name = _file_name(shader, m["shader"].pos if "shader" in m else root.pos)
    if name.upper() in WINDOWS_RESERVED:
        raise CustomLitError(f"'{name}' is a file name Windows reserves; the shader file would be {name}.shader",
                             m["name"].pos if "name" in m else m["shader"].pos if "shader" in m else root.pos,
                             "choose another one with name:")
    if "lighting" not in m:
        raise CustomLitError("the graph needs a lighting model", root.pos, "e.g. lighting: {model: lit}")
    lighting, custom_sections = _lighting(m["lighting"])

    properties = {}
    if "properties" in m:
        pm = expect_map(m["properties"], "properties")
        for k, v in pm.items():
            properties[k] = _property(k, v, m["properties"].key_pos[k])
    if lighting.model == "custom":
        from customlit.graph.custom_lighting import read_custom_lighting  # lazy: only a custom-lighting graph reads it

        lighting.custom = read_custom_lighting(custom_sections, lighting, m["lighting"].pos, set(properties))
    keywords = {}
    if "keywords" in m:
        km = expect_map(m["keywords"], "keywords")
        for k, v in km.items():
            keywords[k] = _keyword(k, v, m["keywords"].key_pos[k])
    for p in properties.values():
        if p.keyword and p.keyword in keywords and keywords[p.keyword].is_enum:
            raise CustomLitError(f"toggle '{p.name}' switches '{p.keyword}', an enum keyword", p.pos,
                                 "an enum keyword gets its own [KeywordEnum] property; delete the toggle's keyword")
        if p.keyword and p.keyword not in keywords:
            keywords[p.keyword] = Keyword(p.keyword, "shader_feature", "local", "fragment", bool(p.default), p.pos)
    nodes = {}
    if "nodes" in m:
        nm = expect_map(m["nodes"], "nodes")
        if len(nm) > MAX_NODES:
            raise CustomLitError(f"the graph has {len(nm):,} nodes; customlit compiles at most {MAX_NODES:,}",
                                 root.key_pos["nodes"], "split the material, or move repeated work into a "
                                 "CustomFunction")
        for k, v in nm.items():
            kpos = m["nodes"].key_pos[k]
            if k in properties:
                raise CustomLitError(f"node id '{k}' is already a property name (at {properties[k].pos})", kpos,
                                     "give the node another id")
            nodes[k] = _node(k, v, kpos)
    inputs: dict[str, Edge] = {}
    input_pos: dict[str, SourcePos] = {}
    if "inputs" in m:
        im = expect_map(m["inputs"], "inputs")
        for k, v in im.items():
            inputs[k] = edge_from(v, f"input '{k}'")
            input_pos[k] = m["inputs"].key_pos[k]
    surface = _surface(m["surface"]) if "surface" in m else Surface()
    graph = Graph(path, shader, name, lighting, properties, keywords, nodes, inputs, input_pos, surface,
                  shader_pos=m["shader"].pos if "shader" in m else root.pos)
    if "interpolators" in m:
        graph.interpolators = read_interpolators(m["interpolators"])
    return graph


def load_graph(path: str) -> Graph:
    return graph_from_tree(load_yaml(path), path)


def load_graph_text(text: str, path: str = "<graph>") -> Graph:
    return graph_from_tree(load_yaml_text(text, path), path)
