"""customlit: a shader-graph compiler for custom lighting models in Unity URP.

The public API (docs/api.md): :func:`load`, :func:`build`, :func:`check`, :func:`variants` and
:func:`probe`, their frozen result types, and :class:`CustomLitError`, the one exception every
bad input raises. Importing this package loads only these small modules; the compiler, lark and
moderngl are imported by the first call that needs them.
"""

from __future__ import annotations

import sys
import types
from typing import TYPE_CHECKING, Any

from customlit.release import __version__  # noqa: F401 (the package's version, defined below its readers)

#: The API's names and the module each lives in, imported on first use (PEP 562), so
#: ``import customlit`` costs what it did before there was an API (well under a millisecond).
_LAZY = {
    **dict.fromkeys(("BuildResult", "CheckResult", "Note", "OutputFile", "PassVariants", "VariantResult", "build",
                     "check", "load", "variants", "version"), "customlit.api"),
    **dict.fromkeys(("CustomLitError", "CustomLitWarning", "SourcePos"), "customlit.errors"),
}

if TYPE_CHECKING:  # what type checkers and editors see
    from customlit.api import (
        BuildResult,
        CheckResult,
        Note,
        OutputFile,
        PassVariants,
        VariantResult,
        build,
        check,
        load,
        variants,
        version,
    )
    from customlit.errors import CustomLitError, CustomLitWarning, SourcePos


def __getattr__(name: str) -> Any:
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module 'customlit' has no attribute {name!r}")
    import importlib

    value = getattr(importlib.import_module(module), name)
    globals()[name] = value  # later lookups are plain attribute reads
    return value


def probe(graph: Any, samples: dict[str, Any], **options: Any) -> Any:
    """Evaluate a graph's lighting model on the GPU for arrays of samples: an (n, 3) float32
    array (see README's *The probe* and :func:`customlit.render.probe.probe` for the options)."""
    from customlit.render.probe import probe as _probe

    return _probe(graph, samples, **options)


class _Package(types.ModuleType):
    """The package's module type: ``customlit.check`` stays the API function after the module
    ``customlit/check.py`` (the compile checks it runs) is imported, which would otherwise rebind
    the package attribute to the module. ``from customlit.check import ...`` is unaffected."""

    def __setattr__(self, name: str, value: Any) -> None:
        if name in _FUNCTIONS_OVER_MODULES and isinstance(value, types.ModuleType):
            return
        super().__setattr__(name, value)


_FUNCTIONS_OVER_MODULES = frozenset({"check"})
sys.modules[__name__].__class__ = _Package

__all__ = [
    "BuildResult",
    "CheckResult",
    "CustomLitError",
    "CustomLitWarning",
    "Note",
    "OutputFile",
    "PassVariants",
    "SourcePos",
    "VariantResult",
    "__version__",
    "build",
    "check",
    "load",
    "probe",
    "variants",
    "version",
]
