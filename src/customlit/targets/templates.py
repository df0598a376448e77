"""The jinja2 environment over templates/ (shipped inside the package as customlit.templates).

Templates hold file structure only; every expression and statement in them comes from the
emitters. ``StrictUndefined`` turns a misspelt template variable into an error, not a blank.
"""

from __future__ import annotations

import functools
from importlib import resources

import jinja2


@functools.lru_cache(maxsize=1)
def environment() -> jinja2.Environment:
    root = resources.files("customlit.templates")
    return jinja2.Environment(
        loader=jinja2.FunctionLoader(lambda name: _load(root, name)),
        undefined=jinja2.StrictUndefined,
        keep_trailing_newline=True,
        trim_blocks=False,
        autoescape=False,
    )


def _load(root, name: str):
    path = root.joinpath(*name.split("/"))
    if not path.is_file():
        return None
    return path.read_text(encoding="utf-8"), name, lambda: True


def template_text(name: str) -> str:
    return resources.files("customlit.templates").joinpath(*name.split("/")).read_text(encoding="utf-8")
