"""Swivel dynamics of a towed castor on a compliant tire: shimmy (spec section 8).

The classical towed-castor problem: the mount point D moves straight along b1
at constant ``speed``; the fork turns about the swivel axis w with inertia
``swivel_inertia`` (kg m^2, fork and wheel about w), viscous ``swivel_damping``
and optional Coulomb ``swivel_friction``; the tire makes its lateral force from
its slip (:mod:`castorlab.castor.tire`). The state is ``(swivel, swivel_rate,
alpha_eff)``::

    d(swivel)/dt      = swivel_rate
    I d(rate)/dt      = M_w(swivel, F_t) - c rate - friction
    sigma d(alpha)/dt = -(v.t) - |v.l| alpha
    F_t               = L tanh((C_alpha alpha + C_gamma camber) / L)   (L: friction limit)

``M_w`` is the moment of the ground's wrench about w (lateral force, normal
force, rolling resistance: :func:`castorlab.castor.tire.swivel_moment`), and
``v = speed b1 + rate (w x r_C/D)`` the velocity of the wheel's material point
at C. With a tilted axis, ``M_w`` holds the normal force's centering moment
``-F_n dh/d(swivel)`` (the castor seeks its lowest mount point) and the
camber thrust, so cant and rake move the stability boundary.

For a vertical axis (trail e, pneumatic trail t_p, k = (e + t_p) C_alpha) the
characteristic polynomial is ``I sigma s^3 + (c sigma + I V) s^2 + (c V + k e) s
+ k V``; Routh-Hurwitz gives the closed forms of :func:`vertical_axis_limits`,
which the tests reproduce from the eigenvalues. Without damping the castor is
stable at every speed exactly when the trail exceeds the relaxation length.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np

from .._results import ResultMixin
from ..constants import GRAVITY, MAX_SPEED, MAX_STABILITY_STATES, MEASURED_LIMITS
from ..errors import ParameterError, ParameterTypeError, UndefinedStateError
from ..bounds import check_bounded
from ..solver_guard import solve_ivp_guarded
from ..validation import broadcast_shapes, check_array, check_at_most, check_size
from .design import Castor
from ..numbers import ARRAYS
from .balance import FRICTION_SMOOTHING, castor_balance
from .body import rotor_of
from .frames import castor_frames
from .mass import swivel_inertia as _mass_swivel_inertia
from .mass import weight_swivel_moment
from .tire import Tire, camber_of, slip_terms, swivel_moment, tire_steady_state

__all__ = ["TowedCastorStability", "towed_castor_stability", "VerticalAxisLimits", "vertical_axis_limits",
           "ShimmyChart", "shimmy_chart", "required_damping", "TowedCastorRun", "simulate_towed_castor",
           "steady_swivel_with_weight"]

#: relative step of the finite-difference Jacobian (a 5-point stencil: error ~ step^4)
_STEP = 1e-3
#: m/s: slowest towing speed of the stability analysis (below it the margin is rounding noise)
MIN_TOWING_SPEED = 1e-3
#: largest product of the fastest eigenvalue (1/s) and the duration (s) of a run: about the number of
#: integration steps; a stiffer run (a tiny swivel inertia) would take minutes and is refused
MAX_RUN_STIFFNESS = 1e4


class _Towed:
    """The towed castor's right-hand side, vectorized over any broadcast shape.

    The castor's balance about its swivel axis (:func:`castorlab.castor.balance.castor_balance`) on a
    mount that moves straight at ``speed``: the whole chair's equations with the chair held on its
    line (no yaw, no acceleration).
    """

    def __init__(self, castor, tire, speed, normal_force, rolling_resistance, inertia, damping, friction=0.0):
        self.castor, self.tire = castor, tire
        self.speed, self.fn, self.fr = speed, normal_force, rolling_resistance
        self.inertia, self.damping, self.friction = inertia, damping, friction
        self.body = rotor_of(ARRAYS, castor.mass, castor, inertia)

    def force(self, g, alpha):
        return self.tire.lateral_force(alpha, camber_of(g), self.fn, self.fr)

    def rates(self, swivel, rate, alpha):
        b = castor_balance(ARRAYS, self.castor, self.body, (0.0, 0.0, 0.0), self.fr, self.damping, self.friction,
                           self.tire, self.speed, 0.0, (0.0, 0.0, -GRAVITY), swivel, rate, alpha, np.sign)
        return rate, b.accel[0] * self.fn + b.accel[1], b.slip_rate


@dataclass(frozen=True, repr=False)
class TowedCastorStability(ResultMixin):
    """Linearized swivel dynamics of a towed castor about steady straight rolling.

    Attributes
    ----------
    eigenvalues : ndarray (..., 3), complex, 1/s
        Of the state (swivel, swivel_rate, alpha_eff), sorted by real part, largest first.
    max_real : ndarray, 1/s
        Largest real part: negative means the castor runs without shimmy.
    stable : ndarray of bool
        ``max_real < 0`` (False where undefined).
    frequency : ndarray, Hz
        Frequency of the least stable oscillatory mode (0 where it does not oscillate).
    swivel : ndarray, rad
        The steady swivel angle linearized about.
    jacobian : ndarray (..., 3, 3), 1/s
        d(state rate)/d(state).
    undefined : ndarray of bool
        True where no steady straight rolling exists (only with
        ``on_undefined='nan'``; NaN there).
    """

    eigenvalues: np.ndarray
    max_real: np.ndarray
    stable: np.ndarray
    frequency: np.ndarray
    swivel: np.ndarray
    jacobian: np.ndarray
    undefined: np.ndarray


def steady_swivel_with_weight(castor: Castor, tire: Tire, normal_force, rolling_resistance=0.0, *,
                              on_undefined: str = "raise"):
    """Steady straight-rolling swivel on a compliant tire, with the castor's weight (rad).

    :func:`~castorlab.castor.tire.tire_steady_state` balances the ground's moment about the
    swivel axis; a castor with mass (``castor.mass``) adds its weight's moment about a tilted
    axis, which moves the steady swivel a little. Newton steps from the massless root
    (vectorized; the weight's moment is small against the tire's restoring stiffness).

    Parameters
    ----------
    castor : Castor
        The design(s), with mass properties.
    tire : Tire
        The tire.
    normal_force : float or array_like, N
        The ground's normal force.
    rolling_resistance : float or array_like, optional
        Rolling-resistance coefficient.
    on_undefined : {'raise', 'nan'}, optional
        As for :func:`~castorlab.castor.tire.tire_steady_state`.

    Returns
    -------
    tuple of ndarray
        ``(swivel, undefined)``: the steady swivel (rad, NaN where undefined) and the mask.
    """
    steady = tire_steady_state(castor, tire, normal_force, rolling_resistance, on_undefined=on_undefined)
    if castor.mass.massless:
        return steady.swivel, steady.undefined
    fn, fr = np.asarray(normal_force, dtype=float), np.asarray(rolling_resistance, dtype=float)

    def residual(swivel):
        g = castor_frames(ARRAYS, castor, swivel)
        v_t, v_l = slip_terms(g, 1.0, 0.0)
        force = tire.lateral_force(-v_t / np.abs(v_l), camber_of(g), fn, fr)
        return swivel_moment(castor, g, force, fn, fr, tire.pneumatic_trail) + weight_swivel_moment(castor, g)

    swivel = np.where(steady.undefined, 0.0, steady.swivel)
    h = 1e-7
    for _ in range(30):
        value = residual(swivel)
        slope = (residual(swivel + h) - residual(swivel - h)) / (2 * h)
        step = np.where(slope < 0, value / np.where(slope < 0, slope, -1.0), 0.0)
        swivel = swivel - np.clip(step, -0.05, 0.05)
        if np.all(np.abs(step) < 1e-13):
            break
    bad = np.broadcast_to(steady.undefined, np.shape(swivel)) | ~(np.abs(residual(swivel)) <= 1e-9 * (1 + fn))
    if np.any(bad) and on_undefined == "raise":
        raise UndefinedStateError("no steady straight rolling with the castor's weight: its moment about the "
                                  "swivel axis exceeds what the tire can balance", mask=bad)
    return np.where(bad, np.nan, swivel), bad


def _check_inputs(castor, tire, speed, normal_force, rolling_resistance, swivel_inertia, swivel_damping):
    if not isinstance(castor, Castor):
        raise ParameterTypeError(f"castor: expected a castorlab Castor, got {type(castor).__name__}")
    if swivel_inertia is None:
        if castor.mass.massless:
            raise ParameterError("swivel_inertia: give it in kg m^2, or give the castor mass properties "
                                 "(castor.mass) to compute it from")
        swivel_inertia = _mass_swivel_inertia(castor)
    if not isinstance(tire, Tire):
        raise ParameterTypeError(f"tire: expected a castorlab Tire, got {type(tire).__name__}")
    if np.any(tire.rigid):
        raise ParameterError("tire: the shimmy model needs a finite cornering_coefficient (a rigid tire "
                             "gives the first-order no-slip swivel of castorlab.castor.swivel)")
    if np.any(np.asarray(tire.relaxation_length) <= 0):
        raise ParameterError("tire.relaxation_length must be > 0 m for the shimmy model (the slip lag is "
                             "what makes a castor shimmy)")
    speed = check_at_most("speed", speed, MAX_SPEED, "speed", "positive")
    if np.any(np.asarray(speed) < MIN_TOWING_SPEED):
        raise ParameterError(f"speed = {speed!r} is not allowed; the towed castor's eigenvalues are resolved from "
                             f"{MIN_TOWING_SPEED} m/s up (at a crawl the slip lag vanishes and the stability margin "
                             "falls below the linearization's accuracy)")
    values = (speed, check_at_most("normal_force", normal_force, MEASURED_LIMITS["force"], "force", "positive"),
              check_array("rolling_resistance", rolling_resistance, "fraction"),
              check_bounded("swivel_inertia", swivel_inertia, "swivel_inertia"),
              check_bounded("swivel_damping", swivel_damping, "swivel_damping"))
    shape = broadcast_shapes("towed castor", castor=castor.shape, speed=values[0], normal_force=values[1],
                             rolling_resistance=values[2], swivel_inertia=values[3], swivel_damping=values[4],
                             **tire.as_dict())
    check_size("towed castor stability", shape, MAX_STABILITY_STATES)
    return values


def towed_castor_stability(castor: Castor, speed, *, normal_force, tire: Tire, swivel_inertia,
                           swivel_damping=0.0, rolling_resistance=0.0,
                           on_undefined: str = "raise") -> TowedCastorStability:
    """Eigenvalues of the towed castor's swivel motion about steady straight rolling.

    Every argument broadcasts like NumPy, so a whole stability chart is one call
    (the eigenvalues of the 3 x 3 Jacobians are computed in one batch).

    Parameters
    ----------
    castor : Castor
        The design(s).
    speed : float or array_like, m/s
        Speed of the mount point along b1, > 0.
    normal_force : float or array_like, N
        Normal force on the wheel, > 0.
    tire : Tire
        The tire; needs a finite cornering coefficient and a relaxation length > 0.
    swivel_inertia : float or array_like or None, kg m^2
        Moment of inertia of fork and wheel about the swivel axis, > 0; None: from the castor's
        mass properties (:func:`castorlab.castor.mass.swivel_inertia`). A castor with mass
        also feels its weight's moment about a tilted axis.
    swivel_damping : float or array_like, N m s/rad, optional
        Viscous damping of the swivel bearing (default 0).
    rolling_resistance : float or array_like, optional
        Rolling-resistance coefficient (default 0).
    on_undefined : {'raise', 'nan'}, optional
        Where no steady straight rolling exists (see
        :func:`~castorlab.castor.tire.tire_steady_state`): raise (default) or
        give NaN with ``undefined`` set.

    Returns
    -------
    TowedCastorStability
        Eigenvalues, largest real part, stability, frequency of the shimmy mode.
    """
    speed, fn, fr, inertia, damping = _check_inputs(castor, tire, speed, normal_force, rolling_resistance,
                                                    swivel_inertia, swivel_damping)
    steady_value, steady_undefined = steady_swivel_with_weight(castor, tire, fn, fr, on_undefined=on_undefined)
    steady = SimpleNamespace(swivel=steady_value, undefined=steady_undefined)
    model = _Towed(castor, tire, speed, fn, fr, inertia, damping)
    swivel = np.where(steady.undefined, 0.0, steady.swivel)  # NaN-free; masked below
    g = castor_frames(ARRAYS, castor, swivel)
    v_t, v_l = slip_terms(g, speed, 0.0)
    alpha = -v_t / np.abs(v_l)
    state = np.broadcast_arrays(swivel, 0.0 * swivel, alpha, speed, fn, fr, inertia, damping,
                                tire.cornering_coefficient, tire.relaxation_length)[:3]
    with np.errstate(over="ignore", invalid="ignore"):   # overflow is caught just below as undefined
        jacobian = _jacobian(model, state)
    # a Jacobian that overflowed (absurd loads, stiffnesses or inertias) is undefined, not a verdict
    undefined = np.broadcast_to(steady.undefined, jacobian.shape[:-2]) | ~np.all(np.isfinite(jacobian), axis=(-2, -1))
    if np.any(undefined & ~np.broadcast_to(steady.undefined, undefined.shape)) and on_undefined == "raise":
        raise UndefinedStateError("the towed castor's linearization overflows for these values (a force, "
                                  "stiffness or inertia far outside any castor); pass on_undefined='nan'",
                                  mask=undefined)
    jacobian = np.where(undefined[..., None, None], np.nan, jacobian)
    values = np.linalg.eigvals(np.where(undefined[..., None, None], 0.0, jacobian))
    values = np.where(undefined[..., None], np.nan, values)
    values = np.take_along_axis(values, np.argsort(-values.real, axis=-1), axis=-1)
    oscillating = np.where(np.abs(values.imag) > 0, values.real, -np.inf)
    least = np.take_along_axis(values, np.argmax(oscillating, axis=-1)[..., None], axis=-1)[..., 0]
    frequency = np.where(np.isfinite(oscillating.max(axis=-1)), np.abs(least.imag) / (2 * math.pi), 0.0)
    max_real = values.real[..., 0]
    return TowedCastorStability(eigenvalues=values, max_real=max_real, stable=max_real < 0, frequency=frequency,
                                swivel=np.where(undefined, np.nan, swivel * np.ones(max_real.shape)),
                                jacobian=jacobian, undefined=undefined.copy())


def _jacobian(model: _Towed, state) -> np.ndarray:
    """d(rates)/d(state) by a 5-point central stencil on the vectorized right-hand side."""
    base = [np.asarray(x, dtype=float) for x in state]
    shape = np.broadcast_shapes(*(np.shape(x) for x in base))
    base = [np.broadcast_to(x, shape) for x in base]
    # the tire law bends on the scale limit / C_alpha of the slip state: step well inside it
    knee = model.tire.friction_limit(model.fn, model.fr) / (model.tire.cornering_coefficient * model.fn)
    steps = (_STEP, _STEP, _STEP * np.minimum(1.0, 0.1 * knee))
    columns = []
    for j in range(3):
        h = steps[j]
        rows = []
        for offset, weight in ((-2, 1.0), (-1, -8.0), (1, 8.0), (2, -1.0)):
            point = [x + offset * h if i == j else x for i, x in enumerate(base)]
            rows.append([weight * r for r in model.rates(*point)])
        columns.append([sum(r[i] for r in rows) / (12 * h) for i in range(3)])
    # columns[j][i] = d rate_i / d state_j
    return np.stack([np.stack([np.broadcast_to(columns[j][i], shape) for j in range(3)], axis=-1)
                     for i in range(3)], axis=-2)


def _hurwitz(jacobian) -> np.ndarray:
    """Routh-Hurwitz test of 3 x 3 linearizations, without their eigenvalues.

    With ``s^3 + a2 s^2 + a1 s + a0`` the characteristic polynomial of each matrix (``a2 =
    -trace``, ``a1`` the sum of the principal 2 x 2 minors, ``a0 = -det``), every eigenvalue has
    a negative real part exactly when ``a2 > 0``, ``a0 > 0`` and ``a2 a1 - a0 > 0``. Returns the
    smallest of the three (mixed units: only its sign means anything): positive where stable.
    """
    m = np.asarray(jacobian, dtype=float)
    a2 = -(m[..., 0, 0] + m[..., 1, 1] + m[..., 2, 2])
    a1 = (m[..., 0, 0] * m[..., 1, 1] - m[..., 0, 1] * m[..., 1, 0] + m[..., 0, 0] * m[..., 2, 2]
          - m[..., 0, 2] * m[..., 2, 0] + m[..., 1, 1] * m[..., 2, 2] - m[..., 1, 2] * m[..., 2, 1])
    a0 = -(m[..., 0, 0] * (m[..., 1, 1] * m[..., 2, 2] - m[..., 1, 2] * m[..., 2, 1])
           - m[..., 0, 1] * (m[..., 1, 0] * m[..., 2, 2] - m[..., 1, 2] * m[..., 2, 0])
           + m[..., 0, 2] * (m[..., 1, 0] * m[..., 2, 1] - m[..., 1, 1] * m[..., 2, 0]))
    return np.minimum(np.minimum(a2 * a1 - a0, a0), a2)


# ---------------------------------------------------------------------------- closed forms (vertical axis)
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
        raise ParameterError("vertical_axis_limits: the tire needs a finite cornering_coefficient and a "
                             "relaxation_length > 0 m (a tire without slip lag cannot shimmy)")
    e = check_array("trail", trail, "positive", kind="length")
    if np.any(e + np.asarray(tire.pneumatic_trail) <= 0):
        raise ParameterError(f"trail + pneumatic_trail must be > 0 m, got trail = {trail!r} and pneumatic_trail = "
                             f"{tire.pneumatic_trail!r}: the tire force would push the castor round")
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
    return VerticalAxisLimits(required_damping=required * np.ones(np.shape(b)),
                              lower_critical_speed=np.where(band, low, np.nan),
                              upper_critical_speed=np.where(band, high, np.nan))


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


def shimmy_chart(castor: Castor, trails, speeds, *, normal_force, tire: Tire, swivel_inertia,
                 swivel_damping=0.0, rolling_resistance=0.0) -> ShimmyChart:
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
    result = towed_castor_stability(castor.replace(trail=trails[:, None]), speeds[None, :], normal_force=normal_force,
                                    tire=tire, swivel_inertia=swivel_inertia, swivel_damping=swivel_damping,
                                    rolling_resistance=rolling_resistance, on_undefined="nan")
    return ShimmyChart(trail=trails, speed=speeds, max_real=result.max_real, frequency=result.frequency)


def required_damping(castor: Castor, *, normal_force, tire: Tire, swivel_inertia, speeds=None,
                     rolling_resistance=0.0, tolerance=1e-6) -> np.ndarray:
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
    speeds = np.geomspace(0.05, 10.0, 200) if speeds is None else np.atleast_1d(
        check_array("speeds", speeds, "positive", kind="speed"))
    if speeds.ndim != 1 or speeds.size == 0:
        raise ParameterError(f"speeds: give a 1-D list of one or more speeds, got shape {speeds.shape}")
    tolerance = float(check_array("tolerance", tolerance, "positive"))
    if tolerance < 1e-12:
        raise ParameterError(f"tolerance = {tolerance!r} is not allowed; the bisection is relative and floats "
                             "resolve it to about 1e-12")
    shape = broadcast_shapes("required_damping", castor=castor.shape, normal_force=normal_force,
                             swivel_inertia=swivel_inertia, rolling_resistance=rolling_resistance, **tire.as_dict())

    def axis(value, extra=2):   # a damping axis (0 and 1 N m s/rad), then the speeds, trail the design's axes
        return np.asarray(value, dtype=float).reshape(np.shape(value) + (1,) * extra)

    castor = castor.replace(**{k: axis(v) for k, v in castor.as_dict().items()})
    tire = tire.replace(**{k: axis(v) for k, v in tire.as_dict().items()})
    inertia = None if swivel_inertia is None else axis(swivel_inertia)
    both = towed_castor_stability(castor, speeds, normal_force=axis(normal_force), tire=tire, swivel_inertia=inertia,
                                  swivel_damping=np.array([0.0, 1.0])[:, None], rolling_resistance=axis(rolling_resistance),
                                  on_undefined="nan")
    jacobian = np.broadcast_to(both.jacobian, (*shape, 2, speeds.size, 3, 3))
    base, slope = jacobian[..., 0, :, :, :], jacobian[..., 1, :, :, :] - jacobian[..., 0, :, :, :]
    undefined = ~np.all(np.isfinite(base), axis=(-3, -2, -1))

    def worst(damping):   # > 0 where some speed is unstable (the Routh-Hurwitz test of a cubic)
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
        raise ParameterError("required_damping: no damping up to 1e33 N m s/rad stabilizes this castor (or it has "
                             "no steady straight rolling at all)")
    stable_undamped = worst(low) < 0
    for _ in range(200):   # relative bisection: at most about 40 halvings are ever needed
        if np.all(high - low <= tolerance * high):
            break
        mid = 0.5 * (low + high)
        ok = worst(mid) < 0
        high, low = np.where(ok, mid, high), np.where(ok, low, mid)
    return np.where(stable_undamped, 0.0, high)


# ---------------------------------------------------------------------------- nonlinear runs
@dataclass(frozen=True, repr=False)
class TowedCastorRun(ResultMixin):
    """A simulated run of the towed castor (nonlinear, friction-limited tire).

    Attributes
    ----------
    time : ndarray (n,), s
    swivel : ndarray (n,), rad
    swivel_rate : ndarray (n,), rad/s
    slip_angle : ndarray (n,), rad
        The lagged slip state alpha_eff.
    lateral_force : ndarray (n,), N
        Tire force along t (saturated at the friction limit).
    steady_swivel : float, rad
        The steady swivel the run starts from (before the kick).
    """

    time: np.ndarray
    swivel: np.ndarray
    swivel_rate: np.ndarray
    slip_angle: np.ndarray
    lateral_force: np.ndarray
    steady_swivel: float


def simulate_towed_castor(castor: Castor, speed: float, *, normal_force: float, tire: Tire, swivel_inertia: float,
                          swivel_damping: float = 0.0, swivel_friction: float = 0.0, rolling_resistance: float = 0.0,
                          kick: float = 0.1, duration: float = 2.0, sample_rate: float = 1000.0) -> TowedCastorRun:
    """Integrate the towed castor after a swivel kick, with the tire's friction limit.

    The lateral force saturates smoothly at the friction limit
    (:meth:`~castorlab.castor.tire.Tire.lateral_force`, the same law the
    linearization uses), so a small kick follows the linearization and a large
    oscillation is bounded by sliding; Coulomb swivel friction
    ``swivel_friction`` (N m) acts as ``tanh(rate / FRICTION_SMOOTHING)``.

    Parameters
    ----------
    castor : Castor
        A single design.
    speed : float, m/s
        Towing speed (> 0).
    normal_force : float, N
    tire : Tire
    swivel_inertia : float, kg m^2
    swivel_damping : float, N m s/rad, optional
    swivel_friction : float, N m, optional
        Coulomb friction moment of the swivel bearing (default 0).
    rolling_resistance : float, optional
        Rolling-resistance coefficient (default 0).
    kick : float, rad, optional
        Initial swivel offset from the steady orientation (default 0.1).
    duration : float, s, optional
        Simulated time (default 2; at most 600).
    sample_rate : float, Hz, optional
        Output samples per second (default 1000; at most 1e5 samples in all).

    Returns
    -------
    TowedCastorRun
    """

    if castor.shape != ():
        raise ParameterError(f"simulate_towed_castor: castor must be a single design, got shape {castor.shape}")
    values = _check_inputs(castor, tire, speed, normal_force, rolling_resistance, swivel_inertia, swivel_damping)
    for name, value in zip(("speed", "normal_force", "rolling_resistance", "swivel_inertia", "swivel_damping"), values):
        if np.ndim(value):
            raise ParameterError(f"simulate_towed_castor: {name} must be a single value (one run at a time), "
                                 f"got shape {np.shape(value)}")
    speed, fn, fr, inertia, damping = (float(v) for v in values)
    friction = float(check_bounded("swivel_friction", swivel_friction, "swivel_friction"))
    kick = float(check_array("kick", kick, "angle"))
    duration = float(check_array("duration", duration, "positive"))
    sample_rate = float(check_array("sample_rate", sample_rate, "positive"))
    if duration * sample_rate < 2:
        raise ParameterError(f"duration = {duration} s at sample_rate = {sample_rate} Hz gives fewer than two samples")
    if duration > 600 or duration * sample_rate > 1e5:
        raise ParameterError(f"duration = {duration} s at sample_rate = {sample_rate} Hz asks for "
                             f"{duration * sample_rate:.3g} samples; the limits are 600 s and 1e5 samples")
    if any(np.ndim(v) for v in tire.as_dict().values()):
        raise ParameterError("simulate_towed_castor: the tire must have scalar fields (one run at a time)")
    model = _Towed(castor, tire, speed, fn, fr, inertia, damping, friction)
    steady = float(steady_swivel_with_weight(castor, tire, fn, fr)[0])
    g = castor_frames(ARRAYS, castor, steady)
    v_t, v_l = slip_terms(g, speed, 0.0)
    start = np.array([steady + kick, 0.0, float(-v_t / abs(v_l))])
    fastest = np.max(np.abs(towed_castor_stability(castor, speed, normal_force=fn, tire=tire, swivel_inertia=inertia,
                                                   swivel_damping=damping, rolling_resistance=fr).eigenvalues))
    if fastest * duration > MAX_RUN_STIFFNESS:
        raise ParameterError(f"the run is too stiff: its fastest mode ({fastest:.3g} 1/s) would take about "
                             f"{fastest * duration:.2g} steps in {duration} s (at most {MAX_RUN_STIFFNESS:.0e}); raise "
                             "swivel_inertia or shorten the run")

    def rhs(_t, y):
        return np.array(model.rates(y[0], y[1], y[2]), dtype=float)

    samples = np.linspace(0.0, duration, int(round(duration * sample_rate)) + 1)
    solution = solve_ivp_guarded(rhs, (0.0, duration), start, what="simulate_towed_castor", method="LSODA",
                                 t_eval=samples, rtol=1e-8, atol=1e-10)
    swivel, rate, alpha = solution.y
    force = model.force(castor_frames(ARRAYS, castor, swivel), alpha)
    return TowedCastorRun(time=solution.t, swivel=swivel, swivel_rate=rate, slip_angle=alpha,
                          lateral_force=force, steady_swivel=steady)
