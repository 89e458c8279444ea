"""
The designed chair in MuJoCo: exported, pushed, let go
======================================================

castorlab exports any vehicle as a MuJoCo model (``castorlab.export_mjcf``, or ``castorlab
export --mjcf chair.xml``): a chassis on a free joint, rear wheels and castors on hinges about
castorlab's own axes, each wheel on its spring, one contact pair per wheel. Here the
proof-of-concept chair, at the cant castorlab designs for a push at the side bar, is pushed in
MuJoCo at 0.83 m/s by a caregiver who holds the speed with the push and, for the first 3 s, the
heading with a twist. Then the caregiver lets go of the twist and only pushes: the designed
chair keeps its heading, the chair with a vertical castor turns away from the side it is pushed
from. MuJoCo knows nothing of castorlab's equations; it gets only the geometry, masses and
contact settings (``docs/export.md`` says why each is what it is).
"""

import os

os.environ.setdefault("MUJOCO_GL", "egl")  # offscreen rendering without a display

import matplotlib.pyplot as plt
import numpy as np

from castorlab import Vehicle, export_mjcf, steady_state, zero_moment_cant
from castorlab.export.runtime import load_model, push

chair = Vehicle.preset("proof-of-concept-3-wheel")
design = zero_moment_cant(chair, handle="side-bar")
chairs = {
    f"designed cant {float(design.cant):.3f} rad": chair.with_castor(0, cant=float(design.cant)),
    "vertical castor (cant 0)": chair.with_castor(0, cant=0.0),
}
HOLD = 3.0  # s of held heading, then the twist is let go
DURATION = HOLD + 4.0 / 0.83  # and 4 m more

runs, models = {}, {}
for label, vehicle in chairs.items():
    models[label] = load_model(export_mjcf(vehicle, level_handle="side-bar"))
    runs[label] = push(models[label], handle="side-bar", duration=DURATION, hold_heading=HOLD)
    held = runs[label].time < HOLD
    state = steady_state(vehicle, handle="side-bar")
    print(
        f"{label}: twist held {np.mean(runs[label].free_moment[held][-500:]):+.4f} N m in MuJoCo, "
        f"{float(state.free_moment):+.4f} N m by castorlab; heading change over 4 m let go "
        f"{runs[label].heading[-1] - runs[label].heading[held][-1]:+.4f} rad"
    )

# %%
# The chair in MuJoCo
# -------------------
# MuJoCo's offscreen renderer draws the designed chair a second after the start, pushed at the
# side bar (the red ball at the end of the bent bar, on the chair's right; the other three are the
# rear handles). Where no OpenGL is available the picture is skipped and the trajectories below
# tell the story.
try:
    import mujoco

    label = next(iter(chairs))
    model = models[label]
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    run = push(model, handle="side-bar", duration=1.0, data=data)
    camera = mujoco.MjvCamera()
    camera.lookat[:] = data.xpos[model.body("chassis").id] + np.array([0.2, -0.05, 0.35])
    camera.distance, camera.azimuth, camera.elevation = 2.0, 140.0, -18.0  # from the front, on the right
    with mujoco.Renderer(model, 480, 640) as renderer:
        renderer.update_scene(data, camera=camera)
        image = renderer.render()
    fig, ax = plt.subplots(figsize=(6.5, 4.9))
    ax.imshow(image)
    ax.set_axis_off()
    ax.set_title(f"{label}, pushed at the side bar at 0.83 m/s")
except Exception as error:  # no OpenGL here: say so, the trajectories follow
    print(f"no MuJoCo picture ({type(error).__name__}: {error})")

# %%
# Let go: the trajectories
# ------------------------
# Both chairs start straight along x. After 3 s the caregiver stops twisting (the grey line):
# the designed chair goes on straight, the vertical-castor chair turns left, away from the side
# bar on its right.
fig, (path, heading) = plt.subplots(2, 1, figsize=(6.5, 6.0))
for label, run in runs.items():
    path.plot(run.position[:, 0], run.position[:, 1] * 1e3, label=label)
    travelled = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(run.position, axis=0), axis=1))])
    heading.plot(travelled, np.degrees(run.heading), label=label)
let_go = runs[next(iter(runs))].position[np.searchsorted(runs[next(iter(runs))].time, HOLD), 0]
path.axvline(let_go, color="0.6", lw=0.8)
path.set(xlabel="x [m]", ylabel="y [mm]", title="path of the rear-axle midpoint in MuJoCo")
heading.axvline(HOLD * 0.83, color="0.6", lw=0.8)
heading.set(xlabel="distance travelled [m]", ylabel="heading [deg]")
for ax in (path, heading):
    ax.legend()
    ax.grid(alpha=0.3)
fig.tight_layout()
plt.show()
