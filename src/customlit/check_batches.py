"""Where a check's batches of distinct programs run: local threads (each starting glslang
processes) by default, or a Dask distributed cluster (``--scheduler ADDRESS``).

Results come back in batch order whatever order they finish in, so the output does not depend
on the executor. A batch is a pure function of its data (check_distinct.compile_batch), so the
scheduler re-running one after its worker died (Dask reschedules the tasks of a lost worker)
neither loses nor duplicates a result. A batch that still fails on the cluster (retries spent,
an exception on the worker) comes back as ``None``: its programs are then compiled here, one
variant at a time, so what is reported is what a local run reports.
"""

from __future__ import annotations

import os
import socket
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import TypeVar

from customlit.errors import CustomLitError, SourcePos

B = TypeVar("B")
R = TypeVar("R")

#: Re-runs of a batch that raised on a worker (a lost worker's tasks are rescheduled by Dask
#: itself, up to its ``distributed.scheduler.allowed-failures``).
RETRIES = 2
#: Seconds to wait for the scheduler to answer before the check stops with an error.
CONNECT_TIMEOUT_S = 10


def default_jobs() -> int:
    """Local threads (each driving one compiler process at a time) without ``--jobs``."""
    return min(4, os.cpu_count() or 2)


def run_batches(fn: Callable[[B], R], batches: Sequence[B], jobs: int | None = None, scheduler: object = None,
                progress: Callable[[int, int], None] | None = None) -> list[R | None]:
    """``fn`` of every batch, in batch order; ``None`` for a batch the cluster could not run.
    ``scheduler``: a Dask client (:func:`connect`) or a scheduler's address, or None for local threads."""
    if not batches:
        return []
    if scheduler is not None:
        return _on_dask(fn, batches, scheduler, progress)
    out: list[R | None] = []
    with ThreadPoolExecutor(max_workers=jobs or default_jobs()) as pool:
        for i, result in enumerate(pool.map(fn, batches)):
            out.append(result)
            if progress is not None:
                progress(i + 1, len(batches))
    return out


def scheduler_error(address: str, exc: BaseException) -> CustomLitError:
    return CustomLitError(f"cannot reach the Dask scheduler at {address!r} ({exc.__class__.__name__}: {exc})",
                          SourcePos("<command line>", 1, 1),
                          "start one (dask scheduler; dask worker ADDRESS on each machine) and pass its address, "
                          "e.g. --scheduler tcp://10.0.0.5:8786")


def connect(address: str):
    """A Dask client of the scheduler at ``address``, or a positioned error saying why not."""
    try:
        from distributed import Client  # lazy: an optional extra, and seconds to import
    except ImportError:
        raise CustomLitError("--scheduler needs Dask distributed, which is not installed",
                             SourcePos("<command line>", 1, 1),
                             "pip install 'customlit[dask]', or leave out --scheduler to compile locally") from None
    try:
        _reachable(address)
        return Client(address, set_as_default=False, timeout=CONNECT_TIMEOUT_S)
    except (OSError, TimeoutError, ValueError) as exc:
        raise scheduler_error(address, exc) from None


def _reachable(address: str) -> None:
    """Raise (ValueError, OSError) unless ``address`` parses and, for TCP, accepts a connection:
    before a Client exists, since a Client that failed to connect hangs the interpreter's exit
    for its close timeout and prints a traceback there."""

    from distributed.comm.addressing import parse_address, parse_host_port  # lazy: see connect()
    from distributed.comm.registry import get_backend

    scheme, location = parse_address(address)
    get_backend(scheme)  # ValueError naming the known schemes
    if scheme in ("tcp", "tls"):
        host, port = parse_host_port(location)
        with socket.create_connection((host, port), timeout=CONNECT_TIMEOUT_S):
            pass


def _on_dask(fn: Callable[[B], R], batches: Sequence[B], scheduler: object,
             progress: Callable[[int, int], None] | None) -> list[R | None]:
    own = isinstance(scheduler, str)
    client = connect(scheduler) if own else scheduler
    try:
        futures = client.map(fn, list(batches), pure=False, retries=RETRIES)
        out: list[R | None] = []
        for done, future in enumerate(futures, 1):  # batch order, not completion order
            try:
                out.append(future.result())
            except Exception:  # noqa: BLE001 - compiled locally instead (see the module docstring)
                out.append(None)
            if progress is not None:
                progress(done, len(futures))
        return out
    finally:
        if own:
            client.close()
