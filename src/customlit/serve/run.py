"""Running ``customlit serve``: the session, the uvicorn server and the file watcher in one loop.

Everything (compiles, the moderngl plan renderer, the watcher, the sockets) runs on the event
loop's thread: the headless GL context is current on the thread that made it, and a viewer has
one user, for whom a plan (tens of milliseconds) is not worth a second thread's locking.
"""

from __future__ import annotations

import asyncio
import os
import socket
import sys
import webbrowser

from customlit.errors import CustomLitError, SourcePos
from customlit.serve.app import Session, create_app, watch

#: What the server prints once it listens (tests and scripts read the URL from it).
READY = "customlit serve: http://{host}:{port}/"


def _check_paths(graphs: list[str], scene: str) -> None:
    for path in [*graphs, scene]:
        if not os.path.isfile(path):
            raise CustomLitError(f"'{path}' does not exist or is not a file", SourcePos("<command line>", 1, 1))


def _listening_socket(host: str, port: int) -> socket.socket:
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    s = socket.socket(family, socket.SOCK_STREAM)
    s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        s.bind((host, port))
    except OSError as exc:
        s.close()
        raise CustomLitError(f"cannot listen on {host}:{port}: {exc.strerror}", SourcePos("<command line>", 1, 1),
                             "choose another --port (0: any free port)") from None
    s.listen(16)
    return s


def serve(graphs: list[str], scene: str, host: str = "127.0.0.1", port: int = 8765,
          open_browser: bool = False, allowed_hosts: tuple[str, ...] = ()) -> int:
    """Serve until interrupted. Graph errors do not stop it: the page shows them."""
    import uvicorn  # the [serve] extra: imported here so customlit imports without it


    _check_paths(graphs, scene)
    session = Session.open(graphs, scene)
    app = create_app(session, allowed_hosts)
    sock = _listening_socket(host, port)
    bound = sock.getsockname()[1]
    shown = f"[{host}]" if ":" in host else host
    config = uvicorn.Config(app, log_level="warning", ws="websockets-sansio", lifespan="off")
    server = uvicorn.Server(config)

    async def main() -> None:
        stop = asyncio.Event()
        watcher = asyncio.create_task(watch(session, stop))
        serving = asyncio.create_task(server.serve(sockets=[sock]))
        while not server.started and not serving.done():
            await asyncio.sleep(0.02)
        print(READY.format(host=shown, port=bound), flush=True)
        for g in session.graphs:
            if g.error is not None:
                print(g.error["text"], file=sys.stderr, flush=True)
        if open_browser:

            webbrowser.open(f"http://{shown}:{bound}/")
        await serving
        stop.set()
        await watcher

    asyncio.run(main())
    return 0
