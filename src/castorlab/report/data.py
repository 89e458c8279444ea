"""The main job: ``castorlab report``, one self-contained HTML report.

:func:`report_data` computes, from the public API only, the numbers behind
every figure (as tables of columns) and the summary; :func:`write_report`
draws the figures, saves each as PNG and SVG with its CSV, and writes one
HTML file with the figures embedded and the summary table first. The summary
is also written as ``summary.csv`` so that scripts (and the end-to-end test)
can check it against the API.
"""

from __future__ import annotations

import base64
import html
import io
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..castor.cosine import cosine_difference, cosine_lateral_force
from ..castor.design import Castor
from ..errors import DataError
from ..vehicle.model import Vehicle
from ..vehicle.steady import Maneuver, steady_state

__all__ = ["ReportData", "report_data", "write_report", "find_datasets", "push_height_effect", "REPORT_CANTS",
           "PUSH_HEIGHTS"]

REPORT_CANTS = (0.0, 0.05, 0.1, 0.15, 0.2)
#: m: handle heights of the push-height table (a caregiver's hands between hip and chest)
PUSH_HEIGHTS = (0.8, 0.9, 1.0, 1.1, 1.2)
FIGURES = ("fig1_lateral_force_vs_swivel", "fig2_lateral_force_vs_load", "fig3_height_vs_swivel",
           "fig4_bending_moment", "fig5a_design_chart", "fig5b_free_moment_vs_turn_radius", "fig6_trajectories")


@dataclass
class ReportData:
    """Everything the report shows.

    Attributes
    ----------
    summary : list of (str, float, str, str)
        Rows (quantity, value, unit, how it was obtained), in order.
    tables : dict of str to dict of str to ndarray
        Figure name -> the columns behind it.
    runs : dict
        Simulated trajectories for figure 6.
    rig, wheelchair : analysis results or None
        From the datasets given with ``--data``.
    castor, vehicle : Castor, Vehicle
        What the report is about.
    rolling_resistance : float
        f_r used for the model curves.
    """

    summary: list = field(default_factory=list)
    tables: dict = field(default_factory=dict)
    runs: dict = field(default_factory=dict)
    rig: object = None
    wheelchair: object = None
    castor: Castor | None = None
    vehicle: Vehicle | None = None
    rolling_resistance: float = 0.025


def push_height_effect(vehicle: Vehicle, handle: str = "side-bar", heights=PUSH_HEIGHTS, *,
                       castor_index: int = 0) -> dict:
    """How the height of the push changes the castor's load and the design (whole-body balance).

    The handle keeps its x and y; only its height changes. The castor's load at rest is what a
    scale shows; pushed, the push high on the chair pitches it forward onto its castors.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle (scalar fields).
    handle : str, optional
        The handle whose x and y are used (default ``"side-bar"``).
    heights : sequence of float, m, optional
        Handle heights (default :data:`PUSH_HEIGHTS`).
    castor_index : int, optional
        The castor whose load is shown and whose cant is designed (default 0).

    Returns
    -------
    dict of str to ndarray
        ``handle_height`` (m), ``castor_load_at_rest`` and ``castor_load_pushed`` (N),
        ``push_force`` (N, with the vehicle's own cant) and ``zero_moment_cant`` (rad), one
        entry per height.
    """
    from ..vehicle.cant_design import zero_moment_cant
    from ..vehicle.model import Handle

    base = vehicle.handle(handle)
    heights = np.asarray(heights, dtype=float)
    where = Handle(base.name, base.x, base.y, heights)
    rest = steady_state(vehicle, Maneuver(speed=0.0), handle=base).normal_force[..., 2 + castor_index]
    pushed = steady_state(vehicle, Maneuver(), handle=where)
    design = zero_moment_cant(vehicle, handle=where, castor_index=castor_index)
    return {"handle_height": heights, "castor_load_at_rest": np.full(heights.shape, float(rest)),
            "castor_load_pushed": pushed.normal_force[..., 2 + castor_index],
            "push_force": pushed.push_force, "zero_moment_cant": design.cant}


def find_datasets(directory) -> list[Path]:
    """Dataset folders in ``directory``: itself if it has a manifest, else its subfolders that do.

    Returns
    -------
    list of pathlib.Path
    """
    directory = Path(directory)
    if (directory / "manifest.toml").exists():
        return [directory]
    if not directory.is_dir():
        raise DataError(f"{directory}: not a folder")
    found = sorted(p for p in directory.iterdir() if (p / "manifest.toml").exists())
    if not found:
        raise DataError(f"{directory}: no manifest.toml here or in its subfolders")
    return found


def report_data(castor: Castor, vehicle: Vehicle, data=None, *, handle: str = "side-bar", say=None) -> ReportData:
    """Compute the report's figures' data and summary from the API.

    Parameters
    ----------
    castor : Castor
        A single castor design (its cant is swept over :data:`REPORT_CANTS`).
    vehicle : Vehicle
        The vehicle for figures 5 and 6.
    data : path-like, optional
        A dataset folder, or a folder of dataset folders (castor-rig and/or wheelchair).
    handle : str, optional
        The side push handle (default ``"side-bar"``).
    say : callable, optional
        Called with a short message before each step (progress).

    Returns
    -------
    ReportData
    """
    from ..trials.analysis import analyze
    from ..trials.io import read_dataset
    from ..vehicle.cant_design import design_chart, zero_moment_cant
    from ..vehicle.simulate import Caregiver, simulate

    say = say or (lambda message: None)
    if castor.shape != ():
        raise DataError("the report takes one castor design (no arrays)")
    out = ReportData(castor=castor, vehicle=vehicle)
    rows = out.summary
    if data is not None:
        for folder in find_datasets(data):
            say(f"reading and analysing {folder}")
            dataset = read_dataset(folder)
            if dataset.kind == "castor-rig":
                out.rig = analyze(dataset)
            else:
                out.wheelchair = analyze(dataset)
    fr = out.rig.model_rolling_resistance if out.rig is not None else 0.025
    out.rolling_resistance = fr
    cants = np.array(REPORT_CANTS)
    swivel_deg = np.linspace(-180, 180, 361)
    swivel = np.radians(swivel_deg)

    say("figure 1: lateral force against swivel angle, full model and cosine approximation")
    design = castor.replace(cant=cants[:, None])
    full = design.loads(swivel, 1.0, fr).lateral_force
    cosine = cosine_lateral_force(cants[:, None], swivel, 1.0, rake=castor.rake)
    table = {"swivel": swivel}
    for i, cant in enumerate(cants):
        table[f"full_cant_{cant:g}"] = full[i]
        table[f"cosine_cant_{cant:g}"] = cosine[i]
    out.tables["fig1_lateral_force_vs_swivel"] = table
    published = cosine_difference(castor.replace(cant=np.array([0.1, 0.2])), 0.025)
    for cant, printed, peak in zip((0.1, 0.2), ("0.0045", "0.0089"), published.max_difference):
        rows.append((f"published check: max |F_t/F_n full - cosine|, cant {cant:g} rad, f_r 0.025", float(peak),
                     "1", f"cosine_difference (published: {printed})"))
    difference = cosine_difference(castor.replace(cant=cants), fr)
    for cant, peak, rms in zip(cants, difference.max_difference, difference.rms_difference):
        if cant > 0:
            rows.append((f"max |F_t/F_n full - cosine|, cant {cant:g} rad", float(peak), "1",
                         f"cosine_difference, f_r = {fr:.4g} ({'from the data' if out.rig else 'default'})"))
            rows.append((f"RMS (F_t/F_n full - cosine), cant {cant:g} rad", float(rms), "1", "cosine_difference"))

    say("figure 2: lateral force at swivel 0 against normal force")
    loads_axis = np.linspace(10.0, 100.0, 91)
    table = {"normal_force": loads_axis}
    for cant in cants:
        table[f"model_cant_{cant:g}"] = np.full(loads_axis.shape,
                                                float(castor.replace(cant=cant).loads(0.0, 1.0, fr).lateral_force))
        if out.rig is not None and math.isfinite(out.rig.castor_weight):
            table[f"model_with_castor_weight_cant_{cant:g}"] = table[f"model_cant_{cant:g}"] * \
                (loads_axis + out.rig.castor_weight) / loads_axis
    out.tables["fig2_lateral_force_vs_load"] = table

    say("figure 3: height of the mount point against swivel angle")
    heights = design.kinematics(swivel).height
    ranges = castor.replace(cant=cants).height_range()
    table = {"swivel": swivel}
    for i, cant in enumerate(cants):
        table[f"height_cant_{cant:g}"] = heights[i]
    out.tables["fig3_height_vs_swivel"] = table
    out.tables["fig3_neutral"] = {"cant": cants, "neutral_swivel": ranges.neutral_swivel,
                                  "min_height": ranges.min_height, "peak_to_peak": ranges.peak_to_peak}
    reference = int(np.argmin(np.abs(cants - 0.1)))
    rows.append(("height change of D over a turn, cant 0.1 rad", float(ranges.peak_to_peak[reference]), "m",
                 "height_range (published: about 10 mm)"))
    rows.append(("neutral (lowest-D) swivel angle, cant 0.1 rad", float(ranges.neutral_swivel[reference]), "rad",
                 "height_range"))

    say("figure 4: swivel-bearing bending moment against swivel angle")
    bending = design.loads(swivel, 1.0, fr).swivel_bending_moment
    table = {"swivel": swivel}
    for i, cant in enumerate(cants):
        table[f"bending_per_newton_cant_{cant:g}"] = bending[i]
        rows.append((f"max swivel bending moment per N, cant {cant:g} rad", float(bending[i].max()), "m",
                     "Loads.swivel_bending_moment / F_n over the swivel circle"))
    out.tables["fig4_bending_moment"] = table

    say("figure 5: design chart and free moment in turns")
    chart = design_chart(vehicle, np.linspace(0.05, 0.6, 50), np.linspace(0.05, 0.5, 10), handle=handle,
                         on_undefined="nan")
    table = {"offset": chart.offset}
    for fraction, cant_row in zip(chart.load_fraction, chart.cant):
        table[f"cant_load_fraction_{fraction:.2f}"] = cant_row
    out.tables["fig5a_design_chart"] = table
    designed = zero_moment_cant(vehicle, handle=handle)
    cant_star = float(designed.cant)
    vertical = vehicle.with_castor(0, cant=0.0, rake=0.0)
    canted = vehicle.with_castor(0, cant=cant_star)
    straight_vertical = steady_state(vertical, Maneuver(), handle=handle)
    rows.append((f"cant for zero free moment, {vehicle.name or 'vehicle'} at {handle}", cant_star, "rad",
                 "zero_moment_cant (straight, 0.83 m/s)"))
    rows.append(("push force in straight motion", float(designed.push_force), "N", "steady_state"))
    rows.append(("free moment needed with a vertical axis", float(straight_vertical.free_moment), "N m",
                 "steady_state (+ counter-clockwise)"))
    for grade in (0.02, -0.02):
        state = steady_state(canted, Maneuver(grade=grade), handle=handle)
        rows.append((f"free moment with the designed cant on a {100 * grade:+.0f} % grade",
                     float(state.free_moment), "N m", "steady_state: slopes break the balance"))
    radii = np.geomspace(1.0, 50.0, 40)
    table = {"turn_radius": radii}
    for label, chair in (("vertical", vertical), ("designed", canted)):
        table[f"{label}_left"] = steady_state(chair, Maneuver(turn_radius=radii), handle=handle).free_moment
        table[f"{label}_right"] = steady_state(chair, Maneuver(turn_radius=-radii), handle=handle).free_moment
    out.tables["fig5b_free_moment_vs_turn_radius"] = table

    from ..vehicle.stability import linearize

    for label, chair in (("vertical axis", vertical), ("designed cant", canted)):
        rows.append((f"largest eigenvalue real part of straight running at 0.83 m/s, {label}",
                     float(linearize(chair, Maneuver(speed=0.83), handle=handle).eigenvalues.real.max()), "1/s",
                     "linearize (negative: stable)"))

    say("push height: the castor's load at rest and pushed, and the design")
    effect = push_height_effect(vehicle, handle)
    out.tables["push_height_effect"] = effect
    middle = int(np.argmin(np.abs(effect["handle_height"] - float(vehicle.handle(handle).z))))
    rows.append(("castor load at rest", float(effect["castor_load_at_rest"][0]), "N",
                 "steady_state at 0 m/s (what a scale shows)"))
    rows.append((f"castor load pushed at {handle} ({effect['handle_height'][middle]:g} m up)",
                 float(effect["castor_load_pushed"][middle]), "N", "steady_state, whole-body balance"))
    for i in (0, -1):
        rows.append((f"cant for zero free moment, push {effect['handle_height'][i]:g} m up",
                     float(effect["zero_moment_cant"][i]), "rad", "zero_moment_cant (push-height table)"))
    from ..vehicle.tipping import tipping_limits

    limits = tipping_limits(canted, handle=handle)
    for label, name, unit in (("grade", "grade", "rad"), ("push force", "push_force", "N")):
        for side, end in ((0, "lowest"), (1, "highest")):
            wheel = int(getattr(limits, f"{name}_wheel")[side])
            rows.append((f"tipping: {end} {label} before a wheel lifts off, designed cant"
                         f" ({limits.wheels[wheel] if wheel >= 0 else 'none'})",
                         float(getattr(limits, name)[side]), unit, "tipping_limits (straight, at the handle)"))

    say("figure 6: simulated pushing from the side (4 runs of 60 s)")
    push = float(steady_state(canted, Maneuver(), handle=handle).push_force)
    constant = Caregiver(push="constant", force=push)
    holding = Caregiver(heading_gain=20.0, heading_damping=10.0)
    for label, chair in (("vertical axis", vertical), (f"cant {cant_star:.3f} rad", canted)):
        out.runs[f"{label}, no correction"] = simulate(chair, handle=handle, caregiver=constant, duration=60.0,
                                                       initial_speed=0.83, initial_swivel=[0.0] * len(chair.castors))
        out.runs[f"{label}, caregiver holds heading"] = simulate(chair, handle=handle, caregiver=holding,
                                                                duration=60.0)
    table = {"time": next(iter(out.runs.values())).time}
    for index, (label, run) in enumerate(out.runs.items()):
        for key in ("x", "y", "heading", "free_moment"):
            table[f"run{index + 1}_{key}"] = getattr(run, key)
    out.tables["fig6_trajectories"] = table
    out.tables["fig6_runs"] = {"run": np.array([f"run{i + 1}" for i in range(len(out.runs))], dtype=object),
                               "label": np.array(list(out.runs), dtype=object)}
    labels = list(out.runs)
    rows.append(("heading change in 60 s, vertical axis, constant side push", float(out.runs[labels[0]].heading[-1]),
                 "rad", "simulate, started at speed with the castor trailing"))
    rows.append(("heading change in 60 s, designed cant, constant side push", float(out.runs[labels[2]].heading[-1]),
                 "rad", "simulate, started at speed with the castor trailing"))
    for label in (labels[1], labels[3]):
        rows.append((f"RMS free moment after 20 s, {label}", out.runs[label].effort(20.0).rms_free_moment, "N m",
                     "simulate from rest, PD heading hold"))

    if out.rig is not None:
        rig = out.rig
        rows.append(("castor weight missed by the sensor (estimate)", rig.castor_weight, "N", "analyze_rig"))
        rows.append(("rolling-resistance coefficient used for the model", fr, "1",
                     "weight-corrected mean at the largest load"))
        rows.append(("regression of f_r on cant: slope", rig.regression["slope"], "1/rad", "scipy.stats.linregress"))
        rows.append(("regression of f_r on cant: p-value", rig.regression["pvalue"], "1", "scipy.stats.linregress"))
        worst = int(np.argmax(rig.rmse_by_condition["rmse"]))
        rows.append((f"largest RMSE of F_t/F_n against the model (cant {rig.rmse_by_condition['cant'][worst]:g}, "
                     f"{rig.rmse_by_condition['nominal_normal_force'][worst]:g} N)",
                     float(rig.rmse_by_condition["rmse"][worst]), "1", "analyze_rig"))
    if out.wheelchair is not None:
        test = out.wheelchair.pull_force_test
        a, b = out.wheelchair.conditions
        rows.append((f"pull force, {a}", test["mean_0"], "N", "analyze_wheelchair (projected on travel)"))
        rows.append((f"pull force, {b}", test["mean_1"], "N", "analyze_wheelchair"))
        rows.append((f"t-test of the pull force, {a} vs {b}: t", test["t"], "1", "scipy.stats.ttest_ind, 1-s windows"))
        rows.append((f"t-test of the pull force, {a} vs {b}: p", test["p"], "1", "scipy.stats.ttest_ind"))
        normal = out.wheelchair.castor_normal_force_test
        rows.append(("t-test of the castor normal force: p", normal["p"], "1", "scipy.stats.ttest_ind"))
    return out


# ---------------------------------------------------------------------- drawing and writing
def _figures(data: ReportData) -> dict:
    from .plots import (plot_conditions, plot_curves, plot_design_chart, plot_free_moment_vs_radius,
                          plot_trajectories)
    from ..vehicle.cant_design import DesignChart

    cants = REPORT_CANTS
    colors = ["tab:gray", "tab:blue", "tab:green", "tab:orange", "tab:red"]
    figures = {}
    t1 = data.tables["fig1_lateral_force_vs_swivel"]
    curves, styles = {}, {}
    for cant, color in zip(cants, colors):
        curves[f"full, cant {cant:g}"] = t1[f"full_cant_{cant:g}"]
        curves[f"cosine, cant {cant:g}"] = t1[f"cosine_cant_{cant:g}"]
        styles[f"full, cant {cant:g}"] = dict(color=color)
        styles[f"cosine, cant {cant:g}"] = dict(color=color, linestyle="--", linewidth=1)
    peaks = [(name.split(",")[1].strip(), value) for name, value, _u, _h in data.summary if name.startswith("max |")]
    rms = [value for name, value, _u, _h in data.summary if name.startswith("RMS (F_t")]
    note = "full - cosine:   max     RMS\n" + "\n".join(f"{label:>15}  {peak:.4f}  {r:.4f}"
                                                     for (label, peak), r in zip(peaks, rms))
    points = None
    if data.rig is not None:
        trials = data.rig.trials
        pick = np.isclose(trials["cant"], 0.1) & np.isclose(trials["nominal_normal_force"], 60.3)
        if pick.any():
            points = {"measured, cant 0.1, 60.3 N": (np.degrees(trials["swivel"][pick]),
                                                     trials["normalized_lateral_force"][pick],
                                                     trials["normalized_lateral_force_std"][pick])}
            styles["measured, cant 0.1, 60.3 N"] = dict(color="black")
    figures["fig1_lateral_force_vs_swivel"] = plot_curves(
        np.degrees(t1["swivel"]), curves, styles=styles, points=points, note=note, xlabel="swivel angle [deg]",
        ylabel="F_t / F_n", title=f"Normalized lateral force, full model (solid) and cosine approximation "
                                  f"(dashed), f_r = {data.rolling_resistance:.4f}")
    t2 = data.tables["fig2_lateral_force_vs_load"]
    curves, styles, points = {}, {}, {}
    for cant, color in zip(cants, colors):
        curves[f"model, cant {cant:g}"] = t2[f"model_cant_{cant:g}"]
        styles[f"model, cant {cant:g}"] = dict(color=color)
        if f"model_with_castor_weight_cant_{cant:g}" in t2:
            curves[f"with castor weight, cant {cant:g}"] = t2[f"model_with_castor_weight_cant_{cant:g}"]
            styles[f"with castor weight, cant {cant:g}"] = dict(color=color, linestyle=":")
        if data.rig is not None:
            trials = data.rig.trials
            pick = np.isclose(trials["cant"], cant) & np.isclose(trials["swivel"], 0.0)
            if pick.any():
                points[f"measured, cant {cant:g}"] = (trials["normal_force"][pick],
                                                      trials["normalized_lateral_force"][pick],
                                                      trials["normalized_lateral_force_std"][pick])
                styles[f"measured, cant {cant:g}"] = dict(color=color)
    figures["fig2_lateral_force_vs_load"] = plot_curves(
        t2["normal_force"], curves, styles=styles, points=points or None, xlabel="normal force (as measured) [N]",
        ylabel="F_t / F_n at swivel 0", title="Normalized lateral force against load")
    t3 = data.tables["fig3_height_vs_swivel"]
    neutral = data.tables["fig3_neutral"]
    curves = {f"cant {c:g}": 1000 * t3[f"height_cant_{c:g}"] for c in cants}
    styles = {f"cant {c:g}": dict(color=col) for c, col in zip(cants, colors)}
    points = {"neutral (lowest D)": (np.degrees(neutral["neutral_swivel"]), 1000 * neutral["min_height"],
                                     np.zeros(len(cants)))}
    styles["neutral (lowest D)"] = dict(color="black")
    figures["fig3_height_vs_swivel"] = plot_curves(
        np.degrees(t3["swivel"]), curves, styles=styles, points=points, xlabel="swivel angle [deg]",
        ylabel="height of D [mm]", title="Height of the mount point over a turn of the fork")
    t4 = data.tables["fig4_bending_moment"]
    figures["fig4_bending_moment"] = plot_curves(
        np.degrees(t4["swivel"]), {f"cant {c:g}": 1000 * t4[f"bending_per_newton_cant_{c:g}"] for c in cants},
        styles={f"cant {c:g}": dict(color=col) for c, col in zip(cants, colors)}, xlabel="swivel angle [deg]",
        ylabel="swivel bending moment per newton [mm]", title="Swivel-bearing bending moment per N of normal force")
    t5 = data.tables["fig5a_design_chart"]
    fractions = [float(k.rsplit("_", 1)[1]) for k in t5 if k.startswith("cant_")]
    cant = np.array([t5[k] for k in t5 if k.startswith("cant_")])
    chart = DesignChart(offset=t5["offset"], load_fraction=np.array(fractions), cant=cant,
                        undefined=~np.isfinite(cant), castor_index=(0,))
    figures["fig5a_design_chart"] = plot_design_chart(chart)
    t5b = data.tables["fig5b_free_moment_vs_turn_radius"]
    figures["fig5b_free_moment_vs_turn_radius"] = plot_free_moment_vs_radius(
        t5b["turn_radius"], {"vertical axis": (t5b["vertical_left"], t5b["vertical_right"]),
                             "designed cant": (t5b["designed_left"], t5b["designed_right"])})
    figures["fig6_trajectories"] = plot_trajectories(data.runs)
    if data.wheelchair is not None:
        w = data.wheelchair
        test = w.pull_force_test
        figures["fig7_wheelchair_pull_force"] = plot_conditions(
            {c: w.trials["pull_force"][w.trials["condition"] == c] for c in w.conditions},
            ylabel="pull force along the direction of travel [N]", title="Wheelchair trials: pull force per trial",
            note=f"t = {test['t']:.3g}, p = {test['p']:.3g} (1-s windows)")
        data.tables["fig7_wheelchair_pull_force"] = {k: np.asarray(v) for k, v in w.trials.items()}
    return figures


def _csv(path: Path, table: dict) -> None:
    names = list(table)
    columns = [np.asarray(table[n]) for n in names]
    with path.open("w") as stream:
        stream.write(",".join(names) + "\n")
        for row in zip(*columns):
            stream.write(",".join(repr(float(v)) if not isinstance(v, str) else f'"{v}"' for v in
                                  (x.item() if hasattr(x, "item") else x for x in row)) + "\n")


def write_report(data: ReportData, out, *, say=None) -> Path:
    """Draw the figures and write ``report.html``, the PNG/SVG figures and their CSVs into ``out``.

    Parameters
    ----------
    data : ReportData
        From :func:`report_data`.
    out : path-like
        Output folder (created).
    say : callable, optional
        Progress messages.

    Returns
    -------
    pathlib.Path
        The HTML file.
    """
    say = say or (lambda message: None)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    say("drawing the figures")
    figures = _figures(data)
    embedded = {}
    for name, figure in figures.items():
        say(f"saving {name} (PNG, SVG, CSV)")
        buffer = io.BytesIO()
        figure.savefig(buffer, format="png", dpi=110)
        (out / f"{name}.png").write_bytes(buffer.getvalue())
        figure.savefig(out / f"{name}.svg")
        embedded[name] = base64.b64encode(buffer.getvalue()).decode("ascii")
    for name, table in data.tables.items():
        _csv(out / f"{name}.csv", table)
    with (out / "summary.csv").open("w") as stream:
        stream.write("quantity,value,unit,how\n")
        for quantity, value, unit, how in data.summary:
            stream.write(f'"{quantity}",{value!r},"{unit}","{how}"\n')
    page = _html(data, embedded)
    path = out / "report.html"
    path.write_text(page)
    return path


_CAPTIONS = {
    "fig1_lateral_force_vs_swivel": "Normalized lateral force F_t/F_n against swivel angle for cant 0 to 0.2 rad: "
                                    "the full model (solid) and the cosine approximation (dashed).",
    "fig2_lateral_force_vs_load": "Normalized lateral force at swivel 0 against normal force. The massless model is "
                                  "flat; the castor's own weight (missed by a sensor above it) makes measured values "
                                  "rise at small loads.",
    "fig3_height_vs_swivel": "Height of the mount point D over a full turn of the fork; dots mark the neutral "
                             "(lowest-D) orientation the castor takes at rest.",
    "fig4_bending_moment": "Swivel-bearing bending moment per newton of normal force against swivel angle.",
    "fig5a_design_chart": "Design chart: the cant that zeroes the caregiver's free moment in straight motion, "
                          "against push-bar offset, for several castor load fractions.",
    "fig5b_free_moment_vs_turn_radius": "Free moment the caregiver must add in steady turns, vertical axis against "
                                        "the designed cant (left turns solid, right turns dashed).",
    "fig6_trajectories": "Simulated pushing from the side bar: without correction the vertical axis veers into "
                         "circles and the designed cant runs straight; a heading-holding caregiver needs a "
                         "constant twist with the vertical axis and almost none with the cant (after the start).",
    "fig7_wheelchair_pull_force": "Wheelchair trials: pull force along the direction of travel, per trial.",
}


def _format(value: float) -> str:
    if isinstance(value, float) and not math.isfinite(value):
        return "n/a"
    return f"{value:.4g}"


def _html(data: ReportData, embedded: dict) -> str:
    from .. import __version__

    castor, vehicle = data.castor, data.vehicle
    rows = "\n".join(f"<tr><td>{html.escape(q)}</td><td class='num' data-value='{v!r}'>{_format(v)}</td>"
                     f"<td>{html.escape(u)}</td><td class='how'>{html.escape(h)}</td></tr>"
                     for q, v, u, h in data.summary)
    figures = "\n".join(
        f"<figure id='{name}'><img alt='{name}' src='data:image/png;base64,{png}'/>"
        f"<figcaption><b>{name}</b>: {html.escape(_CAPTIONS.get(name, ''))} "
        f"<a href='{name}.svg'>SVG</a> · <a href='{name}.csv'>data (CSV)</a></figcaption></figure>"
        for name, png in embedded.items())
    notes = ""
    for analysis in (data.rig, data.wheelchair):
        if analysis is not None and analysis.notes:
            notes += "".join(f"<li>{html.escape(n)}</li>" for n in analysis.notes)
    notes = f"<h2>Notes from the data</h2><ul>{notes}</ul>" if notes else ""
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>castorlab report</title>
<style>
body {{ font-family: system-ui, sans-serif; max-width: 1100px; margin: 2em auto; color: #222; }}
table {{ border-collapse: collapse; width: 100%; font-size: 0.9em; }}
td, th {{ border-bottom: 1px solid #ddd; padding: 4px 8px; text-align: left; }}
td.num {{ text-align: right; font-family: monospace; }} td.how {{ color: #666; font-size: 0.85em; }}
figure {{ margin: 2em 0; }} img {{ max-width: 100%; }} figcaption {{ font-size: 0.9em; color: #444; }}
</style></head><body>
<h1>castorlab report</h1>
<p>castor: <code>{html.escape(repr(castor))}</code><br>vehicle: <code>{html.escape(vehicle.name or 'custom')}</code>
· castorlab {__version__} · SI units, angles in rad. Model: the quasi-static slanted-castor model of the spec
(massless castor, no lateral slip, frictionless swivel).</p>
<h2>Summary</h2>
<table id="summary"><tr><th>quantity</th><th>value</th><th>unit</th><th>how</th></tr>
{rows}
</table>
{notes}
<h2>Figures</h2>
{figures}
</body></html>
"""
