"""``castorlab design --population FILE``."""

import json
from pathlib import Path

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "population.toml"


def test_design_for_a_population_prints_the_three_designs(run, tmp_path):
    result = run("design", "--population", str(EXAMPLE), "--samples", "300", "--format", "json", check=0)
    data = json.loads(result.stdout)
    assert [s["design"] for s in data["states"]] == ["robust", "nominal", "vertical axis"]
    robust, nominal, vertical = data["states"]
    assert robust["mean_square"] <= nominal["mean_square"] <= vertical["mean_square"]
    assert vertical["cant"] == 0.0 and data["meta"]["samples"] == 300


def test_a_quantile_and_the_figure(run, tmp_path):
    result = run(
        "design",
        "--population",
        str(EXAMPLE),
        "--samples",
        "200",
        "--statistic",
        "quantile",
        "--quantile",
        "0.8",
        "--threshold",
        "2Nm",
        "--chart",
        "pop.png",
        "--format",
        "csv",
        check=0,
    )
    assert "quantile_0.8" in result.stdout.splitlines()[0] or "quantile_0.8" in result.stdout
    assert (tmp_path / "pop.png").stat().st_size > 1000
    header = (tmp_path / "pop.csv").read_text().splitlines()[0]
    assert header == (
        "free_moment [N m],density_robust [1/(N m)],density_nominal [1/(N m)],density_vertical [1/(N m)]"
    )  # headers carry units


def test_a_bad_population_file_is_one_line(run, tmp_path):
    (tmp_path / "bad.toml").write_text("[population.weight]\nstd = 1\n")
    result = run("design", "--population", "bad.toml", check=2)
    assert "unknown key 'weight'" in result.stderr and "Traceback" not in result.stderr
    result = run("design", "--population", str(EXAMPLE), "--samples", "ten", check=2)
    assert "--samples" in result.stderr


def test_population_output_names_the_profile_and_the_left_out_share(cli, tmp_path):
    """The table says which use profile it optimizes over, and the left-out samples are counted among
    the samples asked for (they were once worded "6 of 3006 samples" for --samples 3000)."""
    status, out, err = cli("design", "--population", str(EXAMPLE), "--samples", "3000")
    assert status == 0, err
    lines = out.splitlines()
    assert "# profile: default" in lines
    status, text, err = cli("design", "--population", str(EXAMPLE), "--samples", "3000", "--format", "json")
    meta = json.loads(text)["meta"]
    left = meta["left_out"]
    assert meta["samples"] == 3000 and meta["profile"] == "default" and 0 < left < 3000
    words = " ".join(out.split())
    assert f"{left} of the 3000 sampled chairs" in words and f"other {3000 - left}." in words
    assert f"of {3000 + left}" not in words
    (tmp_path / "straight.toml").write_text('[[maneuver]]\nname = "straight"\nspeed = "3km/h"\n')
    status, out, err = cli("design", "--population", str(EXAMPLE), "--samples", "300", "--profile", "straight.toml")
    assert status == 0, err
    assert "# profile: straight.toml" in out.splitlines()
    status, out, err = cli("design", "--help")
    help_ = " ".join(out.split())
    assert "over the use profile --profile (default: the built-in everyday profile" in help_


def test_population_json_meta_is_numbers_with_units(cli):
    status, out, err = cli(
        "design",
        "--population",
        str(EXAMPLE),
        "--samples",
        "300",
        "--threshold",
        "2Nm",
        "--seed",
        "3",
        "--format",
        "json",
    )
    assert status == 0, err
    data = json.loads(out)
    meta, units = data["meta"], data["meta_units"]
    assert meta["samples"] == 300 and meta["seed"] == 3 and isinstance(meta["left_out"], int)
    assert meta["threshold"] == 2.0 and units["threshold"] == "N m"
    assert isinstance(meta["surrogate_error"], float) and units["surrogate_error"] == "N m"


def test_population_help_metavars_are_descriptive(cli):
    _status, out, _err = cli("design", "--help")
    for vague in ("QUANTILE", "THRESHOLD", "SAMPLES", "SEED"):
        assert vague not in out
    assert "[--threshold MOMENT]" in " ".join(out.split())
