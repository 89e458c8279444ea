"""Many initial-value problems integrated together, each with its own adaptive steps.

The batched simulation (:func:`castorlab.vehicle.simulate.simulate` with array parameters)
evaluates one vectorized right-hand side over every run of the batch, but each run keeps its
own time, step size and error control: a run in a hard start-up takes small steps while its
neighbors cruise, and no run's error hides in a norm over the whole batch. The method is
SciPy's ``RK45`` (Dormand-Prince 5(4)) step for step: the same tableau (read from
:class:`scipy.integrate.RK45`), the same initial step, the same RMS error norm over one run's
state, the same step-size factors and the same quartic dense output at the sample times, so a
run of the batch equals ``solve_ivp(..., method="RK45")`` of that run alone to rounding (a test
holds them to 1e-9).
"""

from __future__ import annotations

import numpy as np

__all__ = ["integrate_batch"]

SAFETY, MIN_FACTOR, MAX_FACTOR = 0.9, 0.2, 10.0


def _rms(x: np.ndarray) -> np.ndarray:
    return np.sqrt(np.mean(x * x, axis=0))


def integrate_batch(make_fun, t_end: float, y0: np.ndarray, t_eval: np.ndarray, rtol: float, atol: np.ndarray):
    """Integrate ``dy/dt = f(t, y)`` for every column of ``y0`` from t = 0 to ``t_end``.

    Parameters
    ----------
    make_fun : callable
        ``make_fun(index)`` returns ``f(t, y)`` for the runs ``index`` (int array), with ``t``
        of shape (k,) (s) and ``y`` of shape (n, k), returning (n, k). It is called again only
        when the set of running members changes.
    t_end : float, s
        End time (> 0).
    y0 : ndarray (n, N)
        Start states, one column per run.
    t_eval : ndarray (m,), s
        Increasing sample times within [0, t_end].
    rtol : float
        Relative tolerance (dimensionless).
    atol : ndarray (n,)
        Absolute tolerance of each state component (units of the state).

    Returns
    -------
    samples : ndarray (n, N, m)
        The states at ``t_eval``.
    steps : ndarray (N,) of int
        Accepted steps of each run (a count).
    failed : ndarray (N,) of bool
        True where a run could not go on (a step below rounding, or a non-finite derivative);
        its samples from there on are NaN.
    """
    from scipy.integrate import RK45

    a, b, c, e, p = RK45.A, RK45.B, RK45.C, RK45.E, RK45.P
    exponent = -1.0 / (RK45.error_estimator_order + 1)
    n, size = y0.shape
    atol = np.asarray(atol, dtype=float)[:, None]
    t_eval = np.asarray(t_eval, dtype=float)
    m = t_eval.size
    padded = np.append(t_eval, np.inf)
    out = np.full((n, size, m), np.nan)
    steps = np.zeros(size, dtype=int)
    failed = np.zeros(size, dtype=bool)

    active = np.arange(size)
    fun = make_fun(active)
    t = np.zeros(size)
    y = np.array(y0, dtype=float)
    f = fun(t, y)
    # the initial step of scipy.integrate._ivp.common.select_initial_step, per run
    scale = atol + np.abs(y) * rtol
    d0, d1 = _rms(y / scale), _rms(f / scale)
    with np.errstate(divide="ignore", invalid="ignore"):
        h0 = np.where((d0 < 1e-5) | (d1 < 1e-5), 1e-6, 0.01 * d0 / d1)
    h0 = np.minimum(h0, t_end)
    f1 = fun(t + h0, y + h0 * f)
    d2 = _rms((f1 - f) / scale) / h0
    with np.errstate(divide="ignore"):
        h1 = np.where(
            (d1 <= 1e-15) & (d2 <= 1e-15),
            np.maximum(1e-6, h0 * 1e-3),
            (0.01 / np.maximum(d1, d2)) ** (1.0 / (RK45.error_estimator_order + 1)),
        )
    h_abs = np.minimum(np.minimum(100 * h0, h1), t_end)
    rejected = np.zeros(size, dtype=bool)
    following = np.zeros(size, dtype=int)  # the next sample each run has to fill
    stages = np.empty((7, n, size))

    def combine(weights, k):  # sum_j weights[j] k[j] as one matrix-vector product
        return (weights @ k.reshape(k.shape[0], -1)).reshape(k.shape[1:])

    while active.size:
        ta, ya, fa, ha = t[active], y[:, active], f[:, active], h_abs[active]
        min_step = 10 * np.abs(np.nextafter(ta, np.inf) - ta)
        ha = np.maximum(ha, min_step)
        stuck = ~np.all(np.isfinite(fa), axis=0)
        t_new = np.minimum(ta + ha, t_end)
        h = t_new - ta
        if stages.shape[2] != active.size:
            stages = np.empty((7, n, active.size))
        k = stages
        k[0] = fa
        for s in range(1, 6):
            dy = combine(a[s, :s], k[:s]) * h
            k[s] = fun(ta + c[s] * h, ya + dy)
        y_new = ya + h * combine(b, k[:6])
        f_new = fun(t_new, y_new)
        k[6] = f_new
        scale = atol + np.maximum(np.abs(ya), np.abs(y_new)) * rtol
        with np.errstate(invalid="ignore", over="ignore"):
            error = _rms(combine(e, k) * h / scale)
            accept = error < 1
            with np.errstate(divide="ignore"):
                grow = np.where(error == 0, MAX_FACTOR, np.minimum(MAX_FACTOR, SAFETY * error**exponent))
                shrink = np.maximum(MIN_FACTOR, SAFETY * error**exponent)
        grow = np.where(rejected[active], np.minimum(1.0, grow), grow)
        stuck |= ~np.isfinite(error) | (~accept & (ha * shrink < min_step))
        h_abs[active] = np.where(accept, h * grow, h * shrink)  # scipy scales the clipped step
        rejected[active] = ~accept
        done = accept & ~stuck
        if np.any(done):
            runs = active[done]
            # quartic dense output of RK45 for the samples inside the step
            told, hd, yold, tnew = ta[done], h[done], ya[:, done], t_new[done]
            q = None
            while True:
                nxt = following[runs]
                due = padded[nxt] <= tnew
                if not due.any():
                    break
                if q is None:  # Q = K^T P of RK45, as (4, n, k)
                    kd = k[:, :, done]
                    q = (p.T @ kd.reshape(7, -1)).reshape(p.shape[1], n, -1)
                x = (t_eval[nxt[due]] - told[due]) / hd[due]
                value, power = 0.0, 1.0
                for j in range(q.shape[0]):
                    power = power * x
                    value = value + q[j][:, due] * power
                out[:, runs[due], nxt[due]] = yold[:, due] + hd[due] * value
                following[runs[due]] += 1
            t[runs], y[:, runs], f[:, runs] = t_new[done], y_new[:, done], f_new[:, done]
            steps[runs] += 1
        failed[active[stuck]] = True
        finished = (done & (t_new >= t_end)) | stuck
        if np.any(finished):
            active = active[~finished]
            if active.size:
                fun = make_fun(active)
    return out, steps, failed
