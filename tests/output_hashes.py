"""Hashes of every file ``customlit build`` writes for the bundled graphs: the refactoring guard.

Issue 10 rebuilt the compiler's core (a frozen, shared AST; structural CSE; one home per concept).
Users must not see any of it: the manifest in ``fixtures/output_hashes.json`` was recorded from
main *before* that work, and ``test_output_identity.py`` fails on any byte that moved. Record it
again (``python tests/output_hashes.py --record``) only for a change that is meant to alter
output, and say so in the commit. A new sample graph or scene adds its keys with ``--add``, which
leaves every recorded key as it is.
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import json
import pathlib
import sys
import tempfile

ROOT = pathlib.Path(__file__).resolve().parent.parent
MANIFEST = ROOT / "tests" / "fixtures" / "output_hashes.json"
TARGETS = ("urp", "glsl", "glsles")


def _profiles() -> tuple[str, ...]:
    """Every URP profile record: a new one must add its keys (``--add``) to pass."""
    from customlit.defs.urp import PROFILES

    return tuple(PROFILES)


#: (graph, scene) pairs a --scene build refuses, as it should: the scene contradicts what the graph
#: needs (skin's _DEEP_SCATTERING reads main-light shadows lights.yaml does not cast;
#: tests/test_variant_report.py checks the error).
REFUSED = {("skin", "lights")}


def builds() -> list[tuple[str, list[str]]]:
    """(key, CLI arguments after the graph) for every graph × profile × target, and every scene."""
    out: list[tuple[str, list[str]]] = []
    for graph in sorted((ROOT / "graphs").glob("*.yaml")):
        for profile in _profiles():
            for target in TARGETS:
                out.append((f"{graph.stem}/{profile}/{target}",
                            [str(graph), "--profile", profile, "--target", target]))
        for scene in sorted((ROOT / "scenes").glob("*.yaml")):
            if (graph.stem, scene.stem) in REFUSED:
                continue
            out.append((f"{graph.stem}/urp14/urp/scene={scene.stem}",
                        [str(graph), "--target", "urp", "--scene", str(scene)]))
    return out


def hashes(args: list[str]) -> dict[str, str]:
    """sha256 of each file one build writes, keyed by its path relative to --out."""
    from customlit.cli import main

    with tempfile.TemporaryDirectory() as tmp:
        err = io.StringIO()
        with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(err):
            # A fixed GUID namespace: the default one derives from --out, a new temporary folder.
            code = main(["build", *args, "--out", tmp, "--guid-namespace", "output-hashes"])
        if code != 0:
            raise RuntimeError(f"build {' '.join(args)} failed: {err.getvalue()}")
        base = pathlib.Path(tmp)
        # The folder's build manifest records where the graphs are relative to --out (a new
        # temporary folder each time); tests/test_manifest.py tests it.
        return {str(p.relative_to(base)): hashlib.sha256(p.read_bytes()).hexdigest()
                for p in sorted(base.rglob("*")) if p.is_file() and p.name != ".customlit.manifest.json"}


def manifest() -> dict[str, dict[str, str]]:
    return {key: hashes(args) for key, args in builds()}


if __name__ == "__main__":
    if sys.argv[1:] == ["--record"]:
        recorded = manifest()
    elif sys.argv[1:] == ["--add"]:
        recorded = json.loads(MANIFEST.read_text())
        wanted = builds()
        known = {key for key, _ in wanted}
        recorded = {k: v for k, v in recorded.items() if k in known}
        for key, args in wanted:
            if key not in recorded:
                recorded[key] = hashes(args)
                print(f"added {key}")
    else:
        sys.exit("usage: python tests/output_hashes.py --record | --add")
    MANIFEST.write_text(json.dumps(recorded, indent=1, sort_keys=True) + "\n")
    print(f"wrote {MANIFEST}")
