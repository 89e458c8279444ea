"""Physical constants and numerical tolerances, in one place.

Every tolerance that decides whether a state is *undefined* lives here, so
that the docs, the tests and the code agree on the limits.
"""

from __future__ import annotations

__all__ = ["GRAVITY", "FLAT_WHEEL_TOL", "MOMENT_ARM_TOL", "LIFT_OFF_TOL", "WHEEL_STIFFNESS"]

#: m/s^2: standard gravity, ample for rehabilitation engineering
GRAVITY = 9.81
#: cos(camber) below this means the wheel lies flat: rolling direction undefined
FLAT_WHEEL_TOL = 1e-9
#: |(r_C/D x t).w| below this times the castor's size counts as "no moment arm"
MOMENT_ARM_TOL = 1e-10
#: a normal force below -LIFT_OFF_TOL times the vehicle's weight is a lift-off; between that
#: and zero it is zero to rounding (reported as 0 N)
LIFT_OFF_TOL = 1e-9
#: N/m: default vertical stiffness of each wheel (tyre in series with the frame): 50 kN/m, 2 mm
#: under 100 N, a plausible value for a manual wheelchair, not measured. It only matters with
#: more than three wheels (three are statically determinate).
WHEEL_STIFFNESS = 50e3
