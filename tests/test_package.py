"""The wheel ships the templates, grammar and library modules: a non-editable install works."""

from __future__ import annotations

import subprocess
import sys
import zipfile

from conftest import ROOT


def test_wheel_contains_templates_and_library(tmp_path):
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w",
                    str(tmp_path), str(ROOT)], check=True, capture_output=True)
    wheel = next(tmp_path.glob("customlit-*.whl"))
    names = set(zipfile.ZipFile(wheel).namelist())
    for rel in (ROOT / "templates").rglob("*"):
        if rel.is_file() and "__pycache__" not in rel.parts:
            assert "customlit/templates/" + rel.relative_to(ROOT / "templates").as_posix() in names
    for must in ("customlit/lang/grammar.lark", "customlit/runtime/preview.hlsl", "customlit/models/lit/lit.hlsl",
                 "customlit/models/lightloop.hlsl", "customlit/py.typed", "customlit/nodes/shadergraph.hlsl",
                 "customlit/nodes/shadergraph_textures.hlsl", "customlit/models/hair/hair.hlsl",
                 "customlit/models/hair/HairChiang_130x32.png", "customlit/models/cloth/ClothDFG_257x129.png"):
        assert must in names


# Packages only the tests and the benchmarks use: none may be needed to import customlit or to build.
NOT_RUNTIME = ("pytest", "_pytest", "hypothesis", "jsonschema", "matplotlib", "MaterialX", "starlette", "uvicorn",
               "websockets", "watchfiles", "httpx", "playwright", "tqdm")


def _readme_commands() -> list[str]:
    """The command lines of the README's Quick start block."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text.split("## Quick start", 1)[1]
    block = section.split("```bash\n", 1)[1].split("```", 1)[0]
    return [line for line in block.splitlines() if line.strip()]


def test_ci_runs_the_readme_test_command():
    commands = _readme_commands()
    assert len(commands) == 2, commands  # install-and-build, then the tests
    test_command = commands[1]
    assert "pytest" in test_command and ".[test]" in test_command
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8").splitlines()
    assert test_command in ci, f".ci/run does not run the README's test command {test_command!r}"


def test_runtime_dependencies_exclude_test_and_bench_packages():
    import tomllib

    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]

    def names(reqs: list[str]) -> set[str]:
        return {r.split(">")[0].split("=")[0].split("[")[0].strip().lower() for r in reqs}

    runtime = names(project["dependencies"])
    extras = project["optional-dependencies"]
    assert not runtime & {n.lower() for n in NOT_RUNTIME}, runtime
    assert {"pytest", "hypothesis", "jsonschema", "materialx"} <= names(extras["test"])  # test_cloth_zeltner
    assert {"matplotlib", "materialx"} <= names(extras["bench"])


def test_customlit_imports_and_builds_without_test_or_bench_packages(tmp_path):
    """Every module imports, and a build runs, with the test and bench packages made unimportable
    (a finder that refuses them), as on a machine with only the run-time dependencies."""
    script = f"""
import importlib, pkgutil, sys

class Refuse:
    def find_spec(self, name, path=None, target=None):
        if name.split('.')[0] in {NOT_RUNTIME!r}:
            raise ImportError('not a run-time dependency: ' + name)
        return None

for name in list(sys.modules):
    if name.split('.')[0] in {NOT_RUNTIME!r}:
        del sys.modules[name]
sys.meta_path.insert(0, Refuse())
import customlit
for info in pkgutil.walk_packages(customlit.__path__, 'customlit.'):
    if not info.name.endswith('.__main__'):  # that one runs the CLI
        importlib.import_module(info.name)
from customlit.cli import main
sys.exit(main(['build', {str(ROOT / 'graphs' / 'lit.yaml')!r}, '--out', {str(tmp_path / 'out')!r}]))
"""
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "out" / "Lit.shader").is_file()


def test_the_wheel_holds_the_product_only():
    """The measurements that rewrite the project's docs and the generators of textures/ live in the
    repository's bench/ and tools/, outside the package: no module under src/customlit climbs from
    its own file to the checkout's docs/ or textures/ (issue 18); the package ships the instruments
    (customlit.measure) and the ``customlit bench`` command, not the doc regenerators."""
    import re

    import tomllib

    climb = re.compile(r"(dirname\(.*){3,}|parents\[[2-9]\]")
    offenders = []
    for path in (ROOT / "src" / "customlit").rglob("*.py"):
        for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
            if "__file__" in line and (climb.search(line) or re.search(r"[\"'](docs|textures)[\"']", line)):
                offenders.append(f"{path.relative_to(ROOT)}:{n}")
    assert not offenders, offenders
    packages = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["tool"]["setuptools"]["packages"]
    assert "customlit.measure" in packages and "customlit.bench" in packages
    assert not (ROOT / "src" / "customlit" / "bench" / "hair_accuracy.py").exists()
    assert (ROOT / "tools" / "toon_ramp.py").is_file() and (ROOT / "bench" / "harness.py").is_file()
