"""The preview's linked GLSL programs, by their source text.

``watch`` compiles the graph again on every save, and the renderer used to key its programs by
the compiled graph's ``id()``: every save relinked every pass (and llvmpipe compiled each again
at its first draw), even the passes the edit did not touch, and the programs of old graphs piled
up. Keyed by the vertex and fragment text, a pass whose code did not change is the program
already linked (the same text is the same program for the driver). Past :data:`MAX_PROGRAMS`
the oldest are forgotten here (not released: a caller may still hold one).
"""

from __future__ import annotations

from collections import OrderedDict

#: Linked programs kept (a scene draws a few passes of a few graphs; a long watch session edits).
MAX_PROGRAMS = 64


class LinkedPrograms:
    """moderngl programs by (vertex, fragment) text, least recently used released first."""

    def __init__(self) -> None:
        self._by_text: OrderedDict[tuple[str, str], object] = OrderedDict()

    def programs(self) -> list[object]:
        """The programs linked and still cached (for a renderer releasing them)."""
        return list(self._by_text.values())

    def program(self, ctx, source) -> object:
        """The program of ``source`` (a ``GLSLProgram``): linked now, or the one linked before."""
        text = (source.vertex, source.fragment)
        prog = self._by_text.get(text)
        if prog is not None:
            self._by_text.move_to_end(text)
            return prog
        try:
            prog = ctx.program(vertex_shader=source.vertex, fragment_shader=source.fragment)
        except Exception as exc:  # a driver rejection of generated code is a customlit bug
            raise RuntimeError(f"the GL driver rejected the {source.pass_name} program: {exc}") from None
        self._by_text[text] = prog
        while len(self._by_text) > MAX_PROGRAMS:
            self._by_text.popitem(last=False)
        return prog
