"""The design answer: one object that every front end renders and none recomputes.

:func:`design_answer` designs the one cant of the chosen castors that zeroes the caregiver's free
moment in straight pushing at the handle (:func:`~castorlab.vehicle.cant_design.zero_moment_cant`)
and gathers what a designer reads off it in a :class:`DesignAnswer`: the cants, the sentence, the
push force, the twist (free moment) with the design and with vertical axes, every wheel's load and
every castor's swivel. :func:`answer_for` gives the same for cants designed otherwise (a use
profile). :func:`maneuver_table` is the answer in other maneuvers (the table of turns and slopes),
:func:`design_chart_answer` the design chart with this chair on it.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from .._results import ResultMixin
from ..errors import ParameterError
from ..vehicle.cant_design import DEFAULT_BOUNDS, DesignChart
from ..vehicle.maneuver import STRAIGHT, Maneuver
from .maneuvers import TABLE
from .request import Chair
from .words import number_text, tilt_sentence

if TYPE_CHECKING:
    from ..vehicle.model import Vehicle

__all__ = [
    "DesignAnswer",
    "ManeuverTable",
    "ChartAnswer",
    "NoDesignError",
    "design_answer",
    "answer_for",
    "design_sentence",
    "wheel_names",
    "maneuver_table",
    "design_chart_answer",
    "CHART_OFFSETS",
    "CHART_LOAD_FRACTIONS",
    "NOISE",
]

#: m: push-bar offsets of the design chart, toward the caregiver
CHART_OFFSETS = np.linspace(0.05, 0.6, 50)
#: the designed castors' share of the load at rest, the lines of the design chart
CHART_LOAD_FRACTIONS = np.linspace(0.05, 0.5, 10)
#: SI: a free moment (N m) or force below this is rounding noise, said as 0 in words
NOISE = 1e-9


class NoDesignError(ParameterError):
    """No cant within the bounds makes the free moment zero: the chair has no design to show."""


def wheel_names(vehicle) -> tuple:
    """The names of a vehicle's wheels, in the order of a steady state's normal forces.

    Parameters
    ----------
    vehicle : castorlab.vehicle.model.Vehicle
        The vehicle.

    Returns
    -------
    tuple of str
        ``"rear left wheel"``, ``"rear right wheel"``, then each castor (``"front castor"``, its
        index ``"castor 1"`` if unnamed).
    """

    def castor(index, name):
        return f"castor {index}" if not name else name if "castor" in name else f"{name} castor"

    return ("rear left wheel", "rear right wheel", *(castor(i, m.name) for i, m in enumerate(vehicle.castors)))


def design_sentence(chair: Chair, cant, rake=0.0) -> str:
    """The design in one sentence, naming the castors when not all of them are tilted.

    Parameters
    ----------
    chair : Chair
        The chair (its handle and chosen castors).
    cant : float, rad
        The cant of the chosen castors (positive tilts the top of the axis to the right).
    rake : float, rad, optional
        Their rake, said when nonzero.

    Returns
    -------
    str
        :func:`~castorlab.study.words.tilt_sentence` for the chosen castors, led by ``"Castor 1
        (right): "`` when the vehicle has castors besides them.
    """
    indices = chair.castor_index
    sentence = tilt_sentence(
        float(cant),
        float(rake),
        handle_y=float(np.mean(chair.handle.y)),
        handle_name=chair.handle.name,
        castors=len(indices),
    )
    if len(indices) == len(chair.vehicle.castors):
        return sentence
    mounts = chair.vehicle.castors
    which = " and ".join(f"{i} ({mounts[i].name})" if mounts[i].name else str(i) for i in indices)
    return f"Castor{'s' if len(indices) > 1 else ''} {which}: {sentence[0].lower()}{sentence[1:]}"


@dataclass(frozen=True, eq=False, repr=False)
class DesignAnswer(ResultMixin):
    """The design of a chair and what it does, pushed at its handle.

    Parameters
    ----------
    chair : Chair
        The chair as requested (its castors as given).
    cants : tuple of float, rad
        The designed cant of each chosen castor (``chair.castor_index``), positive tilting the top
        of the axis to the right.
    rakes : tuple of float, rad
        Their rake (the castor's own unless designed).
    maneuver : castorlab.vehicle.maneuver.Maneuver
        The maneuver of the numbers below (straight at 0.83 m/s).
    sentence : str
        The design in words (:func:`design_sentence`).
    push_force, push_force_vertical : float, N
        The push force with the design, and with the chosen castors vertical (no cant, no rake).
    twist, twist_vertical : float, N m
        The free moment the caregiver adds (positive counter-clockwise seen from above), with the
        design (about zero for a straight design) and with vertical axes.
    wheels : tuple of str
        Every wheel's name (:func:`wheel_names`).
    wheel_loads, wheel_loads_vertical : tuple of float, N
        Every wheel's normal force pushed in the maneuver, with the design and with vertical axes.
    wheel_loads_at_rest : tuple of float, N
        Every wheel's normal force at rest (speed 0) with the castors as given: what a scale shows.
    swivel : tuple of float, rad
        Every castor's steady swivel angle with the design.
    pitch, roll : float, rad
        The chassis' pitch and roll with the design (the castors' heights tilt it), which the
        castors' loads see.
    designed, vertical : castorlab.vehicle.model.Vehicle
        The chair with the chosen castors at the design, and vertical.

    Attributes
    ----------
    cant : float, rad
        The cant of the first chosen castor (all chosen castors share it in a straight design).
    castor_index : tuple of int
        The chosen castors.
    load_fraction : float
        The chosen castors' share of the load at rest (dimensionless, 0 to 1): where the chair
        sits on its design chart.
    effect : str
        What the design does for the caregiver, in one sentence.
    """

    chair: Chair
    cants: tuple
    rakes: tuple
    maneuver: Maneuver
    sentence: str
    push_force: float
    twist: float
    push_force_vertical: float
    twist_vertical: float
    wheels: tuple
    wheel_loads: tuple
    wheel_loads_vertical: tuple
    wheel_loads_at_rest: tuple
    swivel: tuple
    pitch: float
    roll: float
    designed: Vehicle
    vertical: Vehicle

    @property
    def cant(self) -> float:
        """The cant of the first chosen castor, rad."""
        return self.cants[0]

    @property
    def castor_index(self) -> tuple:
        """The chosen castors."""
        return self.chair.castor_index

    @property
    def load_fraction(self) -> float:
        """The chosen castors' share of the load at rest (dimensionless)."""
        rest = np.asarray(self.wheel_loads_at_rest)
        return float(sum(rest[2 + i] for i in self.castor_index) / np.sum(rest))

    @property
    def effect(self) -> str:
        """The push and the twist with the design and with a vertical axis, in words."""

        def said(value, unit):
            return f"{number_text(0.0 if abs(value) < NOISE else value, 3)} {unit}"

        where = self.chair.handle.name.replace("-", " ")
        axis = "a vertical swivel axis" if len(self.castor_index) == 1 else "vertical swivel axes"
        return (
            f"With it the caregiver at the {where} pushes {said(self.push_force, 'N')} ({self.maneuver.label}) "
            f"and holds a twist of {said(abs(self.twist), 'N m')}; with {axis} the twist is "
            f"{said(abs(self.twist_vertical), 'N m')}."
        )

    def summary(self) -> dict:
        """The answer's numbers as plain values (what the app and the JSON outputs carry).

        Returns
        -------
        dict
            ``castor_index`` (list of int), ``cants`` and ``rakes`` (rad), ``cant`` (rad),
            ``sentence``, ``effect``, ``push_force``, ``push_force_vertical`` (N), ``twist``,
            ``twist_vertical`` (N m), ``wheels`` (names), ``wheel_loads``,
            ``wheel_loads_vertical``, ``wheel_loads_at_rest`` (N), ``swivel`` (rad),
            ``load_fraction`` (dimensionless), ``handle`` (name) and ``handle_position`` (m).
        """
        handle = self.chair.handle
        return {
            "castor_index": list(self.castor_index),
            "cants": list(self.cants),
            "rakes": list(self.rakes),
            "cant": self.cant,
            "sentence": self.sentence,
            "effect": self.effect,
            "push_force": self.push_force,
            "push_force_vertical": self.push_force_vertical,
            "twist": self.twist,
            "twist_vertical": self.twist_vertical,
            "wheels": list(self.wheels),
            "wheel_loads": list(self.wheel_loads),
            "wheel_loads_vertical": list(self.wheel_loads_vertical),
            "wheel_loads_at_rest": list(self.wheel_loads_at_rest),
            "swivel": list(self.swivel),
            "load_fraction": self.load_fraction,
            "handle": handle.name,
            "handle_position": [float(handle.x), float(handle.y), float(handle.z)],
        }


def _with(vehicle, indices, cants, rakes):
    for index, cant, rake in zip(indices, cants, rakes):
        vehicle = vehicle.with_castor(index, cant=float(cant), rake=float(rake))
    return vehicle


def answer_for(chair: Chair, cants, rakes=None, maneuver: Maneuver = STRAIGHT) -> DesignAnswer:
    """The answer for given cants (and rakes) of the chosen castors: what they do, pushed in ``maneuver``.

    Parameters
    ----------
    chair : Chair
        The chair.
    cants : float or sequence of float, rad
        One cant for all chosen castors, or one each.
    rakes : float or sequence of float, rad, optional
        Their designed rakes, said in the sentence (default: each castor's own, not said).
    maneuver : castorlab.vehicle.maneuver.Maneuver, optional
        Default: straight at 0.83 m/s.

    Returns
    -------
    DesignAnswer
        The numbers of the designed and the vertical-axis chair.
    """
    from ..vehicle.steady import steady_state

    indices = chair.castor_index
    cants = tuple(float(c) for c in np.broadcast_to(np.asarray(cants, dtype=float), (len(indices),)))
    designed_rake = rakes is not None
    rakes = (
        tuple(float(chair.vehicle.castors[i].castor.rake) for i in indices)
        if rakes is None
        else tuple(float(r) for r in np.broadcast_to(np.asarray(rakes, dtype=float), (len(indices),)))
    )
    designed = _with(chair.vehicle, indices, cants, rakes)
    vertical = _with(chair.vehicle, indices, (0.0,) * len(indices), (0.0,) * len(indices))
    state = steady_state(designed, maneuver, handle=chair.handle)
    upright = steady_state(vertical, maneuver, handle=chair.handle)
    rest = steady_state(chair.vehicle, replace(STRAIGHT, speed=0.0), handle=chair.handle)
    same = len(set(cants)) == 1 and len(set(rakes)) == 1
    said = rakes if designed_rake else (0.0,) * len(indices)  # a rake is said only when designed
    sentence = (
        design_sentence(chair, cants[0], said[0])
        if same
        else " ".join(
            design_sentence(Chair(chair.vehicle, chair.handle, (i,), chair.source), c, r)
            for i, c, r in zip(indices, cants, said)
        )
    )
    floats = lambda values: tuple(float(v) for v in np.asarray(values).ravel())  # noqa: E731
    return DesignAnswer(
        chair=chair,
        cants=cants,
        rakes=rakes,
        maneuver=maneuver,
        sentence=sentence,
        push_force=float(state.push_force),
        twist=float(state.free_moment),
        push_force_vertical=float(upright.push_force),
        twist_vertical=float(upright.free_moment),
        wheels=wheel_names(chair.vehicle),
        wheel_loads=floats(state.normal_force),
        wheel_loads_vertical=floats(upright.normal_force),
        wheel_loads_at_rest=floats(rest.normal_force),
        swivel=floats(state.swivel),
        pitch=float(state.pitch),
        roll=float(state.roll),
        designed=designed,
        vertical=vertical,
    )


def design_answer(chair: Chair, *, bounds=DEFAULT_BOUNDS, maneuver: Maneuver = STRAIGHT) -> DesignAnswer:
    """The cant of the chosen castors that zeroes the free moment at the handle, and what it does.

    Parameters
    ----------
    chair : Chair
        The chair, its handle and the chosen castors (all at one cant).
    bounds : (float, float), rad, optional
        Search interval of the cant (default (-0.5, 0.5)).
    maneuver : castorlab.vehicle.maneuver.Maneuver, optional
        The maneuver designed for (default straight at 0.83 m/s).

    Returns
    -------
    DesignAnswer
        The design; a :class:`NoDesignError` when no cant within ``bounds`` zeroes the free moment.
    """
    from ..vehicle.cant_design import zero_moment_cant

    design = zero_moment_cant(
        chair.vehicle, maneuver, handle=chair.handle, castor_index=chair.castor_index, bounds=bounds
    )
    if not bool(design.found):
        low, high = (float(b) for b in bounds)
        raise NoDesignError(
            f"no cant within ({low:g}, {high:g}) rad makes the free moment zero at handle "
            f"{chair.handle.name} (y = {float(chair.handle.y):.3g} m); move the handle or the center "
            "of mass, or widen the bounds"
        )
    return answer_for(chair, float(design.cant), None, maneuver)


@dataclass(frozen=True, eq=False, repr=False)
class ManeuverTable(ResultMixin):
    """The design in several maneuvers, beside vertical axes.

    Parameters
    ----------
    maneuver : tuple of str
        The maneuvers' labels.
    weight : ndarray (n,)
        Their weights in a use profile (dimensionless).
    push_force, push_force_vertical : ndarray (n,), N
        Push force with the design and with vertical axes (NaN where undefined).
    free_moment, free_moment_vertical : ndarray (n,), N m
        Free moment the caregiver adds, with the design and with vertical axes.
    normal_force : ndarray (n, n_wheels), N
        Every wheel's normal force with the design (rear left, rear right, then the castors).
    swivel : ndarray (n, n_castors), rad
        Every castor's steady swivel with the design.
    """

    maneuver: tuple
    weight: np.ndarray
    push_force: np.ndarray
    push_force_vertical: np.ndarray
    free_moment: np.ndarray
    free_moment_vertical: np.ndarray
    normal_force: np.ndarray
    swivel: np.ndarray


def _states(vehicle, maneuvers, handle, on_undefined):
    from ..vehicle.steady import steady_state

    directions = {m.direction for m in maneuvers}
    if len(directions) == 1 and all(
        np.ndim(getattr(m, k)) == 0 for m in maneuvers for k in ("turn_radius", "speed", "grade", "cross_slope")
    ):
        # one vectorized call for the whole table
        batch = Maneuver(
            **{
                k: np.array([float(getattr(m, k)) for m in maneuvers])
                for k in ("turn_radius", "speed", "grade", "cross_slope")
            },
            direction=directions.pop(),
        )
        state = steady_state(vehicle, batch, handle=handle, on_undefined=on_undefined)
        return state.push_force, state.free_moment, state.normal_force, state.swivel
    states = [steady_state(vehicle, m, handle=handle, on_undefined=on_undefined) for m in maneuvers]
    return tuple(
        np.array([np.asarray(getattr(s, k), dtype=float) for s in states])
        for k in ("push_force", "free_moment", "normal_force", "swivel")
    )


def maneuver_table(answer: DesignAnswer, maneuvers=TABLE, *, on_undefined: str = "nan") -> ManeuverTable:
    """The answer's design and vertical axes in each of ``maneuvers``.

    Parameters
    ----------
    answer : DesignAnswer
        The design.
    maneuvers : sequence of castorlab.vehicle.maneuver.Maneuver, optional
        Default :data:`castorlab.study.maneuvers.TABLE` (straight, 2 m turns, 2 % slopes).
    on_undefined : {'nan', 'raise'}, optional
        A maneuver in which a wheel lifts off or a castor has no steady state: NaN (default) or raise.

    Returns
    -------
    ManeuverTable
        One entry per maneuver.
    """
    maneuvers = tuple(maneuvers)
    handle = answer.chair.handle
    push, moment, normal, swivel = _states(answer.designed, maneuvers, handle, on_undefined)
    push0, moment0, _normal, _swivel = _states(answer.vertical, maneuvers, handle, on_undefined)
    return ManeuverTable(
        maneuver=tuple(m.label for m in maneuvers),
        weight=np.array([float(m.weight) for m in maneuvers]),
        push_force=np.asarray(push, dtype=float),
        push_force_vertical=np.asarray(push0, dtype=float),
        free_moment=np.asarray(moment, dtype=float),
        free_moment_vertical=np.asarray(moment0, dtype=float),
        normal_force=np.asarray(normal, dtype=float).reshape(len(maneuvers), -1),
        swivel=np.asarray(swivel, dtype=float).reshape(len(maneuvers), -1),
    )


@dataclass(frozen=True, eq=False, repr=False)
class ChartAnswer(ResultMixin):
    """The design chart with this chair on it.

    Parameters
    ----------
    chart : castorlab.vehicle.cant_design.DesignChart
        Cant for zero free moment (rad) against push-bar offset toward the caregiver (m) and the
        chosen castors' share of the load at rest.
    side : str
        The caregiver's side, ``'left'`` or ``'right'`` (the offsets are on it).
    offset : float, m
        This chair's push-bar offset: the handle's distance from the center line.
    load_fraction : float
        This chair's castor share of the load at rest (dimensionless).
    cant : float, rad
        This chair's design (the star), on its own curve.
    line : ndarray (n_offsets,), rad
        The chart's curve at this chair's load fraction, against ``chart.offset`` (which holds
        ``offset``).
    """

    chart: DesignChart
    side: str
    offset: float
    load_fraction: float
    cant: float
    line: np.ndarray

    def point(self) -> dict:
        """This chair on the chart, as the report's design-chart figure draws it.

        Returns
        -------
        dict
            ``offset`` (m, toward the caregiver), ``side``, ``load_fraction``, ``cant`` (rad) and
            ``line`` (rad).
        """
        return {
            "offset": self.offset,
            "side": self.side,
            "load_fraction": self.load_fraction,
            "cant": self.cant,
            "line": self.line,
        }


def design_chart_answer(
    answer: DesignAnswer, offsets=CHART_OFFSETS, load_fractions=CHART_LOAD_FRACTIONS, *, bounds=DEFAULT_BOUNDS
) -> ChartAnswer:
    """The design chart of the answer's chair: its curve passes through its design.

    Parameters
    ----------
    answer : DesignAnswer
        The design.
    offsets : array_like, m, optional
        Push-bar offsets toward the caregiver (default :data:`CHART_OFFSETS`); the chair's own
        offset is added.
    load_fractions : array_like, optional
        The chosen castors' shares of the load at rest, one line each (default
        :data:`CHART_LOAD_FRACTIONS`, dimensionless).
    bounds : (float, float), rad, optional
        Search interval of the cant.

    Returns
    -------
    ChartAnswer
        The chart, and this chair's offset, load fraction, cant and curve.
    """
    from ..vehicle.cant_design import design_chart

    chair = answer.chair
    offset = abs(float(chair.handle.y))
    fraction = answer.load_fraction
    offsets = np.unique(np.concatenate([np.asarray(offsets, dtype=float).ravel(), [offset]]))
    grid = np.asarray(load_fractions, dtype=float).ravel()
    fractions = np.concatenate([grid, [fraction]])
    full = design_chart(
        chair.vehicle,
        offsets,
        fractions,
        handle=chair.handle,
        castor_index=chair.castor_index,
        bounds=bounds,
        on_undefined="nan",
    )
    chart = DesignChart(
        offset=full.offset,
        load_fraction=full.load_fraction[:-1],
        cant=full.cant[:-1],
        undefined=full.undefined[:-1],
        castor_index=full.castor_index,
    )
    return ChartAnswer(
        chart=chart, side=chair.side, offset=offset, load_fraction=fraction, cant=answer.cant, line=full.cant[-1]
    )
