"""Benchmark of the app: the page's first requests after ``castorlab app`` starts, against the same requests warm.

Each repeat starts a fresh ``python -m castorlab app --no-browser --port 0`` (as a user does) and reads
its "serving" line. It then fetches the page at once (the server must answer while it warms its
views), waits ``--delay`` seconds (what a browser takes at least to start and load the page: 1.3 s
to launch headless Chromium and 2.7 s to the page's first API request were measured on the 2-core
machine of these numbers), and makes the page's first requests, in the page's order: ``/api/spec``,
then the castor, chair and shimmy views with the page's default query. Each is then repeated warm,
2 s later (when whatever the app does in the background is done); the ratio first / warm (the
median of the repeats) is the figure. The floor, ``python -c "import numpy"``, is timed in the same
run for scale; with ``--baseline REV`` the app of an older commit (``git archive``) is timed the same
way.

With ``--browser`` it also times what a user feels (Playwright driving ``/usr/bin/chromium``, as
the browser tests do): 20 moves of the castor view's cant slider, each to the redrawn plots, and 20
of the chair view's mass slider, to the redrawn answer (the page's own timings). These budgets were
assertions of the browser tests; timings belong here, beside the load they were measured under.

Run: ``python benchmarks/bench_app.py [--repeat N] [--delay S] [--browser] [--baseline REV] [--check]``.
With ``--check`` it exits 1 when a target is missed: each view's first request at most 2 times a
warm one; with ``--browser`` a median slider move within 200 ms (castor) and 500 ms (chair).
"""

import os

# the commands run as a user runs them: not pinned to one thread, as _timing pins this process
USER_ENVIRONMENT = dict(os.environ)

import argparse
import io
import json
import re
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
import urllib.parse
import urllib.request
from pathlib import Path

from _floor import FLOOR, run_once
from _timing import print_rows

ROOT = Path(__file__).resolve().parents[1]
#: budgets: a view's first request / the same request warm; a slider move to the redrawn view (ms)
FIRST_RATIO = 2.0
SLIDER_MS = {"castor": 200.0, "chair": 500.0}
#: the views the page shows first, in its order
VIEWS = ("castor", "chair", "shimmy")
CHROMIUM = "/usr/bin/chromium"


def _extract(revision: str, where: Path) -> Path:
    archive = subprocess.run(["git", "-C", str(ROOT), "archive", revision, "src"], capture_output=True, check=True)
    with tarfile.open(fileobj=io.BytesIO(archive.stdout)) as tar:
        tar.extractall(where, filter="data")
    return where / "src"


def _start(source: Path):
    """A fresh app on a free port: (process, page address, time its serving line was read)."""
    env = dict(USER_ENVIRONMENT, PYTHONPATH=str(source))
    process = subprocess.Popen(
        [sys.executable, "-m", "castorlab", "app", "--no-browser", "--port", "0"],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    line = process.stderr.readline()
    found = re.search(r"serving (http://\S+)", line)
    if not found:
        process.kill()
        raise SystemExit(f"castorlab app did not start: {line}{process.stderr.read()}")
    return process, found.group(1), time.perf_counter()


def _stop(process) -> None:
    process.terminate()
    try:
        process.wait(10)
    except subprocess.TimeoutExpired:
        process.kill()
        process.wait()


def _get(url: str) -> float:
    """Seconds to fetch ``url`` whole (it must answer 200)."""
    start = time.perf_counter()
    with urllib.request.urlopen(url, timeout=120) as response:
        response.read()
        if response.status != 200:
            raise SystemExit(f"{url}: status {response.status}")
    return time.perf_counter() - start


def _page_query(spec: dict) -> str:
    """The page's query for its first views: every default of its inputs, as the page sends it."""
    query = {
        name: repr(entry["default"])
        for table in ("castor", "shimmy", "population")
        for name, entry in spec[table].items()
    }
    query.update(vehicle="proof-of-concept-3-wheel", tire="solid-castor")
    return urllib.parse.urlencode(query)


def first_and_warm(source: Path, delay: float, settle: float = 2.0, warm_repeat: int = 5) -> dict:
    """One app start: the page at once, then each view's first request and its warm median (seconds)."""
    process, url, listening = _start(source)
    try:
        at_once = _get(url)
        time.sleep(max(0.0, delay - (time.perf_counter() - listening)))
        with urllib.request.urlopen(url + "api/spec", timeout=120) as response:
            query = _page_query(json.load(response))
        first = {view: _get(f"{url}api/{view}?{query}") for view in VIEWS}
        time.sleep(settle)  # whatever the app still does in the background is done: the warm figure is the floor
        warm = {view: statistics.median(_get(f"{url}api/{view}?{query}") for _ in range(warm_repeat)) for view in VIEWS}
    finally:
        _stop(process)
    return {"page": at_once, "first": first, "warm": warm}


def _slider_medians(source: Path, moves: int = 20) -> dict:
    """Median ms of a slider move to the redrawn view, castor and chair, in headless Chromium."""
    from playwright.sync_api import sync_playwright

    process, url, _ = _start(source)
    try:
        with sync_playwright() as playwright:
            browser = playwright.chromium.launch(executable_path=CHROMIUM, args=["--no-sandbox", "--headless"])
            page = browser.new_page(viewport={"width": 1280, "height": 800})
            out = {}
            for view, slider, query in (("castor", "#r-cant", ""), ("chair", "#r-mass", "?view=chair")):
                page.goto(url + query)
                _wait(page, f"window.castorlab && window.castorlab.rendered.{view} >= 1")
                page.locator(slider).focus()
                timings = []
                for _ in range(moves):
                    before = page.evaluate(f"window.castorlab.rendered.{view}")
                    page.keyboard.press("ArrowRight")
                    _wait(page, f"window.castorlab.rendered.{view} > {before}")
                    timings.append(page.evaluate(f"window.castorlab.timings.{view}.at(-1)"))
                out[view] = statistics.median(timings)
            browser.close()
    finally:
        _stop(process)
    return out


def _wait(page, script: str, timeout: float = 60.0):
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        if page.evaluate(script):
            return
        time.sleep(0.01)
    raise SystemExit(f"timed out waiting for {script}")


def _summary(runs: list) -> dict:
    ratios = {view: statistics.median(r["first"][view] / r["warm"][view] for r in runs) for view in VIEWS}
    return {
        "ratio": ratios,
        "page": statistics.median(r["page"] for r in runs),
        "first": {v: statistics.median(r["first"][v] for r in runs) for v in VIEWS},
        "warm": {v: statistics.median(r["warm"][v] for r in runs) for v in VIEWS},
    }


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5, help="app starts; the medians count (default 5)")
    parser.add_argument(
        "--delay",
        type=float,
        default=1.0,
        help="seconds from the serving line to the page's first API request (default 1)",
    )
    parser.add_argument("--browser", action="store_true", help="also time slider moves in headless Chromium")
    parser.add_argument("--baseline", metavar="REV", help="also time the app of this git revision")
    parser.add_argument("--check", action="store_true", help="exit 1 if a target is missed")
    args = parser.parse_args(argv)
    trees = {"this tree": ROOT / "src"}
    with tempfile.TemporaryDirectory() as scratch:
        if args.baseline:
            trees[args.baseline] = _extract(args.baseline, Path(scratch))
        runs = {name: [] for name in trees}
        floor, loads = [], []
        for _ in range(args.repeat):
            loads.append(os.getloadavg()[0])
            for name, source in trees.items():
                runs[name].append(first_and_warm(source, args.delay))
            floor.append(run_once(FLOOR, USER_ENVIRONMENT)[1])
        sliders = _slider_medians(ROOT / "src") if args.browser else None
    rows = [("floor: python -c 'import numpy'", f"{statistics.median(floor):.3f} s CPU", "")]
    summaries = {name: _summary(r) for name, r in runs.items()}
    for name, s in summaries.items():
        rows.append((f"{name}: the page, fetched at once", f"{1000 * s['page']:.1f} ms", ""))
        for view in VIEWS:
            rows.append(
                (
                    f"{name}: /api/{view} first, {args.delay:g} s after start",
                    f"{1000 * s['first'][view]:.1f} ms",
                    f"warm {1000 * s['warm'][view]:.1f} ms, ratio {s['ratio'][view]:.2f}x",
                )
            )
    if sliders:
        for view, median in sliders.items():
            rows.append(
                (
                    f"browser: {view} slider move to the redrawn view (median of 20)",
                    f"{median:.0f} ms",
                    f"budget {SLIDER_MS[view]:g} ms",
                )
            )
    rows.append(
        ("load average (1 min) during the runs", f"{statistics.median(loads):.1f}", f"on {os.cpu_count()} cores")
    )
    mine = summaries["this tree"]
    targets = [(mine["ratio"][view] <= FIRST_RATIO, f"/api/{view} first <= {FIRST_RATIO:g}x warm") for view in VIEWS]
    if sliders:
        targets += [(sliders[view] <= SLIDER_MS[view], f"{view} slider <= {SLIDER_MS[view]:g} ms") for view in sliders]
    return print_rows(rows, targets, args.check)


if __name__ == "__main__":
    sys.exit(main())
