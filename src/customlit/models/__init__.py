"""The lighting models: one folder per shipped model (``lit/``, ``unlit/``, ``hair/``, ``cloth/``,
``skin/``: its HLSL in the shading subset, its table generators and its shipped tables) and, here,
what every model shares (``common.hlsl``, ``lightloop.hlsl``, the option resolution in
``resolve.py``, the data-texture plumbing in ``textures.py`` and ``png16.py``).

A model is its ``defs/models.py`` record plus its folder (``ModelSpec.package``); nothing else
in the compiler names it.
"""

from __future__ import annotations

#: Where the shared modules are read from; a model's own modules come from ``ModelSpec.package``.
PACKAGE = "customlit.models"
#: The folder the shipped modules are named under where a build prints a module's name (the
#: GLSL programs' ``// ---- customlit/lighting/<file> ----`` headers): where they all lived
#: before each model had a folder, kept so moving a file changes no built byte. A model outside
#: this package (a user's, or a test's) is named by its own package's path.
SHOWN_FOLDER = "customlit/lighting"


def shown_path(package: str, name: str) -> str | None:
    """The name a module of ``package`` is printed and positioned under: ``SHOWN_FOLDER/name``
    for the shipped models, None (its package's own path) for any other."""
    if package == PACKAGE or package.startswith(PACKAGE + "."):
        return f"{SHOWN_FOLDER}/{name}"
    return None
