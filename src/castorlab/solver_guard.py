"""One guard for every integration and eigenproblem: it ends in a one-line error, never a hang.

A time integration (:func:`scipy.integrate.solve_ivp`, the batch stepper of
:mod:`castorlab.vehicle._batch`) can crawl, fail inside its Fortran code ("Unexpected istate in
LSODA"), meet a division by zero in the equations of motion or return NaN states; an eigenproblem
raises NumPy's ``LinAlgError`` on an infinite Jacobian. Each of these ends here in a
:class:`~castorlab.errors.ParameterError` naming the computation, the time reached and what to
change: the rates are counted (at most :data:`~castorlab.constants.MAX_RATE_EVALUATIONS` per
integration), arithmetic errors inside them are caught, and the result is checked to be finite.
"""

from __future__ import annotations

import numpy as np

from .errors import ParameterError

__all__ = ["check_finite_states", "eigen_guarded", "guard_rates", "solve_ivp_guarded"]

_ADVICE = "the parameters lie beyond what the model resolves (see the bounds in docs/limits.md)"


def guard_rates(fun, what: str, budget: int | None = None):
    """``fun`` counted and guarded: past ``budget`` calls, or on an arithmetic error, a ParameterError.

    Parameters
    ----------
    fun : callable
        ``fun(t, y)``, the rates of an integration (t in s).
    what : str
        The computation, for the message (e.g. ``'simulate'``).
    budget : int, optional
        Most calls (a count); default :data:`~castorlab.constants.MAX_RATE_EVALUATIONS`.

    Returns
    -------
    callable
        ``guarded(t, y)``, the same rates.
    """
    from .constants import MAX_RATE_EVALUATIONS

    budget = MAX_RATE_EVALUATIONS if budget is None else budget
    calls = [0]

    def guarded(t, y):
        calls[0] += 1
        if calls[0] > budget:
            raise ParameterError(
                f"{what}: the integration took {budget:,} evaluations of the equations of motion "
                f"and reached only t = {float(np.min(t)):.4g} s (at most MAX_RATE_EVALUATIONS); "
                f"{_ADVICE}, or shorten the run"
            )
        try:
            return fun(t, y)
        except ArithmeticError as error:
            raise ParameterError(
                f"{what}: the equations of motion cannot be evaluated at t = {float(np.min(t)):.4g} s "
                f"({type(error).__name__}: {error}); {_ADVICE}"
            ) from None

    return guarded


def check_finite_states(what: str, time, states) -> None:
    """A ParameterError if ``states`` (time on the last axis) hold a non-finite value.

    Parameters
    ----------
    what : str
        The computation, for the message.
    time : array_like (m,), s
        The sample times.
    states : array_like (..., m), any units
        The integrated states.
    """
    states = np.asarray(states, dtype=float)
    bad = ~np.isfinite(states)
    if np.any(bad):
        first = float(np.asarray(time, dtype=float)[int(np.argmax(bad.reshape(-1, bad.shape[-1]).any(axis=0)))])
        raise ParameterError(f"{what}: the integration gave non-finite states from t = {first:.4g} s; {_ADVICE}")


def solve_ivp_guarded(fun, t_span, y0, *, what: str, budget: int | None = None, **options):
    """:func:`scipy.integrate.solve_ivp` with :func:`guard_rates`; a failure or NaN is a ParameterError.

    Parameters
    ----------
    fun : callable
        ``fun(t, y)``, the rates (t in s).
    t_span : (float, float), s
        Start and end time.
    y0 : array_like, any units
        Start state.
    what : str
        The computation, for the message.
    budget : int, optional
        Most evaluations of ``fun`` (a count); default :data:`~castorlab.constants.MAX_RATE_EVALUATIONS`.
    **options
        Passed to ``solve_ivp`` (``method``, ``t_eval``, ``rtol``, ``atol``, ...).

    Returns
    -------
    OdeResult
        The successful solution, every state finite.
    """
    from scipy.integrate import solve_ivp

    solution = solve_ivp(guard_rates(fun, what, budget), t_span, y0, **options)
    if not solution.success:
        reached = float(solution.t[-1]) if np.size(solution.t) else float(t_span[0])
        raise ParameterError(
            f"{what}: the integration failed at t = {reached:.4g} s ({' '.join(solution.message.split())}); {_ADVICE}"
        )
    check_finite_states(what, solution.t, solution.y)
    return solution


def eigen_guarded(what: str, matrix, vectors: bool = True):
    """:func:`numpy.linalg.eig` (or ``eigvals``) of finite matrices, or a ParameterError.

    Parameters
    ----------
    what : str
        The computation, for the message.
    matrix : array_like (..., n, n), any units
        The matrices (e.g. Jacobians, 1/s).
    vectors : bool, optional
        Return eigenvectors too (default True).

    Returns
    -------
    ndarray or (ndarray, ndarray), unit of ``matrix``
        Eigenvalues (and eigenvectors in the columns, dimensionless), as NumPy gives them.
    """
    matrix = np.asarray(matrix)
    if not np.all(np.isfinite(matrix)):
        raise ParameterError(
            f"{what}: the linearized equations are not finite (at "
            f"{int(np.sum(~np.isfinite(matrix)))} of {matrix.size} entries); {_ADVICE}"
        )
    return np.linalg.eig(matrix) if vectors else np.linalg.eigvals(matrix)
