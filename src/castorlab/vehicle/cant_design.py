"""Design of cant (and rake) for a push location (spec section 8).

:func:`zero_moment_cant` finds the cant of one castor that makes the
caregiver's free moment zero in a maneuver (straight motion by default),
vectorized over any array-valued vehicle parameters with SciPy's elementwise
bracketing root finder. :func:`design_for_profile` minimizes the weighted RMS
free moment over a use profile with :func:`scipy.optimize.least_squares`,
with bounds, for cant or cant and rake, on a chosen castor or the best one.
:func:`design_chart` gives the required cant against push-bar offset for
several castor load fractions.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass, replace

import numpy as np

from .._results import ResultMixin
from ..errors import ParameterError, UndefinedStateError
from ..validation import check_instance
from .model import Handle, Vehicle
from .steady import STRAIGHT, Maneuver, steady_state

__all__ = ["CantDesign", "ProfileDesign", "DesignChart", "zero_moment_cant", "design_for_profile",
           "design_chart", "DEFAULT_BOUNDS"]

DEFAULT_BOUNDS = (-0.5, 0.5)  # rad; beyond about 0.3 rad the cosine approximation is poor anyway

_PARAMS = ("handle_x", "handle_y", "com_x", "com_y", "com_z", "mass")


def _params(vehicle: Vehicle, handle: Handle) -> dict:
    (cx, cy, cz) = vehicle.center_of_mass
    return dict(handle_x=handle.x, handle_y=handle.y, com_x=cx, com_y=cy, com_z=cz, mass=vehicle.mass)


def _with(vehicle: Vehicle, handle: Handle, castor: int, cant, rake, values: dict):
    moved = replace(vehicle, mass=values["mass"],
                    center_of_mass=(values["com_x"], values["com_y"], values["com_z"]))
    changes = {"cant": cant} if rake is None else {"cant": cant, "rake": rake}
    return moved.with_castor(castor, **changes), Handle(handle.name, values["handle_x"], values["handle_y"], handle.z)


@dataclass(frozen=True, repr=False)
class CantDesign(ResultMixin):
    """Cant that zeroes the free moment in one maneuver.

    Attributes
    ----------
    cant : ndarray, rad
        Required cant of the designed castor (NaN where none lies in the bounds).
    free_moment : ndarray, N m
        Residual free moment at that cant (about zero where found).
    push_force : ndarray, N
        Push force at that cant.
    found : ndarray of bool
        False where the bounds hold no root (the free moment has one sign).
    castor : int
        Index of the designed castor in ``vehicle.castors``.
    """

    cant: np.ndarray
    free_moment: np.ndarray
    push_force: np.ndarray
    found: np.ndarray
    castor: int


def _check_castor(vehicle: Vehicle, castor) -> int:
    check_instance("vehicle", vehicle, Vehicle)
    if isinstance(castor, (bool, np.bool_)) or not isinstance(castor, (int, np.integer)) \
            or not 0 <= castor < len(vehicle.castors):
        raise ParameterError(f"castor = {castor!r} is not allowed; use an index from 0 to {len(vehicle.castors) - 1}")
    return int(castor)


def _check_bounds(bounds, name="bounds"):
    if isinstance(bounds, (str, bytes)) or not hasattr(bounds, "__len__") or len(bounds) != 2 \
            or any(isinstance(b, (bool, np.bool_)) or not isinstance(b, numbers.Real) for b in bounds):
        raise ParameterError(f"{name} = {bounds!r} is not allowed; use (low, high) with -pi/2 < low < high < pi/2")
    low, high = (float(b) for b in bounds)
    if not (-np.pi / 2 < low < high < np.pi / 2):
        raise ParameterError(f"{name} = {bounds!r} is not allowed; use (low, high) with -pi/2 < low < high < pi/2")
    return low, high


def zero_moment_cant(vehicle: Vehicle, handle="side-bar", maneuver: Maneuver = STRAIGHT, *, castor: int = 0,
                     bounds=DEFAULT_BOUNDS) -> CantDesign:
    """Cant of castor ``castor`` that makes the free moment zero.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle; its mass, center of mass and the handle position may be arrays.
    handle : str or Handle, optional
        Push location (default ``"side-bar"``).
    maneuver : Maneuver, optional
        Default: straight forward at 0.83 m/s.
    castor : int, optional
        Which castor to cant (default 0); the others keep their design.
    bounds : (float, float), rad, optional
        Search interval for the cant.

    Returns
    -------
    CantDesign
        The cant, residual free moment and push force, broadcast over the parameters.
    """
    from scipy.optimize import elementwise

    index = _check_castor(vehicle, castor)
    low, high = _check_bounds(bounds)
    handle = vehicle.handle(handle)
    params = _params(vehicle, handle)
    shape = np.broadcast_shapes(*(np.shape(p) for p in params.values()))
    args = tuple(np.broadcast_to(np.asarray(params[k], dtype=float), shape) for k in _PARAMS)

    def free_moment(cant, *values):
        moved, where = _with(vehicle, handle, index, cant, None, dict(zip(_PARAMS, values)))
        return steady_state(moved, maneuver, where).free_moment

    f_low, f_high = free_moment(np.full(shape, low), *args), free_moment(np.full(shape, high), *args)
    found = np.sign(f_low) != np.sign(f_high)
    if shape == () and found:
        # one design: SciPy's compiled Brent solver has far less overhead per call
        from scipy.optimize import brentq

        root = brentq(lambda c: float(free_moment(c, *args)), low, high, xtol=1e-12)
    else:
        root = elementwise.find_root(free_moment, (np.full(shape, low), np.full(shape, high)), args=args,
                                     tolerances=dict(xatol=1e-12, xrtol=0.0, fatol=0.0, frtol=0.0)).x
    cant = np.where(found, root, np.nan)
    moved, where = _with(vehicle, handle, index, np.where(found, cant, 0.0), None, dict(zip(_PARAMS, args)))
    final = steady_state(moved, maneuver, where)
    return CantDesign(cant=cant, free_moment=np.where(found, final.free_moment, np.nan),
                      push_force=np.where(found, final.push_force, np.nan), found=found, castor=index)


@dataclass(frozen=True, repr=False)
class ProfileDesign(ResultMixin):
    """Design that minimizes the weighted RMS free moment over a use profile.

    Attributes
    ----------
    castor : int
        Index of the designed castor.
    cant : float, rad
        Designed cant.
    rake : float, rad
        Designed rake (the castor's own rake if rake was not a variable).
    rms_free_moment : float, N m
        Weighted RMS of the free moment over the profile at the design.
    free_moment : ndarray (n_maneuvers,), N m
        Residual free moment in each maneuver.
    push_force : ndarray (n_maneuvers,), N
        Push force in each maneuver.
    maneuvers : tuple of str
        Labels of the maneuvers, in order.
    success : bool
        Whether the optimizer reported convergence.
    message : str
        The optimizer's message.
    """

    castor: int
    cant: float
    rake: float
    rms_free_moment: float
    free_moment: np.ndarray
    push_force: np.ndarray
    maneuvers: tuple
    success: bool
    message: str


def design_for_profile(vehicle: Vehicle, profile, handle="side-bar", *, variables=("cant",), castor=None,
                       bounds=DEFAULT_BOUNDS, rake_bounds=DEFAULT_BOUNDS) -> ProfileDesign:
    """Cant (or cant and rake) minimizing the weighted RMS free moment over ``profile``.

    Parameters
    ----------
    vehicle : Vehicle
        A vehicle with scalar fields.
    profile : sequence of Maneuver
        The use profile; each maneuver's ``weight`` weighs its squared free moment.
    handle : str or Handle, optional
        Push location (default ``"side-bar"``).
    variables : ('cant',) or ('cant', 'rake'), optional
        What to design.
    castor : int or None, optional
        Which castor to design; None tries each and keeps the best.
    bounds, rake_bounds : (float, float), rad, optional
        Bounds of cant and rake.

    Returns
    -------
    ProfileDesign
        The design, its RMS free moment and the residual per maneuver.
    """
    from scipy.optimize import least_squares

    profile = tuple(profile)
    if not profile or not all(isinstance(m, Maneuver) for m in profile):
        raise ParameterError("profile: give one or more Maneuver objects")
    variables = tuple(variables)
    if variables not in (("cant",), ("cant", "rake")):
        raise ParameterError(f"variables = {variables!r} is not allowed; use ('cant',) or ('cant', 'rake')")
    weights = np.array([float(m.weight) for m in profile])
    if weights.sum() <= 0:
        raise ParameterError("profile: the maneuver weights sum to zero")
    scale = np.sqrt(weights / weights.sum())
    handle = vehicle.handle(handle)
    lows, highs = zip(*([_check_bounds(bounds)] + ([_check_bounds(rake_bounds, "rake_bounds")]
                                                    if len(variables) == 2 else [])))
    candidates = range(len(vehicle.castors)) if castor is None else [_check_castor(vehicle, castor)]
    best = None
    for index in candidates:
        def evaluate(x, index=index):
            changes = dict(zip(variables, x))
            moved = vehicle.with_castor(index, **changes)
            states = [steady_state(moved, m, handle) for m in profile]
            return np.array([float(s.free_moment) for s in states]), np.array([float(s.push_force) for s in states])

        start = np.clip([0.0] * len(variables), lows, highs)
        try:
            fit = least_squares(lambda x: scale * evaluate(x)[0], start, bounds=(lows, highs), xtol=1e-12,
                                ftol=1e-12, gtol=1e-12)
        except UndefinedStateError as error:
            raise UndefinedStateError(f"castor {index}: {error}") from None
        moments, pushes = evaluate(fit.x)
        design = ProfileDesign(
            castor=index, cant=float(fit.x[0]),
            rake=float(fit.x[1]) if len(variables) == 2 else float(np.asarray(vehicle.castors[index].castor.rake)),
            rms_free_moment=float(np.sqrt(np.sum(weights * moments ** 2) / weights.sum())),
            free_moment=moments, push_force=pushes, maneuvers=tuple(m.label for m in profile),
            success=bool(fit.success), message=str(fit.message))
        if best is None or design.rms_free_moment < best.rms_free_moment:
            best = design
    return best


@dataclass(frozen=True, repr=False)
class DesignChart(ResultMixin):
    """Required cant against push-bar offset for several castor load fractions.

    Attributes
    ----------
    offset : ndarray (n_offsets,), m
        Lateral offset of the push point to the right of the centerline (handle y = -offset).
    load_fraction : ndarray (n_fractions,)
        Share of the total normal load carried by the designed castor.
    cant : ndarray (n_fractions, n_offsets), rad
        Cant that zeroes the free moment in straight motion (NaN outside the bounds).
    """

    offset: np.ndarray
    load_fraction: np.ndarray
    cant: np.ndarray


def design_chart(vehicle: Vehicle, offsets, load_fractions, handle="side-bar", *, castor: int = 0,
                 bounds=DEFAULT_BOUNDS) -> DesignChart:
    """Required cant for straight motion against push-bar offset and castor load fraction.

    The push point keeps the handle's x; its y is ``-offset``. The load
    fraction is set by moving the center of mass along b1 (the castor's share
    of the load is affine in that position, so two evaluations fix it).

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle.
    offsets : array_like, m
        Push-bar offsets to the right of the centerline.
    load_fractions : array_like
        Castor load fractions, each in (0, 1).
    handle : str or Handle, optional
        The handle whose x is used (default ``"side-bar"``).
    castor : int, optional
        The designed castor.
    bounds : (float, float), rad, optional
        Search interval for the cant.

    Returns
    -------
    DesignChart
        The chart; ``cant[i, j]`` for load fraction i and offset j.
    """
    from ..validation import check_array

    offsets = np.atleast_1d(check_array("offsets", offsets))
    fractions = np.atleast_1d(check_array("load_fractions", load_fractions))
    if np.any((fractions <= 0) | (fractions >= 1)):
        raise ParameterError(f"load_fractions = {load_fractions!r}: each must lie in (0, 1)")
    index = _check_castor(vehicle, castor)
    base = vehicle.handle(handle)
    cx, cy, cz = vehicle.center_of_mass
    share = [steady_state(replace(vehicle, center_of_mass=(x, cy, cz)), STRAIGHT, base).normal_force[..., 2 + index]
             / (vehicle.weight) for x in (0.0, 0.1)]
    com_x = 0.1 * (fractions - share[0]) / (share[1] - share[0])
    chart_vehicle = replace(vehicle, center_of_mass=(com_x[:, None], cy, cz))
    where = Handle(base.name, base.x, -offsets[None, :], base.z)
    result = zero_moment_cant(chart_vehicle, where, STRAIGHT, castor=index, bounds=bounds)
    return DesignChart(offset=offsets, load_fraction=fractions, cant=result.cant)
