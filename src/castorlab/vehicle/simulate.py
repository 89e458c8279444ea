"""Time-domain simulation of a vehicle pushed by a caregiver (spec section 8).

The vehicle is a planar rigid body on its rear axle, which rolls without
slipping sideways (a non-holonomic constraint: the axle midpoint moves along
b1). The state is ``[X, Y, heading, speed, yaw_rate, swivel_1 .. swivel_n]``
(world position of the axle midpoint, heading from the world X axis, forward
speed, yaw rate, and each castor's swivel angle). Each massless castor obeys
its no-lateral-slip swivel rate (:mod:`castorlab.castor.swivel`) and puts its full
quasi-static loads on the vehicle at every instant (:mod:`castorlab.castor.loads`).

At every instant :func:`castorlab.vehicle._balance.solve`, the same whole-vehicle balance
that :func:`castorlab.vehicle.steady.steady_state` solves, gives the forward and yaw
accelerations, the rear axle's lateral reaction and the normal forces, with the push and the
free moment given by the caregiver model. Rolling resistance acts against each wheel's
rolling speed, smoothed as ``tanh(speed / ROLLING_SMOOTHING)`` so that starting from rest is
smooth; that smoothing is the only difference from the steady balance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._results import ResultMixin
from ..constants import GRAVITY, LIFT_OFF_TOL
from ..errors import ParameterError
from ..validation import check_array, check_caregiver, check_instance, check_simulation
from ._balance import Body, clip_rounding, lift_off, solve
from .model import Vehicle
from .steady import STRAIGHT, Maneuver, steady_state

__all__ = ["Caregiver", "Effort", "EnergyBalance", "Trajectory", "simulate", "ROLLING_SMOOTHING", "RTOL", "ATOL"]

#: m/s: rolling resistance ramps in as tanh(speed / this) (avoids a jump at rest)
ROLLING_SMOOTHING = 0.02
#: solve_ivp tolerances (relative, absolute) used by :func:`simulate`
#: relative tolerance of solve_ivp in :func:`simulate`
RTOL = 1e-6
#: absolute tolerance of solve_ivp in :func:`simulate` (SI units of the state)
ATOL = 1e-9
#: J: absolute tolerance of the energy accumulators, so large that they never shorten a step (nothing
#: depends on them; they are integrated on the steps the motion needs)
ENERGY_ATOL = 1e3



@dataclass(frozen=True)
class Caregiver:
    """How the caregiver pushes (where, how fast and on what slope come from the maneuver).

    Parameters
    ----------
    push : {'speed', 'constant'}
        ``'speed'``: hold the maneuver's speed with a proportional push around the steady
        push force, limited to +-``max_force``; ``'constant'``: a constant ``force`` along
        ``push_direction``.
    speed_gain : float, N s/m
        Proportional gain of the speed-holding push (default 60).
    ramp_time : float, s
        The target speed moves linearly from the start speed to the maneuver's speed over
        this time (default 5), as a caregiver starts gently; 0 asks for it at once.
    max_force : float, N
        Limit of the speed-holding push (default 30).
    force : float, N
        Push force for ``push='constant'`` (default 5).
    push_direction : float, rad
        Direction of the push from b1 about b3 (default 0: along the chair).
    push_vertical : float, N
        Vertical force at the handle besides the push: positive lifts, negative presses down
        (default 0).
    heading_gain : float, N m/rad
        Proportional gain of the heading-holding free moment (0: none).
    heading_damping : float, N m s/rad
        Derivative gain of the heading-holding free moment (0: none).
    """

    push: str = "speed"
    speed_gain: float = 60.0
    ramp_time: float = 5.0
    max_force: float = 30.0
    force: float = 5.0
    push_direction: float = 0.0
    push_vertical: float = 0.0
    heading_gain: float = 0.0
    heading_damping: float = 0.0

    def __post_init__(self):
        if self.push not in ("speed", "constant"):
            raise ParameterError(f"push = {self.push!r} is not allowed; use 'speed' or 'constant'")
        for name, check in (("speed_gain", "nonnegative"), ("ramp_time", "nonnegative"), ("max_force", "positive"),
                            ("force", "finite"), ("push_direction", "angle"), ("push_vertical", "finite"),
                            ("heading_gain", "nonnegative"),
                            ("heading_damping", "nonnegative")):
            value = check_array(name, getattr(self, name), check)
            if np.ndim(value):
                raise ParameterError(f"{name}: the simulation takes a single value, got shape {np.shape(value)}")
            object.__setattr__(self, name, float(value))


@dataclass(frozen=True, repr=False)
class Effort(ResultMixin):
    """The caregiver's effort over a window of a simulated run.

    Attributes
    ----------
    mean_push_force : float, N
        Mean push force.
    rms_free_moment : float, N m
        Root mean square of the free moment.
    peak_free_moment : float, N m
        Largest magnitude of the free moment.
    heading_change : float, rad
        Heading at the end of the window minus at its start.
    lateral_offset : float, m
        Lateral (world y) position of the end point from the start line.
    """

    mean_push_force: float
    rms_free_moment: float
    peak_free_moment: float
    heading_change: float
    lateral_offset: float


@dataclass(frozen=True, repr=False)
class EnergyBalance(ResultMixin):
    """Where the work goes in a simulated run, accumulated from the start (J).

    ``kinetic_energy - kinetic_energy[0] = push_work + free_moment_work + gravity_work -
    rolling_loss - lift_work + residual``, with ``residual`` the integration error.

    Attributes
    ----------
    kinetic_energy : ndarray (n,), J
        Kinetic energy of the vehicle, translation of the center of mass and yaw.
    push_work : ndarray (n,), J
        Work of the push at the handle.
    free_moment_work : ndarray (n,), J
        Work of the caregiver's free moment.
    gravity_work : ndarray (n,), J
        Work of gravity along the sloping ground (minus the change of its potential energy).
    rolling_loss : ndarray (n,), J
        Energy rolling resistance takes at every wheel (the castors' also while they swivel).
    lift_work : ndarray (n,), J
        Work done raising the chair where a castor's mount point D rises with its swivel
        (the castor's normal force times the rise of D): the potential energy the chair gains as
        the castor heights change, which a planar model without it leaves unaccounted.
    residual : ndarray (n,), J
        What the balance above leaves over (integration error; zero for an exact integration).
    """

    kinetic_energy: np.ndarray
    push_work: np.ndarray
    free_moment_work: np.ndarray
    gravity_work: np.ndarray
    rolling_loss: np.ndarray
    lift_work: np.ndarray
    residual: np.ndarray


@dataclass(frozen=True, repr=False)
class Trajectory(ResultMixin):
    """A simulated run, sampled at ``time``.

    Attributes
    ----------
    time : ndarray (n,), s
        Sample times.
    x, y : ndarray (n,), m
        World position of the rear-axle midpoint (start at the origin, facing +x).
    heading : ndarray (n,), rad
        Heading of b1 from the world x axis (unwrapped).
    speed : ndarray (n,), m/s
        Forward speed of the rear-axle midpoint.
    yaw_rate : ndarray (n,), rad/s
        Yaw rate.
    swivel : ndarray (n, n_castors), rad
        Castor swivel angles.
    push_force : ndarray (n,), N
        Push force at the handle.
    free_moment : ndarray (n,), N m
        The caregiver's free moment (positive counter-clockwise).
    rear_lateral_force : ndarray (n,), N
        Lateral reaction of the rear axle.
    normal_force : ndarray (n, 2 + n_castors), N
        Normal forces: rear left, rear right, then the castors.
    energy : EnergyBalance
        Kinetic energy and the work of every force since the start.
    """

    time: np.ndarray
    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray
    speed: np.ndarray
    yaw_rate: np.ndarray
    swivel: np.ndarray
    push_force: np.ndarray
    free_moment: np.ndarray
    rear_lateral_force: np.ndarray
    normal_force: np.ndarray
    energy: EnergyBalance

    def columns(self):
        out = {k: v for k, v in self.as_dict().items() if k not in ("swivel", "normal_force", "energy")}
        for name in ("swivel", "normal_force"):
            values = getattr(self, name)
            for i in range(values.shape[1]):
                out[f"{name}_{i}"] = values[:, i]
        for name, values in self.energy.as_dict().items():
            out[f"energy_{name}"] = values
        return out

    def effort(self, after: float = 0.0) -> Effort:
        """Caregiver effort from ``after`` seconds on.

        Parameters
        ----------
        after : float, s, optional
            Start of the window (default 0: the whole run).

        Returns
        -------
        Effort
            Mean push force, RMS and peak free moment, heading change and lateral offset.
        """
        keep = self.time >= after
        if not np.any(keep):
            raise ParameterError(f"after = {after!r}: the run ends at {float(self.time[-1]):g} s")
        moment = self.free_moment[keep]
        return Effort(mean_push_force=float(np.mean(self.push_force[keep])),
                      rms_free_moment=float(np.sqrt(np.mean(moment ** 2))),
                      peak_free_moment=float(np.max(np.abs(moment))),
                      heading_change=float(self.heading[keep][-1] - self.heading[keep][0]),
                      lateral_offset=float(self.y[-1]))


def _check_maneuver(maneuver: Maneuver) -> None:
    if not isinstance(maneuver, Maneuver):
        raise ParameterError(f"maneuver: expected a Maneuver, got {type(maneuver).__name__}")
    for name in ("turn_radius", "speed", "grade", "cross_slope"):
        if np.ndim(getattr(maneuver, name)):
            raise ParameterError(f"maneuver {name}: the simulation takes a single value, "
                                 f"got shape {np.shape(getattr(maneuver, name))}")
    if not math.isinf(float(maneuver.turn_radius)) or maneuver.direction != "forward":
        raise ParameterError(
            f"maneuver = {maneuver.label!r}: the simulation follows straight forward pushing only "
            "(turn_radius inf, direction 'forward'); the caregiver model does not steer a turn or push backward")


class _Model:
    """Everything the right-hand side needs, precomputed once."""

    def __init__(self, vehicle: Vehicle, maneuver: Maneuver, handle, caregiver: Caregiver,
                 free_moment_offset: float = 0.0):
        _check_maneuver(maneuver)
        if not isinstance(caregiver, Caregiver):
            raise ParameterError(f"caregiver: expected a Caregiver, got {type(caregiver).__name__}")
        for mount in vehicle.castors:
            if mount.castor.shape != ():
                raise ParameterError("simulate takes one design per castor; this vehicle holds a design sweep")
        for name, value in (("mass", vehicle.mass), ("yaw_inertia", vehicle.yaw_inertia)):
            if np.ndim(value):
                raise ParameterError(f"simulate takes a single vehicle; {name} is an array")
        handle = vehicle.handle(handle)
        self.vehicle, self.caregiver, self.maneuver, self.handle = vehicle, caregiver, maneuver, handle
        self.body = Body.of(vehicle, 1)
        self.n = self.body.n
        self.hxyz = (float(handle.x), float(handle.y), float(handle.z))
        self.target_speed = float(maneuver.speed)
        # world uphill direction (at the start heading 0): gradient components
        self.slope = (math.sin(float(maneuver.grade)), math.sin(float(maneuver.cross_slope)))
        # the wheel layout is checked once here; the right-hand side skips the check
        steady_state(vehicle, Maneuver(), handle=handle)
        self.feedforward = 0.0
        self.start_speed = 0.0
        self.free_moment_offset = free_moment_offset
        if caregiver.push == "speed":
            steady = steady_state(vehicle, maneuver, handle=handle, push_direction=caregiver.push_direction)
            self.feedforward = float(steady.push_force)

    def evaluate(self, state: np.ndarray, outputs: bool = False, time=np.inf):
        """Time derivative of a batch of states (n_state, k) at ``time``; with ``outputs`` also the balance.

        Rows beyond ``5 + n`` (the energy accumulators) are ignored: nothing depends on them.
        """
        heading, v, r = state[2], state[3], state[4]
        swivel = state[5:5 + self.n]
        # gravity in the vehicle frame for the current heading
        ch, sh = np.cos(heading), np.sin(heading)
        up_x = self.slope[0] * ch + self.slope[1] * sh
        up_y = -self.slope[0] * sh + self.slope[1] * ch
        gx, gy = -GRAVITY * up_x, -GRAVITY * up_y
        gz = -np.sqrt(GRAVITY ** 2 - gx ** 2 - gy ** 2)
        care = self.caregiver
        if care.push == "speed":
            ramp = np.minimum(time / care.ramp_time, 1.0) if care.ramp_time > 0 else 1.0
            target = self.start_speed + ramp * (self.target_speed - self.start_speed)
            push = np.minimum(np.maximum(self.feedforward + care.speed_gain * (target - v),
                                         -care.max_force), care.max_force)
        else:
            push = np.full(state.shape[1], care.force)
        free = self.free_moment_offset - care.heading_gain * heading - care.heading_damping * r
        result = solve(self.body, speed=v, yaw_rate=r, swivel=swivel, gravity=(gx, gy, gz), handle=self.hxyz,
                       push_direction=care.push_direction, push_vertical=care.push_vertical, push=push,
                       free_moment=free, rolling_sign=lambda speed: np.tanh(speed / ROLLING_SMOOTHING))
        derivative = np.empty((5 + self.n, state.shape[1]))
        derivative[0], derivative[1], derivative[2] = v * ch, v * sh, r
        derivative[3], derivative[4] = result.forward_acceleration, result.yaw_acceleration
        derivative[5:] = result.swivel_rate
        if not outputs:
            return derivative
        return derivative, result

    def rhs(self, t, state):
        """The integrated system: the motion and the energy accumulators (push, free moment, gravity,
        rolling loss and lift work)."""
        state = np.asarray(state, dtype=float)
        single = state.ndim == 1
        state = state[:, None] if single else state
        motion, result = self.evaluate(state, outputs=True, time=t)
        out = np.empty((motion.shape[0] + 5, state.shape[1]))
        out[:motion.shape[0]] = motion
        out[motion.shape[0]:] = (result.push_power, result.free_moment_power, result.gravity_power,
                                 result.rolling_loss, result.lift_power)
        return out[:, 0] if single else out

    def jacobian(self, t, state, rows=None, step: float = 1e-6):
        """Central-difference Jacobian of the motion (one batched evaluation); the accumulators'
        rows are included when ``rows`` is None (for the integrator) and have zero columns."""
        state = np.asarray(state, dtype=float)
        moving = 5 + self.n
        columns = np.repeat(state[:moving, None], 2 * moving, axis=1)
        index = np.arange(moving)
        columns[index, 2 * index] += step
        columns[index, 2 * index + 1] -= step
        if rows is None:
            derivative = self.rhs(t, np.vstack([columns, np.zeros((state.size - moving, 2 * moving))]))
        else:
            derivative = self.evaluate(columns, time=t)
        full = np.zeros((derivative.shape[0], state.size))
        full[:, :moving] = (derivative[:, 0::2] - derivative[:, 1::2]) / (2 * step)
        return full

    def initial_state(self, speed: float = 0.0) -> np.ndarray:
        self.start_speed = speed
        neutral = [float(m.castor.height_range().neutral_swivel) for m in self.vehicle.castors]
        return np.array([0.0, 0.0, 0.0, speed, 0.0, *neutral])


def simulate(vehicle: Vehicle, maneuver: Maneuver = STRAIGHT, *, handle="side-bar", caregiver: Caregiver = Caregiver(),
             duration: float = 60.0, sample_rate: float = 20.0, initial_speed: float = 0.0,
             initial_yaw_rate: float = 0.0, initial_swivel=None, method: str = "LSODA") -> Trajectory:
    """Simulate the vehicle pushed by ``caregiver`` from rest.

    Parameters
    ----------
    vehicle : Vehicle
        A single vehicle (scalar fields).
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
    initial_speed : float, m/s, optional
        Start speed (default 0: from rest).
    initial_yaw_rate : float, rad/s, optional
        Start yaw rate (default 0).
    initial_swivel : array_like, rad, optional
        Start swivel angles; default each castor's neutral (lowest-D) orientation.
    method : str, optional
        :func:`scipy.integrate.solve_ivp` method (default ``'LSODA'``, which
        switches to a stiff method when the castor's fast swivel relaxation
        would hold an explicit method back); tolerances :data:`RTOL`, :data:`ATOL`.

    Returns
    -------
    Trajectory
        Sampled states and forces.
    """
    from scipy.integrate import solve_ivp

    # issue 8 guards (limits in castorlab.constants, docs/limits.md)
    check_instance("vehicle", vehicle, Vehicle), check_instance("caregiver", caregiver, Caregiver)
    check_instance("maneuver", maneuver, Maneuver)
    duration, sample_rate = check_simulation(duration, sample_rate, method)
    check_caregiver(caregiver)
    model = _Model(vehicle, maneuver, handle, caregiver)
    start = model.initial_state(float(check_array("initial_speed", initial_speed, "nonnegative")))
    start[4] = float(check_array("initial_yaw_rate", initial_yaw_rate))
    if initial_swivel is not None:
        swivel = np.atleast_1d(check_array("initial_swivel", initial_swivel))
        if swivel.shape != (model.n,):
            raise ParameterError(f"initial_swivel: expected {model.n} angles, got shape {swivel.shape}")
        start[5:] = swivel
    samples = np.linspace(0.0, duration, int(round(duration * sample_rate)) + 1)
    start = np.concatenate([start, np.zeros(5)])            # energy accumulators
    solution = solve_ivp(model.rhs, (0.0, duration), start, method=method, t_eval=samples, rtol=RTOL,
                         atol=np.concatenate([np.full(5 + model.n, ATOL), np.full(5, ENERGY_ATOL)]), vectorized=True,
                         **({"jac": model.jacobian} if method in ("LSODA", "BDF", "Radau") else {}))
    if not solution.success:
        raise ParameterError(f"the integration failed: {solution.message}")
    states = solution.y
    _derivative, result = model.evaluate(states, outputs=True, time=solution.t)
    total = np.abs(result.normal).sum(axis=0)
    lifted = np.any(result.normal < -LIFT_OFF_TOL * total, axis=0)
    first = float(solution.t[np.argmax(lifted)])
    lift_off(model.body, result.normal, lambda i: f"{maneuver.label}, pushed at {model.handle.name}, from "
             f"t = {first:.4g} s of the run (worst at {solution.t[i]:.4g} s)", count=False)
    shape = solution.t.shape
    moving = 5 + model.n
    mass, inertia, (xc, yc, _zc) = model.body.mass, model.body.inertia, model.body.com
    v, r = states[3], states[4]
    kinetic = 0.5 * mass * ((v - r * yc) ** 2 + (r * xc) ** 2) + 0.5 * inertia * r * r
    push_work, free_work, gravity_work, loss, lift = states[moving:]
    energy = EnergyBalance(kinetic_energy=kinetic, push_work=push_work, free_moment_work=free_work,
                           gravity_work=gravity_work, rolling_loss=loss, lift_work=lift,
                           residual=kinetic - kinetic[0] - (push_work + free_work + gravity_work - loss - lift))
    return Trajectory(time=solution.t, x=states[0], y=states[1], heading=states[2], speed=states[3],
                      yaw_rate=states[4], swivel=states[5:moving].T.copy(),
                      push_force=np.broadcast_to(result.push, shape).astype(float),
                      free_moment=np.broadcast_to(result.free_moment, shape).astype(float),
                      rear_lateral_force=np.broadcast_to(result.rear_lateral, shape).astype(float),
                      normal_force=clip_rounding(result.normal).T.copy(), energy=energy)
