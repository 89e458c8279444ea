"""Time-domain simulation: against the steady state, symmetry, and running straight."""

import numpy as np
import pytest
from reference import vehicle_residual

from castorlab.errors import ParameterError, UndefinedStateError
from castorlab.vehicle.cant_design import zero_moment_cant
from castorlab.vehicle.caregiver import Caregiver
from castorlab.vehicle.maneuver import Maneuver
from castorlab.vehicle.model import Vehicle
from castorlab.vehicle.simulate import simulate
from castorlab.vehicle.stability import linearize
from castorlab.vehicle.steady import steady_state
from castorlab.vehicle.trajectory import Effort
from vehicle.test_steady import mirrored

POC = Vehicle.preset("proof-of-concept-3-wheel")
DESIGNED = POC.with_castor(0, cant=float(zero_moment_cant(POC).cant))
VERTICAL = POC.with_castor(0, cant=0.0)


def _effective(maneuver: Maneuver, heading: float, speed: float) -> Maneuver:
    """The slope of a world-fixed maneuver as the vehicle sees it at ``heading``, at ``speed``."""
    s0, s1 = np.sin(maneuver.grade), np.sin(maneuver.cross_slope)
    return Maneuver(
        speed=speed,
        grade=float(np.arcsin(s0 * np.cos(heading) + s1 * np.sin(heading))),
        cross_slope=float(np.arcsin(-s0 * np.sin(heading) + s1 * np.cos(heading))),
    )


@pytest.mark.parametrize(
    "chair, maneuver",
    [
        (VERTICAL, Maneuver()),
        (DESIGNED, Maneuver(cross_slope=0.03, speed=1.1)),
        (POC.with_castor(0, cant=0.15, rake=0.05), Maneuver(grade=0.02, cross_slope=-0.02, speed=0.6)),
    ],
)
def test_long_time_limit_equals_steady_state(chair, maneuver):
    """Integrated for 60 s, the run settles where the steady balance says: this tests the integrator,
    as both solve the same balance (the heading the caregiver's PD moment settles at turns the
    world-fixed slope, and the proportional speed hold then settles a little off the target
    speed; the steady state is taken at that heading and speed)."""
    caregiver = Caregiver(heading_gain=20.0, heading_damping=10.0)
    run = simulate(chair, maneuver, caregiver=caregiver, duration=60.0)
    assert run.speed[-1] == pytest.approx(float(maneuver.speed), rel=0.1)
    assert abs(run.speed[-1] - run.speed[-21]) < 1e-8  # settled
    steady = steady_state(chair, _effective(maneuver, float(run.heading[-1]), float(run.speed[-1])), handle="side-bar")
    assert run.yaw_rate[-1] == pytest.approx(0.0, abs=1e-7)
    assert run.push_force[-1] == pytest.approx(float(steady.push_force), rel=1e-6)
    assert run.free_moment[-1] == pytest.approx(float(steady.free_moment), rel=1e-5, abs=1e-7)
    assert run.rear_lateral_force[-1] == pytest.approx(float(steady.rear_lateral_force), rel=1e-5, abs=1e-7)
    assert run.normal_force[-1] == pytest.approx(steady.normal_force, rel=1e-6)
    assert run.swivel[-1, 0] == pytest.approx(float(steady.swivel[0]), abs=1e-6)


def test_rear_lateral_force_balances_the_lateral_forces_by_hand():
    """m a_y of the center of mass = push + rear reaction + castor lateral force + gravity, at every
    sample of a run on a cross slope (castor force from the core's public loads)."""
    maneuver = Maneuver(cross_slope=0.04)
    run = simulate(
        DESIGNED,
        maneuver,
        caregiver=Caregiver(heading_gain=20.0, heading_damping=10.0),
        duration=12.0,
        initial_speed=0.83,
        initial_swivel=[0.0],
        sample_rate=200.0,
    )
    keep = slice(200, -200)
    mass, (xc, yc, _zc) = DESIGNED.mass, DESIGNED.center_of_mass
    mount = DESIGNED.castors[0]
    castor = mount.castor.loads(run.swivel[keep, 0], run.normal_force[keep, 2], mount.rolling_resistance)
    r, v = run.yaw_rate[keep], run.speed[keep]
    r_dot = np.gradient(run.yaw_rate, run.time)[keep]
    gravity_y = -9.81 * (-np.sin(0.0) * np.sin(run.heading[keep]) + np.sin(0.04) * np.cos(run.heading[keep]))
    lateral = run.rear_lateral_force[keep] + castor.force_on_vehicle[:, 1] + mass * gravity_y
    assert mass * (v * r + xc * r_dot - r * r * yc) == pytest.approx(lateral, abs=2e-3)
    assert np.mean(np.abs(run.rear_lateral_force[keep])) > 15.0  # a real force, not a zero to get right by luck


@pytest.mark.slow
def test_long_time_circle_is_a_steady_turn_with_no_free_moment():
    """Pushed from the side with a vertical axis the chair settles on a circle; the steady
    model at that radius and speed must need no free moment and the same push."""
    run = simulate(VERTICAL, duration=120.0)
    speed, rate = run.speed[-1], run.yaw_rate[-1]
    radius = speed / rate
    steady = steady_state(VERTICAL, Maneuver(turn_radius=radius, speed=speed), handle="side-bar")
    assert abs(float(steady.free_moment)) < 2e-3
    assert float(steady.push_force) == pytest.approx(run.push_force[-1], rel=1e-3)
    assert float(steady.swivel[0]) == pytest.approx(run.swivel[-1, 0], abs=1e-3)


def test_designed_cant_runs_straight_and_vertical_axis_does_not():
    push = float(steady_state(DESIGNED).push_force)
    caregiver = Caregiver(push="constant", force=push)
    straight = simulate(DESIGNED, caregiver=caregiver, initial_speed=0.83, initial_swivel=[0.0])
    veers = simulate(VERTICAL, caregiver=caregiver, initial_speed=0.83, initial_swivel=[0.0])
    # stated bound: under 0.05 degree of heading drift in 60 s
    assert np.degrees(np.abs(straight.heading).max()) < 0.05
    assert np.degrees(np.abs(veers.heading).max()) > 90.0


def test_from_rest_with_neutral_castor_settles_straight():
    run = simulate(DESIGNED, duration=60.0)
    assert run.swivel[0, 0] == pytest.approx(float(DESIGNED.castors[0].castor.height_range().neutral_swivel))
    after = run.time >= 20.0
    drift = np.degrees(run.heading[after][-1] - run.heading[after][0])
    assert abs(drift) < 0.05  # stated bound: under 0.05 degree from 20 s to 60 s
    vertical = simulate(VERTICAL, duration=60.0)
    assert abs(np.degrees(vertical.heading[after][-1] - vertical.heading[after][0])) > 90.0


def test_mirror_symmetry():
    a = simulate(POC, duration=20.0)
    b = simulate(mirrored(POC), duration=20.0)
    assert np.allclose(b.heading, -a.heading, atol=1e-4)
    assert np.allclose(b.y, -a.y, atol=1e-4)
    assert np.allclose(b.free_moment, -a.free_moment, atol=1e-9)


def test_heading_holding_caregiver_effort():
    care = Caregiver(heading_gain=20.0, heading_damping=10.0)
    vertical = simulate(VERTICAL, caregiver=care).effort(20.0)
    designed = simulate(DESIGNED, caregiver=care).effort(20.0)
    assert vertical.rms_free_moment > 1.5 and designed.rms_free_moment < 0.01
    assert vertical.mean_push_force == pytest.approx(designed.mean_push_force, rel=0.01)
    assert isinstance(vertical, Effort)
    with pytest.raises(ParameterError, match="after = 100"):
        simulate(VERTICAL, caregiver=care, duration=2.0).effort(100)


@pytest.mark.parametrize("name", ["proof-of-concept-3-wheel", "conventional-4-wheel"])
@pytest.mark.parametrize("speed", [0.3, 0.83, 2.0])
def test_straight_running_is_stable(name, speed):
    result = linearize(Vehicle.preset(name), Maneuver(speed=speed))
    assert result.stable and np.all(result.eigenvalues.real < 0)
    assert result.states[:2] == ("speed", "yaw_rate")


def test_linearization_predicts_the_simulated_response_to_a_kick():
    """A small yaw-rate kick: the nonlinear simulation follows expm(J t) of the linearization."""
    from scipy.linalg import expm

    kick = 1e-3
    result = linearize(DESIGNED, Maneuver(speed=0.83))
    run = simulate(
        DESIGNED,
        Maneuver(speed=0.83),
        caregiver=Caregiver(ramp_time=0.0),
        duration=3.0,
        initial_speed=0.83,
        initial_yaw_rate=kick,
        initial_swivel=[0.0],
        sample_rate=10,
    )
    start = np.zeros(len(result.states))
    start[result.states.index("yaw_rate")] = kick
    for t in (0.5, 1.0, 2.0, 3.0):
        predicted = expm(result.jacobian * t) @ start
        k = int(round(t * 10))
        simulated = np.array([run.speed[k] - 0.83, run.yaw_rate[k], run.swivel[k, 0]])
        assert np.allclose(simulated, predicted, atol=2e-3 * kick, rtol=1e-2), t


def test_bad_simulation_arguments():
    with pytest.raises(ParameterError, match="push = 'pull'"):
        Caregiver(push="pull")
    with pytest.raises(ParameterError, match="duration = -1.0"):
        simulate(POC, duration=-1.0)
    with pytest.raises(ParameterError, match="initial_swivel: expected 1 angles"):
        simulate(POC, duration=1.0, initial_swivel=[0.0, 0.0])
    # a design sweep is a batch now (tests/vehicle/test_simulate_batch.py); arrays that do not broadcast are not
    sweep = POC.with_castor(0, cant=np.array([0.0, 0.1]))
    with pytest.raises(ParameterError, match="do not broadcast to one batch shape"):
        simulate(sweep, caregiver=Caregiver(speed_gain=np.array([10.0, 20.0, 30.0])), duration=1.0)
    with pytest.raises(ParameterError, match="method = 'LSODA' is not allowed for a batch"):
        simulate(sweep, duration=1.0, method="LSODA")
    with pytest.raises(ParameterError, match="follows straight forward pushing only"):
        simulate(POC, Maneuver(turn_radius=3.0), duration=1.0)
    with pytest.raises(ParameterError, match="follows straight forward pushing only"):
        simulate(POC, Maneuver(direction="backward"), duration=1.0)
    with pytest.raises(ParameterError, match="maneuver speed: the simulation takes a single value"):
        linearize(POC, Maneuver(speed=np.array([0.5, 1.0])))
    with pytest.raises(ParameterError, match="maneuver speed = 0.0 is not allowed"):
        linearize(POC, Maneuver(speed=0.0))


def test_stability_map_equals_single_linearizations():
    from castorlab.vehicle.stability import stability_map

    result = stability_map(POC, [0.5, 1.5], [0.0, 0.1])
    assert result.eigenvalues.shape == (2, 2, 3) and result.max_real.shape == (2, 2)
    single = linearize(POC.with_castor(0, cant=0.1), Maneuver(speed=1.5)).eigenvalues
    assert np.allclose(result.eigenvalues[1, 1], single)
    assert np.all(result.max_real < 0)
    with pytest.raises(ParameterError, match="speeds = 0.0"):
        stability_map(POC, [0.0], [0.1])


def test_energy_balance_closes_with_the_lift_work():
    """Kinetic energy = push + free moment + gravity work - rolling loss - lift work, to integration
    error and the chassis' quasi-static pitch: the lift work (the potential energy the chair gains as
    the castor's D rises from its neutral orientation to trailing) is the castor's normal force times
    the rise of D, integrated here from the samples with the core's kinematics. The chassis pitches
    with the rise (spec section 10) but the model leaves the pitch's rate out of the motion, so the
    chair's d'Alembert inertia working through that pitch (the start-up's acceleration at the height
    of the center of mass) is left over: about a tenth of the lift work, 3e-4 of the rolling loss."""
    maneuver = Maneuver(grade=0.02)
    run = simulate(
        DESIGNED,
        maneuver,
        caregiver=Caregiver(heading_gain=20.0, heading_damping=10.0),
        duration=30.0,
        sample_rate=200.0,
    )
    energy = run.energy
    assert np.max(np.abs(energy.residual)) < 5e-4 * energy.rolling_loss[-1]
    assert np.max(np.abs(energy.residual)) < 0.15 * energy.lift_work[-1]
    # with a vertical axis no castor rises, the chassis stays level, and the balance closes to integration error
    vertical = simulate(
        DESIGNED.with_castor(0, cant=0.0),
        maneuver,
        duration=30.0,
        sample_rate=200.0,
        caregiver=Caregiver(heading_gain=20.0, heading_damping=10.0),
    ).energy
    assert np.max(np.abs(vertical.residual)) < 1e-6 * vertical.rolling_loss[-1]
    assert energy.gravity_work[-1] < -100.0 and energy.push_work[-1] > 300.0
    height = DESIGNED.castors[0].castor.kinematics(run.swivel[:, 0]).height
    by_hand = np.concatenate(
        [[0.0], np.cumsum(0.5 * (run.normal_force[1:, 2] + run.normal_force[:-1, 2]) * np.diff(height))]
    )
    assert energy.lift_work == pytest.approx(by_hand, abs=2e-4 * float(np.max(np.abs(by_hand))))
    # D rises about 5 mm as the castor swings from sideways to trailing, under about 60 N
    rise = float(height[-1] - height[0])
    assert 3e-3 < rise < 7e-3
    assert energy.lift_work[-1] == pytest.approx(rise * np.mean(run.normal_force[:, 2]), rel=0.3)


def test_start_up_balance_by_hand_with_dalembert_forces():
    """During a hard start the push at 1 m and the inertia at the center of mass (0.45 m) pitch the chair
    onto its castor; at every sample the six equations hold with the accelerations of the run itself
    (finite differences at 200 Hz), assembled here from the core's castor loads."""
    run = simulate(
        VERTICAL,
        caregiver=Caregiver(push="constant", force=25.0, heading_gain=40.0, heading_damping=20.0),
        duration=2.0,
        initial_speed=0.3,
        initial_swivel=[0.0],
        sample_rate=200.0,
    )
    keep = slice(20, -20)
    v = run.speed[keep]
    mount = VERTICAL.castors[0]
    loads = mount.castor.loads(
        run.swivel[keep, 0], run.normal_force[keep, 2], mount.rolling_resistance * np.tanh(v / 0.02)
    )
    total = vehicle_residual(run, VERTICAL, keep, loads, run.swivel[keep, 0])
    assert np.max(np.abs(total)) < 5e-3
    # the start pitches the chair onto the castor: more load than in steady pushing at that speed
    steady = steady_state(VERTICAL, Maneuver(speed=float(run.speed[30])))
    assert run.normal_force[30, 2] > float(steady.normal_force[2]) + 5


def test_a_simulated_lift_off_names_the_wheel_and_the_time():
    """Braking with 45 N at the 1 m high side bar lifts the rear-heavy chair's castor."""
    message = (
        r"wheel castor front lifts off in straight, forward, pushed at side-bar, from t = [\d.]+ s of the "
        r"run \(worst at [\d.]+ s\): its normal force would be -"
    )
    with pytest.raises(UndefinedStateError, match=message):
        simulate(
            DESIGNED,
            caregiver=Caregiver(push="constant", force=-45.0),
            duration=1.0,
            initial_speed=0.83,
            initial_swivel=[0.0],
        )


def test_a_castor_with_mass_is_simulated_with_its_weight():
    # a castor with mass is a body of its own in the compiled rates as on arrays; its weight and inertia
    # move the motion (the cant that runs straight changes)
    import castorlab
    from castorlab.vehicle.simulate import _simulate, simulate

    chair = castorlab.Vehicle.preset("proof-of-concept-3-wheel")
    mass = castorlab.Castor.preset("reference-treadmill", with_mass=True).mass
    heavy = chair.with_castor(0, cant=0.0898, mass=mass)
    light = chair.with_castor(0, cant=0.0898)
    fast = simulate(heavy, duration=5.0)
    general = _simulate(heavy, duration=5.0, compiled=False)
    assert np.allclose(fast.heading, general.heading, atol=1e-6)
    assert abs(fast.heading[-1] - simulate(light, duration=5.0).heading[-1]) > 1e-4
