"""The named vehicles: wheelchairs, a trolley, a rollator, a robot, and where their numbers come from.

:meth:`Vehicle.preset(name) <castorlab.vehicle.model.Vehicle.preset>` builds one;
:func:`vehicle_presets` lists them with their sources. The proof-of-concept chair is calibrated to
the published figures (spec section 7): its center of mass to the castor load at rest, its rear
rolling resistance to the pull of the control condition
(:data:`CALIBRATED_REAR_ROLLING_RESISTANCE`, the root :func:`calibrate_rear_rolling_resistance` finds).
"""

from __future__ import annotations

from ..castor.design import Castor
from ..constants import GRAVITY
from .model import CastorMount, Handle, RearAxle, Vehicle

__all__ = [
    "VEHICLE_PRESETS",
    "vehicle_presets",
    "PUBLISHED_CASTOR_LOAD",
    "PUBLISHED_PULL",
    "CALIBRATED_REAR_ROLLING_RESISTANCE",
    "calibrate_rear_rolling_resistance",
]


#: the proof of concept's published castor load at rest (N, spec section 7), the preset's center of
#: mass is calibrated to
PUBLISHED_CASTOR_LOAD = 48.9
#: the proof of concept's published pull of the control condition (N, spec section 7), the preset's rear rolling
#: resistance is calibrated to
PUBLISHED_PULL = 4.55
#: the proof-of-concept preset's rear rolling resistance (dimensionless): the value with which the
#: control condition pulls the published 4.55 N. :func:`calibrate_rear_rolling_resistance` solves for
#: it (a root search over the whole-body balance, 0.1 s: too slow for every process that opens the
#: preset), and a test holds this number to that solution
CALIBRATED_REAR_ROLLING_RESISTANCE = 0.006583426606435996


def _proof_of_concept(rear_fr=None) -> Vehicle:
    castor = Castor.preset("reference-treadmill")
    mount_x, trail = 0.42, castor.trail
    mass = 54.0  # 40 kg load (published) on a chair of about 14 kg (assumed)
    castor_fr = 0.025  # published mean (spec section 7)
    # calibrations, not predictions: the center of mass puts the published 48.9 N on the castor at
    # rest (a kitchen scale), and the rear rolling resistance makes the pull of the control
    # condition (vertical axis, pulled at the rear handles, 0.95 m up) the published 4.55 N
    # with the whole-body balance, in which the pull itself loads the castor
    com_x = PUBLISHED_CASTOR_LOAD / (mass * GRAVITY) * (mount_x - trail)
    chair = Vehicle(
        rear_axle=RearAxle(
            track_width=0.55,
            wheel_radius=0.3,
            rolling_resistance=CALIBRATED_REAR_ROLLING_RESISTANCE if rear_fr is None else rear_fr,
        ),
        castors=(CastorMount(castor, x=mount_x, y=0.0, rolling_resistance=castor_fr, name="front"),),
        mass=mass,
        center_of_mass=(com_x, 0.0, 0.45),
        yaw_inertia=4.0,
        handles=(
            Handle("rear-left", -0.05, 0.22, 0.95),
            Handle("rear-right", -0.05, -0.22, 0.95),
            Handle("rear-center", -0.05, 0.0, 0.95),
            Handle("side-bar", 0.0, -0.40, 1.0),
        ),
        name="proof-of-concept-3-wheel",
    )
    return chair


def calibrate_rear_rolling_resistance() -> float:
    """The rear rolling resistance with which the proof-of-concept chair's control pulls the published 4.55 N.

    The control condition: the castor vertical, pulled at the rear handles 0.95 m up, the
    whole-body balance (the pull itself loads the castor).

    Returns
    -------
    float
        The coefficient (dimensionless); :data:`CALIBRATED_REAR_ROLLING_RESISTANCE` holds it.
    """
    from ..roots import find_root
    from .steady import steady_state

    def excess(rear_fr):
        control = _proof_of_concept(float(rear_fr)).with_castor(0, cant=0.0)
        return float(steady_state(control, handle="rear-center").push_force) - PUBLISHED_PULL

    return float(find_root(excess, 0.0, 0.05, xtol=1e-15))


def _four_wheel() -> Vehicle:
    castor = Castor.preset("standard-wheelchair")
    return Vehicle(
        rear_axle=RearAxle(track_width=0.56, wheel_radius=0.305, rolling_resistance=0.008),
        castors=(
            CastorMount(castor, x=0.42, y=0.22, rolling_resistance=0.025, name="left"),
            CastorMount(castor, x=0.42, y=-0.22, rolling_resistance=0.025, name="right"),
        ),
        mass=90.0,
        center_of_mass=(0.12, 0.0, 0.5),
        yaw_inertia=7.5,
        handles=(
            Handle("rear-left", -0.08, 0.21, 0.95),
            Handle("rear-right", -0.08, -0.21, 0.95),
            Handle("rear-center", -0.08, 0.0, 0.95),
            Handle("side-bar", 0.0, -0.40, 1.0),
        ),
        name="conventional-4-wheel",
    )


def _shopping_trolley() -> Vehicle:
    # two 125 mm (5 in) swivel castors in front, two fixed wheels at the rear: the usual catalogue
    # sizes of a 100-litre supermarket trolley; trail and stem of a common 5 in plate castor
    castor = Castor(wheel_radius=0.0625, stem_length=0.09, trail=0.035, name="trolley-castor")
    mass = 36.0  # a 16 kg trolley with 20 kg of shopping (assumed)
    return Vehicle(
        rear_axle=RearAxle(track_width=0.50, wheel_radius=0.0625, rolling_resistance=0.015),
        castors=(
            CastorMount(castor, x=0.70, y=0.19, rolling_resistance=0.02, name="left"),
            CastorMount(castor, x=0.70, y=-0.19, rolling_resistance=0.02, name="right"),
        ),
        mass=mass,
        center_of_mass=(0.38, 0.0, 0.60),
        yaw_inertia=mass * (0.95**2 + 0.55**2) / 12,
        handles=(
            Handle("rear-center", -0.20, 0.0, 1.0),
            Handle("rear-right", -0.20, -0.22, 1.0),
            Handle("side", 0.35, -0.30, 0.90),
        ),
        name="shopping-trolley",
    )


def _rollator() -> Vehicle:
    # a four-wheeled rollator with 200 mm (8 in) wheels, the usual catalogue size: fixed rear wheels,
    # swivel castors in front; the user's hands press 5 kg onto the handles (assumed), lumped with
    # the 7.5 kg frame into one mass
    castor = Castor(wheel_radius=0.10, stem_length=0.08, trail=0.04, name="rollator-castor")
    frame, hands, hands_x = 7.5, 5.0, -0.03
    mass = frame + hands
    com = ((frame * 0.22 + hands * hands_x) / mass, 0.0, (frame * 0.45 + hands * 0.90) / mass)
    return Vehicle(
        rear_axle=RearAxle(track_width=0.56, wheel_radius=0.10, rolling_resistance=0.02),
        castors=(
            CastorMount(castor, x=0.45, y=0.25, rolling_resistance=0.025, name="left"),
            CastorMount(castor, x=0.45, y=-0.25, rolling_resistance=0.025, name="right"),
        ),
        mass=mass,
        center_of_mass=com,
        yaw_inertia=frame * (0.65**2 + 0.60**2) / 12 + hands * 0.24**2,
        handles=(
            Handle("rear-center", hands_x, 0.0, 0.90),
            Handle("rear-left", hands_x, 0.24, 0.90),
            Handle("rear-right", hands_x, -0.24, 0.90),
        ),
        name="rollator",
    )


def _differential_drive_robot() -> Vehicle:
    # a small indoor base: two driven wheels on one axle (the "rear axle") and one passive castor
    # ahead of it; the drive's traction acts on the ground at the axle midpoint (handle "drive",
    # z = 0) and the differential torque it can add is the free moment
    castor = Castor(wheel_radius=0.025, stem_length=0.04, trail=0.02, name="robot-castor")
    mass = 15.0  # base and payload (assumed)
    return Vehicle(
        rear_axle=RearAxle(track_width=0.30, wheel_radius=0.05, rolling_resistance=0.01),
        castors=(CastorMount(castor, x=0.22, y=0.0, rolling_resistance=0.03, name="castor"),),
        mass=mass,
        center_of_mass=(0.06, 0.0, 0.15),
        yaw_inertia=mass * (0.35**2 + 0.35**2) / 12,
        handles=(Handle("drive", 0.0, 0.0, 0.0),),
        name="differential-drive-robot",
    )


#: name -> (builder, where the numbers come from)
VEHICLE_PRESETS = {
    "proof-of-concept-3-wheel": (
        _proof_of_concept,
        "three-wheeled chair of the published proof of concept: one reference-treadmill castor (cant 0.1) on the "
        "sagittal plane, 40 kg load; the center of mass is calibrated to the published castor load at rest "
        "(48.9 N) and the rear rolling resistance to the published pull force of the control condition (4.55 N, "
        "vertical axis pulled at the rear handles, whole-body balance); track, positions, handle heights, chair "
        "mass (14 kg) and inertia are plausible choices, not published",
    ),
    "conventional-4-wheel": (
        _four_wheel,
        "a conventional four-wheeled manual wheelchair with two vertical castors and a 75 kg occupant; "
        "plausible dimensions, not measured",
    ),
    "shopping-trolley": (
        _shopping_trolley,
        "a supermarket trolley (about 100 litres) with two vertical 125 mm (5 in) swivel castors in front and two "
        "fixed wheels at the rear, 16 kg with 20 kg of shopping; wheel size from common catalogue sizes, the other "
        "dimensions, masses and rolling resistances plausible choices, not measured; handles at the rear bar and "
        "at the basket's right side",
    ),
    "rollator": (
        _rollator,
        "a four-wheeled rollator with 200 mm (8 in) wheels (the common catalogue size), vertical swivel castors in "
        "front and fixed rear wheels, a 7.5 kg frame and 5 kg of hand load on the handles lumped into the mass; "
        "dimensions and rolling resistances plausible choices, not measured; pushed with one hand at rear-right",
    ),
    "differential-drive-robot": (
        _differential_drive_robot,
        "a small indoor differential-drive base (15 kg with payload, 0.30 m track, 100 mm drive wheels) with one "
        "vertical 50 mm passive castor 0.22 m ahead of the drive axle; the drive's traction is the push at handle "
        "'drive' (axle midpoint, on the ground) and its differential torque is the free moment; plausible "
        "dimensions, not measured",
    ),
}


def vehicle_presets() -> dict[str, str]:
    """Names of the vehicle presets and where their numbers come from.

    Returns
    -------
    dict of str to str
        Preset name -> source; load one with :meth:`Vehicle.preset`.
    """
    return {name: source for name, (_builder, source) in VEHICLE_PRESETS.items()}
