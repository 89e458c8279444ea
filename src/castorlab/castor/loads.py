"""Quasi-static loads on a massless castor (spec section 3).

Ground on castor at C: ``F_C = F_t t + F_n n + F_l l`` and a rolling-resistance
moment ``M_t t``; vehicle on castor at D: ``F_D`` and ``M_D``. With
``F_l = -f_r F_n``, ``M_t = -F_l r_w`` and a frictionless swivel bearing
(``M_D . w = 0``) the moment balance about D gives the closed form::

    F_t = -(M_t (t.w) + F_n (r x n).w + F_l (r x l).w) / (r x t).w,   r = r_C/D

and everything else follows from the force and moment balances. The castor
puts ``-F_D = F_C`` and ``-M_D`` (about D) on the vehicle.
"""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace

import numpy as np

from .._results import ResultMixin
from ..constants import MAX_LATERAL_FORCE_RATIO
from ..errors import ParameterError, ParameterTypeError, UndefinedStateError
from ..validation import broadcast_shapes, check_array, check_size
from .design import DESIGN_NAMES, Castor
from .geometry import contact_wrench, dot, geometry, lateral_force_ratio, moment_arm, undefined_mask

__all__ = ["Loads", "loads", "describe_undefined", "check_on_undefined"]

@dataclass(frozen=True, repr=False)
class Loads(ResultMixin):
    """Loads of a castor in quasi-static equilibrium (spec section 3).

    Scalar fields have the broadcast shape of the design and the state;
    vector fields add a trailing axis of length 3, in the vehicle frame B.

    Attributes
    ----------
    lateral_force : ndarray, N
        F_t, ground on castor along t (positive cant at swivel 0 gives a
        positive value).
    longitudinal_force : ndarray, N
        F_l = -f_r F_n, ground on castor along the rolling direction l.
    normal_force : ndarray, N
        F_n, ground on castor along n (the given load).
    rolling_resistance_moment : ndarray, N m
        M_t = -F_l r_w, ground on wheel about t.
    contact_force : ndarray (..., 3), N
        F_C, the whole ground force on the castor at C.
    force_on_vehicle : ndarray (..., 3), N
        -F_D, the force the castor puts on the vehicle at D (equals F_C).
    moment_on_vehicle : ndarray (..., 3), N m
        -M_D, the moment the castor puts on the vehicle, about D.
    swivel_bending_moment : ndarray, N m
        Magnitude of the part of M_D perpendicular to w (all of M_D, since
        the swivel bearing is frictionless).
    wheel_bearing_axial_load : ndarray, N
        Component along the spin axis s of the force the wheel bearing
        carries (F_C . s); at F_t = 0 it is sin(camber) F_n.
    wheel_bearing_radial_load : ndarray, N
        Magnitude of that force perpendicular to s.
    camber : ndarray, rad
        Wheel camber, ``sin(camber) = s.n``.
    undefined : ndarray of bool
        True where the equilibrium is undefined (only with
        ``on_undefined='nan'``; the other fields are NaN there).
    """

    lateral_force: np.ndarray
    longitudinal_force: np.ndarray
    normal_force: np.ndarray
    rolling_resistance_moment: np.ndarray
    contact_force: np.ndarray
    force_on_vehicle: np.ndarray
    moment_on_vehicle: np.ndarray
    swivel_bending_moment: np.ndarray
    wheel_bearing_axial_load: np.ndarray
    wheel_bearing_radial_load: np.ndarray
    camber: np.ndarray
    undefined: np.ndarray

    _VECTORS = ("contact_force", "force_on_vehicle", "moment_on_vehicle")


def describe_undefined(castor: Castor, mask, states: dict, what: str) -> str:
    """Message naming the first undefined state's design and state values.

    Parameters
    ----------
    castor : Castor
        The design (its values at the first undefined state are shown).
    mask : array_like of bool
        True where the state is undefined.
    states : dict of str to array_like
        State name -> values in SI units (e.g. ``swivel``, rad), broadcastable to ``mask``.
    what : str
        What is undefined (``'equilibrium'``), the start of the message.

    Returns
    -------
    str
        How many states are undefined, the first one's values (SI) and why.
    """
    mask = np.asarray(mask)
    index = np.unravel_index(int(np.argmax(mask)), mask.shape) if mask.ndim else ()
    values = {**castor.as_dict(), **states}
    shown = ", ".join(f"{name}={float(np.broadcast_to(v, mask.shape)[index]):.6g}"
                      for name, v in values.items())
    count = f"{int(mask.sum())} of {mask.size} states" if mask.ndim else "the state"
    return (f"{what} undefined at {count}, first at {shown} (SI units): the lateral force has no "
            "moment arm about the swivel axis ((r_C/D x t).w = 0, e.g. zero trail), the wheel plane is "
            f"parallel to the ground, or the state is ill-conditioned (|F_t| > {MAX_LATERAL_FORCE_RATIO:g} F_n: "
            "the moment arm nearly vanishes, and no tire holds that without sliding); pass on_undefined='nan' "
            "for NaN with a mask")


def check_on_undefined(on_undefined: str) -> None:
    """Raise :class:`~castorlab.errors.ParameterError` unless ``on_undefined`` is ``'raise'`` or ``'nan'``.

    Parameters
    ----------
    on_undefined : str
        The policy for undefined states a caller was given.
    """
    if on_undefined not in ("raise", "nan"):
        raise ParameterError(f"on_undefined = {on_undefined!r} is not allowed; use 'raise' or 'nan'")


#: states per block: large requests are solved block by block along their leading
#: axis so that the temporaries stay in cache (about twice as fast at 1e6 states)
BLOCK = 16384


def _solve(design, swivel, fn, fr) -> tuple[dict, np.ndarray]:
    """Closed-form equilibrium for one block; vectors as (x, y, z) component tuples.

    Every load is proportional to F_n, so the equilibrium is solved per newton of
    normal force and scaled at the end: intermediate products (|F_C|^2, ...) cannot
    overflow, and a result is infinite only if the load itself exceeds the float range.
    """
    g = geometry(design, swivel)
    arm = moment_arm(design, g)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        ratio = lateral_force_ratio(design, g, arm, fr)
    bad = undefined_mask(design, g, arm, ratio)
    with np.errstate(divide="ignore", invalid="ignore"):   # undefined states (no arm) become NaN, masked
        ft, fl, mt, fc, mv = contact_wrench(design, g, arm, 1.0, fr, np.where(bad, np.nan, ratio))
    axial = dot(fc, g.s)
    radial = np.sqrt(np.maximum(dot(fc, fc) - axial * axial, 0.0))
    with np.errstate(over="ignore", invalid="ignore"):
        out = dict(
            lateral_force=fn * ft, longitudinal_force=fn * fl, normal_force=fn, rolling_resistance_moment=fn * mt,
            contact_force=tuple(fn * c for c in fc), force_on_vehicle=tuple(fn * c for c in fc),
            moment_on_vehicle=tuple(fn * m for m in mv), swivel_bending_moment=fn * _norm(mv),
            wheel_bearing_axial_load=fn * axial, wheel_bearing_radial_load=fn * radial,
            camber=np.where(bad, np.nan, np.arcsin(np.clip(g.sin_camber, -1.0, 1.0))))
    return out, bad


def _norm(v):
    """|v| of an (x, y, z) tuple; hypot only where the square overflows (a design beyond about 1e150 m)."""
    with np.errstate(over="ignore", invalid="ignore"):
        norm = np.sqrt(dot(v, v))
    if np.all(np.isfinite(norm) | np.isnan(norm)):
        return norm
    return np.hypot(np.hypot(v[0], v[1]), v[2])


def _blocks(shape, inputs: dict):
    """Yield (slice along axis 0, inputs for that block); one block for small requests."""
    size = int(np.prod(shape)) if shape else 1
    if size <= 2 * BLOCK or shape[0] == 1:
        yield Ellipsis, inputs
        return
    step = max(1, BLOCK // max(1, size // shape[0]))
    for start in range(0, shape[0], step):
        part = slice(start, start + step)
        # only inputs that run along axis 0 are sliced; the rest broadcast as they are
        yield part, {k: (v[part] if np.ndim(v) == len(shape) and np.shape(v)[0] > 1 else v)
                     for k, v in inputs.items()}


def loads(castor: Castor, swivel, normal_force, rolling_resistance=0.0, *,
          on_undefined: str = "raise") -> Loads:
    """Solve the quasi-static equilibrium of spec section 3.

    Parameters
    ----------
    castor : Castor
        The design; its fields broadcast with the state arguments.
    swivel : float or array_like, rad
        Swivel angle of the fork.
    normal_force : float or array_like, N
        Normal force F_n of the ground on the wheel, >= 0.
    rolling_resistance : float or array_like, optional
        Rolling-resistance coefficient f_r, 0 <= f_r < 1 (dimensionless); default 0.
    on_undefined : {'raise', 'nan'}, optional
        What to do where the equilibrium is undefined: raise
        :class:`~castorlab.errors.UndefinedStateError` (default) naming the
        offending values, or return NaN there with ``undefined`` set.

    Notes
    -----
    A state is undefined where the wheel lies flat, where the lateral force
    has no moment arm about the swivel axis, or past the conditioning limit
    ``|F_t| > MAX_LATERAL_FORCE_RATIO * F_n`` (:mod:`castorlab.constants`,
    ``docs/limits.md``). At most :data:`~castorlab.constants.MAX_STATES` states
    are solved in one call.

    Returns
    -------
    Loads
        Named fields, broadcast over design and state.
    """
    check_on_undefined(on_undefined)
    if not isinstance(castor, Castor):
        raise ParameterTypeError(f"castor: expected a Castor, got {type(castor).__name__}")
    swivel = check_array("swivel", swivel, kind="angle")
    fn = check_array("normal_force", normal_force, "nonnegative", kind="force")
    fr = check_array("rolling_resistance", rolling_resistance, "fraction")
    shape = broadcast_shapes("loads", castor=castor.shape, swivel=swivel, normal_force=fn, rolling_resistance=fr)
    check_size("loads", shape)
    inputs = {**castor.as_dict(), "swivel": swivel, "fn": fn, "fr": fr}
    out = {name: np.empty((*shape, 3) if name in Loads._VECTORS else shape) for name in _OUTPUTS}
    undefined = np.empty(shape, dtype=bool)
    for part, block in _blocks(shape, inputs):
        design = SimpleNamespace(**{name: block[name] for name in DESIGN_NAMES})
        values, bad = _solve(design, block["swivel"], block["fn"], block["fr"])
        undefined[part] = bad
        for name, value in values.items():
            if name in Loads._VECTORS:
                for axis in range(3):
                    out[name][part][..., axis] = value[axis]
            else:
                out[name][part] = value
    overflow = False
    # every load is at most about 12 F_n max(1 m, castor size): check for overflow only where that can reach 1e308
    size = np.max(castor.wheel_radius + castor.stem_length + castor.trail + np.abs(castor.lateral_trail), initial=1.0)
    if np.max(fn, initial=0.0) > 1e290 / max(1.0, float(size)):
        finite = np.isfinite(out["lateral_force"]) & np.isfinite(out["swivel_bending_moment"]) \
            & np.isfinite(out["wheel_bearing_radial_load"]) & np.isfinite(out["moment_on_vehicle"]).all(axis=-1) \
            & np.isfinite(out["rolling_resistance_moment"]) & np.isfinite(out["contact_force"]).all(axis=-1)
        overflow = ~undefined & ~finite
    if np.any(overflow):
        first = float(np.broadcast_to(fn, shape)[np.unravel_index(int(np.argmax(overflow)), shape)]) if shape else fn
        raise ParameterError(f"loads: the loads at normal_force = {first:.6g} N on a castor of size up to "
                             f"{float(size):.3g} m exceed the float range (about 1.8e308)")
    if on_undefined == "raise" and undefined.any():
        raise UndefinedStateError(
            describe_undefined(castor, undefined, {"swivel": swivel, "normal_force": fn,
                                                   "rolling_resistance": fr}, "equilibrium"),
            mask=undefined)
    for name in Loads._VECTORS:
        out[name][undefined] = np.nan
    out["longitudinal_force"][undefined] = np.nan
    out["rolling_resistance_moment"][undefined] = np.nan
    return Loads(**out, undefined=undefined)


_OUTPUTS = tuple(f for f in Loads.__dataclass_fields__ if f != "undefined")
