"""The chair pushed by a caregiver as a system of first-order equations: its state's rate.

The state is ``[X, Y, heading, speed, yaw_rate, swivel_1 .. swivel_n]`` (the rear-axle midpoint's
world position, the heading of b1 from the world x axis, forward speed, yaw rate, each castor's
swivel), on a compliant tire followed by each castor's swivel rate and lagged slip, and then
the energy accumulators (work of the push, of the free moment and of gravity, the rolling loss,
the lift work and the swivel bearings' loss). :func:`rates` computes its rate from the chair's
equations (:func:`castorlab.vehicle.equations.solve`) and the caregiver's law; the one function
serves a single run, compiled to straight-line float code (:mod:`castorlab.trace`), a batch of
runs on arrays, the linearization (its Jacobian) and the shimmy analysis.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from types import SimpleNamespace

import numpy as np

from ..constants import GRAVITY
from ..trace import compile_function
from .chair import CastorPart, Chair
from .equations import Motion, solve

__all__ = [
    "Parameters",
    "PARAMETER_NAMES",
    "rates",
    "state_size",
    "compiled_rates",
    "batch_rates",
    "ROLLING_SMOOTHING",
    "kinetic_energy",
    "flatten_chair",
    "take_chair",
    "ACCUMULATORS",
]

#: m/s: rolling resistance ramps in as tanh(speed / this) (avoids a jump at rest)
ROLLING_SMOOTHING = 0.02
#: the energy accumulators that follow the motion in the state, in order (J)
ACCUMULATORS = ("push_work", "free_moment_work", "gravity_work", "rolling_loss", "lift_work", "swivel_loss")
#: the caregiver's and the maneuver's numbers the rate needs, in order
PARAMETER_NAMES = (
    "hx",
    "hy",
    "hz",
    "target_speed",
    "slope0",
    "slope1",
    "feedforward",
    "free_moment_offset",
    "start_speed",
    "speed_gain",
    "ramp_time",
    "max_force",
    "force",
    "push_direction",
    "push_vertical",
    "heading_gain",
    "heading_damping",
)


@dataclass(frozen=True)
class Parameters:
    """The caregiver's law and the maneuver, as numbers (floats for one run, flat arrays for a batch).

    Attributes
    ----------
    hx, hy, hz : float or ndarray, m
        The handle.
    target_speed : float or ndarray, m/s
    slope0, slope1 : float or ndarray
        Sines of the grade and the cross slope at the start heading (dimensionless).
    feedforward : float or ndarray, N
        The steady push at the target speed (the speed-holding law's offset).
    free_moment_offset : float or ndarray, N m
    start_speed : float or ndarray, m/s
        Where the target speed's ramp starts.
    speed_gain : float or ndarray, N s/m
    ramp_time : float or ndarray, s
    max_force, force : float or ndarray, N
    push_direction : float or ndarray, rad
    push_vertical : float or ndarray, N
    heading_gain : float or ndarray, N m/rad
    heading_damping : float or ndarray, N m s/rad
    speed_mode : bool
        True: hold the speed; False: a constant force.
    """

    hx: float | np.ndarray
    hy: float | np.ndarray
    hz: float | np.ndarray
    target_speed: float | np.ndarray
    slope0: float | np.ndarray
    slope1: float | np.ndarray
    feedforward: float | np.ndarray
    free_moment_offset: float | np.ndarray
    start_speed: float | np.ndarray
    speed_gain: float | np.ndarray
    ramp_time: float | np.ndarray
    max_force: float | np.ndarray
    force: float | np.ndarray
    push_direction: float | np.ndarray
    push_vertical: float | np.ndarray
    heading_gain: float | np.ndarray
    heading_damping: float | np.ndarray
    speed_mode: bool


def state_size(chair: Chair) -> int:
    """Components of the motion's state (the accumulators not counted; a count).

    Parameters
    ----------
    chair : Chair

    Returns
    -------
    int
    """
    return 5 + (3 if chair.tire is not None else 1) * chair.n


def _push(xp, p: Parameters, t, v):
    if not p.speed_mode:
        return p.force + 0.0 * v
    positive = p.ramp_time > 0
    ramp = xp.where(positive, xp.minimum(t / xp.where(positive, p.ramp_time, 1.0), 1.0), 1.0)
    target = p.start_speed + ramp * (p.target_speed - p.start_speed)
    return xp.minimum(xp.maximum(p.feedforward + p.speed_gain * (target - v), -p.max_force), p.max_force)


def rates(xp, chair: Chair, p: Parameters, t, y, outputs: bool = False, flat=None):
    """The rate of the state ``y`` (motion and accumulators) at time ``t``.

    Parameters
    ----------
    xp : types.SimpleNamespace
        A number namespace (:mod:`castorlab.numbers`, or :data:`castorlab.trace.TRACED`).
    chair : Chair
    p : Parameters
    t : float or ndarray, s
    y : sequence of float or ndarray
        The state, SI units.
    outputs : bool, optional
        Also return the solved :class:`~castorlab.vehicle.equations.Balance` and the singular mask.
    flat : bool or None, optional
        Passed to :func:`castorlab.vehicle.equations.solve` (False when tracing).

    Returns
    -------
    list
        The rates (SI units per second); with ``outputs`` a tuple ``(rates, balance, singular)``.
    """
    n = chair.n
    heading, v, r = y[2], y[3], y[4]
    ch, sh = xp.cos(heading), xp.sin(heading)
    up_x, up_y = p.slope0 * ch + p.slope1 * sh, -p.slope0 * sh + p.slope1 * ch
    gx, gy = -GRAVITY * up_x, -GRAVITY * up_y
    gz = -xp.sqrt(GRAVITY * GRAVITY - gx * gx - gy * gy)
    push = _push(xp, p, t, v)
    free = p.free_moment_offset - p.heading_gain * heading - p.heading_damping * r
    compliant = chair.tire is not None
    motion = Motion(
        speed=v,
        yaw_rate=r,
        gravity=(gx, gy, gz),
        handle=(p.hx, p.hy, p.hz),
        push_direction=p.push_direction,
        push_vertical=p.push_vertical,
        swivel=tuple(y[5 : 5 + n]),
        swivel_rate=tuple(y[5 + n : 5 + 2 * n]) if compliant else None,
        slip=tuple(y[5 + 2 * n : 5 + 3 * n]) if compliant else None,
        rolling_sign=lambda u: xp.tanh(u / ROLLING_SMOOTHING),
    )
    balance, singular = solve(
        xp,
        chair,
        motion,
        dict(push=push, free_moment=free, forward_acceleration=None, yaw_acceleration=None),
        flat=flat,
    )
    out = [v * ch, v * sh, r, balance.forward_acceleration, balance.yaw_acceleration, *balance.swivel_rate]
    if compliant:
        out += [*balance.swivel_acceleration, *balance.slip_rate]
    pw = balance.powers
    out += [pw["push"], pw["free_moment"], pw["gravity"], pw["rolling_loss"], pw["lift"], pw["swivel_loss"]]
    return (out, balance, singular) if outputs else out


def compiled_rates(chair: Chair, p: Parameters):
    """:func:`rates` of one run (a float chair and parameters) compiled to a function of floats.

    Parameters
    ----------
    chair : Chair
        A float chair (:meth:`Chair.of` with ``floats=True``).
    p : Parameters
        Float parameters.

    Returns
    -------
    callable
        ``f(t, y) -> ndarray`` of the rates, as :func:`scipy.integrate.solve_ivp` calls it.
    """
    size = state_size(chair) + len(ACCUMULATORS)

    def traced(xp, inputs):
        return rates(xp, chair, p, inputs[0], inputs[1:], flat=False)

    compiled = compile_function(traced, 1 + size, "chair_rates")

    def f(t, y):
        return np.array(compiled(t, *y.tolist()))

    f.source = compiled.source  # type: ignore[attr-defined]  # a function takes attributes; mypy's has none
    return f


def batch_rates(chair: Chair, p: Parameters):
    """:func:`rates` of a flat batch (:func:`flatten_chair`) compiled to code over arrays, or None.

    A parameter the same in every run of the batch is folded into the code as a constant (a
    population varies a few: the mass, a cant, the handle's height); the others, the time and the
    state are the code's inputs. The code gives the evaluated rates (:data:`~castorlab.numbers.ARRAYS`)
    to the last bit but for a zero's sign (:mod:`castorlab.trace`). A chair on a compliant tire is
    evaluated, not compiled (None).

    Parameters
    ----------
    chair : Chair
        A flat batch chair.
    p : Parameters
        Flat batch parameters (arrays of the runs, or floats).

    Returns
    -------
    callable or None
        ``rates_of(index)``: for the runs ``index`` (int array), ``f(t, y)`` with ``t`` (k,) s and
        ``y`` (n_state, k) returning the rates (n_state, k).
    """
    if chair.tire is not None:
        return None
    varying = []

    def mark(value):
        v = np.asarray(value, dtype=float)
        if v.ndim == 0 or v.size == 0 or np.all(v == v.reshape(-1)[0]):
            return float(v.reshape(-1)[0]) if v.size else 0.0
        varying.append(v.reshape(-1))
        return _Input(len(varying) - 1)

    marked = _map_leaves(chair, mark)
    numbers = {name: mark(getattr(p, name)) for name in PARAMETER_NAMES}
    size = state_size(marked) + len(ACCUMULATORS)
    count = 1 + size + len(varying)

    def traced(xp, inputs):
        given = inputs[1 + size :]

        def put(value):
            return given[value.index] if isinstance(value, _Input) else value

        traced_chair = replace(_map_leaves(marked, put), xp=xp)
        traced_p = Parameters(**{name: put(v) for name, v in numbers.items()}, speed_mode=p.speed_mode)
        return rates(xp, traced_chair, traced_p, inputs[0], inputs[1 : 1 + size], flat=False)

    compiled = compile_function(traced, count, "chair_batch_rates", target="arrays")

    def rates_of(index):
        parts = [v[index] for v in varying]

        def f(t, y):
            with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
                out = compiled(np.broadcast_to(np.asarray(t, dtype=float), y.shape[1:]).copy(), *y, *parts)
            return np.stack(np.broadcast_arrays(*out, np.empty(y.shape[1:]))[:-1])

        return f

    return rates_of


class _Input:
    """A batch parameter that varies over the runs: the number of its input in the compiled code."""

    __slots__ = ("index",)

    def __init__(self, index: int):
        self.index = index


def kinetic_energy(xp, chair: Chair, balance, v, r, swivel_rates):
    """Kinetic energy of the chassis and the castor bodies (J).

    Parameters
    ----------
    xp : types.SimpleNamespace
        A number namespace.
    chair : Chair
    balance : Balance
        The solved equations at the state (for the castors' frames and mounts).
    v, r : float or ndarray, m/s and rad/s
        Forward speed and yaw rate.
    swivel_rates : sequence, rad/s
        Each castor's swivel rate.

    Returns
    -------
    float or ndarray, J
    """
    from ..castor.frames import cross, dot

    xc, yc = balance.chassis_com[0], balance.chassis_com[1]
    energy = 0.5 * chair.mass * ((v - r * yc) ** 2 + (r * xc) ** 2) + 0.5 * chair.yaw_inertia * r * r
    for part, g, mount, omega in zip(chair.castors, balance.frames, balance.mounts, swivel_rates):
        mass = part.mass
        if mass is None:
            continue
        w, s = g.w, g.s
        fork = tuple(-mass.fork_com_behind * g.f1[i] - mass.fork_com_below * w[i] for i in range(3))
        for m, point in ((mass.fork_mass, fork), (mass.wheel_mass, g.r_a)):
            p = (mount[0] + point[0], mount[1] + point[1])
            wr = cross(w, point)
            velocity = (v - r * p[1] + omega * wr[0], r * p[0] + omega * wr[1], omega * wr[2])
            energy = energy + 0.5 * m * dot(velocity, velocity)
        spin = (omega * w[0], omega * w[1], r + omega * w[2])  # Omega = r b3 + omega w
        along_w, along_s = dot(spin, w), dot(spin, s)
        i_d = 0.5 * mass.wheel_inertia
        energy = energy + 0.5 * (
            mass.fork_inertia * along_w * along_w
            + i_d * dot(spin, spin)
            + (mass.wheel_inertia - i_d) * along_s * along_s
        )
    return energy


# ---------------------------------------------------------------------------- batches
def _map_leaves(chair: Chair, function) -> Chair:
    """The chair with ``function`` applied to every numeric field (the castors' too)."""

    def namespace(ns):
        if ns is None:
            return None
        return SimpleNamespace(**{k: (function(v) if k != "free_axle" else v) for k, v in vars(ns).items()})

    parts = tuple(
        replace(
            part,
            design=namespace(part.design),
            mass=namespace(part.mass),
            **{f.name: function(getattr(part, f.name)) for f in fields(CastorPart) if f.name not in ("design", "mass")},
        )
        for part in chair.castors
    )
    numbers = {
        f.name: function(getattr(chair, f.name))
        for f in fields(Chair)
        if f.name
        in ("mass", "yaw_inertia", "half", "rear_radius", "rear_rolling_resistance", "rear_stiffness", "mean_stiffness")
    }
    return replace(chair, castors=parts, com=tuple(function(c) for c in chair.com), **numbers)


def flatten_chair(chair: Chair, shape: tuple) -> Chair:
    """A batch chair's arrays broadcast to ``shape`` and flattened to one axis of runs.

    Parameters
    ----------
    chair : Chair
        An array chair whose fields broadcast to ``shape``.
    shape : tuple of int
        The batch's shape.

    Returns
    -------
    Chair
        The same chair, every numeric field a flat array of ``prod(shape)`` runs.
    """
    return _map_leaves(chair, lambda v: np.broadcast_to(np.asarray(v, dtype=float), shape).reshape(-1).copy())


def take_chair(chair: Chair, index) -> Chair:
    """The runs ``index`` of a flat batch chair (:func:`flatten_chair`).

    Parameters
    ----------
    chair : Chair
        A flat batch chair.
    index : ndarray of int
        Runs to keep (a count each).

    Returns
    -------
    Chair
    """
    return _map_leaves(chair, lambda v: v[index])
