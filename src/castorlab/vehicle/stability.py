"""Stability of straight running: the vehicle's motion linearized about it.

The Jacobian is the central difference of the same right-hand side that
:func:`castorlab.vehicle.simulate.simulate` integrates, so the eigenvalues
describe the model that is simulated.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._results import ResultMixin
from ..errors import ParameterError
from ..solver_guard import eigen_guarded
from ..validation import check_array, check_instance
from .caregiver import Caregiver
from .maneuver import STRAIGHT, Maneuver
from .model import Vehicle
from .modes import mode_kinds, swivel_share, unstable_modes
from .simulate import _check_maneuver, _Model
from .steady import steady_state

__all__ = ["Linearization", "StabilityMap", "linearize", "stability_map"]


@dataclass(frozen=True, repr=False)
class Linearization(ResultMixin):
    """The motion linearized about straight running.

    Attributes
    ----------
    eigenvalues : ndarray (complex), 1/s
        Sorted by real part, largest first; straight running is stable when
        all real parts are negative.
    jacobian : ndarray (n, n), 1/s
        d(state rate)/d(state) for the reduced state.
    states : tuple of str
        Names of the reduced state components, in order.
    equilibrium : ndarray (n,), SI
        The straight-running values of the reduced state (m/s, rad/s, rad).
    free_moment : float, N m
        The constant free moment that holds straight running (the steady value).
    mode_kinds : tuple of str
        Each eigenvalue's kind, in their order (:func:`castorlab.vehicle.modes.mode_kinds`: shimmy,
        weave, divergence, decay).
    swivel_share : ndarray (n,)
        Dimensionless share of each mode's amplitude in the castors' swivel angles
        (:func:`castorlab.vehicle.modes.swivel_share`).
    """

    eigenvalues: np.ndarray
    jacobian: np.ndarray
    states: tuple
    equilibrium: np.ndarray
    free_moment: float
    mode_kinds: tuple = ()
    swivel_share: np.ndarray | None = None

    @property
    def stable(self) -> bool:
        """True when every eigenvalue has a negative real part."""
        return bool(np.all(self.eigenvalues.real < 0))


def linearize(
    vehicle: Vehicle, maneuver: Maneuver = STRAIGHT, *, handle="side-bar", caregiver: Caregiver = Caregiver()
) -> Linearization:
    """Linearize the motion about straight running in ``maneuver``.

    The caregiver holds the maneuver's speed (``caregiver.push`` is taken as ``'speed'``,
    with no ramp) and adds the steady free moment as a constant, plus the caregiver's
    heading feedback if any. The reduced state is ``[speed, yaw_rate, swivel_1..n]``, with
    heading first when the caregiver feeds it back or the ground slopes (gravity then turns
    with the heading); position and otherwise heading are neutral and left out. The
    Jacobian is the central difference (step 1e-6) of the same right-hand side that
    :func:`~castorlab.vehicle.simulate.simulate` integrates.

    Parameters
    ----------
    vehicle : Vehicle
        A single vehicle.
    maneuver : Maneuver, optional
        Straight forward running at a speed > 0 (m/s), on a slope if given; default 0.83 m/s
        on level ground.
    handle : str or Handle, optional
        Where the caregiver pushes (default ``"side-bar"``).
    caregiver : Caregiver, optional
        Gains and push direction.

    Returns
    -------
    Linearization
        Eigenvalues (1/s), Jacobian and the equilibrium.
    """
    from dataclasses import replace

    # guards
    check_instance("vehicle", vehicle, Vehicle), check_instance("caregiver", caregiver, Caregiver)
    check_instance("maneuver", maneuver, Maneuver)
    _check_maneuver(maneuver)
    if float(maneuver.speed) <= 0:
        raise ParameterError(
            f"maneuver speed = {float(maneuver.speed)!r} is not allowed; straight running "
            "is linearized at a speed > 0 m/s"
        )
    care = replace(caregiver, push="speed", ramp_time=0.0)
    steady = steady_state(vehicle, maneuver, handle=handle, push_direction=care.push_direction)
    model = _Model(vehicle, maneuver, handle, care, free_moment_offset=float(steady.free_moment))
    speed = float(maneuver.speed)
    state = np.array([0.0, 0.0, 0.0, speed, 0.0, *np.atleast_1d(steady.swivel).ravel()])
    keep = [3, 4, *range(5, 5 + model.n)]
    if care.heading_gain > 0 or float(maneuver.grade) != 0 or float(maneuver.cross_slope) != 0:
        keep = [2, *keep]
    model.values["start_speed"] = speed
    jacobian = model.jacobian(np.inf, np.concatenate([state, np.zeros(6)]))[np.ix_(keep, keep)]
    values, vectors = eigen_guarded("stability", jacobian)
    order = np.argsort(-values.real)
    names = ("x", "y", "heading", "speed", "yaw_rate", *(f"swivel_{i}" for i in range(model.n)))
    states = tuple(names[i] for i in keep)
    share = swivel_share(values[order], vectors[:, order], states, speed)
    return Linearization(
        eigenvalues=values[order],
        jacobian=jacobian,
        states=states,
        equilibrium=state[keep],
        free_moment=float(steady.free_moment),
        mode_kinds=tuple(str(k) for k in mode_kinds(values[order], share)),
        swivel_share=share,
    )


@dataclass(frozen=True, repr=False)
class StabilityMap(ResultMixin):
    """Eigenvalues of straight running over a grid of speeds and cants.

    Attributes
    ----------
    speed : ndarray (n_speeds,), m/s
        Forward speeds.
    cant : ndarray (n_cants,), rad
        Cants of the chosen castor.
    eigenvalues : ndarray (n_cants, n_speeds, n_states), complex, 1/s
        Sorted by real part, largest first.
    max_real : ndarray (n_cants, n_speeds), 1/s
        Largest real part: negative means straight running is stable.
    mode_kinds : sequence (n_cants, n_speeds, n_states) of str
        Each eigenvalue's kind (:func:`castorlab.vehicle.modes.mode_kinds`).
    unstable_modes : tuple of tuple of UnstableMode
        For each cant, each kind of mode that grows and its speed range
        (:func:`castorlab.vehicle.modes.unstable_modes`).
    """

    speed: np.ndarray
    cant: np.ndarray
    eigenvalues: np.ndarray
    max_real: np.ndarray
    mode_kinds: np.ndarray | None = None
    unstable_modes: tuple = ()


def stability_map(
    vehicle: Vehicle, speeds, cants, *, handle="side-bar", castor_index=0, caregiver: Caregiver = Caregiver()
) -> StabilityMap:
    """Linearize straight running (:func:`linearize`) for every speed and cant of a grid.

    Parameters
    ----------
    vehicle : Vehicle
        A single vehicle.
    speeds : array_like, m/s
        Forward speeds (> 0) on level ground.
    cants : array_like, rad
        Cants of the castors ``castor_index``.
    handle : str or Handle, optional
        Where the caregiver pushes (default ``"side-bar"``).
    castor_index : int, tuple of int or 'all', optional
        Which castors' cant to vary (default 0), all at one cant.
    caregiver : Caregiver, optional
        Gains and push direction (see :func:`linearize`).

    Returns
    -------
    StabilityMap
        Eigenvalues (1/s) and their largest real part for each cant and speed.
    """
    from .cant_design import castor_indices

    indices = castor_indices(vehicle, castor_index)
    check_instance("vehicle", vehicle, Vehicle), check_instance("caregiver", caregiver, Caregiver)
    speeds = np.atleast_1d(check_array("speeds", speeds, "positive"))
    cants = np.atleast_1d(check_array("cants", cants, "angle"))
    for name, values in (("speeds", speeds), ("cants", cants)):  # guard
        if values.size == 0 or values.ndim != 1:
            raise ParameterError(f"{name}: give a 1-D list of one or more values, got shape {values.shape}")
    values_by_cant: list[list[np.ndarray]] = []
    kinds_by_cant: list[list[tuple]] = []
    shares_by_cant: list[list[np.ndarray | None]] = []
    for cant in cants:
        chair = vehicle
        for index in indices:
            chair = chair.with_castor(index, cant=float(cant))
        lines = [linearize(chair, Maneuver(speed=float(v)), handle=handle, caregiver=caregiver) for v in speeds]
        values_by_cant.append([line.eigenvalues for line in lines])
        kinds_by_cant.append([line.mode_kinds for line in lines])
        shares_by_cant.append([line.swivel_share for line in lines])
    values, kinds, shares = np.array(values_by_cant), np.array(kinds_by_cant), np.array(shares_by_cant)
    order = np.argsort(speeds)
    return StabilityMap(
        speed=speeds,
        cant=cants,
        eigenvalues=values,
        max_real=values.real.max(axis=-1),
        mode_kinds=kinds,
        unstable_modes=tuple(
            unstable_modes(speeds[order], v[order], k[order], s[order]) for v, k, s in zip(values, kinds, shares)
        ),
    )
