"""A castor rolling steadily straight on a compliant tire (spec section 8).

The mount point D moves along b1; the swivel settles where the moment of the ground's wrench about
the swivel axis vanishes, the lateral force being the one the tire (:class:`~castorlab.castor.tire.Tire`)
makes at its slip and camber. :func:`tire_steady_state` finds that swivel next to the no-slip one
(:func:`~castorlab.castor.swivel.steady_swivel`) and reports the slip, the camber thrust, the
induced drag and the friction margin there; an infinitely stiff tire gives the no-slip model.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._results import ResultMixin
from ..errors import ParameterError, ParameterTypeError, UndefinedStateError
from ..numbers import ARRAYS
from ..roots import find_root
from ..validation import broadcast_shapes, check_array
from .design import Castor
from .frames import castor_frames
from .loads import loads
from .swivel import steady_swivel
from .tire import Tire, _tire_law, camber_of, swivel_moment

__all__ = ["TireSteadyState", "tire_steady_state"]


@dataclass(frozen=True, repr=False)
class TireSteadyState(ResultMixin):
    """A castor on a compliant tire, its mount moving straight ahead at constant speed.

    Attributes
    ----------
    swivel : ndarray, rad
        Steady swivel angle with the tire.
    no_slip_swivel : ndarray, rad
        Steady swivel angle of the no-slip model (the limit of a rigid tire).
    swivel_change : ndarray, rad
        ``swivel - no_slip_swivel``.
    slip_angle : ndarray, rad
        Slip angle alpha the tire runs at (from l to the contact point's velocity, about n).
    lateral_force : ndarray, N
        F_t along t: ``C_alpha * alpha_eff + C_gamma * camber``.
    camber : ndarray, rad
        Camber of the wheel.
    camber_thrust : ndarray, N
        The part ``C_gamma * camber`` of the lateral force.
    camber_share : ndarray
        Dimensionless share ``camber_thrust / lateral_force`` (NaN where the lateral force is 0).
    induced_drag : ndarray, N
        Component of the lateral force against the direction of travel
        (``-F_t t.b1``): the extra rolling resistance that slip costs.
    friction_margin : ndarray
        Dimensionless share ``1 - |F_t t + F_l l| / (friction_coefficient * F_n)``: the share of
        the friction limit still unused (negative: the tire slides).
    undefined : ndarray of bool
        True where no steady straight rolling exists (only with
        ``on_undefined='nan'``; the other fields are NaN there).
    """

    swivel: np.ndarray
    no_slip_swivel: np.ndarray
    swivel_change: np.ndarray
    slip_angle: np.ndarray
    lateral_force: np.ndarray
    camber: np.ndarray
    camber_thrust: np.ndarray
    camber_share: np.ndarray
    induced_drag: np.ndarray
    friction_margin: np.ndarray
    undefined: np.ndarray


#: rad: the steady swivel with a tire is searched this far either side of the no-slip one
_SEARCH = 0.6


_SEARCH_POINTS = 24


def _tire_residual(swivel, castor, fn, fr, cc, cg, tp, mu):
    # swivel moment with the tire force of steady rolling (speed cancels: alpha = -t_x / |l_x|)
    g = castor_frames(ARRAYS, castor, swivel)
    force = _tire_law(cc, cg, mu, -g.t[0] / np.abs(g.l[0]), camber_of(g), fn, fr)
    return swivel_moment(castor, g, force, fn, fr, tp)


def tire_steady_state(
    castor: Castor, tire: Tire, normal_force, rolling_resistance=0.0, *, on_undefined: str = "raise"
) -> TireSteadyState:
    """Steady straight rolling of a castor on a compliant tire.

    The mount point D moves along b1; the swivel settles where the moment of
    the ground's wrench about the swivel axis vanishes, the lateral force being
    the one the tire makes at its slip and camber. The speed drops out.

    Parameters
    ----------
    castor : Castor
        The design(s).
    tire : Tire
        The tire (fields broadcast with the design).
    normal_force : float or array_like, N
        Normal force F_n > 0.
    rolling_resistance : float or array_like, optional
        Rolling-resistance coefficient f_r >= 0 (default 0).
    on_undefined : {'raise', 'nan'}, optional
        Where the friction-limited tire cannot hold the castor trailing (its
        moment about the swivel axis stays below what the normal force and the
        rolling resistance ask for, e.g. a very short trail on a canted axis):
        raise :class:`~castorlab.errors.UndefinedStateError` (default), or
        return NaN there with ``undefined`` set.

    Returns
    -------
    TireSteadyState
        Broadcast over the design, the tire and the loads.
    """
    fn, fr = _checked(castor, tire, normal_force, rolling_resistance, on_undefined)
    rigid = tire.rigid
    stiffness = np.where(rigid, 1.0, tire.cornering_coefficient)  # rigid: solved by the loads below
    params = (fn, fr, stiffness, tire.camber_coefficient, tire.pneumatic_trail, tire.friction_coefficient)
    shape = broadcast_shapes(
        "tire_steady_state", castor=castor.shape, normal_force=fn, rolling_resistance=fr, **tire.as_dict()
    )
    no_slip = np.broadcast_to(steady_swivel(castor, 0.0, 0.0, on_undefined="nan"), shape)
    if np.any(np.isnan(no_slip)) and on_undefined == "raise":
        steady_swivel(castor, 0.0, 0.0)  # raises naming the design that does not trail
    root, found = _swivel_with_tire(castor, no_slip, params, shape)
    rigid = np.broadcast_to(rigid, shape)
    swivel = np.where(rigid, no_slip, root)
    undefined = np.isnan(no_slip) | (~rigid & ~found)
    if np.any(undefined) and on_undefined == "raise":
        first = np.unravel_index(int(np.argmax(undefined)), shape) if shape else ()
        shown = ", ".join(f"{k}={float(np.broadcast_to(v, shape)[first]):.6g}" for k, v in castor.as_dict().items())
        raise UndefinedStateError(
            f"no steady straight rolling at {int(undefined.sum())} of {undefined.size} states, first at {shown} "
            "(SI units): the friction-limited tire cannot make the moment about the swivel axis that holds "
            "the castor trailing; pass on_undefined='nan' for NaN with a mask",
            mask=undefined,
        )
    swivel = np.where(undefined, np.nan, swivel)
    return _state(castor, tire, swivel, no_slip, undefined, rigid, stiffness, fn, fr, shape)


def _checked(castor, tire, normal_force, rolling_resistance, on_undefined) -> tuple:
    """The arguments of :func:`tire_steady_state` checked: the normal force and rolling resistance as arrays."""
    if not isinstance(castor, Castor):
        raise ParameterTypeError(f"castor: expected a castorlab Castor, got {type(castor).__name__}")
    if not isinstance(tire, Tire):
        raise ParameterError(f"tire: expected a castorlab Tire, got {type(tire).__name__}")
    if on_undefined not in ("raise", "nan"):
        raise ParameterError(f"on_undefined = {on_undefined!r} is not allowed; use 'raise' or 'nan'")
    fn = check_array("normal_force", normal_force, "positive")
    fr = check_array("rolling_resistance", rolling_resistance, "nonnegative")
    if np.any(np.asarray(fr) >= np.asarray(tire.friction_coefficient)):
        raise ParameterError(
            f"rolling_resistance = {rolling_resistance!r} must be below the tire's "
            f"friction_coefficient = {tire.friction_coefficient!r}: friction leaves no lateral force"
        )
    return fn, fr


def _swivel_with_tire(castor, no_slip, params, shape) -> tuple:
    """The steady swivel on the tire nearest the no-slip one, and where a root was bracketed.

    The tire's restoring moment grows steeply away from the no-slip orientation, so the steady
    swivel lies close by; a grid brackets the stable root (the moment falls through zero) nearest
    to it, since a saturating tire can add far roots.
    """
    args = (castor, *(np.broadcast_to(np.asarray(p, dtype=float), shape) for p in params))
    offsets = np.linspace(-_SEARCH, _SEARCH, 2 * _SEARCH_POINTS + 1).reshape((-1,) + (1,) * len(shape))
    grid = no_slip + offsets
    values = _tire_residual(grid, *args)
    falls = (values[:-1] >= 0) & (values[1:] < 0)
    distance = np.where(falls, np.abs(offsets[:-1] + offsets[1:]), np.inf)
    k = np.argmin(distance, axis=0)
    found = np.take_along_axis(falls, k[None], axis=0)[0]
    low = np.take_along_axis(np.broadcast_to(grid[:-1], values[:-1].shape), k[None], axis=0)[0]
    high = np.take_along_axis(np.broadcast_to(grid[1:], values[1:].shape), k[None], axis=0)[0]
    low, high = np.where(found, low, 0.0), np.where(found, high, 0.0)  # no root: a placeholder
    return find_root(_tire_residual, low, high, xtol=1e-14, args=args), found


def _state(castor, tire, swivel, no_slip, undefined, rigid, stiffness, fn, fr, shape) -> TireSteadyState:
    """The tire's slip, forces and friction margin at the steady swivel."""
    g = castor_frames(ARRAYS, castor, swivel)
    alpha = np.where(rigid, 0.0, -g.t[0] / np.abs(g.l[0]))
    camber = camber_of(g)
    thrust = tire.camber_coefficient * fn * camber
    force = _tire_law(stiffness, tire.camber_coefficient, tire.friction_coefficient, alpha, camber, fn, fr)
    if np.any(rigid):
        # a rigid tire supplies the equilibrium force: the quasi-static loads
        force = np.where(rigid, loads(castor, swivel, fn, fr, on_undefined="nan").lateral_force, force)
    fl = -fr * fn
    contact = np.hypot(force, fl)
    with np.errstate(invalid="ignore", divide="ignore"):
        share = np.where(force != 0, thrust / np.where(force != 0, force, 1.0), np.nan)
    return TireSteadyState(
        swivel=np.asarray(swivel, dtype=float),
        no_slip_swivel=np.asarray(no_slip, dtype=float),
        swivel_change=np.asarray(swivel - no_slip, dtype=float),
        slip_angle=np.arctan(alpha) * np.ones(shape),
        lateral_force=force * np.ones(shape),
        camber=camber * np.ones(shape),
        camber_thrust=thrust * np.ones(shape),
        camber_share=share * np.ones(shape),
        induced_drag=-force * g.t[0] * np.ones(shape),
        friction_margin=(1.0 - contact / (tire.friction_coefficient * fn)) * np.ones(shape),
        undefined=np.broadcast_to(undefined, shape).copy(),
    )
