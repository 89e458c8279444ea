"""How far a towed castor is from shimmy: the largest relaxation length and the least swivel damping.

The verdict for one tire (:func:`castorlab.castor.shimmy.towed_castor_stability`) rests on that
tire's relaxation length, which is rarely measured for small castor tires. The margin answers
for any tire: the largest relaxation length for which the castor is shimmy-free at every speed up
to a top speed, and the least swivel damping that makes it so with the tire it has.

**The linearization's structure.** About steady straight rolling the towed castor's Jacobian
(state ``swivel, swivel_rate, slip``) is, for any cant, rake, bank and castor mass::

    [ 0            1               0          ]
    [ K_d / I      (K_w - c) / I   K_a / I    ]
    [ -V p / s     -q / s          -V a / s   ]

with ``s`` the relaxation length, ``V`` the speed and ``c`` the viscous damping. ``K_d`` (the
moment's stiffness in the swivel at a fixed slip: normal force, camber thrust, weight), ``K_a``
(its stiffness in the slip), ``K_w`` (in the rate; 0 for this model) and the kinematic
coefficients ``p``, ``q``, ``a`` (``a = |l.b1|``, ``q`` the slip's arm, about the ground trail)
depend on the design and the load only, not on ``s``, ``V`` or ``c``. They are read from one
linearization. With ``c' = c - K_w`` the characteristic polynomial is::

    I s x^3 + (c' s + I V a) x^2 + (c' V a + K_a q - K_d s) x + V (K_a p - K_d a)

For a vertical axis (trail e, pneumatic trail t_p) ``a = p = 1``, ``q = e``, ``K_d = 0``,
``K_a = (e + t_p) C_alpha``: the polynomial of :func:`castorlab.castor.shimmy_design.vertical_axis_limits`.
Routh-Hurwitz: the castor is stable exactly when ``K_a p > K_d a`` (else it diverges: no tire
or damping holds it trailing) and::

    H = -c' K_d s^2 + s (c'^2 V a + c' K_a q - I V K_a p) + I V a (c' V a + K_a q) > 0

**Closed forms.** ``H`` is quadratic in each of ``s``, ``V`` and ``c'``, so every margin has one:

- without damping, shimmy-free at every speed exactly while ``s < a q / p`` (for a vertical axis:
  the trail);
- with damping, the largest ``s`` over speeds up to ``V_top`` is the smallest root of ``H(s)`` at
  ``V_top``, at a crawl (``K_a q / K_d`` when ``K_d > 0``), or where the boundary ``H = 0`` is
  tangent to a line of constant ``s`` (``dH/dV = 0`` with ``H = 0``: a quadratic in ``s``);
- the least damping above which it is shimmy-free at every speed up to ``V_top`` is the largest
  root of ``H(c')`` at ``V_top`` or at the tangent point (a quadratic in ``c'^2``); for a vertical
  axis and any speed, ``sqrt(I k) (1 - sqrt(e / s))``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._results import ResultMixin
from ..bounds import check_bounded
from ..constants import MAX_MARGIN_STATES, MAX_SPEED
from ..errors import ParameterError
from ..validation import check_array, check_size
from .design import Castor
from .shimmy import towed_castor_stability
from .tire import Tire

__all__ = [
    "ShimmyCoefficients",
    "shimmy_coefficients",
    "ShimmyMargin",
    "towed_shimmy_margin",
    "margin_sentence",
    "relaxation_length_limit",
    "damping_limit",
]


@dataclass(frozen=True, repr=False)
class ShimmyCoefficients(ResultMixin):
    """The towed castor's linearization, split into what does not depend on speed, tire lag or damping.

    Attributes
    ----------
    inertia : ndarray, kg m^2
        Swivel inertia I.
    swivel_stiffness : ndarray, N m/rad
        ``K_d``: d(moment about w)/d(swivel) at a fixed slip (positive turns the castor away).
    slip_stiffness : ndarray, N m/rad
        ``K_a``: d(moment about w)/d(slip).
    rate_stiffness : ndarray, N m s/rad
        ``K_w``: d(moment about w)/d(swivel rate) without the bearing's damping (0 for this model).
    p, a : ndarray
        Dimensionless kinematic coefficients of the slip equation (``a = |l.b1|``).
    q : ndarray, m
        The slip's arm: d(lateral velocity of the contact point)/d(swivel rate).
    """

    inertia: np.ndarray
    swivel_stiffness: np.ndarray
    slip_stiffness: np.ndarray
    rate_stiffness: np.ndarray
    p: np.ndarray
    q: np.ndarray
    a: np.ndarray


def shimmy_coefficients(
    castor: Castor, *, normal_force, tire: Tire, swivel_inertia, rolling_resistance=0.0
) -> ShimmyCoefficients:
    """Read the coefficients of the towed castor's linearization (one call, at 1 m/s, undamped).

    Parameters
    ----------
    castor : Castor
        The design(s).
    normal_force : float or array_like, N
    tire : Tire
        The tire; its relaxation length only scales the slip row (any value > 0 gives the same
        coefficients).
    swivel_inertia : float or array_like or None, kg m^2
        As for :func:`~castorlab.castor.shimmy.towed_castor_stability`.
    rolling_resistance : float or array_like, optional
        Dimensionless rolling-resistance coefficient (default 0).

    Returns
    -------
    ShimmyCoefficients
    """
    linear = towed_castor_stability(
        castor,
        1.0,
        normal_force=normal_force,
        tire=tire,
        swivel_inertia=swivel_inertia,
        swivel_damping=0.0,
        rolling_resistance=rolling_resistance,
    )
    j = linear.jacobian
    # a coefficient that is zero in exact arithmetic (the rate term of an undamped castor) comes out
    # of the balance as rounding (1e-30); the margin's branches ask "is it zero", so clear it
    scale = np.max(np.abs(j), axis=-1, keepdims=True)
    j = np.where(np.abs(j) <= 1e-12 * scale, 0.0, j)
    sigma = np.asarray(tire.relaxation_length, dtype=float)
    if swivel_inertia is None:
        from .weight import swivel_inertia as from_mass

        swivel_inertia = from_mass(castor)
    inertia = np.asarray(swivel_inertia, dtype=float) * np.ones(j.shape[:-2])
    return ShimmyCoefficients(
        inertia=inertia,
        swivel_stiffness=inertia * j[..., 1, 0],
        slip_stiffness=inertia * j[..., 1, 2],
        rate_stiffness=inertia * j[..., 1, 1],
        p=-j[..., 2, 0] * sigma,
        q=-j[..., 2, 1] * sigma,
        a=-j[..., 2, 2] * sigma,
    )


def _smallest_positive_root(c2, c1, c0):
    """Smallest positive real root of ``c2 x^2 + c1 x + c0`` (inf if none), vectorized."""
    both = _roots(c2, c1, c0)
    return np.min(np.where(both > 0, both, np.inf), axis=0)


def _roots(c2, c1, c0):
    """Both real roots of ``c2 x^2 + c1 x + c0`` (NaN where complex or absent), stacked on axis 0."""
    c2, c1, c0 = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (c2, c1, c0)))
    disc = c1 * c1 - 4 * c2 * c0
    with np.errstate(divide="ignore", invalid="ignore"):
        root = np.sqrt(np.where(disc >= 0, disc, np.nan))
        big = -0.5 * (c1 + np.where(c1 >= 0, root, -root))  # no cancellation
        quadratic = np.stack([big / c2, c0 / big])
        linear = np.stack([-c0 / c1, np.full(c0.shape, np.nan)])
    return np.where(c2 == 0, linear, quadratic)


def relaxation_length_limit(k: ShimmyCoefficients, damping, top_speed) -> tuple:
    """Largest relaxation length with which the castor is shimmy-free at every speed up to ``top_speed``.

    Parameters
    ----------
    k : ShimmyCoefficients
        The linearization's coefficients.
    damping : array_like, N m s/rad
        Viscous swivel damping c (>= 0).
    top_speed : array_like, m/s
        Highest speed (> 0; ``inf``: any speed).

    Returns
    -------
    tuple of ndarray
        ``(relaxation_length, speed)``: the limit (m; ``inf`` where none; 0 where the castor
        diverges) and the speed (m/s) at which a longer relaxation length first shimmies (0: at a
        crawl; NaN where there is no limit).
    """
    I, Kd, Ka, p, q, a = k.inertia, k.swivel_stiffness, k.slip_stiffness, k.p, k.q, k.a
    c = np.asarray(damping, dtype=float) - k.rate_stiffness
    top = np.asarray(top_speed, dtype=float)
    shape = np.broadcast_shapes(np.shape(c), np.shape(top), np.shape(I))
    c, top = np.broadcast_to(c, shape), np.broadcast_to(top, shape)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        finite = np.where(np.isfinite(top), top, 1.0)
        # at the top speed: H(s) = -c Kd s^2 + s (c^2 V a + c Ka q - I V Ka p) + I V a (c V a + Ka q)
        at_top = np.where(
            np.isfinite(top),
            _smallest_positive_root(
                -c * Kd,
                c * c * finite * a + c * Ka * q - I * finite * Ka * p,
                I * finite * a * (c * finite * a + Ka * q),
            ),
            np.inf,
        )
        # at a crawl: H -> c s (Ka q - Kd s)
        crawl = np.where((Kd > 0) & (c > 0), Ka * q / Kd, np.inf)
        # tangent to s = const: H = A V^2 + (beta s + gamma) V + c s (Ka q - Kd s), A = I c a^2
        beta, gamma = c * c * a - I * Ka * p, I * a * Ka * q
        quad = _roots(
            beta * beta + 4 * I * c * c * a * a * Kd, 2 * beta * gamma - 4 * I * c * c * a * a * Ka * q, gamma * gamma
        )
        speed_at = -(beta * quad + gamma) / (2 * I * c * a * a)
        valid = (quad > 0) & (speed_at > 0) & (speed_at <= top) & (c > 0)
        tangent = np.where(valid, quad, np.inf)
        candidates = np.stack([at_top, crawl, tangent[0], tangent[1]])
        speeds = np.stack([top * np.ones(shape), np.zeros(shape), speed_at[0], speed_at[1]])
        pick = np.argmin(candidates, axis=0)
        limit = np.take_along_axis(candidates, pick[None], axis=0)[0]
        speed = np.take_along_axis(speeds, pick[None], axis=0)[0]
        undamped = c == 0
        limit = np.where(undamped, a * q / p, limit)
        # undamped: every speed reaches the boundary at once (the crawl stays marginal)
        speed = np.where(undamped, np.nan, np.where(np.isfinite(limit), speed, np.nan))
        diverges = ~(Ka * p - Kd * a > 0)
    return np.where(diverges, 0.0, limit), np.where(diverges, 0.0, speed)


def damping_limit(k: ShimmyCoefficients, relaxation_length, top_speed) -> tuple:
    """Least swivel damping above which the castor is shimmy-free at every speed up to ``top_speed``.

    Parameters
    ----------
    k : ShimmyCoefficients
        The linearization's coefficients.
    relaxation_length : array_like, m
        The tire's relaxation length s (> 0).
    top_speed : array_like, m/s
        Highest speed (> 0; ``inf``: any speed).

    Returns
    -------
    tuple of ndarray
        ``(damping, speed)``: the damping (N m s/rad; 0 where none is needed; ``inf`` where none
        is enough, e.g. a castor that diverges) and the speed (m/s) at which less damping first
        shimmies (NaN where none is needed).
    """
    I, Kd, Ka, p, q, a = k.inertia, k.swivel_stiffness, k.slip_stiffness, k.p, k.q, k.a
    s = np.asarray(relaxation_length, dtype=float)
    top = np.asarray(top_speed, dtype=float)
    shape = np.broadcast_shapes(np.shape(s), np.shape(top), np.shape(I))
    s, top = np.broadcast_to(s, shape), np.broadcast_to(top, shape)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        # H(c) = c^2 s V a + c (s (Ka q - Kd s) + I V^2 a^2) + I V Ka (a q - s p); its largest root
        def largest(v):
            both = _roots(s * v * a, s * (Ka * q - Kd * s) + I * v * v * a * a, I * v * Ka * (a * q - s * p))
            return np.fmax(np.nanmax(np.where(np.isnan(both), -np.inf, both), axis=0), 0.0)

        finite = np.where(np.isfinite(top), top, 1.0)
        at_top = np.where(np.isfinite(top), largest(finite), 0.0)
        crawl = np.where(Ka * q - Kd * s < 0, np.inf, 0.0)  # at a crawl H -> c s (Ka q - Kd s)
        # tangent to c = const: min over V of H is zero, a quadratic in x = c^2
        u = I * Ka * (a * q - s * p)
        x = _roots(s * s * a * a, 2 * s * a * u - 4 * I * a * a * s * (Ka * q - Kd * s), u * u)
        cx = np.sqrt(np.where(x > 0, x, np.nan))
        speed_at = -(cx * cx * s * a + u) / (2 * I * cx * a * a)
        valid = (x > 0) & (speed_at > 0) & (speed_at <= top)
        tangent = np.where(valid, cx, 0.0)
        candidates = np.stack([at_top, crawl, tangent[0], tangent[1]])
        speeds = np.stack([top * np.ones(shape), np.zeros(shape), speed_at[0], speed_at[1]])
        pick = np.argmax(candidates, axis=0)
        needed = np.take_along_axis(candidates, pick[None], axis=0)[0] + k.rate_stiffness
        speed = np.take_along_axis(speeds, pick[None], axis=0)[0]
        free = s < a * q / p  # stable undamped at every speed
        diverges = ~(Ka * p - Kd * a > 0)
    needed = np.where(free, 0.0, np.maximum(needed, 0.0))
    return np.where(diverges, np.inf, needed), np.where(free | diverges, np.nan, speed)


@dataclass(frozen=True, repr=False)
class ShimmyMargin(ResultMixin):
    """How far a castor (or chair) is from shimmy, whatever its tire's relaxation length.

    Attributes
    ----------
    top_speed : ndarray, m/s
        The margins hold at every speed up to this one (``inf``: any speed).
    relaxation_length : ndarray, m
        The tire's relaxation length (the one the verdict is for).
    swivel_damping : ndarray, N m s/rad
        The swivel damping the castor has.
    max_relaxation_length : ndarray, m
        Largest relaxation length with which it is shimmy-free up to ``top_speed``, with its
        damping (``inf``: any; 0: it diverges, whatever the tire).
    max_relaxation_length_speed : ndarray, m/s
        Where a longer relaxation length first shimmies (NaN: at every speed at once, or never).
    undamped_relaxation_length : ndarray, m
        The same limit without damping.
    required_damping : ndarray, N m s/rad
        Least swivel damping above which it is shimmy-free up to ``top_speed`` with its tire's
        relaxation length (0: none needed; ``inf``: no damping is enough).
    required_damping_speed : ndarray, m/s
        Where less damping first shimmies (NaN where none is needed).
    stable : ndarray of bool
        Its tire and damping are shimmy-free up to ``top_speed``.
    diverges : ndarray of bool
        It cannot hold a trailing orientation at all (a real, growing mode): no tire or damping helps.
    """

    top_speed: np.ndarray
    relaxation_length: np.ndarray
    swivel_damping: np.ndarray
    max_relaxation_length: np.ndarray
    max_relaxation_length_speed: np.ndarray
    undamped_relaxation_length: np.ndarray
    required_damping: np.ndarray
    required_damping_speed: np.ndarray
    stable: np.ndarray
    diverges: np.ndarray

    def sentence(self, index=()) -> str:
        """The margin in words (see :func:`margin_sentence`).

        Parameters
        ----------
        index : tuple, optional
            Which state of an array-valued result.

        Returns
        -------
        str
        """
        return margin_sentence(self, index)


def towed_shimmy_margin(
    castor: Castor,
    *,
    normal_force,
    tire: Tire,
    swivel_inertia,
    swivel_damping=0.0,
    rolling_resistance=0.0,
    top_speed=math.inf,
) -> ShimmyMargin:
    """The towed castor's shimmy margin in closed form (see the module's text).

    Parameters
    ----------
    castor : Castor
        The design(s).
    normal_force : float or array_like, N
    tire : Tire
        The tire (a finite cornering coefficient, a relaxation length > 0).
    swivel_inertia : float or array_like or None, kg m^2
        As for :func:`~castorlab.castor.shimmy.towed_castor_stability`.
    swivel_damping : float or array_like, N m s/rad, optional
        The damping the castor has (default 0).
    rolling_resistance : float or array_like, optional
        Dimensionless rolling-resistance coefficient (default 0).
    top_speed : float or array_like, m/s, optional
        The margins hold at every speed up to this one (default ``inf``: any speed).

    Returns
    -------
    ShimmyMargin
    """
    damping = check_bounded("swivel_damping", swivel_damping, "swivel_damping")
    top = np.asarray(check_array("top_speed", top_speed, "any", kind="speed"), dtype=float)
    if np.any(~(top > 0)):
        raise ParameterError(f"top_speed = {top_speed!r} is not allowed; give a speed > 0 m/s (inf: any speed)")
    if np.any(np.isfinite(top) & (top > MAX_SPEED)):
        raise ParameterError(
            f"top_speed = {top_speed!r} m/s is not allowed; give at most {MAX_SPEED:g} m/s "
            "(MAX_SPEED), or inf for any speed"
        )
    try:
        shape = np.broadcast_shapes(
            castor.shape, *(np.shape(v) for v in (normal_force, swivel_inertia, rolling_resistance, damping, top))
        )
    except (ValueError, TypeError, AttributeError):
        shape = ()  # the checks below say what does not fit
    check_size("towed_shimmy_margin", shape, MAX_MARGIN_STATES)
    k = shimmy_coefficients(
        castor,
        normal_force=normal_force,
        tire=tire,
        swivel_inertia=swivel_inertia,
        rolling_resistance=rolling_resistance,
    )
    sigma = np.asarray(tire.relaxation_length, dtype=float)
    longest, longest_speed = relaxation_length_limit(k, damping, top)
    undamped, _speed = relaxation_length_limit(k, 0.0, top)
    needed, needed_speed = damping_limit(k, sigma, top)
    diverges = ~(k.slip_stiffness * k.p - k.swivel_stiffness * k.a > 0)
    shape = np.broadcast_shapes(np.shape(longest), np.shape(needed))

    def full(x):
        return np.broadcast_to(np.asarray(x, dtype=float), shape).copy()

    return ShimmyMargin(
        top_speed=full(top),
        relaxation_length=full(sigma),
        swivel_damping=full(damping),
        max_relaxation_length=full(longest),
        max_relaxation_length_speed=full(longest_speed),
        undamped_relaxation_length=full(undamped),
        required_damping=full(needed),
        required_damping_speed=full(needed_speed),
        stable=np.broadcast_to((sigma < longest) & ~diverges, shape).copy(),
        diverges=np.broadcast_to(diverges, shape).copy(),
    )


def _length(value: float) -> str:
    return f"{value * 1000:.3g} mm"


def margin_sentence(margin, index=()) -> str:
    """The shimmy margin in the words a designer signs.

    E.g. ``"Shimmy-free at any speed while the tire's relaxation length is under 50 mm; with 80 mm
    it needs 0.0444 N m s/rad of swivel damping."``

    Parameters
    ----------
    margin : ShimmyMargin or castorlab.vehicle.shimmy_margin.ChairShimmyMargin
        Any result with the fields of :class:`ShimmyMargin`.
    index : tuple, optional
        Which state of an array-valued result.

    Returns
    -------
    str
    """

    def value(name):
        return float(np.asarray(getattr(margin, name))[index])

    top, sigma, damping = value("top_speed"), value("relaxation_length"), value("swivel_damping")
    longest, needed = value("max_relaxation_length"), value("required_damping")
    where = "at any speed" if math.isinf(top) else f"at every speed up to {top:.3g} m/s"
    if bool(np.asarray(margin.diverges)[index]):
        return (
            f"No tire or swivel damping makes it shimmy-free {where}: it cannot hold a trailing orientation "
            "(it diverges)."
        )
    lead = f"With {damping:.3g} N m s/rad of swivel damping, shimmy-free" if damping > 0 else "Shimmy-free"
    first = (
        f"{lead} {where} whatever the tire's relaxation length"
        if math.isinf(longest)
        else f"{lead} {where} while the tire's relaxation length is under {_length(longest)}"
    )
    if needed == 0:
        second = f"with {_length(sigma)} it needs no swivel damping"
    elif math.isinf(needed):
        second = f"with {_length(sigma)} no swivel damping is enough"
    else:
        second = f"with {_length(sigma)} it needs {needed:.3g} N m s/rad of swivel damping"
        if damping > 0:
            second += f" (it has {damping:.3g})"
    return f"{first}; {second}."
