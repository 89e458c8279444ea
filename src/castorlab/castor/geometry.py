"""The one place where the spec's frames are turned into numbers (spec section 2).

Every function here works on separate ``(x, y, z)`` component arrays rather
than stacked vectors: they broadcast over the design and the state without
allocating a trailing axis, which keeps the loads core and the simulation's
right-hand side fast. :mod:`castorlab.castor.kinematics` and
:mod:`castorlab.castor.loads` wrap them in validated, named results; the
vehicle model calls them directly in its hot loops.

Nothing here validates its input: callers do.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np

from ..constants import FLAT_WHEEL_TOL, MAX_LATERAL_FORCE_RATIO, MOMENT_ARM_TOL
from .design import DESIGN_NAMES

__all__ = ["geometry", "moment_arm", "lateral_force_ratio", "swivel_moment_terms", "contact_wrench", "undefined_mask",
           "design_args", "cross", "dot"]


def geometry(castor, swivel) -> SimpleNamespace:
    """Vectors of spec section 2 as component tuples ``(x, y, z)``.

    Arrays broadcast over the design and ``swivel``; no input validation
    (callers validate).

    Parameters
    ----------
    castor : Castor or namespace
        A :class:`~castorlab.castor.design.Castor` or any object with its design
        attributes in SI units (SciPy's elementwise solvers pass plain arrays).
    swivel : float or ndarray, rad
        Swivel angle of the fork.

    Returns
    -------
    types.SimpleNamespace
        ``w, f1, f2, s, l, t``: unit vectors (dimensionless); ``u``: unit vector from C
        to the wheel center A, in the wheel plane (dimensionless); ``rA, rC``: A and C
        relative to D, m; ``sin_camber, cos_camber`` (dimensionless); ``flat``: bool,
        True where the wheel plane is parallel to the ground or the rolling
        direction is undefined.
    """
    cant, rake, bank = castor.cant, castor.rake, castor.bank
    cx, sx = np.cos(cant), np.sin(cant)
    cy, sy = np.cos(rake), np.sin(rake)
    cd, sd = np.cos(swivel), np.sin(swivel)
    cb, sb = np.cos(bank), np.sin(bank)
    # a1, a2, a3 = Rx(cant) Ry(rake) (b1, b2, b3); the fork frame adds Rz(swivel).
    a1 = (cy, sx * sy, -cx * sy)
    a2 = (0.0, cx, sx)
    w = (sy, -sx * cy, cx * cy)
    f1 = tuple(cd * a1[i] + sd * a2[i] for i in range(3))
    f2 = tuple(cd * a2[i] - sd * a1[i] for i in range(3))
    s = tuple(cb * f2[i] + sb * w[i] for i in range(3))
    sin_camber = s[2]
    cos_camber = np.sqrt(s[0] * s[0] + s[1] * s[1])   # |s x n|: keeps its digits near a flat wheel
    flat = cos_camber < FLAT_WHEEL_TOL
    safe_cos = np.maximum(cos_camber, FLAT_WHEEL_TOL)  # flat states are flagged, not used
    # l = +-unit(s x n) with l.f1 > 0; s x n = (s_y, -s_x, 0)
    lx, ly = s[1] / safe_cos, -s[0] / safe_cos
    along = lx * f1[0] + ly * f1[1]
    flat = flat | (np.abs(along) < FLAT_WHEEL_TOL)
    sign = np.copysign(1.0, along)
    lx, ly = sign * lx, sign * ly
    zero = 0.0 * lx
    l = (lx, ly, zero)
    t = (ly, -lx, zero)  # t = l x n
    rw, lw, lf, ls = castor.wheel_radius, castor.stem_length, castor.trail, castor.lateral_trail
    rA = tuple(-lf * f1[i] - lw * w[i] + ls * s[i] for i in range(3))
    # r_C/A = -r_w unit(n - (n.s) s)
    ux, uy, uz = (-sin_camber * s[0] / safe_cos, -sin_camber * s[1] / safe_cos,
                  (1.0 - sin_camber * s[2]) / safe_cos)
    rC = (rA[0] - rw * ux, rA[1] - rw * uy, rA[2] - rw * uz)
    return SimpleNamespace(w=w, f1=f1, f2=f2, s=s, l=l, t=t, u=(ux, uy, uz), rA=rA, rC=rC,
                           sin_camber=sin_camber, cos_camber=cos_camber, flat=flat)


def cross(a, b):
    """Cross product of two (x, y, z) component tuples.

    Parameters
    ----------
    a, b : tuple of three float or ndarray
        Components of two vectors, any unit; they broadcast.

    Returns
    -------
    tuple of three float or ndarray
        ``a x b``, in the product of the units of ``a`` and ``b``.
    """
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def dot(a, b):
    """Dot product of two (x, y, z) component tuples.

    Parameters
    ----------
    a, b : tuple of three float or ndarray
        Components of two vectors, any unit; they broadcast.

    Returns
    -------
    float or ndarray
        ``a . b``, in the product of the units of ``a`` and ``b``.
    """
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def moment_arm(castor, g) -> np.ndarray:
    """``(r_C/D x t) . w``: the lateral force's moment arm about the swivel axis.

    It is also ``(w x r_C/D) . t``, the lateral speed of the contact point per
    unit swivel rate, which :mod:`castorlab.castor.swivel` uses.

    Parameters
    ----------
    castor : Castor or namespace
        The design (unused; kept so that every kernel function takes the design first).
    g : types.SimpleNamespace
        From :func:`geometry`.

    Returns
    -------
    float or ndarray, m
        The signed moment arm.
    """
    return dot(cross(g.rC, g.t), g.w)


def swivel_moment_terms(g):
    """Moments about the swivel axis w per unit normal force, longitudinal force and rolling moment.

    Parameters
    ----------
    g : types.SimpleNamespace
        The result of :func:`geometry`.

    Returns
    -------
    tuple of ndarray
        ``((r x n).w, (r x l).w, t.w)`` with ``r = r_C/D`` (m, m, 1): the moment
        of the ground's wrench at C about w is
        ``F_t * moment_arm + F_n (r x n).w + F_l (r x l).w + M_t t.w``.
    """
    r, l, w, t = g.rC, g.l, g.w, g.t
    # n = b3 and l, t horizontal: the cross products written out
    r_n_w = r[1] * w[0] - r[0] * w[1]
    r_l_w = -r[2] * l[1] * w[0] + r[2] * l[0] * w[1] + (r[0] * l[1] - r[1] * l[0]) * w[2]
    t_w = t[0] * w[0] + t[1] * w[1]
    return r_n_w, r_l_w, t_w


def lateral_force_ratio(design, g, arm, fr):
    """``F_t / F_n`` from the closed form: F_t is proportional to F_n, so this is a ratio of lengths.

    ``arm`` is :func:`moment_arm`; ``fr`` the (possibly signed) rolling-resistance
    coefficient. With ``M_t = f_r F_n r_w`` and ``F_l = -f_r F_n``::

        F_t / F_n = -(f_r r_w (t.w) + (r x n).w - f_r (r x l).w) / (r x t).w

    Parameters
    ----------
    design : Castor or namespace
        The design (its wheel radius, m).
    g : types.SimpleNamespace
        From :func:`geometry`.
    arm : float or ndarray, m
        From :func:`moment_arm` (NaN where undefined, to propagate).
    fr : float or ndarray
        Rolling-resistance coefficient f_r (dimensionless, signed).

    Returns
    -------
    float or ndarray
        The ratio ``F_t / F_n`` (dimensionless); infinite or NaN where ``arm`` is zero.
    """
    r_n_w, r_l_w, t_w = swivel_moment_terms(g)
    return -(fr * (design.wheel_radius * t_w - r_l_w) + r_n_w) / arm


def undefined_mask(castor, g, arm, ratio=None) -> np.ndarray:
    """True where the equilibrium is undefined.

    The wheel lies flat; or the lateral force has no moment arm about the swivel
    axis (``|arm|`` at most :data:`~castorlab.constants.MOMENT_ARM_TOL` times
    ``|r_C/D|``, i.e. rounding error); or, with ``ratio`` (:func:`lateral_force_ratio`),
    the state is ill-conditioned: ``|F_t| / F_n`` above (or NaN)
    :data:`~castorlab.constants.MAX_LATERAL_FORCE_RATIO`. All three tests are free of
    units and of the castor's size.

    Parameters
    ----------
    castor : Castor or namespace
        The design (unused: the tolerance is relative to ``|r_C/D|``; kept so that every
        kernel function takes the design first).
    g : types.SimpleNamespace
        From :func:`geometry`.
    arm : float or ndarray, m
        From :func:`moment_arm`.
    ratio : float or ndarray, optional
        From :func:`lateral_force_ratio` (dimensionless); None skips the conditioning test.

    Returns
    -------
    ndarray of bool
        True where the state is undefined.
    """
    with np.errstate(over="ignore"):
        reach = np.sqrt(dot(g.rC, g.rC))
    if not np.all(np.isfinite(reach)):   # a design beyond 1e154 m: |r_C/D| without overflowing its square
        reach = np.hypot(np.hypot(g.rC[0], g.rC[1]), g.rC[2])
    bad = g.flat | (np.abs(arm) <= MOMENT_ARM_TOL * reach)
    if ratio is not None:
        bad = bad | ~(np.abs(ratio) <= MAX_LATERAL_FORCE_RATIO)
    return bad


def contact_wrench(design, g, arm, fn, fr, ratio=None):
    """F_t, F_l, M_t, F_C and the moment on the vehicle about D, from the closed form.

    Vectors are (x, y, z) component tuples; ``arm`` is :func:`moment_arm`;
    ``ratio`` is :func:`lateral_force_ratio` if the caller has it already.
    No validation: ``fr`` may be signed (a wheel rolling against l, as in the
    time-domain simulation).

    Parameters
    ----------
    design : Castor or namespace
        The design (its wheel radius, m, sets M_t).
    g : types.SimpleNamespace
        From :func:`geometry`.
    arm : float or ndarray, m
        From :func:`moment_arm` (NaN where undefined, to propagate).
    fn : float or ndarray, N
        Normal force F_n of the ground on the wheel.
    fr : float or ndarray
        Rolling-resistance coefficient f_r (dimensionless, signed).
    ratio : float or ndarray, optional
        ``F_t / F_n`` from :func:`lateral_force_ratio` (dimensionless), if the caller has
        it already; None computes it.

    Returns
    -------
    tuple
        ``(F_t, F_l, M_t, F_C, M)``: lateral and longitudinal force (N), rolling-resistance
        moment (N m), the ground force on the castor (component tuple, N) and the moment
        on the vehicle about D (component tuple, N m).
    """
    t, l, w, s, u, ra = g.t, g.l, g.w, g.s, g.u, g.rA
    rw = design.wheel_radius
    fl = -fr * fn
    mt = -fl * rw
    ft = fn * (lateral_force_ratio(design, g, arm, fr) if ratio is None else ratio)
    fc = (ft * t[0] + fl * l[0], ft * t[1] + fl * l[1], fn + 0.0 * ft)
    # Moment on the vehicle about D: M = M_t t + r_C/D x F_C = r_A/D x F_C + M_A, with M_A the moment
    # about the wheel center A. In the wheel's frame (l, u, s), l x u = sigma s, t = sigma (cos s - sin u),
    #     M_A = -r_w q l + r_w F_l sigma ((1 - cos) s + sin u),   q = F_t cos + sigma F_n sin,
    # and q follows from the closed form with the large terms (r_w times O(1)) cancelled by hand, so a
    # big wheel keeps its moment exact instead of losing it to rounding in r_C/D x F_C.
    cos, sin = g.cos_camber, g.sin_camber
    sigma = np.copysign(1.0, dot(cross(l, u), s))
    a_t, a_l = dot(cross(ra, t), w), dot(cross(ra, l), w)
    a_n = ra[1] * w[0] - ra[0] * w[1]
    plane = ((1.0 - cos) * dot(s, w) + sin * dot(u, w))
    q = fn * (-cos * a_n + fr * cos * a_l + sigma * sin * a_t + rw * fr * sigma * cos * plane) / arm
    ra_x_f = cross(ra, fc)
    mv = tuple(ra_x_f[i] - rw * q * l[i] + rw * fl * sigma * ((1.0 - cos) * s[i] + sin * u[i]) for i in range(3))
    return ft, fl, mt, fc, mv


def design_args(castor, shape) -> tuple[np.ndarray, ...]:
    """The design variables broadcast to ``shape``, in :data:`DESIGN_NAMES` order.

    For SciPy's elementwise solvers, which pass only the still-active elements of their ``args``.

    Parameters
    ----------
    castor : Castor
        The design.
    shape : tuple of int
        The shape to broadcast to (the design's shape must broadcast to it).

    Returns
    -------
    tuple of ndarray
        One read-only array per design variable, SI units (rad, m).
    """
    return tuple(np.broadcast_to(np.asarray(getattr(castor, name), dtype=float), shape)
                 for name in DESIGN_NAMES)
