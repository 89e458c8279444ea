"""Every unstable mode by kind and speed range: synthetic tracks, and the negative-rake chair's divergence."""

import numpy as np
import pytest

from castorlab.castor.tire import Tire
from castorlab.vehicle.maneuver import Maneuver
from castorlab.vehicle.model import Vehicle
from castorlab.vehicle.modes import describe_modes, mode_kinds, swivel_share, unstable_modes
from castorlab.vehicle.shimmy import chair_shimmy
from castorlab.vehicle.stability import linearize, stability_map


def test_kinds_from_eigenvalues_and_shares():
    values = np.array([1 + 10j, 0.5 + 1j, 0.3, -0.2, -1 + 2j])
    share = np.array([0.95, 0.4, 0.9, 0.1, 0.99])
    assert mode_kinds(values, share).tolist() == ["shimmy", "weave", "divergence", "decay", "shimmy"]


def test_share_weighs_swivel_against_heading_and_relative_speed():
    states = ("speed", "yaw_rate", "swivel_0", "swivel_1")
    # one mode: swivels (3, 4) -> 25; yaw rate 2 at eigenvalue 2j -> heading 1; speed 0.5 at 0.5 m/s -> 1
    vectors = np.array([[0.5], [2.0], [3.0], [4.0]], dtype=complex)
    assert swivel_share(np.array([2j]), vectors, states, 0.5)[0] == pytest.approx(25 / 27, rel=1e-15)
    with_heading = ("heading", "speed", "yaw_rate", "swivel_0")
    vectors = np.array([[2.0], [0.0], [7.0], [2.0]], dtype=complex)  # the heading state wins over yaw rate / lambda
    assert swivel_share(np.array([1.0]), vectors, with_heading, 1.0)[0] == pytest.approx(0.5, rel=1e-15)


def test_speed_ranges_are_interpolated_where_the_growth_changes_sign():
    speeds = np.linspace(0.1, 3.0, 30)
    # a real mode growing as 0.5 - V, a shimmy growing as V - 2.05, a stable weave
    values = np.stack([0.5 - speeds + 0j, speeds - 2.05 + 15j, -0.3 + 0.5j + 0 * speeds], axis=-1)
    share = np.broadcast_to([0.97, 0.99, 0.5], values.shape)
    modes = unstable_modes(speeds, values, mode_kinds(values, share), share)
    by_kind = {m.kind: m for m in modes}
    assert set(by_kind) == {"shimmy", "divergence"}
    assert by_kind["divergence"].low == 0.1 and by_kind["divergence"].from_lowest
    assert by_kind["divergence"].high == pytest.approx(0.5, rel=1e-12)
    assert by_kind["divergence"].growth == pytest.approx(0.4, rel=1e-12)
    assert by_kind["shimmy"].low == pytest.approx(2.05, rel=1e-12) and by_kind["shimmy"].to_highest
    assert by_kind["shimmy"].frequency == pytest.approx(15 / (2 * np.pi), rel=1e-12)
    words = describe_modes(modes)
    assert "the castors shimmy from 2.05 m/s" in words
    assert "the castors swing away from trailing below 0.5 m/s (a divergence, growing at up to 0.4 1/s)" in words
    assert describe_modes(()) == "no unstable mode at these speeds"


def _raked(rake):
    chair = Vehicle.preset("conventional-4-wheel")
    for i in range(len(chair.castors)):
        chair = chair.with_castor(i, rake=rake)
    return chair


@pytest.mark.parametrize("rake", [-0.05, -0.1, -0.15])
def test_negative_rake_divergence_with_its_speed_range(rake):
    """The chair with negative rake: the castors swing away below a speed, a real growing eigenvalue."""
    chair = _raked(rake)
    speeds = np.geomspace(0.05, 3.0, 60)
    result = chair_shimmy(chair, speeds, tire=Tire.preset("solid-castor"), swivel_inertia=0.0025)
    divergence = [m for m in result.unstable_modes if m.kind == "divergence"]
    assert len(divergence) == 1
    mode = divergence[0]
    assert mode.from_lowest and 0.2 < mode.high < 0.8 and mode.swivel_share > 0.9
    # the eigenvalues either side of the range's end: a real positive one below, none above
    around = chair_shimmy(
        chair, [0.98 * mode.high, 1.02 * mode.high], tire=Tire.preset("solid-castor"), swivel_inertia=0.0025
    )
    real = np.abs(around.eigenvalues.imag) <= 1e-9 * np.abs(around.eigenvalues)
    assert np.any(real[0] & (around.eigenvalues[0].real > 0))
    assert not np.any(real[1] & (around.eigenvalues[1].real > 0))
    # the no-slip linearization shows it too
    slow = stability_map(chair, np.linspace(0.1, 2.0, 20), [0.0]).unstable_modes[0]
    assert [m.kind for m in slow] == ["divergence"] and 0.15 < slow[0].high < 0.8
    assert "divergence" in linearize(chair, Maneuver(speed=0.1)).mode_kinds


def test_the_divergence_range_grows_with_the_rake():
    highs = []
    for rake in (-0.05, -0.1, -0.15):
        result = chair_shimmy(
            _raked(rake), np.geomspace(0.05, 3.0, 60), tire=Tire.preset("solid-castor"), swivel_inertia=0.0025
        )
        highs.append(next(m.high for m in result.unstable_modes if m.kind == "divergence"))
    assert highs[0] < highs[1] < highs[2]
    straight = chair_shimmy(
        _raked(0.0), np.geomspace(0.05, 3.0, 60), tire=Tire.preset("solid-castor"), swivel_inertia=0.0025
    )
    assert not any(m.kind == "divergence" for m in straight.unstable_modes)
