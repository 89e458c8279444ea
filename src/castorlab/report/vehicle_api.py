"""Every call the report makes into :mod:`castorlab.vehicle`, in one place.

The report compares two chairs, the vehicle with a vertical swivel axis and with the cant designed
for straight pushing at the handle (:class:`ChairCases`), in steady motion, in its eigenvalues and
in simulated runs. The figures call only the functions here, so that a change of the vehicle API
(argument order, names, result types) is met in this one module.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..study.answer import CHART_LOAD_FRACTIONS, CHART_OFFSETS
from ..vehicle.model import Vehicle

if TYPE_CHECKING:
    from ..study.answer import DesignAnswer

__all__ = [
    "ChairCases",
    "chair_cases",
    "steady",
    "design_chart_for",
    "largest_eigenvalue_real_part",
    "side_push_runs",
    "run_labels",
    "rms_free_moment",
    "push_height_effect",
    "tipping",
    "castor_loads",
    "SPEED",
    "DURATION",
    "PUSH_HEIGHTS",
]

#: m/s: the speed of the published trials (3 km/h), for steady states, eigenvalues and runs
SPEED = 0.83
#: s: length of each simulated run
DURATION = 60.0
#: m: handle heights of the push-height table (a caregiver's hands between hip and chest)
PUSH_HEIGHTS = (0.8, 0.9, 1.0, 1.1, 1.2)


@dataclass(frozen=True, eq=False)
class ChairCases:
    """The vehicle with a vertical swivel axis and with the cant designed for straight pushing.

    A view of the study's :class:`~castorlab.study.answer.DesignAnswer` in the report's words: the
    report renders the answer the command line and the app render.

    Parameters
    ----------
    answer : castorlab.study.answer.DesignAnswer
        The design of the report's chair.

    Attributes
    ----------
    vehicle : Vehicle
        The vehicle as given.
    handle : str
        The push handle everything is computed for.
    designed : tuple of int
        The castors whose cant is designed (all at one cant).
    designed_cant : float, rad
        Cant of the designed castors that zeroes the free moment in straight motion at the handle.
    designed_push_force : float, N
        Push force in straight motion at that cant.
    vertical : Vehicle
        The vehicle with the designed castors vertical (no cant, no rake).
    canted : Vehicle
        The vehicle with the designed castors at the designed cant.
    """

    answer: DesignAnswer

    @property
    def vehicle(self) -> Vehicle:
        """The vehicle as given."""
        return self.answer.chair.vehicle

    @property
    def handle(self) -> str:
        """The push handle's name."""
        return self.answer.chair.handle.name

    @property
    def designed(self) -> tuple:
        """The designed castors."""
        return self.answer.castor_index

    @property
    def designed_cant(self) -> float:
        """The designed cant, rad."""
        return self.answer.cant

    @property
    def designed_push_force(self) -> float:
        """The push force at the design, straight, N."""
        return self.answer.push_force

    @property
    def vertical(self) -> Vehicle:
        """The vehicle with the designed castors vertical."""
        return self.answer.vertical

    @property
    def canted(self) -> Vehicle:
        """The vehicle with the designed castors at the design."""
        return self.answer.designed


def chair_cases(vehicle: Vehicle, handle: str, designed="all") -> ChairCases:
    """Design one cant of the castors ``designed`` for straight pushing at ``handle`` (the study's answer).

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.
    handle : str
        Name of the push handle.
    designed : int, tuple of int or 'all', optional
        The castors canted together (default all, as every front end designs them).

    Returns
    -------
    ChairCases
        The designed cant (rad) and push force (N), and the vertical and canted vehicles.
    """
    from ..study.answer import design_answer
    from ..study.request import Chair

    return ChairCases(design_answer(Chair(vehicle, vehicle.handle(handle), designed, vehicle.name)))


def steady(vehicle: Vehicle, handle: str, **maneuver):
    """Steady state of ``vehicle`` pushed at ``handle`` in a maneuver.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.
    handle : str
        Name of the push handle.
    **maneuver
        Fields of :class:`castorlab.vehicle.maneuver.Maneuver` (``turn_radius`` in m, ``grade`` in rad,
        ...); none: straight forward at 0.83 m/s.

    Returns
    -------
    castorlab.vehicle.steady.SteadyState
        Push force (N), free moment (N m, counter-clockwise positive), normal forces (N), ...
    """
    from ..vehicle.maneuver import Maneuver
    from ..vehicle.steady import steady_state

    return steady_state(vehicle, Maneuver(**maneuver), handle=handle)


def design_chart_for(cases: ChairCases):
    """The design chart of the report: push-bar offsets 5 to 60 cm toward the caregiver, load shares 5 to 50 %.

    Parameters
    ----------
    cases : ChairCases
        The designed chair.

    Returns
    -------
    castorlab.study.answer.ChartAnswer
        Cant for zero free moment (rad) against offset (m, toward the caregiver) and the designed
        castors' load fraction, with this chair's offset, load fraction, design and curve.
    """
    from ..study.answer import design_chart_answer

    return design_chart_answer(cases.answer, CHART_OFFSETS, CHART_LOAD_FRACTIONS)


def castor_loads(vehicle: Vehicle, handle: str, designed=(0,), swivel=None) -> dict:
    """Bearing loads of the first designed castor when the vehicle is pushed straight at ``handle``.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle (its castors as they are: canted or vertical).
    handle : str
        The push handle.
    designed : tuple of int, optional
        The castors of interest; the first one's loads are returned (default castor 0).
    swivel : array_like, rad, optional
        Swivel angles of a full turn of the fork for the largest loads (default 1-degree steps).

    Returns
    -------
    dict of str to float
        ``normal_force`` (N, the castor's load pushed), at the straight-running swivel angle
        ``swivel_bending_moment`` (N m), ``wheel_bearing_axial_load`` and ``wheel_bearing_radial_load``
        (N), ``lateral_force`` (N), and ``max_swivel_bending_moment`` (N m), the largest over a full
        turn of the fork at the same load.
    """
    index = designed[0]
    state = steady(vehicle, handle)
    loads = state.castor_loads[index]
    mount = vehicle.castors[index]
    swivel = np.radians(np.linspace(-180, 180, 361)) if swivel is None else np.asarray(swivel, dtype=float)
    normal = float(state.normal_force[2 + index])
    turn = mount.castor.loads(swivel, normal, mount.rolling_resistance)
    return {
        "normal_force": normal,
        "swivel_bending_moment": float(loads.swivel_bending_moment),
        "wheel_bearing_axial_load": float(loads.wheel_bearing_axial_load),
        "wheel_bearing_radial_load": float(loads.wheel_bearing_radial_load),
        "lateral_force": float(loads.lateral_force),
        "max_swivel_bending_moment": float(np.max(turn.swivel_bending_moment)),
    }


def largest_eigenvalue_real_part(vehicle: Vehicle, handle: str, speed: float = SPEED) -> float:
    """Largest real part of the eigenvalues of straight running (negative: stable).

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.
    handle : str
        The handle the caregiver pushes (holding the speed, no heading feedback).
    speed : float, m/s, optional
        Forward speed (default :data:`SPEED`).

    Returns
    -------
    float, 1/s
        ``max(Re(eigenvalues))`` of the motion linearized about straight running.
    """
    from ..vehicle.maneuver import Maneuver
    from ..vehicle.stability import linearize

    return float(linearize(vehicle, Maneuver(speed=speed), handle=handle).eigenvalues.real.max())


def side_push_runs(cases: ChairCases, only=None) -> dict:
    """The four simulated runs of the report, :data:`DURATION` seconds each.

    For the vertical and the canted chair: a constant push (the canted chair's steady push force)
    started at :data:`SPEED` with the castors trailing and no correction, and a caregiver who holds
    the heading (PD free moment, 20 N m/rad and 10 N m s/rad) started from rest.

    Parameters
    ----------
    cases : ChairCases
        The two chairs and the handle.
    only : sequence of str, optional
        Labels of the runs to simulate (default all four); each run is independent of the others,
        so that they can be simulated in parallel.

    Returns
    -------
    dict of str to castorlab.vehicle.trajectory.Trajectory
        Label -> run, in the order vertical (no correction, holds heading), canted (same).
    """
    from ..vehicle.caregiver import Caregiver
    from ..vehicle.simulate import simulate

    push = float(steady(cases.canted, cases.handle).push_force)
    constant = Caregiver(push="constant", force=push)
    holding = Caregiver(heading_gain=20.0, heading_damping=10.0)
    designed = f"designed cant {math.degrees(cases.designed_cant):.2f} deg"
    plan: dict[str, tuple[Vehicle, dict[str, Any]]] = {}
    for label, chair in (("vertical axis", cases.vertical), (designed, cases.canted)):
        plan[f"{label}, no correction"] = (
            chair,
            dict(caregiver=constant, initial_speed=SPEED, initial_swivel=[0.0] * len(chair.castors)),
        )
        # the caregiver who holds the heading starts from rest, the castors at their neutral orientation
        plan[f"{label}, caregiver holds heading"] = (chair, dict(caregiver=holding))
    if only is not None:
        unknown = set(only) - set(plan)
        if unknown:
            from ..errors import ParameterError

            raise ParameterError(f"only: unknown runs {sorted(unknown)}; the runs are {list(plan)}")
    return {
        label: simulate(chair, handle=cases.handle, duration=DURATION, **options)
        for label, (chair, options) in plan.items()
        if only is None or label in only
    }


def run_labels(cases: ChairCases) -> tuple:
    """The labels of :func:`side_push_runs`, in order, without simulating.

    Parameters
    ----------
    cases : ChairCases
        The two chairs.

    Returns
    -------
    tuple of str
        Vertical axis without correction and holding the heading, then the designed cant.
    """
    designed = f"designed cant {math.degrees(cases.designed_cant):.2f} deg"
    return tuple(
        f"{label}, {how}"
        for label in ("vertical axis", designed)
        for how in ("no correction", "caregiver holds heading")
    )


def rms_free_moment(run, after: float) -> float:
    """Root mean square of the caregiver's free moment in a run, from ``after`` seconds on.

    Parameters
    ----------
    run : castorlab.vehicle.trajectory.Trajectory
        A simulated run.
    after : float, s
        Start of the window (skips the start-up).

    Returns
    -------
    float, N m
        RMS free moment over the window.
    """
    return float(run.effort(after).rms_free_moment)


def push_height_effect(vehicle: Vehicle, handle: str = "side-bar", heights=PUSH_HEIGHTS, *, castor_index=0) -> dict:
    """How the height of the push changes the castor's load and the design (whole-body balance).

    The handle keeps its x and y; only its height changes. The castor's load at rest is what a
    scale shows; pushed, the push high on the chair pitches it forward onto its castors.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle (scalar fields).
    handle : str, optional
        The handle whose x and y are used (default ``"side-bar"``).
    heights : sequence of float, m, optional
        Handle heights (default :data:`PUSH_HEIGHTS`).
    castor_index : int or tuple of int, optional
        The castors whose load is shown (summed) and whose cant is designed (default 0).

    Returns
    -------
    dict of str to ndarray
        ``handle_height`` (m), ``castor_load_at_rest`` and ``castor_load_pushed`` (N, summed over the
        castors),
        ``push_force`` (N, with the vehicle's own cant) and ``zero_moment_cant`` (rad), one
        entry per height.
    """
    from ..vehicle.cant_design import zero_moment_cant
    from ..vehicle.maneuver import Maneuver
    from ..vehicle.model import Handle
    from ..vehicle.steady import steady_state

    indices = tuple(castor_index) if isinstance(castor_index, (tuple, list)) else (castor_index,)
    base = vehicle.handle(handle)
    heights = np.asarray(heights, dtype=float)
    where = Handle(base.name, base.x, base.y, heights)
    rest = steady_state(vehicle, Maneuver(speed=0.0), handle=base).normal_force
    pushed = steady_state(vehicle, Maneuver(), handle=where)
    design = zero_moment_cant(vehicle, handle=where, castor_index=indices)
    return {
        "handle_height": heights,
        "castor_load_at_rest": np.full(heights.shape, float(sum(rest[..., 2 + i] for i in indices))),
        "castor_load_pushed": sum(pushed.normal_force[..., 2 + i] for i in indices),
        "push_force": pushed.push_force,
        "zero_moment_cant": design.cant,
    }


def tipping(vehicle: Vehicle, handle: str):
    """Grades, cross slopes and push forces at which a wheel of ``vehicle`` lifts off.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.
    handle : str
        Name of the push handle.

    Returns
    -------
    castorlab.vehicle.tipping.TippingLimits
        Limits (rad for slopes, N for forces) and the wheel that lifts off at each end.
    """
    from ..vehicle.tipping import tipping_limits

    return tipping_limits(vehicle, handle=handle)
