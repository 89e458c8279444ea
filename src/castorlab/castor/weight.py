"""What the castor's weight does in statics (spec section 8).

The quasi-static model of spec section 3 treats the castor as massless. A real castor's
fork and wheel weigh a few hundred grams (:class:`~castorlab.castor.mass.CastorMass`), and that
weight is a force on the castor, not on the vehicle: it hangs below the mount point D, so

- the ground carries it (the ground's normal force ``F_n`` is the mount load plus the weight
  ``W``): a force sensor between mount and castor does not see it;
- about a tilted swivel axis it has a moment ``(r_G x W g_hat).w`` that the ground's lateral force
  must balance too (frictionless swivel bearing, ``M_D.w = 0``). With the weight straight down,
  the lateral force changes by ``dF_t = W (r_G x n).w / ((r_C x t).w)``.

The equilibrium is linear in the forces, so the loads with weight are the massless loads at the
ground's normal force plus the weight's contribution (:func:`weight_loads`). Where the weight sits
matters: the normal force's moment about w comes from the contact point C, the weight's from the
center of mass G. A wheel's weight acts at the wheel center A, which at swivel 0 stands straight
above C (same ``x``): it cancels its own share of the lateral force exactly, and the lateral force
then follows the load through the mount, not the ground's normal force. Only the part of the
weight nearer the swivel axis than C (the fork, the stem) changes the normalized lateral force.

Frames and signs are those of spec section 2; the fork's center of mass is given in the fork
frame (``behind`` along -f1, ``below`` along -w from D), the wheel's at the wheel center A.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._results import ResultMixin
from ..constants import GRAVITY
from ..errors import ParameterError, ParameterTypeError
from ..numbers import ARRAYS
from ..roots import find_root
from ..validation import check_array, check_scalar
from .body import center_of_mass as body_center
from .body import inertial_wrench, swivel_inertia_of
from .frames import castor_frames, dot
from .loads import loads
from .mass import MASSLESS, CastorMass
from .wrench import balancing_lateral_force, unit_wrenches

__all__ = [
    "center_of_mass",
    "mass_properties",
    "MassProperties",
    "weight_swivel_moment",
    "weight_lateral_force",
    "WeightLoads",
    "weight_loads",
    "neutral_swivel",
    "swivel_inertia",
]


def _mass_of(castor) -> CastorMass:
    mass = getattr(castor, "mass", MASSLESS)
    if not isinstance(mass, CastorMass):
        raise ParameterTypeError(f"castor.mass: expected a CastorMass, got {type(mass).__name__}")
    return mass


# ---------------------------------------------------------------------------- kernels (no validation)
def center_of_mass(castor, frames):
    """Center of mass of fork and wheel relative to D, and their total mass (kernel, no validation).

    Parameters
    ----------
    castor : Castor or namespace
        The design with its mass properties in ``castor.mass``.
    frames : Frames
        :func:`castorlab.castor.frames.castor_frames` at the swivel angles.

    Returns
    -------
    tuple
        ``(com, total)``: the center of mass as an (x, y, z) component tuple (m; 0 for a massless
        castor) and the total mass (kg).
    """
    with np.errstate(invalid="ignore", divide="ignore"):
        total, com = body_center(ARRAYS, _mass_of(castor), frames)
    return com, total


def weight_swivel_moment(castor, frames, gravity=(0.0, 0.0, -GRAVITY)):
    """Moment of the castor's weight about the swivel axis w (N m).

    The castor at rest as a body (:func:`castorlab.castor.body.inertial_wrench`): its weight at its
    center of mass, ``(r_G x m g).w``.

    Parameters
    ----------
    castor : Castor
        The design, with its :class:`CastorMass` in ``castor.mass`` (massless: 0).
    frames : Frames
        :func:`castorlab.castor.frames.castor_frames` at the swivel angles.
    gravity : tuple of 3 array_like, m/s^2, optional
        Gravity per unit mass in the vehicle frame (default straight down, ``-GRAVITY b3``).

    Returns
    -------
    ndarray, N m
        Zero for a vertical axis on level ground.
    """
    body = inertial_wrench(
        ARRAYS,
        _mass_of(castor),
        castor,
        frames,
        (0.0, 0.0, 0.0),
        0.0,
        0.0,
        0.0,
        tuple(np.asarray(c, dtype=float) for c in gravity),
    )
    return dot(body.known[1], frames.w)


def weight_lateral_force(castor, frames, arm, gravity=(0.0, 0.0, -GRAVITY)):
    """The change of the ground's lateral force that balances the weight's moment about w (N).

    Parameters
    ----------
    castor : Castor
        The design with its mass properties.
    frames : Frames
        :func:`castorlab.castor.frames.castor_frames`.
    arm : ndarray, m
        The lateral force's moment arm about w (nonzero).
    gravity : tuple of 3 array_like, m/s^2, optional
        Gravity per unit mass in the vehicle frame.

    Returns
    -------
    ndarray, N
        ``dF_t = -(r_G x m g).w / (r_C x t).w``, along t.
    """
    return -weight_swivel_moment(castor, frames, gravity) / arm


# ---------------------------------------------------------------------------- results
@dataclass(frozen=True, repr=False)
class MassProperties(ResultMixin):
    """Where the castor's mass sits at given swivel angles.

    Attributes
    ----------
    total_mass : ndarray, kg
        Fork and wheel.
    weight : ndarray, N
        ``total_mass * GRAVITY``.
    center_of_mass : ndarray (..., 3), m
        Center of mass relative to D, vehicle frame.
    swivel_inertia : ndarray, kg m^2
        Moment of inertia about the swivel axis (through D); it does not depend on the swivel.
    """

    total_mass: np.ndarray
    weight: np.ndarray
    center_of_mass: np.ndarray
    swivel_inertia: np.ndarray

    _VECTORS = ("center_of_mass",)


def swivel_inertia(castor):
    """Moment of inertia of fork and wheel about the swivel axis (kg m^2).

    ``I_w = I_F + m_f b_F^2 + I_p sin^2(bank) + I_d cos^2(bank) + m_w d_A^2`` with ``b_F`` the
    fork's ``fork_com_behind``, ``I_d = I_p / 2`` the wheel's diametral moment and
    ``d_A^2 = trail^2 + (lateral_trail cos(bank))^2`` the wheel center's distance from the axis
    (:func:`castorlab.castor.body.swivel_inertia_of`).

    Parameters
    ----------
    castor : Castor
        The design with its mass properties.

    Returns
    -------
    float or ndarray, kg m^2
        0 for the massless castor.
    """
    value = swivel_inertia_of(ARRAYS, _mass_of(castor), castor)
    return value if np.ndim(value) else float(value)


def mass_properties(castor, swivel=0.0) -> MassProperties:
    """Total mass, weight, center of mass and swivel inertia of the castor.

    Parameters
    ----------
    castor : Castor
        The design(s) with mass properties.
    swivel : float or array_like, rad, optional
        Swivel angle (the center of mass moves with it).

    Returns
    -------
    MassProperties
    """
    swivel = check_array("swivel", swivel, kind="angle")
    g = castor_frames(ARRAYS, castor, swivel)
    com, total = center_of_mass(castor, g)
    shape = np.broadcast_shapes(*(np.shape(c) for c in com), np.shape(total))
    return MassProperties(
        total_mass=np.broadcast_to(total, shape) * 1.0,
        weight=np.broadcast_to(total, shape) * GRAVITY,
        center_of_mass=np.stack([np.broadcast_to(c, shape) for c in com], axis=-1),
        swivel_inertia=np.broadcast_to(swivel_inertia(castor), shape) * 1.0,
    )


@dataclass(frozen=True, repr=False)
class WeightLoads(ResultMixin):
    """Quasi-static loads of a castor with weight (the massless loads plus the weight's part).

    Attributes
    ----------
    lateral_force : ndarray, N
        Ground's lateral force F_t along t, with the weight's moment about w balanced.
    weight_lateral_force : ndarray, N
        The part of it that the weight asks for (``dF_t``).
    massless_lateral_force : ndarray, N
        F_t of the massless model at the same ground normal force.
    weight : ndarray, N
        The castor's weight.
    mount_normal_force : ndarray, N
        The vertical load through the mount, ``F_n - W``: what a scale under the vehicle's
        mount, or a force sensor above the fork, reads.
    force_on_vehicle : ndarray (..., 3), N
        Force of the castor on the vehicle at D: ``F_C + m g``.
    moment_on_vehicle : ndarray (..., 3), N m
        Its moment about D: ``r_C x F_C + M_t t + r_G x m g``; no component along w.
    center_of_mass : ndarray (..., 3), m
        The castor's center of mass relative to D.
    undefined : ndarray of bool
        Where the equilibrium is undefined (see :func:`castorlab.castor.loads.loads`).
    """

    lateral_force: np.ndarray
    weight_lateral_force: np.ndarray
    massless_lateral_force: np.ndarray
    weight: np.ndarray
    mount_normal_force: np.ndarray
    force_on_vehicle: np.ndarray
    moment_on_vehicle: np.ndarray
    center_of_mass: np.ndarray
    undefined: np.ndarray

    _VECTORS = ("force_on_vehicle", "moment_on_vehicle", "center_of_mass")


def weight_loads(castor, swivel, normal_force, rolling_resistance=0.0, *, on_undefined="raise") -> WeightLoads:
    """Quasi-static loads of a castor with mass, on level ground.

    The massless loads (:func:`castorlab.castor.loads.loads`) at the ground's normal force,
    plus the weight: a force ``-W n`` at the center of mass G, and the change of the lateral
    force ``dF_t`` that balances its moment about the tilted swivel axis. A massless castor
    gives the massless loads exactly.

    Parameters
    ----------
    castor : Castor
        The design(s), with mass properties (``castor.mass``).
    swivel : float or array_like, rad
        Swivel angle.
    normal_force : float or array_like, N
        The ground's normal force on the wheel (mount load plus the castor's weight), >= 0.
    rolling_resistance : float or array_like, optional
        Rolling-resistance coefficient (of the ground's normal force).
    on_undefined : {'raise', 'nan'}, optional
        As for :func:`castorlab.castor.loads.loads`.

    Returns
    -------
    WeightLoads
    """
    base = loads(castor, swivel, normal_force, rolling_resistance, on_undefined=on_undefined)
    swivel = check_array("swivel", swivel, kind="angle")
    fn = check_array("normal_force", normal_force, "nonnegative", "force")
    if castor.mass.massless:  # no body: the massless loads, as they are
        shape = base.lateral_force.shape
        zero = np.zeros(shape)
        return WeightLoads(
            lateral_force=base.lateral_force,
            weight_lateral_force=zero,
            massless_lateral_force=base.lateral_force,
            weight=zero.copy(),
            mount_normal_force=np.broadcast_to(normal_force, shape) * 1.0,
            force_on_vehicle=base.force_on_vehicle,
            moment_on_vehicle=base.moment_on_vehicle,
            center_of_mass=np.zeros((*shape, 3)),
            undefined=base.undefined,
        )
    fr = check_array("rolling_resistance", rolling_resistance, "fraction")
    g = castor_frames(ARRAYS, castor, swivel)
    wr = unit_wrenches(ARRAYS, castor, g, fr, castor._free_axle)
    body = inertial_wrench(ARRAYS, _mass_of(castor), castor, g, (0.0, 0.0, 0.0), 0.0, 0.0, 0.0, (0.0, 0.0, -GRAVITY))
    shape = base.lateral_force.shape
    with np.errstate(divide="ignore", invalid="ignore"):
        lateral = balancing_lateral_force(wr, fn, dot(body.known[1], g.w))
    lateral = np.where(base.undefined, np.nan, np.broadcast_to(lateral, shape))
    com, total = center_of_mass(castor, g)
    weight = total * GRAVITY

    def stack(vector):
        return np.stack([np.broadcast_to(c, shape) for c in vector], axis=-1)

    force = stack(tuple(fn * wr.normal_force[i] + lateral * wr.lateral_force[i] + body.known[0][i] for i in range(3)))
    moment = stack(
        tuple(fn * wr.normal_moment[i] + lateral * wr.lateral_moment[i] + body.known[1][i] for i in range(3))
    )
    nan = base.undefined[..., None]
    return WeightLoads(
        lateral_force=lateral,
        weight_lateral_force=lateral - base.lateral_force,
        massless_lateral_force=base.lateral_force,
        weight=np.broadcast_to(weight, shape) * 1.0,
        mount_normal_force=np.broadcast_to(normal_force, shape) - weight,
        force_on_vehicle=np.where(nan, np.nan, force),
        moment_on_vehicle=np.where(nan, np.nan, moment),
        center_of_mass=stack(com),
        undefined=base.undefined,
    )


def _potential_slope(swivel, castor, fn):
    # d/d(swivel) of F_n h_D + W z_G(rel. D): the ground's normal force lifts D, the weight sits at G

    g = castor_frames(ARRAYS, castor, swivel)
    dh = -(g.r_c[1] * g.w[0] - g.r_c[0] * g.w[1])  # dh/d(swivel) = -(r_C x n).w
    return fn * dh - weight_swivel_moment(castor, g)  # the weight's moment is -W dz_G/d(swivel)


def neutral_swivel(castor, normal_force, *, samples: int = 72):
    """The castor's rest orientation under a load, with its own weight (rad).

    At rest the castor settles where the potential ``F_n h_D(swivel) + W z_G(swivel)`` is
    lowest: the ground's normal force pushes D up, the weight pulls G down. For the massless
    castor this is the lowest-D orientation of :func:`castorlab.castor.kinematics.height_range`;
    the weight moves it (a wheel's weight alone at A would rather lift D).

    Parameters
    ----------
    castor : Castor
        A single design with mass properties.
    normal_force : float, N
        The ground's normal force at rest (> 0).
    samples : int, optional
        Grid points over the circle that bracket the minimum (a count).

    Returns
    -------
    float, rad
        The swivel angle, in (-pi, pi]; 0 where the potential is flat (a vertical axis).
    """
    if castor.shape != () or np.ndim(normal_force):
        raise ParameterError("neutral_swivel: one design and one normal force at a time")
    fn = check_scalar("normal_force", normal_force, "positive", "force")
    grid = np.linspace(-math.pi, math.pi, samples, endpoint=False)
    slope = _potential_slope(grid, castor, fn)
    size = float(castor.wheel_radius + castor.stem_length + castor.trail + abs(castor.lateral_trail))
    if np.max(np.abs(slope)) <= 1e-12 * (fn + float(_mass_of(castor).total_mass) * GRAVITY) * size:
        return 0.0  # a vertical axis: every orientation is level
    step = grid[1] - grid[0]
    # the potential is lowest where its slope rises through zero; keep the lowest of the candidates
    rising = (slope < 0) & (np.roll(slope, -1) >= 0)
    best, best_value = 0.0, math.inf
    for k in np.nonzero(rising)[0]:  # a handful of basins at most (the potential is a low harmonic)
        low, high = grid[k], grid[k] + step
        if _potential_slope(high, castor, fn) < 0:  # the root sits on the grid point, to rounding
            root = high
        else:
            root = find_root(_potential_slope, low, high, xtol=1e-15, args=(castor, fn))
        g = castor_frames(ARRAYS, castor, root)
        com, total = center_of_mass(castor, g)
        value = fn * float(-g.r_c[2]) + float(total) * GRAVITY * float(com[2])
        if value < best_value:
            best, best_value = root, value
    return float(np.angle(np.exp(1j * best)))
