"""A start-up-aware design of cant, rake and bank.

:func:`startup_design` chooses rake and bank (and optionally trail) of one castor, with the cant
solved at every candidate for zero free moment in straight pushing, to minimize one objective over
the maneuvers and the start-ups of a :class:`~castorlab.vehicle.startup_profile.StartupProfile`
(weights in the profile file), subject to its
:class:`~castorlab.vehicle.startup_profile.StartupLimits` (height change of D, free moment in
turns and on slopes, bearing loads). Its :attr:`StartupDesign.explanation` says the trade-off in
words. The start-ups are run and measured by :func:`castorlab.vehicle.startup.run_startups`.

The trade-off in one line: the straight-line lateral force is set by the slope of D's height at the
trailing orientation, which the push fixes; the neutral orientation is where that slope is zero.
Moving the neutral orientation toward trailing therefore makes the height profile steeper, so D
rises and falls more: roughly ``peak_to_peak = (cant-only peak to peak) / |sin(neutral)|``.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass

import numpy as np

from .._results import ResultMixin
from ..castor.design import Castor
from ..errors import ParameterError, ParameterTypeError, UndefinedStateError
from ..validation import check_instance, reject_unknown
from .maneuver import STRAIGHT
from .model import Vehicle
from .startup import METRICS
from .startup_profile import _LIMIT_NAMES, _LIMIT_TEXT, DEFAULT_STARTUP_PROFILE, StartupLimits, StartupProfile
from .startup_search import _Problem, _search
from .steady import steady_state

__all__ = ["StartupDesign", "startup_design", "DEFAULT_VARIABLE_BOUNDS"]


#: rad or m: default search intervals of the start-up design's variables (trail: a factor of the castor's own)
DEFAULT_VARIABLE_BOUNDS = {"rake": (-0.3, 0.3), "bank": (-0.3, 0.3), "trail": (0.5, 1.5)}


@dataclass(frozen=True, repr=False)
class StartupDesign(ResultMixin):
    """A start-up-aware design of one castor, with the cant-only design it improves on.

    Attributes
    ----------
    castor_index : int
        The designed castor.
    variables : tuple of str
        The designed variables besides the cant (``'rake'``, ``'bank'``, ``'trail'``).
    cant, rake, bank : float, rad
        The design; the cant zeroes the free moment in straight pushing.
    trail : float, m
        The design's trail.
    straight_free_moment : float, N m
        Free moment in straight pushing at the design (zero to rounding).
    neutral_swivel : float, rad
        The designed castor's neutral (lowest-D) orientation, where it rests.
    height_change : float, m
        Peak-to-peak height change of D over a turn of the fork.
    free_moment : ndarray (n_maneuvers,), N m
        Free moment in each maneuver of the profile.
    metrics : tuple of StartupMetrics
        Each start-up of the profile at the design.
    objective : float
        Square root of the weighted mean of the squared maneuver free moments (in N m) and squared
        start-up terms (``metric / scale``), dimensionless (N m-equivalent).
    limit_values : dict of str to float
        Each limit's quantity at the design (SI units), keyed by the
        :class:`~castorlab.vehicle.startup_profile.StartupLimits` field.
    binding : tuple of str
        The limits the design is within 2 % of (what holds it back).
    cant_only : dict
        The cant-only design (rake and bank 0, the castor's own trail) in the same terms: ``cant``
        (rad), ``neutral_swivel`` (rad), ``height_change`` (m), ``free_moment`` (N m per maneuver),
        ``metrics``, ``objective`` and ``limit_values``.
    maneuvers : tuple of str
        Labels of the maneuvers, in order.
    startups : tuple of StartUp
        The start-ups, in order.
    limits : StartupLimits
        The limits the design keeps.
    designed : Vehicle
        The vehicle with the designed castor.
    simulations : int
        Number of simulated start-ups the search took (the cant-only design's included).
    explanation : str
        The trade-off in words.
    """

    castor_index: int
    variables: tuple
    cant: float
    rake: float
    bank: float
    trail: float
    straight_free_moment: float
    neutral_swivel: float
    height_change: float
    free_moment: np.ndarray
    metrics: tuple
    objective: float
    limit_values: dict
    binding: tuple
    cant_only: dict
    maneuvers: tuple
    startups: tuple
    limits: StartupLimits
    designed: Vehicle
    simulations: int
    explanation: str


def _check_variables(variables) -> tuple:
    if isinstance(variables, str):
        variables = (variables,)
    variables = tuple(variables)
    allowed = ("rake", "bank", "trail")
    if not variables or any(v not in allowed for v in variables) or len(set(variables)) != len(variables):
        raise ParameterError(
            f"variables = {variables!r} is not allowed; use one or more of {', '.join(allowed)}, "
            "each once (the cant is always solved for zero straight-line free moment)"
        )
    return tuple(v for v in allowed if v in variables)


def _variable_bounds(castor: Castor, variables, bounds) -> dict:
    bounds = dict(bounds or {})
    reject_unknown(bounds, variables, "bounds")
    out = {}
    for name in variables:
        low, high = bounds.get(
            name,
            DEFAULT_VARIABLE_BOUNDS[name]
            if name != "trail"
            else tuple(f * float(castor.trail) for f in DEFAULT_VARIABLE_BOUNDS["trail"]),
        )
        low, high = float(low), float(high)
        limit = (0.0, math.inf) if name == "trail" else (-math.pi / 2, math.pi / 2)
        if not (limit[0] <= low < high < limit[1]) or (name == "trail" and low <= 0):
            raise ParameterError(
                f"bounds[{name!r}] = {(low, high)!r} is not allowed; use (low, high) with "
                + ("0 < low < high (m)" if name == "trail" else "-pi/2 < low < high < pi/2 (rad)")
            )
        out[name] = (low, high)
    return out


def startup_design(
    vehicle: Vehicle,
    profile: StartupProfile = DEFAULT_STARTUP_PROFILE,
    *,
    handle="side-bar",
    castor_index: int = 0,
    variables=("rake", "bank"),
    bounds=None,
    cant_bounds=(-0.5, 0.5),
) -> StartupDesign:
    """Rake and bank (and optionally trail) of one castor for starting from rest, cant for straight pushing.

    At every candidate the cant is solved for zero free moment in straight pushing (to 1e-9 N m
    and better), so the straight-line balance is a constraint, not a weight. The objective is the
    weighted mean of the squared free moments of the profile's maneuvers and the squared start-up
    terms (``metric / scale``); the design keeps the profile's limits. The search
    (:mod:`castorlab.vehicle.startup_search`):

    1. a screen: a grid over the variables (25 x 25 for two), every candidate's cant, neutral
       orientation, height range, maneuver free moments and bearing loads in a few vectorized
       steady solves; candidates beyond a limit (or tipping a maneuver) are dropped;
    2. start-ups simulated for the cant-only design and three candidates spread over how far the
       neutral orientation lies from trailing and how much D's height changes (the farthest
       points in those two features); from those, every candidate's start-up costs are
       estimated (a linear fit over that offset and the height change of D: the swing falls as
       the neutral orientation approaches trailing and as D's height change grows) and the two
       best estimated candidates are simulated;
    3. three rounds of a compass search around the best simulated candidate (steps of half the
       grid's, halved when no move improves), simulating the two best estimated moves that keep
       the limits.

    About a dozen start-ups are simulated in all (:attr:`StartupDesign.simulations`); each costs
    one run of :func:`~castorlab.vehicle.simulate.simulate`, so the design follows its speed.

    Parameters
    ----------
    vehicle : Vehicle
        A single vehicle (scalar fields).
    profile : StartupProfile, optional
        Maneuvers, start-ups (with weights) and limits (default
        :data:`~castorlab.vehicle.startup_profile.DEFAULT_STARTUP_PROFILE`).
    handle : str or Handle, optional
        Where the caregiver pushes (default ``"side-bar"``).
    castor_index : int, optional
        The designed castor (default 0).
    variables : sequence of str, optional
        Designed besides the cant: ``'rake'``, ``'bank'``, ``'trail'`` (default rake and bank).
    bounds : dict of str to (float, float), optional
        Search interval of each variable, rad (trail: m); default :data:`DEFAULT_VARIABLE_BOUNDS`
        (the trail's as a factor of the castor's own).
    cant_bounds : (float, float), rad, optional
        Allowed cants (default -0.5 to 0.5).

    Returns
    -------
    StartupDesign
        The design, the cant-only design it is compared with and the trade-off in words.
    """
    problem = _problem(vehicle, profile, handle, castor_index, variables, bounds, cant_bounds)
    base = problem.screen(problem.origin[None, :])
    return _design(problem, _search(problem, base), base)


def _problem(vehicle, profile, handle, castor_index, variables, bounds, cant_bounds) -> _Problem:
    """The arguments of :func:`startup_design` checked, as its problem; the cant-only design must exist."""
    from .cant_design import _check_bounds, castor_indices, zero_moment_cant

    check_instance("vehicle", vehicle, Vehicle), check_instance("profile", profile, StartupProfile)
    if not isinstance(variables, (str, tuple, list)):
        raise ParameterTypeError(
            f"variables: expected a name or a sequence of names (rake, bank, trail), got "
            f"{type(variables).__name__} {variables!r}"[:200]
        )
    if bounds is not None and not (
        isinstance(bounds, dict)
        and all(
            isinstance(pair, (tuple, list))
            and len(pair) == 2
            and all(isinstance(v, numbers.Real) and not isinstance(v, bool) for v in pair)
            for pair in bounds.values()
        )
    ):
        raise ParameterTypeError(
            f"bounds: expected a dict of variable -> (low, high) numbers, got {type(bounds).__name__} {bounds!r}"[:200]
        )
    (index,) = castor_indices(vehicle, castor_index)
    for name, value in (("mass", vehicle.mass), ("yaw_inertia", vehicle.yaw_inertia)):
        if np.ndim(value):
            raise ParameterError(f"startup_design takes a single vehicle; {name} is an array")
    if any(m.castor.shape != () for m in vehicle.castors):
        raise ParameterError("startup_design takes one design per castor; this vehicle holds a design sweep")
    handle = vehicle.handle(handle)
    variables = _check_variables(variables)
    castor = vehicle.castors[index].castor
    limits = _variable_bounds(castor, variables, bounds)
    cant_bounds = _check_bounds(cant_bounds, "cant_bounds")
    problem = _Problem(vehicle, profile, handle, index, variables, limits, cant_bounds)

    # the cant-only design: rake and bank 0, the castor's own trail
    plain = vehicle.with_castor(index, rake=0.0, bank=0.0)
    baseline_cant = zero_moment_cant(plain, handle=handle, castor_index=index, bounds=cant_bounds, on_undefined="nan")
    if not baseline_cant.found:
        raise ParameterError(
            f"no cant within cant_bounds {cant_bounds} zeroes the straight-line free moment of "
            "this vehicle with rake and bank 0; widen cant_bounds"
        )
    return problem


def _design(problem: _Problem, best_point: np.ndarray, base: dict) -> StartupDesign:
    """The design at ``best_point``, its cant polished to the straight-line zero, and the cant-only
    design (screened as ``base``) in the same terms."""
    vehicle, index, variables, profile = problem.vehicle, problem.index, problem.variables, problem.profile
    final = problem.screen(best_point[None, :])
    values = {name: float(final["values"][name][0]) for name in _LIMIT_NAMES}
    designed = vehicle.with_castor(
        index, cant=float(final["cant"][0]), **{name: float(best_point[k]) for k, name in enumerate(variables)}
    )
    straight = float(steady_state(designed, STRAIGHT, handle=problem.handle).free_moment)
    ((costs, metrics),) = problem.startups(best_point[None, :], final["cant"])
    base_costs, base_metrics = problem.startups(problem.origin[None, :], base["cant"])[0]
    for startup, metric, metric0 in zip(profile.startups, metrics, base_metrics):
        if (
            startup.weight > 0
            and startup.metric in ("trailing_distance", "trailing_time")
            and not (np.isfinite(getattr(metric, startup.metric)) or np.isfinite(getattr(metric0, startup.metric)))
        ):
            raise UndefinedStateError(
                f"startup_design: in start-up {startup.label!r} the castor does not trail within the window "
                f"({metric.distance:g} m) for the cant-only design nor for the design found, so its "
                f"{startup.metric} cannot rank the candidates: lengthen the start-up's distance or duration"
            )
    base_values = {name: float(base["values"][name][0]) for name in _LIMIT_NAMES}
    cant_only = {
        "cant": float(base["cant"][0]),
        "neutral_swivel": float(base["neutral"][0]),
        "height_change": base_values["max_height_change"],
        "free_moment": base["free_moment"][:, 0].copy(),
        "metrics": base_metrics,
        "objective": problem.objective(base["maneuver_cost"][0], base_costs),
        "limit_values": base_values,
    }
    binding = tuple(
        name
        for name in _LIMIT_NAMES
        if getattr(profile.limits, name) is not None and values[name] >= 0.98 * getattr(profile.limits, name)
    )
    mount = designed.castors[index].castor
    result = dict(
        castor_index=index,
        variables=variables,
        cant=float(final["cant"][0]),
        rake=float(mount.rake),
        bank=float(mount.bank),
        trail=float(mount.trail),
        straight_free_moment=straight,
        neutral_swivel=float(final["neutral"][0]),
        height_change=values["max_height_change"],
        free_moment=final["free_moment"][:, 0].copy(),
        metrics=metrics,
        objective=problem.objective(final["maneuver_cost"][0], costs),
        limit_values=values,
        binding=binding,
        cant_only=cant_only,
        maneuvers=tuple(m.label for m in profile.maneuvers),
        startups=profile.startups,
        limits=profile.limits,
        designed=designed,
        simulations=problem.simulations,
    )
    for which, objective in (
        ("the design found", result["objective"]),
        ("the cant-only design", cant_only["objective"]),
    ):
        if not math.isfinite(objective):  # a design ranked by a NaN or infinite objective is no design
            raise ParameterError(
                f"startup_design: the objective of {which} is {objective!r}, so no design can be "
                "ranked; the profile's weights and start-up scales overflow (see docs/limits.md)"
            )
    return StartupDesign(**result, explanation=_explain(result, problem.castor))


def _degrees(angle: float) -> str:
    return f"{math.degrees(angle):.0f} deg"


def _metric_text(name: str, value: float) -> str:
    unit = METRICS[name][0]
    if not math.isfinite(value):
        return "never (within the window)"
    if unit == "rad":
        return _degrees(value)
    return f"{value:.3g} {unit}"


def _explain(result: dict, castor: Castor) -> str:
    """The trade-off in words, e.g. 'rake 0.10 rad moves the rest position from -90 deg to -45 deg; ...'."""
    base = result["cant_only"]
    changed = []
    for name in result["variables"]:
        value = result[name]
        if name == "trail":
            if abs(value - float(castor.trail)) > 1e-6:
                changed.append(f"trail {1000 * value:.0f} mm (was {1000 * float(castor.trail):.0f} mm)")
        elif abs(value) >= 5e-4:
            changed.append(f"{name} {value:.3g} rad ({math.degrees(value):.1f} deg)")
    if not changed:
        return (
            f"Within these limits the cant-only design is the best: cant {base['cant']:.4g} rad, the castor rests "
            f"at {_degrees(base['neutral_swivel'])}; rake and bank would buy no better start-up."
        )
    first = result["startups"][0]
    before, after = getattr(base["metrics"][0], first.metric), getattr(result["metrics"][0], first.metric)
    what = {
        "heading_excursion": "the start-up swing",
        "heading_change": "the heading change at start-up",
        "lateral_offset": "the sideways drift at start-up",
        "peak_free_moment": "the peak free moment at start-up",
        "free_moment_impulse": "the free-moment impulse at start-up",
        "trailing_distance": "the distance until the castor trails",
        "trailing_time": "the time until the castor trails",
        "extra_work": "the extra work of the start-up",
    }[first.metric]
    text = (
        f"{' and '.join(changed)} (cant re-zeroed for straight pushing: {result['cant']:.4g} rad, was "
        f"{base['cant']:.4g} rad) {'moves' if len(changed) == 1 else 'move'} the rest position from {_degrees(base['neutral_swivel'])} to "
        f"{_degrees(result['neutral_swivel'])}; {what} ({first.caregiver} caregiver, first "
        f"{first.distance:g} m) falls from {_metric_text(first.metric, before)} to "
        f"{_metric_text(first.metric, after)}; D now rises and falls {1000 * result['height_change']:.1f} mm "
        f"(was {1000 * base['height_change']:.1f} mm)"
    )
    turn, turn0 = result["limit_values"]["max_turn_free_moment"], base["limit_values"]["max_turn_free_moment"]
    if turn or turn0:
        text += f"; in turns the caregiver holds up to {turn:.2f} N m (was {turn0:.2f} N m)"
    text += "."
    if result["binding"]:
        held = ", ".join(
            f"{_LIMIT_TEXT[n][0]} ({_limit_value(n, getattr(result['limits'], n))})" for n in result["binding"]
        )
        text += f" The limit on the {held} holds it back: relax it to turn the castor further toward trailing."
    return text


def _limit_value(name: str, value: float) -> str:
    unit = _LIMIT_TEXT[name][1]
    return f"{1000 * value:.3g} mm" if unit == "m" else f"{value:.3g} {unit}"
