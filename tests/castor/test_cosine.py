"""The cosine approximation: published figures, small-angle limits."""

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from castorlab import Castor, cosine_difference, cosine_lateral_force
from castorlab.errors import ParameterError

#: spec section 4: largest |F_t/F_n (full) - cant cos(swivel)|, reference castor, f_r = 0.025
PUBLISHED_MAX_DIFFERENCE = {0.1: "0.0045", 0.2: "0.0089"}


@pytest.mark.parametrize("cant, printed", sorted(PUBLISHED_MAX_DIFFERENCE.items()))
def test_published_max_difference_to_printed_digits(cant, printed):
    castor = Castor.preset("reference-treadmill").replace(cant=cant)
    result = cosine_difference(castor, rolling_resistance=0.025)
    digits = len(printed.split(".")[1])
    assert f"{float(result.max_difference):.{digits}f}" == printed


def test_cosine_formula_and_rake_term():
    assert cosine_lateral_force(0.1, 0.0, 60.0) == pytest.approx(6.0)
    assert cosine_lateral_force(0.0, np.pi / 2, 60.0, rake=0.1) == pytest.approx(6.0)
    assert cosine_lateral_force(np.array([0.1, 0.2]), np.pi, 10.0) == pytest.approx([-1.0, -2.0])


@pytest.mark.parametrize("angle", ["cant", "rake"])
def test_small_angle_limit_is_third_order(angle):
    """The approximation error (f_r = 0) shrinks like the cube of the tilt.

    F_t is odd in the tilt (mirror symmetry), so the first neglected term is cubic.
    """
    swivel = np.linspace(-np.pi, np.pi, 721)
    errors = []
    for tilt in (1e-2, 1e-3):
        castor = Castor.preset("reference-treadmill").replace(**({"cant": 0.0} | {angle: tilt}))
        full = castor.loads(swivel, 1.0).lateral_force
        approx = cosine_lateral_force(castor.cant, swivel, 1.0, rake=castor.rake)
        errors.append(np.abs(full - approx).max())
    assert errors[0] < 0.05 * 1e-2  # small against the force itself
    assert errors[0] / errors[1] == pytest.approx(1000, rel=0.05)  # O(tilt^3)


@given(cant=st.floats(0.01, 0.3))
def test_difference_grows_with_rolling_resistance_and_cant(cant):
    castor = Castor.preset("reference-treadmill").replace(cant=np.array([cant, cant * 1.2]))
    without = cosine_difference(castor, 0.0)
    with_fr = cosine_difference(castor, 0.025)
    assert np.all(with_fr.max_difference > without.max_difference)
    assert with_fr.max_difference[1] > with_fr.max_difference[0]


@pytest.mark.parametrize("cant, rake", [(0.1, 0.0), (0.2, 0.0), (0.0, 0.15), (0.1, -0.1)])
def test_difference_against_a_direct_sweep(cant, rake):
    # the largest and RMS difference and where the largest is, from loads and the formula on a grid
    castor = Castor.preset("reference-treadmill").replace(cant=cant, rake=rake)
    swivel = np.linspace(-np.pi, np.pi, 3600, endpoint=False)
    difference = castor.loads(swivel, 1.0, 0.025).lateral_force - (cant * np.cos(swivel) + rake * np.sin(swivel))
    result = cosine_difference(castor, 0.025)
    worst = np.argmax(np.abs(difference))
    assert float(result.max_difference) == pytest.approx(abs(difference[worst]), rel=1e-12)
    assert float(result.rms_difference) == pytest.approx(np.sqrt(np.mean(difference**2)), rel=1e-12)
    assert float(result.swivel_of_max) == pytest.approx(swivel[worst], abs=1e-12)


def test_difference_broadcasts_and_validates():
    castor = Castor(cant=np.array([0.0, 0.1, 0.2]))
    result = cosine_difference(castor, np.array([[0.0], [0.025]]))
    assert result.max_difference.shape == (2, 3)
    assert result.max_difference[0, 0] == pytest.approx(0.0, abs=1e-15)
    with pytest.raises(ParameterError, match="samples"):
        cosine_difference(castor, samples=3)
    with pytest.raises(ParameterError, match="cant = 2.0"):
        cosine_lateral_force(2.0, 0.0, 1.0)


@pytest.mark.parametrize(
    "kwargs, name",
    [
        (dict(cant=1.6, swivel=0.0, normal_force=10.0), "cant"),
        (dict(cant=0.1, swivel=0.0, normal_force=10.0, rake=-1.6), "rake"),
        (dict(cant=0.1, swivel=float("nan"), normal_force=10.0), "swivel"),
        (dict(cant=0.1, swivel=0.0, normal_force=-1.0), "normal_force"),
    ],
)
def test_cosine_lateral_force_refuses_what_the_model_does_not_define(kwargs, name):
    with pytest.raises(ParameterError, match=name):
        cosine_lateral_force(**kwargs)


def test_cosine_rake_term_is_the_cant_term_turned_a_quarter_swivel():
    # spec section 5: a small rake acts like a cant rotated by 90 degrees of swivel
    swivel = np.linspace(-np.pi, np.pi, 37)
    assert np.allclose(
        cosine_lateral_force(0.0, swivel + np.pi / 2, 50.0, rake=0.1),
        cosine_lateral_force(0.1, swivel, 50.0),
        atol=1e-12,
    )
