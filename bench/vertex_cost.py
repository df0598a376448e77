"""What the vertex stage costs: graphs/foliage.yaml against the same graph without its vertex ports.

* **Code**: SPIR-V instructions of each pass's GLSL vertex program after ``spirv-opt -O``
  (glslang's OpenGL SPIR-V, ``-G``), with and without ``CL_VertexSurface``.
* **Time**: llvmpipe seconds of the preview's shadow pass and forward pass under
  scenes/foliage.yaml, both graphs rendered alternately in one run (best of ``repeats``).

``python -m bench.vertex_cost`` prints the table; ratios are foliage / still.
"""

from __future__ import annotations

import os
import subprocess
import tempfile
from pathlib import Path

from customlit.compile.pipeline import CompiledGraph, compile_graph, profile_passes
from customlit.graph.loader import load_graph, load_graph_text
from customlit.targets.glsl import glsl_programs

ROOT = Path(__file__).resolve().parents[1]


def still_text(text: str) -> str:
    """The graph without its vertex-port inputs (and so without a vertex stage)."""
    return "\n".join(line for line in text.splitlines()
                     if not line.lstrip().startswith(("VertexOffset:", "VertexNormal:"))) + "\n"


def vertex_spirv(cg: CompiledGraph, pass_name: str) -> int:
    """Instructions in the optimised SPIR-V of the pass's vertex program."""
    return program_spirv(cg, pass_name, "vert")


def program_spirv(cg: CompiledGraph, pass_name: str, stage: str) -> int:
    """Instructions in the optimised SPIR-V of the pass's ``vert`` or ``frag`` program."""
    prog = glsl_programs(cg, only=pass_name)[pass_name]
    src = prog.vertex if stage == "vert" else prog.fragment
    with tempfile.TemporaryDirectory(prefix="customlit-vcost-") as tmp:
        vert, spv, opt = (os.path.join(tmp, n) for n in (f"p.{stage}", "p.spv", "o.spv"))
        Path(vert).write_text(src, encoding="utf-8")
        for cmd in (["glslangValidator", "-G", "--aml", "--amb", "-o", spv, vert], ["spirv-opt", "-O", spv, "-o", opt]):
            r = subprocess.run(cmd, capture_output=True, text=True)
            if r.returncode != 0:
                raise RuntimeError(f"{cmd[0]} failed on the {pass_name} vertex program:\n{r.stdout}{r.stderr}")
        dis = subprocess.run(["spirv-dis", "--raw-id", opt], capture_output=True, text=True, check=True).stdout
    return sum(1 for line in dis.splitlines() if line.strip().startswith(("%", "Op")))


def render_seconds(graphs: list[CompiledGraph], scene_path: Path, repeats: int = 3,
                   size: tuple[int, int] = (480, 360)) -> list[dict[str, float]]:
    from customlit.render.preview import Renderer, scene_keywords
    from customlit.render.scene_yaml import load_scene

    scene = load_scene(scene_path)
    renderer = Renderer(scene, size)
    renderer.time = 1.0
    best = [{"shadows": float("inf"), "forward": float("inf")} for _ in graphs]
    for g in graphs:  # warm: compile every program once
        renderer.render(g, scene_keywords(scene))
    for _ in range(repeats):
        for i, g in enumerate(graphs):
            t = renderer.render(g, scene_keywords(scene)).timings
            for k in best[i]:
                best[i][k] = min(best[i][k], t[k])
    return best


def main() -> int:
    path = ROOT / "graphs" / "foliage.yaml"
    sway = compile_graph(load_graph(str(path)))
    still = compile_graph(load_graph_text(still_text(path.read_text()), str(path)))
    print(f"{'pass':<13} {'vertex SPIR-V foliage':>22} {'still':>6} {'ratio':>6}")
    for spec in profile_passes(sway.profile):  # with URP 17's MotionVectors
        a, b = vertex_spirv(sway, spec.name), vertex_spirv(still, spec.name)
        print(f"{spec.name:<13} {a:>22} {b:>6} {a / b:>6.2f}")
    a, b = program_spirv(sway, "MotionVectors", "frag"), program_spirv(still, "MotionVectors", "frag")
    print(f"MotionVectors fragment SPIR-V: {a} (the foliage's alpha clip and the motion vector; still {b})")
    (ts, tf), (ss, sf) = ((t["shadows"], t["forward"]) for t in render_seconds([sway, still],
                                                                               ROOT / "scenes" / "foliage.yaml"))
    print(f"llvmpipe, scenes/foliage.yaml 480x360, best of 3: shadow pass {ts * 1e3:.1f} ms vs {ss * 1e3:.1f} ms "
          f"({ts / ss:.2f}x), forward {tf * 1e3:.1f} ms vs {sf * 1e3:.1f} ms ({tf / sf:.2f}x)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
