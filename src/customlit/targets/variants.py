"""Keywords, passes and variants: which keyword lines each pass declares, how many variants
they make, what a scene needs, and covering sets to compile when the full product is too big.

URP's own lines come from the profile record (``defs/urp.py``: its pass map and
keyword lines); the graph's keywords are added after them.

A *variant* is the set of keywords defined for one compile. The full forward product is in
the hundreds of thousands; ``pairwise`` picks variants so that every pair of values of any
two lines appears together at least once (the classic all-pairs covering array), which is
what catches the interactions that break real shaders (lightmap x shadowmask, Forward+ x
light layers) at a few dozen compiles.
"""

from __future__ import annotations

from itertools import combinations, product

from customlit.defs.urp import LIGHTING_KEYWORDS, PROFILES, KeywordLine, URPProfile, variant_count
from customlit.errors import CustomLitError, SourcePos
from customlit.graph.toggles import removed_keywords


def material_lines(cg, pass_name: str) -> list[KeywordLine]:
    """The graph's own keywords as pragma lines, in the passes that read them: a library feature
    keyword in the forward pass, a graph keyword where the pass's code tests it (a Keyword node or
    a CustomFunction's ``#if``). A pass that never tests a keyword compiles the same code with
    it on or off, so declaring it there would only multiply identical variants.

    A boolean is ``_ KW`` (``shader_feature`` writes the ``_`` implicitly); an enum lists its
    ``KW_ENTRY`` keywords without ``_``: one of them is always on (the first, when the material
    sets none), as Unity does for a KeywordEnum."""
    ps = cg.passes.get(pass_name)
    read = ps.keywords if ps is not None else frozenset()
    lines = []
    for kw in sorted(cg.graph.keywords.values(), key=lambda k: k.name):
        feature = kw.name in cg.spec.feature_keywords and pass_name == "ForwardLit"
        if not feature and not (set(kw.unity_keywords) & read):
            continue
        stage = None if kw.stage == "all" else kw.stage
        if kw.is_enum:
            lines.append(KeywordLine(kw.directive, kw.unity_keywords, stage))
        else:
            lines.append(KeywordLine(kw.directive, ("_", kw.name), stage, implicit_off=kw.kind == "shader_feature"))
    return lines


def pass_keyword_lines(cg, pass_name: str, scene_features: set[str] | None = None) -> list[KeywordLine]:
    """Keyword lines of a pass: URP's for the profile (minus lighting lines for unlit models, and
    the values the material's lighting toggles remove), then the graph's. With
    ``scene_features``, each URP line keeps only the values the scene
    uses, and lines left with only the off value are dropped."""
    lines = list(cg.profile.pass_profile(pass_name).keywords)
    if not cg.spec.lit:
        lines = [ln for ln in lines if not (set(ln.values) & LIGHTING_KEYWORDS)]
    removed = removed_keywords(cg.graph.lighting.toggles)
    if removed:  # the material's lighting toggles (graph/toggles.py)
        lines = [s for s in (strip_line(ln, set(ln.values) - removed) for ln in lines) if s is not None]
    if scene_features is not None:
        lines = [s for s in (strip_line(ln, scene_features) for ln in lines) if s is not None]
    return lines + material_lines(cg, pass_name)


def strip_line(line: KeywordLine, features: set[str]) -> KeywordLine | None:
    if not line.declares_keywords:
        return line
    values = tuple(v for v in line.values if v == "_" or v in features)
    if values in ((), ("_",)):
        return None
    if line.directive in ("multi_compile_fog", "multi_compile_instancing", "include_with_pragmas") and \
            values != line.values:
        # Lines that expand themselves cannot be narrowed: keep the scene's values explicitly.
        directive = "multi_compile" if line.stage is None else f"multi_compile_{line.stage}"
        return KeywordLine(directive, values, line.stage)
    return KeywordLine(line.directive, values, line.stage, line.include, line.expansion, line.implicit_off)


def count(lines: list[KeywordLine]) -> int:
    return variant_count(lines)


def _choices(lines: list[KeywordLine]) -> list[tuple[str, ...]]:
    return [ln.values for ln in lines if ln.declares_keywords]


def _variant(choice: list[str]) -> frozenset[str]:
    return frozenset(v for v in choice if v != "_")


def default_variant(lines: list[KeywordLine]) -> list[frozenset[str]]:
    return [frozenset()]


def each_value(lines: list[KeywordLine]) -> list[frozenset[str]]:
    """Every value of every line at least once (as many variants as the widest line)."""
    choices = _choices(lines)
    width = max((len(c) for c in choices), default=1)
    return [_variant([c[i % len(c)] for c in choices]) for i in range(width)]


def pairwise(lines: list[KeywordLine]) -> list[frozenset[str]]:
    """A deterministic greedy all-pairs covering set (AETG-style)."""
    choices = _choices(lines)
    n = len(choices)
    if n == 0:
        return [frozenset()]
    if n == 1:
        return [_variant([v]) for v in choices[0]]
    uncovered = {(i, a, j, b) for i, j in combinations(range(n), 2) for a in range(len(choices[i]))
                 for b in range(len(choices[j]))}
    out: list[frozenset[str]] = []
    while uncovered:
        # Seed with the first uncovered pair, then fill each other line with the value that
        # covers most new pairs against what is already chosen.
        i0, a0, j0, b0 = min(uncovered)
        pick: dict[int, int] = {i0: a0, j0: b0}
        for k in range(n):
            if k in pick:
                continue
            best, best_gain = 0, -1
            for v in range(len(choices[k])):
                gain = sum(1 for m, w in pick.items()
                           if ((m, w, k, v) if m < k else (k, v, m, w)) in uncovered)
                if gain > best_gain:
                    best, best_gain = v, gain
            pick[k] = best
        for i, j in combinations(range(n), 2):
            uncovered.discard((i, pick[i], j, pick[j]))
        out.append(_variant([choices[k][pick[k]] for k in range(n)]))
    return out


def full_product(lines: list[KeywordLine], limit: int = 4096) -> list[frozenset[str]]:
    total = count(lines)
    if total > limit:
        raise CustomLitError(f"--variants all: the full product has {total:,} variants (limit {limit:,})",
                             SourcePos("<command line>", 1, 1),
                             "use --variants pairwise, which covers every pair of values, or each")
    return [_variant(list(c)) for c in product(*_choices(lines))]


def graph_keyword_product(cg, pass_name: str) -> list[frozenset[str]]:
    """``check --variants keywords``: every combination of the values of the graph's own keyword
    lines in the pass (URP's lines off: the default variant), so each Keyword node branch and
    each combination of branches compiles, at a cost of the graph lines' product alone. Pairwise
    covers every pair too, but not three keywords' triples."""
    return [_variant(list(c)) for c in product(*_choices(material_lines(cg, pass_name)))]


def select(lines: list[KeywordLine], mode: str) -> list[frozenset[str]]:
    if mode == "default":
        return default_variant(lines)
    if mode == "each":
        return each_value(lines)
    if mode == "pairwise":
        return pairwise(lines)
    if mode == "all":
        return full_product(lines)
    raise ValueError(mode)


def is_valid(variant: frozenset[str]) -> bool:
    """Combinations URP never produces and that are not worth compiling: two profiles' Forward+
    keywords at once (17.1 still reads the old one as a deprecated alias)."""
    return len({p.cluster_keyword for p in PROFILES.values()} & variant) <= 1


# ---- the variant one draw selects ------------------------------------------------------------

def material_keywords_on(cg, overrides: dict[str, bool] | None = None) -> frozenset[str]:
    """The graph's own keywords that are on for a new material: each keyword's ``default`` (an
    enum's default entry), unless ``overrides`` (``--variant NAME=on|off``, an enum's
    ``NAME_ENTRY=on``) says otherwise."""
    on: set[str] = set()
    owner: dict[str, object] = {}
    for kw in cg.graph.keywords.values():
        on |= kw.default_keywords
        owner.update((k, kw) for k in kw.unity_keywords)
    for name, value in (overrides or {}).items():
        kw = owner.get(name)
        if kw is None:
            continue
        if value and kw.is_enum:  # an enum has one entry on: choosing one turns the others off
            on -= set(kw.unity_keywords)
        (on.add if value else on.discard)(name)
    return frozenset(on)


def select_variant(lines: list[KeywordLine], enabled: set[str] | frozenset[str]) -> frozenset[str]:
    """The keywords one compile of ``lines`` defines while ``enabled`` keywords are on, as Unity
    picks a variant: per line the first enabled value in the line's order, else its off value,
    else (a line without ``_``) its first value. A keyword no line declares is never defined,
    which is why a pass that does not declare ``_MAIN_LIGHT_SHADOWS`` shows no shadow in Unity."""
    out: set[str] = set()
    for line in lines:
        if not line.declares_keywords:
            continue
        chosen = next((v for v in line.values if v != "_" and v in enabled), None)
        if chosen is None and "_" not in line.values:
            chosen = line.values[0]
        if chosen is not None:
            out.add(chosen)
    return frozenset(out)


def pass_variant(cg, pass_name: str, global_keywords: set[str] | frozenset[str],
                 overrides: dict[str, bool] | None = None) -> frozenset[str]:
    """The variant of ``pass_name`` that Unity draws for a material of ``cg`` while the pipeline
    has ``global_keywords`` on (shadows, lights, lightmaps, fog: what the scene implies) and the
    material has its keyword defaults (or ``overrides``). The preview compiles exactly this."""
    enabled = set(global_keywords) | material_keywords_on(cg, overrides)
    return select_variant(pass_keyword_lines(cg, pass_name), enabled)


def profile_keywords(profile: URPProfile) -> frozenset[str]:
    """Every keyword any pass of the URP profile declares (to tell a real URP keyword the preview
    does not emulate from a typo)."""
    return frozenset(v for pp in profile.passes for ln in pp.keywords
                     if ln.declares_keywords for v in ln.values if v != "_")
