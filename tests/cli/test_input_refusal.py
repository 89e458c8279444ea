"""Bad input at the command line: nothing wrong gets through (in-process through ``castorlab.cli.main``)."""

import json

import numpy as np
import pytest

from .helpers import csv_rows, csv_units  # noqa: F401


def rows(text):
    return csv_rows(text)


def one_line_error(status, err, message):
    assert status == 2
    assert message in err
    assert len(err.strip().splitlines()) == 1, err
    assert "Traceback" not in err


# ---------------------------------------------------------------- exponents in lists and ranges
@pytest.mark.parametrize(
    "option, text, expected",
    [
        ("--swivel", "0:1:1e-1", np.arange(11) / 10),
        ("--swivel", "0.1,2e-1", [0.1, 0.2]),
        ("--normal-force", "10:100:1e1", np.arange(1, 11) * 10.0),
        ("--cant", "0,1e-1", [0.0, 0.1]),
    ],
)
def test_forces_reads_exponents_as_part_of_the_number(cli, option, text, expected):
    name = option[2:].replace("-", "_")
    _, out, _ = cli("forces", f"{option}={text}", "--format", "csv", "--columns", name, check=0)
    assert np.allclose([float(r[name]) for r in rows(out)], expected, rtol=1e-12)


def test_stability_reads_exponents(cli):
    _, out, _ = cli("stability", "--speeds=0.5,2e-1", "--cants=0.05,1e-1", "--format", "csv", check=0)
    table = rows(out)
    assert sorted({float(r["speed"]) for r in table}) == [0.2, 0.5]
    assert sorted({float(r["cant"]) for r in table}) == [0.05, 0.1]


def test_design_bounds_read_exponents(cli):
    _, plain, _ = cli("design", "--format", "json", check=0)
    _, exponent, _ = cli("design", "--bounds=-5e-1:5e-1", "--format", "json", check=0)
    assert json.loads(exponent)["meta"]["cant"] == json.loads(plain)["meta"]["cant"]
    _, degrees, _ = cli("design", "--bounds=-20:20deg", "--format", "json", check=0)
    # bounds typed in degrees: the cant comes back in degrees, the same angle
    assert json.loads(degrees)["meta_units"]["cant"] == "deg"
    assert np.radians(json.loads(degrees)["meta"]["cant"]) == pytest.approx(
        json.loads(plain)["meta"]["cant"], rel=1e-12
    )


def test_huge_range_is_refused_with_its_size(cli):
    status, _, err = cli("forces", "--swivel=0:1e12:1")
    one_line_error(status, err, "--swivel: the range 0:1e12:1 has about 1e+12 elements; at most 10,000,000")
    status, _, err = cli("forces", "--swivel=0:1e308:1e-308")
    one_line_error(status, err, "more than 1e308 elements")


# ---------------------------------------------------------------- vehicle files with a design sweep
@pytest.mark.parametrize("command", [["simulate", "--duration", "1s"], ["design"], ["stability"], ["report"]])
def test_a_vehicle_file_with_a_cant_list_is_refused(cli, tmp_path, command):
    from castorlab.vehicle.model import Vehicle

    text = Vehicle.preset("proof-of-concept-3-wheel").to_toml().replace("cant = 0.1\n", "cant = [0.0, 0.1]\n")
    (tmp_path / "v.toml").write_text(text)
    status, out, err = cli(
        *command,
        "--vehicle",
        "v.toml",
        "--out" if command == ["report"] else "--format",
        "r" if command == ["report"] else "csv",
    )
    one_line_error(
        status, err, "--vehicle v.toml: castor 0 (front) has 2 values of cant; a chair takes one value per field"
    )
    assert out == ""


def test_report_refuses_two_datasets_of_one_kind(cli, tmp_path):
    import shutil
    from pathlib import Path

    examples = Path(__file__).resolve().parents[2] / "examples" / "data"
    shutil.copytree(examples / "rig", tmp_path / "data" / "rig-a")
    shutil.copytree(examples / "rig", tmp_path / "data" / "rig-b")
    status, _out, err = cli("report", "--data", "data", "--out", "r")
    one_line_error(status, err, "--data data: 2 castor-rig datasets (rig-a, rig-b); the report shows one of each kind")
    assert not (tmp_path / "r").exists()


# ---------------------------------------------------------------- flags are never ignored
@pytest.mark.parametrize("columns", [",,,", "", " , "])
def test_columns_without_names_is_an_error(cli, columns):
    status, out, err = cli("forces", "--columns", columns)
    one_line_error(status, err, "--columns")
    assert "no column names" in err and out == ""


def test_a_column_named_twice_is_an_error(cli):
    status, _, err = cli("forces", "--columns", "swivel,swivel")
    one_line_error(status, err, "--columns: column 'swivel' is named twice")


@pytest.mark.parametrize("flag", ["--rake", "--any-castor"])
def test_design_profile_flags_without_a_profile_are_errors(cli, flag):
    status, out, err = cli("design", flag)
    one_line_error(status, err, f"{flag} designs for a use profile: give --profile")
    assert out == ""


def test_simulate_compare_uses_the_cant_given(cli):
    _, out, _ = cli(
        "simulate", "--compare", "--cant", "0.2", "--start", "moving", "--duration", "2s", "--format", "csv", check=0
    )
    table = rows(out)
    assert [r["run"] for r in table] == ["vertical axis", "cant 0.2 rad"]
    assert [float(r["cant"]) for r in table] == [0.0, 0.2]


def test_a_sweep_too_large_is_refused_with_its_size(cli):
    status, _, err = cli("forces", "--swivel=0:360:1e-4deg", "--cant=0:0.5:0.001")
    one_line_error(status, err, "the sweep has 1.8e+09 states (501 cant x 3,600,001 swivel), about")
    assert "at most 100,000,000 states" in err


def test_a_sweep_of_gigabytes_warns_first(cli, monkeypatch):
    import castorlab.constants

    monkeypatch.setattr(castorlab.constants, "WARN_OUTPUT_BYTES", 10_000)
    status, out, err = cli("forces", "--swivel=0:90:1deg", "--format", "csv")
    assert status == 0 and "warning: this sweep writes about" in err and len(rows(out)) == 91


# ---------------------------------------------------------------- simulation size limits at the command line
@pytest.mark.parametrize(
    "args, message",
    [  # the option as typed, the value in SI, the limit
        (["--duration=1e9s"], "--duration 1e9s (1e+09 s) is beyond the limit of 3600 s"),
        (["--duration=1e6s"], "--duration 1e6s (1e+06 s) is beyond the limit of 3600 s"),
        (["--heading-gain=1e12"], "--heading-gain 1e12 (1e+12 N m/rad) is beyond the limit of 10000 N m/rad"),
        (["--heading-damping=1e7"], "--heading-damping 1e7 (1e+07 N m s/rad) is beyond the limit"),
        (["--speed=1e300"], "--speed 1e300 (1e+300 m/s) is beyond the limit of 100 m/s"),
        (["--duration=0s"], "--duration 0s is not allowed; must be a finite time > 0 s"),
    ],
)
def test_simulate_refuses_runs_beyond_the_limits(cli, args, message):
    status, out, err = cli("simulate", *args)
    one_line_error(status, err, message)
    assert out == ""


def test_draw_refuses_a_normal_force_beyond_the_plausible(cli):
    """Found by the fuzz suite: the picture's arrow norm overflowed at 1e308 N."""
    status, _, err = cli("draw", "--normal-force=1e308")
    one_line_error(status, err, "--normal-force 1e308 (1e+308 N) is beyond the limit of 1e+06 N")
