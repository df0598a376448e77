"""The files a build writes, by name, for compiled graphs: the URP target's ``.shader``, lighting
include, shipped textures and ``.meta`` files (plus, with scenes, the variant lists and stripping
script), or the GLSL target's programs. Nothing is written
here (``customlit.build`` writes them all or none), so every name is checked first."""

from __future__ import annotations

import os
from typing import TYPE_CHECKING

from customlit.compile.pipeline import CompiledGraph
from customlit.errors import CustomLitError, SourcePos
from customlit.files import check_output_names
from customlit.targets.stripping import stripping_files
from customlit.targets.unity_meta import meta_files, shipped_textures
from customlit.targets.urp import urp_output

if TYPE_CHECKING:
    from customlit.targets.stripping import SceneProfile


def check_unique_shader_paths(compiled: list[CompiledGraph]) -> None:
    """Unity keys a shader by its ``Shader "path"`` name, not its file: two graphs built with one
    path would load as one shader (the other silently unused, or an import error), so the build
    names both. One file given twice is the same shader, not a clash."""
    first: dict[str, object] = {}
    for cg in compiled:
        g = cg.graph
        other = first.setdefault(g.shader, g)
        if other is g or os.path.realpath(other.path) == os.path.realpath(g.path):
            continue
        err = CustomLitError(f"shader path '{g.shader}' is already the shader of {other.path}",
                             g.shader_pos or SourcePos(g.path, 1, 1),
                             "Unity knows a shader by this path: give each graph its own shader: path")
        err.notes.append((f"'{g.shader}' is first claimed here", other.shader_pos or SourcePos(other.path, 1, 1)))
        raise err


def build_files(compiled: list[CompiledGraph], target: str, scene_features: set[str] | None = None,
                guid_namespace: str = "", scenes: list[SceneProfile] | None = None,
                owners: dict[str, set[str]] | None = None) -> dict[str, str | bytes]:
    """Every file a build writes. ``scenes`` (targets/stripping.py's SceneProfile list, URP only):
    the whole shaders plus the variant lists and stripping script that keep those scenes' sets;
    ``scene_features`` rewrites the source instead (the old in-source stripping, kept for tools).
    ``owners``, when given, gets the graph paths that write each file (the build manifest's records)."""
    if target == "urp":
        check_unique_shader_paths(compiled)
    files: dict[str, str | bytes] = {}
    origins: dict[str, SourcePos] = {}
    owners = owners if owners is not None else {}
    for cg in compiled:
        where = SourcePos(cg.graph.path, 1, 1)
        if target == "urp":
            out = urp_output(cg, scene_features)
            outputs: list[tuple[str, str | bytes]] = [(out.shader_name, out.shader), (out.include_name, out.include)]
            # Textures the graph ships and the model's data textures travel with the shader.
            outputs += [(os.path.join(*name.split("/")), data) for name, data in cg.shipped_texture_files().items()]
            shipped = shipped_textures(cg)
            # Every file gets a Unity .meta with a GUID from the folder's namespace and the file's
            # name (targets/unity_meta.py).
            outputs += sorted(meta_files(cg, out.shader_name, out.include_name, shipped, guid_namespace).items())
            for name, text in outputs:
                if name in files and files[name] != text:
                    raise CustomLitError(f"two graphs write '{name}' with different contents",
                                         SourcePos(cg.graph.path, 1, 1), "give the graphs different names")
                files[name] = text
                origins[name] = where
                owners.setdefault(name, set()).add(cg.graph.path)
        else:
            from customlit.targets.glsl import glsl_programs  # lazy: the GLSL emitters load only for a GLSL target

            for pname, prog in glsl_programs(cg, language=target).items():  # glsl or glsles
                for stage, text in (("vert", prog.vertex), ("frag", prog.fragment)):
                    files[f"{cg.graph.name}.{pname}.{stage}"] = text
                    origins[f"{cg.graph.name}.{pname}.{stage}"] = where
                    owners.setdefault(f"{cg.graph.name}.{pname}.{stage}", set()).add(cg.graph.path)
    if scenes and target == "urp":
        for name, text in stripping_files(compiled, scenes, guid_namespace).items():
            files[name] = text
            origins[name] = scenes[0].pos
            owners[name] = {cg.graph.path for cg in compiled}
    check_output_names(files, origins)
    return files
