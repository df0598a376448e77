"""The same input gives byte-identical output, whatever the order of keys in the YAML."""

from __future__ import annotations

import shutil

import yaml

from conftest import GRAPHS, reverse_keys


def _build(run_cli, graph, out, *extra):
    # One GUID namespace: the default one derives from --out, and these builds compare folders.
    code, _, err = run_cli("build", graph, "--out", out, "--guid-namespace", "same", *extra)
    assert code == 0, err
    # The build manifest names the graph's path (which differs here); tests/test_manifest.py tests it.
    return {str(p.relative_to(out)): p.read_bytes() for p in sorted(out.rglob("*"))
            if p.is_file() and p.name != ".customlit.manifest.json"}


def test_two_builds_are_byte_identical(run_cli, tmp_path):
    for target in ("urp", "glsl"):
        a = _build(run_cli, GRAPHS[0], tmp_path / f"a_{target}", "--target", target)
        b = _build(run_cli, GRAPHS[0], tmp_path / f"b_{target}", "--target", target)
        assert a == b


def test_output_does_not_depend_on_yaml_key_order(run_cli, tmp_path):
    for graph in GRAPHS:
        data = yaml.safe_load(graph.read_text())
        shuffled = tmp_path / "shuffled" / graph.name
        shuffled.parent.mkdir(exist_ok=True)
        # customlit: 1 must stay first; everything below is reversed, recursively.
        rest = reverse_keys({k: v for k, v in data.items() if k != "customlit"})
        for prop in rest.get("properties", {}).values():  # shipped files stay where they are
            if isinstance(prop, dict) and "file" in prop:
                prop["file"] = str((graph.parent / prop["file"]).resolve())
        for node in rest.get("nodes", {}).values():  # so do sub-graph files (tests/test_subgraph.py
            if isinstance(node, dict) and node.get("type") == "SubGraph":  # shuffles those too)
                node["graph"] = str((graph.parent / node["graph"]).resolve())
        for node in rest.get("nodes", {}).values():  # an HLSL file must stay under the graph's folder:
            if isinstance(node, dict) and node.get("type") == "CustomFunction" and "file" in node:  # copy it
                (shuffled.parent / node["file"]).parent.mkdir(parents=True, exist_ok=True)
                shutil.copyfile(graph.parent / node["file"], shuffled.parent / node["file"])
        shuffled.write_text(yaml.safe_dump({"customlit": 1, **rest}, sort_keys=False))
        for target in ("urp", "glsl"):
            a = _build(run_cli, graph, tmp_path / f"orig_{graph.stem}_{target}", "--target", target)
            b = _build(run_cli, shuffled, tmp_path / f"shuf_{graph.stem}_{target}", "--target", target)
            assert a == b, graph.name
