"""The report's optional parts: the start-up figures (--startup) and the robust design (--population)."""

from pathlib import Path

import pytest

import castorlab
from castorlab.report import figures
from castorlab.report.data import report_context
from castorlab.vehicle.population import read_population

EXAMPLE = Path(__file__).parents[2] / "examples" / "population.toml"
OPTIONAL = (figures.STARTUP_COMPARISON, figures.NEUTRAL_MAP, figures.POPULATION_FIGURE)


def test_optional_figures_are_listed_once_with_proper_numbers():
    names = [f.name for f in figures.FIGURES]
    for spec in OPTIONAL:
        assert names.count(spec.name) == 1
        assert spec.heading.startswith(f"Figure {spec.number[3:]}: ") and spec.number[3:]


def test_optional_figures_apply_only_when_asked():
    vehicle = castorlab.Vehicle.preset("proof-of-concept-3-wheel")
    plain = report_context(None, vehicle)
    assert not any(spec.applies(plain) for spec in OPTIONAL)
    asked = report_context(None, vehicle, startup=True, population=read_population(EXAMPLE))
    assert all(spec.applies(asked) for spec in OPTIONAL)


@pytest.mark.slow
def test_report_with_startup_and_population(cli, tmp_path):
    out = tmp_path / "report"
    status, _out, err = cli("report", "--startup", "--population", str(EXAMPLE), "--out", str(out))
    assert status == 0, err
    for spec in OPTIONAL:
        assert (out / f"{spec.name}.svg").stat().st_size > 10_000
        assert spec.heading in (out / "report.html").read_text()
    summary = (out / "summary.csv").read_text()
    assert "robust cant" in summary and "start-up" in summary.lower()


def test_population_figure_takes_the_threshold_and_statistic(tmp_path):
    """The report's population section counts the share above the threshold it is given (it was fixed at
    1 N m, where nearly every chair is above it), and minimizes the statistic it is given."""
    from dataclasses import replace

    from castorlab.errors import ParameterError
    from castorlab.vehicle.robust_design import robust_design

    vehicle = castorlab.Vehicle.preset("proof-of-concept-3-wheel")
    population = replace(read_population(EXAMPLE), samples=300)
    options = {"threshold": 2.0, "statistic": "quantile", "quantile": 0.8}
    context = report_context(None, vehicle, population=population, population_options=options)
    data = figures.POPULATION_FIGURE.compute(context)
    quantities = [row.quantity for row in data.rows]
    assert any("above 2 N m" in q for q in quantities) and not any("above 1 N m" in q for q in quantities)
    direct = robust_design(vehicle, population, handle=context.handle, **options)
    assert data.extra_tables["designs"]["threshold"][0] == 2.0
    assert list(data.extra_tables["designs"]["share_above"]) == [
        direct.share_above,
        direct.nominal_share_above,
        direct.vertical_share_above,
    ]
    with pytest.raises(ParameterError, match="unknown key"):
        report_context(None, vehicle, population=population, population_options={"treshold": 2.0})
    with pytest.raises(ParameterError, match="go with a population"):
        report_context(None, vehicle, population_options={"threshold": 2.0})


def test_report_cli_passes_threshold_and_refuses_it_without_population(cli, monkeypatch, tmp_path):
    from castorlab.report import document

    status, _out, err = cli("report", "--threshold", "2Nm", "--out", str(tmp_path / "r"))
    assert status == 2 and "--threshold goes with --population" in err
    status, _out, err = cli("report", "--population", str(EXAMPLE), "--quantile", "0.8", "--out", str(tmp_path / "r"))
    assert status == 2 and "--quantile 0.8 goes with --statistic quantile" in err
    seen = {}

    class Stop(Exception):
        pass

    def report_data(*args, **kwargs):
        seen.update(kwargs)
        raise Stop

    monkeypatch.setattr(document, "report_data", report_data)
    with pytest.raises(Stop):
        cli(
            "report",
            "--population",
            str(EXAMPLE),
            "--threshold",
            "2Nm",
            "--statistic",
            "quantile",
            "--quantile",
            "0.8",
            "--out",
            str(tmp_path / "r"),
        )
    assert seen["population_options"] == {"statistic": "quantile", "quantile": 0.8, "threshold": 2.0}


def test_docs_report_lists_every_figure_file():
    """docs/report.md's file table names every figure the report can write (it once lacked 6b, 6c and 9)."""
    text = (Path(__file__).parents[2] / "docs" / "report.md").read_text()
    rows = {line.split("|")[1].strip().split()[0].strip("`") for line in text.splitlines() if line.startswith("| `fig")}
    assert {spec.name for spec in figures.FIGURES} <= rows
