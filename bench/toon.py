"""Benchmark: the SPIR-V cost of graphs/toon.yaml (a custom lighting model) against lit, and its
variant counts, per URP profile.

    python bench/toon.py

See customlit.bench.toon_cost.
"""

from __future__ import annotations

from customlit.bench.toon_cost import main

if __name__ == "__main__":
    main()
