"""Shimmy of the whole chair, against the towed castor
=====================================================

A castor on a compliant tire can *shimmy*: above a critical speed its swivel oscillates at about
10 Hz with a growing amplitude. The classic check is the towed castor, on a mount that moves
straight whatever the castor does (``castorlab.towed_castor_stability``). On a chair the mount
gives way: the chair yaws and slows in answer to the castor's force. ``castorlab.chair_shimmy``
linearizes the whole chair about straight running. How far apart are the two, and what does the
castor's own mass (``Castor.preset(..., with_mass=True)``, ``castorlab.castor.mass``) change?
"""

import matplotlib.pyplot as plt
import numpy as np

from castorlab import Castor, Vehicle, chair_shimmy, steady_state, towed_castor_stability
from castorlab.castor.tire import Tire

tire = Tire.preset("solid-castor").replace(relaxation_length=0.08)  # 80 mm, as in the shimmy chart
damping = 0.02  # N m s/rad in the swivel bearing
inertia = 0.0025  # kg m^2 about the swivel axis, for the massless castor
chair = Vehicle.preset("proof-of-concept-3-wheel").with_castor(0, cant=0.1)
speeds = np.linspace(0.3, 2.0, 35)  # m/s

whole = chair_shimmy(chair, speeds, tire=tire, swivel_inertia=inertia, swivel_damping=damping)
load = float(steady_state(chair, handle="side-bar").normal_force[-1])  # the castor's normal force, N
towed = towed_castor_stability(
    chair.castors[0].castor, speeds, normal_force=load, tire=tire, swivel_inertia=inertia, swivel_damping=damping
)
print(f"states of the chair: {', '.join(whole.states)}; castor load {load:.1f} N")
k = int(np.argmax(towed.max_real > 0))  # first unstable speed of the grid
towed_critical = np.interp(0.0, towed.max_real[k - 1 : k + 1], speeds[k - 1 : k + 1])
print(f"towed castor shimmies from {towed_critical:.3f} m/s, whole chair from {whole.critical_speeds[0]:.3f} m/s")

# %%
# Eigenvalues against speed
# -------------------------
# Left: the real part of every mode of the chair (grey) with the shimmy mode (blue; the least
# damped oscillatory mode carried by the castor's swivel) and the towed castor's least damped mode
# (orange, dashed). A mode grows where its real part is above zero. The chair's shimmy starts
# about 8 % faster than the towed castor's: the mount that gives way sideways takes some of the
# energy out. The towed castor is the conservative check; a design that passes it passes on this
# chair. Right: the frequency of the shimmy mode, 10.4 to 11 Hz, the chair's a little higher. The
# chair's other modes (its slow weaving, the speed the caregiver holds, the tire's lag) stay
# damped; some lie below the plotted range.
fig, (ax_real, ax_freq) = plt.subplots(1, 2, figsize=(9.5, 3.8))
ax_real.plot(speeds, whole.eigenvalues.real, color="0.75", lw=0.8)
ax_real.plot(speeds, whole.shimmy_eigenvalue.real, lw=2, label="whole chair, shimmy mode")
ax_real.plot(speeds, towed.max_real, "--", lw=2, label="towed castor")
ax_real.axhline(0, color="k", lw=0.6)
ax_real.set(xlabel="speed [m/s]", ylabel="real part [1/s]", ylim=(-8, 3), title="cant 0.1 rad, no castor mass")
ax_real.legend(fontsize=8)
ax_freq.plot(speeds, whole.shimmy_frequency, label="whole chair")
ax_freq.plot(speeds, towed.frequency, "--", label="towed castor")
ax_freq.set(xlabel="speed [m/s]", ylabel="frequency [Hz]", title="shimmy frequency")
ax_freq.legend(fontsize=8)
for ax in (ax_real, ax_freq):
    ax.grid(alpha=0.3)
fig.tight_layout()

# %%
# The castor's mass
# -----------------
# The published model is massless. With the preset's estimated mass properties (a 0.45 kg wheel
# and a 0.25 kg fork), the swivel inertia comes from the castor itself (``swivel_inertia=None``),
# slightly more than the 0.0025 kg m^2 above, and the weight has a moment about the tilted axis.
# Both lower the critical speed by 7 to 8 %, for the vertical axis and for the canted one alike;
# cant lowers it by about 3 %. Read the crossings of zero: the critical speeds printed below.
mass = Castor.preset("reference-treadmill", with_mass=True).mass
print(mass)
fig, ax = plt.subplots(figsize=(6.5, 3.8))
for cant, style in ((0.0, ":"), (0.1, "-")):
    for label, changes, swivel_inertia in (("massless", {}, inertia), ("estimated mass", {"mass": mass}, None)):
        vehicle = chair.with_castor(0, cant=cant, **changes)
        result = chair_shimmy(vehicle, speeds, tire=tire, swivel_inertia=swivel_inertia, swivel_damping=damping)
        ax.plot(
            speeds,
            result.shimmy_eigenvalue.real,
            style,
            color="C0" if changes else "C1",
            label=f"cant {cant} rad, {label}",
        )
        print(f"cant {cant} rad, {label:14s}: the chair shimmies from {result.critical_speeds[0]:.3f} m/s")
ax.axhline(0, color="k", lw=0.6)
ax.set(
    xlabel="speed [m/s]",
    ylabel="real part of the shimmy mode [1/s]",
    xlim=(0.8, 1.5),
    ylim=(-3, 3),
    title="whole chair, with and without the castor's mass",
)
ax.legend(fontsize=8)
ax.grid(alpha=0.3)
fig.tight_layout()
plt.show()
