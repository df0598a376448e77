"""Saving the bench's charts. matplotlib is the ``[bench]`` extra, imported by the callers that
draw (lazily, so ``customlit`` runs without it); this module only writes the finished figure."""

from __future__ import annotations

import io

from customlit.files import write_file_atomically


def save_figure(fig, path: str, dpi: int = 110) -> None:
    """Save a matplotlib figure as a PNG atomically (an interrupted run leaves no half chart) and close it."""
    import matplotlib.pyplot as plt  # lazy: the [bench] extra, needed only once a chart is drawn

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    plt.close(fig)
    write_file_atomically(path, buf.getvalue())
