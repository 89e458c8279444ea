"""Population files and distributions refuse what they cannot use."""

import pytest

from castorlab.errors import ParameterError, ParameterTypeError
from castorlab.vehicle.population import Distribution, read_population


def test_a_uniform_range_beyond_the_float_range_is_refused_not_an_overflow():
    with pytest.raises(ParameterError, match="range high - low must be a finite number"):
        Distribution("uniform", low=-1.7e308, high=1.7e308)


@pytest.mark.parametrize(
    "kind, given, named",
    [
        ("fixed", dict(mean=80.0, std=3.0), "std given to a fixed distribution"),
        ("fixed", dict(mean=80.0, low=70.0, high=90.0), "low, high given to a fixed distribution"),
        ("uniform", dict(mean=80.0, low=70.0, high=90.0), "mean given to a uniform distribution"),
    ],
)
def test_parameters_a_kind_does_not_use_are_refused_not_dropped(kind, given, named):
    with pytest.raises(ParameterError, match=named):
        Distribution(kind, **given)


def test_what_each_kind_uses_is_still_accepted():
    assert Distribution("fixed", mean=80.0).mean == 80.0
    assert Distribution("uniform", low=70.0, high=90.0).high == 90.0
    assert Distribution("normal", mean=80.0, std=3.0, low=60.0, high=100.0).std == 3.0


def test_a_population_file_name_must_be_a_path():
    with pytest.raises(ParameterTypeError, match="path: expected a file name or path, got int"):
        read_population(3)


def test_the_files_error_names_the_file_and_the_table(tmp_path):
    path = tmp_path / "p.toml"
    path.write_text(
        '[population]\nsamples = 300\n[population.mass]\ndistribution = "fixed"\nmean = "80kg"\nstd = "3kg"\n'
    )
    with pytest.raises(ParameterError, match=r"p\.toml: \[population\.mass\]: std given to a fixed distribution"):
        read_population(path)
