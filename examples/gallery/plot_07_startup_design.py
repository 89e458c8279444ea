"""Starting from rest: a design that moves where the castor rests
==============================================================

A canted castor left at rest settles where its mount point D is lowest, its *neutral
orientation*; with cant alone that is a swivel of -90 deg, the wheel across the chair. Pushed
from rest at the side bar, the chair swings round before the castor trails. What does that swing
look like for a vertical axis, for the cant designed for straight pushing, and for the
start-up-aware design (``castorlab.vehicle.startup_design.startup_design``), which adds rake and bank
and re-zeroes the cant? And how do rake and bank move the rest orientation?
"""

import matplotlib.pyplot as plt
import numpy as np

from castorlab import Vehicle, zero_moment_cant
from castorlab.vehicle.startup import neutral_map, run_startups
from castorlab.vehicle.startup_design import startup_design

chair = Vehicle.preset("proof-of-concept-3-wheel")
vertical = chair.with_castor(0, cant=0.0)
cant_only = chair.with_castor(0, cant=float(zero_moment_cant(chair).cant))
design = startup_design(chair)  # a dozen simulated start-ups, a few seconds
print(design.explanation)

designs = {"vertical axis": vertical, "cant only": cant_only, "start-up-aware": design.designed}
runs = dict(zip(designs, run_startups(tuple(designs.values()))))
for label, run in runs.items():
    m = run.metrics
    print(f"{label:15s} swing {np.degrees(m.heading_excursion):5.0f} deg, trails after {m.trailing_distance:.1f} m")

# %%
# The first 8 m from rest
# -----------------------
# The caregiver holds the speed (ramping up over 5 s) and does not steer. On the left, the path
# of the rear-axle midpoint; on the right, the chair's heading against the distance pushed. The
# vertical axis never stops turning; the cant-only chair swings by more than a full turn before it
# runs straight; the start-up-aware design, which rests at about -37 deg instead of -90 deg,
# swings about half as much and trails sooner. Read the *swing* as the largest heading change
# (the metric ``heading_excursion``), not the end value.
fig, (ax_path, ax_heading) = plt.subplots(1, 2, figsize=(9.5, 3.8))
for label, run in runs.items():
    t = run.trajectory
    distance = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(t.x), np.diff(t.y)))])
    window = distance <= run.startup.distance
    ax_path.plot(t.x[window], t.y[window], label=label)
    ax_heading.plot(distance[window], np.degrees(t.heading[window]), label=label)
ax_path.set(xlabel="x [m]", ylabel="y [m]", title="path from rest, pushed at the side bar")
ax_path.set_aspect("equal", adjustable="datalim")
ax_heading.set(xlabel="distance pushed [m]", ylabel="heading [deg]", title="heading")
for ax in (ax_path, ax_heading):
    ax.grid(alpha=0.3)
ax_heading.legend(fontsize=8)
fig.tight_layout()

# %%
# What rake and bank do to the rest orientation
# ---------------------------------------------
# At the start-up-aware design's cant, the neutral orientation (left; 0 deg is trailing) and the
# height change of D over a turn of the fork (right) over rake and bank. Turning the rest
# orientation toward trailing makes the height profile taller: the design stops where D rises and
# falls 15 mm, the default limit, marked here by the dashed contour. The cross is the design.
castor = design.designed.castors[0].castor
rakes, banks = np.linspace(0.0, 0.3, 31), np.linspace(-0.3, 0.3, 41)
chart = neutral_map(castor, rakes, banks)
fig, (ax_rest, ax_height) = plt.subplots(1, 2, figsize=(9.5, 3.8), sharey=True)
rest = ax_rest.contourf(banks, rakes, np.degrees(chart.neutral_swivel), levels=12, cmap="cividis")
ax_rest.clabel(ax_rest.contour(rest, levels=rest.levels[::2], colors="k", linewidths=0.5), fontsize=7, fmt="%.0f")
fig.colorbar(rest, ax=ax_rest, label="rest orientation [deg]")
height = ax_height.contourf(banks, rakes, 1000 * chart.height_change, levels=12, cmap="viridis")
fig.colorbar(height, ax=ax_height, label="height change of D [mm]")
for ax in (ax_rest, ax_height):
    ax.contour(banks, rakes, 1000 * chart.height_change, levels=[15.0], colors="w", linestyles="--")
    ax.plot(design.bank, design.rake, "kx", ms=9, mew=2)
    ax.set(xlabel="bank [rad]")
ax_rest.set(ylabel="rake [rad]", title=f"cant {chart.cant:.4f} rad")
ax_height.set(title="D rises and falls")
fig.tight_layout()
plt.show()
