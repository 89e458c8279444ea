"""Loads: against the independent ten-unknown solve, and physical invariants."""

import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from reference import point_geometry, point_loads
from strategies import designs, normal_forces, rolling

from castorlab import Castor, UndefinedStateError
from castorlab.constants import MAX_LATERAL_FORCE_RATIO
from castorlab.errors import ParameterError

FIELDS = [
    "lateral_force",
    "longitudinal_force",
    "normal_force",
    "rolling_resistance_moment",
    "contact_force",
    "force_on_vehicle",
    "moment_on_vehicle",
    "swivel_bending_moment",
    "wheel_bearing_axial_load",
    "wheel_bearing_radial_load",
    "camber",
]
STATES = 24


@given(
    design=designs,
    swivel=arrays(float, STATES, elements=st.floats(-3.15, 3.15)),
    normal_force=arrays(float, STATES, elements=st.floats(0.0, 2000.0)),
    fr=rolling,
)
def test_matches_point_by_point_linear_solve(design, swivel, normal_force, fr):
    refs = []
    for d, fn in zip(swivel, normal_force):
        ref = point_loads(**design, swivel=d, normal_force=fn, rolling_resistance=fr)
        refs.append(ref)
    arms = np.array([r["moment_arm"] for r in refs])
    assume(np.all(np.abs(arms) > 2e-3))  # keep the comparison well conditioned
    ratios = np.array(
        [
            abs(r["lateral_force"]) / r["normal_force"]
            if r["normal_force"] > 0
            else abs(point_loads(**design, swivel=d, normal_force=1.0, rolling_resistance=fr)["lateral_force"])
            for r, d in zip(refs, swivel)
        ]
    )
    assume(np.all(np.abs(ratios - MAX_LATERAL_FORCE_RATIO) > 1e-6 * MAX_LATERAL_FORCE_RATIO))
    got = Castor(**design).loads(swivel, normal_force, fr, on_undefined="nan")
    # undefined exactly past the conditioning limit, defined (and equal to the reference) elsewhere
    assert got.undefined.tolist() == (ratios > MAX_LATERAL_FORCE_RATIO).tolist()
    keep = ~got.undefined
    scale = 1.0 + normal_force[keep][:, None]
    for name in FIELDS:
        expected = np.array([r[name] for r in refs])[keep]
        value = getattr(got, name)[keep]
        tol = 1e-9 * (scale if value.ndim == 2 else scale[:, 0])
        if name == "camber":
            tol = 1e-12
        assert np.all(np.abs(value - expected) <= tol), name


@given(design=designs, fr=rolling)
def test_broadcast_design_grid_equals_points(design, fr):
    cants = np.array([-0.2, 0.0, 0.15])[:, None]
    swivel = np.linspace(-3, 3, 7)
    got = Castor(**{**design, "cant": cants}).loads(swivel, 50.0, fr, on_undefined="nan")
    assert got.lateral_force.shape == (3, 7)
    assert got.contact_force.shape == (3, 7, 3)
    for i, cant in enumerate(cants[:, 0]):
        for j, d in enumerate(swivel):
            ref = point_loads(**{**design, "cant": cant}, swivel=d, normal_force=50.0, rolling_resistance=fr)
            if abs(ref["moment_arm"]) < 2e-3:
                continue
            if got.undefined[i, j]:  # only past the conditioning limit
                assert abs(ref["lateral_force"]) / 50.0 > 0.999999 * MAX_LATERAL_FORCE_RATIO
                continue
            assert got.lateral_force[i, j] == pytest.approx(ref["lateral_force"], abs=1e-9 * 51)


@given(design=designs, swivel=st.floats(-3.15, 3.15), fn=normal_forces, fr=rolling)
def test_frictionless_swivel_and_free_wheel(design, swivel, fn, fr):
    # the closed-form F_t is what makes these two hold; they are not how the fields are built
    castor = Castor(**design)
    loads = castor.loads(swivel, fn, fr, on_undefined="nan")
    assume(not loads.undefined)
    kin = castor.kinematics(swivel)
    # frictionless swivel: no moment about w reaches the vehicle
    assert abs(loads.moment_on_vehicle @ kin.w) <= 1e-9 * (1 + fn)
    # wheel bearing: the spec puts M_t = -F_l r_w along t, which frees the wheel exactly only when
    # t is along s (no camber); about the spin axis through A the ground then leaves
    # |F_l| r_w (1 - cos(camber)), second order in the camber
    arm = kin.C - kin.A
    about_axle = (loads.rolling_resistance_moment * kin.t + np.cross(arm, loads.contact_force)) @ kin.s
    expected = fr * fn * castor.wheel_radius * (1 - np.cos(loads.camber))
    assert abs(about_axle) == pytest.approx(expected, abs=1e-9 * (1 + fn))


@given(design=designs, swivel=st.floats(-3.15, 3.15), fn=normal_forces, fr=rolling)
def test_mirror_symmetry(design, swivel, fn, fr):
    castor = Castor(**design)
    mirrored = castor.replace(cant=-castor.cant, bank=-castor.bank, lateral_trail=-castor.lateral_trail)
    a = castor.loads(swivel, fn, fr, on_undefined="nan")
    b = mirrored.loads(-swivel, fn, fr, on_undefined="nan")
    assume(not a.undefined)
    M = np.diag([1.0, -1.0, 1.0])
    tol = 1e-9 * (1 + fn)
    assert b.lateral_force == pytest.approx(-a.lateral_force, abs=tol)
    assert np.allclose(b.force_on_vehicle, M @ a.force_on_vehicle, atol=tol)
    assert np.allclose(b.moment_on_vehicle, -(M @ a.moment_on_vehicle), atol=tol)  # pseudo-vector
    assert b.camber == pytest.approx(-a.camber, abs=1e-12)
    assert b.swivel_bending_moment == pytest.approx(a.swivel_bending_moment, abs=tol)
    assert b.wheel_bearing_radial_load == pytest.approx(a.wheel_bearing_radial_load, abs=tol)


@given(
    swivel=st.floats(-3.15, 3.15), fn=normal_forces, fr=rolling, trail=st.floats(0.01, 0.2), radius=st.floats(0.02, 0.3)
)
def test_vertical_axis_limit(swivel, fn, fr, trail, radius):
    loads = Castor(wheel_radius=radius, trail=trail).loads(swivel, fn, fr)
    assert abs(loads.lateral_force) <= 1e-12 * (1 + fn)
    assert loads.camber == 0.0
    assert abs(loads.wheel_bearing_axial_load) <= 1e-12 * (1 + fn)
    kin = Castor(wheel_radius=radius, trail=trail).kinematics(swivel)
    assert np.angle(np.exp(1j * (kin.heading - swivel))) == pytest.approx(0.0, abs=1e-12)


def test_positive_cant_at_swivel_zero_pushes_along_positive_t():
    loads = Castor.preset("reference-treadmill").loads(0.0, 60.0, 0.025)
    assert loads.lateral_force > 0
    # t points to the right (-b2) at swivel 0: the ground pushes the vehicle to the right
    assert loads.force_on_vehicle[1] < 0


def test_wheel_bearing_axial_load_is_static_value_where_lateral_force_vanishes():
    castor = Castor.preset("reference-treadmill")
    neutral = castor.height_range().neutral_swivel
    loads = castor.loads(neutral, 60.0, 0.0)
    assert abs(loads.lateral_force) < 1e-9
    assert loads.wheel_bearing_axial_load == pytest.approx(np.sin(loads.camber) * 60.0, abs=1e-9)


def test_bending_moment_grows_with_cant():
    cants = np.array([0.0, 0.05, 0.1, 0.15, 0.2])[:, None]
    swivel = np.linspace(-np.pi, np.pi, 361)
    loads = Castor.preset("reference-treadmill").replace(cant=cants).loads(swivel, 1.0, 0.025)
    peak = loads.swivel_bending_moment.max(axis=1)
    assert np.all(np.diff(peak) > 0)


def test_undefined_state_raises_with_values():
    with pytest.raises(UndefinedStateError, match=r"trail=0\b.*swivel=0.5") as info:
        Castor(trail=0.0).loads(0.5, 10.0)
    assert info.value.mask.shape == ()


def test_undefined_state_nan_with_mask():
    castor = Castor(trail=np.array([0.0, 0.05]))
    loads = castor.loads(0.3, 10.0, on_undefined="nan")
    assert loads.undefined.tolist() == [True, False]
    assert np.isnan(loads.lateral_force[0]) and np.isfinite(loads.lateral_force[1])
    assert np.all(np.isnan(loads.contact_force[0])) and np.all(np.isnan(loads.moment_on_vehicle[0]))
    with pytest.raises(UndefinedStateError, match="1 of 2 states"):
        castor.loads(0.3, 10.0)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        (dict(normal_force=-1.0), "normal_force = -1.0 is not allowed"),
        (dict(normal_force=np.nan), "normal_force"),
        (dict(rolling_resistance=-0.1), "rolling_resistance = -0.1"),
        (dict(swivel=np.inf), "swivel = inf"),
        (dict(on_undefined="ignore"), "on_undefined = 'ignore'"),
    ],
)
def test_bad_state_arguments(kwargs, match):
    args = dict(swivel=0.0, normal_force=10.0, rolling_resistance=0.0) | kwargs
    on_undefined = args.pop("on_undefined", "raise")
    with pytest.raises(ParameterError, match=match):
        Castor().loads(**args, on_undefined=on_undefined)


def test_reference_geometry_agrees_with_kinematics():
    castor = Castor(cant=0.2, rake=-0.1, bank=0.1, lateral_trail=0.01)
    for swivel in np.linspace(-3, 3, 13):
        ref = point_geometry(**castor.as_dict(), swivel=swivel)
        kin = castor.kinematics(swivel)
        for name in ("w", "s", "l", "t", "f1", "f2"):
            assert np.allclose(getattr(kin, name), ref[name], atol=1e-14), name
        assert np.allclose(kin.C - kin.D, ref["r_c"], atol=1e-14)
        assert kin.C[2] == pytest.approx(0.0, abs=1e-15)


def test_blocked_solution_equals_one_block(monkeypatch):
    import castorlab.castor.loads as module

    castor = Castor(cant=0.0, trail=np.concatenate([np.full(2500, 0.05), [0.0], np.full(499, 0.04)])[:, None])
    swivel = np.linspace(-3, 3, 4)
    whole = castor.loads(swivel, 60.0, 0.025, on_undefined="nan")
    monkeypatch.setattr(module, "BLOCK", 100)
    blocked = castor.loads(swivel, 60.0, 0.025, on_undefined="nan")
    for name, value in whole.as_dict().items():
        assert np.array_equal(value, getattr(blocked, name), equal_nan=True), name
    assert blocked.undefined[2500].all() and blocked.undefined.sum() == 4
    with pytest.raises(UndefinedStateError, match="4 of 12000 states") as info:
        castor.loads(swivel, 60.0, 0.025)
    assert info.value.mask.shape == (3000, 4)


# ---------------------------------------------------------------- conditioning limit
def test_near_singular_state_is_undefined_not_a_huge_number():
    castor = Castor(cant=np.radians(89.9999))
    with pytest.raises(UndefinedStateError, match=r"ill-conditioned \(\|F_t\| > 10 F_n"):
        castor.loads(np.pi, 60.0)
    loads = castor.loads(np.array([0.0, np.pi]), 60.0, on_undefined="nan")
    assert loads.undefined.tolist()[1] is True and np.isnan(loads.lateral_force[1])


@given(design=designs, swivel=arrays(float, 16, elements=st.floats(-3.15, 3.15)), fn=normal_forces, fr=rolling)
def test_no_defined_state_exceeds_the_conditioning_limit(design, swivel, fn, fr):
    loads = Castor(**design).loads(swivel, fn, fr, on_undefined="nan")
    defined = ~loads.undefined
    assert np.all(np.abs(loads.lateral_force[defined]) <= MAX_LATERAL_FORCE_RATIO * fn)
    assert np.all(np.isfinite(loads.moment_on_vehicle[defined]))
    assert np.all(np.isnan(loads.lateral_force[loads.undefined]))


def test_the_moment_arm_tolerance_does_not_grow_with_size():
    # a vertical axis has the trail as its moment arm, whatever the wheel's size
    for radius in (1e-3, 0.095, 1e3, 1e12):
        loads = Castor(wheel_radius=radius, trail=0.05).loads(np.linspace(-3, 3, 7), 60.0, 0.0)
        assert not loads.undefined.any()
        assert np.all(np.abs(loads.lateral_force) <= 1e-9)
    # zero trail stays undefined at any size
    for radius in (1e-3, 1e12):
        assert Castor(wheel_radius=radius, trail=0.0).loads(0.3, 60.0, on_undefined="nan").undefined


def test_published_reference_range_is_well_inside_the_limit():
    """Cant up to 0.2 rad over the full swivel circle (the published checks) is never undefined."""
    castor = Castor.preset("reference-treadmill").replace(cant=np.linspace(0.0, 0.2, 5)[:, None])
    loads = castor.loads(np.linspace(-np.pi, np.pi, 3601), 60.0, 0.025)
    assert not loads.undefined.any()
    assert np.max(np.abs(loads.lateral_force)) / 60.0 < 0.25


def test_a_big_wheel_keeps_its_moment_exact():
    """The closed form used to lose the moment on the vehicle to rounding in r_C/D x F_C for big wheels
    (1 % off at 1e12 m, garbage at 1e100 m). Without rolling resistance the moment converges as the wheel
    grows (the contact force passes ever closer through the wheel center), so all big wheels agree."""
    design = dict(cant=0.5, rake=0.1, bank=0.05)
    expected = Castor(wheel_radius=1e12, **design).loads(0.3, 1.0).moment_on_vehicle
    assert np.all(np.isfinite(expected)) and np.max(np.abs(expected)) < 1.0
    for radius in (1e50, 1e100):
        loads = Castor(wheel_radius=radius, **design).loads(0.3, 1.0)
        assert np.allclose(loads.moment_on_vehicle, expected, rtol=1e-9, atol=1e-12), radius
    # with rolling resistance the moment grows with the wheel (F_l acts at C, r_w below A): still finite
    rolling = Castor(wheel_radius=1e100, **design).loads(0.3, 1.0, 0.025)
    assert np.all(np.isfinite(rolling.moment_on_vehicle)) and np.isfinite(rolling.swivel_bending_moment)


# ---------------------------------------------------------------------- rolling resistance about a free axle
@pytest.mark.parametrize("bank", [0.0, 0.1, -0.2])
def test_a_free_axle_passes_no_moment_about_the_spin_axis(bank):
    """Spec section 10: the paper's pair (drag -f F_n, moment f F_n r_w along t) leaves f F_n r_w (1 - cos camber)
    about the axle; a wheel on a free bearing has drag -f F_n cos(camber) and none. Both against the
    independent ten-unknown solve."""
    design = dict(
        cant=0.12, rake=0.03, bank=bank, wheel_radius=0.095, stem_length=0.175, trail=0.05, lateral_trail=0.01
    )
    swivel, fn, fr = np.linspace(-3.0, 3.0, 13), 60.0, 0.025
    for law, free in (("paper", False), ("free-axle", True)):
        got = Castor(**design, rolling_law=law).loads(swivel, fn, fr)
        for i, d in enumerate(swivel):
            ref = point_loads(**design, swivel=d, normal_force=fn, rolling_resistance=fr, free_axle=free)
            for name in (
                "lateral_force",
                "longitudinal_force",
                "moment_on_vehicle",
                "contact_force",
                "swivel_bending_moment",
                "wheel_bearing_axial_load",
                "wheel_bearing_radial_load",
            ):
                assert np.allclose(np.asarray(getattr(got, name))[i], ref[name], rtol=1e-10, atol=1e-11), (law, name)
            # the moment the ground's wrench leaves about the wheel's axle (through A, along s)
            g = point_geometry(**design, swivel=d)
            about_a = np.cross(g["r_c"] - g["r_a"], ref["contact_force"]) + ref["rolling_resistance_moment"] * g["t"]
            camber_cos = np.linalg.norm(np.cross(g["s"], g["n"]))
            expected = 0.0 if free else fr * fn * design["wheel_radius"] * (1.0 - camber_cos)
            assert abs(about_a @ g["s"]) == pytest.approx(abs(expected), abs=1e-12)


def test_the_free_axle_law_lowers_the_designed_cant_by_about_a_tenth_of_a_percent():
    """On the proof-of-concept chair the free axle takes 0.11 % off the designed cant, and its push at that
    cant (4.5557 N) is a MuJoCo model's with a free wheel (4.55607 N, against 4.5619 N of the paper's law)."""
    import dataclasses

    from castorlab.vehicle.cant_design import zero_moment_cant
    from castorlab.vehicle.model import Vehicle

    chair = Vehicle.preset("proof-of-concept-3-wheel")
    free = chair.replace(
        castors=tuple(dataclasses.replace(m, castor=m.castor.replace(rolling_law="free-axle")) for m in chair.castors)
    )
    paper, axle = zero_moment_cant(chair), zero_moment_cant(free)
    assert float(axle.cant) / float(paper.cant) - 1.0 == pytest.approx(-0.0011, abs=2e-4)
    assert f"{float(paper.push_force):.4f}" == "4.5619"
    assert float(axle.push_force) == pytest.approx(4.55607, rel=2e-4)
