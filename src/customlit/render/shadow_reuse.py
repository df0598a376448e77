"""The main light's shadow map kept between renders whose shadow casters did not change.

A ``watch`` save usually edits the surface's colour code: the ForwardLit program changes, the
ShadowCaster program's text does not (render/linked.py hands back the program linked before),
and the depth map the casters draw (2048² on scenes/sphere.yaml) is the same image. Drawing it
again and copying it for the raw sampler was about a tenth of a save on llvmpipe.

The map is reused only when everything the caster draws read is the same: each casting draw's
program object (the same object is the same text) and the literal values it draws with (a
``watch`` draws the graph's numbers as uniforms: render/lifted_constants.py), its mesh and cull
mode, the material values and texture objects its uniforms take, the keywords and overrides, the renderer's time (vertex
animation), precision, size and the scene's light, camera and meshes. Anything else (a changed
alpha clip, a vertex displacement, a property default, a new keyword) is a new key and a new
map. Opt-in (``Renderer.reuse_shadow_map``): a renderer whose subclass records its draws (serve's
frame plans) must see the caster draws of every frame.
"""

from __future__ import annotations

from customlit.render.half_upload import stored_value
from customlit.targets.variants import pass_variant


def _material_fingerprint(renderer, cg, albedo, held: list) -> str:
    """What ``Renderer.material_uniforms`` would set for ``cg``: values, texture objects, --set."""
    material = renderer._materials.get(id(cg))
    values = material.values if material is not None else {}
    out: list[tuple] = []
    for p in cg.graph.properties.values():
        if p.is_texture:
            tex = renderer.texture_for(cg, p.name)
            held.append(tex)
            out.append((p.name, id(tex)))
        else:
            out.append((p.name, stored_value(p, values.get(p.name, p.default), renderer.precision)))
    extra = sorted((k, v) for k, v in values.items() if k not in cg.graph.properties)
    return repr((out, extra, albedo))


def caster_key(renderer, cg, keywords: frozenset[str], overrides: dict[str, bool] | None,
               held: list) -> tuple:
    """Everything the main light's caster draws depend on (see the module docstring). Objects
    enter by ``id()``; ``held`` keeps them alive with the key, so no other object takes an id."""
    scene = renderer.scene
    draws = []
    for g, mesh, albedo in renderer.draw_list(cg):
        if not g.graph.surface.cast_shadows:
            continue
        prog = renderer.program(g, "ShadowCaster", pass_variant(g, "ShadowCaster", set(keywords), overrides))
        prog = getattr(prog, "program", prog)
        held += [prog, mesh]
        draws.append((id(prog), renderer._lifted.current.get(id(prog)), id(mesh), g.graph.surface.cull,
                      _material_fingerprint(renderer, g, albedo, held)))
    return (keywords, tuple(sorted((overrides or {}).items())), renderer.time, renderer.previous_time,
            renderer.precision, renderer.language, renderer.size, repr(scene.main_light), repr(scene.camera),
            tuple(draws))


class ShadowReuse:
    """The last main-light shadow map a renderer drew, with the key it was drawn for."""

    def __init__(self) -> None:
        self.key: tuple | None = None
        self.held: list = []  # the objects the key names by id()
        self.map = None
        #: Main-light shadow passes drawn (a reused map is not one): what the tests count.
        self.drawn = 0

    def main_shadow(self, renderer, cg, keywords: frozenset[str], overrides: dict[str, bool] | None):
        """``renderer.main_shadow(...)``, or the map drawn before when its key is unchanged."""
        held: list = []
        key = caster_key(renderer, cg, keywords, overrides, held)
        if self.key is not None and key == self.key:
            return self.map
        self.key, self.held, self.map = None, [], None  # a failed draw leaves nothing stale behind
        shadow = renderer.main_shadow(cg, keywords, overrides)
        if shadow is not None:
            self.drawn += 1
        self.key, self.held, self.map = key, held, shadow
        return shadow
