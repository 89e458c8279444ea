"""Reading datasets: hand-made broken files give one clear error naming file, column and row."""

import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

from castorlab.errors import DataError, MissingDependencyError
from castorlab.trials.io import RIG_SCHEMA, read_dataset, read_table, write_table

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "data"
GOOD = "time [s],Fx [N],Fy [N],Fz [N],Mx [N m],My [N m],Mz [N m]\n" + "".join(
    f"{i * 0.02:.2f},1,2,60,0.1,0.2,0.3\n" for i in range(20)
)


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


@pytest.mark.parametrize(
    "edit, match",
    [
        (
            lambda t: "\n".join(",".join(f for k, f in enumerate(line.split(",")) if k != 2) for line in t.split("\n")),
            r"t.csv: missing column 'Fy'",
        ),
        (lambda t: t.replace("Fz [N]", "Fz [m]"), r"t.csv: column 'Fz': unit \[m\] is not a force unit"),
        (lambda t: t.replace("Mz [N m]", "Mz"), r"t.csv: column 'Mz' has no unit; write e.g. 'Mz \[N m\]'"),
        (
            lambda t: t.replace("0.10,1,2,60", "0.10,1,,60").replace("0.12,1,2,60", "0.12,1,nan,60"),
            r"t.csv: column 'Fy': NaN in data rows 6 to 7 \(file lines 7 to 8\)",
        ),
        (lambda t: t.replace("0.20,1,2", "0.10,1,2"), r"t.csv: column 'time': time does not increase at data row 11"),
        (
            lambda t: t.replace("0.06,1,2", "0.06,1,two"),
            r"t.csv: column 'Fy \[N\]', data row 4 \(file line 5\): "
            r"cannot read 'two'",
        ),
        (lambda t: t.replace("0.08,1,2,60,0.1,0.2,0.3", "0.08,1,2,60"), r"data row 5 \(file line 6\) has 4 fields"),
        (lambda t: t.split("\n")[0] + "\n", "t.csv: no data rows"),
    ],
)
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
    with pytest.raises(DataError, match="kind = 'rig'; use 'castor-rig', 'wheelchair' or 'kick-test'"):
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
    with pytest.raises(
        MissingDependencyError, match=r"t.parquet: reading Parquet needs pyarrow.*castorlab\[parquet\]"
    ) as info:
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


# ---------------------------------------------------------------- hostile datasets
def _edit_manifest(folder: Path, old: str, new: str, count: int = 1) -> None:
    manifest = folder / "manifest.toml"
    text = manifest.read_text()
    assert old in text, old
    manifest.write_text(text.replace(old, new, count))


FIRST_FILE = 'file = "trials/c0.00-n19.8-s+000.csv"'


@pytest.mark.parametrize("file", ["/etc/passwd", "../../../../etc/passwd", "trials/../../outside.csv"])
def test_manifest_paths_must_stay_inside_the_dataset(rig, file):
    (rig.parent / "outside.csv").write_text("root:x:0:0:root:/root:/bin/bash\n")
    _edit_manifest(rig, FIRST_FILE, f'file = "{file}"')
    with pytest.raises(
        DataError,
        match=r"\[\[trial\]\] #1: file .* (is an absolute path|leads outside the dataset "
        r"folder)",
    ) as info:
        read_dataset(rig)
    assert "root:" not in str(info.value)  # names the entry, never the content


def test_a_symbolic_link_out_of_the_dataset_is_refused(rig):
    outside = rig.parent / "elsewhere.csv"
    shutil.copy(first_trial(rig), outside)
    first_trial(rig).unlink()
    first_trial_path = rig / "trials" / "c0.00-n19.8-s+000.csv"
    first_trial_path.symlink_to(outside)
    with pytest.raises(DataError, match=r"#1: file 'trials/c0.00-n19.8-s\+000.csv' leads outside the dataset folder"):
        read_dataset(rig)


def test_a_symbolic_link_inside_the_dataset_is_fine(rig):
    target = rig / "trials" / "real.csv"
    first_trial(rig).rename(target)
    (rig / "trials" / "c0.00-n19.8-s+000.csv").symlink_to(target)
    assert len(read_dataset(rig).trials) == 28


@pytest.mark.parametrize(
    "old, new, message",
    [
        ('id = "c0.00-n39.3-s+000"', 'id = "c0.00-n19.8-s+000"', r"#2: duplicate trial id"),
        ('id = "c0.00-n19.8-s+000"', "id = 5", None),
        ('file = "trials/c0.00-n39.3-s+000.csv"', FIRST_FILE, r"#2: trial file '.*' is also trial #1's"),
        ('id = "c0.00-n19.8-s+000"', 'id = ["a"]', r"#1 id must be a string or an integer, got an array"),
        ('name = "example-castor-rig"', "name = 5", r"\[dataset\] name must be a string"),
        (
            '[dataset]\nname = "example-castor-rig"\nkind = "castor-rig"\ndescription = "simulated treadmill-rig trials '
            'of the reference castor"\n',
            "dataset = 5\n",
            r"manifest.toml: dataset must be a table, got an integer 5",
        ),
        (
            "rotation = [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]",
            'rotation = "identity"',
            r"\[sensor\]: rotation must be a proper 3 x 3 rotation matrix of numbers",
        ),
        (
            "rotation = [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]",
            "rotation = [[true, 0, 0], [0, 1, 0], [0, 0, 1]]",
            r"rotation must be a proper",
        ),
        ('offset = [0.0, 0.0, "20mm"]', 'offset = [0.0, 0.0, "20mm"]\ngain = 2', r"\[sensor\]: unknown key 'gain'"),
        ('offset = [0.0, 0.0, "20mm"]', "offset = [0, 0, nan]", r"\[sensor\] offset = nan is not allowed"),
        ('preset = "reference-treadmill"', 'preset = ["x"]', r"\[castor\] preset must be a string"),
        ('normal_force = "19.8N"', 'normal_force = "-19.8N"', r"#1 normal_force = -19.8 is not allowed; .* > 0 N"),
        ('normal_force = "19.8N"', "normal_force = inf", r"#1 normal_force = inf is not allowed"),
        ('sample_rate = "50Hz"', 'sample_rate = "-50Hz"', r"#1 sample_rate = -50.0 is not allowed"),
        ("cant = 0.0", "cant = 2.0", r"#1 cant = 2.0 is not allowed"),
        (
            'sample_rate = "50Hz"',
            'sample_rate = "50Hz"\nsteady_start = "-5s"',
            r"#1 steady_start = -5.0 is not allowed",
        ),
        (
            'sample_rate = "50Hz"',
            'sample_rate = "50Hz"\nsteady_start = "7.99s"',
            r"#1: steady_start = 7.99 s is past the "
            r"end of the record \(7.98 s long\)",
        ),
        ('swivel = "0deg"', "swivel = true", r"#1 swivel: expected a number, got the boolean"),
    ],
)
def test_bad_manifest_values_are_one_error_naming_the_entry(rig, old, new, message):
    _edit_manifest(rig, old, new)
    if message is None:  # ids 5 and "5" are the same trial
        _edit_manifest(rig, 'id = "c0.00-n39.3-s+000"', 'id = "5"')
        message = r"#2: duplicate trial id '5' \(trial #1 has id 5\)"
    with pytest.raises(DataError, match=message):
        read_dataset(rig)


@pytest.mark.parametrize(
    "edit, match",
    [
        (lambda t: t.replace("Fz [N]", "Fy [N]"), r"header column 4 'Fy \[N\]' repeats column 3 'Fy'"),
        (
            lambda t: t.replace("0.10,1,2,60", "0.10,1,2,1e308"),
            r"column 'Fz', data row 6 \(file line 7\): 1e\+308 \[N\] "
            r"is beyond the plausible range of a force",
        ),
        (lambda t: t.replace("0.10,1,2,60", "0.10,1,2,inf"), r"column 'Fz', data row 6 .* beyond the plausible range"),
        (lambda t: "\n".join(t.split("\n")[:2]) + "\n", r"t.csv: 1 data row; a trial needs at least 2"),
        (
            lambda t: t.replace("Fx [N]", "Fx [N]", 1).replace(",1,2,", ",1,\x00,", 1),
            r"t.csv: a NUL character on line 2",
        ),
    ],
)
def test_hostile_tables(tmp_path, edit, match):
    path = tmp_path / "t.csv"
    path.write_text(edit(GOOD))
    with pytest.raises(DataError, match=match):
        read_table(path, RIG_SCHEMA)


@pytest.mark.parametrize(
    "encode, match",
    [
        (lambda t: t.replace("[N]", "[\u00b0]").encode("latin-1"), r"t.csv: not UTF-8 text \(byte 0xb0 on line 1\)"),
        (lambda t: t.encode("utf-16"), "t.csv: the file is UTF-16 or UTF-32 text"),
        (lambda t: bytes(range(256)) * 4, "t.csv: not UTF-8 text"),
    ],
)
def test_tables_that_are_not_utf8_text(tmp_path, encode, match):
    path = tmp_path / "t.csv"
    path.write_bytes(encode(GOOD))
    with pytest.raises(DataError, match=match):
        read_table(path, RIG_SCHEMA)


def test_a_utf8_byte_order_mark_in_a_table_is_accepted(tmp_path):
    path = tmp_path / "t.csv"
    path.write_bytes(b"\xef\xbb\xbf" + GOOD.encode())
    data, _ = read_table(path, RIG_SCHEMA)
    assert data["time"][1] == pytest.approx(0.02)


def test_negative_rope_force_is_refused(tmp_path):
    from castorlab.trials.io import WHEELCHAIR_SCHEMA

    names = list(WHEELCHAIR_SCHEMA)
    units = {"time": "s", "rope_force": "N", "castor_normal_force": "N"}
    lines = [",".join(f"{n} [{units.get(n, 'm')}]" for n in names)]
    for i in range(20):
        row = [f"{i * 0.05:.2f}", "4.5" if i != 7 else "-4.5", "49"] + ["1.0"] * (len(names) - 3)
        lines.append(",".join(row))
    (tmp_path / "w.csv").write_text("\n".join(lines) + "\n")
    with pytest.raises(DataError, match=r"column 'rope_force', data row 8 \(file line 9\): -4.5 is negative"):
        read_table(tmp_path / "w.csv", WHEELCHAIR_SCHEMA)


def test_parquet_problems_are_data_errors(tmp_path):
    pa = pytest.importorskip("pyarrow")
    import pyarrow.parquet as pq

    (tmp_path / "corrupt.parquet").write_bytes(b"PAR1 this is not parquet PAR1")
    with pytest.raises(DataError, match="corrupt.parquet: not a readable Parquet file"):
        read_table(tmp_path / "corrupt.parquet", RIG_SCHEMA)
    names = [f"{k} [{'s' if k == 'time' else 'N m' if k.startswith('M') else 'N'}]" for k in RIG_SCHEMA]
    pq.write_table(pa.table({n: pa.array([], pa.float64()) for n in names}), tmp_path / "empty.parquet")
    with pytest.raises(DataError, match="empty.parquet: no data rows"):
        read_table(tmp_path / "empty.parquet", RIG_SCHEMA)
    columns = {n: [0.0, 0.02, 0.04] if n.startswith("time") else [1.0, 2.0, 3.0] for n in names}
    columns[names[2]] = ["a", "b", "c"]
    pq.write_table(pa.table(columns), tmp_path / "text.parquet")
    with pytest.raises(DataError, match=r"text.parquet: column 'Fy \[N\]' holds string, not numbers"):
        read_table(tmp_path / "text.parquet", RIG_SCHEMA)


def test_a_kind_that_is_not_a_string_is_an_error(rig):
    """Found by the fuzz suite: kind = [..] raised TypeError (unhashable list)."""
    _edit_manifest(rig, 'kind = "castor-rig"', 'kind = ["castor-rig"]')
    with pytest.raises(
        DataError, match=r"\[dataset\] kind = \['castor-rig'\]; use 'castor-rig', 'wheelchair' or 'kick-test'"
    ):
        read_dataset(rig)
