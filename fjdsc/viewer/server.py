"""The meshcat server process of the live viewer, bound to 127.0.0.1 only.

``python -m fjdsc.viewer.server [--port P] [--exit-with-parent]`` prints ``zmq_url=...`` and
``web_url=...`` (or one ``error=...`` line and exits 1), then serves until
killed. meshcat's own server takes no HTTP port and lets tornado listen on
every interface; this one listens on the loopback address only, on port P
or on the first free port from 7000 on.
"""

from __future__ import annotations

import argparse
import os
import sys
import threading

#: The only address the viewer ever binds.
HOST = "127.0.0.1"


def _loopback_bridge_class():
    import tornado.web
    from meshcat.servers.zmqserver import ZMQWebSocketBridge

    class NoFavicon(tornado.web.RequestHandler):
        """Answers the browser's favicon request with 204, instead of a 404 in the page's console."""

        def get(self) -> None:
            self.set_status(204)

    class LoopbackBridge(ZMQWebSocketBridge):
        """meshcat's bridge with its HTTP and websocket server on the loopback address."""

        def make_app(self):
            app = super().make_app()
            app.add_handlers(r".*", [(r"/favicon\.ico", NoFavicon)])
            listen = app.listen

            def listen_on_loopback(port, **kwargs):
                kwargs["address"] = HOST
                return listen(port, **kwargs)

            app.listen = listen_on_loopback
            return app

    return LoopbackBridge


def _exit_when_stdin_closes() -> None:
    """End this process when the parent's end of stdin closes (the parent exited, however it died)."""
    sys.stdin.read()
    os._exit(0)


def main(argv: list[str] | None = None) -> int:
    """Start the server; return 1 (after an ``error=`` line) when the port cannot be bound."""
    parser = argparse.ArgumentParser(prog="python -m fjdsc.viewer.server")
    parser.add_argument("--port", type=int, default=None, help="HTTP port (default: first free from 7000)")
    parser.add_argument("--exit-with-parent", action="store_true",
                        help="exit when stdin reaches end of file (the parent holds a pipe to it)")
    args = parser.parse_args(argv)
    if args.exit_with_parent:
        threading.Thread(target=_exit_when_stdin_closes, daemon=True).start()
    try:
        bridge = _loopback_bridge_class()(host=HOST, port=args.port)
    except OSError as e:
        what = f"port {args.port}" if args.port is not None else "a free port"
        print(f"error=cannot listen on {what} of {HOST}: {e.strerror or e}", flush=True)
        return 1
    except Exception as e:  # meshcat raises a plain Exception when no port in its range is free
        print(f"error={e}", flush=True)
        return 1
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    try:
        bridge.run()
    except KeyboardInterrupt:
        pass
    return 0


if __name__ == "__main__":  # pragma: no cover - run as a subprocess
    sys.exit(main())
