"""The first screen of the report in a real browser: the designer's answer must be on it.

Headless Chromium (Debian's, at /usr/bin/chromium) driven by Playwright opens the report made by
the command's own path, takes a screenshot of the first screen (1280 x 800) into the test's output
folder and a stable copy at ``test-output/report-first-screen.png`` (git-ignored; CI keeps it as an
artefact), and checks that the answer sentence is there, visible, without scrolling. Without a
browser the test skips, unless CASTORLAB_REQUIRE_BROWSER=1 (CI), where it fails.
"""

import os
import shutil
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
CHROMIUM = "/usr/bin/chromium"
ARGS = [
    "--no-sandbox",
    "--headless",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
SCREEN = {"width": 1280, "height": 800}


def _browser_or_skip():
    required = os.environ.get("CASTORLAB_REQUIRE_BROWSER") == "1"
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        if required:
            pytest.fail("CASTORLAB_REQUIRE_BROWSER=1 but Playwright is not installed (pip install playwright)")
        pytest.skip("Playwright is not installed (pip install playwright)")
    if not os.access(CHROMIUM, os.X_OK):
        if required:
            pytest.fail(f"CASTORLAB_REQUIRE_BROWSER=1 but {CHROMIUM} is missing (apt-get install chromium)")
        pytest.skip(f"no browser at {CHROMIUM}")
    return sync_playwright


@pytest.mark.slow
def test_the_first_screen_shows_the_answer(tmp_path):
    sync_playwright = _browser_or_skip()
    from castorlab import Vehicle, zero_moment_cant
    from castorlab.report.document import make_report
    from castorlab.study.words import tilt_sentence

    chair = Vehicle.preset("proof-of-concept-3-wheel")
    _, page_path = make_report(None, chair, None, tmp_path / "report")
    sentence = tilt_sentence(float(zero_moment_cant(chair).cant), handle_y=-0.40, handle_name="side-bar")
    shot = tmp_path / "report-first-screen.png"

    def look():
        with sync_playwright() as playwright:
            browser = playwright.chromium.launch(executable_path=CHROMIUM, args=ARGS)
            try:
                page = browser.new_page(viewport=SCREEN)
                page.goto(page_path.as_uri())
                page.screenshot(path=str(shot))  # the first screen only, as a reader sees it on opening
                answer = page.locator("#answer")
                assert answer.inner_text().strip() == sentence
                assert answer.is_visible()
                box = answer.bounding_box()
                assert box is not None and box["y"] >= 0 and box["y"] + box["height"] <= SCREEN["height"], box
                # and it is not covered: the element at its center is the answer itself
                on_top = page.evaluate(
                    "([x, y]) => document.elementFromPoint(x, y).id",
                    [box["x"] + box["width"] / 2, box["y"] + box["height"] / 2],
                )
                assert on_top == "answer"
                # the summary starts on the same screen, the first row the cant in both units
                first = page.locator("#summary td.num").first
                assert first.inner_text() == "5.14 deg (0.0898 rad)" and first.bounding_box()["y"] < SCREEN["height"]
                # every figure is drawn (inline SVG, nothing to load)
                assert page.locator("figure svg").count() == page.locator("figure").count() >= 9
            finally:
                browser.close()

    # in a thread of its own: the app's browser tests keep a session-wide Playwright (and its event
    # loop) open in the main thread, and the sync API refuses to start inside a running loop
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(1) as pool:
        pool.submit(look).result()
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and shot.stat().st_size > 10_000
    stable = ROOT / "test-output"
    stable.mkdir(exist_ok=True)
    shutil.copyfile(shot, stable / shot.name)


@pytest.mark.slow
def test_the_first_screen_says_the_shimmy_answer(tmp_path):
    """A chair whose castors lean back: the page says its margin, its verdict and the divergence,
    on the first screen, as the study (and so ``castorlab design`` and the app) says them."""
    sync_playwright = _browser_or_skip()
    from castorlab import Vehicle
    from castorlab.report.document import make_report
    from castorlab.study.answer import design_answer
    from castorlab.study.request import build_chair
    from castorlab.study.shimmy import shimmy_answer

    chair = Vehicle.from_toml(ROOT / "tests" / "chairs" / "negative-rake.toml")
    _, page_path = make_report(None, chair, None, tmp_path / "report")
    expected = shimmy_answer(design_answer(build_chair(chair)))
    shot = tmp_path / "report-shimmy.png"

    def look():
        with sync_playwright() as playwright:
            browser = playwright.chromium.launch(executable_path=CHROMIUM, args=ARGS)
            try:
                page = browser.new_page(viewport=SCREEN)
                page.goto(page_path.as_uri())
                page.screenshot(path=str(shot))
                assert page.inner_text("#shimmy-margin").strip() == expected.margin_sentence
                assert page.inner_text("#shimmy-verdict").strip() == expected.verdict
                modes = [m.strip() for m in page.locator("#unstable-modes li").all_inner_texts()]
                assert modes == list(expected.mode_sentences) and "a divergence" in modes[0]
                box = page.locator("#shimmy-margin").bounding_box()
                assert box is not None and box["y"] + box["height"] <= SCREEN["height"], box
                # the rows of the summary carry the margin's number, at full precision
                cell = page.locator("#summary tr", has_text="largest tire relaxation length").locator("td.num").first
                assert float(cell.get_attribute("data-value")) == expected.max_relaxation_length
            finally:
                browser.close()

    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(1) as pool:
        pool.submit(look).result()
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and shot.stat().st_size > 10_000
    stable = ROOT / "test-output"
    stable.mkdir(exist_ok=True)
    shutil.copyfile(shot, stable / shot.name)
