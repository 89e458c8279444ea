"""castorlab's chair shimmy against an independent reference: Kane's equations of the chair with massive castors.

The reference (:mod:`shimmy_reference`, next to this file) derives the equations of motion with
``sympy.physics.mechanics`` from the model's stated assumptions and reads the vehicle only for its
numbers. It keeps the chassis level; castorlab's chassis also pitches with a canted castor's rise
(spec section 10). With a vertical swivel axis the two agree to round-off; with a canted one they differ
by a few 1e-4 of the shimmy eigenvalue, a gap that goes as cant^2 and falls with the castor's distance
from the rear axle, as the pitch (-dh / x_C) does.
"""

import dataclasses
import functools

import numpy as np
import pytest

from castorlab.castor.design import PRESET_MASSES, CastorMass
from castorlab.castor.tire import Tire
from castorlab.errors import CastorlabError
from castorlab.vehicle.caregiver import Caregiver
from castorlab.vehicle.model import Vehicle
from castorlab.vehicle.shimmy import chair_shimmy

from .shimmy_reference import GRAVITY, ReferenceChair

# the derivation (sympy, cached per number of castors) takes several seconds
pytestmark = pytest.mark.slow

TIRE = Tire.preset("solid-castor").replace(relaxation_length=0.08)
MASS = CastorMass(**PRESET_MASSES["reference-treadmill"][0])
DAMPING = 0.02
# the heavy chair needs a push of about 460 N to hold its speed (the default caregiver stops at 30 N)
STRONG = Caregiver(max_force=1e4)
SCAN = np.arange(0.2, 3.01, 0.1)
SPEEDS = (0.6, 1.5)


def _chairs():
    poc = Vehicle.preset("proof-of-concept-3-wheel").with_castor(0, mass=MASS)
    four = Vehicle.preset("conventional-4-wheel").with_castor(0, mass=MASS).with_castor(1, mass=MASS)
    return {
        "proof-of-concept": poc,
        "20-kg": poc.replace(mass=20.0, yaw_inertia=1.0),
        "100x-heavy": poc.replace(mass=100 * poc.mass, yaw_inertia=100 * poc.yaw_inertia),
        "four-wheel": four,
    }


CHAIRS = _chairs()
CASES = [(name, cant0) for name in CHAIRS for cant0 in (False, True) if not (cant0 and name == "four-wheel")]


def _chair(name, cant0):
    chair = CHAIRS[name]
    if cant0:
        for k in range(len(chair.castors)):
            chair = chair.with_castor(k, cant=0.0)
    return chair


def _caregiver(name):
    return STRONG if name == "100x-heavy" else Caregiver()


def _castorlab(chair, speeds, **options):
    options = {"tire": TIRE, "swivel_damping": DAMPING, **options}
    return chair_shimmy(chair, np.asarray(speeds, float), **options)


def _castorlab_critical(chair, **options):
    """castorlab's first critical speed on a scan, then on a fine grid around it (its linear interpolation)."""
    coarse = _castorlab(chair, SCAN, **options).critical_speeds
    assert coarse, "castorlab finds no critical speed between 0.2 and 3 m/s"
    fine = _castorlab(chair, np.linspace(coarse[0] - 0.02, coarse[0] + 0.02, 41), **options).critical_speeds
    return fine[0]


def _castorlab_eigenvalue(chair, speed, **options):
    value = _castorlab(chair, [speed], **options).shimmy_eigenvalue[0]
    return complex(value.real, abs(value.imag))  # either of the conjugate pair


def _tolerance(chair):
    """(critical speed, eigenvalue, Jacobian): 1 % where castorlab's pitch (a canted castor) is in play;
    round-off (central differences) otherwise."""
    canted = any(float(m.castor.cant) != 0.0 or float(m.castor.rake) != 0.0 for m in chair.castors)
    return (1e-2, 1e-2, 5e-2) if canted else (1e-4, 1e-6, 1e-8)


def _row_gap(got, expected):
    """The largest difference of two Jacobians, each row relative to its largest entry."""
    rows = np.abs(expected).max(axis=1, keepdims=True)
    return float((np.abs(got - expected) / np.where(rows > 0, rows, 1.0)).max())


@functools.lru_cache(maxsize=16)
def _reference_critical(name, cant0):
    chair = _chair(name, cant0)
    return ReferenceChair(chair, tire=TIRE, swivel_damping=DAMPING, caregiver=_caregiver(name)).critical_speed(SCAN)


@pytest.mark.parametrize(("name", "cant0"), CASES)
def test_critical_speed_matches_the_reference(name, cant0):
    chair = _chair(name, cant0)
    caregiver = _caregiver(name)
    reference = _reference_critical(name, cant0)
    assert np.isfinite(reference)
    assert _castorlab_critical(chair, caregiver=caregiver) == pytest.approx(reference, rel=_tolerance(chair)[0])


@pytest.mark.parametrize(("name", "cant0"), CASES)
def test_shimmy_eigenvalue_matches_the_reference(name, cant0):
    chair = _chair(name, cant0)
    caregiver = _caregiver(name)
    reference = ReferenceChair(chair, tire=TIRE, swivel_damping=DAMPING, caregiver=caregiver)
    for speed in SPEEDS:
        linear = reference.linearize(speed)
        expected = linear.shimmy_eigenvalue
        got = _castorlab(chair, [speed], caregiver=caregiver)
        assert got.states == linear.states
        assert _row_gap(got.jacobian[0], linear.jacobian) < _tolerance(chair)[2]
        value = complex(got.shimmy_eigenvalue[0].real, abs(got.shimmy_eigenvalue[0].imag))  # either of the pair
        assert abs(value - expected) <= _tolerance(chair)[1] * abs(expected), (speed, value, expected)


def test_a_massless_castor_with_a_rotor_matches_the_reference():
    """The massless castor with ``swivel_inertia``: a rotor about w on top of the vehicle's inertia."""
    chair = _chair("proof-of-concept", True).with_castor(0, mass=CastorMass())
    reference = ReferenceChair(chair, tire=TIRE, swivel_damping=DAMPING, swivel_inertia=0.0025)
    for speed in SPEEDS:
        linear = reference.linearize(speed)
        got = _castorlab(chair, [speed], swivel_inertia=0.0025)
        assert _row_gap(got.jacobian[0], linear.jacobian) < 1e-8
    critical = reference.critical_speed(SCAN)
    assert _castorlab_critical(chair, swivel_inertia=0.0025) == pytest.approx(critical, rel=1e-4)


def test_the_other_terms_match_the_reference_to_round_off():
    """Vertical axes with bank, lateral trail, pneumatic trail and the caregiver's heading feedback."""
    chair = _chair("proof-of-concept", True).with_castor(0, bank=0.05, lateral_trail=0.01)
    tire = TIRE.replace(pneumatic_trail=0.01)
    caregiver = Caregiver(heading_gain=5.0, heading_damping=2.0)
    reference = ReferenceChair(chair, tire=tire, swivel_damping=DAMPING, caregiver=caregiver)
    for speed in SPEEDS:
        expected = reference.linearize(speed)
        got = _castorlab(chair, [speed], tire=tire, caregiver=caregiver)
        assert got.states == expected.states
        assert np.abs(got.jacobian[0] - expected.jacobian).max() < 1e-6 * np.abs(expected.jacobian).max()
        assert abs(
            _castorlab_eigenvalue(chair, speed, tire=tire, caregiver=caregiver) - expected.shimmy_eigenvalue
        ) < 1e-8 * abs(expected.shimmy_eigenvalue)


def test_a_canted_castor_on_four_springs_matches_the_reference():
    """One castor canted on the four-wheel chair: its rise shifts load through the springs (and rolls the
    chassis in castorlab)."""
    chair = CHAIRS["four-wheel"].with_castor(1, cant=0.1)
    reference = ReferenceChair(chair, tire=TIRE, swivel_damping=DAMPING)
    for speed in SPEEDS:
        expected = reference.linearize(speed).shimmy_eigenvalue
        assert abs(_castorlab_eigenvalue(chair, speed) - expected) < 1e-3 * abs(expected)
    assert _castorlab_critical(chair) == pytest.approx(reference.critical_speed(SCAN), rel=1e-2)


def _gap(chair, speed=1.5):
    expected = ReferenceChair(chair, tire=TIRE, swivel_damping=DAMPING).linearize(speed).shimmy_eigenvalue
    return abs(_castorlab_eigenvalue(chair, speed) - expected) / abs(expected)


def _moved(chair, factor):
    """The castor ``factor`` times as far ahead of the rear axle, with its share of the load kept."""
    mount = chair.castors[0]
    x, y, z = chair.center_of_mass
    return dataclasses.replace(
        chair,
        castors=(dataclasses.replace(mount, x=factor * mount.x),),
        center_of_mass=(factor * x, y, z),
        yaw_inertia=factor**2 * chair.yaw_inertia,
    )


def test_the_canted_gap_is_the_chassis_pitch():
    """The gap goes as cant^2 and falls as the castor moves away from the rear axle (the pitch is -dh / x_C)."""
    chair = CHAIRS["proof-of-concept"]
    gap = _gap(chair)
    assert 1e-5 < gap < 1e-3
    assert _gap(chair.with_castor(0, cant=0.05)) / gap == pytest.approx(0.25, abs=0.05)
    assert _gap(_moved(chair, 3.0)) / gap < 0.45


def test_leaving_the_castor_mass_out_is_caught():
    """The massless castor with the massive castor's swivel inertia misses the reference by far more than 1 %."""
    m, castor = MASS, CHAIRS["proof-of-concept"].castors[0].castor
    inertia = m.fork_inertia + m.fork_mass * m.fork_com_behind**2 + m.wheel_inertia / 2 + m.wheel_mass * castor.trail**2
    for name, crit_miss in (("proof-of-concept", 0.03), ("20-kg", 0.3)):
        chair = CHAIRS[name]
        reference = ReferenceChair(chair, tire=TIRE, swivel_damping=DAMPING)
        massless = chair.with_castor(0, mass=CastorMass())
        assert _castorlab_critical(massless, swivel_inertia=inertia) > (1 + crit_miss) * _reference_critical(
            name, False
        )
        expected = reference.linearize(0.6).shimmy_eigenvalue
        assert abs(_castorlab_eigenvalue(massless, 0.6, swivel_inertia=inertia) - expected) > 0.01 * abs(expected)


def test_the_reference_balances_straight_running():
    """The reference by itself: at cant 0 the push is the rolling drag and the normal forces carry the weight."""
    chair = _chair("proof-of-concept", True)
    reference = ReferenceChair(chair, tire=TIRE, swivel_damping=DAMPING)
    push, moment, swivel, slip = reference.straight(1.0)
    assert swivel == pytest.approx(0.0, abs=1e-12) and slip == pytest.approx(0.0, abs=1e-12)
    udot, slip_rate, normal = reference.accelerations([0.0, 1.0, 0.0, *swivel, 0.0, *slip], push, moment)
    assert np.max(np.abs(udot)) < 1e-9 and np.max(np.abs(slip_rate)) < 1e-9
    assert normal.sum() == pytest.approx(chair.mass * GRAVITY, rel=1e-12)
    drag = chair.castors[0].rolling_resistance * normal[0] + chair.rear_axle.rolling_resistance * normal[1:].sum()
    assert push == pytest.approx(drag, rel=1e-12)
    assert moment == pytest.approx(push * chair.handle("side-bar").y, rel=1e-12)  # the push's yaw moment, undone


def test_a_push_beyond_the_caregivers_limit_is_not_linearized():
    """The 100x chair needs about 460 N to hold its speed; the default caregiver gives at most 30 N.

    There is no straight running then: the reference says so, and castorlab reports it rather than
    linearizing about a chair pushed with 30 N (less load on the castor: a shimmy frequency 6 % low)."""
    chair = CHAIRS["100x-heavy"]
    with pytest.raises(ValueError, match="max_force"):
        ReferenceChair(chair, tire=TIRE, swivel_damping=DAMPING, caregiver=Caregiver()).straight(0.6)
    with pytest.raises(CastorlabError, match=r"needs a push of 4\d\d\.\d+ N, beyond the caregiver's max_force = 30 N"):
        _castorlab(chair, [0.6])
