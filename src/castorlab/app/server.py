"""The app's web server: the page, its scripts and a JSON API, from the standard library alone.

:class:`AppServer` is a :class:`http.server.ThreadingHTTPServer` bound to 127.0.0.1 by default. It
serves the page and everything it loads from the package's ``static`` folder (plotly.js is vendored
there: the page needs no internet) and answers the page's requests with :mod:`castorlab.app.api`
(fast views, computed per request) and :mod:`castorlab.app.jobs` (simulations and the report, in a
process that Cancel stops). Every user's error is a JSON ``{"error": one line}`` with status 400;
a bug is status 500 with one line in the page and the traceback in the terminal.

The server is reachable from every web page the user's browser opens, so it guards itself:

- bound to a loopback address (however ``--host`` spells it: ``LOCALHOST``, ``127.1``,
  ``2130706433`` are all 127.0.0.1 once bound), it answers only requests whose ``Host`` is a
  loopback name or address (DNS rebinding);
- the API answers only the app's own page: a request that the browser marks as coming from another
  site (``Sec-Fetch-Site``) or whose ``Origin`` is not the app's is refused before any work, and a
  POST needs the header ``X-Castorlab: 1``, which another site cannot send without asking first;
- expensive work is capped: :data:`~castorlab.constants.MAX_APP_JOBS` jobs and
  :data:`~castorlab.constants.MAX_APP_VIEWS` expensive views at once, at most
  :data:`~castorlab.constants.MAX_APP_CONNECTIONS` connections, each closed after
  :data:`~castorlab.constants.APP_IDLE_TIMEOUT` s of silence;
- a request body the app does not read closes the connection, so it is never parsed as the next
  request; a client that hangs up ends its connection without a word in the terminal.
"""

from __future__ import annotations

import json
import socket
import sys
import threading
import traceback
from contextlib import contextmanager
from http import HTTPStatus
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from urllib.parse import parse_qs, urlsplit

from .. import constants
from ..constants import MAX_APP_CONNECTIONS, MAX_APP_VIEWS, MAX_UPLOAD_BYTES
from ..errors import CastorlabError, ParameterError
from . import api
from .guard import host_is_loopback, is_loopback, same_origin
from .jobs import BusyError, JobManager
from .query import QUERY_KEYS, check_query_values

__all__ = ["AppServer", "make_server", "serve", "STATIC", "CONTENT_SECURITY_POLICY"]

#: the folder of the page, its script, style and the vendored plotly.js
STATIC = Path(__file__).resolve().parent / "static"
#: what the page may load: only from the app itself, and no inline script or style (plotly.js's own
#: rules come from static/plotly.css; it sets the rest through the style properties, which CSP allows)
CONTENT_SECURITY_POLICY = (
    "default-src 'self'; script-src 'self'; style-src 'self'; "
    "img-src 'self' data: blob:; connect-src 'self'; font-src 'self'; object-src 'none'; "
    "base-uri 'none'; form-action 'none'; frame-ancestors 'none'"
)
_TYPES = {
    ".html": "text/html; charset=utf-8",
    ".js": "text/javascript; charset=utf-8",
    ".css": "text/css; charset=utf-8",
    ".svg": "image/svg+xml",
    ".png": "image/png",
    ".txt": "text/plain",
}
#: views that take seconds of computation: at most MAX_APP_VIEWS of them run at once
_EXPENSIVE = frozenset({"/api/population", "/api/chart", "/api/margin", "/api/shimmy", "/api/csv"})
#: s: how long an expensive view waits for a free slot before it is answered 503
_VIEW_WAIT = 60.0


class _Handler(BaseHTTPRequestHandler):
    server_version = "castorlab-app"
    protocol_version = "HTTP/1.1"
    server: AppServer  # the server that made the handler (its jobs, slots and static files)
    #: bytes of the request body not read yet (True: of unknown length); answered with the connection closed
    _unread = 0

    # ------------------------------------------------------------------ plumbing
    def setup(self):
        # every read and write of the socket gives up after this (StreamRequestHandler sets it)
        self.timeout = self.server.idle_timeout
        super().setup()

    def log_message(self, format, *args):
        if self.server.verbose:
            sys.stderr.write(f"castorlab app: {self.address_string()} {format % args}\n")

    def _send(self, status, body: bytes, content_type: str, headers=None) -> None:
        headers = dict(headers or {})
        if self._unread:  # the rest of the body must not be read as the next request
            headers["Connection"] = "close"
            self.close_connection = True
        self.send_response(status)
        self.send_header("Content-Type", content_type)
        self.send_header("Content-Length", str(len(body)))
        self.send_header("X-Content-Type-Options", "nosniff")
        for key, value in headers.items():
            self.send_header(key, value)
        self.end_headers()
        if self.command != "HEAD":
            self.wfile.write(body)

    def _json(self, value, status=HTTPStatus.OK) -> None:
        body = json.dumps(value, allow_nan=False, separators=(",", ":")).encode("utf-8")
        self._send(status, body, "application/json", {"Cache-Control": "no-store"})

    def _error(self, message: str, status=HTTPStatus.BAD_REQUEST, close=False) -> None:
        headers = {"Cache-Control": "no-store"}
        if close:
            headers["Connection"] = "close"
            self.close_connection = True
        body = json.dumps({"error": message}).encode("utf-8")
        self._send(status, body, "application/json", headers)

    def _attachment(self, body: bytes, name: str, content_type: str) -> None:
        self._send(
            HTTPStatus.OK,
            body,
            content_type,
            {"Content-Disposition": f'attachment; filename="{name}"', "Cache-Control": "no-store"},
        )

    def _host_allowed(self) -> bool:
        """Refuse a page of another site that reaches the app by renaming itself (DNS rebinding)."""
        return not self.server.loopback or host_is_loopback(self.headers.get("Host") or "")

    def _same_origin(self) -> bool:
        """Whether a request for the API comes from the app's own page (:func:`~castorlab.app.guard.same_origin`)."""
        return same_origin(self.headers.get("Sec-Fetch-Site"), self.headers.get("Origin"), self.headers.get("Host"))

    def _body(self):
        """The declared length of the request body: 0 for none, None for one of unknown length."""
        if self.headers.get("Transfer-Encoding") is not None:
            return None
        declared = self.headers.get_all("Content-Length") or []
        if len(declared) > 1:
            return None
        try:
            length = int(declared[0]) if declared else 0
        except ValueError:
            return None
        return length if length >= 0 else None

    def _query(self) -> dict:
        parts = urlsplit(self.path)
        query = parse_qs(parts.query, keep_blank_values=True)
        # as the design files: an unknown key is a typo, a repeated one ambiguous; neither is dropped
        unknown = sorted(set(query) - QUERY_KEYS)
        if unknown:
            raise ParameterError(
                f"unknown query key {unknown[0]!r}; the app's keys are: {', '.join(sorted(QUERY_KEYS))}"
            )
        repeated = sorted(key for key, values in query.items() if len(values) > 1)
        if repeated:
            raise ParameterError(f"query key {repeated[0]!r} given {len(query[repeated[0]])} times; give it once")
        single = {key: values[0] for key, values in query.items()}
        check_query_values(single)
        return single

    def _dispatch(self, method: str) -> None:
        length = self._body()
        self._unread = True if length is None else length
        if not self._host_allowed():
            self._error("the app answers requests to 127.0.0.1 or localhost only", HTTPStatus.FORBIDDEN)
            return
        path = urlsplit(self.path).path
        if path.startswith("/api/") and not self._same_origin():
            self._error(
                "the app's API answers its own page only (this request comes from another site)", HTTPStatus.FORBIDDEN
            )
            return
        if method == "POST" and self.headers.get("X-Castorlab") != "1":
            # a form on another site cannot set this header without the browser asking first
            self._error(
                "POST requests to the app come from its page (header X-Castorlab: 1)", HTTPStatus.FORBIDDEN, close=True
            )
            return
        try:
            self._route(method, path, self._query())
        except BusyError as error:
            self._error(api.one_line(error), HTTPStatus.TOO_MANY_REQUESTS)
        except CastorlabError as error:
            self._error(api.one_line(error))
        except (ConnectionError, TimeoutError):  # the client hung up or went silent: nobody to answer
            self.close_connection = True
        except MemoryError:  # a request past what this computer holds: refused, the app keeps serving
            self._error(
                "this request needs more memory than the computer has; ask for fewer states or samples",
                HTTPStatus.SERVICE_UNAVAILABLE,
            )
        except Exception as error:  # a bug: one line in the page, the traceback in the terminal
            traceback.print_exc()
            self._error(
                f"internal error ({type(error).__name__}: {api.one_line(error)}); see the terminal",
                HTTPStatus.INTERNAL_SERVER_ERROR,
            )

    def do_GET(self):
        self._dispatch("GET")

    def do_HEAD(self):
        self._dispatch("GET")

    def do_POST(self):
        self._dispatch("POST")

    # ------------------------------------------------------------------ routes
    def _route(self, method: str, path: str, query: dict) -> None:
        if method == "GET" and path in ("/", "/index.html"):
            return self._static("index.html")
        if method == "GET" and path.startswith("/static/"):
            return self._static(path[len("/static/") :])
        if method == "GET" and path == "/favicon.ico":
            return self._static("favicon.svg")
        views = {
            "/api/spec": lambda q: api.inputs_spec(),
            "/api/castor": api.castor_view,
            "/api/chair": api.chair_view,
            "/api/chart": api.chair_chart,
            "/api/margin": api.margin_view,
            "/api/shimmy": api.shimmy_view,
            "/api/population": api.population_view,
        }
        if method == "GET" and path in views:
            with self._slot(path):
                answer = views[path](query)
            return self._json(answer)
        if method == "GET" and path == "/api/csv":
            plot = query.get("plot", "")
            with self._slot(path):
                text = api.plot_csv(plot, query)
            return self._attachment(text.encode("utf-8"), f"castorlab-{plot}.csv", "text/csv; charset=utf-8")
        if method == "GET" and path == "/api/castor.toml":
            castor, _state = api.castor_from_query(query)
            return self._attachment(castor.to_toml().encode("utf-8"), "castor.toml", "application/toml")
        if method == "GET" and path == "/api/vehicle.toml":
            chair, _handle, _inputs = api.chair_from_query(query)
            return self._attachment(chair.to_toml().encode("utf-8"), "vehicle.toml", "application/toml")
        if method == "POST" and path == "/api/upload":
            return self._upload(query)
        if path == "/api/jobs" and method == "POST":
            kind = query.pop("kind", "")
            return self._json(self.server.jobs.start(kind, query).status())
        if path.startswith("/api/jobs/"):
            return self._job(method, path[len("/api/jobs/") :].split("/"))
        self._error(f"{method} {path}: not a page or request of the app", HTTPStatus.NOT_FOUND)

    @contextmanager
    def _slot(self, path: str):
        """Hold one of the MAX_APP_VIEWS slots of expensive work while ``path`` is computed."""
        if path not in _EXPENSIVE:
            yield
            return
        if not self.server.views.acquire(timeout=_VIEW_WAIT):
            raise BusyError(f"the app is busy: {MAX_APP_VIEWS} expensive views are being computed; try again")
        try:
            yield
        finally:
            self.server.views.release()

    def _static(self, name: str) -> None:
        files = self.server.static_files
        if name not in files:
            self._error(f"/static/{name}: no such file", HTTPStatus.NOT_FOUND)
            return
        path = files[name]
        headers = {"Cache-Control": "no-cache"}
        if name == "index.html":
            headers["Content-Security-Policy"] = CONTENT_SECURITY_POLICY
            headers["Referrer-Policy"] = "no-referrer"
        self._send(HTTPStatus.OK, path.read_bytes(), _TYPES.get(path.suffix, "application/octet-stream"), headers)

    def _upload(self, query: dict) -> None:
        kind = query.get("kind", "")
        name = api._safe_name(query.get("name"), f"{kind or 'design'}.toml")
        try:
            length = int(self.headers.get("Content-Length", ""))
        except ValueError:
            self._error(f"{name}: the upload has no length", HTTPStatus.LENGTH_REQUIRED, close=True)
            return
        if length > MAX_UPLOAD_BYTES or length < 0:
            # refused before reading: the same message as a file read whole
            self._error(
                f"{name}: {length} bytes; the app reads design files up to {MAX_UPLOAD_BYTES} bytes (a castor "
                "or vehicle file is a few hundred)",
                HTTPStatus.REQUEST_ENTITY_TOO_LARGE,
                close=True,
            )
            return
        raw = self.rfile.read(length)
        self._unread = length - len(raw)
        read = api.read_design_file(kind, name, raw)
        if kind == "castor":
            self._json(
                {
                    "kind": kind,
                    "name": name,
                    "inputs": {k: float(v) for k, v in read.as_dict().items()},
                    "castor_name": read.name,
                }
            )
        else:
            text = raw.decode("utf-8-sig")
            self._json(
                {
                    "kind": kind,
                    "name": name,
                    "vehicle_toml": api.encode_file(text),
                    "vehicle_file": name,
                    "vehicle_name": read.name,
                    "handles": [h.name for h in read.handles],
                }
            )

    def _job(self, method: str, parts: list) -> None:
        job = self.server.jobs.get(parts[0])
        action = parts[1] if len(parts) > 1 else ""
        if method == "GET" and action == "":
            return self._json(job.status())
        if method == "POST" and action == "cancel":
            job.cancel()
            return self._json(job.status())
        if method == "GET" and action in ("result", "csv"):
            if job.state != "done":
                raise ParameterError(
                    f"job {job.id} is {job.state}"
                    + (f": {job.error}" if job.error else "")
                    + "; its result is not there"
                )
            if job.kind == "report":
                return self._attachment(Path(job.result).read_bytes(), "castorlab-report.zip", "application/zip")
            if action == "result":
                return self._json(job.result)
            columns: dict[str, list] = {
                "run": [],
                "time [s]": [],
                "x [m]": [],
                "y [m]": [],
                "heading [rad]": [],
                "free_moment [N m]": [],
                "push_force [N]": [],
            }
            for label, run in job.result["runs"].items():
                columns["run"] += [label] * len(run["time"])
                for key in ("time", "x", "y", "heading", "free_moment", "push_force"):
                    columns[next(c for c in columns if c.startswith(key + " "))] += run[key]
            return self._attachment(
                api._csv(columns).encode("utf-8"), "castorlab-trajectory.csv", "text/csv; charset=utf-8"
            )
        self._error(f"{method} /api/jobs/{'/'.join(parts)}: not a request of the app", HTTPStatus.NOT_FOUND)


class AppServer(ThreadingHTTPServer):
    """The app's HTTP server (one thread per connection).

    Parameters
    ----------
    host : str
        Address to bind (``127.0.0.1``: this computer only).
    port : int
        Port (a count; 0: a free one, see :attr:`url`).
    verbose : bool, optional
        Log every request on standard error.
    """

    daemon_threads = True
    allow_reuse_address = True

    def __init__(self, host: str = "127.0.0.1", port: int = 0, *, verbose: bool = False):
        self.host = host
        self.verbose = verbose
        self.jobs = JobManager()
        self.views = threading.BoundedSemaphore(MAX_APP_VIEWS)
        #: s: a connection silent this long is closed
        self.idle_timeout = constants.APP_IDLE_TIMEOUT
        self.static_files = {p.name: p for p in STATIC.iterdir() if p.is_file()}
        self._open = 0
        self._open_lock = threading.Lock()
        if ":" in host:
            self.address_family = socket.AF_INET6
        super().__init__((host, port), _Handler)
        from .warm import warm_up  # the socket listens: warm the views behind it, the server answers at once

        threading.Thread(target=warm_up, name="castorlab-warm-up", daemon=True).start()

    @property
    def loopback(self) -> bool:
        """Whether the server is bound to a loopback address (this computer only), however ``host`` spelled it."""
        return is_loopback(str(self.server_address[0]))

    def process_request(self, request, client_address) -> None:
        """Serve the connection in a thread, or answer 503 and close it when MAX_APP_CONNECTIONS are open.

        Parameters
        ----------
        request : socket.socket
            The accepted connection.
        client_address : tuple
            The peer's address.
        """
        with self._open_lock:
            full = self._open >= MAX_APP_CONNECTIONS
            if not full:
                self._open += 1
        if full:
            try:
                request.settimeout(1.0)
                request.sendall(b"HTTP/1.1 503 Service Unavailable\r\nContent-Length: 0\r\nConnection: close\r\n\r\n")
            except OSError:
                pass
            self.shutdown_request(request)
            return
        super().process_request(request, client_address)

    def process_request_thread(self, request, client_address) -> None:
        """Serve one connection (in its thread) and give its place back when it ends.

        Parameters
        ----------
        request : socket.socket
            The accepted connection.
        client_address : tuple
            The peer's address.
        """
        try:
            super().process_request_thread(request, client_address)
        finally:
            with self._open_lock:
                self._open -= 1

    def handle_error(self, request, client_address) -> None:
        """A client that hung up, reset or went silent ends quietly; anything else prints its traceback.

        Parameters
        ----------
        request : socket.socket
            The connection.
        client_address : tuple
            The peer's address.
        """
        error = sys.exc_info()[1]
        if isinstance(error, (ConnectionError, TimeoutError)):
            return
        super().handle_error(request, client_address)

    @property
    def url(self) -> str:
        """The page's address, e.g. ``http://127.0.0.1:8050/``."""
        host, port = self.server_address[:2]
        assert isinstance(host, str), "an IP socket's address is text"
        host = f"[{host}]" if ":" in host else host
        return f"http://{host}:{port}/"

    def close(self) -> None:
        """Stop serving, stop every job and remove its files.

        Returns
        -------
        None
        """
        self.shutdown()
        self.server_close()
        self.jobs.close()


def make_server(host: str = "127.0.0.1", port: int = 0, *, verbose: bool = False) -> AppServer:
    """Bind the app's server (not yet serving: call ``serve_forever``, e.g. in a thread).

    Parameters
    ----------
    host : str, optional
        Address to bind; default 127.0.0.1 (this computer only).
    port : int, optional
        Port number (a count; default 0: a free port).
    verbose : bool, optional
        Log every request on standard error.

    Returns
    -------
    AppServer
        The bound server; its :attr:`~AppServer.url` is the page.
    """
    if isinstance(port, bool) or not isinstance(port, int) or not 0 <= port <= 65535:
        raise ParameterError(f"port = {port!r}: use a port number from 0 (a free port) to 65535")
    try:
        return AppServer(host, port, verbose=verbose)
    except OSError as error:
        raise ParameterError(
            f"cannot serve on {host} port {port}: {error.strerror or error}; pick another --port (0: a free one)"
        ) from None


def serve(
    host: str = "127.0.0.1", port: int = 8050, *, open_browser: bool = True, verbose: bool = False, say=None
) -> None:
    """Serve the app until Ctrl-C, optionally opening the page in the browser.

    Parameters
    ----------
    host : str, optional
        Address to bind; default 127.0.0.1.
    port : int, optional
        Port number (a count; default 8050, 0: a free one).
    open_browser : bool, optional
        Open the page in the default browser (default True).
    verbose : bool, optional
        Log every request.
    say : callable, optional
        Called with the line that gives the page's address (default: print to standard error).

    Returns
    -------
    None
    """
    say = say or (lambda message: sys.stderr.write(message + "\n"))
    server = make_server(host, port, verbose=verbose)
    say(f"castorlab app: serving {server.url} (Ctrl-C stops it)")
    if not server.loopback:
        bound = server.server_address[0]
        assert isinstance(bound, str), "an IP socket's address is text"
        say(f"castorlab app: bound to {bound}: other computers on the network can open the page")
    if open_browser:
        import webbrowser

        threading.Timer(0.3, webbrowser.open, args=(server.url,)).start()
    try:
        server.serve_forever(poll_interval=0.2)
    finally:
        server.server_close()
        server.jobs.close()
