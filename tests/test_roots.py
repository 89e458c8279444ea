"""castorlab's own root finder and bounded minimizer against closed forms and SciPy."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from castorlab.errors import ParameterError
from castorlab.roots import find_root, minimize_bounded

finite = st.floats(-10.0, 10.0, allow_nan=False)


@settings(max_examples=60, deadline=None)
@given(st.lists(finite, min_size=1, max_size=20), st.floats(0.1, 5.0))
def test_find_root_finds_cube_roots_elementwise(targets, width):
    """x^3 = t in brackets around each t's cube root: every element to 1e-12."""
    t = np.array(targets)
    exact = np.cbrt(t)
    x = find_root(lambda x, t: x**3 - t, exact - width, exact + 0.5 * width, args=(t,))
    np.testing.assert_allclose(x, exact, rtol=0, atol=1e-12 * max(1.0, float(np.max(np.abs(exact)))))


def test_find_root_refuses_a_bracket_without_a_sign_change():
    with pytest.raises(ParameterError, match="no sign change"):
        find_root(lambda x: x * x + 1.0, -1.0, 1.0)


@settings(max_examples=60, deadline=None)
@given(st.floats(-5.0, 5.0), st.floats(0.01, 10.0), st.floats(-3.0, 3.0), st.floats(0.1, 4.0))
def test_minimize_bounded_finds_a_parabola_vertex_or_the_nearer_bound(center, curvature, low, width):
    high = low + width

    def f(x):
        return curvature * (x - center) ** 2 + 1.0

    x, value = minimize_bounded(f, low, high)
    expected = min(max(center, low), high)
    eps = np.finfo(float).eps
    # the stated tolerance (xtol plus sqrt(eps) relative), widened where f is flat in floats
    tol = 3 * (math.sqrt(eps) * max(1.0, abs(expected)) + 1e-12)
    flat = math.sqrt(4 * eps * f(expected) / curvature)
    assert abs(x - expected) <= tol + flat
    assert value == f(x)
    slope = abs(2 * curvature * (expected - center))  # nonzero when the minimum is at a bound
    assert value <= f(expected) * (1 + 4 * eps) + slope * tol + curvature * tol * tol
    assert low <= x <= high


@settings(max_examples=40, deadline=None)
@given(st.floats(0.2, 3.0), st.floats(-1.0, 1.0))
def test_minimize_bounded_agrees_with_scipy_fminbound(a, b):
    """A non-polynomial objective: SciPy's bounded Brent search (an independent implementation)."""
    optimize = pytest.importorskip("scipy.optimize")

    def f(x):
        return math.cosh(a * (x - b)) + 0.3 * math.sin(3.0 * x)

    x, value = minimize_bounded(f, -2.0, 2.0, xtol=1e-10)
    reference = optimize.minimize_scalar(f, bounds=(-2.0, 2.0), method="bounded", options=dict(xatol=1e-10))
    assert value <= reference.fun + 1e-12
    assert x == pytest.approx(reference.x, abs=1e-6)


def test_minimize_bounded_refuses_an_empty_interval():
    with pytest.raises(ParameterError, match=r"interval \[1.0, 1.0\] is empty"):
        minimize_bounded(lambda x: x, 1.0, 1.0)


def test_find_root_gives_nan_where_there_is_nothing_to_bracket_and_refuses_infinite_brackets():
    """A NaN bracket or an f that is not finite at an end: that element's root is NaN, never a number."""
    x = find_root(lambda x: x * x - 2.0, np.array([0.0, np.nan, 0.0]), np.array([2.0, 2.0, 2.0]))
    assert x[0] == pytest.approx(math.sqrt(2.0), abs=1e-14) and np.isnan(x[1:2]).all()
    assert np.isnan(find_root(lambda x: np.full_like(x, np.nan), 0.0, 2.0))
    with pytest.raises(ParameterError, match="brackets must be finite"):
        find_root(lambda x: x - 1.0, 0.0, np.inf)
    with pytest.raises(ParameterError, match=r"xtol = nan: use a finite tolerance > 0"):
        find_root(lambda x: x - 1.0, 0.0, 2.0, xtol=math.nan)


@pytest.mark.parametrize(
    ("lower", "upper", "f", "keywords", "message"),
    [
        (0.0, math.inf, lambda x: (x - 1) ** 2, {}, r"interval \[0.0, inf\] must be finite"),
        (0.0, 2.0, lambda x: math.nan, {}, r"f\(.*\) = nan is not finite"),
        (0.0, 2.0, lambda x: (x - 1) ** 2, {"max_iterations": 0}, "max_iterations = 0"),
        (0.0, 2.0, lambda x: (x - 1) ** 2, {"xtol": math.inf}, r"xtol = inf"),
    ],
)
def test_minimize_bounded_refuses_what_it_cannot_rank(lower, upper, f, keywords, message):
    with pytest.raises(ParameterError, match=message):
        minimize_bounded(f, lower, upper, **keywords)
