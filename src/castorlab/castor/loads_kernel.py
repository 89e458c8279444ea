"""The fused loads kernel: the closed form of spec section 3 over many states with few NumPy calls.

:mod:`castorlab.castor.loads` validates, blocks and packs; this module does the arithmetic.
For a fixed design every quantity the closed form needs that does not involve the rolling
direction is *linear* in ``(1, cos(swivel), sin(swivel))`` (:data:`LOAD_ROWS`), so one small
coefficient table per design (:func:`load_coefficients`; cached as a matrix by
:func:`design_coefficients`) turns a block of swivel angles into all those rows with a single
matrix product. What is left per state is a short chain of products with ``cos(camber)`` and the
orientation of the rolling direction, written with ``out=`` into a scratch array and into the
unit-load rows of the result (:func:`loads_block`); the last step scales those rows by the normal
force in one call. One state takes the same algebra in plain floats (:func:`loads_point`).

The two paths, and blocks of any size, agree to a few units in the last place (to 1e-12 of the load
scale where the moment arm nearly vanishes; a matrix
product may add in another order than plain floats), not bit for bit. The algebra is in
``docs/model.md`` ("How the loads are computed"); ``tests/castor/test_loads_kernel.py`` checks it
against the component formulation of :mod:`castorlab.castor.geometry` and the ten-unknown solve.

Nothing here validates its input: callers do.
"""

from __future__ import annotations

import functools
import math
import threading
from types import SimpleNamespace

import numpy as np

from ..constants import FLAT_WHEEL_TOL, MAX_LATERAL_FORCE_RATIO, MOMENT_ARM_TOL

__all__ = ["LOAD_ROWS", "BASIS", "UNIT_ROWS", "WORK_ROWS", "Workspace", "workspace", "load_coefficients",
           "design_coefficients", "loads_point", "loads_block"]

#: the rows of :func:`load_coefficients`, each a quadratic form in (cos(swivel), sin(swivel)) for a fixed
#: design: linear in :data:`BASIS`; pairs that the kernel treats together are consecutive
LOAD_ROWS = ("s_x", "s_y", "s_z", "s_y ", "-s_x", "rA_y", "-rA_x", "rw s_y", "-rw s_x", "rA_x", "rA_y ", "rA_z",
             "r_n", "x1", "rw p", "e", "mm", "1 - s_z^2", "s_z rw p")
#: the functions of the swivel angle the rows are linear in
BASIS = ("1", "cos(swivel)", "sin(swivel)", "cos(swivel)^2", "cos(swivel) sin(swivel)")

#: the rows :func:`loads_block` writes per newton of normal force, in this order (the moment and the
#: contact force are consecutive, so that they are vectors of the packed result)
UNIT_ROWS = ("lateral_force", "wheel_bearing_axial_load", "wheel_bearing_radial_load", "moment_x", "moment_y",
             "moment_z", "contact_x", "contact_y", "contact_z", "normal_force", "longitudinal_force",
             "rolling_resistance_moment", "swivel_bending_moment")

_N, _B = len(LOAD_ROWS), len(BASIS)
#: rows of scratch space :func:`loads_block` needs per state (the polynomial kernel of
#: :mod:`castorlab.castor.loads_polynomial` uses the same space, laid out its own way)
WORK_ROWS = _B + _N + 4 + 3 + 2 + 2 + 12 + 3
_POLY_ROWS = 9 + 20 + 3 + 4
# 0-d arrays: NumPy takes them faster than Python floats as ufunc operands
_ONE, _ZERO, _MINUS_ONE, _TOL = (np.array(v) for v in (1.0, 0.0, -1.0, FLAT_WHEEL_TOL))


def _product(a, b):
    """The quadratic form of the product of two linear rows ``a0 + a1 cos + a2 sin`` (:data:`BASIS`)."""
    # sin^2 = 1 - cos^2
    return (a[0] * b[0] + a[2] * b[2], a[0] * b[1] + a[1] * b[0], a[0] * b[2] + a[2] * b[0],
            a[1] * b[1] - a[2] * b[2], a[1] * b[2] + a[2] * b[1])


def load_coefficients(cant, rake, bank, wheel_radius, stem_length, trail, lateral_trail) -> SimpleNamespace:
    """Coefficients of the kernel's rows: ``row = sum_k c[k] BASIS[k]`` over the swivel angle.

    For a fixed design every quantity of spec section 2 that does not involve the rolling
    direction is linear in ``(1, cos(swivel), sin(swivel))``: the spin axis ``s`` (``s_z`` is the
    sine of the camber), the wheel center ``r_A/D``, and

    - ``p = s_x w_y - s_y w_x``, ``r_n = (r_A/D x n).w = rA_y w_x - rA_x w_y``;
    - ``e = (s x f1).(-n) = cos(bank) w_z - sin(bank) f2_z``, whose sign orients ``l`` (``l.f1 > 0``);
    - ``wz_q = w_z (r_A/D x s).n`` with ``r_A/D x s = -L_f cos(bank) w + L_f sin(bank) f2 + L_w cos(bank) f1``;
    - ``x1 = sin(bank) rA_z - w_z (L_s - L_w sin(bank)) + r_w (s_x w_x + s_y w_y)``, using
      ``s.w = sin(bank)`` and ``r_A/D.s = L_s - L_w sin(bank)``.

    Products of two of them are quadratic forms, so :data:`LOAD_ROWS` also holds, for free per
    state, ``mm = rA_z p + wz_q``, ``1 - s_z^2`` (the square of the camber's cosine) and
    ``s_z r_w p``, and the rows times constants the kernel needs (``r_w s_y``, ``-r_w s_x``, ...).

    Arrays broadcast; no validation (callers validate).

    Parameters
    ----------
    cant, rake, bank : float or ndarray, rad
        Design angles.
    wheel_radius, stem_length, trail, lateral_trail : float or ndarray, m
        Design lengths.

    Returns
    -------
    types.SimpleNamespace
        ``rows``: per row of :data:`LOAD_ROWS`, its coefficients on :data:`BASIS` (m, m^2 or
        dimensionless, as the row); ``rw`` (m), ``rw_sb = r_w sin(bank)`` (m) and ``reach_bound``
        (m, at least ``|r_C/D|`` at any swivel: ``|r_A/D| + r_w``, with ``|r_A/D|`` constant over
        the swivel circle).
    """
    cx, sx = np.cos(cant), np.sin(cant)
    cy, sy = np.cos(rake), np.sin(rake)
    cb, sb = np.cos(bank), np.sin(bank)
    rw, lw, lf, ls = wheel_radius, stem_length, trail, lateral_trail
    wx, wy, wz = sy, -sx * cy, cx * cy
    sxsy, cxsy = sx * sy, cx * sy
    zero = 0.0 * cx
    # s = sin(bank) w + cos(swivel) cos(bank) a2 - sin(swivel) cos(bank) a1
    s = ((sb * wx, zero, -cb * cy), (sb * wy, cb * cx, -cb * sxsy), (sb * wz, cb * sx, cb * cxsy))
    # r_A/D = -L_f f1 - L_w w + L_s s
    axis = ls * sb - lw
    ra = ((axis * wx, -lf * cy, -ls * cb * cy),
          (axis * wy, -lf * sxsy + ls * cb * cx, -lf * cx - ls * cb * sxsy),
          (axis * wz, lf * cxsy + ls * cb * sx, -lf * sx + ls * cb * cxsy))
    p = tuple(wy * s[0][j] - wx * s[1][j] for j in range(3))
    r_n = tuple(wx * ra[1][j] - wy * ra[0][j] for j in range(3))
    h = tuple(wx * s[0][j] + wy * s[1][j] for j in range(3))
    e = (cb * wz, -sb * sx, -sb * cxsy)
    q = (-lf * cb * wz, lf * sb * sx - lw * cb * cxsy, lf * sb * cxsy + lw * cb * sx)
    wz_q = tuple(wz * c for c in q)
    c0 = ls - lw * sb
    x1 = (sb * ra[2][0] + rw * h[0] - wz * c0, sb * ra[2][1] + rw * h[1], sb * ra[2][2] + rw * h[2])

    def times(row, factor):
        return tuple(factor * c for c in row)

    rw_p = times(p, rw)
    mm = tuple(a + b for a, b in zip(_product(ra[2], p), (*wz_q, zero, zero)))
    sz2 = _product(s[2], s[2])
    linear = (s[0], s[1], s[2], s[1], times(s[0], -1.0), ra[1], times(ra[0], -1.0), times(s[1], rw),
              times(s[0], -rw), ra[0], ra[1], ra[2], r_n, x1, rw_p, e)
    rows = tuple((*row, zero, zero) for row in linear) + (
        mm, (1.0 - sz2[0], *(-c for c in sz2[1:])), _product(s[2], rw_p))
    reach = np.sqrt(np.maximum(lf * lf + lw * lw + ls * ls - 2.0 * lw * ls * sb, 0.0)) + rw
    return SimpleNamespace(rows=rows, rw=rw, rw_sb=rw * sb, reach_bound=reach)


@functools.lru_cache(maxsize=512)
def design_coefficients(design: tuple) -> SimpleNamespace:
    """:func:`load_coefficients` of one design as floats, with the matrix :func:`loads_block` uses.

    Cached: searches and simulations ask for the same design many times.

    Parameters
    ----------
    design : tuple of 7 floats
        The design variables in :data:`~castorlab.castor.design.DESIGN_NAMES` order (rad, m).

    Returns
    -------
    types.SimpleNamespace
        As :func:`load_coefficients` (floats), plus ``table`` (the read-only (rows, basis) matrix
        of the coefficients), ``thresholds`` (the read-only (4, 1) thresholds of the margins) and
        ``arrays`` (``rw``, ``rw_sb`` as read-only 0-d arrays, m).
    """
    coef = load_coefficients(*design)
    floats = SimpleNamespace(rows=tuple(tuple(float(c) for c in row) for row in coef.rows), rw=float(coef.rw),
                             rw_sb=float(coef.rw_sb), reach_bound=float(coef.reach_bound))
    floats.table = np.array(floats.rows)
    floats.thresholds = _thresholds(floats.reach_bound, 1)
    floats.arrays = SimpleNamespace(rw=np.array(floats.rw), rw_sb=np.array(floats.rw_sb))
    for array in (floats.table, floats.thresholds, floats.arrays.rw, floats.arrays.rw_sb):
        array.flags.writeable = False
    return floats


def loads_point(coef: SimpleNamespace, swivel: float, fn: float, fr: float):
    """The loads kernel for one state in plain floats: the algebra of :func:`loads_block`.

    Parameters
    ----------
    coef : types.SimpleNamespace
        :func:`design_coefficients` of a single design (floats).
    swivel : float, rad
        Swivel angle.
    fn : float, N
        Normal force.
    fr : float
        Rolling-resistance coefficient (dimensionless).

    Returns
    -------
    tuple
        ``(F_t, (F_x, F_y, F_z), (M_x, M_y, M_z), bending, axial, radial, camber, bad)``: the lateral
        force (N); the contact force (N); the moment on the vehicle about D (N m); the swivel
        bending moment (N m); the wheel bearing's axial and radial loads (N); the camber (rad);
        True where the state is undefined (the numbers are then not meaningful).
    """
    cd, sd = math.cos(swivel), math.sin(swivel)
    (s_x, s_y, s_z, _, ns_x, ra_y, nra_x, rws_y, nrws_x, ra_x, _, ra_z, r_n, x1, rw_p, e, mm, _,
     szrwp) = coef.table.dot((1.0, cd, sd, cd * cd, cd * sd)).tolist()
    # cos(camber) = |s x n| from the horizontal part of s: accurate to eps / cos near a flat wheel
    # (1 - s_z^2 would lose eps / cos^2)
    cos = math.hypot(s_x, s_y)
    q = 1.0 / max(cos, FLAT_WHEEL_TOL)
    sign = math.copysign(1.0, e)
    k, sc, cr = sign * q, sign * cos, cos * r_n
    y = cr - szrwp
    d = mm - rw_p * cos
    fr_x = (x1 - cos * coef.rw_sb) * fr
    arm = abs(d) * q
    flat = cos < FLAT_WHEEL_TOL or abs(e) * q < FLAT_WHEEL_TOL
    if arm <= MOMENT_ARM_TOL * coef.reach_bound:
        arm_bad = arm <= MOMENT_ARM_TOL * _reach(coef.rw, s_x, s_y, s_z, ra_x, ra_y, ra_z, q, cos)
    else:
        arm_bad = False
    if d == 0.0:
        nan = math.nan
        return nan, (nan, nan, fn), (nan, nan, nan), nan, nan, nan, nan, True
    inv = 1.0 / d
    ratio = (sign * y - fr_x) * inv
    v = ((s_z * q) * mm - cr + sign * fr_x) * inv
    bad = flat or arm_bad or not abs(ratio) <= MAX_LATERAL_FORCE_RATIO
    f0 = (ratio * s_y - fr * s_x) * k            # the horizontal contact force per newton is (f1, -f0)
    f1 = (ratio * ns_x - fr * s_y) * k
    rfs = sign * (coef.rw * fr)
    g = (1.0 - q) * rfs
    m0 = ((f0 * ra_z + ra_y) + v * rws_y) + g * s_x
    m1 = ((f1 * ra_z + nra_x) + v * nrws_x) + g * s_y
    m2 = rfs * s_z - (ra_x * f0 + ra_y * f1)
    bending = math.sqrt((m0 * m0 + m1 * m1) + m2 * m2)
    axial = s_z - sc * ratio
    a = s_z * ratio + sc
    radial = math.sqrt(a * a + fr * fr)
    camber = math.asin(min(max(s_z, -1.0), 1.0))
    return (ratio * fn, (f1 * fn, -f0 * fn, fn), (m0 * fn, m1 * fn, m2 * fn), bending * fn, axial * fn,
            radial * fn, camber, bad)


def _reach(rw, s_x, s_y, s_z, ra_x, ra_y, ra_z, q, cos):
    """``|r_C/D|`` with ``r_C/D = r_A/D - r_w u`` (floats or arrays): only where an arm is in doubt."""
    lift = rw * s_z * q
    cx_, cy_, cz_ = ra_x + lift * s_x, ra_y + lift * s_y, ra_z - rw * cos
    return np.sqrt((cx_ * cx_ + cy_ * cy_) + cz_ * cz_)


class Workspace:
    """Scratch space of :func:`loads_block` for blocks of up to ``size`` states, with its rows as named views.

    Making the views costs as much as a dozen small NumPy calls, so a workspace is made once per
    block size and thread (:func:`workspace`) and reused.

    Parameters
    ----------
    size : int
        The largest block (states).
    """

    def __init__(self, size: int):
        self.size = size
        self.rows_per_state = len(UNIT_ROWS) + max(WORK_ROWS, _POLY_ROWS)
        self.array = np.empty(self.rows_per_state * size)
        self.views = {}

    def rows(self, m: int) -> SimpleNamespace:
        """The named rows for a block of ``m <= size`` states (made once per ``m``).

        Parameters
        ----------
        m : int
            States in the block.

        Returns
        -------
        types.SimpleNamespace
            Views of one C-contiguous (rows, m) part of the scratch array (dimensionless storage).
        """
        views = self.views.get(m)
        if views is None:
            if len(self.views) > 8:
                self.views.clear()
            # a C-contiguous (rows, m) array: matrix products on it run in BLAS
            views = self.views[m] = _views(self.array[:self.rows_per_state * m].reshape(self.rows_per_state, m))
        return views


_LOCAL = threading.local()


def workspace(m: int) -> SimpleNamespace:
    """The named scratch rows for a block of ``m`` states, from this thread's cached :class:`Workspace`.

    Parameters
    ----------
    m : int
        States in the block (at most the loads' block size).

    Returns
    -------
    types.SimpleNamespace
        Views of one scratch array: ``unit`` (the rows of :data:`UNIT_ROWS`) and the kernel's own.
    """
    last = getattr(_LOCAL, "last", None)
    if last is not None and last[0] == m:
        return last[1]
    spaces = getattr(_LOCAL, "spaces", None)
    if spaces is None:
        spaces = _LOCAL.spaces = {}
    size = 1 << max(m - 1, 1).bit_length()        # blocks of similar size share a workspace
    space = spaces.get(size)
    if space is None:
        if len(spaces) > 4:
            spaces.clear()
        space = spaces[size] = Workspace(size)
    views = space.rows(m)
    _LOCAL.last = (m, views)
    return views


def _views(array) -> SimpleNamespace:
    m = array.shape[1]
    u = len(UNIT_ROWS)
    unit, work = array[:u], array[u:]
    basis, rows = work[0:_B], work[_B:_B + _N]
    i = _B + _N
    names = ("cos", "q", "sign", "k", "rfs", "cr", "y", "d", "fr_x", "v", "t", "g")
    ns = SimpleNamespace(unit=unit, basis=basis, rows=rows, row=tuple(rows), margin=work[i:i + 4],
                         squares=work[i + 4:i + 7], pair=work[i + 7:i + 9], pair2=work[i + 9:i + 11],
                         crossed=work[i + 23:i + 26].view(bool).reshape(-1)[:4 * m].reshape(4, m),
                         unit_rows=tuple(unit), moment=unit[3:6], m01=unit[3:5], contact=unit[6:9],
                         contact_xy=tuple(unit[6:8]), ones=unit[8:10],
                         pairs=(rows[0:2], rows[3:5], rows[5:7], rows[7:9], rows[9:11]),
                         margin_rows=tuple(work[i:i + 4]), margin_mid=work[i + 1:i + 3])
    for name, view in zip(names, work[i + 11:i + 23]):
        setattr(ns, name, view)
    ns.pair_rows, ns.pair2_rows, ns.square_rows = tuple(ns.pair), tuple(ns.pair2), tuple(ns.squares)
    # the polynomial kernel's layout of the same scratch space
    powers, values = work[0:9], work[9:29]
    ns.poly = SimpleNamespace(
        powers=powers, power_rows=tuple(powers), powers_low=powers[1:4], powers_sin=powers[6:9], values=values,
        numerators=(values[0:8], values[8:16]), value_rows=tuple(values[16:20]),
        squares=work[29:32], cos=work[32], d=work[33], t=work[34], absd=work[35])
    return ns


def loads_block(coef: SimpleNamespace, swivel: np.ndarray, fr, camber: np.ndarray, ws: SimpleNamespace):
    """The loads kernel over a flat block of states: the loads per newton into ``unit``, the camber.

    Parameters
    ----------
    coef : types.SimpleNamespace
        :func:`design_coefficients` of one design (with ``table``), or :func:`load_coefficients`
        whose entries are floats or arrays of the block's length.
    swivel : ndarray (m,), rad
        Swivel angles.
    fr : float or ndarray (m,)
        Rolling-resistance coefficient (dimensionless).
    camber : ndarray (m,)
        Receives the camber (rad).
    ws : types.SimpleNamespace
        :func:`workspace` of the block's size; its ``unit`` receives the loads per newton of normal
        force, rows :data:`UNIT_ROWS` (N/N, m).

    Returns
    -------
    ndarray of bool (m,) or None
        True where the state is undefined (the numbers there are not meaningful); None when no
        state is.
    """
    m = swivel.shape[0]
    basis, rows, margin, squares, pair, pair2, crossed = (ws.basis, ws.rows, ws.margin, ws.squares, ws.pair,
                                                          ws.pair2, ws.crossed)
    cos, q, sign, k, rfs, cr, y, d, fr_x, v, t, g = (ws.cos, ws.q, ws.sign, ws.k, ws.rfs, ws.cr, ws.y, ws.d,
                                                     ws.fr_x, ws.v, ws.t, ws.g)
    basis[0] = 1.0
    np.cos(swivel, basis[1])
    np.sin(swivel, basis[2])
    np.multiply(basis[1], basis[1], basis[3])
    np.multiply(basis[1], basis[2], basis[4])
    table = getattr(coef, "table", None)
    if table is not None:
        for start in range(0, m, 2048):     # below OpenBLAS's threading threshold (see loads_polynomial)
            np.matmul(table, basis[:, start:start + 2048], out=rows[:, start:start + 2048])
    else:                                   # a design per state (a grid): the rows one by one
        for j, row in enumerate(coef.rows):
            np.multiply(row[1], basis[1], rows[j])
            np.add(rows[j], row[0], rows[j])
            for c in range(2, 3 if j < 16 else _B):
                np.multiply(row[c], basis[c], t)
                np.add(rows[j], t, rows[j])
    (s_x, s_y, s_z, _, _, _, _, _, _, ra_x, ra_y, ra_z, r_n, x1, rw_p, e, mm, _, szrwp) = ws.row
    s_xy, s_yx, ra_yx, rws_yx, ra_xy = ws.pairs
    unit = ws.unit_rows
    ratio, axial, radial, bending = unit[0], unit[1], unit[2], unit[12]
    moment = ws.moment
    held = getattr(coef, "arrays", None)
    rw, rw_sb = (held.rw, held.rw_sb) if held is not None else (coef.rw, coef.rw_sb)
    fr = fr if isinstance(fr, np.ndarray) else np.array(fr)
    np.multiply(s_x, s_x, t)                    # cos(camber) = |s x n| (see loads_point)
    np.multiply(s_y, s_y, q)
    np.add(t, q, t)
    np.sqrt(t, cos)
    np.maximum(cos, _TOL, out=q)
    np.divide(_ONE, q, q)
    # the orientation of the rolling direction: the same for every state of a block as a rule (then
    # its sign is a number and the products with it drop out)
    uniform = bool(e.min() > 0.0)
    if uniform:
        k, sign_cos, sign_y, rfs = q, cos, y, np.multiply(rw, fr)
    else:
        np.copysign(_ONE, e, sign)
        np.multiply(sign, q, k)
    np.multiply(cos, r_n, cr)
    np.subtract(cr, szrwp, y)
    np.multiply(rw_p, cos, t)
    np.subtract(mm, t, d)
    np.multiply(cos, rw_sb, t)
    np.subtract(x1, t, fr_x)
    np.multiply(fr_x, fr, fr_x)
    # margins of the undefined states, each bad below its threshold: cos(camber), |l.f1| = q |e|,
    # the arm |(r_C/D x t).w| = q |d| and -|F_t / F_n|
    margin_rows = ws.margin_rows
    margin_rows[0][...] = cos
    np.abs(e, margin_rows[1])
    np.abs(d, margin_rows[2])
    np.multiply(ws.margin_mid, q, ws.margin_mid)
    inv = d
    np.divide(_ONE, d, inv)
    if uniform:
        np.subtract(y, fr_x, ratio)
    else:
        sign_y = t
        np.multiply(sign, y, sign_y)
        np.subtract(sign_y, fr_x, ratio)
    np.multiply(ratio, inv, ratio)
    np.multiply(s_z, q, v)
    np.multiply(v, mm, v)
    np.subtract(v, cr, v)
    if uniform:
        np.add(v, fr_x, v)
    else:
        np.multiply(sign, fr_x, t)
        np.add(v, t, v)
    np.multiply(v, inv, v)
    np.abs(ratio, margin_rows[3])
    np.negative(margin_rows[3], margin_rows[3])
    thresholds = getattr(coef, "thresholds", None)
    if thresholds is None:
        thresholds = _thresholds(coef.reach_bound, m)
    np.less(margin, thresholds, crossed)
    bad = None
    if crossed.any():
        if crossed[2].any():   # an arm within the bound: compare it with |r_C/D| itself (the documented tolerance)
            np.less_equal(margin_rows[2], MOMENT_ARM_TOL * _reach(rw, s_x, s_y, s_z, ra_x, ra_y, ra_z, q, cos), crossed[2])
        bad = np.logical_or.reduce(crossed, 0)
    # (f0, f1) = k (ratio (s_y, -s_x) - f_r (s_x, s_y)); the horizontal contact force per newton is (f1, -f0)
    f = pair
    np.multiply(s_yx, ratio, f)
    np.multiply(s_xy, fr, pair2)
    np.subtract(f, pair2, f)
    np.multiply(f, k, f)
    f0, f1 = ws.pair_rows
    contact_rows = ws.contact_xy
    contact_rows[0][...] = f1
    np.negative(f0, contact_rows[1])
    if not uniform:
        np.multiply(sign, np.multiply(rw, fr), rfs)
    np.subtract(_ONE, q, g)
    np.multiply(g, rfs, g)
    # the moment on the vehicle about D, per newton (docs/model.md):
    # (m0, m1) = (f0, f1) rA_z + (rA_y, -rA_x) + v r_w (s_y, -s_x) + g (s_x, s_y), m2 = rfs s_z - (rA_x f0 + rA_y f1)
    m01, m2 = ws.m01, unit[5]
    np.multiply(f, ra_z, m01)
    np.add(m01, ra_yx, m01)
    np.multiply(rws_yx, v, pair2)
    np.add(m01, pair2, m01)
    np.multiply(s_xy, g, pair2)
    np.add(m01, pair2, m01)
    np.multiply(ra_xy, f, pair2)
    np.add(*ws.pair2_rows, t)
    np.multiply(rfs, s_z, m2)
    np.subtract(m2, t, m2)
    np.multiply(moment, moment, squares)
    square_rows = ws.square_rows
    np.add(square_rows[0], square_rows[1], t)
    np.add(t, square_rows[2], t)
    np.sqrt(t, bending)
    if not uniform:
        sign_cos = t
        np.multiply(sign, cos, sign_cos)
    np.multiply(sign_cos, ratio, v)
    np.subtract(s_z, v, axial)
    np.multiply(s_z, ratio, v)
    np.add(v, sign_cos, v)
    np.multiply(v, v, v)
    np.add(v, np.multiply(fr, fr), v)
    np.sqrt(v, radial)
    np.maximum(s_z, _MINUS_ONE, out=t)
    np.minimum(t, _ONE, out=t)
    np.arcsin(t, camber)
    ws.ones[...] = 1.0                          # contact_z and normal_force, per newton
    np.negative(fr, unit[10])
    np.multiply(fr, rw, unit[11])
    return bad


def _thresholds(reach_bound, m):
    """Thresholds of the four margins of :func:`loads_block` (a state is undefined below one), (4, 1) or (4, m)."""
    arm = np.nextafter(MOMENT_ARM_TOL * reach_bound, np.inf)     # "arm <= tol" as "arm < next float"
    out = np.empty((4, 1 if np.ndim(arm) == 0 else m))
    out[0], out[1], out[2], out[3] = FLAT_WHEEL_TOL, FLAT_WHEEL_TOL, arm, -MAX_LATERAL_FORCE_RATIO
    return out
