"""Pictures of castor designs (Matplotlib, imported only when a picture is made).

:func:`draw_castor` shows one design at one swivel angle in the vehicle frame:
the swivel axis w through the mount point D, the fork, the wheel, the unit
vectors s, l, t, n and the contact force on the castor at C, so a user can
check that the numbers mean what they think.
"""

from __future__ import annotations

import numpy as np

from .design import Castor
from .errors import CastorlabError

__all__ = ["draw_castor", "require_matplotlib"]


def require_matplotlib():
    """Import Matplotlib's Figure class, or raise a clear error naming the install step."""
    try:
        import matplotlib
        matplotlib.use("Agg", force=False)
        from matplotlib.figure import Figure
    except ImportError:
        raise CastorlabError("this needs Matplotlib, which is not installed: pip install 'castorlab[plot]'") from None
    return Figure


def _arrow(ax, origin, vector, color, label, length=1.0, **kw):
    tip = origin + length * vector
    ax.quiver(*origin, *(length * vector), color=color, arrow_length_ratio=0.18, linewidth=2, **kw)
    ax.text(*(origin + 1.12 * length * vector), label, color=color, fontsize=11, fontweight="bold")
    return tip


def draw_castor(castor: Castor, swivel: float = 0.0, *, normal_force: float = 60.0,
                rolling_resistance: float = 0.025, figure=None):
    """Draw a castor in 3D at one swivel angle.

    Parameters
    ----------
    castor : Castor
        A single design (all fields scalar).
    swivel : float, rad
        Swivel angle.
    normal_force : float, N, optional
        Normal force used for the contact-force arrow; default 60.
    rolling_resistance : float, optional
        Rolling-resistance coefficient; default 0.025.
    figure : matplotlib.figure.Figure, optional
        Draw into this figure instead of a new one.

    Returns
    -------
    matplotlib.figure.Figure
        The figure; save it with ``figure.savefig("castor.png")`` or ``.svg``.
    """
    if castor.shape != ():
        raise CastorlabError(f"draw_castor draws one design; this Castor has shape {castor.shape}")
    Figure = require_matplotlib()
    kin = castor.kinematics(swivel)
    loads = castor.loads(swivel, normal_force, rolling_resistance)
    fig = figure or Figure(figsize=(8, 7), layout="constrained")
    ax = fig.add_subplot(projection="3d")
    D, A, C = kin.D, kin.A, kin.C
    size = float(castor.wheel_radius + castor.stem_length + castor.trail)
    unit = 0.45 * size
    # ground patch and vehicle frame triad at the ground point below D
    span = 0.6 * size
    gx, gy = np.meshgrid([-span, span], [-span, span])
    ax.plot_surface(gx, gy, np.zeros_like(gx), color="0.85", alpha=0.35, linewidth=0)
    corner = np.array([-0.9 * span, 0.9 * span, 0.0])  # frame triad of B, away from the castor
    for vector, label in ((np.eye(3)[0], "b1 fwd"), (np.eye(3)[1], "b2 left"), (np.eye(3)[2], "b3")):
        ax.quiver(*corner, *(0.5 * unit * vector), color="0.45", arrow_length_ratio=0.15)
        ax.text(*(corner + 0.6 * unit * vector), label, color="0.35", fontsize=8)
    # swivel axis through D, fork and wheel
    w = kin.w
    axis = np.array([D + 0.35 * size * w, D - 1.15 * (castor.stem_length + castor.wheel_radius) * w])
    ax.plot(*axis.T, color="tab:purple", linestyle="--", linewidth=1)
    elbow = D - castor.stem_length * w
    fork = np.array([D, elbow, elbow - castor.trail * kin.f1, A])
    ax.plot(*fork.T, color="0.2", linewidth=3)
    radial = (C - A) / castor.wheel_radius
    across = np.cross(kin.s, radial)
    theta = np.linspace(0, 2 * np.pi, 100)
    rim = A + castor.wheel_radius * (np.cos(theta)[:, None] * radial + np.sin(theta)[:, None] * across)
    ax.plot(*rim.T, color="black", linewidth=2)
    for point, label in ((D, "D"), (A, "A"), (C, "C")):
        ax.scatter(*point, color="black", s=25)
        ax.text(*(point + np.array([0.0, 0.0, 0.04 * size])), label, fontsize=12)
    _arrow(ax, D, w, "tab:purple", "w", unit)
    _arrow(ax, A, kin.s, "tab:green", "s", unit)
    _arrow(ax, C, kin.l, "tab:blue", "l", unit)
    _arrow(ax, C, kin.t, "tab:orange", "t", unit)
    _arrow(ax, C, kin.n, "tab:gray", "n", 0.5 * unit)
    force = loads.contact_force
    scale = unit / max(np.linalg.norm(force), 1e-12)
    ax.quiver(*C, *(scale * force), color="tab:red", arrow_length_ratio=0.12, linewidth=2.5)
    ax.text(*(C + 1.05 * scale * force), "F_C", color="tab:red", fontsize=11, fontweight="bold")
    points = np.vstack([axis, rim, [C + scale * force], [[span, span, 0], [-span, -span, 0]]])
    lo, hi = points.min(axis=0), points.max(axis=0)
    ax.set_xlim(lo[0], hi[0]), ax.set_ylim(lo[1], hi[1]), ax.set_zlim(0, hi[2])
    ax.set_box_aspect(np.maximum(hi - np.array([lo[0], lo[1], 0.0]), 1e-3))
    ax.set_xlabel("x [m] (b1)"), ax.set_ylabel("y [m] (b2)"), ax.set_zlabel("z [m] (b3)")
    # look at the side of the wheel, from slightly in front of it
    ax.view_init(elev=20, azim=float(np.degrees(kin.heading)) - 60.0)
    name = castor.name or "castor"
    ax.set_title(
        f"{name}: cant {np.degrees(castor.cant):.1f} deg, rake {np.degrees(castor.rake):.1f} deg, "
        f"swivel {np.degrees(swivel):.1f} deg\n"
        f"F_n {normal_force:.4g} N, f_r {rolling_resistance:.3g}: F_t = {float(loads.lateral_force):.4g} N "
        f"(along t), camber {np.degrees(float(loads.camber)):.2f} deg, D {1000 * float(kin.height):.1f} mm high",
        fontsize=10)
    return fig
