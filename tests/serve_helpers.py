"""A ``customlit serve`` process for tests: started on a free port, its URL read from what it
prints, stopped (by its own pid) when the test module is done. A process of its own, because the
server's GL context belongs to its event-loop thread."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import time
from contextlib import contextmanager

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


@contextmanager
def running_server(graphs: list[str], scene: str, *extra: str, timeout: float = 90.0):
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    proc = subprocess.Popen([sys.executable, "-m", "customlit", "serve", *graphs, "--scene", scene, "--port", "0",
                             *extra], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env, cwd=ROOT)
    try:
        url = None
        deadline = time.monotonic() + timeout
        while url is None and time.monotonic() < deadline:
            line = proc.stdout.readline()
            if not line:
                if proc.poll() is not None:
                    raise RuntimeError(f"serve exited {proc.returncode}: {proc.stderr.read()}")
                continue
            m = re.search(r"http://\S+/", line)
            url = m.group(0) if m else None
        if url is None:
            raise RuntimeError("serve did not print its URL")
        yield url
    finally:
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
