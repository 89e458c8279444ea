"""Analysis of castor-rig and wheelchair trials (spec sections 4 and 7).

Castor rig: the sensor's force and moment are brought into the vehicle frame
about D, projected on the model's t, l and n at the trial's swivel angle, and
averaged over the steady window. From these: the normalized lateral force
against the full model (RMSE per condition), the rolling-resistance
coefficient per cant at the largest load and its linear regression on cant
(:func:`scipy.stats.linregress`), and an estimate of the castor's weight that
the sensor misses (the published low-load deviation).

Wheelchair trials: the rope force projected on the direction of travel (from
the rope and handle markers), and a two-sample t-test between two conditions
(:func:`scipy.stats.ttest_ind`) on one-second window means, for that force
and for the castor normal force.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from .._results import ResultMixin
from ..constants import GRAVITY
from ..errors import DataError
from .io import Dataset

__all__ = [
    "steady_window",
    "RigAnalysis",
    "WheelchairAnalysis",
    "analyze_rig",
    "analyze_wheelchair",
    "analyze",
    "rig_trial_forces",
    "projected_pull_force",
    "WeightDeviation",
    "castor_weight_deviation",
]


@dataclass(frozen=True, repr=False)
class WeightDeviation(ResultMixin):
    """What the castor's weight does to a rig's normalized lateral force.

    A sensor above the fork reads the load through the mount, ``F_s = F_n - W``; the ground
    carries ``F_n``. The measured normalized force is ``F_t / F_s`` with ``F_t`` the ground's
    lateral force with the weight's moment about the swivel axis balanced
    (:func:`castorlab.castor.weight.weight_loads`); the massless model at the sensor's load gives
    ``F_t,0(F_s) / F_s``.

    Attributes
    ----------
    deviation : ndarray
        Dimensionless: measured minus massless model, with the weight where the castor's mass
        properties put it.
    on_axis_deviation : ndarray
        Dimensionless: the same with the whole weight on the swivel axis (no moment about it): the
        most a weight that the sensor misses can explain, ``~ cant W / F_s``.
    weight : ndarray, N
        The castor's weight W.
    lateral_force : ndarray, N
        The ground's lateral force with the weight.
    model_normalized_lateral_force : ndarray
        Dimensionless: the massless model at the sensor's load.
    """

    deviation: np.ndarray
    on_axis_deviation: np.ndarray
    weight: np.ndarray
    lateral_force: np.ndarray
    model_normalized_lateral_force: np.ndarray


def castor_weight_deviation(castor, swivel, sensor_normal_force, rolling_resistance=0.0) -> WeightDeviation:
    """How far the castor's own weight moves a rig's measured normalized lateral force from the massless model.

    Parameters
    ----------
    castor : Castor
        The design with its mass properties (``castor.mass``; e.g.
        ``Castor.preset("reference-treadmill", with_mass=True)``).
    swivel : float or array_like, rad
        Swivel angle of the trial.
    sensor_normal_force : float or array_like, N
        The normal force as the sensor reads it (> 0): the ground's normal force less the weight.
    rolling_resistance : float or array_like, optional
        Rolling-resistance coefficient (of the ground's normal force).

    Returns
    -------
    WeightDeviation
    """
    from ..castor.weight import weight_loads
    from ..validation import check_array

    fs = check_array("sensor_normal_force", sensor_normal_force, "positive", "force")
    weight = castor.mass.total_mass * GRAVITY
    ground = fs + weight
    with_weight = weight_loads(castor, swivel, ground, rolling_resistance)
    model = castor.loads(swivel, fs, rolling_resistance).lateral_force / fs
    return WeightDeviation(
        deviation=with_weight.lateral_force / fs - model,
        on_axis_deviation=with_weight.massless_lateral_force / fs - model,
        weight=with_weight.weight,
        lateral_force=with_weight.lateral_force,
        model_normalized_lateral_force=model,
    )


def steady_window(time, signal, *, window: float = 0.5, tolerance: float = 3.0, settle: int = 3) -> int:
    """Index of the first sample of the steady part of ``signal``.

    The signal is averaged over windows of ``window`` seconds; the reference
    is the median of the second half and the noise its median absolute
    deviation. The steady part starts at the first window that, with the
    ``settle`` windows after it, lies within ``tolerance`` standard errors
    (plus 1 % of the reference) of the reference: the usual settling-time rule,
    so a lone noisy window late in the record does not move the start.

    Parameters
    ----------
    time : ndarray, s
        Increasing sample times.
    signal : ndarray
        One channel (e.g. the lateral force), any unit.
    window : float, s
        Averaging window.
    tolerance : float
        Allowed deviation of a window mean, in standard errors (a count, dimensionless).
    settle : int
        Number of following windows that must stay inside too.

    Returns
    -------
    int
        Start index of the steady window.
    """
    time, signal = np.asarray(time, dtype=float), np.asarray(signal, dtype=float)
    rate = 1.0 / float(np.median(np.diff(time)))
    size = max(int(round(window * rate)), 2)
    count = len(signal) // size
    if count < 4:
        raise DataError(f"the record is too short ({len(signal)} samples) for a steady window of {window} s")
    means = signal[: count * size].reshape(count, size).mean(axis=1)
    half = signal[len(signal) // 2 :]
    reference = float(np.median(half))
    noise = 1.4826 * float(np.median(np.abs(half - reference)))
    limit = tolerance * noise / np.sqrt(size) + 0.01 * abs(reference)
    inside = np.abs(means - reference) <= limit
    for first in range(count):
        if inside[first : first + settle + 1].all():
            return first * size
    raise DataError(
        f"the signal does not settle: no {settle + 1} consecutive {window} s windows stay near "
        f"its final value {reference:.4g}"
    )


def rig_trial_forces(dataset: Dataset, trial) -> dict:
    """Lateral, longitudinal and normal force of one rig trial, per sample.

    The sensor reading is rotated into the vehicle frame; the force on the
    vehicle is projected on the model's t, l and n at the trial's cant, rake
    and swivel.

    Parameters
    ----------
    dataset : Dataset
        A castor-rig dataset (its castor design).
    trial : Trial
        One of its trials (sensor transform, cant, rake and swivel in ``meta``).

    Returns
    -------
    dict
        ``lateral_force``, ``longitudinal_force``, ``normal_force`` (as the sensor sees
        it), N, and ``moment_z`` (about D), N m: arrays per sample; ``castor``: the
        trial's :class:`~castorlab.castor.design.Castor`.
    """
    assert dataset.castor is not None, "a castor-rig dataset has its castor"
    rotation, offset = trial.meta["rotation"], trial.meta["offset"]
    d = trial.data
    force = np.column_stack([d["Fx"], d["Fy"], d["Fz"]]) @ rotation.T
    moment = np.column_stack([d["Mx"], d["My"], d["Mz"]]) @ rotation.T + np.cross(offset, force)
    castor = dataset.castor.replace(cant=trial.meta["cant"], rake=trial.meta.get("rake", dataset.castor.rake))
    kin = castor.kinematics(trial.meta["swivel"])
    return {
        "lateral_force": force @ kin.t,
        "longitudinal_force": force @ kin.l,
        "normal_force": force @ kin.n,
        "moment_z": moment[:, 2],
        "castor": castor,
    }


@dataclass(frozen=True, repr=False)
class RigAnalysis(ResultMixin):
    """Results of a castor-rig dataset.

    Attributes
    ----------
    trials : dict of str to ndarray
        One entry per trial: ``id``, ``cant``, ``swivel``, ``nominal_normal_force``,
        ``normal_force`` (measured mean) and ``normal_force_std``, ``lateral_force``
        and ``_std``, ``normalized_lateral_force`` and ``_std``, ``rolling_resistance``
        and ``_std``, ``model_normalized_lateral_force``, ``dropped`` (s of start-up
        dropped), ``steady_samples``.
    rolling_resistance_by_cant : dict of str to ndarray
        At the largest nominal load (swivel 0): ``cant``, ``mean`` and ``std`` over the
        steady samples of ``-F_l / F_n,measured`` (as published), and ``corrected_mean``,
        ``-F_l / (F_n,measured + castor_weight)``: the sensor misses the castor's weight,
        which biases the plain coefficient upward by ``F_n / (F_n - W)``.
    regression : dict of str to float
        f_r on cant over those trials: ``slope`` (1/rad), ``intercept`` (dimensionless),
        ``rvalue``, ``pvalue``, ``stderr`` (of the slope, 1/rad).
    rmse_by_condition : dict of str to ndarray
        ``cant`` (rad), ``nominal_normal_force`` (N), ``rmse`` (dimensionless), ``samples``
        (count): RMSE of the measured normalized lateral force against the model, per condition.
    model_rolling_resistance : float
        f_r used for the model curves: the mean weight-corrected coefficient at
        the largest load (the plain mean where the castor weight cannot be estimated).
    castor_weight : float, N
        Estimated weight below the sensor (from F_t = k (F_n,measured + W) per
        cant at swivel 0, averaged over canted conditions); NaN if it cannot be estimated.
        This is the weight as the lateral force sees it: a weight with no moment about the swivel
        axis. A wheel's weight acts above the contact point and cancels its own share of the lateral
        force, so it counts only in part (:func:`castor_weight_deviation`).
    known_castor_weight : float, N
        The weight from the dataset castor's mass properties (``[castor]`` keys ``fork_mass``,
        ``wheel_mass``, ...); NaN where the castor is massless. With it, the per-trial table also
        has ``model_with_mass_normalized_lateral_force`` (the model as the sensor sees it, the
        weight where the mass properties put it) and ``rmse_by_condition`` has ``rmse_with_mass``.
    notes : tuple of str
        What the dataset reader kept out.
    """

    trials: dict
    rolling_resistance_by_cant: dict
    regression: dict
    rmse_by_condition: dict
    model_rolling_resistance: float
    castor_weight: float
    notes: tuple
    known_castor_weight: float = float("nan")


def analyze_rig(dataset: Dataset, model_rolling_resistance: float | None = None) -> RigAnalysis:
    """Analyze a castor-rig dataset.

    Parameters
    ----------
    dataset : Dataset
        From :func:`castorlab.trials.io.read_dataset`, kind ``'castor-rig'``.
    model_rolling_resistance : float, optional
        f_r (dimensionless) for the model; default: the mean measured at the largest load.

    Returns
    -------
    RigAnalysis
        Per-trial table, rolling resistance by cant and its regression, RMSE per condition.
    """
    from scipy import stats

    if dataset.kind != "castor-rig":
        raise DataError(f"{dataset.directory}: kind is {dataset.kind!r}, not 'castor-rig'")
    assert dataset.castor is not None, "a castor-rig dataset has its castor"
    rows, samples = [], []
    for trial in dataset.trials:
        forces = rig_trial_forces(dataset, trial)
        time = trial.data["time"]
        start = (
            int(np.searchsorted(time, time[0] + trial.meta["steady_start"]))
            if "steady_start" in trial.meta
            else max(steady_window(time, forces["lateral_force"]), steady_window(time, forces["longitudinal_force"]))
        )
        if len(time) - start < 10:
            raise DataError(f"{trial.path}: fewer than 10 samples remain after the start-up transient")
        keep = slice(start, None)
        fn, ft, fl = forces["normal_force"][keep], forces["lateral_force"][keep], forces["longitudinal_force"][keep]
        if np.any(fn <= 0):
            raise DataError(f"{trial.path}: the measured normal force is not positive in the steady window")
        _check_ratios(trial, start, fn, ft, fl)
        samples.append(dict(ft=ft, fn=fn, fl=fl, fr=-fl / fn, castor=forces["castor"]))
        rows.append(
            dict(
                id=trial.id,
                cant=trial.meta["cant"],
                swivel=trial.meta["swivel"],
                nominal_normal_force=trial.meta["normal_force"],
                normal_force=fn.mean(),
                normal_force_std=fn.std(ddof=1),
                lateral_force=ft.mean(),
                lateral_force_std=ft.std(ddof=1),
                normalized_lateral_force=(ft / fn).mean(),
                normalized_lateral_force_std=(ft / fn).std(ddof=1),
                rolling_resistance=(-fl / fn).mean(),
                rolling_resistance_std=(-fl / fn).std(ddof=1),
                dropped=float(time[start] - time[0]),
                steady_samples=len(fn),
            )
        )
    table = {key: np.array([row[key] for row in rows]) for key in rows[0]}
    largest = table["nominal_normal_force"].max()
    at_largest = np.isclose(table["nominal_normal_force"], largest) & np.isclose(table["swivel"], 0.0)
    if not at_largest.any():
        at_largest = np.isclose(table["nominal_normal_force"], largest)
    cants = np.unique(table["cant"][at_largest])
    by_cant: dict[str, Any] = {"cant": cants, "mean": [], "std": []}
    for cant in cants:
        pooled = np.concatenate([samples[i]["fr"] for i in np.nonzero(at_largest & (table["cant"] == cant))[0]])
        by_cant["mean"].append(pooled.mean())
        by_cant["std"].append(pooled.std(ddof=1))
    by_cant = {k: np.asarray(v, dtype=float) for k, v in by_cant.items()}
    if len(cants) >= 3:
        fit = stats.linregress(table["cant"][at_largest], table["rolling_resistance"][at_largest])
        regression = dict(
            slope=float(fit.slope),
            intercept=float(fit.intercept),
            rvalue=float(fit.rvalue),
            pvalue=float(fit.pvalue),
            stderr=float(fit.stderr),
        )
    else:
        regression = dict(slope=np.nan, intercept=np.nan, rvalue=np.nan, pvalue=np.nan, stderr=np.nan)
    weight = _castor_weight(table, stats)
    if model_rolling_resistance is not None:
        fr_model = float(model_rolling_resistance)
    elif np.isfinite(weight):
        fr_model = float(
            np.mean(
                np.concatenate([-samples[i]["fl"] / (samples[i]["fn"] + weight) for i in np.nonzero(at_largest)[0]])
            )
        )
    else:
        fr_model = float(np.mean(table["rolling_resistance"][at_largest]))
    model = np.array(
        [float(s["castor"].loads(sw, 1.0, fr_model).lateral_force) for s, sw in zip(samples, table["swivel"])]
    )
    table["model_normalized_lateral_force"] = model
    heavy = not dataset.castor.mass.massless
    if heavy:
        table["model_with_mass_normalized_lateral_force"] = np.array(
            [
                float(castor_weight_deviation(s["castor"], sw, s["fn"].mean(), fr_model).deviation) + m
                for s, sw, m in zip(samples, table["swivel"], model)
            ]
        )
    conditions = sorted({(c, n) for c, n in zip(table["cant"], table["nominal_normal_force"])})
    rmse: dict[str, Any] = {
        "cant": [],
        "nominal_normal_force": [],
        "rmse": [],
        "samples": [],
        **({"rmse_with_mass": []} if heavy else {}),
    }
    for cant, load in conditions:
        members = np.nonzero((table["cant"] == cant) & (table["nominal_normal_force"] == load))[0]
        errors = np.concatenate([samples[i]["ft"] / samples[i]["fn"] - model[i] for i in members])
        rmse["cant"].append(cant), rmse["nominal_normal_force"].append(load)
        rmse["rmse"].append(float(np.sqrt(np.mean(errors**2)))), rmse["samples"].append(len(errors))
        if heavy:
            corrected = np.concatenate(
                [
                    samples[i]["ft"] / samples[i]["fn"] - table["model_with_mass_normalized_lateral_force"][i]
                    for i in members
                ]
            )
            rmse["rmse_with_mass"].append(float(np.sqrt(np.mean(corrected**2))))
    rmse = {k: np.asarray(v) for k, v in rmse.items()}
    # the ground carries the castor's weight too, so f_r = -F_l / (F_n,measured + W)
    corrected_by_cant = [
        np.concatenate(
            [
                -samples[i]["fl"] / (samples[i]["fn"] + weight)
                for i in np.nonzero(at_largest & (table["cant"] == cant))[0]
            ]
        )
        for cant in cants
    ]
    by_cant["corrected_mean"] = np.array([c.mean() for c in corrected_by_cant])
    return RigAnalysis(
        trials=table,
        rolling_resistance_by_cant=by_cant,
        regression=regression,
        rmse_by_condition=rmse,
        model_rolling_resistance=fr_model,
        castor_weight=weight,
        notes=dataset.notes,
        known_castor_weight=float(dataset.castor.mass.total_mass * GRAVITY) if heavy else float("nan"),
    )


def _check_ratios(trial, start: int, fn, ft, fl) -> None:
    """Refuse samples no castor can produce: a lateral force beyond the conditioning limit
    (MAX_LATERAL_FORCE_RATIO times the normal force) or a rolling resistance of 1 or more."""
    from ..constants import MAX_LATERAL_FORCE_RATIO

    for name, ratio, limit in (
        ("lateral", np.abs(ft) / fn, MAX_LATERAL_FORCE_RATIO),
        ("longitudinal (rolling-resistance)", np.abs(fl) / fn, 1.0),
    ):
        bad = ~(ratio < limit)
        if bad.any():
            row = start + int(np.argmax(bad))
            raise DataError(
                f"{trial.path}: data row {row + 1} (file line {row + 2}): the {name} force is "
                f"{float(ratio[bad][0]):.3g} times the normal force, beyond the physical limit {limit:g} "
                "(a glitch in the force channels?)"
            )


def _castor_weight(table: dict, stats) -> float:
    """W from F_t = k (F_n,measured + W) at swivel 0, per canted condition, averaged."""
    weights = []
    for cant in np.unique(table["cant"]):
        members = np.nonzero((table["cant"] == cant) & np.isclose(table["swivel"], 0.0))[0]
        if cant > 0 and len(np.unique(table["nominal_normal_force"][members])) >= 2:
            fit = stats.linregress(table["normal_force"][members], table["lateral_force"][members])
            if fit.slope > 0:
                weights.append(fit.intercept / fit.slope)
    return float(np.mean(weights)) if weights else float("nan")


@dataclass(frozen=True, repr=False)
class WheelchairAnalysis(ResultMixin):
    """Results of a wheelchair dataset.

    Attributes
    ----------
    trials : dict of str to ndarray
        Per trial: ``id``, ``condition``, ``pull_force`` (projected on the direction
        of travel, mean) and ``pull_force_std``, ``castor_normal_force`` and ``_std``,
        ``dropped`` (s), ``windows`` (number of 1-s windows).
    conditions : tuple of str
        The two conditions compared, in order.
    pull_force_test : dict of str to float
        ``t`` (statistic), ``p``, ``mean_0``, ``mean_1`` (N) of the projected pull force
        (window means).
    castor_normal_force_test : dict of str to float
        The same for the castor normal force (means in N).
    notes : tuple of str
        What the dataset reader kept out.
    """

    trials: dict
    conditions: tuple
    pull_force_test: dict
    castor_normal_force_test: dict
    notes: tuple


def projected_pull_force(data: dict) -> np.ndarray:
    """Rope force projected on the direction of travel, per sample.

    The direction of travel is horizontal and perpendicular to the line from
    the right to the left handle marker; the rope direction runs from marker
    ``rope_a`` (at the chair) to ``rope_b`` (at the puller).

    Parameters
    ----------
    data : dict of str to ndarray
        Columns of a wheelchair trial (:data:`~castorlab.trials.io.WHEELCHAIR_SCHEMA`, SI units).

    Returns
    -------
    ndarray, N
        The pull force along the direction of travel.
    """
    left = np.column_stack([data[f"handle_left_{a}"] for a in "xy"])
    right = np.column_stack([data[f"handle_right_{a}"] for a in "xy"])
    across = left - right
    travel = np.column_stack([across[:, 1], -across[:, 0]])
    travel /= np.linalg.norm(travel, axis=1, keepdims=True)
    rope = np.column_stack([data[f"rope_b_{a}"] - data[f"rope_a_{a}"] for a in "xyz"])
    rope /= np.linalg.norm(rope, axis=1, keepdims=True)
    return data["rope_force"] * np.einsum("ij,ij->i", rope[:, :2], travel)


def _window_means(time, signal, start, width=1.0):
    rate = 1.0 / float(np.median(np.diff(time)))
    size = max(int(round(width * rate)), 1)
    usable = signal[start:]
    count = len(usable) // size
    return usable[: count * size].reshape(count, size).mean(axis=1)


def analyze_wheelchair(dataset: Dataset, conditions: tuple | None = None) -> WheelchairAnalysis:
    """Analyze a wheelchair dataset: projected pull force, castor normal force, t-tests.

    Parameters
    ----------
    dataset : Dataset
        Kind ``'wheelchair'``.
    conditions : (str, str), optional
        The two conditions to compare; default: the two in the manifest (an
        error if there are more).

    Returns
    -------
    WheelchairAnalysis
    """
    from scipy import stats

    if dataset.kind != "wheelchair":
        raise DataError(f"{dataset.directory}: kind is {dataset.kind!r}, not 'wheelchair'")
    present = tuple(dict.fromkeys(str(t.meta["condition"]) for t in dataset.trials))
    conditions = tuple(conditions) if conditions else present
    if len(conditions) != 2 or any(c not in present for c in conditions):
        raise DataError(f"{dataset.directory}: compare two conditions; the manifest has: {', '.join(present)}")
    rows: list[dict] = []
    windows: dict[str, dict[str, list]] = {c: {"pull": [], "normal": []} for c in conditions}
    for trial in dataset.trials:
        condition = str(trial.meta["condition"])
        time, pull = trial.data["time"], projected_pull_force(trial.data)
        normal = trial.data["castor_normal_force"]
        start = (
            int(np.searchsorted(time, time[0] + trial.meta["steady_start"]))
            if "steady_start" in trial.meta
            else steady_window(time, pull, window=1.0)
        )
        if len(time) - start < 10:
            raise DataError(f"{trial.path}: fewer than 10 samples remain after the start-up transient")
        pull_means, normal_means = _window_means(time, pull, start), _window_means(time, normal, start)
        if len(pull_means) < 2:
            raise DataError(
                f"{trial.path}: the steady part ({float(time[-1] - time[start]):.3g} s) holds fewer than "
                "two 1-s windows for the t-test"
            )
        if condition in windows:
            windows[condition]["pull"].append(pull_means)
            windows[condition]["normal"].append(normal_means)
        rows.append(
            dict(
                id=trial.id,
                condition=condition,
                pull_force=pull[start:].mean(),
                pull_force_std=pull[start:].std(ddof=1),
                castor_normal_force=normal[start:].mean(),
                castor_normal_force_std=normal[start:].std(ddof=1),
                dropped=float(time[start] - time[0]),
                windows=len(pull_means),
            )
        )
    table = {key: np.array([row[key] for row in rows]) for key in rows[0]}

    def test(name):
        a, b = (np.concatenate(windows[c][name]) for c in conditions)
        result = stats.ttest_ind(a, b)
        return dict(t=float(result.statistic), p=float(result.pvalue), mean_0=float(a.mean()), mean_1=float(b.mean()))

    return WheelchairAnalysis(
        trials=table,
        conditions=conditions,
        pull_force_test=test("pull"),
        castor_normal_force_test=test("normal"),
        notes=dataset.notes,
    )


def analyze(dataset: Dataset):
    """Analyze a dataset of any kind (:func:`analyze_rig`, :func:`analyze_wheelchair` or
    :func:`castorlab.trials.kick_test.analyze_kick_test`).

    Parameters
    ----------
    dataset : Dataset
        A dataset read by :func:`castorlab.trials.io.read_dataset`; its ``kind``
        (``'castor-rig'``, ``'wheelchair'`` or ``'kick-test'``) picks the analysis.

    Returns
    -------
    RigAnalysis or WheelchairAnalysis or KickTestAnalysis
    """
    if dataset.kind == "kick-test":
        from .kick_test import analyze_kick_test

        return analyze_kick_test(dataset)
    return analyze_rig(dataset) if dataset.kind == "castor-rig" else analyze_wheelchair(dataset)
