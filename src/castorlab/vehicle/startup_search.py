"""The search of a start-up-aware design (:func:`castorlab.vehicle.startup_design.startup_design`).

A candidate is a point in the designed variables (rake, bank, trail). Cheap for many at once, in
a few vectorized steady solves: its cant for zero straight-line free moment, its neutral
orientation, its limits' quantities and its maneuver costs (:meth:`_Problem.screen`). Costly, one
simulation each: its start-ups (:meth:`_Problem.startups`). A linear fit over the simulated
candidates estimates the start-up costs of the rest (:meth:`_Problem.estimate`), so that only a
dozen are simulated in all. :func:`_search` takes the three steps of the search: the screen, the
first candidates, the compass search.
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import ParameterError, UndefinedStateError
from .maneuver import STRAIGHT
from .model import Vehicle
from .startup import _angle, _start_swivels, run_startups
from .startup_profile import _LIMIT_NAMES, _LIMIT_TEXT
from .steady import solve_steady

#: nothing public: the internals of :func:`castorlab.vehicle.startup_design.startup_design`
__all__: list[str] = []


#: grid points per variable of the design's screen, by the number of variables
_SCREEN_POINTS = {1: 49, 2: 25, 3: 11}


class _Problem:
    """The start-up-aware design of one castor: cheap screens of candidate designs, and their start-ups."""

    def __init__(self, vehicle, profile, handle, index, variables, bounds, cant_bounds):
        self.vehicle, self.profile, self.handle, self.index = vehicle, profile, handle, index
        self.variables, self.bounds, self.cant_bounds = variables, bounds, cant_bounds
        self.castor = vehicle.castors[index].castor
        self.weights = np.array([float(m.weight) for m in profile.maneuvers] + [s.weight for s in profile.startups])
        self.total = float(self.weights.sum())
        self.cache = {}  # point -> (costs per start-up, metrics)
        self.samples = {}  # point -> (features of the fit, start-up costs): the simulated candidates
        self.origin = np.array([{"rake": 0.0, "bank": 0.0, "trail": float(self.castor.trail)}[v] for v in variables])
        self.simulations = 0

    # -------------------------------------------------------------- cheap part
    def designs(self, points: np.ndarray, cant) -> Vehicle:
        changes = {name: points[:, k] for k, name in enumerate(self.variables)}
        return self.vehicle.with_castor(self.index, cant=cant, **changes)

    def steady(self, points, cant, maneuver, broken):
        """The steady state of the candidates; where a castor has no trailing orientation at all (which
        ``on_undefined='nan'`` cannot mask in straight motion) the candidate is marked in ``broken`` (in
        place) and solved as the cant-only design instead."""
        for _attempt in range(8):
            safe = np.where(broken[:, None], self.origin, points)
            try:
                return solve_steady(
                    self.designs(safe, np.where(broken, float(np.asarray(self.castor.cant)), cant)),
                    maneuver,
                    handle=self.handle,
                    on_undefined="nan",
                )
            except UndefinedStateError as error:
                mask = None if error.mask is None else np.broadcast_to(error.mask, broken.shape)
                if mask is None or not np.any(mask & ~broken):
                    raise
                broken |= mask
        raise UndefinedStateError("the screen could not set the candidates without a trailing orientation aside")

    def straight_cant(self, points: np.ndarray, broken) -> tuple[np.ndarray, np.ndarray]:
        """The cant of zero straight-line free moment at each point (secant, vectorized), and the moment."""

        def moment(cant):
            state = self.steady(points, cant, STRAIGHT, broken)
            value = np.where(state.undefined, np.nan, np.broadcast_to(state.balance.free_moment, cant.shape))
            return np.where(broken, np.nan, value)

        n = points.shape[0]
        start = float(np.asarray(self.castor.cant))
        c0, c1 = np.full(n, start), np.full(n, start + 0.02)
        f0, f1 = moment(c0), moment(c1)
        for _ in range(30):
            with np.errstate(divide="ignore", invalid="ignore"):
                step = f1 * (c1 - c0) / (f1 - f0)
            step = np.where(np.isfinite(step) & (f1 != 0), step, 0.0)
            if not np.any(np.abs(step) > 1e-14):
                break
            c0, f0 = c1, f1
            c1 = np.clip(c1 - step, -1.4, 1.4)
            f1 = moment(c1)
        low, high = self.cant_bounds
        ok = np.isfinite(f1) & (np.abs(f1) < 1e-9) & (c1 >= low) & (c1 <= high) & ~broken
        return np.where(ok, c1, np.nan), f1

    def screen(self, points: np.ndarray) -> dict:
        """Everything but the start-ups at each point: cant, neutral, limits, maneuver costs, feasibility."""
        from .cant_design import LIFT_MARGIN

        points = np.atleast_2d(np.asarray(points, dtype=float))
        n = points.shape[0]
        broken = np.zeros(n, dtype=bool)
        cant, straight = self.straight_cant(points, broken)
        found = np.isfinite(cant)
        cant_or_own = np.where(found, cant, float(np.asarray(self.castor.cant)))
        moment_rows: list[np.ndarray] = []
        loads, lifted = np.zeros(n), np.zeros(n, dtype=bool)
        turn, slope = np.zeros(n), np.zeros(n)
        for maneuver in self.profile.maneuvers:
            state = self.steady(points, cant_or_own, maneuver, broken)
            moment = np.broadcast_to(np.where(state.undefined, np.nan, state.balance.free_moment), (n,))
            normal = np.broadcast_to(state.normal, (state.normal.shape[0], n))
            lifted |= np.broadcast_to(state.undefined, (n,)) | np.any(
                normal < LIFT_MARGIN * np.abs(normal).sum(axis=0), axis=0
            )
            loads = np.maximum(loads, normal[2 + self.index])
            moment_rows.append(moment)
            if np.isfinite(float(maneuver.turn_radius)):
                turn = np.maximum(turn, np.abs(moment))
            elif float(maneuver.grade) or float(maneuver.cross_slope):
                slope = np.maximum(slope, np.abs(moment))
        found &= ~broken
        lifted |= broken
        trailing = np.broadcast_to(self.steady(points, cant_or_own, STRAIGHT, broken).swivels[self.index], (n,))
        vehicle = self.designs(
            np.where(broken[:, None], self.origin, points),
            np.where(broken, float(np.asarray(self.castor.cant)), cant_or_own),
        )
        castor = vehicle.castors[self.index].castor
        ranges = castor.height_range()
        moments = np.array(moment_rows).reshape(len(self.profile.maneuvers), n)
        circle = np.linspace(-math.pi, math.pi, 73)[:, None]
        fr = float(np.asarray(self.vehicle.castors[self.index].rolling_resistance))
        bearing = castor.loads(circle, np.maximum(loads, 1e-9), fr, on_undefined="nan")
        values = {
            "max_height_change": np.broadcast_to(ranges.peak_to_peak, (n,)),
            "max_turn_free_moment": turn,
            "max_slope_free_moment": slope,
            "max_bending_moment": np.nanmax(bearing.swivel_bending_moment, axis=0),
            "max_axial_load": np.nanmax(np.abs(bearing.wheel_bearing_axial_load), axis=0),
        }
        feasible = found & ~lifted & np.all(np.isfinite(moments), axis=0)
        excess = np.zeros(n)
        for name in _LIMIT_NAMES:
            limit = getattr(self.profile.limits, name)
            if limit is not None:
                feasible &= values[name] <= limit
                excess = np.maximum(excess, values[name] / limit - 1.0)
        weights = self.weights[: len(self.profile.maneuvers), None]
        neutral = np.broadcast_to(ranges.neutral_swivel, (n,))
        return {
            "points": points,
            "cant": cant,
            "straight": straight,
            "neutral": neutral,
            "offset": np.abs(_angle(neutral - trailing)),
            "values": values,
            "feasible": feasible,
            "excess": np.where(found & ~lifted, excess, np.inf),
            "maneuver_cost": np.sum(weights * moments**2, axis=0),
            "free_moment": moments,
        }

    # -------------------------------------------------------------- the start-ups
    def startups(self, points, cants) -> list:
        """Start-up costs (one row per point) and metrics, simulating only the points not seen before."""
        keys = [tuple(np.round(p, 12)) for p in points]
        todo = [k for k, key in enumerate(keys) if key not in self.cache]
        if todo:
            vehicles = [
                self.vehicle.with_castor(
                    self.index,
                    cant=float(cants[k]),
                    **{name: float(points[k][j]) for j, name in enumerate(self.variables)},
                )
                for k in todo
            ]
            columns = []
            for startup in self.profile.startups:
                runs = run_startups(vehicles, startup, handle=self.handle)
                self.simulations += len(vehicles) * len(_start_swivels(vehicles[0], startup))
                columns.append(runs)
            for row, k in enumerate(todo):
                metrics = tuple(column[row].metrics for column in columns)
                costs = np.array([m.cost(s) for m, s in zip(metrics, self.profile.startups)])
                self.cache[keys[k]] = (costs, metrics)
        return [self.cache[key] for key in keys]

    def objective(self, maneuver_cost, costs) -> float:
        weights = self.weights[len(self.profile.maneuvers) :]
        return math.sqrt((float(maneuver_cost) + float(np.sum(weights * costs**2))) / self.total)

    # -------------------------------------------------------------- simulated and estimated objectives
    @staticmethod
    def features(found: dict, rows) -> np.ndarray:
        """The fit's features of candidates ``rows`` of a screen: 1, the neutral orientation's offset
        from trailing (rad) and the height change of D (cm)."""
        return np.stack(
            [np.ones(len(rows)), found["offset"][rows], found["values"]["max_height_change"][rows] / 0.01], axis=-1
        )

    def simulate(self, found: dict, rows) -> list:
        """True objective of the screened candidates ``rows`` of ``found`` (their start-ups simulated)."""
        results = self.startups(found["points"][rows], found["cant"][rows])
        for row, x, (costs, _metrics) in zip(rows, self.features(found, rows), results):
            self.samples[tuple(np.round(found["points"][row], 12))] = (x, costs)
        return [self.objective(found["maneuver_cost"][row], costs) for row, (costs, _m) in zip(rows, results)]

    def estimate(self, found: dict, rows) -> np.ndarray:
        """Objective of candidates estimated from the simulated ones: each start-up cost fitted as a
        linear function of the neutral orientation's offset from trailing and the height change of D
        (the swing falls as the neutral orientation approaches trailing and as the height change grows)."""
        xs = np.array([x for x, _c in self.samples.values()])
        ys = np.array([c for _x, c in self.samples.values()])
        coefficients = np.linalg.lstsq(xs, ys, rcond=None)[0]
        costs = np.maximum(self.features(found, rows) @ coefficients, 0.0).T
        weights = self.weights[len(self.profile.maneuvers) :, None]
        return np.sqrt((found["maneuver_cost"][rows] + np.sum(weights * costs**2, axis=0)) / self.total)


def _screen(problem: _Problem) -> tuple[dict, np.ndarray]:
    """Step 1, the screen of a grid over the variables, and its feasible rows (none: an error naming the limits)."""
    count = _SCREEN_POINTS[len(problem.variables)]
    axes = [np.linspace(problem.bounds[v][0], problem.bounds[v][1], count) for v in problem.variables]
    grid = np.stack([a.ravel() for a in np.meshgrid(*axes, indexing="ij")], axis=-1)
    screen = problem.screen(grid)
    feasible = np.flatnonzero(screen["feasible"])
    if feasible.size == 0:
        limits = problem.profile.limits
        worst = int(np.argmin(screen["excess"]))
        values = {name: float(screen["values"][name][worst]) for name in _LIMIT_NAMES}
        over = [
            f"{_LIMIT_TEXT[n][0]} {values[n]:.4g} {_LIMIT_TEXT[n][1]} > {getattr(limits, n):.4g}"
            for n in _LIMIT_NAMES
            if getattr(limits, n) is not None and values[n] > getattr(limits, n)
        ]
        raise ParameterError(
            "no design within the bounds keeps the limits; the closest has "
            + ("; ".join(over) or "a wheel lifting off in a maneuver")
            + ": relax the limits"
        )
    return screen, feasible


def _first_candidates(problem: _Problem, base: dict, screen: dict, feasible: np.ndarray) -> tuple[np.ndarray, float]:
    """Step 2, the best simulated point and its objective: the cant-only design and three candidates
    spread over the features of the fit (farthest points, scaled to the feasible range) simulated,
    then the two best estimated ones."""
    problem.simulate(base, [0])
    spread = problem.features(screen, feasible)[:, 1:]
    scale = np.maximum(np.ptp(spread, axis=0), 1e-12)
    chosen = [problem.features(base, [0])[0, 1:]]
    first = []
    for _pick in range(3):
        distance = np.min([np.linalg.norm((spread - c) / scale, axis=1) for c in chosen], axis=0)
        k = int(np.argmax(distance))
        if distance[k] <= 0:
            break
        first.append(int(feasible[k]))
        chosen.append(spread[k])
    scores = dict(zip(first, problem.simulate(screen, first)))
    guess = problem.estimate(screen, feasible)
    second = [int(k) for k in feasible[np.argsort(guess, kind="stable")] if int(k) not in scores][:2]
    scores.update(zip(second, problem.simulate(screen, second)))
    best_row = min(scores, key=lambda k: (scores[k], k))
    return screen["points"][best_row].copy(), scores[best_row]


def _compass_search(problem: _Problem, best_point: np.ndarray, best_score: float) -> np.ndarray:
    """Step 3, three rounds of a compass search within the limits from the best point: of the moves
    that keep them, the two best estimated are simulated. Returns the best point."""
    limits, variables = problem.bounds, problem.variables
    count = _SCREEN_POINTS[len(variables)]
    steps = np.array([(limits[v][1] - limits[v][0]) / (count - 1) / 2 for v in variables])
    for _round in range(3):
        moves = []
        for k in range(len(variables)):
            for sign in (1.0, -1.0):
                point = best_point.copy()
                point[k] = np.clip(point[k] + sign * steps[k], *limits[variables[k]])
                if not np.allclose(point, best_point):
                    moves.append(point)
        improved = False
        trial = problem.screen(np.array(moves)) if moves else None
        ok = np.flatnonzero(trial["feasible"]) if trial is not None else np.array([], dtype=int)
        if ok.size:
            assert trial is not None, "points were screened"
            picks = [int(j) for j in ok[np.argsort(problem.estimate(trial, ok), kind="stable")][:2]]
            for j, score in zip(picks, problem.simulate(trial, picks)):
                if score < best_score - 1e-12:
                    best_point, best_score, improved = trial["points"][j].copy(), score, True
        if not improved:
            steps = steps / 2
    return best_point


def _search(problem: _Problem, base: dict) -> np.ndarray:
    """The best point of the three steps: the screen, the first candidates, the compass search.

    ``base`` is the screen of the cant-only design (:attr:`_Problem.origin`)."""
    screen, feasible = _screen(problem)
    best_point, best_score = _first_candidates(problem, base, screen, feasible)
    return _compass_search(problem, best_point, best_score)
