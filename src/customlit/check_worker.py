"""Persistent glslang worker processes: the check's compiler without a process per compile.

Each worker (``python -m customlit.check_worker``) loads glslang's library once
(check_glslang.py) and then serves requests over its stdin and stdout, one pickled frame each
way. The check sends ``check`` requests (preprocess each stage, key it, parse it where the key is
new: check_distinct.py) and ``compile`` ones (a stage whole); ``preprocess`` then ``parse`` do
the same two steps apart and return glslang's logs, which tests/test_check_glslang.py compares
with the command line's. The check never loads the
library itself: a shader that crashes glslang (a deep enough expression does) kills one worker,
which costs that request its answer (None: the variant is then compiled on its own by
``glslangValidator``, check.py, and reported as it reports it) and is replaced by a new worker
for the next request; the run goes on.

:class:`Pool` runs one worker per ``--jobs`` slot, each driven by a thread of this process
that takes requests from the pool's queue.
"""

from __future__ import annotations

import atexit
import os
import pickle
import struct
import subprocess
import sys
import threading
from collections import deque
from collections.abc import Sequence
from typing import Any

import customlit.check_cache as check_cache
from customlit.check_glslang import Stage, Verdict, digest, load, text_digest

_HEADER = struct.Struct("<Q")
#: What a worker answers first: the library loaded, or why not.
READY, UNAVAILABLE = "ready", "unavailable"


def _send(stream, obj: object) -> None:
    data = pickle.dumps(obj, protocol=pickle.HIGHEST_PROTOCOL)
    stream.write(_HEADER.pack(len(data)) + data)
    stream.flush()


def _receive(stream) -> Any:
    head = stream.read(_HEADER.size)
    if len(head) < _HEADER.size:
        raise EOFError("the worker closed its pipe")
    size = _HEADER.unpack(head)[0]
    data = stream.read(size)
    if len(data) < size:
        raise EOFError("the worker closed its pipe mid-answer")
    return pickle.loads(data)


class _Server:
    """The worker's side: the library, and the shaders kept between a preprocess and its parse."""

    def __init__(self) -> None:
        self.glslang = load()
        self.kept: dict[int, Any] = {}
        self.texts: dict[int, tuple[Stage, str]] = {}  # each handle's stage and preprocessed text
        self.next_id = 0

    def handle(self, op: str, arg: Any) -> Any:
        g = self.glslang
        assert g is not None
        if op == "preprocess":  # [Stage] -> [(handle, the preprocessed text's digest) or (None, None)]
            out = []
            for stage in arg:
                kept = g.kept_preprocess(stage)
                if kept is None:
                    out.append((None, None))
                    continue
                self.next_id += 1
                self.kept[self.next_id] = kept
                self.texts[self.next_id] = (stage, kept.text)
                out.append((self.next_id, text_digest(kept.text)))
            return out
        if op == "parse":  # [(handle, None or another stage, its entry)] -> [Verdict or None (not kept here)]
            return [self._parse(*item) for item in arg]
        if op == "check":  # [(Stage, targets, claims folder, cache folder)] -> [(digest, [(key, ok or None)])]
            return [self._check(*item) for item in arg]
        if op == "compile":  # [Stage] -> [Verdict]
            return [g.compile(s) for s in arg]
        if op == "drop":
            for kept in self.kept.values():
                g.release(kept)
            self.kept.clear()
            self.texts.clear()
            return None
        if op == "abort":  # what a crash inside glslang does to a worker (tests/test_check_worker.py)
            os.abort()
        raise ValueError(f"unknown request {op!r}")

    def _check(self, stage: Stage, targets: list[tuple[tuple[str, ...], str | None, str]], claims: str | None,
               cache: str | None) -> tuple[str | None, list[tuple[str, bool | None]]]:
        """Preprocess ``stage``; then each target (key parts, None or the other stage to parse
        the text as, its entry point) whose key is new is parsed (none without a ``claims``
        folder: the check compiles elsewhere): (the text's digest, per target its key and
        verdict, None where it was not parsed here)."""
        g = self.glslang
        assert g is not None
        kept = g.kept_preprocess(stage)
        if kept is None:
            return None, []
        preprocessed, text = kept.text, text_digest(kept.text)
        out: list[tuple[str, bool | None]] = []
        try:
            for parts, other, entry in targets:
                key = digest(*parts, text)
                if claims is None or (cache is not None and check_cache.accepted([key], cache)) \
                        or not _claim(claims, key):
                    out.append((key, None))  # an earlier run's verdict, or another worker's to give
                elif other is None:
                    verdict, kept = g.parse_kept(kept), None
                    out.append((key, verdict.ok))
                else:
                    again = Stage(stage.language, other, preprocessed, entry=entry, folder=stage.folder)
                    out.append((key, g.compile(again).ok))
        finally:
            if kept is not None:
                g.release(kept)
        return text, out

    def _parse(self, handle: int, other: str | None, entry: str) -> Verdict | None:
        """The kept shader parsed, or its preprocessed text parsed as stage ``other``."""
        g = self.glslang
        assert g is not None
        if other is None:
            kept = self.kept.pop(handle, None)
            return None if kept is None else g.parse_kept(kept)
        if handle not in self.texts:
            return None
        stage, text = self.texts[handle]
        return g.compile(Stage(stage.language, other, text, entry=entry, folder=stage.folder))


def _claim(folder: str, key: str) -> bool:
    """Whether this worker is the first to claim ``key`` (a file created exclusively in
    ``folder``, which every worker of the check shares): each distinct stage is parsed once."""
    try:
        os.close(os.open(os.path.join(folder, key), os.O_CREAT | os.O_EXCL | os.O_WRONLY, 0o600))
        return True
    except FileExistsError:
        return False
    except OSError:  # no claims folder (a check that is over): parse rather than lose a verdict
        return True


def serve() -> None:
    """The worker's loop. The protocol keeps a private copy of stdout: the library's own
    printf output goes to stderr instead, so it cannot corrupt a frame."""
    proto_out = os.fdopen(os.dup(1), "wb")
    os.dup2(2, 1)
    proto_in = sys.stdin.buffer
    server = _Server()
    _send(proto_out, READY if server.glslang is not None else UNAVAILABLE)
    if server.glslang is None:
        return
    while True:
        try:
            op, arg = _receive(proto_in)
        except EOFError:
            return
        _send(proto_out, server.handle(op, arg))


class Worker:
    """One worker process, started on first use and again after it died."""

    def __init__(self) -> None:
        self.proc: subprocess.Popen | None = None
        self.generation = 0  # bumped per start: a handle is only good on the process that made it
        self.lock = threading.Lock()  # one request at a time on the pipe (a driver's, or drop's)

    def _start(self) -> bool:
        env = dict(os.environ)
        src = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
        env["PYTHONPATH"] = os.pathsep.join(p for p in (src, env.get("PYTHONPATH", "")) if p)
        self.proc = subprocess.Popen([sys.executable, "-m", "customlit.check_worker"], stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, env=env)
        self.generation += 1
        try:
            hello = _receive(self.proc.stdout)
        except (EOFError, OSError, pickle.UnpicklingError):
            hello = UNAVAILABLE
        if hello != READY:
            self.close()
            return False
        return True

    def request(self, op: str, arg: Any) -> Any:
        """The worker's answer, or raise :class:`WorkerLost` (the process is then gone)."""
        with self.lock:
            return self._request(op, arg)

    def _request(self, op: str, arg: Any) -> Any:
        if self.proc is None or self.proc.poll() is not None:
            self.close()
            if not self._start():
                raise WorkerLost("the glslang library could not be loaded")
        assert self.proc is not None and self.proc.stdin is not None
        try:
            _send(self.proc.stdin, (op, arg))
            return _receive(self.proc.stdout)
        except (EOFError, OSError, pickle.UnpicklingError) as exc:
            self.close()
            raise WorkerLost(str(exc)) from None

    def close(self) -> None:
        proc, self.proc = self.proc, None
        if proc is None:
            return
        for stream in (proc.stdin, proc.stdout):
            try:
                if stream is not None:
                    stream.close()
            except OSError:
                pass
        try:
            proc.wait(timeout=5)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


class WorkerLost(Exception):
    """A worker died (or never started) while answering."""


class Job:
    """One :meth:`Pool.submit`: its items' answers as they arrive, and whether all have."""

    def __init__(self, items: Sequence[Any]) -> None:
        self.items = items
        self.answers: list[tuple[int, int, Any] | None] = [None] * len(items)
        self.left = 0  # chunks not yet answered
        self.done = threading.Event()

    def result(self) -> list[tuple[int, int, Any] | None]:
        """Each item's answer as (worker index, its generation, answer), in item order; None
        for an item whose worker died."""
        self.done.wait()
        return self.answers


class Pool:
    """``size`` workers, each driven by a thread of this process that takes the next chunk of
    requests from one queue: jobs are answered in the order they were submitted, and a caller
    may submit the next graph's stages while the workers still answer the last one's (so the
    workers never wait on this process between graphs)."""

    def __init__(self, size: int) -> None:
        self.workers = [Worker() for _ in range(max(1, size))]
        self.lost = 0  # requests whose worker died answering them
        self._queue: deque[tuple[Job, str, list[int]] | None] = deque()
        self._ready = threading.Condition()
        self._drivers: list[threading.Thread] = []

    def available(self) -> bool:
        """Whether a worker can load the library (asked once, of the first worker)."""
        try:
            self.workers[0].request("drop", None)
            return True
        except WorkerLost:
            return False

    def submit(self, op: str, items: Sequence[Any], chunk: int = 4) -> Job:
        """Queue ``op`` for every item, ``chunk`` items a request; returns at once."""
        job = Job(items)
        chunks = [list(range(i, min(i + chunk, len(items)))) for i in range(0, len(items), max(1, chunk))]
        if not chunks:
            job.done.set()
            return job
        job.left = len(chunks)
        with self._ready:
            if not self._drivers:
                self._drivers = [threading.Thread(target=self._drive, args=(w,), daemon=True)
                                 for w in range(len(self.workers))]
                for t in self._drivers:
                    t.start()
            self._queue.extend((job, op, c) for c in chunks)
            self._ready.notify_all()
        return job

    def map(self, op: str, items: Sequence[Any], chunk: int = 4) -> list[tuple[int, int, Any] | None]:
        """:meth:`submit`, then wait for its answers."""
        return self.submit(op, items, chunk).result()

    def _drive(self, w: int) -> None:
        worker = self.workers[w]
        while True:
            with self._ready:
                while not self._queue:
                    self._ready.wait()
                task = self._queue.popleft()
            if task is None:  # close(): one sentinel per driver
                return
            job, op, take = task
            try:
                answers = worker.request(op, [job.items[i] for i in take])
                gen = worker.generation
                for i, a in zip(take, answers, strict=True):
                    job.answers[i] = (w, gen, a)
            except Exception:  # WorkerLost, or anything else: the chunk is unanswered, never the job stuck
                if worker.proc is not None and worker.proc.poll() is None:
                    worker.close()  # a request that failed half-written leaves the pipe unusable
                with self._ready:
                    self.lost += len(take)
            with self._ready:
                job.left -= 1
                if job.left == 0:
                    job.done.set()

    def drop(self) -> None:
        """Release every kept shader (the workers stay up for the next graph)."""
        for worker in self.workers:
            if worker.proc is not None and worker.proc.poll() is None:
                try:
                    worker.request("drop", None)
                except WorkerLost:
                    pass

    def close(self) -> None:
        with self._ready:
            drivers, self._drivers = self._drivers, []
            self._queue.extend([None] * len(drivers))
            self._ready.notify_all()
        for t in drivers:
            t.join()
        for worker in self.workers:
            worker.close()


_pools: dict[int, Pool | None] = {}
_pools_lock = threading.Lock()


def pool(size: int) -> Pool | None:
    """This process's pool of ``size`` workers (kept for the next graph, closed at exit), or
    None where the library cannot be loaded."""
    with _pools_lock:
        if size not in _pools:
            if not _pools:
                atexit.register(close_all)
            p: Pool | None = Pool(size)
            assert p is not None
            if not p.available():
                p.close()
                p = None
            _pools[size] = p
        return _pools[size]


def close_all() -> None:
    with _pools_lock:
        for p in _pools.values():
            if p is not None:
                p.close()
        _pools.clear()


def verdicts(results: Sequence[tuple[int, int, Any] | None]) -> list[Verdict | None]:
    return [None if r is None else r[2] for r in results]


if __name__ == "__main__":
    serve()
