"""Castor kinematics (spec section 2): unit vectors, points, camber, heading, height.

All vectors are expressed in the vehicle frame B (b1 forward, b2 left, b3 up;
the ground is z = 0 and ``n = b3``). Points are given relative to the ground
point directly below the mount point D, so ``D = (0, 0, height)`` and the
contact point C lies on the ground (z = 0).

The internal :func:`geometry` works on separate x, y, z component arrays and
is shared with :mod:`castorlab.loads` and :mod:`castorlab.turning`; it is
the one place where the spec's frames are turned into numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np

from ._results import ResultMixin
from .design import DESIGN_NAMES, Castor, check_array

__all__ = ["Kinematics", "HeightRange", "kinematics", "height_range", "geometry"]

#: camber this close to 90 degrees (cos below this) means the wheel lies flat: undefined
FLAT_WHEEL_TOL = 1e-9


def geometry(castor: Castor, swivel) -> SimpleNamespace:
    """Vectors of spec section 2 as component tuples ``(x, y, z)``.

    Returns a namespace with ``w, f1, f2, s, l, t`` (unit vectors), ``rA, rC``
    (A and C relative to D), ``sin_camber, cos_camber`` and ``flat``, a bool
    array that is True where the wheel plane is parallel to the ground or the
    rolling direction is undefined. Arrays broadcast over the design and
    ``swivel``; no input validation (callers validate).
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
    cos_camber = np.sqrt(np.maximum(1.0 - sin_camber * sin_camber, 0.0))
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
    return SimpleNamespace(w=w, f1=f1, f2=f2, s=s, l=l, t=t, rA=rA, rC=rC,
                           sin_camber=sin_camber, cos_camber=cos_camber, flat=flat)


def _stack(vector, shape) -> np.ndarray:
    return np.stack([np.broadcast_to(np.asarray(c, dtype=float), shape) for c in vector], axis=-1)


@dataclass(frozen=True, repr=False)
class Kinematics(ResultMixin):
    """Geometry of a castor at given swivel angles (spec section 2).

    Vector fields have a trailing axis of length 3 and are expressed in the
    vehicle frame B; points are relative to the ground point below D.

    Attributes
    ----------
    swivel : ndarray, rad
        Swivel angle of the fork about the swivel axis.
    w : ndarray (..., 3)
        Unit vector along the swivel axis (upward).
    f1, f2 : ndarray (..., 3)
        Fork frame unit vectors: f1 points from the wheel toward the axis along
        the fork arm's horizontal direction at zero tilt, f2 = w x f1.
    s : ndarray (..., 3)
        Unit vector along the wheel spin axis.
    l : ndarray (..., 3)
        Rolling direction (horizontal, l.f1 > 0: the wheel trails).
    t : ndarray (..., 3)
        Lateral direction ``t = l x n`` (horizontal, to the right of l).
    n : ndarray (..., 3)
        Ground normal, b3.
    D, A, C : ndarray (..., 3), m
        Mount point, wheel centre and contact point.
    camber : ndarray, rad
        Angle between the wheel plane and the ground normal, ``sin(camber) = s.n``.
    heading : ndarray, rad
        Angle of l from b1 about b3, in (-pi, pi].
    height : ndarray, m
        Height of D above the ground.
    undefined : ndarray of bool
        True where the wheel lies flat (rolling direction undefined); the other
        fields are NaN there.
    """

    swivel: np.ndarray
    w: np.ndarray
    f1: np.ndarray
    f2: np.ndarray
    s: np.ndarray
    l: np.ndarray
    t: np.ndarray
    n: np.ndarray
    D: np.ndarray
    A: np.ndarray
    C: np.ndarray
    camber: np.ndarray
    heading: np.ndarray
    height: np.ndarray
    undefined: np.ndarray

    _VECTORS = ("w", "f1", "f2", "s", "l", "t", "n", "D", "A", "C")


def kinematics(castor: Castor, swivel) -> Kinematics:
    """Unit vectors, points, camber, heading and height of D at swivel angle ``swivel``.

    Parameters
    ----------
    castor : Castor
        The design; its fields broadcast with ``swivel``.
    swivel : float or array_like, rad
        Swivel angle of the fork about the swivel axis (0: wheel trailing
        straight behind the axis).

    Returns
    -------
    Kinematics
        Named fields; states where the wheel lies flat are NaN and flagged in
        ``undefined`` (kinematics never raises for them; loads do).
    """
    swivel = check_array("swivel", swivel)
    g = geometry(castor, swivel)
    shape = np.broadcast_shapes(castor.shape, np.shape(swivel), np.shape(g.sin_camber))
    height = -np.asarray(g.rC[2], dtype=float)
    zero = np.zeros(shape)
    D = _stack((zero, zero, height), shape)
    A = D + _stack(g.rA, shape)
    C = D + _stack(g.rC, shape)
    heading = np.arctan2(g.l[1], g.l[0])
    flat = np.broadcast_to(g.flat, shape)
    n = np.broadcast_to(np.array([0.0, 0.0, 1.0]), (*shape, 3))
    out = dict(swivel=np.broadcast_to(swivel, shape).astype(float), w=_stack(g.w, shape),
               f1=_stack(g.f1, shape), f2=_stack(g.f2, shape), s=_stack(g.s, shape),
               l=_stack(g.l, shape), t=_stack(g.t, shape), n=n.copy(), D=D, A=A, C=C,
               camber=np.broadcast_to(np.arcsin(np.clip(g.sin_camber, -1, 1)), shape).astype(float),
               heading=np.broadcast_to(heading, shape).astype(float),
               height=np.broadcast_to(height, shape).astype(float))
    if np.any(flat):
        for key in ("l", "t", "D", "A", "C", "heading", "height"):
            value = out[key].copy()
            value[flat] = np.nan
            out[key] = value
    return Kinematics(**out, undefined=flat.copy())


def _height(swivel, castor):
    return -geometry(castor, swivel).rC[2]


@dataclass(frozen=True, repr=False)
class HeightRange(ResultMixin):
    """Extremes of the mount-point height over a full turn of the fork.

    Attributes
    ----------
    neutral_swivel : ndarray, rad
        Swivel angle of lowest D: the castor's preferred orientation at rest.
    min_height : ndarray, m
        Height of D there.
    max_swivel : ndarray, rad
        Swivel angle of highest D.
    max_height : ndarray, m
        Height of D there.
    peak_to_peak : ndarray, m
        ``max_height - min_height``.
    """

    neutral_swivel: np.ndarray
    min_height: np.ndarray
    max_swivel: np.ndarray
    max_height: np.ndarray
    peak_to_peak: np.ndarray


def design_args(castor: Castor, shape) -> tuple[np.ndarray, ...]:
    """The design variables broadcast to ``shape``, in :data:`DESIGN_NAMES` order (for SciPy's
    elementwise solvers, which pass only the still-active elements of their ``args``)."""
    return tuple(np.broadcast_to(np.asarray(getattr(castor, name), dtype=float), shape)
                 for name in DESIGN_NAMES)


def _height_slope(swivel, *design):
    # dh/dswivel = -n.(w x r_C/D) = -(r_C/D x n).w: the contact point moves with
    # the fork (material motion) plus along l on the rim, which has no vertical
    # part. SciPy's elementwise solvers pass only the still-active elements, so
    # the design travels as broadcastable args rather than as the Castor itself.
    g = geometry(SimpleNamespace(**dict(zip(DESIGN_NAMES, design))), swivel)
    return -(g.rC[1] * g.w[0] - g.rC[0] * g.w[1])


def _extreme(castor: Castor, sign: float, samples: int = 72, candidates: int = 3):
    """Global extreme of ``sign * height`` over the circle, per design (vectorised).

    The ``candidates`` lowest grid points are each refined (two basins can be
    nearly level, e.g. with cant and rake together) and the lowest is kept.
    """
    from scipy.optimize import elementwise

    step = 2 * math.pi / samples
    grid = np.linspace(-math.pi, math.pi, samples, endpoint=False)
    shape = castor.shape
    values = sign * _height(grid.reshape(grid.shape + (1,) * len(shape)), castor)
    values = np.broadcast_to(values, (samples, *shape))
    centre = grid[np.argsort(values, axis=0)[:candidates]]          # (candidates, *shape)
    # A vertical axis has constant height: any angle is extreme, report 0.
    flat_profile = np.ptp(values, axis=0) <= 1e-15 * (1 + np.abs(values).max(axis=0))
    design = design_args(castor, (candidates, *shape))
    low, high = centre - step, centre + step
    bracketed = np.sign(_height_slope(low, *design)) != np.sign(_height_slope(high, *design))
    result = elementwise.find_root(_height_slope, (low, high), args=design,
                                   tolerances=dict(xatol=1e-15, xrtol=0.0, fatol=0.0, frtol=0.0))
    refined = np.where(bracketed, result.x, centre)
    best = np.argmin(sign * _height(refined, castor), axis=0)
    swivel = np.take_along_axis(refined, best[None], axis=0)[0]
    swivel = np.angle(np.exp(1j * np.where(flat_profile, 0.0, swivel)))
    return swivel, _height(swivel, castor) * np.ones(shape)


def height_range(castor: Castor) -> HeightRange:
    """Neutral (lowest-D) swivel angle and the height range over a full turn.

    The height of D is smooth and periodic in the swivel angle; a 72-point
    grid brackets the global extreme and SciPy's elementwise root finder
    solves ``dh/dswivel = 0`` (closed form from virtual work) to rounding
    error, for every design at once.
    """
    low_swivel, low = _extreme(castor, 1.0)
    high_swivel, high = _extreme(castor, -1.0)
    return HeightRange(neutral_swivel=low_swivel, min_height=low, max_swivel=high_swivel,
                       max_height=high, peak_to_peak=high - low)
