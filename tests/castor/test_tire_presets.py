"""Tire presets say where their numbers come from; the estimates are recomputed here from what they state."""

import math

import pytest

from castorlab.castor.tire import TIRE_PRESETS, Tire, shore_a_modulus, solid_tire_estimate, tire_presets


def test_every_preset_states_its_basis():
    for name, source in tire_presets().items():
        assert len(source) > 60, name
        assert Tire.preset(name).name == name
    for name in ("solid-polyurethane", "soft-roll", "pneumatic"):
        assert tire_presets()[name].startswith("an estimate")


def _brush(hardness, thickness, width, radius=0.095, load=60.0):
    # written out here: Gent's Shore A relation, a thin layer on a rigid hub, the brush with a rigid carcass
    e = 0.0981 * (56 + 7.62336 * hardness) / (0.137505 * (254 - 2.54 * hardness)) * 1e6
    a = (3 * load * thickness * radius / (2 * width * e)) ** (1 / 3)
    return e, a, 2 * (e / 3) * width / thickness * a * a / load


@pytest.mark.parametrize(
    "name, hardness, thickness, width, modulus_mpa, half_length_mm",
    [("solid-polyurethane", 95, 0.012, 0.025, 44, 4.5), ("soft-roll", 75, 0.015, 0.030, 7, 8.5)],
)
def test_solid_estimates_are_what_their_sources_say(name, hardness, thickness, width, modulus_mpa, half_length_mm):
    e, a, cornering = _brush(hardness, thickness, width)
    values, source = TIRE_PRESETS[name]
    assert values["cornering_coefficient"] == round(cornering, 1)
    assert values["relaxation_length"] == round(a, 4)
    assert values["camber_coefficient"] == pytest.approx(0.1 * values["cornering_coefficient"], abs=0.005)
    assert f"({modulus_mpa} MPa)" in source and round(e / 1e6) == modulus_mpa
    assert f"{half_length_mm} mm" in source and round(a * 1000, 1) == half_length_mm
    assert shore_a_modulus(hardness) == pytest.approx(e, rel=1e-12)
    # the estimate's load law: the half-length grows as F^(1/3), so the coefficient falls as F^(-1/3)
    light = solid_tire_estimate(
        youngs_modulus=e, tread_thickness=thickness, width=width, radius=0.095, normal_force=60.0 / 8
    )
    assert light["cornering_coefficient"] == pytest.approx(2 * cornering, rel=1e-12)


def test_fork_compliance_figure_in_the_source():
    values, source = TIRE_PRESETS["solid-polyurethane"]
    assert "about 40 mm at 30 kN/m" in source
    assert round(values["cornering_coefficient"] * 60.0 / 30e3, 2) == 0.04


def test_pneumatic_estimate_is_the_middle_of_the_bicycle_data():
    values, source = TIRE_PRESETS["pneumatic"]
    assert values["cornering_coefficient"] == round(0.25 * 180 / math.pi)  # 0.25 per degree
    assert values["camber_coefficient"] == round(0.5 * (0.0075 + 0.015) * 180 / math.pi, 2)
    bicycle_radius = 0.34  # a 700c wheel
    low, high = 0.100 / bicycle_radius, 0.300 / bicycle_radius
    assert (round(low, 1), round(high, 1)) == (0.3, 0.9) and "(0.3 to 0.9)" in source
    assert values["relaxation_length"] == pytest.approx(0.1 * 0.5 * (round(low, 1) + round(high, 1)), rel=1e-12)


def test_bad_estimate_inputs_are_named():
    from castorlab.errors import ParameterError

    with pytest.raises(ParameterError, match="hardness"):
        shore_a_modulus(10)
    with pytest.raises(ParameterError, match="width"):
        solid_tire_estimate(youngs_modulus=1e7, tread_thickness=0.01, width=0.0, radius=0.1, normal_force=60)
