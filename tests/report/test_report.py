"""End to end: ``castorlab report`` into a temporary folder, checked against the API."""

import csv
import html
import re
from pathlib import Path

import numpy as np
import pytest

from castorlab import Castor, cosine_difference
from castorlab.trials.io import read_dataset
from castorlab.trials.analysis import analyze
from castorlab.report.figures import FIGURES, TRAJECTORIES, WHEELCHAIR_PULL_FORCE
from castorlab.vehicle.steady import steady_state
from castorlab.vehicle.model import Vehicle
from castorlab.vehicle.cant_design import zero_moment_cant

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "data"


def summary(folder: Path) -> dict:
    with (folder / "summary.csv").open() as stream:
        return {row["quantity"]: float(row["value"]) for row in csv.DictReader(stream)}


@pytest.fixture(scope="module")
def report_default(tmp_path_factory, castorlab_cmd):
    import subprocess

    folder = tmp_path_factory.mktemp("report")
    result = subprocess.run([castorlab_cmd, "report", "--out", str(folder)], capture_output=True, text=True,
                            timeout=300)
    assert result.returncode == 0, result.stderr
    return folder, result


@pytest.fixture(scope="module")
def report_with_data(tmp_path_factory, castorlab_cmd):
    import subprocess

    folder = tmp_path_factory.mktemp("report-data")
    result = subprocess.run([castorlab_cmd, "report", "--data", str(EXAMPLES), "--out", str(folder)],
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    return folder, result


def test_every_figure_and_csv_is_there(report_default):
    folder, result = report_default
    drawn = [spec for spec in FIGURES if spec is not WHEELCHAIR_PULL_FORCE]   # figure 7 needs wheelchair data
    for spec in drawn:
        for suffix in (".png", ".svg", ".csv"):
            assert (folder / f"{spec.name}{suffix}").stat().st_size > 0, spec.name + suffix
    assert (folder / "fig3_neutral.csv").exists() and (folder / "fig6_runs.csv").exists()
    assert not (folder / f"{WHEELCHAIR_PULL_FORCE.name}.png").exists()
    page = (folder / "report.html").read_text()
    assert page.index('id="summary"') < page.index("<figure")   # opens with the summary
    assert page.count("data:image/png;base64,") == len(drawn)   # self-contained
    assert f"{TRAJECTORIES.name}: {TRAJECTORIES.title}" in result.stderr   # says what it is doing


def test_summary_numbers_equal_the_api(report_default):
    folder, _ = report_default
    values = summary(folder)
    castor, chair = Castor.preset("reference-treadmill"), Vehicle.preset("proof-of-concept-3-wheel")
    published = cosine_difference(castor.replace(cant=np.array([0.1, 0.2])), 0.025).max_difference
    assert values["published check: max |F_t/F_n full - cosine|, cant 0.1 rad, f_r 0.025"] == published[0]
    assert values["published check: max |F_t/F_n full - cosine|, cant 0.2 rad, f_r 0.025"] == published[1]
    assert f"{published[0]:.4f}" == "0.0045" and f"{published[1]:.4f}" == "0.0089"
    assert values["height change of D over a turn, cant 0.1 rad"] == float(castor.height_range().peak_to_peak)
    design = zero_moment_cant(chair)
    assert values["cant for zero free moment, proof-of-concept-3-wheel at side-bar"] == float(design.cant)
    vertical = steady_state(chair.with_castor(0, cant=0.0), handle="side-bar")
    assert values["free moment needed with a vertical axis"] == float(vertical.free_moment)
    bending = castor.replace(cant=0.2).loads(np.radians(np.linspace(-180, 180, 361)), 1.0, 0.025)
    assert values["max swivel bending moment per N, cant 0.2 rad"] == float(bending.swivel_bending_moment.max())
    # the HTML shows the same numbers as summary.csv
    page = (folder / "report.html").read_text()
    shown = dict(re.findall(r"<tr><td>(.*?)</td><td class='num' data-value='([^']*)'>", page))
    assert {html.unescape(k): float(v) for k, v in shown.items()} == values


def test_report_with_data_adds_the_analysis(report_with_data):
    folder, _ = report_with_data
    values = summary(folder)
    rig = analyze(read_dataset(EXAMPLES / "rig"))
    wheelchair = analyze(read_dataset(EXAMPLES / "wheelchair"))
    assert values["castor weight missed by the sensor (estimate)"] == rig.castor_weight
    assert values["regression of f_r on cant: p-value"] == rig.regression["pvalue"]
    assert values["t-test of the pull force, control vs test: p"] == wheelchair.pull_force_test["p"]
    assert (folder / f"{WHEELCHAIR_PULL_FORCE.name}.png").exists()
    fig2 = list(csv.DictReader((folder / "fig2_lateral_force_vs_load.csv").open()))
    assert "model_with_castor_weight_cant_0.2" in fig2[0]


def test_report_errors(run):
    assert "no manifest.toml here or in its subfolders" in run("report", "--data", ".", check=2).stderr
    assert "unknown castor preset 'x'" in run("report", "--castor", "x", check=2).stderr
