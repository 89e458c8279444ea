"""Bracketed root finding on arrays, with NumPy alone (Chandrupatla's method).

The swivel kinematics, the castor's heights and rest orientation, the tire's steady state and the
cant design each need roots of smooth functions inside brackets they have found on a grid. SciPy's
``scipy.optimize`` would serve, but importing it costs more than a design takes (it pulls in
``scipy.linalg``, ``scipy.special`` and more), so castorlab's common paths use this instead.

Chandrupatla's method (Chandrupatla 1997, *Advances in Engineering Software* 28, 145-149) keeps a
bracket, takes inverse quadratic interpolation steps where they are safe and bisects otherwise; it
converges superlinearly and never leaves the bracket. Every element of an array iterates alone
(a converged element stops changing), so one call solves a whole grid of problems.
"""

from __future__ import annotations

import math

import numpy as np

from .errors import ParameterError

__all__ = ["find_root", "minimize_bounded", "MAX_ITERATIONS"]

#: iterations after which a root search stops; bisection alone halves the bracket each time, so
#: 200 reach any float bracket's resolution
MAX_ITERATIONS = 200


def find_root(f, lower, upper, *, xtol: float = 1e-14, args=()):
    """Roots of ``f`` in the brackets ``[lower, upper]`` (a sign change in each), elementwise.

    Parameters
    ----------
    f : callable
        ``f(x, *args)``, vectorized over ``x``: returns an array of x's shape (any unit).
    lower, upper : float or array_like
        Brackets (the unit of x); ``f(lower)`` and ``f(upper)`` must not have the same sign, unless
        ``lower == upper`` (then that point is returned: a placeholder for an element without a root);
        finite, or NaN for an element without a problem. Where a bracket is NaN or ``f`` is not
        finite at one of its ends, that element's root is NaN.
    xtol : float, optional
        Absolute tolerance on x (unit of x; default 1e-14), on top of a relative one of 4 eps.
    args : tuple, optional
        Further arguments of ``f`` (arrays that broadcast with x).

    Returns
    -------
    float or ndarray
        The roots (unit of x); a float for scalar brackets.

    Raises
    ------
    ParameterError
        A bracket without a sign change (a caller's fault, not a user's).
    """
    scalar = np.ndim(lower) == 0 and np.ndim(upper) == 0
    _check_tolerance(xtol)
    try:
        a, b = np.broadcast_arrays(np.asarray(lower, dtype=float), np.asarray(upper, dtype=float))
    except (TypeError, ValueError):
        raise ParameterError("find_root: the brackets must be real numbers of shapes that broadcast") from None
    if np.any(np.isinf(a)) or np.any(np.isinf(b)):
        raise ParameterError("find_root: the brackets must be finite")
    a, b = a.astype(float, copy=True), b.astype(float, copy=True)
    # an element with a NaN bracket has no problem to solve (an undefined state): its root is NaN
    missing = np.isnan(a) | np.isnan(b)
    a[missing], b[missing] = 0.0, 0.0
    fa, fb = (
        np.asarray(f(a, *args), dtype=float) * np.ones_like(a),
        np.asarray(f(b, *args), dtype=float) * np.ones_like(a),
    )
    # f not finite at an end: no root can be bracketed there, the element's root is NaN (never a number)
    nonfinite = ~(np.isfinite(fa) & np.isfinite(fb)) & (a != b)
    missing = missing | nonfinite
    a, b = np.where(nonfinite, 0.0, a), np.where(nonfinite, 0.0, b)
    fa, fb = np.where(nonfinite, 0.0, fa), np.where(nonfinite, 0.0, fb)
    if np.any((np.sign(fa) * np.sign(fb) > 0) & (a != b)):
        raise ParameterError("find_root: a bracket holds no sign change")
    # the Chandrupatla state: b the newest point, a the other end of the bracket, c the previous a
    c, fc = a.copy(), fa.copy()
    t = np.full(a.shape, 0.5)
    x = np.where(fa == 0, a, b)
    done = (fa == 0) | (fb == 0) | (a == b)
    a, b = np.where(done, x, a), np.where(done, x, b)
    fa, fb = np.where(done, 0.0, fa), np.where(done, 0.0, fb)
    eps = np.finfo(float).eps
    for _ in range(MAX_ITERATIONS):
        if np.all(done):
            break
        xt = a + t * (b - a)
        ft = np.asarray(f(xt, *args), dtype=float) * np.ones_like(a)
        same = np.sign(ft) == np.sign(a * 0 + fa)
        # the new bracket: [xt, b] if ft has a's sign, else [a, xt]
        c = np.where(same, a, b)
        fc = np.where(same, fa, fb)
        b = np.where(same, b, a)
        fb = np.where(same, fb, fa)
        a, fa = xt, ft
        x = np.where(np.abs(fa) < np.abs(fb), a, b)
        fx = np.where(np.abs(fa) < np.abs(fb), fa, fb)
        tol = 2 * eps * np.abs(x) + 0.5 * xtol
        with np.errstate(divide="ignore", invalid="ignore"):
            tlim = tol / np.abs(b - a)
            done = done | (fx == 0) | (tlim > 0.5) | ~np.isfinite(tlim)
            xi = (a - b) / (c - b)
            phi = (fa - fb) / (fc - fb)
            quadratic = (phi * phi < xi) & ((1 - phi) ** 2 < 1 - xi)
            t_new = np.where(
                quadratic, fa / (fb - fa) * fc / (fb - fc) + (c - a) / (b - a) * fa / (fc - fa) * fb / (fc - fb), 0.5
            )
        t = np.clip(np.where(np.isfinite(t_new), t_new, 0.5), tlim, 1 - tlim)
        t = np.where(np.isfinite(t), t, 0.5)
        # converged elements keep their point: freeze the bracket at it
        a = np.where(done, x, a)
        b = np.where(done, x, b)
        fa = np.where(done, fx, fa)
        fb = np.where(done, fx, fb)
    x = np.where(missing, np.nan, x)
    return float(x) if scalar else x


def minimize_bounded(f, lower: float, upper: float, *, xtol: float = 1e-12, max_iterations: int = 500):
    """The minimum of a scalar function on ``[lower, upper]`` (Brent's method, as ``fminbound``).

    Golden-section steps with parabolic interpolation where it is safe (Brent 1973, *Algorithms for
    Minimization without Derivatives*, ch. 5): a local minimum of a unimodal ``f`` to within
    ``xtol`` plus ``sqrt(eps)`` relative, without SciPy's import.

    Parameters
    ----------
    f : callable
        ``f(x)`` for a float ``x``: returns a float (any unit).
    lower, upper : float
        The interval (unit of x), ``lower < upper``.
    xtol : float, optional
        Absolute tolerance on x (unit of x; default 1e-12).
    max_iterations : int, optional
        Evaluations of ``f`` after which the search stops (default 500).

    Returns
    -------
    (float, float)
        The minimizing x (unit of x) and ``f`` there.
    """
    if not (isinstance(lower, (int, float, np.floating)) and isinstance(upper, (int, float, np.floating))):
        raise ParameterError(f"minimize_bounded: the interval's ends must be real numbers, got {lower!r}, {upper!r}")
    if not (math.isfinite(lower) and math.isfinite(upper)):
        raise ParameterError(f"minimize_bounded: the interval [{lower!r}, {upper!r}] must be finite")
    if not lower < upper:
        raise ParameterError(f"minimize_bounded: the interval [{lower!r}, {upper!r}] is empty")
    _check_tolerance(xtol)
    if isinstance(max_iterations, bool) or not isinstance(max_iterations, int) or not 1 <= max_iterations <= 10_000:
        raise ParameterError(
            f"minimize_bounded: max_iterations = {max_iterations!r}; use a whole number from 1 to 10000"
        )
    golden = 0.5 * (3.0 - 5.0**0.5)
    sqrt_eps = np.finfo(float).eps ** 0.5
    a, b = float(lower), float(upper)
    x = w = v = a + golden * (b - a)
    fx = fw = fv = _finite(f, x)
    d = e = 0.0
    for _ in range(max_iterations):
        middle = 0.5 * (a + b)
        tol1 = sqrt_eps * abs(x) + xtol / 3.0
        tol2 = 2.0 * tol1
        if abs(x - middle) <= tol2 - 0.5 * (b - a):
            break
        parabolic = False
        if abs(e) > tol1:
            # a parabola through x, w and v
            r = (x - w) * (fx - fv)
            q = (x - v) * (fx - fw)
            p = (x - v) * q - (x - w) * r
            q = 2.0 * (q - r)
            if q > 0.0:
                p = -p
            q = abs(q)
            if abs(p) < abs(0.5 * q * e) and q * (a - x) < p < q * (b - x):
                e, d = d, p / q
                u = x + d
                parabolic = True
                if u - a < tol2 or b - u < tol2:
                    d = tol1 if x < middle else -tol1
        if not parabolic:
            e = (b - x) if x < middle else (a - x)
            d = golden * e
        u = x + (d if abs(d) >= tol1 else (tol1 if d > 0 else -tol1))
        fu = _finite(f, u)
        if fu <= fx:
            if u < x:
                b = x
            else:
                a = x
            v, fv, w, fw, x, fx = w, fw, x, fx, u, fu
        else:
            if u < x:
                a = u
            else:
                b = u
            if fu <= fw or w == x:
                v, fv, w, fw = w, fw, u, fu
            elif fu <= fv or v in (x, w):
                v, fv = u, fu
    return float(x), float(fx)


def _check_tolerance(xtol) -> None:
    if isinstance(xtol, bool) or not isinstance(xtol, (int, float, np.floating)) or not 0 < xtol < math.inf:
        raise ParameterError(f"xtol = {xtol!r}: use a finite tolerance > 0")


def _finite(f, x: float) -> float:
    """``f(x)`` as a float; a value that is not a finite real number is refused (a minimum cannot rank it)."""
    try:
        value = float(f(x))
    except (TypeError, ValueError):
        raise ParameterError(f"minimize_bounded: f({x!r}) is not a real number") from None
    if not math.isfinite(value):
        raise ParameterError(f"minimize_bounded: f({x!r}) = {value!r} is not finite")
    return value
