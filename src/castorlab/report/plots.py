"""Every picture castorlab draws, as Matplotlib drawing primitives (imported only when drawing).

Each function returns a :class:`matplotlib.figure.Figure` (no pyplot state); the report's figures
(:mod:`castorlab.report.figures`), ``castorlab draw``, ``design --chart`` and ``simulate --plot`` use them.
:func:`draw_castor` shows one design at one swivel angle in the vehicle frame:
the swivel axis w through the mount point D, the fork, the wheel, the unit
vectors s, l, t, n and the contact force on the castor at C, so a user can
check that the numbers mean what they think.
"""

from __future__ import annotations

import numpy as np

from ..castor.design import Castor
from ..errors import MissingDependencyError, ParameterError

__all__ = ["draw_castor", "require_matplotlib", "plot_curves", "plot_conditions", "plot_design_chart",
           "plot_free_moment_vs_radius", "plot_trajectories", "plot_shimmy_chart", "plot_towed_run"]


def require_matplotlib():
    """Import Matplotlib's Figure class, or raise a clear error naming the install step.

    Matplotlib is set to its non-interactive Agg backend unless one is chosen already.

    Returns
    -------
    type
        :class:`matplotlib.figure.Figure`.
    """
    try:
        import matplotlib
        matplotlib.use("Agg", force=False)
        from matplotlib.figure import Figure
    except ImportError:
        raise MissingDependencyError("matplotlib", "plot", "drawing figures") from None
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
        raise ParameterError(f"draw_castor draws one design; this Castor has shape {castor.shape}")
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


def _figure(size=(7.5, 5)):
    Figure = require_matplotlib()
    return Figure(figsize=size, layout="constrained")


def plot_design_chart(chart, *, figure=None):
    """Required cant against push-bar offset, one line per castor load fraction.

    Parameters
    ----------
    chart : castorlab.vehicle.cant_design.DesignChart
        From :func:`castorlab.vehicle.cant_design.design_chart`.
    figure : matplotlib.figure.Figure, optional
        Draw into this figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = figure or _figure()
    ax = fig.add_subplot()
    for fraction, cant in zip(chart.load_fraction, chart.cant):
        ax.plot(100 * chart.offset, cant, label=f"castor carries {100 * fraction:.0f} %")
    ax.set_xlabel("push-bar offset to the right of the centerline [cm]")
    ax.set_ylabel("cant for zero free moment [rad]")
    ax.set_title("Design chart: cant that lets the chair be pushed straight from the side")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    return fig


def plot_free_moment_vs_radius(radii, curves: dict, *, figure=None):
    """Free moment the caregiver must add against turn radius, for several designs.

    Parameters
    ----------
    radii : array_like, m
        Positive turn radii; left turns are drawn at +R, right turns at -R.
    curves : dict of str to (ndarray, ndarray)
        Label -> (free moment in left turns, free moment in right turns), N m.
    figure : matplotlib.figure.Figure, optional
        Draw into this figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = figure or _figure()
    ax = fig.add_subplot()
    radii = np.asarray(radii)
    for (label, (left, right)), color in zip(curves.items(), ("tab:gray", "tab:red", "tab:blue", "tab:green")):
        ax.plot(radii, left, color=color, label=f"{label}, left turns")
        ax.plot(radii, right, color=color, linestyle="--", label=f"{label}, right turns")
    ax.axhline(0.0, color="black", linewidth=0.8)
    ax.set_xscale("log")
    ax.set_xlabel("turn radius [m]")
    ax.set_ylabel("free moment needed [N m] (+ counter-clockwise)")
    ax.set_title("Free moment in steady turns, pushed at the side bar")
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    return fig


def plot_trajectories(runs: dict, *, figure=None):
    """Paths, headings and free moments of simulated runs.

    Parameters
    ----------
    runs : dict of str to castorlab.vehicle.simulate.Trajectory
        Label -> trajectory.
    figure : matplotlib.figure.Figure, optional
        Draw into this figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = figure or _figure((11, 4.2))
    path, heading, moment = fig.subplots(1, 3)
    for label, run in runs.items():
        path.plot(run.x, run.y, label=label)
        heading.plot(run.time, np.degrees(run.heading), label=label)
        moment.plot(run.time, run.free_moment, label=label)
    path.set_aspect("equal", adjustable="datalim")
    path.set_xlabel("x [m]"), path.set_ylabel("y [m]"), path.set_title("path of the rear-axle midpoint")
    heading.set_xlabel("time [s]"), heading.set_ylabel("heading [deg]"), heading.set_title("heading")
    moment.set_xlabel("time [s]"), moment.set_ylabel("free moment [N m]"), moment.set_title("caregiver's free moment")
    for ax in (path, heading, moment):
        ax.grid(alpha=0.3)
    path.legend(fontsize=8)
    return fig


def plot_curves(x, curves: dict, *, xlabel: str, ylabel: str, title: str, styles: dict | None = None,
                points: dict | None = None, note: str | None = None, figure=None):
    """A general line plot of named curves, with optional measured points (mean and spread).

    Parameters
    ----------
    x : array_like
        Shared abscissa of the curves, in the unit named by ``xlabel``.
    curves : dict of str to array_like
        Label -> ordinate, in the unit named by ``ylabel``.
    xlabel, ylabel, title : str
        Axis labels and title.
    styles : dict of str to dict, optional
        Label -> keyword arguments for ``Axes.plot`` (color, linestyle, ...).
    points : dict of str to (x, y, spread), optional
        Label -> measured points drawn with error bars.
    note : str, optional
        Text in the corner (e.g. the max and RMS difference).
    figure : matplotlib.figure.Figure, optional
        Draw into this figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = figure or _figure((9.5, 5))
    ax = fig.add_subplot()
    styles = styles or {}
    for label, y in curves.items():
        ax.plot(x, y, label=label, **styles.get(label, {}))
    for label, (px, py, spread) in (points or {}).items():
        ax.errorbar(px, py, yerr=spread, fmt="o", markersize=4, capsize=3, label=label,
                    **{k: v for k, v in styles.get(label, {}).items() if k == "color"})
    if note:
        ax.text(0.01, 0.99, note, transform=ax.transAxes, fontsize=7.5, family="monospace", va="top",
                bbox=dict(facecolor="white", alpha=0.85, edgecolor="0.8"))
    ax.set_xlabel(xlabel), ax.set_ylabel(ylabel), ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7.5, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return fig


def plot_conditions(values: dict, *, ylabel: str, title: str, note: str | None = None, figure=None):
    """Per-trial values of two or more conditions as points with the condition means.

    Parameters
    ----------
    values : dict of str to array_like
        Condition -> per-trial values, in the unit named by ``ylabel``.
    ylabel, title : str
        Axis label and title.
    note : str, optional
        Text under the title (e.g. the t-test).
    figure : matplotlib.figure.Figure, optional
        Draw into this figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = figure or _figure((6, 4.5))
    ax = fig.add_subplot()
    for i, (condition, data) in enumerate(values.items()):
        data = np.asarray(data, dtype=float)
        ax.scatter(np.full(data.shape, i) + np.linspace(-0.08, 0.08, data.size), data, zorder=3)
        ax.hlines(data.mean(), i - 0.25, i + 0.25, color="black")
    ax.set_xticks(range(len(values)), list(values))
    ax.set_ylabel(ylabel), ax.set_title(title + (f"\n{note}" if note else ""), fontsize=10)
    ax.grid(alpha=0.3, axis="y")
    return fig


def plot_shimmy_chart(chart, *, design_trail=None, figure=None):
    """Stability chart of the towed castor: trail against speed, colored by the largest real part.

    Parameters
    ----------
    chart : castorlab.castor.shimmy.ShimmyChart
        From :func:`castorlab.castor.shimmy.shimmy_chart`.
    design_trail : float, m, optional
        Marks this trail (the design's) with a line.
    figure : matplotlib.figure.Figure, optional
        Draw into this figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = figure or _figure((7.5, 5))
    ax = fig.add_subplot()
    values = np.asarray(chart.max_real)
    from matplotlib.colors import TwoSlopeNorm

    # a diverging scale centered on the boundary, each side to its own extreme: blue stable, red shimmy
    low, high = float(np.nanmin(values)), float(np.nanmax(values))
    norm = TwoSlopeNorm(0.0, vmin=min(low, -1e-9), vmax=max(high, 1e-9))
    mesh = ax.pcolormesh(chart.speed, chart.trail * 1e3, values, cmap="RdBu_r", norm=norm, shading="nearest")
    if np.nanmin(values) < 0 < np.nanmax(values):
        ax.contour(chart.speed, chart.trail * 1e3, values, levels=[0.0], colors="black", linewidths=1.5)
    if design_trail is not None:
        ax.axhline(design_trail * 1e3, color="0.2", linestyle="--", linewidth=1)
        ax.annotate("this castor's trail", (chart.speed[0], design_trail * 1e3), xytext=(4, 4),
                    textcoords="offset points", fontsize=8)
    # ticks on both sides of zero: the two slopes differ, so the default ticks can leave one side bare
    ticks = np.unique(np.r_[np.linspace(norm.vmin, 0.0, 4), np.linspace(0.0, norm.vmax, 4)])
    bar = fig.colorbar(mesh, ax=ax, ticks=ticks, label="largest real part of the eigenvalues [1/s] (> 0: shimmy)")
    bar.ax.set_yticklabels([f"{v:.3g}" for v in ticks])
    ax.set_xlabel("speed [m/s]"), ax.set_ylabel("trail [mm]")
    ax.set_title("Where the towed castor shimmies (black line: the stability boundary)", fontsize=10)
    return fig


def plot_towed_run(run, *, speed: float, figure=None):
    """Swivel angle and tire force of a simulated towed-castor run after a kick.

    Parameters
    ----------
    run : castorlab.castor.shimmy.TowedCastorRun
        From :func:`castorlab.castor.shimmy.simulate_towed_castor`.
    speed : float, m/s
        Towing speed, for the title.
    figure : matplotlib.figure.Figure, optional
        Draw into this figure.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = figure or _figure((8, 5))
    top, bottom = fig.subplots(2, 1, sharex=True)
    top.plot(run.time, np.degrees(run.swivel - run.steady_swivel), color="C0")
    top.set_ylabel("swivel from steady [deg]")
    top.set_title(f"Towed castor at {speed:.3g} m/s after a kick", fontsize=10)
    bottom.plot(run.time, run.lateral_force, color="C3")
    bottom.set_ylabel("tire lateral force [N]"), bottom.set_xlabel("time [s]")
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
    return fig
