"""The wedge adapter as a solid: build it with build123d and export STEP, STL or 3MF.

The part (see ``docs/wedge.md``) is a disc, a cylinder along b3 whose top face
(z = 0, normal b3) sits on the chair's castor mount and whose bottom face,
normal to the swivel axis ``w`` of :func:`castorlab.castor.wedge.wedge`, carries
the castor's top plate. Placement, in the vehicle frame and in mm in the
exported files: the origin is the center of the top face; the bottom face
passes through ``(0, 0, -center_thickness)``, the center of both bolt patterns.

- The mount's holes are vertical (along b3), counterbored from the bottom face
  so that the heads of bolts from below sit below the castor plate's face.
- The castor plate's holes are perpendicular to the bottom face (along ``w``),
  counterbored from the top face; their pattern lies in the bottom face, its
  first size along ``a1 = Rx(cant) Ry(rake) b1`` (forward, tilted with the plate).
- The bottom face, which is up when the part is printed on its flat top face,
  carries an engraved arrow pointing forward (b1 seen from above) and the cant,
  rake and wedge angle in degrees.

Thickness is measured along b3 (the side wall): ``min_thickness`` at the thin
side, ``min_thickness + diameter * tan(wedge_angle)`` at the thick side.

build123d (OpenCascade) is an optional dependency: ``pip install
"castorlab[cad]"``; :mod:`castorlab.cad.kernel` loads the parts of it the wedge uses. Where
the holes go and how large the part is: :mod:`castorlab.cad.layout`; its mesh and mesh files:
:mod:`castorlab.cad.mesh`; measuring a solid: :mod:`castorlab.cad.measure`. The numeric core never
imports this module.
"""

from __future__ import annotations

import importlib.util
import math
import os
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ..castor.wedge import Wedge
from ..errors import ParameterError
from ..validation import check_scalar

if TYPE_CHECKING:  # build123d is imported only when a solid is built
    from build123d.topology import Solid
from .kernel import load
from .layout import (  # noqa: F401
    ENGRAVING_DEPTH,
    MIN_THICKNESS,
    MIN_WALL,
    MOUNT_ROTATION,
    WedgePlan,
    default_label,
    frames,
    plan_wedge,
)
from .measure import hole_axes, measure_faces, read_solid
from .mesh import merge_vertices, mesh_tolerance, read_stl, triangulation, write_3mf, write_stl
from .patterns import BoltPattern

# the plan, the measuring and the mesh-file functions are importable from here, as they were before
# they had modules of their own
__all__ = [
    "WedgeModel",
    "WedgePlan",
    "wedge_model",
    "plan_wedge",
    "mesh_tolerance",
    "FORMATS",
    "MESH_TOLERANCE",
    "export_format",
    "read_solid",
    "measure_faces",
    "hole_axes",
    "merge_vertices",
    "read_stl",
    "write_stl",
    "write_3mf",
]

#: file suffix -> format written by :meth:`WedgeModel.export`
FORMATS = {".step": "step", ".stp": "step", ".stl": "stl", ".3mf": "3mf"}
#: m: default linear tolerance of the exported mesh (STL, 3MF)
MESH_TOLERANCE = 0.01e-3


def _build123d(needed_for: str = "the wedge's solid model"):
    """The CAD kernel: the parts of build123d the wedge uses (:func:`castorlab.cad.kernel.load`)."""
    return load(needed_for)


def _font_path() -> str | None:
    """DejaVu Sans shipped with Matplotlib (a castorlab dependency), so the text needs no system font."""
    spec = importlib.util.find_spec("matplotlib")
    if spec and spec.submodule_search_locations:
        path = os.path.join(spec.submodule_search_locations[0], "mpl-data", "fonts", "ttf", "DejaVuSans.ttf")
        if os.path.exists(path):
            return path
    return None


@dataclass(frozen=True, repr=False, eq=False)
class WedgeModel:
    """A wedge adapter's solid and the numbers it was built from.

    Attributes
    ----------
    wedge : Wedge
        Cant, rake, wedge angle and thick side (rad).
    plate : BoltPattern
        The castor top plate's bolt pattern (holes along ``w``).
    mount : BoltPattern
        The mount's bolt pattern (holes along b3).
    diameter : float, m
        Diameter of the disc.
    min_thickness : float, m
        Thickness along b3 at the thin side.
    max_thickness : float, m
        Thickness along b3 at the thick side.
    center_thickness : float, m
        Thickness along b3 at the center (where both patterns are centered).
    engraving : str
        The engraved text ('' when not engraved).
    engraving_depth : float, m
        Depth of the engraving (0 when not engraved).
    engraving_area : float, m^2
        Area of the engraved arrow and text on the bottom face.
    analytic_volume : float, m^3
        Volume from the formulas (disc, holes, counterbores, engraving).
    mount_points : ndarray (n, 3), m
        Where the mount holes' axes (along b3) meet the top face.
    plate_points : ndarray (n, 3), m
        Where the plate holes' axes (along ``w``) meet the bottom face.
    solid : build123d.Solid
        The part, in mm, in the vehicle frame with the origin at the top face's center.
    """

    wedge: Wedge
    plate: BoltPattern
    mount: BoltPattern
    diameter: float
    min_thickness: float
    max_thickness: float
    center_thickness: float
    engraving: str
    engraving_depth: float
    engraving_area: float
    analytic_volume: float
    mount_points: np.ndarray
    plate_points: np.ndarray
    solid: Solid = field(repr=False)

    def __repr__(self) -> str:
        w = self.wedge
        return (
            f"WedgeModel(cant={w.cant:.6g} rad, rake={w.rake:.6g} rad, wedge_angle={w.wedge_angle:.6g} rad, "
            f"thick_side={w.thick_side:.6g} rad, diameter={self.diameter * 1e3:g} mm, "
            f"thickness {self.min_thickness * 1e3:.3g}-{self.max_thickness * 1e3:.3g} mm, "
            f"plate '{self.plate.text}', mount '{self.mount.text}')"
        )

    @property
    def volume(self) -> float:
        """Volume of the B-rep solid, m^3 (OpenCascade's, compare :attr:`analytic_volume`)."""
        return self.solid.volume * 1e-9

    def export(self, path, *, tolerance: float = MESH_TOLERANCE, angular_tolerance: float = 0.1) -> str:
        """Write the part; the format follows the suffix (.step/.stp, .stl, .3mf).

        STEP holds the exact B-rep (mm). STL (binary) and 3MF hold the same
        mesh (mm), made with an *absolute* tolerance (build123d's own
        exporters mesh with one relative to each edge's size) and with each
        point once, so the files are closed meshes.

        Parameters
        ----------
        path : str or os.PathLike
            Output file.
        tolerance : float, m, optional
            Largest distance between the mesh and the exact surface (STL and
            3MF only); default 0.01 mm.
        angular_tolerance : float, rad, optional
            Largest angle between neighboring mesh facets on curved surfaces.

        Returns
        -------
        str
            The format written: ``'step'``, ``'stl'`` or ``'3mf'``.
        """
        fmt = export_format(path)
        path = os.fspath(path)
        if fmt == "step":
            ok = load("exporting the wedge").export_step(self.solid, path)
        elif fmt == "stl":
            vertices, triangles = self.mesh(tolerance, angular_tolerance)
            write_stl(path, vertices * 1e3, triangles)
            ok = True
        else:
            vertices, triangles = self.mesh(tolerance, angular_tolerance)
            write_3mf(path, vertices * 1e3, triangles, name="castorlab wedge adapter")
            ok = True
        if not ok:
            raise OSError(f"build123d could not write {path}")
        return fmt

    def mesh(self, tolerance: float = MESH_TOLERANCE, angular_tolerance: float = 0.1):
        """The tessellated part: vertices (n, 3) in m and triangles (m, 3) of vertex indices.

        Parameters
        ----------
        tolerance : float, m, optional
            Largest distance between the mesh and the exact surface (absolute).
        angular_tolerance : float, rad, optional
            Largest angle between neighboring facets on curved surfaces.

        Returns
        -------
        tuple of ndarray
            ``(vertices, triangles)``, triangles oriented outward. Each point
            appears once: the faces' nodes on a shared edge are merged (on
            the glyphs' B-spline faces they differ by up to about 1e-12 m).
        """
        tolerance = mesh_tolerance(tolerance)
        angular_tolerance = check_scalar("angular_tolerance", angular_tolerance, "positive")
        vertices, triangles = triangulation(self.solid.wrapped, tolerance * 1e3, angular_tolerance)
        return merge_vertices(vertices * 1e-3, triangles)

    def summary_rows(self) -> list[tuple[str, float, str]]:
        """The part's parameters as ``(label, value, unit)`` rows (the wedge's first).

        Returns
        -------
        list of (str, float, str)
            Wedge angles (rad and deg), diameter, thicknesses (m), volume (m^3).
        """
        rows = self.wedge.summary_rows()
        rows += [
            ("wedge: diameter", self.diameter, "m"),
            ("wedge: thickness at the thin side", self.min_thickness, "m"),
            ("wedge: thickness at the thick side", self.max_thickness, "m"),
            ("wedge: volume", self.analytic_volume, "m^3"),
        ]
        return rows


def export_format(path) -> str:
    """The format written for ``path``, from its suffix; a clear error for any other suffix.

    Parameters
    ----------
    path : path-like
        The output file.

    Returns
    -------
    str
        One of the values of :data:`FORMATS`.
    """
    suffix = os.path.splitext(os.fspath(path))[1].lower()
    if suffix not in FORMATS:
        raise ParameterError(
            f"output = {os.fspath(path)!r}: unknown format {suffix or '(no suffix)'!r}; "
            f"allowed suffixes: {', '.join(FORMATS)}"
        )
    return FORMATS[suffix]


def wedge_model(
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
) -> WedgeModel:
    """Build the wedge adapter for a swivel axis ``(cant, rake)`` as a solid.

    Parameters
    ----------
    cant, rake : float, rad
        The swivel axis ``w = Rx(cant) Ry(rake) b3`` the wedge sets (one design).
    plate : BoltPattern or str
        The castor top plate's bolt pattern, e.g. ``'4x M8 on 80x60mm'``; its
        holes run along ``w``, counterbored from the top face.
    mount : BoltPattern or str, optional
        The mount's bolt pattern (holes along b3, counterbored from the bottom
        face); default: the plate's pattern turned by ``mount_rotation``.
    mount_rotation : float, rad, optional
        Turn of the default mount pattern against the plate's (default pi/4; at most one turn,
        ``|mount_rotation| <= 2 pi``).
    diameter : float, m, optional
        Disc diameter; default the least that keeps a 2 mm wall around the
        holes and counterbores, rounded up to 1 mm.
    min_thickness : float, m, optional
        Thickness along b3 at the thin side; default the least that leaves
        2 mm under every counterbore (at least 4 mm), rounded up to 0.5 mm.
    engrave : bool, optional
        Engrave a forward arrow and the angles on the bottom face (default True).
    engraving_depth : float, m, optional
        Depth of the engraving (default 0.6 mm).

    Returns
    -------
    WedgeModel
        The solid (build123d, in mm) and its dimensions in SI units; every refusal comes from
        :func:`~castorlab.cad.layout.plan_wedge`, before the CAD kernel loads.
    """
    plan = plan_wedge(
        cant,
        rake,
        plate=plate,
        mount=mount,
        mount_rotation=mount_rotation,
        diameter=diameter,
        min_thickness=min_thickness,
        engrave=engrave,
        engraving_depth=engraving_depth,
    )
    bd = _build123d()  # after every check: a refusal never waits for the CAD kernel
    w, depth, radius, thickness = plan.wedge, plan.engraving_depth, plan.diameter / 2, plan.min_thickness
    center, bottom, found = plan.center_thickness, plan.bottom, list(plan.holes)
    part, volume = _drilled_disc(bd, w, found, radius, center, bottom)
    label, area = "", 0.0
    if engrave:
        part, label, area = _engraved(bd, part, w, plan.engraving_radius, bottom, depth)
        volume -= area * depth
    solids = part.solids()
    if len(solids) != 1:
        raise ParameterError(f"the wedge came out as {len(solids)} pieces; check the patterns and sizes")
    top_points = np.array([h.point + h.length * h.direction for h in found if h.kind == "mount"])
    return WedgeModel(
        wedge=w,
        plate=plan.plate,
        mount=plan.mount,
        diameter=2 * radius,
        min_thickness=thickness,
        max_thickness=thickness + 2 * radius * math.tan(w.wedge_angle),
        center_thickness=center,
        engraving=label,
        engraving_depth=depth,
        engraving_area=area,
        analytic_volume=volume,
        mount_points=top_points,
        plate_points=np.array([h.point for h in found if h.kind == "plate"]),
        solid=solids[0],
    )


def _drilled_disc(bd, w: Wedge, found, radius: float, center: float, bottom):
    """The disc cut by the top and bottom planes, with its holes and counterbores; and its volume (m^3)."""
    axis = frames(w)[0]
    mm = 1e3
    height = (center + radius * math.tan(w.wedge_angle)) * mm
    disc = bd.Solid.make_cylinder(radius * mm, height + 2.0, bd.Plane(origin=(0, 0, -height - 1.0)))
    bottom_plane = bd.Plane(origin=tuple(bottom * mm), z_dir=tuple(axis))
    part = disc.split(bd.Plane(origin=(0, 0, 0), z_dir=(0, 0, -1)), keep=bd.Keep.TOP)
    part = part.split(bottom_plane, keep=bd.Keep.TOP)
    volume = math.pi * radius**2 * center
    cutters = []
    reach = 2 * height + 10.0  # mm: longer than any hole
    for hole in found:
        start = hole.point * mm - 5.0 * hole.direction
        cutters.append(
            bd.Solid.make_cylinder(hole.radius * mm, reach, bd.Plane(origin=tuple(start), z_dir=tuple(hole.direction)))
        )
        volume -= math.pi * hole.radius**2 * hole.length
        if hole.counterbore_depth:
            r_cb, d = hole.counterbore_radius, hole.counterbore_depth
            if hole.kind == "mount":  # from the bottom face, floor d above it (along the axis)
                floor = hole.point + d * hole.direction
                plane = bd.Plane(origin=tuple(floor * mm), z_dir=tuple(-hole.direction))
            else:  # from the top face, floor d below it along the axis
                floor = hole.point + (hole.length - d) * hole.direction
                plane = bd.Plane(origin=tuple(floor * mm), z_dir=tuple(hole.direction))
            cutters.append(bd.Solid.make_cylinder(r_cb * mm, reach, plane))
            volume -= math.pi * (r_cb**2 - hole.radius**2) * d
    return part.cut(*cutters), volume


def _engraved(bd, part, w: Wedge, free: float, bottom, depth: float):
    """The part with the forward arrow and the angles engraved in its bottom face (in a free circle of
    radius ``free``, m); the label and its area (m^2)."""
    axis, _, _, forward = frames(w)
    mm = 1e3
    lines = default_label(w)
    sketch = _engraving(bd, lines, free * mm)
    placed = bd.Plane(origin=tuple(bottom * mm), x_dir=tuple(forward), z_dir=tuple(-axis)) * sketch
    pocket = bd.extrude(placed, amount=depth * mm, dir=tuple(axis))
    return part.cut(pocket), " / ".join(lines), _area(sketch) * 1e-6


def _engraving(bd, lines, free):
    """Arrow (pointing +x) and two lines of text fitting in a circle of radius ``free`` (mm)."""
    font = _font_path()
    options = {"font_path": font} if font else {}
    # arrow: shaft and head, from -0.55 to +0.6 free, centered at y = 0.45 free
    y0, half_shaft, half_head, head = 0.45 * free, 0.05 * free, 0.16 * free, 0.25 * free
    x0, x1 = -0.55 * free, 0.6 * free
    arrow = bd.Polygon(
        (x0, y0 - half_shaft),
        (x1 - head, y0 - half_shaft),
        (x1 - head, y0 - half_head),
        (x1, y0),
        (x1 - head, y0 + half_head),
        (x1 - head, y0 + half_shaft),
        (x0, y0 + half_shaft),
        align=None,
    )
    texts = []
    for line, y in zip(lines, (0.02 * free, -0.38 * free)):
        probe = bd.Text(line, 1.0, **options)
        box = probe.bounding_box()
        size = min(0.26 * free / box.size.Y, 1.3 * free / box.size.X)
        texts.append(bd.Pos(0, y) * bd.Text(line, size, **options))
    sketch = arrow
    for text in texts:
        sketch = sketch + text
    return sketch


def _area(shape) -> float:
    """Area (mm^2) by adaptive integration to 1e-9: OpenCascade's default is off by about 1e-4
    on the glyphs' B-spline faces."""
    from OCP.BRepGProp import BRepGProp
    from OCP.GProp import GProp_GProps

    props = GProp_GProps()
    BRepGProp.SurfaceProperties_s(shape.wrapped, props, 1e-9)
    return props.Mass()
