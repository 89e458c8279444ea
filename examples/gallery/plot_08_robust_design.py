"""One cant for a population of occupants, caregivers and floors
================================================================

A cant designed for one nominal chair is built once and then pushed by many caregivers, with many
occupants, on many floors. ``castorlab.vehicle.robust_design.robust_design`` draws such a population
(here from ``examples/population.toml``, 5000 vehicles), gives each its *profile free moment*
(the weighted RMS of the free moment the caregiver holds over the everyday use profile) and finds
the one cant that keeps the population's mean square of it smallest. How does that cant compare
with the nominal design and with a vertical axis?
"""

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from castorlab import Vehicle
from castorlab.vehicle.population import read_population
from castorlab.vehicle.robust_design import robust_design

try:
    here = Path(__file__).resolve().parent
except NameError:  # the gallery's build, or cell by cell: run from examples/gallery
    here = Path.cwd()
population = read_population(here.parent / "population.toml")
chair = Vehicle.preset("proof-of-concept-3-wheel")
robust = robust_design(chair, population, samples=5000)
print(
    f"robust cant {robust.cant:.4f} rad, nominal {robust.nominal_cant:.4f} rad ({robust.samples} samples, "
    f"{robust.undefined} left out)"
)

labels = ["robust", "nominal", "vertical axis"]
for label, cant, moments in zip(labels, robust.cants, robust.profile_free_moment):
    moments = moments[np.isfinite(moments)]
    print(
        f"{label:14s} cant {cant:.4f} rad: median {np.median(moments):.2f} N m, "
        f"90 % below {np.quantile(moments, 0.9):.2f} N m, RMS {np.sqrt(np.mean(moments**2)):.2f} N m"
    )

# %%
# The population's free moment at the three cants
# -----------------------------------------------
# Each sampled chair's profile free moment, as a histogram (left) and as the share of the
# population at or below a value (right: read the 90 % line for what nine caregivers in ten hold
# at most). The floors of this population are rougher than the nominal chair's (rear rolling
# resistance 0.004 to 0.02), which asks for more cant than the nominal design: the robust cant
# shifts the whole distribution down, most of all its upper tail. The vertical axis is far worse
# for everyone. No cant takes the free moment below about 1 N m: the turns of the profile need
# that much whatever the cant (``share_above`` stays near 1 at the 1 N m threshold).
fig, (ax_hist, ax_cdf) = plt.subplots(1, 2, figsize=(9.5, 3.8))
bins = np.linspace(0.0, np.nanquantile(robust.profile_free_moment, 0.999), 60)
for label, cant, moments in zip(labels, robust.cants, robust.profile_free_moment):
    moments = np.sort(moments[np.isfinite(moments)])
    text = f"{label} ({cant:.3f} rad)"
    ax_hist.hist(moments, bins=bins, histtype="stepfilled", alpha=0.45, label=text)
    ax_cdf.plot(moments, np.arange(1, moments.size + 1) / moments.size, label=text)
ax_hist.set(xlabel="profile free moment [N m]", ylabel="samples", title=f"{robust.samples} chairs, caregivers, floors")
ax_cdf.axhline(0.9, color="k", lw=0.6, ls=":")
ax_cdf.set(xlabel="profile free moment [N m]", ylabel="share at or below", title="cumulative")
ax_hist.legend(fontsize=8)
for ax in (ax_hist, ax_cdf):
    ax.grid(alpha=0.3)
fig.tight_layout()

# %%
# Who gains from the robust cant
# ------------------------------
# The same samples, the free moment at the robust cant against the one at the nominal cant: points
# below the diagonal are chairs the robust cant helps. About three in ten lose a little, mostly
# those on the smoother floors (their rear rolling resistance is about 0.008 on average against
# 0.014 for the rest); the others gain, the most on the roughest floors. A robust design trades the
# nominal chair's optimum for a smaller spread.
worse = robust.profile_free_moment[0] > robust.profile_free_moment[1]
print(f"{worse.mean():.0%} of the samples hold more free moment at the robust cant than at the nominal one")
fig, ax = plt.subplots(figsize=(5.2, 4.4))
ax.plot(robust.profile_free_moment[1], robust.profile_free_moment[0], ".", ms=2, alpha=0.4)
top = np.nanmax(robust.profile_free_moment[:2])
ax.plot([0, top], [0, top], "k", lw=0.7)
ax.set(xlabel="at the nominal cant [N m]", ylabel="at the robust cant [N m]", title="profile free moment per sample")
ax.set_aspect("equal")
ax.grid(alpha=0.3)
plt.show()
