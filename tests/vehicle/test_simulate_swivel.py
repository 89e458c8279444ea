"""The second-order swivel (inertia, viscous damping, Coulomb friction) in the vehicle simulation.

The tire does not slip, so the swivel stays kinematically constrained; its inertia, damping and
friction change the lateral force the ground must give (docs/vehicle.md, "Swivel inertia").
"""

import numpy as np
import pytest
from castor_frames import geometry, moment_arm
from reference import point_geometry, point_loads, tilt, turned_point

from castorlab.castor.balance import FRICTION_SMOOTHING
from castorlab.vehicle.cant_design import zero_moment_cant
from castorlab.vehicle.caregiver import Caregiver
from castorlab.vehicle.model import Vehicle
from castorlab.vehicle.simulate import simulate

POC = Vehicle.preset("proof-of-concept-3-wheel")
DESIGNED = POC.with_castor(0, cant=float(zero_moment_cant(POC).cant))
MOTION = ("heading", "speed", "yaw_rate", "swivel", "normal_force")


def _difference(a, b) -> float:
    return max(float(np.max(np.abs(getattr(a, k) - getattr(b, k)))) for k in MOTION)


def test_massless_first_order_castor_is_the_limit():
    """Zero inertia, damping and friction is the default model exactly; a small inertia departs from it
    in proportion (a first-order perturbation), so the first-order model is the limit I -> 0."""
    base = simulate(DESIGNED, duration=20.0)
    assert (
        _difference(
            simulate(DESIGNED, duration=20.0, swivel_inertia=0.0, swivel_damping=[0.0], swivel_friction=0.0), base
        )
        == 0.0
    )
    small, smaller = (_difference(simulate(DESIGNED, duration=20.0, swivel_inertia=i), base) for i in (1e-4, 1e-5))
    assert small == pytest.approx(10 * smaller, rel=0.05)  # linear in the inertia
    assert smaller < 3e-3  # rad, rad/s, m/s and N together
    assert _difference(simulate(DESIGNED, duration=20.0, swivel_inertia=1e-9), base) < 1e-6
    # and it matters at a real castor's inertia: the start-up swings the chair differently
    assert _difference(simulate(DESIGNED, duration=20.0, swivel_inertia=2e-3), base) > 1e-2


@pytest.mark.parametrize(
    "inertia, damping, friction", [(3e-3, 0.0, 0.0), (3e-3, 0.03, 0.0), (0.0, 0.05, 0.0), (3e-3, 0.02, 0.04)]
)
def test_energy_balance_with_the_fork_spin_and_the_swivel_loss(inertia, damping, friction):
    """Kinetic energy (chair and the fork's spin about w) = works - rolling loss - lift work - swivel
    loss, to integration error; the swivel loss never decreases and is zero without damping or friction."""
    run = simulate(
        DESIGNED,
        duration=20.0,
        swivel_inertia=inertia,
        swivel_damping=damping,
        swivel_friction=friction,
        sample_rate=100.0,
    )
    energy = run.energy
    # the residual: integration error, and the forces working through the chassis' quasi-static pitch
    # as the castor's rise tilts it (about a tenth of the lift work; see EnergyBalance)
    assert np.max(np.abs(energy.residual)) < 1e-6 * energy.rolling_loss[-1] + 0.15 * np.max(np.abs(energy.lift_work))
    upright = simulate(
        DESIGNED.with_castor(0, cant=0.0),
        duration=20.0,
        swivel_inertia=inertia,
        swivel_damping=damping,
        swivel_friction=friction,
        sample_rate=100.0,
        initial_swivel=[-1.2],
    )
    vertical = upright.energy
    assert np.max(np.abs(vertical.residual)) < 1e-6 * vertical.rolling_loss[-1]  # no rise: it closes
    assert np.all(np.diff(energy.swivel_loss) >= -1e-12)
    if damping == friction == 0.0:
        assert np.max(np.abs(energy.swivel_loss)) == 0.0
    else:
        assert energy.swivel_loss[-1] > 1e-3
        # the swivel loss, integrated by hand from the samples: c rate^2 + mu tanh(rate / eps) rate
        rate = np.gradient(run.swivel[:, 0], run.time)
        power = damping * rate**2 + friction * np.tanh(rate / FRICTION_SMOOTHING) * rate
        by_hand = np.sum(0.5 * (power[1:] + power[:-1]) * np.diff(run.time))
        assert energy.swivel_loss[-1] == pytest.approx(by_hand, rel=0.05)
    if inertia > 0:
        # without the fork's spin the energy would not close: the kinetic energy includes it
        spin = np.gradient(upright.swivel[:, 0], upright.time) + upright.yaw_rate
        assert np.max(0.5 * inertia * spin**2) > 100 * np.max(np.abs(vertical.residual))


@pytest.mark.parametrize("inertia, heading_gain", [(4e-3, 40.0), (2e-2, 0.0)])
def test_whole_body_balance_by_hand_with_the_fork(inertia, heading_gain):
    """A hard start with the castor 0.6 rad off trailing: at every sample the six equations of the
    chair hold with the massless castor's loads from the independent ten-unknown solve (on the
    castor turned with the chassis' pitch, which the run reports) plus what the fork's moment
    balance about w adds, assembled here from the run's own finite differences: the extra lateral
    force dF = (I dOmega/dt + c rate + mu tanh(rate/eps)) / arm along t at the contact point, the
    moment -I dOmega/dt w through the bearing and the gyroscopic -I Omega r (b3 x w) (which the
    second case, turning freely at up to 2 rad/s with a heavy fork, makes about 0.01 N m). The
    chassis' attitude is quasi-static (its rate is in no velocity): dOmega/dt follows from the
    no-slip rate's derivatives at the sample's attitude, as the model defines it."""
    damping, friction = 0.02, 0.02
    chair = POC.with_castor(0, cant=0.1)
    run = simulate(
        chair,
        caregiver=Caregiver(push="constant", force=25.0, heading_gain=heading_gain, heading_damping=heading_gain / 2),
        duration=2.0,
        initial_speed=0.3,
        initial_swivel=[0.6],
        sample_rate=400.0,
        swivel_inertia=inertia,
        swivel_damping=damping,
        swivel_friction=friction,
    )
    t = run.time
    mount = chair.castors[0]
    design = [
        float(getattr(mount.castor, n))
        for n in ("cant", "rake", "bank", "wheel_radius", "stem_length", "trail", "lateral_trail")
    ]
    radius = float(chair.rear_axle.wheel_radius)
    h0 = -point_geometry(*design, 0.0)["r_c"][2]
    # the castor turned with the chassis at every sample: its vectors, contact point and the no-slip rate
    vdot, rdot = np.gradient(run.speed, t), np.gradient(run.yaw_rate, t)

    def no_slip(d, pitch, v, r):
        g = point_geometry(*design, d, tilt(pitch))
        point = turned_point([mount.x, mount.y, h0], pitch, radius)
        point[2] = -g["r_c"][2]  # the contact on the ground
        c = point + g["r_c"]
        arm = np.cross(g["r_c"], g["t"]) @ g["w"]
        return -((v - r * c[1]) * g["t"][0] + r * c[0] * g["t"][1]) / arm, g, arm, c, point

    frames, mounts, rates, spin_dot = [], [], [], []
    for i, (d, pitch, v, r) in enumerate(zip(run.swivel[:, 0], run.pitch, run.speed, run.yaw_rate)):
        rate, g, arm, c, point = no_slip(d, pitch, v, r)
        step = 1e-6
        slope = (no_slip(d + step, pitch, v, r)[0] - no_slip(d - step, pitch, v, r)[0]) / (2 * step)
        a_v, a_r = -g["t"][0] / arm, (c[1] * g["t"][0] - c[0] * g["t"][1]) / arm
        spin_dot.append(a_v * vdot[i] + a_r * rdot[i] + slope * rate + rdot[i] * g["w"][2])
        rates.append(rate)
        frames.append((g, arm, c))
        mounts.append(point)
    rates, spin_dot = np.array(rates), np.array(spin_dot)
    keep = slice(20, -20)
    assert rates[keep] == pytest.approx(np.gradient(run.swivel[:, 0], t)[keep], abs=2e-3)
    spin = rates + run.yaw_rate * np.array([f[0]["w"][2] for f in frames])
    total = np.zeros((t.size, 6))
    h = chair.handle("side-bar")
    half, f_rear = chair.rear_axle.track_width / 2, chair.rear_axle.rolling_resistance
    massless = np.zeros(t.size)
    for i in range(t.size):
        g, arm, c = frames[i]
        pitch, v, r, normal = run.pitch[i], run.speed[i], run.yaw_rate[i], run.normal_force[i]
        rolling = (v - r * c[1]) * g["l"][0] + r * c[0] * g["l"][1]
        loads = point_loads(
            *design, run.swivel[i, 0], normal[2], mount.rolling_resistance * np.tanh(rolling / 0.02), tilt(pitch)
        )
        force, moment = np.zeros(3), np.zeros(3)

        def add(f, p, m=(0.0, 0.0, 0.0)):
            nonlocal force, moment
            force, moment = force + f, moment + np.cross(p, f) + m

        add(np.array([run.push_force[i], 0.0, 0.0]), turned_point([h.x, h.y, h.z], pitch, radius))
        add(np.zeros(3), np.zeros(3), np.array([0.0, 0.0, run.free_moment[i]]))
        add(np.array([0.0, run.rear_lateral_force[i], 0.0]), np.zeros(3))
        for k, y in enumerate((half, -half)):
            sign = np.tanh((v - r * y) / 0.02)
            add(
                np.array([-f_rear * normal[k] * sign, 0.0, normal[k]]),
                np.array([0.0, y, 0.0]),
                np.array([0.0, -f_rear * normal[k] * chair.rear_axle.wheel_radius * sign, 0.0]),
            )
        add(loads["force_on_vehicle"], mounts[i], loads["moment_on_vehicle"])
        com = turned_point(chair.center_of_mass, pitch, radius)
        ax, ay = vdot[i] - rdot[i] * com[1] - r * r * com[0], v * r + rdot[i] * com[0] - r * r * com[1]
        add(chair.mass * np.array([-ax, -ay, -9.81]), com)
        moment[2] -= chair.yaw_inertia * rdot[i]  # the fork's rotor comes on top of the chair's inertia
        massless[i] = np.max(np.abs(np.concatenate([force, moment])))
        # the fork: the extra lateral force at C and the bearing's moments
        extra = (inertia * spin_dot[i] + damping * rates[i] + friction * np.tanh(rates[i] / FRICTION_SMOOTHING)) / arm
        add(extra * g["t"], c)
        moment -= inertia * spin_dot[i] * g["w"] + inertia * spin[i] * r * np.cross([0.0, 0.0, 1.0], g["w"])
        total[i] = np.concatenate([force, moment])
    total, massless, rates = total[keep], massless[keep], rates[keep]
    # where the swivel reverses, the friction's tanh flips the lateral force within about 1 ms: the
    # accelerations jump there, which the 400 Hz finite differences cannot follow; those samples are left out
    reversal = np.zeros(rates.size, dtype=bool)
    reversal[1:] = np.sign(rates[1:]) != np.sign(rates[:-1])
    flips = np.convolve(reversal, np.ones(9), mode="same") > 0
    assert np.mean(flips) < 0.1
    # (the accelerations are 400 Hz finite differences of a hard start: a few mN of their error is left)
    assert np.max(np.abs(total[~flips])) < 4e-3
    assert np.max(massless) > 0.1  # the fork's terms are real: without them the balance misses by far more
    assert np.max(np.abs(run.pitch)) > 1e-3  # and the chassis' pitch is real: it is in the reference


@pytest.mark.slow
def test_a_stiff_tire_constrains_the_swivel_whatever_its_inertia():
    """Why the vehicle's second-order swivel keeps the kinematic rate: on the compliant tire of
    castorlab.castor.shimmy (the towed castor, a true second-order swivel with inertia), the swivel
    follows the first-order no-slip motion ``d(swivel)/dt = -V t_x / arm`` ever closer as the tire
    stiffens, inertia and all; the inertia only changes the force the tire must give."""
    from scipy.integrate import solve_ivp

    from castorlab.castor.shimmy import simulate_towed_castor
    from castorlab.castor.tire import Tire

    castor = POC.castors[0].castor
    speed = 0.8

    def first_order(_t, d):
        g = geometry(castor, d)
        return -(speed * g.t[0]) / moment_arm(castor, g)

    errors = []
    for stiffness in (100.0, 10000.0):
        tire = Tire(
            cornering_coefficient=stiffness, camber_coefficient=0.0, relaxation_length=0.01, friction_coefficient=100.0
        )
        run = simulate_towed_castor(
            castor,
            speed,
            normal_force=50.0,
            tire=tire,
            swivel_inertia=2e-3,
            swivel_damping=0.05,
            kick=1.0,
            duration=0.6,
            sample_rate=5000.0,
        )
        k0 = 250  # 0.05 s: the tire's fast modes have decayed
        reference = solve_ivp(
            first_order, (run.time[k0], run.time[-1]), [run.swivel[k0]], t_eval=run.time[k0:], rtol=1e-11, atol=1e-12
        ).y[0]
        assert np.max(np.abs(reference - reference[-1])) > 0.4  # the castor swings back half a radian
        errors.append(float(np.max(np.abs(run.swivel[k0:] - reference))))
    assert errors[0] < 5e-3 and errors[1] < errors[0] / 4


def test_the_swivel_rates_derivative_from_dual_numbers_against_finite_differences():
    """The part of d(rate)/dt that comes from the swivel turning, (d rate / d swivel) rate, from the
    castor's frames evaluated on dual numbers (:func:`castorlab.castor.balance.castor_balance`), against
    central differences of the no-slip rate ``-(v_vehicle(C).t) / arm`` in the swivel angle, on tilted,
    banked castors."""
    from castorlab.castor.balance import castor_balance
    from castorlab.castor.body import rotor_of
    from castorlab.numbers import ARRAYS

    mount = POC.castors[0]
    castor = mount.castor.replace(cant=0.12, rake=0.07, bank=0.05, lateral_trail=0.01)
    swivel = np.linspace(-2.8, 2.8, 15)
    v, r = 0.7, 0.4
    body = rotor_of(ARRAYS, castor.mass, castor, 3e-3)

    def rate(d):
        g = geometry(castor, d)
        cx, cy = mount.x + g.r_c[0], mount.y + g.r_c[1]
        return -(v * g.t[0] + r * (cx * g.t[1] - cy * g.t[0])) / moment_arm(castor, g)

    h = 1e-6
    expected = (rate(swivel + h) - rate(swivel - h)) / (2 * h) * rate(swivel)
    b = castor_balance(
        ARRAYS,
        castor,
        body,
        (mount.x, mount.y, 0.3),
        0.0,
        0.0,
        0.0,
        None,
        v,
        r,
        (0.0, 0.0, -9.81),
        swivel,
        None,
        None,
        np.sign,
    )
    assert b.swivel_rate == pytest.approx(rate(swivel), rel=1e-12)
    assert b.accel[1] == pytest.approx(expected, rel=1e-6, abs=1e-9)
    assert np.max(np.abs(expected)) > 0.1
