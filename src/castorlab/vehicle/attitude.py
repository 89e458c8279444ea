"""The chassis' attitude from the castors' rises (spec section 10).

The height of a castor's mount point D changes with its swivel (a tilted axis), so the chassis
pitches on three wheels, and pitches and rolls on more, as the castors turn: :func:`attitude` is
that turn from level, with every castor at swivel 0, and :func:`tilt_point` turns a chassis point
with it about the rear axle. The chair's equations (:mod:`castorlab.vehicle.equations`) solve
once level and once more with the chassis turned.
"""

from __future__ import annotations

from ..castor.frames import rotate_chassis
from .chair import Chair

__all__ = ["attitude", "tilt_point"]


def tilt_point(xp, chair, pitch, roll, p):
    """A chassis point turned with the chassis about the rear axle (at the rear wheels' height).

    Parameters
    ----------
    xp : types.SimpleNamespace
        A number namespace of :mod:`castorlab.numbers`.
    chair : Chair
        The chair (its rear wheel radius, m).
    pitch, roll : float or ndarray, rad
        The chassis' turn about b2 and b1.
    p : tuple of 3 float or ndarray, m
        The point with the chassis level.

    Returns
    -------
    tuple of 3 float or ndarray, m
    """
    h = chair.rear_radius
    q = rotate_chassis(xp, pitch, roll, (p[0], p[1], p[2] - h))
    return q[0], q[1], q[2] + h


def attitude(xp, chair: Chair, level):
    """The chassis' pitch and roll (rad) from the castors' rises: the stiffness-weighted plane of the contacts.

    Parameters
    ----------
    xp : types.SimpleNamespace
        A number namespace of :mod:`castorlab.numbers`.
    chair : Chair
    level : sequence of Frames
        Each castor's frames with the chassis level (:func:`castorlab.castor.frames.castor_frames`).

    Returns
    -------
    tuple
        ``(pitch, roll)``: the chassis' turn about b2 and b1, rad.

    Notes
    -----
    The chassis settles so that its wheels' springs take the castors' rises ``dh_i`` with no change
    of the loads they carry: the plane ``z = a + p x + q y`` that fits ``-dh_i`` weighted by the
    wheels' stiffnesses (``z`` the chassis' downward displacement). On three wheels it passes
    through the three contacts: the rear ones hold the axle, and the chassis pitches by
    ``-dh / x_C`` about b2 (a rise of D lifts the front), whatever the stiffnesses. The chassis turns
    by ``p`` about b2 and by ``-q`` about b1.
    """
    half = chair.half
    points = [(0.0, half, chair.rear_stiffness, 0.0), (0.0, -half, chair.rear_stiffness, 0.0)]
    points += [
        (part.x + g.r_c[0], part.y + g.r_c[1], part.stiffness, -g.r_c[2] - part.height)
        for g, part in zip(level, chair.castors)
    ]
    s = {key: 0.0 for key in ("1", "x", "y", "xx", "xy", "yy", "h", "hx", "hy")}
    for x, y, k, dh in points:
        h = -k * dh
        for key, value in (
            ("1", k),
            ("x", k * x),
            ("y", k * y),
            ("xx", k * x * x),
            ("xy", k * x * y),
            ("yy", k * y * y),
            ("h", h),
            ("hx", h * x),
            ("hy", h * y),
        ):
            s[key] = s[key] + value
    c00 = s["xx"] * s["yy"] - s["xy"] * s["xy"]
    c01 = s["xy"] * s["y"] - s["x"] * s["yy"]
    c02 = s["x"] * s["xy"] - s["xx"] * s["y"]
    det = s["1"] * c00 + s["x"] * c01 + s["y"] * c02
    p = s["h"] * c01 + s["hx"] * (s["1"] * s["yy"] - s["y"] * s["y"]) + s["hy"] * (s["y"] * s["x"] - s["1"] * s["xy"])
    q = s["h"] * c02 + s["hx"] * (s["x"] * s["y"] - s["1"] * s["xy"]) + s["hy"] * (s["1"] * s["xx"] - s["x"] * s["x"])
    return p / det, -q / det
