"""Benchmark: the SPIR-V cost of graphs/toon.yaml (a custom lighting model) against lit, and its
variant counts, per URP profile.

    python -m bench.toon

See bench/toon_cost.py.
"""

from __future__ import annotations

from bench.toon_cost import main

if __name__ == "__main__":
    main()
