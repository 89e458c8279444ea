"""Castor kinematics (spec section 2): unit vectors, points, camber, heading, height.

All vectors are expressed in the vehicle frame B (b1 forward, b2 left, b3 up;
the ground is z = 0 and ``n = b3``). Points are given relative to the ground
point directly below the mount point D, so ``D = (0, 0, height)`` and the
contact point C lies on the ground (z = 0).

The frames themselves are computed once, in :mod:`castorlab.castor.frames`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._results import ResultMixin
from ..errors import ParameterTypeError
from ..numbers import ARRAYS
from ..roots import find_root
from ..validation import broadcast_shapes, check_array, check_size
from .design import Castor
from .frames import castor_frames

__all__ = ["Kinematics", "HeightRange", "kinematics", "height_range"]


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
        Unit vector along the rolling direction (horizontal, l.f1 > 0: the wheel trails).
    t : ndarray (..., 3)
        Unit vector along the lateral direction ``t = l x n`` (horizontal, to the right of l).
    n : ndarray (..., 3)
        Unit ground normal, b3.
    D, A, C : ndarray (..., 3), m
        Mount point, wheel center and contact point.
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
    if not isinstance(castor, Castor):
        raise ParameterTypeError(f"castor: expected a Castor, got {type(castor).__name__}")
    swivel = check_array("swivel", swivel, kind="angle")
    check_size("kinematics", broadcast_shapes("kinematics", castor=castor.shape, swivel=swivel))
    g = castor_frames(ARRAYS, castor, swivel)
    shape = np.broadcast_shapes(castor.shape, np.shape(swivel), np.shape(g.sin_camber))
    height = -np.asarray(g.r_c[2], dtype=float)
    zero = np.zeros(shape)
    D = _stack((zero, zero, height), shape)
    A = D + _stack(g.r_a, shape)
    C = D + _stack(g.r_c, shape)
    heading = np.arctan2(g.l[1], g.l[0])
    flat = np.broadcast_to(g.flat, shape)
    n = np.broadcast_to(np.array([0.0, 0.0, 1.0]), (*shape, 3))
    out = dict(
        swivel=np.broadcast_to(swivel, shape).astype(float),
        w=_stack(g.w, shape),
        f1=_stack(g.f1, shape),
        f2=_stack(g.f2, shape),
        s=_stack(g.s, shape),
        l=_stack(g.l, shape),
        t=_stack(g.t, shape),
        n=n.copy(),
        D=D,
        A=A,
        C=C,
        camber=np.broadcast_to(np.arcsin(np.clip(g.sin_camber, -1, 1)), shape).astype(float),
        heading=np.broadcast_to(heading, shape).astype(float),
        height=np.broadcast_to(height, shape).astype(float),
    )
    if np.any(flat):
        for key in ("l", "t", "D", "A", "C", "heading", "height"):
            value = out[key].copy()
            value[flat] = np.nan
            out[key] = value
    return Kinematics(**out, undefined=flat.copy())


def _height(swivel, castor):
    return -castor_frames(ARRAYS, castor, swivel).r_c[2]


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


def _height_slope(swivel, castor):
    # dh/dswivel = -n.(w x r_C/D) = -(r_C/D x n).w: the contact point moves with
    # the fork (material motion) plus along l on the rim, which has no vertical part
    g = castor_frames(ARRAYS, castor, swivel)
    return -(g.r_c[1] * g.w[0] - g.r_c[0] * g.w[1])


def _extreme(castor: Castor, sign: float, samples: int = 72, candidates: int = 3):
    """Global extreme of ``sign * height`` over the circle, per design (vectorized).

    The ``candidates`` lowest grid points are each refined on either side (two basins can be
    nearly level, e.g. with cant and rake together, or pure rake's two wells beside swivel 0)
    and the lowest of those and the grid points is kept.
    """
    step = 2 * math.pi / samples
    grid = np.linspace(-math.pi, math.pi, samples, endpoint=False)
    shape = castor.shape
    values = sign * _height(grid.reshape(grid.shape + (1,) * len(shape)), castor)
    values = np.broadcast_to(values, (samples, *shape))
    center = grid[np.argsort(values, axis=0)[:candidates]]  # (candidates, *shape)
    # A vertical axis has constant height: any angle is extreme, report 0.
    flat_profile = np.ptp(values, axis=0) <= 1e-15 * (1 + np.abs(values).max(axis=0))
    # each side of a candidate on its own: a grid point between two nearly level wells (pure rake) has
    # a root on one side and a stationary bump on the other, and the whole bracket would find the bump
    low = np.concatenate([center - step, center])
    high = np.concatenate([center, center + step])
    slope_low, slope_high = _height_slope(low, castor), _height_slope(high, castor)
    bracketed = np.sign(slope_low) * np.sign(slope_high) < 0
    # unbracketed sides search a dummy bracket [low, low] (a root at its end) and are not used
    root = find_root(_height_slope, low, np.where(bracketed, high, low), xtol=1e-15, args=(castor,))
    # the grid points themselves stay candidates, so the answer is never worse than the grid's; the
    # refined roots come first, so that where a root and its grid point tie to rounding the root wins
    refined = np.concatenate([np.where(bracketed, root, np.concatenate([center, center])), center])
    best = np.argmin(sign * _height(refined, castor), axis=0)
    swivel = np.take_along_axis(refined, best[None], axis=0)[0]
    swivel = np.angle(np.exp(1j * np.where(flat_profile, 0.0, swivel)))
    return swivel, _height(swivel, castor) * np.ones(shape)


def height_range(castor: Castor) -> HeightRange:
    """Neutral (lowest-D) swivel angle and the height range over a full turn.

    The height of D is smooth and periodic in the swivel angle; a 72-point
    grid brackets the global extreme and a bracketed root finder
    (:func:`castorlab.roots.find_root`) solves ``dh/dswivel = 0`` (closed form from virtual work) to rounding
    error, for every design at once.

    Parameters
    ----------
    castor : Castor
        The design(s); the result has the design's broadcast shape.

    Returns
    -------
    HeightRange
        Neutral and highest swivel angles (rad, in (-pi, pi]) and the heights
        of D there (m). A vertical axis has constant height: both angles are 0.
    """
    low_swivel, low = _extreme(castor, 1.0)
    high_swivel, high = _extreme(castor, -1.0)
    return HeightRange(
        neutral_swivel=low_swivel, min_height=low, max_swivel=high_swivel, max_height=high, peak_to_peak=high - low
    )
