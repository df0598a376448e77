"""``preview --mesh FILE`` (and ``watch --mesh``): the scene's objects replaced by one glTF or
OBJ mesh, under the scene's camera, lights and environment, so a material is looked at on the
asset it is for without writing a scene."""

from __future__ import annotations

import os

import numpy as np

from customlit.errors import CustomLitError, SourcePos
from customlit.render.mesh_files import MESH_FILE_TYPES, load_mesh_file
from customlit.render.scene import Scene, SceneObject

_CLI = SourcePos("<command line>", 1, 1)


def with_mesh(scene: Scene, path: str | None) -> Scene:
    """``scene`` drawing the mesh of ``path`` instead of its objects (``path`` None: unchanged)."""
    if path is None:
        return scene
    full = os.path.abspath(path)
    if not full.lower().endswith(MESH_FILE_TYPES):
        raise CustomLitError(f"--mesh {path}: not a mesh file", _CLI, f"give one of: {', '.join(MESH_FILE_TYPES)}")
    if not os.path.isfile(full):
        raise CustomLitError(f"--mesh {path}: no such file", _CLI)
    try:
        load_mesh_file(full)
    except CustomLitError as exc:
        raise CustomLitError(f"--mesh: {exc.message}", _CLI, exc.hint) from None
    scene.objects = [SceneObject("file", {"path": full}, np.eye(4), os.path.basename(full), pos=_CLI)]
    return scene
