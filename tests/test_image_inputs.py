"""Image files a graph or scene names: an environment or a texture that is not an image is a
positioned error at the line that names it, and nothing is copied into the build."""

from __future__ import annotations

from cli_errors import HEAD, fails_cleanly

from conftest import ROOT

LIT = str(ROOT / "graphs" / "lit.yaml")


def test_scene_environment_that_is_not_an_image(run_cli, tmp_path):
    (tmp_path / "sky.png").write_text("not a png", encoding="utf-8")
    scene = tmp_path / "scene.yaml"
    text = (ROOT / "scenes" / "sphere.yaml").read_text(encoding="utf-8")
    start = text.index("environment:")
    end = text.index("\n", text.index("\n", start) + 1)  # 'environment:' and its first line
    rest = text[end + 1:]
    while rest.startswith("  "):  # drop the rest of the block
        rest = rest[rest.index("\n") + 1:]
    scene.write_text(text[:start] + "environment: {type: equirect, path: sky.png}\n" + rest, encoding="utf-8")
    code, _, err = run_cli("preview", LIT, "--scene", scene, "--out", tmp_path / "x.png", "--size", 32, 32)
    fails_cleanly(code, err, f"{scene}:", "not an image")


def test_texture_file_that_is_not_an_image_is_not_copied(run_cli, write, tmp_path):
    (tmp_path / "t.png").write_text("not a png", encoding="utf-8")
    path = write("g.yaml", HEAD + "properties:\n  _T: {type: texture2d, file: t.png}\n")
    code, _, err = run_cli("build", path, "--out", tmp_path / "out")
    fails_cleanly(code, err, f"{path}:5:31:", "not an image")
    assert not (tmp_path / "out").exists()

