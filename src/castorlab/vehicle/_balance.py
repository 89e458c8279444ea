"""The one whole-vehicle balance: six equations of a rigid body, one linear solve per state.

:func:`castorlab.vehicle.steady.steady_state` and the simulation's right-hand side
(:mod:`castorlab.vehicle.simulate`) both call :func:`solve`; they differ only in which
quantities are unknown and in the sign of rolling resistance (``numpy.sign`` in steady motion,
a smooth ``tanh`` in the simulation so that starting from rest is smooth).

Vehicle frame (spec section 9): origin O at the middle of the rear axle on the ground, b1
forward, b2 left, b3 up. The vehicle stays parallel to the ground (small heave, roll and
pitch). Forces on the vehicle, with moments about O:

- the push ``(P cos a, P sin a, P_z)`` at the handle ``H = (x, y, z)`` and the caregiver's
  free moment ``M_f`` about b3;
- each rear wheel i, contact at ``(0, y_i, 0)`` with ``y_i = +-half``: the normal force
  ``N_i``, rolling resistance as the castor model treats its wheel, a force ``-f N_i sigma_i``
  along b1 at the contact and a moment ``-f N_i r sigma_i b2`` (``sigma_i`` the direction of
  its rolling speed), and the axle's lateral reaction (both wheels together: its line of
  action passes through O);
- each castor's whole wrench at its mount point D = (x, y, h(swivel)): ``force_on_vehicle``
  and ``moment_on_vehicle`` of the core, both linear in its normal force
  (:func:`castorlab.castor.geometry.contact_wrench`);
- gravity and d'Alembert inertia at the center of mass G: ``m (g - a_G)`` with
  ``a_G = (dv/dt - y_c dr/dt - r^2 x_c, v r + x_c dr/dt - r^2 y_c, 0)``, and ``-I_c dr/dt``
  about b3 (principal axes vertical).

The normal forces come from vertical springs: ``N_i = k_i (A + B x_i + C y_i + dh_i)`` at
the contact points (:mod:`castorlab.vehicle.model`), with ``dh_i`` the rise of a castor's D
above its neutral height; ``A, B, C`` (the chassis' heave, roll and pitch) are unknowns, so the
balance stays six linear equations in six unknowns for any number of wheels::

    x:  P cos a + sum_i N_i e_x,i + m (g_x - a_x)                        = 0
    y:  P sin a + F_rear + sum_i N_i e_y,i + m (g_y - a_y)               = 0
    z:  P_z + sum_i N_i + m g_z                                         = 0
    roll, pitch, yaw about O: (H x P) + sum_i N_i e_m,i + G x m (g - a_G) + M_f b3 - I_c dr/dt b3 = 0

with ``e_i`` each wheel's wrench per newton of normal force. Unknowns: the rear lateral
reaction, ``A, B, C``, and two of push, free moment, forward acceleration and yaw
acceleration (steady state: push and free moment; simulation: the two accelerations).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np

from ..castor.design import DESIGN_NAMES, Castor
from ..castor.geometry import contact_wrench, cross, geometry, moment_arm, undefined_mask
from ..castor.mass import MASS_NAMES, CastorMass, weight_lateral_force
from ..constants import LIFT_OFF_TOL
from ..errors import ParameterError, UndefinedStateError

#: the quantities that may be unknown besides the rear lateral reaction and the normal forces
CHOICES = ("push", "free_moment", "forward_acceleration", "yaw_acceleration")


__all__ = ["Body", "solve", "neutral_height", "check_on_undefined", "clip_rounding", "lift_off"]


def check_on_undefined(on_undefined) -> None:
    """Raise unless ``on_undefined`` is one of the two policies.

    Parameters
    ----------
    on_undefined : str
        ``'raise'`` or ``'nan'``.
    """
    if on_undefined not in ("raise", "nan"):
        raise ParameterError(f"on_undefined = {on_undefined!r} is not allowed; use 'raise' or 'nan'")


def _pad(value, ndim: int) -> np.ndarray:
    array = np.asarray(value, dtype=float)
    return array.reshape((1,) * (ndim - array.ndim) + array.shape)


def _stack(values, ndim: int) -> np.ndarray:
    """Per-castor values stacked on a new leading axis, each padded to ``ndim`` batch axes."""
    arrays = np.broadcast_arrays(*[_pad(v, ndim) for v in values])
    return np.stack(arrays, axis=0)


@functools.lru_cache(maxsize=256)
def _neutral_height_of(design: tuple) -> float:
    return float(Castor(**dict(zip(DESIGN_NAMES, design))).height_range().min_height)


def neutral_height(castor: Castor):
    """Height of D in the castor's neutral (lowest-D) orientation.

    Cached for single designs: design searches ask for the same castor many times.

    Parameters
    ----------
    castor : Castor
        The design(s).

    Returns
    -------
    float or ndarray, m
    """
    if castor.shape == ():
        return _neutral_height_of(tuple(float(getattr(castor, name)) for name in DESIGN_NAMES))
    return castor.height_range().min_height


@dataclass(frozen=True)
class Body:
    """What the balance needs of a vehicle, as arrays.

    Castor arrays carry the castors on a leading axis, followed by ``ndim`` batch axes that
    broadcast with the state; everything else broadcasts with the state directly.
    ``reference_height`` (the castors' neutral heights of D, m) is None where heights cannot
    shift load: three wheels, or only vertical swivel axes.

    Attributes
    ----------
    mass : ndarray, kg
    com : tuple of ndarray, m
        Center of mass (x, y, z) in the vehicle frame.
    inertia : ndarray, kg m^2
        Yaw inertia about the center of mass.
    half : ndarray, m
        Half the rear track width.
    rear_radius : ndarray, m
    rear_fr : ndarray
        Rolling-resistance coefficient of the rear wheels.
    rear_stiffness : ndarray, N/m
    design : types.SimpleNamespace
        The castors' design variables, castors on the leading axis.
    mount_x, mount_y : ndarray, m
        The castors' mount points.
    castor_fr : ndarray
        Rolling-resistance coefficient of each castor.
    castor_stiffness : ndarray, N/m
    rear_weight, castor_weight : ndarray
        Dimensionless stiffness weights of the wheels (stiffness over the mean stiffness).
    reference_height : ndarray or None, m
    names : tuple of str
        Wheel names, rear left and right first.
    n : int
        Number of castors (a count).
    castor_mass : CastorMass or None
        The castors' mass properties, castors on the leading axis (also ``design.mass``); None
        where every castor is massless (the quasi-static model: no weight term).
    """

    mass: np.ndarray
    com: tuple
    inertia: np.ndarray
    half: np.ndarray
    rear_radius: np.ndarray
    rear_fr: np.ndarray
    rear_stiffness: np.ndarray
    design: SimpleNamespace
    mount_x: np.ndarray
    mount_y: np.ndarray
    castor_fr: np.ndarray
    castor_stiffness: np.ndarray
    rear_weight: np.ndarray
    castor_weight: np.ndarray
    reference_height: np.ndarray | None
    names: tuple
    n: int
    castor_mass: CastorMass | None = None

    @classmethod
    def of(cls, vehicle, ndim: int = 0) -> "Body":
        """The balance data of ``vehicle``.

        Parameters
        ----------
        vehicle : Vehicle
            The vehicle.
        ndim : int, optional
            Number of batch axes the castor arrays are padded to (a count).

        Returns
        -------
        Body
        """
        mounts = vehicle.castors
        design = SimpleNamespace(**{name: _stack([getattr(m.castor, name) for m in mounts], ndim)
                                    for name in DESIGN_NAMES})
        masses = None
        if any(not m.castor.mass.massless for m in mounts):
            masses = CastorMass(**{name: _stack([getattr(m.castor.mass, name) for m in mounts], ndim)
                                   for name in MASS_NAMES})
            design.mass = masses
        names = ("rear-left", "rear-right", *(f"castor {m.name or i}" for i, m in enumerate(mounts)))
        tilted = any(np.any(m.castor.cant != 0) or np.any(m.castor.rake != 0) for m in mounts)
        reference = (_stack([neutral_height(m.castor) for m in mounts], ndim)
                     if len(mounts) > 1 and tilted else None)
        axle = vehicle.rear_axle
        castor_stiffness = _stack([m.vertical_stiffness for m in mounts], ndim)
        mean = (2 * axle.vertical_stiffness + castor_stiffness.sum(axis=0)) / (2 + len(mounts))
        return cls(mass=vehicle.mass, com=tuple(vehicle.center_of_mass), inertia=vehicle.yaw_inertia,
                   half=axle.track_width / 2, rear_radius=axle.wheel_radius, rear_fr=axle.rolling_resistance,
                   rear_stiffness=axle.vertical_stiffness, design=design,
                   mount_x=_stack([m.x for m in mounts], ndim), mount_y=_stack([m.y for m in mounts], ndim),
                   castor_fr=_stack([m.rolling_resistance for m in mounts], ndim),
                   castor_stiffness=castor_stiffness, rear_weight=axle.vertical_stiffness / mean,
                   castor_weight=castor_stiffness / mean, reference_height=reference, names=names, n=len(mounts),
                   castor_mass=masses)


def _wheels_last(values, extra: int = 0) -> np.ndarray:
    """Per-castor ``values`` (n, ..., [extra axes]) with the castor axis moved after the batch axes."""
    values = np.asarray(values, dtype=float)
    batch = values.ndim - 1 - extra
    return values.transpose((*range(1, batch + 1), 0, *range(batch + 1, values.ndim)))


def _vector(*components) -> np.ndarray:
    """Components that broadcast, stacked on a trailing axis (assignment broadcasts; cheap)."""
    out = np.empty(np.broadcast(*components).shape + (len(components),))
    for j, component in enumerate(components):
        out[..., j] = component
    return out


def solve(body: Body, *, speed, yaw_rate, swivel, gravity, handle, push_direction=0.0, push_vertical=0.0,
          push=None, free_moment=None, forward_acceleration=None, yaw_acceleration=None,
          rolling_sign=np.sign, extra=None) -> SimpleNamespace:
    """Solve the six equations of the vehicle for its unknowns (arrays: a batch of states).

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
    extra : (known, columns) or None
        A further wrench on the vehicle about O, affine in the unknowns: ``known`` six
        components (N, N m) and ``columns`` a dict from unknown names to six components per unit
        of that unknown (the simulation's swivel inertia, damping and friction; default none).

    Returns
    -------
    types.SimpleNamespace
        The four quantities above, ``rear_lateral`` (N), ``normal`` (n_wheels, ...) N (rear
        left, rear right, castors), castor forces and moments (at D), contact points, heights,
        rolling speeds, swivel rates, powers (W) and the ``undefined`` mask (a castor with no
        moment arm).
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

    # ---- castors: geometry, contact points, heights, rolling speeds, swivel rates
    g = geometry(body.design, swivel)
    arm = moment_arm(body.design, g)
    bad = undefined_mask(body.design, g, arm)
    safe_arm = np.where(bad, 1.0, arm)
    cx, cy, height = body.mount_x + g.rC[0], body.mount_y + g.rC[1], -g.rC[2]
    vcx, vcy = v - r * cy, r * cx
    rolling = vcx * g.l[0] + vcy * g.l[1]
    swivel_rate = -(vcx * g.t[0] + vcy * g.t[1]) / safe_arm
    castor_sign = rolling_sign(rolling)
    rear_y = (half, -half)
    rear_speed = tuple(v - r * y for y in rear_y)
    rear_sign = tuple(rolling_sign(u) for u in rear_speed)

    # ---- each wheel's wrench on the vehicle per newton of its normal force, about O, as
    # wrench[..., wheel, component] with the wheels rear left, rear right, then the castors
    _ft, fl1, mt1, force1, moment1 = contact_wrench(body.design, g, safe_arm, 1.0, body.castor_fr * castor_sign)
    about_d = cross((body.mount_x, body.mount_y, height), force1)
    castor = _vector(*force1, *(about_d[j] + moment1[j] for j in range(3)))     # (n, ..., 6)
    fr, rr = body.rear_fr, body.rear_radius
    sign = _vector(*rear_sign)                                                 # (..., 2)
    ys = _vector(half, -half)
    frw, rrw = np.asarray(fr)[..., None], np.asarray(rr)[..., None]            # against the wheel axis
    rear = _vector(-frw * sign, 0.0, 1.0, ys, -frw * rrw * sign, ys * frw * sign)   # (..., 2, 6)
    shape = np.broadcast(rear[..., 0, 0], castor[0, ..., 0]).shape
    wheels = 2 + body.n
    wrench = np.empty((*shape, wheels, 6))
    wrench[..., :2, :] = rear
    wrench[..., 2:, :] = _wheels_last(castor, 1)

    # ---- springs: N_i = w_i (A + B x_i + C y_i) + k_i dh_i with w = k / (mean k) (in the body), as
    # field[..., wheel, (A, B, C)] so that the normal forces are field @ (A, B, C)
    field = np.empty((*shape, wheels, 3))
    field[..., :2, 0] = np.asarray(body.rear_weight)[..., None]
    field[..., 2:, 0] = _wheels_last(body.castor_weight)
    field[..., :2, 1] = 0.0
    field[..., 2:, 1] = _wheels_last(cx)
    field[..., :2, 2] = ys
    field[..., 2:, 2] = _wheels_last(cy)
    field[..., 1:] *= field[..., :1]
    preload = None
    if body.reference_height is not None:
        preload = _wheels_last(body.castor_stiffness * (height - body.reference_height))   # (..., n)

    # ---- the known wrench (gravity, velocity-dependent inertia, vertical push, given unknowns)
    # and the columns of the two chosen unknowns
    columns = dict(
        push=(ca, sa, 0.0, -hz * sa, hz * ca, hx * sa - hy * ca), free_moment=(0.0, 0.0, 0.0, 0.0, 0.0, 1.0),
        forward_acceleration=(-m, 0.0, 0.0, 0.0, -m * zc, m * yc),
        yaw_acceleration=(m * yc, -m * xc, 0.0, m * zc * xc, m * zc * yc, -m * (xc * xc + yc * yc) - inertia))
    fx, fy, fz = m * (gx + r * r * xc), m * (gy - v * r + r * r * yc), m * gz
    pz = push_vertical
    known = [fx, fy, fz + pz, yc * fz - zc * fy + hy * pz, zc * fx - xc * fz - hx * pz, xc * fy - yc * fx]
    if extra is not None:
        known = [k + e for k, e in zip(known, extra[0])]
        columns.update({name: tuple(a + b for a, b in zip(columns[name], column)) for name, column in extra[1].items()})
    for name in CHOICES:
        if given[name] is not None:
            known = [k if np.ndim(c) == 0 and c == 0.0 else k + c * given[name] for k, c in zip(known, columns[name])]
    known = _vector(*known)
    weight_ft = 0.0
    if body.castor_mass is not None:
        # the castor's weight hangs on its fork: about a tilted swivel axis it has a moment that the
        # ground's lateral force balances too (castorlab.castor.mass); the weight itself is in the
        # vehicle's mass at its center of mass (the mass of the whole chair, castors included)
        weight_ft = weight_lateral_force(body.design, g, safe_arm, gravity)
        wx, wy = weight_ft * g.t[0], weight_ft * g.t[1]
        zero = 0.0 * wx
        known = known + _vector(wx, wy, zero, zero, zero, cx * wy - cy * wx).sum(axis=0)
    if preload is not None:
        known = known + np.matmul(preload[..., None, :], wrench[..., 2:, :])[..., 0, :]
    springs = np.matmul(wrench.swapaxes(-1, -2), field)                        # (..., 6, 3)
    first, second = _vector(*columns[unknown[0]]), _vector(*columns[unknown[1]])
    shape = np.broadcast(springs[..., 0, 0], known[..., 0], first[..., 0], second[..., 0]).shape
    matrix = np.zeros((*shape, 6, 6))
    matrix[..., 0], matrix[..., 1], matrix[..., 1, 2], matrix[..., 3:] = first, second, 1.0, springs
    rhs = np.empty((*shape, 6, 1))
    rhs[..., 0] = known
    try:
        solution = np.linalg.solve(matrix, -rhs)[..., 0]
    except np.linalg.LinAlgError:
        singular = np.abs(np.linalg.det(matrix)) == 0.0
        raise UndefinedStateError(
            f"the whole-body balance has no unique solution at {int(singular.sum())} of {singular.size} states "
            "(a singular matrix): the wheels cannot carry the loads as placed, or a value is far outside any "
            "vehicle (e.g. a wheel radius of 1e9 m)", mask=singular) from None
    values = dict(given)
    values[unknown[0]], values[unknown[1]] = solution[..., 0], solution[..., 1]
    rear_lateral = solution[..., 2]

    # ---- normal forces (wheels first) and the castor loads they carry
    normal = np.matmul(field, solution[..., 3:, None])[..., 0]
    if preload is not None:
        normal[..., 2:] += preload
    normal = normal.transpose((normal.ndim - 1, *range(normal.ndim - 1)))
    rear_normal, castor_normal = normal[:2], normal[2:]
    weight_force = (weight_ft * g.t[0], weight_ft * g.t[1], 0.0 * weight_ft)
    force = tuple(castor_normal * f + wf for f, wf in zip(force1, weight_force))
    weight_moment = cross(g.rC, weight_force)
    moment = tuple(castor_normal * mo + wm for mo, wm in zip(moment1, weight_moment))

    # ---- powers (planar motion): what the push, free moment and gravity supply, what rolling
    # takes, and what raises the chair where a castor's D rises with its swivel
    height_slope = -(g.rC[1] * g.w[0] - g.rC[0] * g.w[1])            # dh/dswivel = -(r_C/D x n).w
    r_l_w = (g.rC[1] * g.l[2] - g.rC[2] * g.l[1]) * g.w[0] + (g.rC[2] * g.l[0] - g.rC[0] * g.l[2]) * g.w[1] \
        + (g.rC[0] * g.l[1] - g.rC[1] * g.l[0]) * g.w[2]
    t_w = g.t[0] * g.w[0] + g.t[1] * g.w[1]
    castor_loss = castor_normal * (body.castor_fr * castor_sign * rolling - swivel_rate * (mt1 * t_w + fl1 * r_l_w))
    rear_loss = sum(fr * rear_sign[i] * rear_normal[i] * rear_speed[i] for i in range(2))
    push_value = values["push"]
    return SimpleNamespace(
        **values, rear_lateral=rear_lateral, push_vertical=push_vertical, normal=normal,
        castor_force=force, castor_moment=moment,
        castor_yaw=castor_normal * (about_d[2] + moment1[2]) + cx * weight_force[1] - cy * weight_force[0],
        contact=(cx, cy),
        height=height, rolling=rolling, castor_sign=castor_sign, rear_speed=rear_speed, swivel_rate=swivel_rate,
        push_power=push_value * (ca * (v - r * hy) + sa * r * hx), free_moment_power=values["free_moment"] * r,
        gravity_power=m * (gx * (v - r * yc) + gy * r * xc),
        rolling_loss=castor_loss.sum(axis=0) + rear_loss,
        lift_power=(castor_normal * height_slope * swivel_rate).sum(axis=0), undefined=np.any(bad, axis=0))


def clip_rounding(normal: np.ndarray) -> np.ndarray:
    """Normal forces with negatives that are zero to rounding set to 0.

    Parameters
    ----------
    normal : ndarray, N
        Normal forces, wheels on the leading axis.

    Returns
    -------
    ndarray, N
    """
    scale = LIFT_OFF_TOL * np.abs(normal).sum(axis=0)
    return np.where((normal < 0) & (normal >= -scale), 0.0, normal)


def lift_off(body: Body, normal: np.ndarray, where, count: bool = True) -> None:
    """Raise naming the wheel and its margin if a normal force is negative beyond rounding.

    ``normal`` has the wheels on its leading axis; ``where`` names the maneuver, or is a
    function of the flat index of the worst state that does. The margin is how far the worst
    normal force lies below zero, also as a share of the total load; ``count`` adds how many
    states lift off.

    Parameters
    ----------
    body : Body
        The vehicle's balance data (for the wheel names).
    normal : ndarray, N
        Normal forces, wheels on the leading axis.
    where : str or callable
        The maneuver, or a function of the worst state's flat index that names it.
    count : bool, optional
        Say how many states lift off (default True).
    """
    total = np.abs(normal).sum(axis=0)
    lifted = normal < -LIFT_OFF_TOL * total
    if not np.any(lifted):
        return
    flat = normal.reshape(normal.shape[0], -1)
    share = flat / np.broadcast_to(total, normal.shape[1:]).reshape(-1)
    wheel, state = np.unravel_index(int(np.argmin(share)), share.shape)
    states = np.any(lifted, axis=0)
    counted = f" (the worst of {int(states.sum())} of {states.size} states)" if count and states.size > 1 else ""
    raise UndefinedStateError(
        f"wheel {body.names[wheel]} lifts off in {where(state) if callable(where) else where}{counted}: its "
        f"normal force would be {float(flat[wheel, state]):.4g} N, {100 * float(-share[wheel, state]):.3g} % of "
        "the total normal load below zero; the vehicle tips", mask=states)
