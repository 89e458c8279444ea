"""Whether a wheel lifts off: the checks every vehicle analysis makes of its normal forces."""

from __future__ import annotations

import numpy as np

from ..constants import LIFT_OFF_TOL
from ..errors import ParameterError, UndefinedStateError

__all__ = ["check_on_undefined", "clip_rounding", "lift_off"]


def check_on_undefined(on_undefined) -> None:
    """Raise unless ``on_undefined`` is one of the two policies.

    Parameters
    ----------
    on_undefined : str
        ``'raise'`` or ``'nan'``.

    Returns
    -------
    None
        Raises :class:`~castorlab.errors.ParameterError` for anything else.
    """
    if on_undefined not in ("raise", "nan"):
        raise ParameterError(f"on_undefined = {on_undefined!r} is not allowed; use 'raise' or 'nan'")


def clip_rounding(normal: np.ndarray) -> np.ndarray:
    """Normal forces with negatives that are zero to rounding set to 0.

    Parameters
    ----------
    normal : ndarray, N
        Normal forces, wheels on the leading axis.

    Returns
    -------
    ndarray, N
    """
    scale = LIFT_OFF_TOL * np.abs(normal).sum(axis=0)
    return np.where((normal < 0) & (normal >= -scale), 0.0, normal)


def lift_off(names, normal: np.ndarray, where, count: bool = True) -> None:
    """Raise naming the wheel and its margin if a normal force is negative beyond rounding.

    ``normal`` has the wheels on its leading axis; ``where`` names the maneuver, or is a
    function of the flat index of the worst state that does. The margin is how far the worst
    normal force lies below zero, also as a share of the total load; ``count`` adds how many
    states lift off.

    Parameters
    ----------
    names : tuple of str
        The wheels' names, rear left and right first (:attr:`castorlab.vehicle.chair.Chair.names`).
    normal : ndarray, N
        Normal forces, wheels on the leading axis.
    where : str or callable
        The maneuver, or a function of the worst state's flat index that names it.
    count : bool, optional
        Say how many states lift off (default True).

    Returns
    -------
    None
        Raises :class:`~castorlab.errors.UndefinedStateError` where a wheel lifts off.
    """
    total = np.abs(normal).sum(axis=0)
    lifted = normal < -LIFT_OFF_TOL * total
    if not np.any(lifted):
        return
    flat = normal.reshape(normal.shape[0], -1)
    share = flat / np.broadcast_to(total, normal.shape[1:]).reshape(-1)
    wheel, state = np.unravel_index(int(np.argmin(share)), share.shape)
    states = np.any(lifted, axis=0)
    counted = f" (the worst of {int(states.sum())} of {states.size} states)" if count and states.size > 1 else ""
    raise UndefinedStateError(
        f"wheel {names[wheel]} lifts off in {where(state) if callable(where) else where}{counted}: its "
        f"normal force would be {float(flat[wheel, state]):.4g} N, {100 * float(-share[wheel, state]):.3g} % of "
        "the total normal load below zero; the vehicle tips",
        mask=states,
    )
