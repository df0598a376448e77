"""The pipeline driver: a graph compiled to per-pass surface functions, the vertex stages, the
packed interpolators and the checked library (``pipeline.compile_graph``), which every target
prints and none re-derives. Below the targets, above the IR and the emitters."""
