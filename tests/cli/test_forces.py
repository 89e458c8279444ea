"""``castorlab forces`` through the installed command: outputs, units, errors."""

import json

import numpy as np
import pytest

from castorlab import Castor

from .helpers import csv_rows, csv_units, si_rows


def test_a_swivel_sweep_in_json_matches_the_api(run):
    result = run(
        "forces",
        "--preset",
        "reference-treadmill",
        "--cant",
        "0.1",
        "--swivel=-180:180:45deg",
        "--format",
        "json",
        check=0,
    )
    data = json.loads(result.stdout)
    states = data["states"]
    assert len(states) == 9
    # the swivel was typed in degrees: it (and the camber, an angle) come back in degrees
    assert data["units"]["lateral_force"] == "N" and data["units"]["swivel"] == "deg"
    assert data["units"]["camber"] == "deg" and data["units"]["cant"] == "rad"  # --cant 0.1 was typed in rad
    assert [s["swivel"] for s in states] == list(range(-180, 181, 45))
    swivel = np.radians([s["swivel"] for s in states])
    api = Castor.preset("reference-treadmill").loads(swivel, 60.0, 0.025)
    assert np.allclose([s["lateral_force"] for s in states], api.lateral_force, rtol=1e-11)
    assert np.allclose([s["moment_on_vehicle_z"] for s in states], api.moment_on_vehicle[:, 2], rtol=1e-11)
    assert np.allclose(np.radians([s["camber"] for s in states]), api.camber, rtol=1e-11, atol=1e-12)


def test_units_si_shows_everything_in_si(run):
    result = run(
        "forces", "--swivel=-180:180:45deg", "--wheel-radius", "95mm", "--units", "si", "--format", "json", check=0
    )
    data = json.loads(result.stdout)
    assert data["units"]["swivel"] == "rad" and data["units"]["wheel_radius"] == "m"
    assert np.allclose([s["swivel"] for s in data["states"]], np.radians(np.arange(-180, 181, 45)))


def test_noise_below_the_model_precision_is_zero(run):
    """At 90 deg the lateral force is zero; the closed form leaves 3.5e-16 N of rounding, shown as 0."""
    result = run(
        "forces", "--swivel", "90deg,-90deg", "--format", "csv", "--columns", "swivel,lateral_force,camber", check=0
    )
    rows = csv_rows(result.stdout)
    assert [r["lateral_force"] for r in rows] == ["0.0", "0.0"] and [r["camber"] for r in rows] == ["0.0", "0.0"]
    api = Castor.preset("reference-treadmill").loads(np.radians([90.0, -90.0]), 60.0, 0.025)
    assert 0 < np.max(np.abs(api.lateral_force)) < 1e-12  # the API keeps what it computed
    table = run("forces", "--swivel", "90deg", "--columns", "swivel,lateral_force", check=0).stdout
    assert table.splitlines()[-1].split() == ["90", "0"]


def test_csv_sweep_over_design_and_state_with_units(run):
    result = run(
        "forces",
        "--cant",
        "0:0.2:0.1",
        "--wheel-radius",
        "95mm",
        "--swivel",
        "0,90deg",
        "--normal-force",
        "0.06kN",
        "--format",
        "csv",
        check=0,
    )
    units = csv_units(result.stdout)
    # each column in the unit typed for it, outputs of a kind in the unit typed for that kind
    assert (units["wheel_radius"], units["swivel"], units["normal_force"], units["cant"]) == ("mm", "deg", "kN", "rad")
    assert units["lateral_force"] == "kN" and units["camber"] == "deg" and units["normalized_lateral_force"] == ""
    assert {r["wheel_radius"] for r in csv_rows(result.stdout)} == {"95.0"}
    rows = si_rows(result.stdout)
    assert len(rows) == 6
    for row in rows:
        assert float(row["wheel_radius"]) == pytest.approx(0.095)
        assert float(row["normal_force"]) == pytest.approx(60.0)
        expected = (
            Castor.preset("reference-treadmill")
            .replace(cant=float(row["cant"]))
            .loads(float(row["swivel"]), 60.0, 0.025)
        )
        assert float(row["lateral_force"]) == pytest.approx(float(expected.lateral_force), rel=1e-10, abs=1e-12)
        # F_t/F_n is dimensionless and close to the cosine approximation cant cos(swivel) (spec section 4)
        cosine = float(row["cant"]) * np.cos(float(row["swivel"]))
        assert float(row["normalized_lateral_force"]) == pytest.approx(cosine, abs=0.01)


def test_table_shows_varying_inputs_and_units(run):
    result = run("forces", "--swivel=-90:90:90deg", check=0)
    lines = result.stdout.splitlines()
    assert lines[0] == "# castor: reference-treadmill"
    body = "\n".join(line for line in lines if not line.startswith("#"))
    blocks = [block.splitlines() for block in body.split("\n\n")]
    assert "swivel [deg]" in blocks[0][0] and "lateral_force [N]" in blocks[0][0]
    # too wide for 100 columns: blocks of columns, each with the swept input first and the three rows
    assert len(blocks) > 1 and all(len(b) == 1 + 3 and b[0].split()[:2] == ["swivel", "[deg]"] for b in blocks)
    assert [b[1].split()[0] for b in blocks] == ["-90"] * len(blocks)
    assert max(len(line) for line in lines) <= 100
    shown = " ".join(b[0] for b in blocks)
    assert all(name in shown for name in ("wheel_bearing_radial_load [N]", "camber [deg]"))


def test_columns_option_and_output_file(run, tmp_path):
    run("forces", "--columns", "swivel,lateral_force", "--format", "csv", "-o", "out.csv", check=0)
    assert (tmp_path / "out.csv").read_text().splitlines()[0] == "swivel [rad],lateral_force [N]"
    result = run("forces", "--columns", "swivel,latral_force", check=2)
    assert "unknown column 'latral_force'" in result.stderr


def test_design_file_and_override(run, tmp_path):
    (tmp_path / "mine.toml").write_text('[castor]\ncant = "5deg"\ntrail = "40mm"\n')
    result = run("forces", "--design", "mine.toml", "--stem-length", "0.2", "--format", "json", check=0)
    data = json.loads(result.stdout)
    meta, units = data["meta"], data["meta_units"]
    assert meta["trail"] == pytest.approx(0.04) and meta["stem_length"] == 0.2
    assert meta["cant"] == pytest.approx(np.radians(5)) and units["cant"] == "rad" and units["trail"] == "m"
    table = run("forces", "--design", "mine.toml", "--stem-length", "0.2", check=0).stdout
    assert "trail=0.04 m" in table and "stem_length=0.2 m" in table and "cant=0.0872665 rad" in table


@pytest.mark.parametrize(
    "args, message",
    [
        (["--cant", "5kg"], "--cant: unknown or wrong unit 'kg'"),
        (
            ["--trail", "-1"],
            "--trail=-1 is not allowed; must be a finite length >= 0 m",
        ),  # as typed, not "trail = -1.0"
        (["--cant", "2"], "--cant 2 is not allowed; must be a finite angle"),
        (["--preset", "nope"], "unknown castor preset 'nope'"),
        (["--design", "missing.toml"], "missing.toml: file not found"),
        (["--swivel", "0:1"], "a range is start:stop:step"),
        (["--cant", "0", "--trail", "0"], "equilibrium undefined"),
        (["--format", "xml"], "invalid choice: 'xml'"),
        (["--cnat", "0.1"], "unrecognized arguments: --cnat"),
    ],
)
def test_errors_are_one_line_and_exit_2(run, args, message):
    result = run("forces", *args, check=2)
    assert message in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1
    assert "Traceback" not in result.stderr
    assert result.stdout == ""


def test_unknown_key_in_design_file(run, tmp_path):
    (tmp_path / "bad.toml").write_text("[castor]\ncant = 0.1\nradius = 0.1\n")
    result = run("forces", "--design", "bad.toml", check=2)
    assert "bad.toml: [castor]: unknown key 'radius'" in result.stderr


def test_undefined_as_nan_on_request(run):
    result = run("forces", "--cant", "0", "--trail", "0,0.05", "--format", "csv", "--on-undefined", "nan", check=0)
    rows = csv_rows(result.stdout)
    assert [r["undefined"] for r in rows] == ["true", "false"]
    assert rows[0]["lateral_force"] == "nan" and rows[1]["lateral_force"] != "nan"


@pytest.mark.slow
def test_large_sweep_streams_in_chunks_with_progress(run, tmp_path):
    result = run(
        "forces",
        "--swivel=-180:180:0.001deg",
        "--cant",
        "0:0.2:0.1",
        "--format",
        "csv",
        "--columns",
        "cant,swivel,lateral_force",
        "-o",
        "big.csv",
        check=0,
    )
    lines = (tmp_path / "big.csv").read_text().splitlines()
    assert len(lines) == 1 + 3 * 360001
    assert "castorlab forces:" in result.stderr and "100%" in result.stderr


def test_a_range_prints_clean_values(cli):
    """0:0.2:0.05 is 0, 0.05, 0.1, 0.15, 0.2 in the CSV, not 0.15000000000000002 (start + 3 * step)."""
    status, out, err = cli("forces", "--cant", "0:0.2:0.05", "--swivel", "0", "--format", "csv")
    assert status == 0, err
    cants = [line.split(",")[0] for line in out.splitlines()[1:]]
    assert cants == ["0.0", "0.05", "0.1", "0.15", "0.2"]
    status, out, err = cli("forces", "--normal-force", "10:70:20", "--format", "csv")
    assert status == 0, err
    header = out.splitlines()[0].split(",")
    column = header.index("normal_force [N]")
    assert [line.split(",")[column] for line in out.splitlines()[1:]] == ["10.0", "30.0", "50.0", "70.0"]
