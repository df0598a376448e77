"""customlit: a shader-graph compiler for custom lighting models in Unity URP."""


def probe(graph, samples, **options):
    """Evaluate a graph's lighting model on the GPU; see :mod:`customlit.render.probe`."""
    from customlit.render.probe import probe as _probe

    return _probe(graph, samples, **options)
