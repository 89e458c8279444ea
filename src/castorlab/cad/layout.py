"""Where the wedge's holes go and how large the part must be: plain geometry, no CAD kernel.

The part (see :mod:`castorlab.cad.solid`) is a disc whose top face (z = 0) sits on the mount and
whose bottom face, normal to the swivel axis ``w``, carries the castor's plate. The mount's holes
run along b3, the plate's along ``w``; :func:`holes` places them for a disc of a given radius and
thin-side thickness, :func:`part_size` finds the least disc that keeps :data:`MIN_WALL` of material
around and under every hole and counterbore, and :func:`check_layout` refuses, with the numbers, a
size or pattern that does not. :func:`plan_wedge` checks a part's options and sizes it, all before
the CAD kernel loads (:func:`castorlab.cad.solid.wedge_model` builds the solid from its plan).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..castor.wedge import Wedge, wedge
from ..constants import MAX_WEDGE_SIZE
from ..errors import ParameterError, ParameterTypeError
from ..validation import check_array, check_at_most, check_scalar
from .patterns import BoltPattern, parse_pattern

__all__ = [
    "Hole",
    "WedgePlan",
    "plan_wedge",
    "MIN_WALL",
    "MIN_THICKNESS",
    "MIN_ENGRAVING_RADIUS",
    "ENGRAVING_DEPTH",
    "MOUNT_ROTATION",
    "frames",
    "holes",
    "part_size",
    "check_layout",
    "free_radius",
    "default_label",
]

#: m: least material between a hole (or counterbore) and a face, the side wall or another hole
MIN_WALL = 2e-3
#: m: least thickness of the thin side
MIN_THICKNESS = 4e-3
#: m: least radius of the free circle that takes the engraving (text about 3 mm high)
MIN_ENGRAVING_RADIUS = 10e-3
#: m: default depth of the engraving
ENGRAVING_DEPTH = 0.6e-3
#: rad: default turn of the mount's pattern against the plate's when the mount has the same pattern
MOUNT_ROTATION = math.pi / 4


@dataclass(frozen=True)
class Hole:
    """One hole of the part and its counterbore.

    Parameters
    ----------
    kind : str
        ``"mount"`` (along b3, counterbored from the bottom face) or ``"plate"`` (along ``w``,
        counterbored from the top face).
    point : ndarray (3,), m
        Where the axis meets the bottom face.
    direction : ndarray (3,)
        Unit vector of the axis, from the bottom face to the top face.
    length : float, m
        Along the axis, between the faces.
    radius, counterbore_radius, counterbore_depth : float, m
        The hole's radius and its counterbore's radius and depth (depth 0: none).
    """

    kind: str
    point: np.ndarray
    direction: np.ndarray
    length: float
    radius: float
    counterbore_radius: float
    counterbore_depth: float


def frames(w: Wedge):
    """The swivel axis, the plate's pattern axes and the forward direction in the bottom face.

    Parameters
    ----------
    w : Wedge
        The wedge (cant and rake, rad).

    Returns
    -------
    tuple of ndarray (3,)
        ``(axis, a1, a2, forward)``: ``w``; ``a1 = Rx(cant) Ry(rake) b1`` and ``a2 = Rx(cant)
        Ry(rake) b2`` (the plate pattern's first and second size); b1 projected along b3 onto the
        bottom face, made a unit vector (where the engraved arrow points).
    """
    cant, rake = w.cant, w.rake
    sx, cx, sy, cy = math.sin(cant), math.cos(cant), math.sin(rake), math.cos(rake)
    axis = np.array(w.axis, dtype=float)
    a1 = np.array([cy, sx * sy, -cx * sy])  # Rx(cant) Ry(rake) b1
    a2 = np.array([0.0, cx, sx])  # Rx(cant) Ry(rake) b2
    forward = np.array([1.0, 0.0, -axis[0] / axis[2]])
    return axis, a1, a2, forward / np.linalg.norm(forward)


def holes(w: Wedge, plate: BoltPattern, mount: BoltPattern, radius: float, min_thickness: float):
    """The holes of a disc of ``radius`` and thin-side thickness ``min_thickness``.

    Parameters
    ----------
    w : Wedge
        The wedge.
    plate, mount : BoltPattern
        The castor plate's pattern (holes along ``w``) and the mount's (holes along b3).
    radius, min_thickness : float, m
        The disc's radius and its thickness along b3 at the thin side.

    Returns
    -------
    center : float, m
        Thickness along b3 at the center (where both patterns are centered).
    bottom : ndarray (3,), m
        The bottom face's center, ``(0, 0, -center)``.
    holes : list of Hole
        The mount's holes, then the plate's.
    """
    axis, a1, a2, _ = frames(w)
    tan = math.tan(w.wedge_angle)
    center = radius * tan + min_thickness
    bottom = np.array([0.0, 0.0, -center])
    found = []
    # BoltPattern replaces a size left None by the bolt's default
    assert (
        mount.clearance is not None and mount.counterbore_diameter is not None and mount.counterbore_depth is not None
    )
    assert (
        plate.clearance is not None and plate.counterbore_diameter is not None and plate.counterbore_depth is not None
    )
    for x, y in mount.positions():
        thickness = center + (axis[0] * x + axis[1] * y) / axis[2]
        found.append(
            Hole(
                "mount",
                np.array([x, y, -thickness]),
                np.array([0.0, 0.0, 1.0]),
                thickness,
                mount.clearance / 2,
                mount.counterbore_diameter / 2,
                mount.counterbore_depth,
            )
        )
    for u, v in plate.positions():
        point = bottom + u * a1 + v * a2
        found.append(
            Hole(
                "plate",
                point,
                axis,
                -point[2] / axis[2],
                plate.clearance / 2,
                plate.counterbore_diameter / 2,
                plate.counterbore_depth,
            )
        )
    return center, bottom, found


def _required_thickness(w: Wedge, plate, mount, radius) -> float:
    """Least min_thickness (m) that leaves MIN_WALL beyond every counterbore."""
    tan = math.tan(w.wedge_angle)
    _, _, found = holes(w, plate, mount, radius, 0.0)
    need = MIN_THICKNESS
    for hole in found:
        # length grows with min_thickness as 1 (vertical) or 1/w_z (along w)
        rate = 1.0 if hole.kind == "mount" else 1.0 / w.axis[2]
        extra = hole.counterbore_depth + hole.counterbore_radius * tan if hole.counterbore_depth else 0.0
        need = max(need, (extra + MIN_WALL - hole.length) / rate)
    return need


def _footprint_radius(w: Wedge, found) -> float:
    """Least disc radius (m) that keeps MIN_WALL around every hole and counterbore on both faces."""
    cos = w.axis[2]
    need = 0.0
    for hole in found:
        top = hole.point + hole.length * hole.direction
        widest = max(hole.radius, hole.counterbore_radius if hole.counterbore_depth else 0.0) / cos
        for p in (hole.point, top):
            need = max(need, math.hypot(p[0], p[1]) + widest + MIN_WALL)
    return need


def part_size(
    w: Wedge, plate: BoltPattern, mount: BoltPattern, diameter=None, min_thickness=None, engraving_depth: float = 0.0
) -> tuple[float, float]:
    """The disc's radius and thin-side thickness: as given, or the least that fit.

    The least radius keeps :data:`MIN_WALL` around every hole and counterbore on both faces,
    rounded up to 1 mm of diameter; the least thickness leaves :data:`MIN_WALL` under every
    counterbore and the engraving (at least :data:`MIN_THICKNESS`), rounded up to 0.5 mm. They
    depend on each other and are found together.

    Parameters
    ----------
    w : Wedge
        The wedge.
    plate, mount : BoltPattern
        The patterns.
    diameter, min_thickness : float or None, m
        Given sizes (checked by the caller), or None for the least that fits.
    engraving_depth : float, m, optional
        Depth of the engraving (0: none).

    Returns
    -------
    (float, float)
        Radius and thin-side thickness, m.
    """
    radius = diameter / 2 if diameter is not None else 0.05
    for _ in range(20):
        thickness = (
            min_thickness
            if min_thickness is not None
            else math.ceil(max(_required_thickness(w, plate, mount, radius), engraving_depth + MIN_WALL) / 0.5e-3)
            * 0.5e-3
        )
        if diameter is not None:
            break
        _, _, found = holes(w, plate, mount, radius, thickness)
        new_radius = math.ceil(_footprint_radius(w, found) * 2 / 1e-3) * 1e-3 / 2
        if abs(new_radius - radius) < 1e-12:
            break
        radius = new_radius
    return radius, thickness


def check_layout(w: Wedge, found, radius: float, min_thickness: float) -> None:
    """Refuse, naming the numbers, a part whose holes leave less than :data:`MIN_WALL` of material.

    Parameters
    ----------
    w : Wedge
        The wedge.
    found : list of Hole
        The holes (:func:`holes`).
    radius, min_thickness : float, m
        The disc's radius and thin-side thickness.
    """
    tan, cos = math.tan(w.wedge_angle), w.axis[2]
    for hole in found:
        if hole.counterbore_depth and hole.counterbore_depth <= hole.counterbore_radius * tan:
            raise ParameterError(
                f"counterbore_depth = {hole.counterbore_depth!r} m of the {hole.kind} holes is not allowed at a "
                f"wedge angle of {math.degrees(w.wedge_angle):.3g} deg; it must be > "
                f"{hole.counterbore_radius * tan:.3g} m (counterbore radius * tan(wedge angle)) or 0 for none"
            )
    need_radius = _footprint_radius(w, found)
    if radius < need_radius - 1e-12:
        raise ParameterError(
            f"diameter = {2 * radius!r} m is too small for the bolt patterns; it must be >= "
            f"{2 * need_radius:.4g} m (holes, counterbores and a {MIN_WALL * 1e3:g} mm wall)"
        )
    for hole in found:
        extra = hole.counterbore_depth + hole.counterbore_radius * tan if hole.counterbore_depth else 0.0
        if hole.length < extra + MIN_WALL - 1e-12:
            raise ParameterError(
                f"min_thickness = {min_thickness!r} m is too thin for the {hole.kind} holes' counterbores "
                f"({hole.counterbore_depth * 1e3:g} mm deep); it must leave {MIN_WALL * 1e3:g} mm of material "
                f"under them: use min_thickness >= "
                f"{min_thickness + (extra + MIN_WALL - hole.length) * (1.0 if hole.kind == 'mount' else cos):.4g} m "
                f"or shallower counterbores"
            )
    _check_gaps(found, cos)


def _check_gaps(found, cos: float) -> None:
    """Holes must keep a wall between them: the distance between the axes, sampled through the part."""
    s = np.linspace(0.0, 1.0, 21)[:, None]
    for i, first in enumerate(found):
        for second in found[i + 1 :]:
            p = first.point + s * first.length * first.direction
            q = second.point + s * second.length * second.direction
            gap = np.min(np.hypot(*(p - q)[:, :2].T))
            widest = (
                max(first.radius, first.counterbore_radius * bool(first.counterbore_depth))
                + max(second.radius, second.counterbore_radius * bool(second.counterbore_depth))
            ) / cos
            if gap < widest + MIN_WALL:
                raise ParameterError(
                    f"the {first.kind} hole at ({first.point[0] * 1e3:.4g}, {first.point[1] * 1e3:.4g}) mm and the "
                    f"{second.kind} hole at ({second.point[0] * 1e3:.4g}, {second.point[1] * 1e3:.4g}) mm overlap; "
                    f"turn the mount's pattern (mount_rotation) or give the mount's own pattern"
                )


def free_radius(w: Wedge, bottom, found) -> float:
    """Radius of the circle around the bottom face's center that no hole touches on that face.

    Parameters
    ----------
    w : Wedge
        The wedge.
    bottom : ndarray (3,), m
        The bottom face's center.
    found : list of Hole
        The holes.

    Returns
    -------
    float, m
        The radius, :data:`MIN_WALL` kept from every hole (and the mount's counterbores).
    """
    cos = w.axis[2]
    free = math.inf
    for hole in found:
        widest = hole.counterbore_radius if (hole.kind == "mount" and hole.counterbore_depth) else hole.radius
        free = min(free, float(np.linalg.norm(hole.point - bottom)) - widest / cos - MIN_WALL)
    return free


def default_label(w: Wedge) -> tuple[str, str]:
    """The two engraved lines: cant and rake, then the wedge angle, in degrees.

    Parameters
    ----------
    w : Wedge
        The wedge.

    Returns
    -------
    (str, str)
        E.g. ``("cant 5.7° rake 2.9°", "wedge 6.4°")``.
    """
    return (
        f"cant {math.degrees(w.cant):.1f}° rake {math.degrees(w.rake):.1f}°",
        f"wedge {math.degrees(w.wedge_angle):.1f}°",
    )


def _as_pattern(value, name: str) -> BoltPattern:
    if isinstance(value, BoltPattern):
        return value
    if isinstance(value, str):
        return parse_pattern(value, name)
    raise ParameterTypeError(f"{name}: expected a BoltPattern or text such as '4x M8 on 80x60mm', got {value!r}")


@dataclass(frozen=True, repr=False, eq=False)
class WedgePlan:
    """Everything a wedge adapter's solid is built from, checked, without the CAD kernel (:func:`plan_wedge`).

    Attributes
    ----------
    wedge : Wedge
        Cant, rake, wedge angle and thick side (rad).
    plate, mount : BoltPattern
        The castor plate's pattern (holes along ``w``) and the mount's (vertical holes).
    diameter : float, m
        The disc's diameter.
    min_thickness : float, m
        Thickness at the thin side (along b3).
    engraving_depth : float, m
        Depth of the engraving (0: none).
    engraving_radius : float, m
        Radius of the free circle at the bottom face's center that takes the engraving (0: none).
    center_thickness : float, m
        Thickness along b3 at the center, where both patterns are centered.
    bottom : ndarray (3,), m
        The bottom face's center, ``(0, 0, -center_thickness)``.
    holes : tuple
        Every hole's axis, length, radius and counterbore (the mount's first), in m.
    """

    wedge: Wedge
    plate: BoltPattern
    mount: BoltPattern
    diameter: float
    min_thickness: float
    engraving_depth: float
    engraving_radius: float
    center_thickness: float
    bottom: np.ndarray
    holes: tuple

    @property
    def max_thickness(self) -> float:
        """Thickness at the thick side, m."""
        return self.min_thickness + self.diameter * math.tan(self.wedge.wedge_angle)


def plan_wedge(
    cant,
    rake=0.0,
    *,
    plate,
    mount=None,
    mount_rotation=MOUNT_ROTATION,
    diameter=None,
    min_thickness=None,
    engrave=True,
    engraving_depth=ENGRAVING_DEPTH,
) -> WedgePlan:
    """Check a wedge adapter's options and size it, without loading the CAD kernel.

    Every refusal of :func:`wedge_model` happens here (the command line calls it before it loads
    build123d): the angles, the patterns, a mount rotation beyond one turn, a diameter or thickness
    beyond :data:`~castorlab.constants.MAX_WEDGE_SIZE` (given or needed by the patterns), holes that
    overlap, counterbores too deep, no room for the engraving.

    Parameters
    ----------
    cant, rake, plate, mount, mount_rotation, diameter, min_thickness, engrave, engraving_depth
        As for :func:`wedge_model` (rad, m).

    Returns
    -------
    WedgePlan
        The checked sizes and holes (SI units).
    """
    cant = check_array("cant", cant, "angle")
    rake = check_array("rake", rake, "angle")
    if np.ndim(cant) or np.ndim(rake):
        raise ParameterError("wedge_model: cant and rake must be single values (one part per call)")
    if not isinstance(engrave, bool):
        raise ParameterTypeError(f"engrave: expected True or False, got {engrave!r}")
    w = wedge(cant, rake)
    plate = _as_pattern(plate, "plate")
    mount = (
        plate.turned(float(check_at_most("mount_rotation", mount_rotation, 2 * math.pi, "angle", "finite")))
        if mount is None
        else _as_pattern(mount, "mount")
    )
    depth = check_scalar("engraving_depth", engraving_depth, "positive") if engrave else 0.0

    if diameter is not None:
        diameter = float(check_at_most("diameter", diameter, MAX_WEDGE_SIZE, "length", "positive"))
    if min_thickness is not None:
        min_thickness = float(check_at_most("min_thickness", min_thickness, MAX_WEDGE_SIZE, "length", "positive"))
    # size: given, or the least that fits (the radius and the thickness depend on each other)
    radius, thickness = part_size(w, plate, mount, diameter, min_thickness, depth)
    if 2 * radius > MAX_WEDGE_SIZE:
        raise ParameterError(
            f"the bolt patterns ({plate.text}; {mount.text}) need a disc {2 * radius * 1e3:.0f} mm "
            f"across; a wedge is at most {MAX_WEDGE_SIZE:g} m (MAX_WEDGE_SIZE, docs/limits.md)"
        )
    if thickness + 2 * radius * math.tan(w.wedge_angle) > MAX_WEDGE_SIZE:
        raise ParameterError(
            f"the wedge would be {(thickness + 2 * radius * math.tan(w.wedge_angle)) * 1e3:.0f} mm "
            f"thick at its thick side; a wedge is at most {MAX_WEDGE_SIZE:g} m (MAX_WEDGE_SIZE, "
            "docs/limits.md)"
        )
    if thickness < depth + MIN_WALL:
        raise ParameterError(
            f"min_thickness = {thickness!r} m is too thin for an engraving {depth * 1e3:g} mm deep; "
            f"it must be >= {depth + MIN_WALL:.4g} m"
        )
    center, bottom, found = holes(w, plate, mount, radius, thickness)
    check_layout(w, found, radius, thickness)
    free = free_radius(w, bottom, found) if engrave else 0.0
    if engrave and free < MIN_ENGRAVING_RADIUS:
        raise ParameterError(
            f"no room for the engraving: the holes leave a free circle of {free * 2e3:.3g} mm diameter at the "
            f"center of the bottom face, at least {MIN_ENGRAVING_RADIUS * 2e3:g} mm is needed; "
            f"use engrave=False (--no-engrave) or wider patterns"
        )
    return WedgePlan(
        wedge=w,
        plate=plate,
        mount=mount,
        diameter=2 * radius,
        min_thickness=thickness,
        engraving_depth=depth,
        engraving_radius=free,
        center_thickness=center,
        bottom=bottom,
        holes=tuple(found),
    )
