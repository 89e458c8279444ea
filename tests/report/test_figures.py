"""Each figure of the report on its own, without the CLI: its numbers against the physics and the
API, its drawing, and the list of sections the report loops over."""

import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from castorlab import Castor, steady_state, zero_moment_cant
from castorlab.report.data import REPORT_CANTS, ReportContext, SummaryRow, report_context
from castorlab.report.document import compute_report
from castorlab.report.figures import (BENDING_MOMENT, DESIGN_CHART, FIGURES, FREE_MOMENT_VS_TURN_RADIUS,
                                      HEIGHT_VS_SWIVEL, LATERAL_FORCE_VS_LOAD, LATERAL_FORCE_VS_SWIVEL, RIG_ANALYSIS,
                                      SECTIONS, TRAJECTORIES, WEDGE, WHEELCHAIR_PULL_FORCE, FigureSpec,
                                      SummarySpec)
from castorlab.trials.analysis import analyze
from castorlab.trials.io import read_dataset
from castorlab.vehicle.model import Vehicle

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples" / "data"
CASTOR = Castor.preset("reference-treadmill")
CHAIR = Vehicle.preset("proof-of-concept-3-wheel")


@pytest.fixture(scope="module")
def report():
    """Every section computed once, with the example rig and wheelchair data."""
    return compute_report(report_context(CASTOR, CHAIR, EXAMPLES))


@pytest.fixture(scope="module")
def computed(report):
    return {spec.name: data for spec, data in report.figures}


def values_cant(data) -> str:
    return f"{float(zero_moment_cant(CHAIR, handle='side-bar').cant):.3f}"


def rows_of(data) -> dict:
    return {row.quantity: row.value for row in data.rows}


# ---------------------------------------------------------------------- the list of sections
def test_each_figure_name_is_written_once_in_the_package():
    names = [spec.name for spec in FIGURES]
    assert len(set(names)) == len(names) and len({spec.number for spec in FIGURES}) == len(names)
    source = "".join(path.read_text() for path in (ROOT / "src" / "castorlab").rglob("*.py"))
    for name in names:
        assert source.count(f'"{name}"') == 1, name
        assert re.fullmatch(r"fig\d+[a-z]?_[a-z0-9_]+", name), name


def test_sections_apply_to_the_data_they_need():
    plain = ReportContext(castor=CASTOR, vehicle=CHAIR)
    assert ([s.name for s in SECTIONS if s.applies(plain) and isinstance(s, FigureSpec)]
            == [s.name for s in FIGURES[:-1]])
    assert WEDGE.applies(plain)
    assert not RIG_ANALYSIS.applies(plain) and not WHEELCHAIR_PULL_FORCE.applies(plain)
    assert plain.rolling_resistance == 0.025


def test_the_summary_is_the_sections_rows_in_order(report):
    expected = []
    for section in SECTIONS:
        if section.applies(report.context):
            expected.extend(section.compute(report.context) if isinstance(section, SummarySpec) else
                            dict(report.figures)[section].rows)
    assert [row.quantity for row in report.rows] == [row.quantity for row in expected]
    assert all(isinstance(row, SummaryRow) and type(row.value) is float and row.unit for row in report.rows)
    assert len({row.quantity for row in report.rows}) == len(report.rows)   # no quantity twice


def test_csv_tables_are_named_after_the_figure(computed):
    assert set(HEIGHT_VS_SWIVEL.csv_tables(computed[HEIGHT_VS_SWIVEL.name])) == {HEIGHT_VS_SWIVEL.name, "fig3_neutral"}
    assert set(TRAJECTORIES.csv_tables(computed[TRAJECTORIES.name])) == {TRAJECTORIES.name, "fig6_runs"}
    for spec in FIGURES:
        table = computed[spec.name].table
        lengths = {len(np.asarray(column)) for column in table.values()}
        assert len(lengths) == 1, spec.name   # a CSV needs columns of one length


def test_a_castor_array_is_refused():
    from castorlab.errors import DataError

    with pytest.raises(DataError, match="one castor design"):
        ReportContext(castor=CASTOR.replace(cant=np.array([0.0, 0.1])), vehicle=CHAIR)


# ---------------------------------------------------------------------- figure by figure
def test_lateral_force_vs_swivel_against_the_model_and_the_published_check(report, computed):
    data = computed[LATERAL_FORCE_VS_SWIVEL.name]
    fr = report.context.rolling_resistance
    assert fr != 0.025 and fr == report.context.rig.model_rolling_resistance   # from the data
    swivel = data.table["swivel"]
    assert swivel[0] == pytest.approx(-math.pi) and swivel[-1] == pytest.approx(math.pi) and len(swivel) == 361
    full = CASTOR.replace(cant=0.15).loads(swivel, 1.0, fr).lateral_force
    np.testing.assert_array_equal(data.table["full_cant_0.15"], full)
    # the cosine approximation is cant cos(swivel) (spec section 4), and the full model is close to it
    np.testing.assert_allclose(data.table["cosine_cant_0.15"], 0.15 * np.cos(swivel), atol=1e-15)
    assert np.max(np.abs(data.table["full_cant_0.15"] - data.table["cosine_cant_0.15"])) < 0.01
    values = rows_of(data)
    assert round(values["published check: max |F_t/F_n full - cosine|, cant 0.1 rad, f_r 0.025"], 4) == 0.0045
    assert round(values["published check: max |F_t/F_n full - cosine|, cant 0.2 rad, f_r 0.025"], 4) == 0.0089
    assert data.measured is not None and len(data.measured.x) == 8   # 8 swivel angles at cant 0.1, 60.3 N
    assert set(np.round(data.measured.x)) == set(range(-180, 180, 45))


def test_lateral_force_vs_load_with_the_castor_weight(report, computed):
    data = computed[LATERAL_FORCE_VS_LOAD.name]
    weight = report.context.rig.castor_weight
    load = data.table["normal_force"]
    model = data.table["model_cant_0.2"]
    assert np.ptp(model) == 0.0   # the massless model does not depend on the load
    with_weight = data.table["model_with_castor_weight_cant_0.2"]
    np.testing.assert_allclose(with_weight * load / (load + weight), model, rtol=1e-13)
    assert with_weight[0] > with_weight[-1] > model[-1]   # the deviation fades with load
    assert sorted(data.measured) == list(REPORT_CANTS) and len(data.measured[0.2].x) == 4


def test_height_vs_swivel_neutral_orientation_and_range(computed):
    data = computed[HEIGHT_VS_SWIVEL.name]
    neutral = data.extra_tables["neutral"]
    assert np.ptp(data.table["height_cant_0"]) < 1e-12   # a vertical axis keeps D at one height
    # cant alone puts the neutral (lowest-D) orientation at a swivel of -90 deg (spec section 8)
    np.testing.assert_allclose(neutral["neutral_swivel"][1:], -math.pi / 2, atol=1e-9)
    # the grid includes -90 deg, so its lowest point is the refined minimum
    np.testing.assert_allclose(neutral["min_height"], [data.table[f"height_cant_{c:g}"].min() for c in REPORT_CANTS],
                               rtol=0, atol=1e-12)
    assert np.all(np.diff(neutral["peak_to_peak"]) > 0)   # the height swing grows with cant
    values = rows_of(data)
    assert values["height change of D over a turn, cant 0.1 rad"] == pytest.approx(0.010, abs=0.001)  # spec: ~10 mm


def test_bending_moment_grows_with_cant(report, computed):
    data = computed[BENDING_MOMENT.name]
    maxima = [rows_of(data)[f"max swivel bending moment per N, cant {c:g} rad"] for c in REPORT_CANTS]
    assert np.all(np.diff(maxima) > 0)   # spec section 6
    # vertical axis: F_n at the trail, F_l = -f_r F_n at the height of D and M_t = f_r F_n r_w all bend
    # the stem about t, so per newton the moment is trail + f_r * stem_length at every swivel angle
    flat = data.table["bending_per_newton_cant_0"]
    fr = report.context.rolling_resistance
    np.testing.assert_allclose(flat, CASTOR.trail + fr * CASTOR.stem_length, rtol=1e-12)


def test_design_chart_and_designed_cant(report, computed):
    data = computed[DESIGN_CHART.name]
    values = rows_of(data)
    cant = values["cant for zero free moment, proof-of-concept-3-wheel at side-bar"]
    assert cant == float(zero_moment_cant(CHAIR, handle="side-bar").cant) and 0.0 < cant < 0.5
    # with the designed cant the chair needs no free moment in straight motion, the vertical axis does
    assert abs(float(steady_state(CHAIR.with_castor(0, cant=cant), handle="side-bar").free_moment)) < 1e-6
    assert abs(values["free moment needed with a vertical axis"]) > 0.1
    # uphill and downhill the push changes but the castor's force hardly does: opposite free moments
    up, down = (values[f"free moment with the designed cant on a {g} % grade"] for g in ("+2", "-2"))
    assert up * down < 0
    assert data.chart.cant.shape == (10, 50) and len(data.table) == 11
    assert np.all(np.diff(data.chart.cant, axis=1)[np.isfinite(np.diff(data.chart.cant, axis=1))] > 0)  # more offset


def test_free_moment_in_turns_tends_to_the_straight_value(computed, report):
    table = computed[FREE_MOMENT_VS_TURN_RADIUS.name].table
    straight_vertical = float(steady_state(report.context.chair.vertical, handle="side-bar").free_moment)
    assert table["vertical_left"][-1] == pytest.approx(straight_vertical, rel=0.1)
    assert abs(table["designed_left"][-1]) < 0.1 * abs(straight_vertical)
    assert np.all(np.isfinite(table["designed_right"]))


def test_simulated_runs_veer_with_the_vertical_axis_only(computed):
    data = computed[TRAJECTORIES.name]
    values = rows_of(data)
    vertical = values["heading change in 60 s, vertical axis, constant side push"]
    designed = values["heading change in 60 s, designed cant, constant side push"]
    assert abs(vertical) > 1.0 and abs(designed) < 0.1 * abs(vertical)
    held = [v for k, v in values.items() if k.startswith("RMS free moment after 20 s")]
    assert len(held) == 2 and held[1] < 0.2 * held[0]
    assert all(v < 0 for k, v in values.items() if k.startswith("largest eigenvalue"))   # both run straight stably
    labels = list(data.extra_tables["runs"]["label"])   # run1..run4 of the CSV, vertical first
    assert [label.split(",")[0] for label in labels] == ["vertical axis"] * 2 + [f"cant {values_cant(data)} rad"] * 2
    assert data.table["time"][-1] == pytest.approx(60.0)


def test_rig_and_wheelchair_rows_equal_the_analysis(report, computed):
    rig = analyze(read_dataset(EXAMPLES / "rig"))
    wheelchair = analyze(read_dataset(EXAMPLES / "wheelchair"))
    rows = {row.quantity: row.value for row in RIG_ANALYSIS.compute(report.context)}
    assert rows["castor weight missed by the sensor (estimate)"] == rig.castor_weight
    assert rows["regression of f_r on cant: slope"] == rig.regression["slope"]
    data = computed[WHEELCHAIR_PULL_FORCE.name]
    assert rows_of(data)["t-test of the pull force, control vs test: p"] == wheelchair.pull_force_test["p"]
    assert [len(v) for v in data.values.values()] == [3, 3]
    assert (data.t, data.p) == (wheelchair.pull_force_test["t"], wheelchair.pull_force_test["p"])
    pull = [rows_of(data)[f"pull force, {c}"] for c in ("control", "test")]
    assert pull[1] == pytest.approx(pull[0], rel=0.05)   # published: 4.55 N and 4.56 N


@pytest.mark.parametrize("spec", FIGURES, ids=lambda spec: spec.name)
def test_every_figure_draws(spec, computed, tmp_path):
    from matplotlib.figure import Figure

    figure = spec.draw(computed[spec.name])
    assert isinstance(figure, Figure)
    axes = figure.get_axes()
    assert axes and sum(len(ax.get_lines()) + len(ax.collections) for ax in axes) > 0
    figure.savefig(tmp_path / "f.png", dpi=30)
    assert (tmp_path / "f.png").read_bytes()[:4] == b"\x89PNG"


def test_figure_one_prints_its_differences(computed):
    data = computed[LATERAL_FORCE_VS_SWIVEL.name]
    text = "".join(t.get_text() for t in LATERAL_FORCE_VS_SWIVEL.draw(data).get_axes()[0].texts)
    for cant, peak, rms in zip(data.cants[1:], data.max_difference[1:], data.rms_difference[1:]):
        assert f"cant {cant:g} rad  {peak:.4f}  {rms:.4f}" in text


def test_computing_needs_no_matplotlib():
    code = ("import sys\nsys.modules['matplotlib'] = None\n"
            "from castorlab import Castor, Vehicle\n"
            "from castorlab.report.data import ReportContext\n"
            "from castorlab.report.figures import HEIGHT_VS_SWIVEL, LATERAL_FORCE_VS_SWIVEL\n"
            "context = ReportContext(Castor.preset('reference-treadmill'),\n"
            "                        Vehicle.preset('proof-of-concept-3-wheel'))\n"
            "print(len(LATERAL_FORCE_VS_SWIVEL.compute(context).rows), len(HEIGHT_VS_SWIVEL.compute(context).rows))\n")
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert result.stdout.split() == ["10", "2"]


def test_a_new_figure_is_one_more_spec(tmp_path):
    # the report loop takes any list of specs: a figure added in one place appears in the files and the page
    from castorlab.report.data import FigureData
    from castorlab.report.document import write_report
    from castorlab.report.plots import plot_curves

    extra = FigureSpec(
        name="fig9_trail", title="trail", caption="A made-up figure.",
        compute=lambda context: FigureData(table={"x": np.arange(3.0)},
                                           rows=(SummaryRow("trail", context.castor.trail, "m", "Castor.trail"),)),
        draw=lambda data: plot_curves(data.table["x"], {"x": data.table["x"]}, xlabel="x", ylabel="y", title="t"))
    done = compute_report(ReportContext(castor=CASTOR, vehicle=CHAIR), sections=(extra,))
    page = write_report(done, tmp_path).read_text()
    assert "A made-up figure." in page and "data-value='0.05'" in page
    assert (tmp_path / "fig9_trail.csv").read_text() == "x\n0.0\n1.0\n2.0\n"
    assert (tmp_path / "summary.csv").read_text() == 'quantity,value,unit,how\n"trail",0.05,"m","Castor.trail"\n'


def test_the_wedge_rows_tilt_a_vertical_mount_to_the_designed_axis():
    # the wedge angle is the angle between b3 and the designed swivel axis w = Rx(cant) Ry(rake) b3
    context = ReportContext(castor=CASTOR, vehicle=CHAIR)
    rows = {row.quantity: row.value for row in WEDGE.compute(context)}
    cant = context.chair.designed_cant
    assert rows["wedge: cant"] == pytest.approx(cant)
    axis = CASTOR.replace(cant=cant).kinematics(0.0).w
    assert rows["wedge: wedge angle"] == pytest.approx(np.arccos(axis[2]), rel=1e-12)
    # positive cant tilts the top toward the right: the thick side is at -90 deg from forward
    assert rows["wedge: thick side from forward, counter-clockwise from above"] == pytest.approx(-np.pi / 2)
