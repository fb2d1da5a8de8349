"""The live console's web server: stdlib http.server in threads, server-sent events.

    GET  /                  the page (static/index.html)
    GET  /static/<file>     its script, style and uPlot (only the files of static/)
    GET  /api/info          the case, its thrusters, sensors, manual actions and criteria
    GET  /api/stream        server-sent events: an update every UPDATE_PERIOD s, then `end`
    POST /api/action        {"name": <manual action>, "values": {<editable path>: value}}
    POST /api/control       {"op": "pause" | "resume" | "faster" | "slower" | "end"}

What the page sends is untrusted (any page in the same browser can send requests to
127.0.0.1): a POST must be JSON with the X-Hilbench header (a cross-site page cannot add
one without a CORS preflight, which this server never grants), at most MAX_BODY bytes;
the Host header must name this server (no DNS rebinding); off loopback every request
carries the session's token. Actions are then checked against the case's `manual:`
declarations (LiveSession.submit). The page writes text with textContent only, and the
Content-Security-Policy allows scripts and styles from this server alone.
"""

from __future__ import annotations

import contextlib
import hmac
import ipaddress
import json
import secrets
import socket
import threading
import time
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from importlib import resources
from typing import Any
from urllib.parse import parse_qs, urlsplit

from hilbench.live.session import LiveSession, RequestError

UPDATE_PERIOD = 0.2  # s between updates: five a second
EVALUATE_PERIOD = 1.0  # s between previews of the criteria (at least; longer as the log grows)
MAX_BODY = 4096  # bytes of a POST
MAX_STREAMS = 8  # pages watching at once
STATIC = {
    "index.html": "text/html; charset=utf-8",
    "live.js": "text/javascript; charset=utf-8",
    "live.css": "text/css; charset=utf-8",
    "uPlot.iife.min.js": "text/javascript; charset=utf-8",
    "uPlot.min.css": "text/css; charset=utf-8",
}
CSP = (
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data:; "
    "connect-src 'self'; base-uri 'none'; form-action 'none'; frame-ancestors 'none'"
)


def is_loopback(host: str) -> bool:
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def new_token() -> str:
    return secrets.token_urlsafe(18)


def free_port(host: str) -> int:
    """A port free on host now (the server binds it with SO_REUSEADDR a moment later)."""
    family = socket.AF_INET6 if ":" in host else socket.AF_INET
    with socket.socket(family, socket.SOCK_STREAM) as s:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        s.bind((host, 0))
        return int(s.getsockname()[1])


def url(host: str, port: int, token: str) -> str:
    """The page's address as printed (a wildcard address as this machine's name)."""
    host = socket.gethostname() if host in ("0.0.0.0", "::") else host
    shown = f"[{host}]" if ":" in host else host
    return f"http://{shown}:{port}/" + (f"?token={token}" if token else "")


class LiveServer:
    """Serves one session until `stop`; the server, its streams and the criteria preview
    run in daemon threads of their own."""

    def __init__(self, session: LiveSession) -> None:
        self.session = session
        opts = session.options
        self.token = opts.token or ("" if is_loopback(opts.host) else new_token())
        handler = type("Handler", (_Handler,), {"live": self})
        server_class = _Server6 if ":" in opts.host else ThreadingHTTPServer
        self.httpd = server_class((opts.host, opts.port), handler)
        self.port = int(self.httpd.server_address[1])
        self.hosts = _allowed_hosts(opts.host, self.port)
        self.streams = threading.BoundedSemaphore(MAX_STREAMS)
        self.static = resources.files("hilbench.live") / "static"
        self._stop = threading.Event()
        self._threads = [
            threading.Thread(target=self.httpd.serve_forever, name="live-http", daemon=True),
            threading.Thread(target=self._evaluate, name="live-criteria", daemon=True),
        ]

    @property
    def url(self) -> str:
        return url(self.session.options.host, self.port, self.token)

    def start(self) -> LiveServer:
        for t in self._threads:
            t.start()
        return self

    def stop(self, linger: float = 0.0) -> None:
        """After the session's end: the last update is sent, then the server closes."""
        deadline = time.monotonic() + linger
        while time.monotonic() < deadline and not self._stop.wait(0.05):
            pass
        self._stop.set()
        self.httpd.shutdown()
        self.httpd.server_close()

    def _evaluate(self) -> None:
        period = EVALUATE_PERIOD
        while not self._stop.wait(period):
            self.session.after_tick(1.0)
            t0 = time.monotonic()
            with contextlib.suppress(Exception):  # a preview only: the judged log decides
                self.session.evaluate()
            period = max(EVALUATE_PERIOD, 5 * (time.monotonic() - t0))  # at most 20 % busy
            if self.session.ended:
                return


class _Server6(ThreadingHTTPServer):
    address_family = socket.AF_INET6


def _allowed_hosts(host: str, port: int) -> set[str]:
    names = {host, f"[{host}]"} if ":" in host else {host}
    if is_loopback(host):
        names |= {"localhost", "127.0.0.1", "[::1]"}
    return {f"{n}:{port}" for n in names}


class _Handler(BaseHTTPRequestHandler):
    live: LiveServer
    server_version = "hilbench-live"
    timeout = 30  # s a socket may stall (a page that stopped reading its stream) before it goes
    sys_version = ""
    protocol_version = "HTTP/1.1"

    def log_message(self, format: str, *args: Any) -> None:
        pass  # the terminal belongs to the run

    # -- checks ---------------------------------------------------------------------------
    def _allowed(self) -> bool:
        token = self.live.token
        # on loopback the Host must be this server's (a rebinding name is refused); with a
        # token the page may reach it under any name of the host, and the token decides
        if not token and self.headers.get("Host", "") not in self.live.hosts:
            self._send_json(HTTPStatus.FORBIDDEN, {"error": "unexpected Host"})
            return False
        if token:
            query = parse_qs(urlsplit(self.path).query).get("token", [""])[0]
            given = self.headers.get("X-Hilbench-Token", "") or query
            if not hmac.compare_digest(given.encode(), token.encode()):
                self._send_json(HTTPStatus.FORBIDDEN, {"error": "token missing or wrong"})
                return False
        return True

    def _body(self) -> dict[str, Any] | None:
        if self.headers.get("X-Hilbench") != "1" or not self.headers.get(
            "Content-Type", ""
        ).startswith("application/json"):
            self._send_json(HTTPStatus.FORBIDDEN, {"error": "a JSON request from the page"})
            return None
        origin = self.headers.get("Origin")
        host = self.headers.get("Host", "")
        if origin is not None and urlsplit(origin).netloc not in (self.live.hosts | {host}):
            self._send_json(HTTPStatus.FORBIDDEN, {"error": "unexpected Origin"})
            return None
        try:
            length = int(self.headers.get("Content-Length", ""))
        except ValueError:
            length = -1
        if not 0 <= length <= MAX_BODY:
            error = {"error": f"a body of at most {MAX_BODY} bytes, with its Content-Length"}
            self._send_json(HTTPStatus.REQUEST_ENTITY_TOO_LARGE, error)
            self.close_connection = True
            return None
        try:
            data = json.loads(self.rfile.read(length) or b"null")
        except ValueError:
            data = None
        if not isinstance(data, dict):
            self._send_json(HTTPStatus.BAD_REQUEST, {"error": "a JSON object"})
            return None
        return data

    # -- answers --------------------------------------------------------------------------
    def _headers(self, status: HTTPStatus, content_type: str, length: int | None) -> None:
        self.send_response(status)
        self.send_header("Content-Type", content_type)
        if length is not None:
            self.send_header("Content-Length", str(length))
        self.send_header("Cache-Control", "no-store")
        self.send_header("X-Content-Type-Options", "nosniff")
        self.send_header("Referrer-Policy", "no-referrer")
        self.send_header("Content-Security-Policy", CSP)
        self.end_headers()

    def _send_json(self, status: HTTPStatus, data: Any) -> None:
        body = json.dumps(data, allow_nan=False).encode()
        self._headers(status, "application/json", len(body))
        self.wfile.write(body)

    def do_GET(self) -> None:
        if not self._allowed():
            return
        path = urlsplit(self.path).path
        if path == "/":
            path = "/static/index.html"
        if path.startswith("/static/") and path[8:] in STATIC:
            body = (self.live.static / path[8:]).read_bytes()
            self._headers(HTTPStatus.OK, STATIC[path[8:]], len(body))
            self.wfile.write(body)
        elif path == "/api/info":
            self._send_json(HTTPStatus.OK, self.live.session.info())
        elif path == "/api/stream":
            self._stream()
        else:
            self._send_json(HTTPStatus.NOT_FOUND, {"error": "not found"})

    def do_POST(self) -> None:
        if not self._allowed():
            return
        path = urlsplit(self.path).path
        if path not in ("/api/action", "/api/control"):
            self._send_json(HTTPStatus.NOT_FOUND, {"error": "not found"})
            return
        data = self._body()
        if data is None:
            return
        session = self.live.session
        try:
            if path == "/api/action":
                name, values = data.get("name"), data.get("values", {})
                if not isinstance(name, str) or len(name) > 64 or not isinstance(values, dict):
                    raise RequestError("give name (text) and values (an object)")
                message = session.submit(name, values)
            else:
                op = data.get("op")
                message = session.control(op if isinstance(op, str) else "")
        except RequestError as exc:
            self._send_json(HTTPStatus.BAD_REQUEST, {"error": str(exc)})
            return
        self._send_json(HTTPStatus.ACCEPTED, {"ok": message})

    def _stream(self) -> None:
        if not self.live.streams.acquire(blocking=False):
            self._send_json(HTTPStatus.SERVICE_UNAVAILABLE, {"error": "too many pages open"})
            return
        try:
            self._headers(HTTPStatus.OK, "text/event-stream", None)
            self.close_connection = True
            session, cursor, events, generation = self.live.session, 0, 0, 0
            while True:
                session.after_tick(UPDATE_PERIOD)
                ended = session.ended
                payload, cursor, events, generation = session.update(cursor, events, generation)
                body = json.dumps(payload, allow_nan=False, separators=(",", ":"))
                self.wfile.write(f"data: {body}\n\n".encode())
                self.wfile.flush()
                if ended:
                    self.wfile.write(b"event: end\ndata: {}\n\n")
                    self.wfile.flush()
                    return
                if self.live._stop.wait(UPDATE_PERIOD):
                    return
        except (BrokenPipeError, ConnectionResetError, TimeoutError):
            return  # the page went away
        finally:
            self.live.streams.release()
