"""Simulators of the published experiments, for example data and for testing the analysis.

The published measurements are not reachable from here, so castorlab ships a
small dataset made by these simulators (``examples/make_example_dataset.py``)
and its tests check that the analysis recovers the parameters that made it.

Castor rig (:func:`simulate_rig_trial`): the castor runs on a treadmill belt
at a fixed swivel angle; a six-axis force/torque sensor between rig and castor
measures the castor's load on the rig in the sensor frame. What is simulated:

1. the full quasi-static model (:meth:`castorlab.Castor.loads`) with the trial's
   rolling-resistance coefficient;
2. the castor's own weight ``castor_mass * g``, which hangs below the sensor,
   so the sensor's vertical reading misses it (the published low-load
   deviation);
3. a start-up transient as the belt comes up to speed: the rolling and
   lateral loads rise as ``1 - exp(-t/transient_time)`` with a damped
   oscillation of the fork;
4. white sensor noise (``force_noise`` per force channel, ``moment_noise``
   per moment channel);
5. the sensor frame: forces and moments are reported in the sensor's axes
   (``sensor_rotation`` maps sensor axes into the vehicle frame) about the
   sensor origin, ``sensor_offset`` from D in the vehicle frame.

Wheelchair trial (:func:`simulate_wheelchair_trial`): the chair is pulled on
a treadmill by a rope; the rope force comes from the steady vehicle model plus
noise; motion-capture markers on the rope ends and the two handles jitter
around their positions; the castor normal force is recorded too.
"""

from __future__ import annotations

import math

import numpy as np

from ..castor.design import Castor
from ..constants import GRAVITY

__all__ = ["simulate_rig_trial", "simulate_wheelchair_trial", "sensor_readings", "RIG_COLUMNS", "WHEELCHAIR_COLUMNS"]

#: columns of a simulated rig trial -> unit (what a six-axis sensor records)
RIG_COLUMNS = {"time": "s", "Fx": "N", "Fy": "N", "Fz": "N", "Mx": "N m", "My": "N m", "Mz": "N m"}
#: columns of a simulated wheelchair trial -> unit (rope force, castor normal force, markers)
WHEELCHAIR_COLUMNS = {
    "time": "s",
    "rope_force": "N",
    "castor_normal_force": "N",
    **{f"{marker}_{axis}": "m" for marker in ("rope_a", "rope_b", "handle_left", "handle_right") for axis in "xyz"},
}


def sensor_readings(force, moment_about_d, rotation, offset):
    """Express a load on the vehicle at D in a sensor frame.

    Parameters
    ----------
    force, moment_about_d : array_like (..., 3)
        Force on the vehicle and its moment about D, vehicle frame (N, N m).
    rotation : array_like (3, 3)
        Rotation matrix (dimensionless): columns are the sensor axes in the vehicle frame.
    offset : array_like (3,), m
        Sensor origin relative to D, vehicle frame.

    Returns
    -------
    (ndarray, ndarray)
        Force (N) and moment about the sensor origin (N m), in sensor axes.
    """
    rotation = np.asarray(rotation, dtype=float)
    moment_about_sensor = np.asarray(moment_about_d) - np.cross(np.asarray(offset, dtype=float), force)
    return np.asarray(force) @ rotation, moment_about_sensor @ rotation


def simulate_rig_trial(
    castor: Castor,
    swivel: float,
    normal_force: float,
    *,
    rolling_resistance: float = 0.025,
    castor_mass: float = 1.2,
    duration: float = 8.0,
    sample_rate: float = 50.0,
    transient_time: float = 0.4,
    force_noise: float = 0.3,
    moment_noise: float = 0.01,
    sensor_rotation=None,
    sensor_offset=(0.0, 0.0, 0.02),
    rng=None,
) -> dict:
    """One simulated castor-rig trial, as the sensor would record it.

    Parameters
    ----------
    castor : Castor
        A single design.
    swivel : float, rad
        Swivel angle held during the trial.
    normal_force : float, N
        True normal force of the belt on the wheel.
    rolling_resistance : float
        The trial's rolling-resistance coefficient.
    castor_mass : float, kg
        Mass of everything below the sensor (fork, wheel, stem).
    duration : float, s
        Length of the record.
    sample_rate : float, Hz
        Samples per second.
    transient_time : float, s
        Time constant of the start-up.
    force_noise, moment_noise : float
        Standard deviation of the sensor noise (N, N m).
    sensor_rotation : array_like (3, 3), optional
        Rotation matrix of the sensor axes in the vehicle frame; default: rotated 90 degrees about b3
        (sensor x along b2), so that the analysis must apply the transform.
    sensor_offset : array_like (3,), m
        Sensor origin relative to D.
    rng : numpy.random.Generator, optional
        Random source (default: a fresh unseeded generator).

    Returns
    -------
    dict of str to ndarray
        Columns of :data:`RIG_COLUMNS` (SI units, sensor frame).
    """
    rng = rng or np.random.default_rng()
    rotation = (
        np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
        if sensor_rotation is None
        else np.asarray(sensor_rotation, dtype=float)
    )
    time = np.arange(int(round(duration * sample_rate))) / sample_rate
    loads = castor.loads(swivel, normal_force, rolling_resistance)
    rise = 1.0 - np.exp(-time / transient_time) * np.cos(2 * math.pi * time / (4 * transient_time))
    # the vertical load is there from the start; the horizontal ground force (and its moment)
    # builds up as the belt comes up to speed
    kin = castor.kinematics(swivel)
    vertical = np.array([0.0, 0.0, normal_force])
    vertical_moment = np.cross(kin.C - kin.D, vertical)
    force = vertical + rise[:, None] * (loads.force_on_vehicle - vertical)
    moment = vertical_moment + rise[:, None] * (loads.moment_on_vehicle - vertical_moment)
    # the castor's weight hangs below the sensor: the sensor sees the load minus that weight
    force = force - np.array([0.0, 0.0, castor_mass * GRAVITY])
    f_sensor, m_sensor = sensor_readings(force, moment, rotation, sensor_offset)
    f_sensor = f_sensor + rng.normal(0.0, force_noise, f_sensor.shape)
    m_sensor = m_sensor + rng.normal(0.0, moment_noise, m_sensor.shape)
    return {
        "time": time,
        "Fx": f_sensor[:, 0],
        "Fy": f_sensor[:, 1],
        "Fz": f_sensor[:, 2],
        "Mx": m_sensor[:, 0],
        "My": m_sensor[:, 1],
        "Mz": m_sensor[:, 2],
    }


def simulate_wheelchair_trial(
    push_force: float,
    castor_normal_force: float,
    *,
    duration: float = 30.0,
    sample_rate: float = 20.0,
    rope_angle: float = 0.05,
    force_noise: float = 0.6,
    marker_noise: float = 0.002,
    normal_noise: float = 1.0,
    handle_y: float = 0.0,
    heading: float = 0.0,
    rng=None,
) -> dict:
    """One simulated wheelchair trial on a treadmill, pulled by a rope.

    The chair faces ``heading`` (rad, lab frame); the rope leaves the handle
    at ``rope_angle`` (rad) from the direction of travel, so its tension is
    ``push_force / cos(rope_angle)`` plus noise. Markers: rope ends ``rope_a``
    (at the chair) and ``rope_b`` (at the puller), and the two handles.

    Parameters
    ----------
    push_force : float, N
        Force along the direction of travel (from the steady vehicle model).
    castor_normal_force : float, N
        Mean castor normal force.
    duration, sample_rate : float
        Record length (s) and samples per second (Hz).
    rope_angle : float, rad
        Angle between rope and direction of travel, in the ground plane.
    force_noise, marker_noise, normal_noise : float
        Noise of the rope force (N), markers (m) and castor normal force (N).
    handle_y : float, m
        Lateral position of the rope attachment (0: between the rear handles).
    heading : float, rad
        Direction the chair faces in the lab.
    rng : numpy.random.Generator, optional
        Random source.

    Returns
    -------
    dict of str to ndarray
        Columns of :data:`WHEELCHAIR_COLUMNS` (SI units).
    """
    rng = rng or np.random.default_rng()
    n = int(round(duration * sample_rate))
    time = np.arange(n) / sample_rate
    forward = np.array([math.cos(heading), math.sin(heading), 0.0])
    left = np.array([-math.sin(heading), math.cos(heading), 0.0])
    attach = -0.05 * forward + handle_y * left + np.array([0.0, 0.0, 0.95])
    rope_dir = math.cos(rope_angle) * forward + math.sin(rope_angle) * left
    columns = {
        "time": time,
        "rope_force": push_force / math.cos(rope_angle) + rng.normal(0.0, force_noise, n),
        "castor_normal_force": castor_normal_force + rng.normal(0.0, normal_noise, n),
    }
    markers = {
        "rope_a": attach,
        "rope_b": attach + 1.5 * rope_dir,
        "handle_left": -0.05 * forward + 0.22 * left + np.array([0, 0, 0.95]),
        "handle_right": -0.05 * forward - 0.22 * left + np.array([0, 0, 0.95]),
    }
    for name, position in markers.items():
        jitter = rng.normal(0.0, marker_noise, (n, 3))
        for i, axis in enumerate("xyz"):
            columns[f"{name}_{axis}"] = position[i] + jitter[:, i]
    return columns
