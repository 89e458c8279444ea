"""A simulated run: its samples, the caregiver's effort and the energy balance (spec section 8).

:class:`Trajectory` is what :func:`castorlab.vehicle.simulate.simulate` returns: the state, the
forces and the chassis' attitude at every sample, for one run or a batch. :meth:`Trajectory.effort`
gives the caregiver's :class:`Effort` over a window; :class:`EnergyBalance`, where the work goes.
:func:`_trajectory` makes a trajectory of the integrated states: it solves the chair's equations
again at the samples, checks for lift-off and closes the energy balance.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .._results import ResultMixin
from ..constants import LIFT_OFF_TOL
from ..errors import ParameterError
from ..numbers import ARRAYS
from ..solver_guard import check_finite_states
from .dynamics import kinetic_energy
from .lift_off import clip_rounding, lift_off

__all__ = ["Effort", "EnergyBalance", "Trajectory"]


@dataclass(frozen=True, repr=False)
class Effort(ResultMixin):
    """The caregiver's effort over a window of a simulated run (fields shaped like the batch).

    Attributes
    ----------
    mean_push_force : float, N
        Mean push force.
    rms_free_moment : float, N m
        Root mean square of the free moment.
    peak_free_moment : float, N m
        Largest magnitude of the free moment.
    heading_change : float, rad
        Heading at the end of the window minus at its start.
    lateral_offset : float, m
        Lateral (world y) position of the end point from the start line.
    """

    mean_push_force: float
    rms_free_moment: float
    peak_free_moment: float
    heading_change: float
    lateral_offset: float


@dataclass(frozen=True, repr=False)
class EnergyBalance(ResultMixin):
    """Where the work goes in a simulated run, accumulated from the start (J).

    ``kinetic_energy - kinetic_energy[0] = push_work + free_moment_work + gravity_work -
    rolling_loss - lift_work + residual``, with ``residual`` the integration error.

    Attributes
    ----------
    kinetic_energy : ndarray (n,), J
        Kinetic energy of the vehicle, translation of the center of mass and yaw.
    push_work : ndarray (n,), J
        Work of the push at the handle.
    free_moment_work : ndarray (n,), J
        Work of the caregiver's free moment.
    gravity_work : ndarray (n,), J
        Work of gravity along the sloping ground (minus the change of its potential energy).
    rolling_loss : ndarray (n,), J
        Energy rolling resistance takes at every wheel (the castors' also while they swivel).
    lift_work : ndarray (n,), J
        Work done raising the chair where a castor's mount point D rises with its swivel
        (the castor's normal force times the rise of D): the potential energy the chair gains as
        the castor heights change, which a planar model without it leaves unaccounted.
    swivel_loss : ndarray (n,), J
        Energy the swivel damping and friction take (zero for the massless first-order castor).
    residual : ndarray (n,), J
        What the balance above leaves over: the integration error and, where a castor's rise
        pitches the chassis (spec section 10), the work of the forces through that pitch, which
        the motion takes as quasi-static (its rate is in no velocity): in a start-up about a tenth
        of the lift work, a few 1e-4 of the rolling loss; exactly the integration error where no
        castor rises.

    With a swivel inertia the kinetic energy includes the forks' spin about their swivel axes,
    ``I (d(swivel)/dt + yaw_rate w.b3)^2 / 2``, and ``swivel_loss`` joins the losses. For a batch
    every field has the batch's shape in front of the samples.
    """

    kinetic_energy: np.ndarray
    push_work: np.ndarray
    free_moment_work: np.ndarray
    gravity_work: np.ndarray
    rolling_loss: np.ndarray
    lift_work: np.ndarray
    swivel_loss: np.ndarray
    residual: np.ndarray


@dataclass(frozen=True, repr=False)
class Trajectory(ResultMixin):
    """A simulated run, sampled at ``time``.

    Attributes
    ----------
    time : ndarray (n,), s
        Sample times.
    x, y : ndarray (n,), m
        World position of the rear-axle midpoint (start at the origin, facing +x).
    heading : ndarray (n,), rad
        Heading of b1 from the world x axis (unwrapped).
    speed : ndarray (n,), m/s
        Forward speed of the rear-axle midpoint.
    yaw_rate : ndarray (n,), rad/s
        Yaw rate.
    swivel : ndarray (n, n_castors), rad
        Castor swivel angles.
    push_force : ndarray (n,), N
        Push force at the handle.
    free_moment : ndarray (n,), N m
        The caregiver's free moment (positive counter-clockwise).
    rear_lateral_force : ndarray (n,), N
        Lateral reaction of the rear axle.
    normal_force : ndarray (n, 2 + n_castors), N
        Normal forces: rear left, rear right, then the castors.
    pitch, roll : ndarray (n,), rad
        The chassis' attitude from the castors' rises (spec section 10): its turn about b2 and b1
        about the middle of the rear axle, from level with every castor at swivel 0.
    energy : EnergyBalance
        Kinetic energy and the work of every force since the start.
    undefined : bool or ndarray of bool
        True for a run in which a wheel lifts off (only with ``on_undefined='nan'``: its samples
        from the first lift-off on are NaN).

    A batch (:func:`simulate` with array parameters) has the batch's shape in front of every
    field but ``time``: ``speed`` is ``(*batch, n)``, ``swivel`` ``(*batch, n, n_castors)``;
    :meth:`member` gives one run of it as a single :class:`Trajectory`.
    """

    time: np.ndarray
    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray
    speed: np.ndarray
    yaw_rate: np.ndarray
    swivel: np.ndarray
    push_force: np.ndarray
    free_moment: np.ndarray
    rear_lateral_force: np.ndarray
    normal_force: np.ndarray
    pitch: np.ndarray
    roll: np.ndarray
    energy: EnergyBalance
    undefined: np.ndarray | bool = False

    @property
    def shape(self) -> tuple:
        """The batch's shape (``()`` for a single run)."""
        return self.speed.shape[:-1]

    def member(self, index) -> Trajectory:
        """One run of a batch, as a single :class:`Trajectory`.

        Parameters
        ----------
        index : int or tuple of int
            Index into the batch's shape.

        Returns
        -------
        Trajectory
            The run, with the fields of a single run.
        """
        if not self.shape:
            raise ParameterError("member: this trajectory is a single run, not a batch")
        index = index if isinstance(index, tuple) else (index,)
        if len(index) != len(self.shape):
            raise ParameterError(
                f"member: give {len(self.shape)} indices for a batch of shape {self.shape}, got {index!r}"
            )
        pick = {name: value[index] for name, value in self.as_dict().items() if name not in ("time", "energy")}
        energy = EnergyBalance(**{k: v[index] for k, v in self.energy.as_dict().items()})
        return Trajectory(
            time=self.time, energy=energy, **{k: (v.item() if np.ndim(v) == 0 else v) for k, v in pick.items()}
        )

    def columns(self):
        if self.shape:
            raise ParameterError(
                f"columns: a batch of shape {self.shape} has no flat columns; take one run with member(index)"
            )
        out = {k: v for k, v in self.as_dict().items() if k not in ("swivel", "normal_force", "energy", "undefined")}
        for name in ("swivel", "normal_force"):
            values = getattr(self, name)
            for i in range(values.shape[1]):
                out[f"{name}_{i}"] = values[:, i]
        for name, values in self.energy.as_dict().items():
            out[f"energy_{name}"] = values
        return out

    def effort(self, after: float = 0.0) -> Effort:
        """Caregiver effort from ``after`` seconds on.

        Parameters
        ----------
        after : float, s, optional
            Start of the window (default 0: the whole run).

        Returns
        -------
        Effort
            Mean push force, RMS and peak free moment, heading change and lateral offset
            (floats for a single run, arrays of the batch's shape for a batch).
        """
        keep = self.time >= after
        if not np.any(keep):
            raise ParameterError(f"after = {after!r}: the run ends at {float(self.time[-1]):g} s")
        moment = self.free_moment[..., keep]
        heading = self.heading[..., keep]
        values = dict(
            mean_push_force=np.mean(self.push_force[..., keep], axis=-1),
            rms_free_moment=np.sqrt(np.mean(moment**2, axis=-1)),
            peak_free_moment=np.max(np.abs(moment), axis=-1),
            heading_change=heading[..., -1] - heading[..., 0],
            lateral_offset=self.y[..., -1],
        )
        return Effort(**{k: (float(v) if np.ndim(v) == 0 else v) for k, v in values.items()})


def _trajectory(model, samples, states, failed, on_undefined) -> Trajectory:
    """Outputs at the samples (the equations solved again), lift-off checks and the energy balance.

    ``model`` is the run's :class:`castorlab.vehicle.simulate._Model`; ``states`` its integrated
    states (n_state, runs, samples), ``failed`` the runs whose integration failed (None: one run)."""
    moving = model.moving
    size, m = states.shape[1], samples.size
    wheels = 2 + model.n
    push, free, lateral, kinetic, pitch, roll = (np.empty((size, m)) for _ in range(6))
    normal = np.empty((wheels, size, m))
    chunk = max(1, 20000 // m)
    for first in range(0, size, chunk):
        runs = np.arange(first, min(size, first + chunk))
        if model.batch:
            part = model.take(np.repeat(runs, m))
            flat = states[:, runs, :].reshape(states.shape[0], -1)
            time = np.tile(samples, runs.size)
        else:
            part, flat, time = model, states[:, 0, :], samples
        _rates, result, _singular = part.evaluate(flat, time)
        shape = np.shape(time)
        push[runs] = np.broadcast_to(result.push, shape).reshape(runs.size, m)
        free[runs] = np.broadcast_to(result.free_moment, shape).reshape(runs.size, m)
        lateral[runs] = np.broadcast_to(result.rear_lateral, shape).reshape(runs.size, m)
        normal[:, runs] = np.array([np.broadcast_to(x, shape) for x in result.normal]).reshape(wheels, runs.size, m)
        energy = kinetic_energy(ARRAYS, part.chair, result, flat[3], flat[4], result.swivel_rate)
        kinetic[runs] = np.broadcast_to(energy, shape).reshape(runs.size, m)
        pitch[runs] = np.broadcast_to(result.pitch, shape).reshape(runs.size, m)
        roll[runs] = np.broadcast_to(result.roll, shape).reshape(runs.size, m)
    # a run whose states or forces are not finite failed, however it reached them (never NaN samples
    # with ``undefined`` False); a single run ends here with the time it happened
    nonfinite = ~np.all(np.isfinite(normal), axis=(0, 2)) | ~np.all(np.isfinite(states[:moving]), axis=(0, 2))
    if not model.batch:
        check_finite_states("simulate", samples, np.concatenate([normal[:, 0], states[:moving, 0]]))
    failed = nonfinite if failed is None else failed | nonfinite
    total = np.abs(normal).sum(axis=0)
    lifted = np.any(normal < -LIFT_OFF_TOL * total, axis=0)  # (size, m)
    undefined = np.any(lifted, axis=1) | (np.zeros(size, bool) if failed is None else failed)
    if np.any(undefined) and on_undefined == "raise":
        run = int(np.argmax(undefined))
        if failed is not None and failed[run] and not np.any(lifted[run]):
            index = tuple(int(i) for i in np.unravel_index(run, model.shape))
            raise ParameterError(
                f"the integration failed for run {index} of the batch "
                "(a step below rounding or a non-finite derivative)"
            )
        lifted_at = float(samples[np.argmax(lifted[run])])
        member = (
            f" (run {tuple(int(i) for i in np.unravel_index(run, model.shape))} of the batch)" if model.batch else ""
        )
        lift_off(
            model.chair.names,
            normal[:, run],
            lambda i: (
                f"{model.maneuver.label}, pushed at {model.handle.name}"
                f"{member}, from t = {lifted_at:.4g} s of the run (worst at {samples[i]:.4g} s)"
            ),
            count=False,
        )
    v, r = states[3], states[4]
    accumulators = states[moving:]
    push_work, free_work, gravity_work, loss, lift, swivel_loss = accumulators[:6]
    residual = kinetic - kinetic[:, :1] - (push_work + free_work + gravity_work - loss - lift - swivel_loss)
    values = dict(
        x=states[0],
        y=states[1],
        heading=states[2],
        speed=v,
        yaw_rate=r,
        push_force=push,
        free_moment=free,
        rear_lateral_force=lateral,
        pitch=pitch,
        roll=roll,
    )
    energy = dict(
        kinetic_energy=kinetic,
        push_work=push_work,
        free_moment_work=free_work,
        gravity_work=gravity_work,
        rolling_loss=loss,
        lift_work=lift,
        swivel_loss=swivel_loss,
        residual=residual,
    )
    swivels = np.moveaxis(states[5 : 5 + model.n], 0, -1)  # (size, m, n)
    normals = np.moveaxis(clip_rounding(normal), 0, -1)
    if on_undefined == "nan" and np.any(undefined):
        bad = np.cumsum(lifted, axis=1) > 0
        if failed is not None:
            bad |= failed[:, None] & ~(np.all(np.isfinite(states), axis=0) & np.all(np.isfinite(normal), axis=0))
        for group in (values, energy):
            for key in group:
                group[key] = np.where(bad, np.nan, group[key])
        swivels, normals = (np.where(bad[..., None], np.nan, x) for x in (swivels, normals))
    shape = model.shape

    def shaped(x, *tail):
        return np.ascontiguousarray(x).reshape(*shape, m, *tail)

    undefined = undefined.reshape(shape)
    return Trajectory(
        time=samples,
        **{k: shaped(x) for k, x in values.items()},
        swivel=shaped(swivels, model.n),
        normal_force=shaped(normals, wheels),
        energy=EnergyBalance(**{k: shaped(x) for k, x in energy.items()}),
        undefined=bool(undefined) if not shape else undefined,
    )
