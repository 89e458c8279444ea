"""Starting from rest: start-up metrics and a start-up-aware design of cant, rake and bank (issue 15).

A canted castor at rest settles in its neutral orientation, where its mount point D is lowest
(:meth:`castorlab.castor.design.Castor.height_range`): with cant alone that is a swivel of -90 deg,
the wheel across the chair. Pushed from rest at the side, the chair then swings round before the
castor trails. The simulation shows that the swing comes from more than the start angle: at low
speed the castor's height acts like a potential that draws it (and the chair's front with it)
toward the neutral orientation, so a chair started with the castor trailing still swings nearly
as far. What moves the swing is where the neutral orientation lies, and rake and bank move it.

- :class:`StartUp` describes one start-up (caregiver, start orientation, slope, window length);
  :func:`run_startups` simulates a set of vehicles from rest and measures each
  (:class:`StartupMetrics`): heading excursion and lateral offset of the chair, peak and
  integrated free moment of a caregiver who holds the heading, distance and time until the castor
  trails within :data:`TRAILING_TOLERANCE`, and the extra work. It is the one place that runs
  simulations here, so a batched simulation can replace its loop.
- :func:`startup_design` chooses rake and bank (and optionally trail) of one castor, with the cant
  solved at every candidate for zero free moment in straight pushing, to minimize one objective
  over the maneuvers and the start-ups of a :class:`StartupProfile` (weights in the profile file),
  subject to :class:`StartupLimits` (height change of D, free moment in turns and on slopes,
  bearing loads). Its :attr:`StartupDesign.explanation` says the trade-off in words.
- :func:`neutral_map` gives the neutral orientation and the height range over rake and bank.
- :func:`mirror_vehicle` reflects a vehicle in its b1-b3 plane (a push from the other side).

The trade-off in one line: the straight-line lateral force is set by the slope of D's height at the
trailing orientation, which the push fixes; the neutral orientation is where that slope is zero.
Moving the neutral orientation toward trailing therefore makes the height profile steeper, so D
rises and falls more: roughly ``peak_to_peak = (cant-only peak to peak) / |sin(neutral)|``.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass, field, replace

import numpy as np

from .._results import ResultMixin
from ..bounds import check_bounded
from ..castor.design import Castor
from ..constants import MAX_STARTUPS
from ..errors import ParameterError, ParameterTypeError, UndefinedStateError
from ..validation import check_array, check_instance, reject_unknown
from .model import CastorMount, Handle, Vehicle
from .steady import DEFAULT_PROFILE, STRAIGHT, Maneuver, solve_steady, steady_state

__all__ = ["StartUp", "StartupMetrics", "StartupRun", "StartupLimits", "StartupProfile", "StartupDesign",
           "NeutralMap", "run_startups", "startup_metrics", "startup_design", "neutral_map", "mirror_vehicle",
           "read_startup_profile", "METRICS", "CAREGIVERS", "TRAILING_TOLERANCE", "STARTUP_DISTANCE",
           "START_ORIENTATIONS", "DEFAULT_STARTUPS", "DEFAULT_STARTUP_PROFILE", "DEFAULT_VARIABLE_BOUNDS"]

#: rad: the castor trails when its swivel is within this of its straight-running orientation (5 deg)
TRAILING_TOLERANCE = math.radians(5.0)
#: m: default length of the start-up window, the median wheelchair bout (the paper's 8 m)
STARTUP_DISTANCE = 8.0
#: rad: start orientations tried for a worst-case start (``StartUp(start='worst')``), every 30 deg
START_ORIENTATIONS = tuple(np.radians(np.arange(-180.0, 180.0, 30.0)))
#: the start-up metrics, name -> (unit, what it is)
METRICS = {
    "heading_excursion": ("rad", "largest heading change of the chair from its start heading"),
    "heading_change": ("rad", "heading at the end of the window (signed, counter-clockwise positive)"),
    "lateral_offset": ("m", "largest sideways distance of the rear-axle midpoint from the start line"),
    "peak_free_moment": ("N m", "largest magnitude of the caregiver's free moment"),
    "free_moment_impulse": ("N m s", "time integral of the magnitude of the caregiver's free moment"),
    "trailing_distance": ("m", "distance travelled until the castors trail for good (inf: not in the window)"),
    "trailing_time": ("s", "time until the castors trail for good (inf: not in the window)"),
    "extra_work": ("J", "caregiver's work beyond a straight start: push and free-moment work minus the "
                        "steady push times the distance and the final kinetic energy"),
}
#: the caregiver models of a start-up: 'uncorrected' holds the speed only; 'holds-heading' also
#: holds the heading with a PD free moment
CAREGIVERS = ("uncorrected", "holds-heading")
#: rad or m: default search intervals of the start-up design's variables (trail: a factor of the castor's own)
DEFAULT_VARIABLE_BOUNDS = {"rake": (-0.3, 0.3), "bank": (-0.3, 0.3), "trail": (0.5, 1.5)}
#: grid points per variable of the design's screen, by the number of variables
_SCREEN_POINTS = {1: 49, 2: 25, 3: 11}
#: the trailing metrics are capped at this many window lengths in the objective (a castor that never
#: trails would make it infinite)
_NEVER_TRAILS = 2.0


def _angle(value):
    return np.angle(np.exp(1j * np.asarray(value, dtype=float)))


@dataclass(frozen=True)
class StartUp:
    """A push from rest: who pushes, how the castor starts, where and for how long it is measured.

    Parameters
    ----------
    caregiver : {'uncorrected', 'holds-heading'}
        ``'uncorrected'`` (default): the caregiver holds the speed (ramping up over 5 s) and lets the
        chair turn; ``'holds-heading'``: also a PD free moment on the heading (``heading_gain``,
        ``heading_damping``).
    start : 'neutral', 'worst' or float
        The castors' start orientation: ``'neutral'`` (default), where D is lowest, as a castor
        left at rest settles; ``'worst'``: each of :data:`START_ORIENTATIONS` and the neutral one,
        keeping the run with the largest ``metric``; a number: that swivel angle in rad.
    speed : float, m/s
        Target speed of the caregiver (default 0.83), > 0.
    grade, cross_slope : float, rad
        Slope of the ground at the start heading (as in :class:`~castorlab.vehicle.steady.Maneuver`).
    distance : float, m
        Length of the window the metrics are taken over (default :data:`STARTUP_DISTANCE`).
    metric : str
        The metric this start-up puts into a design objective, a key of :data:`METRICS`
        (default ``'heading_excursion'``).
    scale : float, SI units
        The value of ``metric`` (in its SI unit) that counts as much as a free moment of 1 N m held
        through a maneuver of the same weight (default 1: 1 rad, 1 m, 1 N m, 1 N m s, 1 s or 1 J).
    weight : float
        Weight of this start-up in a design objective, >= 0 (dimensionless, like a maneuver's).
    heading_gain : float, N m/rad
        Gain of the heading-holding caregiver (default 20).
    heading_damping : float, N m s/rad
        Damping of the heading-holding caregiver (default 10).
    name : str
        A label for tables.
    """

    caregiver: str = "uncorrected"
    start: object = "neutral"
    speed: float = 0.83
    grade: float = 0.0
    cross_slope: float = 0.0
    distance: float = STARTUP_DISTANCE
    metric: str = "heading_excursion"
    scale: float = 1.0
    weight: float = 1.0
    heading_gain: float = 20.0
    heading_damping: float = 10.0
    name: str = ""

    def __post_init__(self):
        if self.caregiver not in CAREGIVERS:
            raise ParameterError(f"caregiver = {self.caregiver!r} is not allowed; use one of {', '.join(CAREGIVERS)}")
        if isinstance(self.start, str):
            if self.start not in ("neutral", "worst"):
                raise ParameterError(f"start = {self.start!r} is not allowed; use 'neutral', 'worst' or an angle in rad")
        elif isinstance(self.start, (bool, np.bool_)) or not isinstance(self.start, numbers.Real):
            raise ParameterTypeError(f"start: expected 'neutral', 'worst' or an angle in rad, got {self.start!r}")
        else:
            object.__setattr__(self, "start", float(check_array("start", self.start)))
        if self.metric not in METRICS:
            raise ParameterError(f"metric = {self.metric!r} is not allowed; use one of {', '.join(METRICS)}")
        for name, check in (("speed", "positive"), ("distance", "positive"), ("scale", "positive"),
                            ("weight", "profile_weight"), ("heading_gain", "nonnegative"),
                            ("heading_damping", "nonnegative"), ("grade", "angle"), ("cross_slope", "angle")):
            value = check_bounded(name, getattr(self, name), check) if check == "profile_weight" else \
                check_array(name, getattr(self, name), check)
            if np.ndim(value):
                raise ParameterError(f"{name}: a start-up takes a single value, got shape {np.shape(value)}")
            object.__setattr__(self, name, float(value))
        if not isinstance(self.name, str):
            raise ParameterTypeError(f"name: expected a string, got {self.name!r}")
        self.maneuver()   # checks the speed and the slopes as a maneuver does

    @property
    def label(self) -> str:
        """A short description for tables."""
        if self.name:
            return self.name
        start = self.start if isinstance(self.start, str) else f"{math.degrees(self.start):.0f} deg"
        parts = [f"start-up, {self.caregiver}, from {start}"]
        if self.grade:
            parts.append(f"grade {math.degrees(self.grade):+.3g} deg")
        if self.cross_slope:
            parts.append(f"cross {math.degrees(self.cross_slope):+.3g} deg")
        return ", ".join(parts)

    def maneuver(self) -> Maneuver:
        """The steady maneuver this start-up ends in (its speed and slope).

        Returns
        -------
        Maneuver
            Straight forward at :attr:`speed` on :attr:`grade` and :attr:`cross_slope`.
        """
        return Maneuver(speed=self.speed, grade=self.grade, cross_slope=self.cross_slope, name=self.label)

    def caregiver_model(self):
        """The simulation's caregiver for this start-up.

        Returns
        -------
        castorlab.vehicle.simulate.Caregiver
            A speed-holding push (and, for ``'holds-heading'``, the PD free moment).
        """
        from .simulate import Caregiver

        if self.caregiver == "holds-heading":
            return Caregiver(heading_gain=self.heading_gain, heading_damping=self.heading_damping)
        return Caregiver()

    @property
    def duration(self) -> float:
        """Simulated time, s: enough for the speed-holding caregiver to cover :attr:`distance`."""
        ramp = self.caregiver_model().ramp_time
        return 0.5 * ramp + 1.05 * self.distance / self.speed + 1.0


#: the default start-ups of a design: the uncorrected caregiver's swing from the neutral orientation
DEFAULT_STARTUPS = (StartUp(weight=2.0, name="start-up from rest, uncorrected"),)


@dataclass(frozen=True, repr=False)
class StartupMetrics(ResultMixin):
    """What a start-up from rest costs, over its window (the first :attr:`StartUp.distance` metres).

    Attributes
    ----------
    heading_excursion : float, rad
        Largest magnitude of the heading change from the start.
    heading_change : float, rad
        Heading at the end of the window (counter-clockwise positive).
    lateral_offset : float, m
        Largest magnitude of the sideways (world y) position of the rear-axle midpoint.
    peak_free_moment : float, N m
        Largest magnitude of the caregiver's free moment (0 for the uncorrected caregiver).
    free_moment_impulse : float, N m s
        Time integral of the magnitude of the free moment.
    trailing_distance : float, m
        Path length of the rear-axle midpoint until every castor is within
        :data:`TRAILING_TOLERANCE` of its straight-running orientation for the rest of the window
        (``inf`` if it is not by the window's end).
    trailing_time : float, s
        Time of the same moment (``inf`` likewise).
    extra_work : float, J
        Push and free-moment work minus the steady push times the distance and the final kinetic
        energy of straight motion: what the swing costs the caregiver.
    start_swivel : ndarray (n_castors,), rad
        Start orientation of each castor.
    neutral_swivel : ndarray (n_castors,), rad
        Neutral (lowest-D) orientation of each castor.
    distance : float, m
        Length of the window as run (less than asked if the run ended first, see ``complete``).
    time : float, s
        Duration of the window.
    complete : bool
        Whether the run covered the whole window.
    """

    heading_excursion: float
    heading_change: float
    lateral_offset: float
    peak_free_moment: float
    free_moment_impulse: float
    trailing_distance: float
    trailing_time: float
    extra_work: float
    start_swivel: np.ndarray
    neutral_swivel: np.ndarray
    distance: float
    time: float
    complete: bool

    def cost(self, startup: StartUp) -> float:
        """This start-up's term of a design objective: ``(metric / scale)`` for ``startup``.

        Parameters
        ----------
        startup : StartUp
            Names the metric and its scale; the trailing metrics are capped at twice the window
            (distance or time), so that a castor that never trails costs a finite amount.

        Returns
        -------
        float
            ``|metric| / scale`` (dimensionless).
        """
        value = abs(float(getattr(self, startup.metric)))
        cap = {"trailing_distance": _NEVER_TRAILS * self.distance, "trailing_time": _NEVER_TRAILS * self.time}
        if startup.metric in cap:
            value = min(value, cap[startup.metric])
        return value / startup.scale


@dataclass(frozen=True, repr=False)
class StartupRun(ResultMixin):
    """One measured start-up: its metrics and the simulated run they come from.

    Attributes
    ----------
    metrics : StartupMetrics
        The metrics over the window.
    trajectory : castorlab.vehicle.simulate.Trajectory
        The simulated run (for ``start='worst'``: the worst one).
    startup : StartUp
        What was run.
    """

    metrics: StartupMetrics
    trajectory: object
    startup: StartUp


def _path_length(trajectory) -> np.ndarray:
    speed = np.abs(trajectory.speed)
    steps = 0.5 * (speed[1:] + speed[:-1]) * np.diff(trajectory.time)
    return np.concatenate([[0.0], np.cumsum(steps)])


def startup_metrics(trajectory, vehicle: Vehicle, startup: StartUp = StartUp(), *, handle="side-bar") -> StartupMetrics:
    """Measure a simulated start-up from rest over its window.

    Parameters
    ----------
    trajectory : castorlab.vehicle.simulate.Trajectory
        A run of ``vehicle`` from rest (any simulation that gives a ``Trajectory``).
    vehicle : Vehicle
        The vehicle that was run (for its steady push, trailing and neutral orientations).
    startup : StartUp, optional
        The start-up (its window length and maneuver).
    handle : str or Handle, optional
        Where the caregiver pushed (default ``"side-bar"``).

    Returns
    -------
    StartupMetrics
        The metrics over the first ``startup.distance`` metres (or the whole run if shorter).
    """
    check_instance("vehicle", vehicle, Vehicle), check_instance("startup", startup, StartUp)
    path = _path_length(trajectory)
    complete = bool(path[-1] >= startup.distance)
    end = int(np.searchsorted(path, startup.distance)) if complete else path.size - 1
    keep = slice(0, end + 1)
    time, heading = trajectory.time[keep], trajectory.heading[keep]
    moment = np.abs(trajectory.free_moment[keep])
    steady = steady_state(vehicle, startup.maneuver(), handle=handle)
    trailing = np.asarray(steady.swivel, dtype=float).reshape(-1)
    swivel = trajectory.swivel[keep]
    near = np.all(np.abs(_angle(swivel - trailing)) <= TRAILING_TOLERANCE, axis=1)
    if near[-1]:
        first = int(near.size - np.argmin(near[::-1])) if not near.all() else 0
        trailing_time, trailing_distance = float(time[first]), float(path[first])
    else:
        trailing_time = trailing_distance = math.inf
    energy = trajectory.energy
    work = float(energy.push_work[end] + energy.free_moment_work[end])
    ideal = float(steady.push_force) * float(path[end]) + 0.5 * float(vehicle.mass) * float(trajectory.speed[end]) ** 2
    neutral = np.array([float(m.castor.height_range().neutral_swivel) for m in vehicle.castors])
    impulse = float(np.sum(0.5 * (moment[1:] + moment[:-1]) * np.diff(time)))
    return StartupMetrics(heading_excursion=float(np.max(np.abs(heading - heading[0]))),
                          heading_change=float(heading[-1] - heading[0]),
                          lateral_offset=float(np.max(np.abs(trajectory.y[keep]))),
                          peak_free_moment=float(np.max(moment)), free_moment_impulse=impulse,
                          trailing_distance=trailing_distance, trailing_time=trailing_time,
                          extra_work=work - ideal, start_swivel=trajectory.swivel[0].copy(), neutral_swivel=neutral,
                          distance=float(path[end]), time=float(time[-1]), complete=complete)


def _start_swivels(vehicle: Vehicle, startup: StartUp) -> list:
    """The start orientations of a start-up (None: the simulation's neutral default)."""
    n = len(vehicle.castors)
    if startup.start == "neutral":
        return [None]
    if startup.start == "worst":
        return [None] + [[angle] * n for angle in START_ORIENTATIONS]
    return [[startup.start] * n]


def _simulate_set(vehicles, swivels, startup: StartUp, handle) -> list:
    """Simulate every ``vehicles[k]`` from rest with its castors at ``swivels[k]`` (None: neutral).

    The one loop over simulations of this module: a batched simulation of N vehicles replaces it.
    """
    from .simulate import simulate

    maneuver, caregiver, duration = startup.maneuver(), startup.caregiver_model(), startup.duration
    return [simulate(vehicle, maneuver, handle=handle, caregiver=caregiver, duration=duration, initial_swivel=swivel)
            for vehicle, swivel in zip(vehicles, swivels)]


def run_startups(vehicles, startup: StartUp = StartUp(), *, handle="side-bar") -> tuple:
    """Simulate a set of vehicles started from rest and measure each start-up.

    Parameters
    ----------
    vehicles : Vehicle or sequence of Vehicle
        Single vehicles (scalar fields), e.g. candidate designs of one chair.
    startup : StartUp, optional
        The start-up (default: uncorrected caregiver, castors in their neutral orientation).
    handle : str or Handle, optional
        Where the caregiver pushes (default ``"side-bar"``).

    Returns
    -------
    tuple of StartupRun
        One per vehicle, in order; for ``start='worst'`` the run with the largest ``startup.metric``.
    """
    if isinstance(vehicles, Vehicle):
        vehicles = (vehicles,)
    vehicles = tuple(vehicles)
    for i, vehicle in enumerate(vehicles):
        check_instance(f"vehicles[{i}]", vehicle, Vehicle)
    check_instance("startup", startup, StartUp)
    owners, swivels = [], []
    for i, vehicle in enumerate(vehicles):
        for swivel in _start_swivels(vehicle, startup):
            owners.append(i), swivels.append(swivel)
    trajectories = _simulate_set([vehicles[i] for i in owners], swivels, startup, handle)
    best = [None] * len(vehicles)
    for i, trajectory in zip(owners, trajectories):
        metrics = startup_metrics(trajectory, vehicles[i], startup, handle=handle)
        if best[i] is None or metrics.cost(startup) > best[i].metrics.cost(startup):
            best[i] = StartupRun(metrics=metrics, trajectory=trajectory, startup=startup)
    return tuple(best)


# ---------------------------------------------------------------------- the neutral orientation over rake and bank
@dataclass(frozen=True, repr=False)
class NeutralMap(ResultMixin):
    """The neutral orientation and the height range of D over rake and bank, at one cant.

    Attributes
    ----------
    cant : float, rad
        The cant of the map.
    rake : ndarray (n_rake,), rad
        Rakes (rows).
    bank : ndarray (n_bank,), rad
        Banks (columns).
    neutral_swivel : ndarray (n_rake, n_bank), rad
        Swivel angle of lowest D (0: the castor rests trailing).
    height_change : ndarray (n_rake, n_bank), m
        Peak-to-peak height change of D over a turn of the fork.
    """

    cant: float
    rake: np.ndarray
    bank: np.ndarray
    neutral_swivel: np.ndarray
    height_change: np.ndarray


def neutral_map(design: Castor, rakes, banks) -> NeutralMap:
    """Neutral (lowest-D) orientation and height range of a castor over rake and bank, at its cant.

    Parameters
    ----------
    design : Castor
        A single castor design; its cant (and every field but rake and bank) is kept.
    rakes : array_like, rad
        Rakes of the map.
    banks : array_like, rad
        Banks of the map.

    Returns
    -------
    NeutralMap
        ``neutral_swivel[i, j]`` and ``height_change[i, j]`` for ``rakes[i]``, ``banks[j]``.
    """
    check_instance("design", design, Castor)
    if design.shape != ():
        raise ParameterError("neutral_map takes a single castor design (no arrays)")
    rakes = np.atleast_1d(check_array("rakes", rakes, "angle"))
    banks = np.atleast_1d(check_array("banks", banks, "angle"))
    if rakes.ndim != 1 or banks.ndim != 1:
        raise ParameterError("rakes and banks: give 1-D sequences of angles")
    ranges = design.replace(rake=rakes[:, None], bank=banks[None, :]).height_range()
    return NeutralMap(cant=float(design.cant), rake=rakes, bank=banks,
                      neutral_swivel=np.broadcast_to(ranges.neutral_swivel, (rakes.size, banks.size)).copy(),
                      height_change=np.broadcast_to(ranges.peak_to_peak, (rakes.size, banks.size)).copy())


def mirror_vehicle(vehicle: Vehicle) -> Vehicle:
    """The vehicle reflected in its b1-b3 plane (y -> -y): a push from the other side.

    Mount points, handles and the center of mass change the sign of y; each castor's cant, bank
    and lateral trail change sign (rake, trail and the rest are kept): the reflected castor is the
    mirror image of the original, at swivel ``-swivel``.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.

    Returns
    -------
    Vehicle
        Its mirror image (same name).
    """
    check_instance("vehicle", vehicle, Vehicle)
    mounts = tuple(replace(m, y=-np.asarray(m.y) if np.ndim(m.y) else -float(m.y),
                           castor=m.castor.replace(cant=-np.asarray(m.castor.cant), bank=-np.asarray(m.castor.bank),
                                                   lateral_trail=-np.asarray(m.castor.lateral_trail)))
                   for m in vehicle.castors)
    handles = tuple(Handle(h.name, h.x, -h.y, h.z) for h in vehicle.handles)
    x, y, z = vehicle.center_of_mass
    return replace(vehicle, castors=mounts, handles=handles, center_of_mass=(x, -y, z))


# ---------------------------------------------------------------------- limits and the profile
@dataclass(frozen=True)
class StartupLimits:
    """Limits a start-up-aware design must keep (None: no limit). Plausible defaults, not a standard.

    Parameters
    ----------
    max_height_change : float or None, m
        Largest peak-to-peak height change of D over a turn of the fork (default 0.015: 15 mm,
        one and a half times the reference castor's at cant 0.1).
    max_turn_free_moment : float or None, N m
        Largest magnitude of the free moment in the profile's turns (default 2.5).
    max_slope_free_moment : float or None, N m
        Largest magnitude of the free moment in the profile's straight maneuvers on slopes (default
        5; on a grade the push changes by the weight's component, whatever the castor).
    max_bending_moment : float or None, N m
        Largest swivel-bearing bending moment over a turn of the fork under the castor's largest
        steady load in the profile (default 10).
    max_axial_load : float or None, N
        Largest wheel-bearing axial load in the same states (default 30).
    """

    max_height_change: float | None = 0.015
    max_turn_free_moment: float | None = 2.5
    max_slope_free_moment: float | None = 5.0
    max_bending_moment: float | None = 10.0
    max_axial_load: float | None = 30.0

    def __post_init__(self):
        for name in _LIMIT_NAMES:
            value = getattr(self, name)
            if value is not None:
                value = check_array(name, value, "positive")
                if np.ndim(value):
                    raise ParameterError(f"{name}: a limit is a single value, got shape {np.shape(value)}")
                object.__setattr__(self, name, float(value))


#: the fields of StartupLimits, the quantity each bounds and its unit
_LIMIT_NAMES = ("max_height_change", "max_turn_free_moment", "max_slope_free_moment", "max_bending_moment",
                "max_axial_load")
_LIMIT_TEXT = {"max_height_change": ("height change of D", "m", "length"),
               "max_turn_free_moment": ("free moment in turns", "N m", "moment"),
               "max_slope_free_moment": ("free moment on slopes", "N m", "moment"),
               "max_bending_moment": ("swivel-bearing bending moment", "N m", "moment"),
               "max_axial_load": ("wheel-bearing axial load", "N", "force")}


@dataclass(frozen=True)
class StartupProfile:
    """A use profile with start-ups: what a start-up-aware design weighs and the limits it keeps.

    Parameters
    ----------
    maneuvers : tuple of Maneuver
        Steady maneuvers; each one's weight weighs its squared free moment (as in
        :func:`~castorlab.vehicle.cant_design.design_for_profile`).
    startups : tuple of StartUp
        Start-ups; each one's weight weighs its squared ``metric / scale``.
    limits : StartupLimits
        The limits of the design.
    """

    maneuvers: tuple = DEFAULT_PROFILE
    startups: tuple = DEFAULT_STARTUPS
    limits: StartupLimits = field(default_factory=StartupLimits)

    def __post_init__(self):
        maneuvers, startups = tuple(self.maneuvers), tuple(self.startups)
        if not all(isinstance(m, Maneuver) for m in maneuvers):
            raise ParameterTypeError("maneuvers: give Maneuver objects")
        if not all(isinstance(s, StartUp) for s in startups):
            raise ParameterTypeError("startups: give StartUp objects")
        if not startups:
            raise ParameterError("startups: a start-up-aware design needs at least one StartUp")
        if len(startups) > MAX_STARTUPS:
            raise ParameterError(f"startups: {len(startups)} start-ups given; at most {MAX_STARTUPS} (MAX_STARTUPS, "
                                 "docs/limits.md): every candidate design simulates each of them")
        check_instance("limits", self.limits, StartupLimits)
        for m in maneuvers:
            if any(np.ndim(getattr(m, k)) for k in ("turn_radius", "speed", "grade", "cross_slope", "weight")):
                raise ParameterError(f"maneuver {m.label!r}: a profile takes single values, not arrays")
        total = sum(float(m.weight) for m in maneuvers) + sum(s.weight for s in startups)
        if total <= 0:
            raise ParameterError("profile: the weights of the maneuvers and start-ups sum to zero")
        object.__setattr__(self, "maneuvers", maneuvers)
        object.__setattr__(self, "startups", startups)


#: the default profile of the start-up-aware design: the everyday maneuvers, the uncorrected start-up
#: from rest and the default limits
DEFAULT_STARTUP_PROFILE = StartupProfile()

_STARTUP_KINDS = {"speed": "speed", "grade": "angle", "cross_slope": "angle", "distance": "length",
                  "weight": "dimensionless", "heading_gain": None, "heading_damping": "damping"}


def read_startup_profile(path) -> StartupProfile:
    """Read a start-up profile: ``[[maneuver]]``, ``[[startup]]`` and ``[limits]`` tables in TOML.

    ``[[maneuver]]`` tables are read as :func:`~castorlab.vehicle.steady.read_profile` reads
    them (none: :data:`~castorlab.vehicle.steady.DEFAULT_PROFILE`). ``[[startup]]`` keys: ``name``,
    ``caregiver``, ``start`` (``"neutral"``, ``"worst"`` or an angle such as ``"90deg"``),
    ``speed``, ``grade``, ``cross_slope`` (``"2%"`` is a slope ratio), ``distance``, ``metric``,
    ``scale`` (in the metric's SI unit), ``weight``, ``heading_gain`` (N m/rad),
    ``heading_damping``; none: :data:`DEFAULT_STARTUPS`. ``[limits]`` keys are the fields of
    :class:`StartupLimits` (a value, or ``"none"`` for no limit). Unknown keys are errors naming
    the file.

    Parameters
    ----------
    path : path-like
        The TOML file.

    Returns
    -------
    StartupProfile
        The maneuvers, start-ups and limits.
    """
    from .._toml import expect_string, expect_table, expect_tables, read_toml
    from ..units import parse_quantity
    from .steady import read_maneuver_tables

    data = read_toml(path)
    reject_unknown(data, ("maneuver", "startup", "limits"), f"{path}")
    maneuvers = read_maneuver_tables(data["maneuver"], path) if "maneuver" in data else DEFAULT_PROFILE
    startups = []
    tables = expect_tables(data.get("startup", []), f"{path}: startup")
    if len(tables) > MAX_STARTUPS:
        raise ParameterError(f"{path}: {len(tables)} [[startup]] tables; at most {MAX_STARTUPS} (MAX_STARTUPS, "
                             "docs/limits.md): every candidate design simulates each of them")
    for i, table in enumerate(tables):
        where = f"{path}: [[startup]] #{i + 1}"
        reject_unknown(table, ("name", "caregiver", "start", "metric", "scale", *_STARTUP_KINDS), where)
        values = {}
        for key, value in table.items():
            if key in ("name", "caregiver", "metric"):
                values[key] = expect_string(value, f"{where} {key}")
            elif key == "start":
                values[key] = value if value in ("neutral", "worst") else parse_quantity(value, "angle", f"{where} start")
            elif key == "scale":
                metric = table.get("metric", "heading_excursion")
                kind = {"rad": "angle", "m": "length", "N m": "moment", "s": "time"}.get(
                    METRICS.get(metric, ("1",))[0], "dimensionless")
                values[key] = parse_quantity(value, kind, f"{where} scale")
            elif key in ("grade", "cross_slope") and isinstance(value, str) and value.strip().endswith("%"):
                values[key] = math.atan(parse_quantity(value, "dimensionless", f"{where} {key}"))
            elif key == "heading_gain":
                values[key] = parse_quantity(value, "dimensionless", f"{where} heading_gain")
            else:
                values[key] = parse_quantity(value, _STARTUP_KINDS[key], f"{where} {key}")
        try:
            startups.append(StartUp(**values))
        except (ParameterError, ParameterTypeError) as error:
            raise ParameterError(f"{where}: {error}") from None
    limits = {}
    if "limits" in data:
        table = expect_table(data["limits"], f"{path}: [limits]")
        reject_unknown(table, _LIMIT_NAMES, f"{path}: [limits]")
        for key, value in table.items():
            limits[key] = None if value == "none" else parse_quantity(value, _LIMIT_TEXT[key][2],
                                                                         f"{path}: [limits] {key}")
    try:
        return StartupProfile(maneuvers=maneuvers, startups=tuple(startups) or DEFAULT_STARTUPS,
                              limits=StartupLimits(**limits))
    except (ParameterError, ParameterTypeError) as error:
        raise ParameterError(f"{path}: {error}") from None


# ---------------------------------------------------------------------- the design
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
        Each limit's quantity at the design (SI units), keyed by the :class:`StartupLimits` field.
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


class _Problem:
    """The start-up-aware design of one castor: cheap screens of candidate designs, and their start-ups."""

    def __init__(self, vehicle, profile, handle, index, variables, bounds, cant_bounds):
        self.vehicle, self.profile, self.handle, self.index = vehicle, profile, handle, index
        self.variables, self.bounds, self.cant_bounds = variables, bounds, cant_bounds
        self.castor = vehicle.castors[index].castor
        self.weights = np.array([float(m.weight) for m in profile.maneuvers] + [s.weight for s in profile.startups])
        self.total = float(self.weights.sum())
        self.cache = {}          # point -> (costs per start-up, metrics)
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
                return solve_steady(self.designs(safe, np.where(broken, float(np.asarray(self.castor.cant)), cant)),
                                    maneuver, handle=self.handle, on_undefined="nan")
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
        moments, loads, lifted = [], np.zeros(n), np.zeros(n, dtype=bool)
        turn, slope = np.zeros(n), np.zeros(n)
        for maneuver in self.profile.maneuvers:
            state = self.steady(points, cant_or_own, maneuver, broken)
            moment = np.broadcast_to(np.where(state.undefined, np.nan, state.balance.free_moment), (n,))
            normal = np.broadcast_to(state.normal, (state.normal.shape[0], n))
            lifted |= np.broadcast_to(state.undefined, (n,)) | np.any(
                normal < LIFT_MARGIN * np.abs(normal).sum(axis=0), axis=0)
            loads = np.maximum(loads, normal[2 + self.index])
            moments.append(moment)
            if np.isfinite(float(maneuver.turn_radius)):
                turn = np.maximum(turn, np.abs(moment))
            elif float(maneuver.grade) or float(maneuver.cross_slope):
                slope = np.maximum(slope, np.abs(moment))
        found &= ~broken
        lifted |= broken
        trailing = np.broadcast_to(self.steady(points, cant_or_own, STRAIGHT, broken).swivels[self.index], (n,))
        vehicle = self.designs(np.where(broken[:, None], self.origin, points),
                               np.where(broken, float(np.asarray(self.castor.cant)), cant_or_own))
        castor = vehicle.castors[self.index].castor
        ranges = castor.height_range()
        moments = np.array(moments).reshape(len(self.profile.maneuvers), n)
        circle = np.linspace(-math.pi, math.pi, 73)[:, None]
        fr = float(np.asarray(self.vehicle.castors[self.index].rolling_resistance))
        bearing = castor.loads(circle, np.maximum(loads, 1e-9), fr, on_undefined="nan")
        values = {"max_height_change": np.broadcast_to(ranges.peak_to_peak, (n,)),
                  "max_turn_free_moment": turn, "max_slope_free_moment": slope,
                  "max_bending_moment": np.nanmax(bearing.swivel_bending_moment, axis=0),
                  "max_axial_load": np.nanmax(np.abs(bearing.wheel_bearing_axial_load), axis=0)}
        feasible = found & ~lifted & np.all(np.isfinite(moments), axis=0)
        excess = np.zeros(n)
        for name in _LIMIT_NAMES:
            limit = getattr(self.profile.limits, name)
            if limit is not None:
                feasible &= values[name] <= limit
                excess = np.maximum(excess, values[name] / limit - 1.0)
        weights = self.weights[:len(self.profile.maneuvers), None]
        neutral = np.broadcast_to(ranges.neutral_swivel, (n,))
        return {"points": points, "cant": cant, "straight": straight, "neutral": neutral,
                "offset": np.abs(_angle(neutral - trailing)), "values": values, "feasible": feasible,
                "excess": np.where(found & ~lifted, excess, np.inf),
                "maneuver_cost": np.sum(weights * moments ** 2, axis=0), "free_moment": moments}

    # -------------------------------------------------------------- the start-ups
    def startups(self, points, cants) -> list:
        """Start-up costs (one row per point) and metrics, simulating only the points not seen before."""
        keys = [tuple(np.round(p, 12)) for p in points]
        todo = [k for k, key in enumerate(keys) if key not in self.cache]
        if todo:
            vehicles = [self.vehicle.with_castor(self.index, cant=float(cants[k]),
                                                 **{name: float(points[k][j]) for j, name in enumerate(self.variables)})
                        for k in todo]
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
        weights = self.weights[len(self.profile.maneuvers):]
        return math.sqrt((float(maneuver_cost) + float(np.sum(weights * costs ** 2))) / self.total)


def _check_variables(variables) -> tuple:
    if isinstance(variables, str):
        variables = (variables,)
    variables = tuple(variables)
    allowed = ("rake", "bank", "trail")
    if not variables or any(v not in allowed for v in variables) or len(set(variables)) != len(variables):
        raise ParameterError(f"variables = {variables!r} is not allowed; use one or more of {', '.join(allowed)}, "
                             "each once (the cant is always solved for zero straight-line free moment)")
    return tuple(v for v in allowed if v in variables)


def _variable_bounds(castor: Castor, variables, bounds) -> dict:
    bounds = dict(bounds or {})
    reject_unknown(bounds, variables, "bounds")
    out = {}
    for name in variables:
        low, high = bounds.get(name, DEFAULT_VARIABLE_BOUNDS[name] if name != "trail" else
                               tuple(f * float(castor.trail) for f in DEFAULT_VARIABLE_BOUNDS["trail"]))
        low, high = float(low), float(high)
        limit = (0.0, math.inf) if name == "trail" else (-math.pi / 2, math.pi / 2)
        if not (limit[0] <= low < high < limit[1]) or (name == "trail" and low <= 0):
            raise ParameterError(f"bounds[{name!r}] = {(low, high)!r} is not allowed; use (low, high) with "
                                 + ("0 < low < high (m)" if name == "trail" else "-pi/2 < low < high < pi/2 (rad)"))
        out[name] = (low, high)
    return out


def startup_design(vehicle: Vehicle, profile: StartupProfile = DEFAULT_STARTUP_PROFILE, *, handle="side-bar",
                   castor_index: int = 0, variables=("rake", "bank"), bounds=None,
                   cant_bounds=(-0.5, 0.5)) -> StartupDesign:
    """Rake and bank (and optionally trail) of one castor for starting from rest, cant for straight pushing.

    At every candidate the cant is solved for zero free moment in straight pushing (to 1e-9 N m
    and better), so the straight-line balance is a constraint, not a weight. The objective is the
    weighted mean of the squared free moments of the profile's maneuvers and the squared start-up
    terms (``metric / scale``); the design keeps the profile's limits. The search:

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
        Maneuvers, start-ups (with weights) and limits (default :data:`DEFAULT_STARTUP_PROFILE`).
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
    from .cant_design import _check_bounds, castor_indices, zero_moment_cant

    check_instance("vehicle", vehicle, Vehicle), check_instance("profile", profile, StartupProfile)
    if not isinstance(variables, (str, tuple, list)):
        raise ParameterTypeError(f"variables: expected a name or a sequence of names (rake, bank, trail), got "
                                 f"{type(variables).__name__} {variables!r}"[:200])
    if bounds is not None and not (isinstance(bounds, dict) and all(
            isinstance(pair, (tuple, list)) and len(pair) == 2
            and all(isinstance(v, numbers.Real) and not isinstance(v, bool) for v in pair) for pair in bounds.values())):
        raise ParameterTypeError(f"bounds: expected a dict of variable -> (low, high) numbers, got "
                                 f"{type(bounds).__name__} {bounds!r}"[:200])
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
    baseline_cant = zero_moment_cant(plain, handle=handle, castor_index=index, bounds=cant_bounds,
                                     on_undefined="nan")
    if not baseline_cant.found:
        raise ParameterError(f"no cant within cant_bounds {cant_bounds} zeroes the straight-line free moment of "
                             "this vehicle with rake and bank 0; widen cant_bounds")
    origin = np.array([[{"rake": 0.0, "bank": 0.0, "trail": float(castor.trail)}[v] for v in variables]])
    base = problem.screen(origin)

    # 1. the screen
    count = _SCREEN_POINTS[len(variables)]
    axes = [np.linspace(*limits[v], count) for v in variables]
    grid = np.stack([a.ravel() for a in np.meshgrid(*axes, indexing="ij")], axis=-1)
    screen = problem.screen(grid)
    feasible = np.flatnonzero(screen["feasible"])
    if feasible.size == 0:
        worst = int(np.argmin(screen["excess"]))
        values = {name: float(screen["values"][name][worst]) for name in _LIMIT_NAMES}
        over = [f"{_LIMIT_TEXT[n][0]} {values[n]:.4g} {_LIMIT_TEXT[n][1]} > {getattr(profile.limits, n):.4g}"
                for n in _LIMIT_NAMES if getattr(profile.limits, n) is not None and values[n] > getattr(profile.limits, n)]
        raise ParameterError("no design within the bounds keeps the limits; the closest has "
                             + ("; ".join(over) or "a wheel lifting off in a maneuver") + ": relax the limits")

    samples = {}        # point key -> (features: 1, neutral offset from trailing, height change; start-up costs)

    def features(found: dict, rows) -> np.ndarray:
        return np.stack([np.ones(len(rows)), found["offset"][rows],
                         found["values"]["max_height_change"][rows] / 0.01], axis=-1)

    def simulate(found: dict, rows) -> list:
        """True objective of the screened candidates ``rows`` of ``found`` (their start-ups simulated)."""
        results = problem.startups(found["points"][rows], found["cant"][rows])
        for row, x, (costs, _metrics) in zip(rows, features(found, rows), results):
            samples[tuple(np.round(found["points"][row], 12))] = (x, costs)
        return [problem.objective(found["maneuver_cost"][row], costs) for row, (costs, _m) in zip(rows, results)]

    def estimate(found: dict, rows) -> np.ndarray:
        """Objective of candidates estimated from the simulated ones: each start-up cost fitted as a
        linear function of the neutral orientation's offset from trailing and the height change of D
        (the swing falls as the neutral orientation approaches trailing and as the height change grows)."""
        xs = np.array([x for x, _c in samples.values()])
        ys = np.array([c for _x, c in samples.values()])
        coefficients = np.linalg.lstsq(xs, ys, rcond=None)[0]
        costs = np.maximum(features(found, rows) @ coefficients, 0.0).T
        weights = problem.weights[len(profile.maneuvers):, None]
        return np.sqrt((found["maneuver_cost"][rows] + np.sum(weights * costs ** 2, axis=0)) / problem.total)

    # 2. the cant-only design and three candidates spread over the features of the fit (farthest
    #    points, scaled to the feasible range), then the two best estimated ones
    simulate(base, [0])
    spread = features(screen, feasible)[:, 1:]
    scale = np.maximum(np.ptp(spread, axis=0), 1e-12)
    chosen = [features(base, [0])[0, 1:]]
    first = []
    for _pick in range(3):
        distance = np.min([np.linalg.norm((spread - c) / scale, axis=1) for c in chosen], axis=0)
        k = int(np.argmax(distance))
        if distance[k] <= 0:
            break
        first.append(int(feasible[k]))
        chosen.append(spread[k])
    scores = dict(zip(first, simulate(screen, first)))
    guess = estimate(screen, feasible)
    second = [int(k) for k in feasible[np.argsort(guess, kind="stable")] if int(k) not in scores][:2]
    scores.update(zip(second, simulate(screen, second)))
    best_row = min(scores, key=lambda k: (scores[k], k))
    best_point, best_score = screen["points"][best_row].copy(), scores[best_row]

    # 3. compass search within the limits: of the moves that keep them, the two best estimated are simulated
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
        ok = np.flatnonzero(trial["feasible"]) if moves else np.array([], dtype=int)
        if ok.size:
            picks = [int(j) for j in ok[np.argsort(estimate(trial, ok), kind="stable")][:2]]
            for j, score in zip(picks, simulate(trial, picks)):
                if score < best_score - 1e-12:
                    best_point, best_score, improved = trial["points"][j].copy(), score, True
        if not improved:
            steps = steps / 2

    # the design, its cant polished to the straight-line zero, and the cant-only design in the same terms
    final = problem.screen(best_point[None, :])
    values = {name: float(final["values"][name][0]) for name in _LIMIT_NAMES}
    designed = vehicle.with_castor(index, cant=float(final["cant"][0]),
                                   **{name: float(best_point[k]) for k, name in enumerate(variables)})
    straight = float(steady_state(designed, STRAIGHT, handle=handle).free_moment)
    (costs, metrics), = problem.startups(best_point[None, :], final["cant"])
    base_costs, base_metrics = problem.startups(origin, base["cant"])[0]
    for startup, metric, metric0 in zip(profile.startups, metrics, base_metrics):
        if startup.weight > 0 and startup.metric in ("trailing_distance", "trailing_time") and not (
                np.isfinite(getattr(metric, startup.metric)) or np.isfinite(getattr(metric0, startup.metric))):
            raise UndefinedStateError(
                f"startup_design: in start-up {startup.label!r} the castor does not trail within the window "
                f"({metric.distance:g} m) for the cant-only design nor for the design found, so its "
                f"{startup.metric} cannot rank the candidates: lengthen the start-up's distance or duration")
    base_values = {name: float(base["values"][name][0]) for name in _LIMIT_NAMES}
    cant_only = {"cant": float(base["cant"][0]), "neutral_swivel": float(base["neutral"][0]),
                 "height_change": base_values["max_height_change"], "free_moment": base["free_moment"][:, 0].copy(),
                 "metrics": base_metrics, "objective": problem.objective(base["maneuver_cost"][0], base_costs),
                 "limit_values": base_values}
    binding = tuple(name for name in _LIMIT_NAMES if getattr(profile.limits, name) is not None
                    and values[name] >= 0.98 * getattr(profile.limits, name))
    mount = designed.castors[index].castor
    result = dict(castor_index=index, variables=variables, cant=float(final["cant"][0]), rake=float(mount.rake),
                  bank=float(mount.bank), trail=float(mount.trail), straight_free_moment=straight,
                  neutral_swivel=float(final["neutral"][0]), height_change=values["max_height_change"],
                  free_moment=final["free_moment"][:, 0].copy(), metrics=metrics,
                  objective=problem.objective(final["maneuver_cost"][0], costs), limit_values=values,
                  binding=binding, cant_only=cant_only, maneuvers=tuple(m.label for m in profile.maneuvers),
                  startups=profile.startups, limits=profile.limits, designed=designed,
                  simulations=problem.simulations)
    for which, objective in (("the design found", result["objective"]), ("the cant-only design", cant_only["objective"])):
        if not math.isfinite(objective):   # a design ranked by a NaN or infinite objective is no design
            raise ParameterError(f"startup_design: the objective of {which} is {objective!r}, so no design can be "
                                 "ranked; the profile's weights and start-up scales overflow (see docs/limits.md)")
    return StartupDesign(**result, explanation=_explain(result, castor))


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
        return (f"Within these limits the cant-only design is the best: cant {base['cant']:.4g} rad, the castor rests "
                f"at {_degrees(base['neutral_swivel'])}; rake and bank would buy no better start-up.")
    first = result["startups"][0]
    before, after = getattr(base["metrics"][0], first.metric), getattr(result["metrics"][0], first.metric)
    what = {"heading_excursion": "the start-up swing", "heading_change": "the heading change at start-up",
            "lateral_offset": "the sideways drift at start-up",
            "peak_free_moment": "the peak free moment at start-up",
            "free_moment_impulse": "the free-moment impulse at start-up",
            "trailing_distance": "the distance until the castor trails",
            "trailing_time": "the time until the castor trails",
            "extra_work": "the extra work of the start-up"}[first.metric]
    text = (f"{' and '.join(changed)} (cant re-zeroed for straight pushing: {result['cant']:.4g} rad, was "
            f"{base['cant']:.4g} rad) {'moves' if len(changed) == 1 else 'move'} the rest position from {_degrees(base['neutral_swivel'])} to "
            f"{_degrees(result['neutral_swivel'])}; {what} ({first.caregiver} caregiver, first "
            f"{first.distance:g} m) falls from {_metric_text(first.metric, before)} to "
            f"{_metric_text(first.metric, after)}; D now rises and falls {1000 * result['height_change']:.1f} mm "
            f"(was {1000 * base['height_change']:.1f} mm)")
    turn, turn0 = result["limit_values"]["max_turn_free_moment"], base["limit_values"]["max_turn_free_moment"]
    if turn or turn0:
        text += f"; in turns the caregiver holds up to {turn:.2f} N m (was {turn0:.2f} N m)"
    text += "."
    if result["binding"]:
        held = ", ".join(f"{_LIMIT_TEXT[n][0]} ({_limit_value(n, getattr(result['limits'], n))})"
                         for n in result["binding"])
        text += f" The limit on the {held} holds it back: relax it to turn the castor further toward trailing."
    return text


def _limit_value(name: str, value: float) -> str:
    unit = _LIMIT_TEXT[name][1]
    return f"{1000 * value:.3g} mm" if unit == "m" else f"{value:.3g} {unit}"
