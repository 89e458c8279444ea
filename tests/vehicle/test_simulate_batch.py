"""Batched runs: array parameters integrate together, each run as it would alone."""

import numpy as np
import pytest

from castorlab.errors import ParameterError, UndefinedStateError
from castorlab.vehicle.caregiver import Caregiver
from castorlab.vehicle.maneuver import Maneuver
from castorlab.vehicle.model import Handle, Vehicle
from castorlab.vehicle.simulate import simulate
from castorlab.vehicle.trajectory import Trajectory

POC = Vehicle.preset("proof-of-concept-3-wheel")
FOUR = Vehicle.preset("conventional-4-wheel")
FIELDS = (
    "x",
    "y",
    "heading",
    "speed",
    "yaw_rate",
    "swivel",
    "push_force",
    "free_moment",
    "rear_lateral_force",
    "normal_force",
)


def _largest_difference(a: Trajectory, b: Trajectory) -> float:
    return max(float(np.max(np.abs(getattr(a, k) - getattr(b, k)))) for k in FIELDS)


def test_each_member_equals_its_single_run():
    """Four cants, from rest, 30 s: each run of the batch takes the steps of solve_ivp's RK45 for that
    run alone (to rounding), and agrees with the default LSODA run within the integrators' tolerance."""
    cants = np.array([0.0, 0.05, 0.09, 0.12])
    batch = simulate(POC.with_castor(0, cant=cants), duration=30.0)
    assert batch.shape == (4,) and batch.speed.shape == (4, 601) and batch.swivel.shape == (4, 601, 1)
    assert batch.normal_force.shape == (4, 601, 3) and batch.energy.residual.shape == (4, 601)
    for i, cant in enumerate(cants):
        chair = POC.with_castor(0, cant=float(cant))
        member = batch.member(i)
        assert member.shape == () and member.speed.shape == (601,)
        assert _largest_difference(member, simulate(chair, duration=30.0, method="RK45")) < 1e-9
        lsoda = simulate(chair, duration=30.0)
        assert np.max(np.abs(member.heading - lsoda.heading)) < 1e-4
        assert np.max(np.abs(member.x - lsoda.x)) < 1e-4
        # the residual: integration error and the chassis' quasi-static pitch (see EnergyBalance)
        assert np.max(np.abs(member.energy.residual)) < 1e-4 + 0.15 * np.max(np.abs(member.energy.lift_work))
    # the cant matters: the batch is not one run repeated
    assert abs(batch.heading[0, -1] - batch.heading[2, -1]) > 1.0


def test_a_two_dimensional_batch_of_caregivers_and_handle_heights():
    """Push gains (2, 1) against handle heights (3,): a (2, 3) batch; the effort is per run."""
    gains = np.array([20.0, 60.0])[:, None]
    heights = np.array([0.8, 1.0, 1.2])
    runs = simulate(
        POC, handle=Handle("bar", 0.1, -0.4, z=heights), caregiver=Caregiver(speed_gain=gains), duration=10.0
    )
    assert runs.shape == (2, 3) and runs.x.shape == (2, 3, 201) and runs.time.shape == (201,)
    effort = runs.effort(2.0)
    assert effort.rms_free_moment.shape == (2, 3) and effort.mean_push_force.shape == (2, 3)
    one = simulate(
        POC, handle=Handle("bar", 0.1, -0.4, z=1.2), caregiver=Caregiver(speed_gain=60.0), duration=10.0, method="RK45"
    )
    assert _largest_difference(runs.member((1, 2)), one) < 1e-9
    assert one.effort(2.0).rms_free_moment == pytest.approx(effort.rms_free_moment[1, 2], rel=1e-9)
    # a higher push loads the castor more (the chair pitches forward): the batch sees it run by run
    assert np.all(np.diff(runs.normal_force[:, :, -1, 2], axis=1) > 0)


def test_floors_and_occupants_vary_in_one_batch():
    """Rear rolling resistance (the floor) and the mass as arrays of one batch: a heavier chair on a
    rougher floor needs a larger push, each run as the same run alone."""
    floors = np.array([0.004, 0.008, 0.016])
    masses = np.array([60.0, 90.0, 140.0])
    chair = FOUR.replace(
        mass=masses,
        rear_axle=FOUR.rear_axle.__class__(
            **{
                **{k: getattr(FOUR.rear_axle, k) for k in ("track_width", "wheel_radius", "vertical_stiffness")},
                "rolling_resistance": floors,
            }
        ),
    )
    runs = simulate(chair, handle="rear-left", duration=20.0, initial_speed=0.83, initial_swivel=[0.0, 0.0])
    assert np.all(np.diff(runs.effort(10.0).mean_push_force) > 0)
    alone = simulate(
        chair.replace(
            mass=90.0,
            rear_axle=chair.rear_axle.__class__(
                **{
                    **{k: getattr(FOUR.rear_axle, k) for k in ("track_width", "wheel_radius", "vertical_stiffness")},
                    "rolling_resistance": 0.008,
                }
            ),
        ),
        handle="rear-left",
        duration=20.0,
        initial_speed=0.83,
        initial_swivel=[0.0, 0.0],
        method="RK45",
    )
    assert _largest_difference(runs.member(1), alone) < 1e-9


def test_a_member_that_tips_is_flagged_and_does_not_stop_the_batch():
    """Braking with 45 N at the 1 m high side bar lifts the castor (tests/vehicle/test_simulate.py);
    in a batch of pushes that run is NaN from its lift-off on, the others are whole."""
    forces = np.array([5.0, -45.0, 8.0])
    kwargs = dict(
        caregiver=Caregiver(push="constant", force=forces), duration=1.0, initial_speed=0.83, initial_swivel=[0.0]
    )
    with pytest.raises(
        UndefinedStateError,
        match=r"wheel castor front lifts off in .*\(run \(1,\) of the batch\), "
        r"from t = 0 s",
    ):
        simulate(POC, **kwargs)
    runs = simulate(POC, on_undefined="nan", **kwargs)
    assert list(runs.undefined) == [False, True, False]
    assert np.all(np.isfinite(runs.speed[[0, 2]])) and np.all(np.isnan(runs.speed[1]))  # lifted from t = 0 on
    assert np.all(np.isnan(runs.normal_force[1])) and np.all(np.isnan(runs.energy.kinetic_energy[1]))
    assert (
        _largest_difference(
            runs.member(2),
            simulate(POC, **{**kwargs, "caregiver": Caregiver(push="constant", force=8.0)}, method="RK45"),
        )
        < 1e-9
    )
    single = simulate(
        POC,
        caregiver=Caregiver(push="constant", force=-45.0),
        duration=1.0,
        initial_speed=0.83,
        initial_swivel=[0.0],
        on_undefined="nan",
    )
    assert single.undefined is True and np.isnan(single.speed[-1])


def test_second_order_swivel_in_a_batch_equals_single_runs():
    inertias = np.array([0.0, 1e-3, 4e-3])
    runs = simulate(POC, duration=10.0, swivel_inertia=inertias, swivel_damping=0.01)
    for i, inertia in enumerate(inertias):
        one = simulate(POC, duration=10.0, swivel_inertia=float(inertia), swivel_damping=0.01, method="RK45")
        assert _largest_difference(runs.member(i), one) < 1e-9
    assert np.all(np.diff(runs.energy.swivel_loss, axis=-1) >= -1e-12)


def test_bad_batches():
    with pytest.raises(ParameterError, match="do not broadcast"):
        simulate(
            POC.with_castor(0, cant=np.array([0.0, 0.1])),
            maneuver=Maneuver(speed=np.array([0.5, 0.7, 0.9])),
            duration=1.0,
        )
    with pytest.raises(ParameterError, match="not allowed for a batch"):
        simulate(POC.replace(mass=np.array([50.0, 60.0])), duration=1.0, method="BDF")
    with pytest.raises(ParameterError, match="member: this trajectory is a single run"):
        simulate(POC, duration=1.0).member(0)
    with pytest.raises(ParameterError, match="no flat columns"):
        simulate(POC.replace(mass=np.array([50.0, 60.0])), duration=1.0).columns()
    with pytest.raises(ParameterError, match="swivel_inertia: expected one value or 1"):
        simulate(POC, duration=1.0, swivel_inertia=[1e-3, 1e-3])
    with pytest.raises(ParameterError, match=r"simulate \(runs x samples\): 2.4e\+07 states requested"):
        simulate(POC.replace(mass=np.full(20_000, 54.0)), duration=60.0)
    with pytest.raises(ParameterError, match="swivel_damping = -1.0 is not allowed"):
        simulate(POC, duration=1.0, swivel_damping=-1.0)


def test_a_member_whose_steady_push_tips_is_flagged():
    """Held back on a 10 % downhill grade the chair tips (its castor lifts, docs/vehicle.md), so the
    speed-holding caregiver has no steady push to start from: raised by default, flagged with 'nan'."""
    maneuver = Maneuver(grade=np.array([0.0, -0.1]))
    with pytest.raises(UndefinedStateError, match="lifts off"):
        simulate(POC, maneuver, duration=2.0)
    runs = simulate(POC, maneuver, duration=2.0, on_undefined="nan")
    assert list(runs.undefined) == [False, True]
    assert np.all(np.isnan(runs.speed[1])) and np.all(np.isfinite(runs.speed[0]))
    assert _largest_difference(runs.member(0), simulate(POC, duration=2.0, method="RK45")) < 1e-9
