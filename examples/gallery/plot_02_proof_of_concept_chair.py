"""
The proof-of-concept chair: design, turns, slopes and start-up
==============================================================

The three-wheeled chair of the published proof of concept: one castor in front, on the
sagittal plane, pushed from a bar 0.40 m to the right of the middle. Which cant lets the
caregiver push it straight without twisting, what that cant does in turns and on slopes, and
what happens in the first seconds when the chair starts from rest with the castor in its resting
orientation.
"""

import matplotlib.pyplot as plt
import numpy as np

from castorlab import Caregiver, Maneuver, Vehicle, simulate, steady_state, zero_moment_cant

chair = Vehicle.preset("proof-of-concept-3-wheel")
design = zero_moment_cant(chair, handle="side-bar")
canted = chair.with_castor(0, cant=float(design.cant))
print(
    f"designed cant {float(design.cant):.4f} rad (the published chair ran straight at 0.1 rad), "
    f"push {float(design.push_force):.2f} N"
)

# %%
# The design: free moment against cant
# ------------------------------------
# The free moment is the twist the caregiver adds to the push to go straight (positive
# counter-clockwise from above). It falls linearly with cant and crosses zero at the design.
cants = np.linspace(0.0, 0.2, 41)
sweep = steady_state(chair.with_castor(0, cant=cants), handle="side-bar")
fig, ax = plt.subplots(figsize=(6.5, 3.6))
ax.plot(cants, sweep.free_moment)
ax.axhline(0, color="k", lw=0.6)
ax.axvline(float(design.cant), color="C3", ls="--", label=f"design {float(design.cant):.3f} rad")
ax.set(xlabel="cant [rad]", ylabel="free moment [N m]", title="straight, 0.83 m/s, pushed at the side bar")
ax.legend()
ax.grid(alpha=0.3)

# %%
# Turns
# -----
# In a turn the caregiver twists anyway, to turn the chair; the cant shifts that twist.
curvature = np.linspace(-1 / 1.5, 1 / 1.5, 40)  # 1/m, an even count: no straight line (R = inf) among them
radii = 1 / curvature
fig, ax = plt.subplots(figsize=(6.5, 3.6))
for vehicle, label in ((chair, "vertical axis"), (canted, "designed cant")):
    state = steady_state(vehicle, Maneuver(turn_radius=radii), handle="side-bar")
    ax.plot(curvature, state.free_moment, label=label)
ax.set(xlabel="curvature 1/R [1/m] (positive: left)", ylabel="free moment [N m]", title="steady turns")
ax.legend()
ax.grid(alpha=0.3)

# %%
# Slopes
# ------
# Uphill the push grows and the castor's lateral force does not: the balance breaks, and a cross
# slope pulls the chair downhill sideways.
slopes = np.linspace(-0.04, 0.04, 41)
fig, ax = plt.subplots(figsize=(6.5, 3.6))
ax.plot(slopes, steady_state(canted, Maneuver(grade=slopes), handle="side-bar").free_moment, label="grade")
ax.plot(
    slopes,
    steady_state(canted, Maneuver(cross_slope=slopes), handle="side-bar").free_moment,
    label="cross slope (left side higher)",
)
ax.set(xlabel="slope [rad]", ylabel="free moment [N m]", title="designed cant on slopes")
ax.legend()
ax.grid(alpha=0.3)

# %%
# Start-up from rest
# ------------------
# At rest the canted castor settles where its mount point is lowest, pointing sideways (swivel
# -90 deg), where the cant gives almost no lateral force. The caregiver starts gently (the speed
# ramps up over 5 s) and does not twist: the castor swings round to trail while the side push turns
# the chair (about a full turn) before the designed cant holds its heading. The cant cancels the
# steady push, not the moment of accelerating the chair from the side: a caregiver steers the start.
fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.5, 5), sharex=True)
for vehicle, label in ((chair, "vertical axis"), (canted, "designed cant")):
    run = simulate(vehicle, handle="side-bar", caregiver=Caregiver(), duration=15.0, sample_rate=20.0)
    top.plot(run.time, np.degrees(run.swivel[:, 0]), label=label)
    bottom.plot(run.time, np.degrees(run.heading), label=label)
top.set(ylabel="castor swivel [deg]", title="starting from rest, pushed at the side bar, no twist")
bottom.set(xlabel="time [s]", ylabel="heading [deg]")
for ax in (top, bottom):
    ax.legend()
    ax.grid(alpha=0.3)
fig.tight_layout()
plt.show()
