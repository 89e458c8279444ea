"""The example datasets shipped with castorlab, and how they were made.

:func:`make_rig_dataset` and :func:`make_wheelchair_dataset` write a small
castor-rig and wheelchair dataset made by the simulators of :mod:`castorlab.trials.synthetic`
with the parameters in :data:`RIG_TRUTH` and :data:`WHEELCHAIR_TRUTH`, so the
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

__all__ = ["RIG_TRUTH", "WHEELCHAIR_TRUTH", "make_rig_dataset", "make_wheelchair_dataset"]

#: parameters of the simulated rig dataset (the conditions of spec section 7)
RIG_TRUTH = dict(
    cants=(0.0, 0.05, 0.1, 0.15, 0.2),
    loads=(19.8, 39.3, 57.5, 75.5),            # N, as the sensor reads them (castor weight not included)
    swivels_deg=tuple(range(-180, 180, 45)),   # at cant 0.1 and 60.3 N
    swivel_load=60.3,
    rolling_resistance=0.025, rolling_resistance_spread=0.003,   # mean and between-trial spread
    castor_mass=1.2,                            # kg below the sensor (chosen, not published)
    duration=8.0, sample_rate=50.0, transient_time=0.4, seed=20261213,
)

#: parameters of the simulated wheelchair dataset (the proof of concept of spec section 7)
WHEELCHAIR_TRUTH = dict(
    conditions={"control": dict(cant=0.0, handle="rear-center"), "test": dict(cant=0.1, handle="side-bar")},
    trials_per_condition=3, duration=30.0, sample_rate=20.0, seed=7,
)


def _manifest_value(value) -> str:
    if isinstance(value, str):
        return f'"{value}"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_manifest_value(v) for v in value) + "]"
    return repr(float(value))


def _write_manifest(path: Path, head: dict, tables: dict, trials: list) -> None:
    lines = ["# written by examples/make_example_dataset.py (castorlab.trials.examples); simulated, not measured",
             "[dataset]"] + [f"{k} = {_manifest_value(v)}" for k, v in head.items()]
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
        columns = simulate_rig_trial(castor.replace(cant=cant), swivel, load + weight, rolling_resistance=fr,
                                     castor_mass=truth["castor_mass"], duration=truth["duration"],
                                     sample_rate=truth["sample_rate"], transient_time=truth["transient_time"], rng=rng)
        write_table(directory / "trials" / f"{ident}.csv", columns, RIG_COLUMNS)
        trials.append(dict(id=ident, file=f"trials/{ident}.csv", cant=cant, swivel=f"{math.degrees(swivel):g}deg",
                           normal_force=f"{load}N", belt_speed="3km/h", sample_rate=f"{truth['sample_rate']:g}Hz"))
    manifest = directory / "manifest.toml"
    _write_manifest(manifest, dict(name="example-castor-rig", kind="castor-rig",
                                   description="simulated treadmill-rig trials of the reference castor"),
                    {"castor": {"preset": "reference-treadmill"},
                     "sensor": {"rotation": [[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
                                "offset": [0.0, 0.0, "20mm"]}}, trials)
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
            columns = simulate_wheelchair_trial(float(state.push_force), float(state.normal_force[2]),
                                                duration=truth["duration"], sample_rate=truth["sample_rate"],
                                                handle_y=float(handle.y), heading=0.3 * k, rng=rng)
            write_table(directory / "trials" / f"{ident}.csv", columns, WHEELCHAIR_COLUMNS)
            trials.append(dict(id=ident, file=f"trials/{ident}.csv", condition=condition, cant=setup["cant"],
                               handle=setup["handle"], belt_speed="3km/h", load="40kg",
                               sample_rate=f"{truth['sample_rate']:g}Hz"))
    manifest = directory / "manifest.toml"
    _write_manifest(manifest, dict(name="example-wheelchair", kind="wheelchair",
                                   description="simulated treadmill trials of the three-wheeled chair"), {}, trials)
    return manifest
