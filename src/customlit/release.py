"""The package's version, below every module that stamps it (the API's build stamp, the CLI's
``--version`` and JSON, the bench's report), so none of them imports the package's ``__init__``,
which imports the API lazily (a cycle through ``customlit`` itself)."""

#: The package version (pyproject.toml reads it from here; ``customlit.__version__`` re-exports it).
__version__ = "0.1.0"
