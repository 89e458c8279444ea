"""Designing a castor against shimmy: closed forms, charts and the damping it needs (spec section 8).

For a vertical axis (trail e, pneumatic trail t_p, k = (e + t_p) C_alpha) the characteristic
polynomial of the towed castor (:mod:`castorlab.castor.shimmy`) is ``I sigma s^3 + (c sigma + I V)
s^2 + (c V + k e) s + k V``; Routh-Hurwitz gives the closed forms of :func:`vertical_axis_limits`,
which the tests reproduce from the eigenvalues. Without damping the castor is stable at every
speed exactly when the trail exceeds the relaxation length. Any axis: :func:`shimmy_chart` maps
the stability over trail and speed, :func:`required_damping` finds the smallest swivel damping that
keeps the castor stable at every speed, both from batched linearizations
(:func:`~castorlab.castor.shimmy.towed_castor_stability`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._results import ResultMixin
from ..bounds import check_bounded
from ..constants import MAX_STABILITY_STATES
from ..errors import ParameterError, ParameterTypeError
from ..validation import broadcast_shapes, check_array, check_scalar, check_size
from .design import Castor
from .shimmy import towed_castor_stability
from .tire import Tire

__all__ = ["VerticalAxisLimits", "vertical_axis_limits", "ShimmyChart", "shimmy_chart", "required_damping"]


def _hurwitz(jacobian) -> np.ndarray:
    """Routh-Hurwitz test of 3 x 3 linearizations, without their eigenvalues.

    With ``s^3 + a2 s^2 + a1 s + a0`` the characteristic polynomial of each matrix (``a2 =
    -trace``, ``a1`` the sum of the principal 2 x 2 minors, ``a0 = -det``), every eigenvalue has
    a negative real part exactly when ``a2 > 0``, ``a0 > 0`` and ``a2 a1 - a0 > 0``. Returns the
    smallest of the three (mixed units: only its sign means anything): positive where stable.
    """
    m = np.asarray(jacobian, dtype=float)
    a2 = -(m[..., 0, 0] + m[..., 1, 1] + m[..., 2, 2])
    a1 = (
        m[..., 0, 0] * m[..., 1, 1]
        - m[..., 0, 1] * m[..., 1, 0]
        + m[..., 0, 0] * m[..., 2, 2]
        - m[..., 0, 2] * m[..., 2, 0]
        + m[..., 1, 1] * m[..., 2, 2]
        - m[..., 1, 2] * m[..., 2, 1]
    )
    a0 = -(
        m[..., 0, 0] * (m[..., 1, 1] * m[..., 2, 2] - m[..., 1, 2] * m[..., 2, 1])
        - m[..., 0, 1] * (m[..., 1, 0] * m[..., 2, 2] - m[..., 1, 2] * m[..., 2, 0])
        + m[..., 0, 2] * (m[..., 1, 0] * m[..., 2, 1] - m[..., 1, 1] * m[..., 2, 0])
    )
    return np.minimum(np.minimum(a2 * a1 - a0, a0), a2)


@dataclass(frozen=True, repr=False)
class VerticalAxisLimits(ResultMixin):
    """Closed-form stability limits of a towed castor with a vertical swivel axis.

    Attributes
    ----------
    required_damping : ndarray, N m s/rad
        Smallest swivel damping that keeps the castor stable at every speed:
        ``sqrt(I k) (1 - sqrt(e / sigma))`` when the trail e is shorter than
        the relaxation length sigma, else 0 (k = (e + t_p) C_alpha).
    lower_critical_speed, upper_critical_speed : ndarray, m/s
        The band of speeds in which the castor shimmies with the given damping
        (NaN where it is stable at every speed; 0 and inf without damping).
    """

    required_damping: np.ndarray
    lower_critical_speed: np.ndarray
    upper_critical_speed: np.ndarray


def vertical_axis_limits(trail, *, normal_force, tire: Tire, swivel_inertia, swivel_damping=0.0) -> VerticalAxisLimits:
    """Routh-Hurwitz limits of the towed castor with a vertical axis (no cant, rake or bank).

    With ``a3 = I sigma, a2 = c sigma + I V, a1 = c V + k e, a0 = k V`` the
    castor is stable when ``a2 a1 > a3 a0``, i.e. when
    ``I c V^2 + (c^2 sigma - I k (sigma - e)) V + c sigma k e > 0``.

    Parameters
    ----------
    trail : float or array_like, m
        Trail e > 0.
    normal_force : float or array_like, N
        Normal force.
    tire : Tire
        The tire (cornering stiffness, relaxation length, pneumatic trail).
    swivel_inertia : float or array_like, kg m^2
        Inertia about the swivel axis.
    swivel_damping : float or array_like, N m s/rad, optional
        Viscous swivel damping c.

    Returns
    -------
    VerticalAxisLimits
    """
    if not isinstance(tire, Tire):
        raise ParameterTypeError(f"tire: expected a castorlab Tire, got {type(tire).__name__}")
    if np.any(tire.rigid) or np.any(np.asarray(tire.relaxation_length) <= 0):
        raise ParameterError(
            "vertical_axis_limits: the tire needs a finite cornering_coefficient and a "
            "relaxation_length > 0 m (a tire without slip lag cannot shimmy)"
        )
    e = check_array("trail", trail, "positive", kind="length")
    if np.any(e + np.asarray(tire.pneumatic_trail) <= 0):
        raise ParameterError(
            f"trail + pneumatic_trail must be > 0 m, got trail = {trail!r} and pneumatic_trail = "
            f"{tire.pneumatic_trail!r}: the tire force would push the castor round"
        )
    fn = check_array("normal_force", normal_force, "positive")
    inertia = check_bounded("swivel_inertia", swivel_inertia, "swivel_inertia")
    c = check_bounded("swivel_damping", swivel_damping, "swivel_damping")
    sigma = tire.relaxation_length
    k = (e + tire.pneumatic_trail) * tire.cornering_coefficient * fn
    required = np.where(e < sigma, np.sqrt(inertia * k) * (1.0 - np.sqrt(e / sigma)), 0.0)
    b = c * c * sigma - inertia * k * (sigma - e)
    disc = b * b - 4.0 * inertia * c * c * sigma * k * e
    band = (c < required) & (e < sigma)
    with np.errstate(invalid="ignore", divide="ignore"):
        root = np.sqrt(np.where(band, disc, 0.0))
        # the smaller root written without cancellation (V1 V2 = sigma k e / I)
        low = np.where(c > 0, 2 * c * sigma * k * e / np.where(band, -b + root, 1.0), 0.0)
        high = np.where(c > 0, (-b + root) / (2 * inertia * np.where(c > 0, c, 1.0)), np.inf)
    return VerticalAxisLimits(
        required_damping=required * np.ones(np.shape(b)),
        lower_critical_speed=np.where(band, low, np.nan),
        upper_critical_speed=np.where(band, high, np.nan),
    )


# ---------------------------------------------------------------------------- charts and design
@dataclass(frozen=True, repr=False)
class ShimmyChart(ResultMixin):
    """Largest real part of the towed castor's eigenvalues over trail and speed.

    Attributes
    ----------
    trail : ndarray (n_trails,), m
    speed : ndarray (n_speeds,), m/s
    max_real : ndarray (n_trails, n_speeds), 1/s
        Negative: stable; NaN where the tire cannot hold the castor trailing
        at all (no steady straight rolling).
    frequency : ndarray (n_trails, n_speeds), Hz
        Frequency of the least stable oscillatory mode.
    """

    trail: np.ndarray
    speed: np.ndarray
    max_real: np.ndarray
    frequency: np.ndarray


def shimmy_chart(
    castor: Castor,
    trails,
    speeds,
    *,
    normal_force,
    tire: Tire,
    swivel_inertia,
    swivel_damping=0.0,
    rolling_resistance=0.0,
) -> ShimmyChart:
    """Stability of the towed castor over a grid of trails and speeds (one batched call).

    Parameters
    ----------
    castor : Castor
        A single design; its trail is replaced by ``trails``.
    trails : array_like, m
        Trails (> 0).
    speeds : array_like, m/s
        Speeds (> 0).
    normal_force, tire, swivel_inertia, swivel_damping, rolling_resistance
        As for :func:`towed_castor_stability` (scalars).

    Returns
    -------
    ShimmyChart
    """
    if castor.shape != ():
        raise ParameterError(f"shimmy_chart: castor must be a single design, got shape {castor.shape}")
    trails = np.atleast_1d(check_array("trails", trails, "positive"))
    speeds = np.atleast_1d(check_array("speeds", speeds, "positive"))
    if trails.ndim != 1 or speeds.ndim != 1 or not trails.size or not speeds.size:
        raise ParameterError("trails and speeds must be non-empty 1-D lists")
    check_size("shimmy_chart (trails x speeds)", (trails.size, speeds.size), MAX_STABILITY_STATES)
    result = towed_castor_stability(
        castor.replace(trail=trails[:, None]),
        speeds[None, :],
        normal_force=normal_force,
        tire=tire,
        swivel_inertia=swivel_inertia,
        swivel_damping=swivel_damping,
        rolling_resistance=rolling_resistance,
        on_undefined="nan",
    )
    return ShimmyChart(trail=trails, speed=speeds, max_real=result.max_real, frequency=result.frequency)


def required_damping(
    castor: Castor, *, normal_force, tire: Tire, swivel_inertia, speeds=None, rolling_resistance=0.0, tolerance=1e-6
) -> np.ndarray:
    """Smallest swivel damping that keeps the towed castor stable at every speed of ``speeds``.

    One batched linearization over the speeds: viscous damping enters the Jacobian linearly
    (``J(c) = J(0) + c dJ``, both from one :func:`towed_castor_stability` call), so the
    bisection on the damping, vectorized over the design and the speeds, needs only the
    eigenvalues of the 3 x 3 matrices ``J(c)`` at each step, not new steady states or
    finite differences.

    Parameters
    ----------
    castor : Castor
        The design(s).
    normal_force : float or array_like, N
    tire : Tire
    swivel_inertia : float or array_like, kg m^2
    speeds : array_like, m/s, optional
        Speeds to hold stability at (default 0.05 to 10 m/s, 200 points,
        geometrically spaced).
    rolling_resistance : float, optional
        Rolling-resistance coefficient (default 0).
    tolerance : float, optional
        Relative (dimensionless) bisection tolerance on the damping (default 1e-6, at least 1e-12).

    Returns
    -------
    ndarray, N m s/rad
        0 where the castor is stable without damping.
    """
    speeds = (
        np.geomspace(0.05, 10.0, 200)
        if speeds is None
        else np.atleast_1d(check_array("speeds", speeds, "positive", kind="speed"))
    )
    if speeds.ndim != 1 or speeds.size == 0:
        raise ParameterError(f"speeds: give a 1-D list of one or more speeds, got shape {speeds.shape}")
    tolerance = check_scalar("tolerance", tolerance, "positive")
    if tolerance < 1e-12:
        raise ParameterError(
            f"tolerance = {tolerance!r} is not allowed; the bisection is relative and floats resolve it to about 1e-12"
        )
    shape = broadcast_shapes(
        "required_damping",
        castor=castor.shape,
        normal_force=normal_force,
        swivel_inertia=swivel_inertia,
        rolling_resistance=rolling_resistance,
        **tire.as_dict(),
    )

    def axis(value, extra=2):  # a damping axis (0 and 1 N m s/rad), then the speeds, trail the design's axes
        return np.asarray(value, dtype=float).reshape(np.shape(value) + (1,) * extra)

    castor = castor.replace(**{k: axis(v) for k, v in castor.as_dict().items()})
    tire = tire.replace(**{k: axis(v) for k, v in tire.as_dict().items()})
    inertia = None if swivel_inertia is None else axis(swivel_inertia)
    both = towed_castor_stability(
        castor,
        speeds,
        normal_force=axis(normal_force),
        tire=tire,
        swivel_inertia=inertia,
        swivel_damping=np.array([0.0, 1.0])[:, None],
        rolling_resistance=axis(rolling_resistance),
        on_undefined="nan",
    )
    jacobian = np.broadcast_to(both.jacobian, (*shape, 2, speeds.size, 3, 3))
    base, slope = jacobian[..., 0, :, :, :], jacobian[..., 1, :, :, :] - jacobian[..., 0, :, :, :]
    undefined = ~np.all(np.isfinite(base), axis=(-3, -2, -1))

    def worst(damping):  # > 0 where some speed is unstable (the Routh-Hurwitz test of a cubic)
        matrices = base + np.asarray(damping)[..., None, None, None] * slope
        return np.where(undefined, np.nan, -_hurwitz(matrices).min(axis=-1))

    low = np.zeros(shape)
    high = np.ones(shape) * 1e-3
    for _ in range(60):  # grow the bracket until stable
        unstable = ~(worst(high) < 0)
        if not np.any(unstable):
            break
        high = np.where(unstable, high * 4, high)
    else:
        raise ParameterError(
            "required_damping: no damping up to 1e33 N m s/rad stabilizes this castor (or it has "
            "no steady straight rolling at all)"
        )
    stable_undamped = worst(low) < 0
    for _ in range(200):  # relative bisection: at most about 40 halvings are ever needed
        if np.all(high - low <= tolerance * high):
            break
        mid = 0.5 * (low + high)
        ok = worst(mid) < 0
        high, low = np.where(ok, mid, high), np.where(ok, low, mid)
    return np.where(stable_undamped, 0.0, high)
