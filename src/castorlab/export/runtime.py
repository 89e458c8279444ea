"""Running an exported model in MuJoCo: castorlab's rolling resistance, and a caregiver who pushes.

MuJoCo has no rolling-resistance force of castorlab's form, so an exported model carries each
wheel's coefficient and radius as the custom numeric ``rolling-resistance-<wheel>``, and :class:`RollingResistance` applies castorlab's law
(spec section 9) each step from the contact's normal force N: a drag ``-f N`` along the rolling
direction at the contact point and a moment ``f N r`` along t, signed by the direction the
wheel rolls. :func:`push` pushes the model at a handle site at constant speed, holding its
heading with a free moment or leaving it free, and records what a caregiver and the wheels feel.

MuJoCo is imported here, in the functions that need it (``pip install "castorlab[mujoco]"``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .._results import ResultMixin
from ..errors import MissingDependencyError, ParameterError
from ..validation import check_scalar

__all__ = ["WheelContacts", "RollingResistance", "PushRun", "push", "load_model", "ROLLING_SPEED"]

#: m/s: rolling speed over which the rolling-resistance sign goes smoothly from -1 to 1 (tanh), so a
#: start from rest is smooth; at walking speed the sign is 1 to rounding
ROLLING_SPEED = 1e-3


def _mujoco(needed_for: str):
    try:
        import mujoco
    except ImportError:
        raise MissingDependencyError("mujoco", "mujoco", needed_for) from None
    return mujoco


def load_model(source):
    """An MJCF document or file as a compiled ``mujoco.MjModel``.

    Parameters
    ----------
    source : str or path-like
        The MJCF text (starting with ``<``) or the path of a file.

    Returns
    -------
    mujoco.MjModel
        The compiled model.
    """
    mujoco = _mujoco("loading an exported model")
    text = str(source)
    if text.lstrip().startswith("<"):
        return mujoco.MjModel.from_xml_string(text)
    return mujoco.MjModel.from_xml_path(text)


def _name(mujoco, model, kind, index: int) -> str:
    return mujoco.mj_id2name(model, kind, index) or ""


class WheelContacts:
    """The wheels of an exported model and their contacts with the floor.

    A wheel is a hinge ``spin-<wheel>`` whose body carries the contact geom ``wheel-<wheel>``.

    Parameters
    ----------
    model : mujoco.MjModel
        An exported model (:func:`castorlab.export_mjcf`).

    Attributes
    ----------
    wheels : tuple of str
        The wheels' names, in the model's order.
    bodies, geoms, spin_joints : ndarray of int
        Each wheel's body, contact geom and spin hinge (an index into the model).
    radii : ndarray, m
        Their radii (the contact ellipsoid's).
    """

    def __init__(self, model):
        mujoco = _mujoco("reading the wheels of an exported model")
        self._mujoco, self.model = mujoco, model
        wheels, bodies, geoms, joints = [], [], [], []
        for j in range(model.njnt):
            name = _name(mujoco, model, mujoco.mjtObj.mjOBJ_JOINT, j)
            if not name.startswith("spin-"):
                continue
            geom = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"wheel-{name[5:]}")
            if geom < 0:
                raise ParameterError(f"joint {name!r}: the model has no contact geom 'wheel-{name[5:]}'")
            wheels.append(name[5:]), bodies.append(model.jnt_bodyid[j]), geoms.append(geom), joints.append(j)
        if not wheels:
            raise ParameterError(
                "the model has no wheel (a hinge 'spin-<wheel>' with a geom 'wheel-<wheel>'): "
                "is it exported by castorlab.export_mjcf?"
            )
        self.wheels = tuple(wheels)
        self.bodies, self.geoms, self.spin_joints = np.array(bodies), np.array(geoms), np.array(joints)
        self.radii = np.array([model.geom_size[g][0] for g in geoms])
        self._slot = {int(g): k for k, g in enumerate(geoms)}
        self._force = np.zeros(6)

    def contacts(self, data):
        """Each wheel's contact with the floor: normal force, world force and point.

        Parameters
        ----------
        data : mujoco.MjData
            The state (after a step or ``mj_forward``).

        Returns
        -------
        normal : ndarray (n_wheels,), N
            Normal force of the floor on each wheel (0 where it does not touch).
        force : ndarray (n_wheels, 3), N
            Whole contact force of the floor on each wheel, world frame.
        point : ndarray (n_wheels, 3), m
            Contact point, world frame (the wheel centre less its radius where it does not touch).
        """
        mujoco = self._mujoco
        n = len(self.wheels)
        normal, force = np.zeros(n), np.zeros((n, 3))
        point = data.xpos[self.bodies].copy()
        point[:, 2] -= self.radii
        for i in range(data.ncon):
            contact = data.contact[i]
            k = self._slot.get(int(contact.geom2), self._slot.get(int(contact.geom1)))
            if k is None:
                continue
            mujoco.mj_contactForce(self.model, data, i, self._force)
            frame = contact.frame.reshape(3, 3)
            sign = 1.0 if int(contact.geom2) == self.geoms[k] else -1.0  # the force on geom2
            normal[k] += self._force[0]
            force[k] += sign * frame.T @ self._force[:3]
            point[k] = contact.pos
        return normal, force, point

    def directions(self, data, forward):
        """Each wheel's rolling direction l (the one nearer ``forward``) and lateral direction t = l x n.

        Parameters
        ----------
        data : mujoco.MjData
            The state.
        forward : array_like (3,)
            A horizontal direction (dimensionless) that picks the sign of l.

        Returns
        -------
        l, t : ndarray (n_wheels, 3)
            Unit vectors, horizontal (dimensionless).
        """
        up = np.array([0.0, 0.0, 1.0])
        l = np.cross(data.xaxis[self.spin_joints], up)
        length = np.linalg.norm(l, axis=1, keepdims=True)
        l = np.divide(l, length, out=np.zeros_like(l), where=length > 1e-12)
        l *= np.where(l @ np.asarray(forward, dtype=float) < 0, -1.0, 1.0)[:, None]
        return l, np.cross(l, up)


class RollingResistance:
    """castorlab's rolling-resistance law on every wheel of an exported model.

    Parameters
    ----------
    model : mujoco.MjModel
        An exported model (it has the custom numerics ``rolling-resistance-<wheel>`` with the
        coefficient f and the radius r in m).
    free_axle : bool, optional
        False (default): the wrench acts on the body that carries the wheel (a castor's fork, a
        rear wheel's hub), so the wheel's bearing stays free and the whole law reaches the
        vehicle, as castorlab's steady states take it. True: it acts on the wheel, whose free
        bearing then balances it through the floor's friction, which turns the drag into a
        free axle's ``f N cos(camber)`` (spec section 10).

    Attributes
    ----------
    wheels : WheelContacts
        The wheels and their contacts.
    coefficients : ndarray, dimensionless
        Each wheel's rolling-resistance coefficient f.
    radii : ndarray, m
        Each wheel's radius r (the exported wheel radius).
    """

    def __init__(self, model, free_axle: bool = False):
        mujoco = _mujoco("castorlab's rolling resistance in MuJoCo")
        self._mujoco, self.model = mujoco, model
        self.wheels = WheelContacts(model)
        found = {}
        prefix = "rolling-resistance-"
        for i in range(model.nnumeric):
            name = _name(mujoco, model, mujoco.mjtObj.mjOBJ_NUMERIC, i)
            if name.startswith(prefix):
                start, size = model.numeric_adr[i], model.numeric_size[i]
                if size != 2:
                    raise ParameterError(f"custom numeric {name!r}: expected 2 values (f, r in m), got {size}")
                found[name[len(prefix) :]] = model.numeric_data[start : start + 2].copy()
        missing = [w for w in self.wheels.wheels if w not in found]
        if missing:
            raise ParameterError(
                f"the model has no custom numeric 'rolling-resistance-{missing[0]}' (f, r): is it "
                "exported by castorlab.export_mjcf?"
            )
        unknown = sorted(set(found) - set(self.wheels.wheels))
        if unknown:
            raise ParameterError(
                f"custom numeric 'rolling-resistance-{unknown[0]}': the model has no wheel {unknown[0]!r}"
            )
        values = np.array([found[w] for w in self.wheels.wheels])
        self.coefficients, self.radii = values[:, 0], values[:, 1]
        bodies = self.wheels.bodies
        self._targets = bodies if free_axle else model.body_parentid[bodies]

    def wrenches(self, data):
        """castorlab's rolling-resistance force and moment on each wheel.

        Parameters
        ----------
        data : mujoco.MjData
            The state.

        Returns
        -------
        force : ndarray (n_wheels, 3), N
            Drag ``-f N sigma u`` at the contact point, ``u = unit(s x n)``, ``sigma`` the smooth
            sign of the wheel centre's speed along u.
        moment : ndarray (n_wheels, 3), N m
            ``f N r sigma (u x n)``: the normal force acting ``f r`` ahead of the contact point.
        point : ndarray (n_wheels, 3), m
            Where the drag acts.
        normal : ndarray (n_wheels,), N
            The normal forces used.
        """
        normal, _force, point = self.wheels.contacts(data)
        up = np.array([0.0, 0.0, 1.0])
        u = np.cross(data.xaxis[self.wheels.spin_joints], up)
        length = np.linalg.norm(u, axis=1, keepdims=True)
        # a wheel lying flat (or a state not yet computed: call mj_forward first) has no rolling direction
        u = np.divide(u, length, out=np.zeros_like(u), where=length > 1e-12)
        velocity = np.empty((len(self.wheels.wheels), 6))
        mujoco = self._mujoco
        for k, body in enumerate(self.wheels.bodies):
            mujoco.mj_objectVelocity(self.model, data, mujoco.mjtObj.mjOBJ_BODY, int(body), velocity[k], 0)
        sigma = np.tanh(np.sum(velocity[:, 3:] * u, axis=1) / ROLLING_SPEED)
        scale = self.coefficients * normal * sigma
        force = -scale[:, None] * u
        moment = (scale * self.radii)[:, None] * np.cross(u, up)
        return force, moment, point, normal

    def apply(self, data) -> None:
        """Write the wrenches into ``data.xfrc_applied`` (the rows of the bodies they act on only).

        Parameters
        ----------
        data : mujoco.MjData
            The state; call before each ``mj_step`` (the normal forces are the last step's).
        """
        force, moment, point, _normal = self.wrenches(data)
        bodies = self._targets
        arm = point - data.xipos[bodies]
        data.xfrc_applied[bodies, :3] = force
        data.xfrc_applied[bodies, 3:] = moment + np.cross(arm, force)


@dataclass(frozen=True, repr=False)
class PushRun(ResultMixin):
    """What happened while a model was pushed, sampled at every control step.

    Attributes
    ----------
    time : ndarray (n,), s
        Time since the start.
    position : ndarray (n, 2), m
        Chassis origin (rear-axle midpoint) on the floor.
    heading : ndarray (n,), rad
        Chassis heading from the world x axis, counter-clockwise, unwrapped.
    speed : ndarray (n,), m/s
        Forward speed of the chassis origin.
    push_force : ndarray (n,), N
        The push along the chassis' heading at the handle.
    free_moment : ndarray (n,), N m
        The yaw moment the caregiver adds (0 when the heading is left free).
    normal_force : ndarray (n, n_wheels), N
        Each wheel's normal force (wheels as in :attr:`wheels`).
    lateral_force : ndarray (n, n_wheels), N
        The floor's force on each wheel along its t (to the right of the rolling direction).
    swivel : ndarray (n, n_castors), rad
        Each castor's swivel angle (castors as in :attr:`castors`).
    wheels : tuple of str
        Wheel names.
    castors : tuple of str
        Castor names.
    """

    time: np.ndarray
    position: np.ndarray
    heading: np.ndarray
    speed: np.ndarray
    push_force: np.ndarray
    free_moment: np.ndarray
    normal_force: np.ndarray
    lateral_force: np.ndarray
    swivel: np.ndarray
    wheels: tuple
    castors: tuple

    _VECTORS = ()

    def mean(self, name: str, after: float):
        """Time average of a field from time ``after`` on.

        Parameters
        ----------
        name : str
            A field of the run (``'push_force'``, ``'lateral_force'``, ...).
        after : float, s
            Start of the window.

        Returns
        -------
        float or ndarray
            The average, in the field's unit (per wheel or castor for those fields).
        """
        window = self.time >= after
        if not np.any(window):
            raise ParameterError(f"after = {after!r} s: the run ends at {float(self.time[-1]):.4g} s")
        return np.mean(getattr(self, name)[window], axis=0)


def _joints(mujoco, model, prefix: str) -> list[tuple[str, int]]:
    """(name without the prefix, joint id) of the joints named ``prefix...``, in the model's order."""
    found = []
    for j in range(model.njnt):
        name = _name(mujoco, model, mujoco.mjtObj.mjOBJ_JOINT, j)
        if name.startswith(prefix):
            found.append((name[len(prefix) :], j))
    return found


def _roll_straight(mujoco, model, data, chassis: int, speed: float) -> None:
    """The chassis moving straight ahead at ``speed``, each wheel spinning to roll with it."""
    forward = data.xmat[chassis].reshape(3, 3)[:, 0]
    free = model.jnt_dofadr[model.body_jntadr[chassis]]
    data.qvel[free : free + 3] = forward * speed
    up = np.array([0.0, 0.0, 1.0])
    for wheel, j in _joints(mujoco, model, "spin-"):
        geom = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, f"wheel-{wheel}")
        radius = float(model.geom_size[geom][0]) if geom >= 0 else 1.0
        # no slip at the rim point below the centre: omega (a x n) = v / r forward, a the spin axis
        data.qvel[model.jnt_dofadr[j]] = speed / radius * float(np.cross(data.xaxis[j], up) @ forward)
    mujoco.mj_forward(model, data)


class _Caregiver:
    """Push along the heading at a handle (PI on the vehicle's speed) and a free moment (PID on heading).

    The speed is that of the whole vehicle's centre of mass, which the chassis' bounce on its
    springs does not shake; gains scale with the vehicle's mass and yaw inertia.
    """

    def __init__(self, model, data, chassis: int, site: int, speed: float, hold, dt: float):
        self.chassis, self.site, self.speed, self.hold, self.dt = chassis, site, speed, hold, dt
        mass = float(np.sum(model.body_mass))
        yaw = float(np.sum(model.body_mass * np.sum(data.xipos[:, :2] ** 2, axis=1)) + np.sum(model.body_inertia[:, 2]))
        self.kp, self.ki = 10.0 * mass, 25.0 * mass
        self.kh, self.kd, self.kih = 100.0 * yaw, 20.0 * yaw, 200.0 * yaw
        self.heading0 = self.heading = self._raw(data)
        self.speed_sum = self.heading_sum = 0.0
        self.force = self.moment = self.current = 0.0

    def _raw(self, data) -> float:
        x_axis = data.xmat[self.chassis].reshape(3, 3)[:, 0]
        return math.atan2(x_axis[1], x_axis[0])

    def forward(self, data) -> np.ndarray:
        """The chassis' heading as a horizontal unit vector."""
        frame = data.xmat[self.chassis].reshape(3, 3)
        forward = np.array([frame[0, 0], frame[1, 0], 0.0])
        return forward / np.linalg.norm(forward)

    def act(self, mujoco, model, data) -> None:
        """Update the push and the free moment from the state and add them to ``xfrc_applied``."""
        forward = self.forward(data)
        mujoco.mj_subtreeVel(model, data)
        self.current = float(data.subtree_linvel[self.chassis] @ forward)
        self.heading += math.remainder(self._raw(data) - self.heading, 2 * math.pi)  # unwrapped
        error = self.speed - self.current
        self.speed_sum += error * self.dt
        self.force = self.kp * error + self.ki * self.speed_sum
        self.moment = 0.0
        if self.hold is True or (self.hold is not False and data.time < float(self.hold)):
            deviation = self.heading - self.heading0
            self.heading_sum += deviation * self.dt
            yaw_rate = float(data.cvel[self.chassis][2])
            self.moment = -self.kh * deviation - self.kd * yaw_rate - self.kih * self.heading_sum
        push = self.force * forward
        arm = data.site_xpos[self.site] - data.xipos[self.chassis]
        data.xfrc_applied[self.chassis, :3] += push
        data.xfrc_applied[self.chassis, 3:] += np.cross(arm, push) + np.array([0.0, 0.0, self.moment])


def push(
    model,
    *,
    handle: str,
    speed: float = 0.83,
    duration: float = 5.0,
    hold_heading=True,
    rolling: RollingResistance | None = None,
    control_step: float = 2e-3,
    data=None,
) -> PushRun:
    """Push an exported model straight at a handle site at constant speed.

    A caregiver's push along the chassis' heading at ``handle-<handle>`` holds the speed (PI
    control); with ``hold_heading`` a free moment holds the heading (PID), as castorlab's steady
    state asks; without it the vehicle goes where its wheels take it. It starts from the model's
    reference pose, rolling straight at ``speed``.

    Parameters
    ----------
    model : mujoco.MjModel
        An exported model (:func:`castorlab.export_mjcf`).
    handle : str
        The handle's name (the site ``handle-<handle>``).
    speed : float, m/s, optional
        Speed held (default 0.83).
    duration : float, s, optional
        Simulated time (default 5).
    hold_heading : bool or float, optional
        Hold the heading with a free moment: True (default) throughout, False never, a number
        for that many seconds (s) and then let go (the push goes on).
    rolling : RollingResistance or None, optional
        castorlab's rolling resistance; default: the model's, if it carries the coefficients.
    control_step : float, s, optional
        Period of the caregiver's control (default 2e-3; rounded to whole model steps).
    data : mujoco.MjData, optional
        Start from this state instead (it is advanced in place).

    Returns
    -------
    PushRun
        The run, sampled every control step.
    """
    mujoco = _mujoco("pushing an exported model")
    site = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, f"handle-{handle}")
    chassis = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "chassis")
    if site < 0 or chassis < 0:
        raise ParameterError(f"handle = {handle!r}: the model has no site 'handle-{handle}' on a body 'chassis'")
    if hold_heading is not True and hold_heading is not False:
        hold_heading = check_scalar("hold_heading", hold_heading, "nonnegative", "time")
    if rolling is None and any(
        _name(mujoco, model, mujoco.mjtObj.mjOBJ_NUMERIC, i).startswith("rolling-resistance-")
        for i in range(model.nnumeric)
    ):
        rolling = RollingResistance(model)
    substeps = max(1, round(check_scalar("control_step", control_step, "positive", "time") / model.opt.timestep))
    if data is None:
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        _roll_straight(mujoco, model, data, chassis, check_scalar("speed", speed, "nonnegative", "speed"))
    caregiver = _Caregiver(model, data, chassis, site, speed, hold_heading, substeps * model.opt.timestep)
    wheels = WheelContacts(model)
    castors = _joints(mujoco, model, "swivel-")
    swivel_adr = np.array([model.jnt_qposadr[j] for _name_, j in castors], dtype=int)
    steps = max(1, round(check_scalar("duration", duration, "positive", "time") / caregiver.dt))
    record: dict[str, list] = {
        k: []
        for k in (
            "time",
            "position",
            "heading",
            "speed",
            "push_force",
            "free_moment",
            "normal_force",
            "lateral_force",
            "swivel",
        )
    }
    for _ in range(steps):
        data.xfrc_applied[:] = 0.0
        if rolling is not None:
            rolling.apply(data)
        caregiver.act(mujoco, model, data)
        mujoco.mj_step(model, data, nstep=substeps)
        normal, contact_force, _point = wheels.contacts(data)
        lateral = np.sum(contact_force * wheels.directions(data, caregiver.forward(data))[1], axis=1)
        for key, value in (
            ("time", data.time),
            ("position", data.xpos[chassis][:2].copy()),
            ("heading", caregiver.heading),
            ("speed", caregiver.current),
            ("push_force", caregiver.force),
            ("free_moment", caregiver.moment),
            ("normal_force", normal),
            ("lateral_force", lateral),
            ("swivel", data.qpos[swivel_adr]),
        ):
            record[key].append(value)
    return PushRun(
        **{k: np.array(v) for k, v in record.items()}, wheels=wheels.wheels, castors=tuple(name for name, _j in castors)
    )
