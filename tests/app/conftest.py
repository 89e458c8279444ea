"""Fixtures of the app's tests: a running app on a free port, and a headless Chromium (Playwright)."""

from __future__ import annotations

import json
import os
import threading
import urllib.error
import urllib.parse
import urllib.request
from pathlib import Path

import pytest

#: the launch arguments of HELPERS.md: the system's Chromium, no network of its own
CHROMIUM = "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--headless",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
#: screenshots for the note: the repository's test-output/app (git-ignored)
OUTPUT = Path(__file__).resolve().parents[2] / "test-output" / "app"


@pytest.fixture(scope="module")
def app():
    """The app serving on 127.0.0.1 at a free port, in a thread; stopped after the module."""
    from castorlab.app.server import make_server

    server = make_server("127.0.0.1", 0)
    thread = threading.Thread(target=server.serve_forever, kwargs={"poll_interval": 0.1}, daemon=True)
    thread.start()
    yield server
    server.close()
    thread.join(timeout=10)


def call(server, path, *, method="GET", data=None, headers=None):
    """(status, parsed JSON or bytes, headers) of one request to the app."""
    request = urllib.request.Request(
        server.url.rstrip("/") + path, data=data, method=method, headers={"X-Castorlab": "1", **(headers or {})}
    )
    try:
        with urllib.request.urlopen(request, timeout=60) as response:
            status, body, head = response.status, response.read(), response.headers
    except urllib.error.HTTPError as error:
        status, body, head = error.code, error.read(), error.headers
    if head.get("Content-Type", "").startswith("application/json"):
        body = json.loads(body)
    return status, body, head


@pytest.fixture(scope="session")
def browser():
    """Headless Chromium; without it the browser tests skip, or fail when CASTORLAB_REQUIRE_BROWSER=1."""
    required = os.environ.get("CASTORLAB_REQUIRE_BROWSER") == "1"
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        if required:
            pytest.fail("CASTORLAB_REQUIRE_BROWSER=1 but Playwright is not installed (pip install playwright)")
        pytest.skip("Playwright is not installed (pip install playwright)")
    if not Path(CHROMIUM).exists():
        if required:
            pytest.fail(f"CASTORLAB_REQUIRE_BROWSER=1 but {CHROMIUM} is missing (apt-get install chromium)")
        pytest.skip(f"{CHROMIUM} is missing (apt-get install chromium)")
    with sync_playwright() as playwright:
        chromium = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS)
        yield chromium
        chromium.close()


#: the desktop viewport of the browser tests
DESKTOP = {"width": 1280, "height": 800}


@pytest.fixture
def page(browser, app, request):
    context = browser.new_context(viewport=DESKTOP, accept_downloads=True)
    outside, errors = [], []

    def route(route_):
        host = urllib.parse.urlsplit(route_.request.url).hostname
        if route_.request.url.startswith(("data:", "blob:")) or host == "127.0.0.1":
            route_.continue_()
        else:
            outside.append(route_.request.url)
            route_.abort()

    context.route("**/*", route)
    tab = context.new_page()
    tab.on("pageerror", lambda error: errors.append(str(error)))
    tab.on(
        "console",
        lambda message: (
            errors.append(message.text)
            if message.type == "error" and "status of 400" not in message.text and "status of 413" not in message.text
            else None
        ),
    )
    tab.app = app
    yield tab
    context.close()
    assert outside == [], f"the page requested outside 127.0.0.1: {outside}"
    assert errors == [], f"errors in the page: {errors}"
