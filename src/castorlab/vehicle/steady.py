"""Steady motion of a vehicle: straight, constant-radius turns and slopes (spec sections 6, 8, 9).

For a maneuver at constant speed the castor swivel angles follow from their
no-slip kinematics alone; then the contact points give the static normal
forces (with load transfer from gravity on slopes and centripetal inertia at
the height of the center of mass), the core gives each castor's full loads,
and the planar balance of the vehicle is linear in the three unknowns::

    x:  P cos(a) + sum rear F_x + sum castor F_x + F_cx = 0
    y:  P sin(a) + F_rear + sum castor F_y + F_cy = 0
    z:  M_push + M_free + sum rear (-y F_x) + sum castor (x F_y - y F_x + M_z) + M_c = 0

with P the push force along direction a at the handle, F_rear the lateral
reaction of the rear axle (acting on the axle line, so with no moment about
the origin) and M_free the caregiver's free moment (positive counter-clockwise
seen from above). F_c and M_c are gravity plus d'Alembert inertia at the
center of mass. Normal forces neglect the tipping moments of the push force
and of the castor moments (small against the weight).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._results import ResultMixin
from ..castor.geometry import geometry
from ..castor.loads import Loads, loads
from ..castor.swivel import steady_swivel
from ..constants import GRAVITY, MAX_SPEED
from ..errors import ParameterError, UndefinedStateError
from ..validation import check_array, check_at_most, check_instance, reject_unknown
from .model import Vehicle, normal_forces

__all__ = ["Maneuver", "SteadyState", "steady_state", "gravity_vector", "STRAIGHT", "DEFAULT_PROFILE", "read_profile"]


@dataclass(frozen=True)
class Maneuver:
    """A steady maneuver.

    Parameters
    ----------
    turn_radius : float, m
        Signed radius of the path of the rear-axle midpoint; positive turns
        left when moving forward; ``inf`` (default) is straight.
    direction : {'forward', 'backward'}
        Direction of travel.
    speed : float, m/s
        Speed of the rear-axle midpoint, >= 0 (default 0.83, 3 km/h).
    grade : float, rad
        Slope along b1: positive when the vehicle faces uphill.
    cross_slope : float, rad
        Slope along b2: positive when the left side (+b2) is higher, so that
        gravity pulls to the right.
    weight : float
        Weight of this maneuver in a use profile, >= 0.
    name : str
        A label for tables.
    """

    turn_radius: float = math.inf
    direction: str = "forward"
    speed: float = 0.83
    grade: float = 0.0
    cross_slope: float = 0.0
    weight: float = 1.0
    name: str = ""

    def __post_init__(self):
        radius = check_array("turn_radius", self.turn_radius, "any")
        if np.any(np.asarray(radius) == 0) or np.any(np.isnan(radius)):
            raise ParameterError(f"turn_radius = {self.turn_radius!r} is not allowed; use a nonzero radius or inf")
        object.__setattr__(self, "turn_radius", radius)
        if self.direction not in ("forward", "backward"):
            raise ParameterError(f"direction = {self.direction!r} is not allowed; use 'forward' or 'backward'")
        object.__setattr__(self, "speed", check_at_most("speed", self.speed, MAX_SPEED, "speed"))
        object.__setattr__(self, "grade", check_array("grade", self.grade, "angle"))
        object.__setattr__(self, "cross_slope", check_array("cross_slope", self.cross_slope, "angle"))
        object.__setattr__(self, "weight", check_array("weight", self.weight, "nonnegative"))
        if np.any(np.sin(self.grade) ** 2 + np.sin(self.cross_slope) ** 2 >= 1):
            raise ParameterError(f"grade = {self.grade!r} and cross_slope = {self.cross_slope!r} together "
                                 "tilt the ground past vertical")

    @property
    def label(self) -> str:
        """A short description for tables."""
        if self.name:
            return self.name
        parts = ["straight" if np.all(np.isinf(self.turn_radius)) else
                 f"turn R={float(np.mean(self.turn_radius)):+.3g} m", self.direction]
        if np.any(self.grade):
            parts.append(f"grade {math.degrees(float(np.mean(self.grade))):+.3g} deg")
        if np.any(self.cross_slope):
            parts.append(f"cross {math.degrees(float(np.mean(self.cross_slope))):+.3g} deg")
        return ", ".join(parts)


STRAIGHT = Maneuver()


def gravity_vector(grade, cross_slope):
    """Gravity per unit mass in the vehicle frame (m/s^2) for a grade and a cross slope.

    The grade and the cross slope are the angles whose sines are the
    components of -g/|g| along b1 and b2.
    """
    gx = -GRAVITY * np.sin(grade)
    gy = -GRAVITY * np.sin(cross_slope)
    gz = -np.sqrt(GRAVITY ** 2 - gx ** 2 - gy ** 2)
    return gx, gy, gz


@dataclass(frozen=True, repr=False)
class SteadyState(ResultMixin):
    """Steady motion of a vehicle in one maneuver.

    Attributes
    ----------
    push_force : ndarray, N
        Push force at the handle along the push direction.
    free_moment : ndarray, N m
        Moment about b3 the caregiver must add (positive counter-clockwise).
    rear_lateral_force : ndarray, N
        Lateral (b2) force of the ground on the rear axle, both wheels together.
    swivel : ndarray (..., n_castors), rad
        Steady swivel angle of each castor.
    normal_force : ndarray (..., 2 + n_castors), N
        Normal forces: rear left, rear right, then the castors in order.
    castor_yaw_moment : ndarray (..., n_castors), N m
        Each castor's yaw moment about the vehicle origin (force at D plus moment about D).
    push_power : ndarray, W
        Power of the push force.
    rolling_loss : ndarray, W
        Power lost to rolling resistance at all wheels (f N times rolling speed).
    castor_loads : tuple of Loads
        Full loads of each castor (from :func:`castorlab.castor.loads.loads`).
    """

    push_force: np.ndarray
    free_moment: np.ndarray
    rear_lateral_force: np.ndarray
    swivel: np.ndarray
    normal_force: np.ndarray
    castor_yaw_moment: np.ndarray
    push_power: np.ndarray
    rolling_loss: np.ndarray
    castor_loads: tuple

    _VECTORS = ()

    def columns(self):
        out = {k: v for k, v in self.as_dict().items() if k not in ("castor_loads",)}
        for name in ("swivel", "normal_force", "castor_yaw_moment"):
            values = out.pop(name)
            for i in range(values.shape[-1]):
                out[f"{name}_{i}"] = values[..., i]
        return out


def steady_state(vehicle: Vehicle, maneuver: Maneuver = STRAIGHT, handle="side-bar", *,
                 push_direction=0.0) -> SteadyState:
    """Solve the steady planar balance of ``vehicle`` in ``maneuver``.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle; array-valued fields (castor designs, mass, center of mass,
        handle positions) broadcast.
    maneuver : Maneuver, optional
        Straight motion at 0.83 m/s by default.
    handle : str or Handle, optional
        Where the caregiver pushes (default ``"side-bar"``).
    push_direction : float or array_like, rad, optional
        Direction of the push force from b1 about b3; default 0 (along the chair).

    Returns
    -------
    SteadyState
        Push force, free moment, rear lateral force, swivel angles, normal forces, castor loads.

    Raises
    ------
    UndefinedStateError
        A wheel lifts off (negative normal force) or a castor has no steady orientation.
    """
    check_instance("vehicle", vehicle, Vehicle), check_instance("maneuver", maneuver, Maneuver)
    handle = vehicle.handle(handle)
    alpha = check_array("push_direction", push_direction)
    if np.any(np.abs(np.cos(alpha)) < 1e-9):
        raise ParameterError(f"push_direction = {push_direction!r}: a push across the chair cannot hold its speed")
    m = maneuver
    sign = 1.0 if m.direction == "forward" else -1.0
    curvature = 1.0 / m.turn_radius
    v = m.speed
    omega = sign * v * curvature
    mass, (xc, yc, zc) = vehicle.mass, vehicle.center_of_mass
    half = vehicle.rear_axle.track_width / 2

    swivels, cx, cy = [], [], []
    for mount in vehicle.castors:
        swivel = steady_swivel(mount.castor, mount.x, mount.y, m.turn_radius, m.direction)
        g = geometry(mount.castor, swivel)
        swivels.append(swivel)
        cx.append(mount.x + g.rC[0])
        cy.append(mount.y + g.rC[1])
    gx, gy, gz = gravity_vector(m.grade, m.cross_slope)
    # gravity plus d'Alembert force of the centripetal acceleration, at the center of mass
    fcx = mass * (gx + omega ** 2 * xc)
    fcy = mass * (gy + omega ** 2 * yc - v ** 2 * curvature)
    load = -mass * gz
    wheel_x = np.stack(np.broadcast_arrays(0.0, 0.0, *cx), axis=-1)
    wheel_y = np.stack(np.broadcast_arrays(half, -half, *cy), axis=-1)
    normal = normal_forces(wheel_x, wheel_y, load, xc + zc * fcx / load, yc + zc * fcy / load)
    if np.any(normal < 0):
        which = int(np.argmax(np.any(normal.reshape(-1, normal.shape[-1]) < 0, axis=0)))
        raise UndefinedStateError(f"wheel {_wheel_name(vehicle, which)} lifts off in {m.label} "
                                  f"(normal force {float(np.min(normal[..., which])):.4g} N): the vehicle tips")

    rear_speed = [sign * v * (1 - curvature * y) for y in (half, -half)]
    rear_fx = [-vehicle.rear_axle.rolling_resistance * normal[..., i] * np.sign(s) for i, s in enumerate(rear_speed)]
    castor_loads: list[Loads] = []
    fx_sum = rear_fx[0] + rear_fx[1]
    fy_sum = 0.0
    yaw = -half * rear_fx[0] + half * rear_fx[1]
    castor_yaw = []
    loss = sum(vehicle.rear_axle.rolling_resistance * normal[..., i] * np.abs(s) for i, s in enumerate(rear_speed))
    for k, mount in enumerate(vehicle.castors):
        result = loads(mount.castor, swivels[k], normal[..., 2 + k], mount.rolling_resistance)
        castor_loads.append(result)
        force, moment = result.force_on_vehicle, result.moment_on_vehicle
        fx_sum = fx_sum + force[..., 0]
        fy_sum = fy_sum + force[..., 1]
        castor_yaw.append(mount.x * force[..., 1] - mount.y * force[..., 0] + moment[..., 2])
        yaw = yaw + castor_yaw[-1]
        cvx, cvy = sign * v * (1 - curvature * cy[k]), sign * v * curvature * cx[k]
        loss = loss + mount.rolling_resistance * normal[..., 2 + k] * np.hypot(cvx, cvy)
    push = -(fx_sum + fcx) / np.cos(alpha)
    px, py = push * np.cos(alpha), push * np.sin(alpha)
    rear_lateral = -(py + fy_sum + fcy)
    yaw_push = handle.x * py - handle.y * px
    free = -(yaw_push + yaw + xc * fcy - yc * fcx)
    handle_vx, handle_vy = sign * v * (1 - curvature * handle.y), sign * v * curvature * handle.x
    shape = np.broadcast_shapes(np.shape(push), np.shape(free), np.shape(rear_lateral))
    b = lambda a: np.broadcast_to(a, shape).astype(float)  # noqa: E731
    return SteadyState(
        push_force=b(push), free_moment=b(free), rear_lateral_force=b(rear_lateral),
        swivel=np.stack(np.broadcast_arrays(*[np.broadcast_to(s, shape) for s in swivels]), axis=-1),
        normal_force=np.broadcast_to(normal, (*shape, normal.shape[-1])).copy(),
        castor_yaw_moment=np.stack([np.broadcast_to(c, shape) for c in castor_yaw], axis=-1),
        push_power=b(px * handle_vx + py * handle_vy), rolling_loss=b(loss), castor_loads=tuple(castor_loads))


def _wheel_name(vehicle: Vehicle, index: int) -> str:
    if index < 2:
        return ("rear-left", "rear-right")[index]
    mount = vehicle.castors[index - 2]
    return f"castor {mount.name or index - 2}"


#: a plausible everyday use profile: mostly straight, turns both ways, gentle slopes
DEFAULT_PROFILE = (
    Maneuver(weight=6.0, name="straight"),
    Maneuver(turn_radius=2.0, name="left turn R 2 m"), Maneuver(turn_radius=-2.0, name="right turn R 2 m"),
    Maneuver(turn_radius=5.0, name="left turn R 5 m"), Maneuver(turn_radius=-5.0, name="right turn R 5 m"),
    Maneuver(grade=0.02, name="uphill 2 %"), Maneuver(grade=-0.02, name="downhill 2 %"),
    Maneuver(cross_slope=0.02, name="cross slope 2 %, right side low"),
    Maneuver(cross_slope=-0.02, name="cross slope 2 %, left side low"),
)

_MANEUVER_KINDS = {"turn_radius": "length", "speed": "speed", "grade": "angle", "cross_slope": "angle",
                    "weight": "dimensionless"}


def read_profile(path) -> tuple[Maneuver, ...]:
    """Read a use profile: a TOML file with one ``[[maneuver]]`` table per maneuver.

    Keys: ``name``, ``direction``, ``turn_radius`` (``inf`` or e.g. ``"2m"``), ``speed``
    (e.g. ``"3km/h"``), ``grade``, ``cross_slope`` (e.g. ``"2deg"`` or ``"2%"`` as a
    slope ratio), ``weight``. Unknown keys are errors naming the file.

    Returns
    -------
    tuple of Maneuver
    """
    from .._toml import expect_string, expect_tables, read_toml
    from ..units import parse_quantity

    data = read_toml(path)
    if set(data) != {"maneuver"} or not isinstance(data["maneuver"], list):
        raise ParameterError(f"{path}: expected only [[maneuver]] tables, got keys {sorted(data)}")
    profile = []
    for i, table in enumerate(expect_tables(data["maneuver"], f"{path}: maneuver")):
        where = f"{path}: [[maneuver]] #{i + 1}"
        reject_unknown(table, ("name", "direction", *_MANEUVER_KINDS), where)
        values = {}
        for key, value in table.items():
            if key in ("name", "direction"):
                values[key] = expect_string(value, f"{where} {key}")
            elif key in ("grade", "cross_slope") and isinstance(value, str) and value.strip().endswith("%"):
                values[key] = math.atan(parse_quantity(value, "dimensionless", f"{where} {key}"))
            else:
                values[key] = parse_quantity(value, _MANEUVER_KINDS[key], f"{where} {key}")
        try:
            profile.append(Maneuver(**values))
        except ParameterError as error:
            raise ParameterError(f"{where}: {error}") from None
    if not profile:
        raise ParameterError(f"{path}: no [[maneuver]] tables")
    return tuple(profile)
