"""Independent formulation of spec sections 2-3, for the tests only.

Written straight from the spec with rotation matrices, ``np.cross`` and the
full ten-unknown linear system solved point by point with
``numpy.linalg.solve``; it shares no code with castorlab's vectorized core.
"""

import numpy as np


def rx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def ry(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rz(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def tilt(pitch, roll=0.0):
    """The chassis turned by ``pitch`` about b2, then ``roll`` about b1 (spec section 10)."""
    return rx(roll) @ ry(pitch)


def point_geometry(cant, rake, bank, wheel_radius, stem_length, trail, lateral_trail, swivel, turn=None):
    """The castor's vectors at ``swivel``; ``turn`` (3 x 3) turns the chassis that carries it."""
    n = np.array([0.0, 0.0, 1.0])
    R = (np.eye(3) if turn is None else turn) @ rx(cant) @ ry(rake) @ rz(swivel)
    f1, f2, w = R[:, 0], R[:, 1], R[:, 2]
    s = np.cos(bank) * f2 + np.sin(bank) * w
    r_a = -trail * f1 - stem_length * w + lateral_trail * s
    u = n - (n @ s) * s
    r_c = r_a - wheel_radius * u / np.linalg.norm(u)
    l = np.cross(s, n)
    l /= np.linalg.norm(l)
    if l @ f1 < 0:
        l = -l
    t = np.cross(l, n)
    return dict(n=n, f1=f1, f2=f2, w=w, s=s, l=l, t=t, r_a=r_a, r_c=r_c)


def point_loads(
    cant,
    rake,
    bank,
    wheel_radius,
    stem_length,
    trail,
    lateral_trail,
    swivel,
    normal_force,
    rolling_resistance,
    turn=None,
    free_axle=False,
):
    """Solve the ten equations of spec section 3 for one state.

    Unknowns: x = [F_t, F_n, F_l, M_t, F_D (3), M_D (3)]; ``turn`` (3 x 3) turns the chassis;
    ``free_axle``: the drag is ``-f_r F_n cos(camber)`` (spec section 10) instead of ``-f_r F_n``.
    """
    g = point_geometry(cant, rake, bank, wheel_radius, stem_length, trail, lateral_trail, swivel, turn)
    n, l, t, w, r = g["n"], g["l"], g["t"], g["w"], g["r_c"]
    A = np.zeros((10, 10))
    b = np.zeros(10)
    # force balance F_D + F_t t + F_n n + F_l l = 0
    A[0:3, 0], A[0:3, 1], A[0:3, 2] = t, n, l
    A[0:3, 4:7] = np.eye(3)
    # moment balance about D: M_D + M_t t + r x (F_t t + F_n n + F_l l) = 0
    A[3:6, 0], A[3:6, 1], A[3:6, 2] = np.cross(r, t), np.cross(r, n), np.cross(r, l)
    A[3:6, 3] = t
    A[3:6, 7:10] = np.eye(3)
    A[6, 1], b[6] = 1.0, normal_force  # F_n given
    # F_l = -f_r F_n (the paper), or -f_r F_n cos(camber) for a wheel on a free bearing
    A[7, 2], A[7, 1] = 1.0, rolling_resistance * (np.linalg.norm(np.cross(g["s"], n)) if free_axle else 1.0)
    A[8, 3], A[8, 1] = 1.0, -rolling_resistance * wheel_radius  # M_t = f_r F_n r_w
    A[9, 7:10] = w  # M_D . w = 0
    x = np.linalg.solve(A, b)
    F_D, M_D = x[4:7], x[7:10]
    F_C = x[0] * t + x[1] * n + x[2] * l
    return dict(
        lateral_force=x[0],
        normal_force=x[1],
        longitudinal_force=x[2],
        rolling_resistance_moment=x[3],
        force_on_vehicle=-F_D,
        moment_on_vehicle=-M_D,
        contact_force=F_C,
        swivel_bending_moment=np.linalg.norm(M_D - (M_D @ w) * w),
        wheel_bearing_axial_load=F_C @ g["s"],
        wheel_bearing_radial_load=np.linalg.norm(F_C - (F_C @ g["s"]) * g["s"]),
        camber=np.arcsin(g["s"] @ n),
        moment_arm=np.cross(r, t) @ w,
        height=-r[2],
    )


def vehicle_residual(run, chair, keep, loads, swivel, handle="side-bar", gravity=9.81):
    """The six equations of the whole vehicle, assembled by hand from a simulated run (d'Alembert).

    The accelerations are finite differences of the run's speed and yaw rate; the rear wheels'
    rolling resistance uses the simulation's smooth sign (tanh over 0.02 m/s); ``loads`` are the
    castor's loads at the samples ``keep`` (force and moment on the vehicle at D), ``swivel`` its
    swivel angles there. Returns the residual (n, 6): forces (N) then moments about the origin (N m);
    it is zero where the run obeys the quasi-static balance with a massless castor.
    """
    v, r = run.speed[keep], run.yaw_rate[keep]
    v_dot, r_dot = np.gradient(run.speed, run.time)[keep], np.gradient(run.yaw_rate, run.time)[keep]
    m, (xc, yc, zc) = chair.mass, chair.center_of_mass
    ax, ay = v_dot - r_dot * yc - r * r * xc, v * r + r_dot * xc - r * r * yc
    axle, mount = chair.rear_axle, chair.castors[0]
    half, f, radius = axle.track_width / 2, axle.rolling_resistance, axle.wheel_radius
    d = np.stack(
        [np.full(v.shape, mount.x), np.full(v.shape, mount.y), mount.castor.kinematics(swivel).height], axis=-1
    )
    total = np.zeros((v.size, 6))
    push = np.stack([run.push_force[keep], 0 * v, 0 * v], axis=-1)
    point = chair.handle(handle)
    total[:, :3] += push
    total[:, 3:] += np.cross(np.array([point.x, point.y, point.z]), push)
    total[:, 5] += run.free_moment[keep]
    total[:, 1] += run.rear_lateral_force[keep]
    for k, y in enumerate((half, -half)):
        n, s = run.normal_force[keep, k], np.tanh((v - r * y) / 0.02)
        force = np.stack([-f * n * s, 0 * n, n], axis=-1)
        total[:, :3] += force
        total[:, 3:] += np.cross(np.array([0.0, y, 0.0]), force) + np.stack([0 * n, -f * n * radius * s, 0 * n], -1)
    total[:, :3] += loads.force_on_vehicle
    total[:, 3:] += np.cross(d, loads.force_on_vehicle) + loads.moment_on_vehicle
    inertial = m * np.stack([-ax, -ay, np.full(v.shape, -gravity)], axis=-1)
    total[:, :3] += inertial
    total[:, 3:] += np.cross(np.array([xc, yc, zc]), inertial)
    total[:, 5] -= chair.yaw_inertia * r_dot
    return total


def three_wheel_pitch(design, mount_x, swivel):
    """A three-wheeler's pitch about b2 when its castor stands at ``swivel`` (spec section 10).

    The rear contacts hold the axle; the castor's contact stays on the ground, so the front rises
    by the castor's rise ``h(swivel) - h(0)`` over the contact's distance from the axle.
    """
    level = point_geometry(*design, swivel)
    rise = -level["r_c"][2] + point_geometry(*design, 0.0)["r_c"][2]
    return -rise / (mount_x + level["r_c"][0])


def turned_point(point, pitch, rear_radius, roll=0.0):
    """A chassis point turned with the chassis by ``pitch`` (and ``roll``) about the rear axle's middle
    (at height ``rear_radius``)."""
    axle = np.array([0.0, 0.0, rear_radius])
    return axle + tilt(pitch, roll) @ (np.asarray(point, dtype=float) - axle)


def turned_steady_swivel(design, mount, pitch, rear_radius, turn_radius, forward, guess):
    """The no-slip swivel of the castor on a chassis turned by ``pitch``, near ``guess`` (brentq)."""
    from scipy.optimize import brentq

    h0 = -point_geometry(*design, 0.0)["r_c"][2]
    d = turned_point([mount[0], mount[1], h0], pitch, rear_radius)
    curvature = 0.0 if np.isinf(turn_radius) else 1.0 / turn_radius
    sign = 1.0 if forward else -1.0

    def slip(swivel):
        g = point_geometry(*design, swivel, tilt(pitch))
        c = d + g["r_c"]
        velocity = sign * np.array([1.0 - curvature * c[1], curvature * c[0], 0.0])
        return velocity @ g["t"]

    return brentq(slip, guess - 0.05, guess + 0.05, xtol=1e-15)
