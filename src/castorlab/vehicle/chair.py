"""What the chair's equations need of a vehicle: the chassis and each castor as arrays or floats.

:class:`Chair` is built once from a :class:`~castorlab.vehicle.model.Vehicle` (and the swivel
bearing's and tire's parameters) and read by :mod:`castorlab.vehicle.equations` at every state.
A vehicle's ``mass``, ``center_of_mass`` and ``yaw_inertia`` are the whole chair's, castors
included, with its geometry level and every castor trailing straight ahead (swivel 0; spec
section 10). The chassis is what is left when the castors' masses are taken out: each castor is a
body of its own (:mod:`castorlab.castor.body`).
"""

from __future__ import annotations

from dataclasses import dataclass
from types import SimpleNamespace
from typing import TYPE_CHECKING

import numpy as np

from ..castor.body import center_of_mass, rotor_of
from ..castor.design import DESIGN_NAMES
from ..castor.frames import castor_frames
from ..castor.mass import MASS_NAMES
from ..errors import ParameterError
from ..numbers import ARRAYS, FLOATS

if TYPE_CHECKING:
    from ..castor.tire import Tire

__all__ = ["CastorPart", "Chair", "per_castor"]


def per_castor(name, value, n: int) -> list:
    """One value for every castor, or a list or tuple of ``n`` values (one per castor).

    Parameters
    ----------
    name : str
        The parameter's name, for the error message.
    value : float, ndarray, list or tuple
        The value(s), any unit.
    n : int
        Number of castors (a count).

    Returns
    -------
    list
        ``n`` values.
    """
    if not isinstance(value, (list, tuple)):
        return [value] * n
    if len(value) != n:
        raise ParameterError(f"{name}: expected one value or {n} (one per castor), got {len(value)}")
    return list(value)


@dataclass(frozen=True)
class CastorPart:
    """One castor as the equations see it.

    Attributes
    ----------
    design : types.SimpleNamespace
        The seven design variables (rad, m) and ``free_axle`` (0/1 flag of the rolling law).
    mass : types.SimpleNamespace or None
        The mass fields (kg, m, kg m^2) with ``fork_inertia`` raised by any extra swivel inertia;
        None where the castor has no mass and no inertia (the quasi-static castor).
    x, y : float or ndarray, m
        The mount point D.
    height : float or ndarray, m
        Height of D above the ground at swivel 0 (the chassis-fixed height of the mount).
    rolling_resistance : float or ndarray
        Coefficient of the wheel (dimensionless).
    stiffness : float or ndarray, N/m
        Vertical stiffness of the wheel.
    damping : float or ndarray, N m s/rad
        Viscous swivel damping of the bearing.
    friction : float or ndarray, N m
        Coulomb swivel friction of the bearing.
    """

    design: SimpleNamespace
    mass: SimpleNamespace | None
    x: float | np.ndarray
    y: float | np.ndarray
    height: float | np.ndarray
    rolling_resistance: float | np.ndarray
    stiffness: float | np.ndarray
    damping: float | np.ndarray
    friction: float | np.ndarray


@dataclass(frozen=True)
class Chair:
    """The chassis, the rear axle and the castors, as the equations read them.

    Attributes
    ----------
    mass : float or ndarray, kg
        The chassis' mass (the vehicle's without its castors').
    com : tuple of 3 float or ndarray, m
        The chassis' center of mass.
    yaw_inertia : float or ndarray, kg m^2
        The chassis' yaw inertia about its center of mass.
    half : float or ndarray, m
        Half the rear track.
    rear_radius : float or ndarray, m
    rear_rolling_resistance : float or ndarray
        Coefficient of each rear wheel (dimensionless).
    rear_stiffness : float or ndarray, N/m
    mean_stiffness : float or ndarray, N/m
        The wheels' mean vertical stiffness.
    castors : tuple of CastorPart
    tire : object or None
        A :class:`~castorlab.castor.tire.Tire` with a finite cornering coefficient (the castors roll
        on it: swivel rate and slip are states), or None (the no-slip castor).
    names : tuple of str
        Wheel names, rear left and right first.
    xp : types.SimpleNamespace
        The number namespace the parameters are in (:data:`~castorlab.numbers.FLOATS` or
        :data:`~castorlab.numbers.ARRAYS`).
    """

    mass: float | np.ndarray
    com: tuple
    yaw_inertia: float | np.ndarray
    half: float | np.ndarray
    rear_radius: float | np.ndarray
    rear_rolling_resistance: float | np.ndarray
    rear_stiffness: float | np.ndarray
    mean_stiffness: float | np.ndarray
    castors: tuple
    tire: Tire | None
    names: tuple
    xp: SimpleNamespace

    @property
    def n(self) -> int:
        """Number of castors (a count)."""
        return len(self.castors)

    @classmethod
    def of(
        cls,
        vehicle,
        *,
        floats: bool = False,
        ndim: int = 0,
        tire=None,
        swivel_inertia=None,
        swivel_damping=0.0,
        swivel_friction=0.0,
    ) -> Chair:
        """The equations' view of ``vehicle``.

        Parameters
        ----------
        vehicle : Vehicle
            The vehicle (validated).
        floats : bool, optional
            Plain floats (one vehicle) instead of arrays.
        ndim : int, optional
            Number of batch axes the arrays are padded to on the left (a count).
        tire : Tire or None, optional
            The castors' compliant tire, or None (no slip).
        swivel_inertia : None, float or sequence, kg m^2, optional
            Each castor's inertia about its swivel axis, at least the one of its mass properties:
            the difference is a rotor about w; None: the mass properties' alone.
        swivel_damping, swivel_friction : float or sequence, N m s/rad and N m, optional
            The swivel bearings' viscous damping and Coulomb friction.

        Returns
        -------
        Chair
        """
        xp = FLOATS if floats else ARRAYS
        convert = float if floats else (lambda v: _pad(v, ndim))
        mounts = vehicle.castors
        n = len(mounts)
        inertias = per_castor("swivel_inertia", swivel_inertia, n)
        dampings = per_castor("swivel_damping", swivel_damping, n)
        frictions = per_castor("swivel_friction", swivel_friction, n)
        axle = vehicle.rear_axle
        castor_stiffness = [convert(m.vertical_stiffness) for m in mounts]
        rear_stiffness = convert(axle.vertical_stiffness)
        mean = (2.0 * rear_stiffness + sum(castor_stiffness)) / (2 + n)
        parts, heavy = [], []
        for k, mount in enumerate(mounts):
            castor = mount.castor
            design = SimpleNamespace(
                **{name: convert(getattr(castor, name)) for name in DESIGN_NAMES}, free_axle=castor._free_axle
            )
            frames = castor_frames(xp, design, 0.0)
            mass = _mass_of(xp, castor, design, inertias[k], convert, k)
            parts.append(
                CastorPart(
                    design=design,
                    mass=mass,
                    x=convert(mount.x),
                    y=convert(mount.y),
                    height=-frames.r_c[2],
                    rolling_resistance=convert(mount.rolling_resistance),
                    stiffness=castor_stiffness[k],
                    damping=convert(dampings[k]),
                    friction=convert(frictions[k]),
                )
            )
            if not castor.mass.massless:
                # the castor's own mass properties are part of the vehicle's mass and yaw inertia; a
                # rotor that swivel_inertia adds beyond them is not (it turns with the chassis besides)
                own = SimpleNamespace(**{name: convert(getattr(castor.mass, name)) for name in MASS_NAMES})
                total, com = center_of_mass(xp, own, frames)
                point = (parts[-1].x + com[0], parts[-1].y + com[1], parts[-1].height + com[2])
                heavy.append((total, point, _castor_yaw_inertia(xp, own, frames, total, com)))
        chassis = _chassis(convert, vehicle, heavy)
        names = ("rear-left", "rear-right", *(f"castor {m.name or i}" for i, m in enumerate(mounts)))
        return cls(
            mass=chassis[0],
            com=chassis[1],
            yaw_inertia=chassis[2],
            half=convert(axle.track_width) / 2,
            rear_radius=convert(axle.wheel_radius),
            rear_rolling_resistance=convert(axle.rolling_resistance),
            rear_stiffness=rear_stiffness,
            mean_stiffness=mean,
            castors=tuple(parts),
            tire=tire,
            names=names,
            xp=xp,
        )


def _pad(value, ndim: int):
    array = np.asarray(value, dtype=float)
    return array.reshape((1,) * (ndim - array.ndim) + array.shape)


def _mass_of(xp, castor, design, swivel_inertia, convert, k):
    """The castor's mass fields for the equations, with any extra swivel inertia as a rotor about w."""
    mass = SimpleNamespace(**{name: convert(getattr(castor.mass, name)) for name in MASS_NAMES})
    try:
        return rotor_of(xp, mass, design, None if swivel_inertia is None else convert(swivel_inertia))
    except ParameterError as error:
        raise ParameterError(f"castor {k}: {error}") from None


def _castor_yaw_inertia(xp, mass, frames, total, com):
    """The castor's moment of inertia about the vertical axis through its own center of mass, at swivel 0."""
    g = frames
    fork = (
        -mass.fork_com_behind * g.f1[0] - mass.fork_com_below * g.w[0],
        -mass.fork_com_behind * g.f1[1] - mass.fork_com_below * g.w[1],
    )
    points = ((mass.fork_mass, fork), (mass.wheel_mass, (g.r_a[0], g.r_a[1])))
    spread = sum(m * ((p[0] - com[0]) ** 2 + (p[1] - com[1]) ** 2) for m, p in points)
    wheel = 0.5 * mass.wheel_inertia * (1.0 + g.s[2] * g.s[2])  # I_d + (I_p - I_d) s_z^2
    return spread + mass.fork_inertia * g.w[2] * g.w[2] + wheel


def _chassis(convert, vehicle, heavy):
    """Mass, center of mass and yaw inertia of the chassis: the vehicle's without the castors'."""
    mass = convert(vehicle.mass)
    com = tuple(convert(c) for c in vehicle.center_of_mass)
    inertia = convert(vehicle.yaw_inertia)
    if not heavy:
        return mass, com, inertia
    castors = sum(m for m, _, _ in heavy)
    chassis = mass - castors
    if np.any(np.asarray(chassis) <= 0):
        raise ParameterError(
            f"the castors weigh {float(np.max(castors)):.6g} kg, at least the vehicle's whole mass "
            f"({float(np.min(mass)):.6g} kg); a vehicle's mass includes its castors"
        )
    point = tuple((mass * com[i] - sum(m * p[i] for m, p, _ in heavy)) / chassis for i in range(3))
    # parallel axes: I = I_B + m_B |G_B - G|^2 + sum (I_k + m_k |G_k - G|^2), horizontal distances
    spread = chassis * ((point[0] - com[0]) ** 2 + (point[1] - com[1]) ** 2)
    spread = spread + sum(m * ((p[0] - com[0]) ** 2 + (p[1] - com[1]) ** 2) + own for m, p, own in heavy)
    own = inertia - spread
    if np.any(np.asarray(own) <= 0):
        raise ParameterError(
            f"yaw_inertia = {float(np.min(inertia)):.6g} kg m^2 is less than the castors' masses "
            "alone give about the center of mass; a vehicle's yaw inertia includes its castors"
        )
    return chassis, point, own
