"""
The reference castor: lateral force, bearing loads and height
=============================================================

The castor of the published treadmill rig (wheel radius 95 mm, trail 50 mm) at the cants that
were tested. A tilted swivel axis makes the ground push sideways on the wheel, close to
``cant * normal_force * cos(swivel)``; here is the full quasi-static model against that
approximation, what the tilt costs the bearings, and how the mount point rises and falls as the
castor swivels (the lowest point is where the castor rests).
"""

import matplotlib.pyplot as plt
import numpy as np

import castorlab

castor = castorlab.Castor.preset("reference-treadmill")
cants = np.array([0.0, 0.05, 0.1, 0.15, 0.2])[:, None]  # rad, the published conditions
swivel = np.linspace(-np.pi, np.pi, 361)  # rad
normal_force, rolling_resistance = 60.0, 0.025  # N, published mean f_r

# %%
# Lateral force: the full model and the cosine approximation
# -----------------------------------------------------------
# One call gives the 5 x 361 table: design fields broadcast against the state.
designs = castor.replace(cant=cants)
loads = designs.loads(swivel, normal_force, rolling_resistance=rolling_resistance)
approx = castorlab.cosine_lateral_force(cants, swivel, normal_force)

fig, ax = plt.subplots(figsize=(7, 4))
for i, cant in enumerate(cants[:, 0]):
    (line,) = ax.plot(np.degrees(swivel), loads.lateral_force[i] / normal_force, label=f"cant {cant:.2f} rad")
    ax.plot(np.degrees(swivel), approx[i] / normal_force, ls="--", color=line.get_color(), lw=0.8)
ax.set(xlabel="swivel [deg]", ylabel="F_t / F_n", title="normalized lateral force (dashed: cant cos(swivel))")
ax.set_xticks(range(-180, 181, 90))
ax.legend(fontsize=8)
ax.grid(alpha=0.3)

difference = castorlab.cosine_difference(
    castor.replace(cant=np.array([0.1, 0.2])), rolling_resistance=rolling_resistance
)
print("largest difference from the cosine law:", np.round(difference.max_difference, 4), "(published: 0.0045, 0.0089)")

# %%
# Bearing loads
# -------------
# The swivel bearing carries a bending moment that grows with cant, and the wheel bearing an
# axial load (sin(camber) times the normal force when there is no lateral force).
fig, (left, right) = plt.subplots(1, 2, figsize=(9, 3.6), sharex=True)
for i, cant in enumerate(cants[:, 0]):
    left.plot(np.degrees(swivel), loads.swivel_bending_moment[i], label=f"{cant:.2f} rad")
    right.plot(np.degrees(swivel), loads.wheel_bearing_axial_load[i])
left.set(xlabel="swivel [deg]", ylabel="N m", title="swivel-bearing bending moment")
right.set(xlabel="swivel [deg]", ylabel="N", title="wheel-bearing axial load")
left.legend(fontsize=8, title="cant")
for ax in (left, right):
    ax.set_xticks(range(-180, 181, 90))
    ax.grid(alpha=0.3)
fig.tight_layout()

# %%
# Height of the mount point against swivel
# ----------------------------------------
# With a tilted axis the mount point D rises and falls as the castor swivels (about 10 mm peak
# to peak at cant 0.1 rad). The lowest orientation is where the castor settles at rest: for cant
# alone a swivel of -90 deg, the wheel pointing sideways.
heights = castorlab.kinematics(designs, swivel).height
fig, ax = plt.subplots(figsize=(7, 3.6))
for i, cant in enumerate(cants[:, 0]):
    ax.plot(np.degrees(swivel), 1000 * (heights[i] - heights[i].min()), label=f"cant {cant:.2f} rad")
rest = castor.height_range()
ax.axvline(np.degrees(rest.neutral_swivel), color="k", lw=0.8, ls=":")
ax.set(
    xlabel="swivel [deg]",
    ylabel="height of D above its lowest [mm]",
    title=f"peak to peak at cant 0.1 rad: {1000 * rest.peak_to_peak:.1f} mm",
)
ax.set_xticks(range(-180, 181, 90))
ax.legend(fontsize=8)
ax.grid(alpha=0.3)
plt.show()
