"""``customlit bench``: a user's own measurements of speed against accuracy, on their GPU.

Every model and option set (from the model specs, so a new model or option joins with no edit
here), the user's own graphs, codegen beside MaterialX, check throughput, preview latency, probe
throughput and scale, written as ``report.md``, ``results.json`` and PNG charts. The instruments
are :mod:`customlit.measure`'s; this package runs them and writes what they found."""
