"""
A shopping trolley and a rollator pushed from one side
======================================================

The same tools, off the wheelchair: a supermarket trolley and a four-wheeled rollator, each with
fixed rear wheels and two swivel castors in front. Pushed from one side (a shopper pushing the
trolley by the side of its basket, a rollator user with one working hand on one handle) both pull
toward the other side, and the user twists to hold them straight. What cant of both castors makes
them run straight, and what does it cost in turns? The presets' numbers are plausible, not
measured: ``castorlab presets --vehicles`` says where each comes from.
"""

import matplotlib.pyplot as plt
import numpy as np

from castorlab import Maneuver, Vehicle, steady_state, zero_moment_cant

cases = {
    "shopping trolley": (Vehicle.preset("shopping-trolley"), "side"),
    "rollator": (Vehicle.preset("rollator"), "rear-right"),
}


def canted(vehicle, cant):
    for i in range(len(vehicle.castors)):
        vehicle = vehicle.with_castor(i, cant=cant)
    return vehicle


designed = {}
for label, (vehicle, handle) in cases.items():
    straight = steady_state(vehicle, handle=handle)
    design = zero_moment_cant(vehicle, handle=handle, castor_index="all")
    designed[label] = canted(vehicle, float(design.cant))
    print(
        f"{label}: pushed at {handle!r} the user twists {float(straight.free_moment):+.2f} N m; "
        f"both castors at cant {float(design.cant):.4f} rad ({np.degrees(float(design.cant)):.2f} deg) "
        f"cancel it (push {float(design.push_force):.2f} N)"
    )

# %%
# What cant makes them run straight
# ---------------------------------
# The free moment falls linearly with the cant of both castors; where it crosses zero the
# vehicle runs straight with no twist. The trolley's heavy basket puts a large load on its
# castors, so a small cant does; the rollator's castors carry little (the user leans on the
# handles, behind the rear axle), so it needs more.
cants = np.linspace(0.0, 0.08, 33)
fig, ax = plt.subplots(figsize=(6.5, 3.6))
for label, (vehicle, handle) in cases.items():
    ax.plot(cants, [float(steady_state(canted(vehicle, c), handle=handle).free_moment) for c in cants], label=label)
ax.axhline(0, color="k", lw=0.6)
ax.set(xlabel="cant of both castors [rad]", ylabel="free moment [N m]", title="straight, pushed from the right")
ax.legend()
ax.grid(alpha=0.3)

# %%
# What it costs in turns
# ----------------------
# Turning, the user twists in any case; the cant moves the whole curve up by the moment it
# cancels going straight: easier toward the pushing side, harder away from it.
curvature = np.linspace(-1.0, 1.0, 40)  # 1/m, down to 1 m radius either way
radii = 1 / curvature
fig, axes = plt.subplots(1, 2, figsize=(10, 3.6))
for ax, (label, (vehicle, handle)) in zip(axes, cases.items()):
    for v, style in (
        (vehicle, dict(label="vertical castors", color="k", ls=":")),
        (designed[label], dict(label="designed cant")),
    ):
        ax.plot(curvature, steady_state(v, Maneuver(turn_radius=radii), handle=handle).free_moment, **style)
    ax.set(xlabel="curvature 1/R [1/m] (positive: left)", ylabel="free moment [N m]", title=label)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
fig.tight_layout()

for label, (vehicle, handle) in cases.items():
    tight = Maneuver(turn_radius=np.array([-2.0, 2.0]))
    before = steady_state(vehicle, tight, handle=handle).free_moment
    after = steady_state(designed[label], tight, handle=handle).free_moment
    print(
        f"{label}, 2 m turns right / left: twist {before[0]:+.2f} / {before[1]:+.2f} N m with vertical castors, "
        f"{after[0]:+.2f} / {after[1]:+.2f} N m with the cant"
    )
plt.show()
