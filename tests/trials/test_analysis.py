"""Experiment analysis: the pipeline recovers what made the simulated data."""

import tempfile
from pathlib import Path

import numpy as np
import pytest

from castorlab.constants import GRAVITY
from castorlab.trials.analysis import analyze, analyze_rig, analyze_wheelchair, steady_window
from castorlab.trials.examples import RIG_TRUTH, WHEELCHAIR_TRUTH, make_rig_dataset, make_wheelchair_dataset
from castorlab.trials.io import read_dataset
from castorlab.vehicle.model import Vehicle
from castorlab.vehicle.steady import steady_state

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "data"


@pytest.fixture(scope="module")
def rig(tmp_path_factory):
    made = make_rig_dataset(tmp_path_factory.mktemp("rig"))
    return made, analyze_rig(read_dataset(made["manifest"].parent))


def test_shipped_example_is_what_the_script_writes(tmp_path):
    make_rig_dataset(tmp_path / "rig")
    make_wheelchair_dataset(tmp_path / "wheelchair")
    for kind in ("rig", "wheelchair"):
        shipped = sorted(p.relative_to(EXAMPLES / kind) for p in (EXAMPLES / kind).rglob("*") if p.is_file())
        fresh = sorted(p.relative_to(tmp_path / kind) for p in (tmp_path / kind).rglob("*") if p.is_file())
        assert shipped == fresh
        for name in shipped:
            assert (EXAMPLES / kind / name).read_bytes() == (tmp_path / kind / name).read_bytes(), name


def test_recovers_castor_weight(rig):
    _made, result = rig
    assert result.castor_weight == pytest.approx(RIG_TRUTH["castor_mass"] * GRAVITY, rel=0.05)


def test_recovers_rolling_resistance_per_trial(rig):
    made, result = rig
    truth = made["rolling_resistance"]
    by_cant = result.rolling_resistance_by_cant
    at_largest = [f"c{c:.2f}-n{max(RIG_TRUTH['loads']):.1f}-s+000" for c in by_cant["cant"]]
    expected = np.array([truth[i] for i in at_largest])
    assert by_cant["corrected_mean"] == pytest.approx(expected, abs=1e-3)
    # the plain coefficient (as published) is biased up by F_n / (F_n - W)
    load = max(RIG_TRUTH["loads"])
    weight = RIG_TRUTH["castor_mass"] * GRAVITY
    assert by_cant["mean"] == pytest.approx(expected * (load + weight) / load, abs=1.5e-3)


def test_regression_of_rolling_resistance_on_cant(rig):
    _made, result = rig
    reg = result.regression
    assert set(reg) == {"slope", "intercept", "rvalue", "pvalue", "stderr"}
    # the truth has no dependence on cant: zero lies inside the 99 % interval
    assert abs(reg["slope"]) < 4.6 * reg["stderr"]  # t(0.995, 3 dof) = 5.84; stricter here


def test_start_up_transient_dropped_and_reported(rig):
    _made, result = rig
    dropped = result.trials["dropped"]
    assert np.all(dropped > 0.0) and np.all(dropped <= 2.0)
    assert np.all(result.trials["steady_samples"] >= 300)


def test_model_comparison_shows_castor_weight_deviation(rig):
    _made, result = rig
    rmse = result.rmse_by_condition
    weight = RIG_TRUTH["castor_mass"] * GRAVITY
    for cant in (0.1, 0.2):
        rows = np.nonzero(np.isclose(rmse["cant"], cant) & np.isin(rmse["nominal_normal_force"], RIG_TRUTH["loads"]))[0]
        loads = rmse["nominal_normal_force"][rows]
        errors = rmse["rmse"][rows]
        assert np.all(np.diff(errors[np.argsort(loads)]) < 0)  # fits better at higher loads
        # the bias is cant * W / F_n,measured (lateral force grows with the true load)
        low = rows[np.argmin(loads)]
        assert rmse["rmse"][low] == pytest.approx(cant * weight / loads.min(), rel=0.15)


def test_steady_window_finds_the_end_of_a_transient():
    time = np.arange(0, 10, 0.01)
    rng = np.random.default_rng(1)
    signal = 5 * (1 - np.exp(-time / 0.5)) + rng.normal(0, 0.1, time.size)
    start = steady_window(time, signal)
    assert 1.5 <= time[start] <= 4.0
    assert steady_window(time, rng.normal(3, 0.1, time.size)) <= 100  # no transient: keep nearly all


def test_wheelchair_pull_force_matches_the_vehicle_model():
    result = analyze(read_dataset(EXAMPLES / "wheelchair"))
    chair = Vehicle.preset("proof-of-concept-3-wheel")
    for condition, setup in WHEELCHAIR_TRUTH["conditions"].items():
        model = steady_state(chair.with_castor(0, cant=setup["cant"]), handle=setup["handle"])
        rows = result.trials["condition"] == condition
        assert result.trials["pull_force"][rows].mean() == pytest.approx(float(model.push_force), abs=0.08)
        assert result.trials["castor_normal_force"][rows].mean() == pytest.approx(float(model.normal_force[2]), abs=0.3)
    assert result.conditions == ("control", "test")
    assert set(result.pull_force_test) == {"t", "p", "mean_0", "mean_1"}


@pytest.mark.slow
def test_t_test_is_calibrated_under_the_null():
    """Both conditions pull with about 4.55 N (4.550 and 4.562): over many seeds about 5 % of p-values fall
    below 0.05."""
    p_values = []
    for seed in range(30):
        with tempfile.TemporaryDirectory() as folder:
            make_wheelchair_dataset(folder, {**WHEELCHAIR_TRUTH, "seed": seed, "trials_per_condition": 1})
            p_values.append(analyze_wheelchair(read_dataset(folder)).pull_force_test["p"])
    p_values = np.array(p_values)
    assert np.mean(p_values < 0.05) <= 0.2
    assert 0.3 < np.median(p_values) < 0.7


def test_a_steady_start_near_the_end_is_an_error_not_nan(tmp_path):
    """A steady window of less than two 1-s windows cannot feed the t-test."""
    import shutil
    from pathlib import Path

    from castorlab.errors import DataError
    from castorlab.trials.analysis import analyze
    from castorlab.trials.io import read_dataset

    source = Path(__file__).resolve().parents[2] / "examples" / "data" / "wheelchair"
    shutil.copytree(source, tmp_path / "w")
    manifest = tmp_path / "w" / "manifest.toml"
    manifest.write_text(
        manifest.read_text().replace('sample_rate = "20Hz"', 'sample_rate = "20Hz"\nsteady_start = "29.2s"', 1)
    )
    with pytest.raises(DataError, match="control-1.csv: the steady part .* holds fewer than two 1-s windows"):
        analyze(read_dataset(tmp_path / "w"))


def test_a_sample_no_castor_can_produce_is_an_error(tmp_path):
    """Found by the fuzz suite: a normal-force cell of 1e-300 made F_t / F_n overflow into the means."""
    import re
    import shutil
    from pathlib import Path

    from castorlab.errors import DataError
    from castorlab.trials.analysis import analyze
    from castorlab.trials.io import read_dataset

    source = Path(__file__).resolve().parents[2] / "examples" / "data" / "rig"
    shutil.copytree(source, tmp_path / "rig")
    trial = sorted((tmp_path / "rig" / "trials").glob("*.csv"))[0]
    lines = trial.read_text().splitlines()
    cells = lines[300].split(",")
    cells[3] = "1e-300"  # Fz: the sensor's vertical axis is the vehicle's
    lines[300] = ",".join(cells)
    trial.write_text("\n".join(lines) + "\n")
    with pytest.raises(
        DataError,
        match=rf"{re.escape(trial.name)}: data row 300 \(file line 301\): the lateral force is .* times "
        r"the normal force, beyond the physical limit 10",
    ):
        analyze(read_dataset(tmp_path / "rig"))


def test_castor_weight_explains_little_of_the_published_low_load_deviation():
    """Spec section 7: 0.178 at 19.8 N and cant 0.2. The estimated 0.70 kg castor explains about 5 % of it."""
    from castorlab.castor.design import Castor
    from castorlab.castor.mass import CastorMass
    from castorlab.trials.analysis import castor_weight_deviation

    castor = Castor.preset("reference-treadmill", with_mass=True).replace(cant=0.2)
    d = castor_weight_deviation(castor, 0.0, 19.8, 0.025)
    assert 0.005 < float(d.deviation) < 0.015
    # at most (all of the weight on the swivel axis): cant W / F_s to first order
    assert float(d.on_axis_deviation) == pytest.approx(0.2 * float(d.weight) / 19.8, rel=0.05)
    assert float(d.on_axis_deviation) < 0.178 / 2
    # a weight on the axis that explained all of it would be 1.8 kg
    needed = CastorMass(fork_mass=0.178 * 19.8 / 0.2 / GRAVITY)
    assert float(castor_weight_deviation(castor.replace(mass=needed), 0.0, 19.8, 0.025).deviation) == pytest.approx(
        0.178, rel=0.05
    )
    # a massless castor explains nothing
    assert float(castor_weight_deviation(castor.replace(mass=CastorMass()), 0.0, 19.8, 0.025).deviation) == 0.0


def test_rig_analysis_with_known_castor_mass_removes_the_deviation(tmp_path):
    """The example rig's castor weight (1.2 kg, modeled on the swivel axis) given as mass properties."""
    import re

    made = make_rig_dataset(tmp_path / "rig")
    manifest = made["manifest"]
    text = manifest.read_text()
    text = re.sub(r"(\[castor\]\n)", r"\1fork_mass = 1.2\n", text, count=1)
    assert "fork_mass = 1.2" in text
    manifest.write_text(text)
    result = analyze_rig(read_dataset(manifest.parent))
    assert result.known_castor_weight == pytest.approx(1.2 * GRAVITY)
    rmse = result.rmse_by_condition
    low = np.isclose(rmse["cant"], 0.2) & np.isclose(rmse["nominal_normal_force"], min(RIG_TRUTH["loads"]))
    assert float(rmse["rmse_with_mass"][low][0]) < 0.5 * float(rmse["rmse"][low][0])
