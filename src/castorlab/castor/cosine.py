"""The cosine approximation of the lateral force (spec section 4).

For a small cant (and a small rake, which acts like a cant turned by 90
degrees of swivel) virtual work on a steady trajectory gives::

    F_t ~= F_n (cant cos(swivel) + rake sin(swivel))

It ignores rolling resistance, bank, lateral trail and the nonlinear motion of
the contact point. :func:`cosine_difference` reports how far it is from the
full model for any design.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._results import ResultMixin
from ..errors import ParameterError, ParameterTypeError
from ..validation import broadcast_shapes, check_array, check_size
from .design import Castor
from .loads import loads

__all__ = ["cosine_lateral_force", "cosine_difference", "CosineDifference"]


def cosine_lateral_force(cant, swivel, normal_force, rake=0.0):
    """Lateral force of the cosine approximation, ``F_n (cant cos(swivel) + rake sin(swivel))``.

    Parameters
    ----------
    cant : float or array_like, rad
        Cant of the swivel axis, ``|cant| < pi/2`` (meant to be small).
    swivel : float or array_like, rad
        Swivel angle.
    normal_force : float or array_like, N
        Normal force F_n >= 0.
    rake : float or array_like, rad, optional
        Rake of the swivel axis (small-rake generalization); default 0.

    Returns
    -------
    ndarray or float, N
        Approximate F_t, same sign convention as :attr:`Loads.lateral_force`.
    """
    cant = check_array("cant", cant, "angle")
    rake = check_array("rake", rake, "angle")
    swivel = check_array("swivel", swivel, kind="angle")
    normal_force = check_array("normal_force", normal_force, "nonnegative", kind="force")
    check_size(
        "cosine_lateral_force",
        broadcast_shapes("cosine_lateral_force", cant=cant, rake=rake, swivel=swivel, normal_force=normal_force),
    )
    return normal_force * (cant * np.cos(swivel) + rake * np.sin(swivel))


@dataclass(frozen=True, repr=False)
class CosineDifference(ResultMixin):
    """Full model minus cosine approximation of F_t/F_n over the swivel circle.

    Attributes
    ----------
    max_difference : ndarray, 1
        Largest absolute difference of the normalized lateral force (dimensionless).
    rms_difference : ndarray, 1
        Root mean square of the difference over the circle (dimensionless).
    swivel_of_max : ndarray, rad
        Swivel angle where the largest difference occurs.
    """

    max_difference: np.ndarray
    rms_difference: np.ndarray
    swivel_of_max: np.ndarray


def cosine_difference(castor: Castor, rolling_resistance=0.0, *, samples: int = 3600) -> CosineDifference:
    """Compare the full model with the cosine approximation over a full turn.

    Parameters
    ----------
    castor : Castor
        Design(s); the comparison broadcasts over its fields.
    rolling_resistance : float or array_like, optional
        Rolling-resistance coefficient (dimensionless) used in the full model
        (the published comparison used 0.025).
    samples : int, optional
        Evenly spaced swivel angles over [-pi, pi); default 3600 (0.1 degree).
        ``samples`` times the number of designs may be at most
        :data:`~castorlab.constants.MAX_STATES`.

    Returns
    -------
    CosineDifference
        Normalized differences (both forces divided by F_n).
    """
    if not isinstance(castor, Castor):
        raise ParameterTypeError(f"castor: expected a Castor, got {type(castor).__name__}")
    if isinstance(samples, bool) or not isinstance(samples, (int, np.integer)) or samples < 8:
        raise ParameterError(f"samples = {samples!r} is not allowed; use an integer >= 8")
    samples = int(samples)
    rolling_resistance = check_array("rolling_resistance", rolling_resistance, "fraction")
    shape = broadcast_shapes("cosine_difference", castor=castor.shape, rolling_resistance=rolling_resistance)
    check_size("cosine_difference", (samples, *shape))
    swivel = np.linspace(-math.pi, math.pi, samples, endpoint=False).reshape((samples,) + (1,) * len(shape))
    full = loads(castor, swivel, 1.0, rolling_resistance).lateral_force
    approx = cosine_lateral_force(castor.cant, swivel, 1.0, castor.rake)
    difference = np.broadcast_to(full - approx, (samples, *shape))
    k = np.argmax(np.abs(difference), axis=0)
    return CosineDifference(
        max_difference=np.take_along_axis(np.abs(difference), k[None], axis=0)[0],
        rms_difference=np.sqrt(np.mean(difference**2, axis=0)),
        swivel_of_max=swivel.reshape(-1)[k],
    )
