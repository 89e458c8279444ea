"""
A differential-drive robot reverses: the castor flips
=====================================================

A small mobile robot drives on two wheels of one axle and rests on a passive castor ahead of it.
Driving forward the castor trails; when the robot reverses, the castor swings half a turn until
it trails again, and while it swings it pushes the robot sideways. The drive holds the heading
with a differential torque: that torque is the disturbance. Compared here: the usual vertical
castor and a slanted one (cant 0.1 rad), which a designer might use to cancel a steady
off-center load, as on the wheelchairs of this gallery.

The castor is massless and does not slip sideways (the quasi-static model of the theory page):
its swivel follows the no-slip swivel rate, and at each instant its loads follow from its
equilibrium. The drive holds the heading exactly, so the robot moves straight back.
"""

import matplotlib.pyplot as plt
import numpy as np
from scipy.integrate import solve_ivp

import castorlab
from castorlab import Maneuver, Vehicle, steady_state

robot = Vehicle.preset("differential-drive-robot")
mount = robot.castors[0]
speed = 0.3  # m/s, backward
normal_force = float(steady_state(robot, Maneuver(speed=speed), handle="drive").normal_force[2])  # N
rolling_resistance = float(mount.rolling_resistance)
print(f"castor load {normal_force:.1f} N, mount point {mount.x:.2f} m ahead of the drive axle")

castors = {"vertical castor": mount.castor, "slanted castor, cant 0.1 rad": mount.castor.replace(cant=0.1)}


def flip(castor, duration=3.0, start=0.01):
    """Swivel angle over time after the robot starts backward at ``speed`` (held straight)."""

    def rate(_t, swivel):
        return castorlab.swivel_rate(castor, swivel, mount.x, mount.y, -speed, 0.0, 0.0)

    time = np.linspace(0.0, duration, 601)
    solution = solve_ivp(rate, (0.0, duration), [start], t_eval=time, rtol=1e-9, atol=1e-12)
    return time, solution.y[0]


def yaw_disturbance(castor, swivel, swivel_speed):
    """Yaw moment of the castor on the robot about the drive-axle midpoint, N m.

    Rolling resistance opposes the wheel's rolling, which reverses during the flip: the loads
    are linear in the rolling-resistance coefficient, so its sign is applied to that part.
    """
    kin = castorlab.kinematics(castor, swivel)
    # velocity of the contact point: the robot's (straight back) plus the fork's swivel about w
    r_cd = kin.C - kin.D
    v_contact = np.array([-speed, 0.0, 0.0]) + swivel_speed[:, None] * np.cross(kin.w, r_cd)
    sign = np.sign(np.sum(v_contact * kin.l, axis=-1))
    free = castor.loads(swivel, normal_force)
    rolling = castor.loads(swivel, normal_force, rolling_resistance=rolling_resistance)
    force = free.force_on_vehicle + sign[:, None] * (rolling.force_on_vehicle - free.force_on_vehicle)
    moment = free.moment_on_vehicle + sign[:, None] * (rolling.moment_on_vehicle - free.moment_on_vehicle)
    return mount.x * force[:, 1] - mount.y * force[:, 0] + moment[:, 2]


# %%
# The flip
# --------
# Starting backward with the castor trailing forward (swivel 0, nudged by 0.01 rad: exactly 0 is
# an unstable balance), the castor swings round to trail behind (swivel 180 deg). The swing takes
# a few trail lengths of travel.
fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.5, 5.5), sharex=True)
for label, castor in castors.items():
    time, swivel = flip(castor)
    swivel_speed = castorlab.swivel_rate(castor, swivel, mount.x, mount.y, -speed, 0.0, 0.0)
    moment = yaw_disturbance(castor, swivel, swivel_speed)
    at_start = moment[0]
    top.plot(time, np.degrees(swivel), label=label)
    bottom.plot(time, moment - at_start, label=label)
    peak = moment[np.argmax(np.abs(moment - at_start))] - at_start
    print(f"{label}: yaw moment at the start {at_start:+.3f} N m, largest change during the flip {peak:+.3f} N m")
top.set(ylabel="castor swivel [deg]", title=f"reversing at {speed} m/s")
top.set_yticks(range(0, 181, 45))
bottom.set(xlabel="time [s]", ylabel="yaw moment change [N m]")
for ax in (top, bottom):
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
fig.tight_layout()

# %%
# Why the slanted castor disturbs more
# ------------------------------------
# The slanted castor's lateral force on the robot, about ``cant * normal_force``, points the same
# way trailing forward and trailing backward, so the drive's steady trim is the same both ways;
# but half way through the flip the wheel points sideways and that force is gone. The drive sees
# a pulse of the whole trim, on top of the pulse from rolling resistance that the vertical castor
# also gives (the wheel rolls sideways, ``f_r * normal_force`` at the castor's lever arm).
swivel = np.linspace(0.0, np.pi, 181)
fig, ax = plt.subplots(figsize=(6.5, 3.6))
for label, castor in castors.items():
    lateral = castor.loads(swivel, normal_force, rolling_resistance=rolling_resistance).force_on_vehicle[:, 1]
    ax.plot(np.degrees(swivel), lateral, label=label)
ax.set(
    xlabel="castor swivel [deg]", ylabel="sideways force on the robot [N]", title="castor force along b2 over the flip"
)
ax.set_xticks(range(0, 181, 45))
ax.legend(fontsize=8)
ax.grid(alpha=0.3)
plt.show()
