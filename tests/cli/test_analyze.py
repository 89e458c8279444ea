"""``castorlab analyze`` through the installed command."""

import json
import shutil
from pathlib import Path

from castorlab.trials.analysis import analyze
from castorlab.trials.io import read_dataset

from .helpers import csv_rows, csv_units  # noqa: F401

EXAMPLES = Path(__file__).resolve().parents[2] / "examples" / "data"


def test_analyze_rig_json_matches_api(run, tmp_path):
    result = run("analyze", str(EXAMPLES / "rig"), "--format", "json", "--out", "out", check=0)
    data = json.loads(result.stdout)
    api = analyze(read_dataset(EXAMPLES / "rig"))
    assert len(data["states"]) == len(api.trials["id"])
    assert [s["rolling_resistance"] for s in data["states"]] == list(api.trials["rolling_resistance"])
    assert data["meta"]["castor_weight [N]"] == api.castor_weight  # a number, not its text
    assert (tmp_path / "out" / "trials.csv").exists() and (tmp_path / "out" / "results.csv").exists()


def test_analyze_wheelchair_table(run):
    result = run("analyze", str(EXAMPLES / "wheelchair"), check=0)
    assert "pull_force_t" in result.stdout and "control" in result.stdout


def test_analyze_broken_dataset_exits_2_with_file_column_row(run, tmp_path):
    target = tmp_path / "rig"
    shutil.copytree(EXAMPLES / "rig", target)
    trial = sorted((target / "trials").glob("*.csv"))[3]
    lines = trial.read_text().splitlines()
    fields = lines[10].split(",")
    fields[2] = "nan"
    lines[10] = ",".join(fields)
    trial.write_text("\n".join(lines) + "\n")
    result = run("analyze", str(target), check=2)
    assert f"{trial.name}: column 'Fy': NaN in data rows 10 to 10 (file lines 11 to 11)" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


def test_analyze_notes_go_to_stderr(run, tmp_path):
    target = tmp_path / "w"
    shutil.copytree(EXAMPLES / "wheelchair", target)
    shutil.copy(sorted((target / "trials").glob("*.csv"))[0], target / "trials" / "extra.csv")
    result = run("analyze", str(target), "--format", "csv", check=0)
    assert "note: files not in the manifest (not analyzed): trials/extra.csv" in result.stderr
    assert len(csv_rows(result.stdout)) == 6
