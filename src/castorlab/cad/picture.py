"""A picture of the wedge adapter: its tessellated solid drawn with Matplotlib (shaded, three views)."""

from __future__ import annotations

import math

import numpy as np

from ..errors import MissingDependencyError

__all__ = ["draw_wedge"]


def _shaded(ax, corners, normals, base, light):
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection

    brightness = 0.35 + 0.65 * np.clip(normals @ light, 0.0, 1.0)
    colors = np.clip(base * brightness[:, None], 0, 1)
    ax.add_collection3d(Poly3DCollection(corners, facecolors=colors, edgecolors=colors, linewidths=0.2))


def _colors(corners, normals, axis, center_thickness):
    """Light gray, with recess floors (engraving, counterbores) darker so they show."""
    base = np.tile([0.93, 0.93, 0.9], (len(corners), 1))
    centroid = corners.mean(axis=1)
    bottom = centroid @ axis + center_thickness * axis[2]  # signed distance from the bottom plane, mm
    top = centroid[:, 2]  # from the top plane
    floor_up = (np.abs(normals @ axis + 1) < 1e-6) & (bottom > 1e-4)
    floor_down = (np.abs(normals[:, 2] - 1) < 1e-6) & (top < -1e-4)
    floor_mount = np.abs(normals[:, 2] + 1) < 1e-6
    base[floor_up | floor_down | (floor_mount & (bottom > 1e-4))] = [0.35, 0.45, 0.6]
    return base


def draw_wedge(model, *, tolerance: float = 0.05e-3, figure=None):
    """Draw a wedge adapter from above, from below and from the side.

    Parameters
    ----------
    model : castorlab.cad.solid.WedgeModel
        The part, as built by :func:`~castorlab.cad.solid.wedge_model`.
    tolerance : float, m, optional
        Mesh tolerance of the picture (default 0.05 mm).
    figure : matplotlib.figure.Figure, optional
        Figure to draw into; a new one when omitted.

    Returns
    -------
    matplotlib.figure.Figure
        Save it with ``figure.savefig("wedge.png")``.
    """
    try:
        import matplotlib

        matplotlib.use("Agg", force=False)
        from matplotlib.figure import Figure
    except ImportError:
        raise MissingDependencyError("matplotlib", None, "drawing the wedge") from None
    vertices, triangles = model.mesh(tolerance, 0.2)
    vertices = vertices * 1e3
    figure = figure or Figure(figsize=(12, 4.2))
    w = model.wedge
    radius = model.diameter / 2 * 1e3
    views = [
        ("top face (on the mount)", 35, -60),
        ("bottom face from below (on the castor plate)", -40, -60),
        (
            f"side: wedge angle {math.degrees(w.wedge_angle):.2f} deg, "
            f"thick side at {math.degrees(w.thick_side):.0f} deg",
            0,
            math.degrees(w.thick_side) - 90,
        ),
    ]
    corners = vertices[triangles]
    normals = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    normals /= np.maximum(np.linalg.norm(normals, axis=1, keepdims=True), 1e-300)
    base = _colors(corners, normals, np.asarray(w.axis), model.center_thickness * 1e3)
    middle = -model.center_thickness * 1e3
    for k, (title, elevation, azimuth) in enumerate(views):
        ax = figure.add_subplot(1, 3, k + 1, projection="3d")
        e, a = math.radians(elevation), math.radians(azimuth)
        toward_viewer = np.array([math.cos(e) * math.cos(a), math.cos(e) * math.sin(a), math.sin(e)])
        light = toward_viewer + np.array([0.3, 0.3, 0.5 * np.sign(elevation or 1)])
        _shaded(ax, corners, normals, base, light / np.linalg.norm(light))
        ax.set_xlim(-radius, radius)
        ax.set_ylim(-radius, radius)
        ax.set_zlim(middle - radius, middle + radius)
        ax.set_box_aspect((1, 1, 1), zoom=1.55)
        ax.view_init(elevation, azimuth)
        if k == 2:
            ax.set_proj_type("ortho")
        for vector, color, label in (
            ((1, 0, 0), "tab:red", "b1 forward"),
            ((0, 1, 0), "tab:green", "b2 left"),
            ((0, 0, 1), "tab:blue", "b3 up"),
        ):
            tip = 0.45 * radius * np.array(vector)
            ax.quiver(-radius, -radius, middle, *tip, color=color, linewidth=1.5, arrow_length_ratio=0.25)
            ax.text(
                -radius + 1.15 * tip[0], -radius + 1.15 * tip[1], middle + 1.15 * tip[2], label, color=color, fontsize=7
            )
        ax.set_title(title, fontsize=9)
        ax.set_axis_off()
    figure.suptitle(
        f"castorlab wedge adapter: cant {math.degrees(w.cant):.2f} deg, rake {math.degrees(w.rake):.2f} "
        f"deg; {model.diameter * 1e3:g} mm, {model.min_thickness * 1e3:.3g}-"
        f"{model.max_thickness * 1e3:.3g} mm thick; plate {model.plate.text}, mount {model.mount.text}",
        fontsize=10,
    )
    figure.subplots_adjust(left=0.0, right=0.98, bottom=0.02, top=0.88, wspace=0.05)
    return figure
