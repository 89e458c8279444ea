"""The wedge adapter that sets cant and rake: its angle and how to turn it (pure geometry).

A castor whose mount on the chair is vertical (its top plate normal to b3) gets
a slanted swivel axis from a wedge between the mount and the castor's top
plate: the wedge's top face is normal to b3, its bottom face normal to the
swivel axis ``w = Rx(cant) Ry(rake) b3`` (spec section 2). Written out,

    w = (sin(rake), -sin(cant) cos(rake), cos(cant) cos(rake)).

Two numbers describe such a wedge:

- the **wedge angle** ``theta``, the angle between b3 and ``w`` (and between
  the two faces): ``cos(theta) = cos(cant) cos(rake)``, computed as
  ``atan2(hypot(w_x, w_y), w_z)`` so that it stays accurate for small angles;
- the **thick side** ``psi``, the direction of the wedge's thickest point from
  the center, seen from above, measured from b1 about b3 (counter-clockwise):
  ``psi = atan2(w_y, w_x) = atan2(-sin(cant) cos(rake), sin(rake))``. The
  bottom face is normal to ``w``, so the wedge is thickest where the top of
  the axis leans to: a positive cant (top toward -b2) puts the thick side on
  the right (``psi = -pi/2``), a positive rake at the front (``psi = 0``).

Conversely a wedge of angle ``theta`` turned so that its thick side points to
``psi`` gives ``w = (sin(theta) cos(psi), sin(theta) sin(psi), cos(theta))``,
hence

    cant = atan2(-sin(theta) sin(psi), cos(theta)),
    rake = asin(sin(theta) cos(psi)).

That is the trick of the published experiments: one wedge per angle, turned
on the mount, gives every pair with ``cos(cant) cos(rake) = cos(theta)``. A
wedge made for pure cant and turned by ``alpha`` (counter-clockwise from above)
gives ``tan(cant) = tan(theta) cos(alpha)`` and ``sin(rake) = sin(theta)
sin(alpha)``; for small angles ``cant ~ theta cos(alpha)``, ``rake ~ theta
sin(alpha)``. A pair off that curve needs another wedge:
:func:`wedge_rotation` says so.

Everything broadcasts like NumPy. The solid model (holes, engraving, STL, STEP,
3MF) lives at the edge, in :mod:`castorlab.cad`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._results import ResultMixin
from ..errors import ParameterError
from ..validation import check_array

__all__ = ["Wedge", "wedge", "wedge_from_angle", "wedge_rotation", "DEFAULT_ROTATION_TOLERANCE"]

#: rad: default largest mismatch between a wedge's angle and the angle a requested pair needs
#: (0.057 deg: far below what a printed or machined wedge holds)
DEFAULT_ROTATION_TOLERANCE = 1e-3


@dataclass(frozen=True, repr=False)
class Wedge(ResultMixin):
    """A wedge adapter: the tilt it gives a vertical mount's axis.

    Attributes
    ----------
    cant : ndarray or float, rad
        Cant of the swivel axis the wedge gives (spec convention: positive tilts
        the top of the axis toward -b2).
    rake : ndarray or float, rad
        Rake of the swivel axis the wedge gives (positive: top forward).
    wedge_angle : ndarray or float, rad
        Angle between the top face's normal b3 and the bottom face's normal
        ``w`` (the angle between the faces), in ``[0, pi/2)``.
    thick_side : ndarray or float, rad
        Direction of the thickest point of the wedge from its center, seen from
        above, measured from b1 (forward) about b3 (counter-clockwise), in
        ``(-pi, pi]``; 0 where ``wedge_angle`` is 0 (a flat spacer has none).
    axis : ndarray (..., 3)
        The swivel axis ``w`` (unit vector in the vehicle frame), the normal of
        the bottom face pointing up into the wedge.
    """

    cant: np.ndarray | float
    rake: np.ndarray | float
    wedge_angle: np.ndarray | float
    thick_side: np.ndarray | float
    axis: np.ndarray

    _VECTORS = ("axis",)

    @property
    def shape(self) -> tuple[int, ...]:
        """Broadcast shape of the wedge(s) (``()`` for one)."""
        return np.shape(self.wedge_angle)

    def rotated(self, rotation) -> Wedge:
        """The same wedge turned by ``rotation`` about b3 (counter-clockwise from above).

        Parameters
        ----------
        rotation : float or array_like, rad
            Turn of the wedge on the mount; broadcasts with the wedge.

        Returns
        -------
        Wedge
            Same ``wedge_angle``, thick side at ``thick_side + rotation``, and
            the cant and rake that orientation gives.

        Examples
        --------
        >>> w = wedge(0.1, 0.0).rotated(math.pi / 2)   # a pure-cant wedge turned a quarter turn
        >>> round(float(w.cant), 12), round(float(w.rake), 12)
        (0.0, 0.1)
        """
        rotation = check_array("rotation", rotation)
        return wedge_from_angle(self.wedge_angle, self.thick_side + rotation)

    def rotation_to(self, cant, rake, *, tolerance=DEFAULT_ROTATION_TOLERANCE):
        """The turn of this wedge (from its present orientation) that gives ``(cant, rake)``.

        Parameters
        ----------
        cant, rake : float or array_like, rad
            The requested pair.
        tolerance : float, rad, optional
            Largest allowed mismatch of wedge angles (see :func:`wedge_rotation`).

        Returns
        -------
        ndarray or float, rad
            Counter-clockwise turn about b3, in ``(-pi, pi]``.
        """
        target = wedge_rotation(self.wedge_angle, cant, rake, tolerance=tolerance)
        return _wrap(target.thick_side - self.thick_side)

    def thickness_rise(self, diameter):
        """How much thicker the wedge is at its thick side than at its thin side.

        Parameters
        ----------
        diameter : float or array_like, m
            Diameter of the disc (a cylinder along b3).

        Returns
        -------
        ndarray or float, m
            ``diameter * tan(wedge_angle)``, measured along b3.
        """
        diameter = check_array("diameter", diameter, "positive")
        return diameter * np.tan(self.wedge_angle)

    def summary_rows(self) -> list[tuple[str, float, str]]:
        """The wedge's parameters as ``(label, value, unit)`` rows for a report (one wedge only).

        Returns
        -------
        list of (str, float, str)
            Cant, rake, wedge angle and thick-side direction, in rad and in
            degrees.
        """
        if self.shape != ():
            raise ParameterError(f"summary_rows: needs one wedge, this holds {self.shape}; make one wedge per design")
        rows = []
        for label, value in (
            ("wedge: cant", self.cant),
            ("wedge: rake", self.rake),
            ("wedge: wedge angle", self.wedge_angle),
            ("wedge: thick side from forward, counter-clockwise from above", self.thick_side),
        ):
            rows.append((label, float(value), "rad"))
            rows.append((label, math.degrees(float(value)), "deg"))
        return rows


def _wrap(angle):
    """Angle wrapped to (-pi, pi]."""
    wrapped = np.pi - np.mod(np.pi - np.asarray(angle, dtype=float), 2 * np.pi)
    return float(wrapped) if np.ndim(wrapped) == 0 else wrapped


def _result(cant, rake, theta, psi, w) -> Wedge:
    def out(x):
        x = np.asarray(x, dtype=float) + 0.0  # + 0.0 turns -0.0 into 0.0
        return float(x) if x.ndim == 0 else x

    return Wedge(
        cant=out(cant),
        rake=out(rake),
        wedge_angle=out(theta),
        thick_side=out(psi),
        axis=np.stack(np.broadcast_arrays(*w), axis=-1),
    )


def wedge(cant, rake=0.0) -> Wedge:
    """The wedge that tilts a vertical mount's axis b3 into the swivel axis of ``(cant, rake)``.

    Parameters
    ----------
    cant : float or array_like, rad
        Cant of the swivel axis, ``|cant| < pi/2`` (positive: top toward -b2).
    rake : float or array_like, rad, optional
        Rake of the swivel axis, ``|rake| < pi/2`` (positive: top forward); default 0.

    Returns
    -------
    Wedge
        ``wedge_angle = atan2(hypot(w_x, w_y), w_z)`` (rad) and ``thick_side =
        atan2(w_y, w_x)`` (rad) of ``w = Rx(cant) Ry(rake) b3``; broadcast over
        ``cant`` and ``rake``.

    Examples
    --------
    >>> w = wedge(0.1)                  # the published cant, no rake
    >>> round(float(w.wedge_angle), 12), round(math.degrees(w.thick_side), 9)
    (0.1, -90.0)
    >>> round(float(wedge(0.1, 0.1).wedge_angle), 6)   # not 0.1 * sqrt(2)
    0.141303
    """
    cant = check_array("cant", cant, "angle")
    rake = check_array("rake", rake, "angle")
    cant, rake = _broadcast("cant", cant, "rake", rake)
    sx, cx = np.sin(cant), np.cos(cant)
    sy, cy = np.sin(rake), np.cos(rake)
    w = (sy, -sx * cy, cx * cy)
    theta = np.arctan2(np.hypot(w[0], w[1]), w[2])
    psi = np.where(theta == 0.0, 0.0, _wrap(np.arctan2(w[1], w[0])))  # a flat spacer has no thick side
    return _result(cant, rake, theta, psi, w)


def wedge_from_angle(wedge_angle, thick_side) -> Wedge:
    """A wedge of a given angle turned so that its thick side points to ``thick_side``.

    Parameters
    ----------
    wedge_angle : float or array_like, rad
        Angle between the wedge's faces, ``0 <= wedge_angle < pi/2``.
    thick_side : float or array_like, rad
        Direction of the thick side seen from above, from b1 about b3.

    Returns
    -------
    Wedge
        With ``cant = atan2(-sin(theta) sin(psi), cos(theta))`` and ``rake =
        asin(sin(theta) cos(psi))`` (rad); broadcast over both arguments. A
        whole ``thick_side`` array gives every pair one wedge reaches.

    Examples
    --------
    >>> w = wedge_from_angle(0.1, np.radians([-90, -45, 0]))
    >>> np.round(w.cant, 4), np.round(w.rake, 4)
    (array([0.1   , 0.0708, 0.    ]), array([0.    , 0.0707, 0.1   ]))
    """
    theta = _check_wedge_angle(wedge_angle)
    psi = check_array("thick_side", thick_side)
    theta, psi = _broadcast("wedge_angle", theta, "thick_side", psi)
    st, ct = np.sin(theta), np.cos(theta)
    w = (st * np.cos(psi), st * np.sin(psi), ct + 0.0 * psi)
    cant = np.arctan2(-w[1], w[2])
    rake = np.arctan2(w[0], np.hypot(w[1], w[2]))
    psi = np.where(theta == 0.0, 0.0, _wrap(psi))
    return _result(cant, rake, theta, psi, w)


def _broadcast(first_name, first, second_name, second):
    if not (np.ndim(first) or np.ndim(second)):
        return first, second
    try:
        return np.broadcast_arrays(first, second)
    except ValueError:
        raise ParameterError(
            f"{first_name} {np.shape(first)} and {second_name} {np.shape(second)} do not broadcast together"
        ) from None


def _check_wedge_angle(wedge_angle):
    theta = check_array("wedge_angle", wedge_angle, "angle")
    if np.any(np.asarray(theta) < 0):
        offending = float(np.asarray(theta)[np.asarray(theta) < 0].ravel()[0])
        raise ParameterError(
            f"wedge_angle = {offending!r} is not allowed; wedge_angle must be a finite angle "
            "with 0 <= value < pi/2 rad (turn the wedge to change the direction)"
        )
    return theta


def wedge_rotation(wedge_angle, cant, rake=0.0, *, tolerance=DEFAULT_ROTATION_TOLERANCE) -> Wedge:
    """How to turn a wedge of a given angle to get a requested cant and rake.

    One wedge reaches only the pairs with ``cos(cant) cos(rake) =
    cos(wedge_angle)``; any other pair raises :class:`~castorlab.ParameterError`
    naming the wedge angle the pair needs.

    Parameters
    ----------
    wedge_angle : float or array_like, rad
        Angle of the wedge you have, ``0 <= wedge_angle < pi/2``.
    cant, rake : float or array_like, rad
        The requested pair (``|value| < pi/2``).
    tolerance : float, rad, optional
        Largest allowed difference between ``wedge_angle`` and the angle the
        pair needs (default 1e-3 rad, 0.057 deg). The returned wedge is turned
        to the requested direction; its cant and rake then differ from the
        request by at most about ``tolerance``.

    Returns
    -------
    Wedge
        The wedge of ``wedge_angle`` turned to the pair's direction: its
        ``thick_side`` (rad, from b1 about b3) is the rotation to set, its
        ``cant`` and ``rake`` (rad) are what it gives.

    Examples
    --------
    >>> w = wedge_rotation(0.1, cant=0.0708, rake=0.0707)   # the 0.1 rad wedge turned by 45 deg
    >>> round(math.degrees(w.thick_side), 2), round(float(w.cant), 5), round(float(w.rake), 5)
    (-44.97, 0.07079, 0.07069)
    """
    theta = _check_wedge_angle(wedge_angle)
    tolerance = check_array("tolerance", tolerance, "nonnegative")
    needed = wedge(cant, rake)
    mismatch = np.abs(needed.wedge_angle - np.asarray(theta))
    bad = mismatch > tolerance
    if np.any(bad):
        shape = np.shape(mismatch)
        index = tuple(np.argwhere(bad)[0]) if shape else ()
        pick = lambda x: float(np.broadcast_to(x, shape)[index])  # noqa: E731
        have, need = pick(theta), pick(needed.wedge_angle)
        c, r, psi = pick(needed.cant), pick(needed.rake), pick(needed.thick_side)
        near = wedge_from_angle(have, psi)
        where = "" if not shape else f" (at {int(np.sum(bad))} of {np.size(bad)} entries)"
        raise ParameterError(
            f"cant = {c!r}, rake = {r!r} need a wedge angle of {need:.6g} rad ({math.degrees(need):.4g} deg), "
            f"but wedge_angle = {have!r} ({math.degrees(have):.4g} deg){where}: turning one wedge reaches only "
            f"the pairs with cos(cant) cos(rake) = cos(wedge_angle) (within tolerance {float(tolerance):g} rad); "
            f"in the same direction this wedge gives cant = {round(float(near.cant), 12) + 0.0:.6g}, "
            f"rake = {round(float(near.rake), 12) + 0.0:.6g} rad"
        )
    return wedge_from_angle(theta, needed.thick_side)
