"""The kick-test fit against a towed castor written here from scratch (no castorlab dynamics imported)."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from castorlab import Castor
from castorlab.castor.tire import Tire
from castorlab.castor.tire_fit import fit_towed_castor
from castorlab.errors import ParameterError, ParameterTypeError

VERTICAL = Castor.preset("reference-treadmill-vertical")  # trail 50 mm
TRUE = dict(cornering=6.0, relaxation=0.05, damping=0.02)
INERTIA, LOAD, MU = 0.0025, 60.0, 0.8
BASE = Tire(camber_coefficient=0.0, pneumatic_trail=0.0, friction_coefficient=MU)


def towed_run(
    speed,
    *,
    cornering,
    relaxation,
    damping,
    trail=0.05,
    kick=0.05,
    duration=3.0,
    sample_rate=400.0,
    noise=2e-4,
    seed=0,
    offset=0.0,
):
    """A vertical-axis castor towed at ``speed``: swivel d, rate w, lagged slip a, a tire that saturates.

    The contact point trails the axis by ``trail``; its velocity across the wheel is V sin d + trail w and
    along it V cos d; the tire force L tanh(C a / L) at the trail turns the fork back.
    """
    limit, stiffness = MU * LOAD, cornering * LOAD

    def rhs(_t, y):
        d, w, a = y
        force = limit * np.tanh(stiffness * a / limit)
        return [
            w,
            (trail * force - damping * w) / INERTIA,
            (-(speed * np.sin(d) + trail * w) - abs(speed * np.cos(d)) * a) / relaxation,
        ]

    time = np.arange(0.0, duration, 1.0 / sample_rate)
    solution = solve_ivp(rhs, (0.0, time[-1]), [kick, 0.0, 0.0], t_eval=time, rtol=1e-10, atol=1e-12, method="LSODA")
    rng = np.random.default_rng(seed)
    return {"speed": speed, "time": time, "swivel": solution.y[0] + offset + noise * rng.standard_normal(time.size)}


def _runs(seed=0, speeds=(0.3, 0.6, 1.2, 2.4), **changes):
    values = {**TRUE, **changes}
    return [towed_run(v, seed=10 * seed + i, offset=0.01 * i, **values) for i, v in enumerate(speeds)]


def _fit(runs, **kw):
    return fit_towed_castor(runs, castor=VERTICAL, normal_force=LOAD, swivel_inertia=INERTIA, tire=BASE, **kw)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_fit_recovers_an_independent_towed_castor(seed):
    fit = _fit(_runs(seed))
    assert fit.cornering_coefficient == pytest.approx(TRUE["cornering"], rel=0.05)
    assert fit.relaxation_length == pytest.approx(TRUE["relaxation"], rel=0.05)
    assert fit.swivel_damping == pytest.approx(TRUE["damping"], rel=0.10)
    # the uncertainties are honest: each error within four of its standard uncertainties
    for value, std, true in (
        (fit.cornering_coefficient, fit.cornering_coefficient_std, TRUE["cornering"]),
        (fit.relaxation_length, fit.relaxation_length_std, TRUE["relaxation"]),
        (fit.swivel_damping, fit.swivel_damping_std, TRUE["damping"]),
    ):
        assert std > 0 and abs(value - true) < 4 * std + 0.01 * true
    assert fit.noise == pytest.approx(2e-4, rel=0.1)
    assert [r.residual for r in fit.runs] == pytest.approx([2e-4] * 4, rel=0.15)
    # the 0.05 rad kick is beyond the linear range: each record is used from where the swing is small
    assert all(r.start > 0 for r in fit.runs)
    assert fit.tire.cornering_coefficient == fit.cornering_coefficient
    assert fit.tire.relaxation_length == fit.relaxation_length
    assert fit.tire.friction_coefficient == MU


def test_a_fitted_tire_works_where_a_tire_does():
    from castorlab.castor.shimmy import towed_castor_stability
    from castorlab.castor.shimmy_margin import towed_shimmy_margin
    from castorlab.vehicle.model import Vehicle
    from castorlab.vehicle.shimmy import chair_shimmy

    fit = _fit(_runs(0, speeds=(0.3, 1.2), duration=2.0))
    assert isinstance(fit.tire, Tire)
    direct = towed_castor_stability(
        VERTICAL, 1.0, normal_force=LOAD, tire=fit.tire, swivel_inertia=INERTIA, swivel_damping=fit.swivel_damping
    )
    same = towed_castor_stability(
        VERTICAL,
        1.0,
        normal_force=LOAD,
        swivel_inertia=INERTIA,
        swivel_damping=fit.swivel_damping,
        tire=BASE.replace(cornering_coefficient=fit.cornering_coefficient, relaxation_length=fit.relaxation_length),
    )
    np.testing.assert_array_equal(direct.eigenvalues, same.eigenvalues)
    margin = towed_shimmy_margin(VERTICAL, normal_force=LOAD, tire=fit.tire, swivel_inertia=INERTIA)
    assert float(margin.max_relaxation_length) == pytest.approx(0.05, rel=1e-9)
    assert (
        chair_shimmy(
            Vehicle.preset("proof-of-concept-3-wheel"), [0.5, 1.0], tire=fit.tire, swivel_inertia=INERTIA
        ).eigenvalues.shape[0]
        == 2
    )
    assert fit.tire.replace(pneumatic_trail=0.002).relaxation_length == fit.relaxation_length
    assert "kick test" in repr(fit.tire)


def test_a_canted_castor_is_fitted_with_its_own_geometry():
    from castorlab.castor.shimmy import simulate_towed_castor

    canted = Castor.preset("reference-treadmill").replace(cant=0.1)
    tire = Tire.preset("solid-castor").replace(cornering_coefficient=6.0, relaxation_length=0.05)
    runs = []
    for i, speed in enumerate((0.3, 0.8, 2.0)):
        run = simulate_towed_castor(
            canted,
            speed,
            normal_force=LOAD,
            tire=tire,
            swivel_inertia=INERTIA,
            swivel_damping=0.02,
            rolling_resistance=0.02,
            kick=0.015,
            duration=2.5,
            sample_rate=400,
        )
        noise = np.random.default_rng(i).standard_normal(run.time.size) * 1e-4
        runs.append({"speed": speed, "time": run.time, "swivel": run.swivel + noise})
    fit = fit_towed_castor(
        runs, castor=canted, normal_force=LOAD, swivel_inertia=INERTIA, tire=tire, rolling_resistance=0.02
    )
    assert fit.cornering_coefficient == pytest.approx(6.0, rel=0.02)
    assert fit.relaxation_length == pytest.approx(0.05, rel=0.02)
    assert fit.swivel_damping == pytest.approx(0.02, rel=0.05)


def test_one_speed_cannot_determine_the_tire():
    runs = _runs(0, speeds=(1.0,))
    with pytest.raises(ParameterError, match="two or more speeds"):
        _fit(runs)
    with pytest.raises(ParameterError, match="two or more speeds"):
        _fit(runs + [dict(runs[0], swivel=runs[0]["swivel"] * 0.5)])  # another kick, the same speed


def test_a_record_that_does_not_decay_is_refused():
    # a long relaxation length and no damping: this castor shimmies at 1.5 m/s, its swing grows
    growing = towed_run(1.5, cornering=6.0, relaxation=0.12, damping=0.0, kick=0.01, duration=1.0)
    with pytest.raises(ParameterError, match=r"runs\[1\] swivel: no decay"):
        _fit([_runs(0, speeds=(0.3,))[0], growing])
    flat = dict(growing, swivel=np.zeros(growing["time"].size))
    with pytest.raises(ParameterError, match="the record is flat"):
        _fit([_runs(0, speeds=(0.3,))[0], flat])


def test_a_clipped_signal_is_refused():
    runs = _runs(0, speeds=(0.3, 1.2))
    runs[1] = dict(runs[1], swivel=np.clip(runs[1]["swivel"], -0.03, 0.03), id="kick B")
    with pytest.raises(ParameterError, match=r"runs\[1\] \('kick B'\) swivel: the signal is clipped"):
        _fit(runs)


def test_noise_that_hides_a_parameter_is_said():
    # a stiff, short tire damps the swivel by itself: 0.003 N m s/rad under this noise is not measurable
    runs = _runs(0, speeds=(0.5, 1.0), cornering=10.0, relaxation=0.015, damping=0.003, noise=5e-4, duration=1.5)
    with pytest.raises(ParameterError, match=r"runs: they cannot determine the [a-z ]+ \(.* \+- "):
        _fit(runs)
    noisy = _runs(0, speeds=(0.5, 1.0), noise=5e-3, duration=1.0)
    with pytest.raises(ParameterError, match="runs: they cannot determine the "):
        _fit(noisy)


@pytest.mark.parametrize(
    "runs, error, match",
    [
        ("a.csv", ParameterTypeError, "runs: expected a sequence"),
        ([{"speed": 1.0, "time": [0, 1], "swivel": [0, 1], "rate": 1}], ParameterError, "unknown key 'rate'"),
        ([{"speed": 1.0, "time": np.arange(30.0)}], ParameterError, "missing key 'swivel'"),
        ([{"speed": -1.0, "time": np.arange(30.0), "swivel": np.zeros(30)}], ParameterError, "speed"),
        ([{"speed": 1.0, "time": np.arange(10.0), "swivel": np.arange(10.0) % 2}], ParameterError, "at least 20"),
        ([{"speed": 1.0, "time": -np.arange(30.0), "swivel": np.arange(30.0) % 2}], ParameterError, "must increase"),
    ],
)
def test_bad_runs_are_named(runs, error, match):
    with pytest.raises(error, match=match):
        _fit(runs)


def test_the_sentence_gives_the_uncertainties():
    fit = _fit(_runs(0, speeds=(0.3, 1.2), duration=2.0))
    words = fit.sentence()
    assert words.startswith("cornering coefficient ") and " +- " in words and "(2 runs" in words
    assert math.isfinite(fit.correlation[0, 1]) and abs(fit.correlation[0, 1]) <= 1
