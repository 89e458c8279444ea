"""castorlab.export.runtime: castorlab's rolling-resistance law in MuJoCo, and what needs MuJoCo."""

from __future__ import annotations

import subprocess
import sys

import mujoco
import numpy as np
import pytest

from castorlab import ParameterError, Vehicle, export_mjcf, kinematics
from castorlab.export.runtime import RollingResistance, WheelContacts, _roll_straight, load_model


def _rolling(chair, speed):
    model = load_model(export_mjcf(chair))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    _roll_straight(mujoco, model, data, model.body("chassis").id, speed)
    mujoco.mj_step(model, data, nstep=100)  # 0.02 s: every wheel settled on the floor
    return model, data


@pytest.mark.parametrize("speed", [0.83, -0.5])
def test_the_law_is_castorlabs_drag_and_moment_on_every_wheel(speed):
    chair = Vehicle.preset("proof-of-concept-3-wheel").with_castor(0, cant=0.1)
    model, data = _rolling(chair, speed)
    rolling = RollingResistance(model)
    force, moment, _point, normal = rolling.wrenches(data)
    assert rolling.wheels.wheels == ("rear-left", "rear-right", "front")
    sign = np.sign(speed)
    # the chassis has turned a little in 0.02 s: castorlab's vehicle-frame vectors, turned with it
    x_axis = data.xmat[model.body("chassis").id].reshape(3, 3)[:, 0]
    c, s = x_axis[:2] / np.hypot(*x_axis[:2])
    turn = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    f_rear, r_rear = float(chair.rear_axle.rolling_resistance), float(chair.rear_axle.wheel_radius)
    for k in (0, 1):  # spec section 9: a rear wheel rolling forward, -f N b1 and -f N r b2
        np.testing.assert_allclose(force[k], turn @ [-sign * f_rear * normal[k], 0, 0], atol=1e-7)
        np.testing.assert_allclose(moment[k], turn @ [0, -sign * f_rear * normal[k] * r_rear, 0], atol=1e-7)
    kin = kinematics(chair.castors[0].castor, float(data.qpos[model.jnt_qposadr[model.joint("swivel-front").id]]))
    f = float(chair.castors[0].rolling_resistance)
    # the castor: F_l = -f F_n along l (against its rolling), M_t = f F_n r_w along t (spec section 3);
    # castorlab's l and t hold for a level chassis, MuJoCo's has pitched and rolled a little
    drag = f * normal[2]
    np.testing.assert_allclose(force[2], -sign * drag * turn @ kin.l, atol=1e-4 * drag)
    np.testing.assert_allclose(moment[2], sign * drag * 0.095 * turn @ kin.t, atol=1e-4 * drag * 0.095)
    assert np.all(normal > 0)


def test_the_wrench_acts_on_the_wheels_carrier_unless_free_axle():
    model, data = _rolling(Vehicle.preset("proof-of-concept-3-wheel"), 0.83)
    for free_axle, prefix in ((False, ("hub-", "hub-", "fork-")), (True, ("wheel-", "wheel-", "wheel-"))):
        rolling = RollingResistance(model, free_axle=free_axle)
        data.xfrc_applied[:] = 0.0
        rolling.apply(data)
        loaded = {
            mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b)
            for b in np.nonzero(np.any(data.xfrc_applied != 0, axis=1))[0]
        }
        assert loaded == {p + w for p, w in zip(prefix, ("rear-left", "rear-right", "front"))}


def test_a_model_without_the_coefficients_is_refused():
    text = export_mjcf(Vehicle.preset("proof-of-concept-3-wheel"))
    stripped = load_model(text.replace('name="rolling-resistance-front"', 'name="something-else"'))
    with pytest.raises(ParameterError, match="no custom numeric 'rolling-resistance-front'"):
        RollingResistance(stripped)
    assert WheelContacts(stripped).wheels == ("rear-left", "rear-right", "front")
    with pytest.raises(ParameterError, match="no wheel"):
        WheelContacts(mujoco.MjModel.from_xml_string("<mujoco><worldbody/></mujoco>"))


def test_writing_needs_no_mujoco_and_running_names_the_extra():
    code = """
import sys
sys.modules["mujoco"] = None
import castorlab
from castorlab.export.runtime import RollingResistance
chair = castorlab.Vehicle.preset("proof-of-concept-3-wheel")
assert "<mujoco" in castorlab.export_mjcf(chair) and "<robot" in castorlab.export_urdf(chair)
try:
    RollingResistance(None)
except castorlab.MissingDependencyError as error:
    print(error)
"""
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert result.returncode == 0, result.stderr
    assert 'needs mujoco, which is not installed; install it with: pip install "castorlab[mujoco]"' in result.stdout
