"""The app's answers are the core's: each view checked against the API it calls and against an independent route."""

from __future__ import annotations

import math

import numpy as np
import pytest

from castorlab import Castor
from castorlab.app import api
from castorlab.app.castor_views import SWIVEL_SAMPLES
from castorlab.castor.cosine import cosine_lateral_force
from castorlab.errors import ParameterError
from castorlab.study.words import tilt_sentence
from castorlab.vehicle.cant_design import zero_moment_cant
from castorlab.vehicle.maneuver import Maneuver
from castorlab.vehicle.model import Vehicle
from castorlab.vehicle.steady import steady_state


def test_castor_view_is_the_core_for_the_same_design():
    query = {
        "cant": "7deg",
        "rake": "0.03",
        "trail": "45mm",
        "normal_force": "80",
        "rolling_resistance": "0.02",
        "swivel": "30deg",
    }
    view = api.castor_view(query)
    castor = Castor(cant=math.radians(7), rake=0.03, trail=0.045)
    swivel = np.array(view["swivel"])
    assert swivel[0] == -math.pi and swivel[-1] == math.pi and swivel.size == SWIVEL_SAMPLES
    loads = castor.loads(swivel, 80.0, 0.02)
    # normalized by the load: the model is linear in F_n, so 80 N and 1 N give the same ratio
    np.testing.assert_allclose(view["lateral"]["full"], loads.lateral_force / 80.0, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(view["lateral"]["cosine"], cosine_lateral_force(castor.cant, swivel, 1.0, castor.rake))
    np.testing.assert_allclose(view["bearing"]["swivel_bending_moment"], loads.swivel_bending_moment)
    np.testing.assert_allclose(view["height"], castor.kinematics(swivel).height)
    now = castor.loads(math.radians(30), 80.0, 0.02)
    assert view["summary"]["lateral_force"] == pytest.approx(float(now.lateral_force), rel=1e-12)
    # an independent side: at swivel 0 the cosine rule holds to the published few per mille
    assert view["summary"]["normalized_lateral_force_at_0"] == pytest.approx(math.radians(7), abs=0.01)
    assert view["summary"]["height_peak_to_peak"] == pytest.approx(float(castor.height_range().peak_to_peak))
    from castorlab.castor.cosine import cosine_difference

    fine = float(cosine_difference(castor, 0.02).max_difference)  # 3600 samples
    assert view["summary"]["cosine_max_difference"] == pytest.approx(fine, rel=1e-4)
    assert Castor.from_dict(__import__("tomllib").loads(view["toml"])["castor"]) == castor


def test_the_picture_is_the_castor_geometry():
    view = api.castor_view({"swivel": "1.0"})
    picture = view["picture"]
    castor = Castor.preset("reference-treadmill")
    kin = castor.kinematics(1.0)
    np.testing.assert_allclose(picture["C"], kin.C)
    # the contact point lies one wheel radius from the wheel center, on the rim drawn
    assert np.linalg.norm(np.subtract(picture["C"], picture["A"])) == pytest.approx(castor.wheel_radius)
    rim = np.array(picture["rim"])
    np.testing.assert_allclose(np.linalg.norm(rim - picture["A"], axis=1), castor.wheel_radius)
    np.testing.assert_allclose(picture["contact_force"], castor.loads(1.0, 60.0, 0.025).contact_force)


def test_chair_view_answers_with_the_designed_cant_in_words():
    view = api.chair_view({})
    chair = Vehicle.preset("proof-of-concept-3-wheel")
    design = zero_moment_cant(chair, handle="side-bar")
    assert view["answer"]["cant"] == pytest.approx(float(design.cant), abs=1e-12)
    assert view["answer"]["sentence"] == tilt_sentence(float(design.cant), handle_y=-0.40, handle_name="side-bar")
    assert "5.14 deg" in view["answer"]["sentence"] and "right" in view["answer"]["sentence"]
    straight = view["free_moments"][0]
    assert straight["maneuver"] == "straight"
    assert straight["design"] == pytest.approx(0.0, abs=1e-9)  # the design's own condition
    assert straight["vertical"] == pytest.approx(-1.82, abs=0.01)  # the README's vertical-axis figure
    uphill = view["free_moments"][3]
    assert uphill["maneuver"] == "uphill, 2 % grade"  # the report's and the CLI's 2 %, not 2 deg
    expected = steady_state(
        chair.with_castor(0, cant=float(design.cant)), Maneuver(grade=math.atan(0.02)), handle="side-bar"
    ).free_moment
    assert uphill["design"] == pytest.approx(float(expected), rel=1e-12)


def test_a_left_handle_mirrors_the_answer():
    right = api.chair_view({"handle_side": "right"})
    left = api.chair_view({"handle_side": "left"})
    assert left["answer"]["cant"] == pytest.approx(-right["answer"]["cant"], rel=1e-9)
    assert "to the left, toward the caregiver at the left" in left["answer"]["sentence"]
    for a, b in zip(right["free_moments"], left["free_moments"]):
        if "turn" not in a["maneuver"] and "cross" not in a["maneuver"]:
            assert b["vertical"] == pytest.approx(-a["vertical"], rel=1e-9, abs=1e-12)


def test_the_chair_lies_on_its_own_curve_of_the_design_chart():
    query = {"mass": "70", "com_x": "0.1", "handle_offset": "0.33"}
    view = api.chair_view(query)
    chart = api.chair_chart(query)
    point = chart["chair"]
    i = chart["load_fraction"].index(point["load_fraction"])
    j = chart["offset"].index(point["offset"])
    assert point["offset"] == pytest.approx(0.33)
    assert chart["cant"][i][j] == pytest.approx(point["cant"], abs=1e-9)
    assert point["cant"] == pytest.approx(view["answer"]["cant"])


def test_chair_inputs_change_the_vehicle():
    chair, handle, inputs = api.chair_from_query(
        {
            "castor_x": "0.5",
            "castor_y": "0.02",
            "mass": "80",
            "com_z": "0.6",
            "handle_height": "0.9",
            "handle_offset": "0.3",
            "handle_side": "left",
        }
    )
    assert (float(chair.castors[0].x), float(chair.castors[0].y)) == (0.5, 0.02)
    assert float(chair.mass) == 80 and float(chair.center_of_mass[2]) == 0.6
    assert (float(handle.y), float(handle.z)) == (0.3, 0.9) and chair.handle("side-bar") == handle
    assert inputs["handle_side"] == "left"


@pytest.mark.parametrize(
    "query, start",
    [
        ({"cant": "2rad"}, "cant = 2.0 is not allowed"),
        ({"trail": "5 parsecs"}, "trail"),
        ({"normal_force": "-3"}, "normal_force"),
        ({"rolling_resistance": "1.5"}, "rolling_resistance"),
    ],
)
def test_bad_castor_values_name_the_parameter(query, start):
    with pytest.raises(ParameterError, match="^" + start.split()[0]):
        api.castor_view(query)


@pytest.mark.parametrize(
    "query, text",
    [
        ({"handle_side": "up"}, "handle_side = 'up'"),
        ({"vehicle": "bus"}, "unknown vehicle preset 'bus'"),
        ({"handle": "tow-bar"}, "unknown handle 'tow-bar'"),
        ({"mass": "-4"}, "mass"),
    ],
)
def test_bad_chair_values_are_one_line_errors(query, text):
    with pytest.raises(ParameterError) as caught:
        api.chair_view(query)
    assert text in str(caught.value) and "\n" not in api.one_line(caught.value)


GOOD_VEHICLE = Vehicle.preset("proof-of-concept-3-wheel").to_toml()
BAD_FILES = {
    "broken.toml": b"[vehicle\nmass = 1\n",
    "wrong-key.toml": GOOD_VEHICLE.replace("yaw_inertia", "yaw_inertai").encode(),
    "latin1.toml": GOOD_VEHICLE.replace('name = "proof', 'name = "\xb0proof').encode("latin-1"),
}


@pytest.mark.parametrize("name", sorted(BAD_FILES))
def test_a_bad_vehicle_file_gives_the_command_lines_message(cli, tmp_path, name):
    raw = BAD_FILES[name]
    with pytest.raises(ParameterError) as caught:
        api.read_design_file("vehicle", name, raw)
    (tmp_path / name).write_bytes(raw)
    status, _out, err = cli("design", "--vehicle", name)
    assert status == 2
    assert err.strip() == f"castorlab design: error: {api.one_line(caught.value)}"


def test_a_bad_castor_file_gives_the_command_lines_message(cli, tmp_path):
    raw = b'[castor]\ncant = "5.7 degrees"\n'
    with pytest.raises(ParameterError) as caught:
        api.read_design_file("castor", "../../etc/my design.toml", raw)
    (tmp_path / "my_design.toml").write_bytes(raw)
    _status, _out, err = cli("forces", "--design", "my_design.toml")
    assert err.strip() == f"castorlab forces: error: {api.one_line(caught.value)}"


def test_uploads_are_size_limited_and_links_carry_the_file():
    from castorlab.constants import MAX_UPLOAD_BYTES

    with pytest.raises(ParameterError, match=f"up to {MAX_UPLOAD_BYTES} bytes"):
        api.read_design_file("vehicle", "big.toml", b"#" * (MAX_UPLOAD_BYTES + 1))
    text = GOOD_VEHICLE.replace("mass = 54.0", "mass = 61.0")
    chair, _handle, inputs = api.chair_from_query({"vehicle_toml": api.encode_file(text), "vehicle_file": "mine.toml"})
    assert inputs["mass"] == 61.0 and chair.castors[0].x == Vehicle.preset("proof-of-concept-3-wheel").castors[0].x
    with pytest.raises(ParameterError, match="mine.toml"):
        api.chair_from_query({"vehicle_toml": "!!!", "vehicle_file": "mine.toml"})


def test_csv_of_each_plot_has_units_and_the_plotted_numbers():
    query = {"cant": "0.12"}
    lines = api.plot_csv("lateral", query).splitlines()
    assert lines[0] == "swivel [rad],normalized_lateral_force [1],cosine_approximation [1]"
    assert len(lines) == 1 + SWIVEL_SAMPLES
    view = api.castor_view(query)
    middle = [float(v) for v in lines[1 + SWIVEL_SAMPLES // 2].split(",")]
    assert middle == [view["swivel"][90], view["lateral"]["full"][90], view["lateral"]["cosine"][90]]
    assert api.plot_csv("chart", {}).startswith("offset [m],cant at load fraction")
    assert api.plot_csv("free_moments", {}).splitlines()[1].startswith('"straight",')
    assert api.plot_csv("castor3d", {}).splitlines()[1].startswith('"D",')
    with pytest.raises(ParameterError, match="plot = 'pie'"):
        api.plot_csv("pie", {})


def test_shimmy_view_is_the_shimmy_chart():
    from castorlab.castor.shimmy_design import shimmy_chart
    from castorlab.castor.tire import Tire

    view = api.shimmy_view({"swivel_damping": "0.05"})
    chart = shimmy_chart(
        Castor.preset("reference-treadmill"),
        view["trail"],
        view["speed"],
        normal_force=60.0,
        tire=Tire.preset("solid-castor"),
        swivel_inertia=0.0025,
        swivel_damping=0.05,
        rolling_resistance=0.025,
    )
    np.testing.assert_allclose(np.array(view["max_real"], dtype=float), chart.max_real, equal_nan=True)
    for _trail, critical, row in zip(view["trail"], view["critical_speed"], chart.max_real):
        if critical is None:
            assert not np.any(row > 0)
        else:
            assert row[view["speed"].index(critical)] > 0 and not np.any(row[: view["speed"].index(critical)] > 0)


# ---------------------------------------------------------------------- population view
def test_population_view_is_robust_design_for_the_same_population():
    from castorlab.vehicle.model import Vehicle
    from castorlab.vehicle.population import Distribution, Population
    from castorlab.vehicle.robust_design import robust_design

    query = {
        "mass_std": "12kg",
        "handle_height_std": "4cm",
        "floor_rr_low": "0.005",
        "floor_rr_high": "0.03",
        "samples": "800",
        "seed": "7",
        "threshold": "1.5Nm",
    }
    view = api.population_view(query)
    # the same population written out by hand around the preset chair (54 kg, side bar 1 m high)
    chair = Vehicle.preset("proof-of-concept-3-wheel")
    mass = float(chair.mass)
    population = Population(
        {
            "mass": Distribution("normal", std=12.0, low=0.5 * mass, high=1.5 * mass),
            "handle_z": Distribution("normal", std=0.04, low=0.0),
            "rear_rolling_resistance": Distribution("uniform", low=0.005, high=0.03),
        },
        samples=800,
        seed=7,
    )
    design = robust_design(chair, population, handle="side-bar", castor_index="all", threshold=1.5)
    assert view["answer"]["cant"] == design.cant and view["answer"]["nominal_cant"] == design.nominal_cant
    assert view["shares"] == {
        "robust": design.share_above,
        "nominal": design.nominal_share_above,
        "vertical": design.vertical_share_above,
    }
    assert view["values"]["robust"] == design.value and view["samples"] == 800 and view["threshold"] == 1.5
    handle = chair.handle("side-bar")
    assert view["answer"]["sentence"] == tilt_sentence(
        design.cant, handle_y=float(handle.y), handle_name="side-bar", castors=len(design.castor_index)
    )
    # the robust cant is no worse than the nominal one for the statistic it minimizes
    assert design.value <= design.nominal_value + 1e-12 and design.value < design.vertical_value
    # the histogram is a density of the robust cant's profile free moments
    centers = np.array(view["histogram"]["free_moment"])
    density = np.array(view["histogram"]["robust"])
    assert density.sum() * (centers[1] - centers[0]) == pytest.approx(1.0)
    # another seed draws another population
    assert api.population_view({**query, "seed": "8"})["answer"]["cant"] != view["answer"]["cant"]
    csv = api.plot_csv("population", query).splitlines()
    assert csv[0].startswith("free_moment [N m],density_robust [1/(N m)]") and len(csv) == 1 + len(centers)


@pytest.mark.parametrize(
    "query, match",
    [
        ({"samples": "1000000"}, "samples = 1e\\+06 is not allowed"),
        ({"samples": "2.5"}, "samples = '2.5' is not allowed; use a whole number"),
        ({"mass_std": "-1kg"}, "mass_std = -1.0"),
        ({"floor_rr_low": "0.05", "floor_rr_high": "0.01"}, "floor_rr_low = 0.05, floor_rr_high = 0.01"),
        ({"threshold": "0Nm"}, "threshold = 0.0 N m"),
        ({"handle_height_std": "3deg"}, "handle_height_std"),
    ],
)
def test_population_view_refuses_bad_values_naming_them(query, match):
    with pytest.raises(ParameterError, match=match):
        api.population_view(query)
