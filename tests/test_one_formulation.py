"""One formulation: a change in the castor's frames reaches every path that evaluates the physics.

The castor's frames (:func:`castorlab.castor.frames.castor_frames`) are computed in one place, and the
loads (one state in floats, blocks of arrays, each evaluated or compiled), the steady balance, the simulation's rates (compiled
to straight-line floats from the same functions) and the linearization all evaluate them. Patching the
axis frame (the cant taken 1 % larger) must change every one of them; a path with a copy of its own
would keep its old numbers.
"""

import numpy as np

from castorlab import Castor
from castorlab.castor import frames as frames_module
from castorlab.castor import loads as loads_module
from castorlab.trace import clear_caches
from castorlab.vehicle import simulate as sim
from castorlab.vehicle.maneuver import Maneuver
from castorlab.vehicle.model import Vehicle
from castorlab.vehicle.stability import linearize
from castorlab.vehicle.steady import steady_state

CHAIR = Vehicle.preset("proof-of-concept-3-wheel")
CASTOR = Castor.preset("reference-treadmill")


def _every_path():
    swivel = np.linspace(-np.pi, np.pi, 1000)
    many = np.linspace(-np.pi, np.pi, 100_000)  # blocks of the array path
    model = sim._Model(CHAIR, sim.STRAIGHT, "side-bar", sim.Caregiver())
    state = np.concatenate([model.initial_state(0.0), np.zeros(6)])
    state[3], state[4], state[5] = 0.6, 0.05, -0.4
    fresh = {
        "loads, one state": float(CASTOR.loads(0.3, 60.0, 0.025).lateral_force),
        "loads, 1e3 states": CASTOR.loads(swivel, 60.0, 0.025).moment_on_vehicle.copy(),
    }
    for _ in range(loads_module.COMPILE_AFTER):  # a design asked for again runs compiled
        CASTOR.loads(0.3, 60.0, 0.025), CASTOR.loads(swivel, 60.0, 0.025)
    assert loads_module.kernel(CASTOR._values, False, 0.025, 1) is not None
    return {
        **fresh,
        "loads, one state (compiled)": float(CASTOR.loads(0.3, 60.0, 0.025).lateral_force),
        "loads, 1e3 states (compiled)": CASTOR.loads(swivel, 60.0, 0.025).moment_on_vehicle.copy(),
        "loads, 1e5 states in blocks": CASTOR.loads(many, 60.0, 0.025).lateral_force.copy(),
        "steady_state": float(steady_state(CHAIR, Maneuver(turn_radius=2.0)).free_moment),
        "simulation rates (compiled)": model.rhs(1.0, state).copy(),
        "simulation rates (arrays)": model.rhs(1.0, state[:, None])[:, 0].copy(),
        "linearization": linearize(CHAIR, Maneuver(speed=0.83)).eigenvalues.copy(),
    }


def test_a_change_in_the_formulation_reaches_every_path(monkeypatch):
    before = _every_path()
    original = frames_module.axis_frame

    def changed(xp, cant, rake):
        return original(xp, cant * 1.01, rake)

    monkeypatch.setattr(frames_module, "axis_frame", changed)
    clear_caches()  # compiled code is kept per design, as the code was
    after = _every_path()
    for name, value in before.items():
        difference = np.max(np.abs(np.asarray(after[name]) - np.asarray(value)))
        assert difference > 1e-6 * (1.0 + np.max(np.abs(value))), name
    monkeypatch.undo()
    clear_caches()
    again = _every_path()
    for name, value in before.items():  # and nothing was cached across the change
        assert np.array_equal(np.asarray(again[name]), np.asarray(value)), name
