"""Shimmy of the towed castor: the vertical axis's polynomial, kicks against expm, energy, limits."""

import numpy as np
import pytest
from castor_frames import geometry
from scipy.integrate import solve_ivp
from scipy.linalg import expm

from castorlab import Castor
from castorlab.castor.shimmy import _Towed, simulate_towed_castor, towed_castor_stability
from castorlab.castor.shimmy_design import required_damping, vertical_axis_limits
from castorlab.castor.swivel import swivel_rate
from castorlab.castor.tire import Tire, slip_terms
from castorlab.errors import CastorlabError, ParameterError

VERTICAL = Castor.preset("reference-treadmill-vertical")
SOFT = Tire(relaxation_length=0.08, pneumatic_trail=0.005)  # longer than the 0.05 m trail: can shimmy
INERTIA = 0.002
LOAD = 60.0


def _closed_form_polynomial(speed, damping, trail=0.05, tire=SOFT):
    k = (trail + tire.pneumatic_trail) * tire.cornering_coefficient * LOAD
    sigma = tire.relaxation_length
    return np.array([INERTIA * sigma, damping * sigma + INERTIA * speed, damping * speed + k * trail, k * speed])


@pytest.mark.parametrize("speed, damping", [(0.3, 0.0), (1.0, 0.01), (2.5, 0.05), (8.0, 0.2)])
def test_vertical_axis_characteristic_polynomial(speed, damping):
    result = towed_castor_stability(
        VERTICAL, speed, normal_force=LOAD, tire=SOFT, swivel_inertia=INERTIA, swivel_damping=damping
    )
    exact = _closed_form_polynomial(speed, damping)
    assert np.poly(result.jacobian) == pytest.approx(exact / exact[0], rel=1e-9)
    roots = np.sort_complex(np.roots(exact))
    assert np.sort_complex(result.eigenvalues) == pytest.approx(roots, rel=1e-9)


@pytest.mark.parametrize("cant, rake", [(0.0, 0.0), (0.1, 0.0), (0.1, 0.08)])
def test_small_kick_follows_the_linearization(cant, rake):
    castor = VERTICAL.replace(cant=cant, rake=rake)
    speed, damping = 1.2, 0.03
    run = simulate_towed_castor(
        castor,
        speed,
        normal_force=LOAD,
        tire=SOFT,
        swivel_inertia=INERTIA,
        swivel_damping=damping,
        rolling_resistance=0.02,
        kick=1e-5,
        duration=0.3,
        sample_rate=200,
    )
    linear = towed_castor_stability(
        castor,
        speed,
        normal_force=LOAD,
        tire=SOFT,
        swivel_inertia=INERTIA,
        swivel_damping=damping,
        rolling_resistance=0.02,
    )
    start = np.array([1e-5, 0.0, 0.0])
    predicted = np.array([expm(linear.jacobian * t) @ start for t in run.time])
    deviation = run.swivel - run.steady_swivel
    assert deviation == pytest.approx(predicted[:, 0], abs=2e-8)


def _tire_energy(tire, a):
    # sigma * integral of the saturating tire law over the slip state: the tread's stored energy
    limit = tire.friction_limit(LOAD)
    stiffness = tire.cornering_coefficient * LOAD
    return tire.relaxation_length * limit**2 / stiffness * np.log(np.cosh(stiffness * a / limit))


def test_energy_balance_of_the_towed_castor():
    # d/dt (I w^2/2 + U(a) + F_n h) = -c w^2 - F_t V t_x - F_t |v.l| a + F_t t_p w_z w
    # (no rolling resistance or camber thrust; the pneumatic trail's moment is not conservative)
    castor = VERTICAL.replace(cant=0.12, rake=0.05)
    tire = SOFT.replace(camber_coefficient=0.0)
    speed, damping = 0.8, 0.004
    model = _Towed(castor, tire, speed, LOAD, 0.0, INERTIA, damping)

    def energy(y):
        return 0.5 * INERTIA * y[1] ** 2 + _tire_energy(tire, y[2]) + LOAD * castor.kinematics(y[0]).height

    def power(y):
        g = geometry(castor, y[0])
        _v_t, v_l = slip_terms(g, speed, y[1])
        force = tire.lateral_force(y[2], 0.0, LOAD)
        return (
            -damping * y[1] ** 2
            - force * speed * g.t[0]
            - force * abs(v_l) * y[2]
            + force * tire.pneumatic_trail * g.w[2] * y[1]
        )

    def rhs(t, y):
        return [*model.rates(y[0], y[1], y[2]), power(y)]

    solution = solve_ivp(rhs, (0, 0.5), [0.4, 0.0, 0.0, 0.0], rtol=1e-10, atol=1e-12, dense_output=True)
    for t in np.linspace(0.05, 0.5, 10):
        y = solution.sol(t)
        assert energy(y[:3]) - energy(solution.y[:3, 0]) == pytest.approx(y[3], abs=1e-8)


def test_lossless_standing_castor_conserves_energy():
    # no speed, damping, rolling resistance or pneumatic trail, a vertical axis: the tire is a pure spring
    tire = SOFT.replace(pneumatic_trail=0.0)
    model = _Towed(VERTICAL, tire, 0.0, LOAD, 0.0, INERTIA, 0.0)
    solution = solve_ivp(
        lambda t, y: model.rates(*y), (0, 0.3), [0.0, 5.0, 0.0], rtol=1e-11, atol=1e-13, t_eval=np.linspace(0, 0.3, 50)
    )
    energy = 0.5 * INERTIA * solution.y[1] ** 2 + _tire_energy(tire, solution.y[2])
    assert np.ptp(energy) < 1e-9 * energy[0]
    assert np.ptp(solution.y[1]) > 5  # it does oscillate


@pytest.mark.parametrize("cant, rake", [(0.0, 0.0), (0.1, 0.0), (0.05, 0.1)])
def test_massless_rigid_limit_is_the_no_slip_swivel(cant, rake):
    castor = VERTICAL.replace(cant=cant, rake=rake)
    speed = 0.9
    stiff = Tire(cornering_coefficient=1e6, camber_coefficient=0.0, relaxation_length=1e-7)
    result = towed_castor_stability(
        castor, speed, normal_force=LOAD, tire=stiff, swivel_inertia=1e-9, swivel_damping=0.0
    )
    slowest = result.eigenvalues[np.argmin(np.abs(result.eigenvalues))]
    # no-slip swivel rate of the massless model, differentiated about its steady orientation
    step = 1e-6
    rate = [swivel_rate(castor, result.swivel + s, 0.0, 0.0, speed, 0.0, 0.0) for s in (step, -step)]
    expected = (rate[0] - rate[1]) / (2 * step)
    assert expected < 0
    assert slowest.real == pytest.approx(expected, rel=1e-3) and abs(slowest.imag) < 1e-6


def test_large_kick_is_bounded_by_sliding():
    # past the boundary the linear model grows without bound; the friction limit bounds the swing
    run = simulate_towed_castor(
        VERTICAL,
        2.0,
        normal_force=LOAD,
        tire=SOFT,
        swivel_inertia=INERTIA,
        swivel_damping=0.0,
        kick=0.3,
        duration=1.0,
        sample_rate=2000,
    )
    limit = SOFT.friction_limit(LOAD)
    assert 0.9 * limit < np.max(np.abs(run.lateral_force)) < limit
    late = run.swivel[run.time > 0.5]
    assert 0.05 < np.ptp(late) < 2 * np.pi  # a sustained, bounded oscillation


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(tire=Tire.preset("rigid")), "finite cornering_coefficient"),
        (dict(tire=SOFT.replace(relaxation_length=0.0)), "relaxation_length must be > 0"),
        (dict(swivel_inertia=0.0), "swivel_inertia = 0.0"),
        (dict(swivel_damping=-1.0), "swivel_damping = -1.0"),
        (dict(tire="soft"), "tire: expected a castorlab Tire"),
    ],
)
def test_bad_arguments_are_named(kwargs, match):
    arguments = {**dict(normal_force=LOAD, tire=SOFT, swivel_inertia=INERTIA), **kwargs}
    with pytest.raises(CastorlabError, match=match):
        towed_castor_stability(VERTICAL, 1.0, **arguments)


def test_run_size_is_limited():
    with pytest.raises(ParameterError, match="the limits are 600 s and 1e5 samples"):
        simulate_towed_castor(
            VERTICAL, 1.0, normal_force=LOAD, tire=SOFT, swivel_inertia=INERTIA, duration=500.0, sample_rate=1000.0
        )


@pytest.mark.parametrize(
    "call, error, match",
    [
        (
            lambda: towed_castor_stability(
                VERTICAL, [1.0, 2.0, 3.0], normal_force=[60.0, 70.0], tire=SOFT, swivel_inertia=INERTIA
            ),
            ParameterError,
            "do not broadcast",
        ),
        (
            lambda: towed_castor_stability(VERTICAL, 1e200, normal_force=LOAD, tire=SOFT, swivel_inertia=INERTIA),
            ParameterError,
            "beyond the limit of 100 m/s",
        ),
        (
            lambda: towed_castor_stability(VERTICAL, 1e-20, normal_force=LOAD, tire=SOFT, swivel_inertia=INERTIA),
            ParameterError,
            "resolved from 0.001 m/s up",
        ),
        (
            lambda: towed_castor_stability(VERTICAL, 1.0, normal_force=1e308, tire=SOFT, swivel_inertia=INERTIA),
            ParameterError,
            "normal_force = 1e\\+308 N is beyond the limit",
        ),
        (
            lambda: towed_castor_stability(
                VERTICAL, 1.0, normal_force=LOAD, tire=SOFT, swivel_damping=1e308, swivel_inertia=INERTIA
            ),
            ParameterError,
            "swivel_damping = 1e\\+308 N m s/rad is beyond the limit of 1e\\+06",
        ),
        (
            lambda: required_damping(VERTICAL, normal_force=LOAD, tire=SOFT, swivel_inertia=INERTIA, tolerance=1e-20),
            ParameterError,
            "tolerance = 1e-20 is not allowed",
        ),
        (
            lambda: required_damping(
                VERTICAL, normal_force=LOAD, tire=SOFT, swivel_inertia=INERTIA, speeds=[[1, 2], [3, 4]]
            ),
            ParameterError,
            "1-D list",
        ),
        (
            lambda: vertical_axis_limits(0.05, normal_force=LOAD, tire=Tire.preset("rigid"), swivel_inertia=INERTIA),
            ParameterError,
            "finite cornering_coefficient",
        ),
        (
            lambda: vertical_axis_limits(
                0.01, normal_force=LOAD, tire=SOFT.replace(pneumatic_trail=-0.02), swivel_inertia=INERTIA
            ),
            ParameterError,
            "trail \\+ pneumatic_trail must be > 0",
        ),
        (
            lambda: simulate_towed_castor(
                VERTICAL, 1.0, normal_force=LOAD, tire=SOFT, swivel_inertia=1e-9, duration=1.0
            ),
            ParameterError,
            "the run is too stiff",
        ),
        (
            lambda: simulate_towed_castor(
                VERTICAL, 1.0, normal_force=LOAD, tire=SOFT, swivel_inertia=1e-12, duration=0.01
            ),
            ParameterError,
            "swivel_inertia = 1e-12 kg m\\^2 is below the lower",
        ),
        (
            lambda: simulate_towed_castor(
                VERTICAL, 1.0, normal_force=LOAD, tire=SOFT, swivel_inertia=INERTIA, duration=1e-300
            ),
            ParameterError,
            "fewer than two samples",
        ),
        (
            lambda: simulate_towed_castor(VERTICAL, [1.0], normal_force=LOAD, tire=SOFT, swivel_inertia=INERTIA),
            ParameterError,
            "speed must be a single value",
        ),
    ],
)
def test_hostile_shimmy_inputs_are_clear_errors(call, error, match):
    # found by a hostile tester: each of these hung, overflowed into a LinAlgError or printed noise as a verdict
    with pytest.raises(error, match=match):
        call()


def test_towed_castor_with_mass_properties():
    """swivel_inertia=None takes the inertia from castor.mass; the weight's moment moves the steady swivel."""
    from castorlab.castor.design import Castor as _Castor
    from castorlab.castor.shimmy import steady_swivel_with_weight
    from castorlab.castor.tire import Tire as _Tire
    from castorlab.castor.weight import swivel_inertia as _inertia

    heavy = _Castor.preset("reference-treadmill", with_mass=True)
    plain = heavy.replace(mass=type(heavy.mass)())
    tire = _Tire.preset("solid-castor").replace(relaxation_length=0.08)
    a = towed_castor_stability(heavy, 1.0, normal_force=50.0, tire=tire, swivel_inertia=None)
    b = towed_castor_stability(heavy, 1.0, normal_force=50.0, tire=tire, swivel_inertia=_inertia(heavy))
    np.testing.assert_array_equal(a.eigenvalues, b.eigenvalues)
    c = towed_castor_stability(plain, 1.0, normal_force=50.0, tire=tire, swivel_inertia=_inertia(heavy))
    assert abs(float(a.swivel) - float(c.swivel)) > 1e-3  # the weight's moment about the canted axis
    # a vertical axis: the weight has no moment, the mass only its inertia
    v_heavy, v_plain = heavy.replace(cant=0.0), plain.replace(cant=0.0)
    np.testing.assert_allclose(
        towed_castor_stability(v_heavy, 1.0, normal_force=50.0, tire=tire, swivel_inertia=None).eigenvalues,
        towed_castor_stability(v_plain, 1.0, normal_force=50.0, tire=tire, swivel_inertia=_inertia(heavy)).eigenvalues,
        rtol=1e-12,
    )
    # heavier loads drown the weight: back to the massless steady swivel
    far = steady_swivel_with_weight(heavy, tire, 1e6)[0]
    assert float(far) == pytest.approx(float(steady_swivel_with_weight(plain, tire, 1e6)[0]), abs=1e-6)
    with pytest.raises(Exception, match="swivel_inertia"):
        towed_castor_stability(plain, 1.0, normal_force=50.0, tire=tire, swivel_inertia=None)


def test_coulomb_swivel_friction_takes_energy_out():
    """The energy balance of a run with Coulomb swivel friction, the friction's power written here.

    d/dt (I w^2/2 + U(a)) = -c w^2 - F_c w tanh(w / w_0) - F_t V t_x - F_t |v.l| a for a vertical axis
    without rolling resistance or camber; a friction that pushed along the rate would add energy.
    """
    from castorlab.castor.balance import FRICTION_SMOOTHING

    tire = SOFT.replace(camber_coefficient=0.0, pneumatic_trail=0.0)
    speed, damping, friction = 0.6, 0.002, 0.02
    run = simulate_towed_castor(
        VERTICAL,
        speed,
        normal_force=LOAD,
        tire=tire,
        swivel_inertia=INERTIA,
        swivel_damping=damping,
        swivel_friction=friction,
        kick=0.3,
        duration=0.6,
        sample_rate=20000,
    )
    w, a, swivel = run.swivel_rate, run.slip_angle, run.swivel
    energy = 0.5 * INERTIA * w**2 + _tire_energy(tire, a)
    force = tire.lateral_force(a, 0.0, LOAD)
    # vertical axis, trail e: t_x = sin(swivel), |v.l| = |V cos(swivel)|
    losses = damping * w**2 + force * speed * np.sin(swivel) + force * np.abs(speed * np.cos(swivel)) * a
    rubbing = friction * w * np.tanh(w / FRICTION_SMOOTHING)
    step = np.diff(run.time)
    worked = np.concatenate([[0.0], np.cumsum(0.5 * step * ((losses + rubbing)[1:] + (losses + rubbing)[:-1]))])
    rubbed = np.concatenate([[0.0], np.cumsum(0.5 * step * (rubbing[1:] + rubbing[:-1]))])
    assert rubbed[-1] > 0.2 * (energy[0] - energy[-1])  # the friction matters in this run
    assert energy[0] - energy == pytest.approx(worked, abs=2e-3 * rubbed[-1])
