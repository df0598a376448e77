"""The ``customlit bench`` command line, apart from the measurements: the CLI builds every
subcommand's parser on each run, and bench/command.py imports the charts, the accuracy kernels
and the probe (about 2.7 s of imports on 2 busy cores), which a ``watch`` or ``build`` does not
need (as lighting/lut_args.py for ``lut``)."""

from __future__ import annotations

import argparse
import os

DEFAULT_OUT = os.path.join("bench", "results")


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("graphs", nargs="*", metavar="GRAPH", help="your graphs, measured beside the models' option sets")
    p.add_argument("--quick", action="store_true",
                   help="a tiny configuration (two option sets per model, small sizes, few repeats): a smoke run")
    p.add_argument("--out", default=DEFAULT_OUT, metavar="DIR", help=f"where report.md, results.json and the "
                   f"charts go (default {DEFAULT_OUT})")
    p.add_argument("--models", metavar="M,...",
                   help="the lighting models whose option sets to measure (default: every model that takes light)")
    p.add_argument("--scene", metavar="SCENE", help="the scene the preview latency is measured under "
                   "(default: a sphere under a sun and a sky)")
