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
from ..validation import check_array, check_instance
from .model import Vehicle
from .simulate import Caregiver, _Model
from .steady import Maneuver, steady_state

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
    equilibrium : ndarray (n,)
        The straight-running values of the reduced state.
    free_moment : float, N m
        The constant free moment that holds straight running (the steady value).
    """

    eigenvalues: np.ndarray
    jacobian: np.ndarray
    states: tuple
    equilibrium: np.ndarray
    free_moment: float

    @property
    def stable(self) -> bool:
        """True when every eigenvalue has a negative real part."""
        return bool(np.all(self.eigenvalues.real < 0))


def linearize(vehicle: Vehicle, caregiver: Caregiver = Caregiver(), speed: float = 0.83) -> Linearization:
    """Linearize the motion about straight running at ``speed``.

    The caregiver holds the speed (``caregiver.push`` is taken as ``'speed'``,
    with no ramp) and adds the steady free moment as a constant, plus the
    caregiver's heading feedback if any. The reduced state is ``[speed,
    yaw_rate, swivel_1..n]`` (and heading first when the caregiver feeds it
    back); position and, without feedback, heading are neutral and left out.
    The Jacobian is the central difference (step 1e-6) of the same
    right-hand side that :func:`simulate` integrates.

    Parameters
    ----------
    vehicle : Vehicle
        A single vehicle.
    caregiver : Caregiver, optional
        Gains and handle; its ``speed`` is replaced by ``speed``.
    speed : float, m/s, optional
        Forward speed (> 0).

    Returns
    -------
    Linearization
        Eigenvalues, Jacobian and the equilibrium.
    """
    from dataclasses import replace

    check_instance("vehicle", vehicle, Vehicle), check_instance("caregiver", caregiver, Caregiver)
    speed = float(check_array("speed", speed, "positive"))
    care = replace(caregiver, push="speed", speed=speed, ramp_time=0.0)
    steady = steady_state(vehicle, Maneuver(speed=speed), vehicle.handle(care.handle),
                          push_direction=care.push_direction)
    model = _Model(vehicle, care, 0.0, 0.0, free_moment_offset=float(steady.free_moment))
    state = np.array([0.0, 0.0, 0.0, speed, 0.0, *np.atleast_1d(steady.swivel).ravel()])
    keep = [3, 4, *range(5, 5 + model.n)]
    if care.heading_gain > 0:
        keep = [2, *keep]
    step = 1e-6
    columns = np.repeat(state[:, None], 2 * len(keep), axis=1)
    for j, i in enumerate(keep):
        columns[i, 2 * j] += step
        columns[i, 2 * j + 1] -= step
    derivative = model.evaluate(columns)
    jacobian = (derivative[keep][:, 0::2] - derivative[keep][:, 1::2]) / (2 * step)
    values = np.linalg.eigvals(jacobian)
    names = ("x", "y", "heading", "speed", "yaw_rate", *(f"swivel_{i}" for i in range(model.n)))
    return Linearization(eigenvalues=values[np.argsort(-values.real)], jacobian=jacobian,
                         states=tuple(names[i] for i in keep), equilibrium=state[keep],
                         free_moment=float(steady.free_moment))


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
    """

    speed: np.ndarray
    cant: np.ndarray
    eigenvalues: np.ndarray
    max_real: np.ndarray


def stability_map(vehicle: Vehicle, speeds, cants, *, castor: int = 0,
                  caregiver: Caregiver = Caregiver()) -> StabilityMap:
    """Linearize straight running (:func:`linearize`) for every speed and cant of a grid.

    Parameters
    ----------
    vehicle : Vehicle
        A single vehicle.
    speeds : array_like, m/s
        Forward speeds (> 0).
    cants : array_like, rad
        Cants of castor ``castor``.
    castor : int, optional
        Which castor's cant to vary.
    caregiver : Caregiver, optional
        Handle and gains (see :func:`linearize`).

    Returns
    -------
    StabilityMap
    """
    speeds = np.atleast_1d(check_array("speeds", speeds, "positive"))
    cants = np.atleast_1d(check_array("cants", cants, "angle"))
    for name, values in (("speeds", speeds), ("cants", cants)):   # issue 8 guard
        if values.size == 0 or values.ndim != 1:
            raise ParameterError(f"{name}: give a 1-D list of one or more values, got shape {values.shape}")
    values = np.array([[linearize(vehicle.with_castor(castor, cant=float(c)), caregiver, float(v)).eigenvalues
                        for v in speeds] for c in cants])
    return StabilityMap(speed=speeds, cant=cants, eigenvalues=values, max_real=values.real.max(axis=-1))
