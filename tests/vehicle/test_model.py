"""Vehicle description: normal forces, TOML files and their errors."""

import numpy as np
import pytest

from castorlab import Castor
from castorlab.constants import GRAVITY
from castorlab.errors import CastorlabError, ParameterError
from castorlab.vehicle.model import CastorMount, Handle, RearAxle, Vehicle, normal_forces
from castorlab.vehicle.presets import vehicle_presets


def test_three_wheel_normal_forces_are_statically_determinate():
    x = np.array([0.0, 0.0, 0.4])
    y = np.array([0.25, -0.25, 0.05])
    n = normal_forces(x, y, 500.0, 0.1, 0.02)
    # closed form: moments about the rear axle, then about the centerline
    castor = 500.0 * 0.1 / 0.4
    left = (500.0 * 0.02 - castor * 0.05 + (500.0 - castor) * 0.25) / 0.5
    assert n == pytest.approx([left, 500.0 - castor - left, castor])


def test_four_wheel_rule_balances_and_is_symmetric():
    x = np.array([0.0, 0.0, 0.42, 0.42])
    y = np.array([0.28, -0.28, 0.22, -0.22])
    n = normal_forces(x, y, 900.0, 0.12, 0.0)
    assert n.sum() == pytest.approx(900.0)
    assert (n * x).sum() == pytest.approx(900.0 * 0.12)
    assert (n * y).sum() == pytest.approx(0.0, abs=1e-9)
    assert n[0] == pytest.approx(n[1]) and n[2] == pytest.approx(n[3])
    with pytest.raises(ParameterError, match="on one line"):
        normal_forces(np.zeros(3), np.array([0.0, 1.0, 2.0]), 1.0, 0.0, 0.5)


def test_vehicle_validation_names_fields():
    axle = RearAxle()
    mount = CastorMount(Castor(), x=0.4)
    with pytest.raises(ParameterError, match="mass = -1.0 is not allowed"):
        Vehicle(axle, (mount,), mass=-1.0, center_of_mass=(0.1, 0, 0.4), yaw_inertia=5.0)
    with pytest.raises(ParameterError, match="at least one castor"):
        Vehicle(axle, (), mass=50.0, center_of_mass=(0.1, 0, 0.4), yaw_inertia=5.0)
    with pytest.raises(ParameterError, match="center_of_mass: expected"):
        Vehicle(axle, (mount,), mass=50.0, center_of_mass=(0.1, 0), yaw_inertia=5.0)
    with pytest.raises(ParameterError, match="track_width = 0.0"):
        RearAxle(track_width=0.0)
    with pytest.raises(ParameterError, match="castor x = -0.1"):
        CastorMount(Castor(), x=-0.1)
    with pytest.raises(ParameterError, match="unknown handle 'nope'; this vehicle has: rear-left"):
        Vehicle.preset("conventional-4-wheel").handle("nope")
    with pytest.raises(ParameterError, match="names must be unique"):
        Vehicle(axle, (mount,), 50.0, (0.1, 0, 0.4), 5.0, handles=(Handle("a", 0, 0), Handle("a", 0, 1)))


@pytest.mark.parametrize("name", sorted(vehicle_presets()))
def test_toml_round_trip(tmp_path, name):
    vehicle = Vehicle.preset(name)
    path = tmp_path / "v.toml"
    vehicle.to_toml(path)
    loaded = Vehicle.from_toml(path)
    assert loaded.to_toml() == vehicle.to_toml()
    assert float(loaded.mass) == float(vehicle.mass)
    assert [h.name for h in loaded.handles] == [h.name for h in vehicle.handles]


def test_toml_with_preset_castor_and_units(tmp_path):
    path = tmp_path / "v.toml"
    path.write_text("""
[vehicle]
mass = "60kg"
center_of_mass = ["10cm", 0, 0.5]
yaw_inertia = 5
[rear_axle]
track_width = "550mm"
[[castor]]
preset = "reference-treadmill"
x = "42cm"
cant = "6deg"
[[handle]]
name = "side-bar"
x = 0
y = "-40cm"
""")
    vehicle = Vehicle.from_toml(path)
    assert vehicle.castors[0].castor.cant == pytest.approx(np.radians(6))
    assert vehicle.castors[0].castor.trail == 0.05 and vehicle.castors[0].x == pytest.approx(0.42)
    assert vehicle.handle("side-bar").y == pytest.approx(-0.4)
    assert float(vehicle.weight) == pytest.approx(60 * GRAVITY)


@pytest.mark.parametrize(
    "text, match",
    [
        (
            "[vehicle]\nmass=1\ncenter_of_mass=[0,0,0]\nyaw_inertia=1\nwheels=3\n[rear_axle]\n[[castor]]\nx=0.4\n",
            r"v.toml: \[vehicle\]: unknown key 'wheels'",
        ),
        (
            "[vehicle]\nmass=1\ncenter_of_mass=[0,0,0]\nyaw_inertia=1\n[rear_axle]\n[[castor]]\nx=0.4\ncnat=0.1\n",
            r"v.toml: \[\[castor\]\] #1: unknown key 'cnat'",
        ),
        (
            "[vehicle]\nmass=1\ncenter_of_mass=[0,0,0]\n[rear_axle]\n[[castor]]\nx=0.4\n",
            r"v.toml: \[vehicle\]: missing key 'yaw_inertia'",
        ),
        ("[vehicle]\nmass=1\ncenter_of_mass=[0,0,0]\nyaw_inertia=1\n[rear_axle]\n", "v.toml: missing key 'castor'"),
        (
            "[vehicle]\nmass='1m'\ncenter_of_mass=[0,0,0]\nyaw_inertia=1\n[rear_axle]\n[[castor]]\nx=0.4\n",
            "mass: unknown or wrong unit 'm'",
        ),
        (
            "[vehicle]\nmass=1\ncenter_of_mass=[0,0,0]\nyaw_inertia=1\n[rear_axle]\n[[castor]]\nx=0.4\n[[handle]]\nx=0\ny=0\n",
            r"\[\[handle\]\] #1: missing key 'name'",
        ),
    ],
)
def test_bad_vehicle_files(tmp_path, text, match):
    path = tmp_path / "v.toml"
    path.write_text(text)
    with pytest.raises(ParameterError, match=match):
        Vehicle.from_toml(path)


def test_with_castor_and_replace():
    vehicle = Vehicle.preset("conventional-4-wheel")
    changed = vehicle.with_castor(1, cant=0.1)
    assert changed.castors[1].castor.cant == 0.1 and changed.castors[0].castor.cant == 0.0
    with pytest.raises(ParameterError, match="castor index 5 is out of range"):
        vehicle.with_castor(5, cant=0.1)
    with pytest.raises(ParameterError, match="unknown key 'masss'"):
        vehicle.replace(masss=3)
    assert "conventional-4-wheel" in repr(vehicle) and "kg" in repr(vehicle)


# ---------------------------------------------------------------- vehicle files with wrong types
def _drop_table(text, header):
    """``text`` without the table that starts with the line ``header``."""
    start = text.index(header + "\n")
    end = text.find("\n[", start + len(header))
    return text[:start] + (text[end + 1 :] if end >= 0 else "")


@pytest.mark.parametrize(
    "edit, message",
    [
        (
            lambda t: "rear_axle = 5\n" + _drop_table(t, "[rear_axle]"),
            r"v.toml: rear_axle must be a table, got an "
            "integer 5",
        ),
        (lambda t: "vehicle = [1, 2]\n" + _drop_table(t, "[vehicle]"), r"v.toml: vehicle must be a table"),
        (lambda t: "castor = 5\n" + _drop_table(t, "[[castor]]"), r"v.toml: castor must be an array of tables"),
        (
            lambda t: t.replace('name = "front"', 'name = "front"\npreset = ["x"]'),
            r"v.toml: \[\[castor\]\] #1 preset must be a string, got an array \['x'\]",
        ),
        (lambda t: t.replace('name = "front"', "name = 5"), r"\[\[castor\]\] #1 name must be a string"),
        (lambda t: t.replace('name = "side-bar"', 'name = ["side-bar"]'), r"\[\[handle\]\] #4 name must be a string"),
        (lambda t: t.replace("mass = 54.0", 'mass = "54m"'), r"\[vehicle\] mass: unknown or wrong unit 'm'"),
        (
            lambda t: t.replace("mass = 54.0", "mass = -54.0"),
            r"mass = -54.0 is not allowed; mass must be a finite "
            r"mass > 0 kg",
        ),
    ],
)
def test_vehicle_file_with_wrong_types_is_one_error_naming_file_table_and_key(tmp_path, edit, message):
    path = tmp_path / "v.toml"
    text = Vehicle.preset("proof-of-concept-3-wheel").to_toml()
    changed = edit(text)
    assert changed != text
    path.write_text(changed)
    with pytest.raises(CastorlabError, match=message):
        Vehicle.from_toml(path)


def test_the_calibrated_rear_rolling_resistance_is_the_calibration():
    """The preset's stored coefficient is the root the calibration finds: the control pulls 4.55 N."""
    from castorlab.vehicle.presets import (
        CALIBRATED_REAR_ROLLING_RESISTANCE,
        PUBLISHED_PULL,
        calibrate_rear_rolling_resistance,
    )
    from castorlab.vehicle.steady import steady_state

    assert pytest.approx(calibrate_rear_rolling_resistance(), rel=1e-12) == CALIBRATED_REAR_ROLLING_RESISTANCE
    control = Vehicle.preset("proof-of-concept-3-wheel").with_castor(0, cant=0.0)
    assert float(steady_state(control, handle="rear-center").push_force) == pytest.approx(PUBLISHED_PULL, abs=1e-12)


@pytest.mark.parametrize("name", ["\x1b[2J\x1b]0;pwned\x07x", "a\u202eb", "nul\x00", "x" * 201])
@pytest.mark.parametrize("where", ["vehicle", "handle", "castor"])
def test_a_name_that_would_not_print_as_it_reads_is_refused(name, where):
    """Names reach terminals, tables and XML: escape sequences, bidi overrides and NULs are refused."""
    from dataclasses import replace

    from castorlab.errors import ParameterError
    from castorlab.vehicle.model import Handle, Vehicle

    chair = Vehicle.preset("proof-of-concept-3-wheel")
    with pytest.raises(ParameterError, match=rf"{where} name"):
        if where == "vehicle":
            replace(chair, name=name)
        elif where == "handle":
            Handle(name, 0.0, 0.0, 1.0)
        else:
            replace(chair.castors[0], name=name)


def test_a_vehicle_has_at_most_max_castors():
    from dataclasses import replace

    from castorlab.constants import MAX_CASTORS
    from castorlab.errors import ParameterError
    from castorlab.vehicle.model import Vehicle

    chair = Vehicle.preset("conventional-4-wheel")
    mounts = tuple(replace(chair.castors[0], y=0.01 * i, name=f"c{i}") for i in range(MAX_CASTORS))
    assert len(replace(chair, castors=mounts).castors) == MAX_CASTORS
    with pytest.raises(
        ParameterError, match=rf"castors: {MAX_CASTORS + 1} castors; a vehicle has at most {MAX_CASTORS}"
    ):
        replace(chair, castors=(*mounts, replace(mounts[0], name="one more")))
