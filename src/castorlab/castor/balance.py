"""The castor's balance about its swivel axis, at any state of its mount (spec sections 3, 8 and 10).

The castor turns about w at D, which moves with the vehicle (forward speed ``v`` of the vehicle's
origin O along b1, yaw rate ``r``). The moment about w of everything on the castor, the ground's
wrench (:mod:`castorlab.castor.wrench`), its weight and d'Alembert inertia
(:mod:`castorlab.castor.body`), balances the bearing's damping and friction. That balance is
eliminated here, for floats or arrays (:mod:`castorlab.numbers`):

- on a **no-slip** tire the swivel rate follows from the kinematics (the contact point's velocity
  has no part along t: ``omega = -(v_vehicle(C).t) / arm``), its derivative from the same
  kinematics evaluated on dual numbers, and the balance gives the ground's lateral force: the
  closed form of spec section 3 for a massless castor;
- on a **compliant** tire (:class:`~castorlab.castor.tire.Tire`) the lateral force follows from the
  slip state ``alpha_eff`` (proportional to the normal force), and the balance gives the swivel's
  angular acceleration.

Either way what is left, the castor's wrench on the vehicle through its joint, is affine in the
castor's normal force and the vehicle's two accelerations: :class:`CastorBalance` holds it about D,
and the whole vehicle's equations (:mod:`castorlab.vehicle.equations`) and the towed castor
(:mod:`castorlab.castor.shimmy`) assemble it.
"""

from __future__ import annotations

from typing import NamedTuple

from ..numbers import Dual, dual_namespace
from .body import center_of_mass, inertial_wrench
from .frames import Frames, castor_frames, cross, dot
from .tire import tire_force
from .wrench import balanced_wrench, lateral_moment, undefined_state, unit_wrenches

__all__ = ["CastorBalance", "castor_balance", "FRICTION_SMOOTHING"]

#: rad/s: the bearing's Coulomb friction ramps in as tanh(swivel rate / this)
FRICTION_SMOOTHING = 1e-3


class CastorBalance(NamedTuple):
    """A castor's balance eliminated: its wrench on the vehicle about D, affine in N, dv/dt and dr/dt.

    Attributes
    ----------
    per_normal, known, per_forward, per_yaw : list of 6 float or ndarray
        The wrench (force N, moment about D N m) per newton of the castor's normal force, at zero of
        the rest, per unit of ``dv/dt`` and per unit of ``dr/dt``.
    lateral : tuple of 4
        The ground's lateral force F_t the same way: (per N, known N, per dv/dt, per dr/dt).
    swivel_rate : float or ndarray, rad/s
        The kinematic rate (no-slip) or the given one (compliant).
    accel : tuple of 4
        ``d(omega)/dt`` the same way (rad/s^2 per unit).
    slip_rate : float or ndarray or None, rad/s
        ``d(alpha_eff)/dt`` on a compliant tire.
    contact : tuple of 2, m
        The contact point (x, y) relative to the vehicle's origin.
    rolling : float or ndarray, m/s
        The contact point's velocity along l (as a point of the fork).
    bad : bool or ndarray of bool
        True where the castor is undefined (flat wheel, no moment arm).
    loss : float or ndarray, W
        The bearing's damping and friction power.
    gravity_power : float or ndarray, W
        The power of the castor's weight.
    rolling_loss : float or ndarray, m/s
        The power rolling resistance takes, per newton of normal force.
    rolling_moment : float or ndarray, m
        The rolling-resistance moment along t per newton of normal force, ``f r_w`` signed.
    mount : tuple of 3, m
        D.
    frames : Frames
        The castor's frames.
    wrenches : UnitWrenches
        The ground's unit wrenches.
    """

    per_normal: list
    known: list
    per_forward: list
    per_yaw: list
    lateral: tuple
    swivel_rate: object
    accel: tuple
    slip_rate: object
    contact: tuple
    rolling: object
    bad: object
    loss: object
    gravity_power: object
    rolling_loss: object
    rolling_moment: object
    mount: tuple
    frames: object
    wrenches: object


def _six(force, moment):
    return [force[0], force[1], force[2], moment[0], moment[1], moment[2]]


def _values(frames: Frames) -> Frames:
    """Frames of :class:`~castorlab.numbers.Dual` numbers as plain values."""

    def v(x):
        if isinstance(x, tuple):
            return tuple(v(c) for c in x)
        return x.value if isinstance(x, Dual) else x

    return Frames(*(v(f) for f in frames))


def castor_balance(
    xp,
    design,
    mass,
    mount,
    rolling_resistance,
    damping,
    friction,
    tire,
    v,
    yaw_rate,
    gravity,
    swivel,
    swivel_rate,
    slip,
    rolling_sign,
    *,
    frames=None,
) -> CastorBalance:
    """Eliminate a castor's balance about its swivel axis.

    Parameters
    ----------
    xp : types.SimpleNamespace
        A number namespace of :mod:`castorlab.numbers`.
    design : Castor or namespace
        Design variables (rad, m) and ``free_axle`` (the rolling law's 0/1 flag).
    mass : CastorMass, namespace or None
        The castor's mass fields (None: massless, no inertia).
    mount : tuple of 3 float or ndarray, m
        D relative to the vehicle's origin O.
    rolling_resistance : float or ndarray
        Coefficient of the wheel (dimensionless).
    damping, friction : float or ndarray, N m s/rad and N m
        The swivel bearing's viscous damping and Coulomb friction.
    tire : Tire or None
        A compliant tire, or None (no slip).
    v, yaw_rate : float or ndarray, m/s and rad/s
        The vehicle's forward speed and yaw rate.
    gravity : tuple of 3 float or ndarray, m/s^2
        Gravity per unit mass.
    swivel : float or ndarray, rad
        The swivel angle.
    swivel_rate, slip : float, ndarray or None, rad/s and rad
        On a compliant tire, the swivel rate and the lagged slip (states); None with no slip.
    rolling_sign : callable
        Maps the rolling speed (m/s) to the direction factor of rolling resistance.
    frames : Frames, optional
        :func:`~castorlab.castor.frames.castor_frames` at ``swivel``, if the caller has them.

    Returns
    -------
    CastorBalance
    """
    rigid = tire is None
    heavy = mass is not None
    r = yaw_rate
    g_d = None
    if rigid and heavy:  # the swivel rate's derivative: the frames on dual numbers
        g_d = castor_frames(dual_namespace(xp), design, Dual(swivel, 1.0))
        g = _values(g_d)
    else:
        g = frames if frames is not None else castor_frames(xp, design, swivel)
    rc, t, l, w = g.r_c, g.t, g.l, g.w
    cx, cy = mount[0] + rc[0], mount[1] + rc[1]
    base_arm = dot(lateral_moment(design, g), w)
    bad = undefined_state(xp, g, base_arm)
    safe_arm = xp.where(bad, 1.0, base_arm)
    omega = -(v * t[0] + r * (cx * t[1] - cy * t[0])) / safe_arm if rigid else swivel_rate
    w_rc = cross(w, rc)
    vc = (v - r * cy + omega * w_rc[0], r * cx + omega * w_rc[1])
    rolling = vc[0] * l[0] + vc[1] * l[1]
    signed = rolling_resistance * rolling_sign(rolling)
    wr = unit_wrenches(xp, design, g, signed, design.free_axle, 0.0 if rigid else tire.pneumatic_trail)
    arm = xp.where(bad, 1.0, wr.arm)
    ground_n = _six(wr.normal_force, wr.normal_moment)
    lat = _six(wr.lateral_force, wr.lateral_moment)
    bearing = damping * omega + friction * xp.tanh(omega / FRICTION_SMOOTHING)
    if heavy:
        body = inertial_wrench(xp, mass, design, g, mount, v, r, omega, gravity)
        b0, bv, br, bw = (_six(*body.known), _six(*body.forward), _six(*body.yaw), _six(*body.swivel))
    else:
        b0 = bv = br = bw = [0.0] * 6

    def about_w(wrench):
        return wrench[3] * w[0] + wrench[4] * w[1] + wrench[5] * w[2]

    def combine(base, per, factor):
        return [base[i] + factor * per[i] for i in range(6)]

    slip_rate = None
    if rigid:
        accel = (0.0, 0.0, 0.0, 0.0)
        if heavy:
            # d(omega)/dt = a_v dv/dt + a_r dr/dt + (d omega / d swivel) omega
            assert g_d is not None, "a rigid heavy castor has its frames on dual numbers"
            rc_d, t_d = g_d.r_c, g_d.t
            arm_d = dot(lateral_moment(design, g_d), g_d.w)
            omega_d = -(v * t_d[0] + r * ((mount[0] + rc_d[0]) * t_d[1] - (mount[1] + rc_d[1]) * t_d[0])) / arm_d
            accel = (0.0, omega_d.derivative * omega, -t[0] / safe_arm, (cy * t[0] - cx * t[1]) / safe_arm)
            b0, bv, br = combine(b0, bw, accel[1]), combine(bv, bw, accel[2]), combine(br, bw, accel[3])
        # the ground's lateral force balances the castor about w
        ratio, force, moment = balanced_wrench(xp, design, g, wr, signed, design.free_axle)
        lateral = (ratio, -(about_w(b0) - bearing) / arm, -about_w(bv) / arm, -about_w(br) / arm)
        per_normal, known = _six(force, moment), combine(b0, lat, lateral[1])
        forward, yaw = combine(bv, lat, lateral[2]), combine(br, lat, lateral[3])
    else:
        # the tire's lateral force (proportional to N) and the swivel's angular acceleration
        camber = xp.asin(xp.clip(g.sin_camber, -1.0, 1.0))
        ratio = tire_force(xp, tire, slip, camber, 1.0, rolling_resistance)
        lateral = (ratio, 0.0, 0.0, 0.0)
        own = combine(ground_n, lat, ratio)
        inertia = -about_w(bw)
        accel = tuple(x / inertia for x in (about_w(own), about_w(b0) - bearing, about_w(bv), about_w(br)))
        per_normal, known = combine(own, bw, accel[0]), combine(b0, bw, accel[1])
        forward, yaw = combine(bv, bw, accel[2]), combine(br, bw, accel[3])
        v_t = vc[0] * t[0] + vc[1] * t[1]
        slip_rate = (-v_t - xp.abs(rolling) * slip) / tire.relaxation_length
    gravity_power = 0.0
    if heavy:  # the castor's weight at its center of mass, moving with the vehicle and the swivel
        total, com = center_of_mass(xp, mass, g)
        w_g = cross(w, com)
        gx, gy, gz = gravity
        gravity_power = total * (
            gx * (v - r * (mount[1] + com[1]) + omega * w_g[0])
            + gy * (r * (mount[0] + com[0]) + omega * w_g[1])
            + gz * omega * w_g[2]
        )
    # the power rolling resistance takes: its drag along the rolling speed and its moment about w
    rolling_part = wr.normal_swivel - (rc[1] * w[0] - rc[0] * w[1])
    drag = wr.normal_force[0] * l[0] + wr.normal_force[1] * l[1]
    return CastorBalance(
        per_normal=per_normal,
        known=known,
        per_forward=forward,
        per_yaw=yaw,
        lateral=lateral,
        swivel_rate=omega,
        accel=accel,
        slip_rate=slip_rate,
        contact=(cx, cy),
        rolling=rolling,
        bad=bad,
        loss=bearing * omega,
        gravity_power=gravity_power,
        rolling_loss=-drag * rolling - omega * rolling_part,
        rolling_moment=signed * design.wheel_radius,
        mount=mount,
        frames=g,
        wrenches=wr,
    )
