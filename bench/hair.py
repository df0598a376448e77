"""Benchmark: hair (Karis) accuracy against the Chiang ground truth and its cost against lit.

    python bench/hair.py [--quick]

Writes docs/hair_accuracy.png and the tables in docs/hair.md; see customlit.bench.hair_accuracy.
"""

from __future__ import annotations

from customlit.bench.hair_accuracy import main

if __name__ == "__main__":
    main()
