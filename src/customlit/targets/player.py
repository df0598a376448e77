"""What a player build uses beyond what a scene shows: a scene's ``player:`` section.

A scene profile (``Scene.features()``) names the URP keywords its lights, lightmap and fog turn
on; ``build --scene`` keeps only those variants. But a player also draws things the preview scene
does not show: GPU-instanced meshes (``INSTANCING_ON``, on by default: every URP material can be
instanced), Entities Graphics (``DOTS_INSTANCING_ON``), Forward+ (the profile's cluster keyword)
and fog modes other scenes of the game use. The scene declares them here, and names the Unity
build targets (``BuildTarget``) it profiles, which is what lets a mobile and a desktop scene strip
one shader differently in one project (``targets/stripping.py``)::

    player:
      platforms: [Android, iOS]   # default: every platform
      instancing: true            # default true
      dots: false
      forward_plus: false
      fog: [linear]               # fog modes kept besides the scene's own fog:
      keywords: [LOD_FADE_CROSSFADE, _SCREEN_SPACE_OCCLUSION]   # any other URP keyword kept
"""

from __future__ import annotations

from dataclasses import dataclass

from customlit.defs.urp import URPProfile, pipeline_keywords
from customlit.errors import CustomLitError, SourcePos, did_you_mean
from customlit.graph.yamlpos import MapReader, YNode, describe, read_choice

#: Unity's BuildTarget names (UnityEditor.BuildTarget) a player section may name.
BUILD_TARGETS = ("StandaloneOSX", "StandaloneWindows", "StandaloneWindows64", "StandaloneLinux64", "iOS",
                 "Android", "WebGL", "WSAPlayer", "PS4", "PS5", "XboxOne", "GameCoreXboxOne",
                 "GameCoreXboxSeries", "tvOS", "Switch", "VisionOS", "LinuxHeadlessSimulation", "EmbeddedLinux",
                 "QNX")
FOG_KEYWORDS = {"linear": "FOG_LINEAR", "exp": "FOG_EXP", "exp2": "FOG_EXP2"}
_KEYS = ("platforms", "instancing", "dots", "forward_plus", "fog", "keywords")


@dataclass(frozen=True)
class Player:
    platforms: tuple[str, ...] = ()  # () is every platform
    instancing: bool = True
    dots: bool = False
    forward_plus: bool = False
    fog: tuple[str, ...] = ()
    keywords: tuple[str, ...] = ()  # further URP keywords, by name
    pos: SourcePos | None = None  # the scene's player: key, for errors naming two scenes

    def urp_keywords(self, profile: URPProfile) -> set[str]:
        """The URP keywords this player section keeps, for one URP profile (its Forward+ keyword)."""
        out = {FOG_KEYWORDS[m] for m in self.fog} | set(self.keywords)
        if self.instancing:
            out.add("INSTANCING_ON")
        if self.dots:
            out.add("DOTS_INSTANCING_ON")
        if self.forward_plus:
            out.add(profile.cluster_keyword)
        return out


def read_player(node: YNode, at: SourcePos) -> Player:
    r = MapReader(node, "player", at)
    r.check_keys(_KEYS)

    return Player(_names(r, "platforms", BUILD_TARGETS), r.boolean("instancing", True), r.boolean("dots", False),
                  r.boolean("forward_plus", False), _names(r, "fog", tuple(FOG_KEYWORDS)),
                  _names(r, "keywords", tuple(sorted(pipeline_keywords()))), at)


def _names(r: MapReader, key: str, choices: tuple[str, ...]) -> tuple[str, ...]:
    """A list of distinct names from ``choices`` (a single name is a list of one)."""
    node = r.get(key)
    if node is None:
        return ()
    items = node.value if node.is_list() else [node]
    out: list[str] = []
    for i, item in enumerate(items):
        name = _keyword(item, f"player.{key}[{i}]", choices) if key == "keywords" else \
            read_choice(item, f"player.{key}[{i}]", choices)
        if name in out:
            raise CustomLitError(f"player.{key} names '{name}' twice", item.pos, "list each once")
        out.append(name)
    if not out:
        raise CustomLitError(f"player.{key} is an empty list", node.pos,
                             "leave the key out" + (" for every platform" if key == "platforms" else ""))
    return tuple(out)


def _keyword(item: YNode, what: str, known: tuple[str, ...]) -> str:
    """A URP keyword by name (the list is too long to print as the choices)."""
    if not isinstance(item.value, str) or item.value not in known:
        text = item.value if isinstance(item.value, str) else None
        raise CustomLitError(f"{what} is not a keyword URP declares in any profile, got {describe(item)}", item.pos,
                             (did_you_mean(text, known) if text else None) or "e.g. LOD_FADE_CROSSFADE")
    return item.value


def scene_keywords(scene, profile: URPProfile) -> set[str]:
    """Every URP keyword a build for ``scene`` keeps: what it shows and what its player uses.
    Where additional lights cast shadows, URP's additional-light shadow pass draws ShadowCaster
    with ``_CASTING_PUNCTUAL_LIGHT_SHADOW`` on (a keyword of that pass alone, which the scene's
    own profile does not name): a build that stripped it would lose those shadows."""
    out = scene.features() | scene.player.urp_keywords(profile)
    if "_ADDITIONAL_LIGHT_SHADOWS" in out:
        out.add("_CASTING_PUNCTUAL_LIGHT_SHADOW")
    return out
