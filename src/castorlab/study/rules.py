"""The rules of the domain every front end follows: which handle is pushed, and which side the caregiver is on.

- :func:`push_handle`: the handle a caregiver pushes when none is named (the side bar, else the
  handle farthest from the center line, as on a trolley).
- :func:`caregiver_side` and :func:`toward_caregiver`: the side of the chair a handle is on, and
  the sign of y on that side (the vehicle frame has y to the left, so a caregiver at the right
  pushes at negative y; a handle on the center line counts as the right side).

The command line, the report, the app and the Python API of :mod:`castorlab.study` use these, so
that a new rule (another default handle) is made here once.
"""

from __future__ import annotations

import numpy as np

from ..errors import ParameterError

__all__ = ["push_handle", "caregiver_side", "toward_caregiver", "SIDES"]

#: the sides a caregiver may push from, as every front end names them
SIDES = ("left", "right")


def push_handle(vehicle, handle: str | None = None) -> str:
    """The handle the caregiver pushes: ``handle``, else the side bar, else the side-most one.

    Parameters
    ----------
    vehicle : castorlab.vehicle.model.Vehicle
        The vehicle.
    handle : str, optional
        A handle name of ``vehicle``; None: ``"side-bar"`` if the vehicle has one, else the handle
        farthest from the center line (a trolley's side handle), else its first.

    Returns
    -------
    str
        The handle's name.

    Raises
    ------
    ParameterError
        If ``handle`` is not one of the vehicle's, or the vehicle has no handle.
    """
    if handle is not None:
        vehicle.handle(handle)  # refuses an unknown name, listing the vehicle's handles
        return handle
    names = [h.name for h in vehicle.handles]
    if not names:
        raise ParameterError(
            f"vehicle {vehicle.name or '(unnamed)'}: no [[handle]] to push it from; add one (name, x, y, z)"
        )
    if "side-bar" in names:
        return "side-bar"
    return max(vehicle.handles, key=lambda h: float(np.max(np.abs(h.y)))).name


def _lateral(handle_or_y) -> float:
    y = getattr(handle_or_y, "y", handle_or_y)
    return float(np.mean(y))


def caregiver_side(handle_or_y) -> str:
    """The side of the chair the caregiver pushing at a handle stands on.

    Parameters
    ----------
    handle_or_y : castorlab.vehicle.model.Handle or float, m
        The handle, or its lateral coordinate y (positive to the left; the mean of an array).

    Returns
    -------
    str
        ``"left"`` for y > 0, else ``"right"`` (a handle on the center line counts as the right).
    """
    return "left" if _lateral(handle_or_y) > 0 else "right"


def toward_caregiver(handle_or_y) -> float:
    """The sign of y on the caregiver's side: +1 for a handle on the left, -1 on the right.

    A distance from the center line toward the caregiver (a push-bar offset) is the handle's y
    times this sign.

    Parameters
    ----------
    handle_or_y : castorlab.vehicle.model.Handle or float, m
        The handle, or its lateral coordinate y (positive to the left).

    Returns
    -------
    float
        +1.0 or -1.0 (dimensionless), as :func:`caregiver_side` says left or right.
    """
    return 1.0 if caregiver_side(handle_or_y) == "left" else -1.0
