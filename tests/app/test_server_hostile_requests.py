"""The app's server under attack: every web page the user opens can reach it, and so can anyone on the machine.

Raw sockets say exactly what is sent (a half-sent request, a body smuggled behind another, a
hang-up); Hypothesis generates the ``Host`` and ``Origin`` spellings and the requests with bodies;
Chromium opens a shared link that carries markup in its names.
"""

from __future__ import annotations

import json
import socket
import threading
import time
import urllib.parse
from contextlib import closing, contextmanager

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from castorlab.app import api
from castorlab.app import server as app_server
from castorlab.app.guard import is_loopback
from castorlab.app.server import CONTENT_SECURITY_POLICY, make_server
from castorlab.constants import MAX_APP_CONNECTIONS, MAX_APP_JOBS, MAX_APP_VIEWS
from castorlab.vehicle.model import Vehicle

from .conftest import call

ATTACK = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


@contextmanager
def serving(host="127.0.0.1"):
    """An app bound to ``host`` on a free port, serving in a thread."""
    server = make_server(host, 0)
    thread = threading.Thread(target=server.serve_forever, kwargs={"poll_interval": 0.05}, daemon=True)
    thread.start()
    try:
        yield server
    finally:
        server.close()
        thread.join(timeout=10)


def exchange(server, data: bytes, *, wait: float = 10.0) -> bytes:
    """Send ``data`` on a new connection and read until the server closes it (or ``wait`` s of silence)."""
    with closing(socket.create_connection(server.server_address[:2], timeout=wait)) as connection:
        connection.sendall(data)
        received = b""
        while True:
            try:
                chunk = connection.recv(65536)
            except TimeoutError:
                return received
            if not chunk:
                return received
            received += chunk


def request(method="GET", path="/api/spec", headers=None, body=b"", port=0) -> bytes:
    """One HTTP/1.1 request as bytes (Host 127.0.0.1:port unless ``headers`` names another)."""
    head = {"Host": f"127.0.0.1:{port}", **(headers or {})}
    if body and "Content-Length" not in head and "Transfer-Encoding" not in head:
        head["Content-Length"] = str(len(body))
    lines = [f"{method} {path} HTTP/1.1"] + [f"{k}: {v}" for k, v in head.items() if v is not None]
    return ("\r\n".join(lines) + "\r\n\r\n").encode("latin-1") + body


def statuses(answer: bytes) -> list[int]:
    """The status codes of the responses in ``answer``, in order (bodies skipped by Content-Length)."""
    found, rest = [], answer
    while rest.startswith(b"HTTP/1."):
        head, _, rest = rest.partition(b"\r\n\r\n")
        lines = head.decode("latin-1").split("\r\n")
        found.append(int(lines[0].split()[1]))
        length = next(
            (int(line.split(":", 1)[1]) for line in lines[1:] if line.lower().startswith("content-length:")), 0
        )
        rest = rest[length:]
    assert rest == b"", f"bytes after the last response: {rest[:80]!r}"
    return found


# ---------------------------------------------------------------------- the Host header and the bound address
LOOPBACK_BINDS = ["127.0.0.1", "localhost", "LOCALHOST", "LocalHost", "127.1", "127.0.1", "2130706433", "127.0.0.2"]


@pytest.mark.parametrize("host", LOOPBACK_BINDS)
def test_every_spelling_of_loopback_keeps_the_rebinding_guard(host):
    with serving(host) as server:
        assert server.loopback, server.server_address
        port = server.server_address[1]
        assert statuses(
            exchange(server, request(port=port, headers={"Host": f"evil.example:{port}", "Connection": "close"}))
        ) == [403]
        assert statuses(exchange(server, request(port=port, headers={"Connection": "close"}))) == [200]


@pytest.mark.parametrize("host", ["127.1", "2130706433", "LOCALHOST", "0.0.0.0"])
def test_the_network_warning_is_said_only_when_the_network_can_come_in(monkeypatch, host):
    monkeypatch.setattr(app_server.AppServer, "serve_forever", lambda self, poll_interval: None)
    said = []
    app_server.serve(host, 0, open_browser=False, say=said.append)
    warned = [line for line in said if "other computers" in line]
    assert bool(warned) == (host == "0.0.0.0"), said
    assert said[0].startswith("castorlab app: serving http://")


def _host_headers():
    """(Host header, whether it names this computer) from an oracle of its own, not is_loopback."""
    port = st.sampled_from(["", ":8050", ":1", ":65535"])
    names = st.one_of(
        st.tuples(st.sampled_from(["localhost", "LOCALHOST", "Localhost"]), st.just(True)),
        st.tuples(st.builds(lambda a, b, c: f"127.{a}.{b}.{c}", *(st.integers(0, 255),) * 3), st.just(True)),
        st.tuples(st.sampled_from(["[::1]", "[0:0:0:0:0:0:0:1]", "[::ffff:127.0.0.1]"]), st.just(True)),
        st.tuples(
            st.sampled_from(
                [
                    "evil.example",
                    "localhost.evil.example",
                    "127.0.0.1.evil.example",
                    "localhost.",
                    "evil-localhost",
                    "0.0.0.0",
                    "10.0.0.1",
                    "192.168.1.2",
                    "[::]",
                    "[fe80::1]",
                    "[::ffff:10.0.0.1]",
                    "",
                    "127.0.0.256",
                    "128.0.0.1",
                    "1.2.3.4",
                ]
            ),
            st.just(False),
        ),
        st.tuples(st.from_regex(r"\A[a-z][a-z0-9-]{0,20}(\.[a-z][a-z0-9-]{0,10}){1,3}\Z"), st.just(False)),
    )
    return st.builds(lambda n, p: (n[0] + (p if n[0] else ""), n[1]), names, port)


@ATTACK
@given(case=_host_headers())
def test_generated_host_headers_reach_the_app_only_by_a_loopback_name(app, case):
    host, expected = case
    answer = statuses(exchange(app, request(headers={"Host": host, "Connection": "close"})))
    assert answer == ([200] if expected else [403]), case


def test_is_loopback_reads_addresses_not_names():
    assert is_loopback("127.0.0.1") and is_loopback("::1") and is_loopback("::ffff:127.0.0.1")
    assert is_loopback("127.255.0.9") and is_loopback("LOCALHOST")
    for name in ("0.0.0.0", "::", "10.0.0.1", "localhost.evil", "evil", "", "127.1.evil", "::ffff:10.0.0.1"):
        assert not is_loopback(name), name


# ---------------------------------------------------------------------- requests from another site
@pytest.fixture
def counted(monkeypatch):
    """Count the population views computed (a cross-site request must compute none)."""
    calls = []
    real = api.population_view
    monkeypatch.setattr(api, "population_view", lambda query: calls.append(query) or real({**query, "samples": "200"}))
    return calls


def _origins():
    """(headers, allowed) for a GET of the API, with the rule written out here: same-origin or none, and
    an Origin (if any) equal to the app's own."""
    site = st.sampled_from([None, "same-origin", "none", "SAME-ORIGIN", "cross-site", "same-site", "Cross-Site", "x"])
    origin = st.sampled_from(
        [
            None,
            "own",
            "OWN",
            "http://evil.example",
            "null",
            "http://127.0.0.1",
            "https://own",
            "http://localhost:1",
            "own/",
        ]
    )
    return st.tuples(site, origin)


@ATTACK
@given(case=_origins())
def test_generated_cross_site_gets_are_refused_before_any_work(app, counted, case):
    site, origin = case
    own = f"127.0.0.1:{app.server_address[1]}"
    shown = {
        "own": f"http://{own}",
        "OWN": f"HTTP://{own}",
        "https://own": f"https://{own}",
        "own/": f"http://{own}/",
    }.get(origin, origin)
    allowed = (site is None or site.lower() in ("same-origin", "none")) and (origin in (None, "own", "OWN"))
    before = len(counted)
    answer = exchange(
        app,
        request(
            # a small sample: an allowed request is answered in well under the read's 10 s on a loaded
            # machine (the refusal does not depend on the size; the img-tag test below asks for 50000)
            path="/api/population?samples=300&seed=3",
            port=app.server_address[1],
            headers={"Sec-Fetch-Site": site, "Origin": shown, "Connection": "close"},
        ),
    )
    assert statuses(answer) == ([200] if allowed else [403]), (case, answer[:300])
    assert len(counted) - before == (1 if allowed else 0)
    if not allowed:
        assert b"another site" in answer


def test_an_img_tag_on_another_site_burns_no_cpu(app, counted):
    # what Chromium sends for <img src="http://127.0.0.1:PORT/api/population?samples=50000&seed=N">
    headers = {
        "Sec-Fetch-Site": "cross-site",
        "Sec-Fetch-Mode": "no-cors",
        "Sec-Fetch-Dest": "image",
        "Connection": "close",
    }
    for seed in range(8):
        answer = exchange(
            app, request(path=f"/api/population?samples=50000&seed={seed}", port=app.server_address[1], headers=headers)
        )
        assert statuses(answer) == [403]
    assert counted == []


def test_a_shared_link_opened_from_another_site_still_opens_the_page(app):
    # a link clicked in a mail or a chat: a cross-site navigation to the page itself
    answer = exchange(
        app,
        request(
            path="/?view=chair&mass=90",
            port=app.server_address[1],
            headers={
                "Sec-Fetch-Site": "cross-site",
                "Sec-Fetch-Mode": "navigate",
                "Sec-Fetch-Dest": "document",
                "Connection": "close",
            },
        ),
    )
    assert statuses(answer) == [200] and b"castorlab designer" in answer


@pytest.mark.parametrize(
    "headers",
    [
        {"Origin": "http://evil.example", "X-Castorlab": "1"},
        {"Sec-Fetch-Site": "cross-site", "X-Castorlab": "1"},
        {"Origin": "null", "X-Castorlab": "1"},
        {"X-Castorlab": "0"},
        {},
    ],
)
def test_a_cross_site_post_starts_no_job(app, headers):
    before = len(app.jobs._jobs)
    answer = exchange(
        app,
        request(
            "POST", "/api/jobs?kind=report", port=app.server_address[1], headers={**headers, "Connection": "close"}
        ),
    )
    assert statuses(answer) == [403]
    assert len(app.jobs._jobs) == before


# ---------------------------------------------------------------------- capped work
def test_jobs_beyond_the_cap_are_refused_and_make_no_process(app):
    started, refused = [], []
    try:
        for _ in range(MAX_APP_JOBS + 3):
            status, body, _ = call(app, "/api/jobs?kind=simulate", method="POST")
            (started if status == 200 else refused).append((status, body))
        assert len(started) == MAX_APP_JOBS
        assert {status for status, _ in refused} == {429}
        assert all("jobs are running" in body["error"] for _, body in refused)
        running = [job for job in app.jobs._jobs.values() if job._process.poll() is None]
        assert len(running) <= MAX_APP_JOBS
    finally:
        for _, body in started:
            call(app, f"/api/jobs/{body['id']}/cancel", method="POST")
    # cancelled jobs free their places
    status, body, _ = call(app, "/api/jobs?kind=simulate", method="POST")
    assert status == 200
    call(app, f"/api/jobs/{body['id']}/cancel", method="POST")


def test_expensive_views_run_at_most_the_cap_at_once(app, monkeypatch):
    lock, now, most = threading.Lock(), [0], [0]

    def slow(query):
        with lock:
            now[0] += 1
            most[0] = max(most[0], now[0])
        time.sleep(0.3)
        with lock:
            now[0] -= 1
        return {"ok": True}

    monkeypatch.setattr(api, "population_view", slow)
    monkeypatch.setattr(api, "chair_chart", slow)
    answers = []
    threads = [
        threading.Thread(target=lambda path=path: answers.append(call(app, path)[0]))
        for path in ["/api/population", "/api/chart"] * 4
    ]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(timeout=60)
    assert answers == [200] * 8
    assert 1 <= most[0] <= MAX_APP_VIEWS


# ---------------------------------------------------------------------- slow and silent sockets
@pytest.fixture
def quick_timeout(monkeypatch):
    import castorlab.constants

    monkeypatch.setattr(castorlab.constants, "APP_IDLE_TIMEOUT", 0.5)


def test_a_half_sent_request_is_closed_after_the_idle_timeout(quick_timeout):
    with serving() as server:
        with closing(socket.create_connection(server.server_address[:2], timeout=20)) as connection:
            connection.sendall(b"GET /api/spec HTTP/1.1\r\nHost: 127.0.0.1\r\n")  # and never the blank line
            assert connection.recv(1024) == b""  # closed by the server, not by our 20 s
        # an idle keep-alive connection too, after one answer
        with closing(socket.create_connection(server.server_address[:2], timeout=20)) as connection:
            connection.sendall(request(port=server.server_address[1]))
            answer = b""
            while True:
                chunk = connection.recv(65536)
                if not chunk:
                    break
                answer += chunk
            assert statuses(answer) == [200]


def test_many_half_sent_requests_hold_at_most_the_cap_of_threads(monkeypatch):
    import castorlab.constants

    monkeypatch.setattr(castorlab.constants, "APP_IDLE_TIMEOUT", 30.0)  # they stay open for the whole test
    with serving() as server:
        before = threading.active_count()
        sockets = []
        try:
            for _ in range(MAX_APP_CONNECTIONS + 20):
                connection = socket.create_connection(server.server_address[:2], timeout=10)
                connection.sendall(b"GET / HTTP/1.1\r\nHost: 127.0.0.1\r\n")
                sockets.append(connection)
            time.sleep(0.5)
            assert threading.active_count() - before <= MAX_APP_CONNECTIONS
            refused = sockets[-1].recv(1024)
            assert refused.startswith(b"HTTP/1.1 503")
        finally:
            for connection in sockets:
                connection.close()
        # once they are gone the app answers again
        deadline = time.monotonic() + 20
        while time.monotonic() < deadline:
            if statuses(exchange(server, request(port=server.server_address[1], headers={"Connection": "close"}))) == [
                200
            ]:
                break
            time.sleep(0.1)
        else:
            raise AssertionError("the app did not answer after the connections closed")


def test_a_client_that_hangs_up_leaves_no_traceback(app, capfd):
    capfd.readouterr()
    port = app.server_address[1]
    for path in ["/static/plotly-basic.min.js", "/api/population?samples=3000&seed=1", "/api/castor"]:
        connection = socket.create_connection(app.server_address[:2], timeout=10)
        connection.setsockopt(socket.SOL_SOCKET, socket.SO_LINGER, b"\x01\x00\x00\x00\x00\x00\x00\x00")
        connection.sendall(request(path=path, port=port))
        connection.close()  # a reset, before the answer
    # and one that hangs up in the middle of its request
    connection = socket.create_connection(app.server_address[:2], timeout=10)
    connection.sendall(
        b"POST /api/upload?kind=vehicle HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Castorlab: 1\r\n"
        b"Content-Length: 500\r\n\r\n[vehicle]"
    )
    connection.close()
    time.sleep(1.5)  # the population view finishes and meets the closed socket
    assert statuses(exchange(app, request(port=port, headers={"Connection": "close"}))) == [200]
    err = capfd.readouterr().err
    assert "Traceback" not in err and "BrokenPipe" not in err and "ConnectionReset" not in err, err


# ---------------------------------------------------------------------- a body the app does not read
SMUGGLED = b"GET /api/spec HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n"


@pytest.mark.parametrize(
    "method, path, headers",
    [
        ("POST", "/api/jobs/nothing/cancel", {"X-Castorlab": "1"}),
        ("POST", "/api/jobs?kind=nothing", {"X-Castorlab": "1"}),
        ("POST", "/api/nowhere", {"X-Castorlab": "1"}),
        ("POST", "/api/jobs?kind=report", {}),  # refused: no X-Castorlab
        ("POST", "/api/jobs?kind=report", {"Host": "evil.example", "X-Castorlab": "1"}),
        ("GET", "/api/spec", {}),
        ("GET", "/", {}),
        ("POST", "/api/upload?kind=castor", {"X-Castorlab": "1", "Content-Length": "999999"}),
    ],
)
def test_an_unread_body_is_never_parsed_as_the_next_request(app, method, path, headers):
    answer = exchange(app, request(method, path, port=app.server_address[1], headers=headers, body=SMUGGLED))
    assert len(statuses(answer)) == 1, answer[:400]
    assert b"Connection: close" in answer.split(b"\r\n\r\n", 1)[0]


def test_a_chunked_body_is_not_read_and_closes_the_connection(app):
    body = b"5\r\nhello\r\n0\r\n\r\n" + SMUGGLED
    answer = exchange(
        app,
        request(
            "POST",
            "/api/jobs/x/cancel",
            port=app.server_address[1],
            headers={"X-Castorlab": "1", "Transfer-Encoding": "chunked"},
            body=body,
        ),
    )
    assert len(statuses(answer)) == 1


def test_an_upload_read_whole_keeps_the_connection(app):
    text = Vehicle.preset("rollator").to_toml().encode()
    port = app.server_address[1]
    both = request(
        "POST", "/api/upload?kind=vehicle&name=r.toml", port=port, headers={"X-Castorlab": "1"}, body=text
    ) + request(port=port, headers={"Connection": "close"})
    assert statuses(exchange(app, both)) == [200, 200]


@ATTACK
@given(
    method=st.sampled_from(["GET", "POST", "HEAD"]),
    path=st.sampled_from(
        [
            "/",
            "/api/spec",
            "/api/jobs/x/cancel",
            "/api/jobs?kind=x",
            "/api/castor?cant=9",
            "/api/nowhere",
            "/static/app.css",
        ]
    ),
    post_header=st.booleans(),
    body=st.binary(min_size=1, max_size=200),
    framing=st.sampled_from(["length", "short", "long", "chunked", "both", "twice", "bad"]),
)
def test_generated_requests_with_bodies_get_one_answer_each(app, method, path, post_header, body, framing):
    port = app.server_address[1]
    headers = {"X-Castorlab": "1" if post_header else None}
    headers.update(
        {
            "length": {"Content-Length": str(len(body))},
            "short": {"Content-Length": str(max(1, len(body) // 2))},
            "long": {"Content-Length": str(len(body) + 5)},
            "chunked": {"Transfer-Encoding": "chunked"},
            "both": {"Content-Length": "3", "Transfer-Encoding": "chunked"},
            "twice": {"Content-Length": f"{len(body)}\r\nContent-Length: 1"},
            "bad": {"Content-Length": "x1"},
        }[framing]
    )
    data = request(method, path, port=port, headers=headers, body=body + SMUGGLED)
    answer = exchange(app, data, wait=3.0 if framing == "long" else 10.0)
    if method == "HEAD":  # no bodies: only the status lines can be counted
        assert answer.count(b"HTTP/1.1 ") == 1, answer[:300]
    else:
        assert len(statuses(answer)) == 1, (framing, answer[:300])


# ---------------------------------------------------------------------- markup through a shared link, in Chromium
MARKUP = '<img src=x id="injected-img"><b id="injected" style="color: rgb(255, 0, 0)">X</b>'


def test_the_csp_allows_no_inline_style_or_script(app):
    _status, _page, head = call(app, "/")
    policy = head["Content-Security-Policy"]
    assert policy == CONTENT_SECURITY_POLICY
    assert "unsafe-inline" not in policy and "unsafe-eval" not in policy
    assert "style-src 'self';" in policy and "script-src 'self';" in policy


def _open(browser, url):
    context = browser.new_context()
    page = context.new_page()
    problems = []
    page.on("pageerror", lambda error: problems.append(str(error)))
    page.on("console", lambda message: problems.append(message.text) if message.type == "error" else None)
    page.goto(url)
    return context, page, problems


def _wait(page, script, timeout=30.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if page.evaluate(script):
            return
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {script}")


def test_markup_in_a_shared_link_stays_text(browser, app):
    text = (
        Vehicle.preset("proof-of-concept-3-wheel")
        .to_toml()
        .replace('name = "side-bar"', f"name = {json.dumps(MARKUP)}")
    )
    query = urllib.parse.urlencode(
        {"view": "chair", "vehicle_toml": api.encode_file(text), "vehicle_file": MARKUP, "handle": MARKUP}
    )
    context, page, problems = _open(browser, f"{app.url}?{query}")
    try:
        _wait(page, "document.body.dataset.chairRendered >= 1")
        assert page.evaluate("document.querySelectorAll('#injected, #injected-img, b, img').length") == 0
        handles = page.evaluate("Array.from(document.querySelectorAll('#handle option')).map(o => o.textContent)")
        assert MARKUP in handles
        files = page.evaluate("Array.from(document.querySelectorAll('#vehicle option')).map(o => o.textContent)")
        assert f"file: {MARKUP}" in files
        assert page.evaluate("document.getElementById('handle').value") == MARKUP
        assert '<b id="injected"' in page.evaluate("document.getElementById('chair-sentence').textContent")
        assert problems == [], problems
    finally:
        context.close()


def test_no_inline_style_applies_in_the_page(browser, app):
    context, page, problems = _open(browser, app.url)
    try:
        _wait(page, "document.body.dataset.castorRendered >= 1")
        # the page's own script writes no style attribute (plotly.js sets style properties on its plots)
        assert (
            page.evaluate(
                "Array.from(document.querySelectorAll('[style]')).filter(e => !e.closest('.js-plotly-plot')).length"
            )
            == 0
        )
        assert problems == [], problems
        colors = page.evaluate("""() => {
            const attr = document.createElement('div');
            attr.setAttribute('style', 'color: rgb(255, 0, 0)');
            const sheet = document.createElement('style');
            sheet.textContent = '#by-sheet { color: rgb(255, 0, 0) }';
            const target = document.createElement('div');
            target.id = 'by-sheet';
            document.body.append(attr, sheet, target);
            return [getComputedStyle(attr).color, getComputedStyle(target).color];
        }""")
        assert "rgb(255, 0, 0)" not in colors, colors
        assert any("Content Security Policy" in p for p in problems), problems  # the browser refused them
    finally:
        context.close()


def test_the_vendored_plotly_css_holds_every_rule_plotly_inserts(browser):
    from castorlab.app.server import STATIC

    library = (STATIC / "plotly-basic.min.js").read_text()
    css = (STATIC / "plotly.css").read_text()
    context = browser.new_context()
    page = context.new_page()
    try:
        page.set_content('<html><head></head><body><div id="p"></div></body></html>')
        page.add_script_tag(content=library)
        page.evaluate("Plotly.newPlot('p', [{x: [1, 2], y: [1, 2]}], {}, {displaylogo: false})")
        inserted = page.evaluate(
            "Array.from(document.getElementById('plotly.js-style-global').sheet.cssRules).map(r => r.cssText)"
        )
        page.set_content("<html><head></head><body></body></html>")
        page.add_style_tag(content=css)
        vendored = page.evaluate("Array.from(document.styleSheets[0].cssRules).map(r => r.cssText)")
    finally:
        context.close()
    assert inserted and set(inserted) == set(vendored)
