"""The custom lighting model's contract, as data: what each of a ``model: custom`` graph's
functions (setup, light, indirect) may read beside the ports, what it returns, the name of the
wrapper the light loop calls, and the records the loader makes of the graph's bodies. The loader
validates against these, the IR builder (``ir/custom_model.py``) generates from them, and
``customlit schema`` prints them, so they sit below all three."""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum

from customlit.defs.models import MODELS, PortSpec
from customlit.errors import SourcePos
from customlit.lang.types import Ty


def shared_ports() -> tuple[PortSpec, ...]:
    """The ports every custom model has: the registry's ``custom`` entry's (the shared ones of every
    lit model), so a port added to every model there reaches custom models too."""
    return MODELS["custom"].ports


#: What each function may read beside the ports (and, for light and indirect, the setup outputs):
#: name -> (type, the expression the generated wrapper passes, what it is).
INPUTS: dict[str, dict[str, tuple[str, str, str]]] = {
    "setup": {
        "N": ("half3", "inputData.normalWS", "world-space unit normal (normal map applied)"),
        "V": ("half3", "inputData.viewDirectionWS", "world-space unit vector towards the camera"),
        "positionWS": ("float3", "inputData.positionWS", "world-space position"),
        "screenUV": ("float2", "inputData.normalizedScreenSpaceUV", "normalised screen-space UV"),
        "tangentToWorld": ("half3x3", "inputData.tangentToWorld", "rows: tangent, bitangent, normal"),
    },
    "light": {
        "light": ("Light", "light", "URP's Light: direction (to the light), color, distanceAttenuation, "
                                     "shadowAttenuation; SSAO and the micro shadow are already in color "
                                     "and shadowAttenuation"),
        "N": ("half3", "inputData.normalWS", "world-space unit normal"),
        "V": ("half3", "inputData.viewDirectionWS", "world-space unit vector towards the camera"),
        "positionWS": ("float3", "inputData.positionWS", "world-space position"),
        "tangentToWorld": ("half3x3", "inputData.tangentToWorld", "rows: tangent, bitangent, normal"),
    },
    "indirect": {
        "bakedGI": ("half3", "inputData.bakedGI", "baked diffuse irradiance: lightmap, probes or SH at N"),
        "occlusion": ("half", "occlusion",
                      "ambient occlusion for indirect light: Occlusion, or min(Occlusion, SSAO) under SSAO"),
        "N": ("half3", "inputData.normalWS", "world-space unit normal"),
        "V": ("half3", "inputData.viewDirectionWS", "world-space unit vector towards the camera"),
        "positionWS": ("float3", "inputData.positionWS", "world-space position"),
        "screenUV": ("float2", "inputData.normalizedScreenSpaceUV",
                     "normalised screen-space UV (GlossyEnvironmentReflection's last argument)"),
        "tangentToWorld": ("half3x3", "inputData.tangentToWorld", "rows: tangent, bitangent, normal"),
    },
}
#: What each function returns; the generated wrapper's name.
RETURNS = {"setup": "void", "light": "half3", "indirect": "half3"}
FUNCTION_NAMES = {"setup": "CL_CustomSetup", "light": "CL_CustomLight", "indirect": "CL_CustomIndirect"}


class FunctionKind(StrEnum):
    """Which of the graph's lighting functions a body is (its YAML key): a ``StrEnum``, so it keys
    :data:`INPUTS` and prints in messages as the word."""

    SETUP = "setup"
    LIGHT = "light"
    INDIRECT = "indirect"


@dataclass(frozen=True)
class CustomBody:
    """One of the graph's functions: its body text where it sits in the YAML."""

    kind: FunctionKind
    text: str
    pos: SourcePos  # where the text starts
    block: bool  # a YAML block scalar (positions inside it keep their columns)
    key_pos: SourcePos  # the section's key, for errors about the whole function
    outputs: tuple[tuple[str, Ty, SourcePos], ...] = ()  # setup only


@dataclass(frozen=True)
class CustomLighting:
    """The lighting functions a ``model: custom`` graph supplies, with the ports it declares."""

    ports: tuple[PortSpec, ...]  # declared by the graph, after the shared ones
    port_pos: tuple[tuple[str, SourcePos], ...]
    setup: CustomBody | None
    light: CustomBody
    indirect: CustomBody
    pos: SourcePos

    def bodies(self) -> list[CustomBody]:
        return [b for b in (self.setup, self.light, self.indirect) if b is not None]

    @property
    def outputs(self) -> tuple[tuple[str, Ty, SourcePos], ...]:
        return self.setup.outputs if self.setup is not None else ()
