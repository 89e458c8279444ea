"""A batch of simulations: fifty occupants, fifty caregivers
==========================================================

``castorlab.simulate`` takes arrays for any numeric parameter (the vehicle's mass, a castor's cant,
the handle's position, the caregiver's gains) and integrates every run of the batch at once, each
with its own adaptive steps. Here fifty occupants of different mass start the chair from rest, for
a vertical axis and for the cant designed for straight pushing, in one call; then fifty caregivers
who hold the side bar at different heights keep the chair's heading, in another. How much do the
start-up swing and the caregiver's effort spread?
"""

import dataclasses
import time

import matplotlib.pyplot as plt
import numpy as np

from castorlab import Caregiver, Vehicle, simulate, zero_moment_cant
from castorlab.vehicle.model import Handle

chair = Vehicle.preset("proof-of-concept-3-wheel")
cant = float(zero_moment_cant(chair).cant)
rng = np.random.default_rng(12)  # the same numbers on every run
masses = np.clip(rng.normal(chair.mass, 9.0, 50), 35.0, 110.0)  # kg, chair and occupant
heights = rng.uniform(0.85, 1.15, 50)  # m, where the side bar is held

# a (2, 50) batch: the castor's cant (vertical axis, cant only) times the fifty masses; the center
# of mass and the yaw inertia stay the preset's
batch = dataclasses.replace(chair.with_castor(0, cant=np.array([0.0, cant])[:, None]), mass=masses)
start = time.perf_counter()
runs = simulate(batch, handle="side-bar", duration=12.0)
print(f"{runs.shape} runs of 12 s in {time.perf_counter() - start:.2f} s")
swing = np.degrees(np.max(np.abs(runs.heading), axis=-1))  # deg, per run
for label, row in zip(("vertical axis", "cant only"), swing):
    print(f"{label:13s} swing in 12 s: {row.min():.0f} to {row.max():.0f} deg, median {np.median(row):.0f} deg")

# %%
# The start-up swing over fifty occupants
# ---------------------------------------
# Every run starts from rest with the castor in its neutral orientation, pushed at the side bar by a
# caregiver who holds the speed and does not steer. Left: the heading of each run over time (one
# thin line per occupant); right: the largest heading change of each run, the swing, less its median
# over the fifty (the medians are printed above: about 705 deg for the vertical axis, which keeps
# turning whatever the occupant, and about 375 deg for the canted chair, which swings about a full
# turn and then runs straight). The runs differ more in *when* they turn than in *how far*: between
# occupants the swing spreads by a few degrees only, since the castor's force and the rolling
# resistance both grow with the load. The design question is the cant, not who sits in the chair.
fig, (ax_heading, ax_swing) = plt.subplots(1, 2, figsize=(9.5, 3.8), gridspec_kw={"width_ratios": [3, 2]})
for k, label in enumerate(("vertical axis", "cant only")):
    ax_heading.plot(runs.time, np.degrees(runs.heading[k].T), color=f"C{k}", lw=0.5, alpha=0.6)
    ax_heading.plot([], [], color=f"C{k}", label=label)
    ax_swing.scatter(masses, swing[k] - np.median(swing[k]), s=10, color=f"C{k}", label=label)
ax_heading.set(xlabel="time [s]", ylabel="heading [deg]", title="fifty occupants, from rest")
ax_swing.set(xlabel="mass, chair and occupant [kg]", ylabel="swing less its median [deg]", title="the swing in 12 s")
ax_heading.legend(fontsize=8)
for ax in (ax_heading, ax_swing):
    ax.grid(alpha=0.3)
fig.tight_layout()

# %%
# The caregiver's effort over fifty handle heights
# ------------------------------------------------
# Now the canted chair with the nominal occupant, and a caregiver who also holds the heading (a
# free moment of 20 N m/rad and 10 N m s/rad on the heading error), holding the side bar at
# heights from 0.85 to 1.15 m: one batch of fifty runs through the handle's ``z``. Read the peak
# and RMS free moment over the whole run (``Trajectory.effort(0.0)``) and the mean push force
# after the 5 s ramp (``effort(5.0)``) against the height. A higher push has a larger moment about
# the ground and shifts load between the wheels, and with it the rolling resistance and the
# castor's force: from the highest handle the caregiver holds about 3 % less twist and pushes
# about 2 % harder than from the lowest. For this chair the handle height hardly matters; the
# points lie on smooth curves because every run of the batch is integrated to the same tolerance.
side_bar = chair.handle("side-bar")
care = Caregiver(heading_gain=20.0, heading_damping=10.0)
held = simulate(
    chair.with_castor(0, cant=cant),
    caregiver=care,
    handle=Handle("side-bar", side_bar.x, side_bar.y, z=heights),
    duration=12.0,
)
whole, cruising = held.effort(0.0), held.effort(5.0)
fig, (ax_moment, ax_push) = plt.subplots(1, 2, figsize=(9.5, 3.6))
ax_moment.scatter(heights, whole.peak_free_moment, s=10, label="peak")
ax_moment.scatter(heights, whole.rms_free_moment, s=10, label="RMS")
ax_moment.set(xlabel="handle height [m]", ylabel="free moment [N m]", title="twist the caregiver holds")
ax_moment.legend(fontsize=8)
ax_push.scatter(heights, cruising.mean_push_force, s=10, color="C2")
ax_push.set(xlabel="handle height [m]", ylabel="mean push force after 5 s [N]", title="push")
for ax in (ax_moment, ax_push):
    ax.grid(alpha=0.3)
fig.tight_layout()
print(
    f"peak free moment {whole.peak_free_moment.min():.2f} to {whole.peak_free_moment.max():.2f} N m, "
    f"push {cruising.mean_push_force.min():.2f} to {cruising.mean_push_force.max():.2f} N"
)
plt.show()
