"""Time-domain simulation of a vehicle pushed by a caregiver (spec section 8).

The vehicle is a planar rigid body on its rear axle, which rolls without
slipping sideways (a non-holonomic constraint: the axle midpoint moves along
b1). The state is ``[X, Y, heading, speed, yaw_rate, swivel_1 .. swivel_n]``
(world position of the axle midpoint, heading from the world X axis, forward
speed, yaw rate, and each castor's swivel angle). Each massless castor obeys
its no-lateral-slip swivel rate (:mod:`castorlab.castor.swivel`) and puts its full
quasi-static loads on the vehicle at every instant (:mod:`castorlab.castor.loads`).

With F and M_O the known forces and their yaw moment about the axle midpoint
(push, free moment, rolling resistance of every wheel, castor loads,
gravity), the equations of motion in the vehicle frame are::

    (I_c + m x_c^2) d(yaw_rate)/dt = M_O + y_c F_x - m x_c (v r - r^2 y_c)
    dv/dt = F_x / m + y_c d(yaw_rate)/dt + r^2 x_c

with the rear axle's lateral reaction ``m (v r + x_c dr/dt - r^2 y_c) - F_y``.
Rolling resistance acts against each wheel's rolling speed, smoothed as
``tanh(speed / ROLLING_SMOOTHING)`` so that starting from rest is smooth.
Normal forces follow the static affine rule of :mod:`castorlab.vehicle.model` on
the current contact points, with load transfer from gravity and the
velocity-dependent (centripetal) accelerations; the tipping effect of dv/dt
and dr/dt is neglected.

The right-hand side works on a batch of states at once, so outputs at the
samples, the Jacobian for linearization and solve_ivp's vectorized mode all
use one formulation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np

from .._results import ResultMixin
from ..castor.design import DESIGN_NAMES
from ..castor.geometry import contact_wrench, geometry, moment_arm
from ..constants import GRAVITY
from ..errors import ParameterError
from ..validation import check_array, check_caregiver, check_instance, check_simulation
from .model import Vehicle, affine_coefficients
from .steady import Maneuver, steady_state

__all__ = ["Caregiver", "Trajectory", "simulate", "ROLLING_SMOOTHING", "RTOL", "ATOL"]

#: m/s: rolling resistance ramps in as tanh(speed / this) (avoids a jump at rest)
ROLLING_SMOOTHING = 0.02
#: solve_ivp tolerances (relative, absolute) used by :func:`simulate`
RTOL, ATOL = 1e-6, 1e-9



@dataclass(frozen=True)
class Caregiver:
    """How the caregiver pushes.

    Parameters
    ----------
    handle : str
        Handle of the vehicle where the push force acts (default ``"side-bar"``).
    push : {'speed', 'constant'}
        ``'speed'``: hold ``speed`` with a proportional push around the steady
        push force, limited to +-``max_force``; ``'constant'``: a constant
        ``force`` along ``push_direction``.
    speed : float, m/s
        Target speed for ``push='speed'`` (default 0.83, 3 km/h).
    speed_gain : float, N s/m
        Proportional gain of the speed-holding push (default 60).
    ramp_time : float, s
        The target speed moves linearly from the start speed to ``speed`` over
        this time (default 5), as a caregiver starts gently; 0 asks for
        ``speed`` at once.
    max_force : float, N
        Limit of the speed-holding push (default 30).
    force : float, N
        Push force for ``push='constant'`` (default 5).
    push_direction : float, rad
        Direction of the push from b1 about b3 (default 0: along the chair).
    heading_gain : float, N m/rad
        Proportional gain of the heading-holding free moment (0: none).
    heading_damping : float, N m s/rad
        Derivative gain of the heading-holding free moment (0: none).
    """

    handle: str = "side-bar"
    push: str = "speed"
    speed: float = 0.83
    speed_gain: float = 60.0
    ramp_time: float = 5.0
    max_force: float = 30.0
    force: float = 5.0
    push_direction: float = 0.0
    heading_gain: float = 0.0
    heading_damping: float = 0.0

    def __post_init__(self):
        if self.push not in ("speed", "constant"):
            raise ParameterError(f"push = {self.push!r} is not allowed; use 'speed' or 'constant'")
        for name, check in (("speed", "nonnegative"), ("speed_gain", "nonnegative"), ("ramp_time", "nonnegative"),
                            ("max_force", "positive"),
                            ("force", "finite"), ("push_direction", "angle"), ("heading_gain", "nonnegative"),
                            ("heading_damping", "nonnegative")):
            value = check_array(name, getattr(self, name), check)
            if np.ndim(value):
                raise ParameterError(f"{name}: the simulation takes a single value, got shape {np.shape(value)}")
            object.__setattr__(self, name, float(value))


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

    def columns(self):
        out = {k: v for k, v in self.as_dict().items() if k != "swivel"}
        for i in range(self.swivel.shape[1]):
            out[f"swivel_{i}"] = self.swivel[:, i]
        return out

    def effort(self, after: float = 0.0) -> dict:
        """Caregiver effort from ``after`` seconds on: mean push force, RMS and peak free moment.

        Returns
        -------
        dict
            ``mean_push_force`` (N), ``rms_free_moment`` and ``peak_free_moment`` (N m),
            ``heading_change`` (rad, over the window) and ``lateral_offset`` (m, of the end
            point from the start line).
        """
        keep = self.time >= after
        moment = self.free_moment[keep]
        return dict(mean_push_force=float(np.mean(self.push_force[keep])),
                    rms_free_moment=float(np.sqrt(np.mean(moment ** 2))),
                    peak_free_moment=float(np.max(np.abs(moment))),
                    heading_change=float(self.heading[keep][-1] - self.heading[keep][0]),
                    lateral_offset=float(self.y[-1]))


class _Model:
    """Everything the right-hand side needs, precomputed once."""

    def __init__(self, vehicle: Vehicle, caregiver: Caregiver, grade: float, cross_slope: float,
                 free_moment_offset: float = 0.0):
        for mount in vehicle.castors:
            if mount.castor.shape != ():
                raise ParameterError("simulate takes one design per castor; this vehicle holds a design sweep")
        for name, value in (("mass", vehicle.mass), ("yaw_inertia", vehicle.yaw_inertia)):
            if np.ndim(value):
                raise ParameterError(f"simulate takes a single vehicle; {name} is an array")
        self.vehicle, self.caregiver = vehicle, caregiver
        self.n = len(vehicle.castors)
        self.design = SimpleNamespace(**{k: np.array([float(getattr(m.castor, k)) for m in vehicle.castors])[:, None]
                                         for k in DESIGN_NAMES})
        self.mount_x = np.array([float(m.x) for m in vehicle.castors])[:, None]
        self.mount_y = np.array([float(m.y) for m in vehicle.castors])[:, None]
        self.castor_fr = np.array([float(m.rolling_resistance) for m in vehicle.castors])[:, None]
        self.mass, self.inertia = float(vehicle.mass), float(vehicle.yaw_inertia)
        self.xc, self.yc, self.zc = (float(c) for c in vehicle.center_of_mass)
        self.half = float(vehicle.rear_axle.track_width) / 2
        self.rear_fr = float(vehicle.rear_axle.rolling_resistance)
        handle = vehicle.handle(caregiver.handle)
        self.hx, self.hy = float(handle.x), float(handle.y)
        self.cos_a, self.sin_a = math.cos(caregiver.push_direction), math.sin(caregiver.push_direction)
        # world uphill direction (at the start heading 0): gradient components
        self.slope = (math.sin(grade), math.sin(cross_slope))
        # the wheel layout is checked once here; the right-hand side skips the check
        steady_state(vehicle, Maneuver(), handle)
        self.feedforward = 0.0
        self.start_speed = 0.0
        self.free_moment_offset = free_moment_offset
        if caregiver.push == "speed":
            steady = steady_state(vehicle, Maneuver(speed=caregiver.speed, grade=grade, cross_slope=cross_slope),
                                  handle, push_direction=caregiver.push_direction)
            self.feedforward = float(steady.push_force)

    def evaluate(self, state: np.ndarray, outputs: bool = False, time=np.inf):
        """Time derivative of a batch of states (n_state, k) at ``time``; with ``outputs`` also the forces."""
        heading, v, r = state[2], state[3], state[4]
        swivel = state[5:5 + self.n]
        g = geometry(self.design, swivel)
        cx, cy = self.mount_x + g.rC[0], self.mount_y + g.rC[1]
        # velocity of the contact points (vehicle frame) and no-slip swivel rate
        vcx, vcy = v - r * cy, r * cx
        arm = moment_arm(self.design, g)
        swivel_rate = -(vcx * g.t[0] + vcy * g.t[1]) / arm
        rolling = vcx * g.l[0] + vcy * g.l[1]
        # gravity in the vehicle frame for the current heading
        ch, sh = np.cos(heading), np.sin(heading)
        up_x = self.slope[0] * ch + self.slope[1] * sh
        up_y = -self.slope[0] * sh + self.slope[1] * ch
        gx, gy = -GRAVITY * up_x, -GRAVITY * up_y
        gz = -np.sqrt(GRAVITY ** 2 - gx ** 2 - gy ** 2)
        m = self.mass
        # load transfer from gravity and the velocity-dependent part of the CoM acceleration
        ax, ay = -r * r * self.xc, v * r - r * r * self.yc
        fcx, fcy, load = m * (gx - ax), m * (gy - ay), -m * gz
        k = state.shape[1]
        # affine rule on the contact points: two rear wheels at (0, +-half), then the castors
        a, b, c = affine_coefficients(2.0 + self.n, cx.sum(axis=0), cy.sum(axis=0), (cx * cx).sum(axis=0),
                                      (cx * cy).sum(axis=0), 2 * self.half ** 2 + (cy * cy).sum(axis=0), load,
                                      self.xc + self.zc * fcx / load, self.yc + self.zc * fcy / load, check=False)
        castor_normal = a + b * cx + c * cy
        rear_normal = (a + c * self.half, a - c * self.half)
        _ft, _fl, _mt, force, moment = contact_wrench(self.design, g, arm, castor_normal,
                                                      self.castor_fr * np.tanh(rolling / ROLLING_SMOOTHING))
        rear_speed = (v - r * self.half, v + r * self.half)
        rear_fx = [-self.rear_fr * rear_normal[i] * np.tanh(s / ROLLING_SMOOTHING) for i, s in enumerate(rear_speed)]
        care = self.caregiver
        if care.push == "speed":
            ramp = np.minimum(time / care.ramp_time, 1.0) if care.ramp_time > 0 else 1.0
            target = self.start_speed + ramp * (care.speed - self.start_speed)
            push = np.minimum(np.maximum(self.feedforward + care.speed_gain * (target - v),
                                         -care.max_force), care.max_force)
        else:
            push = np.full(k, care.force)
        free = self.free_moment_offset - care.heading_gain * heading - care.heading_damping * r
        px, py = push * self.cos_a, push * self.sin_a
        fx = px + rear_fx[0] + rear_fx[1] + force[0].sum(axis=0) + m * gx
        fy = py + force[1].sum(axis=0) + m * gy
        yaw = (self.hx * py - self.hy * px + free - self.half * rear_fx[0] + self.half * rear_fx[1]
               + (self.mount_x * force[1] - self.mount_y * force[0] + moment[2]).sum(axis=0)
               + self.xc * m * gy - self.yc * m * gx)
        r_dot = (yaw + self.yc * fx - m * self.xc * (v * r - r * r * self.yc)) / (self.inertia + m * self.xc ** 2)
        v_dot = fx / m + self.yc * r_dot + r * r * self.xc
        derivative = np.empty((5 + self.n, k))
        derivative[0], derivative[1], derivative[2], derivative[3], derivative[4] = v * ch, v * sh, r, v_dot, r_dot
        derivative[5:] = swivel_rate
        if not outputs:
            return derivative
        rear_lateral = m * (v * r + self.xc * r_dot - r * r * self.yc) - fy
        return derivative, dict(push_force=push, free_moment=free, rear_lateral_force=rear_lateral)

    def rhs(self, t, state):
        state = np.asarray(state, dtype=float)
        if state.ndim == 1:
            return self.evaluate(state[:, None], time=t)[:, 0]
        return self.evaluate(state, time=t)

    def initial_state(self, speed: float = 0.0) -> np.ndarray:
        self.start_speed = speed
        neutral = [float(m.castor.height_range().neutral_swivel) for m in self.vehicle.castors]
        return np.array([0.0, 0.0, 0.0, speed, 0.0, *neutral])


def simulate(vehicle: Vehicle, caregiver: Caregiver = Caregiver(), duration: float = 60.0, *, grade: float = 0.0,
             cross_slope: float = 0.0, sample_rate: float = 20.0, initial_speed: float = 0.0,
             initial_yaw_rate: float = 0.0, initial_swivel=None, method: str = "LSODA") -> Trajectory:
    """Simulate the vehicle pushed by ``caregiver`` from rest.

    Parameters
    ----------
    vehicle : Vehicle
        A single vehicle (scalar fields).
    caregiver : Caregiver, optional
        Push and free-moment model; default: hold 3 km/h at the side bar, no free moment.
    duration : float, s, optional
        Simulated time (default 60).
    grade, cross_slope : float, rad, optional
        Slope of the ground, as seen at the start heading (the ground is fixed
        in the world, so they change as the vehicle turns).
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
    duration, sample_rate = check_simulation(duration, sample_rate, method)
    check_caregiver(caregiver)
    model = _Model(vehicle, caregiver, float(check_array("grade", grade, "angle")),
                   float(check_array("cross_slope", cross_slope, "angle")))
    start = model.initial_state(float(check_array("initial_speed", initial_speed, "nonnegative")))
    start[4] = float(check_array("initial_yaw_rate", initial_yaw_rate))
    if initial_swivel is not None:
        swivel = np.atleast_1d(check_array("initial_swivel", initial_swivel))
        if swivel.shape != (model.n,):
            raise ParameterError(f"initial_swivel: expected {model.n} angles, got shape {swivel.shape}")
        start[5:] = swivel
    samples = np.linspace(0.0, duration, int(round(duration * sample_rate)) + 1)
    solution = solve_ivp(model.rhs, (0.0, duration), start, method=method, t_eval=samples, rtol=RTOL, atol=ATOL,
                         vectorized=True)
    if not solution.success:
        raise ParameterError(f"the integration failed: {solution.message}")
    states = solution.y
    _derivative, forces = model.evaluate(states, outputs=True, time=solution.t)
    return Trajectory(time=solution.t, x=states[0], y=states[1], heading=states[2], speed=states[3],
                      yaw_rate=states[4], swivel=states[5:].T.copy(), push_force=np.asarray(forces["push_force"]),
                      free_moment=np.broadcast_to(forces["free_moment"], solution.t.shape).astype(float),
                      rear_lateral_force=forces["rear_lateral_force"])
