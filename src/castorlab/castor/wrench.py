"""The ground's wrench on the castor wheel (spec sections 3 and 10), written once for floats and arrays.

The ground acts on the wheel at the contact point C with ``F_C = F_t t + F_n n + F_l l`` and the
rolling-resistance moment ``M_t t``. Rolling resistance with a signed coefficient ``f`` (the sign
of the rolling speed included): ``M_t = f F_n r_w`` and drag ``F_l = -f F_n k``, where ``k = 1`` is
the published model (the *paper* law) and ``k = cos(camber)`` a wheel on a free bearing (the
*free-axle* law: the normal force acts ``f r_w`` ahead of C, so the axle feels no moment about
its spin axis; the paper's pair leaves ``f F_n r_w (1 - cos(camber))`` there).

The wrench is linear in ``F_n`` and ``F_t``, so everything the castor and the vehicle need is its
value per newton of each (:func:`unit_wrenches`): a force and a moment about the mount point D.
The moments are written about the wheel center A, where the wheel's radius enters only as
explicit factors, so that a large wheel keeps their digits: with ``u`` the unit vector from C to
A, ``l x u = -orientation s`` (the frames' ``orientation``),

    r_C/D x t = r_A/D x t - r_w cos(camber) l
    r_C/D x n = r_A/D x n + r_w orientation sin(camber) l
    r_C/D x (-f k l) + f r_w t = -f k r_A/D x l - orientation f r_w ((cos(camber) - k) s - sin(camber) u)

A tire's lateral force acting ``pneumatic_trail`` behind C adds ``pneumatic_trail n`` to the
moment per newton of ``F_t``. Their parts about the swivel axis w are the moment arm of the
lateral force (``(r_C/D x t).w``) and the normal force's swivel moment; the frictionless swivel
bearing's balance about w (:func:`balancing_lateral_force`) is the closed form of spec section 3.
"""

from __future__ import annotations

from typing import Any, NamedTuple

from ..constants import MAX_LATERAL_FORCE_RATIO, MOMENT_ARM_TOL
from .frames import Frames, cross, dot

__all__ = [
    "UnitWrenches",
    "unit_wrenches",
    "lateral_moment",
    "balancing_lateral_force",
    "balanced_wrench",
    "undefined_state",
    "ROLLING_LAWS",
]

#: the rolling-resistance laws of the castor model: drag ``-f F_n`` (the published model) or
#: ``-f F_n cos(camber)`` (a wheel on a free bearing), the moment ``f F_n r_w`` along t in both
ROLLING_LAWS = ("paper", "free-axle")


class UnitWrenches(NamedTuple):
    """The ground's wrench on the castor per newton of normal and of lateral force, about D.

    Attributes
    ----------
    normal_force : tuple of 3 float or ndarray
        Force per newton of ``F_n``: ``n - f k l`` (dimensionless).
    normal_moment : tuple of 3 float or ndarray, m
        Moment about D per newton of ``F_n`` (the rolling-resistance moment included).
    lateral_force : tuple of 3 float or ndarray
        Force per newton of ``F_t``: ``t`` (dimensionless).
    lateral_moment : tuple of 3 float or ndarray, m
        Moment about D per newton of ``F_t`` (at the tire's pneumatic trail behind C).
    normal_swivel : float or ndarray, m
        ``normal_moment . w``: the swivel moment per newton of normal force.
    arm : float or ndarray, m
        ``lateral_moment . w``: the lateral force's moment arm about the swivel axis.
    """

    normal_force: tuple
    normal_moment: tuple
    lateral_force: tuple
    lateral_moment: tuple
    normal_swivel: Any  # numbers of the namespace xp: floats, arrays or traced values
    arm: Any


def lateral_moment(design, frames: Frames, pneumatic_trail=0.0) -> tuple:
    """Moment about D of a unit lateral force along t at C (or ``pneumatic_trail`` behind it), m.

    ``r_C/D x t = r_A/D x t - r_w cos(camber) l``, plus ``pneumatic_trail n``. Its part about w is
    the lateral force's moment arm, which is also the lateral speed of the contact point per unit
    swivel rate, ``(w x r_C/D).t`` (the no-slip kinematics, :mod:`castorlab.castor.swivel`).

    Parameters
    ----------
    design : Castor or namespace
        Design variables (the wheel radius, m).
    frames : Frames
        :func:`castorlab.castor.frames.castor_frames`.
    pneumatic_trail : float or ndarray, m, optional
        How far behind C the force acts (default 0).

    Returns
    -------
    tuple of 3 float or ndarray, m
    """
    g = frames
    ra, t, l = g.r_a, g.t, g.l
    rw_cos = design.wheel_radius * g.cos_camber
    # r_A/D x t with t horizontal
    return (-ra[2] * t[1] - rw_cos * l[0], ra[2] * t[0] - rw_cos * l[1], ra[0] * t[1] - ra[1] * t[0] + pneumatic_trail)


def unit_wrenches(xp, design, frames: Frames, rolling, free_axle=0.0, pneumatic_trail=0.0) -> UnitWrenches:
    """The ground's wrench on the castor per newton of ``F_n`` and of ``F_t``, about D.

    Parameters
    ----------
    xp : types.SimpleNamespace
        A number namespace of :mod:`castorlab.numbers`.
    design : Castor or namespace
        Design variables (the wheel radius, m).
    frames : Frames
        :func:`castorlab.castor.frames.castor_frames` at the swivel angle.
    rolling : float or ndarray
        Signed rolling-resistance coefficient ``f`` (the coefficient times the direction of the
        rolling speed; dimensionless).
    free_axle : float or ndarray, optional
        1 for the free-axle law, 0 for the paper law (default), a dimensionless flag.
    pneumatic_trail : float or ndarray, m, optional
        How far behind C the lateral force acts (a tire's; default 0).

    Returns
    -------
    UnitWrenches
        Forces (dimensionless) and moments about D (m) per newton, and their swivel parts (m).
    """
    g = frames
    rw = design.wheel_radius
    w, s, l, t, u, ra = g.w, g.s, g.l, g.t, g.u, g.r_a
    cos, sin, o = g.cos_camber, g.sin_camber, g.orientation
    drag = -rolling * (1.0 + free_axle * (cos - 1.0))  # F_l per newton of F_n
    # r_A/D x l with l horizontal; r_A/D x n with n = b3
    ra_l = (-ra[2] * l[1], ra[2] * l[0], ra[0] * l[1] - ra[1] * l[0])
    lateral = lateral_moment(design, g, pneumatic_trail)
    lift = rw * o * sin  # the normal force's lever about A
    tilt = -o * rolling * rw  # the rolling-resistance terms about A
    along_s = tilt * (cos - 1.0 - free_axle * (cos - 1.0))  # (cos - k)
    across = -tilt * sin
    normal_moment = (
        ra[1] + drag * ra_l[0] + lift * l[0] + along_s * s[0] + across * u[0],
        -ra[0] + drag * ra_l[1] + lift * l[1] + along_s * s[1] + across * u[1],
        drag * ra_l[2] + along_s * s[2] + across * u[2],
    )
    return UnitWrenches(
        normal_force=(drag * l[0], drag * l[1], 1.0 + 0.0 * drag),
        normal_moment=normal_moment,
        lateral_force=t,
        lateral_moment=lateral,
        normal_swivel=dot(normal_moment, w),
        arm=dot(lateral, w),
    )


def balancing_lateral_force(wrenches: UnitWrenches, normal_force, swivel_moment=0.0):
    """The lateral force that balances the castor about its swivel axis (the closed form, N).

    The bearing passes no moment about w beyond ``-swivel_moment``, so
    ``F_t arm + F_n normal_swivel + swivel_moment = 0``.

    Parameters
    ----------
    wrenches : UnitWrenches
        :func:`unit_wrenches` of the castor.
    normal_force : float or ndarray, N
        ``F_n``.
    swivel_moment : float or ndarray, N m, optional
        Every other moment about w on the castor: its weight and inertia, the bearing's damping
        and friction (default 0, the massless castor of spec section 3).

    Returns
    -------
    float or ndarray, N
        ``F_t`` along t (infinite or NaN where the arm vanishes: see :func:`undefined_state`).
    """
    return -(normal_force * wrenches.normal_swivel + swivel_moment) / wrenches.arm


def balanced_wrench(xp, design, frames: Frames, wrenches: UnitWrenches, rolling, free_axle=0.0):
    """The massless castor's wrench on the vehicle per newton of normal force, its lateral force balanced.

    ``F_t / F_n = -normal_swivel / arm`` (:func:`balancing_lateral_force`) and the wrench
    ``unit normal + (F_t / F_n) unit lateral`` about D, with the moment written about the wheel center:
    ``M = r_A/D x F + M_A`` with ``M_A = -r_w q l - orientation r_w (drag s + f (cos s - sin u))`` and
    ``q = F_t cos(camber) - orientation F_n sin(camber)`` taken from the same balance about w solved for
    q, where the wheel radius cancels exactly: ``q arm = -(orientation sin (r_A x t).w + cos ((r_A x n).w + R))``
    with R the rolling resistance's part of the swivel moment. So a huge wheel keeps the moment's digits
    (the parts that carry r_w cancel by hand, not in rounding).

    Parameters
    ----------
    xp : types.SimpleNamespace
        A number namespace of :mod:`castorlab.numbers`.
    design : Castor or namespace
        Design variables (the wheel radius, m).
    frames : Frames
        :func:`castorlab.castor.frames.castor_frames`.
    wrenches : UnitWrenches
        :func:`unit_wrenches` of the same state (no pneumatic trail).
    rolling : float or ndarray
        The signed rolling-resistance coefficient the wrenches were made with (dimensionless).
    free_axle : float or ndarray, optional
        The rolling law's flag (dimensionless), as for :func:`unit_wrenches`.

    Returns
    -------
    tuple
        ``(ratio, force, moment)``: ``F_t / F_n`` (dimensionless), the force per newton (a 3-tuple,
        dimensionless) and the moment about D per newton (a 3-tuple, m).
    """
    g, wr = frames, wrenches
    rw, o, cos, sin = design.wheel_radius, g.orientation, g.cos_camber, g.sin_camber
    w, s, l, t, u, ra = g.w, g.s, g.l, g.t, g.u, g.r_a
    arm = xp.where(wr.arm == 0.0, 5e-324, wr.arm)
    ratio = -wr.normal_swivel / arm
    a_t = (ra[2] * t[0]) * w[1] - (ra[2] * t[1]) * w[0] + (ra[0] * t[1] - ra[1] * t[0]) * w[2]
    a_n = ra[1] * w[0] - ra[0] * w[1]
    drag = -rolling * (1.0 + free_axle * (cos - 1.0))
    # R: the rolling resistance's swivel moment, r_w only times f (unit_wrenches' terms without the lift)
    tilt = -o * rolling * rw
    ra_l_w = -ra[2] * l[1] * w[0] + ra[2] * l[0] * w[1] + (ra[0] * l[1] - ra[1] * l[0]) * w[2]
    rolling_part = drag * ra_l_w + tilt * ((cos - 1.0 - free_axle * (cos - 1.0)) * dot(s, w) - sin * dot(u, w))
    q = -(o * sin * a_t + cos * (a_n + rolling_part)) / arm
    force = (wr.normal_force[0] + ratio * t[0], wr.normal_force[1] + ratio * t[1], wr.normal_force[2])
    about_a = cross(ra, force)
    turn = -o * rw
    moment = tuple(
        about_a[i] - rw * q * l[i] + turn * (drag * s[i] + rolling * (cos * s[i] - sin * u[i])) for i in range(3)
    )
    return ratio, force, moment


def undefined_state(xp, frames: Frames, arm, ratio=None):
    """True where the castor's equilibrium is undefined.

    The wheel lies flat; or the lateral force has no moment arm about the swivel axis (``|arm|``
    at most :data:`~castorlab.constants.MOMENT_ARM_TOL` times ``|r_C/D|``: rounding error); or,
    given ``ratio`` (``F_t / F_n``), the state is ill-conditioned, ``|ratio|`` above (or NaN)
    :data:`~castorlab.constants.MAX_LATERAL_FORCE_RATIO`. Free of units and of the castor's size.

    Parameters
    ----------
    xp : types.SimpleNamespace
        A number namespace of :mod:`castorlab.numbers`.
    frames : Frames
        :func:`castorlab.castor.frames.castor_frames`.
    arm : float or ndarray, m
        :attr:`UnitWrenches.arm`.
    ratio : float or ndarray, optional
        ``F_t / F_n`` (dimensionless); None skips the conditioning test.

    Returns
    -------
    bool or ndarray of bool
        True where the state is undefined.
    """
    rc = frames.r_c
    # |arm| <= tol |r_C/D| compared squared (lengths are at most MAX_CASTOR_SIZE, whose square is finite)
    reach2 = rc[0] * rc[0] + rc[1] * rc[1] + rc[2] * rc[2]
    bad = xp.logical_or(frames.flat, arm * arm <= (MOMENT_ARM_TOL * MOMENT_ARM_TOL) * reach2)
    if ratio is not None:
        bad = xp.logical_or(bad, xp.logical_not(xp.abs(ratio) <= MAX_LATERAL_FORCE_RATIO))
    return bad
