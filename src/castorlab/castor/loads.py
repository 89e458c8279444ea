"""Quasi-static loads on a massless castor (spec section 3).

Ground on castor at C: ``F_C = F_t t + F_n n + F_l l`` and a rolling-resistance
moment ``M_t t``; vehicle on castor at D: ``F_D`` and ``M_D``. With
``F_l = -f_r F_n``, ``M_t = -F_l r_w`` and a frictionless swivel bearing
(``M_D . w = 0``) the moment balance about D gives the closed form::

    F_t = -(M_t (t.w) + F_n (r x n).w + F_l (r x l).w) / (r x t).w,   r = r_C/D

and everything else follows from the force and moment balances. The castor
puts ``-F_D = F_C`` and ``-M_D`` (about D) on the vehicle.

How it is computed (the speed matters: root finders and the web designer ask for one state at a
time, sweeps for millions). For a fixed design every vector of spec section 2 that does not
involve the rolling direction is *linear* in ``(1, cos(swivel), sin(swivel))``, so a design is a
small coefficient table and a block of states its product with the powers of ``cos(swivel)`` and
``sin(swivel)``. Two kernels use that (``docs/model.md``, "How the loads are computed"):

- :mod:`~castorlab.castor.loads_polynomial`: one design, one rolling resistance and one normal
  force (the common request). Every load per newton is ``(cos P0 + Q) / (cos d)`` with
  trigonometric polynomials of degree four, ``cos`` the camber's cosine; one matrix product and a
  few stacked operations give them all, written straight into the result.
- :mod:`~castorlab.castor.loads_kernel`: anything else (a grid of designs, arrays of load or
  rolling resistance, a bank that turns the rolling direction over): the linear rows from one
  product, then a short chain of ``out=`` operations per state. One state takes its algebra in
  plain floats (:func:`~castorlab.castor.loads_kernel.loads_point`).

The result is one packed array, its fields are views of it. Blocks of up to :data:`BLOCK` states
keep the scratch space in cache; which kernel answers depends on the request alone, and the ways
of batching agree to a few units in the last place (to 1e-12 of the load scale where the moment
arm nearly vanishes and each loses digits its own way; ``tests/castor/test_loads_kernel.py``,
``tests/castor/test_loads_polynomial.py``, against the component formulation of
:mod:`castorlab.castor.geometry` and the ten-unknown linear solve to 1e-12).
"""

from __future__ import annotations

from dataclasses import dataclass
import math
import operator
from types import SimpleNamespace

import numpy as np

from .._results import ResultMixin
from ..constants import FLAT_WHEEL_TOL, MAX_LATERAL_FORCE_RATIO, MAX_STATES, MOMENT_ARM_TOL
from ..errors import ParameterError, ParameterTypeError, UndefinedStateError
from ..validation import broadcast_shapes, check_array, check_size
from .design import DESIGN_NAMES, Castor
from .loads_kernel import UNIT_ROWS, design_coefficients, load_coefficients, loads_block, loads_point, workspace
from .loads_polynomial import DECLINED, loads_block_polynomial, polynomial_coefficients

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


#: states per block: large requests are solved block by block so that the scratch space (about
#: 58 rows of the block's length) stays in the processor's cache; a block is a contiguous run of the
#: request's states in C order, whatever its shape (a (1, N) or (2, N/2) request is blocked like an (N,) one)
BLOCK = 8192

_VECTOR_FIELDS = ("contact_force", "force_on_vehicle", "moment_on_vehicle")
_SCALAR_FIELDS = ("lateral_force", "longitudinal_force", "normal_force", "rolling_resistance_moment",
                  "swivel_bending_moment", "wheel_bearing_axial_load", "wheel_bearing_radial_load", "camber")
_UNIT = len(UNIT_ROWS)
#: rows of the packed result: the loads (:data:`~castorlab.castor.loads_kernel.UNIT_ROWS`, scaled by
#: the normal force), the camber and a copy of the contact force (the force on the vehicle)
_PACKED = _UNIT + 4
_CAMBER = _UNIT
_SCALAR_ROWS = {name: UNIT_ROWS.index(name) for name in _SCALAR_FIELDS if name != "camber"} | {"camber": _CAMBER}
_VECTOR_ROWS = {"moment_on_vehicle": UNIT_ROWS.index("moment_x"), "contact_force": UNIT_ROWS.index("contact_x"),
                "force_on_vehicle": _UNIT + 1}
#: normal force times the castor's reach (N m) the polynomial kernel takes: it squares moments in
#: newton metres (the bending moment), which must neither underflow nor overflow; the general kernel
#: squares loads per newton
_POLYNOMIAL_LOADS = (1e-100, 1e100)
_PICK_SCALARS = operator.itemgetter(*_SCALAR_ROWS.values())
#: the packed rows set to NaN where a state is undefined (all but the normal force)
_NAN_ROWS = np.array([i for i in range(_PACKED) if i != _SCALAR_ROWS["normal_force"]])


def _coefficients(values: tuple) -> SimpleNamespace:
    """The general kernel's coefficients of the design variables ``values`` (:data:`DESIGN_NAMES` order)."""
    if all(isinstance(v, float) for v in values):
        return design_coefficients(values)
    return load_coefficients(*values)


def _plan(shape: tuple, block: int):
    """Blocks of the C-ordered ``shape``: (index prefix, axis, start, stop), each a contiguous slab.

    The split axis is the first one whose trailing sub-array holds at most ``block`` states; the
    axes before it are walked one index at a time, so any shape gives blocks of about ``block``.
    """
    ndim = len(shape)
    axis = 0
    while axis < ndim - 1 and math.prod(shape[axis + 1:]) > block:
        axis += 1
    inner = math.prod(shape[axis + 1:])
    step = max(1, block // max(inner, 1))
    yield min(step, shape[axis]) * inner           # the largest block
    for prefix in np.ndindex(*shape[:axis]):
        for start in range(0, shape[axis], step):
            yield prefix, axis, start, min(start + step, shape[axis])


def _block_of(value, shape, prefix, axis, start, stop, size):
    """``value`` (float or array broadcasting to ``shape``) over one block, flat; a float where constant."""
    if isinstance(value, float):
        return value
    if value.shape == shape and value.size == size:           # the whole request in one block
        return value.reshape(size)
    array = value.reshape((1,) * (len(shape) - value.ndim) + value.shape)
    index = tuple(i if array.shape[j] > 1 else 0 for j, i in enumerate(prefix))
    index += (slice(start, stop) if array.shape[axis] > 1 else slice(None),)
    part = array[index]
    if part.size == 1:
        return float(part.reshape(-1)[0])
    return np.broadcast_to(part, (stop - start, *shape[axis + 1:])).reshape(size)


def _solve_point(design: dict, swivel: float, fn: float, fr: float, shape: tuple) -> tuple[dict, np.ndarray]:
    """One state in plain floats (:func:`~castorlab.castor.loads_kernel.loads_point`), as result arrays of ``shape``."""
    lateral, contact, moment, bending, axial, radial, camber, bad = loads_point(_coefficients(tuple(design.values())), swivel,
                                                                                fn, fr)
    rw = design["wheel_radius"]
    out = dict(lateral_force=lateral, longitudinal_force=-fr * fn, normal_force=fn,
               rolling_resistance_moment=fr * rw * fn, swivel_bending_moment=bending,
               wheel_bearing_axial_load=axial, wheel_bearing_radial_load=radial, camber=camber)
    if bad:
        out = {name: (value if name == "normal_force" else math.nan) for name, value in out.items()}
        contact = moment = (math.nan, math.nan, math.nan)
    if not shape:                                   # one state asked as scalars: 0-d results
        result = {name: np.array(value) for name, value in out.items()}
        result["contact_force"] = np.array(contact)
        result["force_on_vehicle"] = np.array(contact)
        result["moment_on_vehicle"] = np.array(moment)
        return result, np.array(bad)
    result = {name: np.full(shape, value) for name, value in out.items()}
    for name, vector in zip(_VECTOR_FIELDS, (contact, contact, moment)):
        result[name] = np.broadcast_to(np.array(vector), (*shape, 3)).copy()
    return result, np.full(shape, bad)


def _solve_run(values, swivel, fn, fr, packed, undefined, first: int, single: bool) -> bool:
    """States ``first`` to ``first + len(swivel)`` of the flat ``packed`` result, with one kernel call.

    ``values`` are the design variables (:data:`DESIGN_NAMES` order), all floats if ``single`` (a
    single design, not a grid). A single design with one rolling resistance and one normal force
    (within :data:`_POLYNOMIAL_LOADS`) takes the polynomial kernel (:mod:`~castorlab.castor.loads_polynomial`) when the rolling
    direction keeps its orientation over the swivel circle; anything else the general one. Both
    agree to 1e-12 of the load scale; the choice depends on the request only. Returns whether a state is undefined."""
    m = swivel.shape[0]
    where = slice(first, first + m)
    ws = workspace(m)
    bad = DECLINED
    if single and type(fr) is float and type(fn) is float:
        poly = polynomial_coefficients(values, fr)
        if poly is not None and _POLYNOMIAL_LOADS[0] < fn * poly.reach_bound < _POLYNOMIAL_LOADS[1]:
            bad = loads_block_polynomial(poly, swivel, fn, packed[:_UNIT, where], packed[_CAMBER, where], ws.poly)
    if bad is DECLINED:
        bad = loads_block(_coefficients(values), swivel, fr, packed[_CAMBER, where], ws)
        np.multiply(ws.unit, fn if isinstance(fn, np.ndarray) else np.array(fn), packed[:_UNIT, where])
    if bad is None or not bad.any():
        return False
    undefined[where] = bad
    rows = packed[:, where]
    rows[_NAN_ROWS[:, None], np.flatnonzero(bad)] = np.nan
    return True


def _solve_blocks(design: dict, swivel, fn, fr, shape: tuple, floats: bool) -> tuple[dict, np.ndarray, bool]:
    """Every state, block by block (:mod:`~castorlab.castor.loads_kernel`), into one packed array.

    The result's fields are views of that array (the vectors with their trailing axis of length 3);
    also returns the mask of undefined states and whether any is.
    """
    size = math.prod(shape)
    packed = np.empty((_PACKED, *shape))
    flat = packed.reshape(_PACKED, size)
    undefined = np.zeros(size, dtype=bool)
    if floats and type(fn) is float and type(fr) is float and swivel.shape == shape and size <= BLOCK:
        # the common request: one design, one block
        any_bad = _solve_run(tuple(design.values()), swivel.reshape(size), fn, fr, flat, undefined, 0, True)
    else:
        any_bad = False
        plan = _plan(shape, BLOCK)
        next(plan)
        inputs = {**design, "swivel": swivel, "fn": fn, "fr": fr}
        for prefix, axis, start, stop in plan:
            inner = math.prod(shape[axis + 1:])
            m = (stop - start) * inner
            part = {k: _block_of(v, shape, prefix, axis, start, stop, m) for k, v in inputs.items()}
            sw, block_fn, block_fr = part.pop("swivel"), part.pop("fn"), part.pop("fr")
            sw = np.full(m, sw) if isinstance(sw, float) else sw
            first = (int(np.ravel_multi_index(prefix, shape[:axis])) * math.prod(shape[axis:]) if prefix else 0) \
                + start * inner
            values = tuple(part[name] for name in DESIGN_NAMES)
            any_bad |= _solve_run(values, sw, block_fn, block_fr, flat, undefined, first, floats)
    contact = _VECTOR_ROWS["contact_force"]
    flat[_UNIT + 1:] = flat[contact:contact + 3]
    out = dict(zip(_SCALAR_ROWS, _PICK_SCALARS(tuple(packed))))
    if len(shape) == 1:
        for name, row in _VECTOR_ROWS.items():
            out[name] = packed[row:row + 3].T
    else:
        axes = (*range(1, len(shape) + 1), 0)
        for name, row in _VECTOR_ROWS.items():
            out[name] = packed[row:row + 3].transpose(axes)
    return out, undefined.reshape(shape), any_bad


def _as_state(name: str, value, check: str, kind: str | None):
    """A state argument checked like :func:`~castorlab.validation.check_array`, with fast paths for floats and
    float arrays (a finite sum means every entry is finite; anything else takes the full check and its message)."""
    if type(value) is float:
        if math.isfinite(value) and (check == "finite" or (check == "nonnegative" and value >= 0.0) or
                                     (check == "fraction" and 0.0 <= value < 1.0)):
            return value
    elif type(value) is np.ndarray and value.dtype == np.float64 and value.size:
        with np.errstate(over="ignore", invalid="ignore"):
            total = float(np.add.reduce(value, axis=None))
        if math.isfinite(total) and (check == "finite" or (check == "nonnegative" and value.min() >= 0.0) or
                                     (check == "fraction" and value.min() >= 0.0 and value.max() < 1.0)):
            return value
    return check_array(name, value, check, kind=kind)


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
    swivel = _as_state("swivel", swivel, "finite", "angle")
    fn = _as_state("normal_force", normal_force, "nonnegative", "force")
    fr = _as_state("rolling_resistance", rolling_resistance, "fraction", None)
    if type(fr) is float:
        fr += 0.0     # -0.0 as 0.0: a cached table must not depend on which sign of zero came first
    design = dict(zip(DESIGN_NAMES, castor._values))
    floats = castor._single
    if floats and type(fn) is float and type(fr) is float and type(swivel) is float:
        shape = ()
    elif floats and type(fn) is float and type(fr) is float:     # one design over an array of swivel angles
        shape = swivel.shape
        if swivel.size > MAX_STATES:
            check_size("loads", shape)
    else:
        shape = broadcast_shapes("loads", castor=(() if floats else castor.shape), swivel=swivel, normal_force=fn,
                                 rolling_resistance=fr)
        check_size("loads", shape)
    size = math.prod(shape)
    if size == 1:
        def one(v):
            return v if isinstance(v, float) else float(v.reshape(-1)[0])
        out, undefined = _solve_point({k: one(v) for k, v in design.items()}, one(swivel), one(fn), one(fr), shape)
        any_bad = bool(undefined.any())
    elif size == 0:
        out = {name: np.empty((*shape, 3) if name in _VECTOR_FIELDS else shape) for name in _OUTPUTS}
        undefined = np.zeros(shape, dtype=bool)
        any_bad = False
    else:
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            out, undefined, any_bad = _solve_blocks(design, swivel, fn, fr, shape, floats)
    # every load is at most about 12 F_n max(1 m, castor size): check for overflow only where that can reach 1e308
    size = castor._size
    if (fn if type(fn) is float else np.max(fn, initial=0.0)) > 1e290 / size:
        finite = np.isfinite(out["lateral_force"]) & np.isfinite(out["swivel_bending_moment"]) \
            & np.isfinite(out["wheel_bearing_radial_load"]) & np.isfinite(out["moment_on_vehicle"]).all(axis=-1) \
            & np.isfinite(out["rolling_resistance_moment"]) & np.isfinite(out["contact_force"]).all(axis=-1)
        overflow = ~undefined & ~finite
        if np.any(overflow):
            first = float(np.broadcast_to(fn, shape)[np.unravel_index(int(np.argmax(overflow)), shape)]) \
                if shape else fn
            raise ParameterError(f"loads: the loads at normal_force = {first:.6g} N on a castor of size up to "
                                 f"{size:.3g} m exceed the float range (about 1.8e308)")
    if on_undefined == "raise" and any_bad:
        raise UndefinedStateError(
            describe_undefined(castor, undefined, {"swivel": swivel, "normal_force": fn,
                                                   "rolling_resistance": fr}, "equilibrium"),
            mask=undefined)
    result = object.__new__(Loads)     # the fields as they are: the checks of a constructor are done above
    result.__dict__.update(out, undefined=undefined)
    return result


_OUTPUTS = tuple(f for f in Loads.__dataclass_fields__ if f != "undefined")
