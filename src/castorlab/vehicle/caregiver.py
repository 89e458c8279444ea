"""The caregiver of a simulation: how the push and the free moment follow the chair (spec section 8).

:class:`Caregiver` holds the push law (a speed-holding push around the steady push force, or a
constant force), its gains and limits, and the heading-holding free moment. Where the caregiver
pushes is a :class:`~castorlab.vehicle.model.Handle`; how fast and on what slope, the
:class:`~castorlab.vehicle.maneuver.Maneuver`. :func:`castorlab.vehicle.simulate.simulate` runs it;
the law itself is :func:`castorlab.vehicle.dynamics.rates`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ParameterError
from ..validation import check_array

__all__ = ["Caregiver"]


@dataclass(frozen=True)
class Caregiver:
    """How the caregiver pushes (where, how fast and on what slope come from the maneuver).

    Parameters
    ----------
    push : {'speed', 'constant'}
        ``'speed'``: hold the maneuver's speed with a proportional push around the steady
        push force, limited to +-``max_force``; ``'constant'``: a constant ``force`` along
        ``push_direction``.
    speed_gain : float, N s/m
        Proportional gain of the speed-holding push (default 60).
    ramp_time : float, s
        The target speed moves linearly from the start speed to the maneuver's speed over
        this time (default 5), as a caregiver starts gently; 0 asks for it at once.
    max_force : float, N
        Limit of the speed-holding push (default 30).
    force : float, N
        Push force for ``push='constant'`` (default 5).
    push_direction : float, rad
        Direction of the push from b1 about b3 (default 0: along the chair).
    push_vertical : float, N
        Vertical force at the handle besides the push: positive lifts, negative presses down
        (default 0).
    heading_gain : float, N m/rad
        Proportional gain of the heading-holding free moment (0: none).
    heading_damping : float, N m s/rad
        Derivative gain of the heading-holding free moment (0: none).

    Every numeric field may be an array: :func:`simulate` then runs a batch, one run per
    element (the arrays broadcast with the vehicle's, the maneuver's and the handle's).
    """

    push: str = "speed"
    speed_gain: float = 60.0
    ramp_time: float = 5.0
    max_force: float = 30.0
    force: float = 5.0
    push_direction: float = 0.0
    push_vertical: float = 0.0
    heading_gain: float = 0.0
    heading_damping: float = 0.0

    def __post_init__(self):
        if self.push not in ("speed", "constant"):
            raise ParameterError(f"push = {self.push!r} is not allowed; use 'speed' or 'constant'")
        for name, check in (
            ("speed_gain", "nonnegative"),
            ("ramp_time", "nonnegative"),
            ("max_force", "positive"),
            ("force", "finite"),
            ("push_direction", "angle"),
            ("push_vertical", "finite"),
            ("heading_gain", "nonnegative"),
            ("heading_damping", "nonnegative"),
        ):
            object.__setattr__(self, name, check_array(name, getattr(self, name), check))

    @property
    def shape(self) -> tuple:
        """Broadcast shape of the numeric fields (``()`` for one caregiver)."""
        return np.broadcast_shapes(*(np.shape(getattr(self, name)) for name in _CAREGIVER_NUMBERS))


_CAREGIVER_NUMBERS = (
    "speed_gain",
    "ramp_time",
    "max_force",
    "force",
    "push_direction",
    "push_vertical",
    "heading_gain",
    "heading_damping",
)
