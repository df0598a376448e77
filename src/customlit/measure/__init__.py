"""Instruments a user's own measurements are built on (``customlit bench``, the tests): SPIR-V
instruction counts, llvmpipe timing per light and the models' accuracy evaluators. Nothing here
finds the checkout or writes into it; the project's own doc and asset regenerators live in the
repository's ``bench/`` and ``tools/`` folders."""
