"""Reading datasets: hand-made broken files give one clear error naming file, column and row."""

import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

from castorlab.trials.io import RIG_SCHEMA, read_dataset, read_table, write_table
from castorlab.errors import DataError, MissingDependencyError

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "data"
GOOD = "time [s],Fx [N],Fy [N],Fz [N],Mx [N m],My [N m],Mz [N m]\n" + "".join(
    f"{i * 0.02:.2f},1,2,60,0.1,0.2,0.3\n" for i in range(20))


@pytest.fixture
def rig(tmp_path):
    target = tmp_path / "rig"
    shutil.copytree(EXAMPLES / "rig", target)
    return target


def first_trial(folder: Path) -> Path:
    return sorted((folder / "trials").glob("*.csv"))[0]


def test_reads_the_example_datasets():
    rig = read_dataset(EXAMPLES / "rig")
    assert rig.kind == "castor-rig" and len(rig.trials) == 28 and rig.notes == ()
    trial = rig.trials[0]
    assert set(trial.data) == set(RIG_SCHEMA) and trial.meta["sample_rate"] == 50.0
    # the manifest's [sensor] table reaches every trial, in SI units (offset = [0, 0, "20mm"])
    assert all(np.allclose(t.meta["offset"], [0, 0, 0.02]) for t in rig.trials)
    assert all(np.array_equal(t.meta["rotation"], [[0, -1, 0], [1, 0, 0], [0, 0, 1]]) for t in rig.trials)
    chair = read_dataset(EXAMPLES / "wheelchair")
    assert chair.kind == "wheelchair" and {t.meta["condition"] for t in chair.trials} == {"control", "test"}


def test_units_in_the_header_are_converted(tmp_path):
    path = tmp_path / "t.csv"
    path.write_text(GOOD.replace("Fz [N]", "Fz [kN]").replace("time [s]", "time [ms]"))
    data, extra = read_table(path, RIG_SCHEMA)
    assert data["Fz"][0] == pytest.approx(60e3) and data["time"][1] == pytest.approx(2e-5)
    assert extra == []


@pytest.mark.parametrize("edit, match", [
    (lambda t: "\n".join(",".join(f for k, f in enumerate(line.split(",")) if k != 2) for line in t.split("\n")),
     r"t.csv: missing column 'Fy'"),
    (lambda t: t.replace("Fz [N]", "Fz [m]"), r"t.csv: column 'Fz': unit \[m\] is not a force unit"),
    (lambda t: t.replace("Mz [N m]", "Mz"), r"t.csv: column 'Mz' has no unit; write e.g. 'Mz \[N m\]'"),
    (lambda t: t.replace("0.10,1,2,60", "0.10,1,,60").replace("0.12,1,2,60", "0.12,1,nan,60"),
     r"t.csv: column 'Fy': NaN in data rows 6 to 7 \(file lines 7 to 8\)"),
    (lambda t: t.replace("0.20,1,2", "0.10,1,2"), r"t.csv: column 'time': time does not increase at data row 11"),
    (lambda t: t.replace("0.06,1,2", "0.06,1,two"), r"t.csv: column 'Fy \[N\]', data row 4 \(file line 5\): "
                                                     r"cannot read 'two'"),
    (lambda t: t.replace("0.08,1,2,60,0.1,0.2,0.3", "0.08,1,2,60"), r"data row 5 \(file line 6\) has 4 fields"),
    (lambda t: t.split("\n")[0] + "\n", "t.csv: no data rows"),
])
def test_broken_tables(tmp_path, edit, match):
    path = tmp_path / "t.csv"
    path.write_text(edit(GOOD))
    with pytest.raises(DataError, match=match):
        read_table(path, RIG_SCHEMA)


def test_trial_missing_on_disk(rig):
    first_trial(rig).unlink()
    with pytest.raises(DataError, match=r"manifest.toml: \[\[trial\]\] #1: trial file 'trials/.*' is not on disk"):
        read_dataset(rig)


def test_unknown_manifest_key_and_missing_key(rig):
    manifest = rig / "manifest.toml"
    text = manifest.read_text()
    manifest.write_text(text.replace('belt_speed = "3km/h"', 'belt_sped = "3km/h"', 1))
    with pytest.raises(DataError, match=r"\[\[trial\]\] #1: unknown key 'belt_sped'"):
        read_dataset(rig)
    manifest.write_text(text.replace("swivel = ", "# swivel = ", 1))
    with pytest.raises(DataError, match=r"\[\[trial\]\] #1: missing key 'swivel'"):
        read_dataset(rig)
    manifest.write_text(text.replace('kind = "castor-rig"', 'kind = "rig"'))
    with pytest.raises(DataError, match="kind = 'rig'; use 'castor-rig' or 'wheelchair'"):
        read_dataset(rig)


def test_sample_rate_must_match_the_time_column(rig):
    manifest = rig / "manifest.toml"
    manifest.write_text(manifest.read_text().replace('sample_rate = "50Hz"', 'sample_rate = "100Hz"', 1))
    with pytest.raises(DataError, match=r"steps by 0.02 s, but the manifest says sample_rate = 100 Hz"):
        read_dataset(rig)


def test_bad_sensor_rotation(rig):
    manifest = rig / "manifest.toml"
    manifest.write_text(manifest.read_text().replace("rotation = [[0.0, -1.0, 0.0]", "rotation = [[0.0, -2.0, 0.0]"))
    with pytest.raises(DataError, match=r"\[sensor\]: rotation must be a proper 3 x 3 rotation"):
        read_dataset(rig)


def test_nothing_dropped_silently(rig):
    shutil.copy(first_trial(rig), rig / "trials" / "stray.csv")
    path = first_trial(rig)
    lines = path.read_text().splitlines()
    lines = [lines[0] + ",temperature [K]"] + [line + ",300" for line in lines[1:]]
    path.write_text("\n".join(lines) + "\n")
    dataset = read_dataset(rig)
    assert any("extra columns kept out of the analysis: temperature" in note for note in dataset.notes)
    assert any("files not in the manifest (not analyzed): trials/stray.csv" in note for note in dataset.notes)


def test_no_manifest(tmp_path):
    with pytest.raises(DataError, match="no manifest.toml"):
        read_dataset(tmp_path)


def test_parquet_without_pyarrow_is_a_clear_error(tmp_path, monkeypatch):
    path = tmp_path / "t.parquet"
    path.write_bytes(b"PAR1")
    monkeypatch.setitem(sys.modules, "pyarrow", None)
    monkeypatch.setitem(sys.modules, "pyarrow.parquet", None)
    with pytest.raises(MissingDependencyError, match=r"t.parquet: reading Parquet needs pyarrow.*castorlab\[parquet\]") as info:
        read_table(path, RIG_SCHEMA)
    assert isinstance(info.value, ImportError)


def test_parquet_round_trip(tmp_path):
    pa = pytest.importorskip("pyarrow")
    import pyarrow.parquet as pq

    csv_path = tmp_path / "t.csv"
    csv_path.write_text(GOOD)
    data, _ = read_table(csv_path, RIG_SCHEMA)
    units = {"time": "s", "Fx": "N", "Fy": "N", "Fz": "N", "Mx": "N m", "My": "N m", "Mz": "N m"}
    table = pa.table({f"{k} [{units[k]}]": v for k, v in data.items()})
    pq.write_table(table, tmp_path / "t.parquet")
    back, _ = read_table(tmp_path / "t.parquet", RIG_SCHEMA)
    for key in data:
        assert np.array_equal(back[key], data[key])


def test_write_table_reads_back(tmp_path):
    columns = {"time": np.arange(5) * 0.1, "Fx": np.linspace(0, 1, 5)}
    write_table(tmp_path / "w.csv", columns, {"time": "s", "Fx": "N"})
    back, _ = read_table(tmp_path / "w.csv", {"time": "time", "Fx": "force"})
    assert np.allclose(back["Fx"], columns["Fx"])
