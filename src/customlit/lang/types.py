"""The subset's type system: HLSL's scalar, vector and matrix types, structs and resources.

HLSL spells a matrix ``floatRxC`` with R rows and C columns and treats every value type as
convertible to every other of the same or smaller shape (truncation), with a scalar
splatting to any shape. The checker applies these rules and records every implicit
conversion as an explicit cast node, because GLSL allows none of them.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

SCALARS = ("bool", "int", "uint", "half", "float")
# HLSL promotes to the "largest" operand type in this order (bool < int < uint < half < float).
RANK = {b: i for i, b in enumerate(SCALARS)}
RESOURCES = ("Texture2D", "Texture2DShadow", "TextureCube", "Texture2DArray", "Texture3D", "SamplerState",
             "SamplerComparisonState")


@dataclass(frozen=True)
class Ty:
    """A value type. ``rows == 0`` is a scalar; ``cols == 0`` a vector of ``rows``; else a matrix."""

    base: str
    rows: int = 0
    cols: int = 0
    name: str = ""  # struct name when base == "struct"
    array: int = 0  # element count of a uniform array (runtime globals only), else 0

    # Shape predicates ------------------------------------------------------------------
    @property
    def is_scalar(self) -> bool:
        return self.base in SCALARS and self.rows == 0

    @property
    def is_vector(self) -> bool:
        return self.base in SCALARS and self.rows > 0 and self.cols == 0

    @property
    def is_matrix(self) -> bool:
        return self.base in SCALARS and self.cols > 0

    @property
    def is_numeric(self) -> bool:
        return self.base in SCALARS

    @property
    def is_floatlike(self) -> bool:
        return self.base in ("half", "float")

    @property
    def is_struct(self) -> bool:
        return self.base == "struct"

    @property
    def is_resource(self) -> bool:
        return self.base in RESOURCES

    @property
    def dim(self) -> int:
        """Number of components of a scalar or vector (1 for a scalar)."""
        return self.rows if self.rows else 1

    def with_base(self, base: str) -> Ty:
        return Ty(base, self.rows, self.cols)

    @property
    def element(self) -> Ty:
        return Ty(self.base, self.rows, self.cols, self.name)

    def __str__(self) -> str:
        if self.array:
            return f"{self.element}[{self.array}]"
        if self.base == "struct":
            return self.name
        if self.rows == 0 or self.base not in SCALARS:
            return self.base
        if self.cols == 0:
            return f"{self.base}{self.rows}"
        return f"{self.base}{self.rows}x{self.cols}"


VOID = Ty("void")
BOOL = Ty("bool")
INT = Ty("int")
UINT = Ty("uint")
HALF = Ty("half")
FLOAT = Ty("float")

_TYPE_RE = re.compile(r"^(float|half|int|uint|bool)(?:([1-4])(?:x([1-4]))?)?$")


def parse_type_name(text: str) -> Ty | None:
    """``float3`` -> Ty('float', 3); ``float4x4`` -> Ty('float', 4, 4); ``float1`` -> scalar."""
    if text == "void":
        return VOID
    m = _TYPE_RE.match(text)
    if not m:
        return RESOURCE_TYPES.get(text)
    base, rows, cols = m.group(1), m.group(2), m.group(3)
    if rows is None:
        return Ty(base)
    if cols is None:
        # float1 is a one-component vector in HLSL; we treat it as the scalar it behaves like.
        return Ty(base) if rows == "1" else Ty(base, int(rows))
    return Ty(base, int(rows), int(cols))


RESOURCE_TYPES = {name: Ty(name) for name in RESOURCES}
# The URP declaration macros and the resource type each one declares.
TEXDECL_TYPES = {
    "TEXTURE2D": Ty("Texture2D"),
    "TEXTURE2D_SHADOW": Ty("Texture2DShadow"),
    "TEXTURECUBE": Ty("TextureCube"),
    "TEXTURE2D_ARRAY": Ty("Texture2DArray"),
    "TEXTURE3D": Ty("Texture3D"),
    "SAMPLER": Ty("SamplerState"),
    "SAMPLER_CMP": Ty("SamplerComparisonState"),
}


def vec(base: str, n: int) -> Ty:
    return Ty(base) if n == 1 else Ty(base, n)


def conversion(src: Ty, dst: Ty) -> str | None:
    """How HLSL converts ``src`` to ``dst`` implicitly: 'same', 'convert', 'splat', 'truncate',
    or None when it does not (for example float3 -> float4x4, or between structs)."""
    if src == dst:
        return "same"
    if src.array or dst.array:
        return None
    if not (src.is_numeric and dst.is_numeric):
        return None
    if src.is_scalar:
        return "convert" if dst.is_scalar else "splat"
    if src.is_vector:
        if dst.is_scalar:
            return "truncate"
        if dst.is_vector:
            if dst.rows == src.rows:
                return "convert"
            return "truncate" if dst.rows < src.rows else None
        return None
    # matrix
    if dst.is_matrix and dst.rows <= src.rows and dst.cols <= src.cols:
        return "convert" if (dst.rows, dst.cols) == (src.rows, src.cols) else "truncate"
    return None


def conversion_cost(src: Ty, dst: Ty) -> int | None:
    """Overload-resolution cost of an implicit conversion (lower is better)."""
    kind = conversion(src, dst)
    if kind is None:
        return None
    if kind == "same":
        return 0
    if kind == "convert":
        # half <-> float is cheaper than int -> float, as in HLSL's ranking.
        return 1 if {src.base, dst.base} <= {"half", "float"} else 2
    return 4 if kind == "splat" else 8


def promote_base(*bases: str) -> str:
    return max(bases, key=lambda b: RANK[b])
