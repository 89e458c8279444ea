"""The whole chair's shimmy (castorlab.vehicle.shimmy) and the castor weight in the vehicle balance."""

import dataclasses

import numpy as np
import pytest
from scipy.linalg import expm

from castorlab.castor.design import PRESET_MASSES
from castorlab.castor.mass import CastorMass
from castorlab.castor.tire import Tire
from castorlab.castor.weight import weight_loads
from castorlab.vehicle.cant_design import zero_moment_cant
from castorlab.vehicle.caregiver import Caregiver
from castorlab.vehicle.model import Vehicle
from castorlab.vehicle.shimmy import chair_shimmy, simulate_chair_shimmy
from castorlab.vehicle.steady import steady_state

CHAIR = Vehicle.preset("proof-of-concept-3-wheel")
TIRE = Tire.preset("solid-castor").replace(relaxation_length=0.08)
MASS = CastorMass(**PRESET_MASSES["reference-treadmill"][0])


def _heavy_chair(scale, chair=CHAIR):
    """The chair scaled in mass and yaw inertia, with the castor load kept (center of mass moved back)."""
    x, y, z = chair.center_of_mass
    axle = dataclasses.replace(chair.rear_axle, rolling_resistance=chair.rear_axle.rolling_resistance / scale)
    return dataclasses.replace(
        chair,
        mass=chair.mass * scale,
        yaw_inertia=chair.yaw_inertia * scale * 10,
        center_of_mass=(x / scale, y, z),
        rear_axle=axle,
    )


def _gap(chair):
    result = chair_shimmy(chair, np.array([0.5, 1.2, 2.0]), tire=TIRE, swivel_inertia=0.0025, swivel_damping=0.02)
    towed = result.towed_eigenvalues[:, 0, :]
    return np.max(np.abs(result.eigenvalues[:, :, None] - towed[:, None, :]).min(axis=1) / np.abs(towed))


def test_huge_chair_castor_modes_tend_to_the_towed_castor():
    """A vertical axis: the chair's castor modes tend to the towed castor's as 1 / mass."""
    gaps = [_gap(_heavy_chair(scale).with_castor(0, cant=0.0)) for scale in (1e2, 1e4)]
    assert gaps[1] < 1e-5
    assert gaps[1] == pytest.approx(gaps[0] / 100, rel=0.05)  # the coupling falls as 1 / mass


def test_a_canted_castor_on_a_huge_chair_still_pitches_it():
    """A canted castor's rise pitches even a huge chair (the rear wheels and the castor stay on the ground,
    spec section 10), which tilts the castor's axis as it swivels: a towed castor's mount does not turn.
    That coupling is the whole gap that is left, about 2e-3, and it falls with the castor's distance
    from the rear axle (the pitch is -dh / x_C)."""
    near = _gap(_heavy_chair(1e4).with_castor(0, cant=0.1))
    assert near == pytest.approx(_gap(_heavy_chair(1e2).with_castor(0, cant=0.1)), rel=0.1)  # not the mass
    mount = CHAIR.castors[0]
    far = dataclasses.replace(
        CHAIR,
        castors=(dataclasses.replace(mount, x=10 * mount.x),),
        center_of_mass=(10 * CHAIR.center_of_mass[0], 0.0, CHAIR.center_of_mass[2]),
    )
    assert 1e-4 < near < 3e-3 and _gap(_heavy_chair(1e4, far).with_castor(0, cant=0.1)) < near / 4


def test_the_real_chair_moves_the_shimmy_mode():
    """On the 54 kg chair the castor's shimmy mode is not the towed castor's: the mount moves."""
    result = chair_shimmy(CHAIR.with_castor(0, cant=0.0), [1.2], tire=TIRE, swivel_inertia=0.0025, swivel_damping=0.02)
    towed = result.towed_eigenvalues[0, 0]
    towed_shimmy = towed[np.argmax(np.where(towed.imag > 0, towed.real, -np.inf))]
    assert result.shimmy_eigenvalue[0].imag > 0
    assert abs(result.shimmy_eigenvalue[0] - towed_shimmy) > 0.1
    assert result.swivel_share[0][np.argmin(np.abs(result.eigenvalues[0] - result.shimmy_eigenvalue[0]))] > 0.9


def test_critical_speed_is_where_the_shimmy_mode_crosses():
    speeds = np.linspace(0.5, 2.5, 21)
    result = chair_shimmy(CHAIR, speeds, tire=TIRE, swivel_inertia=0.0025, swivel_damping=0.02)
    assert len(result.critical_speeds) == 1
    v = result.critical_speeds[0]
    below, above = chair_shimmy(
        CHAIR, [v - 0.02, v + 0.02], tire=TIRE, swivel_inertia=0.0025, swivel_damping=0.02
    ).shimmy_eigenvalue.real
    assert below < 0 < above
    assert np.all(result.stable == (result.max_real < 0))
    # the shimmy eigenvalue is the pair's member with the positive imaginary part, at every speed
    assert np.all(result.shimmy_eigenvalue.imag > 0)
    np.testing.assert_allclose(result.shimmy_frequency, result.shimmy_eigenvalue.imag / (2 * np.pi), rtol=1e-15)


def test_slow_weaving_of_the_canted_chair_is_not_called_shimmy():
    result = chair_shimmy(CHAIR, [0.3], tire=TIRE, swivel_inertia=0.0025, swivel_damping=0.02)
    assert result.shimmy_frequency[0] > 5.0  # the 10 Hz castor mode, not the 0.1 Hz weave


@pytest.mark.parametrize("castor_mass", [None, MASS])
def test_eigenvalues_against_a_small_kick(castor_mass):
    """expm of the linearization against the nonlinear run, from a 1e-4 rad kick."""
    chair = CHAIR if castor_mass is None else CHAIR.with_castor(0, mass=castor_mass)
    care = Caregiver(heading_gain=2.0, heading_damping=1.0)
    inertia = 0.0025 if castor_mass is None else None
    lin = chair_shimmy(chair, [1.0], tire=TIRE, swivel_inertia=inertia, swivel_damping=0.02, caregiver=care)
    run = simulate_chair_shimmy(
        chair,
        1.0,
        tire=TIRE,
        swivel_inertia=inertia,
        swivel_damping=0.02,
        caregiver=care,
        kick=1e-4,
        duration=1.0,
        sample_rate=100,
    )
    assert lin.states[0] == "heading"
    state = np.column_stack([run.heading, run.speed, run.yaw_rate, run.swivel, run.swivel_rate, run.slip])
    offset = state - lin.equilibrium[0]
    predicted = np.array([expm(lin.jacobian[0] * t) @ offset[0] for t in run.time])
    scale = np.abs(offset).max(axis=0)
    assert np.max(np.abs(predicted - offset)[:, 3:] / scale[3:]) < 2e-3  # castor states
    assert np.max(np.abs(predicted - offset)[:, :3] / scale[:3]) < 2e-2  # the chair barely moves


def test_castor_weight_enters_the_balance_as_weight_loads_say():
    heavy = CHAIR.with_castor(0, mass=MASS)
    steady = steady_state(heavy)
    mount = heavy.castors[0]
    loads = weight_loads(mount.castor, steady.swivel[0], steady.normal_force[2], mount.rolling_resistance)
    d = np.array([mount.x, mount.y, 0.0])
    yaw = np.cross(d, loads.force_on_vehicle)[2] + loads.moment_on_vehicle[2]
    assert float(steady.castor_yaw_moment[0]) == pytest.approx(float(yaw), rel=1e-10)
    # the massless chair is unchanged, and the weight asks for more cant (the lateral force follows the mount load)
    assert float(steady_state(CHAIR).free_moment) == pytest.approx(0.2091606, abs=1e-6)
    plain, with_mass = zero_moment_cant(CHAIR).cant, zero_moment_cant(heavy).cant
    assert with_mass > plain * 1.05


def test_swivel_inertia_from_the_mass_properties_and_errors():
    with pytest.raises(Exception, match="swivel_inertia"):
        chair_shimmy(CHAIR, [1.0], tire=TIRE)
    with pytest.raises(Exception, match="speeds"):
        chair_shimmy(CHAIR, [-1.0], tire=TIRE, swivel_inertia=0.0025)
    with pytest.raises(Exception, match="swivel_damping"):
        chair_shimmy(CHAIR, [1.0], tire=TIRE, swivel_inertia=0.0025, swivel_damping=[0.1, 0.2])


def test_a_heavy_fork_keeps_its_absolute_heading_while_the_chair_yaws():
    """With a huge swivel inertia the fork does not turn in space: d(rate)/dt = -dr/dt w.b3."""
    from castorlab.vehicle.shimmy import _setup

    care = Caregiver(heading_gain=5.0)
    model = _setup(CHAIR, [1.0], TIRE, 1e9, 0.0, 0.0, "side-bar", care)[0]
    state = model.base[:, :, None].copy()
    state[0] = 0.2  # a heading error: the caregiver's free moment yaws the chair
    rates = model.rates(state)[:, 0, 0]
    # (the chassis turns a little with the castor's rise, 4e-3 rad here: w.b3 is the turned axis')
    yaw_acceleration, fork = rates[2], rates[3 + 2 * 0 + model.n]
    w_z = np.cos(0.1)  # cant 0.1, no rake
    assert abs(yaw_acceleration) > 0.05
    assert fork == pytest.approx(-yaw_acceleration * w_z, rel=1e-6)
