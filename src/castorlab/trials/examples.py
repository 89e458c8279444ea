"""The example datasets shipped with castorlab, and how they were made.

:func:`make_rig_dataset` and :func:`make_wheelchair_dataset` write a small
castor-rig and wheelchair dataset made by the simulators of :mod:`castorlab.trials.synthetic`
with the parameters in :data:`RIG_TRUTH` and :data:`WHEELCHAIR_TRUTH`, and
:func:`make_kick_test_dataset` a kick test made by the towed castor's simulator
(:func:`castorlab.castor.shimmy.simulate_towed_castor`) with :data:`KICK_TRUTH`, so the
analysis can be checked against what made the data. The shipped copy under
``examples/data`` was written by ``python examples/make_example_dataset.py``.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..castor.design import Castor
from ..constants import GRAVITY
from .io import write_table
from .synthetic import RIG_COLUMNS, WHEELCHAIR_COLUMNS, simulate_rig_trial, simulate_wheelchair_trial

__all__ = [
    "RIG_TRUTH",
    "WHEELCHAIR_TRUTH",
    "KICK_TRUTH",
    "make_rig_dataset",
    "make_wheelchair_dataset",
    "make_kick_test_dataset",
]

#: parameters of the simulated rig dataset (the conditions of spec section 7)
RIG_TRUTH = dict(
    cants=(0.0, 0.05, 0.1, 0.15, 0.2),
    loads=(19.8, 39.3, 57.5, 75.5),  # N, as the sensor reads them (castor weight not included)
    swivels_deg=tuple(range(-180, 180, 45)),  # at cant 0.1 and 60.3 N
    swivel_load=60.3,
    rolling_resistance=0.025,
    rolling_resistance_spread=0.003,  # mean and between-trial spread
    castor_mass=1.2,  # kg below the sensor (chosen, not published)
    duration=8.0,
    sample_rate=50.0,
    transient_time=0.4,
    seed=20261213,
)

#: parameters of the simulated wheelchair dataset (the proof of concept of spec section 7)
WHEELCHAIR_TRUTH = dict(
    conditions={"control": dict(cant=0.0, handle="rear-center"), "test": dict(cant=0.1, handle="side-bar")},
    trials_per_condition=3,
    duration=30.0,
    sample_rate=20.0,
    seed=7,
)

#: parameters of the simulated kick test: the mission's slanted castor on a soft tire, towed at walking speeds
KICK_TRUTH = dict(
    preset="reference-treadmill",
    cant=0.1,
    cornering_coefficient=6.0,
    relaxation_length=0.05,
    swivel_damping=0.02,
    swivel_inertia=0.0027,
    normal_force=60.0,
    rolling_resistance=0.025,
    speeds=(0.3, 0.6, 1.2, 2.0),
    kick=0.05,
    duration=3.0,
    sample_rate=200.0,
    noise=2e-4,
    seed=2512,
)


def _manifest_value(value) -> str:
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_manifest_value(v) for v in value) + "]"
    return repr(float(value))


def _write_manifest(path: Path, head: dict, tables: dict, trials: list) -> None:
    lines = [
        "# written by examples/make_example_dataset.py (castorlab.trials.examples); simulated, not measured",
        "[dataset]",
    ] + [f"{k} = {_manifest_value(v)}" for k, v in head.items()]
    for name, table in tables.items():
        lines += ["", f"[{name}]"] + [f"{k} = {_manifest_value(v)}" for k, v in table.items()]
    for trial in trials:
        lines += ["", "[[trial]]"] + [f"{k} = {_manifest_value(v)}" for k, v in trial.items()]
    path.write_text("\n".join(lines) + "\n")


def make_rig_dataset(directory, truth: dict = RIG_TRUTH) -> dict:
    """Write the simulated castor-rig dataset into ``directory``.

    Parameters
    ----------
    directory : path-like
        Output folder (created).
    truth : dict, optional
        Simulation parameters (default :data:`RIG_TRUTH`).

    Returns
    -------
    dict
        ``manifest`` (path) and ``rolling_resistance``: the coefficient drawn for each trial id.
    """
    directory = Path(directory)
    rng = np.random.default_rng(truth["seed"])
    castor = Castor.preset("reference-treadmill")
    drawn = {}
    weight = truth["castor_mass"] * GRAVITY
    conditions = [(cant, load, 0.0) for cant in truth["cants"] for load in truth["loads"]]
    conditions += [(0.1, truth["swivel_load"], math.radians(s)) for s in truth["swivels_deg"]]
    trials = []
    for cant, load, swivel in conditions:
        ident = f"c{cant:.2f}-n{load:.1f}-s{math.degrees(swivel):+04.0f}"
        fr = truth["rolling_resistance"] + truth["rolling_resistance_spread"] * rng.standard_normal()
        drawn[ident] = fr
        columns = simulate_rig_trial(
            castor.replace(cant=cant),
            swivel,
            load + weight,
            rolling_resistance=fr,
            castor_mass=truth["castor_mass"],
            duration=truth["duration"],
            sample_rate=truth["sample_rate"],
            transient_time=truth["transient_time"],
            rng=rng,
        )
        write_table(directory / "trials" / f"{ident}.csv", columns, RIG_COLUMNS)
        trials.append(
            dict(
                id=ident,
                file=f"trials/{ident}.csv",
                cant=cant,
                swivel=f"{math.degrees(swivel):g}deg",
                normal_force=f"{load}N",
                belt_speed="3km/h",
                sample_rate=f"{truth['sample_rate']:g}Hz",
            )
        )
    manifest = directory / "manifest.toml"
    _write_manifest(
        manifest,
        dict(
            name="example-castor-rig",
            kind="castor-rig",
            description="simulated treadmill-rig trials of the reference castor",
        ),
        {
            "castor": {"preset": "reference-treadmill"},
            "sensor": {"rotation": [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]], "offset": [0.0, 0.0, "20mm"]},
        },
        trials,
    )
    return {"manifest": manifest, "rolling_resistance": drawn}


def make_wheelchair_dataset(directory, truth: dict = WHEELCHAIR_TRUTH) -> Path:
    """Write the simulated wheelchair dataset into ``directory``; returns the manifest path.

    The pull force of each condition is the steady push of the
    ``proof-of-concept-3-wheel`` preset with that cant at that handle.

    Parameters
    ----------
    directory : path-like
        Output folder (created).
    truth : dict, optional
        Simulation parameters (default :data:`WHEELCHAIR_TRUTH`).

    Returns
    -------
    pathlib.Path
        The manifest.
    """
    from ..vehicle.model import Vehicle
    from ..vehicle.steady import steady_state

    directory = Path(directory)
    rng = np.random.default_rng(truth["seed"])
    chair = Vehicle.preset("proof-of-concept-3-wheel")
    trials = []
    for condition, setup in truth["conditions"].items():
        state = steady_state(chair.with_castor(0, cant=setup["cant"]), handle=setup["handle"])
        handle = chair.handle(setup["handle"])
        for k in range(truth["trials_per_condition"]):
            ident = f"{condition}-{k + 1}"
            columns = simulate_wheelchair_trial(
                float(state.push_force),
                float(state.normal_force[2]),
                duration=truth["duration"],
                sample_rate=truth["sample_rate"],
                handle_y=float(handle.y),
                heading=0.3 * k,
                rng=rng,
            )
            write_table(directory / "trials" / f"{ident}.csv", columns, WHEELCHAIR_COLUMNS)
            trials.append(
                dict(
                    id=ident,
                    file=f"trials/{ident}.csv",
                    condition=condition,
                    cant=setup["cant"],
                    handle=setup["handle"],
                    belt_speed="3km/h",
                    load="40kg",
                    sample_rate=f"{truth['sample_rate']:g}Hz",
                )
            )
    manifest = directory / "manifest.toml"
    _write_manifest(
        manifest,
        dict(
            name="example-wheelchair",
            kind="wheelchair",
            description="simulated treadmill trials of the three-wheeled chair",
        ),
        {},
        trials,
    )
    return manifest


def make_kick_test_dataset(directory, truth: dict = KICK_TRUTH) -> Path:
    """Write the simulated kick-test dataset into ``directory``; returns the manifest path.

    Each trial is a kick of ``truth["kick"]`` rad at one speed, simulated with the friction-limited
    tire (:func:`castorlab.castor.shimmy.simulate_towed_castor`), with white noise of
    ``truth["noise"]`` rad (a fork IMU's integrated yaw rate) and a zero that differs per trial.

    Parameters
    ----------
    directory : path-like
        Output folder (created).
    truth : dict, optional
        Simulation parameters (default :data:`KICK_TRUTH`).

    Returns
    -------
    pathlib.Path
        The manifest.
    """
    from ..castor.shimmy import simulate_towed_castor
    from ..castor.tire import Tire

    directory = Path(directory)
    rng = np.random.default_rng(truth["seed"])
    castor = Castor.preset(truth["preset"]).replace(cant=truth["cant"])
    tire = Tire.preset("solid-castor").replace(
        cornering_coefficient=truth["cornering_coefficient"], relaxation_length=truth["relaxation_length"]
    )
    trials = []
    for speed in truth["speeds"]:
        run = simulate_towed_castor(
            castor,
            speed,
            normal_force=truth["normal_force"],
            tire=tire,
            swivel_inertia=truth["swivel_inertia"],
            swivel_damping=truth["swivel_damping"],
            rolling_resistance=truth["rolling_resistance"],
            kick=truth["kick"],
            duration=truth["duration"],
            sample_rate=truth["sample_rate"],
        )
        zero = 0.05 * rng.standard_normal()
        swivel = run.swivel - zero + truth["noise"] * rng.standard_normal(run.time.size)
        ident = f"v{speed:.2f}"
        write_table(
            directory / "trials" / f"{ident}.csv", {"time": run.time, "swivel": swivel}, {"time": "s", "swivel": "rad"}
        )
        trials.append(
            dict(
                id=ident,
                file=f"trials/{ident}.csv",
                speed=f"{speed:g}m/s",
                normal_force=f"{truth['normal_force']:g}N",
                swivel_inertia=truth["swivel_inertia"],
                sample_rate=f"{truth['sample_rate']:g}Hz",
            )
        )
    manifest = directory / "manifest.toml"
    _write_manifest(
        manifest,
        dict(
            name="example-kick-test",
            kind="kick-test",
            description="simulated kick tests of the slanted reference castor, towed",
        ),
        {"castor": {"preset": truth["preset"], "cant": truth["cant"]}},
        trials,
    )
    return manifest
