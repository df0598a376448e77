"""Benchmark: preview and probe speed on this machine's GL (llvmpipe here, a GPU elsewhere).

    python bench/runtime.py [--repeat N] [--before-src DIR]

* preview, cold: `customlit preview` of graphs/lit.yaml under scenes/sphere.yaml at 512x512 in a
  fresh process (Python start-up, environment prefiltering, shader compiles included);
* watch, first frame: a new `customlit watch` in a fresh process, up to its first PNG, with the
  caches a second run finds (compiler results, the prefiltered sky, Mesa's shader cache: a new
  watch of a graph seen before; one untimed run fills them), and with every cache empty (a fresh
  XDG_CACHE_HOME: a graph and sky never seen);
* watch, save to PNG: a running `customlit watch` (its default --interval), the time from a save
  of the graph to its "rendered" line (the PNG is written before it), each save a new constant
  in the surface code, at staggered moments against the poll;
* preview, warm: the same edit-to-PNG loop in this process with the scene's GPU resources kept
  (compile the graph, link, shadow pass, forward pass, read back, tone map, write the PNG), as
  `watch` runs it, without the wait for the save to be seen;
* probe: samples per second for 10^6 samples of lit (upload, draw, read back), warm.

``--before-src DIR`` (e.g. ``git worktree add /tmp/base <commit>``, then ``/tmp/base/src``): the
watch figures for that checkout and this tree, interleaved round by round, with the ratios.

Every edit's constant is new to this run (salted with the clock): an edit a user makes is new
text, which Mesa's on-disk shader cache has not seen, and a constant an earlier run saved would
come back from that cache and hide the driver's compile.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SALT = time.time_ns() % 999_983  # this run's edits: text no earlier run compiled


def edited_text(text: str, i: int) -> str:
    """lit.yaml with save ``i``'s surface constant, one no earlier run of this script has used."""
    k = 0.5 + ((SALT * 101 + i) % 400_000) / 1e6
    return text.replace("Smoothness: _Smoothness", f'Smoothness: "_Smoothness * {k:.6f}"')


def png_writer(path: str, tonemap: str, exposure: float):
    """How ``watch`` writes a frame: only the changed pixels tone mapped where the tree has it."""
    from customlit.render.tonemap import to_png

    try:
        from customlit.render.changed_pixels import ChangedPixelToneMap
        from customlit.render.tonemap import save_rgb8
    except ImportError:  # a tree from before: watch tone mapped every pixel
        return lambda hdr: to_png(hdr, path, tonemap, exposure)
    tone_map = ChangedPixelToneMap()
    return lambda hdr: save_rgb8(tone_map.rgb8(hdr, tonemap, exposure), path, fast=True)


def first_frames(graph: str, scene_path: str, out: str, runs: int, env: dict | None = None) -> list[float]:
    """Start-up to the first PNG of ``runs`` new ``watch`` processes (``--renders 1``)."""
    times = []
    for _ in range(runs):
        t = time.perf_counter()
        subprocess.run([sys.executable, "-m", "customlit", "watch", graph, "--scene", scene_path, "--out", out,
                        "--size", "512", "512", "--renders", "1"], check=True, capture_output=True, env=env)
        times.append(time.perf_counter() - t)
    return times


def watch_saves(text: str, scene_path: str, tmp: str, saves: int, env: dict | None = None,
                first_save: int = 0) -> list[float]:
    """Save to "rendered" of a running ``watch`` with its default poll interval."""
    graph, out = os.path.join(tmp, "watched.yaml"), os.path.join(tmp, "s.png")
    with open(graph, "w", encoding="utf-8") as f:
        f.write(edited_text(text, 10_000))
    proc = subprocess.Popen([sys.executable, "-m", "customlit", "watch", graph, "--scene", scene_path, "--out", out,
                             "--size", "512", "512", "--renders", str(saves + 1)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env)
    times = []
    try:
        for i in range(saves + 1):
            if i:
                time.sleep(0.2 + (0.137 * i) % 0.25)  # a save lands anywhere in the poll's period
                with open(graph + ".new", "w", encoding="utf-8") as f:
                    f.write(edited_text(text, 20_000 + first_save + i))
                t = time.perf_counter()
                os.replace(graph + ".new", graph)  # as an editor saves: never half a file
            line = proc.stdout.readline()
            if not line.startswith("rendered"):
                raise RuntimeError(f"watch printed {line!r}: {proc.stderr.read()}")
            if i:
                times.append(time.perf_counter() - t)
    finally:
        proc.wait(timeout=60)
    return times


def warm_saves(text: str, scene_path: str, tmp: str, repeat: int,
               first_save: int = 0) -> tuple[list[float], list[dict]]:
    """The edit-to-PNG loop in this process, as ``watch`` runs it: the times and their parts."""
    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.render.preview import Renderer, scene_keywords
    from customlit.render.scene_yaml import load_scene

    scene = load_scene(scene_path)
    r = Renderer(scene, (512, 512))
    r.reuse_shadow_map = r.lift_constants = True  # as watch draws (attributes a baseline's renderer ignores)
    write_png = png_writer(os.path.join(tmp, "w.png"), scene.tonemap, scene.exposure)
    warm, parts = [], []
    edited = os.path.join(tmp, "lit.yaml")
    for i in range(repeat + 1):
        # An edit that changes the surface code (a new constant each save), as a user's would.
        with open(edited, "w", encoding="utf-8") as f:
            f.write(edited_text(text, first_save + i))
        t = time.perf_counter()
        cg = compile_graph(load_graph(edited))  # the edited graph is recompiled, its changed passes relinked
        t_compile = time.perf_counter()
        frame = r.render(cg, scene_keywords(scene))
        t_render = time.perf_counter()
        write_png(frame.hdr)
        if i:  # the first iteration warms the library caches
            warm.append(time.perf_counter() - t)
            # The passes' timings include their programs' print and link (at the first draw).
            parts.append({**frame.timings, "load + compile_graph": t_compile - t,
                          "tone map + PNG": time.perf_counter() - t_render})
    return warm, parts


def tree_env(src: str | None, cache: str | None = None) -> dict:
    """The environment of a process running ``src``'s customlit (None: this tree's)."""
    env = dict(os.environ)
    if src is not None:
        env["PYTHONPATH"] = os.pathsep.join(p for p in (src, env.get("PYTHONPATH")) if p)
    if cache is not None:
        env["XDG_CACHE_HOME"] = cache
    return env


def side_by_side(before_src: str, repeat: int, graph: str, scene_path: str, tmp: str) -> None:
    """The watch figures of ``before_src`` and this tree, interleaved round by round (the order
    swapped each round), so that both see the same load."""
    with open(graph, encoding="utf-8") as f:
        text = f.read()
    trees = {"before": before_src, "after": None}
    got: dict[str, dict[str, list[float]]] = {t: {"first": [], "first_empty": [], "save": [], "warm": []}
                                               for t in trees}
    for src in trees.values():  # fill each tree's caches
        first_frames(graph, scene_path, os.path.join(tmp, "f.png"), 1, tree_env(src))
    for k in range(repeat):
        for n, (name, src) in enumerate(sorted(trees.items(), reverse=bool(k % 2))):
            offset = 1000 * (2 * k + n + 1)  # no tree compiles another's edit (Mesa's cache)
            got[name]["first"] += first_frames(graph, scene_path, os.path.join(tmp, "f.png"), 1, tree_env(src))
            empty = tree_env(src, os.path.join(tmp, f"empty-{name}-{k}"))
            got[name]["first_empty"] += first_frames(graph, scene_path, os.path.join(tmp, "f.png"), 1, empty)
            got[name]["save"] += watch_saves(text, scene_path, tmp, 3, tree_env(src), offset)
            warm = subprocess.run([sys.executable, os.path.abspath(__file__), "--warm-json", str(offset + 500),
                                   "--repeat", "2"], check=True, capture_output=True, text=True, env=tree_env(src))
            got[name]["warm"] += json.loads(warm.stdout.splitlines()[-1])
    med = statistics.median
    rows = [("a new `watch`'s first frame (caches of an earlier run)", "first", 1.0, "s"),
            ("a new `watch`'s first frame (empty caches)", "first_empty", 1.0, "s"),
            ("`watch` save to PNG (a running watch, each save a new constant)", "save", 1000.0, "ms"),
            ("the same save in-process (compile + render + PNG, no poll)", "warm", 1000.0, "ms")]
    print(f"| 512² sphere, median ({repeat} rounds, interleaved; min-max) | before | after | after / before |")
    print("|---|---|---|---|")
    for label, key, scale, unit in rows:
        b, a = got["before"][key], got["after"][key]
        fmt = "{:.2f}" if unit == "s" else "{:.0f}"

        def cell(xs: list[float], fmt: str = fmt, scale: float = scale, unit: str = unit) -> str:
            lo, mid, hi = (fmt.format(x * scale) for x in (min(xs), med(xs), max(xs)))
            return f"{mid} {unit} ({lo}-{hi})"

        print(f"| {label} | {cell(b)} | {cell(a)} | {med(a) / med(b):.2f} |")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--before-src", metavar="DIR", help="also time another checkout's src (the watch figures, "
                    "side by side, interleaved)")
    ap.add_argument("--warm-json", type=int, metavar="FIRST_SAVE", help=argparse.SUPPRESS)  # one tree's warm loop
    args = ap.parse_args()
    graph = os.path.join(ROOT, "graphs", "lit.yaml")
    scene_path = os.path.join(ROOT, "scenes", "sphere.yaml")
    tmp = tempfile.mkdtemp()
    if args.warm_json is not None:
        with open(graph, encoding="utf-8") as f:
            print(json.dumps(warm_saves(f.read(), scene_path, tmp, args.repeat, args.warm_json)[0]))
        return
    if args.before_src is not None:
        side_by_side(args.before_src, args.repeat, graph, scene_path, tmp)
        return

    cold = []
    for _ in range(max(2, args.repeat // 2)):
        t = time.perf_counter()
        subprocess.run([sys.executable, "-m", "customlit", "preview", graph, "--scene", scene_path, "--out",
                        os.path.join(tmp, "c.png"), "--size", "512", "512"], check=True, capture_output=True)
        cold.append(time.perf_counter() - t)

    # A new `watch`: start-up to its first PNG, then it stops (--renders 1).
    first_frames(graph, scene_path, os.path.join(tmp, "f.png"), 1)  # fills the caches
    first = first_frames(graph, scene_path, os.path.join(tmp, "f.png"), args.repeat)
    cold_first = []
    for k in range(max(2, args.repeat // 2)):
        env = {**os.environ, "XDG_CACHE_HOME": os.path.join(tmp, f"empty-cache-{k}")}
        cold_first += first_frames(graph, scene_path, os.path.join(tmp, "f.png"), 1, env)
    with open(graph, encoding="utf-8") as f:
        text = f.read()
    saves = watch_saves(text, scene_path, tmp, args.repeat * 2)

    from customlit.render.context import renderer_name

    warm, parts = warm_saves(text, scene_path, tmp, args.repeat)

    import customlit
    from customlit.render import probe as probe_mod

    rng = np.random.default_rng(0)
    n = 1_000_000

    def unit(a):
        return (a / np.linalg.norm(a, axis=1, keepdims=True)).astype(np.float32)

    s = {"N": unit(rng.normal(size=(n, 3))), "V": unit(rng.normal(size=(n, 3))), "L": unit(rng.normal(size=(n, 3))),
         "light_color": np.ones((n, 3), np.float32), "BaseColor": rng.uniform(size=(n, 3)).astype(np.float32),
         "Smoothness": rng.uniform(size=n).astype(np.float32)}
    customlit.probe(graph, s)
    probe_t = []
    for _ in range(args.repeat):
        t = time.perf_counter()
        customlit.probe(graph, s)
        probe_t.append(time.perf_counter() - t)
    _ = probe_mod

    med = statistics.median
    print(f"GL renderer: {renderer_name()}")
    print(f"| measurement | median of {args.repeat} |")
    print("|---|---|")
    print(f"| `customlit preview` 512x512 sphere, cold (fresh process) | {med(cold):.2f} s |")
    print(f"| `customlit watch` 512x512 sphere, first frame (fresh process, caches of an earlier run) "
          f"| {med(first):.2f} s |")
    print(f"| `customlit watch` 512x512 sphere, first frame (fresh process, empty caches) | {med(cold_first):.2f} s |")
    print(f"| `customlit watch` 512x512 sphere, save to PNG (running watch, default --interval; "
          f"median of {len(saves)}) | {med(saves) * 1000:.0f} ms |")
    print(f"| preview 512x512 sphere, warm (compile + render + PNG) | {med(warm) * 1000:.0f} ms |")
    for k in ("load + compile_graph", "shadows", "forward", "readback", "tone map + PNG"):
        print(f"| &nbsp;&nbsp;of which {k} | {med([p[k] for p in parts]) * 1000:.0f} ms |")
    print(f"| probe, 10^6 samples of lit | {med(probe_t) * 1000:.0f} ms = {n / med(probe_t) / 1e6:.2f} M samples/s |")


if __name__ == "__main__":
    main()
