"""The PFD page over HTTP: the files of ``web/`` (shipped in the package, no build step, no
CDN) and ``/config.json`` (the station's configuration for the page). A thread of the station
process; read-only, GET only, nothing outside ``web/`` is served. No rclpy here."""

from __future__ import annotations

import json
import threading
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path

__all__ = ["WEB_DIR", "PageServer"]

WEB_DIR = Path(__file__).resolve().parent / "web"
TYPES = {
    ".html": "text/html; charset=utf-8",
    ".js": "text/javascript; charset=utf-8",
    ".css": "text/css; charset=utf-8",
    ".json": "application/json",
    ".png": "image/png",
    ".svg": "image/svg+xml",
}


class PageServer:
    """Serves WEB_DIR and ``/config.json`` (``config``) on host:port in a daemon thread."""

    def __init__(self, host: str, port: int, config: dict, web_dir: Path = WEB_DIR):
        files = {"/" + p.name: p for p in web_dir.iterdir() if p.is_file() and p.suffix in TYPES}
        files["/"] = web_dir / "index.html"
        body = json.dumps(config).encode()

        class Handler(BaseHTTPRequestHandler):
            def do_GET(self):  # noqa: N802 - http.server's name
                path = self.path.split("?", 1)[0]
                if path == "/config.json":
                    data, ctype = body, TYPES[".json"]
                elif path in files:
                    data, ctype = files[path].read_bytes(), TYPES[files[path].suffix]
                else:
                    self.send_error(HTTPStatus.NOT_FOUND)
                    return
                self.send_response(HTTPStatus.OK)
                self.send_header("Content-Type", ctype)
                self.send_header("Content-Length", str(len(data)))
                self.send_header("Cache-Control", "no-store")
                self.end_headers()
                self.wfile.write(data)

            def log_message(self, fmt, *args):  # no line per request in the node's log
                pass

        self.httpd = ThreadingHTTPServer((host, port), Handler)
        self.httpd.daemon_threads = True
        self.port = self.httpd.server_address[1]
        self._thread = threading.Thread(target=self.httpd.serve_forever, name="pfd-http", daemon=True)
        self._thread.start()

    def close(self) -> None:
        self.httpd.shutdown()
        self.httpd.server_close()
