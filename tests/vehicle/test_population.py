"""A population around one vehicle: sampling seeded and reproducible,
distributions inside their bounds, strict TOML with units. Its robust design: test_robust_design.py.
"""

import numpy as np
import pytest

from castorlab.errors import ParameterError
from castorlab.vehicle.maneuver import Maneuver
from castorlab.vehicle.model import Vehicle
from castorlab.vehicle.population import Distribution, Population, read_population

EXAMPLE = __import__("pathlib").Path(__file__).resolve().parents[2] / "examples" / "population.toml"
PROFILE = (
    Maneuver(weight=6.0, name="straight"),
    Maneuver(turn_radius=3.0, name="left"),
    Maneuver(turn_radius=-3.0, name="right"),
    Maneuver(grade=0.02, name="uphill"),
)


@pytest.fixture(scope="module")
def chair():
    return Vehicle.preset("proof-of-concept-3-wheel")


@pytest.fixture(scope="module")
def population():
    return Population(
        {
            "mass": Distribution("normal", None, 8.0, 40.0, 90.0),
            "com_y": Distribution("normal", 0.0, 0.015),
            "handle_z": Distribution("uniform", low=0.9, high=1.1),
            "rear_rolling_resistance": Distribution("uniform", low=0.004, high=0.02),
            "castor_rolling_resistance": Distribution("uniform", low=0.01, high=0.04),
        },
        samples=300,
        seed=5,
    )


def test_sampling_is_seeded_and_respects_the_bounds(chair, population):
    a = population.sample(chair)
    b = population.sample(chair)
    c = population.sample(chair, seed=6)
    for name, value in a.as_dict().items():
        assert np.array_equal(value, getattr(b, name)), name
    assert not np.array_equal(a.mass, c.mass)
    assert a.mass.min() >= 40.0 and a.mass.max() <= 90.0
    assert a.handle_z.min() >= 0.9 and a.handle_z.max() <= 1.1
    assert np.all(a.com_x == chair.center_of_mass[0])  # not varied: the vehicle's value
    assert abs(a.mass.mean() - chair.mass) < 2.0  # mean defaults to the nominal mass
    assert len(population.sample(chair, n=17)) == 17


def test_the_example_file_reads_with_units(chair):
    population = read_population(EXAMPLE)
    assert population.samples == 100_000 and population.seed == 12
    assert population.distributions["mass"].std == 9.0
    assert population.distributions["com_x"].std == pytest.approx(0.01)
    assert population.distributions["handle_z"].kind == "uniform"
    sample = population.sample(chair, n=1000)
    assert sample.com_z.min() >= 0.25


@pytest.mark.parametrize(
    "text, match",
    [
        ("[population]\nsamples = 10\n[population.weight]\nstd = 1\n", "unknown key 'weight'"),
        ("[population.mass]\nstd = 1\nsigma = 2\n", "unknown key 'sigma'"),
        ("[population.mass]\ndistribution = 'beta'\n", "distribution = 'beta'"),
        ("[population.mass]\nstd = '2m'\n", "mass"),
        ("[population.handle_z]\ndistribution = 'uniform'\nlow = '1m'\n", "needs low and high"),
        ("[population]\nsamples = 0\n", "samples = 0"),
        ("[people]\n", "unknown key 'people'"),
    ],
)
def test_bad_population_files_name_the_problem(tmp_path, text, match):
    path = tmp_path / "p.toml"
    path.write_text(text)
    with pytest.raises(ParameterError, match=match):
        read_population(path)


def test_a_distribution_tail_outside_the_vehicle_limits_is_an_error(chair):
    population = Population({"castor_rolling_resistance": Distribution("normal", 0.01, 0.05)}, samples=2000)
    with pytest.raises(ParameterError, match="castor_rolling_resistance.*bound the distribution"):
        population.sample(chair)


@pytest.mark.parametrize("kind", [np.float32, np.float64, np.int64, np.int32])
def test_numpy_scalars_are_numbers_in_a_distribution(chair, kind):
    """A mean, std or bound read from an array (np.float32, np.int64) is as good as a Python number."""
    plain = Distribution("normal", 70.0, 8.0, 40.0, 100.0)
    numpy = Distribution("normal", kind(70), kind(8), kind(40), kind(100))
    assert numpy == plain and all(type(getattr(numpy, n)) is float for n in ("mean", "std", "low", "high"))
    rng = np.random.default_rng(3)
    assert np.array_equal(numpy.draw(rng, 50, 0.0), plain.draw(np.random.default_rng(3), 50, 0.0))
    assert Distribution("uniform", low=kind(1), high=kind(2)) == Distribution("uniform", low=1.0, high=2.0)
    population = Population({"mass": Distribution("fixed", kind(60))}, samples=kind(5) if kind is np.int64 else 5)
    assert np.all(population.sample(chair).mass == 60.0)


@pytest.mark.parametrize(
    "value", [np.float32("nan"), np.float64("inf"), np.bool_(True), True, np.array([1.0]), "70", np.array(70.0)]
)
def test_a_distribution_refuses_what_is_not_one_finite_number(value):
    with pytest.raises(ParameterError, match=r"mean = .* is not allowed; use a finite number"):
        Distribution("fixed", value)
