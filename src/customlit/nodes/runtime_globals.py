"""URP's per-camera and per-renderer globals that only some nodes read: the Camera node's
``unity_OrthoParams`` and the Object node's ``unity_RendererBounds_Min/Max``.

URP declares them in ``UnityInput.hlsl`` (the shipped passes include it), so the ``.shader``
needs nothing; the preview's programs declare them only where a graph reads one
(:func:`glsl_declarations`, :func:`hlsl_declarations`), which keeps every other graph's programs
as they were. The preview fills them (render/preview.py): orthographic parameters as URP's
``ScriptableRenderer`` sets them for its perspective camera, the bounds per drawn mesh.
"""

from __future__ import annotations

from customlit.lang.checker import Program, Symbol
from customlit.lang.types import Ty

#: Name -> type of each such global.
RUNTIME_GLOBALS: dict[str, Ty] = {
    "unity_OrthoParams": Ty("float", 4),
    "unity_RendererBounds_Min": Ty("float", 4),
    "unity_RendererBounds_Max": Ty("float", 4),
}


def declare_runtime_globals(program: Program) -> None:
    """Make the names resolvable in a graph's expressions (the nodes' and the user's)."""
    for name, ty in RUNTIME_GLOBALS.items():
        program.globals.setdefault(name, Symbol(ty, "global", writable=False))


def read_runtime_globals(names: set[str]) -> list[str]:
    """The runtime globals among the names a graph reads, in a fixed order."""
    return [n for n in RUNTIME_GLOBALS if n in names]


def glsl_declarations(names: set[str]) -> list[str]:
    return [f"uniform vec4 {n};" for n in read_runtime_globals(names)]


def hlsl_declarations(names: set[str]) -> list[str]:
    return [f"float4 {n};" for n in read_runtime_globals(names)]
