"""URDF for ROS and Gazebo: the same bodies, joints and frames as the MJCF, without the contact settings.

:func:`export_urdf` writes the :class:`~castorlab.export.geometry.Assembly` of a vehicle as a
URDF robot with the MJCF's names (``docs/export.md``): the link ``chassis``; for every wheel a
link ``hub-<wheel>`` on the prismatic joint ``suspension-<wheel>`` and a link ``wheel-<wheel>``
on the continuous joint ``spin-<wheel>``; for every castor a link ``fork-<castor>`` on the
continuous joint ``swivel-<castor>`` about the canted swivel axis; and for every handle a
massless link ``handle-<name>`` on a fixed joint (URDF has no sites).

URDF holds no spring, no contact and no rolling resistance. With ``gazebo=True`` (default) the
file carries Gazebo's URDF extensions (``<gazebo reference=...>``, read by SDFormat's URDF
parser): each suspension joint's ``springStiffness`` and ``springReference``, and each wheel's
friction ``mu1``/``mu2`` and contact stiffness ``kp``/``kd``. Rolling resistance needs a plugin
or a node that applies castorlab's law each step (as :class:`castorlab.export.runtime.RollingResistance`
does in MuJoCo). The wheel's collision is a thin cylinder, so that it touches the ground near
the rim point when cambered.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from .geometry import Assembly, Inertial, assembly, rotation_rpy
from .mjcf import FRICTION

__all__ = ["export_urdf", "urdf_document", "CONTACT_STIFFNESS"]

#: N/m: Gazebo contact stiffness ``kp`` of each wheel, stiff against its suspension spring (a
#: thousand times castorlab's default wheel stiffness), so that the spring sets the load sharing
CONTACT_STIFFNESS = 5e7


def _num(value) -> str:
    text = f"{float(value):.12g}"
    return "0" if text in ("-0", "0") else text


def _vec(values) -> str:
    return " ".join(_num(v) for v in np.ravel(values))


def _z_to(axis) -> np.ndarray:
    """A rotation whose z axis is ``axis`` (for URDF cylinders, which lie along z)."""
    z = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def _inertial(link, inertial: Inertial, origin, frame) -> None:
    local = frame.T @ (inertial.center - origin)
    tensor = frame.T @ inertial.inertia @ frame
    element = ET.SubElement(link, "inertial")
    ET.SubElement(element, "origin", xyz=_vec(local), rpy="0 0 0")
    ET.SubElement(element, "mass", value=_num(inertial.mass))
    ET.SubElement(
        element,
        "inertia",
        ixx=_num(tensor[0, 0]),
        ixy=_num(tensor[0, 1]),
        ixz=_num(tensor[0, 2]),
        iyy=_num(tensor[1, 1]),
        iyz=_num(tensor[1, 2]),
        izz=_num(tensor[2, 2]),
    )


def _joint(robot, name: str, kind: str, parent: str, child: str, xyz, rpy=(0.0, 0.0, 0.0), axis=None):
    joint = ET.SubElement(robot, "joint", name=name, type=kind)
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=child)
    ET.SubElement(joint, "origin", xyz=_vec(xyz), rpy=_vec(rpy))
    if axis is not None:
        ET.SubElement(joint, "axis", xyz=_vec(axis))
    return joint


def _wheel_shapes(link, wheel, axis_local) -> None:
    rpy = _vec(rotation_rpy(_z_to(axis_local)))
    for tag, width in (
        ("visual", max(0.24 * wheel.radius, 0.016)),
        ("collision", min(max(0.04 * wheel.radius, 1e-3), 6e-3)),
    ):
        element = ET.SubElement(link, tag)
        ET.SubElement(element, "origin", xyz="0 0 0", rpy=rpy)
        ET.SubElement(ET.SubElement(element, "geometry"), "cylinder", radius=_num(wheel.radius), length=_num(width))


def _suspension(robot, wheel, parent: str, xyz, gravity: float) -> None:
    hub = ET.SubElement(robot, "link", name=f"hub-{wheel.name}")
    _inertial(hub, wheel.hub, np.asarray(xyz, dtype=float), np.eye(3))
    joint = _joint(
        robot, f"suspension-{wheel.name}", "prismatic", parent, f"hub-{wheel.name}", xyz, axis=(0.0, 0.0, 1.0)
    )
    travel = 4.0 * abs(wheel.sinkage) + 0.01
    ET.SubElement(
        joint,
        "limit",
        lower=_num(-travel),
        upper=_num(travel),
        effort=_num(10 * wheel.normal_force + 100),
        velocity="10",
    )
    share = max(wheel.normal_force / gravity, wheel.hub.mass)
    ET.SubElement(joint, "dynamics", damping=_num(2 * np.sqrt(wheel.stiffness * share)), friction="0")


def _gazebo(robot, parts: Assembly) -> None:
    for wheel in parts.wheels:
        joint = ET.SubElement(robot, "gazebo", reference=f"suspension-{wheel.name}")
        ET.SubElement(joint, "springStiffness").text = _num(wheel.stiffness)
        ET.SubElement(joint, "springReference").text = _num(-wheel.sinkage)
        link = ET.SubElement(robot, "gazebo", reference=f"wheel-{wheel.name}")
        for tag, value in (
            ("mu1", FRICTION),
            ("mu2", FRICTION),
            ("kp", CONTACT_STIFFNESS),
            ("kd", 2 * np.sqrt(CONTACT_STIFFNESS * max(wheel.normal_force / parts.gravity, 0.1))),
            ("minDepth", 0.0),
        ):
            ET.SubElement(link, tag).text = _num(value)


def urdf_document(parts: Assembly, *, gazebo: bool = True) -> str:
    """The URDF text of an assembly.

    Parameters
    ----------
    parts : Assembly
        From :func:`castorlab.export.geometry.assembly`.
    gazebo : bool, optional
        Add Gazebo's URDF extensions for springs, friction and contact stiffness (default True).

    Returns
    -------
    str
        The document, UTF-8 text with an XML declaration.
    """
    robot = ET.Element("robot", name=parts.name or "castorlab-vehicle")
    robot.append(
        ET.Comment(
            f" castorlab export; chassis level when {parts.level}; names and what to add: castorlab docs/export.md "
        )
    )
    chassis = ET.SubElement(robot, "link", name="chassis")
    _inertial(chassis, parts.chassis, np.zeros(3), np.eye(3))
    for handle in parts.handles:
        ET.SubElement(robot, "link", name=f"handle-{handle.name}")
        _joint(robot, f"fix-handle-{handle.name}", "fixed", "chassis", f"handle-{handle.name}", handle.position)
    for wheel in parts.rear_wheels:
        _suspension(robot, wheel, "chassis", wheel.center, parts.gravity)
        link = ET.SubElement(robot, "link", name=f"wheel-{wheel.name}")
        _inertial(link, wheel.body, wheel.center, np.eye(3))
        _wheel_shapes(link, wheel, wheel.spin_axis)
        _joint(
            robot,
            f"spin-{wheel.name}",
            "continuous",
            f"hub-{wheel.name}",
            f"wheel-{wheel.name}",
            (0, 0, 0),
            axis=wheel.spin_axis,
        )
    for castor in parts.castors:
        wheel, frame, mount = castor.wheel, castor.frame, castor.mount
        _suspension(robot, wheel, "chassis", mount, parts.gravity)
        fork = ET.SubElement(robot, "link", name=f"fork-{castor.name}")
        _inertial(fork, castor.fork, mount, frame)
        _joint(
            robot,
            f"swivel-{castor.name}",
            "continuous",
            f"hub-{wheel.name}",
            f"fork-{castor.name}",
            (0, 0, 0),
            rpy=rotation_rpy(frame),
            axis=(0.0, 0.0, 1.0),
        )
        link = ET.SubElement(robot, "link", name=f"wheel-{wheel.name}")
        _inertial(link, wheel.body, wheel.center, frame)
        axis_local = frame.T @ wheel.spin_axis
        _wheel_shapes(link, wheel, axis_local)
        _joint(
            robot,
            f"spin-{wheel.name}",
            "continuous",
            f"fork-{castor.name}",
            f"wheel-{wheel.name}",
            frame.T @ (wheel.center - mount),
            axis=axis_local,
        )
    if gazebo:
        _gazebo(robot, parts)
    ET.indent(robot, space="  ")
    return '<?xml version="1.0" encoding="utf-8"?>\n' + ET.tostring(robot, encoding="unicode") + "\n"


def export_urdf(
    vehicle,
    path=None,
    *,
    gazebo: bool = True,
    level_handle="side-bar",
    speed=0.83,
    hub_mass=None,
    rear_wheel_mass=None,
    roll_inertia=None,
    pitch_inertia=None,
) -> str:
    """The vehicle as a URDF robot (ROS, Gazebo), with the geometry of :func:`castorlab.export_mjcf`.

    Parameters
    ----------
    vehicle : Vehicle
        One vehicle (no array-valued fields).
    path : path-like, optional
        Where to write the document; None only returns it.
    gazebo : bool, optional
        Add Gazebo's URDF extensions: suspension springs, wheel friction and contact stiffness
        (default True).
    level_handle : str, Handle or None, optional
        The springs' references put the chassis level when pushed straight at this handle
        (default ``'side-bar'``; at rest without it). See :func:`castorlab.export.geometry.assembly`.
    speed : float, m/s, optional
        Speed of that push (default 0.83).
    hub_mass, rear_wheel_mass : float, kg, optional
        Masses of each wheel's hub and of each rear wheel (defaults: 1 % and 2 % of the
        vehicle's mass), taken out of the chassis.
    roll_inertia, pitch_inertia : float, kg m^2, optional
        The vehicle's inertia about x and y through its centre of mass (default: its yaw inertia).

    Returns
    -------
    str
        The URDF document.

    Examples
    --------
    >>> import castorlab
    >>> text = castorlab.export_urdf(castorlab.Vehicle.preset("proof-of-concept-3-wheel"))
    >>> '<joint name="swivel-front" type="continuous">' in text
    True
    """
    parts = assembly(
        vehicle,
        level_handle=level_handle,
        speed=speed,
        hub_mass=hub_mass,
        rear_wheel_mass=rear_wheel_mass,
        roll_inertia=roll_inertia,
        pitch_inertia=pitch_inertia,
    )
    text = urdf_document(parts, gazebo=gazebo)
    if path is not None:
        Path(path).write_text(text, encoding="utf-8")
    return text
