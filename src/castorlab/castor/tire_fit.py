"""Measure a castor's tire by a kick test: fit cornering coefficient, relaxation length and swivel damping.

The castor is towed (or pushed on its chair, the mount running straight) at a steady speed; the
fork is kicked and let go, and its swivel angle is recorded while the kick dies away. At each
speed the decay shows the towed castor's modes (a swivel oscillation and a slip lag): two or
three numbers per speed for three unknowns, so two or more speeds determine them.

The model is the towed castor's linearization (:func:`castorlab.castor.shimmy.towed_castor_stability`,
the same one the shimmy verdict uses): with ``J`` its Jacobian at the run's speed, the swivel
angle after the kick is ``offset + [expm(J t) x0]_swivel``. The offset (the sensor's zero and
the steady swivel) and the state just after the kick ``x0`` (swivel, rate, slip) are linear in
the record; they are solved for each run by least squares inside the search (variable
projection), so the nonlinear search is over the three tire and bearing parameters only
(:func:`scipy.optimize.least_squares`, from a coarse grid of starting points). Their
uncertainties follow from the Jacobian of the projected residual at the optimum, with the noise
estimated from the residual.

A large kick breaks the linearization (its error grows as the swing squared, and a sliding tire
is not linear at all): each record is used from where the fitted swing stays within
:data:`LINEAR_SWING` (0.02 rad) and the tire force within a quarter of the friction limit (tanh
within 2 % of linear); a record that never gets there is refused.
Refused as well, naming the run: one speed only, a record that does not decay (no kick, too
short, or a castor that shimmies at that speed), a clipped signal (the sensor's range), and a
fit whose uncertainty leaves a parameter undetermined.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .._results import ResultMixin
from ..bounds import check_bounded
from ..constants import MAX_SPEED
from ..errors import ParameterError, ParameterTypeError
from ..validation import check_array, check_at_most, check_scalar
from .design import Castor
from .shimmy import MIN_TOWING_SPEED, towed_castor_stability
from .tire import MAX_CORNERING_COEFFICIENT, MAX_RELAXATION_LENGTH, MIN_RELAXATION_LENGTH, Tire

__all__ = ["KickRun", "TowedCastorFit", "fit_towed_castor", "kick_run_checks"]

#: samples a run needs at least (after trimming a large kick)
MIN_SAMPLES = 20
#: largest relative standard uncertainty of a fitted parameter before the runs are said not to determine it
MAX_RELATIVE_UNCERTAINTY = 0.2
#: the tire force used must stay within this share of the friction limit (tanh within 2 % of linear)
LINEAR_SHARE = 0.25
#: rad: the swing used must stay within this (about 1 deg): the linearization's error grows as its square
#: (a 0.05 rad kick fitted whole biases the damping by about 5 %, from 0.02 rad on by under 1 %)
LINEAR_SWING = 0.02
#: a record decays when the RMS of its last quarter is below this share of its first quarter's
DECAY_RATIO = 0.5
#: starting grid of the search: cornering coefficients (1/rad), relaxation lengths (m), dampings per sqrt(I k)
_GRID = (np.array([2.0, 5.0, 12.0, 30.0]), np.array([0.004, 0.01, 0.025, 0.06, 0.15]), np.array([0.0, 0.1, 0.4]))


@dataclass(frozen=True, repr=False)
class KickRun(ResultMixin):
    """One run of a kick test as the fit used it.

    Attributes
    ----------
    speed : float, m/s
        Towing speed.
    start : float, s
        Time of the first sample used (later than the record's first where a large kick was trimmed).
    samples : int
        Samples used.
    residual : float, rad
        RMS of the fit's residual over the samples used.
    offset : float, rad
        Fitted offset of the record (sensor zero plus the steady swivel).
    kick : ndarray (3,), SI
        Fitted state at ``start`` relative to steady rolling: swivel (rad), swivel rate (rad/s), slip.
    """

    speed: float
    start: float
    samples: int
    residual: float
    offset: float
    kick: np.ndarray


@dataclass(frozen=True, repr=False)
class TowedCastorFit(ResultMixin):
    """The tire and swivel damping a kick test measured.

    Attributes
    ----------
    tire : Tire
        The base tire with the fitted ``cornering_coefficient`` and ``relaxation_length``: use it
        wherever a :class:`~castorlab.castor.tire.Tire` goes.
    cornering_coefficient, cornering_coefficient_std : float, 1/rad
        Fitted cornering stiffness per newton of load, and its standard uncertainty.
    relaxation_length, relaxation_length_std : float, m
    swivel_damping, swivel_damping_std : float, N m s/rad
    correlation : ndarray (3, 3)
        Dimensionless correlation of the three (cornering coefficient, relaxation length, damping).
    runs : tuple of KickRun
        Each run as used, with its residual.
    noise : float, rad
        RMS residual of all runs (the noise the uncertainties assume).
    """

    tire: Tire
    cornering_coefficient: float
    cornering_coefficient_std: float
    relaxation_length: float
    relaxation_length_std: float
    swivel_damping: float
    swivel_damping_std: float
    correlation: np.ndarray
    runs: tuple
    noise: float

    def sentence(self) -> str:
        """The fit in words, with its uncertainties.

        Returns
        -------
        str
        """
        return (
            f"cornering coefficient {self.cornering_coefficient:.3g} +- {self.cornering_coefficient_std:.2g} /rad, "
            f"relaxation length {self.relaxation_length * 1000:.3g} +- {self.relaxation_length_std * 1000:.2g} mm, "
            f"swivel damping {self.swivel_damping:.3g} +- {self.swivel_damping_std:.2g} N m s/rad "
            f"({len(self.runs)} runs, residual {self.noise:.2g} rad)"
        )


def _name(i, run) -> str:
    return f"runs[{i}]" + (f" ({run['id']!r})" if isinstance(run, Mapping) and "id" in run else "")


def kick_run_checks(runs) -> list:
    """Validate kick-test runs: keys, arrays, two speeds, no clipping, a decay. Returns them as SI arrays.

    Parameters
    ----------
    runs : sequence of mapping
        Each with ``speed`` (m/s), ``time`` (s, increasing) and ``swivel`` (rad), and optionally
        ``id`` (a label for messages).

    Returns
    -------
    list of tuple
        ``(name, speed, time, swivel)`` per run.
    """
    if isinstance(runs, (str, bytes, Mapping)) or not isinstance(runs, Sequence):
        raise ParameterTypeError(
            f"runs: expected a sequence of mappings with speed, time and swivel, got {type(runs).__name__}"
        )
    checked = []
    for i, run in enumerate(runs):
        name = _name(i, run)
        if not isinstance(run, Mapping):
            raise ParameterTypeError(
                f"{name}: expected a mapping with speed, time and swivel, got {type(run).__name__}"
            )
        unknown = sorted(set(run) - {"speed", "time", "swivel", "id"})
        missing = [k for k in ("speed", "time", "swivel") if k not in run]
        if unknown or missing:
            raise ParameterError(
                f"{name}: {'unknown key ' + repr(unknown[0]) if unknown else 'missing key ' + repr(missing[0])}"
                "; a run has speed (m/s), time (s) and swivel (rad), and may have an id"
            )
        speed = check_at_most(f"{name} speed", run["speed"], MAX_SPEED, "speed", "positive")
        if np.ndim(speed) or speed < MIN_TOWING_SPEED:
            raise ParameterError(f"{name} speed = {run['speed']!r}: give one speed of at least {MIN_TOWING_SPEED} m/s")
        time = np.asarray(check_array(f"{name} time", run["time"], kind="time"), dtype=float)
        swivel = np.asarray(check_array(f"{name} swivel", run["swivel"], kind="angle"), dtype=float)
        if time.ndim != 1 or swivel.shape != time.shape:
            raise ParameterError(
                f"{name}: time and swivel must be 1-D arrays of one length, got shapes {time.shape} and {swivel.shape}"
            )
        if time.size < MIN_SAMPLES:
            raise ParameterError(f"{name}: {time.size} samples; a run needs at least {MIN_SAMPLES}")
        if np.any(np.diff(time) <= 0):
            raise ParameterError(f"{name} time: it must increase (sample {int(np.argmax(np.diff(time) <= 0)) + 1})")
        _check_signal(name, swivel)
        checked.append((name, float(speed), time, swivel))
    if len({s for _n, s, _t, _w in checked}) < 2:
        shown = ", ".join(f"{s:g}" for s in sorted({s for _n, s, _t, _w in checked})) or "none"
        raise ParameterError(
            f"runs: speeds {shown} m/s; the fit needs runs at two or more speeds (at one speed the "
            "decay shows two or three numbers for three unknowns: cornering coefficient, relaxation "
            "length and damping cannot be told apart)"
        )
    return checked


def _check_signal(name, swivel) -> None:
    """Refuse a clipped record (the sensor's range) and one that does not decay."""
    span = float(np.ptp(swivel))
    if span == 0:
        raise ParameterError(f"{name} swivel: the record is flat; no kick is recorded")
    for extreme, label in ((swivel.max(), "largest"), (swivel.min(), "smallest")):
        at = np.abs(swivel - extreme) <= 1e-9 * span
        if np.any(at[1:] & at[:-1]):
            raise ParameterError(
                f"{name} swivel: the signal is clipped (it stays at its {label} value "
                f"{extreme:.6g} rad for {int(at.sum())} samples, the sensor's range); record "
                "with a larger range or a smaller kick"
            )
    quarter = max(swivel.size // 4, 2)
    rest = swivel - np.median(swivel[-quarter:])
    first, last = np.sqrt(np.mean(rest[:quarter] ** 2)), np.sqrt(np.mean(rest[-quarter:] ** 2))
    if not last < DECAY_RATIO * first:
        raise ParameterError(
            f"{name} swivel: no decay (the RMS swing of its last quarter is {last / first:.2g} "
            "times its first quarter's); the kick must die away within the record: record longer, "
            "or at a speed where the castor does not shimmy"
        )


def _basis(jacobian, time) -> np.ndarray:
    """``[1, expm(J t)[0, j] for j in 0..2]`` at ``time`` for Jacobians (..., 3, 3): (..., n, 4)."""
    values, vectors = np.linalg.eig(jacobian)
    inverse = np.linalg.inv(vectors)
    modes = np.exp(values[..., None, :] * time[..., :, None])  # (..., n, 3)
    # expm(J t)[0, j] = sum_k V[0, k] exp(lambda_k t) V^-1[k, j]
    rows = np.einsum("...k,...nk,...kj->...nj", vectors[..., 0, :], modes, inverse).real
    return np.concatenate([np.ones(rows.shape[:-1] + (1,)), rows], axis=-1)


def _project(basis, signal):
    """Least-squares coefficients and residual of ``signal`` (..., n) on ``basis`` (..., n, 4)."""
    scale = np.linalg.norm(basis, axis=-2, keepdims=True)
    scale = np.where(scale > 0, scale, 1.0)
    q, r = np.linalg.qr(basis / scale)
    projected = np.einsum("...ni,...n->...i", q, signal)
    residual = signal - np.einsum("...ni,...i->...n", q, projected)
    with np.errstate(all="ignore"):
        coefficients = np.linalg.solve(r, projected[..., None])[..., 0] / scale[..., 0, :]
    return coefficients, residual


class _Problem:
    """The runs, windows and model of one fit."""

    def __init__(self, castor, tire, normal_force, inertia, rolling_resistance, runs):
        self.castor, self.tire, self.fn, self.inertia, self.fr = castor, tire, normal_force, inertia, rolling_resistance
        self.runs = runs
        self.speeds = np.array([s for _n, s, _t, _w in runs])
        self.starts = [0] * len(runs)
        self.arm = float(abs(castor.trail)) + abs(float(tire.pneumatic_trail))

    def damping_scale(self, cornering):
        # sqrt(I k): the damping of the vertical axis's closed forms, k = arm C_alpha
        return np.sqrt(self.inertia * self.arm * cornering * self.fn)

    def jacobians(self, cornering, relaxation, damping):
        """(..., n_runs, 3, 3) for parameter arrays (...)."""
        c, s, d = (np.asarray(v, dtype=float)[..., None] for v in (cornering, relaxation, damping))
        tire = self.tire.replace(cornering_coefficient=c, relaxation_length=s)
        result = towed_castor_stability(
            self.castor,
            self.speeds,
            normal_force=self.fn,
            tire=tire,
            swivel_inertia=self.inertia,
            swivel_damping=d,
            rolling_resistance=self.fr,
            on_undefined="nan",
        )
        return result.jacobian

    def residuals(self, cornering, relaxation, damping):
        """Per run: (coefficients (..., 4), residual (..., n)) after projecting out offset and kick."""
        jac = self.jacobians(cornering, relaxation, damping)
        out = []
        for i, (_name, _speed, time, swivel) in enumerate(self.runs):
            k = self.starts[i]
            basis = _basis(jac[..., i, :, :], time[k:] - time[k])
            out.append(_project(basis, np.broadcast_to(swivel[k:], basis.shape[:-1])))
        return out

    def vector(self, x):
        cornering, relaxation = math.exp(x[0]), math.exp(x[1])
        damping = x[2] * float(self.damping_scale(cornering))
        parts = self.residuals(cornering, relaxation, damping)
        r = np.concatenate([p[1] for p in parts])
        return np.where(np.isfinite(r), r, 1e3)


def _start(problem: _Problem):
    """The best point of the starting grid (one batched evaluation)."""
    c, s, d = np.meshgrid(*_GRID, indexing="ij")
    damping = d * problem.damping_scale(c)
    parts = problem.residuals(c, s, damping)
    total = sum(np.sum(p[1] ** 2, axis=-1) for p in parts)
    total = np.where(np.isfinite(total), total, np.inf)
    best = np.unravel_index(int(np.argmin(total)), total.shape)
    return np.array([math.log(c[best]), math.log(s[best]), d[best]])


def fit_towed_castor(
    runs, *, castor: Castor, normal_force, swivel_inertia, tire: Tire | None = None, rolling_resistance=0.0
) -> TowedCastorFit:
    """Fit the tire's cornering coefficient and relaxation length, and the swivel damping, to kick tests.

    Parameters
    ----------
    runs : sequence of mapping
        Each run: ``speed`` (m/s, the steady towing speed), ``time`` (s, increasing, from just after
        the kick) and ``swivel`` (rad, the swivel angle; any zero); optionally ``id``. Two or more
        speeds.
    castor : Castor
        The castor tested (one design).
    normal_force : float, N
        Its normal force.
    swivel_inertia : float or None, kg m^2
        Inertia of fork and wheel about the swivel axis; None: from ``castor.mass``.
    tire : Tire, optional
        The tire whose other fields (camber coefficient, pneumatic trail, friction) the fitted tire
        keeps (default the ``solid-castor`` preset).
    rolling_resistance : float, optional
        Rolling-resistance coefficient (default 0).

    Returns
    -------
    TowedCastorFit
        The fitted tire (``.tire``), ``.swivel_damping``, their uncertainties and each run's residual.

    Raises
    ------
    ParameterError
        Runs that cannot determine the parameters: one speed only, a record that does not decay,
        a clipped signal, a kick that makes the tire slide throughout, or an uncertainty above
        :data:`MAX_RELATIVE_UNCERTAINTY`; the message names the run or the parameter.
    """
    from scipy.optimize import least_squares

    if not isinstance(castor, Castor) or castor.shape != ():
        raise ParameterTypeError(f"castor: expected one castorlab Castor, got {castor!r}"[:200])
    tire = Tire.preset("solid-castor") if tire is None else tire
    if not isinstance(tire, Tire) or any(np.ndim(v) for v in tire.as_dict().values()):
        raise ParameterTypeError("tire: expected one castorlab Tire (scalar fields)")
    fn = check_scalar("normal_force", normal_force, "positive", kind="force")
    if swivel_inertia is None:
        from .weight import swivel_inertia as from_mass

        if castor.mass.massless:
            raise ParameterError("swivel_inertia: give it (kg m^2), or give the castor mass properties")
        swivel_inertia = from_mass(castor)
    inertia = float(check_bounded("swivel_inertia", swivel_inertia, "swivel_inertia"))
    fr = check_scalar("rolling_resistance", rolling_resistance, "fraction")
    problem = _Problem(castor, tire, fn, inertia, fr, kick_run_checks(runs))
    x = _start(problem)
    for _attempt in range(3):  # refit once more if a large kick had to be trimmed
        solution = least_squares(
            problem.vector,
            x,
            # the search stays inside the lengths and stiffnesses a Tire holds (log parameters)
            bounds=(
                [-np.inf, math.log(MIN_RELAXATION_LENGTH), 0.0],
                [math.log(MAX_CORNERING_COEFFICIENT), math.log(MAX_RELAXATION_LENGTH), np.inf],
            ),
            x_scale="jac",
            xtol=1e-12,
            ftol=1e-12,
            gtol=1e-12,
            max_nfev=400,
        )
        x = solution.x
        if not _trim_large_kick(problem, x):
            break
    return _result(problem, solution)


def _state(problem, x, i):
    """The fitted state (3, n) of run i over its window, relative to steady rolling."""
    cornering, relaxation = math.exp(x[0]), math.exp(x[1])
    damping = x[2] * float(problem.damping_scale(cornering))
    jac = problem.jacobians(cornering, relaxation, damping)[i]
    _name, _speed, time, swivel = problem.runs[i]
    k = problem.starts[i]
    coefficients, _r = _project(_basis(jac, time[k:] - time[k]), swivel[k:])
    t = time[k:] - time[k]
    values, vectors = np.linalg.eig(jac)
    inverse = np.linalg.inv(vectors)
    state = (vectors @ (np.exp(values[:, None] * t[None, :]) * (inverse @ coefficients[1:])[:, None])).real
    return state, coefficients


def _trim_large_kick(problem, x) -> bool:
    """Move each window's start past where the fitted tire force exceeds LINEAR_SHARE of friction."""
    cornering = math.exp(x[0])
    stiffness = cornering * problem.fn
    limit = float(problem.tire.friction_limit(problem.fn, problem.fr))
    moved = False
    for i, (name, _speed, time, _swivel) in enumerate(problem.runs):
        state, _c = _state(problem, x, i)
        over = np.flatnonzero((np.abs(stiffness * state[2]) > LINEAR_SHARE * limit) | (np.abs(state[0]) > LINEAR_SWING))
        if over.size:
            start = problem.starts[i] + int(over[-1]) + 1
            if time.size - start < MIN_SAMPLES:
                raise ParameterError(
                    f"{name}: the swing stays beyond the linear range nearly to the end of the record "
                    f"(above {LINEAR_SWING} rad, or a tire force above {LINEAR_SHARE:.0%} of the "
                    "friction limit); kick less hard or record longer"
                )
            problem.starts[i] = start
            moved = True
    return moved


def _result(problem: _Problem, solution) -> TowedCastorFit:
    x = solution.x
    cornering, relaxation = math.exp(x[0]), math.exp(x[1])
    scale = float(problem.damping_scale(cornering))
    damping = x[2] * scale
    residual = solution.fun
    used = residual.size
    dof = used - 3 - 4 * len(problem.runs)
    if dof <= 0:
        raise ParameterError(f"runs: {used} samples for {3 + 4 * len(problem.runs)} unknowns; record longer")
    noise2 = float(residual @ residual) / dof
    jac = solution.jac
    # the parameters are (ln C, ln sigma, c / sqrt(I k)) and sqrt(I k) depends on C: back to (C, sigma, c)
    to_values = np.array([[cornering, 0.0, 0.0], [0.0, relaxation, 0.0], [0.5 * damping, 0.0, scale]])
    try:
        covariance = to_values @ np.linalg.inv(jac.T @ jac) @ to_values.T * noise2
    except np.linalg.LinAlgError:
        covariance = np.full((3, 3), np.inf)
    std = np.sqrt(np.abs(np.diag(covariance)))
    names = ("cornering coefficient", "relaxation length", "swivel damping")
    values = np.array([cornering, relaxation, damping])
    reference = np.array([cornering, relaxation, max(damping, 0.05 * scale)])
    for name, value, sigma, ref in zip(names, values, std, reference):
        if not sigma <= MAX_RELATIVE_UNCERTAINTY * ref:
            raise ParameterError(
                f"runs: they cannot determine the {name} ({value:.3g} +- {sigma:.2g}); record at "
                "speeds further apart, longer records, or with less noise"
            )
    with np.errstate(invalid="ignore", divide="ignore"):
        correlation = covariance / np.outer(std, std)
    kick_runs = []
    for i, (_name, speed, time, _swivel) in enumerate(problem.runs):
        state, coefficients = _state(problem, x, i)
        k = problem.starts[i]
        segment = problem.residuals(cornering, relaxation, damping)[i][1]
        kick_runs.append(
            KickRun(
                speed=speed,
                start=float(time[k]),
                samples=int(time.size - k),
                residual=float(np.sqrt(np.mean(segment**2))),
                offset=float(coefficients[0]),
                kick=state[:, 0].copy(),
            )
        )
    fitted = problem.tire.replace(
        cornering_coefficient=cornering,
        relaxation_length=relaxation,
        name="kick test" if not problem.tire.name else f"kick test ({problem.tire.name} base)",
    )
    return TowedCastorFit(
        tire=fitted,
        cornering_coefficient=cornering,
        cornering_coefficient_std=float(std[0]),
        relaxation_length=relaxation,
        relaxation_length_std=float(std[1]),
        swivel_damping=damping,
        swivel_damping_std=float(std[2]),
        correlation=correlation,
        runs=tuple(kick_runs),
        noise=float(np.sqrt(np.mean(residual**2))),
    )
