"""The whole chair's shimmy margin, checked on the chair's eigenvalues just inside and just outside it."""

import math

import numpy as np
import pytest

from castorlab.castor.tire import Tire
from castorlab.errors import ParameterError
from castorlab.vehicle.model import Vehicle
from castorlab.vehicle.shimmy import chair_shimmy
from castorlab.vehicle.shimmy_margin import chair_shimmy_margin

TIRE = Tire.preset("solid-castor").replace(relaxation_length=0.08)
INERTIA = 0.0025
#: rad/s: the chair's weave and the castors' swing are far slower than shimmy (about 10 to 20 Hz)
FAST = 2 * math.pi * 3.0


def _fastest_growth(chair, speeds, relaxation, damping):
    """Largest real part among the fast oscillations of the chair's linearization (no mode kinds used)."""
    values = chair_shimmy(
        chair, speeds, tire=TIRE.replace(relaxation_length=relaxation), swivel_inertia=INERTIA, swivel_damping=damping
    ).eigenvalues
    return np.where(np.abs(values.imag) > FAST, values.real, -np.inf).max()


CHAIRS = {
    "proof of concept, cant 0.1": Vehicle.preset("proof-of-concept-3-wheel"),
    "four wheels, one castor canted": Vehicle.preset("conventional-4-wheel").with_castor(0, cant=0.1),
}


@pytest.mark.slow
@pytest.mark.parametrize("damping", [0.0, 0.01])
@pytest.mark.parametrize("name", list(CHAIRS))
def test_chair_margin_against_its_eigenvalues(name, damping):
    chair = CHAIRS[name]
    margin = chair_shimmy_margin(
        chair, tire=TIRE, swivel_inertia=INERTIA, swivel_damping=damping, top_speed=3.0, tolerance=1e-6
    )
    speeds = margin.speeds
    longest = margin.max_relaxation_length
    assert 0.02 < longest < 0.2
    assert _fastest_growth(chair, speeds, longest * (1 - 1e-5), damping) < 0
    assert _fastest_growth(chair, speeds, longest * (1 + 1e-5), damping) > 0
    needed = margin.required_damping
    assert 0 < needed < 1
    assert _fastest_growth(chair, speeds, 0.08, needed * (1 + 1e-5)) < 0
    assert _fastest_growth(chair, speeds, 0.08, needed * (1 - 1e-5)) > 0
    # the towed castors' closed form is close: the chair's mount gives way a little
    towed = min(float(t.max_relaxation_length) for t in margin.towed)
    assert longest == pytest.approx(towed, rel=0.15)
    assert margin.stable == (longest > 0.08)
    assert margin.sentence().startswith(
        "Shimmy-free at every speed up to 3 m/s"
        if damping == 0
        else "With 0.01 N m s/rad of swivel damping, shimmy-free"
    )


def test_a_short_tire_needs_no_damping_and_bad_tolerance_is_refused():
    chair = Vehicle.preset("proof-of-concept-3-wheel")
    margin = chair_shimmy_margin(
        chair, tire=TIRE.replace(relaxation_length=0.015), swivel_inertia=INERTIA, top_speed=2.0
    )
    assert margin.required_damping == 0.0 and margin.stable
    assert "with 15 mm it needs no swivel damping" in margin.sentence()
    with pytest.raises(ParameterError, match="tolerance"):
        chair_shimmy_margin(chair, tire=TIRE, swivel_inertia=INERTIA, tolerance=0.5)
