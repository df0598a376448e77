"""One BLAS thread for the preview's small matrix products.

The tone map multiplies a (pixels x 3) image by 3x3 colour matrices. NumPy hands ``@`` to
OpenBLAS, which splits even a K=3 product over every core; on a busy machine (a CI runner, a
laptop compiling shaders) those threads wait on each other and one 512x512 product took about a
second instead of a few milliseconds, most of a ``watch`` save. Each output element is the same
three-term dot product whichever thread computes it, so the result is bit for bit the same with
one thread: only the time changes. Without threadpoolctl (a dependency, but a missing one only
costs speed) nothing is limited.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator


@contextlib.contextmanager
def one_blas_thread() -> Iterator[None]:
    """Run the block with BLAS on one thread (restored afterwards)."""
    try:
        from threadpoolctl import threadpool_limits  # lazy: it inspects the loaded libraries
    except ImportError:  # pragma: no cover - a dependency; speed only
        yield
        return
    with threadpool_limits(limits=1, user_api="blas"):
        yield
