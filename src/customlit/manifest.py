"""The output folder's manifest, ``.customlit.manifest.json``: what customlit wrote there, by graph.

A build only ever added and replaced files, so renaming a graph's ``shader:`` or ``name`` left the
old ``.shader`` and ``.meta`` behind (two shaders, one stale, in the Unity project), and a second
build that shipped the same texture with other importer settings silently flipped the first
build's import. The manifest records, per graph (its path relative to the folder, so a checkout
elsewhere reads the same), the files its last build wrote and the importer settings and YAML
position of each texture it shipped, and, per file, the sha256 customlit wrote. Then a build:

* refuses a texture another graph's build imported into this folder with other settings, naming
  both positions, before anything is written;
* after writing, removes each file an earlier build of *the same graphs* wrote that this build
  did not write and no other graph's record lists, with a note per file. A file is removed only
  if its bytes are still the ones customlit wrote: one a person changed (or that customlit never
  wrote) is left, with a note.

Unity ignores dot-files, so the manifest needs no ``.meta``. Two builds writing into one folder
at the same moment may lose one's record (the last writer wins): that costs a missed cleanup,
never a wrong removal, since removal checks each file's hash.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
from collections.abc import Callable
from dataclasses import asdict, dataclass, field

from customlit.errors import CustomLitError, SourcePos

MANIFEST = ".customlit.manifest.json"  # not ".customlit-": that prefix is files.py's staging files
VERSION = 1


@dataclass
class GraphRecord:
    """What one graph's last build into the folder wrote."""

    files: list[str] = field(default_factory=list)
    textures: dict[str, dict] = field(default_factory=dict)  # file -> {"at": "f:l:c", "settings": {...}}


@dataclass
class Manifest:
    graphs: dict[str, GraphRecord] = field(default_factory=dict)
    hashes: dict[str, str] = field(default_factory=dict)  # file -> sha256 customlit last wrote

    def text(self) -> str:
        doc = {"customlit_manifest": VERSION, "files": dict(sorted(self.hashes.items())),
               "graphs": {k: {"files": sorted(r.files), "textures": dict(sorted(r.textures.items()))}
                          for k, r in sorted(self.graphs.items())}}
        return json.dumps(doc, indent=1, sort_keys=True) + "\n"


def graph_key(graph_path: str, out: str) -> str:
    """A graph's identity in the folder's manifest: its path relative to the folder."""
    try:
        return os.path.relpath(os.path.abspath(graph_path), os.path.abspath(out)).replace(os.sep, "/")
    except ValueError:  # another drive (Windows): no relative path exists
        return os.path.abspath(graph_path).replace(os.sep, "/")


def sha256(data: str | bytes) -> str:
    return hashlib.sha256(data.encode("utf-8") if isinstance(data, str) else data).hexdigest()


#: ``note(path, message)``: how the build reports a file it left or removed (the API collects
#: them as its result's notes; without one, a ``path: note: message`` line on stderr).
NoteSink = Callable[[str, str], None]


def _stderr_note(path: str, message: str) -> None:
    print(f"{path}: note: {message}", file=sys.stderr)


def load_manifest(out: str, note: NoteSink = _stderr_note) -> Manifest:
    """The folder's manifest; an absent one is empty, and so is one that cannot be read (with a
    note: nothing is removed on the word of a damaged record)."""
    path = os.path.join(out, MANIFEST)
    try:
        with open(path, encoding="utf-8") as f:
            doc = json.load(f)
        if doc.get("customlit_manifest") != VERSION:
            raise ValueError(f"version {doc.get('customlit_manifest')!r}")
        graphs = {k: GraphRecord(list(v["files"]), dict(v["textures"])) for k, v in doc["graphs"].items()}
        return Manifest(graphs, dict(doc["files"]))
    except FileNotFoundError:
        return Manifest()
    except (OSError, ValueError, KeyError, TypeError, AttributeError) as exc:
        note(path, f"unreadable build manifest ({exc.__class__.__name__}); this build removes no "
             "leftovers and writes a new one")
        return Manifest()


def texture_record(settings, pos: SourcePos) -> dict:
    """What a texture's entry keeps: its importer settings and where the graph names it."""
    return {"at": str(pos), "settings": asdict(settings)}


def check_textures(previous: Manifest, current: dict[str, GraphRecord]) -> None:
    """Refuse a texture this build imports with settings another graph's build gave it otherwise."""
    for _key, rec in sorted(current.items()):
        for name, entry in sorted(rec.textures.items()):
            for other_key, other in sorted(previous.graphs.items()):
                if other_key in current or name not in other.textures:
                    continue
                before = other.textures[name]
                if before["settings"] != entry["settings"]:
                    diff = ", ".join(f"{k}: {before['settings'].get(k)} there, {v} here"
                                     for k, v in sorted(entry["settings"].items()) if before["settings"].get(k) != v)
                    err = CustomLitError(f"texture '{name}' is imported here with other settings than the build of "
                                         f"'{other_key}' into this folder gave it ({diff})", _pos(entry["at"]),
                                         "one file has one importer setting: give the textures different file names, "
                                         "build both graphs into different folders, or sample them alike")
                    err.notes.append((f"'{other_key}' imports '{name}' here", _pos(before["at"])))
                    raise err


def _pos(text: str) -> SourcePos:
    path, line, col = text.rsplit(":", 2)
    return SourcePos(path, int(line), int(col))


def updated(previous: Manifest, current: dict[str, GraphRecord], written: dict[str, str | bytes]) -> tuple[
        Manifest, list[str]]:
    """The manifest after this build, and the files to remove (sorted): those the same graphs'
    earlier builds wrote that this build does not and no other graph's record lists."""
    graphs = {k: r for k, r in previous.graphs.items() if k not in current} | current
    still = {name for r in graphs.values() for name in r.files}
    stale = sorted({name for k in current if k in previous.graphs for name in previous.graphs[k].files} - still)
    hashes = {n: h for n, h in previous.hashes.items() if n in still} | {n: sha256(d) for n, d in written.items()}
    return Manifest(graphs, hashes), stale


def remove_stale(out: str, stale: list[str], hashes: dict[str, str], note: NoteSink = _stderr_note) -> list[str]:
    """Delete the stale files still holding the bytes customlit wrote; a note for each file
    removed or left. Returns the removed names. Folders left empty by it go too."""
    removed = []
    for name in stale:
        path = os.path.join(out, *name.split("/"))
        try:
            with open(path, "rb") as f:
                current = hashlib.sha256(f.read()).hexdigest()
        except FileNotFoundError:
            continue
        except OSError as exc:
            note(path, f"left in place, unreadable ({exc.__class__.__name__})")
            continue
        if current != hashes.get(name):
            note(path, "no graph of this build writes it any more, but it changed since customlit wrote it: "
                 "left in place")
            continue
        try:
            os.unlink(path)
        except OSError as exc:
            note(path, f"left in place, cannot remove it ({exc.__class__.__name__})")
            continue
        removed.append(name)
        note(path, "removed: the previous build of these graphs wrote it, this one does not")
    for name in removed:
        folder = os.path.dirname(os.path.join(out, *name.split("/")))
        while os.path.abspath(folder) != os.path.abspath(out) and os.path.isdir(folder) and not os.listdir(folder):
            try:
                os.rmdir(folder)
            except OSError:
                break
            folder = os.path.dirname(folder)
    return removed
