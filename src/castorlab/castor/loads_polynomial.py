"""The loads of one design as trigonometric polynomials: a whole block of states in about forty NumPy calls.

For one design, one rolling-resistance coefficient and a rolling direction whose orientation is
the same at every swivel angle (``sign`` constant; true unless the bank is extreme), every load per
newton of the closed form (spec section 3) is

    (P0 + cos(camber) P1 + P2 / cos(camber)) / d,    d = mm - r_w p cos(camber),

with ``P0, P1, P2``, ``mm`` and ``p`` trigonometric polynomials of degree at most four in the swivel
angle, and ``cos(camber)^2 = 1 - s_z^2`` one of degree two. This module finds those polynomials by
running the kernel's own algebra (:mod:`castorlab.castor.loads_kernel`) on polynomials
(:class:`_Expr`: polynomials in the swivel angle times ``1``, ``cos(camber)`` or ``1/cos(camber)``,
with ``cos(camber)^2`` replaced by ``1 - s_z^2`` and ``cos(camber) / cos(camber)`` by 1). Their
coefficients make one matrix per design (:func:`polynomial_coefficients`, cached); a block is then
the powers of ``cos(swivel)`` (times ``sin(swivel)``), one matrix product, and a few stacked
operations (:func:`loads_block_polynomial`).

Where ``cos(camber)`` falls below :data:`~castorlab.constants.FLAT_WHEEL_TOL` the identity
``cos / cos = 1`` no longer holds for the kernel's ``1 / max(cos, tol)``; such states are flat and
reported undefined either way. ``tests/castor/test_loads_kernel.py`` checks this path against the
general kernel, the component formulation and the ten-unknown solve.
"""

from __future__ import annotations

import functools
import math
from types import SimpleNamespace

import numpy as np

from ..constants import FLAT_WHEEL_TOL, MAX_LATERAL_FORCE_RATIO, MOMENT_ARM_TOL
from .loads_kernel import _reach, load_coefficients

__all__ = ["MONOMIALS", "OUTPUT_ROWS", "MIN_COS_CAMBER", "MIN_ARM", "DECLINED", "polynomial_coefficients",
           "loads_block_polynomial"]

#: the functions of the swivel angle ``d`` the polynomials are linear in: ``cos(d)^i`` and ``sin(d) cos(d)^i``
MONOMIALS = ("1", "c", "c^2", "c^3", "c^4", "s", "s c", "s c^2", "s c^3")
#: the loads per newton the polynomials give, in the order of the kernel's unit rows
OUTPUT_ROWS = ("lateral_force", "wheel_bearing_axial_load", "radial (before the root)", "moment_x", "moment_y",
               "moment_z", "contact_x", "contact_y")
_DEGREE = 4
#: the smallest cos(camber) over the swivel circle for which a design takes the polynomials
MIN_COS_CAMBER = 0.05
#: the smallest moment arm, relative to the castor's reach, at which a block takes the polynomials:
#: their numerators cancel where the arm is small, losing about eps * 0.04 * reach / arm
MIN_ARM = 1e-3


class _Poly:
    """``A(c) + s B(c)`` with ``c = cos(swivel)``, ``s = sin(swivel)`` and ``s^2 = 1 - c^2``."""

    __slots__ = ("a", "b")

    def __init__(self, a, b=None):
        self.a = np.zeros(_DEGREE + 1) if a is None else np.asarray(a, dtype=float)
        self.b = np.zeros(_DEGREE) if b is None else np.asarray(b, dtype=float)

    @classmethod
    def linear(cls, c0, c1, c2):
        a = np.zeros(_DEGREE + 1)
        b = np.zeros(_DEGREE)
        a[0], a[1], b[0] = c0, c1, c2
        return cls(a, b)

    @classmethod
    def constant(cls, value):
        return cls.linear(value, 0.0, 0.0)

    def __add__(self, other):
        other = _as_poly(other)
        return _Poly(self.a + other.a, self.b + other.b)

    __radd__ = __add__

    def __neg__(self):
        return _Poly(-self.a, -self.b)

    def __sub__(self, other):
        return self + (-_as_poly(other))

    def __rsub__(self, other):
        return _as_poly(other) - self

    def __mul__(self, other):
        if isinstance(other, (int, float)):
            return _Poly(self.a * other, self.b * other)
        a = np.convolve(self.a, other.a) + _one_minus_c2(np.convolve(self.b, other.b))
        b = np.convolve(self.a, other.b) + np.convolve(self.b, other.a)
        if np.any(a[_DEGREE + 1:]) or np.any(b[_DEGREE:]):
            raise ArithmeticError("a load polynomial exceeds degree 4")   # the derivation below keeps it
        return _Poly(a[:_DEGREE + 1], b[:_DEGREE])

    __rmul__ = __mul__

    def row(self):
        """The coefficients on :data:`MONOMIALS`."""
        return np.concatenate([self.a, self.b])


def _one_minus_c2(coefficients):
    out = np.zeros(len(coefficients) + 2)
    out[:len(coefficients)] += coefficients
    out[2:] -= coefficients
    return out


def _as_poly(value):
    return value if isinstance(value, _Poly) else _Poly.constant(float(value))


class _Expr:
    """``P0 + cos(camber) P1 + P2 / cos(camber)`` with polynomial ``P``; ``cos^2`` is the polynomial ``cos2``."""

    __slots__ = ("terms", "cos2")

    def __init__(self, terms, cos2):
        self.terms, self.cos2 = terms, cos2       # terms: {0: P0, 1: P1, -1: P2}

    def _combine(self, other, sign):
        other = self._lift(other)
        keys = set(self.terms) | set(other.terms)
        return _Expr({k: self.terms.get(k, _Poly(None)) + other.terms.get(k, _Poly(None)) * sign for k in keys},
                     self.cos2)

    def _lift(self, other):
        if isinstance(other, _Expr):
            return other
        return _Expr({0: _as_poly(other)}, self.cos2)

    def __add__(self, other):
        return self._combine(other, 1.0)

    __radd__ = __add__

    def __sub__(self, other):
        return self._combine(other, -1.0)

    def __rsub__(self, other):
        return self._lift(other)._combine(self, -1.0)

    def __neg__(self):
        return _Expr({k: -p for k, p in self.terms.items()}, self.cos2)

    def __mul__(self, other):
        other = self._lift(other) if not isinstance(other, (int, float)) else other
        if isinstance(other, (int, float)):
            return _Expr({k: p * other for k, p in self.terms.items()}, self.cos2)
        out = {}
        for i, p in self.terms.items():
            for j, r in other.terms.items():
                power, product = i + j, p * r
                if power == 2:
                    power, product = 0, product * self.cos2
                elif power == -2:
                    raise ArithmeticError("1/cos(camber)^2 does not occur in the loads")
                out[power] = out.get(power, _Poly(None)) + product
        return _Expr(out, self.cos2)

    __rmul__ = __mul__

    def rows(self):
        return tuple(self.terms.get(k, _Poly(None)).row() for k in (0, 1, -1))


def _orientation(e) -> float:
    """+1 or -1 when ``e = e0 + e1 cos + e2 sin`` keeps its sign over the whole swivel circle, else 0."""
    e0, e1, e2 = e
    swing = math.hypot(e1, e2)
    margin = 1e-9 * max(abs(e0), swing, 1e-300)
    if e0 - swing > margin:
        return 1.0
    if e0 + swing < -margin:
        return -1.0
    return 0.0


@functools.lru_cache(maxsize=512)
def polynomial_coefficients(design: tuple, fr: float) -> SimpleNamespace | None:
    """The matrix of :func:`loads_block_polynomial` for one design and rolling resistance, or None.

    None when the orientation of the rolling direction changes over the swivel circle (the general
    kernel then takes the states). Deriving it takes about a millisecond (some twenty blocks' worth),
    so it is cached: a design asked for again (a plot redrawn, a simulation, a benchmark) reuses it.
    Which kernel solves a request depends on the request alone, never on what was asked before, so
    the same call always gives the same bits.

    Parameters
    ----------
    design : tuple of 7 floats
        The design variables in :data:`~castorlab.castor.design.DESIGN_NAMES` order (rad, m).
    fr : float
        Rolling-resistance coefficient (dimensionless).

    Returns
    -------
    types.SimpleNamespace or None
        ``table``: read-only (2 len(OUTPUT_ROWS) + 4, len(MONOMIALS)) coefficients of the
        numerators ``P0`` and ``Q`` of :data:`OUTPUT_ROWS` and of ``cos(camber)^2``, ``mm``,
        ``r_w p`` and ``s_z`` (m and N/N per m of ``d``, as the row); ``sign`` (+1 or -1);
        ``rw``, ``reach_bound`` (m); ``constants``: the read-only (4, 1) unit rows of the contact's
        z, the normal force, the longitudinal force and the rolling moment; ``linear``: the
        (16, 3) linear rows of :func:`~castorlab.castor.loads_kernel.load_coefficients`;
        ``numerators`` (the count of numerator rows); ``fr`` (dimensionless); ``arm`` (m, the
        undefined-arm threshold); ``well_conditioned`` (m, :data:`MIN_ARM` times the reach);
        ``check_flat`` (bool: whether the ``|l.f1|`` test can fire on this design).
    """
    coef = load_coefficients(*design)
    rows = [tuple(float(c) for c in row[:3]) for row in coef.rows]
    sign = _orientation(rows[15])
    # cos(camber)^2 comes from a polynomial to an absolute rounding error, which costs cos(camber) a
    # relative eps / cos^2: the wheel must stay away from flat (camber < 87 deg) on the whole circle
    sz0, sz1, sz2 = rows[2]
    sz_high = min(abs(sz0) + math.hypot(sz1, sz2), 1.0)
    if sign == 0.0 or 1.0 - sz_high * sz_high < MIN_COS_CAMBER ** 2:
        return None
    (s_x, s_y, s_z, _, _, _, _, _, _, ra_x, ra_y, ra_z, r_n, x1, rw_p, e) = (_Poly.linear(*r) for r in rows[:16])
    rw, rw_sb = float(coef.rw), float(coef.rw_sb)
    mm_poly = _Poly(*_quadratic(coef.rows[16]))
    cos2 = _Poly(*_quadratic(coef.rows[17]))            # 1 - s_z^2
    one = _Expr({0: _Poly.constant(1.0)}, cos2)
    cos, q = _Expr({1: _Poly.constant(1.0)}, cos2), _Expr({-1: _Poly.constant(1.0)}, cos2)
    # the algebra of loads_kernel.loads_point, every quantity divided by d written as its numerator
    mm = one * mm_poly
    d = mm - cos * rw_p
    cr = cos * r_n
    y = cr - one * (s_z * rw_p)
    fr_x = (one * x1 - cos * rw_sb) * fr
    k, sc = q * sign, cos * sign
    nr = y * sign - fr_x                              # F_t / F_n = nr / d
    nv = q * (s_z * mm_poly) - cr + fr_x * sign       # v = nv / d
    f0 = k * (nr * s_y - d * (s_x * fr))              # f0 = (this) / d
    f1 = k * (-(nr * s_x) - d * (s_y * fr))
    rfs = sign * rw * fr
    g = (one - q) * rfs
    m0 = f0 * ra_z + d * ra_y + nv * (s_y * rw) + g * d * s_x
    m1 = f1 * ra_z - d * ra_x - nv * (s_x * rw) + g * d * s_y
    m2 = d * (s_z * rfs) - (f0 * ra_x + f1 * ra_y)
    axial = d * s_z - sc * nr
    a = nr * s_z + sc * d
    # each load per newton is (P0 + cos P1 + P2 / cos) / d = (cos P0 + Q) / (cos d), Q = cos^2 P1 + P2
    outputs = (nr, axial, a, m0, m1, m2, f1, -f0)
    p0 = [out.terms.get(0, _Poly(None)) for out in outputs]
    q0 = [cos2 * out.terms.get(1, _Poly(None)) + out.terms.get(-1, _Poly(None)) for out in outputs]
    numerators = [p.row() for p in p0] + [p.row() for p in q0]
    table = np.array(numerators + [cos2.row(), mm_poly.row(), rw_p.row(), s_z.row()])
    # a bound over the whole swivel circle that makes the |l.f1| test idle (the flat-wheel test is, by
    # the camber bound above)
    e0, e1, e2 = rows[15]
    check_flat = not abs(e0) - math.hypot(e1, e2) > 1e3 * FLAT_WHEEL_TOL
    reach = float(coef.reach_bound)
    result = SimpleNamespace(table=table, numerators=len(numerators), sign=sign, rw=rw, fr=fr, reach_bound=reach,
                             linear=np.array(rows[:16]), arm=float(np.nextafter(MOMENT_ARM_TOL * reach, np.inf)),
                             well_conditioned=MIN_ARM * reach, check_flat=check_flat)
    result.constants = np.array([[1.0], [1.0], [-fr], [fr * rw]])    # contact z, normal, longitudinal, rolling
    for array in (result.table, result.linear, result.constants):
        array.flags.writeable = False
    return result


def _quadratic(row):
    """A quadratic row of :func:`~castorlab.castor.loads_kernel.load_coefficients` (on 1, c, s, c^2, c s)."""
    c0, c1, c2, c3, c4 = (float(c) for c in row)
    a = np.zeros(_DEGREE + 1)
    b = np.zeros(_DEGREE)
    a[0], a[1], a[2], b[0], b[1] = c0, c1, c3, c2, c4
    return a, b


#: what :func:`loads_block_polynomial` returns for a block it leaves to the general kernel
DECLINED = "declined"


def loads_block_polynomial(coef: SimpleNamespace, swivel: np.ndarray, fn: float, out: np.ndarray,
                           camber: np.ndarray, ws: SimpleNamespace):
    """The loads of a flat block of states of one design, in newtons, into ``out``, and the camber.

    Parameters
    ----------
    coef : types.SimpleNamespace
        :func:`polynomial_coefficients` of the design and rolling resistance.
    swivel : ndarray (m,), rad
        Swivel angles.
    fn : float, N
        Normal force, > 0 (the loads scale with it; the undefined-state test needs it nonzero).
    out : ndarray (len(UNIT_ROWS), m)
        Receives the loads, rows :data:`~castorlab.castor.loads_kernel.UNIT_ROWS` (N, N m).
    camber : ndarray (m,)
        Receives the camber (rad).
    ws : types.SimpleNamespace
        The ``poly`` views of :func:`~castorlab.castor.loads_kernel.workspace` of the block's size.

    Returns
    -------
    ndarray of bool (m,) or None or str
        True where the state is undefined (the numbers there are not meaningful); None when no
        state is; :data:`DECLINED` when a state's moment arm is below :data:`MIN_ARM` of the
        castor's reach, where the polynomials lose digits to cancellation (the general kernel,
        which divides early, keeps them): ``out`` is then not written.
    """
    power_rows = ws.power_rows
    cos, d, t = ws.cos, ws.d, ws.t
    cd, sd = power_rows[1], power_rows[5]
    power_rows[0][...] = 1.0
    np.cos(swivel, cd)
    np.sin(swivel, sd)
    np.multiply(cd, cd, power_rows[2])
    np.multiply(power_rows[2], cd, power_rows[3])
    np.multiply(power_rows[3], cd, power_rows[4])
    np.multiply(ws.powers_low, sd, ws.powers_sin)      # s c, s c^2, s c^3
    _product_in_chunks(coef.table, ws.powers, ws.values)
    n0, n1 = ws.numerators
    cos2, mm, rw_p, s_z = ws.value_rows
    np.sqrt(cos2, cos)                                 # >= MIN_COS_CAMBER on the whole circle
    np.multiply(rw_p, cos, t)
    np.subtract(mm, t, d)
    absd = ws.absd
    np.abs(d, absd)
    if float(absd.min()) < coef.well_conditioned:   # the arm |d| / cos >= |d|
        return DECLINED
    np.multiply(d, cos, d)
    np.divide(fn, d, d)                                # F_n / (cos d) from here on: the loads come out in newtons
    outputs = out[0:8]
    np.multiply(n0, cos, outputs)
    np.add(outputs, n1, outputs)
    np.multiply(outputs, d, outputs)
    lateral = out[0]
    np.abs(lateral, t)
    bad = None
    if coef.check_flat or not float(t.max()) <= MAX_LATERAL_FORCE_RATIO * fn:
        bad = _undefined(coef, ws, t, fn)
        if not bad.any():
            bad = None
    moment, squares = out[3:6], ws.squares
    np.multiply(moment, moment, squares)
    np.add.reduce(squares, 0, out=t)
    np.sqrt(t, out[12])
    radial = out[2]
    np.multiply(radial, radial, radial)
    np.add(radial, np.array((coef.fr * fn) ** 2), radial)
    np.sqrt(radial, radial)
    np.arctan2(s_z, cos, camber)                      # = arcsin(s_z), cos = sqrt(1 - s_z^2)
    out[8:12] = coef.constants * fn
    return bad


#: columns per matrix product: OpenBLAS starts threads above about 2^18 multiply-adds, which for these
#: small products costs more than it brings (and competes with the caller's own processes)
PRODUCT_COLUMNS = 1024


def _product_in_chunks(table, powers, values):
    m = powers.shape[1]
    if m <= PRODUCT_COLUMNS:
        np.matmul(table, powers, out=values)
        return
    for start in range(0, m, PRODUCT_COLUMNS):
        stop = min(start + PRODUCT_COLUMNS, m)
        np.matmul(table, powers[:, start:stop], out=values[:, start:stop])


def _undefined(coef, ws, abs_lateral, fn):
    """The mask of undefined states (the four tests of the general kernel), once one may be."""
    power_rows = ws.power_rows
    cos = ws.cos
    q = 1.0 / np.maximum(cos, FLAT_WHEEL_TOL)
    lin, cd, sd = coef.linear, power_rows[1], power_rows[5]
    e = lin[15, 0] + lin[15, 1] * cd + lin[15, 2] * sd
    arm = ws.absd * q
    bad = (cos < FLAT_WHEEL_TOL) | (np.abs(e) * q < FLAT_WHEEL_TOL) | ~(abs_lateral <= MAX_LATERAL_FORCE_RATIO * fn)
    if (arm < coef.arm).any():   # an arm within the bound: compare it with |r_C/D| itself (the documented tolerance)
        s_x, s_y, s_z, ra_x, ra_y, ra_z = (lin[j, 0] + lin[j, 1] * cd + lin[j, 2] * sd for j in (0, 1, 2, 9, 10, 11))
        bad |= arm <= MOMENT_ARM_TOL * _reach(coef.rw, s_x, s_y, s_z, ra_x, ra_y, ra_z, q, cos)
    return bad
