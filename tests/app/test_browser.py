"""The app in a real browser (headless Chromium driven by Playwright): the page's numbers are the API's.

Each test opens the page of a fresh app-wide server, records every request the page makes and fails
if one goes anywhere but 127.0.0.1 (such a request is aborted, so the test never needs a network).
Screenshots of each view go to ``test-output/app/`` at the repository root and the test's tmp dir.
"""

from __future__ import annotations

import math
import shutil
import time
import urllib.parse

import pytest

from castorlab import Castor
from castorlab.app import api
from castorlab.report.words import tilt_sentence
from castorlab.vehicle.model import Vehicle

from .conftest import DESKTOP, OUTPUT

PHONE = {"width": 390, "height": 844}
#: slider moves in the tests of what a move redraws (how fast it redraws: benchmarks/bench_app.py --browser)
MOVES = 5


def wait(page, script, timeout=30.0):
    """Poll ``script`` in the page until it is truthy (the page's CSP forbids Playwright's eval polling)."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        value = page.evaluate(script)
        if value:
            return value
        time.sleep(0.03)
    raise AssertionError(f"timed out waiting for {script}")


def rendered(page, view) -> int:
    return page.evaluate(f"window.castorlab ? window.castorlab.rendered.{view} : 0")


def open_page(page, query="", view="castor"):
    page.goto(page.app.url + query)
    wait(page, f"window.castorlab && window.castorlab.rendered.{view} >= 1")


def page_query(page) -> dict:
    """The design the page shows, as the API's query (from its shareable link)."""
    link = page.input_value("#share-link")
    return {k: v[0] for k, v in urllib.parse.parse_qs(urllib.parse.urlsplit(link).query).items()}


def si(page, selector) -> float:
    return float(page.get_attribute(selector, "data-si"))


def screenshot(page, tmp_path, name):
    path = tmp_path / f"{name}.png"
    page.screenshot(path=str(path), full_page=True)
    OUTPUT.mkdir(parents=True, exist_ok=True)
    shutil.copy(path, OUTPUT / path.name)
    return path


def no_horizontal_scroll(page):
    width = page.evaluate("document.documentElement.scrollWidth")
    assert width <= page.viewport_size["width"] + 1, f"the page is {width} px wide"


# ---------------------------------------------------------------------- castor view
def test_castor_slider_redraws_and_numbers_are_the_apis(page, tmp_path):
    open_page(page)
    slider = page.locator("#r-cant")
    slider.focus()
    for _move in range(MOVES):
        before = rendered(page, "castor")
        page.keyboard.press("ArrowRight")
        wait(page, f"window.castorlab.rendered.castor > {before}")
    # the steps of the slider moved the cant: the page's numbers are the API's for the page's design
    query = page_query(page)
    assert float(query["cant"]) > 0.1
    view = api.castor_view(query)
    for key, field in (
        ("#sum-lateral-0", "normalized_lateral_force_at_0"),
        ("#sum-cosine", "cosine_max_difference"),
        ("#sum-lateral", "lateral_force"),
        ("#sum-height", "height_peak_to_peak"),
        ("#sum-bending", "max_swivel_bending_moment"),
    ):
        assert si(page, key) == pytest.approx(view["summary"][field], rel=1e-12)
    # and the plotted curve is the API's
    plotted = page.evaluate("document.getElementById('plot-lateral').chartData.series[0].y")
    assert plotted == pytest.approx(view["lateral"]["full"], rel=1e-12)
    screenshot(page, tmp_path, "castor-1280x800")


def test_typed_values_with_units_and_the_deg_rad_toggle(page):
    open_page(page)
    before = rendered(page, "castor")
    page.fill("#n-trail", "40")  # mm
    page.press("#n-trail", "Enter")
    wait(page, f"window.castorlab.rendered.castor > {before}")
    page.fill("#n-cant", "8")  # deg
    page.press("#n-cant", "Enter")
    # the render of the typed value (a request already in flight draws first)
    wait(
        page,
        f"Math.abs(window.castorlab.last.castor.inputs.cant - {math.radians(8)!r}) < 1e-12 && "
        "Math.abs(window.castorlab.last.castor.inputs.trail - 0.04) < 1e-12",
    )
    query = page_query(page)
    assert float(query["trail"]) == pytest.approx(0.040) and float(query["cant"]) == pytest.approx(math.radians(8))
    castor = Castor(cant=math.radians(8), trail=0.04)
    expected = float(castor.loads(0.0, 60.0, 0.025).lateral_force)
    text = page.inner_text("#sum-lateral")  # swivel 0: the lateral force at 60 N
    assert float(text.split()[0]) == pytest.approx(expected, rel=1e-3)
    assert page.inner_text("#u-cant") == "deg"
    before = rendered(page, "castor")
    page.check("input[name=angles][value=rad]")
    wait(page, f"window.castorlab.rendered.castor > {before}")
    # a render already on its way before the toggle can satisfy the count: wait for the rad axis itself
    wait(page, "Math.abs(document.getElementById('plot-lateral').chartData.x[0] + Math.PI) < 1e-9")
    assert page.inner_text("#u-cant") == "rad"
    assert float(page.input_value("#n-cant")) == pytest.approx(math.radians(8), rel=1e-5)
    xs = page.evaluate("document.getElementById('plot-lateral').chartData.x")
    assert xs[0] == pytest.approx(-math.pi)
    # a bad value: the API's one-line message in the page, the field marked
    page.fill("#n-cant", "2")
    page.press("#n-cant", "Enter")
    wait(page, "!document.getElementById('error').hidden")
    assert page.inner_text("#error") == "cant = 2.0 is not allowed; cant must be a finite angle with |value| < pi/2 rad"
    assert page.get_attribute("#n-cant", "aria-invalid") == "true"


def test_the_3d_castor_turns_with_the_keyboard_and_downloads(page, tmp_path):
    open_page(page)
    svg = page.locator("#castor3d")
    azimuth = float(svg.get_attribute("data-azimuth"))
    svg.focus()
    page.keyboard.press("ArrowLeft")
    assert float(svg.get_attribute("data-azimuth")) == azimuth + 10
    assert page.locator("#castor3d text", has_text="F_C").count() == 1
    with page.expect_download() as caught:
        page.click("button[data-image=castor3d-svg]")
    path = tmp_path / "castor3d.svg"
    caught.value.save_as(path)
    assert path.read_text().startswith("<svg") and "F_C" in path.read_text()
    with page.expect_download() as caught:
        page.click("button[data-image=castor3d-png]")
    caught.value.save_as(tmp_path / "castor3d.png")
    assert (tmp_path / "castor3d.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_plot_downloads_png_svg_csv_and_the_design_file(page, tmp_path):
    open_page(page, "?cant=0.15")
    card = page.locator("figure[data-plot=lateral]")
    for format_, magic in (("png", b"\x89PNG"), ("svg", b"<svg")):
        with page.expect_download() as caught:
            card.locator(f"button[data-image=lateral-{format_}]").click()
        target = tmp_path / f"lateral.{format_}"
        caught.value.save_as(target)
        assert target.read_bytes().startswith(magic), format_
    with page.expect_download() as caught:
        card.locator("a[data-csv=lateral]").click()
    caught.value.save_as(tmp_path / "lateral.csv")
    assert (tmp_path / "lateral.csv").read_text() == api.plot_csv("lateral", page_query(page))
    with page.expect_download() as caught:
        page.click("#save-castor")
    caught.value.save_as(tmp_path / "castor.toml")
    # the saved design is a file the command line reads, back to the page's design
    assert Castor.from_toml(tmp_path / "castor.toml") == Castor(cant=0.15)


def test_a_design_file_loads_and_a_bad_one_shows_the_clis_message(page, tmp_path, cli):
    open_page(page)
    good = tmp_path / "wide.toml"
    good.write_text('[castor]\ncant = "9deg"\ntrail = "60mm"\n')
    before = rendered(page, "castor")
    page.set_input_files("#load-castor", str(good))
    wait(page, f"window.castorlab.rendered.castor > {before}")
    assert float(page.input_value("#n-cant")) == pytest.approx(9.0)
    assert float(page.input_value("#n-trail")) == pytest.approx(60.0)
    bad = tmp_path / "typo.toml"
    bad.write_text('[castor]\ncant = "9 degrees"\n')
    page.set_input_files("#load-castor", str(bad))
    wait(page, "!document.getElementById('error').hidden")
    _status, _out, err = cli("forces", "--design", str(bad))
    assert f"castorlab forces: error: {page.inner_text('#error')}" == err.strip().replace(str(bad), "typo.toml")
    assert "Traceback" not in page.inner_text("body")


# ---------------------------------------------------------------------- chair view
def test_chair_answer_in_words_and_numbers(page, tmp_path):
    open_page(page, "?view=chair", "chair")
    sentence = page.inner_text("#chair-sentence")
    cant = float(page.get_attribute("#chair-sentence", "data-cant"))
    assert sentence == tilt_sentence(cant, handle_y=-0.40, handle_name="side-bar")
    assert sentence.startswith("Tilt the top of the swivel axis 5.14 deg (0.0898 rad) to the right")
    slider = page.locator("#r-mass")
    slider.focus()
    mass = float(page.input_value("#r-mass"))
    for _move in range(MOVES):
        before = rendered(page, "chair")
        page.keyboard.press("ArrowRight")
        wait(page, f"window.castorlab.rendered.chair > {before}")
    query = page_query(page)
    assert float(query["mass"]) > mass
    view = api.chair_view(query)
    assert si(page, "#chair-cant") == pytest.approx(view["answer"]["cant"], rel=1e-12)
    assert page.inner_text("#chair-sentence") == view["answer"]["sentence"]
    for i, row in enumerate(view["free_moments"]):
        assert si(page, f"#fm-vertical-{i}") == pytest.approx(row["vertical"], rel=1e-12)
        assert si(page, f"#fm-design-{i}") == pytest.approx(row["design"], rel=1e-9, abs=1e-12)
    # the chair is marked on the chart at its offset and cant (the chart is asked after the answer)
    wait(
        page,
        f"window.castorlab.last.chart && Math.abs(window.castorlab.last.chart.chair.cant - "
        f"{view['answer']['cant']!r}) < 1e-12",
    )
    marker = page.evaluate(
        "(() => { const d = document.getElementById('plot-chart').data; return d[d.length - 1]; })()"
    )
    assert marker["x"][0] == pytest.approx(400.0) and marker["y"][0] == pytest.approx(
        math.degrees(view["answer"]["cant"])
    )
    screenshot(page, tmp_path, "chair-1280x800")


def test_handle_side_and_typed_chair_values(page):
    open_page(page, "?view=chair", "chair")
    before = rendered(page, "chair")
    page.check("input[name=handle_side][value=left]")
    wait(page, f"window.castorlab.rendered.chair > {before}")
    assert "to the left, toward the caregiver at the left side bar" in page.inner_text("#chair-sentence")
    before = rendered(page, "chair")
    page.fill("#n-handle_offset", "300")
    page.press("#n-handle_offset", "Enter")
    wait(page, f"window.castorlab.rendered.chair > {before}")
    view = api.chair_view(page_query(page))
    assert view["inputs"]["handle_offset"] == pytest.approx(0.3) and view["inputs"]["handle_side"] == "left"
    assert si(page, "#chair-cant") == pytest.approx(view["answer"]["cant"], rel=1e-12)


def test_upload_a_vehicle_file_and_a_bad_one(page, tmp_path, cli):
    open_page(page, "?view=chair", "chair")
    good = tmp_path / "my-chair.toml"
    good.write_text(Vehicle.preset("conventional-4-wheel").to_toml())
    before = rendered(page, "chair")
    page.set_input_files("#load-vehicle", str(good))
    wait(page, f"window.castorlab.rendered.chair > {before}")
    assert page.input_value("#vehicle") == "file"
    assert float(page.input_value("#n-mass")) == pytest.approx(90.0)
    expected = api.chair_view({"vehicle": "conventional-4-wheel"})["answer"]["cant"]
    assert si(page, "#chair-cant") == pytest.approx(expected, rel=1e-12)
    bad = tmp_path / "bad-chair.toml"
    bad.write_text(good.read_text().replace("track_width", "track_widht"))
    page.set_input_files("#load-vehicle", str(bad))
    wait(page, "!document.getElementById('error').hidden")
    # the chart asked for the good file after its answer must not wipe the bad file's error
    wait(page, "window.castorlab.idle()")
    assert page.is_visible("#error")
    _status, _out, err = cli("design", "--vehicle", str(bad))
    assert f"castorlab design: error: {page.inner_text('#error')}" == err.strip().replace(str(bad), "bad-chair.toml")


@pytest.mark.slow
def test_a_shared_link_reproduces_the_page(page, browser, tmp_path):
    open_page(page, "?view=chair", "chair")
    good = tmp_path / "linked.toml"
    good.write_text(Vehicle.preset("proof-of-concept-3-wheel").to_toml().replace("mass = 54.0", "mass = 66.0"))
    before = rendered(page, "chair")
    page.set_input_files("#load-vehicle", str(good))
    wait(page, f"window.castorlab.rendered.chair > {before}")
    before = rendered(page, "chair")
    page.fill("#n-com_z", "520")
    page.press("#n-com_z", "Enter")
    wait(page, f"window.castorlab.rendered.chair > {before}")
    page.check("input[name=angles][value=rad]")
    link = page.input_value("#share-link")
    sentence, cant = page.inner_text("#chair-sentence"), si(page, "#chair-cant")
    other = page.context.new_page()
    other.goto(link)
    wait(other, "window.castorlab && window.castorlab.rendered.chair >= 1")
    assert other.inner_text("#chair-sentence") == sentence and si(other, "#chair-cant") == cant
    assert other.is_checked("input[name=angles][value=rad]")
    assert float(other.input_value("#n-mass")) == 66.0 and float(other.input_value("#n-com_z")) == 520.0
    assert other.input_value("#vehicle") == "file"
    other.close()


@pytest.mark.slow
def test_simulated_trajectories_with_progress_time_slider_and_csv(page, tmp_path):
    open_page(page, "?view=chair", "chair")
    page.click("#simulate-start")
    assert page.is_visible("#simulate-progress") and page.is_visible("#simulate-cancel")
    job = wait(page, "document.body.dataset.trajectory", timeout=120)
    assert not page.is_visible("#simulate-cancel")
    traces = page.evaluate("document.getElementById('plot-trajectory').data.length")
    assert traces == 4  # two paths and two chairs at the slider's time
    page.locator("#time-slider").fill("10")
    assert page.inner_text("#time-value") == "10.0 s"
    chair_at = page.evaluate("document.getElementById('plot-trajectory').data[3].x[0]")
    result = page.evaluate(f"fetch('/api/jobs/{job}/result').then((r) => r.json())")
    designed = list(result["runs"].values())[1]
    assert chair_at == pytest.approx(designed["x"][designed["time"].index(10.0)])
    with page.expect_download() as caught:
        page.click("#trajectory-csv")
    caught.value.save_as(tmp_path / "trajectory.csv")
    assert (tmp_path / "trajectory.csv").read_text().startswith("run,time [s],x [m]")
    screenshot(page, tmp_path, "chair-trajectory-1280x800")


def test_the_report_shows_progress_and_can_be_cancelled(page):
    open_page(page)
    page.click("#report-start")
    wait(page, "document.getElementById('report-status').textContent.includes('(')")  # a progress message
    assert page.is_visible("#report-progress")
    page.click("#report-cancel")
    wait(page, "document.getElementById('report-status').textContent === 'cancelled'")
    job = page.get_attribute("#report-start", "data-job")
    assert page.app.jobs.get(job).state == "cancelled"
    assert not page.is_disabled("#report-start")


@pytest.mark.slow
def test_the_whole_report_downloads_as_a_zip(page, tmp_path):
    import zipfile

    open_page(page)
    page.click("#report-start")
    with page.expect_download(timeout=300_000) as caught:
        wait(page, "document.getElementById('report-status').textContent.startsWith('done')", timeout=300)
    caught.value.save_as(tmp_path / "report.zip")
    assert "castorlab-report/report.html" in zipfile.ZipFile(tmp_path / "report.zip").namelist()


# ---------------------------------------------------------------------- keyboard, phone width, shimmy
@pytest.mark.slow
def test_keyboard_reaches_every_view_and_control(page, tmp_path):
    open_page(page)
    page.focus("#tab-castor")
    page.keyboard.press("ArrowRight")
    wait(page, "window.castorlab.rendered.chair >= 1")
    assert page.evaluate("document.activeElement.id") == "tab-chair"
    assert page.is_visible("#view-chair") and not page.is_visible("#view-castor")
    page.keyboard.press("ArrowRight")
    wait(page, "window.castorlab.rendered.shimmy >= 1")
    assert page.evaluate("document.activeElement.id") == "tab-shimmy"
    screenshot(page, tmp_path, "shimmy-1280x800")
    page.keyboard.press("ArrowRight")
    wait(page, "window.castorlab.rendered.population >= 1")
    assert page.evaluate("document.activeElement.id") == "tab-population"
    page.keyboard.press("ArrowRight")
    assert page.evaluate("document.activeElement.id") == "tab-castor"
    # Tab walks through the controls: every slider and number field is reached
    seen = set()
    for _step in range(60):
        page.keyboard.press("Tab")
        seen.add(page.evaluate("document.activeElement.id"))
    assert {"r-cant", "n-cant", "r-normal_force", "n-swivel", "castor3d", "report-start"} <= seen
    assert page.locator("label[for=load-castor]").get_attribute("tabindex") == "0"


@pytest.mark.parametrize("view", ["castor", "chair", "shimmy", "population"])
def test_each_view_fits_a_phone_screen(browser, app, tmp_path, view):
    context = browser.new_context(viewport=PHONE, device_scale_factor=2, is_mobile=True, has_touch=True)
    outside = []
    context.route(
        "**/*",
        lambda r: (
            r.continue_()
            if urllib.parse.urlsplit(r.request.url).hostname == "127.0.0.1"
            else (outside.append(r.request.url), r.abort())
        ),
    )
    phone = context.new_page()
    phone.goto(f"{app.url}?view={view}")
    wait(phone, f"window.castorlab && window.castorlab.rendered.{view} >= 1")
    no_horizontal_scroll(phone)
    assert phone.is_visible("#error") is False
    screenshot(phone, tmp_path, f"{view}-390x844")
    context.close()
    assert outside == []


def test_shimmy_view_is_the_apis(page):
    open_page(page, "?view=shimmy&swivel_damping=0.02", "shimmy")
    view = api.shimmy_view(page_query(page))
    plotted = page.evaluate("document.getElementById('plot-shimmy').data[0].y")
    assert plotted == view["critical_speed"]
    assert si(page, "#shimmy-trail") == pytest.approx(0.05)


@pytest.mark.slow
def test_population_view_is_the_apis(page, tmp_path):
    open_page(page, "?view=population&samples=1000&seed=3&threshold=2", "population")
    assert page.is_visible("#view-population") and not page.is_visible("#view-castor")
    query = page_query(page)
    assert query["view"] == "population" and query["samples"] == "1000" and query["seed"] == "3"
    view = api.population_view(query)
    assert page.text_content("#population-sentence") == view["answer"]["sentence"]
    assert si(page, "#pop-cant") == view["answer"]["cant"]
    assert si(page, "#pop-share-robust") == view["shares"]["robust"]
    assert si(page, "#pop-share-vertical") == view["shares"]["vertical"]
    plotted = page.evaluate("document.getElementById('plot-population').data[0].y")
    assert plotted == view["histogram"]["robust"]
    # a changed spread is a new request, a new population and the link follows it
    before = rendered(page, "population")
    page.fill("#n-mass_std", "20")
    page.press("#n-mass_std", "Enter")
    wait(page, f"window.castorlab.rendered.population > {before}")
    assert page_query(page)["mass_std"] == "20"
    assert si(page, "#pop-cant") == api.population_view(page_query(page))["answer"]["cant"]
    timings = page.evaluate("window.castorlab.timings.population")
    print(f"population view renders: {', '.join(f'{t:.0f}' for t in timings)} ms")
    screenshot(page, tmp_path, "population-1280x800")
    # a bad value shows the API's one-line message and leaves the page as it was
    page.fill("#n-samples", "2.5")
    page.press("#n-samples", "Enter")
    wait(page, "!document.getElementById('error').hidden")
    assert "samples = '2.5' is not allowed" in page.text_content("#error")


def _boxes_overlap(a, b) -> bool:
    return a["left"] < b["right"] and b["left"] < a["right"] and a["top"] < b["bottom"] and b["top"] < a["bottom"]


#: the legend's and the x-axis title's boxes in a Plotly plot, in page pixels
_LEGEND_AND_TITLE = """(id) => {
  const box = (el) => { const r = el.getBoundingClientRect(); return {left: r.left, right: r.right, top: r.top,
                                                                       bottom: r.bottom}; };
  const root = document.getElementById(id);
  return {legend: box(root.querySelector("g.legend")), title: box(root.querySelector("g.g-xtitle")),
          ticks: box(root.querySelector("g.xaxislayer-above"))};
}"""


@pytest.mark.parametrize("viewport", [DESKTOP, PHONE])
def test_the_design_charts_legend_clears_its_x_axis_label(browser, app, tmp_path, viewport):
    """The legend sat at y = -0.2 of the plot, on top of the x-axis label "push-bar offset ... [mm]"."""
    context = browser.new_context(viewport=viewport)
    context.route(
        "**/*", lambda r: r.continue_() if urllib.parse.urlsplit(r.request.url).hostname == "127.0.0.1" else r.abort()
    )
    tab = context.new_page()
    tab.goto(f"{app.url}?view=chair")
    wait(tab, "window.castorlab && window.castorlab.rendered.chart >= 1")
    boxes = tab.evaluate(_LEGEND_AND_TITLE, "plot-chart")
    screenshot(tab, tmp_path, f"chair-chart-legend-{viewport['width']}x{viewport['height']}")
    context.close()
    assert boxes["legend"]["bottom"] > boxes["legend"]["top"] and boxes["title"]["bottom"] > boxes["title"]["top"]
    assert not _boxes_overlap(boxes["legend"], boxes["title"]), boxes
    assert not _boxes_overlap(boxes["legend"], boxes["ticks"]), boxes
