"""Benchmark: preview and probe speed on this machine's GL (llvmpipe here, a GPU elsewhere).

    python bench/runtime.py [--repeat N]

* preview, cold: `customlit preview` of graphs/lit.yaml under scenes/sphere.yaml at 512x512 in a
  fresh process (Python start-up, environment prefiltering, shader compiles included);
* watch, first frame: a new `customlit watch` in a fresh process, up to its first PNG;
* preview, warm: the edit-to-PNG loop (each save changes a constant of the surface code) with
  the scene's GPU resources kept (compile the graph,
  link, shadow pass, forward pass, read back, tone map, write the PNG), as `watch` would run it;
* probe: samples per second for 10^6 samples of lit (upload, draw, read back), warm.
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=5)
    args = ap.parse_args()
    graph = os.path.join(ROOT, "graphs", "lit.yaml")
    scene_path = os.path.join(ROOT, "scenes", "sphere.yaml")
    tmp = tempfile.mkdtemp()

    cold = []
    for _ in range(max(2, args.repeat // 2)):
        t = time.perf_counter()
        subprocess.run([sys.executable, "-m", "customlit", "preview", graph, "--scene", scene_path, "--out",
                        os.path.join(tmp, "c.png"), "--size", "512", "512"], check=True, capture_output=True)
        cold.append(time.perf_counter() - t)

    first = []  # a new `watch`: start-up to its first PNG, then it stops (--renders 1)
    for _ in range(max(2, args.repeat // 2)):
        t = time.perf_counter()
        subprocess.run([sys.executable, "-m", "customlit", "watch", graph, "--scene", scene_path, "--out",
                        os.path.join(tmp, "f.png"), "--size", "512", "512", "--renders", "1"], check=True,
                       capture_output=True)
        first.append(time.perf_counter() - t)

    from customlit.compile.pipeline import compile_graph
    from customlit.graph.loader import load_graph
    from customlit.render.context import renderer_name
    from customlit.render.preview import Renderer, scene_keywords
    from customlit.render.scene_yaml import load_scene
    from customlit.render.tonemap import to_png

    scene = load_scene(scene_path)
    r = Renderer(scene, (512, 512))
    warm, parts = [], []
    with open(graph, encoding="utf-8") as f:
        text = f.read()
    edited = os.path.join(tmp, "lit.yaml")
    for i in range(args.repeat + 1):
        # An edit that changes the surface code (a new constant each save), as a user's would.
        with open(edited, "w", encoding="utf-8") as f:
            f.write(text.replace("Smoothness: _Smoothness", f'Smoothness: "_Smoothness * {1 - 0.001 * (i + 1):.3f}"'))
        t = time.perf_counter()
        cg = compile_graph(load_graph(edited))  # the edited graph is recompiled, its changed passes relinked
        frame = r.render(cg, scene_keywords(scene))
        to_png(frame.hdr, os.path.join(tmp, "w.png"), scene.tonemap, scene.exposure)
        if i:  # the first iteration warms the library caches
            warm.append(time.perf_counter() - t)
            parts.append(frame.timings)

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
    print(f"| `customlit watch` 512x512 sphere, first frame (fresh process) | {med(first):.2f} s |")
    print(f"| preview 512x512 sphere, warm (compile + render + PNG) | {med(warm) * 1000:.0f} ms |")
    for k in ("shadows", "forward", "readback"):
        print(f"| &nbsp;&nbsp;of which {k} | {med([p[k] for p in parts]) * 1000:.0f} ms |")
    print(f"| probe, 10^6 samples of lit | {med(probe_t) * 1000:.0f} ms = {n / med(probe_t) / 1e6:.2f} M samples/s |")


if __name__ == "__main__":
    main()
