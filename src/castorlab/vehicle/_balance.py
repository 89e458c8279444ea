"""The one whole-vehicle balance: forces and moments on the vehicle, one linear solve per state.

:func:`castorlab.vehicle.steady.steady_state` and the simulation's right-hand side
(:mod:`castorlab.vehicle.simulate`) both call :func:`solve`; they differ only in which
quantities are unknown and in the sign of rolling resistance (``numpy.sign`` in steady motion,
a smooth ``tanh`` in the simulation so that starting from rest is smooth).

Vehicle frame (spec section 9): origin at the middle of the rear axle on the ground, b1
forward, b2 left, b3 up. Forces on the vehicle:

- the push ``P (cos a, sin a)`` at the handle and the caregiver's free moment about b3;
- each rear wheel (contact at (0, +-half, 0)): rolling resistance ``-f N sigma`` along b1
  (``sigma`` the sign of its rolling speed), the normal force, and the axle's lateral
  reaction (both wheels together, acting on the axle line: no moment about the origin);
- each castor: its whole wrench at D from :func:`castorlab.castor.geometry.contact_wrench`
  (linear in its normal force);
- gravity and d'Alembert inertia at the center of mass: ``m (g - a)`` with
  ``a = (dv/dt - y_c dr/dt - r^2 x_c, v r + x_c dr/dt - r^2 y_c)`` and ``-I_c dr/dt``.

Unknowns: the rear lateral reaction and two of push, free moment, forward acceleration and yaw
acceleration (steady state: push and free moment; simulation: the two accelerations).
"""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np

from ..castor.design import DESIGN_NAMES
from ..castor.geometry import contact_wrench, geometry, moment_arm, undefined_mask
from ..constants import LIFT_OFF_TOL
from ..errors import ParameterError, UndefinedStateError
from .model import affine_coefficients

#: the quantities that may be unknown besides the rear lateral reaction
CHOICES = ("push", "free_moment", "forward_acceleration", "yaw_acceleration")


def check_on_undefined(on_undefined) -> None:
    """Raise unless ``on_undefined`` is one of the two policies, ``'raise'`` or ``'nan'``."""
    if on_undefined not in ("raise", "nan"):
        raise ParameterError(f"on_undefined = {on_undefined!r} is not allowed; use 'raise' or 'nan'")


def _pad(value, ndim: int) -> np.ndarray:
    array = np.asarray(value, dtype=float)
    return array.reshape((1,) * (ndim - array.ndim) + array.shape)


def _stack(values, ndim: int) -> np.ndarray:
    """Per-castor values stacked on a new leading axis, each padded to ``ndim`` batch axes."""
    arrays = np.broadcast_arrays(*[_pad(v, ndim) for v in values])
    return np.stack(arrays, axis=0)


@dataclass(frozen=True)
class Body:
    """What the balance needs of a vehicle, as arrays.

    Castor arrays carry the castors on a leading axis, followed by ``ndim`` batch axes that
    broadcast with the state; everything else broadcasts with the state directly.
    """

    mass: np.ndarray
    com: tuple
    inertia: np.ndarray
    half: np.ndarray
    rear_radius: np.ndarray
    rear_fr: np.ndarray
    design: SimpleNamespace
    mount_x: np.ndarray
    mount_y: np.ndarray
    castor_fr: np.ndarray
    names: tuple
    n: int

    @classmethod
    def of(cls, vehicle, ndim: int = 0) -> "Body":
        """The balance data of ``vehicle``, castor arrays padded to ``ndim`` batch axes."""
        mounts = vehicle.castors
        design = SimpleNamespace(**{name: _stack([getattr(m.castor, name) for m in mounts], ndim)
                                    for name in DESIGN_NAMES})
        names = ("rear-left", "rear-right", *(f"castor {m.name or i}" for i, m in enumerate(mounts)))
        return cls(mass=vehicle.mass, com=tuple(vehicle.center_of_mass), inertia=vehicle.yaw_inertia,
                   half=vehicle.rear_axle.track_width / 2, rear_radius=vehicle.rear_axle.wheel_radius,
                   rear_fr=vehicle.rear_axle.rolling_resistance, design=design,
                   mount_x=_stack([m.x for m in mounts], ndim), mount_y=_stack([m.y for m in mounts], ndim),
                   castor_fr=_stack([m.rolling_resistance for m in mounts], ndim), names=names, n=len(mounts))


def solve(body: Body, *, speed, yaw_rate, swivel, gravity, handle, push_direction=0.0, push_vertical=0.0,
          push=None, free_moment=None, forward_acceleration=None, yaw_acceleration=None,
          rolling_sign=np.sign) -> SimpleNamespace:
    """Solve the balance of the vehicle for its unknowns in one state (arrays: a batch of states).

    Parameters
    ----------
    body : Body
        The vehicle.
    speed : array_like, m/s
        Signed forward speed of the rear-axle midpoint (negative: backward).
    yaw_rate : array_like, rad/s
        Yaw rate about b3.
    swivel : array_like (n_castors, ...), rad
        Castor swivel angles.
    gravity : (gx, gy, gz), m/s^2
        Gravity per unit mass in the vehicle frame.
    handle : (x, y, z), m
        Where the push acts.
    push_direction : array_like, rad
        Direction of the horizontal push from b1 about b3.
    push_vertical : array_like, N
        Vertical component of the push (positive up: lifting).
    push, free_moment, forward_acceleration, yaw_acceleration : array_like or None
        Exactly two of them None: those are solved for; the others are given (N, N m,
        m/s^2, rad/s^2).
    rolling_sign : callable
        Maps a rolling speed (m/s) to the direction factor of rolling resistance.

    Returns
    -------
    types.SimpleNamespace
        The four quantities above, ``rear_lateral`` (N), ``normal`` (n_wheels, ...) N (rear
        left, rear right, castors), castor forces and moments, contact points, rolling speeds,
        swivel rates, powers and the ``undefined`` mask (castor without a moment arm).
    """
    given = dict(push=push, free_moment=free_moment, forward_acceleration=forward_acceleration,
                 yaw_acceleration=yaw_acceleration)
    unknown = [name for name in CHOICES if given[name] is None]
    if len(unknown) != 2:
        raise ParameterError(f"the balance solves for two of {CHOICES}, got unknowns {unknown}")
    m, (xc, yc, zc), inertia, half = body.mass, body.com, body.inertia, body.half
    v, r = speed, yaw_rate
    gx, gy, gz = gravity
    hx, hy, hz = handle
    ca, sa = np.cos(push_direction), np.sin(push_direction)

    # ---- castors: geometry, contact points, rolling speeds
    g = geometry(body.design, swivel)
    arm = moment_arm(body.design, g)
    bad = undefined_mask(body.design, g, arm)
    safe_arm = np.where(bad, 1.0, arm)
    cx, cy = body.mount_x + g.rC[0], body.mount_y + g.rC[1]
    vcx, vcy = v - r * cy, r * cx
    rolling = vcx * g.l[0] + vcy * g.l[1]
    swivel_rate = -(vcx * g.t[0] + vcy * g.t[1]) / safe_arm
    castor_sign = rolling_sign(rolling)
    rear_speed = (v - r * half, v + r * half)
    rear_sign = tuple(rolling_sign(s) for s in rear_speed)

    # ---- normal forces: the affine rule with gravity and velocity-dependent inertia at the
    # center of mass (today's rule; the tipping moments of the push and of the wheels are left out)
    fgx, fgy = m * (gx + r * r * xc), m * (gy - v * r + r * r * yc)
    load = -m * gz
    a, b, c = affine_coefficients(2.0 + body.n, cx.sum(axis=0), cy.sum(axis=0), (cx * cx).sum(axis=0),
                                  (cx * cy).sum(axis=0), 2 * half ** 2 + (cy * cy).sum(axis=0), load,
                                  xc + zc * fgx / load, yc + zc * fgy / load, check=False)
    castor_normal = a + b * cx + c * cy
    rear_normal = (a + c * half, a - c * half)

    # ---- loads per wheel
    _ft, _fl, _mt, force, moment = contact_wrench(body.design, g, safe_arm, castor_normal,
                                                  body.castor_fr * castor_sign)
    rear_fx = tuple(-body.rear_fr * rear_normal[i] * rear_sign[i] for i in range(2))
    castor_yaw = body.mount_x * force[1] - body.mount_y * force[0] + moment[2]

    # ---- the planar balance: x force, y force, yaw moment about the origin, linear in the unknowns
    known_x = rear_fx[0] + rear_fx[1] + force[0].sum(axis=0) + fgx
    known_y = force[1].sum(axis=0) + fgy
    known_z = half * (rear_fx[1] - rear_fx[0]) + castor_yaw.sum(axis=0) + xc * fgy - yc * fgx
    columns = dict(push=(ca, sa, hx * sa - hy * ca), free_moment=(0.0, 0.0, 1.0),
                   forward_acceleration=(-m, 0.0, m * yc),
                   yaw_acceleration=(m * yc, -m * xc, -m * (xc * xc + yc * yc) - inertia))
    for name in CHOICES:
        if given[name] is not None:
            col = columns[name]
            known_x, known_y, known_z = (known_x + col[0] * given[name], known_y + col[1] * given[name],
                                         known_z + col[2] * given[name])
    # rows x and z hold only the two chosen unknowns (the rear reaction has no x force and no
    # moment about the origin); row y then gives the rear reaction
    (p0, _q0, s0), (p1, _q1, s1) = columns[unknown[0]], columns[unknown[1]]
    det = p0 * s1 - p1 * s0
    first = (-known_x * s1 + known_z * p1) / det
    second = (-known_z * p0 + known_x * s0) / det
    values = dict(given)
    values[unknown[0]], values[unknown[1]] = first, second
    rear_lateral = -(known_y + columns[unknown[0]][1] * first + columns[unknown[1]][1] * second)

    # ---- powers
    push_value = values["push"]
    handle_vx, handle_vy = v - r * hy, r * hx
    castor_loss = body.castor_fr * castor_sign * castor_normal * rolling
    rear_loss = sum(body.rear_fr * rear_sign[i] * rear_normal[i] * rear_speed[i] for i in range(2))
    return SimpleNamespace(
        **values, rear_lateral=rear_lateral,
        normal=np.stack(np.broadcast_arrays(*rear_normal, *castor_normal), axis=0),
        castor_force=force, castor_moment=moment, castor_yaw=castor_yaw, contact=(cx, cy),
        rolling=rolling, castor_sign=castor_sign, rear_speed=rear_speed, swivel_rate=swivel_rate,
        push_power=push_value * (ca * handle_vx + sa * handle_vy),
        rolling_loss=castor_loss.sum(axis=0) + rear_loss, undefined=np.any(bad, axis=0))


def clip_rounding(normal: np.ndarray) -> np.ndarray:
    """Normal forces (wheels on the leading axis) with negatives that are zero to rounding set to 0."""
    scale = LIFT_OFF_TOL * np.abs(normal).sum(axis=0)
    return np.where((normal < 0) & (normal >= -scale), 0.0, normal)


def lift_off(body: Body, normal: np.ndarray, where: str) -> None:
    """Raise naming the wheel and its margin if a normal force is negative beyond rounding.

    ``normal`` has the wheels on its leading axis; ``where`` names the maneuver, or is a
    function of the flat state index that does. The margin is how far the worst normal force
    lies below zero, also as a share of the total load.
    """
    total = np.abs(normal).sum(axis=0)
    lifted = normal < -LIFT_OFF_TOL * total
    if not np.any(lifted):
        return
    flat = normal.reshape(normal.shape[0], -1)
    share = flat / np.broadcast_to(total, normal.shape[1:]).reshape(-1)
    wheel, state = np.unravel_index(int(np.argmin(share)), share.shape)
    count = int(np.any(lifted, axis=0).sum())
    states = f" (the worst of {count} of {np.any(lifted, axis=0).size} states)" if normal.ndim > 1 and \
        np.any(lifted, axis=0).size > 1 else ""
    raise UndefinedStateError(
        f"wheel {body.names[wheel]} lifts off in {where(state) if callable(where) else where}{states}: its normal force would be "
        f"{float(flat[wheel, state]):.4g} N, {100 * float(-share[wheel, state]):.3g} % of the total normal load "
        "below zero; the vehicle tips", mask=np.any(lifted, axis=0))
