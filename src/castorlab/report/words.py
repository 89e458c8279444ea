"""The report's words: the glossary and the units of ratios (the sentences live in :mod:`castorlab.study.words`).

The report's first row, ``castorlab design`` and the app say the design through
:func:`castorlab.study.words.tilt_sentence`; it is imported here for the report's modules.
"""

from __future__ import annotations

from ..study.words import angle_text, number_text, side_of, tilt_sentence

__all__ = ["number_text", "angle_text", "side_of", "tilt_sentence", "GLOSSARY", "PER_LOAD", "NO_UNIT"]

#: the unit of a force (or moment) per newton of the castor's load, e.g. F_t/F_n (not "1")
PER_LOAD = "N per newton of load"
#: the unit of a pure number (a p-value, a t statistic)
NO_UNIT = "no unit"


#: every symbol and word of the report that a designer may not know: symbol -> meaning (spec sections 2-3)
GLOSSARY = {
    "cant": "tilt of the swivel axis in the frontal plane; positive tilts its top to the right (seen from behind), "
    "negative to the left",
    "rake": "tilt of the swivel axis in the side view; positive tilts its top forward",
    "swivel": "the angle the fork has turned about the swivel axis; 0 when the wheel trails straight behind the "
    "axis while the chair rolls forward, positive counter-clockwise seen from above",
    "trail": "distance between the swivel axis and the wheel's axle (how far the wheel trails behind the axis)",
    "stem length": "distance along the swivel axis from the mount point D down to the fork arm",
    "D": "the mount point: where the swivel axis meets the chair's frame (top of the castor stem); with a tilted "
    "axis it rises and falls as the fork turns",
    "A": "the center of the castor wheel (its axle)",
    "C": "the contact point of the castor wheel on the ground",
    "w": "unit vector along the swivel axis, pointing up",
    "s": "unit vector along the wheel's axle (spin axis)",
    "l": "unit vector in the wheel's rolling direction, along the ground",
    "t": "unit vector across the rolling direction, along the ground, to the right of l",
    "n": "unit vector normal to the ground, pointing up",
    "b1, b2, b3": "the chair's axes: forward, left, up",
    "F_C": "the force of the ground on the castor wheel at C (F_t t + F_n n + F_l l)",
    "F_n": "normal force: the castor's load on the ground, N",
    "F_t": "lateral force: the sideways force of the ground on the castor wheel, along t, N",
    "F_l": "longitudinal force of the ground on the castor wheel, along l: the rolling resistance, N",
    "F_t/F_n": "lateral force per newton of load on the castor (N per N)",
    "f_r": "rolling-resistance coefficient: rolling-resistance force per newton of load (N per N)",
    "free moment": "the twist the caregiver's hands add about the vertical to keep the chair going straight, N m "
    "(positive counter-clockwise seen from above); zero is the design goal",
    "push force": "the forward force the caregiver pushes with, N",
    "neutral orientation": "the swivel angle at which D is lowest: the orientation a tilted castor turns to at "
    "rest, since turning it away lifts the chair",
    "swivel bending moment": "the moment that bends the castor stem in the swivel bearing (the part of the "
    "bearing's moment across the swivel axis), N m",
    "wheel-bearing axial load": "the force along the wheel's axle on the wheel bearing, N",
    "cosine approximation": "F_t = cant F_n cos(swivel), the simple formula the full model is compared with",
    "grade": "slope along the direction of travel; positive uphill",
    "eigenvalue": "a rate of the motion linearized about straight running; a negative real part means "
    "disturbances die out (stable), in 1/s",
    "shimmy": "the castor oscillating about its swivel axis while rolling",
}
