"""Time-domain simulation of a vehicle pushed by a caregiver (spec section 8).

The vehicle is a planar rigid body on its rear axle, which rolls without
slipping sideways (a non-holonomic constraint: the axle midpoint moves along
b1). The state is ``[X, Y, heading, speed, yaw_rate, swivel_1 .. swivel_n]``
(world position of the axle midpoint, heading from the world X axis, forward
speed, yaw rate, and each castor's swivel angle). Each massless castor obeys
its no-lateral-slip swivel rate (:mod:`castorlab.castor.swivel`) and puts its full
quasi-static loads on the vehicle at every instant (:mod:`castorlab.castor.loads`).

At every instant the chair's equations (:mod:`castorlab.vehicle.equations`, the same that
:func:`castorlab.vehicle.steady.steady_state` solves) give the forward and yaw accelerations, the
rear axle's lateral reaction and the normal forces, with the push and the free moment given by the
caregiver model (:class:`~castorlab.vehicle.caregiver.Caregiver`). Rolling resistance acts against
each wheel's rolling speed, smoothed as ``tanh(speed / ROLLING_SMOOTHING)``
(:data:`castorlab.vehicle.dynamics.ROLLING_SMOOTHING`) so that starting from rest is smooth; that
smoothing is the only difference from the steady balance.

The state's rate is :func:`castorlab.vehicle.dynamics.rates`: the chair's equations
(:mod:`castorlab.vehicle.equations`) with the caregiver's law. One run integrates with LSODA on
that function compiled to straight-line float code (:mod:`castorlab.trace`); array-valued
parameters (vehicle fields, caregiver gains, maneuver, handle, initial state, swivel properties)
make a **batch**: all runs integrate together, the same function on arrays over the batch, each
run with its own adaptive Dormand-Prince steps (:mod:`castorlab.vehicle._batch`, the steps of
SciPy's ``RK45``). The run comes back as a :class:`~castorlab.vehicle.trajectory.Trajectory`.

A castor with mass properties (``castor.mass``) is a body of its own: its weight and inertia
enter its balance about the swivel axis (so the ground's lateral force changes with the
accelerations) and the chair's through the joint. ``swivel_inertia``, ``swivel_damping`` and
``swivel_friction`` (the names of :func:`castorlab.castor.shimmy.towed_castor_stability`) add a
rotor about the swivel axis and the bearing's losses; the tire still does not slip, so the swivel
stays kinematically constrained.
"""

from __future__ import annotations

import copy
import functools
from typing import Any

import numpy as np

from ..bounds import check_bounded
from ..castor.design import DESIGN_NAMES, Castor
from ..constants import MAX_SPEED
from ..errors import ParameterError
from ..numbers import ARRAYS
from ..solver_guard import guard_rates, solve_ivp_guarded
from ..validation import check_array, check_at_most, check_caregiver, check_instance, check_simulation, check_size
from ._batch import integrate_batch
from .caregiver import _CAREGIVER_NUMBERS, Caregiver
from .chair import Chair, per_castor
from .dynamics import (
    ACCUMULATORS,
    Parameters,
    batch_rates,
    compiled_rates,
    flatten_chair,
    rates,
    state_size,
    take_chair,
)
from .lift_off import check_on_undefined
from .maneuver import STRAIGHT, Maneuver
from .model import Handle, Vehicle
from .steady import steady_state
from .trajectory import Trajectory, _trajectory

__all__ = ["simulate", "RTOL", "ATOL"]

#: relative tolerance of solve_ivp in :func:`simulate`
RTOL = 1e-6
#: absolute tolerance of solve_ivp in :func:`simulate` (SI units of the state)
ATOL = 1e-9
#: J: absolute tolerance of the energy accumulators, so large that they never shorten a step (nothing
#: depends on them; they are integrated on the steps the motion needs)
ENERGY_ATOL = 1e3


def _check_maneuver(maneuver: Maneuver, batch: bool = False) -> None:
    if not isinstance(maneuver, Maneuver):
        raise ParameterError(f"maneuver: expected a Maneuver, got {type(maneuver).__name__}")
    if not batch:
        for name in ("turn_radius", "speed", "grade", "cross_slope"):
            if np.ndim(getattr(maneuver, name)):
                raise ParameterError(
                    f"maneuver {name}: the simulation takes a single value, "
                    f"got shape {np.shape(getattr(maneuver, name))}"
                )
    if not np.all(np.isinf(np.asarray(maneuver.turn_radius, dtype=float))) or maneuver.direction != "forward":
        raise ParameterError(
            f"maneuver = {maneuver.label!r}: the simulation follows straight forward pushing only "
            "(turn_radius inf, direction 'forward'); the caregiver model does not steer a turn or push backward"
        )


def _leaf_shapes(vehicle: Vehicle) -> list:
    """Shapes of every numeric field of ``vehicle`` (castor designs included)."""
    axle = vehicle.rear_axle
    shapes = [
        np.shape(vehicle.mass),
        np.shape(vehicle.yaw_inertia),
        *(np.shape(c) for c in vehicle.center_of_mass),
        *(
            np.shape(getattr(axle, k))
            for k in ("track_width", "wheel_radius", "rolling_resistance", "vertical_stiffness")
        ),
    ]
    for mount in vehicle.castors:
        shapes += [
            mount.castor.shape,
            *(np.shape(getattr(mount, k)) for k in ("x", "y", "rolling_resistance", "vertical_stiffness")),
        ]
        shapes += [np.shape(getattr(mount.castor.mass, k)) for k in mount.castor.mass.as_dict()]
    return shapes


def _checked_swivel(swivel, n: int) -> tuple:
    """The swivel inertia (None or values), damping and friction, each one per castor, checked."""
    out = []
    for (name, _kind), value in zip(
        (("swivel_inertia", "inertia"), ("swivel_damping", "damping"), ("swivel_friction", "moment")), swivel
    ):
        values = per_castor(name, value, n)
        checked = [
            None if v is None else check_bounded(name if len(values) == 1 else f"{name}[{i}]", v, name, zero=True)
            for i, v in enumerate(values)
        ]
        out.append(checked)
    return tuple(out)


class _Model:
    """A pushed chair ready to integrate: its equations' data and the caregiver's numbers.

    A single run keeps floats and a compiled rate; a batch keeps flat arrays over its ``size``
    runs, and :meth:`take` picks runs out of it.
    """

    def __init__(
        self,
        vehicle: Vehicle,
        maneuver: Maneuver,
        handle,
        caregiver: Caregiver,
        free_moment_offset: float = 0.0,
        *,
        swivel=(None, 0.0, 0.0),
        batch: bool = False,
        extra_shapes=(),
        on_undefined: str = "raise",
        tire=None,
    ):
        _check_maneuver(maneuver, batch)
        if not isinstance(caregiver, Caregiver):
            raise ParameterError(f"caregiver: expected a Caregiver, got {type(caregiver).__name__}")
        handle = vehicle.handle(handle)
        n = len(vehicle.castors)
        inertia, damping, friction = _checked_swivel(swivel, n)
        shapes = [
            *_leaf_shapes(vehicle),
            caregiver.shape,
            np.shape(free_moment_offset),
            *(np.shape(getattr(maneuver, k)) for k in ("speed", "grade", "cross_slope")),
            *(np.shape(getattr(handle, k)) for k in ("x", "y", "z")),
            *(np.shape(x) for x in (*inertia, *damping, *friction) if x is not None),
            *extra_shapes,
        ]
        try:
            shape = np.broadcast_shapes(*shapes)
        except ValueError:
            raise ParameterError(
                "simulate: the array parameters do not broadcast to one batch shape (their "
                f"shapes: {sorted(set(s for s in shapes if s))})"
            ) from None
        if not batch:
            for mount in vehicle.castors:
                if mount.castor.shape != ():
                    raise ParameterError("simulate takes one design per castor; this vehicle holds a design sweep")
            for name, value in (("mass", vehicle.mass), ("yaw_inertia", vehicle.yaw_inertia)):
                if np.ndim(value):
                    raise ParameterError(f"simulate takes a single vehicle; {name} is an array")
            if shape != ():
                raise ParameterError(f"this analysis takes a single run; its parameters have shape {shape}")
        self.shape, self.size, self.batch = shape, int(np.prod(shape, dtype=int)), batch
        self.vehicle, self.caregiver, self.maneuver, self.handle = vehicle, caregiver, maneuver, handle
        # the wheel layout is checked once here
        steady_state(vehicle, Maneuver(), handle=handle)
        feedforward: float | np.ndarray = 0.0
        if caregiver.push == "speed":
            steady = steady_state(
                vehicle,
                maneuver,
                handle=handle,
                push_direction=caregiver.push_direction,
                on_undefined="nan" if batch and on_undefined == "nan" else "raise",
            )
            feedforward = steady.push_force
        values = dict(
            hx=handle.x,
            hy=handle.y,
            hz=handle.z,
            target_speed=maneuver.speed,
            slope0=np.sin(maneuver.grade),
            slope1=np.sin(maneuver.cross_slope),
            feedforward=feedforward,
            free_moment_offset=free_moment_offset,
            start_speed=0.0,
            **{k: getattr(caregiver, k) for k in _CAREGIVER_NUMBERS},
        )
        self.speed_mode = caregiver.push == "speed"
        chair = Chair.of(
            vehicle,
            floats=not batch,
            ndim=len(shape),
            tire=tire,
            swivel_inertia=inertia,
            swivel_damping=damping,
            swivel_friction=friction,
        )
        if batch:
            self.chair = flatten_chair(chair, shape)
            self.values: dict[str, Any] = {
                k: np.broadcast_to(np.asarray(v, dtype=float), shape).reshape(-1).copy() for k, v in values.items()
            }
        else:
            self.chair = chair
            self.values = {k: float(v) for k, v in values.items()}
        self.n = n
        self._compiled = None

    @property
    def params(self) -> Parameters:
        """The caregiver's and the maneuver's numbers (:class:`~castorlab.vehicle.dynamics.Parameters`)."""
        return Parameters(**self.values, speed_mode=self.speed_mode)

    @property
    def moving(self) -> int:
        """Components of the motion's state (a count)."""
        return state_size(self.chair)

    def take(self, index: np.ndarray) -> _Model:
        """The runs ``index`` of a batch (flat indices), as a batch model of their own."""
        other = copy.copy(self)
        other.chair = take_chair(self.chair, index)
        other.values = {k: v[index] for k, v in self.values.items()}
        other.size = len(index)
        return other

    def rhs(self, t, state):
        """The rate of one state (1-D; compiled floats for a single run) or of states (n_state, k) on arrays."""
        state = np.asarray(state, dtype=float)
        if state.ndim == 1 and not self.batch:
            if self._compiled is None:
                self._compiled = compiled_rates(self.chair, self.params)
            return self._compiled(t, state)
        with np.errstate(divide="ignore", invalid="ignore"):
            out = rates(ARRAYS, self.chair, self.params, t, list(state))
        return np.stack(np.broadcast_arrays(*out, np.empty(state.shape[1:]))[:-1])

    def jacobian(self, t, state, step: float = 1e-6) -> np.ndarray:
        """Central-difference Jacobian of the motion's rates at one state (one evaluation on arrays)."""
        state = np.asarray(state, dtype=float)
        moving = self.moving
        columns = np.repeat(state[:, None], 2 * moving, axis=1)
        index = np.arange(moving)
        columns[index, 2 * index] += step
        columns[index, 2 * index + 1] -= step
        derivative = self.rhs(t, columns)[:moving]
        return (derivative[:, 0::2] - derivative[:, 1::2]) / (2 * step)

    def evaluate(self, states: np.ndarray, time):
        """The solved equations at states (n_state, k) and times, on arrays: ``(rates, balance, singular)``."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return rates(ARRAYS, self.chair, self.params, time, list(states), outputs=True)

    def initial_state(self, speed=0.0) -> np.ndarray:
        """The start state ``[0, 0, 0, speed, 0, neutral swivels]`` (a column per run for a batch)."""
        self._compiled = None
        if not self.batch:
            self.values["start_speed"] = float(speed)
            neutral = [_neutral_swivel(m.castor) for m in self.vehicle.castors]
            return np.array([0.0, 0.0, 0.0, float(speed), 0.0, *neutral])
        self.values["start_speed"] = np.broadcast_to(np.asarray(speed, dtype=float), self.shape).reshape(-1).copy()
        state = np.zeros((5 + self.n, self.size))
        state[3] = self.values["start_speed"]
        for i, mount in enumerate(self.vehicle.castors):
            state[5 + i] = np.broadcast_to(mount.castor.height_range().neutral_swivel, self.shape).reshape(-1)
        return state


@functools.lru_cache(maxsize=256)
def _neutral_swivel_of(design: tuple) -> float:
    return float(Castor(**dict(zip(DESIGN_NAMES, design))).height_range().neutral_swivel)


def _neutral_swivel(castor) -> float:
    return _neutral_swivel_of(tuple(float(getattr(castor, name)) for name in DESIGN_NAMES))


def simulate(
    vehicle: Vehicle,
    maneuver: Maneuver = STRAIGHT,
    *,
    handle="side-bar",
    caregiver: Caregiver = Caregiver(),
    duration: float = 60.0,
    sample_rate: float = 20.0,
    initial_speed=0.0,
    initial_yaw_rate=0.0,
    initial_swivel=None,
    method: str | None = None,
    swivel_inertia=None,
    swivel_damping=0.0,
    swivel_friction=0.0,
    on_undefined: str = "raise",
) -> Trajectory:
    """Simulate the vehicle pushed by ``caregiver`` from rest: one run, or a batch of runs at once.

    **A batch**: every numeric parameter may be an array (vehicle fields such as ``mass``,
    ``center_of_mass`` or a castor's ``cant``, the caregiver's gains and forces, the maneuver's
    speed and slopes, the handle's position, the initial state, the swivel properties); they
    broadcast like NumPy to the batch's shape and the runs integrate together, one vectorized
    right-hand side over the batch, each run with its own adaptive steps (Dormand-Prince 5(4),
    the steps of ``solve_ivp(method="RK45")`` for that run alone). Every field of the
    :class:`Trajectory` then has the batch's shape in front (``run.speed[i, -1]``),
    :meth:`Trajectory.effort` gives arrays, :meth:`Trajectory.member` one run. A thousand 60 s
    runs take a few seconds. Example (a start-up study over push gains and handle heights)::

        care = Caregiver(speed_gain=np.array([20.0, 60.0])[:, None], heading_gain=20.0, heading_damping=10.0)
        runs = simulate(chair, caregiver=care, handle=Handle("bar", 0.0, -0.4, z=np.array([0.8, 1.0, 1.2])),
                        duration=20.0)
        runs.shape                          # (2, 3)
        runs.effort(5.0).rms_free_moment    # (2, 3) N m

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle; array-valued fields make a batch. Castors with mass properties are bodies
        of their own (:mod:`castorlab.castor.body`).
    maneuver : Maneuver, optional
        Straight forward pushing (the simulation follows no turn); gives the target speed of
        a speed-holding caregiver and the slope (grade and cross slope, as seen at the start
        heading: the ground is fixed in the world, so they change as the vehicle turns).
        Default: level ground, 0.83 m/s.
    handle : str or Handle, optional
        Where the caregiver pushes (default ``"side-bar"``).
    caregiver : Caregiver, optional
        Push and free-moment model; default: hold the speed, no free moment.
    duration : float, s, optional
        Simulated time (default 60).
    sample_rate : float, Hz, optional
        Output samples per second (default 20).
    initial_speed : float or array_like, m/s, optional
        Start speed (default 0: from rest; at most :data:`~castorlab.constants.MAX_SPEED`).
    initial_yaw_rate : float or array_like, rad/s, optional
        Start yaw rate (default 0; at most ``MAX_SPEED`` per metre in magnitude).
    initial_swivel : array_like (n_castors,) or (n_castors, batch...), rad, optional
        Start swivel angles, one per castor (for a batch, a row per castor that broadcasts with
        the batch); default each castor's neutral (lowest-D) orientation.
    method : str, optional
        For one run a :func:`scipy.integrate.solve_ivp` method (default ``'LSODA'``, which
        switches to a stiff method when the castor's fast swivel relaxation would hold an
        explicit method back); a batch integrates with ``'RK45'`` steps (the default for a
        batch; nothing else is allowed). Tolerances :data:`RTOL`, :data:`ATOL`.
    swivel_inertia : None, float, array_like or list, kg m^2, optional
        Moment of inertia of each castor's fork and wheel about its swivel axis: one value for
        every castor (a float, or an array over the batch) or a list or tuple with one per castor,
        at least what the castor's mass properties give (the difference turns as a rotor about
        the axis); default None: the mass properties' (none for a massless castor).
    swivel_damping : float, array_like or list, N m s/rad, optional
        Viscous damping of each swivel bearing (default 0).
    swivel_friction : float, array_like or list, N m, optional
        Coulomb friction moment of each swivel bearing, smoothed as
        ``tanh(rate / castorlab.castor.balance.FRICTION_SMOOTHING)`` (default 0).
    on_undefined : {'raise', 'nan'}, optional
        A run in which a wheel lifts off: raise :class:`~castorlab.errors.UndefinedStateError`
        (default) or set its samples from the lift-off on to NaN and flag it in ``undefined``
        (so that one bad member does not stop a batch).

    Returns
    -------
    Trajectory
        Sampled states and forces (batch-shaped for a batch).
    """
    return _simulate(
        vehicle,
        maneuver,
        handle=handle,
        caregiver=caregiver,
        duration=duration,
        sample_rate=sample_rate,
        initial_speed=initial_speed,
        initial_yaw_rate=initial_yaw_rate,
        initial_swivel=initial_swivel,
        method=method,
        swivel=(swivel_inertia, swivel_damping, swivel_friction),
        on_undefined=on_undefined,
    )


def _simulate(
    vehicle,
    maneuver=STRAIGHT,
    *,
    handle="side-bar",
    caregiver=Caregiver(),
    duration=60.0,
    sample_rate=20.0,
    initial_speed=0.0,
    initial_yaw_rate=0.0,
    initial_swivel=None,
    method=None,
    swivel=(None, 0.0, 0.0),
    on_undefined="raise",
    compiled: bool = True,
) -> Trajectory:
    """:func:`simulate`; ``compiled=False`` integrates one run on the rates evaluated on arrays (for tests)."""
    check_instance("vehicle", vehicle, Vehicle), check_instance("caregiver", caregiver, Caregiver)
    check_instance("maneuver", maneuver, Maneuver)
    check_on_undefined(on_undefined)
    duration, sample_rate = check_simulation(duration, sample_rate, "LSODA" if method is None else method)
    check_caregiver(caregiver)
    initial_speed = check_at_most("initial_speed", initial_speed, MAX_SPEED, "speed", "nonnegative")
    initial_yaw_rate = check_at_most("initial_yaw_rate", initial_yaw_rate, MAX_SPEED, "rate", "finite")
    n = len(vehicle.castors)
    swivel_start = None
    if initial_swivel is not None:
        swivel_start = np.atleast_1d(check_array("initial_swivel", initial_swivel))
        if swivel_start.shape[:1] != (n,):
            raise ParameterError(f"initial_swivel: expected {n} angles, got shape {swivel_start.shape}")
    starts = [
        np.shape(initial_speed),
        np.shape(initial_yaw_rate),
        *(() if swivel_start is None else (swivel_start.shape[1:],)),
    ]
    shapes = [
        *_leaf_shapes(vehicle),
        caregiver.shape,
        *starts,
        *(np.shape(getattr(maneuver, k)) for k in ("speed", "grade", "cross_slope")),
        *(
            np.shape(x)
            for value in swivel
            for x in (value if isinstance(value, (list, tuple)) else [value])
            if x is not None
        ),
    ]
    if isinstance(handle, Handle):
        shapes += [np.shape(getattr(handle, k)) for k in ("x", "y", "z")]
    batch = any(s != () for s in shapes)
    model = _Model(
        vehicle, maneuver, handle, caregiver, swivel=swivel, batch=batch, extra_shapes=starts, on_undefined=on_undefined
    )
    samples = np.linspace(0.0, duration, int(round(duration * sample_rate)) + 1)
    check_size("simulate (runs x samples)", (*model.shape, samples.size))  # the samples of every run are kept
    atol = np.concatenate([np.full(model.moving, ATOL), np.full(len(ACCUMULATORS), ENERGY_ATOL)])
    if not batch:
        method = "LSODA" if method is None else method
        start = model.initial_state(float(initial_speed))
        start[4] = float(initial_yaw_rate)
        if swivel_start is not None:
            start[5:] = swivel_start
        start = np.concatenate([start, np.zeros(len(ACCUMULATORS))])  # energy accumulators
        fun = model.rhs if compiled else (lambda t, y: model.rhs(t, y[:, None])[:, 0])
        solution = solve_ivp_guarded(
            fun, (0.0, duration), start, what="simulate", method=method, t_eval=samples, rtol=RTOL, atol=atol
        )
        states, failed = solution.y[:, None, :], None
    else:
        if method not in (None, "RK45"):
            raise ParameterError(
                f"method = {method!r} is not allowed for a batch of runs; a batch integrates with "
                "'RK45' steps, each run its own (give method=None or 'RK45')"
            )
        start = model.initial_state(initial_speed)
        start[4] = np.broadcast_to(initial_yaw_rate, model.shape).reshape(-1)
        if swivel_start is not None:
            pad = (1,) * (len(model.shape) - (swivel_start.ndim - 1))
            start[5:] = np.broadcast_to(
                swivel_start.reshape(n, *pad, *swivel_start.shape[1:]), (n, *model.shape)
            ).reshape(n, -1)
        start = np.vstack([start, np.zeros((len(ACCUMULATORS), model.size))])

        compiled_batch = batch_rates(model.chair, model.params) if compiled else None

        def make_fun(index):
            if compiled_batch is not None:
                return compiled_batch(index)
            part = model.take(index)
            return lambda t, y: part.rhs(t, y)

        guarded = guard_rates(lambda _t, call: call(), "simulate (batch)")  # counts the batch's rates

        def make_guarded(index):
            fun = make_fun(index)
            return lambda t, y: guarded(t, lambda: fun(t, y))

        states, _steps, failed = integrate_batch(make_guarded, duration, start, samples, RTOL, atol)
    return _trajectory(model, samples, states, failed, on_undefined)
