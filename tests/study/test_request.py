"""The one request layer: a chair from any source, with one set of defaults and one set of refusals."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from castorlab.errors import ParameterError, ParameterTypeError
from castorlab.study.request import (
    DEFAULT_CASTORS,
    DEFAULT_VEHICLE,
    FIELDS,
    Chair,
    build_chair,
    castor_selection,
    load_vehicle,
    read_value,
)
from castorlab.vehicle.model import Handle, Vehicle

FOUR = "conventional-4-wheel"
CLI_NAMES = {
    "handle_offset": "--handle-offset",
    "handle_y": "--handle-y",
    "push_side": "--push-side",
    "castor_y": "--castor-y",
    "castor_x": "--castor-x",
    "castor": "--castor",
    "handle_z": "--handle-z",
}


def test_the_defaults_are_the_front_ends():
    chair = build_chair()
    assert DEFAULT_VEHICLE == "proof-of-concept-3-wheel" and DEFAULT_CASTORS == "all"
    assert chair.vehicle.to_toml() == Vehicle.preset(DEFAULT_VEHICLE).to_toml()
    assert chair.handle.name == "side-bar" and chair.side == "right" and chair.castor_index == (0,)
    four = build_chair(FOUR)
    assert four.castor_index == (0, 1) and four.selection == (0, 1) and four.name == FOUR
    # a vehicle without a side bar is pushed at its side-most handle
    assert build_chair("shopping-trolley").handle.name == "side"


def test_python_keywords_take_numbers_or_text_with_units():
    by_number = build_chair(
        FOUR, castor=1, castor_x=0.45, castor_y=-0.25, wheel_radius=0.075, mass=80.0, com_z=0.55, handle_z=0.9
    )
    by_text = build_chair(
        FOUR,
        castor="1",
        castor_x="450mm",
        castor_y="-25cm",
        wheel_radius="75mm",
        mass="80kg",
        com_z="55cm",
        handle_z="900mm",
    )
    assert by_number.vehicle.to_toml() == by_text.vehicle.to_toml()
    mount = by_number.vehicle.castors[1]
    assert (float(mount.x), float(mount.y), float(mount.castor.wheel_radius)) == pytest.approx((0.45, -0.25, 0.075))
    assert by_number.vehicle.castors[0] == Vehicle.preset(FOUR).castors[0]  # the other castor as it was
    assert float(by_number.vehicle.mass) == 80.0 and float(by_number.vehicle.center_of_mass[2]) == 0.55
    assert float(by_number.handle.z) == 0.9 and by_number.castor_index == (1,)


def test_a_castor_option_sets_every_chosen_castor_or_each_its_own():
    """One rule for --castor-x, --castor-y and --wheel-radius: one value for all, or one per castor."""
    both = build_chair(FOUR, castor_x=0.5)
    assert [float(m.x) for m in both.vehicle.castors] == [0.5, 0.5]
    each = build_chair(FOUR, castor_x="0.5,0.55", castor_y="0.25,-0.25", wheel_radius=(0.1, 0.11))
    assert [(float(m.x), float(m.y), float(m.castor.wheel_radius)) for m in each.vehicle.castors] == [
        (0.5, 0.25, 0.1),
        (0.55, -0.25, 0.11),
    ]
    with pytest.raises(
        ParameterError,
        match=r"^--castor-y 0.2: castors 0 and 1 would share the mount point "
        r"\(0.42, 0.2\) m; .*--castor N",
    ):
        build_chair(FOUR, castor_y="0.2", names=CLI_NAMES)
    with pytest.raises(ParameterError, match=r"^--castor-x 0.4,0.5,0.6: 3 values for 2 castors \(0, 1\)"):
        build_chair(FOUR, castor_x="0.4,0.5,0.6", names=CLI_NAMES)
    # one castor chosen: a single y moves it alone, and a list is one value too many
    alone = build_chair(FOUR, castor=0, castor_y=0.3)
    assert [float(m.y) for m in alone.vehicle.castors] == [0.3, -0.22]
    with pytest.raises(ParameterError, match="2 values for 1 castor "):
        build_chair(FOUR, castor=0, castor_y="0.3,0.2")
    # a single castor moved onto the other is refused as well
    with pytest.raises(ParameterError, match="castors 0 and 1 would share the mount point"):
        build_chair(FOUR, castor=0, castor_y=-0.22)


def test_the_handle_is_moved_placed_or_put_on_a_side():
    mirrored = build_chair(push_side="left")
    assert float(mirrored.handle.y) == pytest.approx(0.40) and mirrored.side == "left"
    offset = build_chair(push_side="right", handle_offset="250mm")
    assert float(offset.handle.y) == pytest.approx(-0.25)
    kept_side = build_chair(handle_offset=0.3)  # the handle's own side
    assert float(kept_side.handle.y) == pytest.approx(-0.3)
    new = build_chair(handle="my-bar", handle_x=0.05, push_side="left", handle_offset=0.35, handle_z=0.9)
    assert new.handle == Handle("my-bar", 0.05, 0.35, 0.9) and new.vehicle.handle("my-bar") == new.handle
    assert len(new.vehicle.handles) == len(Vehicle.preset(DEFAULT_VEHICLE).handles) + 1
    moved = build_chair(handle_x=0.1, handle_y="-300mm", handle_z="90cm")
    assert (float(moved.handle.x), float(moved.handle.y), float(moved.handle.z)) == pytest.approx((0.1, -0.3, 0.9))


@pytest.mark.parametrize(
    "values, cli, app",
    [
        (
            dict(handle_y="-0.3", push_side="left"),
            "--handle-y places the handle at one y; give it, or --push-side with --handle-offset, not both",
            "handle_y places the handle at one y; give it, or handle_side with handle_offset, not both",
        ),
        (
            dict(handle_offset="-0.1"),
            "--handle-offset -0.1: a distance from the center line, >= 0 (the side is --push-side)",
            "handle_offset -0.1: a distance from the center line, >= 0 (the side is handle_side)",
        ),
        (
            dict(push_side="up"),
            "--push-side = 'up': use 'left' or 'right'",
            "handle_side = 'up': use 'left' or 'right'",
        ),
        (dict(handle_z="-1"), "--handle-z = -1.0 is not allowed", "handle_height = -1.0 is not allowed"),
        (
            dict(handle_offset="2km"),
            "--handle-offset = 2000 m is beyond the limit of 1000 m",
            "handle_offset = 2000 m is beyond the limit of 1000 m",
        ),
        (dict(castor="5"), "--castor 5: this vehicle has castors 0 to 0", "castor 5: this vehicle has castors 0 to 0"),
        (dict(castor="x"), "--castor x: use an index", "castor x: use an index"),
    ],
)
def test_one_refusal_named_as_each_front_end_names_the_value(values, cli, app):
    app_names = {"handle_z": "handle_height", "push_side": "handle_side"}
    with pytest.raises(ParameterError) as caught:
        build_chair(**values, names=CLI_NAMES)
    assert str(caught.value).startswith(cli)
    with pytest.raises(ParameterError) as caught:
        build_chair(**values, names=app_names)
    assert str(caught.value).startswith(app)


def test_unknown_fields_handles_and_vehicles_are_refused():
    with pytest.raises(ParameterError, match="unknown chair field.s. handle_w"):
        build_chair(handle_w=0.3)
    with pytest.raises(ParameterError, match="unknown handle 'tow-bar'"):
        build_chair(handle="tow-bar", handle_z=1.0)
    with pytest.raises(ParameterError, match="unknown vehicle preset 'bus'"):
        build_chair("bus")
    with pytest.raises(ParameterTypeError, match="vehicle: expected a preset name, a file or a Vehicle"):
        load_vehicle(42)


def test_a_vehicle_holds_one_value_per_field(tmp_path):
    text = Vehicle.preset(DEFAULT_VEHICLE).to_toml().replace("cant = 0.1\n", "cant = [0.0, 0.1]\n")
    (tmp_path / "v.toml").write_text(text)
    with pytest.raises(
        ParameterError,
        match=r"^--vehicle .*v.toml: castor 0 \(front\) has 2 values of cant; a chair "
        "takes one value per field",
    ):
        build_chair(str(tmp_path / "v.toml"), names={"vehicle": "--vehicle"})
    swept = Vehicle.preset(DEFAULT_VEHICLE).replace(mass=np.array([50.0, 60.0]))
    with pytest.raises(ParameterError, match="one value per field"):
        build_chair(swept)
    (tmp_path / "ok.toml").write_text(Vehicle.preset(FOUR).to_toml())
    assert build_chair(tmp_path / "ok.toml").vehicle.to_toml() == Vehicle.preset(FOUR).to_toml()


def test_a_front_end_reads_its_values_its_own_way():
    seen = []

    def read(value, kind, name, many):
        seen.append((value, kind, name, many))
        return read_value(value, kind, name, many)

    build_chair(FOUR, castor_x="0.5", mass="70", names={"castor_x": "--castor-x"}, read=read)
    assert sorted(seen) == [("0.5", "length", "--castor-x", True), ("70", "mass", "mass", False)]
    assert set(FIELDS) >= {"castor_x", "mass", "handle_offset"}
    assert build_chair(mass="", com_x=None).vehicle.to_toml() == Vehicle.preset(DEFAULT_VEHICLE).to_toml()


def test_castor_selection_and_the_chair_check_themselves():
    four = Vehicle.preset(FOUR)
    assert castor_selection("all", four) == (0, 1) and castor_selection(" 1 ", four) == (1,)
    assert castor_selection((1, 0), four) == (0, 1) and castor_selection("0,1", four) == (0, 1)
    with pytest.raises(ParameterError, match="castor 0,0: this vehicle has castors 0 to 1"):
        castor_selection("0,0", four)
    with pytest.raises(ParameterError, match="not where the vehicle has it"):
        Chair(four, replace(four.handle("side-bar"), y=0.1), (0,))
    with pytest.raises(ParameterTypeError, match="expected a number or a text with a unit"):
        read_value(True, "length", "castor_x")
