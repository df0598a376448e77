"""What the code and the docs cite is in the repository: a user's clone has no ``shared/``
design folder, so no source file, doc or README may send a reader there (the model documentation
the code relies on is docs/models.md and the model pages)."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CITED = re.compile(r"\bshared/|\b(MODELS|LAYERS|DESIGN|URP)\.md\b")


def _cited_files() -> list[Path]:
    files = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
    for ext in ("*.py", "*.hlsl", "*.lark"):
        files += sorted((ROOT / "src" / "customlit").rglob(ext))
    return files


def test_no_file_cites_the_design_folder():
    hits = [f"{p.relative_to(ROOT)}:{n}: {line.strip()}" for p in _cited_files()
            for n, line in enumerate(p.read_text(encoding="utf-8").splitlines(), 1) if CITED.search(line)]
    assert hits == []


def test_every_model_page_the_code_cites_exists():
    cited = {m for p in _cited_files() for m in re.findall(r"docs/(\w+)\.md", p.read_text(encoding="utf-8"))}
    assert cited >= {"hair", "cloth", "skin", "models"}
    assert [m for m in sorted(cited) if not (ROOT / "docs" / f"{m}.md").is_file()] == []
