"""Shared runs of the exported models: each vehicle pushed once per session (a run takes a second or two).

MuJoCo is in the test extra: these tests run in CI, they are not skipped without it.
"""

from __future__ import annotations

import functools
import os
from dataclasses import replace

# MuJoCo picks its OpenGL when first imported: offscreen EGL (the gallery example renders with it in
# the same test process); without a display, its default (GLFW) cannot render
os.environ.setdefault("MUJOCO_GL", "egl")

from castorlab import Castor, Vehicle, zero_moment_cant

#: vehicle preset -> handle it is pushed at (the differential-drive robot is pushed by its drive, at its axle)
HANDLES = {
    "proof-of-concept-3-wheel": "side-bar",
    "conventional-4-wheel": "side-bar",
    "differential-drive-robot": "drive",
}
#: s: how long a check pushes, and from when it averages (the caregiver settles to 1e-4 in about 3 s)
DURATION, SETTLED = 4.5, 3.0


def vehicle(name: str, cant, *, with_mass: bool = False) -> Vehicle:
    """The preset with castor 0 at ``cant`` (a number, rad, or ``'designed'``: the zero-moment cant)."""
    chair = Vehicle.preset(name)
    if with_mass:
        mounts = tuple(
            replace(m, castor=Castor.preset(m.castor.name, with_mass=True).replace(cant=m.castor.cant))
            for m in chair.castors
        )
        chair = chair.replace(castors=mounts)
    if cant == "designed":
        cant = float(zero_moment_cant(chair, handle=HANDLES[name], castor_index=0).cant)  # castor 0 alone
    return chair.with_castor(0, cant=float(cant))


def pushed(name: str, cant, with_mass: bool = False, hold_heading=True, duration: float = DURATION):
    """(vehicle, run): the exported preset pushed at its handle at 0.83 m/s (once per set of arguments)."""
    return _pushed(name, cant, bool(with_mass), hold_heading, float(duration))


@functools.cache
def _pushed(name, cant, with_mass, hold_heading, duration):
    from castorlab.export.mjcf import export_mjcf
    from castorlab.export.runtime import load_model, push

    chair = vehicle(name, cant, with_mass=with_mass)
    model = load_model(export_mjcf(chair, level_handle=HANDLES[name]))
    return chair, push(model, handle=HANDLES[name], speed=0.83, duration=duration, hold_heading=hold_heading)
