"""The polynomial kernel (one design, one rolling resistance: the loads as trigonometric polynomials).

- It gives the general kernel's loads, and the ten-unknown solve's, to 1e-12 of the load scale over
  designs with and without bank, with and without rolling resistance, near the conditioning limit.
- Its derivation is checked on its own: every load polynomial has degree <= 4, the camber's
  cos^2 row is 1 - s_z^2, and the orientation test agrees with the sign of e over the circle.
- Which kernel answers depends on the request only: the same call gives the same bits whether or
  not the design's polynomials were cached before.
"""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import castorlab.castor.loads_polynomial as poly
from castorlab import Castor
from castorlab.castor.design import DESIGN_NAMES
from castorlab.castor.loads_kernel import load_coefficients

from reference import point_loads
from strategies import designs, normal_forces, rolling

FIELDS = ("lateral_force", "longitudinal_force", "normal_force", "rolling_resistance_moment", "contact_force",
          "force_on_vehicle", "moment_on_vehicle", "swivel_bending_moment", "wheel_bearing_axial_load",
          "wheel_bearing_radial_load", "camber")
SWIVEL = np.linspace(-math.pi, math.pi, 181)


def values_of(design):
    return tuple(float(design[name]) for name in DESIGN_NAMES)


def as_grid(design):
    """The same design as a one-element grid: the request then takes the general kernel."""
    return Castor(**{name: np.array([value]) for name, value in design.items()})


@given(design=designs, fn=normal_forces, fr=rolling)
@settings(max_examples=60, deadline=None)
def test_the_polynomial_kernel_gives_the_general_kernels_loads(design, fn, fr):
    assume(fn > 1e-100)
    assume(poly.polynomial_coefficients(values_of(design), fr) is not None)
    fast = Castor(**design).loads(SWIVEL, fn, fr, on_undefined="nan")
    general = as_grid(design).loads(SWIVEL[:, None], fn, fr, on_undefined="nan")
    assert np.array_equal(fast.undefined, general.undefined[:, 0])
    size = max(1.0, design["wheel_radius"] + design["stem_length"] + design["trail"] + abs(design["lateral_trail"]))
    ratio = np.nan_to_num(np.abs(general.lateral_force[:, 0] / fn))
    for name in FIELDS:
        a, b = getattr(fast, name), getattr(general, name)[:, 0]
        unit = 1.0 if name == "camber" else fn * size * (1.0 + ratio)
        if a.ndim == 2:
            unit = unit[..., None] if np.ndim(unit) else unit
        assert np.array_equal(np.isnan(a), np.isnan(b)), name
        # the reference checks' tolerance: near a vanishing moment arm both kernels lose digits to the
        # conditioning (1e-13 of the scale at an arm of 4e-5 m), each in its own way
        assert np.all(np.abs(np.nan_to_num(a - b)) <= 1e-12 * unit), name


@given(design=designs, fr=rolling, swivel=st.floats(-3.15, 3.15))
@settings(max_examples=60, deadline=None)
def test_the_polynomial_kernel_gives_the_ten_unknown_solve(design, fr, swivel):
    assume(poly.polynomial_coefficients(values_of(design), fr) is not None)
    got = Castor(**design).loads(np.array([swivel, swivel + 1.0]), 60.0, fr, on_undefined="nan")
    assume(not got.undefined[0])
    ref = point_loads(**design, swivel=swivel, normal_force=60.0, rolling_resistance=fr)
    size = max(1.0, design["wheel_radius"] + design["stem_length"] + design["trail"] + abs(design["lateral_trail"]))
    for name in FIELDS:
        tol = 1e-12 if name == "camber" else 1e-12 * 61.0 * size
        assert np.all(np.abs(getattr(got, name)[0] - ref[name]) <= tol), name


@given(design=designs, fr=rolling)
@settings(max_examples=40, deadline=None)
def test_every_load_polynomial_has_degree_four_and_cos2_is_one_minus_sz2(design, fr):
    coef = poly.polynomial_coefficients(values_of(design), fr)
    assume(coef is not None)
    theta = np.linspace(-3.0, 3.0, 7)
    c, s = np.cos(theta), np.sin(theta)
    monomials = np.array([np.ones_like(c), c, c ** 2, c ** 3, c ** 4, s, s * c, s * c ** 2, s * c ** 3])
    values = coef.table @ monomials
    s_z = coef.linear[2, 0] + coef.linear[2, 1] * c + coef.linear[2, 2] * s
    assert np.allclose(values[16], 1.0 - s_z ** 2, atol=1e-15)     # the cos^2 row
    assert np.allclose(values[19], s_z, atol=1e-15)                 # the s_z row
    assert coef.table.shape == (20, len(poly.MONOMIALS))


def test_the_derivation_refuses_a_product_beyond_degree_four():
    quartic = poly._Poly([0.0, 0.0, 0.0, 0.0, 1.0])
    with pytest.raises(ArithmeticError, match="degree 4"):
        quartic * poly._Poly.linear(0.0, 1.0, 0.0)


@given(e0=st.floats(-1.0, 1.0), e1=st.floats(-1.0, 1.0), e2=st.floats(-1.0, 1.0))
def test_the_orientation_is_constant_exactly_when_e_keeps_its_sign(e0, e1, e2):
    sign = poly._orientation((e0, e1, e2))
    theta = np.linspace(-math.pi, math.pi, 2001)
    e = e0 + e1 * np.cos(theta) + e2 * np.sin(theta)
    if sign > 0:
        assert np.all(e > 0)
    elif sign < 0:
        assert np.all(e < 0)
    else:   # it changes sign, or comes within rounding of zero, somewhere on the circle
        assert np.min(np.abs(e)) <= 2e-9 * max(abs(e0), math.hypot(e1, e2), 1e-300) or np.ptp(np.sign(e)) > 0


def test_a_bank_that_turns_the_rolling_direction_takes_the_general_kernel():
    design = dict(cant=1.2, rake=1.2, bank=1.4, wheel_radius=0.1, stem_length=0.1, trail=0.05, lateral_trail=0.0)
    e = load_coefficients(*values_of(design)).rows[15][:3]
    assert poly._orientation(tuple(float(v) for v in e)) == 0.0
    assert poly.polynomial_coefficients(values_of(design), 0.02) is None
    got = Castor(**design).loads(SWIVEL, 60.0, 0.02, on_undefined="nan")       # still solved
    ref = [point_loads(**design, swivel=float(d), normal_force=60.0, rolling_resistance=0.02)["lateral_force"]
           for d in SWIVEL[::30]]
    ok = ~got.undefined[::30]
    assert ok.any()
    assert np.allclose(got.lateral_force[::30][ok], np.array(ref)[ok], atol=1e-9)


def test_the_same_call_gives_the_same_bits_with_or_without_the_cache():
    castor = Castor.preset("reference-treadmill").replace(cant=0.13, bank=0.02)
    poly.polynomial_coefficients.cache_clear()
    first = castor.loads(SWIVEL, 60.0, 0.025)
    second = castor.loads(SWIVEL, 60.0, 0.025)        # the polynomials are cached now
    poly.polynomial_coefficients.cache_clear()
    third = castor.loads(SWIVEL, 60.0, 0.025)
    for name in FIELDS:
        assert np.array_equal(getattr(first, name), getattr(second, name)), name
        assert np.array_equal(getattr(first, name), getattr(third, name)), name


def test_zero_normal_force_and_array_rolling_resistance_take_the_general_kernel():
    castor = Castor.preset("reference-treadmill")
    zero = castor.loads(SWIVEL, 0.0, 0.025)
    assert np.all(zero.lateral_force == 0.0) and np.all(zero.normal_force == 0.0)
    for tiny_or_huge in (1e-310, 1e200):    # the bending moment in newtons would underflow or overflow
        got = castor.loads(SWIVEL, tiny_or_huge, 0.025)
        unit = castor.loads(SWIVEL, 1.0, 0.025)
        assert np.allclose(got.swivel_bending_moment / tiny_or_huge, unit.swivel_bending_moment, rtol=1e-12)
        assert np.allclose(got.wheel_bearing_radial_load / tiny_or_huge, unit.wheel_bearing_radial_load, rtol=1e-12)
    mixed = castor.loads(SWIVEL[:, None], 60.0, np.array([0.0, 0.025]))
    alone = castor.loads(SWIVEL, 60.0, 0.025)
    assert np.allclose(mixed.moment_on_vehicle[:, 1], alone.moment_on_vehicle, rtol=1e-13, atol=1e-13 * 60.0)


# ---------------------------------------------------------------------- found by an attack on the kernels
@pytest.mark.parametrize("delta", [1e-2, 1e-4, 1e-6])
def test_a_nearly_flat_wheel_keeps_its_digits(delta):
    """cos(camber) = delta at swivel 0: the loads lose no more than eps / cos(camber) (1 - s_z^2 lost eps / cos^2)."""
    design = dict(cant=1.0, rake=0.0, bank=math.pi / 2 - 1.0 - delta, wheel_radius=0.095, stem_length=0.175,
                  trail=0.05, lateral_trail=0.02)
    castor = Castor(**design)
    ref = point_loads(**design, swivel=0.0, normal_force=60.0, rolling_resistance=0.02)["lateral_force"]
    for got in (float(castor.loads(0.0, 60.0, 0.02).lateral_force),                 # one state
                float(castor.loads(np.zeros(3), 60.0, 0.02).lateral_force[0])):      # a block
        assert abs(got - ref) <= 1e-14 / delta * abs(ref)


def test_a_block_with_no_undefined_state_raises_nothing():
    castor = Castor(cant=1.0, bank=math.pi / 2 - 1.0 - 1e-6)     # the flat-wheel tests run on every block
    swivel = np.array([2.0, 2.5])
    assert not castor.loads(swivel, 60.0, on_undefined="nan").undefined.any()
    assert castor.loads(swivel, 60.0).lateral_force.shape == (2,)


def test_a_small_moment_arm_leaves_the_block_to_the_general_kernel():
    """Where the arm is 4e-8 of the reach the polynomials' numerators cancel; the general kernel divides early."""
    design = dict(cant=-1.13578, bank=0.286626, rake=0.0, wheel_radius=1.0, stem_length=1e-4, trail=1e-6,
                  lateral_trail=0.0455275)
    got = Castor(**design).loads(np.array([math.pi, 0.0]), 60.0).moment_on_vehicle[0]
    ref = point_loads(**design, swivel=math.pi, normal_force=60.0, rolling_resistance=0.0)["moment_on_vehicle"]
    assert np.all(np.abs(got - ref) <= 1e-12 * 60.0 * 1.05)


def test_a_huge_castor_keeps_a_finite_bending_moment():
    castor = Castor(cant=0.1, wheel_radius=1e100, stem_length=0.0, trail=1e99)
    one = castor.loads(np.array([0.0, 0.5]), 1e60).swivel_bending_moment
    per_state = castor.loads(np.array([0.0, 0.5]), np.array([1e60, 1e60])).swivel_bending_moment   # general kernel
    assert np.all(np.isfinite(one)) and np.allclose(one, per_state, rtol=1e-12)


@pytest.mark.parametrize("first, second", [(0.0, -0.0), (-0.0, 0.0)])
def test_the_sign_of_a_zero_does_not_depend_on_what_came_first(first, second):
    castor = Castor.preset("reference-treadmill").replace(cant=0.0731)
    poly.polynomial_coefficients.cache_clear()
    a = castor.loads(SWIVEL, 60.0, first)
    b = castor.loads(SWIVEL, 60.0, second)
    poly.polynomial_coefficients.cache_clear()
    c = castor.loads(SWIVEL, 60.0, second)
    for name in FIELDS:
        assert np.array_equal(np.signbit(getattr(b, name)), np.signbit(getattr(c, name))), name
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
