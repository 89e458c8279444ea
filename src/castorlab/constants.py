"""Physical constants and numerical tolerances, in one place.

Every tolerance that decides whether a state is *undefined* lives here, so
that the docs, the tests and the code agree on the limits.
"""

from __future__ import annotations

__all__ = ["GRAVITY", "FLAT_WHEEL_TOL", "MOMENT_ARM_TOL", "MAX_RANGE_SIZE"]

#: m/s^2: standard gravity, ample for rehabilitation engineering
GRAVITY = 9.81
#: cos(camber) below this means the wheel lies flat: rolling direction undefined
FLAT_WHEEL_TOL = 1e-9
#: |(r_C/D x t).w| below this times the castor's size counts as "no moment arm"
MOMENT_ARM_TOL = 1e-10

# ---------------------------------------------------------------------- size limits (docs/limits.md)
#: elements in one ``start:stop:step`` range (80 MB as floats); a longer range is refused
MAX_RANGE_SIZE = 10_000_000
