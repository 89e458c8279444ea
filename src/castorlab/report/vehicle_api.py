"""Every call the report makes into :mod:`castorlab.vehicle`, in one place.

The report compares two chairs, the vehicle with a vertical swivel axis and with the cant designed
for straight pushing at the handle (:class:`ChairCases`), in steady motion, in its eigenvalues and
in simulated runs. The figures call only the functions here, so that a change of the vehicle API
(argument order, names, result types) is met in this one module.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..vehicle.model import Vehicle

__all__ = ["ChairCases", "chair_cases", "steady", "design_chart_for", "largest_eigenvalue_real_part",
           "side_push_runs", "rms_free_moment", "push_height_effect", "tipping", "SPEED", "DURATION",
           "PUSH_HEIGHTS"]

#: m/s: the speed of the published trials (3 km/h), for steady states, eigenvalues and runs
SPEED = 0.83
#: s: length of each simulated run
DURATION = 60.0
#: m: handle heights of the push-height table (a caregiver's hands between hip and chest)
PUSH_HEIGHTS = (0.8, 0.9, 1.0, 1.1, 1.2)


@dataclass(frozen=True, eq=False)
class ChairCases:
    """The vehicle with a vertical swivel axis and with the cant designed for straight pushing.

    Attributes
    ----------
    vehicle : Vehicle
        The vehicle as given.
    handle : str
        The push handle everything is computed for.
    designed_cant : float, rad
        Cant of castor 0 that zeroes the free moment in straight motion at the handle.
    designed_push_force : float, N
        Push force in straight motion at that cant, from the cant design.
    vertical : Vehicle
        The vehicle with castor 0 vertical (no cant, no rake).
    canted : Vehicle
        The vehicle with castor 0 at the designed cant.
    """

    vehicle: Vehicle
    handle: str
    designed_cant: float
    designed_push_force: float
    vertical: Vehicle
    canted: Vehicle


def chair_cases(vehicle: Vehicle, handle: str) -> ChairCases:
    """Design the cant of castor 0 for straight pushing at ``handle`` and build both chairs.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.
    handle : str
        Name of the push handle.

    Returns
    -------
    ChairCases
        The designed cant (rad) and push force (N), and the vertical and canted vehicles.
    """
    from ..vehicle.cant_design import zero_moment_cant

    designed = zero_moment_cant(vehicle, handle=handle)
    cant = float(designed.cant)
    return ChairCases(vehicle=vehicle, handle=handle, designed_cant=cant,
                      designed_push_force=float(designed.push_force),
                      vertical=vehicle.with_castor(0, cant=0.0, rake=0.0),
                      canted=vehicle.with_castor(0, cant=cant))


def steady(vehicle: Vehicle, handle: str, **maneuver):
    """Steady state of ``vehicle`` pushed at ``handle`` in a maneuver.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.
    handle : str
        Name of the push handle.
    **maneuver
        Fields of :class:`castorlab.vehicle.steady.Maneuver` (``turn_radius`` in m, ``grade`` in rad,
        ...); none: straight forward at 0.83 m/s.

    Returns
    -------
    castorlab.vehicle.steady.SteadyState
        Push force (N), free moment (N m, counter-clockwise positive), normal forces (N), ...
    """
    from ..vehicle.steady import Maneuver, steady_state

    return steady_state(vehicle, Maneuver(**maneuver), handle=handle)


def design_chart_for(vehicle: Vehicle, handle: str):
    """The design chart of the report: push-bar offsets 5 to 60 cm, castor load shares 5 to 50 %.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.
    handle : str
        The handle whose x the push point keeps.

    Returns
    -------
    castorlab.vehicle.cant_design.DesignChart
        Cant for zero free moment (rad) against offset (m) and load fraction.
    """
    from ..vehicle.cant_design import design_chart

    return design_chart(vehicle, np.linspace(0.05, 0.6, 50), np.linspace(0.05, 0.5, 10), handle=handle,
                        on_undefined="nan")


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
    from ..vehicle.stability import linearize
    from ..vehicle.steady import Maneuver

    return float(linearize(vehicle, Maneuver(speed=speed), handle=handle).eigenvalues.real.max())


def side_push_runs(cases: ChairCases) -> dict:
    """The four simulated runs of the report, :data:`DURATION` seconds each.

    For the vertical and the canted chair: a constant push (the canted chair's steady push force)
    started at :data:`SPEED` with the castors trailing and no correction, and a caregiver who holds
    the heading (PD free moment, 20 N m/rad and 10 N m s/rad) started from rest.

    Parameters
    ----------
    cases : ChairCases
        The two chairs and the handle.

    Returns
    -------
    dict of str to castorlab.vehicle.simulate.Trajectory
        Label -> run, in the order vertical (no correction, holds heading), canted (same).
    """
    from ..vehicle.simulate import Caregiver, simulate

    push = float(steady(cases.canted, cases.handle).push_force)
    constant = Caregiver(push="constant", force=push)
    holding = Caregiver(heading_gain=20.0, heading_damping=10.0)
    runs = {}
    for label, chair in (("vertical axis", cases.vertical), (f"cant {cases.designed_cant:.3f} rad", cases.canted)):
        runs[f"{label}, no correction"] = simulate(chair, handle=cases.handle, caregiver=constant,
                                                   duration=DURATION, initial_speed=SPEED,
                                                   initial_swivel=[0.0] * len(chair.castors))
        runs[f"{label}, caregiver holds heading"] = simulate(chair, handle=cases.handle, caregiver=holding,
                                                            duration=DURATION)
    return runs


def rms_free_moment(run, after: float) -> float:
    """Root mean square of the caregiver's free moment in a run, from ``after`` seconds on.

    Parameters
    ----------
    run : castorlab.vehicle.simulate.Trajectory
        A simulated run.
    after : float, s
        Start of the window (skips the start-up).

    Returns
    -------
    float, N m
        RMS free moment over the window.
    """
    return float(run.effort(after).rms_free_moment)


def push_height_effect(vehicle: Vehicle, handle: str = "side-bar", heights=PUSH_HEIGHTS, *,
                       castor_index: int = 0) -> dict:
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
    castor_index : int, optional
        The castor whose load is shown and whose cant is designed (default 0).

    Returns
    -------
    dict of str to ndarray
        ``handle_height`` (m), ``castor_load_at_rest`` and ``castor_load_pushed`` (N),
        ``push_force`` (N, with the vehicle's own cant) and ``zero_moment_cant`` (rad), one
        entry per height.
    """
    from ..vehicle.cant_design import zero_moment_cant
    from ..vehicle.model import Handle
    from ..vehicle.steady import Maneuver, steady_state

    base = vehicle.handle(handle)
    heights = np.asarray(heights, dtype=float)
    where = Handle(base.name, base.x, base.y, heights)
    rest = steady_state(vehicle, Maneuver(speed=0.0), handle=base).normal_force[..., 2 + castor_index]
    pushed = steady_state(vehicle, Maneuver(), handle=where)
    design = zero_moment_cant(vehicle, handle=where, castor_index=castor_index)
    return {"handle_height": heights, "castor_load_at_rest": np.full(heights.shape, float(rest)),
            "castor_load_pushed": pushed.normal_force[..., 2 + castor_index],
            "push_force": pushed.push_force, "zero_moment_cant": design.cant}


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
