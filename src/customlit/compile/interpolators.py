"""Custom interpolators in the passes: which a pass carries, how they pack into float4 varyings,
and the interpolator limit they are counted against.

Packing rule: a pass carries only the interpolators its fragment surface reads; they are packed
first fit decreasing (widest first, then by name, so the YAML's key order changes nothing) into
float4 slots (a float3 and a float share one), which take the
``TEXCOORDn`` semantics after the last one the pass's own ``Varyings`` uses (``templates/urp/_io.j2``:
TEXCOORD0-7 for URP's fields, then one per uv the surface reads, then the motion-vector pass's two
positions). The GLSL programs pack the same slots into ``vCLInterpN``.

The limit is :data:`MAX_INTERPOLATORS` float4 varyings per pass.
"""

from __future__ import annotations

from dataclasses import dataclass

from customlit.errors import CustomLitError, CustomLitWarning
from customlit.lang.tree import var_refs
from customlit.lang.types import Ty
from customlit.nodes.interpolator import INTERPOLATOR_PREFIX, interpolator_global

#: float4 interpolators a pass may use, its own and the custom ones together: Unity's manual
#: (Shader semantics, "Interpolator count limits") gives 16 for OpenGL ES 3.0 and Metal, and 32 for
#: Direct3D shader model 4.0+. The passes CustomLit emits target 2.0/3.5 and run on GLES3 and Metal,
#: so 16 is the count every URP target the profiles ship to can carry.
MAX_INTERPOLATORS = 16
#: The TEXCOORD slots URP's Varyings (``templates/urp/_io.j2``) takes before the uvs.
BASE_SLOTS = 8
#: The motion-vector pass's two clip positions follow at TEXCOORD12 and 13.
MOTION_VECTOR_END = 14


@dataclass(frozen=True)
class Packed:
    """One interpolator's place: slot index (0 = the first custom slot) and component mask."""

    name: str
    ty: Ty
    slot: int
    mask: str

    @property
    def global_name(self) -> str:
        return interpolator_global(self.name)


def read_interpolators(functions) -> set[str]:
    """Interpolator names the functions (a pass's surface and its CustomFunctions) read."""
    return {name[len(INTERPOLATOR_PREFIX):] for f in functions for name, _k in var_refs(f)
            if name.startswith(INTERPOLATOR_PREFIX)}


def pack(declared: list[tuple[str, Ty]], read: set[str]) -> list[Packed]:
    """First-fit-decreasing packing of the interpolators in ``read``: widest first, ties by name
    (the fewest slots first fit finds, and one order whatever the YAML's key order)."""
    free: list[int] = []  # components used per slot
    out: list[Packed] = []
    width = {name: (ty.rows if not ty.is_scalar else 1) for name, ty in declared}
    for name, ty in sorted(declared, key=lambda d: (-width[d[0]], d[0])):
        if name not in read:
            continue
        rows = width[name]
        slot = next((i for i, used in enumerate(free) if used + rows <= 4), len(free))
        if slot == len(free):
            free.append(0)
        out.append(Packed(name, ty, slot, "xyzw"[free[slot]:free[slot] + rows]))
        free[slot] += rows
    return out


def first_slot(uv_count: int, motion_vectors: bool) -> int:
    """The first TEXCOORD the pass's own Varyings leaves free."""
    return MOTION_VECTOR_END if motion_vectors else BASE_SLOTS + uv_count


def check_limit(graph, pass_name: str, packed: list[Packed], start: int) -> None:
    """A positioned error at the declaration of the first interpolator past the limit."""
    slots = max((p.slot for p in packed), default=-1) + 1
    if start + slots <= MAX_INTERPOLATORS:
        return
    over = next(p for p in packed if start + p.slot >= MAX_INTERPOLATORS)
    decl = graph.interpolators[over.name]
    raise CustomLitError(
        f"interpolator '{over.name}' does not fit: pass {pass_name} would use {start + slots} float4 interpolators "
        f"({start} of its own and {slots} packed custom ones), beyond the limit of {MAX_INTERPOLATORS} (Unity's "
        "limit for OpenGL ES 3.0 and Metal)", decl.pos,
        "declare fewer or narrower interpolators (a float3 and a float share one float4), or compute some "
        "values in the fragment stage")


def unread_warnings(graph, read: set[str]) -> list[CustomLitWarning]:
    """An interpolator no CustomInterpolator node reads costs a vertex computation and carries
    nothing: surely not what the graph meant."""
    return [CustomLitWarning(f"interpolator '{name}' is declared but no CustomInterpolator node reads it", i.pos,
                             f"read it with {{type: CustomInterpolator, name: {name}}}, or delete it")
            for name, i in graph.interpolators.items() if name not in read]


def glsl_type(ty: Ty) -> str:
    return "float" if ty.is_scalar else f"vec{ty.rows}"


def template_context(stage_interpolators: list[tuple[str, Ty]], packed: list[Packed], start: int) -> dict:
    """What templates/urp/_io.j2 and the glsl partials print for a pass: ``interp_outs`` (every
    interpolator the vertex stage returns: type, out-local), ``interp_slots`` (slot, TEXCOORD),
    ``interp_packed`` (slot, mask, global, HLSL type, GLSL type)."""
    slots = sorted({p.slot for p in packed})
    return {"interp_outs": [(str(ty), glsl_type(ty), "clOut_" + name) for name, ty in stage_interpolators],
            "interp_slots": [(s, start + s) for s in slots],
            "interp_packed": [(p.slot, p.mask, p.global_name, str(p.ty), glsl_type(p.ty), "clOut_" + p.name)
                              for p in packed]}
