"""The GLSL ES 3.00 dialect, for WebGL2 (``customlit serve``) and ``build --target glsles``.

GLSL ES 3.00 is GLSL 3.30 less a few built-ins, plus precision qualifiers: a fragment shader has
no default precision for ``float`` and none, in either stage, for the shadow, cube-array and
3D samplers, so every program states them (:data:`PRECISION_HEADER`). Everything is ``highp``:
WebGL2 implementations (ANGLE on D3D, Metal, Vulkan, SwiftShader) compute highp in float32, the
precision the desktop GLSL preview computes in, so the page draws what ``preview`` renders. URP's
``half`` is printed ``float`` here as it is in the GLSL 330 dialect (a browser GPU that honours
``mediump`` is emulated by ``--precision half`` elsewhere, not by the page).

What the dialect changes beyond the header: the ES reserved words (``superp``, ``sampler3DRect``
and friends are already GLSL 4.60's; ES adds none a HLSL identifier could take that 4.60 lacks
besides those listed below). The runtime and the models use no 3.30 built-in that ES 3.00 lacks
(findLSB, bitfieldExtract, textureGather: ES 3.10): a test validates every sample graph's
programs with glslang's ES profile.
"""

from __future__ import annotations

from customlit.emit.glsl import GLSL
from customlit.lang.names import GLSL_RESERVED

#: The lines after ``#version 300 es`` (GLSL ES 3.00 section 4.5.4: the predeclared defaults
#: cover int, sampler2D and samplerCube only, and a fragment shader has no float default).
PRECISION_HEADER = (
    "precision highp float;",
    "precision highp int;",
    "precision highp sampler2D;",
    "precision highp samplerCube;",
    "precision highp sampler2DShadow;",
    "precision highp sampler3D;",
    "precision highp sampler2DArray;",
    "precision highp usampler2D;",
)

#: Words GLSL ES 3.00 reserves (section 3.7) beyond GLSL 4.60's list in emit/glsl.py.
_ES_RESERVED = frozenset({"iimage1D", "uimage1D", "image1DArray", "sampler1DShadow", "sampler1DArray",
                          "sampler1DArrayShadow", "isampler1D", "usampler1D", "isampler1DArray",
                          "usampler1DArray", "samplerBuffer", "isamplerBuffer", "usamplerBuffer", "dmat2",
                          "dmat3", "dmat4"})


class GLSLES(GLSL):
    """The GLSL dialect for ``#version 300 es`` (see the module docstring)."""

    def __init__(self, inline_samplers: frozenset[str] = frozenset()):
        super().__init__(inline_samplers)
        self.name = "glsles"
        self.reserved = frozenset(GLSL_RESERVED | _ES_RESERVED)
