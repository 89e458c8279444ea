"""Tipping: the grades, cross slopes and push forces at which a wheel lifts off.

In a maneuver, every normal force of the whole-body balance is affine in the gravity vector,
in the push force and in a vertical force at the handle (the balance is linear and none of
them moves the castors). A few solves give the coefficients; the limits follow from them:
in closed form for the forces, by a vectorized scan and bracketing root search for the
slopes (gravity's normal component is ``sqrt(1 - sin^2 grade - sin^2 cross_slope)``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._results import ResultMixin
from ..constants import GRAVITY, LIFT_OFF_TOL
from ..errors import ParameterError
from .chair import Chair
from .equations import Motion, solve_balance
from .maneuver import STRAIGHT, Maneuver, maneuver_motion
from .model import Vehicle
from .steady import solve_steady

__all__ = ["TippingLimits", "tipping_limits", "describe", "RestingLimits", "resting_limits"]

#: grades (or cross slopes) scanned on each side of the maneuver's before a lift-off is refined
SCAN = 90
#: swivel angles per castor of the scan for its least stable orientation (over the full circle)
ORIENTATIONS = 36
#: half-widths (rad) of the finer scans about the best orientation found, 21 angles each
REFINE = (math.radians(10.0), math.radians(1.0), math.radians(0.1), math.radians(0.01))
#: sweeps over the castors (each castor's orientation is searched with the others held)
SWEEPS = 2


@dataclass(frozen=True, repr=False)
class TippingLimits(ResultMixin):
    """How far a maneuver is from tipping the vehicle.

    Each limit is the interval around the maneuver's own value in which every wheel stays on the
    ground, the other quantities kept; ``-inf``/``inf`` where no wheel lifts off on that side (up
    to a vertical ground for the slopes), NaN where the maneuver itself lifts a wheel. The
    ``*_wheel`` fields give the index (into ``wheels``) of the wheel that lifts off at each end,
    -1 where none does.

    Attributes
    ----------
    wheels : tuple of str
        Wheel names: rear-left, rear-right, then the castors.
    normal_force : ndarray (..., n_wheels), N
        Normal forces in the maneuver itself.
    grade : ndarray (..., 2), rad
        Lowest and highest grade (steady motion at the maneuver's speed and turn, the push
        holding the speed).
    grade_wheel : ndarray (..., 2) of int
        Index of the wheel that lifts off at each grade limit.
    cross_slope : ndarray (..., 2), rad
        Lowest and highest cross slope.
    cross_slope_wheel : ndarray (..., 2) of int
        Index of the wheel that lifts off at each cross-slope limit.
    push_force : ndarray (..., 2), N
        Lowest and highest push at the handle (along the push direction) while the chair
        accelerates or brakes under it, the caregiver's free moment holding the heading.
    push_force_wheel : ndarray (..., 2) of int
        Index of the wheel that lifts off at each push limit.
    push_vertical : ndarray (..., 2), N
        Lowest (pressing down) and highest (lifting) vertical force at the handle in steady
        motion.
    push_vertical_wheel : ndarray (..., 2) of int
        Index of the wheel that lifts off at each vertical-force limit.
    resting : RestingLimits or None
        The chair at rest, rear wheels braked: the grade and cross-slope limits with the castors
        trailing and with each castor at its least stable swivel (:func:`resting_limits`); None
        unless asked for (``tipping_limits(..., resting=True)``).
    """

    wheels: tuple
    normal_force: np.ndarray
    grade: np.ndarray
    grade_wheel: np.ndarray
    cross_slope: np.ndarray
    cross_slope_wheel: np.ndarray
    push_force: np.ndarray
    push_force_wheel: np.ndarray
    push_vertical: np.ndarray
    push_vertical_wheel: np.ndarray
    resting: RestingLimits | None = None


def _per_wheel(normal, shape) -> np.ndarray:
    """Normal forces (wheels first) broadcast to ``shape`` with the wheels last."""
    normal = np.asarray(normal)
    padded = normal.reshape(normal.shape[:1] + (1,) * (len(shape) - normal.ndim + 1) + normal.shape[1:])
    return np.moveaxis(np.broadcast_to(padded, (normal.shape[0], *shape)), 0, -1)


def _linear_limits(base, slope, value, shape):
    """Interval of ``s`` around ``value`` with ``base + slope (s - value) >= 0`` for every wheel.

    ``base`` and ``slope`` have the wheels on a trailing axis. Returns limits (..., 2) and the
    limiting wheels (..., 2).
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        root = value[..., None] - base / slope
    upper = np.where(slope < 0, root, np.inf)
    lower = np.where(slope > 0, root, -np.inf)
    limits = np.stack([lower.max(axis=-1), upper.min(axis=-1)], axis=-1)
    wheel = np.stack(
        [
            np.where(np.isfinite(limits[..., 0]), lower.argmax(axis=-1), -1),
            np.where(np.isfinite(limits[..., 1]), upper.argmin(axis=-1), -1),
        ],
        axis=-1,
    )
    return np.broadcast_to(limits, (*shape, 2)), np.broadcast_to(wheel, (*shape, 2))


def _slope_limits(coefficients, start, other, shape, refine=True):
    """Lowest and highest slope angle around ``start`` with every wheel down.

    ``coefficients`` = (n0, along, across, normal), wheels on a trailing axis: the normal force
    is ``n0 + along g_along + across g_across + normal g_normal`` with ``g_along = -G sin(angle)``,
    ``g_across = -G sin(other)``, ``g_normal = -G sqrt(1 - sin^2 angle - sin^2 other)``. Without
    ``refine`` the root is interpolated linearly in the scan's bracket (for searches that rank
    many states; error about 1e-4 rad).
    """

    n0, along, across, normal = coefficients
    start = np.broadcast_to(start, shape)[..., None]
    other = np.broadcast_to(other, shape)[..., None]
    edge = np.arcsin(np.sqrt(np.maximum(1.0 - np.sin(other) ** 2, 0.0))) * (1 - 1e-12)

    def force(angle, n0, along, across, normal, other):
        gnormal = np.sqrt(np.maximum(1.0 - np.sin(angle) ** 2 - np.sin(other) ** 2, 0.0))
        return n0 - GRAVITY * (along * np.sin(angle) + across * np.sin(other) + normal * gnormal)

    args = np.broadcast_arrays(n0, along, across, normal, other)
    limits, wheels = [], []
    for side in (-1.0, 1.0):
        end = side * edge
        fractions = np.linspace(0.0, 1.0, SCAN + 1).reshape((-1,) + (1,) * len(args[0].shape))
        grid = start + (end - start) * fractions
        values = force(grid, *args)
        below = values < 0
        first = np.argmax(below, axis=0)
        crossed = np.any(below, axis=0)
        low = np.take_along_axis(grid, np.maximum(first - 1, 0)[None], axis=0)[0]
        high = np.take_along_axis(grid, first[None], axis=0)[0]
        root = np.full(low.shape, np.inf * side)
        if np.any(crossed) and refine:
            from ..roots import find_root

            refined = find_root(force, np.where(crossed, low, high), high, xtol=1e-13, args=tuple(args))
            root = np.where(crossed, refined, root)
        elif np.any(crossed):
            f_low, f_high = force(low, *args), force(high, *args)
            with np.errstate(invalid="ignore", divide="ignore"):
                interpolated = low + (high - low) * f_low / (f_low - f_high)
            root = np.where(crossed, np.where(np.isfinite(interpolated), interpolated, high), root)
        pick = np.argmax(root, axis=-1) if side < 0 else np.argmin(root, axis=-1)
        value = np.take_along_axis(root, pick[..., None], axis=-1)[..., 0]
        limits.append(value)
        wheels.append(np.where(np.isfinite(value), pick, -1))
    return np.stack(limits, axis=-1), np.stack(wheels, axis=-1)


def tipping_limits(
    vehicle: Vehicle,
    maneuver: Maneuver = STRAIGHT,
    *,
    handle="side-bar",
    push_direction=0.0,
    push_vertical=0.0,
    resting: bool = False,
) -> TippingLimits:
    """Grades, cross slopes and push forces at which a wheel of ``vehicle`` lifts off in ``maneuver``.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle; array-valued fields broadcast.
    maneuver : Maneuver, optional
        The maneuver whose limits are sought (default straight at 0.83 m/s, level).
    handle : str or Handle, optional
        Where the caregiver pushes (default ``"side-bar"``).
    push_direction : float or array_like, rad, optional
        Direction of the horizontal push from b1 about b3 (default 0).
    push_vertical : float or array_like, N, optional
        Vertical force at the handle in the maneuver (default 0).
    resting : bool, optional
        Also the limits at rest with each castor at its least stable swivel (:func:`resting_limits`,
        about half a second; default False: ``resting`` is None).

    Returns
    -------
    TippingLimits
        The limit intervals (rad, N) and the wheel that lifts off at each end.
    """
    if not isinstance(maneuver, Maneuver):
        raise ParameterError(f"maneuver: expected a Maneuver, got {type(maneuver).__name__}")
    common = dict(handle=handle, push_direction=push_direction, on_undefined="raise")
    steady = solve_steady(vehicle, maneuver, push_vertical=push_vertical, **common)
    shape = steady.shape
    names = steady.chair.names
    here = _per_wheel(steady.normal, shape)
    scale = np.abs(here).sum(axis=-1, keepdims=True)
    tipped = np.any(here < -LIFT_OFF_TOL * scale, axis=-1)

    # slopes: normal forces affine in the gravity vector
    def with_gravity(gravity):
        state = solve_steady(vehicle, maneuver, push_vertical=push_vertical, gravity=gravity, **common)
        return _per_wheel(state.normal, shape)

    n0 = with_gravity((0.0, 0.0, 0.0))
    per = [with_gravity(tuple(1.0 if i == j else 0.0 for i in range(3))) - n0 for j in range(3)]
    grade, grade_wheel = _slope_limits((n0, per[0], per[1], per[2]), maneuver.grade, maneuver.cross_slope, shape)
    cross, cross_wheel = _slope_limits((n0, per[1], per[0], per[2]), maneuver.cross_slope, maneuver.grade, shape)

    # a vertical force at the handle, in steady motion
    lifted = _per_wheel(
        solve_steady(vehicle, maneuver, push_vertical=np.asarray(push_vertical) + 1.0, **common).normal, shape
    )
    vertical, vertical_wheel = _linear_limits(here, lifted - here, np.broadcast_to(push_vertical, shape) + 0.0, shape)

    # the push: the chair accelerates under it, the free moment holds the heading
    speed, yaw_rate, gravity = maneuver_motion(maneuver)
    handle_point = vehicle.handle(handle)

    def pushed(push):
        motion = Motion(
            speed=speed,
            yaw_rate=yaw_rate,
            gravity=tuple(gravity),
            handle=(handle_point.x, handle_point.y, handle_point.z),
            push_direction=push_direction,
            push_vertical=push_vertical,
            swivel=steady.swivels,
            swivel_rate=None,
            slip=None,
            rolling_sign=np.sign,
        )
        result = solve_balance(steady.chair, motion, push=push, yaw_acceleration=0.0)
        return _per_wheel(np.array([np.broadcast_to(n, shape) for n in result.normal]), shape)

    push0 = np.broadcast_to(steady.balance.push, shape)
    at_push = pushed(push0)
    push, push_wheel = _linear_limits(at_push, pushed(push0 + 1.0) - at_push, push0 + 0.0, shape)

    def masked(limits, wheel):
        return (np.where(tipped[..., None], np.nan, limits), np.where(tipped[..., None], -1, wheel))

    grade, grade_wheel = masked(grade, grade_wheel)
    cross, cross_wheel = masked(cross, cross_wheel)
    push, push_wheel = masked(push, push_wheel)
    vertical, vertical_wheel = masked(vertical, vertical_wheel)
    return TippingLimits(
        wheels=names,
        normal_force=here.copy(),
        grade=grade,
        grade_wheel=grade_wheel,
        cross_slope=cross,
        cross_slope_wheel=cross_wheel,
        push_force=push.copy(),
        push_force_wheel=push_wheel.copy(),
        push_vertical=vertical.copy(),
        push_vertical_wheel=vertical_wheel.copy(),
        resting=resting_limits(vehicle) if resting else None,
    )


def describe(limits: TippingLimits, index=()) -> str:
    """One line naming each limit and its wheel, for messages and reports.

    Parameters
    ----------
    limits : TippingLimits
        From :func:`tipping_limits`.
    index : tuple, optional
        Which state of an array-valued result.

    Returns
    -------
    str
        E.g. ``"grade -3.7 to +9.1 deg (castor front, rear-left), ..."``.
    """

    def name(i):
        return limits.wheels[i] if i >= 0 else "none"

    parts = []
    for label, field, unit, factor in (
        ("grade", "grade", "deg", 180 / np.pi),
        ("cross slope", "cross_slope", "deg", 180 / np.pi),
        ("push", "push_force", "N", 1.0),
        ("vertical force", "push_vertical", "N", 1.0),
    ):
        low, high = (float(v) * factor for v in getattr(limits, field)[index])
        wheels = getattr(limits, f"{field}_wheel")[index]
        parts.append(f"{label} {low:+.3g} to {high:+.3g} {unit} ({name(int(wheels[0]))}, {name(int(wheels[1]))})")
    return "; ".join(parts)


# ---------------------------------------------------------------------------- at rest, castors anywhere
@dataclass(frozen=True, repr=False)
class RestingLimits(ResultMixin):
    """Grade and cross-slope limits of the chair at rest, rear wheels braked (the tilting-platform test).

    A parked or starting chair may stand with its castors pointing anywhere; each castor's contact
    point moves with its swivel, so the support polygon, and with more than three wheels the load
    sharing, change. ``*_trailing`` are the limits with the castors trailing for forward motion
    (their steady straight swivel); the others with each castor at its least stable swivel for
    that limit, found by scanning each castor's swivel over the full circle and refining it, the
    other castors held, for :data:`SWEEPS` sweeps.

    Attributes
    ----------
    wheels : tuple of str
        Wheel names: rear-left, rear-right, then the castors.
    grade_trailing, cross_slope_trailing : ndarray (..., 2), rad
        Lowest (facing downhill: tipping forward; to the right) and highest limit, castors trailing;
        -inf/inf where no wheel lifts off, NaN where a wheel is off already.
    grade_trailing_wheel, cross_slope_trailing_wheel : ndarray (..., 2) of int
        Index (into ``wheels``) of the wheel that lifts off at each end, -1 where none.
    grade, cross_slope : ndarray (..., 2), rad
        The same limits with the castors at their least stable swivel for each end.
    grade_wheel, cross_slope_wheel : ndarray (..., 2) of int
        Index of the wheel that lifts off there.
    grade_swivel, cross_slope_swivel : ndarray (..., 2, n_castors), rad
        Each castor's least stable swivel at each end (swivel 0: trailing straight back).
    """

    wheels: tuple
    grade_trailing: np.ndarray
    grade_trailing_wheel: np.ndarray
    cross_slope_trailing: np.ndarray
    cross_slope_trailing_wheel: np.ndarray
    grade: np.ndarray
    grade_wheel: np.ndarray
    cross_slope: np.ndarray
    cross_slope_wheel: np.ndarray
    grade_swivel: np.ndarray
    cross_slope_swivel: np.ndarray


def _resting_slope_limits(chair: Chair, swivel, shape, refine=True):
    """(grade, grade_wheel, cross, cross_wheel) of the braked chair at rest, swivel (n, *shape).

    At rest nothing rolls, and for given swivels the chassis' attitude is fixed: the normal forces
    are affine in the gravity vector.
    """

    def normal(gravity):
        motion = Motion(
            speed=0.0,
            yaw_rate=0.0,
            gravity=gravity,
            handle=(0.0, 0.0, 0.0),
            push_direction=0.0,
            push_vertical=0.0,
            swivel=tuple(swivel),
            swivel_rate=None,
            slip=None,
            rolling_sign=np.sign,
        )
        result = solve_balance(chair, motion, forward_acceleration=0.0, yaw_acceleration=0.0)
        return _per_wheel(np.array([np.broadcast_to(n, shape) for n in result.normal]), shape)

    n0 = normal((0.0, 0.0, 0.0))
    per = [normal(tuple(1.0 if i == j else 0.0 for i in range(3))) - n0 for j in range(3)]
    zero = np.zeros(shape)
    grade = _slope_limits((n0, per[0], per[1], per[2]), zero, zero, shape, refine)
    cross = _slope_limits((n0, per[1], per[0], per[2]), zero, zero, shape, refine)
    level = n0 + per[2] * -GRAVITY
    tipped = np.any(level < -LIFT_OFF_TOL * np.abs(level).sum(axis=-1, keepdims=True), axis=-1)
    nan = np.where(tipped[..., None], np.nan, 0.0)
    return grade[0] + nan, grade[1], cross[0] + nan, cross[1]


def resting_limits(vehicle: Vehicle) -> RestingLimits:
    """The chair at rest on a slope, rear wheels braked, with its castors trailing and at their least stable swivel.

    The brakes hold the chair: the balance solves for the rear wheels' longitudinal force and
    their yaw moment (a push and a free moment at the rear axle's midpoint on the ground, which
    have no moment about any line on the ground). The castors carry the lateral force their
    swivel equilibrium asks for, as in the rest of the model.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle; array-valued fields broadcast.

    Returns
    -------
    RestingLimits
    """
    inputs = [
        vehicle.mass,
        vehicle.yaw_inertia,
        *vehicle.center_of_mass,
        *(getattr(m.castor, name) for m in vehicle.castors for name in ("cant", "rake", "trail")),
        *(getattr(m, name) for m in vehicle.castors for name in ("x", "y")),
    ]
    shape = np.broadcast_shapes(*(np.shape(x) for x in inputs))
    n = len(vehicle.castors)
    trailing = solve_steady(vehicle, STRAIGHT, on_undefined="nan")
    start = np.broadcast_to(np.array([np.broadcast_to(sw, trailing.shape) for sw in trailing.swivels]), (n, *shape))
    chair0 = Chair.of(vehicle, ndim=len(shape))
    grade_t, grade_tw, cross_t, cross_tw = _resting_slope_limits(chair0, start, shape)
    # ends: grade low, grade high, cross low, cross high; each its own castor swivels; scanned on an axis
    body = Chair.of(vehicle, ndim=len(shape) + 2)
    current = np.broadcast_to(start[:, None, None], (n, 4, 1, *shape)).copy()
    ends = np.arange(4).reshape((4, 1) + (1,) * len(shape))
    columns = np.array([0, 1, 0, 1]).reshape(ends.shape)

    def scores(swivel):
        grade, _gw, cross, _cw = _resting_slope_limits(body, swivel, swivel.shape[1:], refine=False)
        picked = np.where(
            ends < 2,
            np.take_along_axis(grade, columns[..., None], axis=-1)[..., 0],
            np.take_along_axis(cross, columns[..., None], axis=-1)[..., 0],
        )
        return np.where(np.isnan(picked), 0.0, np.where(columns == 0, -picked, picked))  # the margin left

    for _sweep in range(SWEEPS):
        for k in range(n):
            for step in (None, *REFINE):
                if step is None:
                    angles = np.linspace(-math.pi, math.pi, ORIENTATIONS, endpoint=False)
                    trial = np.broadcast_to(angles.reshape((1, -1) + (1,) * len(shape)), (4, ORIENTATIONS, *shape))
                else:
                    trial = current[k] + np.linspace(-step, step, 21).reshape((1, -1) + (1,) * len(shape))
                swivel = np.broadcast_to(current, (n, *trial.shape)).copy()
                swivel[k] = trial
                best = np.argmin(scores(swivel), axis=1)[:, None]
                current[k] = np.take_along_axis(trial, best, axis=1)
    grade, grade_w, cross, cross_w = _resting_slope_limits(body, current, current.shape[1:])

    def end(limits, wheels, e, column):
        return limits[e, 0, ..., column], wheels[e, 0, ..., column]

    (g0, gw0), (g1, gw1) = end(grade, grade_w, 0, 0), end(grade, grade_w, 1, 1)
    (c0, cw0), (c1, cw1) = end(cross, cross_w, 2, 0), end(cross, cross_w, 3, 1)
    swivels = np.angle(np.exp(1j * np.moveaxis(current[:, :, 0], 0, -1)))  # (4, *shape, n)
    return RestingLimits(
        wheels=chair0.names,
        grade_trailing=grade_t,
        grade_trailing_wheel=grade_tw,
        cross_slope_trailing=cross_t,
        cross_slope_trailing_wheel=cross_tw,
        grade=np.stack([g0, g1], axis=-1),
        grade_wheel=np.stack([gw0, gw1], axis=-1),
        cross_slope=np.stack([c0, c1], axis=-1),
        cross_slope_wheel=np.stack([cw0, cw1], axis=-1),
        grade_swivel=np.stack([swivels[0], swivels[1]], axis=-2),
        cross_slope_swivel=np.stack([swivels[2], swivels[3]], axis=-2),
    )
