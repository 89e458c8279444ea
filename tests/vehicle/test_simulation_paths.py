"""The simulation's rates evaluated two ways (compiled floats for one run, arrays for a batch) agree.

Both evaluate :func:`castorlab.vehicle.dynamics.rates`, the one formulation; the compiled path is
generated from it by :mod:`castorlab.trace`. Independent checks of the physics are elsewhere
(tests/vehicle/test_simulate.py: the balance by hand, the energy; test_balance.py).
"""

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from castorlab.castor.design import PRESET_MASSES
from castorlab.castor.mass import CastorMass
from castorlab.errors import UndefinedStateError
from castorlab.vehicle import simulate as sim
from castorlab.vehicle.caregiver import Caregiver
from castorlab.vehicle.dynamics import batch_rates
from castorlab.vehicle.maneuver import Maneuver
from castorlab.vehicle.model import Vehicle

POC = Vehicle.preset("proof-of-concept-3-wheel")
FOUR = Vehicle.preset("conventional-4-wheel")
MASS = CastorMass(**PRESET_MASSES["reference-treadmill"][0])


def _model(chair, maneuver=Maneuver(), caregiver=Caregiver(), swivel=(None, 0.0, 0.0), batch=False):
    return sim._Model(
        chair, maneuver, "side-bar" if chair is not FOUR else "rear-left", caregiver, swivel=swivel, batch=batch
    )


def _state(model, heading, speed, yaw_rate, swivels):
    state = np.concatenate([model.initial_state(0.3), np.zeros(6)])
    state[2], state[3], state[4] = heading, speed, yaw_rate
    state[5 : 5 + model.n] = swivels
    return state


@settings(max_examples=60, deadline=None)
@given(
    st.sampled_from(["three", "four"]),
    st.floats(-0.2, 0.2),
    st.floats(-0.1, 0.1),
    st.floats(-0.05, 0.05),
    st.floats(-3.0, 3.0),
    st.floats(0.0, 2.0),
    st.floats(-1.0, 1.0),
    st.floats(-3.0, 3.0),
    st.floats(-3.0, 3.0),
    st.booleans(),
    st.booleans(),
    st.booleans(),
    st.floats(0.0, 8.0),
)
def test_compiled_rates_equal_the_rates_on_arrays(
    layout, cant, rake, bank, heading, speed, yaw_rate, d0, d1, second_order, constant, heavy, time
):
    """Same state, same rate (motion and every energy accumulator) to 1e-12, for three and four
    wheels, tilted axes, slopes, both push models, with and without castor mass and swivel inertia."""
    chair = POC if layout == "three" else FOUR
    chair = chair.with_castor(0, cant=cant, rake=rake, bank=bank, **({"mass": MASS} if heavy else {}))
    caregiver = Caregiver(
        push="constant" if constant else "speed",
        force=7.0,
        heading_gain=5.0,
        heading_damping=2.0,
        push_direction=0.05,
        push_vertical=-3.0,
    )
    swivel = ([5e-3] * chair_n(chair), 0.01, 0.03) if second_order else (None, 0.0, 0.0)
    try:
        model = _model(chair, Maneuver(grade=0.03, cross_slope=-0.02, speed=1.1), caregiver, swivel)
    except UndefinedStateError:  # this chair tips in the steady push the caregiver model starts from
        assume(False)
    state = _state(model, heading, speed, yaw_rate, [d0, d1][: model.n])
    compiled = model.rhs(time, state)
    arrays = model.rhs(time, state[:, None])[:, 0]
    assert compiled == pytest.approx(arrays, rel=1e-12, abs=1e-12)


def chair_n(chair):
    return len(chair.castors)


def test_the_compiled_rates_react_to_the_parameters():
    """A guard that can fail: the compiled rates react to a parameter the way the array ones do
    (a heavier chair accelerates less), so the equality above is not an identity of constants."""
    model = _model(POC)
    heavy = _model(POC.replace(mass=2 * POC.mass))
    state = _state(model, 0.1, 0.5, 0.05, [0.2])
    assert heavy.rhs(0.0, state)[3] != pytest.approx(model.rhs(0.0, state)[3], rel=1e-3)
    assert heavy.rhs(0.0, state) == pytest.approx(heavy.rhs(0.0, state[:, None])[:, 0], rel=1e-12, abs=1e-12)


@pytest.mark.parametrize("second_order", [False, True])
def test_a_batch_on_arrays_equals_its_runs_compiled(second_order):
    """The batch's rates, run by run, against each run's compiled rates, on different vehicles."""
    rng = np.random.default_rng(3)
    size = 12
    cants, rakes, masses = rng.uniform(-0.15, 0.15, size), rng.uniform(-0.05, 0.05, size), rng.uniform(60, 120, size)
    gains, inertias = rng.uniform(20.0, 80.0, size), rng.uniform(1e-4, 3e-3, size)
    swivel = (inertias, 0.02, [0.0, 0.04]) if second_order else (None, 0.0, 0.0)
    chair = FOUR.with_castor(0, cant=cants, rake=rakes).replace(mass=masses)
    model = sim._Model(
        chair, Maneuver(grade=0.02), "rear-left", Caregiver(speed_gain=gains, ramp_time=3.0), swivel=swivel, batch=True
    )
    state = np.vstack([model.initial_state(rng.uniform(0.0, 1.0, size)), np.zeros((6, size))])
    state[2], state[4] = rng.uniform(-1, 1, size), rng.uniform(-0.5, 0.5, size)
    state[5 : 5 + model.n] = rng.uniform(-2.0, 2.0, (model.n, size))
    t = rng.uniform(0.0, 6.0, size)
    batch = model.rhs(t, state)
    for i in range(size):
        one_chair = FOUR.with_castor(0, cant=float(cants[i]), rake=float(rakes[i])).replace(mass=float(masses[i]))
        one_swivel = (float(inertias[i]), 0.02, [0.0, 0.04]) if second_order else (None, 0.0, 0.0)
        one = sim._Model(
            one_chair,
            Maneuver(grade=0.02),
            "rear-left",
            Caregiver(speed_gain=float(gains[i]), ramp_time=3.0),
            swivel=one_swivel,
        )
        one.initial_state(float(model.values["start_speed"][i]))
        assert one.rhs(float(t[i]), state[:, i]) == pytest.approx(batch[:, i], rel=1e-11, abs=1e-11)
    # the batch's compiled rates (the parameters that vary as inputs, the rest folded) are the same numbers
    compiled = batch_rates(model.chair, model.params)
    if second_order:
        assert compiled is not None
    if compiled is not None:
        np.testing.assert_array_equal(compiled(np.arange(size))(t, state), batch)
        some = np.array([1, 4, 7])
        np.testing.assert_array_equal(compiled(some)(t[some], state[:, some]), batch[:, some])


def test_a_batch_run_on_compiled_rates_equals_one_on_evaluated_rates():
    """A batch of 60 s start-ups integrated on its compiled rates and on the evaluated ones: the same runs."""
    rng = np.random.default_rng(5)
    chair = POC.with_castor(0, cant=rng.uniform(0.0, 0.12, 6)).replace(mass=rng.uniform(45.0, 75.0, 6))
    caregiver = Caregiver(speed_gain=rng.uniform(30.0, 90.0, 6), ramp_time=3.0)
    compiled = sim.simulate(chair, caregiver=caregiver, duration=20.0)
    evaluated = sim._simulate(chair, caregiver=caregiver, duration=20.0, compiled=False)
    for name in ("heading", "speed", "swivel", "free_moment", "normal_force"):
        np.testing.assert_array_equal(getattr(compiled, name), getattr(evaluated, name), err_msg=name)


@pytest.mark.parametrize("chair, handle", [(POC, "side-bar"), (FOUR, "rear-left")])
def test_a_run_on_compiled_rates_equals_one_on_arrays(chair, handle):
    """A 60 s start-up from rest with LSODA on either evaluation gives the same trajectory to the
    integration's tolerance (the two differ by rounding, which the adaptive steps amplify)."""
    arrays = sim._simulate(chair, handle=handle, compiled=False)
    compiled = sim.simulate(chair, handle=handle)
    for name in (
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
    ):
        scale = 1.0 + np.max(np.abs(getattr(arrays, name)))
        assert np.max(np.abs(getattr(compiled, name) - getattr(arrays, name))) < 1e-4 * scale, name
