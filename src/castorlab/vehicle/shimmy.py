"""Shimmy of the whole chair: castors with swivel inertia on compliant tires, on the moving, yawing vehicle.

:func:`castorlab.castor.shimmy.towed_castor_stability` holds the castor's mount on a straight
line at constant speed. On a chair the mount moves with the chair: the castor's tire forces yaw
and slow the chair, and the chair's yaw moves the mount sideways and turns the fork's frame. This
module linearizes the coupled motion about straight running and identifies the shimmy mode.

The model is the chair's one set of equations (:mod:`castorlab.vehicle.equations`, through the
state's rate of :func:`castorlab.vehicle.dynamics.rates`) with the castors on a compliant tire
(:mod:`castorlab.castor.tire`): each castor's state is its swivel, swivel rate and lagged slip; a
castor with mass properties is a body of its own on its swivel joint, so its weight and inertia
act on the chair through the joint (the fork's inertial force at the shimmy frequency is of the
order of the tire's) and the chair's motion acts on it. The normal forces come from the same
balance at every state. The caregiver holds the speed (``push = P0 + speed_gain (V - v)``) and adds
the steady free moment plus the heading feedback of :class:`~castorlab.vehicle.caregiver.Caregiver`.

With a chair of huge mass and yaw inertia the mount cannot move off its line, and the castor
modes become the towed castor's (tested). The Jacobian is a 5-point central difference of the
same rate that :func:`simulate_chair_shimmy` integrates, batched over the states and speeds.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from .._results import ResultMixin
from ..bounds import check_bounded
from ..castor.frames import castor_frames
from ..castor.shimmy import MIN_TOWING_SPEED, steady_swivel_with_weight, towed_castor_stability
from ..castor.tire import Tire, slip_terms
from ..constants import MAX_MARGIN_STATES, MAX_SPEED
from ..errors import ParameterError, ParameterTypeError, UndefinedStateError
from ..numbers import ARRAYS
from ..solver_guard import eigen_guarded, solve_ivp_guarded
from ..validation import check_array, check_at_most, check_instance, check_scalar, check_size
from .caregiver import Caregiver
from .chair import Chair
from .dynamics import Parameters, rates, state_size
from .equations import Motion, solve_balance
from .maneuver import Maneuver
from .model import Vehicle
from .modes import SHIMMY_SHARE, mode_kinds, swivel_share, unstable_modes
from .steady import steady_state

__all__ = ["ChairShimmy", "chair_shimmy", "ChairShimmyRun", "simulate_chair_shimmy"]

#: relative step of the finite-difference Jacobian (5-point stencil), as for the towed castor
_STEP = 1e-3


def _per_castor(name, value, n, check=None):
    checked = check_bounded(name, value, name) if check is None else check_array(name, value, check, check)
    array = np.atleast_1d(np.asarray(checked, dtype=float))
    if array.ndim != 1 or array.size not in (1, n):
        raise ParameterError(f"{name}: give one value or one per castor ({n}), got shape {array.shape}")
    return np.broadcast_to(array, (n,)).copy()


class _Chair:
    """The chair on compliant tires at a set of speeds: its equilibrium, rate and Jacobian.

    States are ``(heading, speed, yaw_rate, swivel.., swivel_rate.., slip..)`` (the position does not
    enter); arrays of states carry the speeds on their last axis.
    """

    def __init__(self, vehicle: Vehicle, speeds, tire: Tire, inertia, damping, friction, handle, caregiver):
        self.vehicle, self.tire, self.caregiver = vehicle, tire, caregiver
        self.n = len(vehicle.castors)
        self.handle = vehicle.handle(handle)
        self.speeds = np.asarray(speeds, dtype=float)  # (k,)
        self.chair = Chair.of(
            vehicle,
            tire=tire,
            swivel_inertia=list(inertia),
            swivel_damping=list(damping),
            swivel_friction=list(friction),
        )
        self.free_offset = np.zeros(self.speeds.shape)
        self.push_offset = np.zeros(self.speeds.shape)
        self.base = self._equilibrium()

    def params(self, shape=None) -> Parameters:
        care, h = self.caregiver, self.handle
        k = self.speeds.size

        def per_speed(x):
            return np.asarray(x, dtype=float).reshape(k if shape is None else (k, *shape))

        speeds = per_speed(self.speeds)
        return Parameters(
            hx=h.x,
            hy=h.y,
            hz=h.z,
            target_speed=speeds,
            slope0=0.0,
            slope1=0.0,
            feedforward=per_speed(self.push_offset),
            free_moment_offset=per_speed(self.free_offset),
            start_speed=speeds,
            speed_gain=care.speed_gain,
            ramp_time=0.0,
            max_force=care.max_force,
            force=care.force,
            push_direction=care.push_direction,
            push_vertical=care.push_vertical,
            heading_gain=care.heading_gain,
            heading_damping=care.heading_damping,
            speed_mode=care.push == "speed",
        )

    def _balance(self, swivel, slip):
        """The equations at straight running with the given swivels and slips: (balance, d(omega)/dt)."""
        n, v = self.n, self.speeds
        care, h = self.caregiver, self.handle
        motion = Motion(
            speed=v,
            yaw_rate=0.0 * v,
            gravity=(0.0, 0.0, -9.81),
            handle=(h.x, h.y, h.z),
            push_direction=care.push_direction,
            push_vertical=care.push_vertical,
            swivel=tuple(swivel),
            swivel_rate=tuple(0.0 * v for _ in range(n)),
            slip=tuple(slip),
            rolling_sign=np.sign,
        )
        values = dict(forward_acceleration=0.0, yaw_acceleration=0.0)
        if care.push != "speed":
            values = dict(push=care.force + 0.0 * v, yaw_acceleration=0.0)
        return solve_balance(self.chair, motion, **values)

    def _slips(self, swivel):
        out = []
        for k, part in enumerate(self.chair.castors):
            g = castor_frames(ARRAYS, part.design, swivel[k])
            v_t, v_l = slip_terms(g, 1.0, 0.0)
            out.append(-v_t / np.abs(v_l))
        return out

    def _residual(self, values):
        """Each castor's swivel acceleration and slip rate at straight running with ``values`` = swivels, slips."""
        n = self.n
        balance = self._balance(list(values[:n]), list(values[n:]))
        return np.array([*balance.swivel_acceleration, *balance.slip_rate], dtype=float) * np.ones(self.speeds.shape)

    def _equilibrium(self) -> np.ndarray:
        """Straight running at each speed (n_state, k): every castor's swivel and slip at rest in its balance."""
        n, v = self.n, self.speeds
        steady = steady_state(
            self.vehicle, Maneuver(speed=v), handle=self.handle, push_direction=self.caregiver.push_direction
        )
        normal = np.moveaxis(np.asarray(steady.normal_force, dtype=float), -1, 0)
        swivel = []
        for i, mount in enumerate(self.vehicle.castors):
            value, _bad = steady_swivel_with_weight(mount.castor, self.tire, normal[2 + i], mount.rolling_resistance)
            swivel.append(np.broadcast_to(value, v.shape).astype(float))
        values = np.array([*swivel, *self._slips(swivel)])  # (2n, k)
        # Newton on the castors' balances (the turned chassis and the loads move them a little)
        h = 1e-8
        for _ in range(12):
            residual = self._residual(values)
            if np.all(np.abs(residual) < 1e-12 * (1.0 + v)):
                break
            jacobian = np.empty((v.size, 2 * n, 2 * n))
            for j in range(2 * n):
                moved = values.copy()
                moved[j] += h
                jacobian[:, :, j] = ((self._residual(moved) - residual) / h).T
            step = np.linalg.solve(jacobian, residual.T[..., None])[..., 0].T
            values = values - step
        balance = self._balance(list(values[:n]), list(values[n:]))
        self.push_offset = np.broadcast_to(balance.push, v.shape).astype(float)
        self.free_offset = np.broadcast_to(balance.free_moment, v.shape).astype(float)
        care = self.caregiver
        if care.push == "speed" and np.any(np.abs(self.push_offset) > care.max_force):
            i = int(np.argmax(np.abs(self.push_offset)))
            raise UndefinedStateError(
                f"chair_shimmy: running straight at {v[i]:.6g} m/s needs a push of {self.push_offset[i]:.6g} N, "
                f"beyond the caregiver's max_force = {care.max_force:.6g} N; there is no straight running to "
                "linearize about (give Caregiver(max_force=...) above the push)",
                mask=np.abs(self.push_offset) > care.max_force,
            )
        k = v.size
        return np.concatenate([np.zeros((1, k)), v[None], np.zeros((1, k)), values[:n], np.zeros((n, k)), values[n:]])

    def rates(self, state) -> np.ndarray:
        """d(state)/dt for states (n_state, k, m): the chair's rates without the position."""
        full = [np.zeros(state.shape[1:]), np.zeros(state.shape[1:]), *state]
        with np.errstate(divide="ignore", invalid="ignore"):
            out = rates(ARRAYS, self.chair, self.params((1,)), 0.0, full)
        size = state_size(self.chair)
        return np.stack(np.broadcast_arrays(*out[2:size], np.empty(state.shape[1:]))[:-1])

    def jacobian(self) -> np.ndarray:
        """(k, n_state, n_state) at the equilibrium, one batched evaluation."""
        base = self.base
        size, k = base.shape
        knee = self.tire.friction_limit(1.0, 0.0) / self.tire.cornering_coefficient
        scale = np.ones(size)
        scale[1] = max(float(np.max(self.speeds)), 1.0)
        scale[3 + 2 * self.n :] = min(1.0, 0.1 * float(knee))
        steps = _STEP * scale
        offsets = (-2, -1, 1, 2)
        weights = np.array([1.0, -8.0, 8.0, -1.0])
        points = np.repeat(base[:, :, None], size * 4, axis=2)  # (size, k, size * 4)
        for j in range(size):
            for q, o in enumerate(offsets):
                points[j, :, 4 * j + q] += o * steps[j]
        values = self.rates(points).reshape(size, k, size, 4)  # (i, k, j, q)
        return np.einsum("ikjq,q->kij", values, weights) / (12 * steps[None, None, :])


@dataclass(frozen=True, repr=False)
class ChairShimmy(ResultMixin):
    """The whole chair's motion linearized about straight running, against speed.

    Attributes
    ----------
    speed : ndarray (k,), m/s
        Forward speeds.
    eigenvalues : ndarray (k, n_states), complex, 1/s
        Sorted by real part, largest first.
    swivel_share : ndarray (k, n_states)
        Dimensionless share of each eigenvector's amplitude in the castors' swivel angles, against the
        chair's heading (yaw rate over the eigenvalue) and relative speed; a castor mode has a large share.
    shimmy_eigenvalue : ndarray (k,), complex, 1/s
        The least damped oscillatory mode with a swivel share above :data:`SHIMMY_SHARE`, the member of
        its conjugate pair with the positive imaginary part (NaN if none).
    shimmy_frequency : ndarray (k,), Hz
        Its frequency.
    max_real : ndarray (k,), 1/s
        Largest real part of all modes.
    stable : ndarray of bool (k,)
        Every real part negative.
    critical_speeds : tuple of float, m/s
        Where the shimmy mode's real part changes sign between neighboring speeds (linear
        interpolation), in increasing order.
    towed_eigenvalues : ndarray (k, n_castors, 3), complex, 1/s
        Each castor as a towed castor on a mount moving straight (:func:`castorlab.castor.shimmy.towed_castor_stability`)
        at its normal force: the fixed-mount reference.
    states : tuple of str
        The state components, in the Jacobian's order.
    jacobian : ndarray (k, n_states, n_states), 1/s
        d(state rate)/d(state).
    equilibrium : ndarray (k, n_states), SI
        Straight running (rad, m/s, rad/s).
    mode_kinds : sequence (k, n_states) of str
        Each eigenvalue's kind (:func:`castorlab.vehicle.modes.mode_kinds`: shimmy, weave, divergence, decay).
    unstable_modes : tuple of UnstableMode
        Each kind of mode that grows, with its speed range (:func:`castorlab.vehicle.modes.unstable_modes`).
    """

    speed: np.ndarray
    eigenvalues: np.ndarray
    swivel_share: np.ndarray
    shimmy_eigenvalue: np.ndarray
    shimmy_frequency: np.ndarray
    max_real: np.ndarray
    stable: np.ndarray
    critical_speeds: tuple
    towed_eigenvalues: np.ndarray
    states: tuple
    jacobian: np.ndarray
    equilibrium: np.ndarray
    mode_kinds: np.ndarray | None = None
    unstable_modes: tuple = ()

    _VECTORS = ()


def _setup(vehicle, speeds, tire, swivel_inertia, swivel_damping, swivel_friction, handle, caregiver):
    check_instance("vehicle", vehicle, Vehicle), check_instance("caregiver", caregiver, Caregiver)
    if not isinstance(tire, Tire):
        raise ParameterTypeError(f"tire: expected a castorlab Tire, got {type(tire).__name__}")
    if np.any(tire.rigid) or any(np.ndim(v) for v in tire.as_dict().values()):
        raise ParameterError("tire: the chair's shimmy needs one tire with a finite cornering_coefficient")
    if float(tire.relaxation_length) <= 0:
        raise ParameterError("tire.relaxation_length must be > 0 m for the shimmy model")
    for mount in vehicle.castors:
        if mount.castor.shape != ():
            raise ParameterError("chair_shimmy takes one design per castor; this vehicle holds a design sweep")
    for name in ("mass", "yaw_inertia"):
        if np.ndim(getattr(vehicle, name)):
            raise ParameterError(f"chair_shimmy takes a single vehicle; {name} is an array")
    speeds = np.atleast_1d(check_at_most("speeds", speeds, MAX_SPEED, "speed", "positive"))
    if speeds.ndim != 1 or not speeds.size:
        raise ParameterError(f"speeds: give a 1-D list of one or more speeds, got shape {speeds.shape}")
    check_size("chair_shimmy (speeds)", speeds.shape, MAX_MARGIN_STATES)
    if np.any(speeds < MIN_TOWING_SPEED):
        raise ParameterError(f"speeds below {MIN_TOWING_SPEED} m/s are not resolved (see towed_castor_stability)")
    n = len(vehicle.castors)
    if swivel_inertia is None:
        if any(m.castor.mass.massless for m in vehicle.castors):
            raise ParameterError("swivel_inertia: give it (kg m^2), or give every castor mass properties")
        inertia = [None] * n
    else:
        inertia = list(_per_castor("swivel_inertia", swivel_inertia, n))
    damping = _per_castor("swivel_damping", swivel_damping, n)
    friction = _per_castor("swivel_friction", swivel_friction, n)
    care = replace(caregiver, push="speed", ramp_time=0.0) if caregiver.push == "speed" else caregiver
    return _Chair(vehicle, speeds, tire, inertia, damping, friction, handle, care), speeds, inertia, damping


def chair_shimmy(
    vehicle: Vehicle,
    speeds,
    *,
    tire: Tire,
    swivel_inertia=None,
    swivel_damping=0.0,
    handle="side-bar",
    caregiver: Caregiver = Caregiver(),
) -> ChairShimmy:
    """Eigenvalues of the whole chair (castors on compliant tires) about straight running, against speed.

    Parameters
    ----------
    vehicle : Vehicle
        A single vehicle; castors with mass properties (``castor.mass``) also feel their weight
        about a tilted axis and the mount's acceleration.
    speeds : array_like, m/s
        Forward speeds (> 0) on level ground.
    tire : Tire
        The castors' tire (one for all; finite cornering stiffness, relaxation length > 0).
    swivel_inertia : float, array_like (n_castors,) or None, kg m^2, optional
        Inertia of each fork and wheel about its swivel axis; None: from the castors' mass properties.
    swivel_damping : float or array_like (n_castors,), N m s/rad, optional
        Viscous swivel damping (default 0).
    handle : str or Handle, optional
        Where the caregiver pushes (default ``"side-bar"``).
    caregiver : Caregiver, optional
        Speed gain and heading feedback; a speed-holding caregiver holds each speed with no ramp.

    Returns
    -------
    ChairShimmy
        Eigenvalues, swivel shares, the shimmy mode, critical speeds and the towed-castor reference.
    """
    model, speeds, inertia, damping = _setup(
        vehicle, speeds, tire, swivel_inertia, swivel_damping, 0.0, handle, caregiver
    )
    n = model.n
    base = model.base
    jac = model.jacobian()
    names = (
        "heading",
        "speed",
        "yaw_rate",
        *(f"swivel_{i}" for i in range(n)),
        *(f"swivel_rate_{i}" for i in range(n)),
        *(f"slip_{i}" for i in range(n)),
    )
    keep = list(range(len(names)))
    if model.caregiver.heading_gain == 0:
        keep = keep[1:]  # the heading is neutral: it only integrates the yaw rate
    jac = jac[:, keep][:, :, keep]
    values, vectors = eigen_guarded("chair_shimmy", jac)
    order = np.argsort(-values.real, axis=-1)
    values = np.take_along_axis(values, order, axis=-1)
    vectors = np.take_along_axis(vectors, order[:, None, :], axis=-1)
    share = swivel_share(values, vectors, [names[j] for j in keep], speeds)
    kinds = mode_kinds(values, share)
    oscillating = np.abs(values.imag) > 1e-9 * np.abs(values)
    # of a conjugate pair, the one with the positive imaginary part (its frequency)
    candidate = np.where(oscillating & (values.imag > 0) & (share > SHIMMY_SHARE), values.real, -np.inf)
    pick = np.argmax(candidate, axis=-1)
    found = np.isfinite(np.take_along_axis(candidate, pick[:, None], axis=-1)[:, 0])
    shimmy = np.where(found, np.take_along_axis(values, pick[:, None], axis=-1)[:, 0], np.nan)
    critical = []
    order = np.argsort(speeds)
    s, real = speeds[order], shimmy.real[order]
    for i in range(len(s) - 1):
        if np.isfinite(real[i]) and np.isfinite(real[i + 1]) and np.sign(real[i]) != np.sign(real[i + 1]):
            critical.append(float(s[i] - real[i] * (s[i + 1] - s[i]) / (real[i + 1] - real[i])))
    normal = model._balance(list(base[3 : 3 + n]), list(base[3 + 2 * n :])).normal
    towed = np.stack(
        [
            towed_castor_stability(
                m.castor,
                speeds,
                normal_force=np.broadcast_to(normal[2 + i], speeds.shape),
                tire=tire,
                swivel_inertia=inertia[i],
                swivel_damping=damping[i],
                rolling_resistance=m.rolling_resistance,
            ).eigenvalues
            for i, m in enumerate(vehicle.castors)
        ],
        axis=1,
    )
    return ChairShimmy(
        speed=speeds,
        eigenvalues=values,
        swivel_share=share,
        shimmy_eigenvalue=shimmy,
        shimmy_frequency=np.abs(shimmy.imag) / (2 * math.pi),
        max_real=values.real[:, 0],
        stable=values.real[:, 0] < 0,
        critical_speeds=tuple(critical),
        towed_eigenvalues=towed,
        states=tuple(names[j] for j in keep),
        jacobian=jac,
        equilibrium=base.T[:, keep],
        mode_kinds=kinds,
        unstable_modes=unstable_modes(s, values[order], kinds[order], share[order]),
    )


@dataclass(frozen=True, repr=False)
class ChairShimmyRun(ResultMixin):
    """A simulated run of the chair with shimmying castors (nonlinear, friction-limited tires).

    Attributes
    ----------
    time : ndarray (n,), s
    heading : ndarray (n,), rad
    speed : ndarray (n,), m/s
    yaw_rate : ndarray (n,), rad/s
    swivel : ndarray (n, n_castors), rad
    swivel_rate : ndarray (n, n_castors), rad/s
    slip : ndarray (n, n_castors), rad
        The lagged slip states alpha_eff.
    lateral_force : ndarray (n, n_castors), N
        Tire forces along t.
    equilibrium : ndarray (n_states,), SI
        Straight running, the run's start before the kick (full state, heading first).
    """

    time: np.ndarray
    heading: np.ndarray
    speed: np.ndarray
    yaw_rate: np.ndarray
    swivel: np.ndarray
    swivel_rate: np.ndarray
    slip: np.ndarray
    lateral_force: np.ndarray
    equilibrium: np.ndarray

    def columns(self):
        out = {k: getattr(self, k) for k in ("time", "heading", "speed", "yaw_rate")}
        for name in ("swivel", "swivel_rate", "slip", "lateral_force"):
            values = getattr(self, name)
            for i in range(values.shape[1]):
                out[f"{name}_{i}"] = values[:, i]
        return out


def simulate_chair_shimmy(
    vehicle: Vehicle,
    speed: float,
    *,
    tire: Tire,
    swivel_inertia=None,
    swivel_damping=0.0,
    swivel_friction=0.0,
    handle="side-bar",
    caregiver: Caregiver = Caregiver(),
    kick=0.01,
    duration: float = 2.0,
    sample_rate: float = 1000.0,
    rtol: float = 1e-9,
) -> ChairShimmyRun:
    """Integrate the chair of :func:`chair_shimmy` after a swivel kick (the nonlinear model).

    Parameters
    ----------
    vehicle : Vehicle
        A single vehicle.
    speed : float, m/s
        The speed the caregiver holds (> 0).
    tire : Tire
        The castors' tire.
    swivel_inertia, swivel_damping, handle, caregiver
        As for :func:`chair_shimmy`.
    swivel_friction : float or array_like (n_castors,), N m, optional
        Coulomb friction of the swivel bearings (default 0), smoothed as in the towed castor.
    kick : float or array_like (n_castors,), rad, optional
        Initial swivel offset of each castor from straight running (default 0.01).
    duration : float, s, optional
        Simulated time (default 2, at most 600).
    sample_rate : float, Hz, optional
        Output samples per second (default 1000; at most 1e5 samples in all).
    rtol : float, optional
        Relative tolerance of the integrator (dimensionless; default 1e-9).

    Returns
    -------
    ChairShimmyRun
    """

    if np.ndim(speed):
        raise ParameterError(f"simulate_chair_shimmy: one speed at a time, got shape {np.shape(speed)}")
    model, _speeds, _inertia, _damping = _setup(
        vehicle, speed, tire, swivel_inertia, swivel_damping, swivel_friction, handle, caregiver
    )
    n = model.n
    kick = _per_castor("kick", kick, n, "angle")
    duration = check_scalar("duration", duration, "positive", "time")
    sample_rate = check_scalar("sample_rate", sample_rate, "positive", "frequency")
    if duration > 600 or duration * sample_rate > 1e5 or duration * sample_rate < 2:
        raise ParameterError(
            f"duration = {duration} s at sample_rate = {sample_rate} Hz: give 2 to 1e5 samples and at most 600 s"
        )
    rtol = check_scalar("rtol", rtol, "positive")
    base = model.base[:, 0]
    start = base.copy()
    start[3 : 3 + n] += kick

    def rhs(_t, y):
        return model.rates(y[:, None, None])[:, 0, 0]

    samples = np.linspace(0.0, duration, int(round(duration * sample_rate)) + 1)
    solution = solve_ivp_guarded(
        rhs,
        (0.0, duration),
        start,
        what="simulate_chair_shimmy",
        method="LSODA",
        t_eval=samples,
        rtol=rtol,
        atol=rtol * 1e-3,
    )
    y = solution.y
    states = [np.zeros_like(y[0]), np.zeros_like(y[0]), *y]
    with np.errstate(divide="ignore", invalid="ignore"):
        _out, balance, _singular = rates(ARRAYS, model.chair, model.params(), solution.t, states, outputs=True)
    force = np.array([np.broadcast_to(f, solution.t.shape) for f in balance.lateral])
    return ChairShimmyRun(
        time=solution.t,
        heading=y[0],
        speed=y[1],
        yaw_rate=y[2],
        swivel=y[3 : 3 + n].T,
        swivel_rate=y[3 + n : 3 + 2 * n].T,
        slip=y[3 + 2 * n :].T,
        lateral_force=force.T,
        equilibrium=base,
    )
