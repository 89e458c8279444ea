"""The castor as a body with mass on its swivel joint (spec section 10), written once for floats and arrays.

A castor is two rigid parts that turn together about the swivel axis w at the mount point D:
the fork (mass ``m_f`` at ``r_F = -fork_com_behind f1 - fork_com_below w``, inertia ``I_F`` about
an axis parallel to w through its center of mass; its other moments are left out) and the wheel
(mass ``m_w`` at the wheel center A, polar inertia ``I_p`` about s and diametral ``I_p / 2``; its
spin is left out, so it adds no gyroscopic moment).

The mount D is a point of the vehicle, which moves in the ground plane with forward speed ``v``
along b1 of its rear-axle midpoint O and yaw rate ``r`` about b3; the fork turns at ``omega``
relative to it. A point P of the fork at ``r_P`` from D, ``p = D + r_P`` from O, accelerates at::

    a_P = dv/dt b1 + v r b2 + dr/dt b3 x p - r^2 p_h
          + d(omega)/dt w x r_P + 2 omega r b3 x (w x r_P) + omega^2 w x (w x r_P)

and the fork's angular velocity and acceleration are ``Omega = r b3 + omega w`` and
``dOmega/dt = dr/dt b3 + d(omega)/dt w + omega r b3 x w``. :func:`inertial_wrench` gives the
castor's weight and d'Alembert wrench about D, ``m_P (g - a_P)`` at each part and
``-(J dOmega/dt + Omega x J Omega)``, as its value at zero accelerations plus its parts per unit
of ``dv/dt``, ``dr/dt`` and ``d(omega)/dt``: the vehicle's equations (:mod:`castorlab.vehicle.equations`)
are linear in those. Its moment about w enters the castor's swivel balance
(:func:`castorlab.castor.wrench.balancing_lateral_force`); the whole wrench is what the castor's
mass puts on the vehicle through the joint. A massless castor has none of it.
"""

from __future__ import annotations

from typing import NamedTuple

from .frames import Frames, cross, dot

__all__ = ["BodyWrench", "inertial_wrench", "center_of_mass", "swivel_inertia_of", "rotor_of"]


class BodyWrench(NamedTuple):
    """A castor body's weight and d'Alembert wrench about D, affine in the three accelerations.

    Each field is a pair ``(force, moment)`` of ``(x, y, z)`` tuples: the force (N) and the moment
    about D (N m) at zero accelerations (``known``), and per unit of each acceleration.

    Attributes
    ----------
    known : tuple
        At ``dv/dt = dr/dt = d(omega)/dt = 0``: weight, centripetal and Coriolis inertia (N, N m).
    forward : tuple
        Per unit of ``dv/dt`` (kg, kg m).
    yaw : tuple
        Per unit of ``dr/dt`` (kg m, kg m^2).
    swivel : tuple
        Per unit of ``d(omega)/dt`` (kg m, kg m^2).
    """

    known: tuple
    forward: tuple
    yaw: tuple
    swivel: tuple


def center_of_mass(xp, mass, frames: Frames):
    """The castor's total mass and its center of mass relative to D.

    Parameters
    ----------
    xp : types.SimpleNamespace
        A number namespace of :mod:`castorlab.numbers`.
    mass : CastorMass or namespace
        The mass fields (kg, m, kg m^2).
    frames : Frames
        :func:`castorlab.castor.frames.castor_frames` at the swivel angle.

    Returns
    -------
    tuple
        ``(total, com)``: kg, and an ``(x, y, z)`` tuple in m (0 where the castor is massless).
    """
    mf, mw = mass.fork_mass, mass.wheel_mass
    total = mf + mw
    fork = _fork_point(mass, frames)
    safe = xp.where(total > 0, total, 1.0)
    com = tuple(xp.where(total > 0, (mf * fork[i] + mw * frames.r_a[i]) / safe, 0.0 * fork[i]) for i in range(3))
    return total, com


def swivel_inertia_of(xp, mass, design):
    """Moment of inertia of fork and wheel about the swivel axis (kg m^2).

    ``I_F + m_f b^2 + I_p sin^2(bank) + (I_p / 2) cos^2(bank) + m_w (trail^2 + (lateral_trail cos(bank))^2)``,
    the coefficient of ``d(omega)/dt`` in the moment about w of :func:`inertial_wrench` (it does not
    depend on the swivel angle).

    Parameters
    ----------
    xp : types.SimpleNamespace
        A number namespace of :mod:`castorlab.numbers`.
    mass : CastorMass or namespace
        The mass fields.
    design : Castor or namespace
        Design variables (rad, m).

    Returns
    -------
    float or ndarray, kg m^2
    """
    sb, cb = xp.sin(design.bank), xp.cos(design.bank)
    wheel = mass.wheel_inertia * (sb * sb + 0.5 * cb * cb)
    distance2 = design.trail * design.trail + (design.lateral_trail * cb) ** 2
    behind = mass.fork_com_behind
    return mass.fork_inertia + mass.fork_mass * behind * behind + wheel + mass.wheel_mass * distance2


def rotor_of(xp, mass, design, swivel_inertia=None):
    """The castor's mass fields for its balance, with an extra rotor about w to reach ``swivel_inertia``.

    Parameters
    ----------
    xp : types.SimpleNamespace
        A number namespace of :mod:`castorlab.numbers`.
    mass : CastorMass or namespace
        The castor's mass fields (kg, m, kg m^2).
    design : Castor or namespace
        Design variables (rad, m).
    swivel_inertia : float, ndarray or None, kg m^2, optional
        The whole inertia about the swivel axis, at least :func:`swivel_inertia_of` of ``mass``
        (the rest is added to ``fork_inertia``); None: the mass fields' own.

    Returns
    -------
    types.SimpleNamespace or None
        The fields (``fork_inertia`` raised), or None where there is no mass and no inertia (the
        massless castor).
    """
    from types import SimpleNamespace

    from ..errors import ParameterError

    fields = ("fork_mass", "fork_com_behind", "fork_com_below", "fork_inertia", "wheel_mass", "wheel_inertia")
    values = SimpleNamespace(**{name: getattr(mass, name) for name in fields})
    if swivel_inertia is not None:
        own = swivel_inertia_of(xp, values, design)
        extra = swivel_inertia - own
        if xp.any(extra < -1e-12 * (own + 1e-300)):
            raise ParameterError(
                f"swivel_inertia = {swivel_inertia!r} kg m^2 is less than the castor's mass "
                f"properties give ({own!r} kg m^2); give at least that, or None"
            )
        values.fork_inertia = values.fork_inertia + xp.maximum(extra, 0.0)
    if not (
        xp.any(values.fork_mass)
        or xp.any(values.wheel_mass)
        or xp.any(values.fork_inertia)
        or xp.any(values.wheel_inertia)
    ):
        return None
    return values


def _fork_point(mass, g: Frames):
    b, h = mass.fork_com_behind, mass.fork_com_below
    return (-b * g.f1[0] - h * g.w[0], -b * g.f1[1] - h * g.w[1], -b * g.f1[2] - h * g.w[2])


def _point_mass(m, r, mount, w, v, yaw_rate, omega, gravity):
    """The d'Alembert wrench about D of a point mass ``m`` at ``r`` from D (the module docstring)."""
    p = (mount[0] + r[0], mount[1] + r[1], mount[2] + r[2])
    w_r = cross(w, r)
    turn = (-w_r[1], w_r[0], 0.0)  # b3 x (w x r)
    wr = dot(w, r)
    spin = (w[0] * wr - r[0], w[1] * wr - r[1], w[2] * wr - r[2])  # w x (w x r)
    coriolis = 2.0 * omega * yaw_rate
    omega2 = omega * omega
    r2 = yaw_rate * yaw_rate
    accel = (
        -r2 * p[0] + coriolis * turn[0] + omega2 * spin[0],
        v * yaw_rate - r2 * p[1] + coriolis * turn[1] + omega2 * spin[1],
        omega2 * spin[2],
    )
    force = tuple(m * (gravity[i] - accel[i]) for i in range(3))
    forward = (-m, 0.0 * m, 0.0 * m)
    yaw = (m * p[1], -m * p[0], 0.0 * m)  # -m b3 x p
    swivel = (-m * w_r[0], -m * w_r[1], -m * w_r[2])
    return tuple((f, cross(r, f)) for f in (force, forward, yaw, swivel))


def inertial_wrench(xp, mass, design, frames: Frames, mount, v, yaw_rate, omega, gravity) -> BodyWrench:
    """The castor's weight and d'Alembert wrench about D, affine in ``dv/dt``, ``dr/dt`` and ``d(omega)/dt``.

    Parameters
    ----------
    xp : types.SimpleNamespace
        A number namespace of :mod:`castorlab.numbers`.
    mass : CastorMass or namespace
        The mass fields (kg, m, kg m^2).
    design : Castor or namespace
        Design variables (rad, m).
    frames : Frames
        :func:`castorlab.castor.frames.castor_frames` at the swivel angle.
    mount : tuple of 3 float or ndarray, m
        D relative to the vehicle's origin O, in the same frame as ``frames``.
    v : float or ndarray, m/s
        Forward speed of O along b1.
    yaw_rate : float or ndarray, rad/s
        The vehicle's yaw rate ``r``.
    omega : float or ndarray, rad/s
        The fork's swivel rate relative to the vehicle.
    gravity : tuple of 3 float or ndarray, m/s^2
        Gravity per unit mass in that frame.

    Returns
    -------
    BodyWrench
        Forces (N per unit) and moments about D (N m per unit).
    """
    g = frames
    w, s = g.w, g.s
    parts = [
        _point_mass(mass.fork_mass, _fork_point(mass, g), mount, w, v, yaw_rate, omega, gravity),
        _point_mass(mass.wheel_mass, g.r_a, mount, w, v, yaw_rate, omega, gravity),
    ]
    total = [tuple(tuple(a + b for a, b in zip(parts[0][k][j], parts[1][k][j])) for j in range(2)) for k in range(4)]
    # the rotors: -(J dOmega/dt + Omega x J Omega); the fork J_F = I_F w w^T, the wheel
    # J_W = I_d 1 + (I_p - I_d) s s^T with I_d = I_p / 2
    i_f, i_d = mass.fork_inertia, 0.5 * mass.wheel_inertia
    d_i = mass.wheel_inertia - i_d
    b3_w = (-w[1], w[0], 0.0 * w[0])
    sin_bank = dot(s, w)
    s_dot_turn = dot(s, b3_w)
    spin_f = yaw_rate * w[2] + omega  # Omega . w
    spin_s = yaw_rate * s[2] + omega * sin_bank  # Omega . s
    omega_x_s = cross((0.0, 0.0, yaw_rate), s)
    w_x_s = cross(w, s)
    rate = omega * yaw_rate
    known_m = tuple(
        -(
            rate * (i_d * b3_w[i] + d_i * s_dot_turn * s[i])
            + i_f * spin_f * yaw_rate * b3_w[i]
            + d_i * spin_s * (omega_x_s[i] + omega * w_x_s[i])
        )
        for i in range(3)
    )
    yaw_m = tuple(-(i_d * (1.0 if i == 2 else 0.0) + d_i * s[2] * s[i] + i_f * w[2] * w[i]) for i in range(3))
    swivel_m = tuple(-(i_d * w[i] + d_i * sin_bank * s[i] + i_f * w[i]) for i in range(3))
    add: tuple[tuple | None, ...] = (known_m, None, yaw_m, swivel_m)
    out = []
    for k in range(4):
        force, moment = total[k]
        extra = add[k]
        if extra is not None:
            moment = tuple(moment[i] + extra[i] for i in range(3))
        out.append((force, moment))
    return BodyWrench(*out)
