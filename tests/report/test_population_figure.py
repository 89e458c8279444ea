"""The population figure computes from the public API and draws."""

from types import SimpleNamespace

import numpy as np
import pytest

from castorlab.vehicle.maneuver import Maneuver
from castorlab.vehicle.model import Vehicle
from castorlab.vehicle.population import Distribution, Population
from castorlab.vehicle.robust_design import robust_design

pytest.importorskip("matplotlib")

from castorlab.report.population_figure import BINS, POPULATION_FIGURE, draw_population, population_data

PROFILE = (Maneuver(weight=4.0), Maneuver(turn_radius=3.0), Maneuver(turn_radius=-3.0))


@pytest.fixture(scope="module")
def design():
    population = Population(
        {"mass": Distribution("normal", None, 8.0, 40.0, 90.0), "handle_z": Distribution("uniform", low=0.9, high=1.1)},
        samples=200,
        seed=2,
    )
    return robust_design(Vehicle.preset("proof-of-concept-3-wheel"), population, PROFILE)


def test_the_histograms_are_densities_of_the_profile_free_moments(design):
    data = population_data(design)
    x = data.table["free_moment"]
    assert x.shape == (BINS,) and np.all(np.diff(x) > 0)
    width = x[1] - x[0]
    for key, r in zip(("robust", "nominal", "vertical"), design.profile_free_moment):
        density = data.table[f"density_{key}"]
        assert density.sum() * width == pytest.approx(1.0)  # a density over the samples
        mean = np.sum(x * density) * width
        assert mean == pytest.approx(np.nanmean(np.minimum(r, x[-1] + width / 2)), abs=width)
    designs = data.extra_tables["designs"]
    assert list(designs["cant"]) == list(design.cants)
    assert designs["share_above"][0] == design.share_above
    assert {row.unit for row in data.rows} >= {"rad", "no unit"}


def test_it_draws(design, tmp_path):
    figure = draw_population(population_data(design))
    assert len(figure.axes) == 1 and len(figure.axes[0].get_lines()) == 4  # three designs and the threshold
    figure.savefig(tmp_path / "p.png")
    assert (tmp_path / "p.png").stat().st_size > 1000


def test_the_spec_applies_only_with_a_population():
    chair = Vehicle.preset("proof-of-concept-3-wheel")
    assert not POPULATION_FIGURE.applies(SimpleNamespace(vehicle=chair, handle="side-bar"))
    context = SimpleNamespace(
        vehicle=chair, handle="side-bar", population=Population({"mass": Distribution("normal", None, 5.0)}, samples=30)
    )
    assert POPULATION_FIGURE.applies(context)
    data = POPULATION_FIGURE.compute(context)
    assert set(data.table) == {"free_moment", "density_robust", "density_nominal", "density_vertical"}
    assert POPULATION_FIGURE.number == "fig9"
    POPULATION_FIGURE.draw(data)
