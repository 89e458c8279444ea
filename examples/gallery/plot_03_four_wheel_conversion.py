"""
A conventional four-wheel chair converted for a side push
=========================================================

A regular manual wheelchair has two castors in front. To push it from a side bar, both castors
can be canted by the same angle (one wedge design, two parts), or only one. Here is the cant each
choice needs, what it leaves in turns, and how the load is shared between the castors: with four
wheels the normal forces depend on the wheels' stiffness, and a canted castor's mount point rises
and falls as it swivels.
"""

import matplotlib.pyplot as plt
import numpy as np

from castorlab import Maneuver, Vehicle, steady_state, zero_moment_cant

chair = Vehicle.preset("conventional-4-wheel")
print(chair)


def cant_all(vehicle, cant, indices):
    for i in indices:
        vehicle = vehicle.with_castor(i, cant=cant)
    return vehicle


options = {"both castors": (0, 1), "left castor only": (0,), "right castor only": (1,)}
designs = {}
for label, indices in options.items():
    design = zero_moment_cant(chair, handle="side-bar", castor_index=indices)
    designs[label] = cant_all(chair, float(design.cant), indices)
    print(f"{label:18s} cant {float(design.cant):.4f} rad, push {float(design.push_force):.2f} N")

# %%
# Free moment against cant
# ------------------------
cants = np.linspace(0.0, 0.25, 26)
fig, ax = plt.subplots(figsize=(6.5, 3.6))
for label, indices in options.items():
    moment = [float(steady_state(cant_all(chair, c, indices), handle="side-bar").free_moment) for c in cants]
    ax.plot(cants, moment, label=label)
ax.axhline(0, color="k", lw=0.6)
ax.set(xlabel="cant [rad]", ylabel="free moment [N m]", title="straight, pushed at the side bar 0.40 m right")
ax.legend()
ax.grid(alpha=0.3)

# %%
# What each design leaves in turns
# --------------------------------
curvature = np.linspace(-1 / 1.5, 1 / 1.5, 40)  # 1/m, down to 1.5 m radius either way
radii = 1 / curvature
fig, ax = plt.subplots(figsize=(6.5, 3.6))
ax.plot(
    curvature,
    steady_state(chair, Maneuver(turn_radius=radii), handle="side-bar").free_moment,
    color="k",
    ls=":",
    label="vertical castors",
)
for label, vehicle in designs.items():
    ax.plot(curvature, steady_state(vehicle, Maneuver(turn_radius=radii), handle="side-bar").free_moment, label=label)
ax.set(xlabel="curvature 1/R [1/m] (positive: left)", ylabel="free moment [N m]", title="steady turns")
ax.legend(fontsize=8)
ax.grid(alpha=0.3)

# %%
# How the castors share the load
# ------------------------------
# Normal forces of the four wheels (rear left, rear right, castor left, castor right) going
# straight, for each design. A castor that swivels to trail stands higher than at rest and takes
# load from the other one.
fig, ax = plt.subplots(figsize=(6.5, 3.6))
names = ["rear left", "rear right", "castor left", "castor right"]
width = 0.2
for k, (label, vehicle) in enumerate({"vertical castors": chair, **designs}.items()):
    normal = steady_state(vehicle, handle="side-bar").normal_force
    ax.bar(np.arange(4) + (k - 1.5) * width, normal, width, label=label)
ax.set_xticks(range(4), names)
ax.set(ylabel="normal force [N]", title="wheel loads, straight at 0.83 m/s")
ax.legend(fontsize=8)
plt.show()
