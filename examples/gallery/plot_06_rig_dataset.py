"""
Fitting a rig dataset and reading the analysis
==============================================

A treadmill-rig dataset is a folder with a ``manifest.toml`` and one CSV (or Parquet) file per
trial (see the data format page). This example reads the shipped example dataset,
``examples/data/rig``: simulated at the published conditions (cants 0 to 0.2 rad, loads 19.8 to
75.5 N) with a 1.2 kg castor below the force sensor, sensor noise and a start-up transient. It
then reads what the analysis says: the rolling resistance per cant and its regression, the
castor weight the sensor misses, and where the massless model fits. The same analysis from the
command line: ``castorlab analyze examples/data/rig``.
"""

from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

import castorlab

try:
    here = Path(__file__).resolve().parent
except NameError:  # run cell by cell in an interactive session
    here = Path.cwd()
dataset = castorlab.read_dataset(here.parent / "data" / "rig")
analysis = castorlab.analyze(dataset)
trials = analysis.trials
print(
    f"{len(trials['id'])} trials; model rolling resistance {analysis.model_rolling_resistance:.4f}; "
    f"castor weight below the sensor {analysis.castor_weight:.1f} N"
)

# %%
# Rolling resistance per cant
# ---------------------------
# At the largest load, as published: the plain coefficient ``-F_l / F_n`` and the one corrected
# for the castor's weight, which the ground carries but the sensor above the fork does not see.
by_cant = analysis.rolling_resistance_by_cant
fit = analysis.regression
fig, ax = plt.subplots(figsize=(6.5, 3.6))
ax.errorbar(by_cant["cant"], by_cant["mean"], yerr=by_cant["std"], fmt="o", capsize=3, label="measured, plain")
ax.plot(by_cant["cant"], by_cant["corrected_mean"], "s", label="weight-corrected")
line = np.linspace(0.0, 0.2, 2)
ax.plot(
    line,
    fit["intercept"] + fit["slope"] * line,
    "k--",
    lw=0.8,
    label=f"regression: slope {fit['slope']:.3f}/rad, p = {fit['pvalue']:.2f}",
)
ax.set(xlabel="cant [rad]", ylabel="f_r", title="rolling resistance at the largest load")
ax.legend(fontsize=8)
ax.grid(alpha=0.3)

# %%
# Measured lateral force against the model
# ----------------------------------------
# The swivel sweep at cant 0.1 rad and 60.3 N, with the full model at the fitted rolling
# resistance.
castor = castorlab.Castor.preset("reference-treadmill")
sweep = (np.isclose(trials["cant"], 0.1)) & (np.isclose(trials["nominal_normal_force"], 60.3))
swivel = np.linspace(-np.pi, np.pi, 361)
model = castor.loads(swivel, 60.3, rolling_resistance=analysis.model_rolling_resistance)
fig, ax = plt.subplots(figsize=(6.5, 3.6))
ax.errorbar(
    np.degrees(trials["swivel"][sweep]),
    trials["normalized_lateral_force"][sweep],
    yerr=trials["normalized_lateral_force_std"][sweep],
    fmt="o",
    capsize=3,
    label="trials",
)
ax.plot(np.degrees(swivel), model.lateral_force / model.normal_force, label="model")
ax.set(xlabel="swivel [deg]", ylabel="F_t / F_n", title="cant 0.1 rad, 60.3 N")
ax.set_xticks(range(-180, 181, 90))
ax.legend()
ax.grid(alpha=0.3)

# %%
# Where the massless model fits
# -----------------------------
# The model error per condition: small from about 57.5 N up, large at the smallest load and the
# largest cant, where the castor's own weight is a good part of the load (as published).
rmse = analysis.rmse_by_condition
fig, ax = plt.subplots(figsize=(6.5, 3.6))
for load in np.unique(rmse["nominal_normal_force"]):
    rows = rmse["nominal_normal_force"] == load
    ax.plot(rmse["cant"][rows], rmse["rmse"][rows], "o-", label=f"{load:g} N")
ax.set(xlabel="cant [rad]", ylabel="RMSE of F_t / F_n", title="model error per condition")
ax.legend(fontsize=8, title="nominal load")
ax.grid(alpha=0.3)
plt.show()
