"""The scenes a build strips for, read: each ``--scene``'s player platforms and the keywords it
keeps, refused where two claim one platform. It reads scene files, so it sits in the render
layer, above the stripping rules (``targets/stripping.py``) that take its ``SceneProfile``s."""

from __future__ import annotations

import os

from customlit.defs.urp import URPProfile
from customlit.errors import CustomLitError, SourcePos
from customlit.render.scene_yaml import load_scene
from customlit.targets.player import scene_keywords
from customlit.targets.stripping import SceneProfile


def scene_profiles(paths: list[str], profile: URPProfile) -> list[SceneProfile]:
    """Load every ``--scene`` and refuse two that claim one platform (both positions)."""
    out: list[SceneProfile] = []
    for path in paths:
        scene = load_scene(path)
        pos = scene.player.pos or SourcePos(path, 1, 1)
        prof = SceneProfile(os.path.basename(path), scene.player.platforms, frozenset(scene_keywords(scene, profile)),
                            pos)
        for other in out:
            shared = sorted(set(prof.platforms) & set(other.platforms))
            if shared or not (prof.platforms or other.platforms):
                what = f"platform {', '.join(shared)}" if shared else "every platform (no player.platforms)"
                err = CustomLitError(f"scenes '{other.file}' and '{prof.file}' both strip for {what}", pos,
                                     "give each --scene its own player.platforms")
                err.notes.append((f"'{other.file}' claims it here", other.pos))
                raise err
        out.append(prof)
    return out
