"""The ``customlit lut`` command line, apart from the table code: the CLI builds every
subcommand's parser on each run, and the table code needs numpy, which a build does not."""

from __future__ import annotations

import argparse

#: Default skin table size (width = N·L, height = curvature): the smallest whose bilinear-sampled
#: maximum error against the direct integral is at most 0.5/255 (docs/skin.md, chart).
DEFAULT_SIZE = (65, 32)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("model", choices=["skin"], help="the model whose table to write")
    p.add_argument("--size", nargs=2, type=int, metavar=("W", "H"), default=list(DEFAULT_SIZE))
    p.add_argument("--fit", action="store_true", help="tabulate Simon Yeung's analytic fit instead")
    p.add_argument("--out", required=True)
